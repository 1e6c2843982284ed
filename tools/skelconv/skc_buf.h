/*
 * skc_buf.h - a growable byte buffer that bounds itself at
 * SKP_MAX_SECTION_BYTES, and a deduplicating string table, for building
 * pack payloads (skc_write.c and the encoders it calls).
 *
 * A buffer that runs out of memory or grows past the limit sets failed and
 * ignores every later write; the caller checks failed once at the end.
 */
#ifndef SKC_BUF_H
#define SKC_BUF_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_buf {
    uint8_t *data;
    size_t size;
    size_t cap;
    int failed; /* out of memory, or grew past SKP_MAX_SECTION_BYTES */
} skc_buf;

/* Append n zero bytes; returns their offset. */
size_t skc_buf_zeros(skc_buf *b, size_t n);
/* Zero bytes up to the next multiple of SKP_ALIGN. */
void skc_buf_align(skc_buf *b);
/* Append n bytes; returns their offset. */
size_t skc_buf_append(skc_buf *b, const void *data, size_t n);
/* A 16-aligned blob; returns its offset as a record stores it. */
uint32_t skc_buf_blob(skc_buf *b, const void *data, size_t n);
/* Overwrite n bytes at at (already appended). */
void skc_buf_put(skc_buf *b, size_t at, const void *data, size_t n);

typedef struct skc_strtab {
    skc_buf bytes;
    uint32_t *slots; /* offset + 1 of an interned string; 0 is empty */
    size_t slot_count;
    size_t used;
} skc_strtab;

/* 0, or -1 when out of memory (bytes.failed is then set). */
int skc_strtab_init(skc_strtab *t);
void skc_strtab_free(skc_strtab *t);
/* Offset of s in the table, adding it the first time; NULL and "" are 0. */
uint32_t skc_strtab_add(skc_strtab *t, const char *s);

#ifdef __cplusplus
}
#endif

#endif /* SKC_BUF_H */
