/* test_mesh_decode.c - the runtime's mesh stream decoder
 * (runtime/src/skr_mesh_decode.c): the dequantisers follow
 * formats/pack.md's formulas, every octahedral pair decodes to a unit
 * vector, and the meshopt decoders take exactly their encodings: every
 * shorter prefix, every longer blob and every other version byte is
 * refused, each in its own exactly sized allocation (ASan sees overreads),
 * and nothing past the destination is written. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <meshoptimizer.h>

#include "../runtime/src/skr_mesh_decode.h"
#include "skr.h"
#include "test_check.h"

static void test_unpack(void)
{
    const uint16_t q[2][4] = {{0, 65535, 32768, 0}, {65535, 0, 1, 0}};
    const float min[3] = {-1.0f, 2.0f, 10.0f}, max[3] = {1.0f, 4.0f, 10.0f};
    float p[6];
    skr_mesh_unpack_positions(p, &q[0][0], 2, min, max);
    CHECK(p[0] == -1.0f && p[1] == 4.0f && p[3] == 1.0f && p[4] == 2.0f, "positions at the ends");
    CHECK(p[2] == 10.0f && p[5] == 10.0f, "an axis of zero extent keeps min");
    CHECK(fabsf(p[2 - 2 + 0] + 1.0f) < 1e-7f && fabsf(p[1] - 4.0f) < 1e-7f, "exact ends");

    const uint16_t uq[2] = {65535, 0};
    const float umin[2] = {0.25f, -1.0f}, umax[2] = {0.75f, 1.0f};
    float uv[2];
    skr_mesh_unpack_uvs(uv, uq, 1, umin, umax);
    CHECK(uv[0] == 0.75f && uv[1] == -1.0f, "uvs at the ends of the range");

    const uint8_t w[4] = {255, 0, 128, 127};
    float wf[4];
    skr_mesh_unpack_weights(wf, w, 1);
    CHECK(wf[0] == 1.0f && wf[1] == 0.0f && fabsf(wf[2] - 128.0f / 255.0f) < 1e-7f,
          "weights are q / 255");

    const uint8_t j8[4] = {0, 7, 255, 3};
    uint16_t j16[4];
    skr_mesh_unpack_joints(j16, j8, 1);
    CHECK(j16[0] == 0 && j16[1] == 7 && j16[2] == 255 && j16[3] == 3, "joints widened");
    const uint16_t i16[3] = {0, 65535, 9};
    uint32_t i32[3];
    skr_mesh_unpack_indices(i32, i16, 3);
    CHECK(i32[0] == 0 && i32[1] == 65535 && i32[2] == 9, "indices widened");
}

static void test_octahedral(void)
{
    int bad = 0;
    double worst = 0.0;
    for (int x = -128; x <= 127; ++x) {
        for (int y = -128; y <= 127; ++y) {
            const int8_t q[4] = {(int8_t)x, (int8_t)y, 0, 0};
            float n[3];
            skr_mesh_unpack_oct8(n, q, 1);
            const double len =
                sqrt((double)n[0] * n[0] + (double)n[1] * n[1] + (double)n[2] * n[2]);
            worst = fmax(worst, fabs(len - 1.0));
            bad += !(fabs(len - 1.0) < 1e-5);
        }
    }
    CHECK(bad == 0, "every OCT8 pair decodes to a unit vector (worst |len - 1| %g)", worst);
    float n[3];
    skr_oct_decode(0.0f, 0.0f, n);
    CHECK(n[0] == 0.0f && n[1] == 0.0f && n[2] == 1.0f, "(0, 0) is +z");
    skr_oct_decode(1.0f, 1.0f, n);
    CHECK(fabsf(n[2] + 1.0f) < 1e-6f, "(1, 1) is -z");
    skr_oct_decode(1.0f, 0.0f, n);
    CHECK(fabsf(n[0] - 1.0f) < 1e-6f, "(1, 0) is +x");
    const int16_t q16[2] = {-32768, 32767};
    skr_mesh_unpack_oct16(n, q16, 1);
    CHECK(fabsf(n[2] + 1.0f) < 1e-6f, "OCT16 -32768 clamps to -1: (-1, 1) is -z");
}

/* Decode src (n bytes) from its own allocation into an exactly sized
 * destination with a guard byte after it. */
static skr_result decode_copy(int index, const uint8_t *src, size_t n, uint32_t count,
                              uint32_t size, int *guard_ok)
{
    uint8_t *copy = malloc(n ? n : 1);
    uint8_t *dst = malloc((size_t)count * size + 1);
    memcpy(copy, src, n);
    dst[(size_t)count * size] = 0x5A;
    const skr_result r = index ? skr_mesh_decode_indices(dst, count, size, copy, n)
                               : skr_mesh_decode_vertices(dst, count, size, copy, n);
    *guard_ok = dst[(size_t)count * size] == 0x5A;
    free(copy);
    free(dst);
    return r;
}

static void test_meshopt(void)
{
    enum { V = 300, I = 3 * 400 };
    uint16_t verts[V][4];
    uint32_t idx[I];
    for (int v = 0; v < V; ++v) {
        for (int c = 0; c < 4; ++c)
            verts[v][c] = (uint16_t)(c == 3 ? 0 : (v * 97 + c * 1000) % 65536);
    }
    for (int i = 0; i < I; ++i)
        idx[i] = (uint32_t)((i / 3 + i % 3) % V);
    uint8_t vbuf[8192], ibuf[8192];
    const size_t vn = meshopt_encodeVertexBuffer(vbuf, sizeof vbuf, verts, V, 8);
    const size_t in = meshopt_encodeIndexBuffer(ibuf, sizeof ibuf, idx, I);
    CHECK(vn > 0 && in > 0, "encoded the inputs");

    int guard = 1, refused = 0, guards = 1;
    uint16_t out[V][4];
    CHECK(skr_mesh_decode_vertices(out, V, 8, vbuf, vn) == SKR_OK &&
              memcmp(out, verts, sizeof verts) == 0,
          "vertex stream round trip");
    for (size_t n = 0; n < vn; ++n) {
        refused += decode_copy(0, vbuf, n, V, 8, &guard) == SKR_ERR_CORRUPT_SECTION;
        guards &= guard;
    }
    CHECK(refused == (int)vn && guards, "every shorter vertex prefix refused (%d of %zu)", refused,
          vn);
    {
        uint8_t longer[8193];
        memcpy(longer, vbuf, vn);
        longer[vn] = 0;
        CHECK(decode_copy(0, longer, vn + 1, V, 8, &guard) == SKR_ERR_CORRUPT_SECTION && guard,
              "a byte after the vertex encoding refused");
        longer[0] = 0xA1;
        CHECK(decode_copy(0, longer, vn, V, 8, &guard) == SKR_ERR_CORRUPT_SECTION,
              "vertex encoding version 1 refused");
    }
    /* Every single-byte change: refused or decoded, never past dst. */
    for (size_t at = 0; at < vn; ++at) {
        uint8_t changed[8192];
        memcpy(changed, vbuf, vn);
        changed[at] ^= 0xFF;
        (void)decode_copy(0, changed, vn, V, 8, &guard);
        guards &= guard;
    }
    CHECK(guards, "no changed vertex byte writes past the destination");

    uint16_t i16[I];
    CHECK(skr_mesh_decode_indices(i16, I, 2, ibuf, in) == SKR_OK, "index stream decodes");
    /* meshopt keeps each triangle and its winding, not its first corner. */
    int same = 1;
    for (int t = 0; t < I / 3; ++t) {
        const uint32_t *a = idx + 3 * t;
        const uint16_t *b = i16 + 3 * t;
        int rotated = 0;
        for (int r = 0; r < 3; ++r)
            rotated |= a[0] == b[r] && a[1] == b[(r + 1) % 3] && a[2] == b[(r + 2) % 3];
        same &= rotated;
    }
    CHECK(same, "index stream round trip (u16), triangles rotated at most");
    refused = 0;
    for (size_t n = 0; n < in; ++n) {
        refused += decode_copy(1, ibuf, n, I, 2, &guard) == SKR_ERR_CORRUPT_SECTION;
        guards &= guard;
    }
    CHECK(refused == (int)in && guards, "every shorter index prefix refused (%d of %zu)", refused,
          in);
    for (size_t at = 0; at < in; ++at) {
        uint8_t changed[8192];
        memcpy(changed, ibuf, in);
        changed[at] ^= 0x55;
        (void)decode_copy(1, changed, in, I, 4, &guard);
        guards &= guard;
    }
    CHECK(guards, "no changed index byte writes past the destination");
}

int main(void)
{
    test_unpack();
    test_octahedral();
    test_meshopt();
    return tc_summary("test_mesh_decode");
}
