/* skr_clip_decode.c - reading clip samples: float tracks from their values,
 * quantized tracks straight from the clip's stream (formats/pack.md,
 * "Quantized tracks"). Nothing is expanded at load: a sample reads the two
 * keys around it and, in a segment of levels, the nodes on the way down to
 * its frame (at most segment_log2 of them), so any order of times costs the
 * same.
 *
 * Every offset and width used here was checked by skr_clip_stream_check()
 * when the pack was loaded, and every stream ends in SKP_STREAM_TAIL zero
 * bytes, so the unaligned 8-byte reads below never leave the stream. Every
 * index is clamped into its lattice: a hostile stream can only move values
 * inside the range its track record declares. */
#include "skr_clip_internal.h"
#include "skr_math.h"
#include "skr_v4.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* ---- bits --------------------------------------------------------------- */

static uint32_t skr_u32(const uint8_t *p)
{
    return (uint32_t)skr_le(p, 4);
}

/* Bits set in v, without a library call (x86-64's baseline has no popcnt
 * instruction, so __builtin_popcount would be one). */
static uint32_t skr_popcount(uint32_t v)
{
    v = v - ((v >> 1) & 0x55555555u);
    v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
    v = (v + (v >> 4)) & 0x0F0F0F0Fu;
    return (v * 0x01010101u) >> 24;
}

/* ---- segment layout ------------------------------------------------------ */

/* The mask of a keys-mode header's frames 1 .. S - 1 (S = 2 .. 32). */
static uint32_t skr_inner_mask(uint32_t S)
{
    return S >= 2 && S <= 32 ? (uint32_t)(((uint64_t)1 << (S - 1u)) - 1u) : 0u;
}

/* Nodes per level of a segment with L real intervals: ceil(L / 2h), the
 * nodes a real frame needs; or, where the segment ends at its last frame
 * (short: clip flag bit 1, in the last segment), those before frame L,
 * which is key N. The two agree when L = S. */
static void skr_level_counts(uint32_t g, uint32_t L, int short_end,
                             uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1])
{
    uint32_t d;

    memset(counts, 0, (SKP_MAX_SEGMENT_LOG2 + 1) * sizeof counts[0]);
    if (g > SKP_MAX_SEGMENT_LOG2) /* the loader refused it; a hand-made stream */
        return;
    for (d = 1; d <= g; ++d) {
        const uint32_t shift = g - d + 1u; /* 2 h = 2^shift, h = S / 2^d */
        const uint32_t h = (1u << shift) >> 1;
        if (short_end)
            counts[d] = L > h ? ((L - h - 1u) >> shift) + 1u : 0u;
        else
            counts[d] = (L + (1u << shift) - 1u) >> shift;
    }
}

/* Data bits of track d whose header is H, or UINT64_MAX when a field is
 * out of its range. */
static uint64_t skr_header_bits(uint64_t H, uint32_t g, uint32_t L, int short_end,
                                const skr_track_data *d,
                                const uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1])
{
    const uint32_t S = 1u << g;
    uint64_t bits = 0;
    uint32_t level;

    if (!(H & 1u)) {
        if (H >> (1u + 5u * g))
            return UINT64_MAX;
        for (level = 1; level <= g; ++level) {
            const uint32_t w = (uint32_t)(H >> (5u * level - 4u)) & 31u;
            if (w > SKP_MAX_RESIDUAL_BITS)
                return UINT64_MAX;
            bits += (uint64_t)counts[level] * d->node_bits[w];
        }
        return bits;
    }
    {
        const uint32_t w = (uint32_t)(H >> 1) & 31u;
        const uint64_t mask = H >> 6;
        /* Frames 1 .. L may be keys, none past the clip's end; 1 .. L - 1
         * where the segment ends at frame L. */
        const uint64_t inner = ((uint64_t)1 << (S - 1u)) - 1u;
        const uint32_t last = short_end && L < S ? L - 1u : L;
        const uint64_t allowed = last >= S ? inner : (((uint64_t)1 << last) - 1u) & inner;

        if (w > SKP_MAX_RESIDUAL_BITS || (mask & ~allowed))
            return UINT64_MAX;
        return (uint64_t)skr_popcount((uint32_t)mask) * d->node_bits[w];
    }
}

/* The bit where the key block ends: rows 0 .. N - 1 of R bits, then row N
 * (2.2: of other bits with closing widths). */
static uint64_t skr_key_block_bits(const skr_clip_stream *st)
{
    return st->key_base + (uint64_t)st->segment_count * st->row_bits + st->last_row_bits;
}

static uint64_t skr_key_block_end(const skr_clip_stream *st)
{
    return (skr_key_block_bits(st) + 7u) / 8u;
}

/* L, the real intervals of segment s. */
static uint32_t skr_segment_length(const skr_clip_stream *st, uint32_t frame_count, uint32_t s)
{
    const uint32_t S = 1u << st->log2;
    const uint32_t left = frame_count - 1u - s * S;
    return left < S ? left : S;
}

/* Segment s ends at the clip's last frame (clip flag bit 1: the last
 * segment). */
static int skr_segment_short(const skr_clip_stream *st, uint32_t s)
{
    return st->short_end && s + 1u == st->segment_count;
}

uint64_t skr_clip_stream_check(const skr_clip_stream *st, uint32_t frame_count,
                               const skr_track *tracks, uint32_t track_count)
{
    const uint8_t *p = st->bytes;
    const uint32_t g = st->log2;
    uint64_t at, end, s;

    if (st->size < SKP_STREAM_TAIL)
        return 1;
    end = st->size - SKP_STREAM_TAIL;
    if (4u * (uint64_t)st->segment_count > end)
        return 1;
    at = skr_key_block_end(st);
    if (at > end)
        return 4u * (uint64_t)st->segment_count + 1;
    /* Padding bits of the key block's last byte. */
    {
        const uint64_t bits = skr_key_block_bits(st);
        if ((bits & 7u) && (p[at - 1] >> (bits & 7u)) != 0)
            return at;
    }
    /* The header block: every quantized track's N headers. */
    {
        const uint64_t headers = at;
        const uint64_t header_block =
            (uint64_t)st->quantized * st->segment_count * st->header_bytes;
        if (header_block > end - at)
            return at + 1;
        at += header_block;
        for (s = 0; s < st->segment_count; ++s) {
            const uint32_t L = skr_segment_length(st, frame_count, (uint32_t)s);
            uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1];
            uint64_t data_bits = 0, block_end;
            uint32_t t, slot = 0;

            if (skr_u32(p + 4 * s) != at)
                return 4 * s + 1;
            const int short_end = skr_segment_short(st, (uint32_t)s);
            skr_level_counts(g, L, short_end, counts);
            for (t = 0; t < track_count; ++t) {
                uint64_t hat, bits;
                if (tracks[t].encoding != SKP_TRACK_QUANTIZED)
                    continue;
                hat = headers + ((uint64_t)slot++ * st->segment_count + s) * st->header_bytes;
                bits = skr_header_bits(skr_le(p + hat, st->header_bytes), g, L, short_end,
                                       tracks[t].data, counts);
                if (bits == UINT64_MAX)
                    return hat + 1;
                data_bits += bits;
            }
            block_end = at + (data_bits + 7u) / 8u;
            if (block_end > end)
                return at + 1;
            if ((data_bits & 7u) && (p[block_end - 1] >> (data_bits & 7u)) != 0)
                return block_end;
            at = block_end;
        }
    }
    if (at != end)
        return at + 1;
    for (; at < st->size; ++at) {
        if (p[at] != 0)
            return at + 1;
    }
    return 0;
}

/* ---- sampling ------------------------------------------------------------ *
 * Two phases per call. The integer phase reads, track by track in stream
 * order, each quantized track's keys and header and walks down its levels
 * to the lattice positions of the two frames; a translation or scale is
 * finished there (blended in lattice space, where no difference can
 * overflow), a rotation is put in a batch. The float phase then runs the
 * rotation steps (w rebuilt, nlerp, bind rotation, normalisation) over the
 * batch, four tracks at a time (skr_v4.h: SSE2 where the compiler has it):
 * the same IEEE operations in the same order as the scalar steps the
 * encoder measures its error with (skr_quat_mul, skr_quat_normalize_f), so
 * a whole sample is bit for bit what it measured. */

#if defined(__GNUC__) || defined(__clang__)
#define SKR_INLINE static inline __attribute__((always_inline))
#else
#define SKR_INLINE static inline
#endif

/* Where one sample time is in a clip's stream, for all its quantized
 * tracks: the segment, the two frames in it, the running data offset, and
 * the way down the levels to the frames, which depends only on the frames
 * and so is found once per call. */
typedef struct skr_cursor {
    const uint8_t *p;
    uint64_t row0, row1;    /* bit offsets of key rows s and s + 1 */
    uint64_t first_row;     /* of key row 0 */
    int closing;            /* 2.2: row s + 1 is row N, laid out with closing widths */
    const uint8_t *headers; /* the first track's header for this segment */
    uint64_t header_stride; /* bytes from one track's headers to the next's */
    uint64_t data;          /* bit offset of the next quantized track's data */
    uint32_t g, S, hb;
    uint64_t hb_mask;
    uint32_t u0, u1; /* frames of the two samples, 0 .. S; u1 = u0 unless blending */
    int segments;    /* the clip has segments (more than one frame) */
    uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1];
    /* Levels mode: down to level depth; at level d the node node[d] of the
     * level, then right of it (lo = the node) when right[d], else left;
     * frame u0 (u1) is the node of level found0 (found1), 0 for a key. */
    uint32_t depth, found0, found1;
    uint32_t node[SKP_MAX_SEGMENT_LOG2 + 1];
    uint32_t right[SKP_MAX_SEGMENT_LOG2 + 1];
    /* The segment's end: frame S, or frame L where it ends at the clip's
     * last frame (clip flag bit 1); a node at or past it is not stored and
     * holds the end key's indices (implied[d]). */
    uint32_t end;
    uint32_t implied[SKP_MAX_SEGMENT_LOG2 + 1];
    /* Keys mode: frames 1 .. S - 1 of a header's mask, and those of them
     * at or before u0. */
    uint32_t inner, upto;
} skr_cursor;

/* The cursor for sample f and, when blend, f + 1 (the last frame when f is
 * the last). */
static void skr_cursor_open(const skr_clip *clip, uint32_t f, int blend, skr_cursor *cur)
{
    const skr_clip_stream *st = clip->stream;
    const uint32_t last = clip->frame_count - 1u;
    const uint32_t f1 = blend && f < last ? f + 1u : f;
    uint32_t s, a, half, d;
    int open0, open1;

    memset(cur, 0, sizeof *cur);
    cur->p = st->bytes;
    cur->g = st->log2;
    cur->S = 1u << st->log2;
    cur->hb = st->header_bytes;
    cur->hb_mask = cur->hb >= 8 ? ~(uint64_t)0 : (((uint64_t)1 << (8u * cur->hb)) - 1u);
    cur->segments = st->segment_count > 0;
    cur->headers = st->bytes;
    if (st->segment_count == 0)
        return;
    s = f >> st->log2;
    if (s >= st->segment_count)
        s = st->segment_count - 1u;
    cur->u0 = f - (s << st->log2);
    cur->u1 = cur->u0 + (f1 - f);
    cur->first_row = st->key_base;
    cur->row0 = st->key_base + (uint64_t)s * st->row_bits;
    cur->row1 = cur->row0 + st->row_bits;
    cur->closing = st->closing && s + 1u == st->segment_count;
    cur->headers = st->bytes + skr_key_block_end(st) + (uint64_t)s * st->header_bytes;
    cur->header_stride = (uint64_t)st->segment_count * st->header_bytes;
    cur->data = 8u * (uint64_t)skr_u32(st->bytes + 4 * (size_t)s);
    {
        const uint32_t L = skr_segment_length(st, clip->frame_count, s);
        const int short_end = skr_segment_short(st, s);
        skr_level_counts(st->log2, L, short_end, cur->counts);
        cur->end = short_end ? L : cur->S;
    }

    /* The way down: the node m between a and a + 2 half at each level; both
     * frames follow it until each is m (while both are open they are
     * adjacent and neither is m, so they agree on the side). A frame at the
     * end is the end key. */
    open0 = cur->u0 != 0 && cur->u0 < cur->end;
    open1 = cur->u1 != 0 && cur->u1 < cur->end;
    a = 0;
    half = cur->S;
    for (d = 1; d <= cur->g && (open0 | open1); ++d) {
        uint32_t m;
        half >>= 1;
        m = a + half;
        cur->node[d] = a >> (cur->g - d + 1u);
        cur->implied[d] = m >= cur->end;
        if (open0 && cur->u0 == m) {
            cur->found0 = d;
            open0 = 0;
        }
        if (open1 && cur->u1 == m) {
            cur->found1 = d;
            open1 = 0;
        }
        cur->right[d] = (open0 ? cur->u0 : cur->u1) >= m;
        if (cur->right[d])
            a = m;
    }
    cur->depth = d - 1u;
    cur->inner = skr_inner_mask(cur->S);
    cur->upto = cur->u0 ? cur->inner & (((uint32_t)2u << (cur->u0 - 1u)) - 1u) : 0u;
}

SKR_INLINE uint32_t skr_highest_bit(uint32_t v) /* v != 0 */
{
#if defined(__GNUC__) || defined(__clang__)
    return 31u - (uint32_t)__builtin_clz(v);
#else
    uint32_t j = 31u;
    while (!(v & (1u << j)))
        --j;
    return j;
#endif
}

SKR_INLINE uint32_t skr_lowest_bit(uint32_t v) /* v != 0 */
{
#if defined(__GNUC__) || defined(__clang__)
    return (uint32_t)__builtin_ctz(v);
#else
    uint32_t j = 0;
    while (!(v & (1u << j)))
        ++j;
    return j;
#endif
}

/* Data bits of track t's segment, from its (checked) header. */
SKR_INLINE uint64_t skr_data_bits(const skr_cursor *cur, uint64_t H, const skr_track_data *t)
{
    uint64_t bits = 0;
    uint32_t d;

    if (H & 1u)
        return (uint64_t)skr_popcount((uint32_t)(H >> 6) & cur->inner) *
               t->node_bits[(H >> 1) & 31u];
    for (d = 1; d <= cur->g; ++d)
        bits += (uint64_t)cur->counts[d] * t->node_bits[(H >> (5u * d - 4u)) & 31u];
    return bits;
}

/* A lattice point's indices are the lanes of a skr_v4i (lane 3 is junk for
 * three components and never used). Every stream read below lies inside
 * the stream: a field starts inside the data the loader checked, and the
 * stream ends in SKP_STREAM_TAIL zero bytes. */

/* Track t's residuals of one node at bit, for the header's width w: each
 * less its offset 2^(width - 1) (width 0: no bits, 0). Component c has w
 * bits, or w less its shift (2.1). */
SKR_INLINE skr_v4i skr_residuals(const uint8_t *p, uint64_t bit, uint32_t w,
                                 const skr_track_data *t)
{
    uint32_t w0, w1, w2;

    if (!t->shifts)
        return skr_v4i_sub(skr_v4i_fields(p, bit, w),
                           skr_v4i_set1((int32_t)(((uint32_t)1 << w) >> 1)));
    w0 = w > (uint32_t)t->lane_shift[0] ? w - (uint32_t)t->lane_shift[0] : 0u;
    w1 = w > (uint32_t)t->lane_shift[1] ? w - (uint32_t)t->lane_shift[1] : 0u;
    w2 = w > (uint32_t)t->lane_shift[2] ? w - (uint32_t)t->lane_shift[2] : 0u;
    return skr_v4i_residuals_shifted(p, bit, w, skr_v4i_load(t->lane_shift), w0, w1, w2);
}

/* Lattice positions of frames u0 and u1 of a levels-mode segment whose
 * data starts at bit: the way the cursor found, straight down. */
SKR_INLINE void skr_levels(const skr_cursor *cur, uint64_t H, uint64_t bit, skr_v4i K0, skr_v4i K1,
                           skr_v4i top, const skr_track_data *t, skr_v4f *n0, skr_v4f *n1)
{
    skr_v4i lo = K0, hi = K1, a0 = cur->u0 ? K1 : K0, a1 = cur->u1 ? K1 : K0;
    uint64_t level = bit;
    uint32_t d;

    for (d = 1; d <= cur->depth; ++d) {
        const uint32_t w = (uint32_t)(H >> (5u * d - 4u)) & 31u;
        const uint32_t nb = t->node_bits[w];
        skr_v4i mid = K1;
        if (!cur->implied[d]) {
            const skr_v4i r = skr_residuals(cur->p, level + (uint64_t)cur->node[d] * nb, w, t);
            /* clamp(floor((lo + hi) / 2) + r): lo + hi >= 0. */
            mid = skr_v4i_clamp(skr_v4i_add(skr_v4i_floor_shift(skr_v4i_add(lo, hi), 1), r), top);
        }

        level += (uint64_t)cur->counts[d] * nb;
        if (d == cur->found0)
            a0 = mid;
        if (d == cur->found1)
            a1 = mid;
        if (cur->right[d])
            lo = mid;
        else
            hi = mid;
    }
    *n0 = skr_v4i_to_f(a0);
    *n1 = skr_v4i_to_f(a1);
}

/* clamp(n_0 + floor((n_S - n_0) k / S) + r): key k's indices. */
SKR_INLINE skr_v4i skr_key(skr_v4i K0, skr_v4i K1, uint32_t k, uint32_t g, skr_v4i r, skr_v4i top)
{
    const skr_v4i pred = skr_v4i_floor_shift(skr_v4i_mul(skr_v4i_sub(K1, K0), k), g);
    return skr_v4i_clamp(skr_v4i_add(skr_v4i_add(K0, pred), r), top);
}

/* The same for a keys-mode segment: the track's keys pk <= u0 < qk of the
 * segment (u1 <= qk), and the frames between them on the line. */
SKR_INLINE void skr_keys(const skr_cursor *cur, uint64_t H, uint64_t bit, skr_v4i K0, skr_v4i K1,
                         skr_v4i top, const skr_track_data *t, skr_v4f *n0, skr_v4f *n1)
{
    const uint32_t S = cur->S, u0 = cur->u0, u1 = cur->u1;
    const uint32_t w = (uint32_t)(H >> 1) & 31u, nb = t->node_bits[w];
    const uint32_t mask = (uint32_t)(H >> 6) & cur->inner;
    /* Bit j - 1 of mask is frame j: frames 1 .. u0 are at or before u0. */
    const uint32_t upto = mask & cur->upto;
    const uint32_t after = u0 < S - 1u ? mask >> u0 : 0u; /* bit 0: frame u0 + 1 */
    const uint32_t nupto = skr_popcount(upto);
    uint32_t pk = 0, qk = cur->end;
    skr_v4i np = K0, nq = K1;

    if (upto) {
        pk = skr_highest_bit(upto) + 1u;
        np = skr_key(K0, K1, pk, cur->g,
                     skr_residuals(cur->p, bit + (uint64_t)(nupto - 1u) * nb, w, t), top);
    }
    if (after) {
        qk = u0 + 1u + skr_lowest_bit(after);
        nq = skr_key(K0, K1, qk, cur->g, skr_residuals(cur->p, bit + (uint64_t)nupto * nb, w, t),
                     top);
    }
    {
        const float span = (float)(qk - pk);
        const float t0 = (float)(u0 - pk) / span, t1 = (float)(u1 - pk) / span;
        const skr_v4f fp = skr_v4i_to_f(np), dn = skr_v4i_to_f(skr_v4i_sub(nq, np));
        *n0 = skr_v4f_add(fp, skr_v4f_mul(dn, skr_v4f_set1(t0)));
        *n1 = u1 == qk ? skr_v4i_to_f(nq) : skr_v4f_add(fp, skr_v4f_mul(dn, skr_v4f_set1(t1)));
    }
}

/* A quantized track's header for the cursor's segment (the clip has
 * segments). */
SKR_INLINE uint64_t skr_track_header(const skr_cursor *cur, const skr_track_data *d)
{
    uint64_t raw;

    memcpy(&raw, cur->headers + (size_t)d->slot * cur->header_stride, sizeof raw);
    return raw & cur->hb_mask;
}

/* The positions of frames u0, u1 of a quantized track; cur->data moves
 * past its data. */
/* Track d's indices in the key row at bit: key_bits each, or b_c for
 * component c (2.1). */
SKR_INLINE skr_v4i skr_key_fields(const uint8_t *p, uint64_t bit, const skr_track_data *d,
                                  skr_v4i top)
{
    if (!d->key_shifts)
        return skr_v4i_fields(p, bit, d->key_bits);
    return skr_v4i_fields_masked(p, bit, d->key_lane_bits[0], d->key_lane_bits[1],
                                 d->key_lane_bits[2], top);
}

/* 2.2: track d's indices in key N, laid out with closing widths: in full,
 * or key 0's indices plus residuals of closing_width bits. */
static skr_v4i skr_closing_key(const skr_cursor *cur, const skr_track_data *d, skr_v4i top)
{
    const uint64_t bit = cur->row1 + d->closing_offset;
    const uint32_t v = d->closing_width;
    if (!v)
        return skr_key_fields(cur->p, bit, d, top);
    return skr_v4i_clamp(
        skr_v4i_add(skr_key_fields(cur->p, cur->first_row + d->key_offset, d, top),
                    skr_v4i_residuals_shifted(cur->p, bit, v, skr_v4i_load(d->closing_lane_shift),
                                              d->closing_lane_bits[0], d->closing_lane_bits[1],
                                              d->closing_lane_bits[2])),
        top);
}

SKR_INLINE void skr_track_positions(skr_cursor *cur, const skr_track_data *d, skr_v4f *n0,
                                    skr_v4f *n1)
{
    const skr_v4i top = skr_v4i_load(d->key_top);
    const skr_v4i K0 = skr_key_fields(cur->p, cur->row0 + d->key_offset, d, top);

    if (cur->segments) {
        const skr_v4i K1 = cur->closing ? skr_closing_key(cur, d, top)
                                        : skr_key_fields(cur->p, cur->row1 + d->key_offset, d, top);
        const uint64_t H = skr_track_header(cur, d);
        if (H & 1u)
            skr_keys(cur, H, cur->data, K0, K1, top, d, n0, n1);
        else
            skr_levels(cur, H, cur->data, K0, K1, top, d, n0, n1);
        cur->data += skr_data_bits(cur, H, d);
        return;
    }
    *n0 = *n1 = skr_v4i_to_f(K0);
}

/* Moves cur->data past a quantized track's data. */
static void skr_track_skip(skr_cursor *cur, const skr_track_data *d)
{
    if (cur->segments)
        cur->data += skr_data_bits(cur, skr_track_header(cur, d), d);
}

/* ---- the float phase: rotations in batches ------------------------------- */

enum { SKR_ROT_BATCH = 64 }; /* a multiple of 4 */

/* Rotation tracks waiting for their float steps: the two samples' values
 * in the track's frame (x, y, z, and w when it is stored), the bind
 * rotation, and where the result goes. */
typedef struct skr_rot_batch {
    skr_v4f a[SKR_ROT_BATCH], b[SKR_ROT_BATCH];
    const float *bind[SKR_ROT_BATCH];
    uint32_t four[SKR_ROT_BATCH]; /* w stored, else rebuilt */
    uint32_t rel[SKR_ROT_BATCH];  /* relative to the bind rotation */
    float *out[SKR_ROT_BATCH];
    uint32_t count;
    int blend;
    float t;
} skr_rot_batch;

/* w = sqrt(1 - x² - y² - z²), 0 where that is not positive, on four
 * tracks. */
SKR_INLINE skr_v4f skr_rebuild_w(const skr_v4f q[4])
{
    const skr_v4f one = skr_v4f_set1(1.0f);
    const skr_v4f len2 = skr_v4f_add(skr_v4f_add(skr_v4f_mul(q[0], q[0]), skr_v4f_mul(q[1], q[1])),
                                     skr_v4f_mul(q[2], q[2]));
    return skr_v4f_sel(skr_v4f_lt(len2, one), skr_v4f_sqrt(skr_v4f_sub(one, len2)),
                       skr_v4f_set1(0.0f));
}

/* skr_quat_normalize_fi on four tracks, in place. */
SKR_INLINE void skr_normalize4(skr_v4f q[4])
{
    const skr_v4f len2 =
        skr_v4f_add(skr_v4f_add(skr_v4f_add(skr_v4f_mul(q[0], q[0]), skr_v4f_mul(q[1], q[1])),
                                skr_v4f_mul(q[2], q[2])),
                    skr_v4f_mul(q[3], q[3]));
    /* !(len2 > 0) || !isfinite(len2) gives the identity. */
    const skr_v4m good =
        skr_v4m_and(skr_v4f_lt(skr_v4f_set1(0.0f), len2), skr_v4f_le(len2, skr_v4f_set1(FLT_MAX)));
    const skr_v4f inv = skr_v4f_div(skr_v4f_set1(1.0f), skr_v4f_sqrt(len2));
    const skr_v4f zero = skr_v4f_set1(0.0f);

    q[0] = skr_v4f_sel(good, skr_v4f_mul(q[0], inv), zero);
    q[1] = skr_v4f_sel(good, skr_v4f_mul(q[1], inv), zero);
    q[2] = skr_v4f_sel(good, skr_v4f_mul(q[2], inv), zero);
    q[3] = skr_v4f_sel(good, skr_v4f_mul(q[3], inv), skr_v4f_set1(1.0f));
}

/* Four tracks' (x, y, z, w) from rows: w rebuilt where it is not stored. */
SKR_INLINE void skr_columns(const skr_v4f rows[4], skr_v4m four, skr_v4f q[4])
{
    memcpy(q, rows, 4 * sizeof q[0]);
    skr_v4f_transpose(q);
    q[3] = skr_v4f_sel(four, q[3], skr_rebuild_w(q));
}

/* Tracks i .. i + 3 of the batch into q (one quaternion each). */
static void skr_rot_quad(const skr_rot_batch *rb, uint32_t i, skr_v4f q[4])
{
    const skr_v4m four = skr_v4m_flags(rb->four + i), rel = skr_v4m_flags(rb->rel + i);
    skr_v4f a[4];
    uint32_t c;

    skr_columns(rb->a + i, four, a);
    if (rb->blend) {
        /* The nlerp of the two samples: each is unit already (w rebuilt) or
         * is normalised here, and turning both into the bind frame changes
         * neither their dot product nor the blend's direction, so the bind
         * rotation is applied once. */
        const skr_v4f t = skr_v4f_set1(rb->t), ta = skr_v4f_set1(1.0f - rb->t);
        skr_v4f b[4], dot, tb;
        skr_columns(rb->b + i, four, b);
        if (skr_v4m_any(four)) {
            skr_v4f na[4], nb[4];
            memcpy(na, a, sizeof na);
            memcpy(nb, b, sizeof nb);
            skr_normalize4(na);
            skr_normalize4(nb);
            for (c = 0; c < 4; ++c) {
                a[c] = skr_v4f_sel(four, na[c], a[c]);
                b[c] = skr_v4f_sel(four, nb[c], b[c]);
            }
        }
        dot = skr_v4f_add(skr_v4f_add(skr_v4f_add(skr_v4f_mul(a[0], b[0]), skr_v4f_mul(a[1], b[1])),
                                      skr_v4f_mul(a[2], b[2])),
                          skr_v4f_mul(a[3], b[3]));
        tb = skr_v4f_negate_where(skr_v4f_lt(dot, skr_v4f_set1(0.0f)), t);
        for (c = 0; c < 4; ++c)
            a[c] = skr_v4f_add(skr_v4f_mul(ta, a[c]), skr_v4f_mul(tb, b[c]));
    }
    if (skr_v4m_any(rel)) {
        /* skr_quat_mul_i(bind, a), term for term. */
        skr_v4f bq[4], r[4];
        for (c = 0; c < 4; ++c)
            bq[c] = skr_v4f_load(rb->bind[i + c]);
        skr_v4f_transpose(bq);
#define SKR_M(x, y) skr_v4f_mul(bq[x], a[y])
        r[0] = skr_v4f_sub(skr_v4f_add(skr_v4f_add(SKR_M(3, 0), SKR_M(0, 3)), SKR_M(1, 2)),
                           SKR_M(2, 1));
        r[1] = skr_v4f_add(skr_v4f_add(skr_v4f_sub(SKR_M(3, 1), SKR_M(0, 2)), SKR_M(1, 3)),
                           SKR_M(2, 0));
        r[2] = skr_v4f_add(skr_v4f_sub(skr_v4f_add(SKR_M(3, 2), SKR_M(0, 1)), SKR_M(1, 0)),
                           SKR_M(2, 3));
        r[3] = skr_v4f_sub(skr_v4f_sub(skr_v4f_sub(SKR_M(3, 3), SKR_M(0, 0)), SKR_M(1, 1)),
                           SKR_M(2, 2));
#undef SKR_M
        for (c = 0; c < 4; ++c)
            a[c] = skr_v4f_sel(rel, r[c], a[c]);
    }
    skr_normalize4(a);
    skr_v4f_transpose(a);
    memcpy(q, a, sizeof a);
}

/* Every track of the batch to its output; the last group of four is filled
 * up with copies of the last track, written to a scratch quaternion. */
static void skr_rot_flush(skr_rot_batch *rb)
{
    float scratch[4];
    uint32_t i, k;

    if (rb->count == 0)
        return;
    for (i = rb->count; i & 3u; ++i) {
        rb->a[i] = rb->a[i - 1];
        rb->b[i] = rb->b[i - 1];
        rb->bind[i] = rb->bind[i - 1];
        rb->four[i] = rb->four[i - 1];
        rb->rel[i] = rb->rel[i - 1];
        rb->out[i] = scratch;
    }
    for (i = 0; i < rb->count; i += 4u) {
        skr_v4f q[4];
        skr_rot_quad(rb, i, q);
        for (k = 0; k < 4; ++k)
            skr_v4f_store(rb->out[i + k], q[k]);
    }
    rb->count = 0;
}

/* ---- the integer phase ---------------------------------------------------- */

/* (base + n) * step per component: a lattice point's value. */
SKR_INLINE skr_v4f skr_lattice_value(const skr_track_data *d, skr_v4f n)
{
    return skr_v4f_mul(skr_v4f_add(skr_v4i_to_f(skr_v4i_load(d->base)), n), skr_v4f_set1(d->step));
}

/* A quantized track at the cursor: a translation or scale into out, a
 * rotation into the batch (flushed when full) to land in out. */
static void skr_quantized(const skr_pack *pack, const skr_track *track, skr_cursor *cur, float frac,
                          skr_rot_batch *rb, float *out)
{
    const skr_track_data *d = track->data;
    skr_v4f n0, n1;

    skr_track_positions(cur, d, &n0, &n1);
    if (track->kind == SKP_TRACK_ROTATION) {
        const uint32_t i = rb->count;
        rb->a[i] = skr_lattice_value(d, n0);
        rb->b[i] = skr_lattice_value(d, n1);
        rb->bind[i] = pack->joints[track->joint].rotation;
        rb->four[i] = d->comps == 4;
        rb->rel[i] = d->flags & SKP_TRACK_RELATIVE_TO_BIND;
        rb->out[i] = out;
        if (++rb->count == SKR_ROT_BATCH)
            skr_rot_flush(rb);
        return;
    }
    /* Linear, in lattice space: positions are at most 2^25 apart, and every
     * value between two lattice points is inside the range the record
     * declares, so nothing overflows. */
    if (rb->blend)
        n0 = skr_v4f_add(n0, skr_v4f_mul(skr_v4f_sub(n1, n0), skr_v4f_set1(frac)));
    skr_v4f_store3(out, skr_lattice_value(d, n0));
}

/* a + (b - a) t per component; rotations along the shortest arc, not
 * normalised. */
static void skr_mix(uint8_t kind, const float a[4], const float b[4], float t, float out[4])
{
    uint32_t c;

    if (kind == SKP_TRACK_ROTATION) {
        const float dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
        const float tb = dot < 0.0f ? -t : t, ta = 1.0f - t;
        for (c = 0; c < 4; ++c)
            out[c] = ta * a[c] + tb * b[c];
        return;
    }
    /* In double: b - a of two finite floats can overflow a float. */
    for (c = 0; c < 3; ++c)
        out[c] = (float)((double)a[c] + ((double)b[c] - (double)a[c]) * (double)t);
}

static void skr_float_track(const skr_clip *clip, const skr_track *track, uint32_t f, float frac,
                            float out[4])
{
    const skr_track_data *d = track->data;
    const uint32_t comps = track->kind == SKP_TRACK_ROTATION ? 4u : 3u;
    const uint32_t last = clip->frame_count - 1u;
    const float *a = d->floats, *b = d->floats;

    if (track->encoding == SKP_TRACK_UNIFORM) {
        a = d->floats + (size_t)f * comps;
        b = d->floats + (size_t)(f < last ? f + 1u : last) * comps;
    }
    if (frac > 0.0f && a != b) {
        if (track->kind == SKP_TRACK_ROTATION)
            skr_quat_nlerp(out, a, b, frac);
        else
            skr_mix(track->kind, a, b, frac, out);
    } else {
        memcpy(out, a, comps * sizeof(float));
    }
}

static float *skr_slot(skr_transform *x, uint8_t kind)
{
    switch (kind) {
    case SKP_TRACK_TRANSLATION:
        return x->translation;
    case SKP_TRACK_ROTATION:
        return x->rotation;
    default:
        return x->scale;
    }
}

/* A track whose data a hand-made pack may lack (a loaded one never). */
static int skr_track_usable(const skr_pack *pack, const skr_clip *clip, const skr_track *track)
{
    return track->data && track->joint < pack->joint_count &&
           track->kind >= SKP_TRACK_TRANSLATION && track->kind <= SKP_TRACK_SCALE &&
           (track->encoding != SKP_TRACK_QUANTIZED || clip->stream);
}

/* The cursor at sample f (blended with f + 1 by frac) when the clip has a
 * stream, and an empty rotation batch that blends when the cursor does. */
static void skr_decode_begin(const skr_clip *clip, uint32_t f, float frac, skr_cursor *cur,
                             skr_rot_batch *rb)
{
    rb->count = 0;
    rb->t = frac;
    rb->blend = 0;
    if (clip->stream) {
        skr_cursor_open(clip, f, frac > 0.0f, cur);
        rb->blend = cur->u1 != cur->u0;
    }
}

void skr_clip_decode_all(const skr_pack *pack, const skr_clip *clip, uint32_t f, float frac,
                         skr_transform *output, uint32_t output_count)
{
    skr_rot_batch rb;
    skr_cursor cur;
    uint32_t i;

    skr_decode_begin(clip, f, frac, &cur, &rb);
    for (i = 0; i < clip->track_count; ++i) {
        const skr_track *track = &clip->tracks[i];

        if (!skr_track_usable(pack, clip, track))
            continue;
        if (track->joint >= output_count) {
            if (track->encoding == SKP_TRACK_QUANTIZED)
                skr_track_skip(&cur, track->data);
            continue;
        }
        if (track->encoding == SKP_TRACK_QUANTIZED)
            skr_quantized(pack, track, &cur, frac, &rb,
                          skr_slot(&output[track->joint], track->kind));
        else
            skr_float_track(clip, track, f, frac, skr_slot(&output[track->joint], track->kind));
    }
    skr_rot_flush(&rb);
}

void skr_clip_decode_track(const skr_pack *pack, const skr_clip *clip, uint32_t track_index,
                           uint32_t f, float frac, float *out)
{
    const skr_track *track = &clip->tracks[track_index];
    float v[4] = {0.0f, 0.0f, 0.0f, 1.0f};

    if (skr_track_usable(pack, clip, track)) {
        if (track->encoding == SKP_TRACK_QUANTIZED) {
            skr_rot_batch rb;
            skr_cursor cur;
            uint32_t i;
            skr_decode_begin(clip, f, frac, &cur, &rb);
            /* The data of the quantized tracks before this one. */
            for (i = 0; i < track_index; ++i) {
                const skr_track *t = &clip->tracks[i];
                if (t->encoding == SKP_TRACK_QUANTIZED && skr_track_usable(pack, clip, t))
                    skr_track_skip(&cur, t->data);
            }
            skr_quantized(pack, track, &cur, frac, &rb, v);
            skr_rot_flush(&rb);
        } else {
            skr_float_track(clip, track, f, frac, v);
        }
    }
    memcpy(out, v, (track->kind == SKP_TRACK_ROTATION ? 4 : 3) * sizeof(float));
}

/* ---- public unpacking ------------------------------------------------------ */

static int skr_clip_of(const skr_pack *pack, const skr_clip *clip)
{
    const uintptr_t first = (uintptr_t)pack->clips, c = (uintptr_t)clip;

    if (!pack->clips || c < first)
        return 0;
    return (c - first) % sizeof(skr_clip) == 0 && (c - first) / sizeof(skr_clip) < pack->clip_count;
}

skr_result skr_track_unpack(const skr_pack *pack, const skr_clip *clip, uint32_t track_index,
                            float *out, size_t out_count, size_t *needed)
{
    size_t comps, need;
    uint32_t f;

    if (!pack || !clip || !skr_clip_of(pack, clip) || track_index >= clip->track_count)
        return SKR_ERR_INVALID_ARGUMENT;
    comps = clip->tracks[track_index].kind == SKP_TRACK_ROTATION ? 4u : 3u;
    need = comps * clip->frame_count;
    if (needed)
        *needed = need;
    if (!out)
        return SKR_OK;
    if (out_count < need)
        return SKR_ERR_BUFFER_TOO_SMALL;
    for (f = 0; f < clip->frame_count; ++f)
        skr_clip_decode_track(pack, clip, track_index, f, 0.0f, out + comps * f);
    return SKR_OK;
}

skr_result skr_track_quantization(const skr_clip *clip, uint32_t track_index,
                                  skr_track_lattice *out)
{
    const skr_track *t;
    uint32_t s;

    if (!clip || !out || track_index >= clip->track_count)
        return SKR_ERR_INVALID_ARGUMENT;
    t = &clip->tracks[track_index];
    if (t->encoding != SKP_TRACK_QUANTIZED || !t->data)
        return SKR_ERR_INVALID_ARGUMENT;
    out->step = t->data->step;
    memcpy(out->base, t->data->base, sizeof out->base);
    out->key_bits = t->data->key_bits;
    out->components = t->data->comps;
    out->relative_to_bind = (t->data->flags & SKP_TRACK_RELATIVE_TO_BIND) ? 1u : 0u;
    for (s = 0; s < 4; ++s) {
        out->width_shift[s] = SKP_TRACK_SHIFT(t->data->shifts, s);
        out->key_bits_of[s] = t->data->key_lane_bits[s];
    }
    return SKR_OK;
}

skr_result skr_track_stored_bits(const skr_clip *clip, uint32_t track_index, uint64_t *bits)
{
    const skr_track *t;
    const skr_clip_stream *st;
    uint64_t total;
    uint32_t s;

    if (!clip || !bits || track_index >= clip->track_count || !clip->tracks[track_index].data)
        return SKR_ERR_INVALID_ARGUMENT;
    t = &clip->tracks[track_index];
    if (t->encoding != SKP_TRACK_QUANTIZED || !clip->stream) {
        const uint64_t comps = t->kind == SKP_TRACK_ROTATION ? 4u : 3u;
        *bits = 32u * comps * (t->encoding == SKP_TRACK_UNIFORM ? clip->frame_count : 1u);
        return SKR_OK;
    }
    st = clip->stream;
    total = ((uint64_t)st->segment_count + 1u) * t->data->key_row_bits;
    if (st->closing && t->data->closing_width)
        total = total - t->data->key_row_bits + t->data->closing_row_bits;
    for (s = 0; s < st->segment_count; ++s) {
        skr_cursor cur;
        skr_cursor_open(clip, s << st->log2, 0, &cur);
        total += 8u * cur.hb + skr_data_bits(&cur, skr_track_header(&cur, t->data), t->data);
    }
    *bits = total;
    return SKR_OK;
}
