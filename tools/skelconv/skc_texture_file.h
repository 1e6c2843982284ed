/*
 * skc_texture_file.h - where a texture path, as a model file writes it,
 * points on disk, and reading the file (tools/skelconv/README.md,
 * "Materials and textures"). No assimp here: the importer asks, these
 * functions look at the file system.
 */
#ifndef SKC_TEXTURE_FILE_H
#define SKC_TEXTURE_FILE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_texture_search {
    char *found;      /* the file found, or NULL */
    char *normalized; /* the path as written, with '/' for '\\' */
    int windows_path; /* a Windows absolute or UNC path: only its base name was tried */
    /* The paths looked for, spelled as written, in the order tried (the
     * path itself, then its base name next to the model): a file created
     * at one of them before found would be found instead, so a build
     * system re-bakes when one appears. */
    char *tried[2];
    size_t tried_count;
} skc_texture_search;

/* Look for written (a texture path from a model file) as the README says:
 * a POSIX absolute path as is, a relative one from model_dir with each
 * component matched ignoring case, then its base name in model_dir ignoring
 * case; a Windows path only by its base name. Fills out (free it with
 * skc_texture_search_free) and returns 0, found or not; -1 when out of
 * memory (out is then empty). */
int skc_texture_find(const char *model_dir, const char *written, skc_texture_search *out);
void skc_texture_search_free(skc_texture_search *s);

/* The part of p after its last '/'. */
const char *skc_texture_base_name(const char *p);
/* a equals b ignoring ASCII case. */
int skc_texture_name_ieq(const char *a, const char *b);

#ifdef __cplusplus
}
#endif

#endif /* SKC_TEXTURE_FILE_H */
