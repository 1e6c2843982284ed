/*
 * skc_retarget.c - applying a retarget map: motion from another skeleton
 * onto the character (skc_retarget in skc_retarget.h).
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

#include "skc_pose.h"
#include "skc_retarget_internal.h"
#include "skc_travel.h"
#include "skelpack.h"
#include "skr_math.h"

static void quat_mul3(float out[4], const float a[4], const float b[4], const float c[4])
{
    float bc[4];
    skr_quat_mul(bc, b, c);
    skr_quat_mul(out, a, bc);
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
    skc_pose src_rest, tgt_rest, src, tgt;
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

/* Lowest joint of root's subtree along up (in target orientation for the
 * source, through C). */
static float lowest(const skc_model *model, const skc_pose *p, int root, const float c[4],
                    const float up[3])
{
    float low = INFINITY;
    for (size_t j = 0; j < model->joint_count; ++j) {
        if (!skc_joint_in_subtree(model, root, j)) {
            continue;
        }
        float o[3], oc[3];
        skc_mat_origin(o, p->gm[j]);
        skr_quat_rotate(oc, c, o);
        float h = skc_v3_dot(oc, up);
        if (h < low) {
            low = h;
        }
    }
    return isfinite(low) ? low : 0.0f;
}

/* Nearest mapped ancestor of target joint j, or -1. */
static int mapped_ancestor(const clip_job *job, size_t j)
{
    for (int k = skc_joint_parent(job->target, j); k >= 0;
         k = skc_joint_parent(job->target, (size_t)k)) {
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
        skc_mat_origin(pt, job->tgt_rest.gm[j]);
        skc_mat_origin(pc, job->tgt_rest.gm[child]);
        skc_v3_sub(dt, pc, pt);
        skc_mat_origin(ps, job->src_rest.gm[sj]);
        skc_mat_origin(psc, job->src_rest.gm[sc]);
        skc_v3_sub(ds0, psc, ps);
        skr_quat_rotate(ds, job->c, ds0);
        float lt = skc_v3_len(dt), ls = skc_v3_len(ds);
        if (!(lt > 1e-7f) || !(ls > 1e-7f)) {
            continue;
        }
        skc_v3_scale(dt, dt, 1.0f / lt);
        skc_v3_scale(ds, ds, 1.0f / ls);
        skc_quat_from_to(job->align[j], dt, ds);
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
    int parent = skc_joint_parent(job->target, j);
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
    skc_mat_origin(o, job->src.gm[sj]);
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
        skc_v3_scale(p, src, (float)job->map->unit_scale);
        break;
    case SKC_MAP_TRANSLATION_SCALED: {
        /* Height above the ground the clip's feet reach, and travel from
         * where the clip starts, both scaled by k; the target starts at its
         * own rest position. */
        float rest[3], rest_h[3], d[3], d_h[3];
        skc_mat_origin(rest, job->tgt_rest.gm[j]);
        skc_v3_horizontal(rest_h, rest, job->up);
        skc_v3_sub(d, src, rs->first_src);
        skc_v3_horizontal(d_h, d, job->up);
        float h = job->ground_t + (float)job->k * (skc_v3_dot(src, job->up) - job->ground_s);
        for (int a = 0; a < 3; ++a) {
            p[a] = rest_h[a] + (float)job->k * d_h[a] + job->up[a] * h;
        }
        break;
    }
    default: {
        /* "none": where the target's own translation puts it. */
        int parent = skc_joint_parent(job->target, j);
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
        skc_v3_horizontal(dir, job->clip->direction, job->up);
        float len = skc_v3_len(dir);
        if (len > 1e-6f) {
            skc_v3_scale(dir, dir, 1.0f / len);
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
            skc_v3_horizontal(dir, job->clip->direction, job->up);
            float len = skc_v3_len(dir);
            if (len > 1e-6f) {
                skc_v3_scale(dir, dir, 1.0f / len);
            }
            float held[3];
            int parent = skc_joint_parent(job->target, j);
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
        skc_pose_sample_local(tg, job->base_anim, job->base_chan, j, tb, lt, lr, ls);
        int bi = job->bone_of[j];
        if (bi < 0) {
            skc_pose_global(&job->tgt, tg, j);
            continue;
        }
        const skc_map_bone *b = &job->map->bones[bi];
        int sj = b->source_joint;
        int parent = skc_joint_parent(tg, j);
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
                          : skc_joint_parent(job->source, (size_t)sj);
            float ps[3], pr[3] = {0.0f, 0.0f, 0.0f}, d[3];
            src_pos(job, sj, ps);
            if (ref >= 0) {
                src_pos(job, ref, pr);
            }
            skc_v3_sub(d, ps, pr);
            float factor =
                mode == SKC_MAP_TRANSLATION_SCALED ? (float)job->k : (float)job->map->unit_scale;
            skc_v3_scale(d, d, factor);
            to_local(job, j, d, 0, lt);
            if (mode == SKC_MAP_TRANSLATION_FIRST) {
                memcpy(first_t[j], lt, sizeof(first_t[j]));
            }
        }
        skc_pose_global(&job->tgt, tg, j);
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
        skc_pose_sample(&job->src, job->source, sa, job->src_chan, times[i]);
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
        skc_pose_sample(&job->src, job->source, sa, job->src_chan, times[i]);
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
        skc_anim_free(out);
        skc_retarget_clip_free(info);
        memset(info, 0, sizeof(*info));
    }
    free(times);
    free(first_t);
    free(mask);
    return rc;
}

/* "speed": "auto" on a retargeted clip: measure the made anim on the target
 * and add the travel to its root. */
static int retarget_auto_speed(skc_model *target, const skc_map *map, const skc_map_clip *clip,
                               skc_anim *made, skc_retarget_clip *info, skc_logger *log)
{
    int root = map->target_root_joint;
    if (root < 0) {
        return 0;
    }
    if (skc_travel_auto(target, made, map, clip, map->path, info, log) != 0) {
        return -1;
    }
    if (skc_travel_add(target, made, (size_t)root, info->direction, info->speed) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, map->path, "out of memory");
        return -1;
    }
    info->root_joint = (uint32_t)root;
    return 0;
}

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
    if (!made || !infos || !job.bone_of || !job.align || skc_pose_alloc(&job.src_rest, ns) ||
        skc_pose_alloc(&job.src, ns) || skc_pose_alloc(&job.tgt_rest, nt) ||
        skc_pose_alloc(&job.tgt, nt)) {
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
    skc_pose_bind(&job.src_rest, source);
    skc_pose_bind(&job.tgt_rest, target);
    compute_alignment(&job);

    /* Height ratio: root height above the lowest joint of its subtree, each
     * skeleton in its rest pose (so cm against m comes out as 0.01 times
     * the proportions). */
    job.k = map->unit_scale;
    if (map->has_height_ratio) {
        job.k = map->height_ratio;
    } else if (map->target_root_joint >= 0 && map->source_root_joint >= 0) {
        float pt[3], ps[3], ps0[3];
        skc_mat_origin(pt, job.tgt_rest.gm[map->target_root_joint]);
        skc_mat_origin(ps0, job.src_rest.gm[map->source_root_joint]);
        skr_quat_rotate(ps, job.c, ps0);
        const float ident[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        float ht = skc_v3_dot(pt, job.up) -
                   lowest(target, &job.tgt_rest, map->target_root_joint, ident, job.up);
        float hs = skc_v3_dot(ps, job.up) -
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
        job.src_chan = skc_pose_channel_table(job.src_anim, ns);
        job.base_chan = job.base_anim ? skc_pose_channel_table(job.base_anim, nt) : NULL;
        if (!job.src_chan || (job.base_anim && !job.base_chan)) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
        if (retarget_clip(&job, &made[i], &infos[i]) != 0) {
            goto done;
        }
        if (clip->speed_auto &&
            retarget_auto_speed(target, map, clip, &made[i], &infos[i], log) != 0) {
            skc_anim_free(&made[i]);
            skc_retarget_clip_free(&infos[i]);
            goto done;
        }
        done_count = i + 1;
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        if (infos[i].has_speed && skc_travel_add_meta(target, &infos[i]) != 0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
    }
    rc = skc_retarget_commit(target, made, map->clip_count, result, infos, file, log);
    done_count = 0; /* commit owns or freed them */

done:
    for (size_t i = 0; i < done_count; ++i) {
        skc_anim_free(&made[i]);
        skc_retarget_clip_free(&infos[i]);
    }
    free(made);
    free(infos);
    free(job.bone_of);
    free(job.align);
    free(job.src_chan);
    free(job.base_chan);
    skc_pose_free(&job.src_rest);
    skc_pose_free(&job.src);
    skc_pose_free(&job.tgt_rest);
    skc_pose_free(&job.tgt);
    return rc;
}
