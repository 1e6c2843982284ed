/*
 * skc_retarget_result.c - the clip settings retargeting collects for after
 * the resample (skc_retarget_result, skc_retarget_apply), and moving made
 * anims onto the model (skc_retarget_internal.h).
 */
#include <stdlib.h>
#include <string.h>

#include "skc_retarget.h"
#include "skc_retarget_internal.h"
#include "skelpack.h"

void skc_retarget_clip_free(skc_retarget_clip *c)
{
    free(c->name);
}

void skc_retarget_result_free(skc_retarget_result *result)
{
    if (!result) {
        return;
    }
    for (size_t i = 0; i < result->clip_count; ++i) {
        skc_retarget_clip_free(&result->clips[i]);
    }
    free(result->clips);
    result->clips = NULL;
    result->clip_count = 0;
}

/* Move made[0..count) onto model->anims and infos onto result, or free all
 * of it when either allocation fails. */
int skc_retarget_commit(skc_model *model, skc_anim *made, size_t count, skc_retarget_result *result,
                        skc_retarget_clip *infos, const char *file, skc_logger *log)
{
    skc_anim *anims = realloc(model->anims, (model->anim_count + count) * sizeof(*anims));
    if (anims) {
        model->anims = anims;
    }
    skc_retarget_clip *clips = NULL;
    if (anims && result) {
        clips = realloc(result->clips, (result->clip_count + count) * sizeof(*clips));
        if (clips) {
            result->clips = clips;
        }
    }
    if (!anims || (result && !clips)) {
        for (size_t i = 0; i < count; ++i) {
            skc_anim_free(&made[i]);
            skc_retarget_clip_free(&infos[i]);
        }
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }
    memcpy(model->anims + model->anim_count, made, count * sizeof(*made));
    model->anim_count += count;
    if (result) {
        memcpy(result->clips + result->clip_count, infos, count * sizeof(*infos));
        result->clip_count += count;
    } else {
        for (size_t i = 0; i < count; ++i) {
            skc_retarget_clip_free(&infos[i]);
        }
    }
    return 0;
}

int skc_retarget_apply(skc_model *model, const skc_retarget_result *result, const char *file,
                       skc_logger *log)
{
    if (!model || !result) {
        return 0;
    }
    int rc = 0;
    for (size_t i = 0; i < result->clip_count; ++i) {
        const skc_retarget_clip *info = &result->clips[i];
        skc_clip *clip = NULL;
        for (size_t c = 0; c < model->clip_count; ++c) {
            if (model->clips[c].name && info->name &&
                strcmp(model->clips[c].name, info->name) == 0) {
                clip = &model->clips[c];
            }
        }
        if (!clip) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_CLIP_NOT_FOUND, file,
                    "retargeted clip \"%s\" was not resampled", info->name ? info->name : "");
            rc = -1;
            continue;
        }
        if (info->loop == 1) {
            clip->flags |= SKP_CLIP_LOOP;
        } else if (info->loop == 0) {
            clip->flags &= ~(uint32_t)SKP_CLIP_LOOP;
        }
        if (info->root_joint != SKP_NONE) {
            clip->root_joint = info->root_joint;
        }
    }
    return rc;
}
