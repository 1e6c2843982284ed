/*
 * skc_travel.c - the travel of clips that walk in place: measured from the
 * feet ("speed": "auto"), added to a root joint, recorded in META
 * (skc_travel.h; docs/retarget-maps.md, "Speed from the feet").
 */
#include "skc_travel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pose.h"
#include "skr_math.h"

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
int skc_travel_measure(const skc_model *model, const skc_anim *anim, const int *feet,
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
    int *chan = skc_pose_channel_table(anim, model->joint_count);
    skc_pose p;
    int have_pose = skc_pose_alloc(&p, model->joint_count) == 0;
    if (!pos || !vel || !chan || !have_pose) {
        free(pos);
        free(vel);
        free(chan);
        if (have_pose) {
            skc_pose_free(&p);
        }
        return -1;
    }
    /* The skeleton's rest height along up sets the contact tolerance. */
    skc_pose_bind(&p, model);
    float lo = 0.0f, hi = 0.0f;
    for (size_t j = 0; j < model->joint_count; ++j) {
        float o[3];
        skc_mat_origin(o, p.gm[j]);
        float h = skc_v3_dot(o, up);
        lo = j == 0 || h < lo ? h : lo;
        hi = j == 0 || h > hi ? h : hi;
    }
    float ground = 0.0f;
    for (size_t i = 0; i < n; ++i) {
        double t = anim->duration * (double)i / (double)(n - 1);
        skc_pose_sample(&p, model, anim, chan, t);
        for (size_t f = 0; f < foot_count; ++f) {
            skc_mat_origin(pos[i * foot_count + f], p.gm[feet[f]]);
            float h = skc_v3_dot(pos[i * foot_count + f], up);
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
            float h = skc_v3_dot(pos[i * foot_count + f], up) +
                      skc_v3_dot(pos[(i + 1) * foot_count + f], up);
            if (f == 0 || h < best_h) {
                best = f;
                best_h = h;
            }
        }
        const float *a = pos[i * foot_count + best], *b = pos[(i + 1) * foot_count + best];
        if (skc_v3_dot(a, up) > limit || skc_v3_dot(b, up) > limit) {
            continue;
        }
        float d[3], dh[3];
        skc_v3_sub(d, a, b); /* backwards: the body's way */
        skc_v3_horizontal(dh, d, up);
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
    skc_pose_free(&p);
    return 0;
}

/* Turn a measured velocity into a clip's speed and direction: along the
 * map's direction when one is given (never backwards), else the velocity's
 * own. */
static void choose_speed(const skc_map_clip *clip, const float vel[3], const float up[3],
                         skc_retarget_clip *info)
{
    info->has_speed = 1;
    if (clip->has_direction) {
        float dir[3];
        skc_v3_horizontal(dir, clip->direction, up);
        float len = skc_v3_len(dir);
        if (len > 1e-6f) {
            skc_v3_scale(dir, dir, 1.0f / len);
        }
        float along = skc_v3_dot(vel, dir);
        info->speed = along > 0.0f ? along : 0.0f;
        memcpy(info->direction, dir, sizeof(dir));
        return;
    }
    float len = skc_v3_len(vel);
    /* Below a thousandth of a unit per second is noise, not a walk. */
    if (len > 1e-3f) {
        info->speed = len;
        skc_v3_scale(info->direction, vel, 1.0f / len);
    } else {
        info->speed = 0.0f;
        info->direction[0] = 0.0f;
        info->direction[1] = 0.0f;
        info->direction[2] = 1.0f;
    }
}

int skc_travel_auto(const skc_model *model, const skc_anim *anim, const skc_map *map,
                    const skc_map_clip *clip, const char *where, skc_retarget_clip *info,
                    skc_logger *log)
{
    float vel[3];
    size_t used = 0;
    if (skc_travel_measure(model, anim, map->foot_joints, map->foot_count, map->up, vel, &used) !=
        0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
        return -1;
    }
    choose_speed(clip, vel, map->up, info);
    skc_log(log, SKC_LEVEL_INFO, SKC_MSG_MAP_SPEED_MEASURED, where,
            "clip \"%s\": speed %.4g units/s towards %.3f %.3f %.3f, measured from %zu "
            "samples with a foot on the floor",
            clip->name, (double)info->speed, (double)info->direction[0], (double)info->direction[1],
            (double)info->direction[2], used);
    return 0;
}

/* Add speed * t * dir (model space) to joint j's translation keys, turned
 * into the parent's frame at each key's time. Keys at 0 and at the end are
 * added so the travel spans the whole clip; between keys it is linear, as
 * the resampler interpolates. */
int skc_travel_add(const skc_model *model, skc_anim *anim, size_t j, const float dir[3],
                   double speed)
{
    int *chan = skc_pose_channel_table(anim, model->joint_count);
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
    skc_pose p;
    if (!keys || skc_pose_alloc(&p, model->joint_count) != 0) {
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
    const int parent = skc_joint_parent(model, j);
    for (size_t k = 0; k < m; ++k) {
        const double t = keys[k].time;
        skc_pose_sample(&p, model, anim, chan, t);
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
    skc_pose_free(&p);
    free(chan);
    return 0;
}

int skc_travel_add_meta(skc_model *target, const skc_retarget_clip *info)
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
