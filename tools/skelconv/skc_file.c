/*
 * skc_file.c - output files (skc_file.h): the path checked before a bake,
 * then written so that it is never half there (a temporary name next to
 * it, flushed, then renamed).
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "skc_model.h"

int skc_file_check(const char *path, const char *what, const char *example, skc_logger *log)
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
                "%s; %s wants the name of the file to write, such as '%s%s%s'",
                slash_at_end ? "names a directory (it ends in '/')" : "is a directory", what, path,
                slash_at_end ? "" : "/", example);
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

int skc_file_same(const char *a, const char *b)
{
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

skc_read_status skc_file_read(const char *path, size_t limit, char **data, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        return SKC_READ_CANNOT_OPEN;
    }
    /* A regular file says its size: refuse a large one unread, and read
     * the rest in one go (one byte more, to see the end). */
    size_t cap = 4096;
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= 0) {
        if ((uintmax_t)st.st_size > limit) {
            fclose(f);
            errno = EFBIG;
            return SKC_READ_TOO_LARGE;
        }
        cap = (size_t)st.st_size + 1;
    }
    char *buf = NULL;
    size_t n = 0;
    skc_read_status status = SKC_READ_OK;
    int err = 0;
    for (size_t have = 0;;) {
        if (n > limit) {
            status = SKC_READ_TOO_LARGE;
            err = EFBIG;
            break;
        }
        if (n == have) {
            size_t grow = have ? have * 2 : cap;
            if (grow < have || grow == SIZE_MAX) {
                grow = SIZE_MAX - 1;
            }
            if (limit < SIZE_MAX - 1 && grow > limit + 1) {
                grow = limit + 1; /* enough to see that there is more */
            }
            char *bigger = grow > have ? realloc(buf, grow + 1) : NULL;
            if (!bigger) {
                status = SKC_READ_NO_MEMORY;
                err = ENOMEM;
                break;
            }
            buf = bigger;
            have = grow;
        }
        const size_t got = fread(buf + n, 1, have - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                status = SKC_READ_ERROR;
                err = errno;
            }
            break;
        }
    }
    fclose(f);
    if (status != SKC_READ_OK) {
        free(buf);
        errno = err;
        return status;
    }
    buf[n] = '\0';
    *data = buf;
    *size = n;
    return SKC_READ_OK;
}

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
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path, "%s its temporary file '%s': %s",
                step, tmp, strerror(err));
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
