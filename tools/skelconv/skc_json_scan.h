/*
 * skc_json_scan.h - where a JSON text first goes wrong, for messages that
 * give the exact line and column.
 *
 * cJSON's error pointer can sit a character or more past the mistake (it
 * reports where its cursor stopped). When cJSON fails, skc_map_parse walks
 * the text again with this strict scanner to find the first offending byte.
 * It builds nothing; cJSON stays the parser. Nesting is limited as cJSON's
 * is (CJSON_NESTING_LIMIT), and a NUL byte ends the text as it ends cJSON's.
 */
#ifndef SKC_JSON_SCAN_H
#define SKC_JSON_SCAN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when text[0..size) is not one JSON value (with white space around it):
 * *at receives the offset of the first offending byte and *why a fixed
 * description ("expected ',' or '}'", "unterminated string", ...). 0 when
 * the scanner finds no mistake (*at and *why are left alone). */
int skc_json_scan(const char *text, size_t size, size_t *at, const char **why);

/* The 1-based line and column of byte offset (clamped to size) of text. */
void skc_json_line_column(const char *text, size_t size, size_t offset, int *line, int *column);

#ifdef __cplusplus
}
#endif

#endif /* SKC_JSON_SCAN_H */
