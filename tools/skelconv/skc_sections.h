/*
 * skc_sections.h - a pack's sections as the writer builds them, and their
 * compression: each section on its own, on as many threads as there are
 * cores (at most SKC_SECTIONS_MAX_THREADS), with the same bytes whatever the
 * number of threads.
 *
 * A TEXS section (image files) of SKC_SECTIONS_PROBE_SIZE bytes or more is
 * first tried at a fast zstd level; when it shrinks by less than
 * 1/SKC_SECTIONS_MIN_GAIN there (images already compressed as PNG or JPEG)
 * it is stored raw without spending a slow level on it. The others are compressed at
 * SKC_ZSTD_CLIP_LEVEL (CLIP) or SKC_ZSTD_LEVEL (the rest), and stored
 * compressed when that shrinks them and stays within the reader's decode
 * ratio (formats/pack.md).
 */
#ifndef SKC_SECTIONS_H
#define SKC_SECTIONS_H

#include <stddef.h>
#include <stdint.h>

#include "skc_buf.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The levels, chosen on the seed characters (docs/compression.md has the
 * table): CLIP streams are small and gain to the last level; quantized mesh
 * streams gain 0.4 % from 17 to 19 at 2-3x the time, which decided the bake
 * time against assimp's import (bench/bake_time.sh). */
#define SKC_ZSTD_LEVEL 17
#define SKC_ZSTD_CLIP_LEVEL 19
/* The probe's level, the share of its size a section must lose at it to be
 * worth the slow level (1/64, 1.6 %), and the size below which a section
 * skips the probe (the slow level costs little there, and the probe's
 * verdict on a few hundred bytes says little). */
#define SKC_ZSTD_PROBE_LEVEL 1
#define SKC_SECTIONS_MIN_GAIN 64
#define SKC_SECTIONS_PROBE_SIZE 65536
#define SKC_SECTIONS_MAX_THREADS 4

typedef struct skc_section {
    uint32_t tag;
    uint32_t item_count;
    uint32_t aux_count;
    uint32_t decoded_size;
    skc_buf raw;
    uint8_t *zstd; /* compressed bytes, NULL when stored RAW */
    size_t zstd_size;
} skc_section;

/* Compresses every section of sec[0..count) that gains from it (fills zstd,
 * zstd_size; leaves the others NULL). threads 0 means one per core.
 * Returns 0, or -1 when memory ran out (the sections are left as they were
 * or compressed; the caller frees them either way). */
int skc_sections_compress(skc_section *sec, size_t count, int threads);

#ifdef __cplusplus
}
#endif

#endif
