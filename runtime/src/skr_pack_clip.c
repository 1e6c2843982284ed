/* skr_pack_clip.c - the CLIP section's rules (formats/pack.md): clip and
 * track records of versions 1 and 2, the compact track table of 2.2, float
 * values, and each quantized clip's stream (whose layout
 * skr_clip_decode.c checks). */
#include "skr_clip_internal.h"
#include "skr_track_table.h"

#include <float.h>
#include <stddef.h>
#include <math.h>
#include <string.h>

/* A record of the payload's record size, read into the current struct;
 * the fields a shorter (version 1) record lacks are zero. */
static void skr_read_record(const skr_payload *p, uint64_t at, uint32_t size, void *out,
                            size_t out_size)
{
    memset(out, 0, out_size);
    memcpy(out, p->data + at, size < out_size ? size : out_size);
}

/* Quantized-track rules that need nothing but the record. */
static int skr_lattice_ok(const skp_track *t)
{
    const uint32_t comps = (t->flags & SKP_TRACK_FOUR_COMPONENTS) ? 4u : 3u;
    uint32_t c;

    if (!(isfinite(t->step) && t->step > 0.0f) || t->key_bits > SKP_MAX_KEY_BITS)
        return 0;
    if (t->flags & ~(uint32_t)(SKP_TRACK_RELATIVE_TO_BIND | SKP_TRACK_FOUR_COMPONENTS))
        return 0;
    if (t->flags && t->kind != SKP_TRACK_ROTATION)
        return 0;
    if (comps == 3 && t->base[3] != 0)
        return 0;
    for (c = 0; c < comps; ++c) {
        const int64_t b = t->base[c];
        const double reach = (double)(b < 0 ? -b : b) + (double)((int64_t)1 << t->key_bits);
        if (b < -SKP_MAX_LATTICE_BASE || b > SKP_MAX_LATTICE_BASE)
            return 0;
        if (!(reach * (double)t->step <= (double)FLT_MAX))
            return 0;
    }
    return 1;
}

/* The file is 2.1 or later: width and key shifts, and clip flag bit 1. */
static int skr_file_2_1(const skr_ctx *ctx)
{
    return skr_file_at_least_2(ctx, SKP_VERSION_MINOR_SHIFTS);
}

/* The clip flags a file of this version may set. */
static uint32_t skr_clip_flags_known(const skr_ctx *ctx)
{
    return SKP_CLIP_LOOP | (skr_file_2_1(ctx) ? SKP_CLIP_SHORT_END : 0u) |
           (skr_file_at_least_2(ctx, SKP_VERSION_MINOR_CLOSING_KEY) ? SKP_CLIP_CLOSING_KEY : 0u);
}

/* 2.2, clip flag bit 2: the closing widths after the segment offsets, each
 * quantized track's width and place in the last key row, and that row's
 * bits. Returns 0, or 1 + the stream offset of what is wrong. */
static uint64_t skr_closing_widths(skr_clip_stream *st, const skp_clip *c, const skr_track *tracks,
                                   skr_track_data *data)
{
    const uint64_t at = 4u * (uint64_t)st->segment_count;
    const uint64_t z = SKP_CLOSING_WIDTHS_BYTES((uint64_t)st->quantized);
    uint64_t bits = 0, i;
    uint32_t j, slot = 0;

    if (st->segment_count == 0 || st->size < SKP_STREAM_TAIL || z > st->size - SKP_STREAM_TAIL ||
        at > st->size - SKP_STREAM_TAIL - z)
        return 1;
    for (j = 0; j < c->track_count; ++j) {
        skr_track_data *d = &data[c->first_track + j];
        uint32_t v, k;

        if (tracks[c->first_track + j].encoding != SKP_TRACK_QUANTIZED)
            continue;
        v = st->bytes[at + slot];
        if (v > SKP_MAX_RESIDUAL_BITS)
            return at + slot + 1;
        ++slot;
        d->closing_width = v;
        d->closing_offset = (uint32_t)bits;
        /* A component whose indices take no bits has no residual. */
        d->closing_row_bits = 0;
        for (k = 0; k < 4; ++k) {
            d->closing_lane_shift[k] = k < d->comps && d->key_lane_bits[k] ? 0 : 31;
            d->closing_lane_bits[k] = d->closing_lane_shift[k] ? 0u : v;
            d->closing_row_bits += d->closing_lane_bits[k];
        }
        bits += v ? d->closing_row_bits : d->key_row_bits;
    }
    for (i = at + st->quantized; i < at + z; ++i) {
        if (st->bytes[i] != 0)
            return i + 1;
    }
    st->key_base += 8u * z;
    st->last_row_bits = (uint32_t)bits; /* at most 4096 * 3 * 4 * 25 */
    return 0;
}

/* A quantized track's shifts and, for each header width, the bits of one
 * node's residuals. */
static void skr_node_bits(skr_track_data *d, uint32_t shifts)
{
    uint32_t w, c;

    d->shifts = shifts;
    for (c = 0; c < 4; ++c)
        d->lane_shift[c] = c < d->comps ? (int32_t)SKP_TRACK_SHIFT(shifts, c) : 31;
    for (w = 0; w <= SKP_MAX_RESIDUAL_BITS; ++w) {
        uint32_t bits = 0;
        for (c = 0; c < d->comps; ++c)
            bits += w > (uint32_t)d->lane_shift[c] ? w - (uint32_t)d->lane_shift[c] : 0u;
        d->node_bits[w] = (uint8_t)bits;
    }
}

/* A quantized track's key shifts and what follows from them. */
static void skr_key_lanes(skr_track_data *d, uint32_t key_shifts)
{
    uint32_t c;

    d->key_shifts = key_shifts;
    d->key_row_bits = 0;
    for (c = 0; c < 4; ++c) {
        const uint32_t s = SKP_TRACK_SHIFT(key_shifts, c);
        const uint32_t b = c < d->comps && d->key_bits > s ? d->key_bits - s : 0u;
        d->key_lane_bits[c] = b;
        d->key_top[c] = (int32_t)(((uint32_t)1 << b) - 1u);
        d->key_row_bits += b;
    }
}

/* Shifts are 2.1; none for a component the track lacks. */
static int skr_shifts_ok(const skr_ctx *ctx, uint32_t shifts, uint32_t comps)
{
    return shifts == 0 || (skr_file_2_1(ctx) && (shifts >> (4u * comps)) == 0);
}

/* ---- tracks ---------------------------------------------------------------- */

static skr_result skr_load_tracks(const skr_ctx *ctx, const skr_payload *p, const skr_table *tb,
                                  uint32_t joint_count, skr_track *tracks, skr_track_data *data)
{
    skr_table_cursor cu;
    uint32_t i;

    memset(&cu, 0, sizeof cu);
    if (tb)
        skr_table_begin(tb, &cu);
    for (i = 0; i < p->aux_count; ++i) {
        /* Reports name the record's field; in the table, the track's kind
         * byte. */
        const uint64_t at = tb ? tb->kind + i : skr_aux_record_at(p, i);
#define SKR_FIELD_AT(field) (tb ? at : at + offsetof(skp_track, field))
        skp_track t;
        skr_track_data *d = &data[i];

        if (tb)
            SKR_REQUIRE(skr_table_track(p, tb, &cu, i, &t), SKR_ERR_OUT_OF_RANGE, p, at);
        else
            skr_read_record(p, at, p->aux_record_size, &t, sizeof t);
        d->record_at = (uint32_t)at;
        d->data = t.data;
        SKR_REQUIRE(t.joint < joint_count, SKR_ERR_OUT_OF_RANGE, p, at);
        SKR_REQUIRE(t.kind >= SKP_TRACK_TRANSLATION && t.kind <= SKP_TRACK_SCALE,
                    SKR_ERR_CORRUPT_SECTION, p, SKR_FIELD_AT(kind));
        SKR_REQUIRE(t.encoding >= SKP_TRACK_CONSTANT &&
                        t.encoding <=
                            (ctx->file_major < 2 ? SKP_TRACK_UNIFORM : SKP_TRACK_QUANTIZED),
                    SKR_ERR_CORRUPT_SECTION, p, SKR_FIELD_AT(encoding));
        if (t.encoding == SKP_TRACK_QUANTIZED) {
            SKR_REQUIRE(skr_lattice_ok(&t), SKR_ERR_CORRUPT_SECTION, p, SKR_FIELD_AT(step));
            d->step = t.step;
            memcpy(d->base, t.base, sizeof d->base);
            d->key_bits = t.key_bits;
            d->flags = t.flags;
            d->comps = (t.flags & SKP_TRACK_FOUR_COMPONENTS) ? 4u : 3u;
            SKR_REQUIRE(skr_shifts_ok(ctx, t.key_shifts, d->comps), SKR_ERR_CORRUPT_SECTION, p,
                        SKR_FIELD_AT(key_shifts));
            SKR_REQUIRE(skr_shifts_ok(ctx, t.shifts, d->comps), SKR_ERR_CORRUPT_SECTION, p,
                        SKR_FIELD_AT(shifts));
            skr_key_lanes(d, t.key_shifts);
            skr_node_bits(d, t.shifts);
        } else {
            SKR_REQUIRE(t.step == 0.0f && t.base[0] == 0 && t.base[1] == 0 && t.base[2] == 0 &&
                            t.base[3] == 0 && t.key_bits == 0 && t.flags == 0,
                        SKR_ERR_CORRUPT_SECTION, p, SKR_FIELD_AT(step));
            SKR_REQUIRE(t.shifts == 0, SKR_ERR_CORRUPT_SECTION, p, SKR_FIELD_AT(shifts));
        }
        d->owner = SKP_NONE;
        tracks[i].joint = t.joint;
        tracks[i].kind = t.kind;
        tracks[i].encoding = t.encoding;
        tracks[i].data = d;
#undef SKR_FIELD_AT
    }
    return SKR_OK;
}

/* Values of a float track of clip c, once its frame count is known. */
static skr_result skr_load_float_track(const skr_ctx *ctx, const skr_payload *p,
                                       uint32_t frame_count, skr_track *t, skr_track_data *d)
{
    const uint64_t tat = d->record_at;
    const uint64_t comps = t->kind == SKP_TRACK_ROTATION ? 4 : 3;
    const uint64_t values = t->encoding == SKP_TRACK_CONSTANT ? 1 : frame_count;
    const uint32_t data = d->data;
    const void *blob;
    uint64_t v;

    SKR_CHECK(skr_blob(ctx, p, data, values * comps * 4, tat + 4, &blob));
    d->floats = (const float *)blob;
    SKR_REQUIRE(skr_finite_all(d->floats, values * comps), SKR_ERR_CORRUPT_SECTION, p, data);
    if (t->kind == SKP_TRACK_ROTATION) {
        for (v = 0; v < values; ++v)
            SKR_REQUIRE(skr_unit_quat(d->floats + 4 * v), SKR_ERR_CORRUPT_SECTION, p,
                        data + 16 * v);
    }
    return SKR_OK;
}

/* The clip's quantized tracks claim their slots and key offsets; then its
 * stream is checked against them. */
static skr_result skr_load_stream(const skr_ctx *ctx, const skr_payload *p, uint32_t ci,
                                  const skp_clip *c, skr_track *tracks, skr_track_data *data,
                                  skr_clip_stream *st)
{
    const uint64_t at = skr_record_at(p, ci);
    uint64_t row_bits = 0, bad;
    uint32_t quantized = 0, j;
    const void *blob;

    for (j = 0; j < c->track_count; ++j) {
        const uint32_t ti = c->first_track + j;
        skr_track_data *d = &data[ti];

        if (tracks[ti].encoding != SKP_TRACK_QUANTIZED)
            continue;
        /* Slots and key offsets are per clip: a quantized track belongs to
         * exactly one. */
        SKR_REQUIRE(d->owner == SKP_NONE, SKR_ERR_CORRUPT_SECTION, p, d->record_at);
        d->owner = ci;
        d->slot = quantized++;
        d->key_offset = (uint32_t)row_bits;
        row_bits += d->key_row_bits;
    }
    if (quantized == 0) {
        SKR_REQUIRE(c->stream == 0 && c->stream_size == 0 && c->segment_log2 == 0 &&
                        !(c->flags & (SKP_CLIP_SHORT_END | SKP_CLIP_CLOSING_KEY)),
                    SKR_ERR_CORRUPT_SECTION, p, at + 32);
        return SKR_OK;
    }
    SKR_REQUIRE(c->segment_log2 >= 1 && c->segment_log2 <= SKP_MAX_SEGMENT_LOG2,
                SKR_ERR_CORRUPT_SECTION, p, at + 40);
    SKR_CHECK(skr_blob(ctx, p, c->stream, c->stream_size, at + 32, &blob));
    st->bytes = (const uint8_t *)blob;
    st->size = c->stream_size;
    st->log2 = c->segment_log2;
    st->segment_count =
        c->frame_count > 1 ? (c->frame_count - 2u) / (1u << c->segment_log2) + 1u : 0u;
    st->row_bits = (uint32_t)row_bits; /* at most 4096 * 3 * 4 * 24 */
    st->quantized = quantized;
    st->header_bytes = SKP_SEGMENT_HEADER_BYTES(c->segment_log2);
    st->short_end = (c->flags & SKP_CLIP_SHORT_END) != 0;
    st->closing = (c->flags & SKP_CLIP_CLOSING_KEY) != 0;
    st->key_base = 32u * (uint64_t)st->segment_count;
    st->last_row_bits = st->row_bits;
    if (st->closing) {
        bad = skr_closing_widths(st, c, tracks, data);
        SKR_REQUIRE(bad == 0, SKR_ERR_CORRUPT_SECTION, p, c->stream + (bad ? bad - 1 : 0));
    }
    bad = skr_clip_stream_check(st, c->frame_count, tracks + c->first_track, c->track_count);
    SKR_REQUIRE(bad == 0, SKR_ERR_CORRUPT_SECTION, p, c->stream + (bad ? bad - 1 : 0));
    return SKR_OK;
}

skr_result skr_load_clips(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *section,
                          uint32_t joint_count, skr_clip *out, skr_track *tracks,
                          skr_track_data *track_data, skr_clip_stream *streams)
{
    skr_payload table_payload = *section;
    const skr_payload *p = section;
    skr_table table;
    uint32_t i, j;

    /* 2.2: the compact track table (skr_pack.c admitted it only in a 2.2
     * file); the records end, and the blobs may start, where it ends. */
    if (section->aux_count > 0 && section->aux_record_size == 0) {
        SKR_CHECK(skr_table_walk(ctx, section, &table));
        table_payload.records_end = table.end;
        p = &table_payload;
    }
    /* Track records on their own; their values need the owning clip's
     * frame count, so they are checked per clip below. */
    SKR_CHECK(
        skr_load_tracks(ctx, p, p == section ? NULL : &table, joint_count, tracks, track_data));

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_clip c;
        skr_clip *o = &out[i];
        double span;

        skr_read_record(p, at, p->record_size, &c, sizeof c);
        SKR_CHECK(skr_string(ctx, strs, p, c.name, at, &o->name));
        SKR_REQUIRE(isfinite(c.duration) && c.duration >= 0.0f, SKR_ERR_CORRUPT_SECTION, p, at + 4);
        SKR_REQUIRE(isfinite(c.sample_rate) && c.sample_rate > 0.0f, SKR_ERR_CORRUPT_SECTION, p,
                    at + 8);
        SKR_REQUIRE(c.frame_count >= 1, SKR_ERR_CORRUPT_SECTION, p, at + 12);
        SKR_REQUIRE(c.frame_count <= SKP_MAX_FRAMES, SKR_ERR_LIMIT_EXCEEDED, p, at + 12);
        span = (double)(c.frame_count - 1) / (double)c.sample_rate;
        SKR_REQUIRE(fabs(span - (double)c.duration) <=
                        SKR_DURATION_TOLERANCE * fmax(1.0, (double)c.duration),
                    SKR_ERR_CORRUPT_SECTION, p, at + 12);
        SKR_REQUIRE(c.first_track <= p->aux_count && c.track_count <= p->aux_count - c.first_track,
                    SKR_ERR_OUT_OF_RANGE, p, at + 16);
        SKR_REQUIRE(c.root_joint == SKP_NONE || c.root_joint < joint_count, SKR_ERR_OUT_OF_RANGE, p,
                    at + 24);
        SKR_REQUIRE((c.flags & ~skr_clip_flags_known(ctx)) == 0, SKR_ERR_CORRUPT_SECTION, p,
                    at + 28);
        SKR_REQUIRE(c.reserved0[0] == 0 && c.reserved0[1] == 0 && c.reserved0[2] == 0,
                    SKR_ERR_CORRUPT_SECTION, p, at + 41);
        SKR_REQUIRE(isfinite(c.max_error) && c.max_error >= 0.0f, SKR_ERR_CORRUPT_SECTION, p,
                    at + 44);

        for (j = 0; j < c.track_count; ++j) {
            const uint32_t ti = c.first_track + j;
            skr_track *t = &tracks[ti];

            if (j > 0) {
                const skr_track *prev = t - 1;
                SKR_REQUIRE(prev->joint < t->joint ||
                                (prev->joint == t->joint && prev->kind < t->kind),
                            SKR_ERR_CORRUPT_SECTION, p, track_data[ti].record_at);
            }
            if (t->encoding != SKP_TRACK_QUANTIZED)
                SKR_CHECK(skr_load_float_track(ctx, p, c.frame_count, t, &track_data[ti]));
        }
        SKR_CHECK(skr_load_stream(ctx, p, i, &c, tracks, track_data, &streams[i]));
        o->duration = c.duration;
        o->sample_rate = c.sample_rate;
        o->frame_count = c.frame_count;
        o->flags = c.flags;
        o->root_joint = c.root_joint;
        o->track_count = c.track_count;
        o->tracks = tracks + c.first_track;
        o->max_error = c.max_error;
        o->stream_size = c.stream_size;
        o->stream = streams[i].bytes ? &streams[i] : NULL;
    }
    /* A quantized track no clip claimed has no stream to be read from. */
    for (i = 0; i < p->aux_count; ++i)
        SKR_REQUIRE(tracks[i].encoding != SKP_TRACK_QUANTIZED || track_data[i].owner != SKP_NONE,
                    SKR_ERR_CORRUPT_SECTION, p, track_data[i].record_at);
    for (i = 1; i < p->count; ++i) {
        for (j = 0; j < i; ++j)
            SKR_REQUIRE(strcmp(out[i].name, out[j].name) != 0, SKR_ERR_CORRUPT_SECTION, p,
                        skr_record_at(p, i));
    }
    return SKR_OK;
}
