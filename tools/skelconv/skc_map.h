/*
 * skc_map.h - retarget maps: which bones of a motion file drive which bones
 * of the character, and which clips come out (docs/retarget-maps.md is the
 * schema; this header is the C view of it).
 *
 * Two steps, because a map is read before the files it names are:
 *
 *   skc_map_load      reads and type-checks the JSON; knows no skeleton.
 *   skc_map_validate  checks every name against the two models: bones on
 *                     either side, the source anims, the base clips.
 *
 * skc_retarget (skc_retarget.h) then applies a validated map. Every message
 * names the map file (as given to skc_map_load) and the key at fault, e.g.
 * "bones.lThigh: expected a string or object", with a stable id from the
 * 900 group of skc_log.h.
 *
 * Ownership: a skc_map owns all its strings; skc_map_free releases it.
 */
#ifndef SKC_MAP_H
#define SKC_MAP_H

#include <stddef.h>

#include "skc_log.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SKC_MAP_VERSION 1

/* What a mapped bone's local translation becomes (see the schema). */
typedef enum skc_map_translation {
    SKC_MAP_TRANSLATION_DEFAULT =
        0,                         /* the map's default: "scaled" for the root, "none" for others */
    SKC_MAP_TRANSLATION_NONE = 1,  /* the target's own: base clip, else bind pose */
    SKC_MAP_TRANSLATION_FIRST = 2, /* "all" at the clip's first frame, held */
    SKC_MAP_TRANSLATION_ALL = 3,   /* the source's, converted by unit_scale */
    SKC_MAP_TRANSLATION_SCALED = 4 /* the source's, scaled to the target's proportions */
} skc_map_translation;

/* How a mapped bone's rotation relates the two rest poses. */
typedef enum skc_map_rest {
    SKC_MAP_REST_DEFAULT = 0, /* the map's default: align */
    SKC_MAP_REST_ALIGN = 1,   /* point the same model-space way as the source bone */
    SKC_MAP_REST_DELTA = 2,   /* target rest + the source's model-space change from its rest */
    SKC_MAP_REST_COPY = 3     /* the source's local rotation, unchanged */
} skc_map_rest;

typedef struct skc_map_bone {
    char *target; /* target joint name (the key in "bones") */
    char *source; /* source joint name */
    skc_map_translation translation;
    skc_map_rest rest;
    int has_offset;
    float offset[4]; /* quaternion from "offset" (euler degrees), bone-local */
    /* Filled by skc_map_validate: */
    int target_joint;
    int source_joint;
} skc_map_bone;

typedef struct skc_map_clip {
    char *name;      /* NULL: the source anim's name */
    char *anim_name; /* source anim by name; NULL when by index or the only one */
    int anim_index;  /* -1 unless given as a number */
    int has_start, has_end;
    double start, end; /* seconds of the source anim */
    int loop;          /* 1 default */
    char *base;        /* target anim for bones the map leaves out; NULL: bind pose */
    int has_base_start, has_base_end;
    double base_start, base_end; /* seconds of base that loop under the clip; whole base */
    int has_speed;
    double speed;       /* target units per second */
    int speed_auto;     /* "speed": "auto": measured from the map's feet
                           (has_speed is 0 until skc_retarget measures) */
    int has_direction;  /* "direction" given; else auto measures it too */
    float direction[3]; /* target model space; default 0 0 1 */
    /* Filled by skc_map_validate: */
    int source_anim; /* index into source->anims */
    int base_anim;   /* index into target->anims, or -1 */
} skc_map_clip;

typedef struct skc_map {
    char *path; /* as given to skc_map_load; used in messages */
    skc_map_bone *bones;
    size_t bone_count;
    skc_map_clip *clips; /* none: one clip per source anim (skc_map_validate fills) */
    size_t clip_count;
    char *target_root;               /* NULL: found by skc_map_validate */
    char *source_root;               /* NULL: the source bone mapped to the target root */
    int auto_match;                  /* map same-named bones not listed in "bones" */
    skc_map_rest rest;               /* default for bones */
    skc_map_translation translation; /* default for non-root bones ("none" when DEFAULT) */
    double unit_scale;               /* source units -> target units, for "all"/"first"; 1 */
    int has_height_ratio;
    double height_ratio;      /* for "scaled"; auto from the rest poses */
    float source_rotation[4]; /* source model space -> target model space */
    float up[3];              /* target model space up, unit; default 0 1 0 */
    char **feet;              /* target joints that plant on the floor, for
                                 "speed": "auto" */
    size_t foot_count;
    /* Filled by skc_map_validate: */
    int *foot_joints;      /* foot_count target joint indices */
    int target_root_joint; /* -1 if no bone is mapped */
    int source_root_joint;
    int clips_implicit; /* 1 when clips were made from the source anims */
} skc_map;

/* Read and type-check a map file. Reports SKC_MSG_FILE_NOT_FOUND,
 * SKC_MSG_MAP_SYNTAX (with line and column), SKC_MSG_MAP_TYPE,
 * SKC_MSG_MAP_UNKNOWN_KEY, SKC_MSG_MAP_DUPLICATE_KEY, SKC_MSG_MAP_BAD_VALUE,
 * SKC_MSG_MAP_DUPLICATE_BONE
 * (a target key given twice) and returns NULL on any error. */
skc_map *skc_map_load(const char *path, skc_logger *log);

/* As skc_map_load, from text in memory; name is used in messages. */
skc_map *skc_map_parse(const char *text, size_t size, const char *name, skc_logger *log);

void skc_map_free(skc_map *map);

/* Resolve every name in map against target (the character) and source (the
 * motion file's model). Reports SKC_MSG_MAP_UNKNOWN_BONE (with close names),
 * SKC_MSG_MAP_DUPLICATE_BONE (a source bone used twice),
 * SKC_MSG_MAP_UNKNOWN_CLIP, SKC_MSG_DUPLICATE_CLIP (an output name already
 * taken), SKC_MSG_MAP_NO_MATCH, and warns SKC_MSG_MAP_UNUSED_BONE for
 * animated source bones nothing uses. Fills the "Filled by" fields and,
 * with auto_match, adds the matched bones. Returns 0, or -1 after errors. */
int skc_map_validate(skc_map *map, const skc_model *target, const skc_model *source,
                     skc_logger *log);

/* For a map given before any --anim: it sets speed, direction and loop of
 * the model's own clips and maps no bones. Checks that it has no "bones",
 * "auto_match" or "root.source"; that "clips" is not empty; that each clip
 * names one of model's anims ("anim" by name or index, else "name", else
 * the only one) and none twice; that no clip gives "start", "end" or "base"
 * (SKC_MSG_MAP_BAD_VALUE); that "root", if given, is a joint of model; and
 * that a "name" given with "anim" (a rename) is not taken. Fills
 * clips[].source_anim (an index into model->anims), clips[].name (the
 * clip's final name) and target_root_joint (-1 unless "root" is given).
 * Returns 0, or -1 after errors. */
int skc_map_validate_own(skc_map *map, const skc_model *model, skc_logger *log);

/* Euler angles in degrees to a quaternion: about x first, then y, then z
 * (q = qz * qy * qx), the convention of the map's "offset" and
 * "source_rotation". */
void skc_map_euler_to_quat(float out[4], const float degrees[3]);

#ifdef __cplusplus
}
#endif

#endif /* SKC_MAP_H */
