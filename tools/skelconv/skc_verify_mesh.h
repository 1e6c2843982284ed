/*
 * skc_verify_mesh.h - --verify's mesh part: every mesh of a pack, as the
 * runtime decodes it, against a fresh import of the source model (the
 * importer and processing steps, as a bake runs them), vertex by vertex,
 * with skc_mesh_error.c's metric; docs/verify.md.
 *
 * The pack's vertices are merged and reordered (formats/pack.md, MESH), so
 * each source vertex is matched to the pack vertex that is closest in all
 * attributes among those within the position bound of its format; the
 * errors are those of the matches. A source vertex with no pack vertex
 * within that bound is "unmatched" and fails the check, as does any error
 * above the bound of its stream's format.
 */
#ifndef SKC_VERIFY_MESH_H
#define SKC_VERIFY_MESH_H

#include <stddef.h>
#include <stdio.h>

#include "skc_log.h"
#include "skc_mesh_error.h"
#include "skc_pipeline.h"
#include "skr.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_verify_mesh {
    size_t source_vertices; /* used by the source's triangles */
    size_t pack_vertices;
    size_t unmatched;     /* source vertices with no pack vertex within the bound */
    skc_mesh_error error; /* maxima over the matched ones */
    skc_mesh_error bound; /* the bounds of the pack's formats (0: exact) */
    int pass;
} skc_verify_mesh;

typedef struct skc_verify_meshes {
    skc_verify_mesh *meshes; /* one per pack mesh (malloc) */
    size_t count;
    int checked; /* 0 when the source's meshes do not line up with the pack's */
    int pass;
} skc_verify_meshes;

/* Compare pack's meshes with those of model. Returns 0 when the comparison
 * ran (see out->pass), -1 after an error was reported (the model does not
 * import, or memory ran out). */
int skc_verify_meshes_run(const skr_pack *pack, const char *model, const skc_import_desc *desc,
                          skc_verify_meshes *out, skc_logger *log);
void skc_verify_meshes_print(const skc_verify_meshes *m, FILE *out, int json);
void skc_verify_meshes_free(skc_verify_meshes *m);

#ifdef __cplusplus
}
#endif

#endif /* SKC_VERIFY_MESH_H */
