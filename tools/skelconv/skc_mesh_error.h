/*
 * skc_mesh_error.h - the mesh error metric: how far a decoded vertex is
 * from the converter's own. One piece of code for the bake's report
 * (skc_write.c measures every mesh it wrote, through the runtime) and for
 * --verify (skc_verify_mesh.c, against a fresh import of the source).
 */
#ifndef SKC_MESH_ERROR_H
#define SKC_MESH_ERROR_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Maxima over the vertex pairs added. */
typedef struct skc_mesh_error {
    size_t vertices; /* pairs added */
    double position; /* distance, model units */
    double normal;   /* angle between the normals, degrees */
    double uv;       /* largest difference of one component */
    double weight;   /* largest difference of one joint's total weight */
} skc_mesh_error;

/* One vertex of a mesh, as pointers into its float streams. */
typedef struct skc_mesh_vertex {
    const float *position;  /* 3 */
    const float *normal;    /* 3 */
    const float *uv;        /* 2, or NULL for a mesh without uvs */
    const uint16_t *joints; /* 4 */
    const float *weights;   /* 4 */
} skc_mesh_vertex;

/* The errors of b against a, folded into e. Weights are compared per joint
 * (the sum of a joint's weights among the four on each side), so the same
 * influences in another order cost nothing. */
void skc_mesh_error_add(skc_mesh_error *e, const skc_mesh_vertex *a, const skc_mesh_vertex *b);

/* e's maxima raised to those of other; vertices summed. */
void skc_mesh_error_merge(skc_mesh_error *e, const skc_mesh_error *other);

/* The angle between two normals in degrees (0 when either is zero). */
double skc_normal_angle(const float a[3], const float b[3]);

#ifdef __cplusplus
}
#endif

#endif /* SKC_MESH_ERROR_H */
