/*
 * skc_outfile.c - output paths checked before a bake (skc_outfile.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_outfile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "skc_model.h"

int skc_outfile_check(const char *path, const char *what, skc_logger *log)
{
    if (!path || !*path) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, NULL, "%s: the output path is empty", what);
        return -1;
    }
    const size_t len = strlen(path);
    struct stat st;
    const int slash_at_end = path[len - 1] == '/';
    if (slash_at_end || (stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_IS_DIRECTORY, path,
                "%s; %s wants the name of the file to write, such as '%s%sNAME.pack'",
                slash_at_end ? "names a directory (it ends in '/')" : "is a directory", what, path,
                slash_at_end ? "" : "/");
        return -1;
    }
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path,
                "is not a regular file; %s replaces a file by renaming a new one over it", what);
        return -1;
    }
    char *dir = skc_strdup(path);
    if (!dir) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        return -1;
    }
    char *slash = strrchr(dir, '/');
    const char *dir_path = ".";
    if (slash) {
        slash[slash == dir ? 1 : 0] = '\0';
        dir_path = dir;
    }
    int rc = 0;
    if (stat(dir_path, &st) != 0) {
        const int err = errno;
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path,
                "cannot be written: the directory '%s' %s", dir_path,
                err == ENOENT    ? "does not exist"
                : err == ENOTDIR ? "is not a directory"
                                 : strerror(err));
        rc = -1;
    } else if (!S_ISDIR(st.st_mode)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path,
                "cannot be written: '%s' is not a directory", dir_path);
        rc = -1;
    } else if (access(dir_path, W_OK | X_OK) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path,
                "cannot be written: the directory '%s' is not writable (%s)", dir_path,
                strerror(errno));
        rc = -1;
    }
    free(dir);
    return rc;
}
