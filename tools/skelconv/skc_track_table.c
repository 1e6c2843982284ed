/* skc_track_table.c - the compact track table's writer (skc_track_table.h). */
#include "skc_track_table.h"

#include <stdint.h>

static void put_u8(skc_buf *b, uint32_t v)
{
    const uint8_t byte = (uint8_t)v;
    skc_buf_append(b, &byte, 1);
}

static void put_u16(skc_buf *b, uint32_t v)
{
    put_u8(b, v & 0xFFu);
    put_u8(b, (v >> 8) & 0xFFu);
}

static void put_varint(skc_buf *b, uint32_t v)
{
    while (v >= 0x80u) {
        put_u8(b, (v & 0x7Fu) | 0x80u);
        v >>= 7;
    }
    put_u8(b, v);
}

static uint32_t zigzag(int64_t v)
{
    return (uint32_t)(v >= 0 ? 2 * v : -2 * v - 1);
}

static int quantized(const skp_track *t)
{
    return t->encoding == SKP_TRACK_QUANTIZED;
}

void skc_track_table_write(skc_buf *b, const skp_track *tracks, size_t count)
{
    size_t i;
    int64_t previous = 0;
    for (i = 0; i < count; ++i) {
        put_varint(b, zigzag((int64_t)tracks[i].joint - previous));
        previous = tracks[i].joint;
    }
    for (i = 0; i < count; ++i) {
        put_u8(b, SKP_TRACK_TABLE_KIND(tracks[i].kind, tracks[i].encoding, tracks[i].flags));
    }
    for (i = 0; i < count; ++i) {
        if (!quantized(&tracks[i])) {
            put_varint(b, tracks[i].data / SKP_ALIGN);
        }
    }
    for (i = 0; i < count; ++i) {
        if (quantized(&tracks[i])) {
            put_u8(b, tracks[i].key_bits);
        }
    }
    for (int byte = 0; byte < 4; ++byte) {
        for (i = 0; i < count; ++i) {
            if (quantized(&tracks[i])) {
                const uint8_t *f = (const uint8_t *)&tracks[i].step;
                put_u8(b, f[byte]);
            }
        }
    }
    for (i = 0; i < count; ++i) {
        if (quantized(&tracks[i])) {
            const int comps = (tracks[i].flags & SKP_TRACK_FOUR_COMPONENTS) ? 4 : 3;
            for (int c = 0; c < comps; ++c) {
                put_varint(b, zigzag(tracks[i].base[c]));
            }
        }
    }
    for (i = 0; i < count; ++i) {
        if (quantized(&tracks[i])) {
            put_u16(b, tracks[i].shifts);
        }
    }
    for (i = 0; i < count; ++i) {
        if (quantized(&tracks[i])) {
            put_u16(b, tracks[i].key_shifts);
        }
    }
}
