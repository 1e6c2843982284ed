/* skr_clip_internal.h - the private side of skr_track and skr_clip: how a
 * loaded clip's tracks are stored, shared by the CLIP loader
 * (skr_pack_clip.c), the decoder (skr_clip_decode.c), sampling
 * (skr_sample.c) and root motion (skr_root_motion.c). Never installed.
 *
 * Float tracks (encodings 1 and 2) point at their values in the payload.
 * Quantized tracks (encoding 3) keep their lattice and where their indices
 * sit in a key row; the clip's stream keeps the layout numbers the loader
 * checked, so sampling reads nothing outside the stream. */
#ifndef SKR_CLIP_INTERNAL_H
#define SKR_CLIP_INTERNAL_H

#include "skr_pack_internal.h"

struct skr_track_data {
    const float *floats; /* encodings 1, 2: 1 or frame_count values of 3 or 4 */
    float step;          /* encoding 3: value = (base + n) * step */
    int32_t base[4];
    uint32_t key_bits; /* b: indices are 0 .. 2^b - 1 */
    uint32_t flags;    /* enum skp_track_flags */
    uint32_t comps;    /* indices per sample: 3, or 4 (SKP_TRACK_FOUR_COMPONENTS) */
    uint32_t shifts;   /* 2.1: component c's residual width shift (SKP_TRACK_SHIFT) */
    /* The same, one per lane; 31 for a fourth lane the track lacks, so that
     * its width is 0. */
    int32_t lane_shift[4];
    /* 2.1: component c's key width shift (SKP_TRACK_SHIFT of key_shifts);
     * the bits of its indices, b_c = max(0, key_bits - shift), one per lane
     * (0 for a fourth lane the track lacks); the largest index of each,
     * 2^b_c - 1; and the bits of the track's indices in a key row. */
    uint32_t key_shifts;
    uint32_t key_lane_bits[4];
    int32_t key_top[4];
    uint32_t key_row_bits;
    /* Bits of one node's (or key's) residuals, all components, at each
     * header width w: the sum over c of max(0, w - shift c). */
    uint8_t node_bits[SKP_MAX_RESIDUAL_BITS + 1];
    uint32_t key_offset; /* bit of the track's first index within a key row */
    /* 2.2, clip flag bit 2: the closing width v (0: the last key in full),
     * the bit of the track's first field within the last key row; per
     * lane, 0 for a component with key bits and 31 for one without (or one
     * the track lacks), and the bits of its residual (v or 0); and their
     * sum. */
    uint32_t closing_width;
    uint32_t closing_offset;
    int32_t closing_lane_shift[4];
    uint32_t closing_lane_bits[4];
    uint32_t closing_row_bits;
    uint32_t slot;      /* index among the clip's quantized tracks */
    uint32_t owner;     /* loader scratch: index of the clip that claimed it */
    uint32_t data;      /* loader scratch: encodings 1, 2: the payload offset of the values */
    uint32_t record_at; /* loader scratch: the payload offset of the track's record, or of
                           its kind byte in the compact track table, for reports */
};

struct skr_clip_stream {
    const uint8_t *bytes;   /* the stream blob; NULL when the clip has none */
    uint32_t size;          /* bytes, the closing zero bytes included */
    uint32_t log2;          /* g: segments of S = 2^g frames */
    uint32_t segment_count; /* N */
    uint32_t row_bits;      /* R: bits of one key row */
    uint32_t quantized;     /* quantized tracks in the clip */
    uint32_t header_bytes;  /* hb: header bytes per track and segment */
    uint32_t short_end;     /* 2.1, clip flag bit 1: the last segment ends at the last frame */
    uint32_t closing;       /* 2.2, clip flag bit 2: the last key may be coded against key 0 */
    uint64_t key_base;      /* bit of key row 0: 32 N, and 8 Z more with closing widths */
    uint32_t last_row_bits; /* bits of key row N (R without closing widths) */
};

/* The stream of a clip, validated against its tracks (tracks[0 ..
 * track_count), whose quantized ones' key_bits and comps must be set): the
 * segment
 * table, key block, every segment header and block size, zero padding and
 * the closing zero bytes, exactly as formats/pack.md lays them out.
 * Returns 0 or the payload offset of the first byte at fault plus 1. */
uint64_t skr_clip_stream_check(const skr_clip_stream *stream, uint32_t frame_count,
                               const skr_track *tracks, uint32_t track_count);

/* Sample f (0 .. frame_count - 1) and the next one blended by frac into out
 * (3 floats, or a unit quaternion for rotations) for every track of clip,
 * written to output[track->joint]; tracks whose joint is out of range are
 * skipped. The samples are those of the encoding; interpolation as
 * skr_sample_job documents. */
void skr_clip_decode_all(const skr_pack *pack, const skr_clip *clip, uint32_t f, float frac,
                         skr_transform *output, uint32_t output_count);

/* The same for one track (index into clip->tracks), into out[3] or out[4]. */
void skr_clip_decode_track(const skr_pack *pack, const skr_clip *clip, uint32_t track_index,
                           uint32_t f, float frac, float *out);

#endif /* SKR_CLIP_INTERNAL_H */
