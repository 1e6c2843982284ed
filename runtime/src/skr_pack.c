/* skr_pack.c - the pack reader.
 *
 * The file is hostile: every count, offset and size is checked before it is
 * used, sums of file-controlled values are formed only after a check that
 * they cannot wrap, and nothing is allocated until the header, table,
 * layout and checksums have passed and the table's counts are within the
 * limits.
 *
 * Loading runs in two passes:
 *   scan: header, table, layout, padding, checksums and zstd frame headers;
 *         yields the exact size of the loaded pack (skr_pack_size()).
 *   fill: decode the known sections into the block, then check each payload
 *         while building the descriptor arrays that point into it.
 * The block holds, each 16-aligned: the skr_pack, the section infos, the
 * descriptor arrays, the decoded payloads and the decoded mesh streams
 * (MESH's decoded_size). */
#include "skr_clip_internal.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) &&                                 \
    __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the pack reader copies little-endian records directly; it needs a little-endian host"
#endif

/* ---- known sections ----------------------------------------------------- */

enum {
    SKR_K_STRS,
    SKR_K_META,
    SKR_K_SKEL,
    SKR_K_MESH,
    SKR_K_MATL,
    SKR_K_TEXS,
    SKR_K_CLIP,
    SKR_K_COUNT
};

typedef struct skr_known_section {
    uint32_t tag;
    uint32_t record_size;     /* 0 for STRS, which has no payload header */
    uint32_t aux_record_size; /* 0 where the section has no aux records */
    uint32_t record_size_v1;  /* the same in a version 1 file */
    uint32_t aux_record_size_v1;
    uint32_t max_items;
    uint32_t max_aux;
} skr_known_section;

static const skr_known_section skr_known[SKR_K_COUNT] = {
    {SKP_TAG_STRINGS, 0, 0, 0, 0, 0, 0},
    {SKP_TAG_META, sizeof(skp_meta), 0, sizeof(skp_meta), 0, SKP_MAX_META, 0},
    {SKP_TAG_SKELETON, sizeof(skp_joint), 0, sizeof(skp_joint), 0, SKP_MAX_JOINTS, 0},
    {SKP_TAG_MESHES, sizeof(skp_mesh), 0, SKP_MESH_RECORD_SIZE_1, 0, SKP_MAX_MESHES, 0},
    {SKP_TAG_MATERIALS, sizeof(skp_material), 0, sizeof(skp_material), 0, SKP_MAX_MATERIALS, 0},
    {SKP_TAG_TEXTURES, sizeof(skp_texture), 0, sizeof(skp_texture), 0, SKP_MAX_TEXTURES, 0},
    {SKP_TAG_CLIPS, sizeof(skp_clip), sizeof(skp_track), SKP_CLIP_V1_SIZE, SKP_TRACK_V1_SIZE,
     SKP_MAX_CLIPS, SKP_MAX_TRACKS},
};

/* The smallest record and auxiliary record a file of this major version may
 * have in section k. */
static uint32_t skr_min_record(int k, uint16_t major)
{
    return major < 2 ? skr_known[k].record_size_v1 : skr_known[k].record_size;
}

static uint32_t skr_min_aux_record(int k, uint16_t major)
{
    return major < 2 ? skr_known[k].aux_record_size_v1 : skr_known[k].aux_record_size;
}

/* 2.2: CLIP may keep its tracks in the compact track table, which the
 * payload header marks with aux_record_size 0. */
static int skr_track_table_allowed(const skr_ctx *ctx, int k)
{
    return k == SKR_K_CLIP && skr_file_at_least_2(ctx, SKP_VERSION_MINOR_TRACK_TABLE);
}

/* The fewest bytes one auxiliary record of section k may take: a compact
 * track takes at least SKP_TRACK_TABLE_MIN_BYTES. */
static uint32_t skr_min_aux_bytes(const skr_ctx *ctx, int k)
{
    return skr_track_table_allowed(ctx, k) ? SKP_TRACK_TABLE_MIN_BYTES
                                           : skr_min_aux_record(k, ctx->file_major);
}

static int skr_known_index(uint32_t tag)
{
    int k;

    for (k = 0; k < SKR_K_COUNT; ++k) {
        if (skr_known[k].tag == tag)
            return k;
    }
    return -1;
}

/* ---- pass 1: scan ------------------------------------------------------- */

static uint64_t skr_align16(uint64_t v)
{
    return (v + (SKP_ALIGN - 1)) & ~(uint64_t)(SKP_ALIGN - 1);
}

typedef struct skr_plan {
    uint32_t section_count;
    int table_index[SKR_K_COUNT];         /* -1 when absent */
    skp_section_entry entry[SKR_K_COUNT]; /* valid where table_index >= 0 */
    /* Offsets inside the block. */
    uint64_t at_sections, at_joints, at_meshes, at_materials, at_textures, at_clips, at_tracks,
        at_track_data, at_streams, at_meta, at_bind;
    uint64_t at_payload[SKR_K_COUNT];
    uint64_t at_mesh_decoded; /* MESH's decoded_size bytes */
    uint64_t total;
} skr_plan;

static skp_section_entry skr_read_entry(const uint8_t *data, uint32_t i)
{
    skp_section_entry e;

    memcpy(&e, data + sizeof(skp_file_header) + (size_t)i * sizeof e, sizeof e);
    return e;
}

/* The first nonzero byte in [begin, end), or end. */
static uint64_t skr_first_nonzero(const uint8_t *data, uint64_t begin, uint64_t end)
{
    uint64_t i;

    for (i = begin; i < end; ++i) {
        if (data[i] != 0)
            return i;
    }
    return end;
}

/* Table-level rules for one known section, before anything is allocated. */
static skr_result skr_scan_known(const skr_ctx *ctx, int k, const skp_section_entry *e,
                                 uint64_t entry_at)
{
    const skr_known_section *ks = &skr_known[k];
    uint64_t min_raw;

    if (e->encoding != SKP_ENCODING_RAW && e->encoding != SKP_ENCODING_ZSTD)
        return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, e->tag, entry_at + 4);
    if (e->encoding == SKP_ENCODING_RAW && e->stored_size != e->raw_size)
        return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, e->tag, entry_at + 24);
    if (k == SKR_K_STRS) {
        if (e->item_count != 0 || e->aux_count != 0)
            return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, e->tag, entry_at + 36);
        if (e->raw_size > SKP_MAX_STRING_BYTES)
            return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, e->tag, entry_at + 24);
        if (e->raw_size < 1)
            return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, e->tag, entry_at + 24);
        return SKR_OK;
    }
    if (e->item_count > ks->max_items)
        return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, e->tag, entry_at + 36);
    if (ks->aux_record_size == 0 && e->aux_count != 0)
        return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, e->tag, entry_at + 40);
    if (e->aux_count > ks->max_aux)
        return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, e->tag, entry_at + 40);
    /* Counts are bounded by the limits, so this cannot wrap. */
    min_raw = sizeof(skp_payload_header) +
              (uint64_t)e->item_count * skr_min_record(k, ctx->file_major) +
              (uint64_t)e->aux_count * skr_min_aux_bytes(ctx, k);
    if (e->raw_size < min_raw)
        return skr_fail(ctx, SKR_ERR_OUT_OF_RANGE, e->tag, entry_at + 24);
    return SKR_OK;
}

static skr_result skr_scan(const uint8_t *data, size_t size, skr_ctx *ctx, skr_plan *plan)
{
    skp_file_header h;
    uint8_t header_copy[sizeof(skp_file_header)];
    uint64_t table_end, expected, prev_end, bad, at;
    uint32_t n, i, crc;
    int k;

    memset(plan, 0, sizeof *plan);
    for (k = 0; k < SKR_K_COUNT; ++k)
        plan->table_index[k] = -1;

    if (!data || size < sizeof h)
        return skr_fail(ctx, SKR_ERR_TRUNCATED, 0, size);
    memcpy(&h, data, sizeof h);
    if (memcmp(h.magic, SKP_MAGIC, SKP_MAGIC_SIZE) != 0)
        return skr_fail(ctx, SKR_ERR_BAD_MAGIC, 0, 0);
    ctx->file_major = h.version_major;
    ctx->file_minor = h.version_minor;
    if (h.version_major < SKP_VERSION_MAJOR_OLDEST)
        return skr_fail(ctx, SKR_ERR_VERSION_TOO_OLD, 0, 8);
    if (h.version_major > SKP_VERSION_MAJOR)
        return skr_fail(ctx, SKR_ERR_VERSION_TOO_NEW, 0, 8);
    n = h.section_count;
    if (n == 0)
        return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, 0, 12);
    if (n > SKP_MAX_SECTIONS)
        return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, 0, 12);
    table_end = sizeof h + (uint64_t)n * sizeof(skp_section_entry);
    if (size < table_end)
        return skr_fail(ctx, SKR_ERR_TRUNCATED, 0, size);

    memcpy(header_copy, data, sizeof header_copy);
    memset(header_copy + 16, 0, 4); /* table_checksum counts as 0 */
    crc = skr_crc32(0, header_copy, sizeof header_copy);
    crc = skr_crc32(crc, data + sizeof h, (size_t)(table_end - sizeof h));
    if (crc != h.table_checksum)
        return skr_fail(ctx, SKR_ERR_TABLE_CHECKSUM, 0, 16);
    if (h.flags != 0)
        return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, 0, 20);
    if ((uint64_t)size < h.file_size)
        return skr_fail(ctx, SKR_ERR_TRUNCATED, 0, size);
    if ((uint64_t)size > h.file_size)
        return skr_fail(ctx, SKR_ERR_TRAILING_BYTES, 0, h.file_size);

    /* Layout: sections follow each other in table order, each at the first
     * multiple of 16 after the previous one, with only zero bytes between;
     * together with the checksums this covers every byte of the file. */
    prev_end = table_end;
    expected = skr_align16(table_end);
    for (i = 0; i < n; ++i) {
        const skp_section_entry e = skr_read_entry(data, i);
        const uint64_t entry_at = sizeof h + (uint64_t)i * sizeof e;

        /* decoded_size: reserved (0) in 1.0; in 2.0 only MESH has one. */
        if (e.decoded_size != 0 &&
            (h.version_major < 2 || (e.tag != SKP_TAG_MESHES && skr_known_index(e.tag) >= 0)))
            return skr_fail(ctx, SKR_ERR_CORRUPT_SECTION, e.tag, entry_at + 44);
        if (e.tag == SKP_TAG_MESHES &&
            (e.decoded_size > SKP_MAX_DECODED_BYTES ||
             e.decoded_size > (uint64_t)SKP_MAX_DECODE_RATIO * e.stored_size))
            return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, e.tag, entry_at + 44);
        if (e.stored_size > SKP_MAX_SECTION_BYTES)
            return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, e.tag, entry_at + 16);
        if (e.raw_size > SKP_MAX_SECTION_BYTES)
            return skr_fail(ctx, SKR_ERR_LIMIT_EXCEEDED, e.tag, entry_at + 24);
        if (e.offset % SKP_ALIGN != 0)
            return skr_fail(ctx, SKR_ERR_BAD_LAYOUT, e.tag, entry_at + 8);
        if (e.offset > h.file_size || e.stored_size > h.file_size - e.offset)
            return skr_fail(ctx, SKR_ERR_OUT_OF_RANGE, e.tag, entry_at + 8);
        if (e.offset != expected) /* overlapping, out of order, or a gap */
            return skr_fail(ctx, SKR_ERR_BAD_LAYOUT, e.tag, entry_at + 8);
        bad = skr_first_nonzero(data, prev_end, e.offset);
        if (bad != e.offset)
            return skr_fail(ctx, SKR_ERR_BAD_LAYOUT, 0, bad);
        prev_end = e.offset + e.stored_size;
        expected = skr_align16(prev_end);

        k = skr_known_index(e.tag);
        if (k < 0)
            continue; /* unknown: skipped, but its layout and checksum count */
        if (plan->table_index[k] >= 0)
            return skr_fail(ctx, SKR_ERR_MISSING_SECTION, e.tag, entry_at);
        {
            const skr_result r = skr_scan_known(ctx, k, &e, entry_at);
            if (r != SKR_OK)
                return r;
        }
        plan->table_index[k] = (int)i;
        plan->entry[k] = e;
    }
    if (expected != h.file_size)
        return skr_fail(ctx, SKR_ERR_BAD_LAYOUT, 0, prev_end);
    bad = skr_first_nonzero(data, prev_end, h.file_size);
    if (bad != h.file_size)
        return skr_fail(ctx, SKR_ERR_BAD_LAYOUT, 0, bad);
    if (plan->table_index[SKR_K_STRS] < 0)
        return skr_fail(ctx, SKR_ERR_MISSING_SECTION, SKP_TAG_STRINGS, 0);
    if (plan->table_index[SKR_K_SKEL] < 0)
        return skr_fail(ctx, SKR_ERR_MISSING_SECTION, SKP_TAG_SKELETON, 0);

    for (i = 0; i < n; ++i) {
        const skp_section_entry e = skr_read_entry(data, i);
        const uint8_t *stored = data + e.offset;

        if (skr_crc32(0, stored, (size_t)e.stored_size) != e.checksum)
            return skr_fail(ctx, SKR_ERR_SECTION_CHECKSUM, e.tag, e.offset);
        if (skr_known_index(e.tag) < 0 || e.encoding != SKP_ENCODING_ZSTD)
            continue;
        /* One frame, exactly filling the stored bytes, whose header (when it
         * states a size) agrees with raw_size, and whose blocks can produce
         * raw_size bytes: checked before allocating. */
        if (!skr_zstd_frame_ok(stored, e.stored_size, e.raw_size))
            return skr_fail(ctx, SKR_ERR_DECOMPRESS, e.tag, e.offset);
    }

    /* The block's layout, from the table's counts alone. */
    plan->section_count = n;
    at = skr_align16(sizeof(skr_pack));
    plan->at_sections = at;
    at = skr_align16(at + (uint64_t)n * sizeof(skr_section_info));
#define SKR_PLAN_ARRAY(field, k, type, count_field)                                                \
    plan->field = at;                                                                              \
    at = skr_align16(at + (plan->table_index[k] >= 0 ? plan->entry[k].count_field : 0) *           \
                              (uint64_t)sizeof(type))
    SKR_PLAN_ARRAY(at_joints, SKR_K_SKEL, skr_joint, item_count);
    SKR_PLAN_ARRAY(at_meshes, SKR_K_MESH, skr_mesh, item_count);
    SKR_PLAN_ARRAY(at_materials, SKR_K_MATL, skr_material, item_count);
    SKR_PLAN_ARRAY(at_textures, SKR_K_TEXS, skr_texture, item_count);
    SKR_PLAN_ARRAY(at_clips, SKR_K_CLIP, skr_clip, item_count);
    SKR_PLAN_ARRAY(at_tracks, SKR_K_CLIP, skr_track, aux_count);
    SKR_PLAN_ARRAY(at_track_data, SKR_K_CLIP, skr_track_data, aux_count);
    SKR_PLAN_ARRAY(at_streams, SKR_K_CLIP, skr_clip_stream, item_count);
    SKR_PLAN_ARRAY(at_meta, SKR_K_META, skr_meta, item_count);
    SKR_PLAN_ARRAY(at_bind, SKR_K_SKEL, skr_transform, item_count);
#undef SKR_PLAN_ARRAY
    for (k = 0; k < SKR_K_COUNT; ++k) {
        plan->at_payload[k] = at;
        if (plan->table_index[k] >= 0)
            at = skr_align16(at + plan->entry[k].raw_size);
    }
    plan->at_mesh_decoded = at;
    if (plan->table_index[SKR_K_MESH] >= 0)
        at = skr_align16(at + plan->entry[SKR_K_MESH].decoded_size);
    /* At most seven payloads of 2^30 bytes, 2^31 decoded mesh bytes and
     * bounded arrays: no wrap in 64 bits, but it may not fit a 32-bit
     * size_t. */
    if (at > (uint64_t)SIZE_MAX)
        return skr_fail(ctx, SKR_ERR_OUT_OF_MEMORY, 0, 0);
    plan->total = at;
    return SKR_OK;
}

/* ---- pass 2: payload checks --------------------------------------------- */

static skr_result skr_payload_open(const skr_ctx *ctx, const skr_plan *plan, const uint8_t *block,
                                   int k, skr_payload *p)
{
    const skr_known_section *ks = &skr_known[k];
    const skp_section_entry *e = &plan->entry[k];
    skp_payload_header ph;

    memset(p, 0, sizeof *p);
    p->tag = ks->tag;
    if (plan->table_index[k] < 0)
        return SKR_OK;
    p->data = block + plan->at_payload[k];
    p->size = e->raw_size;
    p->file_offset = e->offset;
    p->raw = e->encoding == SKP_ENCODING_RAW;
    if (k == SKR_K_STRS)
        return SKR_OK;

    memcpy(&ph, p->data, sizeof ph); /* raw_size >= 16 was checked in scan */
    if (ph.count != e->item_count)
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, 0);
    if (ph.record_size < skr_min_record(k, ctx->file_major) || ph.record_size % 4 != 0)
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, 4);
    if (ph.aux_count != e->aux_count)
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, 8);
    if (ks->aux_record_size == 0) {
        if (ph.aux_record_size != 0)
            return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, 12);
    } else if (!(ph.aux_record_size == 0 &&
                 (ph.aux_count == 0 || skr_track_table_allowed(ctx, k))) &&
               (ph.aux_record_size < skr_min_aux_record(k, ctx->file_major) ||
                ph.aux_record_size % 4 != 0)) {
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, p, 12);
    }
    p->count = ph.count;
    p->record_size = ph.record_size;
    p->aux_count = ph.aux_count;
    p->aux_record_size = ph.aux_record_size;
    /* count and aux_count are bounded by the limits and the record sizes
     * by 2^32, so the products stay below 2^53. */
    /* With the compact track table, the CLIP loader moves records_end to
     * the table's end once it has walked it. */
    p->records_end = sizeof ph + (uint64_t)p->count * p->record_size +
                     (uint64_t)p->aux_count * p->aux_record_size;
    if (p->records_end > p->size)
        return skr_payload_fail(ctx, SKR_ERR_OUT_OF_RANGE, p, 0);
    return SKR_OK;
}

static skr_result skr_check_strings(const skr_ctx *ctx, const skr_payload *strs)
{
    SKR_REQUIRE(strs->data[0] == 0, SKR_ERR_CORRUPT_SECTION, strs, 0);
    SKR_REQUIRE(strs->data[strs->size - 1] == 0, SKR_ERR_CORRUPT_SECTION, strs, strs->size - 1);
    return SKR_OK;
}

static skr_result skr_load_meta(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                                skr_meta *out)
{
    uint32_t i;

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_meta m;

        memcpy(&m, p->data + at, sizeof m);
        SKR_CHECK(skr_string(ctx, strs, p, m.key, at, &out[i].key));
        SKR_CHECK(skr_string(ctx, strs, p, m.value, at + 4, &out[i].value));
    }
    return SKR_OK;
}

static skr_result skr_load_joints(const skr_ctx *ctx, const skr_payload *strs, const skr_payload *p,
                                  skr_joint *out)
{
    uint32_t i, j;

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_joint jt;
        skr_joint *o = &out[i];

        memcpy(&jt, p->data + at, sizeof jt);
        SKR_CHECK(skr_string(ctx, strs, p, jt.name, at, &o->name));
        SKR_REQUIRE(jt.parent >= -1 && jt.parent < (int64_t)p->count, SKR_ERR_OUT_OF_RANGE, p,
                    at + 4);
        SKR_REQUIRE(jt.parent < (int64_t)i, SKR_ERR_CORRUPT_SECTION, p, at + 4);
        SKR_REQUIRE(skr_finite_all(jt.translation, 3) && skr_finite_all(jt.rotation, 4) &&
                        skr_finite_all(jt.scale, 3) && skr_finite_all(jt.inverse_bind, 16),
                    SKR_ERR_CORRUPT_SECTION, p, at + 8);
        SKR_REQUIRE(skr_unit_quat(jt.rotation), SKR_ERR_CORRUPT_SECTION, p, at + 20);
        SKR_REQUIRE(jt.inverse_bind[3] == 0.0f && jt.inverse_bind[7] == 0.0f &&
                        jt.inverse_bind[11] == 0.0f && jt.inverse_bind[15] == 1.0f,
                    SKR_ERR_CORRUPT_SECTION, p, at + 48);
        o->parent = jt.parent;
        memcpy(o->translation, jt.translation, sizeof o->translation);
        memcpy(o->rotation, jt.rotation, sizeof o->rotation);
        memcpy(o->scale, jt.scale, sizeof o->scale);
        memcpy(o->inverse_bind, jt.inverse_bind, sizeof o->inverse_bind);
    }
    /* Quadratic, but bounded by SKP_MAX_JOINTS and needs no scratch memory. */
    for (i = 1; i < p->count; ++i) {
        for (j = 0; j < i; ++j)
            SKR_REQUIRE(strcmp(out[i].name, out[j].name) != 0, SKR_ERR_CORRUPT_SECTION, p,
                        skr_record_at(p, i));
    }
    return SKR_OK;
}

static skr_result skr_load_textures(const skr_ctx *ctx, const skr_payload *strs,
                                    const skr_payload *p, skr_texture *out)
{
    uint32_t i;

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_texture t;
        skr_texture *o = &out[i];
        const void *blob;

        memcpy(&t, p->data + at, sizeof t);
        SKR_CHECK(skr_string(ctx, strs, p, t.name, at, &o->name));
        SKR_REQUIRE(t.format >= SKP_IMAGE_PNG && t.format <= SKP_IMAGE_OTHER,
                    SKR_ERR_CORRUPT_SECTION, p, at + 4);
        SKR_REQUIRE(t.width >= 1 && t.height >= 1, SKR_ERR_CORRUPT_SECTION, p, at + 8);
        SKR_REQUIRE(t.width <= SKP_MAX_TEXTURE_SIZE && t.height <= SKP_MAX_TEXTURE_SIZE,
                    SKR_ERR_LIMIT_EXCEEDED, p, at + 8);
        SKR_REQUIRE(t.channels >= 1 && t.channels <= 4, SKR_ERR_CORRUPT_SECTION, p, at + 16);
        SKR_REQUIRE(t.size >= 1, SKR_ERR_CORRUPT_SECTION, p, at + 24);
        SKR_REQUIRE(t.size <= SKP_MAX_TEXTURE_BYTES, SKR_ERR_LIMIT_EXCEEDED, p, at + 24);
        SKR_REQUIRE(t.reserved == 0, SKR_ERR_CORRUPT_SECTION, p, at + 28);
        SKR_CHECK(skr_blob(ctx, p, t.data, t.size, at + 20, &blob));
        o->format = t.format;
        o->width = t.width;
        o->height = t.height;
        o->channels = t.channels;
        o->data = (const uint8_t *)blob;
        o->size = t.size;
    }
    return SKR_OK;
}

static skr_result skr_load_materials(const skr_ctx *ctx, const skr_payload *strs,
                                     const skr_payload *p, uint32_t texture_count,
                                     skr_material *out)
{
    uint32_t i, c;

    for (i = 0; i < p->count; ++i) {
        const uint64_t at = skr_record_at(p, i);
        skp_material m;
        skr_material *o = &out[i];

        memcpy(&m, p->data + at, sizeof m);
        SKR_CHECK(skr_string(ctx, strs, p, m.name, at, &o->name));
        SKR_REQUIRE(m.texture == SKP_NONE || m.texture < texture_count, SKR_ERR_OUT_OF_RANGE, p,
                    at + 4);
        for (c = 0; c < 4; ++c) {
            /* The comparison form also rejects NaN. */
            SKR_REQUIRE(m.diffuse[c] >= 0.0f && m.diffuse[c] <= 1.0f, SKR_ERR_CORRUPT_SECTION, p,
                        at + 8 + 4 * c);
        }
        SKR_REQUIRE(m.flags == 0 && m.reserved == 0, SKR_ERR_CORRUPT_SECTION, p, at + 24);
        o->texture = m.texture;
        memcpy(o->diffuse, m.diffuse, sizeof o->diffuse);
    }
    return SKR_OK;
}

/* Decode every known section into the block (skr_zstd.c for compressed
 * ones, with one context for them all). */
static skr_result skr_decode(const uint8_t *data, const skr_plan *plan, const skr_ctx *ctx,
                             uint8_t *block)
{
    skr_zstd_decoder zd = {NULL};
    skr_result r = SKR_OK;
    int k;

    for (k = 0; k < SKR_K_COUNT && r == SKR_OK; ++k) {
        const skp_section_entry *e = &plan->entry[k];
        uint8_t *dst = block + plan->at_payload[k];

        if (plan->table_index[k] < 0)
            continue;
        if (e->encoding == SKP_ENCODING_RAW) {
            memcpy(dst, data + e->offset, (size_t)e->raw_size);
            continue;
        }
        r = skr_zstd_decode(&zd, dst, e->raw_size, data + e->offset, e->stored_size);
        if (r != SKR_OK)
            r = skr_fail(ctx, r, e->tag, e->offset);
    }
    skr_zstd_decoder_free(&zd);
    return r;
}

static skr_result skr_fill(const uint8_t *data, const skr_plan *plan, skr_ctx *ctx, uint8_t *block,
                           skr_pack **out)
{
    skr_pack *pack = (skr_pack *)(void *)block;
    skr_section_info *infos = (skr_section_info *)(void *)(block + plan->at_sections);
    skr_payload pl[SKR_K_COUNT];
    uint32_t i;
    int k;

    assert(data); /* skr_scan() accepted it, so it holds at least a header */
    memset(block, 0, (size_t)plan->at_payload[0]);
    for (i = 0; i < plan->section_count; ++i) {
        const skp_section_entry e = skr_read_entry(data, i);

        infos[i].tag = e.tag;
        infos[i].encoding = e.encoding;
        infos[i].offset = e.offset;
        infos[i].stored_size = e.stored_size;
        infos[i].raw_size = e.raw_size;
        infos[i].item_count = e.item_count;
        infos[i].known = skr_known_index(e.tag) >= 0;
    }

    SKR_CHECK(skr_decode(data, plan, ctx, block));
    for (k = 0; k < SKR_K_COUNT; ++k)
        SKR_CHECK(skr_payload_open(ctx, plan, block, k, &pl[k]));

    pack->joints = (const skr_joint *)(const void *)(block + plan->at_joints);
    pack->meshes = (const skr_mesh *)(const void *)(block + plan->at_meshes);
    pack->materials = (const skr_material *)(const void *)(block + plan->at_materials);
    pack->textures = (const skr_texture *)(const void *)(block + plan->at_textures);
    pack->clips = (const skr_clip *)(const void *)(block + plan->at_clips);
    pack->meta = (const skr_meta *)(const void *)(block + plan->at_meta);
    pack->sections = infos;

    SKR_CHECK(skr_check_strings(ctx, &pl[SKR_K_STRS]));
    SKR_CHECK(skr_load_meta(ctx, &pl[SKR_K_STRS], &pl[SKR_K_META],
                            (skr_meta *)(void *)(block + plan->at_meta)));
    SKR_CHECK(skr_load_joints(ctx, &pl[SKR_K_STRS], &pl[SKR_K_SKEL],
                              (skr_joint *)(void *)(block + plan->at_joints)));
    {
        skr_transform *bind = (skr_transform *)(void *)(block + plan->at_bind);
        const skr_joint *joints = pack->joints;
        for (i = 0; i < pl[SKR_K_SKEL].count; ++i) {
            memcpy(bind[i].translation, joints[i].translation, sizeof bind[i].translation);
            memcpy(bind[i].rotation, joints[i].rotation, sizeof bind[i].rotation);
            memcpy(bind[i].scale, joints[i].scale, sizeof bind[i].scale);
        }
        pack->bind_pose = bind;
    }
    if (pl[SKR_K_SKEL].count == 0 && (pl[SKR_K_MESH].count > 0 || pl[SKR_K_CLIP].count > 0))
        return skr_payload_fail(ctx, SKR_ERR_CORRUPT_SECTION, &pl[SKR_K_SKEL], 0);
    SKR_CHECK(skr_load_textures(ctx, &pl[SKR_K_STRS], &pl[SKR_K_TEXS],
                                (skr_texture *)(void *)(block + plan->at_textures)));
    SKR_CHECK(skr_load_materials(ctx, &pl[SKR_K_STRS], &pl[SKR_K_MATL], pl[SKR_K_TEXS].count,
                                 (skr_material *)(void *)(block + plan->at_materials)));
    SKR_CHECK(skr_load_meshes(
        ctx, &pl[SKR_K_STRS], &pl[SKR_K_MESH], pl[SKR_K_MATL].count, pl[SKR_K_SKEL].count,
        block + plan->at_mesh_decoded,
        plan->table_index[SKR_K_MESH] >= 0 ? plan->entry[SKR_K_MESH].decoded_size : 0,
        (skr_mesh *)(void *)(block + plan->at_meshes)));
    SKR_CHECK(skr_load_clips(ctx, &pl[SKR_K_STRS], &pl[SKR_K_CLIP], pl[SKR_K_SKEL].count,
                             (skr_clip *)(void *)(block + plan->at_clips),
                             (skr_track *)(void *)(block + plan->at_tracks),
                             (skr_track_data *)(void *)(block + plan->at_track_data),
                             (skr_clip_stream *)(void *)(block + plan->at_streams)));

    {
        skp_file_header h;
        memcpy(&h, data, sizeof h);
        pack->version_major = h.version_major;
        pack->version_minor = h.version_minor;
        pack->file_size = h.file_size;
    }
    pack->joint_count = pl[SKR_K_SKEL].count;
    pack->mesh_count = pl[SKR_K_MESH].count;
    pack->material_count = pl[SKR_K_MATL].count;
    pack->texture_count = pl[SKR_K_TEXS].count;
    pack->clip_count = pl[SKR_K_CLIP].count;
    pack->meta_count = pl[SKR_K_META].count;
    pack->section_count = plan->section_count;
    pack->owns_memory = 0;
    *out = pack;
    return SKR_OK;
}

/* ---- public API --------------------------------------------------------- */

static void *skr_default_alloc(size_t size, void *user)
{
    (void)user;
    return malloc(size);
}

static void skr_default_free(void *ptr, void *user)
{
    (void)user;
    free(ptr);
}

static const skr_allocator skr_default_allocator = {skr_default_alloc, skr_default_free, NULL};

skr_load_desc skr_load_desc_defaults(const skr_load_desc *desc)
{
    skr_load_desc d;

    if (desc)
        d = *desc;
    else
        memset(&d, 0, sizeof d);
    if (!d.allocator)
        d.allocator = &skr_default_allocator;
    return d;
}

static skr_result skr_fail_early(skr_load_report *report, skr_result result)
{
    const skr_ctx ctx = {report, 0, 0};
    return skr_fail(&ctx, result, 0, 0);
}

skr_result skr_pack_size(const void *data, size_t size, size_t *out_size)
{
    skr_ctx ctx = {NULL, 0, 0};
    skr_plan plan;
    skr_result r;

    if (!out_size || (!data && size != 0))
        return SKR_ERR_INVALID_ARGUMENT;
    r = skr_scan((const uint8_t *)data, size, &ctx, &plan);
    if (r == SKR_OK)
        *out_size = (size_t)plan.total;
    return r;
}

skr_result skr_pack_load_into(const void *data, size_t size, void *buffer, size_t buffer_size,
                              skr_load_report *report, skr_pack **out)
{
    skr_ctx ctx = {report, 0, 0};
    skr_plan plan;
    skr_result r;

    if (!out || !buffer || (!data && size != 0) || (uintptr_t)buffer % SKP_ALIGN != 0)
        return skr_fail_early(report, SKR_ERR_INVALID_ARGUMENT);
    r = skr_scan((const uint8_t *)data, size, &ctx, &plan);
    if (r != SKR_OK)
        return r;
    if (buffer_size < plan.total)
        return skr_fail(&ctx, SKR_ERR_BUFFER_TOO_SMALL, 0, 0);
    return skr_fill((const uint8_t *)data, &plan, &ctx, (uint8_t *)buffer, out);
}

skr_result skr_pack_load_memory(const void *data, size_t size, const skr_load_desc *desc,
                                skr_pack **out)
{
    const skr_load_desc d = skr_load_desc_defaults(desc);
    skr_ctx ctx = {d.report, 0, 0};
    skr_plan plan;
    skr_pack *pack = NULL;
    void *block;
    skr_result r;

    if (!out || (!data && size != 0) || !d.allocator->alloc || !d.allocator->free)
        return skr_fail_early(d.report, SKR_ERR_INVALID_ARGUMENT);
    r = skr_scan((const uint8_t *)data, size, &ctx, &plan);
    if (r != SKR_OK)
        return r;
    block = d.allocator->alloc((size_t)plan.total, d.allocator->user);
    if (!block)
        return skr_fail(&ctx, SKR_ERR_OUT_OF_MEMORY, 0, 0);
    r = skr_fill((const uint8_t *)data, &plan, &ctx, (uint8_t *)block, &pack);
    if (r != SKR_OK) {
        d.allocator->free(block, d.allocator->user);
        return r;
    }
    pack->allocator = *d.allocator;
    pack->owns_memory = 1;
    *out = pack;
    return SKR_OK;
}

skr_result skr_pack_load_file(const char *path, const skr_load_desc *desc, skr_pack **out)
{
    const skr_load_desc d = skr_load_desc_defaults(desc);
    FILE *f;
    long length;
    size_t size;
    void *buffer = NULL;
    skr_result r;

    if (!path || !out || !d.allocator->alloc || !d.allocator->free)
        return skr_fail_early(d.report, SKR_ERR_INVALID_ARGUMENT);
    f = fopen(path, "rb");
    if (!f)
        return skr_fail_early(d.report, SKR_ERR_IO);
    if (fseek(f, 0, SEEK_END) != 0 || (length = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return skr_fail_early(d.report, SKR_ERR_IO);
    }
    if ((unsigned long)length > (unsigned long)(SIZE_MAX / 2)) {
        fclose(f);
        return skr_fail_early(d.report, SKR_ERR_OUT_OF_MEMORY);
    }
    size = (size_t)length;
    if (size > 0) {
        buffer = d.allocator->alloc(size, d.allocator->user);
        if (!buffer) {
            fclose(f);
            return skr_fail_early(d.report, SKR_ERR_OUT_OF_MEMORY);
        }
        /* A file that changed size since ftell reads short or has more. */
        if (fread(buffer, 1, size, f) != size || fgetc(f) != EOF) {
            d.allocator->free(buffer, d.allocator->user);
            fclose(f);
            return skr_fail_early(d.report, SKR_ERR_IO);
        }
    }
    fclose(f);
    r = skr_pack_load_memory(buffer, size, &d, out);
    if (buffer)
        d.allocator->free(buffer, d.allocator->user);
    return r;
}

void skr_pack_free(skr_pack *pack)
{
    if (pack && pack->owns_memory)
        pack->allocator.free(pack, pack->allocator.user);
}
