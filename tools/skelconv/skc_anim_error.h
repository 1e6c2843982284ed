/*
 * skc_anim_error.h - the error metric of animation compression, one piece
 * of code for the encoder's search (skc_anim_encode.c) and for --verify
 * (skc_verify_codec.c).
 *
 * The metric is ACL's: every joint carries three virtual vertices at the
 * shell distance along its axes, placed in the reference pose, and the
 * error of a joint at a sample is how far the farthest of them lands from
 * where the reference puts it, in model space, through the whole hierarchy
 * (a joint's error includes what its parents' errors do to it). The
 * vertices sit a model-space distance from the joint, whatever the joint's
 * scale (run.fbx's skeleton is scaled by 100), and a scale error moves them
 * as it would move a skinned vertex. The error of a clip is the largest over
 * all its samples and joints; root translation counts like any other, so a
 * walk that drifts is an error.
 *
 * Defaults follow ACL's 0.01 cm error at a 3 cm shell for a 1.8 m
 * character, scaled by the skeleton's bind-pose height (files come in any
 * units): error = 5.6e-5 x height, shell = height / 60.
 */
#ifndef SKC_ANIM_ERROR_H
#define SKC_ANIM_ERROR_H

#include <stddef.h>
#include <stdint.h>

#include "skc_model.h"
#include "skr.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SKC_DEFAULT_MAX_ERROR 5.6e-5   /* of the height */
#define SKC_DEFAULT_SHELL (1.0 / 60.0) /* of the height */

/* An affine transform in double: 3x3 linear part, column-major, then the
 * translation. */
typedef struct skc_xform {
    double a[9];
    double p[3];
} skc_xform;

/* T * R * S. */
void skc_xform_from_trs(skc_xform *out, const float t[3], const float r[4], const float s[3]);
/* parent * local; out may not alias either. */
void skc_xform_mul(skc_xform *out, const skc_xform *parent, const skc_xform *local);

/* The error of one joint at one sample: the farthest of its three virtual
 * vertices, placed shell model units from the joint along the axes of ref,
 * between ref and lossy. */
double skc_vertex_error(const skc_xform *ref, const skc_xform *lossy, double shell);

/* The same in two steps, for a caller that measures many lossy transforms
 * against one ref: the vertices' offsets along ref's three axes for a
 * shell, then the error with them (bit for bit skc_vertex_error). */
void skc_vertex_offsets(const skc_xform *ref, double shell, double o[3]);
double skc_vertex_error_at(const skc_xform *ref, const skc_xform *lossy, const double o[3]);

/* How far a point fixed to the joint lands between ref and lossy: q in the
 * joint's own coordinates (ref's frame; skc_vertex_error_at's vertices are
 * the points o[c] along axis c). */
double skc_point_error(const skc_xform *ref, const skc_xform *lossy, const double q[3]);

/* Model transforms of a pose: local[j] composed up the hierarchy (parents
 * come first). */
void skc_model_space(const int32_t *parents, size_t joint_count, const skc_xform *local,
                     skc_xform *model);

/* The height the metric scales by: the largest extent of the bind-pose
 * joint positions, or, for a skeleton with no extent (one joint), of the
 * meshes' bounds; 1 when both are empty. */
double skc_model_height(const skc_model *model);
double skc_pack_height(const skr_pack *pack);

/* The metric's largest error of clip (of pack) against ref_clip (of ref:
 * the same clip baked --lossless), both sampled through the runtime at
 * every sample and at between evenly spaced times between each two (0:
 * the samples only), in model units with virtual vertices shell from each
 * joint. -1 when the two do not match (joint count or hierarchy, frame
 * count, duration), an argument is NULL or memory runs out. */
double skc_clip_error(const skr_pack *pack, const skr_clip *clip, const skr_pack *ref,
                      const skr_clip *ref_clip, double shell, int between);

#ifdef __cplusplus
}
#endif

#endif /* SKC_ANIM_ERROR_H */
