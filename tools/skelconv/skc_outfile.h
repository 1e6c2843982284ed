/*
 * skc_outfile.h - the files a bake writes (the pack; a depfile): checked
 * before anything is read, so a wrong -o fails at once and names the path
 * the user gave.
 */
#ifndef SKC_OUTFILE_H
#define SKC_OUTFILE_H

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

#ifdef __cplusplus
}
#endif

#endif /* SKC_OUTFILE_H */
