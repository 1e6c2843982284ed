/* test_clip_damage.c - damaged builder packs (test_clip_damage.h). */
#include "test_clip_damage.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "skr_pose.h"

skr_result tcd_load(const tpb_pack *p, skr_pack **out)
{
    size_t size = 0;
    uint8_t *file = tpb_assemble(p, &size);
    skr_result r = skr_pack_load_memory(file, size, NULL, out);
    free(file);
    return r;
}

/* Track t of clip at the pose: inside what its record declares. */
static int track_sane(const skr_clip *clip, uint32_t t, const skr_transform *pose)
{
    const skr_track *tr = &clip->tracks[t];
    skr_track_lattice lat;
    const float *v = tr->kind == SKP_TRACK_TRANSLATION ? pose[tr->joint].translation
                     : tr->kind == SKP_TRACK_ROTATION  ? pose[tr->joint].rotation
                                                       : pose[tr->joint].scale;
    for (int k = 0; k < (tr->kind == SKP_TRACK_ROTATION ? 4 : 3); ++k)
        if (!isfinite(v[k]))
            return 0;
    if (tr->kind == SKP_TRACK_ROTATION) {
        const float len = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
        return fabsf(len - 1.0f) < 1e-3f;
    }
    if (skr_track_quantization(clip, t, &lat) != SKR_OK)
        return 1;
    for (int k = 0; k < 3; ++k) {
        const float lo = (float)lat.base[k] * lat.step;
        const float hi = (float)(lat.base[k] + ((1 << lat.key_bits) - 1)) * lat.step;
        const float tol = 1e-5f * (fabsf(lo) + fabsf(hi) + 1.0f);
        if (!(v[k] >= lo - tol && v[k] <= hi + tol))
            return 0;
    }
    return 1;
}

int tcd_sane(const skr_pack *pack, uint32_t joint_count, int steps)
{
    skr_transform *pose = (skr_transform *)malloc(sizeof *pose * (joint_count ? joint_count : 1));
    int ok = pose != NULL && pack->joint_count <= joint_count;
    for (uint32_t c = 0; ok && c < pack->clip_count; ++c) {
        const skr_clip *clip = &pack->clips[c];
        for (int i = 0; ok && i <= steps; ++i) {
            skr_sample_job job = {pack,           clip, clip->duration * (float)i / (float)steps,
                                  SKR_WRAP_CLAMP, pose, joint_count};
            ok = skr_sample_job_run(&job) == SKR_OK;
            for (uint32_t t = 0; ok && t < clip->track_count; ++t)
                ok = track_sane(clip, t, pose);
        }
    }
    free(pose);
    return ok;
}

size_t tcd_every_clip_byte(tpb_pack *base, uint32_t joint_count, int steps, size_t *refused,
                           size_t *loaded)
{
    const size_t size = tpb_find(base, SKP_TAG_CLIPS)->payload.size;
    size_t insane = 0;
    *refused = *loaded = 0;
    for (size_t pos = 0; pos < size; ++pos) {
        for (int flip = 0; flip < 2; ++flip) {
            skr_pack *pack = NULL;
            tpb_pack q;
            tpb_pack_copy(&q, base);
            *(uint8_t *)tpb_at(&q, SKP_TAG_CLIPS, pos) ^= flip ? 0x80u : 0x01u;
            if (tcd_load(&q, &pack) == SKR_OK) {
                ++*loaded;
                if (!tcd_sane(pack, joint_count, steps)) {
                    ++insane;
                    printf("  byte %zu ^ 0x%02x: loads but samples outside its ranges\n", pos,
                           flip ? 0x80u : 0x01u);
                }
                skr_pack_free(pack);
            } else {
                ++*refused;
            }
            tpb_pack_free(&q);
        }
    }
    return insane;
}
