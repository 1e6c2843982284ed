/* skr_sample.c - sampling a clip at one time, bind poses, and look-ups on a
 * loaded pack.
 *
 * Clips are uniformly sampled, so the two samples around a time are found
 * by arithmetic: sampling costs the same forwards, backwards or at random
 * times and needs no cache. */
#include "skr_clip_internal.h"
#include "skr_math.h"

#include <math.h>
#include <string.h>

static int skr_clip_in_pack(const skr_pack *pack, const skr_clip *clip)
{
    /* Compared as integers: relational operators on pointers into different
     * arrays are undefined. */
    const uintptr_t first = (uintptr_t)pack->clips;
    const uintptr_t c = (uintptr_t)clip;

    if (!pack->clips || pack->clip_count == 0 || c < first)
        return 0;
    return (c - first) % sizeof(skr_clip) == 0 && (c - first) / sizeof(skr_clip) < pack->clip_count;
}

skr_result skr_sample_job_validate(const skr_sample_job *job)
{
    if (!job || !job->pack || !job->clip || !job->output)
        return SKR_ERR_INVALID_ARGUMENT;
    if (!skr_clip_in_pack(job->pack, job->clip))
        return SKR_ERR_INVALID_ARGUMENT;
    if (job->output_count < job->pack->joint_count)
        return SKR_ERR_INVALID_ARGUMENT;
    if (!isfinite(job->time))
        return SKR_ERR_INVALID_ARGUMENT;
    if (job->wrap != SKR_WRAP_DEFAULT && job->wrap != SKR_WRAP_CLAMP && job->wrap != SKR_WRAP_LOOP)
        return SKR_ERR_INVALID_ARGUMENT;
    return SKR_OK;
}

skr_result skr_sample_job_run(const skr_sample_job *job)
{
    const skr_result r = skr_sample_job_validate(job);
    const skr_pack *pack;
    const skr_clip *clip;
    skr_wrap wrap;
    double t, duration, f;
    uint32_t last, i0;
    float frac;

    if (r != SKR_OK)
        return r;
    pack = job->pack;
    clip = job->clip;
    wrap = job->wrap;
    if (wrap == SKR_WRAP_DEFAULT)
        wrap = (clip->flags & SKP_CLIP_LOOP) ? SKR_WRAP_LOOP : SKR_WRAP_CLAMP;

    t = (double)job->time;
    duration = (double)clip->duration;
    if (wrap == SKR_WRAP_LOOP) {
        if (duration > 0.0) {
            t = fmod(t, duration);
            if (t < 0.0)
                t += duration;
            if (t >= duration) /* -tiny + duration rounds up to duration */
                t = 0.0;
        } else {
            t = 0.0;
        }
    } else {
        if (t < 0.0)
            t = 0.0;
        if (t > duration)
            t = duration;
    }

    /* (frame_count - 1) / sample_rate is the duration only to within float
     * precision, so the frame position is clamped as well. */
    last = clip->frame_count > 0 ? clip->frame_count - 1 : 0;
    f = t * (double)clip->sample_rate;
    if (!(f > 0.0))
        f = 0.0;
    if (f > (double)last)
        f = (double)last;
    i0 = (uint32_t)floor(f);
    if (i0 > last)
        i0 = last;
    frac = (float)(f - (double)i0);

    skr_pack_bind_pose(pack, job->output, job->output_count);
    if (clip->frame_count == 0) /* only a hand-made clip */
        return SKR_OK;
    skr_clip_decode_all(pack, clip, i0, frac, job->output, job->output_count);
    return SKR_OK;
}

skr_result skr_pack_bind_pose(const skr_pack *pack, skr_transform *output, uint32_t output_count)
{
    uint32_t i;

    if (!pack || !output || output_count < pack->joint_count)
        return SKR_ERR_INVALID_ARGUMENT;
    if (pack->joint_count > 0 && !pack->joints)
        return SKR_ERR_INVALID_ARGUMENT;
    if (pack->bind_pose) {
        memcpy(output, pack->bind_pose, (size_t)pack->joint_count * sizeof *output);
        return SKR_OK;
    }
    for (i = 0; i < pack->joint_count; ++i) {
        const skr_joint *j = &pack->joints[i];

        memcpy(output[i].translation, j->translation, sizeof output[i].translation);
        memcpy(output[i].rotation, j->rotation, sizeof output[i].rotation);
        memcpy(output[i].scale, j->scale, sizeof output[i].scale);
    }
    return SKR_OK;
}

int32_t skr_pack_find_joint(const skr_pack *pack, const char *name)
{
    uint32_t i;

    if (!pack || !name)
        return -1;
    for (i = 0; i < pack->joint_count; ++i) {
        if (strcmp(pack->joints[i].name, name) == 0)
            return (int32_t)i;
    }
    return -1;
}

int32_t skr_pack_find_clip(const skr_pack *pack, const char *name)
{
    uint32_t i;

    if (!pack || !name)
        return -1;
    for (i = 0; i < pack->clip_count; ++i) {
        if (strcmp(pack->clips[i].name, name) == 0)
            return (int32_t)i;
    }
    return -1;
}

void skr_tag_str(uint32_t tag, char out[5])
{
    int i;

    for (i = 0; i < 4; ++i) {
        const unsigned char c = (unsigned char)(tag >> (8 * i));
        out[i] = (c >= 0x20 && c < 0x7F) ? (char)c : '?';
    }
    out[4] = '\0';
}
