/* test_mesh_encode.c - the converter's mesh encoder: the quantisers
 * (skc_mesh_quant.c) keep the bounds formats/pack.md states, the encoder
 * (skc_mesh_encode.c) merges, reorders and codes a mesh consistently with
 * its remap, falls back to floats where quantising cannot work, and the
 * metric (skc_mesh_error.c) measures what it should. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_mesh_encode.h"
#include "skc_mesh_error.h"
#include "skc_mesh_quant.h"
#include "skr.h"
#include "test_check.h"

static void test_quantisers(void)
{
    /* Weights: exactly 255, each within 1 of w * 255. */
    int sums = 1, close = 1;
    for (int i = 0; i < 20000; ++i) {
        float w[4], s = 0.0f;
        for (int c = 0; c < 4; ++c) {
            w[c] = (i % 5 == c) ? 0.0f : tc_rand01();
            s += w[c];
        }
        for (int c = 0; c < 4; ++c)
            w[c] /= s;
        uint8_t q[4];
        skc_quant_weights(w, q);
        sums &= q[0] + q[1] + q[2] + q[3] == 255;
        for (int c = 0; c < 4; ++c)
            close &= fabs(q[c] - w[c] * 255.0) < 1.0 && (w[c] > 0.0f || q[c] == 0);
    }
    CHECK(sums, "quantised weights sum to exactly 255");
    CHECK(close, "each weight within 1/255, a zero weight stays zero");
    const float third[4] = {1.0f / 3, 1.0f / 3, 1.0f / 3, 0.0f};
    uint8_t q[4];
    skc_quant_weights(third, q);
    CHECK(q[0] == 85 && q[1] == 85 && q[2] == 85 && q[3] == 0, "thirds: 85 85 85 0");

    /* Octahedral: the spec's 0.75 degrees over many normals. */
    double worst = 0.0;
    int pads = 1;
    for (int i = 0; i < 200000; ++i) {
        float n[3], d[3];
        double l;
        do {
            for (int c = 0; c < 3; ++c)
                n[c] = 2.0f * tc_rand01() - 1.0f;
            l = sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
        } while (l < 0.1 || l > 1.0);
        int8_t o[4];
        skc_quant_oct8(n, o);
        skr_oct_decode(o[0] / 127.0f, o[1] / 127.0f, d);
        worst = fmax(worst, skc_normal_angle(n, d));
        pads &= o[2] == 0 && o[3] == 0;
    }
    CHECK(worst < 0.75, "OCT8 error below 0.75 deg (worst %.3f)", worst);
    CHECK(pads, "OCT8 padding bytes are zero");
    const float zero[3] = {0, 0, 0};
    int8_t o[4];
    skc_quant_oct8(zero, o);
    CHECK(o[0] == 0 && o[1] == 0, "a zero normal stores (0, 0)");

    /* Positions: within half a step of 65535 over the bounds. */
    const float min[3] = {-2.0f, 0.0f, 5.0f}, max[3] = {2.0f, 1.0f, 5.0f};
    int within = 1;
    for (int i = 0; i < 10000; ++i) {
        const float p[3] = {-2.0f + 4.0f * tc_rand01(), tc_rand01(), 5.0f};
        uint16_t u[4];
        skc_quant_position(p, min, max, u);
        for (int c = 0; c < 3; ++c) {
            const double back = min[c] + (max[c] - min[c]) * (u[c] / 65535.0);
            within &= fabs(back - p[c]) <= (max[c] - min[c]) / 131070.0 * 1.0001 + 1e-7;
        }
        within &= u[2] == 0 && u[3] == 0;
    }
    CHECK(within, "positions within half a step; a flat axis stores 0");
}

/* A grid of n x n quads with duplicated corner vertices (as seams give),
 * one unused vertex at the end. */
static skc_mesh make_grid(int n, float size)
{
    skc_mesh m;
    memset(&m, 0, sizeof m);
    m.name = "grid";
    m.vertex_count = (uint32_t)(n * n * 4 + 1);
    m.index_count = (uint32_t)(n * n * 6);
    m.positions = calloc(m.vertex_count * 3, sizeof(float));
    m.normals = calloc(m.vertex_count * 3, sizeof(float));
    m.uvs = calloc(m.vertex_count * 2, sizeof(float));
    m.joints = calloc(m.vertex_count * 4, sizeof(uint16_t));
    m.weights = calloc(m.vertex_count * 4, sizeof(float));
    m.indices = calloc(m.index_count, sizeof(uint32_t));
    uint32_t v = 0, i = 0;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const uint32_t base = v;
            for (int c = 0; c < 4; ++c, ++v) {
                const int cx = x + (c == 1 || c == 2), cy = y + (c >= 2);
                m.positions[3 * v] = size * cx / n;
                m.positions[3 * v + 1] = size * cy / n;
                m.normals[3 * v + 2] = 1.0f;
                m.uvs[2 * v] = (float)cx / n;
                m.uvs[2 * v + 1] = (float)cy / n;
                m.joints[4 * v] = (uint16_t)(cx % 3);
                m.weights[4 * v] = 1.0f;
            }
            const uint32_t tri[6] = {base, base + 1, base + 2, base, base + 2, base + 3};
            memcpy(m.indices + i, tri, sizeof tri);
            i += 6;
        }
    }
    m.normals[3 * v + 2] = 1.0f; /* the unused vertex */
    m.weights[4 * v] = 1.0f;
    return m;
}

static void free_grid(skc_mesh *m)
{
    free(m->positions);
    free(m->normals);
    free(m->uvs);
    free(m->joints);
    free(m->weights);
    free(m->indices);
}

static void test_encoder(void)
{
    skc_mesh m = make_grid(20, 2.0f);
    skc_mesh_encode_desc desc = {3, 0};
    skc_encoded_mesh e;
    CHECK(skc_mesh_encode(&m, &desc, &e) == 0, "encodes");
    /* 21 x 21 distinct corners; the unused vertex is gone. */
    CHECK(e.vertex_count == 21 * 21, "merged to %u vertices", e.vertex_count);
    CHECK(e.index_count == m.index_count, "indices kept");
    CHECK(e.remap[m.vertex_count - 1] == UINT32_MAX, "the unused vertex maps nowhere");
    int remap_ok = 1;
    for (uint32_t v = 0; v + 1 < m.vertex_count; ++v)
        remap_ok &= e.remap[v] < e.vertex_count;
    CHECK(remap_ok, "every used vertex has a place");
    CHECK(e.streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_UNORM16X4 &&
              e.streams[SKP_STREAM_NORMALS].format == SKP_FORMAT_OCT8 &&
              e.streams[SKP_STREAM_UVS].format == SKP_FORMAT_UNORM16X2 &&
              e.streams[SKP_STREAM_JOINTS].format == SKP_FORMAT_U8X4 &&
              e.streams[SKP_STREAM_WEIGHTS].format == SKP_FORMAT_UNORM8X4 &&
              e.streams[SKP_STREAM_INDICES].format == SKP_FORMAT_U16,
          "the 2.0 formats");
    CHECK(e.after.acmr <= e.before.acmr + 1e-9, "ACMR %.3f -> %.3f", e.before.acmr, e.after.acmr);
    CHECK(e.bounds_max[0] == 2.0f && e.bounds_min[0] == 0.0f && e.uv_max[1] == 1.0f,
          "bounds and uv range of the used vertices");
    uint64_t decoded = 0;
    for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
        const skc_encoded_stream *s = &e.streams[k];
        const size_t count = k == SKP_STREAM_INDICES ? e.index_count : e.vertex_count;
        static const size_t f10[SKP_STREAM_COUNT] = {12, 12, 8, 8, 16, 4};
        CHECK(s->codec == SKP_CODEC_NONE ? s->size == s->plain_size : s->size > 0, "stream %d size",
              k);
        decoded += (s->codec != SKP_CODEC_NONE ? (s->plain_size + 15) / 16 * 16 : 0) +
                   (count * f10[k] + 15) / 16 * 16;
    }
    CHECK(e.decoded_size == decoded, "decoded_size %llu as the spec counts it",
          (unsigned long long)e.decoded_size);
    skc_encoded_mesh_free(&e);

    /* More than 256 joints: U16X4. */
    desc.joint_count = 300;
    CHECK(skc_mesh_encode(&m, &desc, &e) == 0 &&
              e.streams[SKP_STREAM_JOINTS].format == SKP_FORMAT_U16X4,
          "300 joints: U16X4");
    skc_encoded_mesh_free(&e);

    /* Extreme ranges stay floats. */
    m.positions[0] = -3e38f;
    m.positions[3] = 3e38f;
    m.uvs[0] = -3e38f;
    m.uvs[2] = 3e38f;
    CHECK(skc_mesh_encode(&m, &desc, &e) == 0 &&
              e.streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_F32X3 &&
              e.streams[SKP_STREAM_UVS].format == SKP_FORMAT_F32X2,
          "an extent that overflows a float keeps float positions and uvs");
    skc_encoded_mesh_free(&e);
    free_grid(&m);

    /* A large mesh with fine detail: half a step beyond 1/100 of its median
     * edge keeps floats (a 2 km grid of 1 mm quads far apart). */
    m = make_grid(4, 0.004f);
    m.positions[3 * 5] = 2000.0f;
    desc.joint_count = 3;
    CHECK(skc_mesh_encode(&m, &desc, &e) == 0 &&
              e.streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_F32X3,
          "fine detail over a large extent keeps float positions");
    skc_encoded_mesh_free(&e);
    free_grid(&m);
}

static void test_metric(void)
{
    const float p0[3] = {0, 0, 0}, p1[3] = {3, 4, 0}, n0[3] = {0, 0, 1}, n1[3] = {0, 1, 1};
    const float uv0[2] = {0.5f, 0.5f}, uv1[2] = {0.5f, 0.25f};
    const uint16_t ja[4] = {1, 2, 0, 0}, jb[4] = {2, 1, 0, 0};
    const float wa[4] = {0.75f, 0.25f, 0, 0}, wb[4] = {0.25f, 0.75f, 0, 0};
    const float wc[4] = {0.5f, 0.5f, 0, 0};
    skc_mesh_error e;
    memset(&e, 0, sizeof e);
    const skc_mesh_vertex a = {p0, n0, uv0, ja, wa}, b = {p1, n1, uv1, jb, wb};
    skc_mesh_error_add(&e, &a, &b);
    CHECK(fabs(e.position - 5.0) < 1e-9 && fabs(e.normal - 45.0) < 1e-9 &&
              fabs(e.uv - 0.25) < 1e-9 && e.weight == 0.0,
          "distance 5, 45 degrees, uv 0.25, the same influences in another order cost nothing");
    const skc_mesh_vertex c = {p0, n0, uv0, ja, wc};
    skc_mesh_error_add(&e, &a, &c);
    CHECK(fabs(e.weight - 0.25) < 1e-9 && e.vertices == 2, "a weight moved by 0.25");
}

int main(void)
{
    test_quantisers();
    test_encoder();
    test_metric();
    return tc_summary("test_mesh_encode");
}
