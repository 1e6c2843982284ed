/*
 * skc_retarget.c - applying retarget maps, and the by-name fallback.
 *
 * Per output time the whole source pose is evaluated (every source joint,
 * mapped or not, since an unmapped source spine still turns the arms above
 * it), then the target pose is built parent before child, so each mapped
 * bone's local rotation is taken against the parent's actual pose at that
 * time: mapped, base clip or bind. See skc_retarget.h for the formula and
 * docs/retarget-maps.md for what each map setting means.
 */
#include "skc_retarget.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#include "skr_math.h"

/* ---- small vector helpers (skr_math has quaternions and matrices) ------- */

static float v3_dot(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static float v3_len(const float a[3])
{
    return sqrtf(v3_dot(a, a));
}

static void v3_sub(float out[3], const float a[3], const float b[3])
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}

static void v3_scale(float out[3], const float a[3], float s)
{
    out[0] = a[0] * s;
    out[1] = a[1] * s;
    out[2] = a[2] * s;
}

/* The part of v across `up` (unit). */
static void v3_horizontal(float out[3], const float v[3], const float up[3])
{
    float d = v3_dot(v, up);
    out[0] = v[0] - up[0] * d;
    out[1] = v[1] - up[1] * d;
    out[2] = v[2] - up[2] * d;
}

/* Shortest rotation taking unit a onto unit b. */
static void quat_from_to(float out[4], const float a[3], const float b[3])
{
    float d = v3_dot(a, b);
    if (d < -0.999999f) {
        /* Opposite: half a turn about any axis across a. */
        float axis[3] = {0.0f, -a[2], a[1]};
        if (v3_len(axis) < 1e-3f) {
            axis[0] = a[2];
            axis[1] = 0.0f;
            axis[2] = -a[0];
        }
        float len = v3_len(axis);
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

static void quat_mul3(float out[4], const float a[4], const float b[4], const float c[4])
{
    float bc[4];
    skr_quat_mul(bc, b, c);
    skr_quat_mul(out, a, bc);
}

/* ---- poses ------------------------------------------------------------- */

typedef struct pose {
    float (*t)[3]; /* local */
    float (*r)[4];
    float (*s)[3];
    float (*gr)[4];  /* model-space rotation, scale left out */
    float (*gm)[16]; /* model-space matrix */
} pose;

static void pose_free(pose *p)
{
    free(p->t);
    free(p->r);
    free(p->s);
    free(p->gr);
    free(p->gm);
    *p = (pose){0};
}

/* On failure nothing stays allocated and *p is all NULL, so pose_free()
 * is optional after it. */
static int pose_alloc(pose *p, size_t n)
{
    memset(p, 0, sizeof(*p));
    size_t m = n ? n : 1;
    p->t = malloc(m * sizeof(*p->t));
    p->r = malloc(m * sizeof(*p->r));
    p->s = malloc(m * sizeof(*p->s));
    p->gr = malloc(m * sizeof(*p->gr));
    p->gm = malloc(m * sizeof(*p->gm));
    if (p->t && p->r && p->s && p->gr && p->gm) {
        return 0;
    }
    pose_free(p);
    return -1;
}

static int joint_parent(const skc_model *model, size_t j)
{
    int parent = model->joints[j].parent;
    /* The model promises parent < j; anything else is treated as a root
     * rather than followed into a cycle. */
    return parent >= 0 && (size_t)parent < j ? parent : -1;
}

/* Model-space transform of joint j from its local and its parent's global. */
static void pose_global(pose *p, const skc_model *model, size_t j)
{
    float local[16];
    skr_mat4_from_trs(local, p->t[j], p->r[j], p->s[j]);
    int parent = joint_parent(model, j);
    if (parent >= 0) {
        skr_mat4_mul(p->gm[j], p->gm[parent], local);
        skr_quat_mul(p->gr[j], p->gr[parent], p->r[j]);
        skr_quat_normalize(p->gr[j], p->gr[j]);
    } else {
        memcpy(p->gm[j], local, sizeof(local));
        memcpy(p->gr[j], p->r[j], sizeof(p->gr[j]));
    }
}

static void pose_bind(pose *p, const skc_model *model)
{
    for (size_t j = 0; j < model->joint_count; ++j) {
        memcpy(p->t[j], model->joints[j].translation, sizeof(p->t[j]));
        skr_quat_normalize(p->r[j], model->joints[j].rotation);
        memcpy(p->s[j], model->joints[j].scale, sizeof(p->s[j]));
        pose_global(p, model, j);
    }
}

/* chan[j]: index of anim's channel for joint j, or -1. */
static int *channel_table(const skc_anim *anim, size_t joint_count)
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

/* The local transform of joint j at time t: the channel's keys where it has
 * them, else bind. */
static void sample_local(const skc_model *model, const skc_anim *anim, const int *chan, size_t j,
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

static void pose_sample(pose *p, const skc_model *model, const skc_anim *anim, const int *chan,
                        double t)
{
    for (size_t j = 0; j < model->joint_count; ++j) {
        sample_local(model, anim, chan, j, t, p->t[j], p->r[j], p->s[j]);
        pose_global(p, model, j);
    }
}

static void mat_origin(float out[3], const float m[16])
{
    out[0] = m[12];
    out[1] = m[13];
    out[2] = m[14];
}

/* ---- result bookkeeping ------------------------------------------------- */

static void clip_info_free(skc_retarget_clip *c)
{
    free(c->name);
}

void skc_retarget_result_free(skc_retarget_result *result)
{
    if (!result) {
        return;
    }
    for (size_t i = 0; i < result->clip_count; ++i) {
        clip_info_free(&result->clips[i]);
    }
    free(result->clips);
    result->clips = NULL;
    result->clip_count = 0;
}

static void anim_free(skc_anim *anim)
{
    free(anim->name);
    for (size_t i = 0; i < anim->channel_count; ++i) {
        free(anim->channels[i].translation);
        free(anim->channels[i].rotation);
        free(anim->channels[i].scale);
    }
    free(anim->channels);
    memset(anim, 0, sizeof(*anim));
}

/* Move made[0..count) onto model->anims and infos onto result, or free all
 * of it when either allocation fails. */
static int commit(skc_model *model, skc_anim *made, size_t count, skc_retarget_result *result,
                  skc_retarget_clip *infos, const char *file, skc_logger *log)
{
    skc_anim *anims = realloc(model->anims, (model->anim_count + count) * sizeof(*anims));
    if (anims) {
        model->anims = anims;
    }
    skc_retarget_clip *clips = NULL;
    if (anims && result) {
        clips = realloc(result->clips, (result->clip_count + count) * sizeof(*clips));
        if (clips) {
            result->clips = clips;
        }
    }
    if (!anims || (result && !clips)) {
        for (size_t i = 0; i < count; ++i) {
            anim_free(&made[i]);
            clip_info_free(&infos[i]);
        }
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }
    memcpy(model->anims + model->anim_count, made, count * sizeof(*made));
    model->anim_count += count;
    if (result) {
        memcpy(result->clips + result->clip_count, infos, count * sizeof(*infos));
        result->clip_count += count;
    } else {
        for (size_t i = 0; i < count; ++i) {
            clip_info_free(&infos[i]);
        }
    }
    return 0;
}

/* ---- output times -------------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* Every source key time inside [start, end], plus both ends: the output
 * then has a key wherever the source has one, and the resampler sees the
 * source's own rate. */
static double *output_times(const skc_anim *anim, double start, double end, size_t *count)
{
    size_t cap = 2;
    for (size_t c = 0; c < anim->channel_count; ++c) {
        cap += anim->channels[c].translation_count + anim->channels[c].rotation_count +
               anim->channels[c].scale_count;
    }
    double *times = malloc(cap * sizeof(*times));
    if (!times) {
        return NULL;
    }
    size_t n = 0;
    times[n++] = start;
    times[n++] = end;
    for (size_t c = 0; c < anim->channel_count; ++c) {
        const skc_channel *ch = &anim->channels[c];
        for (size_t k = 0; k < ch->translation_count; ++k) {
            if (ch->translation[k].time > start && ch->translation[k].time < end) {
                times[n++] = ch->translation[k].time;
            }
        }
        for (size_t k = 0; k < ch->rotation_count; ++k) {
            if (ch->rotation[k].time > start && ch->rotation[k].time < end) {
                times[n++] = ch->rotation[k].time;
            }
        }
        for (size_t k = 0; k < ch->scale_count; ++k) {
            if (ch->scale[k].time > start && ch->scale[k].time < end) {
                times[n++] = ch->scale[k].time;
            }
        }
    }
    qsort(times, n, sizeof(*times), cmp_double);
    /* Merge times closer than a microsecond: float keys of one frame that
     * different channels rounded differently. */
    size_t kept = 0;
    for (size_t i = 0; i < n; ++i) {
        if (kept == 0 || times[i] - times[kept - 1] > 1e-6) {
            times[kept++] = times[i];
        }
    }
    if (kept >= 2 && times[kept - 1] < end) {
        times[kept - 1] = end;
    }
    *count = kept;
    return times;
}

/* ---- one clip ------------------------------------------------------------ */

typedef struct clip_job {
    const skc_model *target;
    const skc_model *source;
    const skc_map *map;
    const skc_map_clip *clip;
    const char *file;
    skc_logger *log;

    const skc_anim *src_anim;
    const skc_anim *base_anim;
    int *src_chan;
    int *base_chan;
    int *bone_of;      /* target joint -> map bone, or -1 */
    float (*align)[4]; /* per target joint */
    pose src_rest, tgt_rest, src, tgt;
    float c[4], c_inv[4];
    float up[3], up_src[3];
    double k;       /* height ratio for "scaled" */
    float ground_t; /* lowest target rest joint along up, root subtree */
    float ground_s; /* lowest source joint along up over the clip */
} clip_job;

static skc_map_translation bone_translation(const clip_job *job, int tj)
{
    const skc_map_bone *b = &job->map->bones[job->bone_of[tj]];
    if (b->translation != SKC_MAP_TRANSLATION_DEFAULT) {
        return b->translation;
    }
    if (tj == job->map->target_root_joint) {
        return SKC_MAP_TRANSLATION_SCALED;
    }
    return job->map->translation != SKC_MAP_TRANSLATION_DEFAULT ? job->map->translation
                                                                : SKC_MAP_TRANSLATION_NONE;
}

static skc_map_rest bone_rest(const clip_job *job, int tj)
{
    const skc_map_bone *b = &job->map->bones[job->bone_of[tj]];
    if (b->rest != SKC_MAP_REST_DEFAULT) {
        return b->rest;
    }
    return job->map->rest != SKC_MAP_REST_DEFAULT ? job->map->rest : SKC_MAP_REST_ALIGN;
}

static int in_subtree(const skc_model *model, int root, size_t j)
{
    for (int k = (int)j; k >= 0; k = joint_parent(model, (size_t)k)) {
        if (k == root) {
            return 1;
        }
    }
    return 0;
}

/* Lowest joint of root's subtree along up (in target orientation for the
 * source, through C). */
static float lowest(const skc_model *model, const pose *p, int root, const float c[4],
                    const float up[3])
{
    float low = INFINITY;
    for (size_t j = 0; j < model->joint_count; ++j) {
        if (root >= 0 && !in_subtree(model, root, j)) {
            continue;
        }
        float o[3], oc[3];
        mat_origin(o, p->gm[j]);
        skr_quat_rotate(oc, c, o);
        float h = v3_dot(oc, up);
        if (h < low) {
            low = h;
        }
    }
    return isfinite(low) ? low : 0.0f;
}

/* Nearest mapped ancestor of target joint j, or -1. */
static int mapped_ancestor(const clip_job *job, size_t j)
{
    for (int k = joint_parent(job->target, j); k >= 0; k = joint_parent(job->target, (size_t)k)) {
        if (job->bone_of[k] >= 0) {
            return k;
        }
    }
    return -1;
}

static void compute_alignment(clip_job *job)
{
    const skc_model *t = job->target;
    for (size_t j = 0; j < t->joint_count; ++j) {
        skr_quat_identity(job->align[j]);
        if (job->bone_of[j] < 0) {
            continue;
        }
        int up = mapped_ancestor(job, j);
        if (up >= 0) {
            memcpy(job->align[j], job->align[up], sizeof(job->align[j]));
        }
        if (bone_rest(job, (int)j) != SKC_MAP_REST_ALIGN) {
            if (bone_rest(job, (int)j) == SKC_MAP_REST_DELTA) {
                skr_quat_identity(job->align[j]);
            }
            continue;
        }
        /* A bone's direction is towards its one mapped child; bones with
         * none (hands, head) or several (hips, chest) have no single
         * direction and keep their mapped parent's alignment, so they stay
         * as they sit on it in the target's rest pose. */
        int child = -1, children = 0;
        for (size_t k = j + 1; k < t->joint_count; ++k) {
            if (job->bone_of[k] >= 0 && mapped_ancestor(job, k) == (int)j) {
                child = (int)k;
                children++;
            }
        }
        if (children != 1) {
            continue;
        }
        int sj = job->map->bones[job->bone_of[j]].source_joint;
        int sc = job->map->bones[job->bone_of[child]].source_joint;
        float pt[3], pc[3], dt[3], ps[3], psc[3], ds0[3], ds[3];
        mat_origin(pt, job->tgt_rest.gm[j]);
        mat_origin(pc, job->tgt_rest.gm[child]);
        v3_sub(dt, pc, pt);
        mat_origin(ps, job->src_rest.gm[sj]);
        mat_origin(psc, job->src_rest.gm[sc]);
        v3_sub(ds0, psc, ps);
        skr_quat_rotate(ds, job->c, ds0);
        float lt = v3_len(dt), ls = v3_len(ds);
        if (!(lt > 1e-7f) || !(ls > 1e-7f)) {
            continue;
        }
        v3_scale(dt, dt, 1.0f / lt);
        v3_scale(ds, ds, 1.0f / ls);
        quat_from_to(job->align[j], dt, ds);
    }
}

/* Which parts of each target joint the output anim carries. */
enum { EMIT_T = 1, EMIT_R = 2, EMIT_S = 4 };

static unsigned emit_mask(const clip_job *job, size_t j)
{
    unsigned mask = 0;
    const skc_channel *base = job->base_chan && job->base_chan[j] >= 0
                                  ? &job->base_anim->channels[job->base_chan[j]]
                                  : NULL;
    if (base) {
        mask |= base->translation_count ? EMIT_T : 0;
        mask |= base->rotation_count ? EMIT_R : 0;
        mask |= base->scale_count ? EMIT_S : 0;
    }
    if (job->bone_of[j] >= 0) {
        mask |= EMIT_R;
        if (bone_translation(job, (int)j) != SKC_MAP_TRANSLATION_NONE ||
            ((int)j == job->map->target_root_joint && job->clip->has_speed)) {
            mask |= EMIT_T;
        }
    }
    return mask;
}

/* local = inverse(parent global) * model-space point (or vector). */
static void to_local(const clip_job *job, size_t j, const float model[3], int is_point,
                     float out[3])
{
    int parent = joint_parent(job->target, j);
    if (parent < 0) {
        memcpy(out, model, sizeof(float) * 3);
        return;
    }
    float inv[16];
    skr_mat4_invert(inv, job->tgt.gm[parent]);
    if (is_point) {
        skr_mat4_transform_point(out, inv, model);
    } else {
        skr_mat4_transform_vector(out, inv, model);
    }
}

/* Source position of source joint sj in target orientation, source units. */
static void src_pos(const clip_job *job, int sj, float out[3])
{
    float o[3];
    mat_origin(o, job->src.gm[sj]);
    skr_quat_rotate(out, job->c, o);
}

typedef struct root_state {
    int have_first;
    float first_local[3]; /* for "first" */
    float first_src[3];   /* root source position at the first time */
    float first_model[3]; /* for speed */
} root_state;

static void root_translation(clip_job *job, size_t j, skc_map_translation mode, double tt,
                             root_state *rs, float out[3])
{
    int sj = job->map->bones[job->bone_of[j]].source_joint;
    float p[3], src[3];
    src_pos(job, sj, src);
    if (!rs->have_first) {
        memcpy(rs->first_src, src, sizeof(src));
    }
    switch (mode) {
    case SKC_MAP_TRANSLATION_ALL:
    case SKC_MAP_TRANSLATION_FIRST:
        v3_scale(p, src, (float)job->map->unit_scale);
        break;
    case SKC_MAP_TRANSLATION_SCALED: {
        /* Height above the ground the clip's feet reach, and travel from
         * where the clip starts, both scaled by k; the target starts at its
         * own rest position. */
        float rest[3], rest_h[3], d[3], d_h[3];
        mat_origin(rest, job->tgt_rest.gm[j]);
        v3_horizontal(rest_h, rest, job->up);
        v3_sub(d, src, rs->first_src);
        v3_horizontal(d_h, d, job->up);
        float h = job->ground_t + (float)job->k * (v3_dot(src, job->up) - job->ground_s);
        for (int a = 0; a < 3; ++a) {
            p[a] = rest_h[a] + (float)job->k * d_h[a] + job->up[a] * h;
        }
        break;
    }
    default: {
        /* "none": where the target's own translation puts it. */
        int parent = joint_parent(job->target, j);
        if (parent >= 0) {
            skr_mat4_transform_point(p, job->tgt.gm[parent], job->tgt.t[j]);
        } else {
            memcpy(p, job->tgt.t[j], sizeof(p));
        }
        break;
    }
    }
    if (!rs->have_first) {
        memcpy(rs->first_model, p, sizeof(p));
    }
    if (job->clip->has_speed) {
        /* Speed is for clips that walk in place: travel along direction
         * (across up) is added to whatever the mode gave. */
        float dir[3];
        v3_horizontal(dir, job->clip->direction, job->up);
        float len = v3_len(dir);
        if (len > 1e-6f) {
            v3_scale(dir, dir, 1.0f / len);
        } else {
            memcpy(dir, job->clip->direction, sizeof(dir));
        }
        for (int a = 0; a < 3; ++a) {
            p[a] += dir[a] * (float)(job->clip->speed * tt);
        }
    }
    to_local(job, j, p, 1, out);
    if (mode == SKC_MAP_TRANSLATION_FIRST) {
        if (!rs->have_first) {
            memcpy(rs->first_local, out, sizeof(rs->first_local));
        } else {
            memcpy(out, rs->first_local, sizeof(rs->first_local));
        }
        if (job->clip->has_speed) {
            /* Held, but still travelling. */
            float dir[3];
            v3_horizontal(dir, job->clip->direction, job->up);
            float len = v3_len(dir);
            if (len > 1e-6f) {
                v3_scale(dir, dir, 1.0f / len);
            }
            float held[3];
            int parent = joint_parent(job->target, j);
            if (parent >= 0) {
                skr_mat4_transform_point(held, job->tgt.gm[parent], rs->first_local);
            } else {
                memcpy(held, rs->first_local, sizeof(held));
            }
            for (int a = 0; a < 3; ++a) {
                held[a] += dir[a] * (float)(job->clip->speed * tt);
            }
            to_local(job, j, held, 1, out);
        }
    }
    rs->have_first = 1;
}

/* Build the target pose at source time t (output time tt). first_t holds
 * per-joint "first" translations: valid once *have_first is set. */
static void target_pose(clip_job *job, double t, double tt, float (*first_t)[3], int have_first,
                        root_state *rs)
{
    const skc_model *tg = job->target;
    (void)t;
    double tb = 0.0;
    if (job->base_anim) {
        /* The base loops on its own duration, or on [base_start, base_end). */
        const skc_map_clip *c = job->clip;
        double b0 = c->has_base_start ? c->base_start : 0.0;
        double b1 = c->has_base_end ? c->base_end : job->base_anim->duration;
        tb = b1 > b0 ? b0 + fmod(tt, b1 - b0) : b0;
    }
    for (size_t j = 0; j < tg->joint_count; ++j) {
        float *lt = job->tgt.t[j], *lr = job->tgt.r[j], *ls = job->tgt.s[j];
        sample_local(tg, job->base_anim, job->base_chan, j, tb, lt, lr, ls);
        int bi = job->bone_of[j];
        if (bi < 0) {
            pose_global(&job->tgt, tg, j);
            continue;
        }
        const skc_map_bone *b = &job->map->bones[bi];
        int sj = b->source_joint;
        int parent = joint_parent(tg, j);
        skc_map_rest rest = bone_rest(job, (int)j);

        if (rest == SKC_MAP_REST_COPY) {
            skr_quat_mul(lr, job->src.r[sj], b->offset);
        } else {
            float delta[4], rel[4], g[4], aligned[4], inv_rest[4];
            skr_quat_conjugate(inv_rest, job->src_rest.gr[sj]);
            skr_quat_mul(delta, job->src.gr[sj], inv_rest);
            quat_mul3(rel, job->c, delta, job->c_inv); /* the change, target axes */
            skr_quat_mul(aligned, job->align[j], job->tgt_rest.gr[j]);
            quat_mul3(g, rel, aligned, b->offset);
            if (parent >= 0) {
                float inv_parent[4];
                skr_quat_conjugate(inv_parent, job->tgt.gr[parent]);
                skr_quat_mul(lr, inv_parent, g);
            } else {
                memcpy(lr, g, sizeof(g));
            }
        }
        skr_quat_normalize(lr, lr);

        skc_map_translation mode = bone_translation(job, (int)j);
        if ((int)j == job->map->target_root_joint) {
            /* The local rotation is set; the parent's global is what
             * root_translation converts through. */
            root_translation(job, j, mode, tt, rs, lt);
        } else if (mode == SKC_MAP_TRANSLATION_FIRST && have_first) {
            memcpy(lt, first_t[j], sizeof(first_t[j]));
        } else if (mode != SKC_MAP_TRANSLATION_NONE) {
            /* The source's offset from the bone the target parent maps to
             * (or the source parent), in model space, into the target
             * parent's frame. */
            int ref = parent >= 0 && job->bone_of[parent] >= 0
                          ? job->map->bones[job->bone_of[parent]].source_joint
                          : joint_parent(job->source, (size_t)sj);
            float ps[3], pr[3] = {0.0f, 0.0f, 0.0f}, d[3];
            src_pos(job, sj, ps);
            if (ref >= 0) {
                src_pos(job, ref, pr);
            }
            v3_sub(d, ps, pr);
            float factor =
                mode == SKC_MAP_TRANSLATION_SCALED ? (float)job->k : (float)job->map->unit_scale;
            v3_scale(d, d, factor);
            to_local(job, j, d, 0, lt);
            if (mode == SKC_MAP_TRANSLATION_FIRST) {
                memcpy(first_t[j], lt, sizeof(first_t[j]));
            }
        }
        pose_global(&job->tgt, tg, j);
    }
}

static int retarget_clip(clip_job *job, skc_anim *out, skc_retarget_clip *info)
{
    const skc_model *tg = job->target;
    const skc_map_clip *clip = job->clip;
    const skc_anim *sa = job->src_anim;
    double start = clip->has_start ? clip->start : 0.0;
    double end = clip->has_end ? clip->end : sa->duration;
    if (end < start) {
        end = start;
    }
    size_t n = 0;
    double *times = output_times(sa, start, end, &n);
    size_t nt = tg->joint_count;
    float(*first_t)[3] = malloc((nt ? nt : 1) * sizeof(*first_t));
    unsigned *mask = malloc((nt ? nt : 1) * sizeof(*mask));
    int rc = -1;
    memset(out, 0, sizeof(*out));
    memset(info, 0, sizeof(*info));
    if (!times || !first_t || !mask) {
        skc_log(job->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, job->file, "out of memory");
        goto done;
    }
    if (n > SKP_MAX_FRAMES) {
        skc_log(job->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_FRAMES, job->file,
                "clip \"%s\": %zu key times, more than %u", clip->name, n, SKP_MAX_FRAMES);
        goto done;
    }

    /* The clip's ground: the lowest the source's feet get over its frames. */
    job->ground_s = INFINITY;
    for (size_t i = 0; i < n; ++i) {
        pose_sample(&job->src, job->source, sa, job->src_chan, times[i]);
        float low = lowest(job->source, &job->src, job->map->source_root_joint, job->c, job->up);
        if (low < job->ground_s) {
            job->ground_s = low;
        }
    }

    size_t channel_count = 0;
    for (size_t j = 0; j < nt; ++j) {
        mask[j] = emit_mask(job, j);
        channel_count += mask[j] ? 1 : 0;
    }
    out->name = skc_strdup(clip->name);
    out->duration = end - start;
    out->source_ticks_per_second = sa->source_ticks_per_second;
    out->ticks_per_second = sa->ticks_per_second;
    out->channels = calloc(channel_count ? channel_count : 1, sizeof(*out->channels));
    if (!out->name || !out->channels) {
        skc_log(job->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, job->file, "out of memory");
        goto done;
    }
    for (size_t j = 0; j < nt; ++j) {
        if (!mask[j]) {
            continue;
        }
        skc_channel *ch = &out->channels[out->channel_count++];
        ch->joint = (uint32_t)j;
        if (mask[j] & EMIT_T) {
            ch->translation = malloc(n * sizeof(*ch->translation));
            ch->translation_count = n;
        }
        if (mask[j] & EMIT_R) {
            ch->rotation = malloc(n * sizeof(*ch->rotation));
            ch->rotation_count = n;
        }
        if (mask[j] & EMIT_S) {
            ch->scale = malloc(n * sizeof(*ch->scale));
            ch->scale_count = n;
        }
        if ((ch->translation_count && !ch->translation) || (ch->rotation_count && !ch->rotation) ||
            (ch->scale_count && !ch->scale)) {
            skc_log(job->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, job->file, "out of memory");
            goto done;
        }
    }

    root_state rs;
    memset(&rs, 0, sizeof(rs));
    for (size_t i = 0; i < n; ++i) {
        double tt = times[i] - start;
        pose_sample(&job->src, job->source, sa, job->src_chan, times[i]);
        target_pose(job, times[i], tt, first_t, i > 0, &rs);
        for (size_t c = 0; c < out->channel_count; ++c) {
            skc_channel *ch = &out->channels[c];
            uint32_t j = ch->joint;
            if (ch->translation_count) {
                ch->translation[i].time = tt;
                memcpy(ch->translation[i].value, job->tgt.t[j], sizeof(float) * 3);
            }
            if (ch->rotation_count) {
                float q[4];
                memcpy(q, job->tgt.r[j], sizeof(q));
                /* Keep neighbouring keys in one hemisphere. */
                if (i > 0 && skr_quat_dot(q, ch->rotation[i - 1].value) < 0.0f) {
                    for (int a = 0; a < 4; ++a) {
                        q[a] = -q[a];
                    }
                }
                ch->rotation[i].time = tt;
                memcpy(ch->rotation[i].value, q, sizeof(q));
            }
            if (ch->scale_count) {
                ch->scale[i].time = tt;
                memcpy(ch->scale[i].value, job->tgt.s[j], sizeof(float) * 3);
            }
        }
    }

    info->name = skc_strdup(clip->name);
    if (!info->name) {
        skc_log(job->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, job->file, "out of memory");
        goto done;
    }
    info->loop = clip->loop ? 1 : 0;
    info->root_joint =
        job->map->target_root_joint >= 0 ? (uint32_t)job->map->target_root_joint : SKP_NONE;
    if (info->root_joint != SKP_NONE && !(mask[info->root_joint] & EMIT_T)) {
        info->root_joint = SKP_NONE; /* nothing travels */
    }
    info->has_speed = clip->has_speed;
    info->speed = (float)clip->speed;
    memcpy(info->direction, clip->direction, sizeof(info->direction));
    rc = 0;

done:
    if (rc != 0) {
        anim_free(out);
        clip_info_free(info);
        memset(info, 0, sizeof(*info));
    }
    free(times);
    free(first_t);
    free(mask);
    return rc;
}

static int add_speed_meta(skc_model *target, const skc_retarget_clip *info)
{
    char key[512], value[96];
    snprintf(key, sizeof(key), "clip.%s.speed", info->name);
    snprintf(value, sizeof(value), "%.9g", (double)info->speed);
    if (skc_model_add_meta(target, key, value) != 0) {
        return -1;
    }
    snprintf(key, sizeof(key), "clip.%s.direction", info->name);
    snprintf(value, sizeof(value), "%.9g %.9g %.9g", (double)info->direction[0],
             (double)info->direction[1], (double)info->direction[2]);
    return skc_model_add_meta(target, key, value);
}

static int retarget_auto_speed(skc_model *target, const skc_map *map, const skc_map_clip *clip,
                               skc_anim *made, skc_retarget_clip *info, const char *file,
                               skc_logger *log);

int skc_retarget(skc_model *target, const skc_model *source, const skc_map *map,
                 const char *source_file, skc_retarget_result *result, skc_logger *log)
{
    const char *file = source_file ? source_file : "";
    if (!target || !source || !map) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, file, "skc_retarget: missing argument");
        return -1;
    }
    for (size_t i = 0; i < map->bone_count; ++i) {
        if (map->bones[i].target_joint < 0 ||
            (size_t)map->bones[i].target_joint >= target->joint_count ||
            map->bones[i].source_joint < 0 ||
            (size_t)map->bones[i].source_joint >= source->joint_count) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, map->path,
                    "skc_retarget: the map was not validated against these models");
            return -1;
        }
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        if (map->clips[i].source_anim < 0 ||
            (size_t)map->clips[i].source_anim >= source->anim_count ||
            map->clips[i].base_anim >= (int)target->anim_count || !map->clips[i].name) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, map->path,
                    "skc_retarget: the map was not validated against these models");
            return -1;
        }
    }

    if (map->clip_count == 0) {
        return 0;
    }

    clip_job job;
    memset(&job, 0, sizeof(job));
    job.target = target;
    job.source = source;
    job.map = map;
    job.file = file;
    job.log = log;
    size_t nt = target->joint_count, ns = source->joint_count;
    skc_anim *made = calloc(map->clip_count ? map->clip_count : 1, sizeof(*made));
    skc_retarget_clip *infos = calloc(map->clip_count ? map->clip_count : 1, sizeof(*infos));
    job.bone_of = malloc((nt ? nt : 1) * sizeof(*job.bone_of));
    job.align = malloc((nt ? nt : 1) * sizeof(*job.align));
    int rc = -1;
    size_t done_count = 0;
    if (!made || !infos || !job.bone_of || !job.align || pose_alloc(&job.src_rest, ns) ||
        pose_alloc(&job.src, ns) || pose_alloc(&job.tgt_rest, nt) || pose_alloc(&job.tgt, nt)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        goto done;
    }
    for (size_t j = 0; j < nt; ++j) {
        job.bone_of[j] = -1;
    }
    for (size_t i = 0; i < map->bone_count; ++i) {
        job.bone_of[map->bones[i].target_joint] = (int)i;
    }
    memcpy(job.c, map->source_rotation, sizeof(job.c));
    skr_quat_normalize(job.c, job.c);
    skr_quat_conjugate(job.c_inv, job.c);
    memcpy(job.up, map->up, sizeof(job.up));
    pose_bind(&job.src_rest, source);
    pose_bind(&job.tgt_rest, target);
    compute_alignment(&job);

    /* Height ratio: root height above the lowest joint of its subtree, each
     * skeleton in its rest pose (so cm against m comes out as 0.01 times
     * the proportions). */
    job.k = map->unit_scale;
    if (map->has_height_ratio) {
        job.k = map->height_ratio;
    } else if (map->target_root_joint >= 0 && map->source_root_joint >= 0) {
        float pt[3], ps[3], ps0[3];
        mat_origin(pt, job.tgt_rest.gm[map->target_root_joint]);
        mat_origin(ps0, job.src_rest.gm[map->source_root_joint]);
        skr_quat_rotate(ps, job.c, ps0);
        const float ident[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        float ht = v3_dot(pt, job.up) -
                   lowest(target, &job.tgt_rest, map->target_root_joint, ident, job.up);
        float hs = v3_dot(ps, job.up) -
                   lowest(source, &job.src_rest, map->source_root_joint, job.c, job.up);
        if (ht > 1e-6f && hs > 1e-6f) {
            job.k = (double)ht / (double)hs;
        } else {
            skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_MAP_BAD_VALUE, map->path,
                    "height_ratio: the roots do not stand above their joints along "
                    "\"up\"; using unit_scale (%g); set \"height_ratio\" or \"up\"",
                    map->unit_scale);
        }
    }
    if (map->target_root_joint >= 0) {
        const float ident[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        job.ground_t = lowest(target, &job.tgt_rest, map->target_root_joint, ident, job.up);
    }

    for (size_t i = 0; i < map->clip_count; ++i) {
        const skc_map_clip *clip = &map->clips[i];
        job.clip = clip;
        job.src_anim = &source->anims[clip->source_anim];
        job.base_anim = clip->base_anim >= 0 ? &target->anims[clip->base_anim] : NULL;
        free(job.src_chan);
        free(job.base_chan);
        job.src_chan = channel_table(job.src_anim, ns);
        job.base_chan = job.base_anim ? channel_table(job.base_anim, nt) : NULL;
        if (!job.src_chan || (job.base_anim && !job.base_chan)) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
        if (retarget_clip(&job, &made[i], &infos[i]) != 0) {
            goto done;
        }
        if (clip->speed_auto &&
            retarget_auto_speed(target, map, clip, &made[i], &infos[i], file, log) != 0) {
            anim_free(&made[i]);
            clip_info_free(&infos[i]);
            goto done;
        }
        done_count = i + 1;
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        if (infos[i].has_speed && add_speed_meta(target, &infos[i]) != 0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
    }
    rc = commit(target, made, map->clip_count, result, infos, file, log);
    done_count = 0; /* commit owns or freed them */

done:
    for (size_t i = 0; i < done_count; ++i) {
        anim_free(&made[i]);
        clip_info_free(&infos[i]);
    }
    free(made);
    free(infos);
    free(job.bone_of);
    free(job.align);
    free(job.src_chan);
    free(job.base_chan);
    pose_free(&job.src_rest);
    pose_free(&job.src);
    pose_free(&job.tgt_rest);
    pose_free(&job.tgt);
    return rc;
}

/* ---- by name -------------------------------------------------------------- */

static int copy_keys(void **dst, const void *src, size_t count, size_t size)
{
    *dst = NULL;
    if (!count) {
        return 0;
    }
    *dst = malloc(count * size);
    if (!*dst) {
        return -1;
    }
    memcpy(*dst, src, count * size);
    return 0;
}

static int name_taken(const skc_model *model, const skc_anim *made, size_t made_count,
                      const char *name)
{
    for (size_t i = 0; i < model->anim_count; ++i) {
        if (model->anims[i].name && strcmp(model->anims[i].name, name) == 0) {
            return 1;
        }
    }
    for (size_t i = 0; i < made_count; ++i) {
        if (made[i].name && strcmp(made[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The source anim's name if free, else the motion file's base name, else
 * that with _2, _3, ... (FBX files often all call their take "Take 001"). */
static char *unique_name(const skc_model *target, const skc_anim *made, size_t made_count,
                         const char *wanted, const char *file, size_t index)
{
    char buf[256];
    if (wanted && wanted[0] && !name_taken(target, made, made_count, wanted)) {
        return skc_strdup(wanted);
    }
    const char *base = file ? file : "";
    for (const char *s = base; *s; ++s) {
        if (*s == '/' || *s == '\\') {
            base = s + 1;
        }
    }
    size_t len = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base) {
        len = (size_t)(dot - base);
    }
    if (len == 0 || len > 200) {
        snprintf(buf, sizeof(buf), "anim%zu", index);
    } else {
        snprintf(buf, sizeof(buf), "%.*s", (int)len, base);
    }
    char stem[256];
    memcpy(stem, buf, sizeof(stem));
    for (int n = 2; name_taken(target, made, made_count, buf) && n < 100000; ++n) {
        snprintf(buf, sizeof(buf), "%.200s_%d", stem, n);
    }
    return skc_strdup(buf);
}

static int joint_depth(const skc_model *model, size_t j)
{
    int depth = 0;
    for (int k = joint_parent(model, j); k >= 0; k = joint_parent(model, (size_t)k)) {
        depth++;
    }
    return depth;
}

int skc_retarget_by_name(skc_model *target, const skc_model *source, const char *source_file,
                         skc_retarget_result *result, skc_logger *log)
{
    const char *file = source_file ? source_file : "";
    if (!target || !source) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, file,
                "skc_retarget_by_name: missing argument");
        return -1;
    }
    if (source->anim_count == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_UNKNOWN_CLIP, file,
                "the motion file has no animation");
        return -1;
    }
    size_t count = source->anim_count;
    skc_anim *made = calloc(count, sizeof(*made));
    skc_retarget_clip *infos = calloc(count, sizeof(*infos));
    size_t built = 0;
    size_t matched_total = 0;
    int rc = -1;
    if (!made || !infos) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        goto done;
    }
    for (size_t a = 0; a < count; ++a) {
        const skc_anim *sa = &source->anims[a];
        skc_anim *out = &made[a];
        built = a + 1;
        out->name = unique_name(target, made, a, sa->name, file, a);
        out->duration = sa->duration;
        out->source_ticks_per_second = sa->source_ticks_per_second;
        out->ticks_per_second = sa->ticks_per_second;
        out->channels = calloc(sa->channel_count ? sa->channel_count : 1, sizeof(*out->channels));
        if (!out->name || !out->channels) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
        if (sa->name && strcmp(out->name, sa->name) != 0) {
            skc_log(log, SKC_LEVEL_INFO, SKC_MSG_DUPLICATE_CLIP, file,
                    "anim \"%s\" is named \"%s\": the model already has a clip \"%s\"", sa->name,
                    out->name, sa->name);
        }
        int root = -1, root_depth = 0;
        for (size_t c = 0; c < sa->channel_count; ++c) {
            const skc_channel *sc = &sa->channels[c];
            const char *jname = sc->joint < source->joint_count && source->joints[sc->joint].name
                                    ? source->joints[sc->joint].name
                                    : "";
            int tj = skc_model_find_joint(target, jname);
            if (tj < 0) {
                skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_ANIM_UNMATCHED_CHANNEL, file,
                        "anim \"%s\": channel \"%s\" matches no joint of the model; "
                        "its motion is dropped",
                        sa->name ? sa->name : "", jname);
                continue;
            }
            int dup = 0;
            for (size_t k = 0; k < out->channel_count; ++k) {
                dup |= out->channels[k].joint == (uint32_t)tj;
            }
            if (dup) {
                skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_ANIM_UNMATCHED_CHANNEL, file,
                        "anim \"%s\": a second channel for \"%s\" is ignored",
                        sa->name ? sa->name : "", jname);
                continue;
            }
            skc_channel *ch = &out->channels[out->channel_count++];
            ch->joint = (uint32_t)tj;
            if (copy_keys((void **)&ch->translation, sc->translation, sc->translation_count,
                          sizeof(*sc->translation)) ||
                copy_keys((void **)&ch->rotation, sc->rotation, sc->rotation_count,
                          sizeof(*sc->rotation)) ||
                copy_keys((void **)&ch->scale, sc->scale, sc->scale_count, sizeof(*sc->scale))) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
                goto done;
            }
            ch->translation_count = sc->translation_count;
            ch->rotation_count = sc->rotation_count;
            ch->scale_count = sc->scale_count;
            if (sc->translation_count) {
                int depth = joint_depth(target, (size_t)tj);
                if (root < 0 || depth < root_depth) {
                    root = tj;
                    root_depth = depth;
                }
            }
        }
        matched_total += out->channel_count;
        infos[a].name = skc_strdup(out->name);
        infos[a].loop = -1;
        infos[a].root_joint = root >= 0 ? (uint32_t)root : SKP_NONE;
        infos[a].direction[2] = 1.0f;
        if (!infos[a].name) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
    }
    if (matched_total == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_NO_MATCH, file,
                "no channel of the motion file names a joint of the model; "
                "give a retarget map (--map)");
        goto done;
    }
    rc = commit(target, made, count, result, infos, file, log);
    built = 0;

done:
    for (size_t i = 0; i < built; ++i) {
        anim_free(&made[i]);
        clip_info_free(&infos[i]);
    }
    free(made);
    free(infos);
    return rc;
}

int skc_retarget_apply(skc_model *model, const skc_retarget_result *result, const char *file,
                       skc_logger *log)
{
    if (!model || !result) {
        return 0;
    }
    int rc = 0;
    for (size_t i = 0; i < result->clip_count; ++i) {
        const skc_retarget_clip *info = &result->clips[i];
        skc_clip *clip = NULL;
        for (size_t c = 0; c < model->clip_count; ++c) {
            if (model->clips[c].name && info->name &&
                strcmp(model->clips[c].name, info->name) == 0) {
                clip = &model->clips[c];
            }
        }
        if (!clip) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_CLIP_NOT_FOUND, file,
                    "retargeted clip \"%s\" was not resampled", info->name ? info->name : "");
            rc = -1;
            continue;
        }
        if (info->loop == 1) {
            clip->flags |= SKP_CLIP_LOOP;
        } else if (info->loop == 0) {
            clip->flags &= ~(uint32_t)SKP_CLIP_LOOP;
        }
        if (info->root_joint != SKP_NONE) {
            clip->root_joint = info->root_joint;
        }
    }
    return rc;
}

/* ---- speed from the feet --------------------------------------------------- */

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

#define FOOT_SAMPLE_RATE 60.0       /* samples per second of the measurement */
#define FOOT_CONTACT_FRACTION 0.03f /* of the skeleton's height: "on the floor" */

/* The velocity (across up) at which the body must travel for anim's feet to
 * stand still while they are on the floor. In an in-place walk a foot on
 * the floor slides backwards at exactly the speed the body should move
 * forwards, so: sample the clip at FOOT_SAMPLE_RATE; in each interval take
 * the lowest foot; if it stays within FOOT_CONTACT_FRACTION of the
 * skeleton's rest height above the lowest any foot reaches, its backward
 * horizontal velocity is one measurement; the result is the median of each
 * component (robust to heel strike, toe-off and flight). *used receives how
 * many intervals counted; with none the velocity is 0. Returns 0 or -1 for
 * memory. */
static int measure_foot_velocity(const skc_model *model, const skc_anim *anim, const int *feet,
                                 size_t foot_count, const float up[3], float out[3], size_t *used)
{
    memset(out, 0, sizeof(float) * 3);
    *used = 0;
    if (!(anim->duration > 0.0) || foot_count == 0) {
        return 0;
    }
    size_t n = (size_t)ceil(anim->duration * FOOT_SAMPLE_RATE) + 1;
    if (n > 100000) {
        n = 100000;
    }
    float(*pos)[3] = malloc(n * foot_count * sizeof(*pos));
    float *vel = malloc(3 * (n ? n : 1) * sizeof(*vel));
    int *chan = channel_table(anim, model->joint_count);
    pose p;
    int have_pose = pose_alloc(&p, model->joint_count) == 0;
    if (!pos || !vel || !chan || !have_pose) {
        free(pos);
        free(vel);
        free(chan);
        if (have_pose) {
            pose_free(&p);
        }
        return -1;
    }
    /* The skeleton's rest height along up sets the contact tolerance. */
    pose_bind(&p, model);
    float lo = 0.0f, hi = 0.0f;
    for (size_t j = 0; j < model->joint_count; ++j) {
        float o[3];
        mat_origin(o, p.gm[j]);
        float h = v3_dot(o, up);
        lo = j == 0 || h < lo ? h : lo;
        hi = j == 0 || h > hi ? h : hi;
    }
    float ground = 0.0f;
    for (size_t i = 0; i < n; ++i) {
        double t = anim->duration * (double)i / (double)(n - 1);
        pose_sample(&p, model, anim, chan, t);
        for (size_t f = 0; f < foot_count; ++f) {
            mat_origin(pos[i * foot_count + f], p.gm[feet[f]]);
            float h = v3_dot(pos[i * foot_count + f], up);
            ground = (i == 0 && f == 0) || h < ground ? h : ground;
        }
    }
    const float limit = ground + FOOT_CONTACT_FRACTION * (hi - lo);
    const double dt = anim->duration / (double)(n - 1);
    size_t m = 0;
    for (size_t i = 0; i + 1 < n; ++i) {
        size_t best = 0;
        float best_h = 0.0f;
        for (size_t f = 0; f < foot_count; ++f) {
            float h =
                v3_dot(pos[i * foot_count + f], up) + v3_dot(pos[(i + 1) * foot_count + f], up);
            if (f == 0 || h < best_h) {
                best = f;
                best_h = h;
            }
        }
        const float *a = pos[i * foot_count + best], *b = pos[(i + 1) * foot_count + best];
        if (v3_dot(a, up) > limit || v3_dot(b, up) > limit) {
            continue;
        }
        float d[3], dh[3];
        v3_sub(d, a, b); /* backwards: the body's way */
        v3_horizontal(dh, d, up);
        for (int k = 0; k < 3; ++k) {
            vel[k * n + m] = dh[k] / (float)dt;
        }
        m++;
    }
    for (int k = 0; k < 3 && m; ++k) {
        qsort(vel + k * n, m, sizeof(float), cmp_float);
        out[k] = m % 2 ? vel[k * n + m / 2] : 0.5f * (vel[k * n + m / 2 - 1] + vel[k * n + m / 2]);
    }
    *used = m;
    free(pos);
    free(vel);
    free(chan);
    pose_free(&p);
    return 0;
}

/* Turn a measured velocity into a clip's speed and direction: along the
 * map's direction when one is given (never backwards), else the velocity's
 * own. */
static void auto_speed(const skc_map_clip *clip, const float vel[3], const float up[3],
                       skc_retarget_clip *info)
{
    info->has_speed = 1;
    if (clip->has_direction) {
        float dir[3];
        v3_horizontal(dir, clip->direction, up);
        float len = v3_len(dir);
        if (len > 1e-6f) {
            v3_scale(dir, dir, 1.0f / len);
        }
        float along = v3_dot(vel, dir);
        info->speed = along > 0.0f ? along : 0.0f;
        memcpy(info->direction, dir, sizeof(dir));
        return;
    }
    float len = v3_len(vel);
    /* Below a thousandth of a unit per second is noise, not a walk. */
    if (len > 1e-3f) {
        info->speed = len;
        v3_scale(info->direction, vel, 1.0f / len);
    } else {
        info->speed = 0.0f;
        info->direction[0] = 0.0f;
        info->direction[1] = 0.0f;
        info->direction[2] = 1.0f;
    }
}

static int own_add_travel(const skc_model *model, skc_anim *anim, size_t j, const float dir[3],
                          double speed);

/* "speed": "auto" on a retargeted clip: measure the made anim on the target
 * and add the travel to it. */
static int retarget_auto_speed(skc_model *target, const skc_map *map, const skc_map_clip *clip,
                               skc_anim *made, skc_retarget_clip *info, const char *file,
                               skc_logger *log)
{
    float vel[3];
    size_t used = 0;
    int root = map->target_root_joint;
    if (root < 0) {
        return 0;
    }
    if (measure_foot_velocity(target, made, map->foot_joints, map->foot_count, map->up, vel,
                              &used) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }
    auto_speed(clip, vel, map->up, info);
    if (own_add_travel(target, made, (size_t)root, info->direction, info->speed) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }
    info->root_joint = (uint32_t)root;
    skc_log(log, SKC_LEVEL_INFO, SKC_MSG_MAP_SPEED_MEASURED, map->path,
            "clip \"%s\": speed %.4g units/s towards %.3f %.3f %.3f, measured from %zu "
            "samples with a foot on the floor",
            clip->name, (double)info->speed, (double)info->direction[0], (double)info->direction[1],
            (double)info->direction[2], used);
    return 0;
}

/* ---- the model's own clips ----------------------------------------------- */

/* The joint skc_resample makes the model's root-motion joint (see
 * tools/skelconv/README.md): the topmost joint (least deep, then lowest
 * index) whose translation keys move in any anim; failing that the topmost
 * with translation keys, then the topmost animated joint, then joint 0. */
static int own_default_root(const skc_model *model)
{
    int best[3] = {-1, -1, -1};
    int depth[3] = {0, 0, 0};
    for (size_t a = 0; a < model->anim_count; ++a) {
        const skc_anim *anim = &model->anims[a];
        for (size_t c = 0; c < anim->channel_count; ++c) {
            const skc_channel *ch = &anim->channels[c];
            if (ch->joint >= model->joint_count) {
                continue;
            }
            int moves = 0;
            for (size_t k = 1; k < ch->translation_count; ++k) {
                for (int i = 0; i < 3; ++i) {
                    moves |= ch->translation[k].value[i] != ch->translation[0].value[i];
                }
            }
            int level = moves ? 0 : ch->translation_count ? 1 : 2;
            int d = joint_depth(model, ch->joint);
            for (int l = level; l < 3; ++l) {
                if (best[l] < 0 || d < depth[l] || (d == depth[l] && (int)ch->joint < best[l])) {
                    best[l] = (int)ch->joint;
                    depth[l] = d;
                }
            }
        }
    }
    for (int l = 0; l < 3; ++l) {
        if (best[l] >= 0) {
            return best[l];
        }
    }
    return model->joint_count ? 0 : -1;
}

/* Add speed * t * dir (model space) to joint j's translation keys, turned
 * into the parent's frame at each key's time. Keys at 0 and at the end are
 * added so the travel spans the whole clip; between keys it is linear, as
 * the resampler interpolates. */
static int own_add_travel(const skc_model *model, skc_anim *anim, size_t j, const float dir[3],
                          double speed)
{
    int *chan = channel_table(anim, model->joint_count);
    if (!chan) {
        return -1;
    }
    if (chan[j] < 0) {
        skc_channel *grown = realloc(anim->channels, (anim->channel_count + 1) * sizeof(*grown));
        if (!grown) {
            free(chan);
            return -1;
        }
        anim->channels = grown;
        memset(&grown[anim->channel_count], 0, sizeof(*grown));
        grown[anim->channel_count].joint = (uint32_t)j;
        chan[j] = (int)anim->channel_count++;
    }
    skc_channel *ch = &anim->channels[chan[j]];
    const size_t n = ch->translation_count;
    const double end = anim->duration > 0.0 ? anim->duration : 0.0;
    skc_key3 *keys = malloc((n + 2) * sizeof(*keys));
    pose p;
    if (!keys || pose_alloc(&p, model->joint_count) != 0) {
        free(keys);
        free(chan);
        return -1;
    }
    size_t m = 0;
    keys[m++].time = 0.0;
    for (size_t k = 0; k < n; ++k) {
        if (ch->translation[k].time > 0.0 && ch->translation[k].time < end) {
            keys[m++].time = ch->translation[k].time;
        }
    }
    if (end > 0.0) {
        keys[m++].time = end;
    }
    const int parent = joint_parent(model, j);
    for (size_t k = 0; k < m; ++k) {
        const double t = keys[k].time;
        pose_sample(&p, model, anim, chan, t);
        float travel[3], local[3];
        for (int a = 0; a < 3; ++a) {
            travel[a] = dir[a] * (float)(speed * t);
        }
        if (parent >= 0) {
            float inv[16];
            skr_mat4_invert(inv, p.gm[parent]);
            skr_mat4_transform_vector(local, inv, travel);
        } else {
            memcpy(local, travel, sizeof(local));
        }
        for (int a = 0; a < 3; ++a) {
            keys[k].value[a] = p.t[j][a] + local[a];
        }
    }
    free(ch->translation);
    ch->translation = keys;
    ch->translation_count = m;
    pose_free(&p);
    free(chan);
    return 0;
}

int skc_retarget_own(skc_model *model, const skc_map *map, const char *file,
                     skc_retarget_result *result, skc_logger *log)
{
    const char *where = map && map->path ? map->path : file ? file : "";
    if (!model || !map) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, where, "skc_retarget_own: missing argument");
        return -1;
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        if (map->clips[i].source_anim < 0 ||
            (size_t)map->clips[i].source_anim >= model->anim_count || !map->clips[i].name) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, where,
                    "skc_retarget_own: the map was not validated against this model");
            return -1;
        }
    }
    const size_t count = map->clip_count;
    const int root = map->target_root_joint >= 0 ? map->target_root_joint : own_default_root(model);
    skc_retarget_clip *infos = calloc(count ? count : 1, sizeof(*infos));
    char **names = calloc(count ? count : 1, sizeof(*names));
    int rc = -1;
    if (!infos || !names) {
        goto oom;
    }
    /* Everything that can fail for memory first, so that the model is
     * changed only once nothing else can go wrong... */
    for (size_t i = 0; i < count; ++i) {
        const skc_map_clip *c = &map->clips[i];
        infos[i].name = skc_strdup(c->name);
        names[i] = skc_strdup(c->name);
        if (!infos[i].name || !names[i]) {
            goto oom;
        }
        infos[i].loop = c->loop ? 1 : 0;
        infos[i].root_joint = SKP_NONE;
        infos[i].direction[2] = 1.0f;
        if (c->speed_auto && root >= 0) {
            float vel[3];
            size_t used = 0;
            const skc_anim *anim = &model->anims[c->source_anim];
            if (measure_foot_velocity(model, anim, map->foot_joints, map->foot_count, map->up, vel,
                                      &used) != 0) {
                goto oom;
            }
            auto_speed(c, vel, map->up, &infos[i]);
            infos[i].root_joint = (uint32_t)root;
            skc_log(log, SKC_LEVEL_INFO, SKC_MSG_MAP_SPEED_MEASURED, where,
                    "clip \"%s\": speed %.4g units/s towards %.3f %.3f %.3f, measured from "
                    "%zu samples with a foot on the floor",
                    c->name, (double)infos[i].speed, (double)infos[i].direction[0],
                    (double)infos[i].direction[1], (double)infos[i].direction[2], used);
        } else if (c->has_speed && root >= 0) {
            float dir[3];
            v3_horizontal(dir, c->direction, map->up);
            float len = v3_len(dir);
            if (!(len > 1e-6f)) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_BAD_VALUE, where,
                        "clips[%zu].direction: points along \"up\"; travel must be across it", i);
                goto done;
            }
            v3_scale(infos[i].direction, dir, 1.0f / len);
            infos[i].has_speed = 1;
            infos[i].speed = (float)c->speed;
            infos[i].root_joint = (uint32_t)root;
        }
    }
    skc_retarget_clip *grown = NULL;
    if (result) {
        grown = realloc(result->clips, (result->clip_count + count) * sizeof(*grown));
        if (!grown) {
            goto oom;
        }
        result->clips = grown;
    }
    /* ...except the travel, which would be hard to take back: a failure
     * there leaves a model the caller must discard anyway. */
    for (size_t i = 0; i < count; ++i) {
        skc_anim *anim = &model->anims[map->clips[i].source_anim];
        if (infos[i].has_speed &&
            own_add_travel(model, anim, (size_t)root, infos[i].direction, infos[i].speed) != 0) {
            goto oom;
        }
        if (infos[i].has_speed && add_speed_meta(model, &infos[i]) != 0) {
            goto oom;
        }
    }
    for (size_t i = 0; i < count; ++i) {
        skc_anim *anim = &model->anims[map->clips[i].source_anim];
        free(anim->name);
        anim->name = names[i];
        names[i] = NULL;
    }
    if (result) {
        memcpy(result->clips + result->clip_count, infos, count * sizeof(*infos));
        result->clip_count += count;
        memset(infos, 0, count * sizeof(*infos));
    }
    rc = 0;
    goto done;

oom:
    skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
done:
    for (size_t i = 0; infos && names && i < count; ++i) {
        clip_info_free(&infos[i]);
        free(names[i]);
    }
    free(infos);
    free(names);
    return rc;
}
