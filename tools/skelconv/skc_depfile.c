/*
 * skc_depfile.c - Make-syntax depfiles (skc_depfile.h).
 */
#include "skc_depfile.h"

#include <stdlib.h>
#include <string.h>

#include "skc_file.h"

char *skc_depfile_escape(const char *path, int *unwritable)
{
    *unwritable = strpbrk(path, "\r\n") != NULL;
    if (*unwritable) {
        return NULL;
    }
    char *out = malloc(strlen(path) * 2 + 1);
    if (!out) {
        return NULL;
    }
    size_t o = 0;
    for (const char *p = path; *p; ++p) {
        if (*p == ' ' || *p == '#') {
            out[o++] = '\\';
        } else if (*p == '$') {
            out[o++] = '$';
        }
        out[o++] = *p;
    }
    out[o] = '\0';
    return out;
}

typedef struct text {
    char *data;
    size_t size, cap;
    int failed;
} text;

static void put(text *t, const char *s)
{
    const size_t n = strlen(s);
    if (t->failed) {
        return;
    }
    if (t->size + n + 1 > t->cap) {
        size_t cap = t->cap ? t->cap * 2 : 1024;
        while (cap < t->size + n + 1) {
            cap *= 2;
        }
        char *grown = realloc(t->data, cap);
        if (!grown) {
            t->failed = 1;
            return;
        }
        t->data = grown;
        t->cap = cap;
    }
    memcpy(t->data + t->size, s, n + 1);
    t->size += n;
}

/* Each dependency, escaped, after prefix; NULL entries are paths left out. */
static char **escape_all(const skc_file_list *files, size_t *count, skc_logger *log, int *oom)
{
    const size_t n = files->read_count + files->missing_count;
    char **out = calloc(n ? n : 1, sizeof(char *));
    *count = n;
    *oom = out == NULL;
    for (size_t i = 0; out && i < n; ++i) {
        const char *path =
            i < files->read_count ? files->read[i] : files->missing[i - files->read_count];
        int unwritable = 0;
        out[i] = skc_depfile_escape(path, &unwritable);
        if (unwritable) {
            skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_WRITE_FAILED, path,
                    "has a newline in its name, which a depfile cannot hold; left out of it");
        } else if (!out[i]) {
            *oom = 1;
        }
    }
    return out;
}

char *skc_depfile_text(const char *target, const skc_file_list *files, skc_logger *log)
{
    int unwritable = 0, oom = 0;
    char *head = skc_depfile_escape(target, &unwritable);
    if (!head) {
        skc_log(log, SKC_LEVEL_ERROR, unwritable ? SKC_MSG_WRITE_FAILED : SKC_MSG_OUT_OF_MEMORY,
                target,
                unwritable ? "has a newline in its name, which a depfile cannot hold"
                           : "out of memory");
        return NULL;
    }
    size_t n = 0;
    char **deps = escape_all(files, &n, log, &oom);
    text t = {0};
    put(&t, head);
    put(&t, ":");
    for (size_t i = 0; deps && i < n; ++i) {
        if (deps[i]) {
            put(&t, " \\\n ");
            put(&t, deps[i]);
        }
    }
    put(&t, "\n");
    for (size_t i = 0; deps && i < n; ++i) {
        if (deps[i]) {
            put(&t, deps[i]);
            put(&t, ":\n");
        }
    }
    for (size_t i = 0; deps && i < n; ++i) {
        free(deps[i]);
    }
    free(deps);
    free(head);
    if (oom || t.failed || files->failed) {
        free(t.data);
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, target, "out of memory");
        return NULL;
    }
    return t.data;
}

int skc_depfile_write(const char *path, const char *target, const skc_file_list *files,
                      skc_logger *log)
{
    char *body = skc_depfile_text(target, files, log);
    if (!body) {
        return -1;
    }
    const int rc = skc_file_write_atomic(path, body, strlen(body), log);
    free(body);
    return rc;
}
