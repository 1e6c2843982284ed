/*
 * skr_pose.h - what a player does with sampled poses: blend them, turn them
 * into skinning palettes, skin vertices on the CPU, and read a clip's root
 * motion.
 *
 * Overview
 *   A pose is an array of local transforms (skr_transform), one per joint,
 *   as skr_sample_job writes it. skr_blend_job mixes several poses (a
 *   crossfade between two clips, or layered clips with per-joint masks).
 *   skr_model_job (skr.h) turns the result into model-space matrices;
 *   skr_palette_job multiplies those by the inverse bind matrices; and
 *   skr_skin_job deforms a mesh's positions and normals with that palette
 *   (linear blending), or with the dual quaternions skr_dq_palette_job
 *   makes of it (dual-quaternion blending).
 *   The skr_root_motion_* calls read the translation of a clip's root joint
 *   so that a player can move the character by the clip's own speed.
 *
 *   Jobs follow skr.h: fill the struct, call *_validate() to learn what is
 *   wrong, or *_run(), which validates first and writes nothing on failure.
 *   Jobs never own memory; every buffer belongs to the caller.
 *
 * Threading
 *   No global or static mutable state. Jobs read only their inputs and write
 *   only their outputs, so independent jobs may run on different threads.
 *   (skr_skin_job_run asks the CPU once per call whether it has AVX-512,
 *   AVX2 and FMA; that reads the compiler runtime's CPU description, it
 *   writes nothing of ours.)
 */
#ifndef SKR_POSE_H
#define SKR_POSE_H

#include <stddef.h>
#include <stdint.h>

#include "skr.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- blending ----------------------------------------------------------- */

/* One input of a blend. The effective weight of joint j is
 * weight * (joint_weights ? joint_weights[j] : 1). */
typedef struct skr_blend_layer {
    const skr_transform *pose;  /* joint_count local transforms */
    float weight;               /* >= 0 and finite */
    const float *joint_weights; /* optional mask: joint_count values, each >= 0
                                   and finite; NULL means 1 for every joint */
} skr_blend_layer;

/* Blend layers of local poses, joint by joint.
 *
 * For each joint the effective weights are normalised by their total, so
 * weights 1 and 3 give the same result as 0.25 and 0.75. Translations and
 * scales are weighted sums. Rotations are a weighted sum of quaternions,
 * each first negated if it lies in the other hemisphere from the reference
 * (the rotation of the first layer whose effective weight is > 0), so the
 * blend takes the shortest arc; the sum is then normalised. (This is the
 * usual normalised-lerp blend: exact for two layers at 0 or 1, and a close,
 * smooth approximation of slerp in between.)
 *
 * rest_pose (normally the bind pose, skr_pack_bind_pose()) fills in where
 * the layers give too little weight: if a joint's total weight is below
 * threshold, rest_pose joins the blend with weight threshold - total, so a
 * pose fades smoothly into the rest pose as the weights go to zero. With
 * threshold 0 the rest pose is used only where the total weight is exactly
 * 0. A joint whose rotations cancel out (sum of length 0) takes the
 * reference rotation.
 *
 * output may be the same array as a layer's pose or rest_pose (each joint's
 * inputs are read before it is written); it must not partly overlap one.
 *
 * _validate() rejects (SKR_ERR_INVALID_ARGUMENT): layers NULL; layer_count
 * 0; a layer's pose NULL; a layer's weight negative or not finite; a value
 * in a layer's joint_weights negative or not finite; rest_pose NULL;
 * output NULL; joint_count 0; threshold negative or not finite. */
typedef struct skr_blend_job {
    const skr_blend_layer *layers;
    uint32_t layer_count;           /* >= 1 */
    const skr_transform *rest_pose; /* joint_count transforms */
    float threshold;                /* 0: rest pose only at total weight 0 */
    uint32_t joint_count;           /* joints in every pose, mask and output */
    skr_transform *output;          /* caller-owned, joint_count transforms */
} skr_blend_job;

skr_result skr_blend_job_validate(const skr_blend_job *job);
skr_result skr_blend_job_run(const skr_blend_job *job);

/* ---- skinning ----------------------------------------------------------- */

/* Skinning palette: output[i] = model[i] * pack->joints[i].inverse_bind for
 * every joint of pack (16 floats each, column-major). model comes from
 * skr_model_job. output may not overlap model.
 * _validate() rejects (SKR_ERR_INVALID_ARGUMENT): pack, model or output
 * NULL; model_count or output_count < pack->joint_count. */
typedef struct skr_palette_job {
    const skr_pack *pack;
    const float *model; /* 16 * model_count floats */
    uint32_t model_count;
    float *output; /* caller-owned, 16 * output_count floats */
    uint32_t output_count;
} skr_palette_job;

skr_result skr_palette_job_validate(const skr_palette_job *job);
skr_result skr_palette_job_run(const skr_palette_job *job);

/* Dual-quaternion palette: each matrix of a skinning palette (from
 * skr_palette_job) split into the rigid motion that dual-quaternion
 * skinning blends and the rest, which it blends linearly. Each palette
 * matrix M = [A | t] (A its upper 3x3) becomes SKR_DQ_PALETTE_FLOATS
 * floats:
 *   [0..3]   real part: the unit rotation quaternion R of A (x y z w), the
 *            rotation skr_mat4_to_trs() finds; a mirror stays in K;
 *   [4..7]   dual part: 0.5 * (t, 0) * R, so the dual quaternion moves a
 *            point by R, then by t;
 *   [8..19]  K = R^-1 * A, the scale and shear left over, as three columns
 *            of x y z 0. When every element of K is within 1e-6 of the
 *            identity's it is written as the exact identity, which lets
 *            skr_skin_job skip it (the rounding of R^-1 * A for a rigid M
 *            is far smaller than that).
 * So for every M, R * (K * p) + t = M * p.
 * output may not overlap palette.
 * _validate() rejects (SKR_ERR_INVALID_ARGUMENT): palette or output NULL;
 * palette_count 0. */
#define SKR_DQ_PALETTE_FLOATS 20

typedef struct skr_dq_palette_job {
    const float *palette; /* 16 floats per joint, as skr_palette_job writes */
    uint32_t palette_count;
    float *output; /* caller-owned, SKR_DQ_PALETTE_FLOATS * palette_count floats */
} skr_dq_palette_job;

skr_result skr_dq_palette_job_validate(const skr_dq_palette_job *job);
skr_result skr_dq_palette_job_run(const skr_dq_palette_job *job);

/* How skr_skin_job blends the four influences of a vertex. */
typedef enum skr_skinning {
    SKR_SKINNING_DEFAULT = 0, /* linear */
    SKR_SKINNING_LINEAR = 1,
    SKR_SKINNING_DUAL_QUATERNION = 2,
    SKR_SKINNING_COUNT
} skr_skinning;

/* Skinning on the CPU, linear-blend or dual-quaternion.
 *
 * Linear (SKR_SKINNING_LINEAR, the default): palette holds 16 floats per
 * joint (skr_palette_job). For each vertex the four palette matrices named
 * by joints are summed with the four weights (used as given; a pack's
 * weights sum to 1) into one matrix M. The output position is
 * M * (position, 1). The output normal is the inverse-transpose of M's
 * upper 3x3 applied to the normal, renormalised (computed exactly, from the
 * 3x3's cofactors, so non-uniform scale and mirroring are handled); a
 * normal that maps to zero length is written as zero. Only the upper three
 * rows of each palette matrix are read. Where joints twist or bend far,
 * the blended matrix is no longer a rotation and the skin between them
 * shrinks (the "candy wrapper").
 *
 * Dual quaternion (SKR_SKINNING_DUAL_QUATERNION): palette holds
 * SKR_DQ_PALETTE_FLOATS floats per joint (skr_dq_palette_job). Per vertex
 * the four dual quaternions are summed with the weights, each negated
 * first when its real part lies in the other hemisphere from the first
 * influence's (dot product below zero, or -0), and the sum is divided by
 * the length of its real part: a rigid motion, so the skin keeps its
 * volume at twists and bends (Kavan et al., "Geometric skinning with
 * approximate dual quaternion blending", 2008). The K matrices are blended
 * linearly and applied first: position' = DQ(K * position); normal' =
 * DQ's rotation of the inverse-transpose of K applied to the normal,
 * renormalised (zero when it maps to zero length). With a palette whose K
 * are all exactly the identity (rigid joints), the K step is skipped. For
 * a vertex with one influence of weight 1 both methods give M * position.
 * A vertex whose blended real part has zero length (its weights are all
 * zero, which no loaded pack has) is neither rotated nor moved: its output
 * is its blended K times the input, or the input itself when the K step is
 * skipped.
 *
 * Streams are pointer + byte stride; a stride of 0 means tightly packed
 * (12 bytes for positions and normals, 8 for joints, 16 for weights), so
 * interleaved vertex buffers work directly. Normals are optional: give both
 * in_normals and out_normals, or neither.
 *
 * Joint indices are NOT checked per vertex, for speed: every index in
 * joints must be < palette_count. Meshes of a loaded pack satisfy this when
 * the palette covers pack->joint_count joints (the pack reader checks every
 * index). Outputs must not overlap any input or each other.
 *
 * On x86-64 built with GCC or clang, run uses an AVX-512 path (F and VL)
 * or an AVX2+FMA path when the CPU has them, else portable C, for either
 * method; all give the same results to float rounding. The linear AVX-512
 * path takes about 17 KB of stack (room for a 64-byte aligned copy of a
 * palette of up to 256 joints, made when the palette is not so aligned and
 * the mesh is large enough to gain from it).
 *
 * _validate() rejects (SKR_ERR_INVALID_ARGUMENT): palette NULL;
 * palette_count 0; joints, weights, in_positions or out_positions NULL;
 * exactly one of in_normals and out_normals NULL; a non-zero stride smaller
 * than its element (12, 8 or 16 bytes) or not a multiple of the element's
 * scalar size (4 bytes, 2 for joints); a stream pointer not aligned to its
 * scalar size; palette not aligned to 4 bytes; method not a skr_skinning. */
typedef struct skr_skin_job {
    uint32_t vertex_count;
    const float *palette;   /* per joint: 16 floats (linear), column-major,
                               or SKR_DQ_PALETTE_FLOATS (dual quaternion) */
    uint32_t palette_count; /* > 0; see above */

    const uint16_t *joints; /* 4 per vertex */
    size_t joints_stride;
    const float *weights; /* 4 per vertex */
    size_t weights_stride;
    const float *in_positions; /* 3 per vertex */
    size_t in_positions_stride;
    const float *in_normals; /* 3 per vertex, optional */
    size_t in_normals_stride;

    float *out_positions; /* caller-owned, 3 per vertex */
    size_t out_positions_stride;
    float *out_normals; /* caller-owned, 3 per vertex, optional */
    size_t out_normals_stride;

    skr_skinning method; /* 0: linear */
} skr_skin_job;

skr_result skr_skin_job_validate(const skr_skin_job *job);
skr_result skr_skin_job_run(const skr_skin_job *job);

/* ---- root motion ---------------------------------------------------------
 * A clip with root_joint != SKP_NONE moves its character through the local
 * translation of that joint (in the space of the joint's parent; model space
 * when the root joint has no parent, which is the usual case). These calls
 * read that translation directly from the clip's track, interpolated as
 * skr_sample_job does; a clip without a translation track for the root
 * joint has the bind translation throughout, so no motion.
 *
 * Let P(t) be the root translation at time t in [0, duration]. Looping
 * unrolls it: P(t + k * duration) = P(t) + k * (P(duration) - P(0)), so a
 * clip that walks forward keeps walking forward across the loop.
 *
 * Every call rejects (SKR_ERR_INVALID_ARGUMENT): pack, clip or an output
 * NULL; clip not one of pack->clips; clip->root_joint == SKP_NONE or not
 * < pack->joint_count; a time not finite; wrap not a skr_wrap; up given but
 * of zero length or not finite. Outputs are written only on success. */

/* P(time), with time clamped to [0, duration]. */
skr_result skr_root_motion_sample(const skr_pack *pack, const skr_clip *clip, float time,
                                  float out[3]);

/* Displacement P(t1) - P(t0) under wrap (SKR_WRAP_DEFAULT: loop if the clip
 * has SKP_CLIP_LOOP). With looping, times outside [0, duration] unroll as
 * above, so a delta from 0.9 * duration to 1.1 * duration is the motion
 * over the end of one cycle plus the start of the next, and t1 < t0 gives
 * the negated motion. With clamping, both times are clamped first. A clip
 * of duration 0 never moves. A player adds the delta between its previous
 * and current clip time to the character's position each frame. */
skr_result skr_root_motion_delta(const skr_pack *pack, const skr_clip *clip, float t0, float t1,
                                 skr_wrap wrap, float out[3]);

/* Average velocity over one cycle, (P(duration) - P(0)) / duration, in
 * units per second (0 for a clip of duration 0). If up is not NULL only the
 * horizontal part is returned: the velocity minus its component along up
 * (up need not be unit length). */
skr_result skr_root_motion_velocity(const skr_pack *pack, const skr_clip *clip, const float up[3],
                                    float out[3]);

/* Remove the clip's horizontal travel from a sampled pose, so the character
 * stays in place while the player moves it by skr_root_motion_delta (and
 * does not snap back when the clip loops): the horizontal part (relative to
 * up) of pose[root_joint].translation is set to that of P(0); the vertical
 * part (bobbing, crouching) is kept. pose holds pose_count transforms,
 * usually from skr_sample_job for this clip.
 * Also rejects pose NULL, pose_count <= root_joint and up NULL. */
skr_result skr_root_motion_extract(const skr_pack *pack, const skr_clip *clip, const float up[3],
                                   skr_transform *pose, uint32_t pose_count);

#ifdef __cplusplus
}
#endif

#endif /* SKR_POSE_H */
