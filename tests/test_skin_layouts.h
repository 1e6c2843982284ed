/*
 * test_skin_layouts.h - what the skinning tests (test_skin.c, linear, and
 * test_skin_dq.c, dual quaternion) share: run skr_skin_job on random
 * vertices in many stream layouts (packed, padded strides, interleaved
 * inputs and outputs, odd output alignment) and compare each output with a
 * reference, checking that nothing outside the outputs is written.
 * Also the random numbers, rotations and vertices both draw from.
 * Header-only (static functions); the including file defines CHECK(cond,
 * fmt, ...) before including it.
 */
#ifndef TEST_SKIN_LAYOUTS_H
#define TEST_SKIN_LAYOUTS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr_pose.h"
/* internal: run one skinning implementation */
#include "../runtime/src/skr_skin_internal.h"

/* ---- random data ---------------------------------------------------------- */

/* xorshift32; a file may reseed it. */
static uint32_t tsl_rng = 0x12345678u;

static float tsl_frand(float lo, float hi)
{
    tsl_rng ^= tsl_rng << 13;
    tsl_rng ^= tsl_rng >> 17;
    tsl_rng ^= tsl_rng << 5;
    return lo + (hi - lo) * (float)(tsl_rng >> 8) / 16777216.0f;
}

/* The rotation matrix (column-major 3x3) of a unit quaternion x y z w. */
static void tsl_quat_to_mat3(double m[9], const double q[4])
{
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    m[0] = 1 - 2 * (y * y + z * z);
    m[1] = 2 * (x * y + z * w);
    m[2] = 2 * (x * z - y * w);
    m[3] = 2 * (x * y - z * w);
    m[4] = 1 - 2 * (x * x + z * z);
    m[5] = 2 * (y * z + x * w);
    m[6] = 2 * (x * z + y * w);
    m[7] = 2 * (y * z - x * w);
    m[8] = 1 - 2 * (x * x + y * y);
}

/* A palette matrix (column-major 4x4): the rotation of unit quaternion q,
 * its columns scaled by s, and a random translation in [-2, 2]^3. */
static void tsl_palette_matrix(float m[16], const double q[4], const double s[3])
{
    double r[9];
    tsl_quat_to_mat3(r, q);
    for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < 3; ++row)
            m[c * 4 + row] = (float)(r[c * 3 + row] * s[c]);
        m[c * 4 + 3] = 0.0f;
    }
    m[12] = tsl_frand(-2, 2);
    m[13] = tsl_frand(-2, 2);
    m[14] = tsl_frand(-2, 2);
    m[15] = 1.0f;
}

/* A position in [-3, 3]^3 and a unit normal. */
static void tsl_random_point_normal(float p[3], float n[3])
{
    for (int k = 0; k < 3; ++k)
        p[k] = tsl_frand(-3, 3);
    double nl = 0;
    for (int k = 0; k < 3; ++k) {
        n[k] = tsl_frand(-1, 1);
        nl += n[k] * n[k];
    }
    nl = sqrt(nl) + 1e-9;
    for (int k = 0; k < 3; ++k)
        n[k] = (float)(n[k] / nl);
}

/* Four influences: joints from [first, first + count), weights from
 * [min_weight, 1) (the third and fourth are 0 three times in ten), summing
 * to 1. */
static void tsl_random_influences(uint16_t j[4], float w[4], int first, int count, float min_weight)
{
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
        j[k] = (uint16_t)(first + (int)tsl_frand(0, (float)count - 0.001f));
        w[k] = tsl_frand(min_weight, 1);
        if (k >= 2 && tsl_frand(0, 1) < 0.3f)
            w[k] = 0.0f; /* some vertices with fewer influences */
        sum += w[k];
    }
    for (int k = 0; k < 4; ++k)
        w[k] /= sum;
}

/* ---- layouts -------------------------------------------------------------- */

/* Layout of one test run: byte strides of each stream, 0 for packed. */
typedef struct tsl_layout {
    const char *name;
    size_t in_pos, in_nrm, joints, weights, out_pos, out_nrm;
    int interleaved_in, interleaved_out;
    int normals;
    size_t out_offset; /* separate outputs start this many bytes past malloc's alignment */
} tsl_layout;

/* Interleaved vertex as a renderer might hold it: the skin job must leave
 * the other fields alone. */
typedef struct tsl_interleaved {
    float pos[3];
    float nrm[3];
    float uv[2];
    uint16_t joints[4];
    float weights[4];
} tsl_interleaved;

typedef struct tsl_interleaved_out {
    float pos[3];
    uint32_t guard0;
    float nrm[3];
    uint32_t guard1;
} tsl_interleaved_out;

#define TSL_GUARD 0xA5A5A5A5u

/* One run: the skin job under test and the reference it must match. */
typedef struct tsl_run {
    const float *palette; /* 16 floats per joint, or SKR_DQ_PALETTE_FLOATS */
    uint32_t palette_count;
    skr_skinning method;
    skr_skin_impl impl;
    /* the expected result for one vertex; 0 when it has none */
    int (*ref)(const float *palette, const uint16_t j[4], const float w[4], const float p[3],
               const float n[3], double op[3], double on[3]);
    void (*make_vertex)(float p[3], float n[3], uint16_t j[4], float w[4]);
    double max_pos_err, max_nrm_err; /* worst errors seen, updated */
} tsl_run;

/* Skin n vertices made by run->make_vertex in layout lay and compare every
 * output with run->ref (position relative 1e-5, normal 1e-4), and every
 * byte outside the outputs with its guard. */
static void tsl_run_layout(tsl_run *run, const tsl_layout *lay, uint32_t n)
{
    size_t in_pos = lay->in_pos ? lay->in_pos : 12, in_nrm = lay->in_nrm ? lay->in_nrm : 12;
    size_t js = lay->joints ? lay->joints : 8, ws = lay->weights ? lay->weights : 16;
    size_t out_pos = lay->out_pos ? lay->out_pos : 12, out_nrm = lay->out_nrm ? lay->out_nrm : 12;

    /* streams in separate buffers (or one interleaved buffer), filled with
     * guard bytes so padding that the job must not touch can be checked */
    unsigned char *ip, *inr, *jb, *wb, *op, *onr;
    unsigned char *in_block = NULL, *out_block = NULL;
    if (lay->interleaved_in) {
        in_block = malloc(sizeof(tsl_interleaved) * n);
        tsl_interleaved *v = (tsl_interleaved *)(void *)in_block;
        ip = (unsigned char *)v->pos;
        inr = (unsigned char *)v->nrm;
        jb = (unsigned char *)v->joints;
        wb = (unsigned char *)v->weights;
        in_pos = in_nrm = js = ws = sizeof(tsl_interleaved);
    } else {
        ip = calloc(n, in_pos);
        inr = calloc(n, in_nrm);
        jb = calloc(n, js);
        wb = calloc(n, ws);
    }
    if (lay->interleaved_out) {
        out_block = malloc(sizeof(tsl_interleaved_out) * n);
        memset(out_block, 0xA5, sizeof(tsl_interleaved_out) * n);
        tsl_interleaved_out *v = (tsl_interleaved_out *)(void *)out_block;
        op = (unsigned char *)v->pos;
        onr = (unsigned char *)v->nrm;
        out_pos = out_nrm = sizeof(tsl_interleaved_out);
    } else {
        /* exact sizes: the last element ends the buffer, so ASan sees any
         * access past it */
        size_t op_size = out_pos * (n - 1) + 12, on_size = out_nrm * (n - 1) + 12;
        op = (unsigned char *)malloc(op_size + lay->out_offset) + lay->out_offset;
        onr = (unsigned char *)malloc(on_size + lay->out_offset) + lay->out_offset;
        memset(op, 0xA5, op_size);
        memset(onr, 0xA5, on_size);
    }

    for (uint32_t i = 0; i < n; ++i) {
        float p[3], nn[3], w[4];
        uint16_t j[4];
        run->make_vertex(p, nn, j, w);
        memcpy(ip + i * in_pos, p, 12);
        memcpy(inr + i * in_nrm, nn, 12);
        memcpy(jb + i * js, j, 8);
        memcpy(wb + i * ws, w, 16);
    }
    if (lay->interleaved_in)
        for (uint32_t i = 0; i < n; ++i) {
            tsl_interleaved *v = (tsl_interleaved *)(void *)in_block + i;
            v->uv[0] = 0.25f;
            v->uv[1] = 0.75f;
        }

    skr_skin_job job = {0};
    job.vertex_count = n;
    job.palette = run->palette;
    job.palette_count = run->palette_count;
    job.method = run->method;
    job.joints = (const uint16_t *)(const void *)jb;
    job.joints_stride = lay->interleaved_in ? js : lay->joints;
    job.weights = (const float *)(const void *)wb;
    job.weights_stride = lay->interleaved_in ? ws : lay->weights;
    job.in_positions = (const float *)(const void *)ip;
    job.in_positions_stride = lay->interleaved_in ? in_pos : lay->in_pos;
    job.out_positions = (float *)(void *)op;
    job.out_positions_stride = lay->interleaved_out ? out_pos : lay->out_pos;
    if (lay->normals) {
        job.in_normals = (const float *)(const void *)inr;
        job.in_normals_stride = lay->interleaved_in ? in_nrm : lay->in_nrm;
        job.out_normals = (float *)(void *)onr;
        job.out_normals_stride = lay->interleaved_out ? out_nrm : lay->out_nrm;
    }
    skr_result r = skr_skin_job_run_impl(&job, run->impl);
    CHECK(r == SKR_OK, "%s n=%u [%s]: run returned %d", lay->name, n, skr_skin_impl_name(run->impl),
          (int)r);

    int bad = 0, guards_ok = 1;
    for (uint32_t i = 0; i < n && r == SKR_OK; ++i) {
        float p[3], nn[3], w[4];
        uint16_t j[4];
        memcpy(p, ip + i * in_pos, 12);
        memcpy(nn, inr + i * in_nrm, 12);
        memcpy(j, jb + i * js, 8);
        memcpy(w, wb + i * ws, 16);
        double rp[3], rn[3];
        int ok = run->ref(run->palette, j, w, p, nn, rp, rn);
        CHECK(ok, "%s: reference matrix singular at vertex %u", lay->name, i);
        float gp[3], gn[3];
        memcpy(gp, op + i * out_pos, 12);
        for (int k = 0; k < 3; ++k) {
            double e = fabs(gp[k] - rp[k]) / (1.0 + fabs(rp[k]));
            if (e > run->max_pos_err)
                run->max_pos_err = e;
            if (!(e < 1e-5) && bad++ < 5)
                CHECK(0, "%s n=%u [%s] vertex %u position[%d] %.7g, reference %.7g", lay->name, n,
                      skr_skin_impl_name(run->impl), i, k, gp[k], rp[k]);
        }
        if (lay->normals) {
            memcpy(gn, onr + i * out_nrm, 12);
            for (int k = 0; k < 3; ++k) {
                double e = fabs(gn[k] - rn[k]);
                if (e > run->max_nrm_err)
                    run->max_nrm_err = e;
                if (!(e < 1e-4) && bad++ < 5)
                    CHECK(0, "%s n=%u [%s] vertex %u normal[%d] %.7g, reference %.7g", lay->name, n,
                          skr_skin_impl_name(run->impl), i, k, gn[k], rn[k]);
            }
        }
        if (lay->interleaved_out) {
            const tsl_interleaved_out *v = (const tsl_interleaved_out *)(const void *)out_block + i;
            if (v->guard0 != TSL_GUARD || v->guard1 != TSL_GUARD)
                guards_ok = 0;
            if (!lay->normals && (memcmp(v->nrm, "\xA5\xA5\xA5\xA5", 4) != 0))
                guards_ok = 0;
        } else if (i + 1 < n) {
            /* padding between strided elements stays untouched */
            for (size_t b = 12; b < out_pos; ++b)
                if (op[i * out_pos + b] != 0xA5)
                    guards_ok = 0;
            for (size_t b = 12; lay->normals && b < out_nrm; ++b)
                if (onr[i * out_nrm + b] != 0xA5)
                    guards_ok = 0;
        }
        if (lay->interleaved_in) {
            const tsl_interleaved *v = (const tsl_interleaved *)(const void *)in_block + i;
            if (v->uv[0] != 0.25f || v->uv[1] != 0.75f)
                guards_ok = 0;
        }
    }
    CHECK(guards_ok, "%s n=%u [%s]: bytes outside the output elements were written", lay->name, n,
          skr_skin_impl_name(run->impl));

    if (lay->interleaved_in) {
        free(in_block);
    } else {
        free(ip);
        free(inr);
        free(jb);
        free(wb);
    }
    if (lay->interleaved_out) {
        free(out_block);
    } else {
        free(op - lay->out_offset);
        free(onr - lay->out_offset);
    }
}

/* The layouts every random run covers. */
static const tsl_layout tsl_layouts[] = {
    {"packed", 0, 0, 0, 0, 0, 0, 0, 0, 1},
    {"packed explicit strides", 12, 12, 8, 16, 12, 12, 0, 0, 1},
    {"positions only", 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"padded strides", 20, 16, 12, 24, 16, 28, 0, 0, 1},
    {"interleaved in, packed out", 0, 0, 0, 0, 0, 0, 1, 0, 1},
    {"packed in, interleaved out", 0, 0, 0, 0, 0, 0, 0, 1, 1},
    {"interleaved in and out", 0, 0, 0, 0, 0, 0, 1, 1, 1},
    {"interleaved, positions only", 0, 0, 0, 0, 0, 0, 1, 1, 0},
    {"packed, outputs 4 bytes past alignment", 0, 0, 0, 0, 0, 0, 0, 0, 1, 4},
    {"packed, outputs 36 bytes past alignment", 0, 0, 0, 0, 0, 0, 0, 0, 1, 36},
};
#define TSL_LAYOUT_COUNT (sizeof(tsl_layouts) / sizeof(tsl_layouts[0]))

/* Counts around the 8- and 16-vertex batches of the vector paths, and
 * around 256, where the AVX-512 paths start aligning their stores. */
static const uint32_t tsl_counts[] = {1,  2,  7,  8,   9,   15,  16,   17,
                                      31, 32, 33, 255, 256, 257, 1000, 4099};
#define TSL_COUNT_COUNT (sizeof(tsl_counts) / sizeof(tsl_counts[0]))

/* Every layout with every count; returns the number of runs. */
static int tsl_run_all(tsl_run *run)
{
    int runs = 0;
    for (size_t l = 0; l < TSL_LAYOUT_COUNT; ++l)
        for (size_t c = 0; c < TSL_COUNT_COUNT; ++c) {
            tsl_run_layout(run, &tsl_layouts[l], tsl_counts[c]);
            ++runs;
        }
    return runs;
}

#endif /* TEST_SKIN_LAYOUTS_H */
