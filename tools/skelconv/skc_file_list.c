/*
 * skc_file_list.c - the files a bake reads (skc_file_list.h).
 */
/* realpath (XSI), getcwd: POSIX.1-2008 with the X/Open extensions. */
#define _XOPEN_SOURCE 700

#include "skc_file_list.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "skc_model.h"

static char *join(const char *a, const char *b)
{
    const size_t la = strlen(a), lb = strlen(b);
    char *s = malloc(la + lb + 2);
    if (s) {
        memcpy(s, a, la);
        s[la] = '/';
        memcpy(s + la + 1, b, lb + 1);
        if (la == 1 && a[0] == '/') {
            memmove(s + 1, s + 2, lb + 1);
        }
    }
    return s;
}

char *skc_file_absolute(const char *path)
{
    char *real = realpath(path, NULL);
    if (real) {
        return real;
    }
    /* Missing: its directory's real path, when that exists, and its name. */
    char *copy = skc_strdup(path);
    if (!copy) {
        return NULL;
    }
    char *slash = strrchr(copy, '/');
    const char *name = slash ? slash + 1 : copy;
    const char *dir = ".";
    if (slash) {
        *slash = '\0';
        dir = slash == copy ? "/" : copy;
    }
    char *dir_real = realpath(dir, NULL);
    char *out = NULL;
    if (dir_real) {
        out = join(dir_real, name);
        free(dir_real);
    } else if (path[0] == '/') {
        out = skc_strdup(path);
    } else {
        char cwd[PATH_MAX];
        out = getcwd(cwd, sizeof(cwd)) ? join(cwd, path) : skc_strdup(path);
    }
    free(copy);
    return out;
}

static int find(char *const *list, size_t count, const char *path)
{
    for (size_t i = 0; i < count; ++i) {
        if (strcmp(list[i], path) == 0) {
            return (int)i;
        }
    }
    return -1;
}

static int append(char ***list, size_t *count, char *path)
{
    char **grown = realloc(*list, (*count + 1) * sizeof(char *));
    if (!grown) {
        return -1;
    }
    *list = grown;
    (*list)[(*count)++] = path;
    return 0;
}

void skc_file_list_add(skc_file_list *list, const char *path, int found)
{
    if (!list || !path || !path[0]) {
        return;
    }
    char *abs = skc_file_absolute(path);
    if (!abs) {
        list->failed = 1;
        return;
    }
    if (find(list->read, list->read_count, abs) >= 0) {
        free(abs);
        return;
    }
    const int was_missing = find(list->missing, list->missing_count, abs);
    if (was_missing >= 0 && !found) {
        free(abs);
        return;
    }
    if (was_missing >= 0) {
        free(list->missing[was_missing]);
        memmove(&list->missing[was_missing], &list->missing[was_missing + 1],
                (list->missing_count - (size_t)was_missing - 1) * sizeof(char *));
        list->missing_count--;
    }
    if (found ? append(&list->read, &list->read_count, abs)
              : append(&list->missing, &list->missing_count, abs)) {
        free(abs);
        list->failed = 1;
    }
}

void skc_file_list_free(skc_file_list *list)
{
    if (!list) {
        return;
    }
    for (size_t i = 0; i < list->read_count; ++i) {
        free(list->read[i]);
    }
    for (size_t i = 0; i < list->missing_count; ++i) {
        free(list->missing[i]);
    }
    free(list->read);
    free(list->missing);
    memset(list, 0, sizeof(*list));
}
