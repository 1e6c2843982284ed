/*
 * skc_pose.c - posing a skc_model's skeleton (skc_pose.h).
 */
#include "skc_pose.h"

#include <stdlib.h>
#include <string.h>

#include "skc_pipeline.h"
#include "skr_math.h"

void skc_pose_free(skc_pose *p)
{
    free(p->t);
    free(p->r);
    free(p->s);
    free(p->gr);
    free(p->gm);
    *p = (skc_pose){0};
}

int skc_pose_alloc(skc_pose *p, size_t joint_count)
{
    memset(p, 0, sizeof(*p));
    size_t m = joint_count ? joint_count : 1;
    p->t = malloc(m * sizeof(*p->t));
    p->r = malloc(m * sizeof(*p->r));
    p->s = malloc(m * sizeof(*p->s));
    p->gr = malloc(m * sizeof(*p->gr));
    p->gm = malloc(m * sizeof(*p->gm));
    if (p->t && p->r && p->s && p->gr && p->gm) {
        return 0;
    }
    skc_pose_free(p);
    return -1;
}

int skc_joint_parent(const skc_model *model, size_t j)
{
    int parent = model->joints[j].parent;
    /* The model promises parent < j; anything else is treated as a root
     * rather than followed into a cycle. */
    return parent >= 0 && (size_t)parent < j ? parent : -1;
}

int skc_joint_depth(const skc_model *model, size_t j)
{
    int depth = 0;
    for (int k = skc_joint_parent(model, j); k >= 0; k = skc_joint_parent(model, (size_t)k)) {
        depth++;
    }
    return depth;
}

int skc_joint_in_subtree(const skc_model *model, int root, size_t j)
{
    if (root < 0) {
        return 1;
    }
    for (int k = (int)j; k >= 0; k = skc_joint_parent(model, (size_t)k)) {
        if (k == root) {
            return 1;
        }
    }
    return 0;
}

void skc_pose_global(skc_pose *p, const skc_model *model, size_t j)
{
    float local[16];
    skr_mat4_from_trs(local, p->t[j], p->r[j], p->s[j]);
    int parent = skc_joint_parent(model, j);
    if (parent >= 0) {
        skr_mat4_mul(p->gm[j], p->gm[parent], local);
        skr_quat_mul(p->gr[j], p->gr[parent], p->r[j]);
        skr_quat_normalize(p->gr[j], p->gr[j]);
    } else {
        memcpy(p->gm[j], local, sizeof(local));
        memcpy(p->gr[j], p->r[j], sizeof(p->gr[j]));
    }
}

void skc_pose_bind(skc_pose *p, const skc_model *model)
{
    for (size_t j = 0; j < model->joint_count; ++j) {
        memcpy(p->t[j], model->joints[j].translation, sizeof(p->t[j]));
        skr_quat_normalize(p->r[j], model->joints[j].rotation);
        memcpy(p->s[j], model->joints[j].scale, sizeof(p->s[j]));
        skc_pose_global(p, model, j);
    }
}

int *skc_pose_channel_table(const skc_anim *anim, size_t joint_count)
{
    int *chan = malloc((joint_count ? joint_count : 1) * sizeof(*chan));
    if (!chan) {
        return NULL;
    }
    for (size_t j = 0; j < joint_count; ++j) {
        chan[j] = -1;
    }
    for (size_t c = 0; anim && c < anim->channel_count; ++c) {
        if (anim->channels[c].joint < joint_count) {
            chan[anim->channels[c].joint] = (int)c;
        }
    }
    return chan;
}

void skc_pose_sample_local(const skc_model *model, const skc_anim *anim, const int *chan, size_t j,
                           double t, float tr[3], float r[4], float s[3])
{
    const skc_joint *joint = &model->joints[j];
    const skc_channel *ch = anim && chan && chan[j] >= 0 ? &anim->channels[chan[j]] : NULL;
    if (ch && ch->translation_count) {
        skc_sample_key3(ch->translation, ch->translation_count, t, tr);
    } else {
        memcpy(tr, joint->translation, sizeof(float) * 3);
    }
    if (ch && ch->rotation_count) {
        skc_sample_key4(ch->rotation, ch->rotation_count, t, r);
        skr_quat_normalize(r, r);
    } else {
        skr_quat_normalize(r, joint->rotation);
    }
    if (ch && ch->scale_count) {
        skc_sample_key3(ch->scale, ch->scale_count, t, s);
    } else {
        memcpy(s, joint->scale, sizeof(float) * 3);
    }
}

void skc_pose_sample(skc_pose *p, const skc_model *model, const skc_anim *anim, const int *chan,
                     double t)
{
    for (size_t j = 0; j < model->joint_count; ++j) {
        skc_pose_sample_local(model, anim, chan, j, t, p->t[j], p->r[j], p->s[j]);
        skc_pose_global(p, model, j);
    }
}

void skc_quat_from_to(float out[4], const float a[3], const float b[3])
{
    float d = skc_v3_dot(a, b);
    if (d < -0.999999f) {
        /* Opposite: half a turn about any axis across a. */
        float axis[3] = {0.0f, -a[2], a[1]};
        if (skc_v3_len(axis) < 1e-3f) {
            axis[0] = a[2];
            axis[1] = 0.0f;
            axis[2] = -a[0];
        }
        float len = skc_v3_len(axis);
        out[0] = axis[0] / len;
        out[1] = axis[1] / len;
        out[2] = axis[2] / len;
        out[3] = 0.0f;
        return;
    }
    float q[4] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0],
                  1.0f + d};
    skr_quat_normalize(out, q);
}
