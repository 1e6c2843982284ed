/* skv_scene.c - character state and poses; see skv_scene.h. */
#include "skv_scene.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skr_math.h"
#include "skr_pose.h"

/* A character taken as this tall turns --speed metres into pack units,
 * since packs keep the source's units and do not say what they are. */
#define SKV_ASSUMED_HEIGHT_M 1.8f
/* Root travel over one cycle below this share of the height is "in place". */
#define SKV_TRAVEL_SHARE 0.1f
/* Poses sampled to bound a motion-only pack. */
#define SKV_BOUND_SAMPLES 16

static void skv_bounds_add(float lo[3], float hi[3], const float p[3])
{
    for (int i = 0; i < 3; ++i) {
        if (p[i] < lo[i])
            lo[i] = p[i];
        if (p[i] > hi[i])
            hi[i] = p[i];
    }
}

static double skv_wrap_time(double t, double duration)
{
    if (!(duration > 0.0))
        return 0.0;
    t = fmod(t, duration);
    if (t < 0.0)
        t += duration;
    return t;
}

/* The model-space up axis expressed in the space of clip's root parent,
 * where its root translation lives. */
static void skv_root_up(const skv_scene *scene, const skr_clip *clip, float out[3])
{
    const int32_t parent = scene->pack->joints[clip->root_joint].parent;
    if (parent < 0) {
        memcpy(out, scene->model_up, sizeof(float) * 3);
        return;
    }
    float inv[16];
    skr_mat4_invert(inv, scene->bind_model + 16 * (size_t)parent);
    skr_mat4_transform_vector(out, inv, scene->model_up);
}

/* A root-space vector (root parent space) to upright space. */
static void skv_root_to_upright(const skv_scene *scene, const skr_clip *clip, const float v[3],
                                float out[3])
{
    const int32_t parent = scene->pack->joints[clip->root_joint].parent;
    float m[3];
    if (parent < 0)
        memcpy(m, v, sizeof(m));
    else
        skr_mat4_transform_vector(m, scene->bind_model + 16 * (size_t)parent, v);
    skr_mat4_transform_vector(out, scene->upright, m);
}

int skv_scene_clip_travels(const skv_scene *scene, int clip)
{
    if (clip < 0 || (uint32_t)clip >= scene->pack->clip_count)
        return 0;
    const skr_clip *c = &scene->pack->clips[clip];
    if (c->root_joint == SKP_NONE || c->root_joint >= scene->joint_count)
        return 0;
    float up[3], v[3], u[3];
    skv_root_up(scene, c, up);
    if (skr_root_motion_velocity(scene->pack, c, up, v) != SKR_OK)
        return 0;
    skv_root_to_upright(scene, c, v, u);
    const float travel = sqrtf(u[0] * u[0] + u[2] * u[2]) * c->duration;
    return travel > SKV_TRAVEL_SHARE * scene->height;
}

float skv_scene_travel_speed(const skv_scene *scene, int clip)
{
    if (!skv_scene_clip_travels(scene, clip))
        return scene->speed_units;
    const skr_clip *c = &scene->pack->clips[clip];
    float up[3], v[3], u[3];
    skv_root_up(scene, c, up);
    if (skr_root_motion_velocity(scene->pack, c, up, v) != SKR_OK)
        return 0.0f;
    skv_root_to_upright(scene, c, v, u);
    return sqrtf(u[0] * u[0] + u[2] * u[2]);
}

/* Sample clip at time into out, with the horizontal root travel removed
 * when the clip travels (the scene moves the character instead). */
static skr_result skv_sample_clip(const skv_scene *scene, int clip, double time, skr_transform *out)
{
    const skr_clip *c = &scene->pack->clips[clip];
    const skr_sample_job job = {.pack = scene->pack,
                                .clip = c,
                                .time = (float)time,
                                .wrap = SKR_WRAP_LOOP,
                                .output = out,
                                .output_count = scene->joint_count};
    skr_result r = skr_sample_job_run(&job);
    if (r == SKR_OK && skv_scene_clip_travels(scene, clip)) {
        float up[3];
        skv_root_up(scene, c, up);
        r = skr_root_motion_extract(scene->pack, c, up, out, scene->joint_count);
    }
    return r;
}

static skr_result skv_model_pose(const skv_scene *scene, const skr_transform *local, float *model)
{
    const skr_model_job job = {.pack = scene->pack,
                               .local = local,
                               .local_count = scene->joint_count,
                               .output = model,
                               .output_count = scene->joint_count};
    return skr_model_job_run(&job);
}

static void skv_guess_forward(skv_scene *scene)
{
    const skr_pack *pack = scene->pack;
    float sum[3] = {0.0f, 0.0f, 0.0f};
    for (uint32_t j = 0; j < scene->joint_count; ++j) {
        const int32_t parent = pack->joints[j].parent;
        char lower[64];
        size_t n = 0;
        for (const char *s = pack->joints[j].name; *s && n + 1 < sizeof(lower); ++s)
            lower[n++] = (char)tolower((unsigned char)*s);
        lower[n] = '\0';
        if (parent < 0 || !strstr(lower, "toe"))
            continue;
        float a[3], b[3], d[3];
        skr_mat4_transform_point(a, scene->upright, scene->bind_model + 16 * (size_t)parent + 12);
        skr_mat4_transform_point(b, scene->upright, scene->bind_model + 16 * (size_t)j + 12);
        for (int i = 0; i < 3; ++i)
            d[i] = b[i] - a[i];
        sum[0] += d[0];
        sum[2] += d[2];
    }
    const float len = sqrtf(sum[0] * sum[0] + sum[2] * sum[2]);
    scene->forward[0] = len > 1e-6f ? sum[0] / len : 0.0f;
    scene->forward[1] = 0.0f;
    scene->forward[2] = len > 1e-6f ? sum[2] / len : 1.0f;
}

static const char *const skv_up_names[SKV_UP_COUNT] = {"default", "+y", "-y", "+z",
                                                       "-z",      "+x", "-x"};

skv_up skv_up_parse(const char *text)
{
    if (!text)
        return SKV_UP_DEFAULT;
    int negative = 0;
    if (text[0] == '+' || text[0] == '-') {
        negative = text[0] == '-';
        ++text;
    }
    if (text[0] == '\0' || text[1] != '\0')
        return SKV_UP_DEFAULT;
    switch (tolower((unsigned char)text[0])) {
    case 'y':
        return negative ? SKV_UP_NEG_Y : SKV_UP_POS_Y;
    case 'z':
        return negative ? SKV_UP_NEG_Z : SKV_UP_POS_Z;
    case 'x':
        return negative ? SKV_UP_NEG_X : SKV_UP_POS_X;
    default:
        return SKV_UP_DEFAULT;
    }
}

const char *skv_up_name(skv_up up)
{
    return (unsigned)up < SKV_UP_COUNT ? skv_up_names[up] : "default";
}

/* The up axis the pack states in its META "up", or SKV_UP_DEFAULT; *bad is
 * the value when it names none of the six axes. */
static skv_up skv_meta_up(const skr_pack *pack, const char **bad)
{
    for (uint32_t i = 0; i < pack->meta_count; ++i) {
        if (strcmp(pack->meta[i].key, "up") != 0)
            continue;
        const char *v = pack->meta[i].value;
        /* the format spells every axis with its sign */
        const skv_up up = (v[0] == '+' || v[0] == '-') ? skv_up_parse(v) : SKV_UP_DEFAULT;
        if (up == SKV_UP_DEFAULT)
            *bad = v;
        return up;
    }
    return SKV_UP_DEFAULT;
}

/* The rotation that turns the model's up axis into +Y (x y z w). */
static void skv_up_rotation(skv_up up, float q[4])
{
    const float h = 0.70710678f;
    static const float none[4] = {0, 0, 0, 1};
    memcpy(q, none, sizeof(none));
    switch (up) {
    case SKV_UP_NEG_Y: /* 180 degrees about X */
        q[0] = 1.0f;
        q[3] = 0.0f;
        break;
    case SKV_UP_POS_Z: /* -90 degrees about X: +Z becomes +Y */
        q[0] = -h;
        q[3] = h;
        break;
    case SKV_UP_NEG_Z: /* +90 degrees about X */
        q[0] = h;
        q[3] = h;
        break;
    case SKV_UP_POS_X: /* +90 degrees about Z: +X becomes +Y */
        q[2] = h;
        q[3] = h;
        break;
    case SKV_UP_NEG_X: /* -90 degrees about Z */
        q[2] = -h;
        q[3] = h;
        break;
    default:
        break;
    }
}

/* Model-space bounds: the meshes' bind-pose bounds, or for a motion-only
 * pack the joints of poses spread over the first clip. */
static skr_result skv_model_bounds(skv_scene *scene, float lo[3], float hi[3])
{
    const skr_pack *pack = scene->pack;
    for (int i = 0; i < 3; ++i) {
        lo[i] = INFINITY;
        hi[i] = -INFINITY;
    }
    for (uint32_t m = 0; m < pack->mesh_count; ++m) {
        skv_bounds_add(lo, hi, pack->meshes[m].bounds_min);
        skv_bounds_add(lo, hi, pack->meshes[m].bounds_max);
    }
    if (pack->mesh_count > 0)
        return SKR_OK;
    const int samples = pack->clip_count > 0 ? SKV_BOUND_SAMPLES : 1;
    for (int s = 0; s < samples; ++s) {
        const float *model = scene->bind_model;
        if (pack->clip_count > 0) {
            const double t = pack->clips[0].duration * s / (samples - 1 > 0 ? samples - 1 : 1);
            skr_result r = skv_sample_clip(scene, 0, t, scene->local);
            if (r == SKR_OK)
                r = skv_model_pose(scene, scene->local, scene->model);
            if (r != SKR_OK)
                return r;
            model = scene->model;
        }
        for (uint32_t j = 0; j < scene->joint_count; ++j)
            skv_bounds_add(lo, hi, model + 16 * (size_t)j + 12);
    }
    if (scene->joint_count == 0)
        for (int i = 0; i < 3; ++i)
            lo[i] = hi[i] = 0.0f;
    return SKR_OK;
}

int skv_scene_init(skv_scene *scene, const skr_pack *pack, const skv_scene_desc *desc,
                   const char **bad_meta_up)
{
    const skv_scene_desc zero = {0};
    if (!desc)
        desc = &zero;
    memset(scene, 0, sizeof(*scene));
    scene->pack = pack;
    scene->joint_count = pack->joint_count;
    const size_t n = pack->joint_count > 0 ? pack->joint_count : 1;
    scene->bind = calloc(n, sizeof(skr_transform));
    scene->local = calloc(n, sizeof(skr_transform));
    scene->fade_local = calloc(n, sizeof(skr_transform));
    scene->model = calloc(n * 16, sizeof(float));
    scene->palette = calloc(n * 16, sizeof(float));
    scene->dq_palette = calloc(n * SKR_DQ_PALETTE_FLOATS, sizeof(float));
    scene->bind_model = calloc(n * 16, sizeof(float));
    if (bad_meta_up)
        *bad_meta_up = NULL;
    if (!scene->bind || !scene->local || !scene->fade_local || !scene->model || !scene->palette ||
        !scene->dq_palette || !scene->bind_model) {
        skv_scene_free(scene);
        return -1;
    }
    if (scene->joint_count > 0) {
        skr_pack_bind_pose(pack, scene->bind, scene->joint_count);
        skv_model_pose(scene, scene->bind, scene->bind_model);
    }
    skr_mat4_identity(scene->upright);
    scene->model_up[1] = 1.0f;

    /* The first bounds pass runs Y-up: root extraction needs an up axis,
     * and the guess below only compares extents, which extraction barely
     * changes. */
    float lo[3], hi[3];
    skv_model_bounds(scene, lo, hi);
    const char *bad = NULL;
    skv_up up = desc->up;
    scene->up_source = SKV_UP_FROM_OPTION;
    if (up == SKV_UP_DEFAULT || (unsigned)up >= SKV_UP_COUNT) {
        up = skv_meta_up(pack, &bad);
        scene->up_source = SKV_UP_FROM_PACK;
    }
    if (bad_meta_up)
        *bad_meta_up = bad;
    if (up == SKV_UP_DEFAULT) {
        /* Characters are taller than they are deep, T-pose or not. */
        up = (hi[2] - lo[2]) > 1.5f * (hi[1] - lo[1]) ? SKV_UP_POS_Z : SKV_UP_POS_Y;
        scene->up_source = SKV_UP_FROM_BOUNDS;
    }
    scene->up = up;
    if (up != SKV_UP_POS_Y) {
        const int axis = (up - SKV_UP_POS_Y) / 2; /* 0 y, 1 z, 2 x */
        const float sign = ((up - SKV_UP_POS_Y) % 2) ? -1.0f : 1.0f;
        scene->model_up[1] = 0.0f;
        scene->model_up[axis == 0 ? 1 : axis == 1 ? 2 : 0] = sign;
        float q[4];
        skv_up_rotation(up, q);
        const float t[3] = {0, 0, 0}, s[3] = {1, 1, 1};
        skr_mat4_from_trs(scene->upright, t, q, s);
        skv_model_bounds(scene, lo, hi);
    }
    for (int i = 0; i < 3; ++i) {
        scene->bounds_min[i] = INFINITY;
        scene->bounds_max[i] = -INFINITY;
    }
    for (int c = 0; c < 8; ++c) {
        const float p[3] = {(c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1],
                            (c & 4) ? hi[2] : lo[2]};
        float q[3];
        skr_mat4_transform_point(q, scene->upright, p);
        skv_bounds_add(scene->bounds_min, scene->bounds_max, q);
    }
    float diag = 0.0f;
    for (int i = 0; i < 3; ++i) {
        const float e = scene->bounds_max[i] - scene->bounds_min[i];
        diag += e * e;
    }
    scene->radius = 0.5f * sqrtf(diag);
    if (!(scene->radius > 1e-6f) || !isfinite(scene->radius))
        scene->radius = 1.0f;
    scene->height = scene->bounds_max[1] - scene->bounds_min[1];
    if (!(scene->height > 1e-3f * scene->radius))
        scene->height = scene->radius;
    scene->metres_per_unit = SKV_ASSUMED_HEIGHT_M / scene->height;
    scene->floor_half = 4.0f * (scene->height > scene->radius ? scene->height : scene->radius);
    scene->tile = scene->floor_half / 8.0f;
    scene->origin[0] = 0.5f * (scene->bounds_min[0] + scene->bounds_max[0]);
    scene->origin[1] = scene->bounds_min[1];
    scene->origin[2] = 0.5f * (scene->bounds_min[2] + scene->bounds_max[2]);
    skv_guess_forward(scene);
    scene->speed_units = desc->speed > 0.0f ? desc->speed / scene->metres_per_unit : 0.0f;
    scene->fade_seconds = desc->fade_seconds == 0.0f ? 0.25f : desc->fade_seconds;

    scene->clip = pack->clip_count > 0 ? 0 : -1;
    scene->fade_clip = -1;
    scene->playback_speed = 1.0f;
    skv_scene_update(scene);
    return 0;
}

void skv_scene_free(skv_scene *scene)
{
    free(scene->bind);
    free(scene->local);
    free(scene->fade_local);
    free(scene->model);
    free(scene->palette);
    free(scene->dq_palette);
    free(scene->bind_model);
    memset(scene, 0, sizeof(*scene));
}

void skv_scene_play(skv_scene *scene, int clip, int fade)
{
    const int count = (int)scene->pack->clip_count;
    if (count == 0)
        return;
    clip = ((clip % count) + count) % count;
    if (clip == scene->clip)
        return;
    if (fade && scene->fade_seconds > 0.0f && scene->clip >= 0) {
        scene->fade_clip = scene->clip;
        scene->fade_time = scene->time;
        scene->fade_elapsed = 0.0f;
    } else {
        scene->fade_clip = -1;
    }
    scene->clip = clip;
    scene->time = 0.0;
}

/* Horizontal world motion of clip between clip times t0 and t1. */
static void skv_clip_motion(const skv_scene *scene, int clip, double t0, double t1, float out[3])
{
    const skr_clip *c = &scene->pack->clips[clip];
    out[0] = out[1] = out[2] = 0.0f;
    if (skv_scene_clip_travels(scene, clip)) {
        float d[3];
        if (skr_root_motion_delta(scene->pack, c, (float)t0, (float)t1, SKR_WRAP_LOOP, d) == SKR_OK)
            skv_root_to_upright(scene, c, d, out);
        out[1] = 0.0f;
    } else if (scene->speed_units > 0.0f) {
        const float s = scene->speed_units * (float)(t1 - t0);
        out[0] = scene->forward[0] * s;
        out[2] = scene->forward[2] * s;
    }
}

static void skv_scene_step(skv_scene *scene, double dt)
{
    if (scene->clip < 0)
        return;
    float w = 1.0f;
    if (scene->fade_clip >= 0)
        w = scene->fade_elapsed / scene->fade_seconds;
    if (w > 1.0f)
        w = 1.0f;
    float move[3], fade_move[3] = {0, 0, 0};
    const double duration = scene->pack->clips[scene->clip].duration;
    skv_clip_motion(scene, scene->clip, scene->time, scene->time + dt, move);
    scene->time = skv_wrap_time(scene->time + dt, duration);
    if (scene->fade_clip >= 0) {
        const double fd = scene->pack->clips[scene->fade_clip].duration;
        skv_clip_motion(scene, scene->fade_clip, scene->fade_time, scene->fade_time + dt,
                        fade_move);
        scene->fade_time = skv_wrap_time(scene->fade_time + dt, fd);
        scene->fade_elapsed += (float)dt;
        if (scene->fade_elapsed >= scene->fade_seconds)
            scene->fade_clip = -1;
    }
    const float span = 2.0f * scene->floor_half;
    for (int i = 0; i < 3; i += 2) {
        float p = scene->position[i] + w * move[i] + (1.0f - w) * fade_move[i];
        /* fmod keeps a long seek on the floor; the wrap leaves it in
         * [-floor_half, floor_half]. */
        p = fmodf(p + scene->floor_half, span);
        if (p < 0.0f)
            p += span;
        scene->position[i] = p - scene->floor_half;
    }
}

void skv_scene_seek(skv_scene *scene, double time)
{
    scene->time = 0.0;
    scene->fade_clip = -1;
    scene->position[0] = scene->position[1] = scene->position[2] = 0.0f;
    skv_scene_step(scene, time);
}

void skv_scene_advance(skv_scene *scene, double dt)
{
    if (!scene->paused)
        skv_scene_step(scene, dt * scene->playback_speed);
}

uint32_t skv_scene_sample_index(const skv_scene *scene)
{
    if (scene->clip < 0)
        return 0;
    const skr_clip *c = &scene->pack->clips[scene->clip];
    const double i = floor(scene->time * c->sample_rate + 0.5);
    if (!(i > 0.0))
        return 0;
    return i < (double)c->frame_count ? (uint32_t)i : c->frame_count - 1;
}

void skv_scene_step_samples(skv_scene *scene, int steps)
{
    scene->paused = 1;
    scene->fade_clip = -1;
    if (scene->clip < 0)
        return;
    const skr_clip *c = &scene->pack->clips[scene->clip];
    if (!(c->sample_rate > 0.0f) || !(c->duration > 0.0f))
        return;
    /* to the nearest sample, then steps samples on */
    const double target = (floor(scene->time * c->sample_rate + 0.5) + steps) / c->sample_rate;
    skv_scene_step(scene, target - scene->time);
}

void skv_scene_scrub(skv_scene *scene, double fraction)
{
    scene->paused = 1;
    scene->fade_clip = -1;
    if (scene->clip >= 0)
        skv_scene_step(scene, fraction * scene->pack->clips[scene->clip].duration);
}

skr_result skv_scene_update(skv_scene *scene)
{
    skr_result r = SKR_OK;
    if (scene->joint_count > 0) {
        if (scene->clip < 0)
            memcpy(scene->local, scene->bind, sizeof(skr_transform) * scene->joint_count);
        else
            r = skv_sample_clip(scene, scene->clip, scene->time, scene->local);
        if (r == SKR_OK && scene->clip >= 0 && scene->fade_clip >= 0) {
            r = skv_sample_clip(scene, scene->fade_clip, scene->fade_time, scene->fade_local);
            float w = scene->fade_elapsed / scene->fade_seconds;
            if (w > 1.0f)
                w = 1.0f;
            const skr_blend_layer layers[2] = {{.pose = scene->fade_local, .weight = 1.0f - w},
                                               {.pose = scene->local, .weight = w}};
            const skr_blend_job blend = {.layers = layers,
                                         .layer_count = 2,
                                         .rest_pose = scene->bind,
                                         .joint_count = scene->joint_count,
                                         .output = scene->local};
            if (r == SKR_OK)
                r = skr_blend_job_run(&blend);
        }
        if (r == SKR_OK)
            r = skv_model_pose(scene, scene->local, scene->model);
        if (r == SKR_OK) {
            const skr_palette_job palette = {.pack = scene->pack,
                                             .model = scene->model,
                                             .model_count = scene->joint_count,
                                             .output = scene->palette,
                                             .output_count = scene->joint_count};
            r = skr_palette_job_run(&palette);
        }
        if (r == SKR_OK) {
            const skr_dq_palette_job dq = {.palette = scene->palette,
                                           .palette_count = scene->joint_count,
                                           .output = scene->dq_palette};
            r = skr_dq_palette_job_run(&dq);
        }
    }
    /* world = translate(position - origin) * upright */
    float shift[16];
    skr_mat4_identity(shift);
    for (int i = 0; i < 3; ++i)
        shift[12 + i] = scene->position[i] - scene->origin[i];
    skr_mat4_mul(scene->world, shift, scene->upright);

    scene->focus[0] = scene->position[0];
    scene->focus[1] = 0.5f * scene->height;
    scene->focus[2] = scene->position[2];
    if (scene->clip >= 0) {
        const uint32_t root = scene->pack->clips[scene->clip].root_joint;
        if (root != SKP_NONE && root < scene->joint_count) {
            float p[3];
            skv_scene_joint_world(scene, root, p);
            scene->focus[0] = p[0];
            scene->focus[2] = p[2];
        }
    }
    return r;
}

void skv_scene_joint_world(const skv_scene *scene, uint32_t j, float out[3])
{
    skr_mat4_transform_point(out, scene->world, scene->model + 16 * (size_t)j + 12);
}

skr_result skv_scene_skin(const skv_scene *scene, uint32_t mesh_index, skr_skinning method,
                          float *positions, float *normals)
{
    const skr_mesh *mesh = &scene->pack->meshes[mesh_index];
    if (scene->joint_count == 0) {
        memcpy(positions, mesh->positions, sizeof(float) * 3 * mesh->vertex_count);
        memcpy(normals, mesh->normals, sizeof(float) * 3 * mesh->vertex_count);
        return SKR_OK;
    }
    const int dq = method == SKR_SKINNING_DUAL_QUATERNION;
    const skr_skin_job job = {.vertex_count = mesh->vertex_count,
                              .palette = dq ? scene->dq_palette : scene->palette,
                              .palette_count = scene->joint_count,
                              .joints = mesh->joints,
                              .weights = mesh->weights,
                              .in_positions = mesh->positions,
                              .in_normals = mesh->normals,
                              .out_positions = positions,
                              .out_normals = normals,
                              .method = method};
    return skr_skin_job_run(&job);
}
