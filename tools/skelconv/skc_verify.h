/*
 * skc_verify.h - fidelity verification: how far a pack's clips, sampled
 * through the runtime, are from the source animation evaluated directly
 * through assimp (skelconv --verify; docs/verify.md explains what is
 * measured, how, and the default tolerances).
 *
 * Two parts:
 *
 *   skc_source_*   an independent evaluator of the source file's
 *                  animations (skc_source.c, one of the importer's
 *                  files, the only ones that see assimp). It reads the
 *                  aiNodeAnim keys itself, not the importer's skc_anim
 *                  keys, so a mistake in the
 *                  import or resampling path shows up as an error here.
 *   skc_verify     loads the pack, evaluates both sides at every original
 *                  key time and at the midpoints between consecutive key
 *                  times, and fills a report of max / 99th-percentile
 *                  errors per clip.
 *
 * Ownership: a skc_source is freed by skc_source_free; a report's strings
 * and arrays by skc_verify_report_free.
 */
#ifndef SKC_VERIFY_H
#define SKC_VERIFY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "skc_log.h"
#include "skc_pipeline.h"
#include "skc_verify_codec.h"
#include "skc_verify_mesh.h"
#include "skr.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the source, evaluated through assimp (skc_source.c) ----------------
 * Nodes are the file's whole node tree in pre-order, named as the importer
 * names them (a repeated name becomes "name.1", ...; an unnamed node
 * "node<N>"), so a pack joint is the node of the same name. Channels bind
 * to the first node of a name, as in assimp and the importer. Animations
 * are named as the importer names them ("anim<N>" for an empty name,
 * "name.1" for a repeat). Times are seconds: key ticks divided by the
 * ticks per second the importer would use (desc->ticks_per_second when
 * given, else the file's, else SKC_DEFAULT_TICKS_PER_SECOND, snapped to a
 * whole number within 0.01%). */
typedef struct skc_source skc_source;

/* What a channel animates (skc_source_anim_kinds). */
#define SKC_SOURCE_TRANSLATION 1u
#define SKC_SOURCE_ROTATION 2u
#define SKC_SOURCE_SCALE 4u

/* Import path (node tree and animations only). NULL after an error was
 * reported (FILE_NOT_FOUND, FILE_UNSUPPORTED, ... as skc_import_file). */
skc_source *skc_source_open(const char *path, const skc_import_desc *desc, skc_logger *log);
void skc_source_free(skc_source *src);

size_t skc_source_node_count(const skc_source *src);
const char *skc_source_node_name(const skc_source *src, size_t node);
int32_t skc_source_node_parent(const skc_source *src, size_t node);    /* -1 for the root */
int32_t skc_source_find_node(const skc_source *src, const char *name); /* -1 if none */

size_t skc_source_anim_count(const skc_source *src);
const char *skc_source_anim_name(const skc_source *src, size_t anim);
/* Seconds, by the importer's rule: the file's duration, or the last key
 * when keys run past it. */
double skc_source_anim_duration(const skc_source *src, size_t anim);
/* SKC_SOURCE_* bits for the channel of anim that drives node; 0 if none. */
unsigned skc_source_anim_kinds(const skc_source *src, size_t anim, size_t node);

/* The union of the original key times of every channel of anim, in
 * seconds, clamped into [0, duration], ascending, times within 1e-6 s merged
 * (FBX float key times differ by millionths of a tick between channels); 0 and
 * the duration are always included. *out is from malloc (caller frees).
 * Returns 0, or -1 for a bad argument or out of memory. */
int skc_source_key_times(const skc_source *src, size_t anim, double **out, size_t *count);

/* Every node at time seconds of anim (anim -1: the bind pose, the nodes'
 * own transformations). Each channel's keys are found by time (the pair
 * with k[i-1] < t <= k[i]; before the first key the first, after the last
 * the last), positions and scales lerped, rotations slerped by assimp's
 * aiQuaternionInterpolate; kinds a channel lacks, and nodes without a
 * channel, keep their node transformation. local (node_count entries) gets
 * local TRS, global (16 floats per node, column-major) model-space
 * matrices; either may be NULL. Returns 0, or -1 for a bad argument or out
 * of memory. */
int skc_source_eval(const skc_source *src, int anim, double seconds, skr_transform *local,
                    float *global);

/* ---- verification ------------------------------------------------------- */

typedef enum skc_verify_metric {
    SKC_VERIFY_POSITION = 0, /* joint position error */
    SKC_VERIFY_ROTATION = 1, /* joint model-space rotation error, degrees */
    SKC_VERIFY_VERTEX = 2,   /* ACL-style virtual vertices near each joint */
    SKC_VERIFY_SKIN = 3,     /* skinned mesh vertex positions */
    SKC_VERIFY_METRIC_COUNT = 4
} skc_verify_metric;

/* Tolerances on the maximum error. Position, vertex and skin are percent of
 * the model's height; rotation is degrees. In a desc, 0 means the default
 * (skc_verify_default_limits). */
typedef struct skc_verify_limits {
    double value[SKC_VERIFY_METRIC_COUNT];
} skc_verify_limits;

/* The defaults at key times (between = 0) or between them (between = 1). */
skc_verify_limits skc_verify_default_limits(int between);

/* Metric names as the CLI and JSON use them: "position", "rotation",
 * "vertex", "skin". */
const char *skc_verify_metric_name(skc_verify_metric metric);

/* Parse a --tolerance argument into keys and between: a comma-separated
 * list of NAME=VALUE, NAME a metric name, alone (both kinds of time) or
 * prefixed "keys." or "between."; VALUE a number > 0, percent of the
 * height for position, vertex and skin (a trailing '%' is allowed),
 * degrees for rotation. Fields not named are left as they are. Returns 0,
 * or -1 with a message of at most error_size bytes in error. */
int skc_verify_parse_tolerance(const char *text, skc_verify_limits *keys,
                               skc_verify_limits *between, char *error, size_t error_size);

/* One --anim motion file and its --map (NULL: applied by joint name). */
typedef struct skc_verify_anim {
    const char *path;
    const char *map;
} skc_verify_anim;

/* Zero is default:
 *   own_map NULL              -> the model's own clips as the file has them
 *   anims NULL / anim_count 0 -> only the model's own animations
 *   ticks_per_second 0        -> the pack's META "option" ticks-per-second=N
 *                                when the bake recorded one, else as the
 *                                importer (see above); it applies to the
 *                                model only, as in the bake
 *   units_per_metre 0         -> guessed from the model's height
 *   keys, between             -> each 0 value: the default tolerance */
typedef struct skc_verify_desc {
    const char *pack;  /* the pack to check (required) */
    const char *model; /* the source model it was baked from (required) */
    /* The --map given before any --anim (docs/retarget-maps.md, "Maps for
     * the model's own clips"). It is applied to the importer's model of
     * desc->model as in the bake (skc_map_validate_own, skc_retarget_own):
     * its renames name the pack clips, and the travel it adds to a clip
     * (speed * t * direction on the root joint) is added to the source's
     * model-space positions of that joint and every node below it before
     * they are compared, so everything else is compared as strictly as a
     * clip without travel. The pack META clip.NAME.speed and
     * clip.NAME.direction must agree with that travel. */
    const char *own_map;
    const skc_verify_anim *anims; /* --anim motion files, in bake order */
    size_t anim_count;
    double ticks_per_second;
    double units_per_metre; /* model units in a metre; sets the 3 cm of the
                               virtual vertices */
    skc_verify_limits keys;
    skc_verify_limits between;
} skc_verify_desc;

typedef enum skc_verify_kind {
    SKC_VERIFY_KIND_INVALID = 0,
    SKC_VERIFY_KIND_OWN = 1,     /* the model's own animation: every joint, every metric */
    SKC_VERIFY_KIND_BY_NAME = 2, /* --anim without a map: every joint, every metric */
    SKC_VERIFY_KIND_MAPPED = 3   /* --anim with --map: mapped joints' rotations only */
} skc_verify_kind;

typedef struct skc_verify_stat {
    size_t count; /* values measured; 0: not measured */
    double max;   /* model units (rotation: degrees) */
    double p99;   /* nearest-rank 99th percentile */
} skc_verify_stat;

typedef struct skc_verify_clip {
    char *name; /* the pack's clip */
    skc_verify_kind kind;
    char *source;         /* file the motion came from */
    char *anim;           /* that file's animation name */
    double duration;      /* pack clip, seconds */
    double sample_rate;   /* pack clip, Hz */
    size_t key_times;     /* times evaluated at source keys */
    size_t between_times; /* midpoints evaluated */
    size_t joint_count;   /* joints compared */
    /* Own clips only: the travel desc->own_map adds (has_travel), and
     * whether the pack's META agrees with it (travel_meta_mismatch: META
     * clip.NAME.speed / direction missing, different, or present for a clip
     * the map gives no travel; it fails the clip, SKC_MSG_VERIFY_TRAVEL_MISMATCH). */
    int has_travel;
    double speed;       /* model units per second */
    float direction[3]; /* unit, model space */
    char *travel_joint; /* the joint carrying it (NULL without travel) */
    int travel_meta_mismatch;
    skc_verify_stat keys[SKC_VERIFY_METRIC_COUNT];
    skc_verify_stat between[SKC_VERIFY_METRIC_COUNT];
    int within_tolerance; /* every measured max within its tolerance */
    int pass;             /* within_tolerance and no travel_meta_mismatch */
} skc_verify_clip;

typedef struct skc_verify_report {
    char *pack;
    char *model;
    double height;            /* model units: largest extent of the bind-pose
                                 mesh bounds, or of the joints without meshes */
    int height_from_skeleton; /* 1 when there are no meshes */
    double units_per_metre;
    int units_guessed;       /* 1 when units_per_metre came from height */
    double vertex_distance;  /* 3 cm in model units */
    double ticks_per_second; /* for the model's keys: desc's, else the pack's
                                META option, else 0 (the importer's rule) */
    skc_verify_limits keys;  /* tolerances used */
    skc_verify_limits between;
    /* What the pack's compressed clips may add, added to each default
     * tolerance (not to one --tolerance gave): skc_verify_codec.h */
    skc_verify_codec_allowance allowance;
    skc_verify_clip *clips;
    size_t clip_count;
    char **unverified; /* pack clips no source explains */
    size_t unverified_count;
    int pass; /* every clip verified and within tolerance (1 for no clips), meshes.pass and
                 codec.pass */
    skc_verify_meshes meshes; /* the meshes against the source (skc_verify_mesh.h) */
    skc_verify_codec codec;   /* compressed clips against a lossless bake (skc_verify_codec.h) */
} skc_verify_report;

/* Check desc->pack against its sources. Returns 0 when the check ran (then
 * see report->pass; the report is filled and must be freed), -1 after an
 * error was reported (unreadable pack or source, bad map, a bad desc
 * value; then report is zeroed). A pack clip without a source is listed in
 * unverified with a warning (SKC_MSG_VERIFY_NO_SOURCE) and fails the check;
 * a source animation the pack lacks is an error
 * (SKC_MSG_VERIFY_CLIP_MISSING). Pack joints that are not nodes of the
 * model are warnings (SKC_MSG_VERIFY_JOINT_MISSING), a META source naming
 * another file too (SKC_MSG_VERIFY_OTHER_SOURCE). */
int skc_verify(const skc_verify_desc *desc, skc_verify_report *report, skc_logger *log);

/* A readable table per clip, or (json) one JSON document. */
void skc_verify_print(const skc_verify_report *report, FILE *out, int json);

void skc_verify_report_free(skc_verify_report *report);

#ifdef __cplusplus
}
#endif

#endif /* SKC_VERIFY_H */
