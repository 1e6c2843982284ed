/*
 * skc_retarget.h - motion from another file onto the character.
 *
 * Sits between import and resample. Given the character (target) and a
 * motion file imported as its own model (source), it appends skc_anim
 * entries to target->anims whose channels drive target joints, with keys in
 * seconds; skc_resample then turns them into clips like any other anim.
 *
 *   skelconv MODEL [--map OWN.json] [--anim FILE [--map MAP.json]]...
 *
 *     skc_import_file(MODEL) -> target
 *     own = skc_map_load(OWN); skc_map_validate_own(own, target)
 *     skc_retarget_own(target, own, MODEL, &result)        (a map before any --anim)
 *     for each --anim FILE, with the --map after it if any:
 *         map = skc_map_load(MAP)                (first: typos before a long import)
 *         skc_import_file(FILE) -> source
 *         skc_map_validate(map, target, source)
 *         skc_retarget(target, source, map, FILE, &result)     (with a map)
 *         skc_retarget_by_name(target, source, FILE, &result)  (without)
 *         skc_model_free(source); skc_map_free(map)
 *     skc_process(target); skc_resample(target)
 *     skc_retarget_apply(target, &result)   loop flags and root joints
 *     skc_retarget_result_free(&result)
 *
 * (tools/skelconv/skelconv_main.c does exactly this.) One file each:
 * skc_retarget.c applies a map, skc_retarget_name.c applies by name,
 * skc_retarget_own.c the model's own clips, skc_retarget_result.c keeps the
 * clip settings and applies them. A clip's "speed": "auto" is measured on
 * the target after the clip is built, from the map's "feet"
 * (docs/retarget-maps.md, "Speed from the feet"), then added like a given
 * speed (skc_travel.h).
 *
 * Clip settings wait in a skc_retarget_result because skc_anim has no field
 * for them; skc_retarget_apply copies them onto the resampled clips of the
 * same name. A clip's "speed" travels as META "clip.NAME.speed" (target
 * units per second) and "clip.NAME.direction" ("x y z", target model space),
 * added to target->meta by skc_retarget, because pack v1 has no speed field.
 *
 * The math (docs/retarget-maps.md, "How motion is transferred"): with G the
 * model-space rotation of a bone, 0 its rest pose, C the map's
 * source_rotation and A the rest alignment of the bone,
 *     G_target(t) = C G_source(t) G_source0^-1 C^-1 A G_target0 O
 *     local_target(t) = G_target_parent(t)^-1 G_target(t)
 * where G_target_parent(t) is the parent's actual pose at t (mapped, from
 * the base clip, or bind) and O the bone's "offset".
 */
#ifndef SKC_RETARGET_H
#define SKC_RETARGET_H

#include <stddef.h>
#include <stdint.h>

#include "skc_log.h"
#include "skc_map.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What skc_retarget_apply sets on the clip of the same name. */
typedef struct skc_retarget_clip {
    char *name;
    int loop;            /* 1 sets SKP_CLIP_LOOP, 0 clears it, -1 leaves it */
    uint32_t root_joint; /* joint carrying the travel, or SKP_NONE (leaves it) */
    int has_speed;
    float speed;        /* target units per second */
    float direction[3]; /* unit, target model space */
} skc_retarget_clip;

typedef struct skc_retarget_result {
    skc_retarget_clip *clips;
    size_t clip_count;
} skc_retarget_result;

/* Append one anim per map clip to target->anims. map must have passed
 * skc_map_validate against these two models. source_file names the motion
 * file in messages. result (may be NULL) receives each clip's settings; on
 * success entries are appended to it, on failure it is unchanged.
 * Reports SKC_MSG_TOO_MANY_FRAMES, SKC_MSG_OUT_OF_MEMORY; returns 0 or -1
 * (then target->anims is as before). */
int skc_retarget(skc_model *target, const skc_model *source, const skc_map *map,
                 const char *source_file, skc_retarget_result *result, skc_logger *log);

/* Without a map: each source channel drives the target joint of the same
 * name, its keys copied unchanged (local rotation, translation, scale), one
 * anim per source anim under the source anim's name. Channels whose joint
 * the target lacks are reported, one SKC_MSG_ANIM_UNMATCHED_CHANNEL warning
 * each; no match at all is SKC_MSG_MAP_NO_MATCH (error); a name the target's
 * anims already use is SKC_MSG_DUPLICATE_CLIP (error). The root joint of
 * each result entry is the topmost matched joint with translation keys;
 * loop is left as the resampler decides (-1). Returns 0 or -1. */
int skc_retarget_by_name(skc_model *target, const skc_model *source, const char *source_file,
                         skc_retarget_result *result, skc_logger *log);

/* A clip name for anim `index` of motion file `file`: wanted, if neither
 * an anim of target nor one of made[0..made_count) has it; else the file's
 * base name without its extension ("anim" and the index when that is empty
 * or longer than 200 characters), then that with _2, _3, ... until free
 * (FBX files often all call their take "Take 001"). wanted may be NULL.
 * malloc'ed; NULL when out of memory. skc_retarget_by_name names its clips
 * so, and the map suggestion (skc_automap.h) its clip. */
char *skc_retarget_unique_name(const skc_model *target, const skc_anim *made, size_t made_count,
                               const char *wanted, const char *file, size_t index);

/* For a map given before any --anim (skelconv MODEL --map MAP.json): set
 * the model's own clips' speed, direction, loop and name. map must have
 * passed skc_map_validate_own against model. A clip with "speed" gets
 * speed * t * direction (its part across the map's "up", normalised) added
 * to the translation keys of the root joint: "root" if the map gives one,
 * else the joint skc_resample will pick (the topmost whose translation
 * moves in any clip), converted into its parent's frame at each key, with
 * keys added at 0 and at the end; it also gets the clip.NAME.speed and
 * clip.NAME.direction META entries of skc_retarget. result (may be NULL)
 * receives one entry per map clip (loop, and the root joint for clips with
 * speed) for skc_retarget_apply. file names the model in messages about the
 * map's use. Returns 0 or -1 (SKC_MSG_MAP_BAD_VALUE for a direction along
 * up, SKC_MSG_OUT_OF_MEMORY). The measured "auto" speeds are notes
 * (SKC_MSG_MAP_SPEED_MEASURED). skc_verify calls it too, on its own import
 * of the model, to learn each clip's travel (result's speed, direction and
 * root joint) and add it to the source it compares against. */
int skc_retarget_own(skc_model *model, const skc_map *map, const char *file,
                     skc_retarget_result *result, skc_logger *log);

/* After skc_resample: set loop flag and root joint on model->clips named in
 * result. A missing clip is SKC_MSG_CLIP_NOT_FOUND (error). Returns 0 or -1. */
int skc_retarget_apply(skc_model *model, const skc_retarget_result *result, const char *file,
                       skc_logger *log);

void skc_retarget_result_free(skc_retarget_result *result);

#ifdef __cplusplus
}
#endif

#endif /* SKC_RETARGET_H */
