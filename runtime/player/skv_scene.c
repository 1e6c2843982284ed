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

/* An up axis the pack states in its metadata ("up" or "up_axis": y or z),
 * or 0. skelconv writes none today; packs keep the source's axes. */
static int skv_meta_up(const skr_pack *pack)
{
    for (uint32_t i = 0; i < pack->meta_count; ++i) {
        const char *k = pack->meta[i].key, *v = pack->meta[i].value;
        if (strcmp(k, "up_axis") != 0 && strcmp(k, "up") != 0)
            continue;
        if (v[0] == 'y' || v[0] == 'Y')
            return 1;
        if (v[0] == 'z' || v[0] == 'Z')
            return 2;
    }
    return 0;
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

int skv_scene_init(skv_scene *scene, const skr_pack *pack, const skv_scene_desc *desc)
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
    scene->bind_model = calloc(n * 16, sizeof(float));
    if (!scene->bind || !scene->local || !scene->fade_local || !scene->model || !scene->palette ||
        !scene->bind_model) {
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
    int up = desc->up_axis ? desc->up_axis : skv_meta_up(pack);
    if (up == 0) {
        /* Characters are taller than they are deep, T-pose or not. */
        up = (hi[2] - lo[2]) > 1.5f * (hi[1] - lo[1]) ? 2 : 1;
    }
    if (up == 2) {
        scene->z_up = 1;
        scene->model_up[1] = 0.0f;
        scene->model_up[2] = 1.0f;
        /* -90 degrees about X: model +Z becomes upright +Y. */
        const float q[4] = {-0.70710678f, 0.0f, 0.0f, 0.70710678f};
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

skr_result skv_scene_skin(const skv_scene *scene, uint32_t mesh_index, float *positions,
                          float *normals)
{
    const skr_mesh *mesh = &scene->pack->meshes[mesh_index];
    if (scene->joint_count == 0) {
        memcpy(positions, mesh->positions, sizeof(float) * 3 * mesh->vertex_count);
        memcpy(normals, mesh->normals, sizeof(float) * 3 * mesh->vertex_count);
        return SKR_OK;
    }
    const skr_skin_job job = {.vertex_count = mesh->vertex_count,
                              .palette = scene->palette,
                              .palette_count = scene->joint_count,
                              .joints = mesh->joints,
                              .weights = mesh->weights,
                              .in_positions = mesh->positions,
                              .in_normals = mesh->normals,
                              .out_positions = positions,
                              .out_normals = normals};
    return skr_skin_job_run(&job);
}
