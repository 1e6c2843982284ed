/*
 * skc_file.c - writing an output file so that it is never half there
 * (skc_file.h): a temporary name next to it, flushed, then renamed.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "skc_model.h"

static int write_all(int fd, const uint8_t *data, size_t size)
{
    while (size) {
        ssize_t n = write(fd, data, size);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            return -1;
        }
        data += n;
        size -= (size_t)n;
    }
    return 0;
}

/* mkstemp creates 0600; an output is an ordinary file, so honour the umask as
 * fopen would. The converter is single-threaded, so the umask round trip is
 * safe. */
static mode_t file_mode(void)
{
    mode_t mask = umask(022);
    umask(mask);
    return (mode_t)(0666 & ~mask);
}

int skc_file_write_atomic(const char *path, const void *data, size_t size, skc_logger *log)
{
    if (!path || !*path) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path, "no output path given");
        return -1;
    }
    const uint8_t *bytes = data;

    size_t tmp_len = strlen(path) + sizeof(".tmp-XXXXXX");
    char *tmp = malloc(tmp_len);
    if (!tmp) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        return -1;
    }
    snprintf(tmp, tmp_len, "%s.tmp-XXXXXX", path);

    int fd = mkstemp(tmp);
    if (fd < 0) {
        int err = errno;
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path,
                "cannot create a temporary file next to it: %s", strerror(err));
        free(tmp);
        return -1;
    }

    const char *step = NULL;
    int err = 0;
    if (fchmod(fd, file_mode()) != 0) {
        step = "cannot set the permissions of";
    } else if (write_all(fd, bytes, size) != 0) {
        step = "cannot write";
    } else if (fsync(fd) != 0) {
        step = "cannot flush";
    }
    if (step) {
        err = errno;
    }
    if (close(fd) != 0 && !step) {
        step = "cannot close";
        err = errno;
    }
    if (!step && rename(tmp, path) != 0) {
        step = "cannot rename into place";
        err = errno;
    }
    if (step) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path, "%s '%s': %s", step, tmp,
                strerror(err));
        unlink(tmp);
        free(tmp);
        return -1;
    }

    /* Make the rename itself durable; not every file system allows fsync on
     * a directory, so failure here is not an error. */
    char *dir = skc_strdup(path);
    if (dir) {
        char *slash = strrchr(dir, '/');
        const char *dir_path = ".";
        if (slash) {
            slash[slash == dir ? 1 : 0] = '\0';
            dir_path = dir;
        }
        int dfd = open(dir_path, O_RDONLY);
        if (dfd >= 0) {
            (void)fsync(dfd);
            close(dfd);
        }
        free(dir);
    }
    free(tmp);
    return 0;
}
