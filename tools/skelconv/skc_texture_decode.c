/*
 * skc_texture_decode.c - full decodes of a model's textures on several
 * threads (skc_parallel.c), in the background (skc_texture_decode.h); a
 * result goes to the texture's own slot.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_texture_decode.h"

#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image.h>

#include "skc_parallel.h"
#include "skelpack.h"

typedef struct decode_job {
    const skc_texture *textures;
    int *ok;
    const char **reason;
} decode_job;

static void decode_one(const skc_texture *t, int *ok, const char **reason)
{
    int w = 0, h = 0, c = 0;
    unsigned char *pixels = NULL;
    if (t->data && t->size > 0 && t->size <= (size_t)INT32_MAX) {
        /* A JPEG is decoded to grey: every block of every component is still
         * read and transformed, only the colour conversion is left out
         * (15 % of a 512x512 progressive JPEG); other formats as they are,
         * where a conversion would be extra work. */
        const int want = t->format == SKP_IMAGE_JPEG ? 1 : 0;
        pixels = stbi_load_from_memory(t->data, (int)t->size, &w, &h, &c, want);
    }
    *ok = pixels != NULL;
    *reason = pixels ? NULL : (stbi_failure_reason() ? stbi_failure_reason() : "corrupt data");
    stbi_image_free(pixels);
}

static int decode_run(void *ctx, void *state, size_t i)
{
    decode_job *job = ctx;
    (void)state;
    decode_one(&job->textures[i], &job->ok[i], &job->reason[i]);
    return 0;
}

void skc_texture_decode_check(const skc_texture *textures, size_t count, int threads, int *ok,
                              const char **reason)
{
    decode_job job = {textures, ok, reason};
    skc_parallel_desc d;
    memset(&d, 0, sizeof(d));
    d.count = count;
    d.threads = threads;
    d.max_threads = SKC_TEXTURE_DECODE_MAX_THREADS;
    d.ctx = &job;
    d.run = decode_run;
    skc_parallel_run(&d);
}

static void *check_thread(void *arg)
{
    skc_texture_check *job = arg;
    skc_texture_decode_check(job->copies, job->count, 0, job->ok, job->reason);
    return NULL;
}

int skc_texture_check_start(skc_texture_check *job, const skc_model *model)
{
    memset(job, 0, sizeof(*job));
    job->count = model->texture_count;
    if (job->count == 0) {
        return 0;
    }
    job->copies = malloc(job->count * sizeof(*job->copies));
    job->ok = malloc(job->count * sizeof(*job->ok));
    job->reason = malloc(job->count * sizeof(*job->reason));
    if (!job->copies || !job->ok || !job->reason) {
        skc_texture_check_abandon(job);
        return -1;
    }
    /* The bytes are shared, not copied: only the array of records may move
     * while the decodes run. */
    memcpy(job->copies, model->textures, job->count * sizeof(*job->copies));
    if (pthread_create(&job->thread, NULL, check_thread, job) == 0) {
        job->running = 1;
    } else {
        check_thread(job);
    }
    return 0;
}

static void check_wait(skc_texture_check *job)
{
    if (job->running) {
        pthread_join(job->thread, NULL);
        job->running = 0;
    }
}

/* Drops texture i of model: materials that used it keep their colour,
 * later textures move down one. */
static void texture_drop(skc_model *m, size_t i)
{
    free(m->textures[i].name);
    free(m->textures[i].resolved_path);
    free(m->textures[i].data);
    memmove(&m->textures[i], &m->textures[i + 1],
            (m->texture_count - i - 1) * sizeof(*m->textures));
    m->texture_count--;
    for (size_t k = 0; k < m->material_count; ++k) {
        uint32_t *tex = &m->materials[k].texture;
        if (*tex == (uint32_t)i) {
            *tex = SKP_NONE;
        } else if (*tex != SKP_NONE && *tex > (uint32_t)i) {
            --*tex;
        }
    }
}

void skc_texture_check_finish(skc_texture_check *job, skc_model *model, const char *file,
                              skc_logger *log)
{
    check_wait(job);
    if (job->count != model->texture_count) {
        skc_texture_check_abandon(job); /* not this model's: a caller's bug */
        return;
    }
    /* Warnings in texture order, then the drops from the back so that the
     * indices still to be dropped stay where they are. */
    for (size_t i = 0; i < job->count; ++i) {
        if (job->ok[i]) {
            continue;
        }
        const skc_texture *t = &model->textures[i];
        const char *material = "?";
        for (size_t k = 0; k < model->material_count; ++k) {
            if (model->materials[k].texture == (uint32_t)i) {
                material = model->materials[k].name ? model->materials[k].name : "";
                break;
            }
        }
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_UNDECODABLE, file,
                "material '%s': texture '%s' (%s) cannot be decoded: %s", material, t->name,
                t->resolved_path ? t->resolved_path : "embedded", job->reason[i]);
    }
    for (size_t i = job->count; i-- > 0;) {
        if (!job->ok[i]) {
            texture_drop(model, i);
        }
    }
    skc_texture_check_abandon(job);
}

void skc_texture_check_abandon(skc_texture_check *job)
{
    check_wait(job);
    free(job->copies);
    free(job->ok);
    free(job->reason);
    memset(job, 0, sizeof(*job));
}
