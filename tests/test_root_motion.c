/* test_root_motion.c - skr_root_motion_*: a straight-line walk with a
 * bobbing root, sampled, unrolled across loops, averaged and extracted, on a
 * pack from the test pack builder with float tracks and again with
 * quantized ones. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "skr_pose.h"
#include "test_check.h"
#include "test_pack_builder.h"

#define TOL 1e-5f

/* walk: 1 s at 4 samples/s. The root starts at (0.5, 1, 0.3), moves +x at
 * 2 units/s and bobs in y between 1.0 and 1.1. */
static const float walk_root[5 * 3] = {
    0.5f, 1.0f, 0.3f, 1.0f, 1.1f, 0.3f, 1.5f, 1.0f, 0.3f, 2.0f, 1.1f, 0.3f, 2.5f, 1.0f, 0.3f,
};
static const float walk_spine_rot[4] = {0.0f, 0.0f, 0.0f, 1.0f};
static const float still_root[3] = {4.0f, 5.0f, 6.0f};

enum { CLIP_WALK, CLIP_NO_ROOT, CLIP_NO_TRACK, CLIP_CONSTANT, CLIP_EMPTY, CLIP_COUNT };

static skr_pack *pack;
static const skr_clip *clips;
static const skr_clip *walk;

/* The pack, with float tracks or (quantized) every animated track on a
 * lattice fine enough to stay inside TOL: root motion reads both through
 * the runtime's one track reader. */
static void build_pack(int quantized)
{
    const tpb_joint_desc joints[2] = {
        {"hips", -1, {0, 1, 0}, {0, 0, 0, 1}, {1, 1, 1}},
        {"spine", 0, {0, 0.5f, 0}, {0, 0, 0, 1}, {1, 1, 1}},
    };
    const uint8_t animated = quantized ? SKP_TRACK_QUANTIZED : SKP_TRACK_UNIFORM;
    const tpb_track_desc walk_tracks[2] = {
        {0, SKP_TRACK_TRANSLATION, animated, walk_root, 0},
        {1, SKP_TRACK_ROTATION, SKP_TRACK_CONSTANT, walk_spine_rot, 0},
    };
    const tpb_track_desc constant_track = {0, SKP_TRACK_TRANSLATION, SKP_TRACK_CONSTANT, still_root,
                                           0};
    const float step = 1.0f / (1 << 20);
    const tpb_clip_desc cd[CLIP_COUNT] = {
        {"walk", 1.0f, 4.0f, 5, SKP_CLIP_LOOP, 0, walk_tracks, 2, step, 1, 0},
        {"idle", 1.0f, 4.0f, 5, SKP_CLIP_LOOP, SKP_NONE, walk_tracks + 1, 1, step, 0, 0},
        {"wave", 1.0f, 4.0f, 5, SKP_CLIP_LOOP, 0, walk_tracks + 1, 1, step, 0, 0},
        {"stand", 2.0f, 4.0f, 9, SKP_CLIP_LOOP, 0, &constant_track, 1, step, 0, 0},
        {"pose", 0.0f, 30.0f, 1, 0, 0, walk_tracks, 1, step, 0, 0},
    };
    skr_pack_free(pack);
    pack = tpb_load_clips(joints, 2, cd, CLIP_COUNT);
    clips = pack->clips;
    walk = &clips[CLIP_WALK];
}

static const float up_y[3] = {0.0f, 1.0f, 0.0f};

static void test_sample(void)
{
    float p[3];
    CHECK(skr_root_motion_sample(pack, walk, 0.0f, p) == SKR_OK && near3(p, 0.5f, 1.0f, 0.3f, TOL),
          "P(0) = (%g %g %g)", p[0], p[1], p[2]);
    CHECK(skr_root_motion_sample(pack, walk, 0.125f, p) == SKR_OK &&
              near3(p, 0.75f, 1.05f, 0.3f, TOL),
          "P(0.125) between frames 0 and 1 = (%g %g %g)", p[0], p[1], p[2]);
    CHECK(skr_root_motion_sample(pack, walk, 1.0f, p) == SKR_OK && near3(p, 2.5f, 1.0f, 0.3f, TOL),
          "P(1) = (%g %g %g)", p[0], p[1], p[2]);
    CHECK(skr_root_motion_sample(pack, walk, 7.0f, p) == SKR_OK && near3(p, 2.5f, 1.0f, 0.3f, TOL),
          "P(7) clamps to P(duration)");
    CHECK(skr_root_motion_sample(pack, walk, -3.0f, p) == SKR_OK && near3(p, 0.5f, 1.0f, 0.3f, TOL),
          "P(-3) clamps to P(0)");
    CHECK(skr_root_motion_sample(pack, &clips[CLIP_NO_TRACK], 0.5f, p) == SKR_OK &&
              near3(p, 0.0f, 1.0f, 0.0f, TOL),
          "no root track: bind translation");
    CHECK(skr_root_motion_sample(pack, &clips[CLIP_CONSTANT], 0.5f, p) == SKR_OK &&
              near3(p, 4.0f, 5.0f, 6.0f, TOL),
          "constant root track");

    /* agrees with the full sampler at and between frames */
    int agree = 1;
    for (int i = 0; i <= 20; ++i) {
        float t = (float)i * 0.05f;
        skr_transform pose[2];
        skr_sample_job sj = {pack, walk, t, SKR_WRAP_CLAMP, pose, 2};
        float q[3];
        if (skr_sample_job_run(&sj) != SKR_OK ||
            skr_root_motion_sample(pack, walk, t, q) != SKR_OK ||
            !near3(q, pose[0].translation[0], pose[0].translation[1], pose[0].translation[2], TOL))
            agree = 0;
    }
    CHECK(agree, "skr_root_motion_sample disagrees with skr_sample_job");
    printf("sample: frames, interpolation, clamping, constant and missing tracks; matches "
           "skr_sample_job\n");
}

static void test_velocity(void)
{
    float v[3];
    CHECK(skr_root_motion_velocity(pack, walk, NULL, v) == SKR_OK &&
              near3(v, 2.0f, 0.0f, 0.0f, TOL),
          "velocity (%g %g %g), expected (2 0 0)", v[0], v[1], v[2]);
    CHECK(skr_root_motion_velocity(pack, walk, up_y, v) == SKR_OK &&
              near3(v, 2.0f, 0.0f, 0.0f, TOL),
          "horizontal velocity with y up");
    const float up_x[3] = {3.0f, 0.0f, 0.0f}; /* not unit length on purpose */
    CHECK(skr_root_motion_velocity(pack, walk, up_x, v) == SKR_OK &&
              near3(v, 0.0f, 0.0f, 0.0f, TOL),
          "with x up the walk has no horizontal velocity, got (%g %g %g)", v[0], v[1], v[2]);
    const float up_diag[3] = {1.0f, 1.0f, 0.0f};
    CHECK(skr_root_motion_velocity(pack, walk, up_diag, v) == SKR_OK &&
              near3(v, 1.0f, -1.0f, 0.0f, TOL),
          "diagonal up removes half of x");
    CHECK(skr_root_motion_velocity(pack, &clips[CLIP_NO_TRACK], up_y, v) == SKR_OK &&
              near3(v, 0.0f, 0.0f, 0.0f, 0.0f),
          "no root track: no velocity");
    CHECK(skr_root_motion_velocity(pack, &clips[CLIP_EMPTY], NULL, v) == SKR_OK &&
              near3(v, 0.0f, 0.0f, 0.0f, 0.0f),
          "duration 0: no velocity");
    printf(
        "velocity: 2 units/s along x; horizontal part for y, x and diagonal up; still clips 0\n");
}

static void test_delta(void)
{
    float d[3];
    CHECK(skr_root_motion_delta(pack, walk, 0.25f, 0.75f, SKR_WRAP_DEFAULT, d) == SKR_OK &&
              near3(d, 1.0f, 0.0f, 0.0f, TOL),
          "delta inside the clip (%g %g %g)", d[0], d[1], d[2]);
    /* across the loop boundary: 0.1 s before the end to 0.1 s after */
    CHECK(skr_root_motion_delta(pack, walk, 0.9f, 1.1f, SKR_WRAP_LOOP, d) == SKR_OK &&
              near3(d, 0.4f, 0.0f, 0.0f, TOL),
          "delta across the loop wrap (%g %g %g), expected (0.4 0 0)", d[0], d[1], d[2]);
    CHECK(skr_root_motion_delta(pack, walk, 0.9f, 1.1f, SKR_WRAP_DEFAULT, d) == SKR_OK &&
              near3(d, 0.4f, 0.0f, 0.0f, TOL),
          "default wrap loops a SKP_CLIP_LOOP clip");
    CHECK(skr_root_motion_delta(pack, walk, 0.25f, 3.25f, SKR_WRAP_LOOP, d) == SKR_OK &&
              near3(d, 6.0f, 0.0f, 0.0f, TOL),
          "three whole cycles move 3 * 2 units (%g %g %g)", d[0], d[1], d[2]);
    CHECK(skr_root_motion_delta(pack, walk, 1.1f, 0.9f, SKR_WRAP_LOOP, d) == SKR_OK &&
              near3(d, -0.4f, 0.0f, 0.0f, TOL),
          "backwards across the wrap is negated");
    CHECK(skr_root_motion_delta(pack, walk, -0.1f, 0.1f, SKR_WRAP_LOOP, d) == SKR_OK &&
              near3(d, 0.4f, 0.0f, 0.0f, TOL),
          "negative times unroll too");
    CHECK(skr_root_motion_delta(pack, walk, 0.5f, 1.5f, SKR_WRAP_CLAMP, d) == SKR_OK &&
              near3(d, 1.0f, 0.0f, 0.0f, TOL),
          "clamped: motion stops at the end (%g %g %g)", d[0], d[1], d[2]);
    /* the bob: from a trough (t 0) to a peak (t 0.25) in the second cycle */
    CHECK(skr_root_motion_delta(pack, walk, 0.0f, 1.25f, SKR_WRAP_LOOP, d) == SKR_OK &&
              near3(d, 2.5f, 0.1f, 0.0f, TOL),
          "vertical motion is periodic (%g %g %g)", d[0], d[1], d[2]);
    /* a long play time stays precise: frame deltas still sum to the travel */
    float sum = 0.0f, t = 1000.0f;
    for (int i = 0; i < 60; ++i, t += 1.0f / 60.0f) {
        CHECK(skr_root_motion_delta(pack, walk, t, t + 1.0f / 60.0f, SKR_WRAP_LOOP, d) == SKR_OK,
              "frame delta");
        sum += d[0];
    }
    CHECK(fabsf(sum - 2.0f) < 1e-3f, "60 frame deltas at t=1000 s sum to %g, expected 2", sum);
    CHECK(skr_root_motion_delta(pack, &clips[CLIP_EMPTY], 0.0f, 5.0f, SKR_WRAP_LOOP, d) == SKR_OK &&
              near3(d, 0.0f, 0.0f, 0.0f, 0.0f),
          "duration 0 never moves");
    printf("delta: inside, across the loop wrap (+ whole-cycle displacement), 3 cycles, backwards, "
           "clamped, long play time\n");
}

static void test_extract(void)
{
    skr_transform pose[2];
    memset(pose, 0, sizeof(pose));
    skr_sample_job sj = {pack, walk, 0.625f, SKR_WRAP_LOOP, pose, 2};
    CHECK(skr_sample_job_run(&sj) == SKR_OK, "sampling walk failed");
    /* P(0.625) = (1.75, 1.05, 0.3) */
    CHECK(near3(pose[0].translation, 1.75f, 1.05f, 0.3f, TOL), "sampled root (%g %g %g)",
          pose[0].translation[0], pose[0].translation[1], pose[0].translation[2]);
    skr_transform spine = pose[1];
    CHECK(skr_root_motion_extract(pack, walk, up_y, pose, 2) == SKR_OK, "extract failed");
    CHECK(near3(pose[0].translation, 0.5f, 1.05f, 0.3f, TOL),
          "extracted root keeps its height and frame 0's ground position: (%g %g %g)",
          pose[0].translation[0], pose[0].translation[1], pose[0].translation[2]);
    CHECK(memcmp(&pose[1], &spine, sizeof(spine)) == 0, "extract touched another joint");

    /* with z up, x and y are horizontal: both go back to frame 0 */
    pose[0].translation[0] = 9.0f;
    pose[0].translation[1] = 8.0f;
    pose[0].translation[2] = 7.0f;
    const float up_z[3] = {0.0f, 0.0f, 2.0f};
    CHECK(skr_root_motion_extract(pack, walk, up_z, pose, 2) == SKR_OK &&
              near3(pose[0].translation, 0.5f, 1.0f, 7.0f, TOL),
          "z-up extraction (%g %g %g)", pose[0].translation[0], pose[0].translation[1],
          pose[0].translation[2]);

    /* over a whole loop, extracted pose plus accumulated delta = unrolled motion */
    float pos[3] = {0, 0, 0}, prev = 0.0f;
    int ok = 1;
    for (int i = 1; i <= 150; ++i) {
        float t = (float)i / 60.0f;
        float d[3];
        skr_root_motion_delta(pack, walk, prev, t, SKR_WRAP_LOOP, d);
        for (int k = 0; k < 3; ++k)
            pos[k] += d[k];
        prev = t;
        skr_sample_job s2 = {pack, walk, t, SKR_WRAP_LOOP, pose, 2};
        skr_sample_job_run(&s2);
        skr_root_motion_extract(pack, walk, up_y, pose, 2);
        /* world x of the root = player position + extracted pose x */
        float world_x = pos[0] + pose[0].translation[0];
        if (fabsf(world_x - (0.5f + 2.0f * t)) > 1e-3f)
            ok = 0;
    }
    CHECK(ok, "player position + extracted pose does not follow the clip smoothly across loops");
    printf("extract: horizontal travel removed relative to frame 0, height kept; with deltas the "
           "character moves smoothly across 2.5 loops\n");
}

static void test_validation(void)
{
    float out[3] = {42, 42, 42}, d[3] = {42, 42, 42};
    skr_transform pose[2];
    memset(pose, 0, sizeof(pose));
    skr_clip copy = *walk; /* same contents, not one of the pack's clips */
    const float zero_up[3] = {0, 0, 0}, nan_up[3] = {0, NAN, 0};
    skr_pack small = *pack;
    small.joint_count = 0;
    int cases = 0;
#define REJECT(what, call)                                                                         \
    do {                                                                                           \
        CHECK((call) == SKR_ERR_INVALID_ARGUMENT, "%s accepted", what);                            \
        ++cases;                                                                                   \
    } while (0)
    REJECT("sample: NULL pack", skr_root_motion_sample(NULL, walk, 0.0f, out));
    REJECT("sample: NULL clip", skr_root_motion_sample(pack, NULL, 0.0f, out));
    REJECT("sample: NULL out", skr_root_motion_sample(pack, walk, 0.0f, NULL));
    REJECT("sample: clip not in pack", skr_root_motion_sample(pack, &copy, 0.0f, out));
    REJECT("sample: misaligned clip pointer",
           skr_root_motion_sample(pack, (const skr_clip *)(const void *)((const char *)walk + 4),
                                  0.0f, out));
    REJECT("sample: no root joint", skr_root_motion_sample(pack, &clips[CLIP_NO_ROOT], 0.0f, out));
    REJECT("sample: root joint out of range", skr_root_motion_sample(&small, walk, 0.0f, out));
    REJECT("sample: NaN time", skr_root_motion_sample(pack, walk, NAN, out));
    REJECT("sample: infinite time", skr_root_motion_sample(pack, walk, INFINITY, out));
    REJECT("delta: NULL out", skr_root_motion_delta(pack, walk, 0.0f, 1.0f, SKR_WRAP_LOOP, NULL));
    REJECT("delta: NaN t0", skr_root_motion_delta(pack, walk, NAN, 1.0f, SKR_WRAP_LOOP, d));
    REJECT("delta: infinite t1",
           skr_root_motion_delta(pack, walk, 0.0f, -INFINITY, SKR_WRAP_LOOP, d));
    REJECT("delta: bad wrap", skr_root_motion_delta(pack, walk, 0.0f, 1.0f, (skr_wrap)3, d));
    REJECT("delta: no root joint",
           skr_root_motion_delta(pack, &clips[CLIP_NO_ROOT], 0.0f, 1.0f, SKR_WRAP_LOOP, d));
    REJECT("velocity: NULL out", skr_root_motion_velocity(pack, walk, up_y, NULL));
    REJECT("velocity: zero up", skr_root_motion_velocity(pack, walk, zero_up, d));
    REJECT("velocity: NaN up", skr_root_motion_velocity(pack, walk, nan_up, d));
    REJECT("velocity: clip not in pack", skr_root_motion_velocity(pack, &copy, up_y, d));
    REJECT("extract: NULL pose", skr_root_motion_extract(pack, walk, up_y, NULL, 2));
    REJECT("extract: pose_count too small", skr_root_motion_extract(pack, walk, up_y, pose, 0));
    REJECT("extract: NULL up", skr_root_motion_extract(pack, walk, NULL, pose, 2));
    REJECT("extract: zero up", skr_root_motion_extract(pack, walk, zero_up, pose, 2));
    REJECT("extract: no root joint",
           skr_root_motion_extract(pack, &clips[CLIP_NO_ROOT], up_y, pose, 2));
#undef REJECT
    CHECK(near3(out, 42, 42, 42, 0) && near3(d, 42, 42, 42, 0), "a rejected call wrote its output");
    printf("root motion validation: %d invalid calls rejected, outputs untouched\n", cases);
}

int main(void)
{
    for (int quantized = 0; quantized <= 1; ++quantized) {
        printf("-- %s tracks\n", quantized ? "quantized" : "float");
        build_pack(quantized);
        test_sample();
        test_velocity();
        test_delta();
        test_extract();
        test_validation();
    }
    skr_pack_free(pack);
    return tc_summary("test_root_motion");
}
