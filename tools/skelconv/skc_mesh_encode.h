/*
 * skc_mesh_encode.h - a mesh's 2.0 streams (formats/pack.md, MESH):
 * quantised (skc_mesh_quant.c), vertices identical after quantisation
 * merged, triangles ordered for the vertex cache and against overdraw,
 * vertices in the order of first use, and each stream stored with the codec
 * whose zstd-compressed result is smaller. skc_mesh_encode.c is the only
 * converter file that includes meshoptimizer.h.
 */
#ifndef SKC_MESH_ENCODE_H
#define SKC_MESH_ENCODE_H

#include <stddef.h>
#include <stdint.h>

#include "skc_model.h"
#include "skelpack.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Vertex cache figures of a triangle list (meshoptimizer's FIFO model of
 * 16 entries): ACMR, vertices transformed per triangle (0.5 .. 3), and
 * ATVR, per vertex (1 .. 6). */
typedef struct skc_mesh_cache {
    double acmr;
    double atvr;
} skc_mesh_cache;

skc_mesh_cache skc_mesh_cache_of(const uint32_t *indices, size_t index_count, size_t vertex_count);

typedef struct skc_encoded_stream {
    uint8_t format; /* enum skp_stream_format */
    uint8_t codec;  /* enum skp_stream_codec */
    uint8_t *data;  /* the blob, size bytes (malloc) */
    size_t size;
    size_t plain_size; /* bytes without the codec: count * element size */
} skc_encoded_stream;

typedef struct skc_encoded_mesh {
    uint32_t vertex_count; /* after merging and dropping unused vertices */
    uint32_t index_count;
    float bounds_min[3], bounds_max[3]; /* of the vertices the triangles use */
    float uv_min[2], uv_max[2];         /* 0 without uvs */
    skc_encoded_stream streams[SKP_STREAM_COUNT];
    /* Source vertex -> encoded vertex (the source's vertex_count entries;
     * UINT32_MAX for a vertex no triangle uses). */
    uint32_t *remap;
    skc_mesh_cache before; /* the source's triangle order */
    skc_mesh_cache after;
    /* Bytes the reader decodes this mesh into beyond the payload (the
     * mesh's share of the section's decoded_size). */
    uint64_t decoded_size;
} skc_encoded_mesh;

/* Zero is default:
 *   joint_count 0 -> U16X4 joints (as for more than 256 joints)
 *   zstd_level 0  -> 3: the level at which the codec choice compares the
 *                    two forms (the section is compressed afterwards at
 *                    the writer's own level) */
typedef struct skc_mesh_encode_desc {
    uint32_t joint_count; /* of the skeleton: U8X4 joints when 1 .. 256 */
    int zstd_level;
} skc_mesh_encode_desc;

/* Encode mesh (processed: 4 joints and weights per vertex, validated).
 * Returns 0, or -1 when out of memory (out is then zeroed). */
int skc_mesh_encode(const skc_mesh *mesh, const skc_mesh_encode_desc *desc, skc_encoded_mesh *out);
void skc_encoded_mesh_free(skc_encoded_mesh *m);

#ifdef __cplusplus
}
#endif

#endif /* SKC_MESH_ENCODE_H */
