/* skr_mesh_decode.h - the mesh stream decoder (private to the runtime;
 * never installed): the meshoptimizer codecs and the quantised formats of
 * formats/pack.md, MESH. skr_pack_mesh.c checks a mesh's records and calls
 * these; skr_mesh_decode.c is the runtime's only user of meshoptimizer.
 *
 * Contract of every call, as meshoptimizer states its own:
 *   - the caller sizes the destination: exactly the bytes each comment
 *     names; nothing past them is written, nothing before the source or past
 *     its size is read, whatever the source holds;
 *   - the decoders are safe for untrusted input: they return SKR_OK or
 *     SKR_ERR_CORRUPT_SECTION and never crash; a decoded value may still
 *     break a rule of the format (an index out of range), which the caller
 *     checks afterwards;
 *   - sizes that come from a stream's format, never from the file
 *     (element sizes), are asserted;
 *   - source and destination do not overlap;
 *   - no state, no allocation: calls may run on any thread. */
#ifndef SKR_MESH_DECODE_H
#define SKR_MESH_DECODE_H

#include <stddef.h>
#include <stdint.h>

#include "skr.h"

/* SKP_CODEC_MESHOPT_VERTEX: count elements of element_size bytes (a
 * multiple of 4, at most 256) into dst (count * element_size bytes) from
 * the size bytes at src. CORRUPT_SECTION when the blob is not meshopt's
 * vertex encoding version 0, is short, or has bytes left over. */
skr_result skr_mesh_decode_vertices(void *dst, uint32_t count, uint32_t element_size,
                                    const uint8_t *src, size_t size);

/* SKP_CODEC_MESHOPT_INDEX: count indices (a multiple of 3) of index_size
 * bytes (2 or 4) into dst (count * index_size bytes). CORRUPT_SECTION when
 * the blob is not meshopt's index encoding version 0 or 1, is short, or has
 * bytes left over. The indices are not range-checked. */
skr_result skr_mesh_decode_indices(void *dst, uint32_t count, uint32_t index_size,
                                   const uint8_t *src, size_t size);

/* The dequantisers of the 2.0 formats into their 1.0 form; count elements
 * each, never failing (every stored value has a decoded one). */

/* UNORM16X4 -> f32[3]: min + (max - min) * (q / 65535) per axis. */
void skr_mesh_unpack_positions(float *dst, const uint16_t *src, uint32_t count, const float min[3],
                               const float max[3]);
/* OCT8 (4-byte elements) and OCT16 -> unit f32[3]. */
void skr_mesh_unpack_oct8(float *dst, const int8_t *src, uint32_t count);
void skr_mesh_unpack_oct16(float *dst, const int16_t *src, uint32_t count);
/* UNORM16X2 -> f32[2]: min + (max - min) * (q / 65535). */
void skr_mesh_unpack_uvs(float *dst, const uint16_t *src, uint32_t count, const float min[2],
                         const float max[2]);
/* U8X4 -> u16[4]. */
void skr_mesh_unpack_joints(uint16_t *dst, const uint8_t *src, uint32_t count);
/* UNORM8X4 -> f32[4]: q / 255. */
void skr_mesh_unpack_weights(float *dst, const uint8_t *src, uint32_t count);
/* U16 -> u32. */
void skr_mesh_unpack_indices(uint32_t *dst, const uint16_t *src, uint32_t count);

#endif /* SKR_MESH_DECODE_H */
