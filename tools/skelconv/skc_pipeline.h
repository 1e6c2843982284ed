/*
 * skc_pipeline.h - the converter's stages, each a function over skc_model.
 *
 *   skc_import_file   source file -> model (assimp; skc_import.c)
 *   skc_process       influences -> 4 weights, rigid binding, cleanup (skc_process.c)
 *   skc_resample      anims -> uniformly sampled clips (skc_resample.c)
 *   skc_write_pack    model -> pack file, via a temporary name (skc_write.c)
 *
 * Each returns 0 on success and -1 on failure, after reporting the reason
 * through log. Descs follow the zero-is-default rule; each comment says what
 * a zero becomes.
 */
#ifndef SKC_PIPELINE_H
#define SKC_PIPELINE_H

#include <stddef.h>
#include <stdint.h>

#include "skc_file_list.h"
#include "skc_log.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SKC_VERSION "0.1.0"

/* Ticks per second used when a file gives none (dwarf.x); see formats/pack.md.
 * 20: the course programs that played dwarf.x advance one tick per 50 ms
 * timer step; its 55 ticks then last 2.75 s (tools/skelconv/README.md). */
#define SKC_DEFAULT_TICKS_PER_SECOND 20.0

typedef struct skc_import_desc {
    double ticks_per_second; /* 0: the file's, or SKC_DEFAULT_TICKS_PER_SECOND if it has none */
    /* The memory ceiling the caller set for the process (skc_memory.h), so
     * that an allocation failure inside assimp can be explained in those
     * terms; 0: none set. The importer sets no limit itself. */
    uint64_t max_memory;
    /* Where to record every file the import reads (the model, files it
     * refers to such as an OBJ's .mtl, each texture as resolved) and every
     * file it looked for and did not find (a texture's other candidate
     * paths); NULL: not recorded. */
    skc_file_list *files;
    /* 1: leave the full decode of the textures to the caller
     * (skc_texture_check_start/_finish, skc_texture_decode.h), which can run
     * it while other work goes on; 0: done before skc_import_file returns,
     * undecodable textures dropped with a warning. */
    int defer_texture_check;
} skc_import_desc;

int skc_import_file(const char *path, const skc_import_desc *desc, skc_model *out, skc_logger *log);

typedef struct skc_process_desc {
    int reserved; /* no settings yet */
} skc_process_desc;

int skc_process(skc_model *model, const skc_process_desc *desc, const char *file, skc_logger *log);

typedef struct skc_resample_desc {
    double rate; /* 0: keep the source's accuracy (see formats/pack.md) */
} skc_resample_desc;

int skc_resample(skc_model *model, const skc_resample_desc *desc, const char *file,
                 skc_logger *log);

/* Bounds of the default rate and of desc->rate, in Hz. */
#define SKC_MIN_DEFAULT_RATE 30.0
#define SKC_MAX_DEFAULT_RATE 240.0
#define SKC_MAX_RATE 1000.0

/* The rate skc_resample uses for anim when desc->rate is 0: 1 / the median
 * gap between consecutive keys (of one channel and kind), snapped
 * to a common rate (10, 12, 15, 20, 24, 25, 30, 48, 50, 60, 72, 90, 96, 100,
 * 120, 144, 180, 200, 240) when within 1% of it; below
 * SKC_MIN_DEFAULT_RATE a snapped rate is multiplied by the smallest whole
 * number that reaches it (so evenly spaced keys stay on samples: 15 -> 30,
 * 20 -> 40, 24 -> 48) and any other becomes SKC_MIN_DEFAULT_RATE; above
 * SKC_MAX_DEFAULT_RATE it is clamped; with no two keys anywhere it is
 * SKC_MIN_DEFAULT_RATE. The gaps of all channels and kinds are pooled into
 * one median. Last, when the keys do not sit on the samples that rate puts
 * over anim->duration, the rate whose interval count (within 0.5 %) puts
 * every key within 0.01 samples of one is taken (float32 key times of a
 * long clip shift the median gap), if there is one within the bounds. */
double skc_resample_default_rate(const skc_anim *anim);

/* The value of a channel at time t (seconds): the key pair with
 * keys[i-1].time < t <= keys[i].time, lerped; before the first key the first
 * value, after the last the last; count 1 is constant. count must be >= 1. */
void skc_sample_key3(const skc_key3 *keys, size_t count, double t, float out[3]);
/* As skc_sample_key3 for rotations: slerp along the shortest arc. */
void skc_sample_key4(const skc_key4 *keys, size_t count, double t, float out[4]);

typedef struct skc_compress_desc {
    double max_error; /* fraction of the skeleton's height; 0: SKC_DEFAULT_MAX_ERROR (5.6e-5) */
    double shell;     /* virtual-vertex distance, fraction of the height; 0: 1/60 */
    int lossless;     /* keep the float samples (encodings 1 and 2) */
    int threads;      /* clips compressed at once; 0: one per core, at most 8 */
} skc_compress_desc;

/* Compress every clip of model (skc_anim_encode.c): tracks that hold the
 * bind pose within the tolerance are dropped, constant ones keep one value,
 * the others become quantized tracks in the clip's stream, each with as
 * few bits as the error metric (skc_anim_error.h) allows, so that no clip's
 * error exceeds desc->max_error x the height. Sets each clip's max_error.
 * The result does not depend on desc->threads. */
int skc_compress(skc_model *model, const skc_compress_desc *desc, const char *file,
                 skc_logger *log);

/* The pack bytes for model, in memory (*out from malloc). */
int skc_write_pack_memory(const skc_model *model, uint8_t **out, size_t *size, skc_logger *log);
/* Write to path through "path.tmp-XXXXXX" and rename; on failure nothing is
 * left behind and an existing file at path is untouched. */
int skc_write_pack(const skc_model *model, const char *path, skc_logger *log);

#ifdef __cplusplus
}
#endif

#endif /* SKC_PIPELINE_H */
