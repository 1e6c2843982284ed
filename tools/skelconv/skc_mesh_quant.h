/*
 * skc_mesh_quant.h - the quantisers of the 2.0 mesh stream formats
 * (formats/pack.md, MESH): what skc_mesh_encode.c stores, each the inverse
 * of the runtime's decoder to within the bound the spec states. No
 * meshoptimizer here; tests drive these directly.
 */
#ifndef SKC_MESH_QUANT_H
#define SKC_MESH_QUANT_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* UNORM16X4: each axis of p rounded to the nearest of 65536 steps from min
 * to max (an axis with max == min stores 0); the fourth u16 is 0. */
void skc_quant_position(const float p[3], const float min[3], const float max[3], uint16_t out[4]);

/* UNORM16X2 for a uv, as positions. */
void skc_quant_uv(const float uv[2], const float min[2], const float max[2], uint16_t out[2]);

/* OCT8: the octahedral snorm8 pair (and two zero bytes) whose decoded
 * normal is closest in angle to n (unit length or not; a zero n stores
 * (0, 0), which decodes to +z). Of the four grid points around the exact
 * projection, the best one is kept. */
void skc_quant_oct8(const float n[3], int8_t out[4]);

/* UNORM8X4: the weights times 255, rounded so that the four sum to exactly
 * 255: each is rounded down and the spare units go to the largest
 * remainders (the first of equal ones), so each differs from w * 255 by
 * less than 1. w holds four weights >= 0 summing to 1 within 1e-3. */
void skc_quant_weights(const float w[4], uint8_t out[4]);

/* 1 when a mesh's positions need F32X3: half a step of UNORM16X4 on its
 * largest axis, (max - min) / 131070, is more than 1/100 of the median
 * length of its triangles' edges (zero-length edges left out; a mesh
 * without any keeps 16 bits). indices: index_count entries, each <
 * the number of positions. Returns -1 when out of memory. */
int skc_quant_positions_need_floats(const float *positions, const uint32_t *indices,
                                    size_t index_count, const float min[3], const float max[3]);

#ifdef __cplusplus
}
#endif

#endif /* SKC_MESH_QUANT_H */
