/* skr_pack_clip.c - the CLIP section's rules (formats/pack.md). */
#include "skr_pack_internal.h"

#include <math.h>
#include <string.h>

skr_result skr_load_clips(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                          uint32_t joint_count, skr_clip *out, skr_track *tracks)
{
    uint32_t i, j;

    /* Track records on their own; their blobs need the owning clip's
     * frame count, so they are checked per clip below. */
    for (i = 0; i < p->aux_count; ++i) {
        const uint64_t at = skr_aux_record_at(p, i);
        skp_track t;

        memcpy(&t, p->data + at, sizeof t);
        SKR_REQUIRE(t.joint < joint_count, SKR_ERR_OUT_OF_RANGE, p, at);
        SKR_REQUIRE(t.kind >= SKP_TRACK_TRANSLATION && t.kind <= SKP_TRACK_SCALE,
                    SKR_ERR_CORRUPT_SECTION, p, at + 2);
        SKR_REQUIRE(t.encoding >= SKP_TRACK_CONSTANT && t.encoding <= SKP_TRACK_UNIFORM,
                    SKR_ERR_CORRUPT_SECTION, p, at + 3);
        tracks[i].joint = t.joint;
        tracks[i].kind = t.kind;
        tracks[i].encoding = t.encoding;
        tracks[i].values = NULL;
    }

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_clip c;
        skr_clip *o = &out[i];
        double span;

        memcpy(&c, p->data + at, sizeof c);
        SKR_CHECK(skr_string(ctx, strs, p, c.name, at, &o->name));
        SKR_REQUIRE(isfinite(c.duration) && c.duration >= 0.0f, SKR_ERR_CORRUPT_SECTION, p, at + 4);
        SKR_REQUIRE(isfinite(c.sample_rate) && c.sample_rate > 0.0f, SKR_ERR_CORRUPT_SECTION, p,
                    at + 8);
        SKR_REQUIRE(c.frame_count >= 1, SKR_ERR_CORRUPT_SECTION, p, at + 12);
        SKR_REQUIRE(c.frame_count <= SKP_MAX_FRAMES, SKR_ERR_LIMIT_EXCEEDED, p, at + 12);
        span = (double)(c.frame_count - 1) / (double)c.sample_rate;
        SKR_REQUIRE(fabs(span - (double)c.duration) <=
                        SKR_DURATION_TOLERANCE * fmax(1.0, (double)c.duration),
                    SKR_ERR_CORRUPT_SECTION, p, at + 12);
        SKR_REQUIRE(c.first_track <= p->aux_count && c.track_count <= p->aux_count - c.first_track,
                    SKR_ERR_OUT_OF_RANGE, p, at + 16);
        SKR_REQUIRE(c.root_joint == SKP_NONE || c.root_joint < joint_count, SKR_ERR_OUT_OF_RANGE, p,
                    at + 24);
        SKR_REQUIRE((c.flags & ~(uint32_t)SKP_CLIP_LOOP) == 0, SKR_ERR_CORRUPT_SECTION, p, at + 28);

        for (j = 0; j < c.track_count; ++j) {
            const uint32_t ti = c.first_track + j;
            const uint64_t tat = skr_aux_record_at(p, ti);
            skr_track *t = &tracks[ti];
            const uint64_t comps = t->kind == SKP_TRACK_ROTATION ? 4 : 3;
            const uint64_t values = t->encoding == SKP_TRACK_CONSTANT ? 1 : c.frame_count;
            skp_track rec;
            const void *blob;
            uint64_t v;

            if (j > 0) {
                const skr_track *prev = t - 1;
                SKR_REQUIRE(prev->joint < t->joint ||
                                (prev->joint == t->joint && prev->kind < t->kind),
                            SKR_ERR_CORRUPT_SECTION, p, tat);
            }
            memcpy(&rec, p->data + tat, sizeof rec);
            SKR_CHECK(skr_blob(ctx, p, rec.data, values * comps * 4, tat + 4, &blob));
            t->values = (const float *)blob;
            SKR_REQUIRE(skr_finite_all(t->values, values * comps), SKR_ERR_CORRUPT_SECTION, p,
                        rec.data);
            if (t->kind == SKP_TRACK_ROTATION) {
                for (v = 0; v < values; ++v)
                    SKR_REQUIRE(skr_unit_quat(t->values + 4 * v), SKR_ERR_CORRUPT_SECTION, p,
                                rec.data + 16 * v);
            }
        }
        o->duration = c.duration;
        o->sample_rate = c.sample_rate;
        o->frame_count = c.frame_count;
        o->flags = c.flags;
        o->root_joint = c.root_joint;
        o->track_count = c.track_count;
        o->tracks = tracks + c.first_track;
    }
    for (i = 1; i < p->count; ++i) {
        for (j = 0; j < i; ++j)
            SKR_REQUIRE(strcmp(out[i].name, out[j].name) != 0, SKR_ERR_CORRUPT_SECTION, p,
                        skr_record_at(p, i));
    }
    return SKR_OK;
}
