/*
 * test_spawn.h - helpers for tests that run the skelconv binary: spawn a
 * command with stdout and stderr captured (optionally with a deadline, and
 * the way it ended reported exactly: exit code, signal or timeout), temp
 * directories, file checks. Header-only (static functions) so each CLI test
 * stays one .c file.
 */
#ifndef TEST_SPAWN_H
#define TEST_SPAWN_H

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

typedef struct spawn_result {
    int status;     /* exit code, or -1 if it did not exit normally */
    int signal;     /* the signal that ended it, or 0 */
    int timed_out;  /* 1 when it was killed at the deadline */
    double seconds; /* wall time */
    char *out;      /* captured stdout, NUL-terminated, never NULL */
    char *err;      /* captured stderr */
} spawn_result;

static inline char *spawn_slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        return NULL;
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (n < cap) {
            break;
        }
        cap *= 2;
        char *grown = realloc(buf, cap + 1);
        if (!grown) {
            free(buf);
            buf = NULL;
        }
        buf = grown;
    }
    fclose(f);
    if (buf) {
        buf[n] = '\0';
    }
    if (size) {
        *size = n;
    }
    return buf;
}

static inline int spawn_write_file(const char *path, const void *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        return -1;
    }
    size_t n = fwrite(data, 1, size, f);
    return (fclose(f) == 0 && n == size) ? 0 : -1;
}

static inline int spawn_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Everything written to fd, from its start, NUL-terminated. */
static inline char *spawn_slurp_fd(int fd)
{
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    ssize_t got;

    if (!buf) {
        return NULL;
    }
    if (lseek(fd, 0, SEEK_SET) < 0) {
        buf[0] = '\0';
        return buf;
    }
    while ((got = read(fd, buf + n, cap - n)) > 0) {
        n += (size_t)got;
        if (n == cap) {
            char *grown = realloc(buf, cap * 2 + 1);
            if (!grown) {
                break;
            }
            buf = grown;
            cap *= 2;
        }
    }
    buf[n] = '\0';
    return buf;
}

static inline double spawn_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Run argv (argv[0] is the program path), wait, capture both streams. With
 * timeout_s > 0 the child is killed (SIGKILL) once it runs past that many
 * seconds, for tests that feed hostile input; 0 waits as long as it takes. */
static inline spawn_result spawn_run_timeout(char *const argv[], double timeout_s)
{
    spawn_result r;
    char out_path[] = "/tmp/skc-test-out-XXXXXX";
    char err_path[] = "/tmp/skc-test-err-XXXXXX";
    int out_fd = mkstemp(out_path), err_fd = mkstemp(err_path), status = 0;

    memset(&r, 0, sizeof r);
    r.status = -1;
    if (out_fd < 0 || err_fd < 0) {
        perror("mkstemp");
        exit(1);
    }
    unlink(out_path); /* the descriptors keep the files until closed */
    unlink(err_path);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
    posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
    const double start = spawn_now();
    pid_t pid;
    int rc = posix_spawn(&pid, argv[0], &actions, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        fprintf(stderr, "cannot spawn %s: %s\n", argv[0], strerror(rc));
    } else if (timeout_s <= 0.0) {
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
    } else {
        for (;;) {
            const pid_t w = waitpid(pid, &status, WNOHANG);
            if (w == pid || (w < 0 && errno != EINTR)) {
                break;
            }
            if (spawn_now() > start + timeout_s) {
                kill(pid, SIGKILL);
                while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
                }
                r.timed_out = 1;
                break;
            }
            const struct timespec nap = {0, 5 * 1000 * 1000};
            nanosleep(&nap, NULL);
        }
    }
    if (rc == 0 && WIFEXITED(status)) {
        r.status = WEXITSTATUS(status);
    } else if (rc == 0 && WIFSIGNALED(status)) {
        r.signal = WTERMSIG(status);
    }
    r.seconds = spawn_now() - start;
    r.out = spawn_slurp_fd(out_fd);
    r.err = spawn_slurp_fd(err_fd);
    close(out_fd);
    close(err_fd);
    if (!r.out) {
        r.out = calloc(1, 1);
    }
    if (!r.err) {
        r.err = calloc(1, 1);
    }
    return r;
}

static inline spawn_result spawn_run(char *const argv[])
{
    return spawn_run_timeout(argv, 0.0);
}

/* Run exe with the NULL-terminated args after it (at most 62 are passed). */
static inline spawn_result spawn_run_list(const char *exe, const char *const *args)
{
    char *argv[64];
    int n = 0;
    argv[n++] = (char *)(uintptr_t)exe; /* posix_spawn wants char *; never written */
    for (; *args && n < 63; ++args) {
        argv[n++] = (char *)(uintptr_t)*args;
    }
    argv[n] = NULL;
    return spawn_run(argv);
}

static inline void spawn_result_free(spawn_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

/* "exit 1", "signal 11 (killed)", "timed out": how the child ended. */
static inline const char *spawn_describe(const spawn_result *r, char *buf, size_t size)
{
    if (r->timed_out) {
        snprintf(buf, size, "timed out after %.1f s", r->seconds);
    } else if (r->signal) {
        snprintf(buf, size, "signal %d (%s)", r->signal, strsignal(r->signal));
    } else {
        snprintf(buf, size, "exit %d", r->status);
    }
    return buf;
}

/* The first line of text (without its newline), cut to fit buf. */
static inline const char *spawn_first_line(const char *text, char *buf, size_t size)
{
    size_t n = strcspn(text, "\n");
    if (n >= size) {
        n = size - 1;
    }
    memcpy(buf, text, n);
    buf[n] = '\0';
    return buf;
}

/* Number of entries in dir whose name contains needle ("" counts all). */
static inline int spawn_count_entries(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    if (!d) {
        return -1;
    }
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
            continue;
        }
        n += strstr(e->d_name, needle) != NULL;
    }
    closedir(d);
    return n;
}

/* Remove every plain file in dir, then dir itself. */
static inline void spawn_remove_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (d) {
        struct dirent *e;
        char path[4096];
        while ((e = readdir(d)) != NULL) {
            if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) {
                continue;
            }
            if (snprintf(path, sizeof(path), "%s/%s", dir, e->d_name) >= (int)sizeof(path)) {
                continue;
            }
            struct stat st;
            if (lstat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
                spawn_remove_tree(path);
            } else {
                unlink(path);
            }
        }
        closedir(d);
    }
    rmdir(dir);
}

#endif /* TEST_SPAWN_H */
