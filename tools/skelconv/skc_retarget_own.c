/*
 * skc_retarget_own.c - a map given before any --anim: speed, direction,
 * loop and name of the model's own clips (skc_retarget_own in
 * skc_retarget.h; docs/retarget-maps.md, "Maps for the model's own
 * clips").
 */
#include <stdlib.h>
#include <string.h>

#include "skc_pose.h"
#include "skc_retarget.h"
#include "skc_retarget_internal.h"
#include "skc_travel.h"
#include "skelpack.h"

/* The joint skc_resample makes the model's root-motion joint (see
 * tools/skelconv/README.md): the topmost joint (least deep, then lowest
 * index) whose translation keys move in any anim; failing that the topmost
 * with translation keys, then the topmost animated joint, then joint 0. */
static int own_default_root(const skc_model *model)
{
    int best[3] = {-1, -1, -1};
    int depth[3] = {0, 0, 0};
    for (size_t a = 0; a < model->anim_count; ++a) {
        const skc_anim *anim = &model->anims[a];
        for (size_t c = 0; c < anim->channel_count; ++c) {
            const skc_channel *ch = &anim->channels[c];
            if (ch->joint >= model->joint_count) {
                continue;
            }
            int moves = 0;
            for (size_t k = 1; k < ch->translation_count; ++k) {
                for (int i = 0; i < 3; ++i) {
                    moves |= ch->translation[k].value[i] != ch->translation[0].value[i];
                }
            }
            int level = moves ? 0 : ch->translation_count ? 1 : 2;
            int d = skc_joint_depth(model, ch->joint);
            for (int l = level; l < 3; ++l) {
                if (best[l] < 0 || d < depth[l] || (d == depth[l] && (int)ch->joint < best[l])) {
                    best[l] = (int)ch->joint;
                    depth[l] = d;
                }
            }
        }
    }
    for (int l = 0; l < 3; ++l) {
        if (best[l] >= 0) {
            return best[l];
        }
    }
    return model->joint_count ? 0 : -1;
}

int skc_retarget_own(skc_model *model, const skc_map *map, const char *file,
                     skc_retarget_result *result, skc_logger *log)
{
    const char *where = map && map->path ? map->path : file ? file : "";
    if (!model || !map) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, where, "skc_retarget_own: missing argument");
        return -1;
    }
    for (size_t i = 0; i < map->clip_count; ++i) {
        if (map->clips[i].source_anim < 0 ||
            (size_t)map->clips[i].source_anim >= model->anim_count || !map->clips[i].name) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, where,
                    "skc_retarget_own: the map was not validated against this model");
            return -1;
        }
    }
    const size_t count = map->clip_count;
    const int root = map->target_root_joint >= 0 ? map->target_root_joint : own_default_root(model);
    skc_retarget_clip *infos = calloc(count ? count : 1, sizeof(*infos));
    char **names = calloc(count ? count : 1, sizeof(*names));
    int rc = -1;
    if (!infos || !names) {
        goto oom;
    }
    /* Everything that can fail for memory first, so that the model is
     * changed only once nothing else can go wrong... */
    for (size_t i = 0; i < count; ++i) {
        const skc_map_clip *c = &map->clips[i];
        infos[i].name = skc_strdup(c->name);
        names[i] = skc_strdup(c->name);
        if (!infos[i].name || !names[i]) {
            goto oom;
        }
        infos[i].loop = c->loop ? 1 : 0;
        infos[i].root_joint = SKP_NONE;
        infos[i].direction[2] = 1.0f;
        if (c->speed_auto && root >= 0) {
            if (skc_travel_auto(model, &model->anims[c->source_anim], map, c, where, &infos[i],
                                log) != 0) {
                goto done;
            }
            infos[i].root_joint = (uint32_t)root;
        } else if (c->has_speed && root >= 0) {
            float dir[3];
            skc_v3_horizontal(dir, c->direction, map->up);
            float len = skc_v3_len(dir);
            if (!(len > 1e-6f)) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_BAD_VALUE, where,
                        "clips[%zu].direction: points along \"up\"; travel must be across it", i);
                goto done;
            }
            skc_v3_scale(infos[i].direction, dir, 1.0f / len);
            infos[i].has_speed = 1;
            infos[i].speed = (float)c->speed;
            infos[i].root_joint = (uint32_t)root;
        }
    }
    skc_retarget_clip *grown = NULL;
    if (result) {
        grown = realloc(result->clips, (result->clip_count + count) * sizeof(*grown));
        if (!grown) {
            goto oom;
        }
        result->clips = grown;
    }
    /* ...except the travel, which would be hard to take back: a failure
     * there leaves a model the caller must discard anyway. */
    for (size_t i = 0; i < count; ++i) {
        skc_anim *anim = &model->anims[map->clips[i].source_anim];
        if (infos[i].has_speed &&
            skc_travel_add(model, anim, (size_t)root, infos[i].direction, infos[i].speed) != 0) {
            goto oom;
        }
        if (infos[i].has_speed && skc_travel_add_meta(model, &infos[i]) != 0) {
            goto oom;
        }
    }
    for (size_t i = 0; i < count; ++i) {
        skc_anim *anim = &model->anims[map->clips[i].source_anim];
        free(anim->name);
        anim->name = names[i];
        names[i] = NULL;
    }
    if (result) {
        memcpy(result->clips + result->clip_count, infos, count * sizeof(*infos));
        result->clip_count += count;
        memset(infos, 0, count * sizeof(*infos));
    }
    rc = 0;
    goto done;

oom:
    skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, where, "out of memory");
done:
    for (size_t i = 0; infos && names && i < count; ++i) {
        skc_retarget_clip_free(&infos[i]);
        free(names[i]);
    }
    free(infos);
    free(names);
    return rc;
}
