/* skr_root_motion.c - a clip's root joint translation as motion. */
#include "skr_clip_internal.h"
#include "skr_pose.h"

#include <math.h>

static int clip_in_pack(const skr_pack *pack, const skr_clip *clip)
{
    uintptr_t p = (uintptr_t)clip, first = (uintptr_t)pack->clips;
    if (!pack->clips || p < first)
        return 0;
    uintptr_t off = p - first;
    return off % sizeof(skr_clip) == 0 && off / sizeof(skr_clip) < pack->clip_count;
}

static skr_result check_clip(const skr_pack *pack, const skr_clip *clip)
{
    if (!pack || !clip || !clip_in_pack(pack, clip) || clip->root_joint == SKP_NONE ||
        clip->root_joint >= pack->joint_count)
        return SKR_ERR_INVALID_ARGUMENT;
    return SKR_OK;
}

/* Unit up vector, or 0 if up is unusable. */
static int unit_up(const float up[3], float out[3])
{
    float len2 = up[0] * up[0] + up[1] * up[1] + up[2] * up[2];
    if (!isfinite(len2) || !(len2 > 0.0f))
        return 0;
    float inv = 1.0f / sqrtf(len2);
    for (int k = 0; k < 3; ++k)
        out[k] = up[k] * inv;
    return 1;
}

static void remove_vertical(float v[3], const float up[3])
{
    float d = v[0] * up[0] + v[1] * up[1] + v[2] * up[2];
    for (int k = 0; k < 3; ++k)
        v[k] -= d * up[k];
}

/* P(time) for time clamped to [0, duration]; the clip is already checked.
 * The root's translation track is read as skr_sample_job reads it (one
 * decoder for both, skr_clip_decode.c). */
static void root_at(const skr_pack *pack, const skr_clip *clip, float time, float out[3])
{
    const uint32_t root = clip->root_joint;
    for (uint32_t i = 0; i < clip->track_count; ++i) {
        const skr_track *t = &clip->tracks[i];
        if (t->joint == root && t->kind == SKP_TRACK_TRANSLATION && t->data &&
            clip->frame_count > 0 && (t->encoding != SKP_TRACK_QUANTIZED || clip->stream)) {
            /* Sample i lies at i / sample_rate, as in skr_sample_job. */
            const uint32_t last = clip->frame_count - 1;
            double f = (double)time * (double)clip->sample_rate;
            if (!(f > 0.0))
                f = 0.0;
            if (f > (double)last)
                f = (double)last;
            uint32_t i0 = (uint32_t)floor(f);
            if (i0 > last)
                i0 = last;
            skr_clip_decode_track(pack, clip, i, i0, (float)(f - (double)i0), out);
            return;
        }
    }
    for (int k = 0; k < 3; ++k)
        out[k] = pack->joints[root].translation[k];
}

skr_result skr_root_motion_sample(const skr_pack *pack, const skr_clip *clip, float time,
                                  float out[3])
{
    skr_result r = check_clip(pack, clip);
    if (r != SKR_OK)
        return r;
    if (!out || !isfinite(time))
        return SKR_ERR_INVALID_ARGUMENT;
    float t = time < 0.0f ? 0.0f : (time > clip->duration ? clip->duration : time);
    root_at(pack, clip, t, out);
    return SKR_OK;
}

/* Unrolled position: P(t mod d) + cycles * (P(d) - P(0)). Cycles are
 * counted in double so long play times keep their precision. */
static void root_unrolled(const skr_pack *pack, const skr_clip *clip, double t,
                          const float cycle[3], double out[3])
{
    const double d = clip->duration;
    double cycles = floor(t / d);
    double local = t - cycles * d;
    if (local < 0.0)
        local = 0.0;
    if (local > d)
        local = d;
    float p[3];
    root_at(pack, clip, (float)local, p);
    for (int k = 0; k < 3; ++k)
        out[k] = p[k] + cycles * cycle[k];
}

skr_result skr_root_motion_delta(const skr_pack *pack, const skr_clip *clip, float t0, float t1,
                                 skr_wrap wrap, float out[3])
{
    skr_result r = check_clip(pack, clip);
    if (r != SKR_OK)
        return r;
    if (!out || !isfinite(t0) || !isfinite(t1) || wrap < SKR_WRAP_DEFAULT || wrap > SKR_WRAP_LOOP)
        return SKR_ERR_INVALID_ARGUMENT;
    if (wrap == SKR_WRAP_DEFAULT)
        wrap = (clip->flags & SKP_CLIP_LOOP) ? SKR_WRAP_LOOP : SKR_WRAP_CLAMP;

    if (!(clip->duration > 0.0f)) {
        out[0] = out[1] = out[2] = 0.0f;
        return SKR_OK;
    }
    if (wrap == SKR_WRAP_CLAMP) {
        float a[3], b[3];
        const float d = clip->duration;
        root_at(pack, clip, t0 < 0.0f ? 0.0f : (t0 > d ? d : t0), a);
        root_at(pack, clip, t1 < 0.0f ? 0.0f : (t1 > d ? d : t1), b);
        for (int k = 0; k < 3; ++k)
            out[k] = b[k] - a[k];
        return SKR_OK;
    }
    float start[3], end[3], cycle[3];
    root_at(pack, clip, 0.0f, start);
    root_at(pack, clip, clip->duration, end);
    for (int k = 0; k < 3; ++k)
        cycle[k] = end[k] - start[k];
    double a[3], b[3];
    root_unrolled(pack, clip, t0, cycle, a);
    root_unrolled(pack, clip, t1, cycle, b);
    for (int k = 0; k < 3; ++k)
        out[k] = (float)(b[k] - a[k]);
    return SKR_OK;
}

skr_result skr_root_motion_velocity(const skr_pack *pack, const skr_clip *clip, const float up[3],
                                    float out[3])
{
    skr_result r = check_clip(pack, clip);
    if (r != SKR_OK)
        return r;
    float u[3];
    if (!out || (up && !unit_up(up, u)))
        return SKR_ERR_INVALID_ARGUMENT;
    float v[3] = {0.0f, 0.0f, 0.0f};
    if (clip->duration > 0.0f) {
        float start[3], end[3];
        root_at(pack, clip, 0.0f, start);
        root_at(pack, clip, clip->duration, end);
        for (int k = 0; k < 3; ++k)
            v[k] = (end[k] - start[k]) / clip->duration;
        if (up)
            remove_vertical(v, u);
    }
    for (int k = 0; k < 3; ++k)
        out[k] = v[k];
    return SKR_OK;
}

skr_result skr_root_motion_extract(const skr_pack *pack, const skr_clip *clip, const float up[3],
                                   skr_transform *pose, uint32_t pose_count)
{
    skr_result r = check_clip(pack, clip);
    if (r != SKR_OK)
        return r;
    float u[3];
    if (!pose || pose_count <= clip->root_joint || !up || !unit_up(up, u))
        return SKR_ERR_INVALID_ARGUMENT;
    float start[3];
    root_at(pack, clip, 0.0f, start);
    float *t = pose[clip->root_joint].translation;
    /* t - horizontal(t - P(0)) keeps t's height and P(0)'s ground position */
    float travel[3] = {t[0] - start[0], t[1] - start[1], t[2] - start[2]};
    remove_vertical(travel, u);
    for (int k = 0; k < 3; ++k)
        t[k] -= travel[k];
    return SKR_OK;
}
