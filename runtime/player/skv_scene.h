/*
 * skv_scene.h - the player's character state, without any GL: which clip
 * plays, crossfades, root motion, where the character stands, and the pose
 * (model-space joint matrices and skinning palette) to draw.
 *
 * Spaces:
 *   model    the pack's own space and units.
 *   upright  model space turned so that the character's up axis is +Y
 *            (identity for Y-up packs, -90 degrees about X for Z-up ones).
 *   world    upright space moved so that the bind pose's horizontal centre
 *            stands on the floor (y = 0) at the character's position.
 * skv_scene.world maps model to world; the floor lies in world y = 0.
 *
 * Every pose is computed with the runtime's jobs: skr_sample_job,
 * skr_root_motion_*, skr_blend_job (crossfades), skr_model_job,
 * skr_palette_job, skr_dq_palette_job and skr_skin_job (CPU skinning).
 */
#ifndef SKV_SCENE_H
#define SKV_SCENE_H

#include <stdint.h>

#include "skr.h"
#include "skr_pose.h"

/* The model-space axis that points up. */
typedef enum skv_up {
    SKV_UP_DEFAULT = 0, /* the pack's META "up", else guessed from the bounds */
    SKV_UP_POS_Y,
    SKV_UP_NEG_Y,
    SKV_UP_POS_Z,
    SKV_UP_NEG_Z,
    SKV_UP_POS_X,
    SKV_UP_NEG_X,
    SKV_UP_COUNT
} skv_up;

/* Where the scene's up axis came from. */
typedef enum skv_up_source {
    SKV_UP_FROM_BOUNDS = 0, /* guessed: +z when the bounds are much deeper in z than tall in y */
    SKV_UP_FROM_PACK,       /* the pack's META "up" */
    SKV_UP_FROM_OPTION      /* skv_scene_desc.up (the player's --up) */
} skv_up_source;

/* "+y", "-y", "+z", "-z", "+x", "-x" (and "y", "z", "x" for the positive
 * ones, in either case) to an axis; SKV_UP_DEFAULT when text is none. */
skv_up skv_up_parse(const char *text);
/* "+y" .. "-x"; "default" for SKV_UP_DEFAULT. */
const char *skv_up_name(skv_up up);

/* Scene settings; a zeroed desc means:
 *   speed        0 -> clips that walk in place stay in place
 *   fade_seconds 0 -> 0.25 s crossfade between clips (negative: no fade)
 *   up           0 -> the pack's META "up", else guessed from the bounds */
typedef struct skv_scene_desc {
    float speed; /* metres per second for clips without travel */
    float fade_seconds;
    skv_up up;
} skv_scene_desc;

typedef struct skv_scene {
    const skr_pack *pack;
    uint32_t joint_count;
    skv_up up;               /* the model's up axis, never SKV_UP_DEFAULT */
    skv_up_source up_source; /* where it came from */
    float model_up[3];       /* the up axis in model space */
    float upright[16];       /* model -> upright */
    float bounds_min[3];     /* upright bind-pose bounds of meshes or joints */
    float bounds_max[3];
    float height;          /* bounds extent along up, > 0 */
    float radius;          /* half the bounds diagonal, > 0 */
    float metres_per_unit; /* estimated from height (a 1.8 m character) */
    float floor_half;      /* floor covers [-floor_half, floor_half]^2 in world x/z */
    float tile;            /* checker tile size */
    float forward[3];      /* upright heading for --speed on in-place clips */
    float speed_units;     /* desc.speed in model units per second */
    float fade_seconds;

    /* playback */
    int clip;      /* index, or -1 when the pack has no clips */
    double time;   /* seconds within [0, duration] */
    int fade_clip; /* clip being faded out, or -1 */
    double fade_time;
    float fade_elapsed;
    float playback_speed; /* 1 = real time */
    int paused;

    /* placement */
    float origin[3];   /* upright point placed at the world position */
    float position[3]; /* world x/z of the character (y = 0) */

    /* pose outputs, joint_count entries each */
    skr_transform *bind;
    skr_transform *local;
    skr_transform *fade_local;
    float *model;      /* 16 floats per joint, model space */
    float *palette;    /* 16 floats per joint: model * inverse bind */
    float *dq_palette; /* SKR_DQ_PALETTE_FLOATS per joint: palette as dual quaternions */
    float *bind_model; /* model matrices of the bind pose */
    float world[16];   /* model -> world for the current frame */
    float focus[3];    /* world point the camera follows */
} skv_scene;

/* Set up the scene for pack (which must outlive it): bounds, up axis, floor
 * and the first clip at time 0. Returns 0, or -1 when out of memory. A
 * META "up" that is not one of the six axes is ignored (the bounds decide)
 * and named in bad_meta_up when that is not NULL (else it is set NULL). */
int skv_scene_init(skv_scene *scene, const skr_pack *pack, const skv_scene_desc *desc,
                   const char **bad_meta_up);
void skv_scene_free(skv_scene *scene);

/* Switch to clip index (wrapping to the clip count); with fade the old clip
 * fades out over fade_seconds. */
void skv_scene_play(skv_scene *scene, int clip, int fade);
/* Restart the current clip at time seconds (looping), with the character
 * placed where its own motion takes it from the floor's centre. */
void skv_scene_seek(skv_scene *scene, double time);
/* Advance by dt seconds of wall time, scaled by playback_speed unless
 * paused; moves the character and wraps it at the floor's edge. */
void skv_scene_advance(skv_scene *scene, double dt);
/* Frame stepping and scrubbing: pause, end any crossfade, and move the
 * clip time (and the character with it) by steps samples of the clip
 * (landing on a sample time), or by fraction of its duration; negative
 * values go back, wrapping around the loop. */
void skv_scene_step_samples(skv_scene *scene, int steps);
void skv_scene_scrub(skv_scene *scene, double fraction);
/* The sample of the current clip nearest the current time (0 when there
 * is no clip). */
uint32_t skv_scene_sample_index(const skv_scene *scene);
/* Recompute local, model, palette, world and focus for the current state.
 * Returns SKR_OK or the first job's error. */
skr_result skv_scene_update(skv_scene *scene);

/* 1 when the clip's root motion travels (and so moves the character). */
int skv_scene_clip_travels(const skv_scene *scene, int clip);
/* How fast the character moves when clip plays: its root motion's average
 * horizontal speed if it travels, else the desc's speed, else 0; in model
 * units per second (metres_per_unit turns them into metres). */
float skv_scene_travel_speed(const skv_scene *scene, int clip);

/* CPU-skin mesh mesh_index of the pack with the current palette into
 * positions and normals (3 floats per vertex each), linear-blend or
 * dual-quaternion. */
skr_result skv_scene_skin(const skv_scene *scene, uint32_t mesh_index, skr_skinning method,
                          float *positions, float *normals);

/* World position of joint j in the current pose. */
void skv_scene_joint_world(const skv_scene *scene, uint32_t j, float out[3]);

#endif /* SKV_SCENE_H */
