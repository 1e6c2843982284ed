/* skr_pack_mesh.c - the MESH section's rules (formats/pack.md). */
#include "skr_pack_internal.h"

#include <math.h>
#include <string.h>

skr_result skr_load_meshes(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                           uint32_t material_count, uint32_t joint_count, skr_mesh *out)
{
    uint32_t i, v, c;

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_mesh m;
        skr_mesh *o = &out[i];
        const void *blob;

        memcpy(&m, p->data + at, sizeof m);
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

        SKR_CHECK(skr_blob(ctx, p, m.positions, (uint64_t)m.vertex_count * 12, at + 20, &blob));
        o->positions = (const float *)blob;
        SKR_CHECK(skr_blob(ctx, p, m.normals, (uint64_t)m.vertex_count * 12, at + 24, &blob));
        o->normals = (const float *)blob;
        SKR_CHECK(skr_blob(ctx, p, m.uvs, (uint64_t)m.vertex_count * 8, at + 28, &blob));
        o->uvs = (const float *)blob;
        SKR_CHECK(skr_blob(ctx, p, m.joints, (uint64_t)m.vertex_count * 8, at + 32, &blob));
        o->joints = (const uint16_t *)blob;
        SKR_CHECK(skr_blob(ctx, p, m.weights, (uint64_t)m.vertex_count * 16, at + 36, &blob));
        o->weights = (const float *)blob;
        SKR_CHECK(skr_blob(ctx, p, m.indices, (uint64_t)m.index_count * 4, at + 40, &blob));
        o->indices = (const uint32_t *)blob;

        SKR_REQUIRE(skr_finite_all(o->positions, (uint64_t)m.vertex_count * 3),
                    SKR_ERR_CORRUPT_SECTION, p, m.positions);
        SKR_REQUIRE(skr_finite_all(o->normals, (uint64_t)m.vertex_count * 3),
                    SKR_ERR_CORRUPT_SECTION, p, m.normals);
        SKR_REQUIRE(skr_finite_all(o->uvs, (uint64_t)m.vertex_count * 2), SKR_ERR_CORRUPT_SECTION,
                    p, m.uvs);
        for (v = 0; v < m.index_count; ++v)
            SKR_REQUIRE(o->indices[v] < m.vertex_count, SKR_ERR_OUT_OF_RANGE, p,
                        m.indices + 4 * (uint64_t)v);
        for (v = 0; v < m.vertex_count; ++v) {
            const float *w = o->weights + 4 * (size_t)v;
            double sum = 0.0;

            for (c = 0; c < SKP_MAX_INFLUENCES; ++c) {
                SKR_REQUIRE(o->joints[4 * (size_t)v + c] < joint_count, SKR_ERR_OUT_OF_RANGE, p,
                            m.joints + 8 * (uint64_t)v);
                SKR_REQUIRE(isfinite(w[c]) && w[c] >= 0.0f, SKR_ERR_CORRUPT_SECTION, p,
                            m.weights + 16 * (uint64_t)v);
                sum += w[c];
            }
            SKR_REQUIRE(fabs(sum - 1.0) <= SKR_UNIT_TOLERANCE, SKR_ERR_CORRUPT_SECTION, p,
                        m.weights + 16 * (uint64_t)v);
        }
        o->material = m.material;
        o->flags = m.flags;
        o->vertex_count = m.vertex_count;
        o->index_count = m.index_count;
        memcpy(o->bounds_min, m.bounds_min, sizeof o->bounds_min);
        memcpy(o->bounds_max, m.bounds_max, sizeof o->bounds_max);
    }
    return SKR_OK;
}
