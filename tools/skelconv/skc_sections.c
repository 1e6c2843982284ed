/*
 * skc_sections.c - compresses a pack's sections, each on its own, on
 * several threads (skc_sections.h).
 *
 * The threads (skc_parallel.c) take sections largest first; each keeps one
 * zstd context for every section it compresses, so the slow level's tables
 * are allocated once per thread rather than once per section. A section's
 * bytes depend only on its payload and the two levels, never on which
 * thread compressed it or in which order.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_sections.h"

#include <stdlib.h>
#include <string.h>

#include <zstd.h>

#include "skc_parallel.h"
#include "skelpack.h"

typedef struct sections_job {
    skc_section *sec;
    size_t order[SKP_MAX_SECTIONS]; /* indices, largest payload first */
} sections_job;

/* Whether section s is worth the slow level: every section but TEXS
 * always; TEXS (image files, mostly compressed already) when it is small
 * or the fast probe (into dst, bound bytes) already takes
 * 1/SKC_SECTIONS_MIN_GAIN off it. The probe is for the images alone: on
 * the bit-packed clip streams level 1 finds 1-2 % where level 19 finds
 * 5-6 % (the capture clip), so it must not decide for them. */
static int worth_slow_level(ZSTD_CCtx *cctx, const skc_section *s, uint8_t *dst, size_t bound)
{
    if (s->tag != SKP_TAG_TEXTURES || s->raw.size < SKC_SECTIONS_PROBE_SIZE) {
        return 1;
    }
    const size_t n =
        ZSTD_compressCCtx(cctx, dst, bound, s->raw.data, s->raw.size, SKC_ZSTD_PROBE_LEVEL);
    return !ZSTD_isError(n) && n < s->raw.size &&
           s->raw.size - n >= s->raw.size / SKC_SECTIONS_MIN_GAIN;
}

/* Compresses one section with cctx; returns -1 only when memory ran out. */
static int section_compress(ZSTD_CCtx *cctx, skc_section *s)
{
    size_t bound = ZSTD_compressBound(s->raw.size);
    uint8_t *dst = malloc(bound ? bound : 1);
    if (!dst) {
        return -1;
    }
    if (!worth_slow_level(cctx, s, dst, bound)) {
        free(dst); /* stored raw */
        return 0;
    }
    const int level = s->tag == SKP_TAG_CLIPS ? SKC_ZSTD_CLIP_LEVEL : SKC_ZSTD_LEVEL;
    const size_t n = ZSTD_compressCCtx(cctx, dst, bound, s->raw.data, s->raw.size, level);
    /* Store as is what zstd does not shrink, and a section whose decoded size
     * would exceed the ratio to its stored bytes that readers enforce
     * (formats/pack.md; only a degenerate mesh gets there). */
    if (ZSTD_isError(n) || n >= s->raw.size ||
        (uint64_t)s->decoded_size > (uint64_t)SKP_MAX_DECODE_RATIO * n) {
        free(dst);
        return 0;
    }
    s->zstd = dst;
    s->zstd_size = n;
    return 0;
}

static void *sections_begin(void *ctx)
{
    (void)ctx;
    return ZSTD_createCCtx();
}

static void sections_end(void *ctx, void *cctx)
{
    (void)ctx;
    ZSTD_freeCCtx(cctx);
}

static int sections_run(void *ctx, void *cctx, size_t i)
{
    sections_job *job = ctx;
    return section_compress(cctx, &job->sec[job->order[i]]);
}

int skc_sections_compress(skc_section *sec, size_t count, int threads)
{
    if (count > SKP_MAX_SECTIONS) {
        return -1;
    }
    sections_job job;
    job.sec = sec;
    /* Largest first (ties by index), so the longest section starts at once
     * and the small ones fill in around it. */
    for (size_t i = 0; i < count; ++i) {
        size_t j = i;
        while (j > 0 && sec[job.order[j - 1]].raw.size < sec[i].raw.size) {
            job.order[j] = job.order[j - 1];
            --j;
        }
        job.order[j] = i;
    }
    skc_parallel_desc d;
    memset(&d, 0, sizeof(d));
    d.count = count;
    d.threads = threads;
    d.max_threads = SKC_SECTIONS_MAX_THREADS;
    d.ctx = &job;
    d.begin = sections_begin;
    d.end = sections_end;
    d.run = sections_run;
    return skc_parallel_run(&d);
}
