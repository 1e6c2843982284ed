/*
 * skc_retarget_name.c - motion without a map: each source channel drives
 * the target joint of the same name, keys copied unchanged
 * (skc_retarget_by_name in skc_retarget.h; docs/retarget-maps.md, "Without
 * a map: by name").
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pose.h"
#include "skc_retarget.h"
#include "skc_retarget_internal.h"
#include "skelpack.h"

static int copy_keys(void **dst, const void *src, size_t count, size_t size)
{
    *dst = NULL;
    if (!count) {
        return 0;
    }
    *dst = malloc(count * size);
    if (!*dst) {
        return -1;
    }
    memcpy(*dst, src, count * size);
    return 0;
}

static int name_taken(const skc_model *model, const skc_anim *made, size_t made_count,
                      const char *name)
{
    for (size_t i = 0; i < model->anim_count; ++i) {
        if (model->anims[i].name && strcmp(model->anims[i].name, name) == 0) {
            return 1;
        }
    }
    for (size_t i = 0; i < made_count; ++i) {
        if (made[i].name && strcmp(made[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

char *skc_retarget_unique_name(const skc_model *target, const skc_anim *made, size_t made_count,
                               const char *wanted, const char *file, size_t index)
{
    char buf[256];
    if (wanted && wanted[0] && !name_taken(target, made, made_count, wanted)) {
        return skc_strdup(wanted);
    }
    const char *base = file ? file : "";
    for (const char *s = base; *s; ++s) {
        if (*s == '/' || *s == '\\') {
            base = s + 1;
        }
    }
    size_t len = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base) {
        len = (size_t)(dot - base);
    }
    if (len == 0 || len > 200) {
        snprintf(buf, sizeof(buf), "anim%zu", index);
    } else {
        snprintf(buf, sizeof(buf), "%.*s", (int)len, base);
    }
    char stem[256];
    memcpy(stem, buf, sizeof(stem));
    for (int n = 2; name_taken(target, made, made_count, buf) && n < 100000; ++n) {
        snprintf(buf, sizeof(buf), "%.200s_%d", stem, n);
    }
    return skc_strdup(buf);
}

int skc_retarget_by_name(skc_model *target, const skc_model *source, const char *source_file,
                         skc_retarget_result *result, skc_logger *log)
{
    const char *file = source_file ? source_file : "";
    if (!target || !source) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, file,
                "skc_retarget_by_name: missing argument");
        return -1;
    }
    if (source->anim_count == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_UNKNOWN_CLIP, file,
                "the motion file has no animation");
        return -1;
    }
    size_t count = source->anim_count;
    skc_anim *made = calloc(count, sizeof(*made));
    skc_retarget_clip *infos = calloc(count, sizeof(*infos));
    size_t built = 0;
    size_t matched_total = 0;
    int rc = -1;
    if (!made || !infos) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        goto done;
    }
    for (size_t a = 0; a < count; ++a) {
        const skc_anim *sa = &source->anims[a];
        skc_anim *out = &made[a];
        built = a + 1;
        out->name = skc_retarget_unique_name(target, made, a, sa->name, file, a);
        out->duration = sa->duration;
        out->source_ticks_per_second = sa->source_ticks_per_second;
        out->ticks_per_second = sa->ticks_per_second;
        out->channels = calloc(sa->channel_count ? sa->channel_count : 1, sizeof(*out->channels));
        if (!out->name || !out->channels) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
        if (sa->name && strcmp(out->name, sa->name) != 0) {
            skc_log(log, SKC_LEVEL_INFO, SKC_MSG_DUPLICATE_CLIP, file,
                    "anim \"%s\" is named \"%s\": the model already has a clip \"%s\"", sa->name,
                    out->name, sa->name);
        }
        int root = -1, root_depth = 0;
        for (size_t c = 0; c < sa->channel_count; ++c) {
            const skc_channel *sc = &sa->channels[c];
            const char *jname = sc->joint < source->joint_count && source->joints[sc->joint].name
                                    ? source->joints[sc->joint].name
                                    : "";
            int tj = skc_model_find_joint(target, jname);
            if (tj < 0) {
                skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_ANIM_UNMATCHED_CHANNEL, file,
                        "anim \"%s\": channel \"%s\" matches no joint of the model; "
                        "its motion is dropped",
                        sa->name ? sa->name : "", jname);
                continue;
            }
            int dup = 0;
            for (size_t k = 0; k < out->channel_count; ++k) {
                dup |= out->channels[k].joint == (uint32_t)tj;
            }
            if (dup) {
                skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_ANIM_UNMATCHED_CHANNEL, file,
                        "anim \"%s\": a second channel for \"%s\" is ignored",
                        sa->name ? sa->name : "", jname);
                continue;
            }
            skc_channel *ch = &out->channels[out->channel_count++];
            ch->joint = (uint32_t)tj;
            if (copy_keys((void **)&ch->translation, sc->translation, sc->translation_count,
                          sizeof(*sc->translation)) ||
                copy_keys((void **)&ch->rotation, sc->rotation, sc->rotation_count,
                          sizeof(*sc->rotation)) ||
                copy_keys((void **)&ch->scale, sc->scale, sc->scale_count, sizeof(*sc->scale))) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
                goto done;
            }
            ch->translation_count = sc->translation_count;
            ch->rotation_count = sc->rotation_count;
            ch->scale_count = sc->scale_count;
            if (sc->translation_count) {
                int depth = skc_joint_depth(target, (size_t)tj);
                if (root < 0 || depth < root_depth) {
                    root = tj;
                    root_depth = depth;
                }
            }
        }
        matched_total += out->channel_count;
        infos[a].name = skc_strdup(out->name);
        infos[a].loop = -1;
        infos[a].root_joint = root >= 0 ? (uint32_t)root : SKP_NONE;
        infos[a].direction[2] = 1.0f;
        if (!infos[a].name) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            goto done;
        }
    }
    if (matched_total == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_NO_MATCH, file,
                "no channel of the motion file names a joint of the model; "
                "give a retarget map (--map)");
        goto done;
    }
    rc = skc_retarget_commit(target, made, count, result, infos, file, log);
    built = 0;

done:
    for (size_t i = 0; i < built; ++i) {
        skc_anim_free(&made[i]);
        skc_retarget_clip_free(&infos[i]);
    }
    free(made);
    free(infos);
    return rc;
}
