/* skr_mesh_decode.c - the mesh stream decoder; see skr_mesh_decode.h.
 *
 * The meshopt codecs are decoded by Debian's libmeshoptimizer, whose
 * decoders are documented as safe for untrusted input and allocate
 * nothing; this file adds the version check the format pins (pack.md:
 * vertex encoding 0, index encoding 0 or 1) and maps their errors to
 * SKR_ERR_CORRUPT_SECTION. */
#include "skr_mesh_decode.h"

#include <assert.h>
#include <math.h>

#include <meshoptimizer.h>

skr_result skr_mesh_decode_vertices(void *dst, uint32_t count, uint32_t element_size,
                                    const uint8_t *src, size_t size)
{
    assert(element_size > 0 && element_size <= 256 && element_size % 4 == 0);
    if (size < 1 || src[0] != 0xA0)
        return SKR_ERR_CORRUPT_SECTION;
    return meshopt_decodeVertexBuffer(dst, count, element_size, src, size) == 0
               ? SKR_OK
               : SKR_ERR_CORRUPT_SECTION;
}

skr_result skr_mesh_decode_indices(void *dst, uint32_t count, uint32_t index_size,
                                   const uint8_t *src, size_t size)
{
    assert(count % 3 == 0 && (index_size == 2 || index_size == 4));
    if (size < 1 || (src[0] != 0xE0 && src[0] != 0xE1))
        return SKR_ERR_CORRUPT_SECTION;
    return meshopt_decodeIndexBuffer(dst, count, index_size, src, size) == 0
               ? SKR_OK
               : SKR_ERR_CORRUPT_SECTION;
}

void skr_mesh_unpack_positions(float *dst, const uint16_t *src, uint32_t count, const float min[3],
                               const float max[3])
{
    const float e[3] = {max[0] - min[0], max[1] - min[1], max[2] - min[2]};
    uint32_t v;
    int c;

    for (v = 0; v < count; ++v) {
        for (c = 0; c < 3; ++c)
            dst[3 * (size_t)v + c] = min[c] + e[c] * ((float)src[4 * (size_t)v + c] / 65535.0f);
    }
}

void skr_oct_decode(float x, float y, float out[3])
{
    float n[3], len;

    n[0] = x;
    n[1] = y;
    n[2] = 1.0f - fabsf(x) - fabsf(y);
    if (n[2] < 0.0f) {
        n[0] = (1.0f - fabsf(y)) * (x >= 0.0f ? 1.0f : -1.0f);
        n[1] = (1.0f - fabsf(x)) * (y >= 0.0f ? 1.0f : -1.0f);
    }
    /* |x| + |y| + |z| = 1 on the octahedron, so the length is >= 1/sqrt(3). */
    len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    out[0] = n[0] / len;
    out[1] = n[1] / len;
    out[2] = n[2] / len;
}

static float skr_snorm(int q, float max)
{
    const float v = (float)q / max;
    return v < -1.0f ? -1.0f : v;
}

void skr_mesh_unpack_oct8(float *dst, const int8_t *src, uint32_t count)
{
    uint32_t v;

    for (v = 0; v < count; ++v)
        skr_oct_decode(skr_snorm(src[4 * (size_t)v], 127.0f),
                       skr_snorm(src[4 * (size_t)v + 1], 127.0f), dst + 3 * (size_t)v);
}

void skr_mesh_unpack_oct16(float *dst, const int16_t *src, uint32_t count)
{
    uint32_t v;

    for (v = 0; v < count; ++v)
        skr_oct_decode(skr_snorm(src[2 * (size_t)v], 32767.0f),
                       skr_snorm(src[2 * (size_t)v + 1], 32767.0f), dst + 3 * (size_t)v);
}

void skr_mesh_unpack_uvs(float *dst, const uint16_t *src, uint32_t count, const float min[2],
                         const float max[2])
{
    const float e[2] = {max[0] - min[0], max[1] - min[1]};
    uint32_t v;

    for (v = 0; v < count; ++v) {
        dst[2 * (size_t)v] = min[0] + e[0] * ((float)src[2 * (size_t)v] / 65535.0f);
        dst[2 * (size_t)v + 1] = min[1] + e[1] * ((float)src[2 * (size_t)v + 1] / 65535.0f);
    }
}

void skr_mesh_unpack_joints(uint16_t *dst, const uint8_t *src, uint32_t count)
{
    size_t i;

    for (i = 0; i < 4 * (size_t)count; ++i)
        dst[i] = src[i];
}

void skr_mesh_unpack_weights(float *dst, const uint8_t *src, uint32_t count)
{
    size_t i;

    for (i = 0; i < 4 * (size_t)count; ++i)
        dst[i] = (float)src[i] / 255.0f;
}

void skr_mesh_unpack_indices(uint32_t *dst, const uint16_t *src, uint32_t count)
{
    uint32_t i;

    for (i = 0; i < count; ++i)
        dst[i] = src[i];
}
