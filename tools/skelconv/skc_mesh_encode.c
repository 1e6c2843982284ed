/*
 * skc_mesh_encode.c - a mesh's 2.0 streams; see skc_mesh_encode.h. The
 * converter's only user of meshoptimizer (Debian's libmeshoptimizer).
 *
 * Outline:
 *   1. bounds and uv range of the vertices the triangles use; quantise
 *      every stream in the source's vertex order (skc_mesh_quant.c);
 *   2. merge vertices whose quantised streams are identical
 *      (meshopt_generateVertexRemapMulti), which drops unused ones too;
 *   3. order triangles for a 16-entry vertex cache
 *      (meshopt_optimizeVertexCache), then against overdraw allowing 5%
 *      more cache misses (meshopt_optimizeOverdraw), then vertices by
 *      first use (meshopt_optimizeVertexFetchRemap);
 *   4. per stream, the plain elements or meshopt's codec, whichever zstd
 *      compresses smaller at a quick level (on the seed characters
 *      meshopt wins for indices, normals and uvs, plain for positions,
 *      joints and weights, where zstd finds the repeats itself).
 *
 * meshoptimizer's process-wide settings (meshopt_setAllocator,
 * meshopt_encode*Version) are never touched: its encoders write the
 * versions the format allows, which step 4 checks before using them.
 */
#include "skc_mesh_encode.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <meshoptimizer.h>
#include <zstd.h>

#include "skc_mesh_quant.h"

#define SKC_MESH_CACHE_SIZE 16
#define SKC_OVERDRAW_THRESHOLD 1.05f
#define SKC_MESH_DEFAULT_LEVEL 3

skc_mesh_cache skc_mesh_cache_of(const uint32_t *indices, size_t index_count, size_t vertex_count)
{
    skc_mesh_cache c = {0.0, 0.0};
    if (index_count == 0 || vertex_count == 0) {
        return c;
    }
    const struct meshopt_VertexCacheStatistics s =
        meshopt_analyzeVertexCache(indices, index_count, vertex_count, SKC_MESH_CACHE_SIZE, 0, 0);
    c.acmr = s.acmr;
    c.atvr = s.atvr;
    return c;
}

void skc_encoded_mesh_free(skc_encoded_mesh *m)
{
    if (!m) {
        return;
    }
    for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
        free(m->streams[k].data);
    }
    free(m->remap);
    memset(m, 0, sizeof(*m));
}

/* Bytes of one element of a format (formats/pack.md). */
static size_t element_size(uint8_t format)
{
    switch (format) {
    case SKP_FORMAT_F32X3:
        return 12;
    case SKP_FORMAT_F32X2:
    case SKP_FORMAT_U16X4:
    case SKP_FORMAT_UNORM16X4:
        return 8;
    case SKP_FORMAT_F32X4:
        return 16;
    case SKP_FORMAT_U16:
        return 2;
    default:
        return 4;
    }
}

/* zstd-compressed size of data, or SIZE_MAX when that fails. */
static size_t zsize(ZSTD_CCtx *z, void *scratch, size_t scratch_size, const void *data, size_t n,
                    int level)
{
    const size_t r = ZSTD_compressCCtx(z, scratch, scratch_size, data, n, level);
    return ZSTD_isError(r) ? SIZE_MAX : r;
}

typedef struct encoder {
    ZSTD_CCtx *zstd;
    int level;
    uint8_t *scratch; /* for zstd's output */
    size_t scratch_size;
} encoder;

/* Store plain (count elements) as s, with the meshopt codec when that
 * compresses smaller. Takes ownership of plain. -1 when out of memory. */
static int choose_codec(encoder *en, skc_encoded_stream *s, uint8_t format, uint8_t *plain,
                        size_t vertex_count, size_t count, const uint32_t *indices32)
{
    const size_t esize = element_size(format);
    const size_t bytes = count * esize;
    const int is_index = indices32 != NULL;
    const size_t bound = is_index ? meshopt_encodeIndexBufferBound(count, vertex_count)
                                  : meshopt_encodeVertexBufferBound(count, esize);
    uint8_t *coded = malloc(bound ? bound : 1);
    s->format = format;
    s->codec = SKP_CODEC_NONE;
    s->data = plain;
    s->size = bytes;
    s->plain_size = bytes;
    if (!coded) {
        return -1;
    }
    const size_t n = is_index ? meshopt_encodeIndexBuffer(coded, bound, indices32, count)
                              : meshopt_encodeVertexBuffer(coded, bound, plain, count, esize);
    /* Versions the format allows: vertex 0, index 0 or 1. */
    const int allowed =
        n > 0 && (is_index ? (coded[0] == 0xE0 || coded[0] == 0xE1) : coded[0] == 0xA0);
    if (allowed && zsize(en->zstd, en->scratch, en->scratch_size, coded, n, en->level) <
                       zsize(en->zstd, en->scratch, en->scratch_size, plain, bytes, en->level)) {
        free(plain);
        s->codec = is_index ? SKP_CODEC_MESHOPT_INDEX : SKP_CODEC_MESHOPT_VERTEX;
        s->data = coded;
        s->size = n;
        return 0;
    }
    free(coded);
    return 0;
}

/* The stream of each source vertex, in the final order: dst[remap[v]] =
 * src[v] for the vertices kept. */
static uint8_t *remapped(const void *src, size_t vertex_count, size_t size, size_t unique,
                         const unsigned int *remap)
{
    uint8_t *dst = malloc(unique * size > 0 ? unique * size : 1);
    if (dst) {
        meshopt_remapVertexBuffer(dst, src, vertex_count, size, remap);
    }
    return dst;
}

/* 1 when min + (max - min) * t stays finite in float for t in [0, 1]. */
static int range_ok(const float *min, const float *max, int n)
{
    for (int c = 0; c < n; ++c) {
        const float e = max[c] - min[c];
        if (!isfinite(e) || fabsf(min[c]) > 1e37f || fabsf(max[c]) > 1e37f) {
            return 0;
        }
    }
    return 1;
}

static uint64_t round16(uint64_t v)
{
    return (v + 15u) & ~(uint64_t)15u;
}

/* The 1.0 element size of stream k. */
static const size_t size_1_0[SKP_STREAM_COUNT] = {12, 12, 8, 8, 16, 4};

int skc_mesh_encode(const skc_mesh *mesh, const skc_mesh_encode_desc *desc, skc_encoded_mesh *out)
{
    const size_t V = mesh->vertex_count, I = mesh->index_count;
    const int level = desc && desc->zstd_level ? desc->zstd_level : SKC_MESH_DEFAULT_LEVEL;
    const int joints8 = desc && desc->joint_count >= 1 && desc->joint_count <= 256;
    int rc = -1;
    memset(out, 0, sizeof(*out));

    uint8_t *used = calloc(V ? V : 1, 1);
    uint8_t *q[SKP_STREAM_INDICES] = {NULL};
    uint8_t *r[SKP_STREAM_INDICES] = {NULL};
    unsigned int *remap1 = malloc((V ? V : 1) * sizeof(unsigned int));
    unsigned int *remap2 = NULL;
    unsigned int *idx = malloc((I ? I : 1) * sizeof(unsigned int));
    unsigned int *idx2 = malloc((I ? I : 1) * sizeof(unsigned int));
    float *fpos = NULL;
    encoder en = {ZSTD_createCCtx(), level, NULL, 0};
    if (!used || !remap1 || !idx || !idx2 || !en.zstd) {
        goto done;
    }

    /* 1. Ranges of the used vertices, and the quantised streams. */
    for (size_t i = 0; i < I; ++i) {
        used[mesh->indices[i]] = 1;
    }
    int first = 1;
    for (size_t v = 0; v < V; ++v) {
        if (!used[v]) {
            continue;
        }
        for (int c = 0; c < 3; ++c) {
            const float p = mesh->positions[3 * v + c];
            out->bounds_min[c] = first || p < out->bounds_min[c] ? p : out->bounds_min[c];
            out->bounds_max[c] = first || p > out->bounds_max[c] ? p : out->bounds_max[c];
        }
        for (int c = 0; c < 2 && mesh->uvs; ++c) {
            const float u = mesh->uvs[2 * v + c];
            out->uv_min[c] = first || u < out->uv_min[c] ? u : out->uv_min[c];
            out->uv_max[c] = first || u > out->uv_max[c] ? u : out->uv_max[c];
        }
        first = 0;
    }
    int need_floats = skc_quant_positions_need_floats(mesh->positions, mesh->indices, I,
                                                      out->bounds_min, out->bounds_max);
    if (need_floats < 0) {
        goto done;
    }
    /* Ranges whose extent (as the reader computes it, in floats) is not a
     * finite number cannot be quantised: those streams stay floats. */
    need_floats |= !range_ok(out->bounds_min, out->bounds_max, 3);
    const int uv_floats = mesh->uvs && !range_ok(out->uv_min, out->uv_max, 2);
    if (uv_floats || !mesh->uvs) {
        memset(out->uv_min, 0, sizeof(out->uv_min));
        memset(out->uv_max, 0, sizeof(out->uv_max));
    }
    const uint8_t formats[SKP_STREAM_COUNT] = {need_floats ? SKP_FORMAT_F32X3
                                                           : SKP_FORMAT_UNORM16X4,
                                               SKP_FORMAT_OCT8,
                                               uv_floats ? SKP_FORMAT_F32X2 : SKP_FORMAT_UNORM16X2,
                                               joints8 ? SKP_FORMAT_U8X4 : SKP_FORMAT_U16X4,
                                               SKP_FORMAT_UNORM8X4,
                                               SKP_FORMAT_U16};
    for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
        q[k] = calloc(V ? V : 1, element_size(formats[k]));
        if (!q[k]) {
            goto done;
        }
    }
    for (size_t v = 0; v < V; ++v) {
        if (need_floats) {
            memcpy(q[0] + 12 * v, mesh->positions + 3 * v, 12);
        } else {
            skc_quant_position(mesh->positions + 3 * v, out->bounds_min, out->bounds_max,
                               (uint16_t *)(void *)(q[0] + 8 * v));
        }
        skc_quant_oct8(mesh->normals + 3 * v, (int8_t *)(q[1] + 4 * v));
        if (uv_floats) {
            memcpy(q[2] + 8 * v, mesh->uvs + 2 * v, 8);
        } else if (mesh->uvs) {
            skc_quant_uv(mesh->uvs + 2 * v, out->uv_min, out->uv_max,
                         (uint16_t *)(void *)(q[2] + 4 * v));
        }
        for (int c = 0; c < 4; ++c) {
            if (joints8) {
                q[3][4 * v + c] = (uint8_t)mesh->joints[4 * v + c];
            } else {
                memcpy(q[3] + 8 * v + 2 * c, &mesh->joints[4 * v + c], 2);
            }
        }
        skc_quant_weights(mesh->weights + 4 * v, q[4] + 4 * v);
    }

    /* 2. One vertex per distinct quantised vertex. */
    struct meshopt_Stream streams[SKP_STREAM_INDICES];
    for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
        streams[k].data = q[k];
        streams[k].size = element_size(formats[k]);
        streams[k].stride = element_size(formats[k]);
    }
    const size_t unique =
        meshopt_generateVertexRemapMulti(remap1, mesh->indices, I, V, streams, SKP_STREAM_INDICES);
    meshopt_remapIndexBuffer(idx, mesh->indices, I, remap1);
    fpos = (float *)(void *)remapped(mesh->positions, V, 12, unique, remap1);
    if (!fpos) {
        goto done;
    }

    /* 3. Triangle order, then vertex order. */
    meshopt_optimizeVertexCache(idx2, idx, I, unique);
    meshopt_optimizeOverdraw(idx, idx2, I, fpos, unique, 12, SKC_OVERDRAW_THRESHOLD);
    remap2 = malloc((unique ? unique : 1) * sizeof(unsigned int));
    if (!remap2) {
        goto done;
    }
    const size_t final_count = meshopt_optimizeVertexFetchRemap(remap2, idx, I, unique);
    meshopt_remapIndexBuffer(idx, idx, I, remap2);
    for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
        uint8_t *once = remapped(q[k], V, element_size(formats[k]), unique, remap1);
        if (!once) {
            goto done;
        }
        r[k] = remapped(once, unique, element_size(formats[k]), final_count, remap2);
        free(once);
        if (!r[k]) {
            goto done;
        }
    }
    out->remap = malloc((V ? V : 1) * sizeof(uint32_t));
    if (!out->remap) {
        goto done;
    }
    for (size_t v = 0; v < V; ++v) {
        out->remap[v] = remap1[v] == ~0u ? UINT32_MAX : remap2[remap1[v]];
    }
    out->vertex_count = (uint32_t)final_count;
    out->index_count = (uint32_t)I;
    out->before = skc_mesh_cache_of(mesh->indices, I, V);
    out->after = skc_mesh_cache_of(idx, I, final_count);

    /* 4. Codecs. */
    en.scratch_size = ZSTD_compressBound(final_count * 16 > I * 4 ? final_count * 16 : I * 4);
    en.scratch = malloc(en.scratch_size);
    if (!en.scratch) {
        goto done;
    }
    for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
        uint8_t *plain = r[k];
        r[k] = NULL;
        if (choose_codec(&en, &out->streams[k], formats[k], plain, final_count, final_count,
                         NULL) != 0) {
            goto done;
        }
    }
    const int u16 = final_count <= 65536u;
    uint8_t *plain_idx = malloc((I ? I : 1) * (u16 ? 2 : 4));
    if (!plain_idx) {
        goto done;
    }
    for (size_t i = 0; i < I; ++i) {
        if (u16) {
            const uint16_t x = (uint16_t)idx[i];
            memcpy(plain_idx + 2 * i, &x, 2);
        } else {
            memcpy(plain_idx + 4 * i, &idx[i], 4);
        }
    }
    if (choose_codec(&en, &out->streams[SKP_STREAM_INDICES], u16 ? SKP_FORMAT_U16 : SKP_FORMAT_U32,
                     plain_idx, final_count, I, idx) != 0) {
        goto done;
    }

    for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
        const skc_encoded_stream *s = &out->streams[k];
        const size_t count = k == SKP_STREAM_INDICES ? I : final_count;
        const int is_1_0 = s->format == SKP_FORMAT_F32X3 || s->format == SKP_FORMAT_F32X2 ||
                           s->format == SKP_FORMAT_U16X4 || s->format == SKP_FORMAT_U32;
        if (s->codec != SKP_CODEC_NONE) {
            out->decoded_size += round16(s->plain_size);
        }
        if (!is_1_0) {
            out->decoded_size += round16((uint64_t)count * size_1_0[k]);
        }
    }
    rc = 0;

done:
    free(used);
    for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
        free(q[k]);
        free(r[k]);
    }
    free(remap1);
    free(remap2);
    free(idx);
    free(idx2);
    free(fpos);
    free(en.scratch);
    ZSTD_freeCCtx(en.zstd);
    if (rc != 0) {
        skc_encoded_mesh_free(out);
    }
    return rc;
}
