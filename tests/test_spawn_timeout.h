/*
 * test_spawn_timeout.h - run a command with a deadline, for tests that feed
 * hostile input to skelconv: stdout and stderr captured, the child killed
 * (SIGKILL) when it runs past the deadline, and the way it ended reported
 * exactly (exit code, signal, or timeout). Header-only, like test_spawn.h,
 * whose file helpers it is used with.
 */
#ifndef TEST_SPAWN_TIMEOUT_H
#define TEST_SPAWN_TIMEOUT_H

#include <errno.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

typedef struct tspawn_result {
    int exit_code;  /* exit status, or -1 when the child did not exit */
    int signal;     /* the signal that ended it, or 0 */
    int timed_out;  /* 1 when it was killed at the deadline */
    double seconds; /* wall time */
    char *out;      /* captured stdout, NUL-terminated, never NULL */
    char *err;      /* captured stderr */
} tspawn_result;

static inline char *tspawn_slurp_fd(int fd)
{
    size_t cap = 4096, n = 0;
    char *buf = (char *)malloc(cap + 1);
    ssize_t got;

    if (!buf)
        return NULL;
    if (lseek(fd, 0, SEEK_SET) < 0) {
        buf[0] = '\0';
        return buf;
    }
    while ((got = read(fd, buf + n, cap - n)) > 0) {
        n += (size_t)got;
        if (n == cap) {
            char *grown = (char *)realloc(buf, cap * 2 + 1);
            if (!grown)
                break;
            buf = grown;
            cap *= 2;
        }
    }
    buf[n] = '\0';
    return buf;
}

static inline double tspawn_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Run argv (argv[0] is a path) for at most timeout_s seconds. */
static inline tspawn_result tspawn_run(char *const argv[], double timeout_s)
{
    tspawn_result r;
    char out_path[] = "/tmp/skc-tspawn-out-XXXXXX";
    char err_path[] = "/tmp/skc-tspawn-err-XXXXXX";
    int out_fd = mkstemp(out_path), err_fd = mkstemp(err_path), rc, status = 0;
    posix_spawn_file_actions_t actions;
    pid_t pid;
    double start, deadline;

    memset(&r, 0, sizeof r);
    r.exit_code = -1;
    if (out_fd < 0 || err_fd < 0) {
        perror("mkstemp");
        exit(1);
    }
    unlink(out_path); /* the descriptors keep the files until closed */
    unlink(err_path);
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
    posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
    start = tspawn_now();
    deadline = start + timeout_s;
    rc = posix_spawn(&pid, argv[0], &actions, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        fprintf(stderr, "cannot spawn %s: %s\n", argv[0], strerror(rc));
    } else {
        for (;;) {
            const pid_t w = waitpid(pid, &status, WNOHANG);
            if (w == pid)
                break;
            if (w < 0 && errno != EINTR)
                break;
            if (tspawn_now() > deadline) {
                kill(pid, SIGKILL);
                while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
                }
                r.timed_out = 1;
                break;
            }
            {
                const struct timespec nap = {0, 5 * 1000 * 1000};
                nanosleep(&nap, NULL);
            }
        }
        if (WIFEXITED(status))
            r.exit_code = WEXITSTATUS(status);
        else if (WIFSIGNALED(status))
            r.signal = WTERMSIG(status);
    }
    r.seconds = tspawn_now() - start;
    r.out = tspawn_slurp_fd(out_fd);
    r.err = tspawn_slurp_fd(err_fd);
    close(out_fd);
    close(err_fd);
    if (!r.out)
        r.out = (char *)calloc(1, 1);
    if (!r.err)
        r.err = (char *)calloc(1, 1);
    return r;
}

static inline void tspawn_result_free(tspawn_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

/* "exit 1", "signal 11 (killed)", "timed out": how the child ended. */
static inline const char *tspawn_describe(const tspawn_result *r, char *buf, size_t size)
{
    if (r->timed_out)
        snprintf(buf, size, "timed out after %.1f s", r->seconds);
    else if (r->signal)
        snprintf(buf, size, "signal %d (%s)", r->signal, strsignal(r->signal));
    else
        snprintf(buf, size, "exit %d", r->exit_code);
    return buf;
}

#endif /* TEST_SPAWN_TIMEOUT_H */
