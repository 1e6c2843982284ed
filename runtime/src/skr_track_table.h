/*
 * skr_track_table.h - the CLIP section's compact track table (format 2.2,
 * formats/pack.md "The compact track table"): its columns walked and
 * checked once, then read back one track at a time as the record it
 * stands for, which skr_pack_clip.c checks as it checks records.
 */
#ifndef SKR_TRACK_TABLE_H
#define SKR_TRACK_TABLE_H

#include "skr_pack_internal.h"

/* Where each column of the table starts, and where the table ends. */
typedef struct skr_table {
    uint64_t joint, kind, data, key_bits, step, base, shifts, key_shifts, end;
    uint32_t quantized; /* tracks of encoding 3 */
    uint64_t blobs;     /* B: the first multiple of 16 at or after end */
} skr_table;

/* Cursors into the columns, one track at a time. */
typedef struct skr_table_cursor {
    uint64_t joint, data, key_bits, step, base, shifts, key_shifts;
    int64_t previous_joint;
} skr_table_cursor;

/* Walks the table of p (whose header says aux_record_size 0 with tracks):
 * every varint well formed and every column inside the payload, the kind
 * bytes' reserved bits 0. Fails with the offset of what is wrong. */
skr_result skr_table_walk(const skr_ctx *ctx, const skr_payload *p, skr_table *tb);

/* A cursor at the first track of a walked table. */
void skr_table_begin(const skr_table *tb, skr_table_cursor *cu);

/* Track i (the cursor's next) as a record, fields a track of its encoding
 * lacks 0. Returns 0 for a joint outside 0 .. 2^16 - 1 or a data offset of
 * 2^32 or more; the record's own rules are the caller's. */
int skr_table_track(const skr_payload *p, const skr_table *tb, skr_table_cursor *cu, uint32_t i,
                    skp_track *t);

#endif /* SKR_TRACK_TABLE_H */
