/*
 * skc_travel.h - travel for clips that walk in place: measured from the
 * feet, added to a root joint's translation keys, and recorded in META
 * (docs/retarget-maps.md, "Root motion and speed" and "Speed from the
 * feet").
 *
 * skc_retarget (a map's "speed": "auto" on a retargeted clip) and
 * skc_retarget_own (on the model's own clips) measure and add travel
 * through these; pack v1 has no speed field, so the values also travel as
 * META "clip.NAME.speed" and "clip.NAME.direction".
 */
#ifndef SKC_TRAVEL_H
#define SKC_TRAVEL_H

#include <stddef.h>

#include "skc_log.h"
#include "skc_map.h"
#include "skc_model.h"
#include "skc_retarget.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The velocity (target units per second, across up) at which the body must
 * travel for anim's feet (foot_count joints of model) to stand still while
 * they are on the floor; the median over 60 Hz samples with a foot down.
 * *used receives how many samples counted; with none (or no feet, or a
 * clip of no length) the velocity is 0. Returns 0, or -1 when out of
 * memory. */
int skc_travel_measure(const skc_model *model, const skc_anim *anim, const int *feet,
                       size_t foot_count, const float up[3], float out[3], size_t *used);

/* "speed": "auto" for one clip: measure anim on model from map's feet and
 * set info's has_speed, speed and direction (along clip's "direction" when
 * it gives one, never backwards; else the measured velocity's own). Notes
 * the result (SKC_MSG_MAP_SPEED_MEASURED, file where). Returns 0, or -1
 * after SKC_MSG_OUT_OF_MEMORY. */
int skc_travel_auto(const skc_model *model, const skc_anim *anim, const skc_map *map,
                    const skc_map_clip *clip, const char *where, skc_retarget_clip *info,
                    skc_logger *log);

/* Add speed * t * dir (model space) to joint j's translation keys in anim,
 * turned into the parent's frame at each key's time, with keys added at 0
 * and at the end (a channel is added if j has none). Returns 0, or -1 when
 * out of memory (anim may then have a new, empty channel). */
int skc_travel_add(const skc_model *model, skc_anim *anim, size_t j, const float dir[3],
                   double speed);

/* Add the META entries clip.NAME.speed and clip.NAME.direction of info to
 * target. Returns 0, or -1 when out of memory. */
int skc_travel_add_meta(skc_model *target, const skc_retarget_clip *info);

#ifdef __cplusplus
}
#endif

#endif /* SKC_TRAVEL_H */
