/*
 * skc_anim_encode.c - error-bounded compression of clips into quantized
 * tracks (formats/pack.md, "Quantized tracks"; skc_pipeline.h,
 * skc_compress).
 *
 * Outline, per clip:
 *   1. The reference: every joint's local transform at every sample, and
 *      the model transforms they give (skc_anim_error.h).
 *   2. Joints in hierarchy order. Each joint gets a share of the error
 *      budget, sqrt((depth + 1) / (depth + 1 + height below it)), measured at
 *      virtual vertices as far out as its farthest descendant's shell (its
 *      "reach"): what a parent's error does to its children is then part of
 *      the parent's own measure, and the leaves keep the whole budget for
 *      what is left. Its ancestors are already lossy, so their errors count.
 *   3. Per track of the joint: the bind pose if that stays inside the share,
 *      else one constant value if that does, else a quantized track whose
 *      lattice step is searched (bisection in octaves) for the coarsest one
 *      that keeps the joint inside its share. A quantized track codes each
 *      segment of S frames in whichever mode is smaller: levels (each frame
 *      predicted from the two around it one level up, residuals per level
 *      with their own width, a level of residuals the tolerance forgives
 *      dropped) or keys (the frames linear interpolation cannot skip, each a
 *      residual from the line between the segment's ends).
 *   4. The whole clip is measured with the metric at the true shell; if
 *      anything exceeds the tolerance, the clip is coded again with every
 *      share tightened by the overshoot (and a little more), and as a last
 *      resort with float tracks.
 *   5. Refinement: each quantized track is tried with a coarser lattice,
 *      kept where the clip still meets the tolerance (the shares are a
 *      model; the measured errors leave room).
 *   6. The stream is laid out as the format says.
 *
 * Everything is computed the way the runtime decodes it (integer lattice
 * indices, the same float operations for values and quaternions), so the
 * error measured here is the error of the pack. Clips are independent and
 * run on several threads; the output does not depend on how many.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_pipeline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skc_anim_error.h"
#include "skc_parallel.h"
#include "skelpack.h"
#include "skr_math.h"

/* Segment length 2^SKC_SEGMENT_LOG2 frames: short enough that a segment's
 * residual widths follow the motion, long enough that keys and headers stay
 * a small part of the stream (measured on the seed characters). */
#define SKC_SEGMENT_LOG2 3u

/* Budget split between the kinds a joint animates (normalised over the
 * ones it does): rotation errors grow with the reach, translations not. */
static const double k_kind_weight[4] = {0.0, 0.3, 0.7, 0.1};

/* ---- one clip's state --------------------------------------------------- */

typedef struct enc_seg {
    uint8_t keys;     /* mode */
    uint8_t width[6]; /* levels: width[d]; keys: width[0] */
    uint32_t mask;    /* keys: bit j - 1 for frame j */
    size_t res_count; /* residuals, C per node or key, in data order */
    int32_t *res;
    uint8_t *res_width;
    uint64_t bits; /* data bits */
} enc_seg;

typedef struct enc_code {
    float step;
    double delta; /* the tolerance per component it was coded with */
    int32_t base[4];
    uint8_t key_bits, flags;
    uint32_t comps; /* C: 3, or 4 for SKP_TRACK_FOUR_COMPONENTS */
    int64_t *keys;  /* (N + 1) * C */
    enc_seg *segs;  /* N */
    /* Every segment's residuals and widths (segs[s].res and .res_width
     * point into these): N + 1 slots of 4 S, one spare for the mode not
     * chosen. */
    int32_t *res_pool;
    uint8_t *width_pool;
    uint64_t bits; /* total, keys and headers included */
} enc_code;

typedef enum enc_status { ENC_BIND, ENC_CONST, ENC_QUANT, ENC_FLOAT } enc_status;

typedef struct enc_track {
    uint16_t joint;
    uint8_t kind;
    enc_status status;
    int present;    /* the clip has this track */
    float value[4]; /* constant */
    enc_code code;  /* quantized */
} enc_track;

typedef struct enc_clip {
    const skc_model *model;
    const skc_clip *clip;
    size_t F, J, N;
    uint32_t g, S;
    double eps, shell, tighten;
    int32_t *parents;
    /* Local transforms [f * J + j]: reference and lossy. */
    float (*rt)[3], (*rr)[4], (*rs)[3];
    float (*lt)[3], (*lr)[4], (*ls)[3];
    skc_xform *ref, *lossy; /* model transforms [f * J + j] */
    double *reach, *share;
    enc_track *tracks; /* 3 per joint: [j * 3 + kind - 1] */
    int failed;        /* out of memory */
    /* Scratch for one track: F padded frames. */
    size_t pad;
    uint32_t C;      /* components of the track being coded */
    double (*x)[4];  /* values to code, padded */
    int64_t (*n)[4]; /* their lattice indices */
    int64_t (*rec)[4];
    float (*samples)[4]; /* decoded samples of real frames */
    /* Scratch for the refinement: a joint's subtree, the lossy model
     * transforms and a track's locals as they were before a trial. */
    uint32_t *sub;
    uint8_t *in_sub;
    skc_xform *saved;
    float (*saved_local)[4];
    double err; /* final metric */
} enc_clip;

static void code_free(enc_code *c)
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

/* Bits of a residual r: the w with -2^(w-1) <= r < 2^(w-1). */
static uint8_t residual_width(int64_t lo, int64_t hi)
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
static void lattice_value(const enc_code *c, uint8_t kind, const float n[4], float out[4])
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
static void frame_sample(const enc_code *c, uint8_t kind, const float bind[4], const int64_t na[4],
                         const int64_t nb[4], float t, float out[4])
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

static int seg_push(enc_seg *sg, int32_t r, uint8_t w, size_t cap)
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
static void code_levels(enc_clip *e, const enc_code *c, uint32_t s, double delta, enc_seg *sg,
                        int64_t (*rec)[4])
{
    const uint32_t C = e->C;
    const uint32_t S = e->S, g = e->g, a0 = s * S;
    const uint32_t L = (uint32_t)((e->F - 1 - a0) < S ? (e->F - 1 - a0) : S);
    sg->keys = 0;
    sg->bits = 0;
    sg->res_count = 0;
    for (uint32_t d = 1; d <= g; ++d) {
        const uint32_t h = S >> d, span = 2 * h, count = (L + span - 1) / span;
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
        const uint8_t w = drop ? 0 : residual_width(lo, hi);
        sg->width[d] = w;
        for (uint32_t i = 0; i < count; ++i) {
            const uint32_t m = a0 + (2 * i + 1) * h;
            for (uint32_t k = 0; k < C; ++k) {
                const int64_t pred = floor_shift(rec[m - h][k] + rec[m + h][k], 1);
                const int64_t r = w ? e->n[m][k] - pred : 0;
                rec[m][k] = clamp_n(pred + r, c->key_bits);
                seg_push(sg, (int32_t)r, w, (size_t)4 * S);
            }
        }
    }
}

/* Whether linear interpolation from key p to key q (q == S: the segment's
 * end key) reproduces every real frame between them within delta. */
static int keys_reach(const enc_clip *e, const enc_code *c, uint32_t a0, uint32_t L, uint32_t p,
                      uint32_t q, const int64_t *K1, double delta)
{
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
static void code_keys(enc_clip *e, const enc_code *c, uint32_t s, double delta, enc_seg *sg)
{
    const uint32_t C = e->C;
    const uint32_t S = e->S, g = e->g, a0 = s * S;
    const uint32_t L = (uint32_t)((e->F - 1 - a0) < S ? (e->F - 1 - a0) : S);
    const int64_t *K0 = &c->keys[(size_t)C * s], *K1 = &c->keys[(size_t)C * ((size_t)s + 1)];
    uint32_t keyj[32];
    uint32_t nk = 0;
    const uint32_t last_inner = L < S - 1 ? L : S - 1;
    uint32_t p = 0;
    /* At most S - 1 inner keys: each is past the one before, below S. */
    while (nk < S - 1 && p < S - 1) {
        if (keys_reach(e, c, a0, L, p, S, K1, delta))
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
    const uint8_t w = residual_width(lo, hi);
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
static void decode_segment(enc_clip *e, const enc_code *c, uint32_t s, const enc_seg *sg,
                           uint8_t kind, const float bind[4], int64_t (*rec)[4])
{
    const uint32_t C = e->C;
    const uint32_t S = e->S, g = e->g, a0 = s * S;
    const uint32_t L = (uint32_t)((e->F - 1 - a0) < S ? (e->F - 1 - a0) : S);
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
            keyn[nk][k] = clamp_n(pred + sg->res[ri++], c->key_bits);
        }
        nk++;
    }
    keyf[nk] = S;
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
static int code_track(enc_clip *e, uint8_t kind, uint8_t flags, const float bind[4], double delta,
                      enc_code *c)
{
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
    double want = 2.0 * delta;
    /* Indices and origins must fit their fields. */
    if (range / want > (double)((1u << SKP_MAX_KEY_BITS) - 2) ||
        mag / want > (double)(SKP_MAX_LATTICE_BASE - 2))
        return -1;
    code_free(c);
    c->step = round_step(want);
    c->delta = delta;
    if (!(c->step > 0.0f))
        return -1;
    c->flags = flags;
    c->comps = C;
    int64_t maxn = 0;
    for (uint32_t k = 0; k < C; ++k)
        c->base[k] = (int32_t)floor(lo[k] / c->step);
    for (size_t f = 0; f < e->pad; ++f) {
        for (uint32_t k = 0; k < C; ++k) {
            int64_t v = (int64_t)llround(e->x[f][k] / c->step) - c->base[k];
            v = v < 0 ? 0 : v;
            e->n[f][k] = v;
            maxn = v > maxn ? v : maxn;
        }
    }
    c->key_bits = bits_for(maxn);
    if (c->key_bits > SKP_MAX_KEY_BITS)
        return -1;
    c->keys = malloc((N + 1) * C * sizeof(int64_t));
    c->segs = calloc(N ? N : 1, sizeof(enc_seg));
    if (!c->keys || !c->segs)
        return -1;
    for (size_t k = 0; k <= N; ++k) {
        memcpy(&c->keys[(size_t)C * k], e->n[k * S], C * sizeof(int64_t));
        memcpy(e->rec[k * S], e->n[k * S], sizeof(e->n[0]));
    }
    c->bits = (uint64_t)(N + 1) * C * c->key_bits;
    c->res_pool = malloc((N + 1) * 4 * S * sizeof(int32_t));
    c->width_pool = malloc((N + 1) * 4 * S);
    if (!c->res_pool || !c->width_pool)
        return -1;
    enc_seg alt;
    memset(&alt, 0, sizeof(alt));
    alt.res = c->res_pool + N * 4 * S;
    alt.res_width = c->width_pool + N * 4 * S;
    int rc = 0;
    for (size_t s = 0; s < N && rc == 0; ++s) {
        enc_seg *sg = &c->segs[s];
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
    return rc;
}

/* ---- errors --------------------------------------------------------------- */

/* Joint j's error at its reach over every frame, with the lossy locals and
 * the lossy model transforms of its ancestors; fills lossy[.. j]. */
static double joint_error(enc_clip *e, size_t j)
{
    const int32_t p = e->parents[j];
    double worst = 0.0;
    for (size_t f = 0; f < e->F; ++f) {
        const size_t i = f * e->J + j;
        skc_xform local;
        skc_xform_from_trs(&local, e->lt[i], e->lr[i], e->ls[i]);
        if (p < 0)
            e->lossy[i] = local;
        else
            skc_xform_mul(&e->lossy[i], &e->lossy[f * e->J + (size_t)p], &local);
        const double err = skc_vertex_error(&e->ref[i], &e->lossy[i], e->reach[j]);
        worst = err > worst ? err : worst;
    }
    return worst;
}

/* Whether joint j stays within limit at its reach over every frame (the
 * search's test: it stops at the first frame that does not, leaving
 * lossy[.. j] partly filled; joint_error fills it again). */
static int joint_within(enc_clip *e, size_t j, double limit)
{
    const int32_t p = e->parents[j];
    for (size_t f = 0; f < e->F; ++f) {
        const size_t i = f * e->J + j;
        skc_xform local;
        skc_xform_from_trs(&local, e->lt[i], e->lr[i], e->ls[i]);
        if (p < 0)
            e->lossy[i] = local;
        else
            skc_xform_mul(&e->lossy[i], &e->lossy[f * e->J + (size_t)p], &local);
        if (skc_vertex_error(&e->ref[i], &e->lossy[i], e->reach[j]) > limit)
            return 0;
    }
    return 1;
}

/* The local-array slot of (joint, kind) at frame f. */
static float *local_slot(enc_clip *e, uint8_t kind, size_t f, size_t j)
{
    const size_t i = f * e->J + j;
    return kind == SKP_TRACK_TRANSLATION ? e->lt[i]
           : kind == SKP_TRACK_ROTATION  ? e->lr[i]
                                         : e->ls[i];
}

static const float *ref_slot(const enc_clip *e, uint8_t kind, size_t f, size_t j)
{
    const size_t i = f * e->J + j;
    return kind == SKP_TRACK_TRANSLATION ? e->rt[i]
           : kind == SKP_TRACK_ROTATION  ? e->rr[i]
                                         : e->rs[i];
}

static const float *bind_value(const enc_clip *e, uint8_t kind, size_t j)
{
    const skc_joint *jt = &e->model->joints[j];
    return kind == SKP_TRACK_TRANSLATION ? jt->translation
           : kind == SKP_TRACK_ROTATION  ? jt->rotation
                                         : jt->scale;
}

static void set_constant(enc_clip *e, uint8_t kind, size_t j, const float *v)
{
    const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
    for (size_t f = 0; f < e->F; ++f)
        memcpy(local_slot(e, kind, f, j), v, n * sizeof(float));
}

static void set_reference(enc_clip *e, uint8_t kind, size_t j)
{
    const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
    for (size_t f = 0; f < e->F; ++f)
        memcpy(local_slot(e, kind, f, j), ref_slot(e, kind, f, j), n * sizeof(float));
}

static void set_samples(enc_clip *e, uint8_t kind, size_t j)
{
    const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
    for (size_t f = 0; f < e->F; ++f)
        memcpy(local_slot(e, kind, f, j), e->samples[f], n * sizeof(float));
}

/* ---- choosing each track ----------------------------------------------------- */

/* The values a quantized rotation stores, relative to the bind rotation
 * when relative is set: with four components the whole quaternion, its
 * sign chosen sample by sample so that it never jumps to the other side
 * (motion through half a turn keeps every component continuous); with three
 * x y z of the quaternion made w >= 0. Returns whether the three-component
 * form is continuous (no aligned sample has w < 0). */
static int rotation_values(enc_clip *e, size_t j, int relative, int four)
{
    const float *bind = e->model->joints[j].rotation;
    float inv[4], prev[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    int continuous = 1;
    skr_quat_conjugate(inv, bind);
    for (size_t f = 0; f < e->pad; ++f) {
        const float *q = ref_slot(e, SKP_TRACK_ROTATION, f < e->F ? f : e->F - 1, j);
        float r[4], u[4];
        if (relative)
            skr_quat_mul(r, inv, q);
        else
            memcpy(r, q, sizeof(r));
        skr_quat_normalize(u, r);
        if (f == 0 ? u[3] < 0.0f : skr_quat_dot(u, prev) < 0.0f) {
            for (int k = 0; k < 4; ++k)
                u[k] = -u[k];
        }
        memcpy(prev, u, sizeof(prev));
        continuous &= u[3] >= 0.0f;
        const double sign = four || u[3] >= 0.0f ? 1.0 : -1.0;
        for (int k = 0; k < 4; ++k)
            e->x[f][k] = sign * u[k];
    }
    return continuous;
}

static double values_range(const enc_clip *e)
{
    double r = 0.0;
    for (uint32_t k = 0; k < e->C; ++k) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t f = 0; f < e->F; ++f) {
            lo = fmin(lo, e->x[f][k]);
            hi = fmax(hi, e->x[f][k]);
        }
        r = fmax(r, hi - lo);
    }
    return r;
}

/* e->x and e->C: the values track (j, kind) codes with these flags. */
static void track_values(enc_clip *e, size_t j, uint8_t kind, uint8_t flags)
{
    if (kind == SKP_TRACK_ROTATION) {
        const int four = (flags & SKP_TRACK_FOUR_COMPONENTS) != 0;
        e->C = four ? 4 : 3;
        rotation_values(e, j, (flags & SKP_TRACK_RELATIVE_TO_BIND) != 0, four);
        return;
    }
    e->C = 3;
    for (size_t f = 0; f < e->pad; ++f) {
        const float *v = ref_slot(e, kind, f < e->F ? f : e->F - 1, j);
        for (int k = 0; k < 3; ++k)
            e->x[f][k] = v[k];
    }
}

/* Quantize track (j, kind) as coarsely as keeps joint j within limit. */
static void search_track(enc_clip *e, size_t j, uint8_t kind, double limit, enc_track *t)
{
    const float *bind = e->model->joints[j].rotation;
    uint8_t flags = 0;
    int four = 0;
    e->C = 3;
    if (kind == SKP_TRACK_ROTATION) {
        /* Relative to the bind rotation, unless the motion lies closer to
         * identity than to the bind pose; four components when the motion
         * turns through half a turn from there, where w changes sign. */
        const int abs_continuous = rotation_values(e, j, 0, 0);
        const double absolute = values_range(e);
        const int rel_continuous = rotation_values(e, j, 1, 0);
        int relative = values_range(e) <= absolute;
        if (relative ? !rel_continuous : !abs_continuous) {
            if (abs_continuous || rel_continuous)
                relative = rel_continuous;
            else
                four = 1;
        }
        flags = (uint8_t)((relative ? SKP_TRACK_RELATIVE_TO_BIND : 0) |
                          (four ? SKP_TRACK_FOUR_COMPONENTS : 0));
    }
    track_values(e, j, kind, flags);
    const double range = values_range(e);
    /* A first guess from the reach (rotations) or the limit itself, then a
     * bisection in octaves between a passing and a failing tolerance. */
    double guess = kind == SKP_TRACK_ROTATION ? limit / (4.0 * e->reach[j]) : limit / 2.0;
    if (kind == SKP_TRACK_SCALE)
        guess = limit / (2.0 * e->reach[j]);
    guess = fmin(guess, range > 0.0 ? range : guess);
    double pass = 0.0, fail = 0.0;
    enc_code best;
    memset(&best, 0, sizeof(best));
    double d = guess;
    for (int it = 0; it < 24; ++it) {
        enc_code c;
        memset(&c, 0, sizeof(c));
        int ok = code_track(e, kind, flags, bind, d, &c) == 0;
        if (ok) {
            set_samples(e, kind, j);
            ok = joint_within(e, j, limit);
        }
        if (ok) {
            pass = d;
            code_free(&best);
            best = c;
        } else {
            fail = d;
            code_free(&c);
        }
        if (pass > 0.0 && fail > 0.0) {
            if (fail / pass < 1.09)
                break;
            d = sqrt(pass * fail);
        } else if (pass > 0.0) {
            d = pass * 4.0;
            if (d > range * 2.0 + 1e-30)
                break;
        } else {
            d = fail / 4.0;
            if (d < range * 1e-9 || d < 1e-30)
                break;
        }
    }
    if (pass > 0.0) {
        /* The samples of the kept code. */
        t->status = ENC_QUANT;
        t->code = best;
        track_values(e, j, kind, flags);
        enc_code again;
        memset(&again, 0, sizeof(again));
        code_track(e, kind, best.flags, bind, pass, &again);
        code_free(&again);
        set_samples(e, kind, j);
    } else {
        /* Beyond what 24-bit indices reach: keep the floats. */
        code_free(&best);
        t->status = ENC_FLOAT;
        set_reference(e, kind, j);
    }
}

/* v rounded to bits significant bits. */
static float round_significant(float v, int bits)
{
    int e;
    const double m = frexp((double)v, &e);
    return (float)ldexp(nearbyint(ldexp(m, bits)), e - bits);
}

/* A constant rounded to bits significant bits per component; a rotation's
 * x, y and z, with w rebuilt (so that it stays unit). */
static void constant_rounded(uint8_t kind, const float v[4], int bits, float out[4])
{
    for (int k = 0; k < 3; ++k)
        out[k] = round_significant(v[k], bits);
    out[3] = 0.0f;
    if (kind == SKP_TRACK_ROTATION) {
        const double len2 =
            (double)out[0] * out[0] + (double)out[1] * out[1] + (double)out[2] * out[2];
        const double w = len2 < 1.0 ? sqrt(1.0 - len2) : 0.0;
        out[3] = (float)(v[3] < 0.0f ? -w : w);
    }
}

static void code_joint(enc_clip *e, size_t j)
{
    const double budget = e->share[j] * e->eps * e->tighten;
    const double base_err = joint_error(e, j);
    int anim[4] = {0, 0, 0, 0};
    /* Bind or constant, each tested alone with the others as they are. */
    for (uint8_t kind = 1; kind <= 3; ++kind) {
        enc_track *t = &e->tracks[j * 3 + kind - 1];
        const double quick = fmax(0.3 * budget, base_err * 1.05);
        if (!t->present) /* no track in the clip: bind */
            continue;
        set_constant(e, kind, j, bind_value(e, kind, j));
        if (joint_error(e, j) <= quick) {
            t->status = ENC_BIND;
            continue;
        }
        /* The constant: the middle of the range, per component. */
        float lo[4], hi[4], mid[4];
        const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
        for (size_t k = 0; k < n; ++k) {
            lo[k] = INFINITY;
            hi[k] = -INFINITY;
        }
        const float *first = ref_slot(e, kind, 0, j);
        for (size_t f = 0; f < e->F; ++f) {
            const float *v = ref_slot(e, kind, f, j);
            const float sign =
                kind == SKP_TRACK_ROTATION && skr_quat_dot(v, first) < 0.0f ? -1.0f : 1.0f;
            for (size_t k = 0; k < n; ++k) {
                lo[k] = fminf(lo[k], sign * v[k]);
                hi[k] = fmaxf(hi[k], sign * v[k]);
            }
        }
        for (size_t k = 0; k < n; ++k)
            mid[k] = 0.5f * (lo[k] + hi[k]);
        if (kind == SKP_TRACK_ROTATION)
            skr_quat_normalize(mid, mid);
        set_constant(e, kind, j, mid);
        if (joint_error(e, j) <= quick) {
            /* With as few significant bits as stay inside: zstd stores the
             * zero low bits of the floats in almost nothing (ArmyPilot's
             * clips 2 % smaller). */
            for (int bits = 2; bits < 24; ++bits) {
                float v[4];
                constant_rounded(kind, mid, bits, v);
                set_constant(e, kind, j, v);
                if (joint_error(e, j) <= quick) {
                    memcpy(mid, v, sizeof(v));
                    break;
                }
            }
            set_constant(e, kind, j, mid);
            t->status = ENC_CONST;
            memcpy(t->value, mid, n * sizeof(float));
            continue;
        }
        set_reference(e, kind, j);
        anim[kind] = 1;
    }
    double weight = 0.0;
    for (int kind = 1; kind <= 3; ++kind)
        weight += anim[kind] ? k_kind_weight[kind] : 0.0;
    double used = 0.0;
    static const uint8_t order[3] = {SKP_TRACK_ROTATION, SKP_TRACK_TRANSLATION, SKP_TRACK_SCALE};
    for (int o = 0; o < 3; ++o) {
        const uint8_t kind = order[o];
        if (!anim[kind])
            continue;
        used += k_kind_weight[kind] / weight;
        const double limit = fmax(budget * used, joint_error(e, j) * 1.02);
        search_track(e, j, kind, limit, &e->tracks[j * 3 + kind - 1]);
    }
    joint_error(e, j);
}

/* ---- one clip ----------------------------------------------------------------- */

static int clip_alloc(enc_clip *e)
{
    const size_t FJ = e->F * e->J;
    e->parents = malloc(e->J * sizeof(int32_t));
    e->rt = malloc(FJ * sizeof(*e->rt));
    e->rr = malloc(FJ * sizeof(*e->rr));
    e->rs = malloc(FJ * sizeof(*e->rs));
    e->lt = malloc(FJ * sizeof(*e->lt));
    e->lr = malloc(FJ * sizeof(*e->lr));
    e->ls = malloc(FJ * sizeof(*e->ls));
    e->ref = calloc(FJ ? FJ : 1, sizeof(*e->ref));
    e->lossy = calloc(FJ ? FJ : 1, sizeof(*e->lossy));
    e->reach = malloc(e->J * sizeof(double));
    e->share = malloc(e->J * sizeof(double));
    e->tracks = calloc(e->J * 3, sizeof(enc_track));
    e->x = malloc(e->pad * sizeof(*e->x));
    e->n = malloc(e->pad * sizeof(*e->n));
    e->rec = malloc(e->pad * sizeof(*e->rec));
    e->samples = malloc(e->pad * sizeof(*e->samples));
    e->sub = malloc(e->J * sizeof(*e->sub));
    e->in_sub = malloc(e->J ? e->J : 1);
    e->saved = malloc((FJ ? FJ : 1) * sizeof(*e->saved));
    e->saved_local = malloc(e->pad * sizeof(*e->saved_local));
    return e->parents && e->rt && e->rr && e->rs && e->lt && e->lr && e->ls && e->ref && e->lossy &&
                   e->reach && e->share && e->tracks && e->x && e->n && e->rec && e->samples &&
                   e->sub && e->in_sub && e->saved && e->saved_local
               ? 0
               : -1;
}

static void clip_release(enc_clip *e)
{
    if (e->tracks) {
        for (size_t i = 0; i < e->J * 3; ++i)
            code_free(&e->tracks[i].code);
    }
    free(e->parents);
    free(e->rt);
    free(e->rr);
    free(e->rs);
    free(e->lt);
    free(e->lr);
    free(e->ls);
    free(e->ref);
    free(e->lossy);
    free(e->reach);
    free(e->share);
    free(e->tracks);
    free(e->x);
    free(e->n);
    free(e->rec);
    free(e->samples);
    free(e->sub);
    free(e->in_sub);
    free(e->saved);
    free(e->saved_local);
}

/* Reference locals, model transforms, reach and shares. */
static void clip_reference(enc_clip *e)
{
    const skc_clip *cl = e->clip;
    const size_t F = e->F, J = e->J;
    for (size_t j = 0; j < J; ++j) {
        const skc_joint *jt = &e->model->joints[j];
        e->parents[j] = jt->parent;
        for (size_t f = 0; f < F; ++f) {
            memcpy(e->rt[f * J + j], jt->translation, sizeof(e->rt[0]));
            memcpy(e->rr[f * J + j], jt->rotation, sizeof(e->rr[0]));
            memcpy(e->rs[f * J + j], jt->scale, sizeof(e->rs[0]));
        }
    }
    for (size_t t = 0; t < cl->track_count; ++t) {
        const skc_track *tr = &cl->tracks[t];
        const size_t n = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
        for (size_t f = 0; f < F; ++f) {
            const float *v = tr->values + (tr->encoding == SKP_TRACK_UNIFORM ? f * n : 0);
            float *dst = tr->kind == SKP_TRACK_TRANSLATION ? e->rt[f * J + tr->joint]
                         : tr->kind == SKP_TRACK_ROTATION  ? e->rr[f * J + tr->joint]
                                                           : e->rs[f * J + tr->joint];
            memcpy(dst, v, n * sizeof(float));
        }
        e->tracks[tr->joint * 3 + tr->kind - 1].present = 1;
    }
    for (size_t f = 0; f < F; ++f) {
        for (size_t j = 0; j < J; ++j) {
            skc_xform local;
            const size_t i = f * J + j;
            skc_xform_from_trs(&local, e->rt[i], e->rr[i], e->rs[i]);
            if (e->parents[j] < 0)
                e->ref[i] = local;
            else
                skc_xform_mul(&e->ref[i], &e->ref[f * J + (size_t)e->parents[j]], &local);
        }
    }
    /* Reach: the shell, or the farthest descendant's reach plus the
     * distance to it. Depth and height below for the shares. */
    int *depth = calloc(J, sizeof(int)), *below = calloc(J, sizeof(int));
    for (size_t j = 0; j < J; ++j) {
        e->reach[j] = e->shell;
        if (depth && e->parents[j] >= 0)
            depth[j] = depth[e->parents[j]] + 1;
    }
    for (size_t j = J; j-- > 0;) {
        const int32_t p = e->parents[j];
        if (p < 0)
            continue;
        double d = 0.0;
        for (size_t f = 0; f < F; ++f) {
            const double *a = e->ref[f * J + j].p, *b = e->ref[f * J + (size_t)p].p;
            const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
            d = fmax(d, sqrt(dx * dx + dy * dy + dz * dz));
        }
        e->reach[p] = fmax(e->reach[p], e->reach[j] + d);
        if (below)
            below[p] = below[p] > below[j] + 1 ? below[p] : below[j] + 1;
    }
    for (size_t j = 0; j < J; ++j) {
        const double dj = depth ? depth[j] : 0, hj = below ? below[j] : 0;
        /* The square root gives the upper joints more than their linear
         * share: their errors do not add up along a chain as the worst case
         * would (measured on the seed characters and the capture clip: 1-2%
         * smaller than the linear share, 10% smaller than the whole budget
         * everywhere, whose overshoots need a second pass). */
        e->share[j] = sqrt((dj + 1.0) / (dj + 1.0 + hj));
    }
    free(depth);
    free(below);
}

static double clip_metric(enc_clip *e)
{
    double worst = 0.0;
    for (size_t i = 0; i < e->F * e->J; ++i) {
        const double err = skc_vertex_error(&e->ref[i], &e->lossy[i], e->shell);
        worst = err > worst ? err : worst;
    }
    return worst;
}

static void clip_code(enc_clip *e)
{
    for (size_t j = 0; j < e->J; ++j) {
        for (int k = 0; k < 3; ++k) {
            enc_track *t = &e->tracks[j * 3 + k];
            t->status = t->present ? ENC_QUANT : ENC_BIND;
        }
    }
    memcpy(e->lt, e->rt, e->F * e->J * sizeof(*e->lt));
    memcpy(e->lr, e->rr, e->F * e->J * sizeof(*e->lr));
    memcpy(e->ls, e->rs, e->F * e->J * sizeof(*e->ls));
    for (size_t j = 0; j < e->J; ++j)
        code_joint(e, j);
    e->err = clip_metric(e);
}

/* ---- refinement -----------------------------------------------------------
 * The shares of step 2 model how errors add up along a chain; what is
 * measured afterwards mostly stays below that model. Each quantized track,
 * in hierarchy order, is tried again with a coarser lattice and kept when it
 * needs fewer bits and its joint and every joint below it (the only model
 * transforms that change) still meet the tolerance at the true shell. */

#define SKC_REFINE_PASSES 2
static const double k_refine_factor = 1.5;

/* Joint j and its descendants, in hierarchy order, into e->sub. */
static size_t subtree(enc_clip *e, size_t j)
{
    size_t n = 0;
    memset(e->in_sub, 0, e->J);
    e->in_sub[j] = 1;
    e->sub[n++] = (uint32_t)j;
    for (size_t k = j + 1; k < e->J; ++k) {
        if (e->parents[k] >= 0 && e->in_sub[e->parents[k]]) {
            e->in_sub[k] = 1;
            e->sub[n++] = (uint32_t)k;
        }
    }
    return n;
}

static void subtree_keep(enc_clip *e, size_t n, int restore)
{
    for (size_t i = 0; i < n; ++i) {
        for (size_t f = 0; f < e->F; ++f) {
            const size_t x = f * e->J + e->sub[i];
            if (restore)
                e->lossy[x] = e->saved[x];
            else
                e->saved[x] = e->lossy[x];
        }
    }
}

/* The lossy model transforms of the n joints of e->sub from their locals;
 * whether each stays within the tolerance at the shell (stops at the first
 * that does not). */
static int subtree_within(enc_clip *e, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        const size_t j = e->sub[i];
        const int32_t p = e->parents[j];
        for (size_t f = 0; f < e->F; ++f) {
            const size_t x = f * e->J + j;
            skc_xform local;
            skc_xform_from_trs(&local, e->lt[x], e->lr[x], e->ls[x]);
            if (p < 0)
                e->lossy[x] = local;
            else
                skc_xform_mul(&e->lossy[x], &e->lossy[f * e->J + (size_t)p], &local);
            if (skc_vertex_error(&e->ref[x], &e->lossy[x], e->shell) > e->eps)
                return 0;
        }
    }
    return 1;
}

static void refine_track(enc_clip *e, size_t j, uint8_t kind)
{
    enc_track *t = &e->tracks[j * 3 + kind - 1];
    const size_t comps = kind == SKP_TRACK_ROTATION ? 4 : 3;
    enc_code c;
    if (t->status != ENC_QUANT)
        return;
    memset(&c, 0, sizeof(c));
    track_values(e, j, kind, t->code.flags);
    if (code_track(e, kind, t->code.flags, e->model->joints[j].rotation,
                   t->code.delta * k_refine_factor, &c) != 0 ||
        c.bits >= t->code.bits) {
        code_free(&c);
        return;
    }
    const size_t n = subtree(e, j);
    for (size_t f = 0; f < e->F; ++f)
        memcpy(e->saved_local[f], local_slot(e, kind, f, j), comps * sizeof(float));
    subtree_keep(e, n, 0);
    set_samples(e, kind, j);
    if (subtree_within(e, n)) {
        code_free(&t->code);
        t->code = c;
        return;
    }
    code_free(&c);
    for (size_t f = 0; f < e->F; ++f)
        memcpy(local_slot(e, kind, f, j), e->saved_local[f], comps * sizeof(float));
    subtree_keep(e, n, 1);
}

/* The clip meets the tolerance and e->lossy holds its model transforms. */
static void clip_refine(enc_clip *e)
{
    for (int pass = 0; pass < SKC_REFINE_PASSES; ++pass) {
        for (size_t j = 0; j < e->J; ++j) {
            for (uint8_t kind = 1; kind <= 3; ++kind)
                refine_track(e, j, kind);
        }
    }
    e->err = clip_metric(e);
}

/* ---- the stream --------------------------------------------------------------- */

typedef struct bitw {
    uint8_t *p;
    uint64_t bit;
} bitw;

static void put_bits(bitw *w, uint64_t v, uint32_t n)
{
    for (uint32_t i = 0; i < n; ++i, ++w->bit) {
        if ((v >> i) & 1u)
            w->p[w->bit >> 3] |= (uint8_t)(1u << (w->bit & 7u));
    }
}

/* Replace the clip's tracks with what was chosen and lay out its stream. */
static int clip_store(enc_clip *e, skc_clip *cl)
{
    size_t count = 0, quantized = 0;
    for (size_t i = 0; i < e->J * 3; ++i) {
        if (e->tracks[i].status != ENC_BIND)
            ++count;
        if (e->tracks[i].status == ENC_QUANT)
            ++quantized;
    }
    skc_track *tracks = calloc(count ? count : 1, sizeof(skc_track));
    if (!tracks)
        return -1;
    const uint32_t hb = SKP_SEGMENT_HEADER_BYTES(e->g);
    uint64_t row_bits = 0;
    size_t out = 0;
    for (size_t j = 0; j < e->J; ++j) {
        for (uint8_t kind = 1; kind <= 3; ++kind) {
            enc_track *t = &e->tracks[j * 3 + kind - 1];
            const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
            if (t->status == ENC_BIND)
                continue;
            skc_track *o = &tracks[out++];
            o->joint = (uint16_t)j;
            o->kind = kind;
            if (t->status == ENC_CONST) {
                o->encoding = SKP_TRACK_CONSTANT;
                o->values = malloc(n * sizeof(float));
                if (o->values)
                    memcpy(o->values, t->value, n * sizeof(float));
            } else if (t->status == ENC_FLOAT) {
                o->encoding = SKP_TRACK_UNIFORM;
                o->values = malloc(e->F * n * sizeof(float));
                if (o->values) {
                    for (size_t f = 0; f < e->F; ++f)
                        memcpy(o->values + f * n, ref_slot(e, kind, f, j), n * sizeof(float));
                }
            } else {
                o->encoding = SKP_TRACK_QUANTIZED;
                o->step = t->code.step;
                memcpy(o->base, t->code.base, sizeof(o->base));
                o->key_bits = t->code.key_bits;
                o->flags = t->code.flags;
                row_bits += (uint64_t)t->code.comps * t->code.key_bits;
            }
            if (o->encoding != SKP_TRACK_QUANTIZED && !o->values) {
                for (size_t i = 0; i < out; ++i)
                    free(tracks[i].values);
                free(tracks);
                return -1;
            }
        }
    }
    uint8_t *stream = NULL;
    size_t size = 0;
    if (quantized) {
        /* Sizes first: offsets table, key block, header block, data
         * blocks, tail. */
        const size_t N = e->N;
        const uint64_t key_bits = 32u * (uint64_t)N + (uint64_t)(N + 1) * row_bits;
        const uint64_t headers = (key_bits + 7) / 8;
        uint64_t at = headers + (uint64_t)quantized * N * hb;
        uint64_t *offsets = malloc((N ? N : 1) * sizeof(uint64_t));
        if (!offsets) {
            for (size_t i = 0; i < out; ++i)
                free(tracks[i].values);
            free(tracks);
            return -1;
        }
        for (size_t s = 0; s < N; ++s) {
            uint64_t data = 0;
            offsets[s] = at;
            for (size_t i = 0; i < e->J * 3; ++i) {
                if (e->tracks[i].status == ENC_QUANT)
                    data += e->tracks[i].code.segs[s].bits;
            }
            at += (data + 7) / 8;
        }
        size = (size_t)at + SKP_STREAM_TAIL;
        stream = calloc(1, size);
        if (!stream) {
            free(offsets);
            for (size_t i = 0; i < out; ++i)
                free(tracks[i].values);
            free(tracks);
            return -1;
        }
        bitw w = {stream, 0};
        for (size_t s = 0; s < N; ++s)
            put_bits(&w, offsets[s], 32);
        for (size_t k = 0; k <= N; ++k) {
            for (size_t i = 0; i < e->J * 3; ++i) {
                const enc_track *t = &e->tracks[i];
                if (t->status != ENC_QUANT)
                    continue;
                for (uint32_t c = 0; c < t->code.comps; ++c)
                    put_bits(&w, (uint64_t)t->code.keys[(size_t)t->code.comps * k + c],
                             t->code.key_bits);
            }
        }
        for (size_t s = 0; s < N; ++s) {
            size_t slot = 0;
            w.bit = 8u * offsets[s];
            for (size_t i = 0; i < e->J * 3; ++i) {
                const enc_track *t = &e->tracks[i];
                if (t->status != ENC_QUANT)
                    continue;
                const enc_seg *sg = &t->code.segs[s];
                const uint64_t hat = headers + ((uint64_t)slot++ * N + s) * hb;
                uint64_t H = sg->keys;
                if (sg->keys) {
                    H |= (uint64_t)sg->width[0] << 1;
                    H |= (uint64_t)sg->mask << 6;
                } else {
                    for (uint32_t d = 1; d <= e->g; ++d)
                        H |= (uint64_t)sg->width[d] << (1 + 5 * (d - 1));
                }
                for (uint32_t b = 0; b < hb; ++b)
                    stream[hat + b] = (uint8_t)(H >> (8 * b));
                for (size_t r = 0; r < sg->res_count; ++r) {
                    const uint8_t rw = sg->res_width[r];
                    if (rw)
                        put_bits(&w, (uint64_t)((int64_t)sg->res[r] + ((int64_t)1 << (rw - 1))),
                                 rw);
                }
            }
        }
        free(offsets);
    }
    for (size_t i = 0; i < cl->track_count; ++i)
        free(cl->tracks[i].values);
    free(cl->tracks);
    free(cl->stream);
    cl->tracks = tracks;
    cl->track_count = out;
    cl->stream = stream;
    cl->stream_size = size;
    cl->segment_log2 = quantized ? (uint8_t)e->g : 0;
    cl->max_error = (float)e->err;
    return 0;
}

/* Compress one clip in place; 0, or -1 when out of memory. */
static int compress_clip(const skc_model *model, skc_clip *cl, double eps, double shell)
{
    enc_clip e;
    memset(&e, 0, sizeof(e));
    e.model = model;
    e.clip = cl;
    e.F = cl->frame_count;
    e.J = model->joint_count;
    e.g = SKC_SEGMENT_LOG2;
    e.S = 1u << e.g;
    e.N = e.F > 1 ? (e.F - 2) / e.S + 1 : 0;
    e.pad = e.N * e.S + 1;
    e.eps = eps;
    e.shell = shell;
    e.tighten = 1.0;
    int rc = -1;
    if (clip_alloc(&e) != 0)
        goto done;
    clip_reference(&e);
    for (int attempt = 0; attempt < 4; ++attempt) {
        clip_code(&e);
        if (e.err <= eps)
            break;
        for (size_t i = 0; i < e.J * 3; ++i)
            code_free(&e.tracks[i].code);
        e.tighten *= attempt < 2 ? fmin(0.97, 0.99 * eps / e.err) : 0.25;
    }
    if (e.err <= eps)
        clip_refine(&e);
    if (e.err > eps) {
        /* Every track as floats: the reference itself. */
        for (size_t i = 0; i < e.J * 3; ++i) {
            code_free(&e.tracks[i].code);
            e.tracks[i].status = e.tracks[i].present ? ENC_FLOAT : ENC_BIND;
        }
        e.err = 0.0;
    }
    rc = clip_store(&e, cl);
done:
    clip_release(&e);
    return rc;
}

/* ---- threads -------------------------------------------------------------------- */

typedef struct enc_job {
    skc_model *model;
    double eps, shell;
} enc_job;

static int enc_run(void *ctx, void *state, size_t i)
{
    enc_job *job = ctx;
    (void)state;
    return compress_clip(job->model, &job->model->clips[i], job->eps, job->shell);
}

int skc_compress(skc_model *model, const skc_compress_desc *desc, const char *file, skc_logger *log)
{
    skc_compress_desc d;
    memset(&d, 0, sizeof(d));
    if (desc)
        d = *desc;
    if (d.lossless || model->clip_count == 0 || model->joint_count == 0)
        return 0;
    const double height = skc_model_height(model);
    const double rel_err = d.max_error > 0.0 ? d.max_error : SKC_DEFAULT_MAX_ERROR;
    const double rel_shell = d.shell > 0.0 ? d.shell : SKC_DEFAULT_SHELL;
    enc_job job;
    memset(&job, 0, sizeof(job));
    job.model = model;
    job.eps = rel_err * height;
    job.shell = rel_shell * height;
    skc_parallel_desc pd;
    memset(&pd, 0, sizeof(pd));
    pd.count = model->clip_count;
    pd.threads = d.threads;
    pd.ctx = &job;
    pd.run = enc_run;
    if (skc_parallel_run(&pd) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                "out of memory compressing clips");
        return -1;
    }
    return 0;
}
