/*
 * test_spawn.h - helpers for tests that run the skelconv binary: spawn a
 * command with stdout and stderr captured, temp directories, file checks.
 * Header-only (static functions) so each CLI test stays one .c file.
 */
#ifndef TEST_SPAWN_H
#define TEST_SPAWN_H

#include <dirent.h>
#include <stdint.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

typedef struct spawn_result {
    int status; /* exit code, or -1 if it did not exit normally */
    char *out;  /* captured stdout, NUL-terminated */
    char *err;  /* captured stderr */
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

/* Run argv (argv[0] is the program path), wait, capture both streams. */
static inline spawn_result spawn_run(char *const argv[])
{
    spawn_result r = {-1, NULL, NULL};
    char out_path[] = "/tmp/skc-test-out-XXXXXX";
    char err_path[] = "/tmp/skc-test-err-XXXXXX";
    int out_fd = mkstemp(out_path);
    int err_fd = mkstemp(err_path);
    if (out_fd < 0 || err_fd < 0) {
        perror("mkstemp");
        exit(1);
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
    posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
    pid_t pid;
    int rc = posix_spawn(&pid, argv[0], &actions, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    close(out_fd);
    close(err_fd);
    if (rc == 0) {
        int status = 0;
        while (waitpid(pid, &status, 0) < 0) {
        }
        r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    } else {
        fprintf(stderr, "cannot spawn %s: %s\n", argv[0], strerror(rc));
    }
    r.out = spawn_slurp(out_path, NULL);
    r.err = spawn_slurp(err_path, NULL);
    unlink(out_path);
    unlink(err_path);
    if (!r.out) {
        r.out = calloc(1, 1);
    }
    if (!r.err) {
        r.err = calloc(1, 1);
    }
    return r;
}

static inline void spawn_result_free(spawn_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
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
