/* test_blend.c - skr_blend_job: weights, normalisation, shortest arc, masks,
 * the rest pose, validation. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "skr_pose.h"
#include "test_check.h"

static skr_transform make(float tx, float ty, float tz, float angle_z, float s)
{
    skr_transform x;
    x.translation[0] = tx;
    x.translation[1] = ty;
    x.translation[2] = tz;
    x.rotation[0] = 0.0f;
    x.rotation[1] = 0.0f;
    x.rotation[2] = sinf(angle_z * 0.5f);
    x.rotation[3] = cosf(angle_z * 0.5f);
    x.scale[0] = x.scale[1] = x.scale[2] = s;
    return x;
}

#define J 3
static const float PI = 3.14159265f;

static skr_transform rest[J], pose_a[J], pose_b[J];

static void setup(void)
{
    for (int j = 0; j < J; ++j) {
        rest[j] = make(0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
        pose_a[j] = make(0.0f, 0.0f, 0.0f, 0.0f, 1.0f);
        pose_b[j] = make(2.0f, 4.0f, -6.0f, PI / 2.0f, 3.0f);
    }
    rest[1] = make(7.0f, 8.0f, 9.0f, 0.3f, 2.0f);
}

static skr_result blend2(float wa, float wb, const float *mask_a, const float *mask_b,
                         float threshold, skr_transform *out)
{
    skr_blend_layer layers[2] = {{pose_a, wa, mask_a}, {pose_b, wb, mask_b}};
    skr_blend_job job = {layers, 2, rest, threshold, J, out};
    return skr_blend_job_run(&job);
}

static void test_half_half(void)
{
    skr_transform out[J];
    CHECK(blend2(0.5f, 0.5f, NULL, NULL, 0.0f, out) == SKR_OK, "50/50 failed");
    float expect_q[4] = {0.0f, 0.0f, sinf(PI / 8.0f), cosf(PI / 8.0f)};
    for (int j = 0; j < J; ++j) {
        CHECK(near3(out[j].translation, 1.0f, 2.0f, -3.0f, 1e-6f), "50/50 translation joint %d", j);
        CHECK(near3(out[j].scale, 2.0f, 2.0f, 2.0f, 1e-6f), "50/50 scale joint %d", j);
        CHECK(quat_same(out[j].rotation, expect_q, 1e-6f),
              "50/50 of 0 and 90 degrees about z is 45 degrees, joint %d", j);
    }
    printf("two poses 50/50: translation and scale halfway, 0 and 90 degrees give 45\n");
}

static void test_normalisation(void)
{
    skr_transform small[J], big[J], quarter[J];
    CHECK(blend2(0.1f, 0.3f, NULL, NULL, 0.0f, small) == SKR_OK, "0.1/0.3 failed");
    CHECK(blend2(1.0f, 3.0f, NULL, NULL, 0.0f, big) == SKR_OK, "1/3 failed");
    CHECK(blend2(0.25f, 0.75f, NULL, NULL, 0.0f, quarter) == SKR_OK, "0.25/0.75 failed");
    int ok = 1;
    for (int j = 0; j < J; ++j)
        for (int k = 0; k < 3; ++k)
            ok &= near(small[j].translation[k], quarter[j].translation[k], 1e-6f) &&
                  near(big[j].translation[k], quarter[j].translation[k], 1e-6f) &&
                  near(big[j].scale[k], quarter[j].scale[k], 1e-6f);
    CHECK(ok, "weights 0.1/0.3 and 1/3 should equal 0.25/0.75");
    CHECK(near3(quarter[0].translation, 1.5f, 3.0f, -4.5f, 1e-6f), "0.25/0.75 translation");
    CHECK(near3(quarter[0].scale, 2.5f, 2.5f, 2.5f, 1e-6f), "0.25/0.75 scale");
    float len = sqrtf(quarter[0].rotation[0] * quarter[0].rotation[0] +
                      quarter[0].rotation[1] * quarter[0].rotation[1] +
                      quarter[0].rotation[2] * quarter[0].rotation[2] +
                      quarter[0].rotation[3] * quarter[0].rotation[3]);
    CHECK(near(len, 1.0f, 1e-6f), "blended rotation has length %g", len);
    printf("weights are normalised: 0.1/0.3 = 1/3 = 0.25/0.75; rotation unit length\n");
}

static void test_shortest_arc(void)
{
    /* b is the same 90-degree rotation as before but stored negated; the
     * blend must still pass through 45 degrees, not through 135 */
    skr_transform saved[J];
    memcpy(saved, pose_b, sizeof(saved));
    for (int j = 0; j < J; ++j)
        for (int k = 0; k < 4; ++k)
            pose_b[j].rotation[k] = -pose_b[j].rotation[k];
    skr_transform out[J];
    CHECK(blend2(0.5f, 0.5f, NULL, NULL, 0.0f, out) == SKR_OK, "negated 50/50 failed");
    float expect_q[4] = {0.0f, 0.0f, sinf(PI / 8.0f), cosf(PI / 8.0f)};
    CHECK(quat_same(out[0].rotation, expect_q, 1e-6f),
          "negated quaternion: expected 45 degrees, got (%g %g %g %g)", out[0].rotation[0],
          out[0].rotation[1], out[0].rotation[2], out[0].rotation[3]);

    /* three layers: the reference is the first layer, so a second and third
     * stored in either sign agree */
    skr_transform c[J];
    for (int j = 0; j < J; ++j)
        c[j] = make(0.0f, 0.0f, 0.0f, PI / 2.0f, 1.0f);
    skr_blend_layer layers[3] = {{pose_a, 1.0f, NULL}, {pose_b, 1.0f, NULL}, {c, 2.0f, NULL}};
    skr_blend_job job = {layers, 3, rest, 0.0f, J, out};
    CHECK(skr_blend_job_run(&job) == SKR_OK, "three layers failed");
    /* 1/4 at 0 degrees, 3/4 at 90 degrees (both signs), nlerp */
    float q[4] = {0.0f, 0.0f, 0.75f * sinf(PI / 4.0f), 0.25f + 0.75f * cosf(PI / 4.0f)};
    float l = sqrtf(q[2] * q[2] + q[3] * q[3]);
    q[2] /= l;
    q[3] /= l;
    CHECK(quat_same(out[0].rotation, q, 1e-6f), "three layers with mixed signs");
    memcpy(pose_b, saved, sizeof(saved));
    printf("shortest arc: a negated quaternion blends the same as the original\n");
}

static void test_one_layer(void)
{
    skr_transform out[J];
    skr_blend_layer layer = {pose_b, 0.37f, NULL};
    skr_blend_job job = {&layer, 1, rest, 0.0f, J, out};
    CHECK(skr_blend_job_run(&job) == SKR_OK, "one layer failed");
    int ok = 1;
    for (int j = 0; j < J; ++j) {
        ok &= near3(out[j].translation, pose_b[j].translation[0], pose_b[j].translation[1],
                    pose_b[j].translation[2], 1e-6f);
        ok &=
            near3(out[j].scale, pose_b[j].scale[0], pose_b[j].scale[1], pose_b[j].scale[2], 1e-6f);
        for (int k = 0; k < 4; ++k)
            ok &= near(out[j].rotation[k], pose_b[j].rotation[k], 1e-6f);
    }
    CHECK(ok, "one layer of any weight copies the pose");

    /* in place: output is the layer's own pose */
    skr_transform copy[J];
    memcpy(copy, pose_b, sizeof(copy));
    layer.pose = copy;
    job.output = copy;
    CHECK(skr_blend_job_run(&job) == SKR_OK, "in-place one layer failed");
    CHECK(near3(copy[2].translation, 2.0f, 4.0f, -6.0f, 1e-6f),
          "in-place one layer changed the pose");
    printf("one layer: the pose is copied (also in place)\n");
}

static void test_zero_weight(void)
{
    skr_transform out[J];
    CHECK(blend2(0.0f, 0.0f, NULL, NULL, 0.0f, out) == SKR_OK, "zero weights failed");
    CHECK(memcmp(out, rest, sizeof(out)) == 0, "total weight 0 must give the rest pose");

    /* threshold: total 0.25 below threshold 1 -> rest pose takes 0.75 */
    CHECK(blend2(0.0f, 0.25f, NULL, NULL, 1.0f, out) == SKR_OK, "threshold blend failed");
    CHECK(near3(out[1].translation, 0.25f * 2.0f + 0.75f * 7.0f, 0.25f * 4.0f + 0.75f * 8.0f,
                0.25f * -6.0f + 0.75f * 9.0f, 1e-5f),
          "threshold 1, weight 0.25: expected a quarter of b and three quarters of the rest pose");
    CHECK(near3(out[0].scale, 0.25f * 3.0f + 0.75f, 0.25f * 3.0f + 0.75f, 0.25f * 3.0f + 0.75f,
                1e-5f),
          "threshold scale");
    /* above the threshold the rest pose plays no part */
    skr_transform plain[J];
    CHECK(blend2(0.5f, 0.5f, NULL, NULL, 0.5f, out) == SKR_OK &&
              blend2(0.5f, 0.5f, NULL, NULL, 0.0f, plain) == SKR_OK,
          "threshold below total failed");
    CHECK(memcmp(out, plain, sizeof(out)) == 0, "threshold below the total changed the result");
    printf("zero total weight gives the rest pose; threshold fades into it\n");
}

static void test_masks(void)
{
    /* layer b only on joint 1 (upper-body style mask), a everywhere */
    const float mask_b[J] = {0.0f, 1.0f, 0.0f};
    skr_transform out[J];
    CHECK(blend2(1.0f, 1.0f, NULL, mask_b, 0.0f, out) == SKR_OK, "mask blend failed");
    CHECK(near3(out[0].translation, 0.0f, 0.0f, 0.0f, 1e-6f),
          "masked-out joint 0 should be pose a");
    CHECK(near3(out[1].translation, 1.0f, 2.0f, -3.0f, 1e-6f), "joint 1 should be 50/50");
    CHECK(near3(out[2].scale, 1.0f, 1.0f, 1.0f, 1e-6f), "masked-out joint 2 should be pose a");

    /* partial mask value scales the layer weight */
    const float mask_half[J] = {0.5f, 0.5f, 0.5f};
    CHECK(blend2(1.0f, 2.0f, NULL, mask_half, 0.0f, out) == SKR_OK, "partial mask failed");
    CHECK(near3(out[0].translation, 1.0f, 2.0f, -3.0f, 1e-6f),
          "mask 0.5 on weight 2 equals weight 1");

    /* both masked out on joint 2 -> rest pose there only */
    const float mask_a[J] = {1.0f, 1.0f, 0.0f};
    CHECK(blend2(1.0f, 1.0f, mask_a, mask_b, 0.0f, out) == SKR_OK, "masks to zero failed");
    CHECK(memcmp(&out[2], &rest[2], sizeof(skr_transform)) == 0,
          "joint with no weight takes the rest pose");
    CHECK(near3(out[1].translation, 1.0f, 2.0f, -3.0f, 1e-6f), "joint 1 still blends");

    /* reference rotation is the first layer that contributes: with a masked
     * out on joint 0, b alone decides it even if a is opposite */
    CHECK(blend2(1.0f, 1.0f, (const float[J]){0.0f, 1.0f, 1.0f}, NULL, 0.0f, out) == SKR_OK,
          "mask ref failed");
    CHECK(quat_same(out[0].rotation, pose_b[0].rotation, 1e-6f),
          "masked-out layer must not affect joint 0");
    printf("per-joint masks: masked joints ignore the layer, 0.5 halves it, all-zero gives rest\n");
}

static void test_validation(void)
{
    skr_transform out[J];
    for (int j = 0; j < J; ++j)
        out[j] = make(42.0f, 42.0f, 42.0f, 0.0f, 42.0f);
    const skr_transform before = out[0];
    float bad_mask[J] = {1.0f, -1.0f, 1.0f};
    float nan_mask[J] = {1.0f, 1.0f, NAN};
    skr_blend_layer layers[2] = {{pose_a, 1.0f, NULL}, {pose_b, 1.0f, NULL}};
    skr_blend_job good = {layers, 2, rest, 0.0f, J, out};
    CHECK(skr_blend_job_validate(&good) == SKR_OK, "valid blend rejected");

    int cases = 0;
#define REJECT(what, edit)                                                                         \
    do {                                                                                           \
        skr_blend_layer bl[2] = {layers[0], layers[1]};                                            \
        skr_blend_job bad = good;                                                                  \
        bad.layers = bl;                                                                           \
        edit;                                                                                      \
        CHECK(skr_blend_job_validate(&bad) == SKR_ERR_INVALID_ARGUMENT, "%s accepted", what);      \
        CHECK(skr_blend_job_run(&bad) == SKR_ERR_INVALID_ARGUMENT, "%s: run accepted", what);      \
        ++cases;                                                                                   \
    } while (0)
    REJECT("NULL layers", bad.layers = NULL);
    REJECT("layer_count 0", bad.layer_count = 0);
    REJECT("NULL layer pose", bl[1].pose = NULL);
    REJECT("negative weight", bl[0].weight = -0.5f);
    REJECT("NaN weight", bl[1].weight = NAN);
    REJECT("infinite weight", bl[1].weight = INFINITY);
    REJECT("negative mask value", bl[1].joint_weights = bad_mask);
    REJECT("NaN mask value", bl[0].joint_weights = nan_mask);
    REJECT("NULL rest pose", bad.rest_pose = NULL);
    REJECT("NULL output", bad.output = NULL);
    REJECT("joint_count 0", bad.joint_count = 0);
    REJECT("negative threshold", bad.threshold = -1.0f);
    REJECT("NaN threshold", bad.threshold = NAN);
#undef REJECT
    CHECK(skr_blend_job_validate(NULL) == SKR_ERR_INVALID_ARGUMENT, "NULL job accepted");
    CHECK(skr_blend_job_run(NULL) == SKR_ERR_INVALID_ARGUMENT, "NULL job run accepted");
    CHECK(memcmp(&out[0], &before, sizeof(before)) == 0, "a rejected blend wrote its output");
    printf("blend validation: %d invalid jobs rejected by validate and run, output untouched\n",
           cases + 1);
}

int main(void)
{
    setup();
    test_half_half();
    test_normalisation();
    test_shortest_arc();
    test_one_layer();
    test_zero_weight();
    test_masks();
    test_validation();
    return tc_summary("test_blend");
}
