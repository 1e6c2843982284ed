/*
 * skc_texture_decode.h - the full decode that proves a model's textures
 * usable, every texture at once on several threads, in the background
 * while the rest of a bake goes on (an image decode was a third of a small
 * character's bake).
 *
 * The importer reads each texture's header as it finds it; the pixels are
 * decoded here: skc_import_file does it before it returns, unless its
 * desc->defer_texture_check hands the job to the caller (skc_bake starts
 * it after the model's import and finishes it once the clips are
 * compressed, so the decodes overlap the motion files' imports and the
 * clip codec).
 */
#ifndef SKC_TEXTURE_DECODE_H
#define SKC_TEXTURE_DECODE_H

#include <pthread.h>
#include <stddef.h>
#include <stdint.h>

#include "skc_log.h"
#include "skc_model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SKC_TEXTURE_DECODE_MAX_THREADS 8

/* Decodes each image of textures[0..count) in full with stb_image, on
 * threads threads (0: one per core; at most SKC_TEXTURE_DECODE_MAX_THREADS
 * and one per texture), and sets ok[i] to 1 when texture i decodes, else
 * to 0 with reason[i] stb_image's failure reason (a static string; stb
 * keeps one per thread). The results do not depend on the thread count. */
void skc_texture_decode_check(const skc_texture *textures, size_t count, int threads, int *ok,
                              const char **reason);

/* A check running in the background. */
typedef struct skc_texture_check {
    skc_texture *copies; /* the textures' bytes as they were at the start (not owned) */
    size_t count;
    int *ok;
    const char **reason;
    pthread_t thread;
    int running; /* the thread was started and not yet joined */
} skc_texture_check;

/* Starts decoding every texture of model. The textures' bytes must stay
 * as they are until skc_texture_check_finish or _abandon. Returns 0, or
 * -1 when memory ran out (nothing started). Without a thread the decodes
 * run here, before it returns. */
int skc_texture_check_start(skc_texture_check *job, const skc_model *model);

/* Waits for the decodes, then drops every texture that did not decode with
 * a warning naming file, the first material that uses it and why; its
 * materials keep their colour, later textures move down. job must have
 * been started on this model, whose textures have not changed since. */
void skc_texture_check_finish(skc_texture_check *job, skc_model *model, const char *file,
                              skc_logger *log);

/* Waits for the decodes and forgets them (a bake that failed). */
void skc_texture_check_abandon(skc_texture_check *job);

#ifdef __cplusplus
}
#endif

#endif /* SKC_TEXTURE_DECODE_H */
