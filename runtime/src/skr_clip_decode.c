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
#include "skr_quat_inline.h"
#include "skr_math.h"

#include <math.h>
#include <string.h>

/* ---- bits --------------------------------------------------------------- */

/* The w-bit field (w <= 32) at bit offset bit; the stream is
 * little-endian, least significant bit first. */
static uint32_t skr_bits(const uint8_t *p, uint64_t bit, uint32_t w)
{
    uint64_t v;

    memcpy(&v, p + (bit >> 3), sizeof v);
    v >>= (bit & 7u);
    return (uint32_t)(v & (((uint64_t)1 << w) - 1u));
}

static uint64_t skr_le(const uint8_t *p, uint32_t bytes)
{
    uint64_t v = 0;
    uint32_t i;

    for (i = 0; i < bytes; ++i)
        v |= (uint64_t)p[i] << (8 * i);
    return v;
}

static uint32_t skr_u32(const uint8_t *p)
{
    return (uint32_t)skr_le(p, 4);
}

static uint32_t skr_popcount(uint32_t v)
{
    uint32_t n = 0;

    while (v) {
        v &= v - 1u;
        ++n;
    }
    return n;
}

/* ---- segment layout ------------------------------------------------------ */

/* The mask of a keys-mode header's frames 1 .. S - 1 (S = 2 .. 32). */
static uint32_t skr_inner_mask(uint32_t S)
{
    return S >= 2 && S <= 32 ? (uint32_t)(((uint64_t)1 << (S - 1u)) - 1u) : 0u;
}

/* Nodes per level of a segment with L real intervals: ceil(L / 2h). */
static void skr_level_counts(uint32_t g, uint32_t L, uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1])
{
    uint32_t d;

    memset(counts, 0, (SKP_MAX_SEGMENT_LOG2 + 1) * sizeof counts[0]);
    if (g > SKP_MAX_SEGMENT_LOG2) /* the loader refused it; a hand-made stream */
        return;
    for (d = 1; d <= g; ++d) {
        const uint32_t span = 2u << (g - d); /* 2 h, h = S / 2^d */
        counts[d] = (L + span - 1u) / span;
    }
}

/* Data bits of a track with comps components whose header is H, or
 * UINT64_MAX when a field is out of its range. */
static uint64_t skr_header_bits(uint64_t H, uint32_t g, uint32_t L, uint32_t comps,
                                const uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1])
{
    const uint32_t S = 1u << g;
    uint64_t bits = 0;
    uint32_t d;

    if (!(H & 1u)) {
        if (H >> (1u + 5u * g))
            return UINT64_MAX;
        for (d = 1; d <= g; ++d) {
            const uint32_t w = (uint32_t)(H >> (5u * d - 4u)) & 31u;
            if (w > SKP_MAX_RESIDUAL_BITS)
                return UINT64_MAX;
            bits += (uint64_t)counts[d] * comps * w;
        }
        return bits;
    }
    {
        const uint32_t w = (uint32_t)(H >> 1) & 31u;
        const uint64_t mask = H >> 6;
        /* Frames 1 .. L may be keys, none past the clip's end. */
        const uint64_t inner = ((uint64_t)1 << (S - 1u)) - 1u;
        const uint64_t allowed = L >= S ? inner : (((uint64_t)1 << L) - 1u) & inner;

        if (w > SKP_MAX_RESIDUAL_BITS || (mask & ~allowed))
            return UINT64_MAX;
        return (uint64_t)skr_popcount((uint32_t)mask) * comps * w;
    }
}

static uint64_t skr_key_block_end(const skr_clip_stream *st)
{
    const uint64_t bits =
        32u * (uint64_t)st->segment_count + ((uint64_t)st->segment_count + 1u) * st->row_bits;
    return (bits + 7u) / 8u;
}

/* L, the real intervals of segment s. */
static uint32_t skr_segment_length(const skr_clip_stream *st, uint32_t frame_count, uint32_t s)
{
    const uint32_t S = 1u << st->log2;
    const uint32_t left = frame_count - 1u - s * S;
    return left < S ? left : S;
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
        const uint64_t bits =
            32u * (uint64_t)st->segment_count + ((uint64_t)st->segment_count + 1u) * st->row_bits;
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
            skr_level_counts(g, L, counts);
            for (t = 0; t < track_count; ++t) {
                uint64_t hat, bits;
                if (tracks[t].encoding != SKP_TRACK_QUANTIZED)
                    continue;
                hat = headers + ((uint64_t)slot++ * st->segment_count + s) * st->header_bytes;
                bits = skr_header_bits(skr_le(p + hat, st->header_bytes), g, L,
                                       tracks[t].data->comps, counts);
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

/* ---- sampling ------------------------------------------------------------ */

/* Where one sample time is in a clip's stream, for all its quantized
 * tracks: the segment, the two frames in it, and the running data offset. */
typedef struct skr_cursor {
    const uint8_t *p;
    uint64_t row0, row1;    /* bit offsets of key rows s and s + 1 */
    const uint8_t *headers; /* the first track's header for this segment */
    uint64_t header_stride; /* bytes from one track's headers to the next's */
    uint64_t data;          /* bit offset of the next quantized track's data */
    uint32_t g, S, hb;
    uint64_t hb_mask;
    uint32_t u0, u1; /* frames of the two samples, 0 .. S */
    int segments;    /* the clip has segments (more than one frame) */
    uint32_t counts[SKP_MAX_SEGMENT_LOG2 + 1];
} skr_cursor;

static void skr_cursor_open(const skr_clip *clip, uint32_t f, skr_cursor *cur)
{
    const skr_clip_stream *st = clip->stream;
    const uint32_t last = clip->frame_count - 1u;
    const uint32_t f1 = f < last ? f + 1u : last;
    uint32_t s = 0;

    cur->p = st->bytes;
    cur->g = st->log2;
    cur->S = 1u << st->log2;
    cur->hb = st->header_bytes;
    cur->hb_mask = cur->hb >= 8 ? ~(uint64_t)0 : (((uint64_t)1 << (8u * cur->hb)) - 1u);
    cur->segments = st->segment_count > 0;
    if (st->segment_count == 0) {
        cur->u0 = cur->u1 = 0;
        cur->row0 = cur->row1 = 0;
        cur->headers = st->bytes;
        cur->header_stride = 0;
        cur->data = 0;
        memset(cur->counts, 0, sizeof cur->counts);
        return;
    }
    s = f >> st->log2;
    if (s >= st->segment_count)
        s = st->segment_count - 1u;
    cur->u0 = f - (s << st->log2);
    cur->u1 = cur->u0 + (f1 - f);
    cur->row0 = 32u * (uint64_t)st->segment_count + (uint64_t)s * st->row_bits;
    cur->row1 = cur->row0 + st->row_bits;
    cur->headers = st->bytes + skr_key_block_end(st) + (uint64_t)s * st->header_bytes;
    cur->header_stride = (uint64_t)st->segment_count * st->header_bytes;
    cur->data = 8u * (uint64_t)skr_u32(st->bytes + 4 * (size_t)s);
    skr_level_counts(st->log2, skr_segment_length(st, clip->frame_count, s), cur->counts);
}

#if defined(__GNUC__) || defined(__clang__)
#define SKR_INLINE static inline __attribute__((always_inline))
#else
#define SKR_INLINE static inline
#endif

/* A lattice point: up to four indices. */
typedef struct skr_i4 {
    int32_t v[4];
} skr_i4;

/* comps fields of w bits (w <= 25) one after the other at bit offset bit. */
SKR_INLINE skr_i4 skr_readn(const uint8_t *p, uint64_t bit, uint32_t w, uint32_t comps)
{
    const uint64_t m = ((uint64_t)1 << w) - 1u;
    skr_i4 r = {{0, 0, 0, 0}};
    uint64_t v;
    uint32_t c;

    memcpy(&v, p + (bit >> 3), sizeof v);
    v >>= (bit & 7u);
    if (w * comps <= 56u) {
        for (c = 0; c < comps; ++c)
            r.v[c] = (int32_t)((v >> (c * w)) & m);
        return r;
    }
    r.v[0] = (int32_t)(v & m);
    for (c = 1; c < comps; ++c)
        r.v[c] = (int32_t)skr_bits(p, bit + (uint64_t)c * w, w);
    return r;
}

SKR_INLINE int32_t skr_clamp(int32_t n, int32_t top)
{
    return n < 0 ? 0 : (n > top ? top : n);
}

/* The residuals of w bits at bit (none for w = 0), less their offset. */
SKR_INLINE skr_i4 skr_residuals(const uint8_t *p, uint64_t bit, uint32_t w, uint32_t comps)
{
    skr_i4 r = {{0, 0, 0, 0}};
    uint32_t c;

    if (w) {
        const int32_t half = (int32_t)1 << (w - 1u);
        r = skr_readn(p, bit, w, comps);
        for (c = 0; c < comps; ++c)
            r.v[c] -= half;
    }
    return r;
}

/* floor(a / 2^g) for any sign of a; |a| < 2^30. */
SKR_INLINE int32_t skr_floor_shift32(int32_t a, uint32_t g)
{
    const int32_t d = (int32_t)1 << g;
    return a >= 0 ? a >> g : -((-a + d - 1) >> g);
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

/* Lattice positions (real in keys mode) of frames u0 and u1 = u0 or
 * u0 + 1 (0 .. S) of a segment whose header is H and data starts at bit.
 * Returns the bits of the track's data in the segment (skr_data_bits), so
 * that the walk down the levels is not made twice. */
SKR_INLINE uint64_t skr_positions(const skr_cursor *cur, uint64_t H, uint64_t bit, const skr_i4 *K0,
                                  const skr_i4 *K1, int32_t top, uint32_t comps, uint32_t u0,
                                  uint32_t u1, float n0[4], float n1[4])
{
    const uint8_t *p = cur->p;
    const uint32_t S = cur->S, g = cur->g;
    uint32_t c;

    if (!(H & 1u)) {
        /* Down the levels from the keys: the node m between a and a + 2 half
         * at each level; both frames follow it until one is m. */
        skr_i4 lo = *K0, hi = *K1, a0 = u0 ? *K1 : *K0, a1 = u1 ? *K1 : *K0;
        int open0 = u0 != 0 && u0 != S, open1 = u1 != 0 && u1 != S;
        uint32_t a = 0, half = S, d;
        uint64_t level = bit;

        for (d = 1; d <= g && (open0 | open1); ++d) {
            const uint32_t w = (uint32_t)(H >> (5u * d - 4u)) & 31u;
            const skr_i4 r =
                skr_residuals(p, level + (uint64_t)(a >> (g - d + 1u)) * comps * w, w, comps);
            skr_i4 mid;
            uint32_t m;

            half >>= 1;
            m = a + half;
            for (c = 0; c < comps; ++c)
                mid.v[c] = skr_clamp(((lo.v[c] + hi.v[c]) >> 1) + r.v[c], top);
            level += (uint64_t)cur->counts[d] * comps * w;
            if (open0 && u0 == m) {
                a0 = mid;
                open0 = 0;
            }
            if (open1 && u1 == m) {
                a1 = mid;
                open1 = 0;
            }
            /* The frame still open decides the side (both agree while both
             * are open: they are adjacent and neither is m). */
            if ((open0 ? u0 : u1) < m) {
                hi = mid;
            } else {
                lo = mid;
                a = m;
            }
        }
        for (; d <= g; ++d)
            level += (uint64_t)cur->counts[d] * comps * ((uint32_t)(H >> (5u * d - 4u)) & 31u);
        for (c = 0; c < comps; ++c) {
            n0[c] = (float)a0.v[c];
            n1[c] = (float)a1.v[c];
        }
        return level - bit;
    }
    {
        /* Keys: the track's keys pk <= u0 < qk of the segment (u1 <= qk). */
        const uint32_t w = (uint32_t)(H >> 1) & 31u;
        const uint32_t mask = (uint32_t)(H >> 6) & skr_inner_mask(S);
        /* Bit j - 1 of mask is frame j: frames 1 .. u0 are at or before u0. */
        const uint32_t upto = u0 ? mask & (((uint32_t)2u << (u0 - 1u)) - 1u) : 0u;
        const uint32_t after = u0 < S - 1u ? mask >> u0 : 0u; /* bit 0: frame u0 + 1 */
        const uint32_t nupto = skr_popcount(upto);
        uint32_t pk = 0, qk = S;
        skr_i4 np = *K0, nq = *K1;

        if (upto) {
            const skr_i4 r = skr_residuals(p, bit + (uint64_t)(nupto - 1u) * comps * w, w, comps);
            pk = skr_highest_bit(upto) + 1u;
            for (c = 0; c < comps; ++c)
                np.v[c] = skr_clamp(
                    K0->v[c] + skr_floor_shift32((K1->v[c] - K0->v[c]) * (int32_t)pk, g) + r.v[c],
                    top);
        }
        if (after) {
            const skr_i4 r = skr_residuals(p, bit + (uint64_t)nupto * comps * w, w, comps);
            qk = u0 + 1u + skr_lowest_bit(after);
            for (c = 0; c < comps; ++c)
                nq.v[c] = skr_clamp(
                    K0->v[c] + skr_floor_shift32((K1->v[c] - K0->v[c]) * (int32_t)qk, g) + r.v[c],
                    top);
        }
        {
            const float span = (float)(qk - pk);
            const float t0 = (float)(u0 - pk) / span, t1 = (float)(u1 - pk) / span;
            for (c = 0; c < comps; ++c) {
                const float dn = (float)(nq.v[c] - np.v[c]);
                n0[c] = (float)np.v[c] + dn * t0;
                n1[c] = u1 == qk ? (float)nq.v[c] : (float)np.v[c] + dn * t1;
            }
        }
        return (uint64_t)skr_popcount(mask) * comps * w;
    }
}

/* The value at lattice position n: 3 floats, or for a rotation (x, y, z, w)
 * with w rebuilt unless it is stored (in the track's own frame, not
 * normalised). */
SKR_INLINE void skr_value(const skr_track_data *d, uint8_t kind, const float n[4], float out[4])
{
    out[0] = ((float)d->base[0] + n[0]) * d->step;
    out[1] = ((float)d->base[1] + n[1]) * d->step;
    out[2] = ((float)d->base[2] + n[2]) * d->step;
    if (kind == SKP_TRACK_ROTATION) {
        if (d->comps == 4) {
            out[3] = ((float)d->base[3] + n[3]) * d->step;
        } else {
            const float len2 = out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
            out[3] = len2 < 1.0f ? sqrtf(1.0f - len2) : 0.0f;
        }
    }
}

/* a + (b - a) t per component; rotations along the shortest arc, not
 * normalised. */
SKR_INLINE void skr_mix(uint8_t kind, const float a[4], const float b[4], float t, float out[4])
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

/* Data bits of a track's segment, from its (checked) header. */
SKR_INLINE uint64_t skr_data_bits(const skr_cursor *cur, uint64_t H, uint32_t comps)
{
    uint64_t bits = 0;
    uint32_t d;

    if (H & 1u)
        return (uint64_t)skr_popcount((uint32_t)(H >> 6) & skr_inner_mask(cur->S)) * comps *
               ((uint32_t)(H >> 1) & 31u);
    for (d = 1; d <= cur->g; ++d)
        bits += (uint64_t)cur->counts[d] * comps * ((uint32_t)(H >> (5u * d - 4u)) & 31u);
    return bits;
}

/* The positions of frames u0, u1 of a quantized track with comps
 * components; cur->data moves past its data. */
SKR_INLINE void skr_track_positions(skr_cursor *cur, const skr_track_data *d, uint32_t comps,
                                    uint32_t u1, float n0[4], float n1[4])
{
    const uint32_t kb = d->key_bits;
    const int32_t top = (int32_t)(((uint32_t)1 << kb) - 1u);
    const skr_i4 K0 = skr_readn(cur->p, cur->row0 + d->key_offset, kb, comps);
    uint32_t c;

    if (cur->segments) {
        const skr_i4 K1 = skr_readn(cur->p, cur->row1 + d->key_offset, kb, comps);
        uint64_t raw, H;
        memcpy(&raw, cur->headers + (size_t)d->slot * cur->header_stride, sizeof raw);
        H = raw & cur->hb_mask;
        cur->data += skr_positions(cur, H, cur->data, &K0, &K1, top, comps, cur->u0, u1, n0, n1);
        return;
    }
    for (c = 0; c < comps; ++c)
        n0[c] = n1[c] = (float)K0.v[c];
}

/* Samples f and f + 1 of a quantized track blended by frac; cur->data
 * moves past its data. */
static void skr_quantized(const skr_pack *pack, const skr_track *track, skr_cursor *cur, float frac,
                          float out[4])
{
    const skr_track_data *d = track->data;
    const uint32_t u1 = frac > 0.0f ? cur->u1 : cur->u0;
    float n0[4], n1[4], a[4];

    if (d->comps == 4)
        skr_track_positions(cur, d, 4, u1, n0, n1);
    else
        skr_track_positions(cur, d, 3, u1, n0, n1);
    skr_value(d, track->kind, n0, a);
    if (u1 != cur->u0) {
        /* For rotations the nlerp of the two samples: each is unit already
         * (w rebuilt) or is normalised below with the blend, and turning
         * both into the bind frame changes neither their dot product nor
         * the blend's direction, so the bind rotation is applied once. */
        float b[4];
        skr_value(d, track->kind, n1, b);
        if (track->kind == SKP_TRACK_ROTATION && d->comps == 4) {
            skr_quat_normalize_fi(a, a);
            skr_quat_normalize_fi(b, b);
        }
        skr_mix(track->kind, a, b, frac, a);
    }
    if (track->kind == SKP_TRACK_ROTATION) {
        if (d->flags & SKP_TRACK_RELATIVE_TO_BIND) {
            float r[4];
            skr_quat_mul_i(r, pack->joints[track->joint].rotation, a);
            memcpy(a, r, sizeof r);
        }
        skr_quat_normalize_fi(a, a);
    }
    memcpy(out, a, sizeof a);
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

static void skr_store(skr_transform *x, uint8_t kind, const float v[4])
{
    switch (kind) {
    case SKP_TRACK_TRANSLATION:
        memcpy(x->translation, v, sizeof x->translation);
        break;
    case SKP_TRACK_ROTATION:
        memcpy(x->rotation, v, sizeof x->rotation);
        break;
    default:
        memcpy(x->scale, v, sizeof x->scale);
        break;
    }
}

/* A track whose data a hand-made pack may lack (a loaded one never). */
static int skr_track_usable(const skr_pack *pack, const skr_clip *clip, const skr_track *track)
{
    return track->data && track->joint < pack->joint_count &&
           track->kind >= SKP_TRACK_TRANSLATION && track->kind <= SKP_TRACK_SCALE &&
           (track->encoding != SKP_TRACK_QUANTIZED || clip->stream);
}

void skr_clip_decode_all(const skr_pack *pack, const skr_clip *clip, uint32_t f, float frac,
                         skr_transform *output, uint32_t output_count)
{
    skr_cursor cur;
    uint32_t i;

    if (clip->stream)
        skr_cursor_open(clip, f, &cur);
    for (i = 0; i < clip->track_count; ++i) {
        const skr_track *track = &clip->tracks[i];
        float v[4];

        if (!skr_track_usable(pack, clip, track) || track->joint >= output_count)
            continue;
        if (track->encoding == SKP_TRACK_QUANTIZED)
            skr_quantized(pack, track, &cur, frac, v);
        else
            skr_float_track(clip, track, f, frac, v);
        skr_store(&output[track->joint], track->kind, v);
    }
}

void skr_clip_decode_track(const skr_pack *pack, const skr_clip *clip, uint32_t track_index,
                           uint32_t f, float frac, float *out)
{
    const skr_track *track = &clip->tracks[track_index];
    float v[4] = {0.0f, 0.0f, 0.0f, 1.0f};

    if (skr_track_usable(pack, clip, track)) {
        if (track->encoding == SKP_TRACK_QUANTIZED) {
            skr_cursor cur;
            uint32_t i;
            skr_cursor_open(clip, f, &cur);
            /* The data of the quantized tracks before this one. */
            for (i = 0; i < track_index; ++i) {
                const skr_track *t = &clip->tracks[i];
                if (t->encoding == SKP_TRACK_QUANTIZED && skr_track_usable(pack, clip, t)) {
                    float skip[4];
                    skr_quantized(pack, t, &cur, 0.0f, skip);
                }
            }
            skr_quantized(pack, track, &cur, frac, v);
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
    total = ((uint64_t)st->segment_count + 1u) * t->data->comps * t->data->key_bits;
    for (s = 0; s < st->segment_count; ++s) {
        skr_cursor cur;
        uint64_t raw;
        skr_cursor_open(clip, s << st->log2, &cur);
        memcpy(&raw, cur.headers + (size_t)t->data->slot * cur.header_stride, sizeof raw);
        total += 8u * cur.hb + skr_data_bits(&cur, raw & cur.hb_mask, t->data->comps);
    }
    *bits = total;
    return SKR_OK;
}
