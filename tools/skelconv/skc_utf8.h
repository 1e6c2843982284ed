/*
 * skc_utf8.h - names from source files made valid UTF-8.
 *
 * A pack's strings are UTF-8 (formats/pack.md, STRS). Source files are not
 * always: an OBJ's .mtl written on Windows names its materials in
 * Windows-1252 ("Caf\xE9"), an old exporter its bones in Latin-1. Such a
 * name is converted rather than refused: a name with no valid multi-byte
 * UTF-8 sequence in it is read as Windows-1252 (Latin-1 plus the printable
 * characters Windows puts in 0x80-0x9F); a name that has some is UTF-8
 * with damage, and each byte that is not part of a valid sequence becomes
 * U+FFFD. The importer warns for each name it converts (SKC_MSG_NAME_NOT_UTF8).
 */
#ifndef SKC_UTF8_H
#define SKC_UTF8_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum skc_name_fix {
    SKC_NAME_UTF8 = 0,    /* valid UTF-8 already: an unchanged copy */
    SKC_NAME_CP1252 = 1,  /* read as Windows-1252 / Latin-1 */
    SKC_NAME_REPLACED = 2 /* bytes outside valid sequences replaced by U+FFFD */
} skc_name_fix;

/* 1 when s is well-formed UTF-8 (no overlong forms, no surrogates, nothing
 * above U+10FFFF). */
int skc_utf8_valid(const char *s);

/* A valid UTF-8 copy of name (malloc), converted as the header says; *how
 * (may be NULL) says how. NULL when out of memory. */
char *skc_name_utf8(const char *name, skc_name_fix *how);

/* name for a message: printable ASCII and valid UTF-8 as they are, other
 * bytes as \xNN; cut to fit out (size >= 1). Returns out. */
const char *skc_name_escaped(const char *name, char *out, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* SKC_UTF8_H */
