/*
 * skc_file.h - output files: checked before anything is read, so a wrong
 * -o fails at once and names the path the user gave, and either complete
 * or not there: the bytes go to "PATH.tmp-XXXXXX" next to PATH, are
 * flushed to disk and then renamed onto PATH, so a failed run (or a build
 * system that stops halfway) never leaves a half-written file and an
 * existing PATH is untouched until the new one is whole. Used for packs
 * (skc_write_pack, skc_bake), depfiles (skc_depfile_write) and suggested
 * maps (skelconv --suggest-map -o).
 *
 * And the one way a whole input file is read into memory with a limit
 * (retarget maps, textures, the files the importer checks before assimp).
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

/* How skc_file_read went. */
typedef enum skc_read_status {
    SKC_READ_OK = 0,
    SKC_READ_CANNOT_OPEN = 1, /* errno says why */
    SKC_READ_ERROR = 2,       /* a read failed; errno says why */
    SKC_READ_TOO_LARGE = 3,   /* more than limit bytes */
    SKC_READ_NO_MEMORY = 4
} skc_read_status;

/* The whole file at path in one malloc'ed block (*data, free it) of *size
 * bytes with a '\0' after the last, so text reads as a string. A file of
 * more than limit bytes (SIZE_MAX: no limit) is refused without reading it
 * all: at once from its size where it has one, else after limit + 1 bytes
 * (a pipe). *data and *size are set only on SKC_READ_OK; otherwise errno
 * says why (EFBIG for TOO_LARGE, ENOMEM for NO_MEMORY). */
skc_read_status skc_file_read(const char *path, size_t limit, char **data, size_t *size);

/* Write size bytes of data to path as above, with the permissions fopen
 * would give (0666 less the umask). Reports SKC_MSG_WRITE_FAILED (naming
 * the step and the temporary file) or SKC_MSG_OUT_OF_MEMORY; on failure
 * the temporary file is removed. Returns 0 or -1. */
int skc_file_write_atomic(const char *path, const void *data, size_t size, skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_FILE_H */
