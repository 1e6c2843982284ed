/*
 * skc_track_table.h - the CLIP section's compact track table (format 2.2,
 * formats/pack.md "The compact track table"): track records written as
 * columns of small fields, so that zstd finds what repeats and the small
 * fields take a byte or two instead of four.
 */
#ifndef SKC_TRACK_TABLE_H
#define SKC_TRACK_TABLE_H

#include <stddef.h>

#include "skc_buf.h"
#include "skelpack.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Append the table of tracks[0 .. count) to b. A float track's data holds
 * its blob's offset from B (the first multiple of 16 at or after the
 * table's end), a multiple of 16, as the table stores it. */
void skc_track_table_write(skc_buf *b, const skp_track *tracks, size_t count);

#ifdef __cplusplus
}
#endif

#endif /* SKC_TRACK_TABLE_H */
