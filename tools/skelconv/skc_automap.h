/*
 * skc_automap.h - a retarget map found automatically:
 *
 *   skelconv --suggest-map MODEL MOTION [-o MAP.json] [-v]
 *
 * Both files are read as bodies (skc_body.h: limbs and torso from
 * topology, rest-pose geometry and names, sides from geometry). Then:
 *
 *   - axes: source_rotation turns the source's up and facing onto the
 *     target's (a Z-up file, one facing -Z);
 *   - pairs: the joints that are the same part on the same side (of the
 *     body, not of the name: a mirrored file's "lhip" is the right leg);
 *     spine and neck joints by how far up the spine they are, one to one
 *     and in order; fingers by finger and segment;
 *   - checks: a pair is kept only when the evidence agrees: names do not
 *     say another part on either side, the pair keeps the skeletons' order
 *     (a bone above another in the target is above it in the source), the
 *     rest directions are alike (turned through source_rotation; arms may
 *     differ, T-pose against A-pose) and the bones' lengths are in
 *     proportion to the legs. Anything else is left out and listed, with
 *     the reason: a wrong arm is worse than a missing one;
 *   - settings: the hips are the root ("translation": "scaled", with the
 *     height ratio of the two hips above their feet), torso bones turn by
 *     "rest": "delta" (their rest shapes follow the body), limbs "align"
 *     (T-pose against A-pose), "feet" are the target's toes (else its
 *     feet), and a clip named after the motion file gets "speed": "auto"
 *     when the motion walks in place.
 *
 * skc_automap_write renders the result as map JSON in the schema of
 * docs/retarget-maps.md, with a "comment" on the map and on every pair that
 * says why and how sure; skc_automap_report prints the two skeletons side by
 * side with the pairs (-v).
 *
 * Ownership: a skc_automap owns everything in it; skc_automap_free
 * releases it.
 */
#ifndef SKC_AUTOMAP_H
#define SKC_AUTOMAP_H

#include <stddef.h>
#include <stdio.h>

#include "skc_body.h"
#include "skc_log.h"
#include "skc_map.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum skc_automap_sure {
    SKC_AUTOMAP_SURE_NONE = 0,
    SKC_AUTOMAP_SURE_MEDIUM = 1, /* structure and geometry agree; one name says nothing */
    SKC_AUTOMAP_SURE_HIGH = 2    /* structure, geometry and both names agree */
} skc_automap_sure;

typedef struct skc_automap_pair {
    int target, source; /* joint indices */
    skc_part part;
    skc_side side;
    int index;
    skc_automap_sure sure;
    skc_map_rest rest;  /* SKC_MAP_REST_DELTA for the torso, DEFAULT (align) for limbs */
    int is_root;        /* translation "scaled" */
    float rest_degrees; /* between the two rest directions, through source_rotation; -1 if
                           the bone has none */
    char why[320];
} skc_automap_pair;

/* A bone of one side that no pair takes, and why (joint -1 on the other). */
typedef struct skc_automap_unpaired {
    int target, source; /* one of them is -1 unless a checked pair was refused */
    skc_part part;
    skc_side side;
    char why[200];
} skc_automap_unpaired;

typedef struct skc_automap_desc {
    const char *target_file; /* for messages and the comment */
    const char *source_file; /* also names the clip */
} skc_automap_desc;

typedef struct skc_automap {
    const skc_model *target_model;
    const skc_model *source_model;
    char *target_file, *source_file;
    skc_body target, source;
    skc_automap_pair *pairs;
    size_t pair_count;
    skc_automap_unpaired *left_out; /* parts found on one side only, and refused pairs */
    size_t left_out_count;
    float source_rotation[4]; /* quaternion, source model space -> target's */
    float euler[3];           /* the same as the map's degrees */
    int has_rotation;
    double height_ratio;
    int feet[2];
    size_t foot_count;
    int in_place;       /* the motion does not travel: "speed": "auto" */
    float source_speed; /* the motion's own travel, source leg lengths per second */
    char **clip_names;  /* one per source anim, named after the motion file */
    size_t clip_count;
} skc_automap;

/* Suggest a map from source (the motion file's model) to target (the
 * character). Reports SKC_MSG_SUGGEST_NO_BODY (naming the file whose
 * skeleton has no legs and hips that can be found), SKC_MSG_FILE_EMPTY (a
 * motion file without animation), SKC_MSG_OUT_OF_MEMORY; notes
 * SKC_MSG_SUGGEST_MIRRORED for a file whose names put left on the right,
 * and warns SKC_MSG_SUGGEST_LEFT_OUT for every bone found on both sides but
 * not paired. Returns 0 (out filled) or -1. */
int skc_automap_suggest(const skc_model *target, const skc_model *source,
                        const skc_automap_desc *desc, skc_automap *out, skc_logger *log);

void skc_automap_free(skc_automap *map);

/* The map as JSON text (NUL-terminated, malloc'ed, *size without the NUL),
 * in the schema of docs/retarget-maps.md. Returns 0, or -1 when out of
 * memory. */
int skc_automap_write(const skc_automap *map, char **text, size_t *size);

/* Read text (from skc_automap_write) back as a map and check it against
 * both models, as the bake will: SKC_MSG_SELF_CHECK_FAILED with the first
 * problem when it does not pass (a bug; nothing is written then). Returns 0
 * or -1. */
int skc_automap_check(const skc_automap *map, const char *text, size_t size, skc_logger *log);

/* The two skeletons side by side: each target joint with the part found
 * and the source joint paired with it, then the source joints nobody took,
 * then the evidence for axes and sides. */
void skc_automap_report(const skc_automap *map, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* SKC_AUTOMAP_H */
