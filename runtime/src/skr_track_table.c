/* skr_track_table.c - the compact track table of a 2.2 CLIP section
 * (skr_track_table.h). */
#include "skr_track_table.h"

#include <string.h>

/* Reads the varint at *at (below end) into *v. Returns 0 when it runs past
 * end, is longer than SKP_VARINT_MAX_BYTES or reaches 2^32. */
static int skr_varint(const skr_payload *p, uint64_t *at, uint64_t end, uint32_t *v)
{
    uint64_t value = 0;
    uint32_t i;

    for (i = 0; i < SKP_VARINT_MAX_BYTES; ++i) {
        uint8_t b;
        if (*at >= end)
            return 0;
        b = p->data[(*at)++];
        value |= (uint64_t)(b & 0x7Fu) << (7u * i);
        if (!(b & 0x80u)) {
            if (value > 0xFFFFFFFFull)
                return 0;
            *v = (uint32_t)value;
            return 1;
        }
    }
    return 0;
}

static int64_t skr_unzigzag(uint32_t v)
{
    return (v & 1u) ? -(int64_t)(v >> 1) - 1 : (int64_t)(v >> 1);
}

/* Skips n varints from *at; the offset of the first bad one is left in *at. */
static int skr_skip_varints(const skr_payload *p, uint64_t *at, uint64_t n)
{
    uint64_t i;
    uint32_t v;

    for (i = 0; i < n; ++i) {
        const uint64_t start = *at;
        if (!skr_varint(p, at, p->size, &v)) {
            *at = start;
            return 0;
        }
    }
    return 1;
}

skr_result skr_table_walk(const skr_ctx *ctx, const skr_payload *p, skr_table *tb)
{
    const uint64_t n = p->aux_count;
    uint64_t at = sizeof(skp_payload_header) + (uint64_t)p->count * p->record_size, i;
    uint64_t floats = 0, bases = 0;

    memset(tb, 0, sizeof *tb);
    tb->joint = at;
    SKR_REQUIRE(skr_skip_varints(p, &at, n), SKR_ERR_CORRUPT_SECTION, p, at);
    tb->kind = at;
    SKR_REQUIRE(n <= p->size - at, SKR_ERR_OUT_OF_RANGE, p, at);
    for (i = 0; i < n; ++i) {
        const uint8_t b = p->data[at + i];
        SKR_REQUIRE((b & SKP_TRACK_TABLE_RESERVED_BITS) == 0, SKR_ERR_CORRUPT_SECTION, p, at + i);
        if (SKP_TRACK_TABLE_ENCODING_OF(b) == SKP_TRACK_QUANTIZED) {
            tb->quantized++;
            bases += (SKP_TRACK_TABLE_FLAGS_OF(b) & SKP_TRACK_FOUR_COMPONENTS) ? 4u : 3u;
        } else {
            floats++;
        }
    }
    at += n;
    tb->data = at;
    SKR_REQUIRE(skr_skip_varints(p, &at, floats), SKR_ERR_CORRUPT_SECTION, p, at);
    tb->key_bits = at;
    tb->step = at + tb->quantized;
    tb->base = tb->step + 4u * (uint64_t)tb->quantized;
    SKR_REQUIRE(tb->base <= p->size, SKR_ERR_OUT_OF_RANGE, p, at);
    at = tb->base;
    SKR_REQUIRE(skr_skip_varints(p, &at, bases), SKR_ERR_CORRUPT_SECTION, p, at);
    tb->shifts = at;
    tb->key_shifts = at + 2u * (uint64_t)tb->quantized;
    tb->end = tb->key_shifts + 2u * (uint64_t)tb->quantized;
    SKR_REQUIRE(tb->end <= p->size, SKR_ERR_OUT_OF_RANGE, p, at);
    tb->blobs = (tb->end + SKP_ALIGN - 1u) / SKP_ALIGN * SKP_ALIGN;
    return SKR_OK;
}

void skr_table_begin(const skr_table *tb, skr_table_cursor *cu)
{
    cu->joint = tb->joint;
    cu->data = tb->data;
    cu->key_bits = tb->key_bits;
    cu->step = tb->step;
    cu->base = tb->base;
    cu->shifts = tb->shifts;
    cu->key_shifts = tb->key_shifts;
    cu->previous_joint = 0;
}

/* The columns were walked, so every entry read here lies inside the
 * payload. */
int skr_table_track(const skr_payload *p, const skr_table *tb, skr_table_cursor *cu, uint32_t i,
                    skp_track *t)
{
    const uint8_t b = p->data[tb->kind + i];
    uint32_t v = 0, c;
    int64_t joint;

    memset(t, 0, sizeof *t);
    (void)skr_varint(p, &cu->joint, tb->kind, &v);
    joint = cu->previous_joint + skr_unzigzag(v);
    cu->previous_joint = joint;
    if (joint < 0 || joint > 0xFFFF)
        return 0;
    t->joint = (uint16_t)joint;
    t->kind = (uint8_t)SKP_TRACK_TABLE_KIND_OF(b);
    t->encoding = (uint8_t)SKP_TRACK_TABLE_ENCODING_OF(b);
    t->flags = (uint8_t)SKP_TRACK_TABLE_FLAGS_OF(b);
    if (t->encoding != SKP_TRACK_QUANTIZED) {
        uint64_t data;
        (void)skr_varint(p, &cu->data, tb->key_bits, &v);
        data = tb->blobs + (uint64_t)v * SKP_ALIGN;
        if (data > 0xFFFFFFFFull)
            return 0;
        t->data = (uint32_t)data;
        return 1;
    }
    t->key_bits = p->data[cu->key_bits++];
    for (c = 0; c < 4; ++c)
        ((uint8_t *)&t->step)[c] = p->data[cu->step + (uint64_t)c * tb->quantized];
    cu->step++;
    for (c = 0; c < ((t->flags & SKP_TRACK_FOUR_COMPONENTS) ? 4u : 3u); ++c) {
        (void)skr_varint(p, &cu->base, tb->shifts, &v);
        t->base[c] = (int32_t)skr_unzigzag(v);
    }
    t->shifts = (uint16_t)skr_le(p->data + cu->shifts, 2);
    cu->shifts += 2;
    t->key_shifts = (uint32_t)skr_le(p->data + cu->key_shifts, 2);
    cu->key_shifts += 2;
    return 1;
}
