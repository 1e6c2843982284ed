/* test_clip_decode_ref.c - the clip decoder (skr_clip_decode.c), which
 * walks the levels once per call and runs the float steps of rotations four
 * tracks at a time, against a straightforward reference decoder written
 * here from formats/pack.md ("Quantized tracks"): each segment rebuilt
 * frame by frame, level by level or key by key, with 64-bit integers and
 * bit-by-bit reads, then the value steps the converter's encoder measures
 * its error with (tools/skelconv/skc_anim_encode.c, frame_sample: (base +
 * n) * step, w rebuilt, the bind rotation, skr_quat_normalize_f). At every
 * whole sample the decoder must give the same bits; between samples the
 * reference blend (in double) within float rounding. On baked/sample-2.0.pack,
 * sample-2.1.pack and sample-2.2.pack (made by skelconv) and on packs from the test pack builder
 * with many tracks (more than one batch), every segment length, both segment modes, three- and
 * four-component, relative and absolute rotations, scale tracks, float tracks among quantized ones,
 * tracks with and without width shifts (2.1), clips whose last segment ends at their last frame
 * (2.1), and clips of 1 and 2 frames.
 *
 * White-box: it reads the clip's stream and track records through the
 * runtime's private skr_clip_internal.h, and calls skr_clip_decode_all()
 * at exact frames. Extra pack files given on the command line are checked
 * the same way (the seed characters' packs, for instance; never
 * committed). */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr_clip_internal.h"
#include "skr_math.h"
#include "test_check.h"
#include "test_pack_builder.h"

/* ---- the reference decoder ------------------------------------------------ */

typedef struct ref_stats {
    uint64_t levels, keys, between_keys, four, relative, samples, blends;
} ref_stats;

static uint64_t ref_field(const uint8_t *p, uint64_t bit, uint32_t w)
{
    uint64_t v = 0;
    for (uint32_t j = 0; j < w; ++j)
        v |= (uint64_t)((p[(bit + j) >> 3] >> ((bit + j) & 7u)) & 1u) << j;
    return v;
}

static int64_t ref_floor_div(int64_t a, int64_t d)
{
    int64_t q = a / d;
    if (a % d != 0 && a < 0)
        --q;
    return q;
}

static int64_t ref_clamp(int64_t n, uint32_t b)
{
    const int64_t top = ((int64_t)1 << b) - 1;
    return n < 0 ? 0 : (n > top ? top : n);
}

static int64_t ref_residual(const uint8_t *p, uint64_t bit, uint32_t w)
{
    return w ? (int64_t)ref_field(p, bit, w) - ((int64_t)1 << (w - 1)) : 0;
}

/* The bits of component c's indices: key_bits less its key shift (2.1),
 * at least 0. */
static uint32_t ref_key_bits(const skr_track_data *d, uint32_t c)
{
    const uint32_t s = (d->key_shifts >> (4u * c)) & 15u;
    return d->key_bits > s ? d->key_bits - s : 0u;
}

/* The bits of a track's indices in a key row, and where component c's
 * start among them. */
static uint32_t ref_key_offset(const skr_track_data *d, uint32_t c)
{
    uint32_t bits = 0;
    for (uint32_t k = 0; k < c; ++k)
        bits += ref_key_bits(d, k);
    return bits;
}

typedef struct ref_layout {
    const uint8_t *p;
    uint32_t F, g, S, N, R, hb;
    int short_end;    /* clip flag bit 1 (2.1) */
    int closing;      /* clip flag bit 2 (2.2): closing widths after the segment offsets */
    uint64_t rows;    /* bit of key row 0 */
    uint64_t RN;      /* bits of key row N */
    uint64_t headers; /* byte offset of the header block */
} ref_layout;

/* Clip flag bit 2 (2.2): the bits of components 0 .. c - 1's residuals in
 * key row N for closing width v: v each, none where the indices take no
 * bits. */
static uint64_t ref_closing_bits(const skr_track_data *d, uint32_t v, uint32_t c)
{
    uint64_t bits = 0;
    for (uint32_t k = 0; k < c; ++k)
        bits += ref_key_bits(d, k) ? v : 0u;
    return bits;
}

/* Clip flag bit 2 (2.2): the closing width of the quantized track in slot
 * slot, read from the stream. */
static uint32_t ref_closing(const ref_layout *l, uint32_t slot)
{
    return l->closing ? l->p[4u * l->N + slot] : 0u;
}

static ref_layout ref_layout_of(const skr_clip *clip)
{
    ref_layout l;
    l.p = clip->stream->bytes;
    l.F = clip->frame_count;
    l.short_end = (clip->flags & SKP_CLIP_SHORT_END) != 0;
    l.g = clip->stream->log2;
    l.S = 1u << l.g;
    l.N = l.F > 1 ? (l.F - 2u) / l.S + 1u : 0u;
    l.closing = (clip->flags & SKP_CLIP_CLOSING_KEY) != 0;
    l.R = 0;
    l.RN = 0;
    uint32_t Q = 0;
    for (uint32_t t = 0; t < clip->track_count; ++t) {
        const skr_track *tr = &clip->tracks[t];
        if (tr->encoding == SKP_TRACK_QUANTIZED)
            ++Q;
    }
    for (uint32_t t = 0, slot = 0; t < clip->track_count; ++t) {
        const skr_track *tr = &clip->tracks[t];
        if (tr->encoding != SKP_TRACK_QUANTIZED)
            continue;
        const uint32_t bits = ref_key_offset(tr->data, tr->data->comps);
        const uint32_t v = ref_closing(&l, slot++);
        l.R += bits;
        l.RN += v ? ref_closing_bits(tr->data, v, tr->data->comps) : bits;
    }
    l.rows = 32u * (uint64_t)l.N + (l.closing ? 8u * ((Q + 3u) / 4u * 4u) : 0u);
    l.hb = SKP_SEGMENT_HEADER_BYTES(l.g);
    l.headers = (l.rows + (uint64_t)l.N * l.R + l.RN + 7u) / 8u;
    return l;
}

static uint64_t ref_header(const ref_layout *l, uint32_t slot, uint32_t s)
{
    uint64_t H = 0;
    for (uint32_t k = 0; k < l->hb; ++k)
        H |= (uint64_t)l->p[l->headers + ((uint64_t)slot * l->N + s) * l->hb + k] << (8 * k);
    return H;
}

static uint32_t ref_length(const ref_layout *l, uint32_t s)
{
    const uint32_t left = l->F - 1u - s * l->S;
    return left < l->S ? left : l->S;
}

/* Segment s's end: frame S, or, with clip flag bit 1, frame L of the last
 * segment (the clip's last frame, whose indices are key N's). */
static uint32_t ref_end(const ref_layout *l, uint32_t s)
{
    const uint32_t L = ref_length(l, s);
    return l->short_end && s + 1u == l->N ? L : l->S;
}

/* The nodes of level h stored in a segment of L real intervals that ends
 * at frame end: those a real frame needs (2 i h < L) before the end. */
static uint32_t ref_level_count(uint32_t h, uint32_t L, uint32_t end)
{
    uint32_t i = 0;
    while (2u * i * h < L && (2u * i + 1u) * h < end)
        ++i;
    return i;
}

/* The width of component c's residuals where the header says w: w less
 * the track's shift for c (2.1), at least 0. */
static uint32_t ref_width(const skr_track_data *d, uint32_t c, uint32_t w)
{
    const uint32_t s = (d->shifts >> (4u * c)) & 15u;
    return w > s ? w - s : 0u;
}

/* Bits of one node's residuals, all components. */
static uint64_t ref_node_bits(const skr_track_data *d, uint32_t w)
{
    uint64_t bits = 0;
    for (uint32_t c = 0; c < d->comps; ++c)
        bits += ref_width(d, c, w);
    return bits;
}

/* Bits of data of track d with header H in a segment of L real
 * intervals that ends at frame end. */
static uint64_t ref_bits(const ref_layout *l, uint64_t H, const skr_track_data *d, uint32_t L,
                         uint32_t end)
{
    uint64_t bits = 0;
    if (H & 1u) {
        for (uint32_t j = 1; j < l->S; ++j)
            bits += (H >> (5u + j)) & 1u;
        return bits * ref_node_bits(d, (uint32_t)(H >> 1) & 31u);
    }
    for (uint32_t level = 1; level <= l->g; ++level) {
        const uint32_t h = l->S >> level;
        bits += (uint64_t)ref_level_count(h, L, end) *
                ref_node_bits(d, (uint32_t)(H >> (5u * level - 4u)) & 31u);
    }
    return bits;
}

/* The lattice position (real between keys) of quantized track ti at frame
 * f. */
static void ref_position(const skr_clip *clip, uint32_t ti, uint32_t f, float pos[4], ref_stats *st)
{
    const ref_layout l = ref_layout_of(clip);
    const skr_track_data *d = clip->tracks[ti].data;
    const uint32_t C = d->comps;
    uint32_t slot = 0, koff = 0;
    uint64_t noff = 0; /* the track's offset in key row N */
    for (uint32_t t = 0; t < ti; ++t) {
        if (clip->tracks[t].encoding == SKP_TRACK_QUANTIZED) {
            const skr_track_data *dt = clip->tracks[t].data;
            const uint32_t v = ref_closing(&l, slot);
            ++slot;
            koff += ref_key_offset(dt, dt->comps);
            noff += v ? ref_closing_bits(dt, v, dt->comps) : ref_key_offset(dt, dt->comps);
        }
    }
    if (l.N == 0) {
        for (uint32_t c = 0; c < C; ++c)
            pos[c] = (float)ref_field(l.p, koff + ref_key_offset(d, c), ref_key_bits(d, c));
        return;
    }
    uint32_t s = f / l.S;
    if (s >= l.N)
        s = l.N - 1u;
    const uint32_t u = f - s * l.S, L = ref_length(&l, s), end = ref_end(&l, s);
    int64_t K0[4], K1[4];
    const uint32_t v = s + 1u == l.N ? ref_closing(&l, slot) : 0u;
    for (uint32_t c = 0; c < C; ++c) {
        const uint32_t at = koff + ref_key_offset(d, c), bc = ref_key_bits(d, c);
        K0[c] = (int64_t)ref_field(l.p, l.rows + (uint64_t)s * l.R + at, bc);
        if (s + 1u < l.N || !l.closing) {
            K1[c] = (int64_t)ref_field(l.p, l.rows + (uint64_t)(s + 1u) * l.R + at, bc);
        } else if (!v) {
            K1[c] = (int64_t)ref_field(
                l.p, l.rows + (uint64_t)l.N * l.R + noff + ref_key_offset(d, c), bc);
        } else {
            /* Key 0 plus a residual of v bits, clamped into the range. */
            const int64_t first = (int64_t)ref_field(l.p, l.rows + at, bc);
            const int64_t top = ((int64_t)1 << bc) - 1;
            int64_t n =
                first +
                ref_residual(l.p, l.rows + (uint64_t)l.N * l.R + noff + ref_closing_bits(d, v, c),
                             bc ? v : 0u);
            K1[c] = n < 0 ? 0 : n > top ? top : n;
        }
    }
    uint64_t bit = 0;
    for (uint32_t k = 0; k < 4; ++k)
        bit |= (uint64_t)l.p[4u * s + k] << (8 * k);
    bit *= 8u;
    for (uint32_t t = 0, q = 0; t < ti; ++t) {
        if (clip->tracks[t].encoding == SKP_TRACK_QUANTIZED) {
            bit += ref_bits(&l, ref_header(&l, q, s), clip->tracks[t].data, L, end);
            ++q;
        }
    }
    const uint64_t H = ref_header(&l, slot, s);
    int64_t n[33][4];
    int known[33] = {0};
    memcpy(n[0], K0, sizeof K0);
    /* From the segment's end on, every frame is the end key. */
    for (uint32_t p = end; p <= l.S; ++p) {
        memcpy(n[p], K1, sizeof K1);
        known[p] = 1;
    }
    known[0] = 1;
    if (!(H & 1u)) {
        ++st->levels;
        for (uint32_t dd = 1; dd <= l.g; ++dd) {
            const uint32_t w = (uint32_t)(H >> (5u * dd - 4u)) & 31u, h = l.S >> dd;
            const uint32_t count = ref_level_count(h, L, end);
            for (uint32_t i = 0; i < count; ++i) {
                const uint32_t m = (2u * i + 1u) * h;
                CHECK(known[m - h] && known[m + h], "node %u's parents are known", m);
                for (uint32_t c = 0; c < C; ++c) {
                    const uint32_t wc = ref_width(d, c, w);
                    n[m][c] = ref_clamp(ref_floor_div(n[m - h][c] + n[m + h][c], 2) +
                                            ref_residual(l.p, bit, wc),
                                        ref_key_bits(d, c));
                    bit += wc;
                }
                known[m] = 1;
            }
        }
        CHECK(known[u], "frame %u is reached", u);
        for (uint32_t c = 0; c < C; ++c)
            pos[c] = (float)n[u][c];
        return;
    }
    ++st->keys;
    {
        const uint32_t w = (uint32_t)(H >> 1) & 31u;
        for (uint32_t j = 1; j < l.S; ++j) {
            if (!((H >> (5u + j)) & 1u))
                continue;
            for (uint32_t c = 0; c < C; ++c) {
                const uint32_t wc = ref_width(d, c, w);
                n[j][c] = ref_clamp(K0[c] + ref_floor_div((K1[c] - K0[c]) * (int64_t)j, l.S) +
                                        ref_residual(l.p, bit, wc),
                                    ref_key_bits(d, c));
                bit += wc;
            }
            known[j] = 1;
        }
        if (known[u]) {
            for (uint32_t c = 0; c < C; ++c)
                pos[c] = (float)n[u][c];
            return;
        }
        uint32_t p = u, q = u;
        while (!known[p])
            --p;
        while (!known[q])
            ++q;
        ++st->between_keys;
        /* The reals n_p + (n_q - n_p) (u - p) / (q - p), in the encoder's
         * float operations. */
        const float t = (float)(u - p) / (float)(q - p);
        for (uint32_t c = 0; c < C; ++c)
            pos[c] = (float)n[p][c] + (float)(n[q][c] - n[p][c]) * t;
    }
}

/* The value of track ti at frame f in the track's own frame (w rebuilt),
 * and the sample, as the encoder computes them. */
static void ref_value(const skr_pack *pack, const skr_clip *clip, uint32_t ti, uint32_t f,
                      float value[4], float sample[4], ref_stats *st)
{
    const skr_track *tr = &clip->tracks[ti];
    const skr_track_data *d = tr->data;
    float pos[4] = {0, 0, 0, 0};
    if (tr->encoding != SKP_TRACK_QUANTIZED) {
        const uint32_t comps = tr->kind == SKP_TRACK_ROTATION ? 4u : 3u;
        const float *v = d->floats + (tr->encoding == SKP_TRACK_UNIFORM ? (size_t)f * comps : 0u);
        memcpy(value, v, comps * sizeof(float));
        memcpy(sample, v, comps * sizeof(float));
        return;
    }
    ref_position(clip, ti, f, pos, st);
    for (uint32_t c = 0; c < 3; ++c)
        value[c] = ((float)d->base[c] + pos[c]) * d->step;
    if (tr->kind != SKP_TRACK_ROTATION) {
        memcpy(sample, value, 3 * sizeof(float));
        return;
    }
    if (d->comps == 4) {
        value[3] = ((float)d->base[3] + pos[3]) * d->step;
        ++st->four;
    } else {
        const float len2 = value[0] * value[0] + value[1] * value[1] + value[2] * value[2];
        value[3] = len2 < 1.0f ? sqrtf(1.0f - len2) : 0.0f;
    }
    memcpy(sample, value, 4 * sizeof(float));
    if (d->flags & SKP_TRACK_RELATIVE_TO_BIND) {
        skr_quat_mul(sample, pack->joints[tr->joint].rotation, value);
        ++st->relative;
    }
    skr_quat_normalize_f(sample, sample);
}

static void ref_normalize_d(double q[4])
{
    const double len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int c = 0; c < 4; ++c)
        q[c] = len > 0.0 ? q[c] / len : (c == 3 ? 1.0 : 0.0);
}

/* The blend of frames f and f + 1 at t (in double): along the shortest arc
 * in the track's frame (a four-component sample normalised first), then the
 * bind rotation; linear for translations and scales. */
static void ref_blend(const skr_pack *pack, const skr_clip *clip, uint32_t ti, const float va[4],
                      const float vb[4], float t, double out[4])
{
    const skr_track *tr = &clip->tracks[ti];
    if (tr->kind != SKP_TRACK_ROTATION) {
        for (int c = 0; c < 3; ++c)
            out[c] = (double)va[c] + ((double)vb[c] - (double)va[c]) * (double)t;
        return;
    }
    double a[4], b[4], dot = 0.0;
    for (int c = 0; c < 4; ++c) {
        a[c] = va[c];
        b[c] = vb[c];
    }
    if (tr->encoding != SKP_TRACK_QUANTIZED || tr->data->comps == 4) {
        ref_normalize_d(a);
        ref_normalize_d(b);
    }
    for (int c = 0; c < 4; ++c)
        dot += a[c] * b[c];
    for (int c = 0; c < 4; ++c)
        out[c] = (1.0 - t) * a[c] + (dot < 0.0 ? -t : t) * b[c];
    if (tr->encoding == SKP_TRACK_QUANTIZED && (tr->data->flags & SKP_TRACK_RELATIVE_TO_BIND)) {
        const float *q = pack->joints[tr->joint].rotation;
        const double r[4] = {
            q[3] * out[0] + q[0] * out[3] + q[1] * out[2] - q[2] * out[1],
            q[3] * out[1] - q[0] * out[2] + q[1] * out[3] + q[2] * out[0],
            q[3] * out[2] + q[0] * out[1] - q[1] * out[0] + q[2] * out[3],
            q[3] * out[3] - q[0] * out[0] - q[1] * out[1] - q[2] * out[2],
        };
        memcpy(out, r, sizeof r);
    }
    ref_normalize_d(out);
}

/* ---- the decoder against it ------------------------------------------------ */

static const float *pose_slot(const skr_transform *x, uint8_t kind)
{
    return kind == SKP_TRACK_TRANSLATION ? x->translation
           : kind == SKP_TRACK_ROTATION  ? x->rotation
                                         : x->scale;
}

/* Float rounding of a blended component: a few ulps of the largest value
 * the track can take. */
static double blend_tolerance(const skr_track *tr, const double ref[4], int comps)
{
    double big = 1.0;
    if (tr->kind != SKP_TRACK_ROTATION) {
        big = 0.0;
        for (int c = 0; c < comps; ++c)
            big = fmax(big, fabs(ref[c]));
        if (tr->encoding == SKP_TRACK_QUANTIZED) {
            const skr_track_data *d = tr->data;
            for (int c = 0; c < 3; ++c)
                big = fmax(big, (fabs((double)d->base[c]) + ldexp(1.0, (int)d->key_bits)) *
                                    (double)d->step);
        }
    }
    return 8.0 * FLT_EPSILON * big + 1e-30;
}

/* Every frame of every clip, then random times between them. */
static void check_pack(const skr_pack *pack, const char *what, ref_stats *st)
{
    const uint32_t J = pack->joint_count;
    skr_transform *pose = (skr_transform *)malloc(sizeof(skr_transform) * J);
    skr_transform *part = (skr_transform *)malloc(sizeof(skr_transform) * J);
    skr_transform *bind = (skr_transform *)malloc(sizeof(skr_transform) * J);
    float(*values)[4] = NULL, (*samples)[4] = NULL;
    int whole_bad = 0, blend_bad = 0, part_bad = 0;
    skr_pack_bind_pose(pack, bind, J);
    for (uint32_t ci = 0; ci < pack->clip_count; ++ci) {
        const skr_clip *clip = &pack->clips[ci];
        const uint32_t T = clip->track_count, F = clip->frame_count;
        values = (float(*)[4])realloc(values, sizeof(float[4]) * T * F);
        samples = (float(*)[4])realloc(samples, sizeof(float[4]) * T * F);
        for (uint32_t f = 0; f < F; ++f) {
            for (uint32_t t = 0; t < T; ++t)
                ref_value(pack, clip, t, f, values[f * T + t], samples[f * T + t], st);
            skr_pack_bind_pose(pack, pose, J);
            skr_clip_decode_all(pack, clip, f, 0.0f, pose, J);
            ++st->samples;
            for (uint32_t t = 0; t < T; ++t) {
                const skr_track *tr = &clip->tracks[t];
                const int comps = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
                const float *got = pose_slot(&pose[tr->joint], tr->kind);
                const float *want = samples[f * T + t];
                if (memcmp(got, want, (size_t)comps * sizeof(float)) != 0 && whole_bad++ < 5)
                    printf("  %s: clip %u track %u frame %u: (%.9g %.9g %.9g %.9g), the "
                           "reference (%.9g %.9g %.9g %.9g)\n",
                           what, ci, t, f, got[0], got[1], got[2], comps == 4 ? got[3] : 0.0f,
                           want[0], want[1], want[2], comps == 4 ? want[3] : 0.0f);
            }
            /* Joints past output_count are left alone, the others the same. */
            {
                const uint32_t some = J / 2u;
                skr_pack_bind_pose(pack, part, J);
                skr_clip_decode_all(pack, clip, f, 0.0f, part, some);
                for (uint32_t j = 0; j < J; ++j) {
                    const skr_transform *want = j < some ? &pose[j] : &bind[j];
                    if (memcmp(&part[j], want, sizeof *want) != 0 && part_bad++ < 5)
                        printf("  %s: clip %u frame %u: joint %u with output_count %u\n", what, ci,
                               f, j, some);
                }
            }
        }
        for (uint32_t k = 0; k < 8u * F + 8u && F > 1; ++k) {
            const uint32_t f = (uint32_t)(tc_rand01() * (float)(F - 1));
            const float frac = k == 0 ? 0.5f : tc_rand01();
            const uint32_t f1 = f + 1 < F ? f + 1 : f;
            if (!(frac > 0.0f) || f >= F - 1)
                continue;
            skr_pack_bind_pose(pack, pose, J);
            skr_clip_decode_all(pack, clip, f, frac, pose, J);
            ++st->blends;
            for (uint32_t t = 0; t < T; ++t) {
                const skr_track *tr = &clip->tracks[t];
                const int comps = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
                const float *got = pose_slot(&pose[tr->joint], tr->kind);
                double want[4];
                double tol, err = 0.0;
                ref_blend(pack, clip, t, values[f * T + t], values[f1 * T + t], frac, want);
                tol = blend_tolerance(tr, want, comps);
                for (int c = 0; c < comps; ++c)
                    err = fmax(err, fabs((double)got[c] - want[c]));
                if (!(err <= tol) && blend_bad++ < 5)
                    printf("  %s: clip %u track %u, frame %u + %.6f: off by %.3g (tolerance "
                           "%.3g)\n",
                           what, ci, t, f, frac, err, tol);
            }
        }
    }
    CHECK(whole_bad == 0, "%s: %d whole samples differ from the reference", what, whole_bad);
    CHECK(blend_bad == 0, "%s: %d blends off the reference", what, blend_bad);
    CHECK(part_bad == 0, "%s: %d joints wrong with a short output", what, part_bad);
    free(values);
    free(samples);
    free(pose);
    free(part);
    free(bind);
}

static void print_stats(const char *what, const ref_stats *st)
{
    printf("  %s: %llu whole samples and %llu blends; track samples read: %llu levels, %llu keys "
           "(%llu between keys), %llu four-component, %llu relative\n",
           what, (unsigned long long)st->samples, (unsigned long long)st->blends,
           (unsigned long long)st->levels, (unsigned long long)st->keys,
           (unsigned long long)st->between_keys, (unsigned long long)st->four,
           (unsigned long long)st->relative);
}

/* ---- packs ------------------------------------------------------------------ */

enum { JOINTS = 75, MAX_FRAMES = 71 };

/* A chain of JOINTS joints; every joint has a rotation track (every fifth
 * four-component and turning through more than half a turn, every third
 * relative to its bind rotation), every fourth a translation, every
 * seventh a scale; joint 10's rotation and joint 12's translation are float
 * tracks. 75 rotations: more than one batch of the decoder. */
static skr_pack *build_many(uint32_t frames, uint32_t g, int keys_mode, int short_end, int closing)
{
    static char names[JOINTS][16];
    static float r[JOINTS][MAX_FRAMES][4], tr[JOINTS][MAX_FRAMES][3], sc[JOINTS][MAX_FRAMES][3];
    tpb_joint_desc joints[JOINTS];
    tpb_track_desc tracks[3 * JOINTS];
    uint32_t n = 0;
    for (uint32_t j = 0; j < JOINTS; ++j) {
        const float a = 0.1f * (float)j;
        const float bind[4] = {0.1f * sinf(a), 0.2f * cosf(a), 0.05f, 1.0f};
        snprintf(names[j], sizeof names[j], "j%u", j);
        joints[j].name = names[j];
        joints[j].parent = (int32_t)j - 1;
        joints[j].t[0] = 0.1f;
        joints[j].t[1] = 0.2f;
        joints[j].t[2] = 0.0f;
        skr_quat_normalize(joints[j].r, bind);
        joints[j].s[0] = joints[j].s[1] = joints[j].s[2] = 1.0f;
        for (uint32_t f = 0; f < frames; ++f) {
            const float t = (float)f / 32.0f;
            const float angle = j % 5 == 0 ? 6.0f * t + a : 0.9f * sinf(3.0f * t + a);
            const float axis[3] = {sinf(a), cosf(2.0f * a), 0.5f};
            const float len = sqrtf(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
            const float q[4] = {axis[0] / len * sinf(0.5f * angle),
                                axis[1] / len * sinf(0.5f * angle),
                                axis[2] / len * sinf(0.5f * angle), cosf(0.5f * angle)};
            skr_quat_normalize(r[j][f], q);
            tr[j][f][0] = 0.5f * t + 0.01f * sinf(7.0f * t + a);
            tr[j][f][1] = 1.0f + 0.05f * sinf(9.0f * t);
            tr[j][f][2] = -0.2f * t * t;
            sc[j][f][0] = sc[j][f][1] = sc[j][f][2] = 1.0f + 0.1f * sinf(4.0f * t + a);
        }
        if (j % 4 == 0)
            tracks[n++] = (tpb_track_desc){(uint16_t)j,
                                           SKP_TRACK_TRANSLATION,
                                           j == 12 ? SKP_TRACK_UNIFORM : SKP_TRACK_QUANTIZED,
                                           &tr[j][0][0],
                                           0,
                                           0,
                                           j % 8 == 0 ? 0x303u : 0u,
                                           j % 8 == 0};
        tracks[n++] = (tpb_track_desc){(uint16_t)j,
                                       SKP_TRACK_ROTATION,
                                       j == 10 ? SKP_TRACK_UNIFORM : SKP_TRACK_QUANTIZED,
                                       &r[j][0][0],
                                       j % 3 == 0,
                                       j % 5 == 0,
                                       j % 2 == 0 ? (j % 5 == 0 ? 0x1203u : 0x102u) : 0u,
                                       j % 4 == 0};
        if (j % 7 == 0)
            tracks[n++] = (tpb_track_desc){
                (uint16_t)j, SKP_TRACK_SCALE, SKP_TRACK_QUANTIZED, &sc[j][0][0], 0, 0};
    }
    {
        const tpb_clip_desc clip = {"many",         (float)(frames - 1) / 32.0f,
                                    32.0f,          frames,
                                    SKP_CLIP_LOOP,  0,
                                    tracks,         n,
                                    1.0f / 8192.0f, g,
                                    keys_mode,      short_end,
                                    closing};
        return tpb_load_clips(joints, JOINTS, &clip, 1);
    }
}

static void test_builder_packs(void)
{
    static const uint32_t frame_counts[] = {1, 2, 3, 5, 16, 17, 33, 71};
    ref_stats st = {0};
    int cases = 0;
    printf("the decoder against the reference on builder packs (%u joints)\n", JOINTS);
    for (uint32_t g = 1; g <= SKP_MAX_SEGMENT_LOG2; ++g) {
        for (size_t fc = 0; fc < sizeof frame_counts / sizeof frame_counts[0]; ++fc) {
            for (int variant = 0; variant < 8; ++variant) {
                const int keys = variant & 1, short_end = (variant & 2) != 0;
                const int closing = (variant & 4) != 0;
                char what[96];
                skr_pack *pack = build_many(frame_counts[fc], g, keys, short_end, closing);
                snprintf(what, sizeof what, "g %u, %u frames, %s%s%s", g, frame_counts[fc],
                         keys ? "keys" : "levels", short_end ? ", short end" : "",
                         closing ? ", closing key" : "");
                check_pack(pack, what, &st);
                skr_pack_free(pack);
                ++cases;
            }
        }
    }
    print_stats("builder packs", &st);
    CHECK(st.levels > 0 && st.keys > 0 && st.four > 0 && st.relative > 0,
          "every kind of track sample was read");
}

static void test_file(const char *path, int must_between_keys)
{
    skr_pack *pack = NULL;
    ref_stats st = {0};
    const skr_result r = skr_pack_load_file(path, NULL, &pack);
    CHECK(r == SKR_OK, "%s loads: %s", path, skr_result_str(r));
    if (r != SKR_OK)
        return;
    printf("the decoder against the reference on %s\n", path);
    check_pack(pack, path, &st);
    print_stats(path, &st);
    CHECK(st.samples > 0 && st.levels > 0, "%s has quantized tracks in levels mode", path);
    if (must_between_keys)
        CHECK(st.between_keys > 0, "%s has keys-mode frames between keys", path);
    skr_pack_free(pack);
}

int main(int argc, char **argv)
{
    const char *dir = getenv("SKELCONV_SOURCE_DIR");
    test_builder_packs();
    if (dir) {
        char path[4096];
        snprintf(path, sizeof path, "%s/baked/sample-2.0.pack", dir);
        test_file(path, 1);
        /* 2.1: most of its tracks have width shifts. */
        snprintf(path, sizeof path, "%s/baked/sample-2.1.pack", dir);
        test_file(path, 1);
        /* 2.2: its tracks come from the compact track table. */
        snprintf(path, sizeof path, "%s/baked/sample-2.2.pack", dir);
        test_file(path, 1);
    } else {
        printf("SKIP: SKELCONV_SOURCE_DIR is not set: baked/sample-2.0.pack, sample-2.1.pack and "
               "sample-2.2.pack not checked\n");
    }
    for (int i = 1; i < argc; ++i)
        test_file(argv[i], 0);
    return tc_summary("test_clip_decode_ref");
}
