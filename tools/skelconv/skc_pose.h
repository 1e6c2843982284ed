/*
 * skc_pose.h - a skc_model's skeleton posed: at rest (its bind transforms)
 * or sampled from one of its anims at a time, each joint's local transform
 * and its model-space rotation and matrix.
 *
 * The retarget steps (skc_retarget*.c), the travel measured from the feet
 * (skc_travel.c) and the map suggestion (skc_body.c, skc_automap.c) all
 * pose skeletons this way. Scale is kept in the matrices and left out of
 * the model-space rotations. A joint whose parent index is not below its
 * own is treated as a root rather than followed into a cycle.
 *
 * Ownership: a skc_pose owns its arrays; skc_pose_free releases them.
 */
#ifndef SKC_POSE_H
#define SKC_POSE_H

#include <math.h>
#include <stddef.h>

#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_pose {
    float (*t)[3];   /* local translation */
    float (*r)[4];   /* local rotation, x y z w */
    float (*s)[3];   /* local scale */
    float (*gr)[4];  /* model-space rotation, scale left out */
    float (*gm)[16]; /* model-space matrix, column-major */
} skc_pose;

/* Arrays for joint_count joints. On failure nothing stays allocated and
 * every pointer is NULL (skc_pose_free is then optional). Returns 0 or -1. */
int skc_pose_alloc(skc_pose *p, size_t joint_count);
void skc_pose_free(skc_pose *p);

/* Every joint at its bind transform. */
void skc_pose_bind(skc_pose *p, const skc_model *model);

/* Every joint at time t (seconds) of anim: its channel's keys where it has
 * them, else bind. chan is skc_pose_channel_table(anim, ...). */
void skc_pose_sample(skc_pose *p, const skc_model *model, const skc_anim *anim, const int *chan,
                     double t);

/* Joint j's local transform at time t (anim and chan may be NULL: bind). */
void skc_pose_sample_local(const skc_model *model, const skc_anim *anim, const int *chan, size_t j,
                           double t, float tr[3], float r[4], float s[3]);

/* Joint j's model-space rotation and matrix from its local transform and
 * its parent's model-space ones (the parent must be done already). */
void skc_pose_global(skc_pose *p, const skc_model *model, size_t j);

/* chan[j]: the index of anim's channel for joint j, or -1 (anim may be
 * NULL: all -1). malloc'ed, joint_count entries; NULL when out of memory. */
int *skc_pose_channel_table(const skc_anim *anim, size_t joint_count);

/* The parent of joint j, or -1 for a root (and for a parent index that is
 * not below j). */
int skc_joint_parent(const skc_model *model, size_t j);
/* How many ancestors joint j has. */
int skc_joint_depth(const skc_model *model, size_t j);
/* 1 if joint j is root or below it; root -1 means the whole skeleton. */
int skc_joint_in_subtree(const skc_model *model, int root, size_t j);

/* Shortest rotation taking unit vector a onto unit vector b. */
void skc_quat_from_to(float out[4], const float a[3], const float b[3]);

/* ---- small vector helpers (skr_math has quaternions and matrices) ------- */

static inline float skc_v3_dot(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline float skc_v3_len(const float a[3])
{
    return sqrtf(skc_v3_dot(a, a));
}

static inline void skc_v3_sub(float out[3], const float a[3], const float b[3])
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}

static inline void skc_v3_scale(float out[3], const float a[3], float s)
{
    out[0] = a[0] * s;
    out[1] = a[1] * s;
    out[2] = a[2] * s;
}

/* The part of v across `up` (unit). */
static inline void skc_v3_horizontal(float out[3], const float v[3], const float up[3])
{
    float d = skc_v3_dot(v, up);
    out[0] = v[0] - up[0] * d;
    out[1] = v[1] - up[1] * d;
    out[2] = v[2] - up[2] * d;
}

/* The translation of a column-major matrix: a joint's model-space origin. */
static inline void skc_mat_origin(float out[3], const float m[16])
{
    out[0] = m[12];
    out[1] = m[13];
    out[2] = m[14];
}

#ifdef __cplusplus
}
#endif

#endif /* SKC_POSE_H */
