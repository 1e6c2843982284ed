/* test_skin.c - skr_palette_job and linear skr_skin_job against a plain reference:
 * a full 4x4 blend per vertex and an explicit inverse-transpose, in double.
 * The skinning checks run once per implementation this CPU has (portable
 * C, AVX2, AVX-512; see runtime/src/skr_skin_internal.h), so each is
 * tested on a machine that has them all. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr_pose.h"
/* internal: run one skinning implementation */
#include "../runtime/src/skr_skin_internal.h"

static int failures;

/* The implementation every skinning run below uses. */
static skr_skin_impl impl = SKR_SKIN_IMPL_AUTO;

#define CHECK(cond, ...)                                                                           \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            printf("FAIL %s:%d: ", __FILE__, __LINE__);                                            \
            printf(__VA_ARGS__);                                                                   \
            printf("\n");                                                                          \
            ++failures;                                                                            \
        }                                                                                          \
    } while (0)

#include "test_skin_layouts.h"

/* ---- reference ---------------------------------------------------------- */

/* 4x4 inverse by cofactor expansion, column-major, double. Returns 0 when
 * singular. */
static int ref_invert(double out[16], const double m[16])
{
    double inv[16];
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] +
             m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] -
             m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] +
             m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] -
              m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] -
             m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] +
             m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] -
             m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] +
              m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] +
             m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] -
             m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] +
              m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] -
              m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] -
             m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] +
             m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] -
              m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] +
              m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
    double det = m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
    if (fabs(det) < 1e-12)
        return 0;
    for (int i = 0; i < 16; ++i)
        out[i] = inv[i] / det;
    return 1;
}

/* Skin one vertex the obvious way. Returns 0 if the matrix is singular. */
static int ref_skin(const float *palette, const uint16_t j[4], const float w[4], const float p[3],
                    const float n[3], double op[3], double on[3])
{
    double m[16] = {0};
    for (int k = 0; k < 4; ++k)
        for (int e = 0; e < 16; ++e)
            m[e] += (double)w[k] * palette[16 * j[k] + e];
    for (int r = 0; r < 3; ++r)
        op[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
    double inv[16];
    if (!ref_invert(inv, m))
        return 0;
    /* inverse-transpose: (inv^T)[row r][col c] = inv[row c][col r] = inv[r * 4 + c] */
    double len = 0;
    for (int r = 0; r < 3; ++r) {
        on[r] = inv[r * 4 + 0] * n[0] + inv[r * 4 + 1] * n[1] + inv[r * 4 + 2] * n[2];
        len += on[r] * on[r];
    }
    len = sqrt(len);
    for (int r = 0; r < 3; ++r)
        on[r] /= len;
    return 1;
}

/* ---- random data -------------------------------------------------------- */

#define JOINTS 8
#define MIRRORED_FIRST 6 /* joints 6 and 7 mirror (negative x scale) */

/* Rotations within about 50 degrees of each other (neighbouring bones), so
 * blended matrices stay well conditioned; non-uniform scale; translation. */
static void make_palette(float palette[16 * JOINTS])
{
    for (int j = 0; j < JOINTS; ++j) {
        double axis[3] = {tsl_frand(-1, 1), tsl_frand(-1, 1), tsl_frand(-1, 1)};
        double al = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]) + 1e-9;
        double angle = tsl_frand(-0.45f, 0.45f);
        double q[4] = {axis[0] / al * sin(angle), axis[1] / al * sin(angle),
                       axis[2] / al * sin(angle), cos(angle)};
        double s[3] = {tsl_frand(0.6f, 1.6f), tsl_frand(0.6f, 1.6f), tsl_frand(0.6f, 1.6f)};
        if (j >= MIRRORED_FIRST)
            s[0] = -s[0];
        tsl_palette_matrix(palette + 16 * j, q, s);
    }
}

static void make_vertex(float p[3], float n[3], uint16_t j[4], float w[4])
{
    tsl_random_point_normal(p, n);
    if (tsl_frand(0, 1) < 0.2f)
        tsl_random_influences(j, w, MIRRORED_FIRST, JOINTS - MIRRORED_FIRST, 0.0f);
    else
        tsl_random_influences(j, w, 0, MIRRORED_FIRST, 0.0f);
}

/* ---- tests -------------------------------------------------------------- */

static double max_pos_err, max_nrm_err;

static void test_random_layouts(void)
{
    float palette[16 * JOINTS];
    make_palette(palette);
    tsl_run run = {.palette = palette,
                   .palette_count = JOINTS,
                   .method = SKR_SKINNING_LINEAR,
                   .impl = impl,
                   .ref = ref_skin,
                   .make_vertex = make_vertex};
    const int runs = tsl_run_all(&run);
    max_pos_err = run.max_pos_err;
    max_nrm_err = run.max_nrm_err;
    printf("[%s] random skinning vs 4x4 reference with explicit inverse-transpose: %d runs "
           "(%zu layouts x %zu vertex counts), max position error %.2g (relative), "
           "max normal error %.2g\n",
           skr_skin_impl_name(impl), runs, TSL_LAYOUT_COUNT, TSL_COUNT_COUNT, max_pos_err,
           max_nrm_err);
}

static void test_one_joint_identity(void)
{
    float palette[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    enum { N = 37 };
    float pos[N * 3], nrm[N * 3], w[N * 4], op[N * 3], on[N * 3];
    uint16_t j[N * 4] = {0};
    for (int i = 0; i < N; ++i) {
        for (int k = 0; k < 3; ++k)
            pos[i * 3 + k] = tsl_frand(-10, 10);
        nrm[i * 3 + 0] = 0.0f;
        nrm[i * 3 + 1] = (i % 2) ? 1.0f : -1.0f;
        nrm[i * 3 + 2] = 0.0f;
        w[i * 4 + 0] = 1.0f;
        w[i * 4 + 1] = w[i * 4 + 2] = w[i * 4 + 3] = 0.0f;
    }
    skr_skin_job job = {0};
    job.vertex_count = N;
    job.palette = palette;
    job.palette_count = 1;
    job.joints = j;
    job.weights = w;
    job.in_positions = pos;
    job.in_normals = nrm;
    job.out_positions = op;
    job.out_normals = on;
    CHECK(skr_skin_job_run_impl(&job, impl) == SKR_OK, "one joint identity: run failed");
    CHECK(memcmp(op, pos, sizeof(pos)) == 0, "one joint identity: positions changed");
    /* normals are renormalised, which may cost an ulp */
    double err = 0;
    for (int i = 0; i < N * 3; ++i)
        err = fmax(err, fabs(on[i] - nrm[i]));
    CHECK(err <= 2.5e-7, "one joint identity: normals changed by %g", err);
    printf("[%s] one joint, identity palette: %d positions copied exactly, normals within %.2g\n",
           skr_skin_impl_name(impl), N, err);
}

static void test_degenerate_normal(void)
{
    /* scale 0 on every axis: position collapses to the translation, the
     * normal has no direction and must come out as zero, not NaN */
    float palette[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 1};
    enum { N = 12 };
    float pos[N * 3], nrm[N * 3], w[N * 4], op[N * 3], on[N * 3];
    uint16_t j[N * 4] = {0};
    for (int i = 0; i < N; ++i) {
        pos[i * 3] = pos[i * 3 + 1] = pos[i * 3 + 2] = (float)i;
        nrm[i * 3] = 1.0f;
        nrm[i * 3 + 1] = nrm[i * 3 + 2] = 0.0f;
        w[i * 4] = 1.0f;
        w[i * 4 + 1] = w[i * 4 + 2] = w[i * 4 + 3] = 0.0f;
    }
    skr_skin_job job = {0};
    job.vertex_count = N;
    job.palette = palette;
    job.palette_count = 1;
    job.joints = j;
    job.weights = w;
    job.in_positions = pos;
    job.in_normals = nrm;
    job.out_positions = op;
    job.out_normals = on;
    CHECK(skr_skin_job_run_impl(&job, impl) == SKR_OK, "zero scale: run failed");
    int ok = 1;
    for (int i = 0; i < N; ++i)
        for (int k = 0; k < 3; ++k)
            if (op[i * 3 + k] != (float)(k + 1) || on[i * 3 + k] != 0.0f)
                ok = 0;
    CHECK(ok, "[%s] zero scale: expected positions (1,2,3) and zero normals",
          skr_skin_impl_name(impl));
    printf("[%s] zero-scale palette: positions at the translation, normals zero (no NaN)\n",
           skr_skin_impl_name(impl));
}

static void test_palette_job(void)
{
    skr_joint joints[2];
    memset(joints, 0, sizeof(joints));
    float model[32];
    for (int i = 0; i < 16; ++i) {
        joints[0].inverse_bind[i] = tsl_frand(-1, 1);
        joints[1].inverse_bind[i] = tsl_frand(-1, 1);
        model[i] = tsl_frand(-1, 1);
        model[16 + i] = tsl_frand(-1, 1);
    }
    skr_pack pack;
    memset(&pack, 0, sizeof(pack));
    pack.joint_count = 2;
    pack.joints = joints;
    float out[32];
    skr_palette_job job = {&pack, model, 2, out, 2};
    CHECK(skr_palette_job_run(&job) == SKR_OK, "palette job failed");
    double err = 0;
    for (int j = 0; j < 2; ++j)
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) {
                double v = 0;
                for (int k = 0; k < 4; ++k)
                    v += (double)model[16 * j + k * 4 + r] * joints[j].inverse_bind[c * 4 + k];
                err = fmax(err, fabs(v - out[16 * j + c * 4 + r]));
            }
    CHECK(err < 1e-5, "palette = model * inverse_bind: error %g", err);

    skr_palette_job bad = job;
    bad.pack = NULL;
    CHECK(skr_palette_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT,
          "palette: NULL pack accepted");
    bad = job;
    bad.model = NULL;
    CHECK(skr_palette_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT,
          "palette: NULL model accepted");
    bad = job;
    bad.output = NULL;
    CHECK(skr_palette_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT,
          "palette: NULL output accepted");
    bad = job;
    bad.model_count = 1;
    CHECK(skr_palette_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT,
          "palette: short model accepted");
    bad = job;
    bad.output_count = 1;
    CHECK(skr_palette_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT,
          "palette: short output accepted");
    CHECK(skr_palette_job_validate(NULL) == SKR_ERR_INVALID_ARGUMENT, "palette: NULL job accepted");
    printf(
        "palette job: model * inverse_bind for 2 joints (error %.2g); 6 invalid inputs rejected\n",
        err);
}

static void test_validation(void)
{
    float palette[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    float pos[6] = {1, 2, 3, 4, 5, 6}, nrm[6] = {0, 0, 1, 0, 0, 1};
    float w[8] = {1, 0, 0, 0, 1, 0, 0, 0};
    uint16_t j[8] = {0};
    float op[6] = {9, 9, 9, 9, 9, 9}, on[6] = {9, 9, 9, 9, 9, 9};
    skr_skin_job good = {0};
    good.vertex_count = 2;
    good.palette = palette;
    good.palette_count = 1;
    good.joints = j;
    good.weights = w;
    good.in_positions = pos;
    good.in_normals = nrm;
    good.out_positions = op;
    good.out_normals = on;
    CHECK(skr_skin_job_validate(&good) == SKR_OK, "valid job rejected");

    int cases = 0;
#define REJECT(what, edit)                                                                         \
    do {                                                                                           \
        skr_skin_job bad = good;                                                                   \
        edit;                                                                                      \
        CHECK(skr_skin_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT, "%s accepted", what);       \
        CHECK(skr_skin_job_run(&bad) == SKR_ERR_INVALID_ARGUMENT, "%s: run accepted", what);       \
        ++cases;                                                                                   \
    } while (0)
    REJECT("NULL palette", bad.palette = NULL);
    REJECT("palette_count 0", bad.palette_count = 0);
    REJECT("NULL joints", bad.joints = NULL);
    REJECT("NULL weights", bad.weights = NULL);
    REJECT("NULL in_positions", bad.in_positions = NULL);
    REJECT("NULL out_positions", bad.out_positions = NULL);
    REJECT("in_normals without out_normals", bad.out_normals = NULL);
    REJECT("out_normals without in_normals", bad.in_normals = NULL);
    REJECT("joints stride 6", bad.joints_stride = 6);
    REJECT("joints stride 9", bad.joints_stride = 9);
    REJECT("weights stride 12", bad.weights_stride = 12);
    REJECT("weights stride 18", bad.weights_stride = 18);
    REJECT("in_positions stride 8", bad.in_positions_stride = 8);
    REJECT("in_positions stride 13", bad.in_positions_stride = 13);
    REJECT("in_normals stride 4", bad.in_normals_stride = 4);
    REJECT("out_positions stride 11", bad.out_positions_stride = 11);
    REJECT("out_normals stride 10", bad.out_normals_stride = 10);
    REJECT("misaligned palette",
           bad.palette = (const float *)(const void *)((const char *)palette + 1));
    REJECT("misaligned joints", bad.joints = (const uint16_t *)(const void *)((const char *)j + 1));
    REJECT("misaligned weights", bad.weights = (const float *)(const void *)((const char *)w + 2));
    REJECT("misaligned in_positions",
           bad.in_positions = (const float *)(const void *)((const char *)pos + 1));
    REJECT("misaligned in_normals",
           bad.in_normals = (const float *)(const void *)((const char *)nrm + 3));
    REJECT("misaligned out_positions", bad.out_positions = (float *)(void *)((char *)op + 2));
    REJECT("misaligned out_normals", bad.out_normals = (float *)(void *)((char *)on + 1));
    REJECT("method SKR_SKINNING_COUNT", bad.method = SKR_SKINNING_COUNT);
    REJECT("method -1", bad.method = (skr_skinning)-1);
#undef REJECT
    CHECK(skr_skin_job_validate(NULL) == SKR_ERR_INVALID_ARGUMENT, "NULL job accepted");
    CHECK(skr_skin_job_run(NULL) == SKR_ERR_INVALID_ARGUMENT, "NULL job run accepted");
    int untouched = 1;
    for (int i = 0; i < 6; ++i)
        if (op[i] != 9 || on[i] != 9)
            untouched = 0;
    CHECK(untouched, "a rejected job wrote its outputs");
    printf("skin validation: %d invalid jobs rejected by validate and run, outputs untouched\n",
           cases + 1);

    /* the internal entry point validates the same way, and rejects an
     * implementation that is not one or that this CPU lacks */
    CHECK(skr_skin_job_run_impl(NULL, SKR_SKIN_IMPL_PORTABLE) == SKR_ERR_INVALID_ARGUMENT,
          "NULL job run_impl accepted");
    CHECK(skr_skin_job_run_impl(&good, SKR_SKIN_IMPL_COUNT) == SKR_ERR_INVALID_ARGUMENT,
          "implementation SKR_SKIN_IMPL_COUNT accepted");
    CHECK(skr_skin_job_run_impl(&good, (skr_skin_impl)-1) == SKR_ERR_INVALID_ARGUMENT,
          "implementation -1 accepted");
    for (int i = 0; i < SKR_SKIN_IMPL_COUNT; ++i)
        if (!skr_skin_impl_available((skr_skin_impl)i))
            CHECK(skr_skin_job_run_impl(&good, (skr_skin_impl)i) == SKR_ERR_INVALID_ARGUMENT,
                  "unavailable implementation %s accepted", skr_skin_impl_name((skr_skin_impl)i));
    untouched = 1;
    for (int i = 0; i < 6; ++i)
        if (op[i] != 9 || on[i] != 9)
            untouched = 0;
    CHECK(untouched, "a rejected run_impl wrote its outputs");

    good.vertex_count = 0;
    CHECK(skr_skin_job_run(&good) == SKR_OK, "zero vertices rejected");
}

int main(void)
{
    CHECK(skr_skin_impl_available(skr_skin_impl_best()) &&
              skr_skin_impl_best() != SKR_SKIN_IMPL_AUTO,
          "best implementation %s not available", skr_skin_impl_name(skr_skin_impl_best()));
    int tested = 0;
    for (int i = 0; i < SKR_SKIN_IMPL_COUNT; ++i) {
        impl = (skr_skin_impl)i;
        if (!skr_skin_impl_available(impl)) {
            printf("[%s] not available in this build or on this CPU: not tested\n",
                   skr_skin_impl_name(impl));
            continue;
        }
        max_pos_err = max_nrm_err = 0.0;
        test_random_layouts();
        test_one_joint_identity();
        test_degenerate_normal();
        ++tested;
    }
    printf("skinning tested with %d implementations; skr_skin_job_run uses %s here\n", tested,
           skr_skin_impl_name(skr_skin_impl_best()));
    impl = SKR_SKIN_IMPL_AUTO;
    test_palette_job();
    test_validation();
    if (failures) {
        printf("test_skin: %d failure(s)\n", failures);
        return 1;
    }
    printf("test_skin: all passed\n");
    return 0;
}
