/*
 * skc_file_list.h - the files a bake reads, and those it looked for and did not
 * find, for build systems (skelconv --depfile, skc_bake_result).
 *
 * Paths are kept absolute (an existing file's real path; a missing one
 * joined to the working directory, or its existing directory's real path),
 * each once, in the order first seen.
 */
#ifndef SKC_FILE_LIST_H
#define SKC_FILE_LIST_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_file_list {
    char **read; /* files opened and read */
    size_t read_count;
    char **missing; /* files looked for that did not exist */
    size_t missing_count;
    int failed; /* out of memory while adding: the list is incomplete */
} skc_file_list;

/* Add path (as opened, relative to the working directory or absolute):
 * to read when found is 1, to missing when 0. list may be NULL (nothing
 * happens). A path already in the list is not added again; a path found
 * after it was missing moves to read. Out of memory sets list->failed. */
void skc_file_list_add(skc_file_list *list, const char *path, int found);
void skc_file_list_free(skc_file_list *list);

/* path as an absolute path (malloc), as skc_file_list_add keeps it; NULL
 * when out of memory. */
char *skc_file_absolute(const char *path);

#ifdef __cplusplus
}
#endif

#endif /* SKC_FILE_LIST_H */
