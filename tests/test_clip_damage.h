/*
 * test_clip_damage.h - builder packs that may be damaged, loaded without
 * aborting, and the check that a pack which loads samples every clip to
 * finite values inside the ranges its tracks declare (the reader's promise
 * for hostile clip data, formats/pack.md). Shared by test_clip_decode.c and
 * test_track_table.c; the callers count the checks (test_check.h keeps its
 * counters per test file).
 */
#ifndef TEST_CLIP_DAMAGE_H
#define TEST_CLIP_DAMAGE_H

#include <stddef.h>
#include <stdint.h>

#include "test_pack_builder.h"

/* tpb_assemble() and skr_pack_load_memory(): the reader's result (*out is
 * the pack on SKR_OK). */
skr_result tcd_load(const tpb_pack *p, skr_pack **out);

/* Every clip of pack sampled at steps + 1 evenly spaced times: every value
 * finite, every rotation unit, and each quantized translation and scale
 * inside its lattice's range. pack has at most joint_count joints. */
int tcd_sane(const skr_pack *pack, uint32_t joint_count, int steps);

/* Every byte of base's CLIP payload changed in turn (^ 0x01, then ^ 0x80),
 * checksums recomputed: how many copies the reader refused and how many
 * loaded; returns how many loaded and were not tcd_sane (each printed). */
size_t tcd_every_clip_byte(tpb_pack *base, uint32_t joint_count, int steps, size_t *refused,
                           size_t *loaded);

#endif /* TEST_CLIP_DAMAGE_H */
