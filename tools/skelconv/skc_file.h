/*
 * skc_file.h - output files that are either complete or not there: the
 * bytes go to "PATH.tmp-XXXXXX" next to PATH, are flushed to disk and then
 * renamed onto PATH, so a failed run never leaves a half-written file and
 * an existing PATH is untouched until the new one is whole. Used for packs
 * (skc_write_pack) and suggested maps (skelconv --suggest-map -o).
 */
#ifndef SKC_FILE_H
#define SKC_FILE_H

#include <stddef.h>

#include "skc_log.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Write size bytes of data to path as above, with the permissions fopen
 * would give (0666 less the umask). Reports SKC_MSG_WRITE_FAILED (naming
 * the step and the temporary file) or SKC_MSG_OUT_OF_MEMORY; on failure
 * the temporary file is removed. Returns 0 or -1. */
int skc_file_write_atomic(const char *path, const void *data, size_t size, skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_FILE_H */
