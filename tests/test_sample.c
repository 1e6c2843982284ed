/* test_sample.c - sampling clips of an in-test pack, bind poses, the
 * local-to-model job, and each job's rejection of every invalid input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr_math.h"
#include "test_check.h"
#include "test_pack_builder.h"

static const float k_pi = 3.14159265358979f;

static void rot_z(float q[4], float degrees)
{
    const float h = degrees * k_pi / 360.0f;
    q[0] = 0;
    q[1] = 0;
    q[2] = sinf(h);
    q[3] = cosf(h);
}

static int same_rotation(const float a[4], const float b[4])
{
    return skr_quat_angle(a, b) <= 1e-5f;
}

static skr_pack *load_sample(uint32_t enc)
{
    tpb_pack p;
    tpb_options opt = {0};
    size_t size;
    uint8_t *file;
    skr_pack *pack = NULL;

    opt.encoding = enc;
    tpb_make_sample(&p, &opt);
    file = tpb_assemble(&p, &size);
    if (skr_pack_load_memory(file, size, NULL, &pack) != SKR_OK)
        pack = NULL;
    free(file);
    tpb_pack_free(&p);
    return pack;
}

static int sample(const skr_pack *pack, const skr_clip *clip, float t, skr_wrap wrap,
                  skr_transform out[TPB_JOINT_COUNT])
{
    skr_sample_job job;

    memset(&job, 0, sizeof job);
    job.pack = pack;
    job.clip = clip;
    job.time = t;
    job.wrap = wrap;
    job.output = out;
    job.output_count = TPB_JOINT_COUNT;
    return skr_sample_job_run(&job) == SKR_OK;
}

static int pose_equal(const skr_transform *a, const skr_transform *b, float eps)
{
    int i;
    for (i = 0; i < TPB_JOINT_COUNT; ++i) {
        if (!vec_near(a[i].translation, b[i].translation, 3, eps) ||
            !vec_near(a[i].rotation, b[i].rotation, 4, eps) ||
            !vec_near(a[i].scale, b[i].scale, 3, eps))
            return 0;
    }
    return 1;
}

static void test_sampling(const skr_pack *pack)
{
    const skr_clip *walk = &pack->clips[0];
    const skr_clip *idle = &pack->clips[1];
    skr_transform x[TPB_JOINT_COUNT], y[TPB_JOINT_COUNT], z[TPB_JOINT_COUNT];
    float q[4], head_r[4];
    int i;

    printf("sampling the walk clip (5 samples at 4 Hz, looping)\n");
    skr_quat_normalize(head_r, tpb_walk_head_r);

    /* Exactly at each sample. */
    for (i = 0; i < TPB_WALK_FRAMES; ++i) {
        CHECK(sample(pack, walk, (float)i / 4.0f, SKR_WRAP_CLAMP, x));
        CHECK(vec_near(x[0].translation, tpb_walk_root_t[i], 3, 1e-6f));
        CHECK(same_rotation(x[1].rotation, tpb_walk_spine_r[i]));
        CHECK(vec_near(x[1].scale, tpb_walk_spine_s, 3, 0));
        CHECK(same_rotation(x[2].rotation, head_r));
    }
    printf("  exact values at t = 0, 0.25, .. 1\n");

    /* Linear midpoint and nlerp midpoint. */
    CHECK(sample(pack, walk, 0.125f, SKR_WRAP_CLAMP, x));
    CHECK(vec_near(x[0].translation, (const float[3]){0.25f, 0.05f, 0}, 3, 1e-6f));
    rot_z(q, 15.0f);
    CHECK(same_rotation(x[1].rotation, q));
    CHECK(near(sqrtf(skr_quat_dot(x[1].rotation, x[1].rotation)), 1.0f, 1e-6f));
    CHECK(sample(pack, walk, 0.1f, SKR_WRAP_CLAMP, x));
    CHECK(vec_near(x[0].translation, (const float[3]){0.2f, 0.04f, 0}, 3, 1e-6f));
    printf("  midpoints: translation lerp, rotation 15 degrees between 0 and 30\n");

    /* Samples 1 and 2 are 30 and 60 degrees but sample 2 is stored negated:
     * shortest-arc interpolation still passes through 45. */
    CHECK(sample(pack, walk, 0.375f, SKR_WRAP_CLAMP, x));
    rot_z(q, 45.0f);
    CHECK(same_rotation(x[1].rotation, q));
    CHECK(near(sqrtf(skr_quat_dot(x[1].rotation, x[1].rotation)), 1.0f, 1e-6f));
    printf("  shortest arc: 45 degrees between 30 and -(60), |q| = 1\n");

    /* Bind pose for what has no track. */
    CHECK(sample(pack, walk, 0.6f, SKR_WRAP_CLAMP, x));
    CHECK(vec_near(x[0].rotation, tpb_joint_r[0], 4, 0));
    CHECK(vec_near(x[0].scale, tpb_joint_s[0], 3, 0));
    CHECK(vec_near(x[1].translation, tpb_joint_t[1], 3, 0));
    CHECK(vec_near(x[2].translation, tpb_joint_t[2], 3, 0));
    CHECK(vec_near(x[2].scale, tpb_joint_s[2], 3, 0));
    printf("  joints and kinds without a track keep the bind pose\n");

    /* Clamp. */
    CHECK(sample(pack, walk, -3.0f, SKR_WRAP_CLAMP, x));
    CHECK(vec_near(x[0].translation, tpb_walk_root_t[0], 3, 0));
    CHECK(sample(pack, walk, 7.5f, SKR_WRAP_CLAMP, x));
    CHECK(vec_near(x[0].translation, tpb_walk_root_t[4], 3, 0));
    CHECK(same_rotation(x[1].rotation, tpb_walk_spine_r[4]));
    CHECK(sample(pack, walk, 1.0f, SKR_WRAP_CLAMP, x));
    CHECK(vec_near(x[0].translation, tpb_walk_root_t[4], 3, 0));
    printf("  clamp: before 0 -> first sample, after the end -> last sample\n");

    /* Loop: duration + x == x, negative times wrap forwards, the clip's own
     * flag is the default. */
    CHECK(sample(pack, walk, 0.3f, SKR_WRAP_LOOP, x));
    CHECK(sample(pack, walk, 1.3f, SKR_WRAP_LOOP, y));
    CHECK(pose_equal(x, y, 1e-5f));
    CHECK(sample(pack, walk, -0.7f, SKR_WRAP_LOOP, y));
    CHECK(pose_equal(x, y, 1e-5f));
    CHECK(sample(pack, walk, 5.3f, SKR_WRAP_DEFAULT, y));
    CHECK(pose_equal(x, y, 1e-5f));
    CHECK(sample(pack, walk, -10.7f, SKR_WRAP_DEFAULT, y));
    CHECK(pose_equal(x, y, 1e-4f));
    CHECK(sample(pack, walk, 1.0f, SKR_WRAP_LOOP, y));
    CHECK(vec_near(y[0].translation, tpb_walk_root_t[0], 3, 1e-6f));
    CHECK(sample(pack, walk, 1.3f, SKR_WRAP_CLAMP, y));
    CHECK(vec_near(y[0].translation, tpb_walk_root_t[4], 3, 0));
    printf("  loop: t = 1.3, -0.7, 5.3, -10.7 equal t = 0.3; t = 1 is sample 0\n");

    /* No hidden state: the same time gives the same pose in any order. */
    CHECK(sample(pack, walk, 0.6f, SKR_WRAP_LOOP, z));
    CHECK(sample(pack, walk, 0.9f, SKR_WRAP_LOOP, x));
    CHECK(sample(pack, walk, 0.1f, SKR_WRAP_LOOP, x));
    CHECK(sample(pack, walk, 0.6f, SKR_WRAP_LOOP, x));
    CHECK(memcmp(x, z, sizeof x) == 0);
    printf("  forward, backward and repeated samples agree bit for bit\n");

    /* idle: one sample, no loop flag, duration 0: every time is sample 0. */
    printf("sampling the idle clip (one sample, duration 0)\n");
    CHECK(sample(pack, idle, 0.0f, SKR_WRAP_DEFAULT, x));
    CHECK(vec_near(x[2].translation, tpb_idle_head_t, 3, 0));
    CHECK(vec_near(x[0].translation, tpb_joint_t[0], 3, 0));
    CHECK(vec_near(x[1].rotation, tpb_joint_r[1], 4, 0));
    CHECK(sample(pack, idle, 12.0f, SKR_WRAP_LOOP, y));
    CHECK(memcmp(x, y, sizeof x) == 0);
    CHECK(sample(pack, idle, -12.0f, SKR_WRAP_CLAMP, y));
    CHECK(memcmp(x, y, sizeof x) == 0);
    printf("  constant track at every time and wrap mode; the rest bind pose\n");
}

static void test_sample_validation(const skr_pack *pack)
{
    skr_transform out[TPB_JOINT_COUNT + 1], before[TPB_JOINT_COUNT + 1];
    skr_sample_job good, job;
    skr_clip copy = pack->clips[0];
    int n = 0;

    printf("sample job validation\n");
    memset(&good, 0, sizeof good);
    good.pack = pack;
    good.clip = &pack->clips[1];
    good.time = 0.5f;
    good.output = out;
    good.output_count = TPB_JOINT_COUNT;
    CHECK(skr_sample_job_validate(&good) == SKR_OK);
    good.output_count = TPB_JOINT_COUNT + 1; /* more room is fine */
    CHECK(skr_sample_job_validate(&good) == SKR_OK);
    good.output_count = TPB_JOINT_COUNT;
    CHECK(skr_sample_job_validate(NULL) == SKR_ERR_INVALID_ARGUMENT);
    CHECK(skr_sample_job_run(NULL) == SKR_ERR_INVALID_ARGUMENT);

#define REJECT(what, edit)                                                                         \
    do {                                                                                           \
        job = good;                                                                                \
        edit;                                                                                      \
        memset(out, 0x5A, sizeof out);                                                             \
        memcpy(before, out, sizeof out);                                                           \
        CHECK(skr_sample_job_validate(&job) == SKR_ERR_INVALID_ARGUMENT);                          \
        CHECK(skr_sample_job_run(&job) == SKR_ERR_INVALID_ARGUMENT);                               \
        CHECK(memcmp(out, before, sizeof out) == 0);                                               \
        printf("  rejects %s\n", what);                                                            \
        ++n;                                                                                       \
    } while (0)

    REJECT("pack NULL", job.pack = NULL);
    REJECT("clip NULL", job.clip = NULL);
    REJECT("output NULL", job.output = NULL);
    REJECT("a clip that is a copy, not one of pack->clips", job.clip = &copy);
    REJECT("a clip pointer one past pack->clips", job.clip = pack->clips + pack->clip_count);
    REJECT("a clip pointer inside a clip record",
           job.clip = (const skr_clip *)(const void *)((const char *)pack->clips + 4));
    REJECT("output_count < joint_count", job.output_count = TPB_JOINT_COUNT - 1);
    REJECT("time NaN", job.time = nanf(""));
    REJECT("time +infinity", job.time = INFINITY);
    REJECT("time -infinity", job.time = -INFINITY);
    REJECT("wrap 3", job.wrap = (skr_wrap)3);
    REJECT("wrap -1", job.wrap = (skr_wrap)-1);
#undef REJECT
    printf("  %d invalid inputs rejected, output untouched\n", n);

    printf("bind pose\n");
    CHECK(skr_pack_bind_pose(pack, out, TPB_JOINT_COUNT) == SKR_OK);
    CHECK(vec_near(out[1].translation, tpb_joint_t[1], 3, 0));
    CHECK(vec_near(out[1].rotation, tpb_joint_r[1], 4, 0));
    CHECK(vec_near(out[2].scale, tpb_joint_s[2], 3, 0));
    CHECK(skr_pack_bind_pose(NULL, out, TPB_JOINT_COUNT) == SKR_ERR_INVALID_ARGUMENT);
    CHECK(skr_pack_bind_pose(pack, NULL, TPB_JOINT_COUNT) == SKR_ERR_INVALID_ARGUMENT);
    CHECK(skr_pack_bind_pose(pack, out, TPB_JOINT_COUNT - 1) == SKR_ERR_INVALID_ARGUMENT);
    printf("  matches the joints; rejects NULL pack, NULL output, too small output\n");
}

static void test_model(const skr_pack *pack)
{
    skr_transform local[TPB_JOINT_COUNT];
    float model[16 * TPB_JOINT_COUNT], before[16 * TPB_JOINT_COUNT], prod[16], id[16];
    float origin[3];
    const float zero[3] = {0, 0, 0};
    skr_model_job good, job;
    int i, n = 0;

    printf("model job: chain root <- spine <- head\n");
    skr_mat4_identity(id);
    memset(&good, 0, sizeof good);
    good.pack = pack;
    good.local = local;
    good.local_count = TPB_JOINT_COUNT;
    good.output = model;
    good.output_count = TPB_JOINT_COUNT;

    /* Bind pose: model * inverse_bind is the identity for every joint. */
    CHECK(skr_pack_bind_pose(pack, local, TPB_JOINT_COUNT) == SKR_OK);
    CHECK(skr_model_job_run(&good) == SKR_OK);
    for (i = 0; i < TPB_JOINT_COUNT; ++i) {
        skr_mat4_mul(prod, model + 16 * i, pack->joints[i].inverse_bind);
        CHECK(vec_near(prod, id, 16, 1e-5f));
    }
    /* head sits at spine (0,1,0) plus spine's 90 degree turn of (0,0.5,0). */
    skr_mat4_transform_point(origin, model + 32, zero);
    CHECK(vec_near(origin, (const float[3]){-0.5f, 1.0f, 0.0f}, 3, 1e-6f));
    printf("  bind pose: model * inverse_bind = I; head at (-0.5, 1, 0)\n");

    /* A posed chain against matrices written out by hand. */
    memset(local, 0, sizeof local);
    for (i = 0; i < TPB_JOINT_COUNT; ++i) {
        local[i].rotation[3] = 1;
        local[i].scale[0] = local[i].scale[1] = local[i].scale[2] = 1;
    }
    local[0].translation[0] = 1;
    local[0].scale[0] = local[0].scale[1] = local[0].scale[2] = 2;
    local[1].translation[1] = 1;
    rot_z(local[1].rotation, 90.0f);
    local[2].translation[1] = 2;
    CHECK(skr_model_job_run(&good) == SKR_OK);
    {
        /* root = T(1,0,0) S2 */
        const float root[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 0, 0, 1};
        /* spine = root * T(0,1,0) Rz90: x -> (0,2,0), y -> (-2,0,0), origin (1,2,0) */
        const float spine[16] = {0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 1, 2, 0, 1};
        /* head = spine * T(0,2,0): origin (1,2,0) + 2 * (-2,0,0) */
        const float head[16] = {0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, -3, 2, 0, 1};
        CHECK(vec_near(model, root, 16, 1e-6f));
        CHECK(vec_near(model + 16, spine, 16, 1e-6f));
        CHECK(vec_near(model + 32, head, 16, 1e-6f));
    }
    printf("  posed chain matches hand-written matrices\n");

    CHECK(skr_model_job_validate(&good) == SKR_OK);
    CHECK(skr_model_job_validate(NULL) == SKR_ERR_INVALID_ARGUMENT);
#define REJECT(what, edit)                                                                         \
    do {                                                                                           \
        job = good;                                                                                \
        edit;                                                                                      \
        memset(model, 0x5A, sizeof model);                                                         \
        memcpy(before, model, sizeof model);                                                       \
        CHECK(skr_model_job_validate(&job) == SKR_ERR_INVALID_ARGUMENT);                           \
        CHECK(skr_model_job_run(&job) == SKR_ERR_INVALID_ARGUMENT);                                \
        CHECK(memcmp(model, before, sizeof model) == 0);                                           \
        printf("  rejects %s\n", what);                                                            \
        ++n;                                                                                       \
    } while (0)
    REJECT("pack NULL", job.pack = NULL);
    REJECT("local NULL", job.local = NULL);
    REJECT("output NULL", job.output = NULL);
    REJECT("local_count < joint_count", job.local_count = TPB_JOINT_COUNT - 1);
    REJECT("output_count < joint_count", job.output_count = TPB_JOINT_COUNT - 1);
    {
        /* Hand-made packs are not validated by a loader. */
        skr_pack fake = *pack;
        skr_joint joints[TPB_JOINT_COUNT];
        memcpy(joints, pack->joints, sizeof joints);
        joints[1].parent = 2;
        fake.joints = joints;
        REJECT("a hand-made pack whose joint 1 has parent 2", job.pack = &fake);
        joints[1].parent = -5;
        REJECT("a hand-made pack with parent -5", job.pack = &fake);
        fake.joints = NULL;
        REJECT("a hand-made pack with joints NULL", job.pack = &fake);
    }
#undef REJECT
    printf("  %d invalid inputs rejected, output untouched\n", n);
}

int main(void)
{
    const uint32_t encodings[2] = {SKP_ENCODING_RAW, SKP_ENCODING_ZSTD};
    int e;

    for (e = 0; e < 2; ++e) {
        skr_pack *pack = load_sample(encodings[e]);

        printf("== in-test pack, %s sections\n", e ? "zstd" : "raw");
        CHECK(pack != NULL);
        if (!pack)
            continue;
        test_sampling(pack);
        if (e == 0) {
            test_sample_validation(pack);
            test_model(pack);
        }
        skr_pack_free(pack);
    }
    return tc_summary("test_sample");
}
