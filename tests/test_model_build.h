/*
 * test_model_build.h - what the converter tests that build skc_models by
 * hand share: a rotation from an axis and an angle, and the channel of an
 * anim for a joint (made when missing). Header-only (static functions), like
 * test_check.h.
 */
#ifndef TEST_MODEL_BUILD_H
#define TEST_MODEL_BUILD_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skc_model.h"

/* The quaternion of a turn of degrees about (x, y, z), any length. */
static void quat_axis(float out[4], float x, float y, float z, double degrees)
{
    double h = degrees * 3.14159265358979323846 / 360.0;
    float len = sqrtf(x * x + y * y + z * z);
    out[0] = (float)(x / len * sin(h));
    out[1] = (float)(y / len * sin(h));
    out[2] = (float)(z / len * sin(h));
    out[3] = (float)cos(h);
}

/* a's channel for joint, added (empty) when it has none. */
static skc_channel *channel_for(skc_anim *a, int joint)
{
    for (size_t i = 0; i < a->channel_count; ++i) {
        if (a->channels[i].joint == (uint32_t)joint) {
            return &a->channels[i];
        }
    }
    a->channels = realloc(a->channels, (a->channel_count + 1) * sizeof(*a->channels));
    skc_channel *ch = &a->channels[a->channel_count++];
    memset(ch, 0, sizeof(*ch));
    ch->joint = (uint32_t)joint;
    return ch;
}

#endif /* TEST_MODEL_BUILD_H */
