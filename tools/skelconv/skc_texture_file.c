/*
 * skc_texture_file.c - texture paths as model files write them, found on
 * disk ignoring letter case, and read with a size limit.
 */
/* realpath (XSI), opendir: POSIX.1-2008 with the X/Open extensions. */
#define _XOPEN_SOURCE 700

#include "skc_texture_file.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "skc_model.h"

static char *path_join(const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name);
    char *s = malloc(a + b + 2);
    if (!s) {
        return NULL;
    }
    memcpy(s, dir, a);
    s[a] = '/';
    memcpy(s + a + 1, name, b + 1);
    return s;
}

static int is_regular_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int skc_texture_name_ieq(const char *a, const char *b)
{
    for (; *a && *b; ++a, ++b) {
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) {
            return 0;
        }
    }
    return *a == *b;
}

/* The entry of dir whose name equals name ignoring case, joined to dir.
 * An exact match wins; among case-insensitive ones the smallest name in
 * strcmp order wins, so the result does not depend on readdir's order. */
static char *find_entry_ci(const char *dir, const char *name, int want_dir)
{
    char *exact = path_join(dir, name);
    struct stat st;
    if (exact && stat(exact, &st) == 0 && (want_dir ? S_ISDIR(st.st_mode) : S_ISREG(st.st_mode))) {
        return exact;
    }
    free(exact);
    DIR *d = opendir(dir);
    if (!d) {
        return NULL;
    }
    char *best = NULL;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!skc_texture_name_ieq(e->d_name, name) || (best && strcmp(e->d_name, best) >= 0)) {
            continue;
        }
        char *full = path_join(dir, e->d_name);
        if (full && stat(full, &st) == 0 &&
            (want_dir ? S_ISDIR(st.st_mode) : S_ISREG(st.st_mode))) {
            free(best);
            best = skc_strdup(e->d_name);
        }
        free(full);
    }
    closedir(d);
    if (!best) {
        return NULL;
    }
    char *full = path_join(dir, best);
    free(best);
    return full;
}

/* Walk rel (already '/'-separated) from dir one component at a time,
 * matching each ignoring case. */
static char *resolve_relative_ci(const char *dir, const char *rel)
{
    char *copy = skc_strdup(rel);
    char *cur = skc_strdup(dir);
    if (!copy || !cur) {
        free(copy);
        free(cur);
        return NULL;
    }
    char *save = copy;
    for (;;) {
        char *slash = strchr(save, '/');
        if (slash) {
            *slash = '\0';
        }
        char *next = NULL;
        if (save[0] == '\0' || strcmp(save, ".") == 0) {
            next = skc_strdup(cur);
        } else if (strcmp(save, "..") == 0) {
            next = path_join(cur, "..");
        } else {
            next = find_entry_ci(cur, save, slash != NULL);
        }
        free(cur);
        cur = next;
        if (!cur || !slash) {
            break;
        }
        save = slash + 1;
    }
    free(copy);
    if (cur && !is_regular_file(cur)) {
        free(cur);
        cur = NULL;
    }
    return cur;
}

const char *skc_texture_base_name(const char *p)
{
    const char *slash = strrchr(p, '/');
    return slash ? slash + 1 : p;
}

int skc_texture_find(const char *model_dir, const char *written, skc_texture_search *out)
{
    memset(out, 0, sizeof(*out));
    char *norm = skc_strdup(written);
    if (!norm) {
        return -1;
    }
    for (char *p = norm; *p; ++p) {
        if (*p == '\\') {
            *p = '/';
        }
    }
    out->normalized = norm;
    /* Windows absolute paths ("C:/Users/...") and UNC paths cannot be
     * followed here; only their base name is tried. */
    out->windows_path =
        (isalpha((unsigned char)norm[0]) && norm[1] == ':') || (norm[0] == '/' && norm[1] == '/');
    if (!out->windows_path) {
        out->tried[out->tried_count] =
            norm[0] == '/' ? skc_strdup(norm) : path_join(model_dir, norm);
        if (!out->tried[out->tried_count]) {
            skc_texture_search_free(out);
            return -1;
        }
        out->tried_count++;
        if (norm[0] == '/') {
            if (is_regular_file(norm)) {
                out->found = skc_strdup(norm);
            }
        } else {
            out->found = resolve_relative_ci(model_dir, norm);
        }
    }
    char *by_name = path_join(model_dir, skc_texture_base_name(norm));
    if (!by_name) {
        skc_texture_search_free(out);
        return -1;
    }
    if (out->tried_count && strcmp(out->tried[0], by_name) == 0) {
        free(by_name);
    } else {
        out->tried[out->tried_count++] = by_name;
    }
    if (!out->found) {
        out->found = find_entry_ci(model_dir, skc_texture_base_name(norm), 0);
    }
    return 0;
}

void skc_texture_search_free(skc_texture_search *s)
{
    free(s->found);
    free(s->normalized);
    for (size_t i = 0; i < s->tried_count; ++i) {
        free(s->tried[i]);
    }
    memset(s, 0, sizeof(*s));
}
