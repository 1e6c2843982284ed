/*
 * skc_retarget_internal.h - what the retarget files share and nobody else
 * needs: releasing one clip's settings, and moving made anims onto the
 * model in one step (skc_retarget_result.c).
 */
#ifndef SKC_RETARGET_INTERNAL_H
#define SKC_RETARGET_INTERNAL_H

#include <stddef.h>

#include "skc_log.h"
#include "skc_model.h"
#include "skc_retarget.h"

/* Release what c owns (its name). */
void skc_retarget_clip_free(skc_retarget_clip *c);

/* Move made[0..count) onto the end of model->anims and infos[0..count) onto
 * result (NULL: infos are released), or, when memory runs out, release all
 * of them and report SKC_MSG_OUT_OF_MEMORY (file). Either way made and
 * infos no longer own anything. Returns 0 or -1. */
int skc_retarget_commit(skc_model *model, skc_anim *made, size_t count, skc_retarget_result *result,
                        skc_retarget_clip *infos, const char *file, skc_logger *log);

#endif /* SKC_RETARGET_INTERNAL_H */
