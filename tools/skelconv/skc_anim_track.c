/*
 * skc_anim_track.c - one track on its lattice (skc_anim_internal.h): the
 * lattice step and origin for a tolerance, the key indices, and each
 * segment in the smaller of its two modes (levels or keys; formats/pack.md,
 * "Quantized tracks"), decoded again exactly as the runtime decodes it so
 * that the error measured on the result is the error of the pack.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_anim_internal.h"

#include <assert.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skr_math.h"

void skc_enc_code_free(skc_enc_code *c)
{
    free(c->res_pool);
    free(c->width_pool);
    free(c->segs);
    free(c->keys);
    memset(c, 0, sizeof(*c));
}

/* ---- the lattice -------------------------------------------------------- */

/* The largest step <= want with four significant bits, which zstd sees as
 * two zero bytes. */
static float round_step(double want)
{
    int e;
    double m = frexp(want, &e); /* want = m * 2^e, m in [0.5, 1) */
    m = floor(m * 32.0) / 32.0;
    return (float)ldexp(m, e);
}

static uint8_t bits_for(int64_t maxn)
{
    uint8_t b = 0;
    while (b < 63 && ((int64_t)1 << b) <= maxn)
        ++b;
    return b;
}

uint8_t skc_enc_residual_width(int64_t lo, int64_t hi)
{
    uint8_t w = 0;
    if (lo == 0 && hi == 0)
        return 0;
    w = 1;
    while (w < 63 && !(lo >= -((int64_t)1 << (w - 1)) && hi < ((int64_t)1 << (w - 1))))
        ++w;
    return w;
}

static int64_t floor_shift(int64_t a, uint32_t g)
{
    const int64_t d = (int64_t)1 << g;
    return a >= 0 ? a / d : -((-a + d - 1) / d);
}

static int64_t clamp_n(int64_t n, uint8_t kb)
{
    const int64_t top = ((int64_t)1 << kb) - 1;
    return n < 0 ? 0 : (n > top ? top : n);
}

/* The value at lattice position n (real between keys) in the track's own
 * frame: 3 floats, or (x, y, z, w) with w rebuilt; as skr_clip_decode.c
 * computes it. */
static void lattice_value(const skc_enc_code *c, uint8_t kind, const float n[4], float out[4])
{
    for (int k = 0; k < 3; ++k)
        out[k] = ((float)c->base[k] + n[k]) * c->step;
    if (kind == SKP_TRACK_ROTATION) {
        if (c->comps == 4) {
            out[3] = ((float)c->base[3] + n[3]) * c->step;
        } else {
            const float len2 = out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
            out[3] = len2 < 1.0f ? sqrtf(1.0f - len2) : 0.0f;
        }
    }
}

/* The sample at a frame t of the way from lattice point na to nb (t = 0:
 * na itself): turned into the bind frame and normalised, exactly as the
 * decoder gives it at a whole sample. */
static void frame_sample(const skc_enc_code *c, uint8_t kind, const float bind[4],
                         const int64_t na[4], const int64_t nb[4], float t, float out[4])
{
    float n[4] = {0.0f, 0.0f, 0.0f, 0.0f}, a[4];
    for (uint32_t k = 0; k < c->comps; ++k)
        n[k] = (float)na[k] + (float)(nb[k] - na[k]) * t;
    lattice_value(c, kind, n, a);
    if (kind == SKP_TRACK_ROTATION) {
        if (c->flags & SKP_TRACK_RELATIVE_TO_BIND) {
            float r[4];
            skr_quat_mul(r, bind, a);
            memcpy(a, r, sizeof(r));
        }
        skr_quat_normalize_f(a, a);
    }
    memcpy(out, a, sizeof(a));
}

/* ---- coding one track ------------------------------------------------------
 * e->x holds the F values to code (xyz of the stored rotation, or the
 * translation or scale), padded to N*S + 1 frames with the last one. */

static int seg_push(skc_enc_seg *sg, int32_t r, uint8_t w, size_t cap)
{
    if (sg->res_count >= cap)
        return -1;
    sg->res[sg->res_count] = r;
    sg->res_width[sg->res_count] = w;
    sg->res_count++;
    sg->bits += w;
    return 0;
}

/* Levels mode of segment s into sg; rec gets the reconstructed indices. */
static void code_levels(skc_enc_clip *e, const skc_enc_code *c, uint32_t s, double delta,
                        skc_enc_seg *sg, int64_t (*rec)[4])
{
    assert(e->C >= 3 && e->C <= 4);
    const uint32_t C = e->C;
    const uint32_t S = e->S, g = e->g, a0 = s * S;
    const uint32_t end = skc_enc_seg_end(e, s);
    sg->keys = 0;
    sg->bits = 0;
    sg->res_count = 0;
    /* Past a short segment's end every frame is the end key. */
    for (uint32_t p = end; p < S; ++p)
        memcpy(rec[a0 + p], rec[a0 + S], sizeof(rec[0]));
    for (uint32_t d = 1; d <= g; ++d) {
        const uint32_t h = S >> d, count = skc_enc_level_count(e, s, d);
        int64_t lo = 0, hi = 0;
        int drop = 1;
        for (uint32_t i = 0; i < count; ++i) {
            const uint32_t m = a0 + (2 * i + 1) * h;
            for (uint32_t k = 0; k < C; ++k) {
                const int64_t pred = floor_shift(rec[m - h][k] + rec[m + h][k], 1);
                const int64_t r = e->n[m][k] - pred;
                lo = r < lo ? r : lo;
                hi = r > hi ? r : hi;
                if (m < e->F && fabs((double)(c->base[k] + pred) * c->step - e->x[m][k]) > delta)
                    drop = 0;
            }
        }
        const uint8_t w = drop ? 0 : skc_enc_residual_width(lo, hi);
        sg->width[d] = w;
        for (uint32_t i = 0; i < count; ++i) {
            const uint32_t m = a0 + (2 * i + 1) * h;
            for (uint32_t k = 0; k < C; ++k) {
                const int64_t pred = floor_shift(rec[m - h][k] + rec[m + h][k], 1);
                const int64_t r = w ? e->n[m][k] - pred : 0;
                rec[m][k] = clamp_n(pred + r, c->key_bits_of[k]);
                seg_push(sg, (int32_t)r, w, (size_t)4 * S);
            }
        }
    }
}

/* Whether linear interpolation from key p to key q (q == S: the segment's
 * end key) reproduces every real frame between them within delta. */
static int keys_reach(const skc_enc_clip *e, const skc_enc_code *c, uint32_t a0, uint32_t L,
                      uint32_t p, uint32_t q, const int64_t *K1, double delta)
{
    assert(e->C >= 3 && e->C <= 4);
    const uint32_t C = e->C;
    double vp[4], vq[4];
    for (uint32_t k = 0; k < C; ++k) {
        const int64_t np = e->n[a0 + p][k], nq = q == e->S ? K1[k] : e->n[a0 + q][k];
        vp[k] = (double)(c->base[k] + np) * c->step;
        vq[k] = (double)(c->base[k] + nq) * c->step;
    }
    for (uint32_t u = p + 1; u < q && u <= L; ++u) {
        const double t = (double)(u - p) / (double)(q - p);
        for (uint32_t k = 0; k < C; ++k) {
            if (fabs(vp[k] + (vq[k] - vp[k]) * t - e->x[a0 + u][k]) > delta)
                return 0;
        }
    }
    return 1;
}

/* Keys mode of segment s into sg: greedy, each key as far as linear
 * interpolation from the previous one reproduces every real frame between
 * within delta. */
static void code_keys(skc_enc_clip *e, const skc_enc_code *c, uint32_t s, double delta,
                      skc_enc_seg *sg)
{
    assert(e->C >= 3 && e->C <= 4);
    const uint32_t C = e->C;
    const uint32_t S = e->S, g = e->g, a0 = s * S;
    const uint32_t L = skc_enc_seg_length(e, s);
    const int64_t *K0 = &c->keys[(size_t)C * s], *K1 = &c->keys[(size_t)C * ((size_t)s + 1)];
    uint32_t keyj[32];
    uint32_t nk = 0;
    /* Frames before the segment's end may be keys: 1 .. S - 1, none past
     * the clip's end, and at most L - 1 where the segment ends at frame L. */
    const uint32_t end = skc_enc_seg_end(e, s);
    const uint32_t last_inner = end < S ? end - 1 : (L < S - 1 ? L : S - 1);
    uint32_t p = 0;
    /* At most S - 1 inner keys: each is past the one before, below S. */
    while (nk < S - 1 && p < S - 1) {
        if (keys_reach(e, c, a0, L, p, end, K1, delta))
            break;
        uint32_t best = p + 1;
        for (uint32_t q = p + 2; q <= last_inner; ++q) {
            if (!keys_reach(e, c, a0, L, p, q, K1, delta))
                break;
            best = q;
        }
        keyj[nk++] = best;
        p = best;
    }
    int64_t lo = 0, hi = 0;
    int64_t r[32][4];
    for (uint32_t i = 0; i < nk; ++i) {
        const uint32_t j = keyj[i];
        for (uint32_t k = 0; k < C; ++k) {
            const int64_t pred = K0[k] + floor_shift((K1[k] - K0[k]) * (int64_t)j, g);
            r[i][k] = e->n[a0 + j][k] - pred;
            lo = r[i][k] < lo ? r[i][k] : lo;
            hi = r[i][k] > hi ? r[i][k] : hi;
        }
    }
    const uint8_t w = skc_enc_residual_width(lo, hi);
    sg->keys = 1;
    sg->width[0] = w;
    sg->mask = 0;
    sg->bits = 0;
    sg->res_count = 0;
    for (uint32_t i = 0; i < nk; ++i) {
        sg->mask |= 1u << (keyj[i] - 1);
        for (uint32_t k = 0; k < C; ++k)
            seg_push(sg, (int32_t)r[i][k], w, (size_t)4 * S);
    }
}

/* Decoded samples of the real frames of segment s (keys already in rec). */
static void decode_segment(skc_enc_clip *e, const skc_enc_code *c, uint32_t s,
                           const skc_enc_seg *sg, uint8_t kind, const float bind[4],
                           int64_t (*rec)[4])
{
    assert(e->C >= 3 && e->C <= 4);
    const uint32_t C = e->C;
    const uint32_t S = e->S, g = e->g, a0 = s * S;
    const uint32_t L = skc_enc_seg_length(e, s);
    if (!sg->keys) {
        for (uint32_t u = 0; u <= L; ++u)
            frame_sample(c, kind, bind, rec[a0 + u], rec[a0 + u], 0.0f, e->samples[a0 + u]);
        return;
    }
    const int64_t *K0 = &c->keys[(size_t)C * s], *K1 = &c->keys[(size_t)C * ((size_t)s + 1)];
    uint32_t keyf[34];
    int64_t keyn[34][4];
    uint32_t nk = 0, ri = 0;
    keyf[nk] = 0;
    memcpy(keyn[nk++], K0, C * sizeof(int64_t));
    for (uint32_t j = 1; j < S; ++j) {
        if (!(sg->mask & (1u << (j - 1))))
            continue;
        keyf[nk] = j;
        for (uint32_t k = 0; k < C; ++k) {
            const int64_t pred = K0[k] + floor_shift((K1[k] - K0[k]) * (int64_t)j, g);
            keyn[nk][k] = clamp_n(pred + sg->res[ri++], c->key_bits_of[k]);
        }
        nk++;
    }
    keyf[nk] = skc_enc_seg_end(e, s);
    memcpy(keyn[nk++], K1, C * sizeof(int64_t));
    for (uint32_t i = 0; i + 1 < nk; ++i) {
        for (uint32_t u = keyf[i]; u <= keyf[i + 1] && u <= L; ++u) {
            const float t = u == keyf[i] || u == keyf[i + 1]
                                ? 0.0f
                                : (float)(u - keyf[i]) / (float)(keyf[i + 1] - keyf[i]);
            frame_sample(c, kind, bind, u == keyf[i + 1] ? keyn[i + 1] : keyn[i], keyn[i + 1], t,
                         e->samples[a0 + u]);
        }
    }
}

/* Code e->x (F frames, padded) with tolerance delta per component. Fills
 * c and e->samples; returns 0, or -1 when the lattice cannot reach delta
 * (more than 24 bits) or memory ran out. */
int skc_enc_code_track(skc_enc_clip *e, uint8_t kind, uint8_t flags, const float bind[4],
                       double delta, skc_enc_code *c)
{
    assert(e->C >= 3 && e->C <= 4);
    const uint32_t C = e->C;
    const size_t F = e->F, N = e->N, S = e->S;
    double lo[4] = {INFINITY, INFINITY, INFINITY, INFINITY},
           hi[4] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY};
    double mag = 0.0;
    for (size_t f = 0; f < F; ++f) {
        for (uint32_t k = 0; k < C; ++k) {
            lo[k] = fmin(lo[k], e->x[f][k]);
            hi[k] = fmax(hi[k], e->x[f][k]);
            mag = fmax(mag, fabs(e->x[f][k]));
        }
    }
    double range = 0.0;
    for (uint32_t k = 0; k < C; ++k)
        range = fmax(range, hi[k] - lo[k]);
    skc_enc_code_free(c);
    c->step = round_step(2.0 * delta);
    c->delta = delta;
    /* Indices and origins must fit their fields, with the step itself (up
     * to 6 % below the one asked for); and the step finite. */
    if (!(c->step > 0.0f) || !isfinite(c->step) ||
        range / c->step > (double)((1u << SKP_MAX_KEY_BITS) - 2) ||
        mag / c->step > (double)(SKP_MAX_LATTICE_BASE - 2))
        return -1;
    c->flags = flags;
    c->comps = C;
    int64_t maxn = 0, top[4] = {0, 0, 0, 0};
    for (uint32_t k = 0; k < C; ++k)
        c->base[k] = (int32_t)floor(lo[k] / c->step);
    for (size_t f = 0; f < e->pad; ++f) {
        for (uint32_t k = 0; k < C; ++k) {
            int64_t v = (int64_t)llround(e->x[f][k] / c->step) - c->base[k];
            v = v < 0 ? 0 : v;
            e->n[f][k] = v;
            top[k] = v > top[k] ? v : top[k];
        }
    }
    for (uint32_t k = 0; k < C; ++k)
        maxn = top[k] > maxn ? top[k] : maxn;
    c->key_bits = bits_for(maxn);
    if (c->key_bits > SKP_MAX_KEY_BITS)
        return -1;
    /* Each component's indices in the bits its own range needs (a key
     * shift of at most 15). */
    c->key_shifts = 0;
    c->key_row_bits = 0;
    for (uint32_t k = 0; k < C; ++k) {
        const uint32_t need = bits_for(top[k]), gap = c->key_bits - need;
        const uint32_t shift = gap > SKP_MAX_WIDTH_SHIFT ? SKP_MAX_WIDTH_SHIFT : gap;
        c->key_bits_of[k] = (uint8_t)(c->key_bits - shift);
        c->key_shifts |= (uint16_t)(shift << (4 * k));
        c->key_row_bits += c->key_bits_of[k];
    }
    /* Every value the record allows must be a finite float
     * (formats/pack.md): values near FLT_MAX are not. */
    double reach = 0.0;
    for (uint32_t k = 0; k < C; ++k)
        reach = fmax(reach, fabs((double)c->base[k]));
    if (!((reach + ldexp(1.0, c->key_bits)) * (double)c->step <= (double)FLT_MAX))
        return -1;
    c->keys = malloc((N + 1) * C * sizeof(int64_t));
    c->segs = calloc(N ? N : 1, sizeof(skc_enc_seg));
    if (!c->keys || !c->segs)
        return -1;
    for (size_t k = 0; k <= N; ++k) {
        memcpy(&c->keys[(size_t)C * k], e->n[k * S], C * sizeof(int64_t));
        memcpy(e->rec[k * S], e->n[k * S], sizeof(e->n[0]));
    }
    c->bits = (uint64_t)(N + 1) * c->key_row_bits;
    c->res_pool = malloc((N + 1) * 4 * S * sizeof(int32_t));
    c->width_pool = malloc((N + 1) * 4 * S);
    if (!c->res_pool || !c->width_pool)
        return -1;
    skc_enc_seg alt;
    memset(&alt, 0, sizeof(alt));
    alt.res = c->res_pool + N * 4 * S;
    alt.res_width = c->width_pool + N * 4 * S;
    int rc = 0;
    for (size_t s = 0; s < N && rc == 0; ++s) {
        skc_enc_seg *sg = &c->segs[s];
        sg->res = c->res_pool + s * 4 * S;
        sg->res_width = c->width_pool + s * 4 * S;
        code_levels(e, c, (uint32_t)s, delta, sg, e->rec);
        code_keys(e, c, (uint32_t)s, delta, &alt);
        for (int d = 0; d < 6; ++d) {
            if (sg->width[d] > SKP_MAX_RESIDUAL_BITS)
                sg->bits = UINT64_MAX / 4;
        }
        if (alt.width[0] <= SKP_MAX_RESIDUAL_BITS && alt.bits < sg->bits) {
            int32_t *r = sg->res;
            uint8_t *w = sg->res_width;
            *sg = alt;
            alt.res = r;
            alt.res_width = w;
        } else if (sg->bits >= UINT64_MAX / 4) {
            rc = -1;
            break;
        }
        c->bits += 8u * SKP_SEGMENT_HEADER_BYTES(e->g) + sg->bits;
        decode_segment(e, c, (uint32_t)s, sg, kind, bind, e->rec);
    }
    if (rc == 0 && N == 0)
        frame_sample(c, kind, bind, e->rec[0], e->rec[0], 0.0f, e->samples[0]);
    if (rc == 0)
        rc = skc_enc_code_shift(e, c);
    return rc;
}
