/* skr_pack_internal.h - what the pack reader's files share (private to
 * the runtime; never installed).
 *
 * skr_pack.c scans the table and builds the block; the section loaders
 * (skr_pack_mesh.c, skr_pack_clip.c and the small ones in skr_pack.c) check
 * one decoded payload each through the helpers of skr_payload.c; skr_zstd.c
 * is the only file that calls zstd, skr_mesh_decode.c (skr_mesh_decode.h)
 * the only one that calls meshoptimizer. */
#ifndef SKR_PACK_INTERNAL_H
#define SKR_PACK_INTERNAL_H

#include "skr.h"

/* Tolerances of the format (formats/pack.md). */
#define SKR_UNIT_TOLERANCE 1e-3 /* quaternion length, weight sum */
#define SKR_DURATION_TOLERANCE 1e-4

/* ---- failure reports ---------------------------------------------------- */

typedef struct skr_ctx {
    skr_load_report *report;
    uint16_t file_major, file_minor;
} skr_ctx;

/* The file is version 2.minor or later: it may use what that minor
 * version defined (formats/pack.md, "Compatibility rules"). */
static inline int skr_file_at_least_2(const skr_ctx *ctx, uint16_t minor)
{
    return ctx->file_major > 2 || (ctx->file_major == 2 && ctx->file_minor >= minor);
}

/* Fill the report (when there is one) and return result. */
skr_result skr_fail(const skr_ctx *ctx, skr_result result, uint32_t tag, uint64_t offset);

/* ---- one decoded payload ------------------------------------------------ */

typedef struct skr_payload {
    const uint8_t *data; /* NULL when the section is absent */
    uint64_t size;
    uint32_t tag;
    uint64_t file_offset; /* of the stored bytes */
    int raw;              /* payload offsets map to file offsets */
    uint32_t count, record_size, aux_count, aux_record_size;
    uint64_t records_end;
} skr_payload;

/* A failure at payload offset at: reported as a file offset in a raw
 * section, as the section's offset in a compressed one. */
skr_result skr_payload_fail(const skr_ctx *ctx, skr_result result, const skr_payload *p,
                            uint64_t at);
/* Payload offsets of record i and auxiliary record i. */
uint64_t skr_record_at(const skr_payload *p, uint32_t i);
uint64_t skr_aux_record_at(const skr_payload *p, uint32_t i);
/* Locates a blob of bytes at payload offset offset; field_at is where the
 * reference was read, for the report. */
skr_result skr_blob(const skr_ctx *ctx, const skr_payload *p, uint32_t offset, uint64_t bytes,
                    uint64_t field_at, const void **out);
/* A string reference of p into the string table strs. */
skr_result skr_string(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                      uint32_t ref, uint64_t field_at, const char **out);
int skr_finite_all(const float *v, uint64_t n);
int skr_unit_quat(const float q[4]);

/* The little-endian number in p[0 .. bytes), bytes <= 8. */
static inline uint64_t skr_le(const uint8_t *p, uint32_t bytes)
{
    uint64_t v = 0;
    uint32_t i;

    for (i = 0; i < bytes; ++i)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

#define SKR_CHECK(expr)                                                                            \
    do {                                                                                           \
        const skr_result r_ = (expr);                                                              \
        if (r_ != SKR_OK)                                                                          \
            return r_;                                                                             \
    } while (0)

/* In a loader: with ctx in scope, fail at payload offset at unless cond. */
#define SKR_REQUIRE(cond, code, p, at)                                                             \
    do {                                                                                           \
        if (!(cond))                                                                               \
            return skr_payload_fail(ctx, (code), (p), (at));                                       \
    } while (0)

/* ---- section loaders ---------------------------------------------------- */

/* MESH (skr_pack_mesh.c): records into out[p->count]; the streams that
 * need decoding go to decoded (decoded_size bytes, 16-aligned, the section
 * entry's decoded_size), which they must fill exactly. */
skr_result skr_load_meshes(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                           uint32_t material_count, uint32_t joint_count, uint8_t *decoded,
                           uint64_t decoded_size, skr_mesh *out);
/* CLIP (skr_pack_clip.c): clip records into out[p->count] and
 * streams[p->count], track records into tracks[p->aux_count] and
 * track_data[p->aux_count] (skr_clip_internal.h). */
skr_result skr_load_clips(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *section,
                          uint32_t joint_count, skr_clip *out, skr_track *tracks,
                          skr_track_data *track_data, skr_clip_stream *streams);

/* ---- zstd (skr_zstd.c) -------------------------------------------------- */

/* 1 when stored holds exactly one zstd frame whose header (if it states a
 * size) agrees with raw_size and whose blocks can produce raw_size bytes;
 * checked before anything is allocated. */
int skr_zstd_frame_ok(const uint8_t *stored, uint64_t stored_size, uint64_t raw_size);

/* One decoding context for all of a pack's sections, made on first use. */
typedef struct skr_zstd_decoder {
    void *dctx;
} skr_zstd_decoder;

/* Decode src into exactly raw_size bytes at dst: SKR_OK, SKR_ERR_DECOMPRESS
 * or SKR_ERR_OUT_OF_MEMORY (the context could not be made). */
skr_result skr_zstd_decode(skr_zstd_decoder *d, void *dst, uint64_t raw_size, const void *src,
                           uint64_t stored_size);
void skr_zstd_decoder_free(skr_zstd_decoder *d);

#endif /* SKR_PACK_INTERNAL_H */
