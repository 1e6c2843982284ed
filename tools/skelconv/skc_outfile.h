/*
 * skc_outfile.h - the files a bake writes (the pack; a depfile): checked
 * before anything is read, so a wrong -o fails at once and names the path
 * the user gave, and written atomically, so a reader (or a build system
 * that stops halfway) sees the old file or the new one, never half of one.
 */
#ifndef SKC_OUTFILE_H
#define SKC_OUTFILE_H

#include <stddef.h>

#include "skc_log.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Whether path can become a file: not empty, not a directory (nor written
 * as one, with a trailing '/'), not some other kind of file, in a directory
 * that exists and can be written. what names the file in messages ("-o",
 * "--depfile"). Returns 0, or -1 after an error naming path (IS_DIRECTORY
 * for a directory, WRITE_FAILED otherwise). */
int skc_outfile_check(const char *path, const char *what, skc_logger *log);

/* Write size bytes to path through "path.tmp-XXXXXX" in the same
 * directory, flushed to disk, then renamed over path (and the directory
 * flushed where the file system allows). The file gets the permissions
 * fopen would give it (0666 less the umask). On failure (WRITE_FAILED,
 * naming path) nothing is left behind and an existing file at path is
 * untouched. Returns 0 or -1. */
int skc_outfile_write(const char *path, const void *data, size_t size, skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_OUTFILE_H */
