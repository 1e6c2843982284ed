/* skr_pack_mesh.c - the MESH section's rules (formats/pack.md): records,
 * stream descriptors, and the values every stream must hold. Decoding
 * (meshopt codecs, dequantisation) is skr_mesh_decode.c's.
 *
 * Each stream ends up in two forms (skr_mesh): as stored, after any codec
 * (skr_stream, for a renderer), and in its 1.0 format (the float arrays).
 * What the stored form does not provide directly is written to the decoded
 * area that the section entry's decoded_size sized, in the order the spec
 * counts it; every write is checked against what is left of that area
 * before it is made, and the area must be used exactly. */
#include "skr_pack_internal.h"

#include <math.h>
#include <string.h>

#include "skr_mesh_decode.h"

typedef struct skr_format_info {
    uint8_t size;       /* bytes per element */
    uint8_t scalar;     /* enum skr_scalar */
    uint8_t components; /* that carry data */
    uint8_t normalized;
    uint8_t kind;   /* the one enum skp_stream_kind it may be used for, or 0xFF for two */
    uint8_t is_1_0; /* a 1.0 format */
    uint8_t octahedral;
} skr_format_info;

#define SKR_KIND_PN 0xFF /* positions or normals */

static const skr_format_info skr_formats[SKP_FORMAT_COUNT] = {
    {0, 0, 0, 0, 0, 0, 0},
    {12, SKR_SCALAR_F32, 3, 0, SKR_KIND_PN, 1, 0},         /* F32X3 */
    {8, SKR_SCALAR_F32, 2, 0, SKP_STREAM_UVS, 1, 0},       /* F32X2 */
    {8, SKR_SCALAR_U16, 4, 0, SKP_STREAM_JOINTS, 1, 0},    /* U16X4 */
    {16, SKR_SCALAR_F32, 4, 0, SKP_STREAM_WEIGHTS, 1, 0},  /* F32X4 */
    {4, SKR_SCALAR_U32, 1, 0, SKP_STREAM_INDICES, 1, 0},   /* U32 */
    {8, SKR_SCALAR_U16, 3, 1, SKP_STREAM_POSITIONS, 0, 0}, /* UNORM16X4 */
    {4, SKR_SCALAR_S8, 2, 1, SKP_STREAM_NORMALS, 0, 1},    /* OCT8 */
    {4, SKR_SCALAR_S16, 2, 1, SKP_STREAM_NORMALS, 0, 1},   /* OCT16 */
    {4, SKR_SCALAR_U16, 2, 1, SKP_STREAM_UVS, 0, 0},       /* UNORM16X2 */
    {4, SKR_SCALAR_U8, 4, 0, SKP_STREAM_JOINTS, 0, 0},     /* U8X4 */
    {4, SKR_SCALAR_U8, 4, 1, SKP_STREAM_WEIGHTS, 0, 0},    /* UNORM8X4 */
    {2, SKR_SCALAR_U16, 1, 0, SKP_STREAM_INDICES, 0, 0},   /* U16 */
};

/* The 1.0 format of each stream kind. */
static const uint8_t skr_format_1_0[SKP_STREAM_COUNT] = {SKP_FORMAT_F32X3, SKP_FORMAT_F32X3,
                                                         SKP_FORMAT_F32X2, SKP_FORMAT_U16X4,
                                                         SKP_FORMAT_F32X4, SKP_FORMAT_U32};

static int skr_format_allowed(uint32_t kind, uint32_t format)
{
    if (format == SKP_FORMAT_INVALID || format >= SKP_FORMAT_COUNT)
        return 0;
    if (skr_formats[format].kind == SKR_KIND_PN)
        return kind == SKP_STREAM_POSITIONS || kind == SKP_STREAM_NORMALS;
    return skr_formats[format].kind == kind;
}

static int skr_codec_allowed(uint32_t kind, uint32_t codec)
{
    if (codec == SKP_CODEC_NONE)
        return 1;
    if (kind == SKP_STREAM_INDICES)
        return codec == SKP_CODEC_MESHOPT_INDEX;
    return codec == SKP_CODEC_MESHOPT_VERTEX;
}

static uint64_t skr_round16(uint64_t v)
{
    return (v + (SKP_ALIGN - 1)) & ~(uint64_t)(SKP_ALIGN - 1);
}

/* The decoded area: base, size and what is used. */
typedef struct skr_area {
    uint8_t *base;
    uint64_t size, used;
} skr_area;

/* bytes of the area, or NULL when fewer than that are left. */
static void *skr_area_take(skr_area *a, uint64_t bytes)
{
    const uint64_t need = skr_round16(bytes);
    void *at;

    if (need > a->size - a->used)
        return NULL;
    at = a->base + a->used;
    a->used += need;
    return at;
}

/* The rules of a stored stream's values; at is the blob's payload offset
 * for the report. */
static skr_result skr_check_values(const skr_ctx *ctx, const skr_payload *p, uint32_t format,
                                   const void *data, uint32_t count, uint32_t joint_count,
                                   uint32_t vertex_count, uint64_t at)
{
    const uint64_t n = count;
    uint64_t i;

    switch (format) {
    case SKP_FORMAT_F32X3:
    case SKP_FORMAT_F32X2:
        SKR_REQUIRE(skr_finite_all((const float *)data, n * (format == SKP_FORMAT_F32X3 ? 3 : 2)),
                    SKR_ERR_CORRUPT_SECTION, p, at);
        break;
    case SKP_FORMAT_UNORM16X4: {
        const uint16_t *q = (const uint16_t *)data;
        for (i = 0; i < n; ++i)
            SKR_REQUIRE(q[4 * i + 3] == 0, SKR_ERR_CORRUPT_SECTION, p, at + 8 * i);
        break;
    }
    case SKP_FORMAT_OCT8: {
        const uint8_t *q = (const uint8_t *)data;
        for (i = 0; i < n; ++i)
            SKR_REQUIRE(q[4 * i + 2] == 0 && q[4 * i + 3] == 0, SKR_ERR_CORRUPT_SECTION, p,
                        at + 4 * i);
        break;
    }
    case SKP_FORMAT_U16X4: {
        const uint16_t *j = (const uint16_t *)data;
        for (i = 0; i < 4 * n; ++i)
            SKR_REQUIRE(j[i] < joint_count, SKR_ERR_OUT_OF_RANGE, p, at + 8 * (i / 4));
        break;
    }
    case SKP_FORMAT_U8X4: {
        const uint8_t *j = (const uint8_t *)data;
        for (i = 0; i < 4 * n; ++i)
            SKR_REQUIRE(j[i] < joint_count, SKR_ERR_OUT_OF_RANGE, p, at + 4 * (i / 4));
        break;
    }
    case SKP_FORMAT_F32X4: {
        const float *w = (const float *)data;
        for (i = 0; i < n; ++i) {
            double sum = 0.0;
            int c;
            for (c = 0; c < 4; ++c) {
                SKR_REQUIRE(isfinite(w[4 * i + c]) && w[4 * i + c] >= 0.0f, SKR_ERR_CORRUPT_SECTION,
                            p, at + 16 * i);
                sum += w[4 * i + c];
            }
            SKR_REQUIRE(fabs(sum - 1.0) <= SKR_UNIT_TOLERANCE, SKR_ERR_CORRUPT_SECTION, p,
                        at + 16 * i);
        }
        break;
    }
    case SKP_FORMAT_UNORM8X4: {
        const uint8_t *w = (const uint8_t *)data;
        for (i = 0; i < n; ++i)
            SKR_REQUIRE((unsigned)w[4 * i] + w[4 * i + 1] + w[4 * i + 2] + w[4 * i + 3] == 255u,
                        SKR_ERR_CORRUPT_SECTION, p, at + 4 * i);
        break;
    }
    case SKP_FORMAT_U32: {
        const uint32_t *x = (const uint32_t *)data;
        for (i = 0; i < n; ++i)
            SKR_REQUIRE(x[i] < vertex_count, SKR_ERR_OUT_OF_RANGE, p, at + 4 * i);
        break;
    }
    case SKP_FORMAT_U16: {
        const uint16_t *x = (const uint16_t *)data;
        for (i = 0; i < n; ++i)
            SKR_REQUIRE(x[i] < vertex_count, SKR_ERR_OUT_OF_RANGE, p, at + 2 * i);
        break;
    }
    default: /* OCT16, UNORM16X2: every value is valid */
        break;
    }
    return SKR_OK;
}

/* The 1.0 form of a stored 2.0 stream, into dst. */
static void skr_unpack(uint32_t format, void *dst, const void *src, uint32_t count,
                       const skp_mesh *m)
{
    switch (format) {
    case SKP_FORMAT_UNORM16X4:
        skr_mesh_unpack_positions((float *)dst, (const uint16_t *)src, count, m->bounds_min,
                                  m->bounds_max);
        break;
    case SKP_FORMAT_OCT8:
        skr_mesh_unpack_oct8((float *)dst, (const int8_t *)src, count);
        break;
    case SKP_FORMAT_OCT16:
        skr_mesh_unpack_oct16((float *)dst, (const int16_t *)src, count);
        break;
    case SKP_FORMAT_UNORM16X2:
        skr_mesh_unpack_uvs((float *)dst, (const uint16_t *)src, count, m->uv_min, m->uv_max);
        break;
    case SKP_FORMAT_U8X4:
        skr_mesh_unpack_joints((uint16_t *)dst, (const uint8_t *)src, count);
        break;
    case SKP_FORMAT_UNORM8X4:
        skr_mesh_unpack_weights((float *)dst, (const uint8_t *)src, count);
        break;
    default: /* SKP_FORMAT_U16: the only other non-1.0 format */
        skr_mesh_unpack_indices((uint32_t *)dst, (const uint16_t *)src, count);
        break;
    }
}

static void skr_describe(skr_stream *s, const skp_mesh *m, const skp_stream *st, const void *data,
                         uint32_t count)
{
    const skr_format_info *f = &skr_formats[st->format];
    int c;

    memset(s, 0, sizeof *s);
    s->data = data;
    s->count = count;
    s->stride = f->size;
    s->format = st->format;
    s->scalar = f->scalar;
    s->components = f->components;
    s->normalized = f->normalized;
    s->octahedral = f->octahedral;
    s->codec = st->codec;
    s->stored_size = st->size;
    for (c = 0; c < 4; ++c)
        s->scale[c] = 1.0f;
    if (st->format == SKP_FORMAT_UNORM16X4) {
        for (c = 0; c < 3; ++c) {
            s->offset[c] = m->bounds_min[c];
            s->scale[c] = m->bounds_max[c] - m->bounds_min[c];
        }
    } else if (st->format == SKP_FORMAT_UNORM16X2) {
        for (c = 0; c < 2; ++c) {
            s->offset[c] = m->uv_min[c];
            s->scale[c] = m->uv_max[c] - m->uv_min[c];
        }
    }
}

skr_result skr_load_meshes(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                           uint32_t material_count, uint32_t joint_count, uint8_t *decoded,
                           uint64_t decoded_size, skr_mesh *out)
{
    const int v2 = ctx->file_major >= 2;
    skr_area area = {decoded, decoded_size, 0};
    uint32_t i, c, k;

    if (v2 && p->count > 0)
        SKR_REQUIRE(p->record_size >= sizeof(skp_mesh), SKR_ERR_CORRUPT_SECTION, p, 4);
    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_mesh m;
        skr_mesh *o = &out[i];
        const void *floats[SKP_STREAM_COUNT];
        uint32_t blob[SKP_STREAM_COUNT];

        memset(&m, 0, sizeof m);
        memcpy(&m, p->data + at, v2 ? sizeof m : SKP_MESH_RECORD_SIZE_1);
        SKR_CHECK(skr_string(ctx, strs, p, m.name, at, &o->name));
        SKR_REQUIRE(m.material == SKP_NONE || m.material < material_count, SKR_ERR_OUT_OF_RANGE, p,
                    at + 4);
        SKR_REQUIRE(m.vertex_count >= 1, SKR_ERR_CORRUPT_SECTION, p, at + 8);
        SKR_REQUIRE(m.vertex_count <= SKP_MAX_VERTICES, SKR_ERR_LIMIT_EXCEEDED, p, at + 8);
        SKR_REQUIRE(m.index_count >= 3 && m.index_count % 3 == 0, SKR_ERR_CORRUPT_SECTION, p,
                    at + 12);
        SKR_REQUIRE(m.index_count <= SKP_MAX_INDICES, SKR_ERR_LIMIT_EXCEEDED, p, at + 12);
        SKR_REQUIRE((m.flags & ~(uint32_t)SKP_MESH_HAS_UVS) == 0, SKR_ERR_CORRUPT_SECTION, p,
                    at + 16);
        SKR_REQUIRE(m.reserved == 0, SKR_ERR_CORRUPT_SECTION, p, at + 44);
        SKR_REQUIRE(skr_finite_all(m.bounds_min, 3) && skr_finite_all(m.bounds_max, 3),
                    SKR_ERR_CORRUPT_SECTION, p, at + 48);
        for (c = 0; c < 3; ++c)
            SKR_REQUIRE(m.bounds_min[c] <= m.bounds_max[c], SKR_ERR_CORRUPT_SECTION, p, at + 48);
        if (v2) {
            SKR_REQUIRE(skr_finite_all(m.uv_min, 2) && skr_finite_all(m.uv_max, 2) &&
                            m.uv_min[0] <= m.uv_max[0] && m.uv_min[1] <= m.uv_max[1],
                        SKR_ERR_CORRUPT_SECTION, p, at + 120);
        }

        blob[SKP_STREAM_POSITIONS] = m.positions;
        blob[SKP_STREAM_NORMALS] = m.normals;
        blob[SKP_STREAM_UVS] = m.uvs;
        blob[SKP_STREAM_JOINTS] = m.joints;
        blob[SKP_STREAM_WEIGHTS] = m.weights;
        blob[SKP_STREAM_INDICES] = m.indices;
        for (k = 0; k < SKP_STREAM_COUNT; ++k) {
            skp_stream *st = &m.streams[k];
            const uint64_t st_at = at + SKP_MESH_RECORD_SIZE_1 + 8 * (uint64_t)k;
            const uint64_t blob_at = at + 20 + 4 * (uint64_t)k;
            const uint32_t count = k == SKP_STREAM_INDICES ? m.index_count : m.vertex_count;
            uint64_t bytes;
            const void *stored;

            if (!v2) {
                st->format = skr_format_1_0[k];
                st->codec = SKP_CODEC_NONE;
                st->size = count * skr_formats[st->format].size; /* < 2^31: counts are limited */
            }
            SKR_REQUIRE(skr_format_allowed(k, st->format), SKR_ERR_CORRUPT_SECTION, p, st_at);
            SKR_REQUIRE(skr_codec_allowed(k, st->codec), SKR_ERR_CORRUPT_SECTION, p, st_at + 1);
            SKR_REQUIRE(st->reserved == 0, SKR_ERR_CORRUPT_SECTION, p, st_at + 2);
            SKR_REQUIRE(st->format != SKP_FORMAT_U16 || m.vertex_count <= 65536u,
                        SKR_ERR_CORRUPT_SECTION, p, st_at);
            bytes = (uint64_t)count * skr_formats[st->format].size;
            /* Uncoded, the elements must lie in the payload (OUT_OF_RANGE)
             * and the stated size must be theirs. */
            SKR_CHECK(skr_blob(ctx, p, blob[k], st->codec == SKP_CODEC_NONE ? bytes : st->size,
                               blob_at, &stored));
            SKR_REQUIRE(st->codec != SKP_CODEC_NONE || st->size == bytes, SKR_ERR_CORRUPT_SECTION,
                        p, st_at + 4);
            if (st->codec != SKP_CODEC_NONE) {
                void *dst = skr_area_take(&area, bytes);
                skr_result r;

                SKR_REQUIRE(dst != NULL, SKR_ERR_CORRUPT_SECTION, p, 0);
                if (k == SKP_STREAM_INDICES)
                    r = skr_mesh_decode_indices(dst, count, skr_formats[st->format].size,
                                                (const uint8_t *)stored, st->size);
                else
                    r = skr_mesh_decode_vertices(dst, count, skr_formats[st->format].size,
                                                 (const uint8_t *)stored, st->size);
                SKR_REQUIRE(r == SKR_OK, r, p, blob[k]);
                stored = dst;
            }
            SKR_CHECK(skr_check_values(ctx, p, st->format, stored, count, joint_count,
                                       m.vertex_count, blob[k]));
            floats[k] = stored;
            if (!skr_formats[st->format].is_1_0) {
                const uint32_t format_1_0 = skr_format_1_0[k];
                void *dst = skr_area_take(&area, (uint64_t)count * skr_formats[format_1_0].size);

                SKR_REQUIRE(dst != NULL, SKR_ERR_CORRUPT_SECTION, p, 0);
                skr_unpack(st->format, dst, stored, count, &m);
                /* Extreme bounds or ranges could round a decoded value to
                 * infinity; the float form is finite, as in 1.0. */
                if (k == SKP_STREAM_POSITIONS || k == SKP_STREAM_UVS)
                    SKR_REQUIRE(skr_finite_all((const float *)dst,
                                               (uint64_t)count * (k == SKP_STREAM_UVS ? 2 : 3)),
                                SKR_ERR_CORRUPT_SECTION, p, at + (k == SKP_STREAM_UVS ? 120 : 48));
                floats[k] = dst;
            }
            skr_describe(&o->streams[k], &m, st, stored, count);
        }
        o->positions = (const float *)floats[SKP_STREAM_POSITIONS];
        o->normals = (const float *)floats[SKP_STREAM_NORMALS];
        o->uvs = (const float *)floats[SKP_STREAM_UVS];
        o->joints = (const uint16_t *)floats[SKP_STREAM_JOINTS];
        o->weights = (const float *)floats[SKP_STREAM_WEIGHTS];
        o->indices = (const uint32_t *)floats[SKP_STREAM_INDICES];
        o->material = m.material;
        o->flags = m.flags;
        o->vertex_count = m.vertex_count;
        o->index_count = m.index_count;
        memcpy(o->bounds_min, m.bounds_min, sizeof o->bounds_min);
        memcpy(o->bounds_max, m.bounds_max, sizeof o->bounds_max);
    }
    SKR_REQUIRE(area.used == area.size, SKR_ERR_CORRUPT_SECTION, p, 0);
    return SKR_OK;
}
