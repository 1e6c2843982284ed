/* test_skin_dq.c - skr_dq_palette_job and dual-quaternion skr_skin_job.
 *
 *   - the palette job: R * (K * p) + t reproduces every palette matrix
 *     (rotations, non-uniform scale, mirrors), its real parts are unit, and
 *     rigid matrices get an exact identity K;
 *   - skinning against a reference in double that follows skr_pose.h's
 *     description step by step, for rigid palettes (the K step skipped)
 *     and scaled ones, in every stream layout of test_skin_layouts.h, once
 *     per implementation this CPU has;
 *   - one influence of weight 1: the same result as linear skinning;
 *   - the twist that linear skinning collapses (the candy wrapper) keeps
 *     its radius, and an influence given as -q (the same rotation) blends
 *     as q;
 *   - every invalid input is rejected.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr_pose.h"
/* internal: run one skinning implementation */
#include "../runtime/src/skr_skin_internal.h"

#include "test_check.h"
#include "test_skin_layouts.h"

#define JOINTS 8
#define MIRRORED_FIRST 6 /* in scaled palettes, joints 6 and 7 mirror */
#define DQF SKR_DQ_PALETTE_FLOATS
#define TS_PI 3.14159265358979323846

/* A palette matrix: rotation of up to max_angle radians about a random
 * axis, scale s (columns), translation. */
static void make_matrix(float m[16], double max_angle, const double s[3])
{
    double axis[3] = {tsl_frand(-1, 1), tsl_frand(-1, 1), tsl_frand(-1, 1)};
    const double al = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]) + 1e-9;
    const double half = 0.5 * tsl_frand(-1, 1) * max_angle;
    const double q[4] = {axis[0] / al * sin(half), axis[1] / al * sin(half),
                         axis[2] / al * sin(half), cos(half)};
    tsl_palette_matrix(m, q, s);
}

/* Rotations up to 120 degrees from the identity, so that two joints may lie
 * more than 180 degrees apart (their real parts in opposite hemispheres).
 * scaled: non-uniform scale, and mirrors from MIRRORED_FIRST on. */
static void make_palette(float palette[16 * JOINTS], int scaled)
{
    for (int j = 0; j < JOINTS; ++j) {
        double s[3] = {1, 1, 1};
        if (scaled) {
            for (int k = 0; k < 3; ++k)
                s[k] = tsl_frand(0.6f, 1.6f);
            if (j >= MIRRORED_FIRST)
                s[0] = -s[0];
        }
        make_matrix(palette + 16 * j, 2.0 * TS_PI / 3.0, s);
    }
}

static void dq_palette(const float *palette, uint32_t count, float *out)
{
    const skr_dq_palette_job job = {.palette = palette, .palette_count = count, .output = out};
    CHECK(skr_dq_palette_job_run(&job) == SKR_OK, "dq palette job failed");
}

static int mirrored_palette; /* make_vertex: whether joints >= MIRRORED_FIRST exist */

static void make_vertex(float p[3], float n[3], uint16_t j[4], float w[4])
{
    tsl_random_point_normal(p, n);
    /* mirrored joints only blend with each other (a blend of mirrored and
     * unmirrored K can be singular) */
    if (mirrored_palette && tsl_frand(0, 1) < 0.2f)
        tsl_random_influences(j, w, MIRRORED_FIRST, JOINTS - MIRRORED_FIRST, 0.05f);
    else
        tsl_random_influences(j, w, 0, MIRRORED_FIRST, 0.05f);
}

/* ---- reference ---------------------------------------------------------- */

static void cross(double o[3], const double a[3], const double b[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Rotate v by the unit quaternion r (x y z w) as a matrix would. */
static void rotate(double o[3], const double r[4], const double v[3])
{
    double m[9];
    tsl_quat_to_mat3(m, r);
    for (int i = 0; i < 3; ++i)
        o[i] = m[i] * v[0] + m[3 + i] * v[1] + m[6 + i] * v[2];
}

/* Skr_pose.h's description, in double: hemisphere-aligned weighted sum,
 * normalised by the real part; blended K first; translation from the dual
 * part as 2 d r*; normal through K's inverse-transpose, then rotated. */
static int ref_dq(const float *palette, const uint16_t j[4], const float w[4], const float p[3],
                  const float n[3], double op[3], double on[3])
{
    const float *q0 = palette + DQF * j[0];
    double b[8] = {0}, k[9] = {0};
    for (int i = 0; i < 4; ++i) {
        const float *q = palette + DQF * j[i];
        const float dot = (q[0] * q0[0] + q[1] * q0[1]) + (q[2] * q0[2] + q[3] * q0[3]);
        const double s = signbit(dot) ? -1.0 : 1.0;
        for (int c = 0; c < 8; ++c)
            b[c] += s * w[i] * q[c];
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r)
                k[3 * c + r] += (double)w[i] * q[8 + 4 * c + r];
    }
    const double len = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
    if (!(len > 1e-3))
        return 0;
    const double r[4] = {b[0] / len, b[1] / len, b[2] / len, b[3] / len};
    const double d[4] = {b[4] / len, b[5] / len, b[6] / len, b[7] / len};
    /* t = 2 (d * conj(r)).xyz */
    double rd[3];
    const double rv[3] = {r[0], r[1], r[2]}, dv[3] = {d[0], d[1], d[2]};
    cross(rd, rv, dv);
    double t[3];
    for (int i = 0; i < 3; ++i)
        t[i] = 2.0 * (r[3] * d[i] - d[3] * r[i] + rd[i]);
    const double kp[3] = {k[0] * p[0] + k[3] * p[1] + k[6] * p[2],
                          k[1] * p[0] + k[4] * p[1] + k[7] * p[2],
                          k[2] * p[0] + k[5] * p[1] + k[8] * p[2]};
    rotate(op, r, kp);
    for (int i = 0; i < 3; ++i)
        op[i] += t[i];
    /* inverse-transpose of K by cofactors: columns b x c, c x a, a x b */
    const double a3[3] = {k[0], k[1], k[2]}, b3[3] = {k[3], k[4], k[5]}, c3[3] = {k[6], k[7], k[8]};
    double c0[3], c1[3], c2[3];
    cross(c0, b3, c3);
    cross(c1, c3, a3);
    cross(c2, a3, b3);
    const double det = a3[0] * c0[0] + a3[1] * c0[1] + a3[2] * c0[2];
    if (!(fabs(det) > 1e-6))
        return 0;
    double kn[3];
    for (int i = 0; i < 3; ++i)
        kn[i] = (c0[i] * n[0] + c1[i] * n[1] + c2[i] * n[2]) / det;
    rotate(on, r, kn);
    const double nl = sqrt(on[0] * on[0] + on[1] * on[1] + on[2] * on[2]);
    for (int i = 0; i < 3; ++i)
        on[i] /= nl;
    return 1;
}

/* Skin n packed vertices with method and impl. */
static void skin(skr_skinning method, const float *palette, uint32_t palette_count, uint32_t n,
                 const uint16_t *j, const float *w, const float *pos, const float *nrm, float *op,
                 float *on, skr_skin_impl impl)
{
    const skr_skin_job job = {.vertex_count = n,
                              .palette = palette,
                              .palette_count = palette_count,
                              .joints = j,
                              .weights = w,
                              .in_positions = pos,
                              .in_normals = nrm,
                              .out_positions = op,
                              .out_normals = on,
                              .method = method};
    CHECK(skr_skin_job_run_impl(&job, impl) == SKR_OK, "skin job (method %d, %s) failed",
          (int)method, skr_skin_impl_name(impl));
}

/* ---- tests -------------------------------------------------------------- */

static void test_palette_job(void)
{
    float palette[16 * JOINTS * 2], dq[DQF * JOINTS * 2];
    make_palette(palette, 0);
    make_palette(palette + 16 * JOINTS, 1);
    dq_palette(palette, 2 * JOINTS, dq);
    double worst = 0.0, worst_unit = 0.0;
    int rigid_exact = 1, scaled_kept = 1;
    for (int jt = 0; jt < 2 * JOINTS; ++jt) {
        const float *m = palette + 16 * jt, *q = dq + DQF * jt;
        const double r[4] = {q[0], q[1], q[2], q[3]};
        worst_unit = fmax(worst_unit,
                          fabs(sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]) - 1.0));
        /* t = 2 d r* */
        const double rv[3] = {r[0], r[1], r[2]}, dv[3] = {q[4], q[5], q[6]};
        double rd[3], t[3];
        cross(rd, rv, dv);
        for (int i = 0; i < 3; ++i)
            t[i] = 2.0 * (r[3] * dv[i] - q[7] * r[i] + rd[i]);
        for (int trial = 0; trial < 8; ++trial) {
            const double p[3] = {tsl_frand(-3, 3), tsl_frand(-3, 3), tsl_frand(-3, 3)};
            double kp[3], rp[3];
            for (int i = 0; i < 3; ++i)
                kp[i] = q[8 + i] * p[0] + q[12 + i] * p[1] + q[16 + i] * p[2];
            rotate(rp, r, kp);
            for (int i = 0; i < 3; ++i) {
                const double want = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
                worst = fmax(worst, fabs(rp[i] + t[i] - want));
            }
        }
        static const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
        const int exact = memcmp(q + 8, identity, sizeof(identity)) == 0;
        if (jt < JOINTS)
            rigid_exact &= exact;
        else
            scaled_kept &= !exact;
    }
    CHECK(worst < 2e-5, "R (K p) + t differs from M p by %g", worst);
    CHECK(worst_unit < 1e-6, "real parts off unit length by %g", worst_unit);
    CHECK(rigid_exact, "a rigid palette matrix got a K that is not exactly the identity");
    CHECK(scaled_kept, "a scaled palette matrix got the identity K");

    int cases = 0;
    const skr_dq_palette_job good = {.palette = palette, .palette_count = 1, .output = dq};
    CHECK(skr_dq_palette_job_validate(&good) == SKR_OK, "valid dq palette job rejected");
#define REJECT(what, edit)                                                                         \
    do {                                                                                           \
        skr_dq_palette_job bad = good;                                                             \
        edit;                                                                                      \
        CHECK(skr_dq_palette_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT, "%s accepted", what); \
        CHECK(skr_dq_palette_job_run(&bad) == SKR_ERR_INVALID_ARGUMENT, "%s: run accepted", what); \
        ++cases;                                                                                   \
    } while (0)
    REJECT("NULL palette", bad.palette = NULL);
    REJECT("NULL output", bad.output = NULL);
    REJECT("palette_count 0", bad.palette_count = 0);
#undef REJECT
    CHECK(skr_dq_palette_job_validate(NULL) == SKR_ERR_INVALID_ARGUMENT, "NULL job accepted");
    CHECK(skr_dq_palette_job_run(NULL) == SKR_ERR_INVALID_ARGUMENT, "NULL job run accepted");
    printf("dq palette job: %d matrices (rotations up to 120 degrees, scale, mirrors) "
           "reproduced within %.2g, real parts unit within %.2g, rigid K exact; %d invalid "
           "inputs rejected\n",
           2 * JOINTS, worst, worst_unit, cases + 1);
}

static void test_random_layouts(skr_skin_impl impl)
{
    for (int scaled = 0; scaled < 2; ++scaled) {
        float palette[16 * JOINTS], dq[DQF * JOINTS];
        make_palette(palette, scaled);
        dq_palette(palette, JOINTS, dq);
        /* -q is the same motion as q: negating every other joint's dual
         * quaternion puts neighbours in opposite hemispheres */
        for (int jt = 1; jt < JOINTS; jt += 2)
            for (int c = 0; c < 8; ++c)
                dq[DQF * jt + c] = -dq[DQF * jt + c];
        mirrored_palette = scaled;
        tsl_run run = {.palette = dq,
                       .palette_count = JOINTS,
                       .method = SKR_SKINNING_DUAL_QUATERNION,
                       .impl = impl,
                       .ref = ref_dq,
                       .make_vertex = make_vertex};
        const int runs = tsl_run_all(&run);
        printf("[%s] dual-quaternion skinning, %s palette, vs double reference: %d runs (%zu "
               "layouts x %zu vertex counts), max position error %.2g (relative), max normal "
               "error %.2g\n",
               skr_skin_impl_name(impl), scaled ? "scaled and mirrored" : "rigid", runs,
               TSL_LAYOUT_COUNT, TSL_COUNT_COUNT, run.max_pos_err, run.max_nrm_err);
    }
}

/* One influence of weight 1: DQ gives M p, as linear skinning does. */
static void test_one_influence(skr_skin_impl impl)
{
    enum { N = 41 };
    float palette[16 * JOINTS], dq[DQF * JOINTS];
    make_palette(palette, 1);
    dq_palette(palette, JOINTS, dq);
    float pos[N * 3], nrm[N * 3], w[N * 4], lp[N * 3], ln[N * 3], qp[N * 3], qn[N * 3];
    uint16_t j[N * 4];
    for (int i = 0; i < N; ++i) {
        for (int k = 0; k < 3; ++k) {
            pos[3 * i + k] = tsl_frand(-3, 3);
            nrm[3 * i + k] = tsl_frand(-1, 1);
        }
        for (int k = 0; k < 4; ++k) {
            j[4 * i + k] = (uint16_t)(i % JOINTS);
            w[4 * i + k] = k == 0 ? 1.0f : 0.0f;
        }
    }
    skin(SKR_SKINNING_LINEAR, palette, JOINTS, N, j, w, pos, nrm, lp, ln, impl);
    skin(SKR_SKINNING_DUAL_QUATERNION, dq, JOINTS, N, j, w, pos, nrm, qp, qn, impl);
    double ep = 0.0, en = 0.0;
    for (int i = 0; i < 3 * N; ++i) {
        ep = fmax(ep, fabs(lp[i] - qp[i]));
        en = fmax(en, fabs(ln[i] - qn[i]));
    }
    CHECK(ep < 2e-5 && en < 1e-5,
          "[%s] one influence: DQ differs from linear by %g (positions), %g (normals)",
          skr_skin_impl_name(impl), ep, en);
    printf("[%s] one influence of weight 1: DQ and linear agree within %.2g (positions), %.2g "
           "(normals)\n",
           skr_skin_impl_name(impl), ep, en);
}

/* A tube along Y from joint 0 (y = 0) to joint 1 (y = 2) with weights
 * going linearly from one to the other; joint 1 twists the far end by 150
 * degrees about Y. The middle ring, half and half, shrinks to cos(75) of
 * its radius under linear blending and keeps it under dual quaternions. */
static void test_candy_wrapper(skr_skin_impl impl)
{
    enum { RINGS = 9, SIDES = 16, N = RINGS * SIDES };
    const double twist = 150.0 * TS_PI / 180.0;
    float palette[32] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const float c = (float)cos(twist), s = (float)sin(twist);
    const float twisted[16] = {c, 0, -s, 0, 0, 1, 0, 0, s, 0, c, 0, 0, 0, 0, 1};
    memcpy(palette + 16, twisted, sizeof(twisted));
    float dq[2 * DQF];
    dq_palette(palette, 2, dq);
    float pos[N * 3], nrm[N * 3], w[N * 4], lp[N * 3], ln[N * 3], qp[N * 3], qn[N * 3];
    uint16_t j[N * 4];
    for (int r = 0; r < RINGS; ++r)
        for (int k = 0; k < SIDES; ++k) {
            const int i = r * SIDES + k;
            const double a = 2.0 * TS_PI * k / SIDES;
            pos[3 * i + 0] = (float)(0.5 * cos(a));
            pos[3 * i + 1] = 2.0f * r / (RINGS - 1);
            pos[3 * i + 2] = (float)(0.5 * sin(a));
            nrm[3 * i + 0] = (float)cos(a);
            nrm[3 * i + 1] = 0.0f;
            nrm[3 * i + 2] = (float)sin(a);
            const float t = (float)r / (RINGS - 1);
            const uint16_t jj[4] = {0, 1, 0, 0};
            const float ww[4] = {1.0f - t, t, 0.0f, 0.0f};
            memcpy(j + 4 * i, jj, sizeof(jj));
            memcpy(w + 4 * i, ww, sizeof(ww));
        }
    skin(SKR_SKINNING_LINEAR, palette, 2, N, j, w, pos, nrm, lp, ln, impl);
    skin(SKR_SKINNING_DUAL_QUATERNION, dq, 2, N, j, w, pos, nrm, qp, qn, impl);
    const int mid = RINGS / 2;
    double lin_r = 0.0, dq_min = 1e9, dq_max = 0.0, dq_y = 0.0;
    for (int k = 0; k < SIDES; ++k) {
        const int i = mid * SIDES + k;
        lin_r += hypot(lp[3 * i], lp[3 * i + 2]) / SIDES;
        const double rr = hypot(qp[3 * i], qp[3 * i + 2]);
        dq_min = fmin(dq_min, rr);
        dq_max = fmax(dq_max, rr);
        dq_y = fmax(dq_y, fabs(qp[3 * i + 1] - 1.0));
    }
    double worst_ring = 0.0;
    for (int i = 0; i < N; ++i)
        worst_ring = fmax(worst_ring, fabs(hypot(qp[3 * i], qp[3 * i + 2]) - 0.5));
    const double expect_lin = 0.5 * cos(0.5 * twist);
    CHECK(fabs(lin_r - expect_lin) < 1e-4, "[%s] linear middle ring radius %g, expected %g",
          skr_skin_impl_name(impl), lin_r, expect_lin);
    CHECK(worst_ring < 1e-5 && dq_y < 1e-5,
          "[%s] DQ rings off radius 0.5 by %g, middle ring off its height by %g",
          skr_skin_impl_name(impl), worst_ring, dq_y);
    printf("[%s] candy wrapper, 150 degree twist: middle ring radius 0.5 -> linear %.4f (%.0f%% "
           "of it), dual quaternion %.6f .. %.6f\n",
           skr_skin_impl_name(impl), lin_r, 100.0 * lin_r / 0.5, dq_min, dq_max);
}

/* Joint 1 is joint 0's rotation with its real and dual parts negated (the
 * same motion): half-and-half blends must not cancel. */
static void test_antipodal(skr_skin_impl impl)
{
    enum { N = 19 };
    float palette[16];
    const double s[3] = {1, 1, 1};
    make_matrix(palette, 2.0, s);
    float dq[2 * DQF];
    dq_palette(palette, 1, dq);
    memcpy(dq + DQF, dq, sizeof(float) * DQF);
    for (int c = 0; c < 8; ++c)
        dq[DQF + c] = -dq[DQF + c];
    float pos[N * 3], nrm[N * 3], w[N * 4], op[N * 3], on[N * 3];
    uint16_t j[N * 4];
    for (int i = 0; i < N; ++i) {
        for (int k = 0; k < 3; ++k) {
            pos[3 * i + k] = tsl_frand(-3, 3);
            nrm[3 * i + k] = k == 1 ? 1.0f : 0.0f;
        }
        const uint16_t jj[4] = {(uint16_t)(i & 1), (uint16_t)(1 - (i & 1)), 0, 0};
        const float ww[4] = {0.5f, 0.5f, 0.0f, 0.0f};
        memcpy(j + 4 * i, jj, sizeof(jj));
        memcpy(w + 4 * i, ww, sizeof(ww));
    }
    skin(SKR_SKINNING_DUAL_QUATERNION, dq, 2, N, j, w, pos, nrm, op, on, impl);
    double worst = 0.0;
    for (int i = 0; i < N; ++i)
        for (int k = 0; k < 3; ++k) {
            const float *p = pos + 3 * i;
            const double want =
                palette[k] * p[0] + palette[4 + k] * p[1] + palette[8 + k] * p[2] + palette[12 + k];
            worst = fmax(worst, fabs(op[3 * i + k] - want));
        }
    CHECK(worst < 2e-5, "[%s] q blended with -q moves vertices by %g from q's motion",
          skr_skin_impl_name(impl), worst);
}

static void test_validation(void)
{
    float dq[DQF] = {0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    float pos[6] = {1, 2, 3, 4, 5, 6}, nrm[6] = {0, 0, 1, 0, 0, 1};
    float w[8] = {1, 0, 0, 0, 0, 0, 0, 0};
    uint16_t j[8] = {0};
    float op[6] = {9, 9, 9, 9, 9, 9}, on[6] = {9, 9, 9, 9, 9, 9};
    skr_skin_job job = {.vertex_count = 2,
                        .palette = dq,
                        .palette_count = 1,
                        .joints = j,
                        .weights = w,
                        .in_positions = pos,
                        .in_normals = nrm,
                        .out_positions = op,
                        .out_normals = on,
                        .method = SKR_SKINNING_DUAL_QUATERNION};
    CHECK(skr_skin_job_run(&job) == SKR_OK, "identity DQ job rejected");
    /* the second vertex has no weight: with a rigid palette it is neither
     * rotated nor moved */
    CHECK(memcmp(op, pos, sizeof(pos)) == 0, "identity DQ palette moved vertices");
    CHECK(on[5] == 1.0f && on[3] == 0.0f && on[4] == 0.0f, "weightless vertex normal changed");
    skr_skin_job bad = job;
    bad.method = SKR_SKINNING_COUNT;
    CHECK(skr_skin_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT, "method COUNT accepted");
    bad = job;
    bad.palette = NULL;
    CHECK(skr_skin_job_run(&bad) == SKR_ERR_INVALID_ARGUMENT, "DQ job without palette accepted");
    bad = job;
    bad.in_positions_stride = 10;
    CHECK(skr_skin_job_run(&bad) == SKR_ERR_INVALID_ARGUMENT, "DQ job with stride 10 accepted");
}

int main(void)
{
    tsl_rng = 0x2468ACE1u;
    test_palette_job();
    int tested = 0;
    for (int i = 1; i < SKR_SKIN_IMPL_COUNT; ++i) {
        const skr_skin_impl impl = (skr_skin_impl)i;
        if (!skr_skin_impl_available(impl)) {
            printf("[%s] not available in this build or on this CPU: not tested\n",
                   skr_skin_impl_name(impl));
            continue;
        }
        test_random_layouts(impl);
        test_one_influence(impl);
        test_candy_wrapper(impl);
        test_antipodal(impl);
        ++tested;
    }
    printf("dual-quaternion skinning tested with %d implementations\n", tested);
    test_validation();
    return tc_summary("test_skin_dq");
}
