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
 *      its own virtual vertices and at the points its errors carry to (its
 *      reach: reach_points): what a parent's error does to its children is
 *      then part of the parent's own measure, and the leaves keep the whole
 *      budget for what is left. Its ancestors are already lossy, so their
 *      errors count. A joint that moves is compensated: it codes the local
 *      rotation that turns it as the reference does under its parent's
 *      lossy transform (the whole transform, so scaled and mirrored parents
 *      too), so a parent's rotation error reaches it only as the shift of
 *      its position, and the parent's reach ends at its moving children
 *      (the hip's reach is its bones to the legs and spine, not the whole
 *      body: its lattice is 5-7x coarser). A child that does not move turns
 *      with its parent, and the parent reaches through it.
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
 *      model; the measured errors leave room). Then the clip is measured
 *      halfway between its samples too, as --verify does; an overshoot
 *      there codes it again as in 4.
 *   6. The stream is laid out as the format says.
 *
 * This file holds steps 1-4 (the search); skc_anim_refine.c holds step 5,
 * skc_anim_track.c codes one track on a lattice, and skc_anim_stream.c
 * lays out the stream (skc_anim_internal.h).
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
#include "skc_anim_internal.h"
#include "skc_parallel.h"
#include "skelpack.h"
#include "skr_math.h"

/* Segment length 2^g frames: short enough that a segment's residual widths
 * follow the motion, long enough that keys and headers stay a small part of
 * the stream. Measured (docs/compression.md): 8 frames is the smallest at
 * 30 Hz (the seed characters; 4 and 16 cost 1-12 % more), 16 frames at 60
 * and 120 Hz (the sample's walk, the capture clip and the CMU walk: 1-4 %
 * less than 8). */
static uint32_t segment_log2(float sample_rate)
{
    return sample_rate > 45.0f ? 4u : 3u;
}

/* The most points a joint's reach is measured at (reach_points). */
#define SKC_MAX_REACH_POINTS 16u

/* Budget split between the kinds a joint animates (normalised over the
 * ones it does): rotation errors grow with the reach, translations not. */
static const double k_kind_weight[4] = {0.0, 0.3, 0.7, 0.1};

/* ---- errors --------------------------------------------------------------- */

/* Joint j's error at frame f (transform i) where at says. */
static double joint_error_at(const skc_enc_clip *e, size_t j, size_t f, size_t i,
                             skc_enc_measure at)
{
    double err = skc_vertex_error_at(&e->ref[i], &e->lossy[i], e->o_shell[i]);
    if (at == SKC_ENC_AT_REACH) {
        for (size_t k = e->pt_start[j]; k < e->pt_start[j + 1]; ++k)
            err = fmax(err, skc_point_error(&e->ref[i], &e->lossy[i], e->pt_q[f * e->P + k]));
    }
    return err;
}

double skc_enc_joint_pass(skc_enc_clip *e, size_t j, skc_enc_measure at, double limit,
                          uint32_t *worst_frame)
{
    const int32_t p = e->parents[j];
    double worst = 0.0;
    if (worst_frame)
        *worst_frame = 0;
    for (size_t f = 0; f < e->F; ++f) {
        const size_t i = f * e->J + j;
        skc_xform local;
        skc_xform_from_trs(&local, e->lt[i], e->lr[i], e->ls[i]);
        if (p < 0)
            e->lossy[i] = local;
        else
            skc_xform_mul(&e->lossy[i], &e->lossy[f * e->J + (size_t)p], &local);
        const double err = joint_error_at(e, j, f, i, at);
        if (err > limit)
            return err;
        if (err > worst) {
            worst = err;
            if (worst_frame)
                *worst_frame = (uint32_t)f;
        }
    }
    return worst;
}

/* Joint j's error at its reach over every frame, with the lossy locals and
 * the lossy model transforms of its ancestors; fills lossy[.. j]. */
static double joint_error(skc_enc_clip *e, size_t j)
{
    return skc_enc_joint_pass(e, j, SKC_ENC_AT_REACH, INFINITY, NULL);
}

/* Whether joint j stays within limit at its reach over every frame (the
 * search's test: it stops at the first frame that does not, leaving
 * lossy[.. j] partly filled; joint_error fills it again). */
static int joint_within(skc_enc_clip *e, size_t j, double limit)
{
    return skc_enc_joint_pass(e, j, SKC_ENC_AT_REACH, limit, NULL) <= limit;
}

float *skc_enc_local_slot(skc_enc_clip *e, uint8_t kind, size_t f, size_t j)
{
    const size_t i = f * e->J + j;
    return kind == SKP_TRACK_TRANSLATION ? e->lt[i]
           : kind == SKP_TRACK_ROTATION  ? e->lr[i]
                                         : e->ls[i];
}

static const float *bind_value(const skc_enc_clip *e, uint8_t kind, size_t j)
{
    const skc_joint *jt = &e->model->joints[j];
    return kind == SKP_TRACK_TRANSLATION ? jt->translation
           : kind == SKP_TRACK_ROTATION  ? jt->rotation
                                         : jt->scale;
}

static void set_constant(skc_enc_clip *e, uint8_t kind, size_t j, const float *v)
{
    const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
    for (size_t f = 0; f < e->F; ++f)
        memcpy(skc_enc_local_slot(e, kind, f, j), v, n * sizeof(float));
}

static void set_reference(skc_enc_clip *e, uint8_t kind, size_t j)
{
    const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
    for (size_t f = 0; f < e->F; ++f)
        memcpy(skc_enc_local_slot(e, kind, f, j), skc_enc_ref_slot(e, kind, f, j),
               n * sizeof(float));
}

/* Rotation (j): the target skc_enc_rotation_target computed, as its locals. */
static void set_target(skc_enc_clip *e, size_t j)
{
    for (size_t f = 0; f < e->F; ++f)
        memcpy(skc_enc_local_slot(e, SKP_TRACK_ROTATION, f, j), e->tq[f], sizeof(e->tq[f]));
}

void skc_enc_set_samples(skc_enc_clip *e, uint8_t kind, size_t j)
{
    const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
    for (size_t f = 0; f < e->F; ++f)
        memcpy(skc_enc_local_slot(e, kind, f, j), e->samples[f], n * sizeof(float));
}

/* ---- choosing each track ----------------------------------------------------- */

static void dquat_mul(double out[4], const double a[4], const double b[4])
{
    out[0] = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
    out[1] = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
    out[2] = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
    out[3] = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
}

/* The rotation nearest the 3x3 matrix m (column-major, m[c * 3 + r] the
 * element of row r and column c), as x y z w. */
static void matrix_quat(const double m[9], double q[4])
{
#define M(r, c) m[(c)*3 + (r)]
    const double t = M(0, 0) + M(1, 1) + M(2, 2);
    if (t > 0.0) {
        const double s = 2.0 * sqrt(t + 1.0);
        q[3] = 0.25 * s;
        q[0] = (M(2, 1) - M(1, 2)) / s;
        q[1] = (M(0, 2) - M(2, 0)) / s;
        q[2] = (M(1, 0) - M(0, 1)) / s;
    } else if (M(0, 0) > M(1, 1) && M(0, 0) > M(2, 2)) {
        const double s = 2.0 * sqrt(fmax(1.0 + M(0, 0) - M(1, 1) - M(2, 2), 1e-30));
        q[3] = (M(2, 1) - M(1, 2)) / s;
        q[0] = 0.25 * s;
        q[1] = (M(0, 1) + M(1, 0)) / s;
        q[2] = (M(0, 2) + M(2, 0)) / s;
    } else if (M(1, 1) > M(2, 2)) {
        const double s = 2.0 * sqrt(fmax(1.0 + M(1, 1) - M(0, 0) - M(2, 2), 1e-30));
        q[3] = (M(0, 2) - M(2, 0)) / s;
        q[0] = (M(0, 1) + M(1, 0)) / s;
        q[1] = 0.25 * s;
        q[2] = (M(1, 2) + M(2, 1)) / s;
    } else {
        const double s = 2.0 * sqrt(fmax(1.0 + M(2, 2) - M(0, 0) - M(1, 1), 1e-30));
        q[3] = (M(1, 0) - M(0, 1)) / s;
        q[0] = (M(0, 2) + M(2, 0)) / s;
        q[1] = (M(1, 2) + M(2, 1)) / s;
        q[2] = 0.25 * s;
    }
#undef M
}

/* x with a x = b for a 3x3 matrix a (column-major); 0 when singular. */
static int solve3(const double a[9], const double b[3], double x[3])
{
    const double *c0 = a, *c1 = a + 3, *c2 = a + 6;
    double r0[3], r1[3], r2[3]; /* rows of the adjugate: c1 x c2, c2 x c0, c0 x c1 */
    r0[0] = c1[1] * c2[2] - c1[2] * c2[1];
    r0[1] = c1[2] * c2[0] - c1[0] * c2[2];
    r0[2] = c1[0] * c2[1] - c1[1] * c2[0];
    r1[0] = c2[1] * c0[2] - c2[2] * c0[1];
    r1[1] = c2[2] * c0[0] - c2[0] * c0[2];
    r1[2] = c2[0] * c0[1] - c2[1] * c0[0];
    r2[0] = c0[1] * c1[2] - c0[2] * c1[1];
    r2[1] = c0[2] * c1[0] - c0[0] * c1[2];
    r2[2] = c0[0] * c1[1] - c0[1] * c1[0];
    const double det = c0[0] * r0[0] + c0[1] * r0[1] + c0[2] * r0[2];
    if (!(fabs(det) > 1e-300))
        return 0;
    x[0] = (r0[0] * b[0] + r0[1] * b[1] + r0[2] * b[2]) / det;
    x[1] = (r1[0] * b[0] + r1[1] * b[1] + r1[2] * b[2]) / det;
    x[2] = (r2[0] * b[0] + r2[1] * b[1] + r2[2] * b[2]) / det;
    return 1;
}

/* inverse(l) * r of two 3x3 matrices (column-major), column by column; 0
 * when l is singular. */
static int left_divide(const double l[9], const double r[9], double out[9])
{
    for (int c = 0; c < 3; ++c) {
        if (!solve3(l, r + 3 * c, out + 3 * c))
            return 0;
    }
    return 1;
}

void skc_enc_rotation_target(skc_enc_clip *e, size_t j)
{
    const int32_t p = e->parents[j];
    for (size_t f = 0; f < e->F; ++f) {
        const float *r = e->rr[f * e->J + j];
        double d[9], qd[4];
        /* inverse(lossy parent) * reference parent, whatever they scale
         * (mirrors included), as the rotation nearest it. */
        if (p < 0 || !e->moves[j] ||
            !left_divide(e->lossy[f * e->J + (size_t)p].a, e->ref[f * e->J + (size_t)p].a, d)) {
            memcpy(e->tq[f], r, sizeof(e->tq[f]));
            continue;
        }
        matrix_quat(d, qd);
        const double dr[4] = {r[0], r[1], r[2], r[3]};
        double u[4];
        dquat_mul(u, qd, dr);
        const double n = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] + u[3] * u[3]);
        for (int k = 0; k < 4; ++k)
            e->tq[f][k] = (float)(u[k] / n);
    }
}

/* The values a quantized rotation stores, relative to the bind rotation
 * when relative is set: with four components the whole quaternion, its
 * sign chosen sample by sample so that it never jumps to the other side
 * (motion through half a turn keeps every component continuous); with three
 * x y z of the quaternion made w >= 0. Returns whether the three-component
 * form is continuous (no aligned sample has w < 0). */
static int rotation_values(skc_enc_clip *e, size_t j, int relative, int four)
{
    const float *bind = e->model->joints[j].rotation;
    float inv[4], prev[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    int continuous = 1;
    skr_quat_conjugate(inv, bind);
    for (size_t f = 0; f < e->pad; ++f) {
        const float *q = e->tq[f < e->F ? f : e->F - 1];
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

static double values_range(const skc_enc_clip *e)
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

void skc_enc_track_values(skc_enc_clip *e, size_t j, uint8_t kind, uint8_t flags)
{
    if (kind == SKP_TRACK_ROTATION) {
        const int four = (flags & SKP_TRACK_FOUR_COMPONENTS) != 0;
        e->C = four ? 4 : 3;
        rotation_values(e, j, (flags & SKP_TRACK_RELATIVE_TO_BIND) != 0, four);
        return;
    }
    e->C = 3;
    for (size_t f = 0; f < e->pad; ++f) {
        const float *v = skc_enc_ref_slot(e, kind, f < e->F ? f : e->F - 1, j);
        for (int k = 0; k < 3; ++k)
            e->x[f][k] = v[k];
    }
}

/* Quantize track (j, kind) as coarsely as keeps joint j within limit. */
static void search_track(skc_enc_clip *e, size_t j, uint8_t kind, double limit, skc_enc_track *t)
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
    skc_enc_track_values(e, j, kind, flags);
    const double range = values_range(e);
    /* A first guess from the reach (rotations) or the limit itself, then a
     * bisection in octaves between a passing and a failing tolerance. */
    double guess = kind == SKP_TRACK_ROTATION ? limit / (4.0 * e->reach[j]) : limit / 2.0;
    if (kind == SKP_TRACK_SCALE)
        guess = limit / (2.0 * e->reach[j]);
    guess = fmin(guess, range > 0.0 ? range : guess);
    double pass = 0.0, fail = 0.0;
    skc_enc_code best;
    memset(&best, 0, sizeof(best));
    double d = guess;
    for (int it = 0; it < 24; ++it) {
        skc_enc_code c;
        memset(&c, 0, sizeof(c));
        int ok = skc_enc_code_track(e, kind, flags, bind, d, &c) == 0;
        if (ok) {
            skc_enc_set_samples(e, kind, j);
            ok = joint_within(e, j, limit);
        }
        if (ok) {
            pass = d;
            skc_enc_code_free(&best);
            best = c;
            memcpy(e->best_samples, e->samples, e->F * sizeof(*e->samples));
        } else {
            fail = d;
            skc_enc_code_free(&c);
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
        t->status = SKC_ENC_QUANT;
        t->code = best;
        memcpy(e->samples, e->best_samples, e->F * sizeof(*e->samples));
        skc_enc_set_samples(e, kind, j);
    } else {
        /* Beyond what 24-bit indices reach: keep the floats. */
        skc_enc_code_free(&best);
        t->status = SKC_ENC_FLOAT;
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
 * x, y and z, with w rebuilt (so that it stays unit). Returns 0 when that
 * gives what the format refuses: a value rounded up past FLT_MAX, or a
 * rotation whose rounded x, y and z leave no w (past unit length). */
static int constant_rounded(uint8_t kind, const float v[4], int bits, float out[4])
{
    for (int k = 0; k < 3; ++k) {
        out[k] = round_significant(v[k], bits);
        if (!isfinite(out[k])) /* rounded up past FLT_MAX */
            return 0;
    }
    out[3] = 0.0f;
    if (kind == SKP_TRACK_ROTATION) {
        const double len2 =
            (double)out[0] * out[0] + (double)out[1] * out[1] + (double)out[2] * out[2];
        if (len2 > 1.0)
            return 0;
        const double w = sqrt(1.0 - len2);
        out[3] = (float)(v[3] < 0.0f ? -w : w);
    }
    return 1;
}

static void code_joint(skc_enc_clip *e, size_t j)
{
    const double budget = e->share[j] * e->eps * e->tighten;
    int anim[4] = {0, 0, 0, 0};
    if (e->tracks[j * 3 + SKP_TRACK_ROTATION - 1].present) {
        skc_enc_rotation_target(e, j);
        set_target(e, j);
    }
    const double base_err = joint_error(e, j);
    /* Bind or constant, each tested alone with the others as they are. */
    for (uint8_t kind = 1; kind <= 3; ++kind) {
        skc_enc_track *t = &e->tracks[j * 3 + kind - 1];
        const double quick = fmax(0.3 * budget, base_err * 1.05);
        if (!t->present) /* no track in the clip: bind */
            continue;
        set_constant(e, kind, j, bind_value(e, kind, j));
        if (joint_error(e, j) <= quick) {
            t->status = SKC_ENC_BIND;
            continue;
        }
        /* The constant: the middle of the range, per component. */
        float lo[4], hi[4], mid[4];
        const size_t n = kind == SKP_TRACK_ROTATION ? 4 : 3;
        for (size_t k = 0; k < n; ++k) {
            lo[k] = INFINITY;
            hi[k] = -INFINITY;
        }
        const float *first =
            kind == SKP_TRACK_ROTATION ? e->tq[0] : skc_enc_ref_slot(e, kind, 0, j);
        for (size_t f = 0; f < e->F; ++f) {
            const float *v =
                kind == SKP_TRACK_ROTATION ? e->tq[f] : skc_enc_ref_slot(e, kind, f, j);
            const float sign =
                kind == SKP_TRACK_ROTATION && skr_quat_dot(v, first) < 0.0f ? -1.0f : 1.0f;
            for (size_t k = 0; k < n; ++k) {
                lo[k] = fminf(lo[k], sign * v[k]);
                hi[k] = fmaxf(hi[k], sign * v[k]);
            }
        }
        for (size_t k = 0; k < n; ++k)
            mid[k] = (float)(0.5 * ((double)lo[k] + (double)hi[k])); /* no overflow */
        if (kind == SKP_TRACK_ROTATION)
            skr_quat_normalize(mid, mid);
        set_constant(e, kind, j, mid);
        if (joint_error(e, j) <= quick) {
            /* With as few significant bits as stay inside: zstd stores the
             * zero low bits of the floats in almost nothing (ArmyPilot's
             * clips 2 % smaller). */
            for (int bits = 2; bits < 24; ++bits) {
                float v[4];
                if (!constant_rounded(kind, mid, bits, v))
                    continue;
                set_constant(e, kind, j, v);
                if (joint_error(e, j) <= quick) {
                    memcpy(mid, v, sizeof(v));
                    break;
                }
            }
            set_constant(e, kind, j, mid);
            t->status = SKC_ENC_CONST;
            memcpy(t->value, mid, n * sizeof(float));
            continue;
        }
        if (kind == SKP_TRACK_ROTATION)
            set_target(e, j);
        else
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

static int clip_alloc(skc_enc_clip *e)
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
    e->o_shell = malloc((FJ ? FJ : 1) * sizeof(*e->o_shell));
    e->lossy = calloc(FJ ? FJ : 1, sizeof(*e->lossy));
    e->reach = malloc(e->J * sizeof(double));
    e->share = malloc(e->J * sizeof(double));
    e->tracks = calloc(e->J * 3, sizeof(skc_enc_track));
    e->x = malloc(e->pad * sizeof(*e->x));
    e->n = malloc(e->pad * sizeof(*e->n));
    e->rec = malloc(e->pad * sizeof(*e->rec));
    e->samples = malloc(e->pad * sizeof(*e->samples));
    e->sub = malloc(e->J * sizeof(*e->sub));
    e->in_sub = malloc(e->J ? e->J : 1);
    e->saved = malloc((FJ ? FJ : 1) * sizeof(*e->saved));
    e->saved_local = malloc(e->pad * sizeof(*e->saved_local));
    e->best_samples = malloc(e->pad * sizeof(*e->best_samples));
    e->worst_f = calloc(e->J ? e->J : 1, sizeof(*e->worst_f));
    e->new_worst_f = calloc(e->J ? e->J : 1, sizeof(*e->new_worst_f));
    e->path = calloc(e->J ? e->J : 1, sizeof(*e->path));
    e->tq = malloc(e->pad * sizeof(*e->tq));
    e->moves = calloc(e->J ? e->J : 1, 1);
    e->mid = malloc((e->J ? e->J : 1) * 2 * sizeof(*e->mid));
    return e->parents && e->rt && e->rr && e->rs && e->lt && e->lr && e->ls && e->ref && e->lossy &&
                   e->o_shell && e->reach && e->share && e->tracks && e->x && e->n && e->rec &&
                   e->samples && e->sub && e->in_sub && e->saved && e->saved_local &&
                   e->best_samples && e->worst_f && e->new_worst_f && e->path && e->tq &&
                   e->moves && e->mid
               ? 0
               : -1;
}

static void clip_release(skc_enc_clip *e)
{
    if (e->tracks) {
        for (size_t i = 0; i < e->J * 3; ++i)
            skc_enc_code_free(&e->tracks[i].code);
    }
    free(e->parents);
    free(e->rt);
    free(e->rr);
    free(e->rs);
    free(e->lt);
    free(e->lr);
    free(e->ls);
    free(e->ref);
    free(e->o_shell);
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
    free(e->best_samples);
    free(e->worst_f);
    free(e->new_worst_f);
    free(e->path);
    free(e->tq);
    free(e->moves);
    free(e->mid);
    free(e->pt_start);
    free(e->pt_q);
}

/* The points each joint's reach measure looks at besides its own shell:
 * where its errors carry. A child that moves: its position (its rotation
 * is compensated, so only the shift reaches it). A child that does not
 * move turns with the joint: its position pushed out by a shell, and what
 * its own children give, down to the first joints that move. In the
 * joint's reference frame, per frame (pt_q). Three vertices on the joint's
 * axes as far out as the farthest of these, as before, see up to 1.22x
 * less than a point off the axes gets, and more than a child on an axis
 * gets from a turn about that axis: the dwarf's own clip overshot twice at
 * fingers that do not move under a hand that does, and was coded three
 * times; now once, and the seed characters' clips are 1-2 % smaller.
 * Returns 0, or -1 when memory ran out. */
static int reach_points(skc_enc_clip *e)
{
    const size_t J = e->J, F = e->F;
    /* d is a point of its parent, and of each joint above for as long as
     * the joints on the way do not move: counted, then listed by joint. */
    size_t *start = calloc(J + 1, sizeof(size_t));
    if (!start)
        return -1;
    for (size_t d = 0; d < J; ++d) {
        for (int32_t a = e->parents[d]; a >= 0; a = e->parents[a]) {
            ++start[a + 1];
            if (e->moves[a])
                break;
        }
    }
    for (size_t j = 0; j < J; ++j)
        start[j + 1] += start[j];
    const size_t total = start[J];
    uint32_t *who = malloc((total ? total : 1) * sizeof(uint32_t));
    size_t *fill = calloc(J ? J : 1, sizeof(size_t));
    if (!who || !fill) {
        free(start);
        free(who);
        free(fill);
        return -1;
    }
    for (size_t d = 0; d < J; ++d) {
        for (int32_t a = e->parents[d]; a >= 0; a = e->parents[a]) {
            who[start[a] + fill[a]++] = (uint32_t)d;
            if (e->moves[a])
                break;
        }
    }
    free(fill);
    /* At most SKC_MAX_REACH_POINTS per joint, the farthest in the first
     * frame (a joint over hundreds of joints that do not move would
     * otherwise measure hundreds of points at every frame of every trial;
     * the nearer ones matter least, and the clip is measured in full at
     * the end all the same). */
    size_t kept = 0;
    for (size_t j = 0; j < J; ++j) {
        const size_t b = start[j], n = start[j + 1] - b;
        uint32_t *list = who + b;
        if (n > SKC_MAX_REACH_POINTS) {
            for (size_t x = 0; x < SKC_MAX_REACH_POINTS; ++x) {
                size_t best = x;
                double far = -1.0;
                for (size_t y = x; y < n; ++y) {
                    const double *pd = e->ref[list[y]].p, *pj = e->ref[j].p;
                    const double dx = pd[0] - pj[0], dy = pd[1] - pj[1], dz = pd[2] - pj[2];
                    const double d2 = dx * dx + dy * dy + dz * dz;
                    if (d2 > far) {
                        far = d2;
                        best = y;
                    }
                }
                const uint32_t t = list[x];
                list[x] = list[best];
                list[best] = t;
            }
        }
        const size_t keep = n < SKC_MAX_REACH_POINTS ? n : SKC_MAX_REACH_POINTS;
        memmove(who + kept, list, keep * sizeof(uint32_t));
        start[j] = kept;
        kept += keep;
    }
    start[J] = kept;
    const size_t P = kept;
    double(*q)[3] = malloc((F * P > 0 ? F * P : 1) * sizeof(*q));
    if (!q) {
        free(start);
        free(who);
        return -1;
    }
    for (size_t f = 0; f < F; ++f) {
        for (size_t j = 0; j < J; ++j) {
            const skc_xform *r = &e->ref[f * J + j];
            for (size_t k = start[j]; k < start[j + 1]; ++k) {
                const size_t d = who[k];
                const double *pd = e->ref[f * J + d].p;
                double v[3] = {pd[0] - r->p[0], pd[1] - r->p[1], pd[2] - r->p[2]};
                /* A joint that turns with j carries its shell vertices
                 * with it: a shell further out. */
                if (!e->moves[d]) {
                    const double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                    const double grow = len > 0.0 ? (len + e->shell) / len : 0.0;
                    for (int c = 0; c < 3; ++c)
                        v[c] *= grow;
                }
                double *out = q[f * P + k];
                if (!solve3(r->a, v, out))
                    out[0] = out[1] = out[2] = 0.0;
            }
        }
    }
    free(who);
    e->pt_start = start;
    e->pt_q = q;
    e->P = P;
    return 0;
}

/* Reference locals, model transforms, reach, shares and the reach's
 * points; 0, or -1 when memory ran out. */
static int clip_reference(skc_enc_clip *e)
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
        if (tr->kind == SKP_TRACK_ROTATION && tr->encoding == SKP_TRACK_UNIFORM) {
            /* It moves when it turns further from its first sample than
             * twice the angle that moves its shell by the tolerance (one
             * that turns less is mostly a constant, which compensation
             * would make a quantized track; once the angle: 0.5 % larger
             * on ArmyPilot, 1 % on bvh_test3, no input smaller). */
            const double lim = 2.0 * e->eps / e->shell;
            for (size_t f = 1; f < F && !e->moves[tr->joint]; ++f) {
                const double d = fabs(skr_quat_dot(tr->values + f * 4, tr->values));
                e->moves[tr->joint] |= 2.0 * acos(fmin(1.0, d)) > lim;
            }
        }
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
    /* Reach as one distance (the search's first guess): the shell, or the
     * farthest descendant's reach plus the distance to it. Depth and
     * height below for the shares. */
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
        /* A child that moves compensates its parent's rotation errors (its
         * own rotation is coded under the parent's lossy one): what reaches
         * it is the parent's error at its position, carried down the chain
         * as a translation. One that does not move turns with the parent. */
        e->reach[p] = fmax(e->reach[p], e->moves[j] ? d : e->reach[j] + d);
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
    for (size_t f = 0; f < F; ++f) {
        for (size_t j = 0; j < J; ++j) {
            const size_t i = f * J + j;
            skc_vertex_offsets(&e->ref[i], e->shell, e->o_shell[i]);
        }
    }
    return reach_points(e);
}

double skc_enc_clip_metric(skc_enc_clip *e)
{
    double worst = 0.0;
    for (size_t i = 0; i < e->F * e->J; ++i) {
        const double err = skc_vertex_error_at(&e->ref[i], &e->lossy[i], e->o_shell[i]);
        worst = err > worst ? err : worst;
    }
    return worst;
}

/* a + (b - a) w in double, rounded once: b - a of two finite floats can
 * overflow a float. */
static float lerp_once(float a, float b, float w)
{
    return (float)((double)a + ((double)b - (double)a) * (double)w);
}

/* The clip's largest error halfway between its samples, where the runtime
 * blends them (translations and scales linearly, rotations by nlerp), as
 * --verify and a player meet it. The search works at the samples; halfway
 * the errors of the hierarchy mostly stay inside the two around, but a
 * child's rotation coded under its parent's lossy one (compensation) moves
 * with both. */
static double clip_metric_between(skc_enc_clip *e)
{
    const float w = 0.5f;
    double worst = 0.0;
    skc_xform *ref = e->mid, *lossy = e->mid + e->J;
    for (size_t f = 0; f + 1 < e->F; ++f) {
        for (size_t j = 0; j < e->J; ++j) {
            const size_t a = f * e->J + j, b = a + e->J;
            const int32_t p = e->parents[j];
            float t[2][3], r[2][4], sc[2][3];
            for (int k = 0; k < 3; ++k) {
                t[0][k] = lerp_once(e->rt[a][k], e->rt[b][k], w);
                t[1][k] = lerp_once(e->lt[a][k], e->lt[b][k], w);
                sc[0][k] = lerp_once(e->rs[a][k], e->rs[b][k], w);
                sc[1][k] = lerp_once(e->ls[a][k], e->ls[b][k], w);
            }
            skr_quat_nlerp(r[0], e->rr[a], e->rr[b], w);
            skr_quat_nlerp(r[1], e->lr[a], e->lr[b], w);
            skc_xform lr, ll;
            skc_xform_from_trs(&lr, t[0], r[0], sc[0]);
            skc_xform_from_trs(&ll, t[1], r[1], sc[1]);
            if (p < 0) {
                ref[j] = lr;
                lossy[j] = ll;
            } else {
                skc_xform_mul(&ref[j], &ref[p], &lr);
                skc_xform_mul(&lossy[j], &lossy[p], &ll);
            }
            worst = fmax(worst, skc_vertex_error(&ref[j], &lossy[j], e->shell));
        }
    }
    return worst;
}

static void clip_code(skc_enc_clip *e)
{
    for (size_t j = 0; j < e->J; ++j) {
        for (int k = 0; k < 3; ++k) {
            skc_enc_track *t = &e->tracks[j * 3 + k];
            t->status = t->present ? SKC_ENC_QUANT : SKC_ENC_BIND;
        }
    }
    memcpy(e->lt, e->rt, e->F * e->J * sizeof(*e->lt));
    memcpy(e->lr, e->rr, e->F * e->J * sizeof(*e->lr));
    memcpy(e->ls, e->rs, e->F * e->J * sizeof(*e->ls));
    for (size_t j = 0; j < e->J; ++j)
        code_joint(e, j);
    e->err = skc_enc_clip_metric(e);
}

/* What the search leaves of the tolerance for the runtime's rounding: the
 * runtime hands out float transforms, so a joint far from the origin is
 * placed to within a float step of its coordinates (a capture clip 300
 * units out, 3e-5, a third of a percent of its tolerance), and the
 * lattice's blends between samples round otherwise than the search's.
 * Two float steps of the largest coordinate, at most a tenth of the
 * tolerance. */
static double float_margin(const skc_enc_clip *e, double eps)
{
    double far = 0.0;
    for (size_t i = 0; i < e->F * e->J; ++i) {
        for (int k = 0; k < 3; ++k)
            far = fmax(far, fabs(e->ref[i].p[k]));
    }
    const float f = (float)far;
    return fmin(2.0 * (double)(nextafterf(f, INFINITY) - f), 0.1 * eps);
}

/* Compress one clip in place; 0, or -1 when out of memory. */
static int compress_clip(const skc_model *model, skc_clip *cl, double eps, double shell)
{
    skc_enc_clip e;
    memset(&e, 0, sizeof(e));
    e.model = model;
    e.clip = cl;
    e.F = cl->frame_count;
    e.J = model->joint_count;
    e.g = segment_log2(cl->sample_rate);
    e.S = 1u << e.g;
    e.N = e.F > 1 ? (e.F - 2) / e.S + 1 : 0;
    e.pad = e.N * e.S + 1;
    e.short_end = e.N > 0 && (e.F - 1) % e.S != 0;
    e.eps = eps;
    e.shell = shell;
    e.tighten = 1.0;
    int rc = -1;
    if (clip_alloc(&e) != 0 || clip_reference(&e) != 0)
        goto done;
    e.eps = eps - float_margin(&e, eps);
    for (int attempt = 0; attempt < 4; ++attempt) {
        clip_code(&e);
        if (e.err <= e.eps) {
            skc_enc_clip_refine(&e);
            e.err = fmax(e.err, clip_metric_between(&e));
            if (e.err <= e.eps)
                break;
        }
        for (size_t i = 0; i < e.J * 3; ++i)
            skc_enc_code_free(&e.tracks[i].code);
        e.tighten *= attempt < 2 ? fmin(0.97, 0.99 * e.eps / e.err) : 0.25;
    }
    if (e.err > e.eps) {
        /* Every track as floats: the reference itself. */
        for (size_t i = 0; i < e.J * 3; ++i) {
            skc_enc_code_free(&e.tracks[i].code);
            e.tracks[i].status = e.tracks[i].present ? SKC_ENC_FLOAT : SKC_ENC_BIND;
        }
        e.err = 0.0;
    }
    rc = skc_enc_clip_store(&e, cl);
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
