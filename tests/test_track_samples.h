/*
 * test_track_samples.h - whether the samples a loaded pack gives for
 * clip->tracks[t] (skr_track_unpack) are exactly the given floats: count
 * values of width floats, one repeated for every frame when count is 1.
 * For the tests (through test_check.h) and the round-trip fuzz target,
 * which keeps to its own checks. Needs skr.h.
 */
#ifndef TEST_TRACK_SAMPLES_H
#define TEST_TRACK_SAMPLES_H

#include <stdlib.h>
#include <string.h>

#include "skr.h"

static inline int tc_track_samples_are(const skr_pack *pack, const skr_clip *clip, uint32_t t,
                                       const float *values, size_t width, size_t count)
{
    size_t need = 0, f;
    float *v;
    int same = 1;

    if (skr_track_unpack(pack, clip, t, NULL, 0, &need) != SKR_OK ||
        need != width * clip->frame_count)
        return 0;
    v = (float *)malloc(need * sizeof(float));
    if (!v || skr_track_unpack(pack, clip, t, v, need, NULL) != SKR_OK) {
        free(v);
        return 0;
    }
    for (f = 0; f < clip->frame_count && same; ++f)
        same = memcmp(v + f * width, values + (count == 1 ? 0 : f * width), width * 4) == 0;
    free(v);
    return same;
}

#endif /* TEST_TRACK_SAMPLES_H */
