/*
 * skc_bake.h - a pack from a model, its motion files and its maps: the
 * whole bake as one call, what `skelconv MODEL [--map MAP] [--anim FILE
 * [--map MAP]]... -o PACK` does (tools/skelconv/README.md).
 *
 * In order:
 *   1. the outputs are checked (skc_file_check) and may be none of the
 *      inputs;
 *   2. MODEL is imported and its up axis settled (desc->up, else what the
 *      file or its format says, else skc_up_guess);
 *   3. a map for the model's own clips is applied;
 *   4. per motion file, in order: its map is read and type-checked (so a
 *      typo is reported before a long import), the file imported, the map
 *      checked against both skeletons, the clips appended (through the map,
 *      or by joint name);
 *   5. all clips are processed (4 weights per vertex) and resampled
 *      together, the maps' clip settings applied, and the clips compressed
 *      (skc_compress: max_error, lossless);
 *   6. META is filled (converter, source, options, anims, maps, up);
 *   7. the pack is made: validated, read back as a self-check;
 *   8. the depfile, if asked for, is written (atomically), then the pack
 *      replaces the old one (atomically).
 *
 * The pack depends only on the inputs' contents and desc: not on the
 * working directory, on whether paths are relative or absolute, on the
 * machine's SIMD features, on the number of threads or on the depfile.
 *
 * Not thread-safe: assimp's logger and its last error are process-wide.
 */
#ifndef SKC_BAKE_H
#define SKC_BAKE_H

#include <stddef.h>
#include <stdint.h>

#include "skc_file_list.h"
#include "skc_log.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A motion file and the map for it (NULL: applied by joint name). */
typedef struct skc_bake_anim {
    const char *path;
    const char *map;
} skc_bake_anim;

/* What one motion file gave. */
typedef struct skc_bake_motion {
    const char *path; /* desc->anims[i].path */
    const char *map;  /* desc->anims[i].map */
    /* Applied by name: how many of its animated joints a joint of the model
     * matches, of how many. 0 and 0 through a map. */
    size_t matched, total;
    /* Its clips: result->clip_names[first_clip .. first_clip + clip_count). */
    size_t first_clip, clip_count;
} skc_bake_motion;

/* What a bake did; skc_bake_result_free releases it. Filled as far as the
 * bake got, also when it failed. */
typedef struct skc_bake_result {
    size_t joint_count, mesh_count, texture_count, clip_count; /* the pack's */
    uint64_t bytes;                                            /* its size */
    char **clip_names; /* every clip, in the order the bake made them */
    size_t clip_name_count;
    skc_bake_motion *motions; /* one per motion file imported */
    size_t motion_count;
    /* Every file read (the model and the files it refers to, such as an
     * OBJ's .mtl; each texture as resolved; motion files; maps) and every
     * file looked for and not found (a texture's candidate paths), as
     * absolute paths. */
    skc_file_list files;
} skc_bake_result;

/* A bake's settings. Zero means:
 *   own_map, anims       none
 *   rate                 keep each source's accuracy (skc_resample_default_rate)
 *   ticks_per_second     the model file's, or SKC_DEFAULT_TICKS_PER_SECOND
 *   up                   what the file or its format says, else guessed
 *   max_memory           no ceiling was set (messages only; skc_memory.h)
 *   depfile              none
 *   max_error            SKC_DEFAULT_MAX_ERROR of the height
 *   lossless             compressed clips
 *   threads              one per core, at most 8
 *   result               not wanted */
typedef struct skc_bake_desc {
    const char *input;  /* the model file (required) */
    const char *output; /* the pack to write (required) */
    const char *own_map;
    const skc_bake_anim *anims; /* anim_count motion files, in order */
    size_t anim_count;
    double rate;             /* samples per second, 0 < rate <= SKC_MAX_RATE */
    double ticks_per_second; /* for the model's own animations only */
    skc_axis up;
    /* The memory ceiling the caller set for the process (skc_memory.h), so
     * that a file claiming more can be reported in those terms. skc_bake
     * sets no limit itself. */
    uint64_t max_memory;
    /* A Make-syntax depfile (skc_depfile.h): "PACK: every file read ...",
     * with the files looked for and not found too, so adding one re-bakes. */
    const char *depfile;

    /* ---- clip compression settings (the animation codec, skc_compress) ----
     * max_error: the largest error a compressed clip may have, as a fraction
     * of the skeleton's height (0: SKC_DEFAULT_MAX_ERROR); lossless: 1
     * keeps every clip's float samples; threads: clips compressed at once
     * (the output is the same for any number). */
    double max_error;
    int lossless;
    int threads;

    skc_bake_result *result; /* filled when not NULL (zero it first) */
} skc_bake_desc;

/* Bake desc->input and its motion files into desc->output. Returns 0 when
 * the pack (and the depfile) is written and no error was logged during the
 * call; -1 after an error was reported through log (log->strict turns
 * warnings into errors; log may be NULL). On failure nothing is left
 * behind and existing outputs are untouched. */
int skc_bake(const skc_bake_desc *desc, skc_logger *log);

void skc_bake_result_free(skc_bake_result *result);

#ifdef __cplusplus
}
#endif

#endif /* SKC_BAKE_H */
