/*
 * skc_verify_codec.h - --verify's codec part: each compressed clip of a pack
 * against the same clip of a lossless bake of the same sources, in the
 * codec's own metric (skc_anim_error.h), so the report shows what the
 * encoder promised: an error within compression.max_error, measured at
 * virtual vertices compression.shell from every joint through the
 * hierarchy, the maximum over every sample and the midpoint between each
 * two (docs/compression.md, docs/verify.md).
 *
 * The reference is baked by skc_bake with the settings the pack's META
 * records (rate, ticks per second) and the sources and maps --verify was
 * given, with --lossless, into a temporary directory that is removed
 * again; both packs are sampled through the runtime (skc_clip_error).
 */
#ifndef SKC_VERIFY_CODEC_H
#define SKC_VERIFY_CODEC_H

#include <stddef.h>
#include <stdio.h>

#include "skc_bake.h"
#include "skc_log.h"
#include "skr.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_verify_codec_clip {
    char *name;
    double error;        /* model units, at samples and midpoints; -1: not measured (no
                            source given explains the clip) */
    double stored_error; /* what the writer recorded (skr_clip.max_error) */
    int pass;            /* error within the tolerance */
} skc_verify_codec_clip;

typedef struct skc_verify_codec {
    int measured;                 /* 0: the pack keeps float samples (--lossless) or has no clips */
    double tolerance;             /* model units: META compression.max_error */
    double shell;                 /* model units: META compression.shell */
    skc_verify_codec_clip *clips; /* the pack's clips, in its order */
    size_t clip_count;
    int pass; /* every clip within the tolerance (1 when not measured) */
} skc_verify_codec;

/* What a pack's compressed clips may add to the errors --verify measures
 * against the source, beyond what importing and resampling do: the codec
 * keeps ACL's virtual vertices at `shell` from every joint within `e`
 * (compression.max_error), so a joint's origin may move by e, its
 * rotation turn by up to 2 asin(e / shell), and a point r from it move by
 * e plus that angle times r. Model units and degrees. */
typedef struct skc_verify_codec_allowance {
    int lossy;       /* 0: nothing to add (no compressed clips, or a lossless pack) */
    double position; /* e */
    double rotation; /* degrees */
    double vertex;   /* at the report's virtual vertices, vertex_distance from each joint */
    double skin;     /* at the farthest skinned vertex from a joint that weighs it */
    double angle;    /* the rotation, radians */
} skc_verify_codec_allowance;

/* The allowance of pack, whose virtual vertices lie vertex_distance from
 * each joint; all 0 without compressed clips or without META
 * compression.max_error and compression.shell (the codec part then
 * reports that). */
skc_verify_codec_allowance skc_verify_codec_allow(const skr_pack *pack, double vertex_distance);

/* The allowance a at vertex v of mesh m: e plus a's angle times the
 * vertex's weighted distance to the joints that weigh it (model units; the
 * largest over every vertex is a->skin). */
double skc_verify_codec_skin_allow(const skr_pack *pack, const skc_verify_codec_allowance *a,
                                   uint32_t m, uint32_t v);

/* The sources of the bake, as skc_verify_desc has them, and the settings
 * the pack's META records. */
typedef struct skc_verify_codec_desc {
    const char *model;
    const char *own_map;
    const skc_bake_anim *anims; /* anim_count motion files and their maps, in order */
    size_t anim_count;
    double ticks_per_second; /* what the bake used (0: the file's) */
    double rate;             /* the bake's --rate (0: each source's own) */
} skc_verify_codec_desc;

/* Measure pack (loaded from pack_path, which names it in messages) against
 * a lossless bake of desc's sources. Returns 0 when the comparison ran or
 * was not needed (see out->measured, out->pass), -1 after an error was
 * reported (the reference does not bake, its clips do not line up with the
 * pack's, or memory ran out). */
int skc_verify_codec_run(const skr_pack *pack, const char *pack_path,
                         const skc_verify_codec_desc *desc, skc_verify_codec *out, skc_logger *log);
/* The report's codec lines (json: one "codec" member and a comma). */
void skc_verify_codec_print(const skc_verify_codec *c, FILE *out, int json);
void skc_verify_codec_free(skc_verify_codec *c);

/* s as a JSON string (quoted, escaped) to out: the one writer every part
 * of the --verify report uses (skc_verify.c). */
void skc_verify_json_string(FILE *out, const char *s);

#ifdef __cplusplus
}
#endif

#endif /* SKC_VERIFY_CODEC_H */
