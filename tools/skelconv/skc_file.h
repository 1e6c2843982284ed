/*
 * skc_file.h - output files: checked before anything is read, so a wrong
 * -o fails at once and names the path the user gave, and either complete
 * or not there: the bytes go to "PATH.tmp-XXXXXX" next to PATH, are
 * flushed to disk and then renamed onto PATH, so a failed run (or a build
 * system that stops halfway) never leaves a half-written file and an
 * existing PATH is untouched until the new one is whole. Used for packs
 * (skc_write_pack, skc_bake), depfiles (skc_depfile_write) and suggested
 * maps (skelconv --suggest-map -o).
 */
#ifndef SKC_FILE_H
#define SKC_FILE_H

#include <stddef.h>

#include "skc_log.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Whether path can become a file: not empty, not a directory (nor written
 * as one, with a trailing '/'), not some other kind of file, in a directory
 * that exists and can be written. what names the file in messages ("-o",
 * "--depfile"); example is a file name the message for a directory
 * suggests ("NAME.pack"). Returns 0, or -1 after an error naming path
 * (IS_DIRECTORY for a directory, WRITE_FAILED otherwise). */
int skc_file_check(const char *path, const char *what, const char *example, skc_logger *log);

/* 1 when a and b both exist and are the same file (device and inode), so
 * that writing b would destroy a. */
int skc_file_same(const char *a, const char *b);

/* Write size bytes of data to path as above, with the permissions fopen
 * would give (0666 less the umask). Reports SKC_MSG_WRITE_FAILED (naming
 * the step and the temporary file) or SKC_MSG_OUT_OF_MEMORY; on failure
 * the temporary file is removed. Returns 0 or -1. */
int skc_file_write_atomic(const char *path, const void *data, size_t size, skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_FILE_H */
