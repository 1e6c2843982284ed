/* test_pack_builder.c - see test_pack_builder.h. */
#include "test_pack_builder.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <meshoptimizer.h>
#include <zstd.h>

#include "skr_math.h"

static void tpb_die(const char *what)
{
    fprintf(stderr, "test_pack_builder: %s\n", what);
    abort();
}

void tpb_buf_put(tpb_buf *b, const void *data, size_t size)
{
    if (b->size + size > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->size + size)
            cap *= 2;
        b->data = (uint8_t *)realloc(b->data, cap);
        if (!b->data)
            tpb_die("out of memory");
        b->cap = cap;
    }
    if (size)
        memcpy(b->data + b->size, data, size);
    b->size += size;
}

void tpb_buf_zeros(tpb_buf *b, size_t size)
{
    static const uint8_t zero[64];

    while (size > 0) {
        const size_t n = size < sizeof zero ? size : sizeof zero;
        tpb_buf_put(b, zero, n);
        size -= n;
    }
}

size_t tpb_buf_align(tpb_buf *b)
{
    tpb_buf_zeros(b, (16 - b->size % 16) % 16);
    return b->size;
}

void tpb_buf_free(tpb_buf *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}

tpb_section *tpb_add(tpb_pack *p, uint32_t tag, uint32_t encoding)
{
    tpb_section *s;

    if (p->section_count >= TPB_MAX_SECTIONS)
        tpb_die("too many sections");
    s = &p->sections[p->section_count++];
    memset(s, 0, sizeof *s);
    s->tag = tag;
    s->encoding = encoding;
    return s;
}

tpb_section *tpb_find(tpb_pack *p, uint32_t tag)
{
    uint32_t i;

    for (i = 0; i < p->section_count; ++i) {
        if (p->sections[i].tag == tag)
            return &p->sections[i];
    }
    return NULL;
}

void tpb_remove(tpb_pack *p, uint32_t tag)
{
    uint32_t i;

    for (i = 0; i < p->section_count; ++i) {
        if (p->sections[i].tag == tag) {
            tpb_buf_free(&p->sections[i].payload);
            memmove(&p->sections[i], &p->sections[i + 1],
                    (p->section_count - i - 1) * sizeof p->sections[0]);
            --p->section_count;
            return;
        }
    }
    tpb_die("tpb_remove: no such section");
}

void tpb_pack_copy(tpb_pack *dst, const tpb_pack *src)
{
    uint32_t i;

    *dst = *src;
    for (i = 0; i < src->section_count; ++i) {
        memset(&dst->sections[i].payload, 0, sizeof(tpb_buf));
        tpb_buf_put(&dst->sections[i].payload, src->sections[i].payload.data,
                    src->sections[i].payload.size);
    }
}

void tpb_pack_free(tpb_pack *p)
{
    uint32_t i;

    for (i = 0; i < p->section_count; ++i)
        tpb_buf_free(&p->sections[i].payload);
    p->section_count = 0;
}

void *tpb_at(tpb_pack *p, uint32_t tag, size_t offset)
{
    tpb_section *s = tpb_find(p, tag);

    if (!s || offset >= s->payload.size)
        tpb_die("tpb_at: no such section or offset");
    return s->payload.data + offset;
}

skp_section_entry tpb_entry_get(const uint8_t *file, uint32_t index)
{
    skp_section_entry e;

    memcpy(&e, file + sizeof(skp_file_header) + index * sizeof e, sizeof e);
    return e;
}

void tpb_fix_table_checksum(uint8_t *file)
{
    skp_file_header h;
    uint32_t crc;

    memcpy(&h, file, sizeof h);
    h.table_checksum = 0;
    crc = skr_crc32(0, &h, sizeof h);
    crc = skr_crc32(crc, file + sizeof h, (size_t)h.section_count * sizeof(skp_section_entry));
    h.table_checksum = crc;
    memcpy(file, &h, sizeof h);
}

void tpb_entry_set(uint8_t *file, uint32_t index, const skp_section_entry *e)
{
    memcpy(file + sizeof(skp_file_header) + index * sizeof *e, e, sizeof *e);
    tpb_fix_table_checksum(file);
}

uint8_t *tpb_assemble(const tpb_pack *p, size_t *size)
{
    tpb_buf file = {0};
    skp_file_header h;
    skp_section_entry entries[TPB_MAX_SECTIONS];
    uint8_t *out;
    uint32_t i;

    memset(&h, 0, sizeof h);
    memset(entries, 0, sizeof entries);
    tpb_buf_zeros(&file, sizeof h + p->section_count * sizeof(skp_section_entry));
    tpb_buf_align(&file);
    for (i = 0; i < p->section_count; ++i) {
        const tpb_section *s = &p->sections[i];
        skp_section_entry *e = &entries[i];

        e->tag = s->tag;
        e->encoding = s->encoding;
        e->offset = file.size;
        e->raw_size = s->payload.size;
        e->item_count = s->item_count;
        e->aux_count = s->aux_count;
        e->decoded_size = s->decoded_size;
        if (s->encoding == SKP_ENCODING_ZSTD) {
            const size_t bound = ZSTD_compressBound(s->payload.size);
            void *z = malloc(bound);
            size_t n;

            if (!z)
                tpb_die("out of memory");
            n = ZSTD_compress(z, bound, s->payload.data, s->payload.size, 3);
            if (ZSTD_isError(n))
                tpb_die("ZSTD_compress failed");
            tpb_buf_put(&file, z, n);
            e->stored_size = n;
            free(z);
        } else {
            tpb_buf_put(&file, s->payload.data, s->payload.size);
            e->stored_size = s->payload.size;
        }
        e->checksum = skr_crc32(0, file.data + e->offset, (size_t)e->stored_size);
        tpb_buf_align(&file);
    }
    if (!file.data)
        tpb_die("nothing assembled");
    memcpy(h.magic, SKP_MAGIC, SKP_MAGIC_SIZE);
    h.version_major = p->version_major;
    h.version_minor = p->version_minor;
    h.section_count = p->section_count;
    h.file_size = file.size;
    memcpy(file.data, &h, sizeof h);
    memcpy(file.data + sizeof h, entries, p->section_count * sizeof entries[0]);
    tpb_fix_table_checksum(file.data);

    /* Exactly sized, so AddressSanitizer sees any read past the end. */
    out = (uint8_t *)malloc(file.size ? file.size : 1);
    if (!out)
        tpb_die("out of memory");
    memcpy(out, file.data, file.size);
    *size = file.size;
    tpb_buf_free(&file);
    return out;
}

/* ---- the sample character ---------------------------------------------- */

#define TPB_S45 0.70710678118654752f

const char *const tpb_joint_names[TPB_JOINT_COUNT] = {"root", "spine", "head"};
const int32_t tpb_joint_parents[TPB_JOINT_COUNT] = {-1, 0, 1};
const float tpb_joint_t[TPB_JOINT_COUNT][3] = {{0, 0, 0}, {0, 1, 0}, {0, 0.5f, 0}};
const float tpb_joint_r[TPB_JOINT_COUNT][4] = {
    {0, 0, 0, 1}, {0, 0, TPB_S45, TPB_S45}, {0, 0, 0, 1}};
const float tpb_joint_s[TPB_JOINT_COUNT][3] = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};

const char *const tpb_mesh_name = "body";
const float tpb_positions[TPB_VERTEX_COUNT][3] = {{0, 0, 0}, {1, 0, 0}, {1, 2, 0}, {0, 2, 0}};
const float tpb_normals[TPB_VERTEX_COUNT][3] = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
const float tpb_uvs[TPB_VERTEX_COUNT][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
const uint16_t tpb_joints[TPB_VERTEX_COUNT][4] = {
    {0, 1, 0, 0}, {1, 0, 0, 0}, {2, 1, 0, 0}, {2, 0, 0, 0}};
const float tpb_weights[TPB_VERTEX_COUNT][4] = {
    {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}, {0.75f, 0.25f, 0, 0}, {1, 0, 0, 0}};
const uint32_t tpb_indices[TPB_INDEX_COUNT] = {0, 1, 2, 0, 2, 3};
const uint16_t tpb_q_positions[TPB_VERTEX_COUNT][4] = {
    {0, 0, 0, 0}, {65535, 0, 0, 0}, {65535, 65535, 0, 0}, {0, 65535, 0, 0}};
const uint16_t tpb_q_uvs[TPB_VERTEX_COUNT][2] = {{0, 0}, {65535, 0}, {65535, 65535}, {0, 65535}};
const uint8_t tpb_q_weights[TPB_VERTEX_COUNT][4] = {
    {128, 127, 0, 0}, {255, 0, 0, 0}, {191, 64, 0, 0}, {255, 0, 0, 0}};

const char *const tpb_material_name = "skin";
const float tpb_diffuse[4] = {0.8f, 0.6f, 0.4f, 1.0f};
const char *const tpb_texture_name = "textures/skin.png";
const uint8_t tpb_texture_bytes[TPB_TEXTURE_BYTES] = {
    0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n', 1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11,
    12,   13,  14,  15,  16,   17,   18,   19,   20, 21, 22, 23, 24, 25, 26, 27, 28, 29};

const float tpb_walk_root_t[TPB_WALK_FRAMES][3] = {
    {0, 0, 0}, {0.5f, 0.1f, 0}, {1.0f, 0.4f, 0}, {1.5f, 0.9f, 0}, {2.0f, 1.6f, 0}};
/* sin and cos of 0, 15, 30, 45, 60 degrees (half angles). */
const float tpb_walk_spine_r[TPB_WALK_FRAMES][4] = {
    {0, 0, 0, 1},
    {0, 0, 0.25881904510252076f, 0.96592582628906831f},
    {0, 0, -0.5f, -0.86602540378443865f},
    {0, 0, TPB_S45, TPB_S45},
    {0, 0, 0.86602540378443865f, 0.5f}};
const float tpb_walk_spine_s[3] = {1.5f, 1.5f, 1.5f};
const float tpb_walk_head_r[4] = {0.38268343236508977f, 0, 0, 0.92387953251128676f};
const float tpb_idle_head_t[3] = {0, 0.6f, 0};

/* A payload under construction: header and room for the records, then
 * blobs appended at 16-aligned offsets. */
typedef struct tpb_payload {
    tpb_buf *b;
    uint32_t count, record_size, aux_count, aux_record_size;
} tpb_payload;

static void tpb_payload_begin(tpb_payload *w, tpb_section *s, uint32_t count, uint32_t record_size,
                              uint32_t aux_count, uint32_t aux_record_size)
{
    skp_payload_header ph;

    w->b = &s->payload;
    w->count = count;
    w->record_size = record_size;
    w->aux_count = aux_count;
    w->aux_record_size = aux_record_size;
    s->item_count = count;
    s->aux_count = aux_count;
    ph.count = count;
    ph.record_size = record_size;
    ph.aux_count = aux_count;
    ph.aux_record_size = aux_record_size;
    tpb_buf_put(w->b, &ph, sizeof ph);
    tpb_buf_zeros(w->b, (size_t)count * record_size + (size_t)aux_count * aux_record_size);
    tpb_buf_align(w->b);
}

static uint32_t tpb_blob(tpb_payload *w, const void *data, size_t size)
{
    const size_t at = tpb_buf_align(w->b);

    tpb_buf_put(w->b, data, size);
    tpb_buf_align(w->b);
    return (uint32_t)at;
}

/* Writes a record and fills the bytes past the known struct with a pattern
 * that a reader must ignore. */
static void tpb_put_at(tpb_payload *w, size_t at, const void *rec, size_t rec_size, size_t stride)
{
    memcpy(w->b->data + at, rec, rec_size);
    memset(w->b->data + at + rec_size, 0xAB, stride - rec_size);
}

static void tpb_record(tpb_payload *w, uint32_t i, const void *rec, size_t rec_size)
{
    tpb_put_at(w, 16 + (size_t)i * w->record_size, rec, rec_size, w->record_size);
}

static void tpb_aux_record(tpb_payload *w, uint32_t i, const void *rec, size_t rec_size)
{
    tpb_put_at(w, 16 + (size_t)w->count * w->record_size + (size_t)i * w->aux_record_size, rec,
               rec_size, w->aux_record_size);
}

/* ---- the compact track table (2.2) ----------------------------------- */

static void tpb_u8(tpb_buf *b, uint32_t v)
{
    const uint8_t byte = (uint8_t)v;
    tpb_buf_put(b, &byte, 1);
}

static void tpb_varint(tpb_buf *b, uint32_t v)
{
    for (; v >= 0x80u; v >>= 7)
        tpb_u8(b, 0x80u | (v & 0x7Fu));
    tpb_u8(b, v);
}

static uint32_t tpb_zigzag(int64_t v)
{
    return v < 0 ? (uint32_t)(-2 * v - 1) : (uint32_t)(2 * v);
}

void tpb_compact_tracks(tpb_pack *p)
{
    tpb_section *s = tpb_find(p, SKP_TAG_CLIPS);
    skp_payload_header ph;
    tpb_buf out = {0};
    skp_track *t;
    size_t records_end, old_blobs, new_blobs, i;
    uint32_t c, k;

    if (!s || s->payload.size < sizeof ph)
        return;
    memcpy(&ph, s->payload.data, sizeof ph);
    if (ph.aux_count == 0 || ph.aux_record_size < sizeof(skp_track))
        return;
    t = (skp_track *)calloc(ph.aux_count, sizeof *t);
    if (!t)
        tpb_die("out of memory");
    records_end =
        16 + (size_t)ph.count * ph.record_size + (size_t)ph.aux_count * ph.aux_record_size;
    old_blobs = (records_end + 15) / 16 * 16;
    for (i = 0; i < ph.aux_count; ++i)
        memcpy(&t[i],
               s->payload.data + 16 + (size_t)ph.count * ph.record_size + i * ph.aux_record_size,
               sizeof t[i]);
    ph.aux_record_size = 0;
    tpb_buf_put(&out, &ph, sizeof ph);
    tpb_buf_put(&out, s->payload.data + 16, (size_t)ph.count * ph.record_size);
    /* The columns, in the order of the spec's table. */
    for (i = 0; i < ph.aux_count; ++i)
        tpb_varint(&out, tpb_zigzag((int64_t)t[i].joint - (i ? (int64_t)t[i - 1].joint : 0)));
    for (i = 0; i < ph.aux_count; ++i)
        tpb_u8(&out,
               (uint32_t)t[i].kind | ((uint32_t)t[i].encoding << 2) | ((uint32_t)t[i].flags << 4));
    for (i = 0; i < ph.aux_count; ++i)
        if (t[i].encoding != SKP_TRACK_QUANTIZED)
            tpb_varint(&out, (uint32_t)((t[i].data - old_blobs) / 16));
    for (i = 0; i < ph.aux_count; ++i)
        if (t[i].encoding == SKP_TRACK_QUANTIZED)
            tpb_u8(&out, t[i].key_bits);
    for (k = 0; k < 4; ++k)
        for (i = 0; i < ph.aux_count; ++i)
            if (t[i].encoding == SKP_TRACK_QUANTIZED) {
                uint8_t bytes[4];
                memcpy(bytes, &t[i].step, 4);
                tpb_u8(&out, bytes[k]);
            }
    for (i = 0; i < ph.aux_count; ++i)
        if (t[i].encoding == SKP_TRACK_QUANTIZED)
            for (c = 0; c < ((t[i].flags & SKP_TRACK_FOUR_COMPONENTS) ? 4u : 3u); ++c)
                tpb_varint(&out, tpb_zigzag(t[i].base[c]));
    for (i = 0; i < ph.aux_count; ++i)
        if (t[i].encoding == SKP_TRACK_QUANTIZED) {
            tpb_u8(&out, t[i].shifts & 0xFFu);
            tpb_u8(&out, t[i].shifts >> 8);
        }
    for (i = 0; i < ph.aux_count; ++i)
        if (t[i].encoding == SKP_TRACK_QUANTIZED) {
            tpb_u8(&out, t[i].key_shifts & 0xFFu);
            tpb_u8(&out, (t[i].key_shifts >> 8) & 0xFFu);
        }
    new_blobs = tpb_buf_align(&out);
    if (s->payload.size > old_blobs)
        tpb_buf_put(&out, s->payload.data + old_blobs, s->payload.size - old_blobs);
    /* The clips' streams moved with the blobs. */
    for (c = 0; c < ph.count; ++c) {
        uint32_t stream;
        memcpy(&stream, out.data + 16 + (size_t)c * ph.record_size + offsetof(skp_clip, stream), 4);
        if (stream) {
            stream = (uint32_t)(stream - old_blobs + new_blobs);
            memcpy(out.data + 16 + (size_t)c * ph.record_size + offsetof(skp_clip, stream), &stream,
                   4);
        }
    }
    tpb_buf_free(&s->payload);
    s->payload = out;
    if (p->version_major == 2 && p->version_minor < SKP_VERSION_MINOR_TRACK_TABLE)
        p->version_minor = SKP_VERSION_MINOR_TRACK_TABLE;
    free(t);
}

static uint32_t tpb_string(tpb_buf *strs, const char *s)
{
    const uint32_t at = (uint32_t)strs->size;

    tpb_buf_put(strs, s, strlen(s) + 1);
    return at;
}

void tpb_make_sample(tpb_pack *p, const tpb_options *opt)
{
    const uint32_t enc = opt && opt->encoding ? opt->encoding : SKP_ENCODING_RAW;
    const uint32_t extra = opt ? opt->extra_record_bytes : 0;
    tpb_section *strs_sec, *s;
    tpb_buf *strs;
    tpb_payload w;
    uint32_t i;
    float model[TPB_JOINT_COUNT][16];

    memset(p, 0, sizeof *p);
    p->version_major = SKP_VERSION_MAJOR;
    p->version_minor = SKP_VERSION_MINOR;

    strs_sec = tpb_add(p, SKP_TAG_STRINGS, enc);
    strs = &strs_sec->payload;
    tpb_buf_zeros(strs, 1);

    {
        skp_meta m[2];
        s = tpb_add(p, SKP_TAG_META, enc);
        tpb_payload_begin(&w, s, 2, sizeof(skp_meta) + extra, 0, 0);
        m[0].key = tpb_string(strs, "converter");
        m[0].value = tpb_string(strs, "test_pack_builder");
        m[1].key = tpb_string(strs, "source");
        m[1].value = tpb_string(strs, "builder.x");
        tpb_record(&w, 0, &m[0], sizeof m[0]);
        tpb_record(&w, 1, &m[1], sizeof m[1]);
    }

    s = tpb_add(p, SKP_TAG_SKELETON, enc);
    tpb_payload_begin(&w, s, TPB_JOINT_COUNT, sizeof(skp_joint) + extra, 0, 0);
    for (i = 0; i < TPB_JOINT_COUNT; ++i) {
        skp_joint j;
        float local[16];

        memset(&j, 0, sizeof j);
        j.name = tpb_string(strs, tpb_joint_names[i]);
        j.parent = tpb_joint_parents[i];
        memcpy(j.translation, tpb_joint_t[i], sizeof j.translation);
        memcpy(j.rotation, tpb_joint_r[i], sizeof j.rotation);
        memcpy(j.scale, tpb_joint_s[i], sizeof j.scale);
        skr_mat4_from_trs(local, j.translation, j.rotation, j.scale);
        if (j.parent < 0)
            memcpy(model[i], local, sizeof local);
        else
            skr_mat4_mul(model[i], model[j.parent], local);
        if (!skr_mat4_invert(j.inverse_bind, model[i]))
            tpb_die("singular bind matrix");
        /* The format wants the bottom row exactly 0 0 0 1. */
        j.inverse_bind[3] = j.inverse_bind[7] = j.inverse_bind[11] = 0.0f;
        j.inverse_bind[15] = 1.0f;
        tpb_record(&w, i, &j, sizeof j);
    }

    {
        skp_mesh m;
        s = tpb_add(p, SKP_TAG_MESHES, enc);
        tpb_payload_begin(&w, s, 1, sizeof(skp_mesh) + extra, 0, 0);
        memset(&m, 0, sizeof m);
        m.name = tpb_string(strs, tpb_mesh_name);
        m.material = 0;
        m.vertex_count = TPB_VERTEX_COUNT;
        m.index_count = TPB_INDEX_COUNT;
        m.flags = SKP_MESH_HAS_UVS;
        if (opt && opt->quantized_mesh) {
            /* Normals (0 0 1) are octahedral (0, 0); joints fit a byte. */
            static const int8_t oct[TPB_VERTEX_COUNT][4] = {{0}};
            uint8_t joints[TPB_VERTEX_COUNT][4];
            uint16_t indices[TPB_INDEX_COUNT];
            static const uint8_t formats[SKP_STREAM_COUNT] = {SKP_FORMAT_UNORM16X4, SKP_FORMAT_OCT8,
                                                              SKP_FORMAT_UNORM16X2, SKP_FORMAT_U8X4,
                                                              SKP_FORMAT_UNORM8X4,  SKP_FORMAT_U16};
            static const uint32_t sizes[SKP_STREAM_COUNT] = {
                sizeof tpb_q_positions, sizeof oct,           sizeof tpb_q_uvs,
                sizeof joints,          sizeof tpb_q_weights, sizeof indices};
            for (i = 0; i < TPB_VERTEX_COUNT * 4; ++i)
                joints[i / 4][i % 4] = (uint8_t)tpb_joints[i / 4][i % 4];
            for (i = 0; i < TPB_INDEX_COUNT; ++i)
                indices[i] = (uint16_t)tpb_indices[i];
            const void *data[SKP_STREAM_COUNT] = {tpb_q_positions, oct,           tpb_q_uvs,
                                                  joints,          tpb_q_weights, indices};
            uint32_t *blobs[SKP_STREAM_COUNT] = {&m.positions, &m.normals, &m.uvs,
                                                 &m.joints,    &m.weights, &m.indices};
            for (i = 0; i < SKP_STREAM_COUNT; ++i) {
                m.streams[i].format = formats[i];
                m.streams[i].codec = SKP_CODEC_NONE;
                m.streams[i].size = sizes[i];
                if (opt->quantized_mesh == 2) {
                    unsigned char coded[512];
                    size_t n;
                    if (i == SKP_STREAM_INDICES) {
                        n = meshopt_encodeIndexBuffer(coded, sizeof coded, tpb_indices,
                                                      TPB_INDEX_COUNT);
                        m.streams[i].codec = SKP_CODEC_MESHOPT_INDEX;
                    } else {
                        n = meshopt_encodeVertexBuffer(coded, sizeof coded, data[i],
                                                       TPB_VERTEX_COUNT,
                                                       sizes[i] / TPB_VERTEX_COUNT);
                        m.streams[i].codec = SKP_CODEC_MESHOPT_VERTEX;
                    }
                    if (n == 0)
                        tpb_die("meshopt encoding failed");
                    m.streams[i].size = (uint32_t)n;
                    *blobs[i] = tpb_blob(&w, coded, n);
                } else {
                    *blobs[i] = tpb_blob(&w, data[i], sizes[i]);
                }
            }
            m.uv_max[0] = m.uv_max[1] = 1.0f;
            s->decoded_size = opt->quantized_mesh == 2 ? TPB_QM_DECODED_SIZE : TPB_Q_DECODED_SIZE;
        } else {
            static const uint8_t formats[SKP_STREAM_COUNT] = {SKP_FORMAT_F32X3, SKP_FORMAT_F32X3,
                                                              SKP_FORMAT_F32X2, SKP_FORMAT_U16X4,
                                                              SKP_FORMAT_F32X4, SKP_FORMAT_U32};
            static const uint32_t sizes[SKP_STREAM_COUNT] = {
                sizeof tpb_positions, sizeof tpb_normals, sizeof tpb_uvs,
                sizeof tpb_joints,    sizeof tpb_weights, sizeof tpb_indices};
            m.positions = tpb_blob(&w, tpb_positions, sizeof tpb_positions);
            m.normals = tpb_blob(&w, tpb_normals, sizeof tpb_normals);
            m.uvs = tpb_blob(&w, tpb_uvs, sizeof tpb_uvs);
            m.joints = tpb_blob(&w, tpb_joints, sizeof tpb_joints);
            m.weights = tpb_blob(&w, tpb_weights, sizeof tpb_weights);
            m.indices = tpb_blob(&w, tpb_indices, sizeof tpb_indices);
            for (i = 0; i < SKP_STREAM_COUNT; ++i) {
                m.streams[i].format = formats[i];
                m.streams[i].codec = SKP_CODEC_NONE;
                m.streams[i].size = sizes[i];
            }
        }
        m.bounds_min[0] = 0;
        m.bounds_min[1] = 0;
        m.bounds_min[2] = 0;
        m.bounds_max[0] = 1;
        m.bounds_max[1] = 2;
        m.bounds_max[2] = 0;
        tpb_record(&w, 0, &m, sizeof m);
    }

    {
        skp_material m;
        s = tpb_add(p, SKP_TAG_MATERIALS, enc);
        tpb_payload_begin(&w, s, 1, sizeof(skp_material) + extra, 0, 0);
        memset(&m, 0, sizeof m);
        m.name = tpb_string(strs, tpb_material_name);
        m.texture = 0;
        memcpy(m.diffuse, tpb_diffuse, sizeof m.diffuse);
        tpb_record(&w, 0, &m, sizeof m);
    }

    {
        skp_texture t;
        s = tpb_add(p, SKP_TAG_TEXTURES, enc);
        tpb_payload_begin(&w, s, 1, sizeof(skp_texture) + extra, 0, 0);
        memset(&t, 0, sizeof t);
        t.name = tpb_string(strs, tpb_texture_name);
        t.format = SKP_IMAGE_PNG;
        t.width = 2;
        t.height = 2;
        t.channels = 4;
        t.size = TPB_TEXTURE_BYTES;
        t.data = tpb_blob(&w, tpb_texture_bytes, sizeof tpb_texture_bytes);
        tpb_record(&w, 0, &t, sizeof t);
    }

    {
        skp_clip c[2];
        skp_track t[TPB_WALK_TRACKS + 1];
        s = tpb_add(p, SKP_TAG_CLIPS, enc);
        tpb_payload_begin(&w, s, 2, sizeof(skp_clip) + extra, TPB_WALK_TRACKS + 1,
                          sizeof(skp_track) + extra);
        memset(c, 0, sizeof c);
        memset(t, 0, sizeof t);
        c[0].name = tpb_string(strs, "walk");
        c[0].duration = 1.0f;
        c[0].sample_rate = 4.0f;
        c[0].frame_count = TPB_WALK_FRAMES;
        c[0].first_track = 0;
        c[0].track_count = TPB_WALK_TRACKS;
        c[0].root_joint = 0;
        c[0].flags = SKP_CLIP_LOOP;
        c[1].name = tpb_string(strs, "idle");
        c[1].duration = 0.0f;
        c[1].sample_rate = 30.0f;
        c[1].frame_count = 1;
        c[1].first_track = TPB_WALK_TRACKS;
        c[1].track_count = 1;
        c[1].root_joint = SKP_NONE;
        t[0].joint = 0;
        t[0].kind = SKP_TRACK_TRANSLATION;
        t[0].encoding = SKP_TRACK_UNIFORM;
        t[0].data = tpb_blob(&w, tpb_walk_root_t, sizeof tpb_walk_root_t);
        t[1].joint = 1;
        t[1].kind = SKP_TRACK_ROTATION;
        t[1].encoding = SKP_TRACK_UNIFORM;
        t[1].data = tpb_blob(&w, tpb_walk_spine_r, sizeof tpb_walk_spine_r);
        t[2].joint = 1;
        t[2].kind = SKP_TRACK_SCALE;
        t[2].encoding = SKP_TRACK_CONSTANT;
        t[2].data = tpb_blob(&w, tpb_walk_spine_s, sizeof tpb_walk_spine_s);
        t[3].joint = 2;
        t[3].kind = SKP_TRACK_ROTATION;
        t[3].encoding = SKP_TRACK_CONSTANT;
        t[3].data = tpb_blob(&w, tpb_walk_head_r, sizeof tpb_walk_head_r);
        t[4].joint = 2;
        t[4].kind = SKP_TRACK_TRANSLATION;
        t[4].encoding = SKP_TRACK_CONSTANT;
        t[4].data = tpb_blob(&w, tpb_idle_head_t, sizeof tpb_idle_head_t);
        tpb_record(&w, 0, &c[0], sizeof c[0]);
        tpb_record(&w, 1, &c[1], sizeof c[1]);
        for (i = 0; i < TPB_WALK_TRACKS + 1; ++i)
            tpb_aux_record(&w, i, &t[i], sizeof t[i]);
    }
    (void)strs_sec;
}

/* ---- skeletons and clips from arrays ------------------------------------ */

/* The values a quantized track stores for frame f: x y z of the
 * quaternion with w >= 0 (in the bind frame when relative), or all four with
 * the sign that agrees with frame f - 1 (and w >= 0 at frame 0), or v. */
static uint32_t tpb_stored(const tpb_track_desc *td, uint32_t f, const float bind[4], double out[4])
{
    const uint32_t comps = td->kind == SKP_TRACK_ROTATION ? 4u : 3u;
    float q[4], prev[4], inv[4], r[4];
    uint32_t i, k;

    if (td->kind != SKP_TRACK_ROTATION) {
        for (k = 0; k < 3; ++k)
            out[k] = td->values[(size_t)f * comps + k];
        out[3] = 0.0;
        return 3;
    }
    skr_quat_conjugate(inv, bind);
    /* Four components: follow the signs from frame 0 (quadratic, but the
     * builder makes small clips). */
    for (i = td->four ? 0 : f; i <= f; ++i) {
        memcpy(q, td->values + (size_t)i * 4, sizeof q);
        if (td->relative) {
            skr_quat_mul(r, inv, q);
            memcpy(q, r, sizeof q);
        }
        skr_quat_normalize(q, q);
        if (i == 0 || !td->four ? q[3] < 0.0f : skr_quat_dot(q, prev) < 0.0f) {
            for (k = 0; k < 4; ++k)
                q[k] = -q[k];
        }
        memcpy(prev, q, sizeof prev);
    }
    for (k = 0; k < 4; ++k)
        out[k] = q[k];
    return td->four ? 4u : 3u;
}

void tpb_lattice_value(const tpb_track_desc *td, uint32_t f, float step, const float bind[4],
                       float out[4])
{
    double x[4];
    float v[4], r[4], len2;
    const uint32_t comps = tpb_stored(td, f, bind, x);
    uint32_t k;

    for (k = 0; k < comps; ++k)
        v[k] = (float)llround(x[k] / step) * step;
    if (td->kind != SKP_TRACK_ROTATION) {
        memcpy(out, v, 3 * sizeof(float));
        return;
    }
    if (comps == 3) {
        len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        v[3] = len2 < 1.0f ? sqrtf(1.0f - len2) : 0.0f;
    }
    if (td->relative) {
        skr_quat_mul(r, bind, v);
        skr_quat_normalize_f(out, r);
    } else {
        skr_quat_normalize_f(out, v);
    }
}

/* Bit writer over a tpb_buf, least significant bit first. */
typedef struct tpb_bits {
    tpb_buf *b;
    size_t start; /* byte where bit 0 is */
    uint64_t bit;
} tpb_bits;

static void tpb_put_bits(tpb_bits *w, uint64_t v, uint32_t n)
{
    uint32_t i;

    for (i = 0; i < n; ++i, ++w->bit) {
        const size_t byte = w->start + (size_t)(w->bit >> 3);
        while (w->b->size <= byte)
            tpb_buf_zeros(w->b, 1);
        if ((v >> i) & 1u)
            w->b->data[byte] |= (uint8_t)(1u << (w->bit & 7u));
    }
}

static int64_t tpb_floor_div(int64_t a, int64_t d)
{
    return a >= 0 ? a / d : -((-a + d - 1) / d);
}

static uint32_t tpb_width(int64_t lo, int64_t hi)
{
    uint32_t w = 1;

    if (lo == 0 && hi == 0)
        return 0;
    while (!(lo >= -((int64_t)1 << (w - 1)) && hi < ((int64_t)1 << (w - 1))))
        ++w;
    return w;
}

typedef struct tpb_qtrack {
    int64_t (*n)[4]; /* padded frames */
    int32_t base[4];
    uint32_t key_bits;
    uint32_t comps;
    uint32_t shifts;
    uint32_t key_bits_of[4]; /* per component (key shifts) */
} tpb_qtrack;

/* The header width of residuals whose component c spans lo[c] .. hi[c]
 * (component c takes that width less its shift), and each component's
 * width. */
static uint32_t tpb_header_width(const tpb_qtrack *q, const int64_t lo[4], const int64_t hi[4],
                                 uint32_t widths[4])
{
    uint32_t W = 0, c;

    for (c = 0; c < q->comps; ++c) {
        const uint32_t need = tpb_width(lo[c], hi[c]);
        const uint32_t at = need ? need + SKP_TRACK_SHIFT(q->shifts, c) : 0u;
        W = at > W ? at : W;
    }
    if (W > SKP_MAX_RESIDUAL_BITS)
        tpb_die("a residual needs more than 25 bits with these shifts");
    for (c = 0; c < 4; ++c) {
        const uint32_t s = SKP_TRACK_SHIFT(q->shifts, c);
        widths[c] = W > s ? W - s : 0u;
    }
    return W;
}

static void tpb_put_residual(tpb_bits *w, int64_t r, uint32_t width)
{
    if (width)
        tpb_put_bits(w, (uint64_t)(r + ((int64_t)1 << (width - 1))), width);
}

/* The stream of clip c (its quantized tracks q[0 .. count)). */
static void tpb_stream(tpb_buf *out, const tpb_clip_desc *c, const tpb_qtrack *q, uint32_t count)
{
    const uint32_t g = c->segment_log2 ? c->segment_log2 : 3u, S = 1u << g;
    const uint32_t N = c->frame_count > 1 ? (c->frame_count - 2) / S + 1 : 0;
    const uint32_t hb = SKP_SEGMENT_HEADER_BYTES(g);
    uint64_t row_bits = 0;
    tpb_bits w;
    uint32_t s, t, k, d, i;

    memset(out, 0, sizeof *out);
    for (t = 0; t < count; ++t)
        for (i = 0; i < q[t].comps; ++i)
            row_bits += q[t].key_bits_of[i];
    tpb_buf_zeros(out, 4u * (size_t)N);
    /* 2.2, clip flag bit 2: closing widths, every third track (slots 2, 5,
     * ...) keeping its last key in full, the others the width their key N
     * less key 0 needs (1 when it is 0). */
    uint8_t closing[256] = {0};
    if (c->closing && N > 0) {
        if (count > sizeof closing)
            tpb_die("too many quantized tracks for closing widths");
        for (t = 0; t < count; ++t) {
            uint32_t v = 1;
            for (i = 0; i < q[t].comps; ++i) {
                const int64_t dlt = q[t].n[N * S][i] - q[t].n[0][i];
                const uint32_t need = tpb_width(dlt, dlt);
                v = need > v ? need : v;
            }
            closing[t] = t % 3 == 2 || v > SKP_MAX_RESIDUAL_BITS ? 0 : (uint8_t)v;
        }
        tpb_buf_put(out, closing, count);
        tpb_buf_zeros(out, (4u - count % 4u) % 4u);
    }
    w.b = out;
    w.start = 0;
    w.bit = 8u * (uint64_t)out->size;
    for (k = 0; k <= N; ++k)
        for (t = 0; t < count; ++t)
            for (i = 0; i < q[t].comps; ++i) {
                if (k == N && closing[t]) {
                    /* None for a component whose indices take no bits. */
                    if (q[t].key_bits_of[i])
                        tpb_put_residual(&w, q[t].n[N * S][i] - q[t].n[0][i], closing[t]);
                } else
                    tpb_put_bits(&w, (uint64_t)q[t].n[k * S][i], q[t].key_bits_of[i]);
            }
    (void)row_bits;
    /* The key block ends at a byte; the header block (track-major) follows. */
    const size_t headers = out->size;
    tpb_buf_zeros(out, (size_t)count * N * hb);
    for (s = 0; s < N; ++s) {
        const uint32_t L = c->frame_count - 1 - s * S < S ? c->frame_count - 1 - s * S : S;
        /* The last segment ends at the last frame (clip flag bit 1). */
        const int short_end = c->short_end && s + 1 == N && L < S;
        const size_t block = out->size;
        tpb_bits dw;

        /* The offset table entry, then the data. */
        {
            tpb_bits ow = {out, 0, 32u * (uint64_t)s};
            tpb_put_bits(&ow, (uint64_t)block, 32);
        }
        dw.b = out;
        dw.start = out->size;
        dw.bit = 0;
        for (t = 0; t < count; ++t) {
            const int64_t(*n)[4] = (const int64_t(*)[4])q[t].n;
            const uint32_t C = q[t].comps;
            const int64_t *K0 = n[s * S], *K1 = n[(s + 1) * S];
            uint64_t H = c->keys_mode ? 1u : 0u;
            if (c->keys_mode) {
                const uint32_t last = short_end ? L - 1 : (L < S - 1 ? L : S - 1);
                int64_t lo[4] = {0, 0, 0, 0}, hi[4] = {0, 0, 0, 0}, r;
                uint32_t j, wd[4];
                for (j = 1; j <= last; ++j)
                    for (i = 0; i < C; ++i) {
                        r = n[s * S + j][i] - (K0[i] + tpb_floor_div((K1[i] - K0[i]) * j, S));
                        lo[i] = r < lo[i] ? r : lo[i];
                        hi[i] = r > hi[i] ? r : hi[i];
                    }
                H |= (uint64_t)tpb_header_width(&q[t], lo, hi, wd) << 1;
                for (j = 1; j <= last; ++j) {
                    H |= (uint64_t)1 << (5 + j);
                    for (i = 0; i < C; ++i) {
                        r = n[s * S + j][i] - (K0[i] + tpb_floor_div((K1[i] - K0[i]) * j, S));
                        tpb_put_residual(&dw, r, wd[i]);
                    }
                }
            } else {
                for (d = 1; d <= g; ++d) {
                    const uint32_t h = S >> d;
                    /* With a short end, the nodes before frame L only. */
                    const uint32_t cnt = short_end ? (L > h ? (L - h - 1) / (2 * h) + 1 : 0)
                                                   : (L + 2 * h - 1) / (2 * h);
                    int64_t lo[4] = {0, 0, 0, 0}, hi[4] = {0, 0, 0, 0}, r;
                    uint32_t wd[4];
                    for (i = 0; i < cnt; ++i)
                        for (k = 0; k < C; ++k) {
                            const uint32_t m = s * S + (2 * i + 1) * h;
                            r = n[m][k] - tpb_floor_div(n[m - h][k] + n[m + h][k], 2);
                            lo[k] = r < lo[k] ? r : lo[k];
                            hi[k] = r > hi[k] ? r : hi[k];
                        }
                    H |= (uint64_t)tpb_header_width(&q[t], lo, hi, wd) << (1 + 5 * (d - 1));
                    for (i = 0; i < cnt; ++i)
                        for (k = 0; k < C; ++k) {
                            const uint32_t m = s * S + (2 * i + 1) * h;
                            r = n[m][k] - tpb_floor_div(n[m - h][k] + n[m + h][k], 2);
                            tpb_put_residual(&dw, r, wd[k]);
                        }
                }
            }
            for (i = 0; i < hb; ++i)
                out->data[headers + ((size_t)t * N + s) * hb + i] = (uint8_t)(H >> (8 * i));
        }
    }
    tpb_buf_zeros(out, SKP_STREAM_TAIL);
}

void tpb_make_clips(tpb_pack *p, const tpb_joint_desc *joints, uint32_t joint_count,
                    const tpb_clip_desc *clips, uint32_t clip_count)
{
    tpb_section *s;
    tpb_buf *strs;
    tpb_payload w;
    uint32_t i, c, t, total = 0, first = 0;
    float(*model)[16] = (float(*)[16])malloc(sizeof(float[16]) * (joint_count ? joint_count : 1));

    if (!model)
        tpb_die("out of memory");
    memset(p, 0, sizeof *p);
    p->version_major = SKP_VERSION_MAJOR;
    p->version_minor = SKP_VERSION_MINOR;
    strs = &tpb_add(p, SKP_TAG_STRINGS, SKP_ENCODING_RAW)->payload;
    tpb_buf_zeros(strs, 1);

    s = tpb_add(p, SKP_TAG_SKELETON, SKP_ENCODING_RAW);
    tpb_payload_begin(&w, s, joint_count, sizeof(skp_joint), 0, 0);
    for (i = 0; i < joint_count; ++i) {
        skp_joint j;
        float local[16];

        memset(&j, 0, sizeof j);
        j.name = tpb_string(strs, joints[i].name);
        j.parent = joints[i].parent;
        memcpy(j.translation, joints[i].t, sizeof j.translation);
        memcpy(j.rotation, joints[i].r, sizeof j.rotation);
        memcpy(j.scale, joints[i].s, sizeof j.scale);
        skr_mat4_from_trs(local, j.translation, j.rotation, j.scale);
        if (j.parent < 0)
            memcpy(model[i], local, sizeof local);
        else
            skr_mat4_mul(model[i], model[j.parent], local);
        if (!skr_mat4_invert(j.inverse_bind, model[i]))
            tpb_die("singular bind matrix");
        j.inverse_bind[3] = j.inverse_bind[7] = j.inverse_bind[11] = 0.0f;
        j.inverse_bind[15] = 1.0f;
        tpb_record(&w, i, &j, sizeof j);
    }
    free(model);
    if (clip_count == 0)
        return;

    for (c = 0; c < clip_count; ++c)
        total += clips[c].track_count;
    s = tpb_add(p, SKP_TAG_CLIPS, SKP_ENCODING_RAW);
    tpb_payload_begin(&w, s, clip_count, sizeof(skp_clip), total, sizeof(skp_track));
    for (c = 0; c < clip_count; ++c) {
        const tpb_clip_desc *cd = &clips[c];
        const uint32_t g = cd->segment_log2 ? cd->segment_log2 : 3u, S = 1u << g;
        const uint32_t N = cd->frame_count > 1 ? (cd->frame_count - 2) / S + 1 : 0;
        const uint32_t pad = N * S + 1;
        tpb_qtrack *q = (tpb_qtrack *)calloc(cd->track_count ? cd->track_count : 1, sizeof *q);
        uint32_t qn = 0;
        skp_clip rec;

        if (!q)
            tpb_die("out of memory");
        memset(&rec, 0, sizeof rec);
        rec.name = tpb_string(strs, cd->name);
        rec.duration = cd->duration;
        rec.sample_rate = cd->sample_rate;
        rec.frame_count = cd->frame_count;
        rec.first_track = first;
        rec.track_count = cd->track_count;
        rec.root_joint = cd->root_joint;
        rec.flags = cd->flags | (cd->short_end && N > 0 ? SKP_CLIP_SHORT_END : 0u) |
                    (cd->closing && N > 0 ? SKP_CLIP_CLOSING_KEY : 0u);
        for (t = 0; t < cd->track_count; ++t) {
            const tpb_track_desc *td = &cd->tracks[t];
            const uint32_t comps = td->kind == SKP_TRACK_ROTATION ? 4u : 3u;
            skp_track tr;

            memset(&tr, 0, sizeof tr);
            tr.joint = td->joint;
            tr.kind = td->kind;
            tr.encoding = td->encoding;
            if (td->encoding != SKP_TRACK_QUANTIZED) {
                const size_t n = td->encoding == SKP_TRACK_UNIFORM ? cd->frame_count : 1;
                tr.data = tpb_blob(&w, td->values, n * comps * sizeof(float));
            } else {
                tpb_qtrack *qt = &q[qn++];
                uint32_t f, k;
                qt->n = (int64_t(*)[4])calloc(pad, sizeof(int64_t[4]));
                if (!qt->n)
                    tpb_die("out of memory");
                for (f = 0; f < pad; ++f) {
                    double x[4];
                    const uint32_t src = f < cd->frame_count ? f : cd->frame_count - 1;
                    qt->comps = tpb_stored(td, src, joints[td->joint].r, x);
                    for (k = 0; k < qt->comps; ++k)
                        qt->n[f][k] = llround(x[k] / cd->step);
                }
                memset(qt->base, 0, sizeof qt->base);
                /* Each component's origin, and the bits its indices need. */
                uint32_t need[4] = {0, 0, 0, 0};
                qt->key_bits = 0;
                for (k = 0; k < qt->comps; ++k) {
                    int64_t lo = qt->n[0][k], top = 0;
                    for (f = 0; f < pad; ++f)
                        lo = qt->n[f][k] < lo ? qt->n[f][k] : lo;
                    qt->base[k] = (int32_t)lo;
                    for (f = 0; f < pad; ++f) {
                        qt->n[f][k] -= lo;
                        top = qt->n[f][k] > top ? qt->n[f][k] : top;
                    }
                    while (((int64_t)1 << need[k]) <= top)
                        ++need[k];
                    qt->key_bits = need[k] > qt->key_bits ? need[k] : qt->key_bits;
                }
                for (k = 0; k < qt->comps; ++k) {
                    const uint32_t gap = qt->key_bits - need[k];
                    const uint32_t shift = !td->tight_keys             ? 0u
                                           : gap > SKP_MAX_WIDTH_SHIFT ? SKP_MAX_WIDTH_SHIFT
                                                                       : gap;
                    qt->key_bits_of[k] = qt->key_bits - shift;
                    tr.key_shifts |= shift << (4 * k);
                }
                tr.step = cd->step;
                memcpy(tr.base, qt->base, sizeof tr.base);
                tr.key_bits = (uint8_t)qt->key_bits;
                tr.flags = (uint8_t)((td->relative ? SKP_TRACK_RELATIVE_TO_BIND : 0) |
                                     (td->four ? SKP_TRACK_FOUR_COMPONENTS : 0));
                qt->shifts = td->shifts;
                tr.shifts = (uint16_t)td->shifts;
            }
            tpb_aux_record(&w, first + t, &tr, sizeof tr);
        }
        if (qn) {
            tpb_buf stream;
            tpb_stream(&stream, cd, q, qn);
            rec.stream = tpb_blob(&w, stream.data, stream.size);
            rec.stream_size = (uint32_t)stream.size;
            rec.segment_log2 = (uint8_t)g;
            tpb_buf_free(&stream);
            for (t = 0; t < qn; ++t)
                free(q[t].n);
        }
        free(q);
        tpb_record(&w, c, &rec, sizeof rec);
        first += cd->track_count;
    }
}

skr_pack *tpb_load(const tpb_pack *p)
{
    size_t size = 0;
    uint8_t *file = tpb_assemble(p, &size);
    skr_pack *pack = NULL;
    skr_load_report rep;
    skr_load_desc desc;
    skr_result r;

    memset(&desc, 0, sizeof desc);
    memset(&rep, 0, sizeof rep);
    desc.report = &rep;
    r = skr_pack_load_memory(file, size, &desc, &pack);
    free(file);
    if (r != SKR_OK) {
        char tag[5];
        skr_tag_str(rep.section_tag, tag);
        fprintf(stderr, "test_pack_builder: pack does not load: %s (section %s, offset %llu)\n",
                skr_result_str(r), tag, (unsigned long long)rep.offset);
        abort();
    }
    return pack;
}

skr_pack *tpb_load_clips(const tpb_joint_desc *joints, uint32_t joint_count,
                         const tpb_clip_desc *clips, uint32_t clip_count)
{
    tpb_pack p;
    skr_pack *pack;

    tpb_make_clips(&p, joints, joint_count, clips, clip_count);
    pack = tpb_load(&p);
    tpb_pack_free(&p);
    return pack;
}

/* ---- a skinned tube ------------------------------------------------------ */

void tpb_make_tube(tpb_pack *p, const tpb_tube_options *opt)
{
    const float length = opt->length > 0.0f ? opt->length : 2.0f;
    const float radius = opt->radius > 0.0f ? opt->radius : 0.25f;
    const float radius_top = opt->radius_top > 0.0f ? opt->radius_top : radius;
    const uint32_t rings = opt->rings ? opt->rings : 21, sides = opt->sides ? opt->sides : 24;
    const uint32_t n = rings * sides, index_count = (rings - 1) * sides * 6;
    const int ax = opt->axis, au = (ax + 1) % 3, av = (ax + 2) % 3;
    const float sign = opt->negative ? -1.0f : 1.0f;
    tpb_payload w;

    /* STRS, SKEL and the clip from the builder's clip writer */
    const double half = 0.5 * opt->twist_degrees * 3.14159265358979323846 / 180.0;
    float twist[4] = {0, 0, 0, (float)cos(half)};
    twist[ax] = sign * (float)sin(half);
    tpb_joint_desc joints[2] = {{"base", -1, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}},
                                {"twist", 0, {0, 0, 0}, {0, 0, 0, 1}, {1, 1, 1}}};
    joints[1].t[ax] = sign * 0.5f * length;
    const tpb_track_desc track = {1, SKP_TRACK_ROTATION, SKP_TRACK_CONSTANT, twist, 0};
    const tpb_clip_desc clip = {.name = "twist",
                                .duration = 1.0f,
                                .sample_rate = 1.0f,
                                .frame_count = 2,
                                .flags = SKP_CLIP_LOOP,
                                .root_joint = SKP_NONE,
                                .tracks = &track,
                                .track_count = 1};
    tpb_make_clips(p, joints, 2, &clip, 1);
    tpb_buf *strs = &tpb_find(p, SKP_TAG_STRINGS)->payload;

    {
        skp_meta m[2];
        const uint32_t count = opt->up ? 2 : 1;
        tpb_section *s = tpb_add(p, SKP_TAG_META, SKP_ENCODING_RAW);
        tpb_payload_begin(&w, s, count, sizeof(skp_meta), 0, 0);
        m[0].key = tpb_string(strs, "converter");
        m[0].value = tpb_string(strs, "test_pack_builder tube");
        tpb_record(&w, 0, &m[0], sizeof m[0]);
        if (opt->up) {
            m[1].key = tpb_string(strs, "up");
            m[1].value = tpb_string(strs, opt->up);
            tpb_record(&w, 1, &m[1], sizeof m[1]);
        }
    }

    {
        float *pos = malloc(sizeof(float) * 3 * n), *nrm = malloc(sizeof(float) * 3 * n);
        float *uv = malloc(sizeof(float) * 2 * n), *wt = malloc(sizeof(float) * 4 * n);
        uint16_t *jt = malloc(sizeof(uint16_t) * 4 * n);
        uint32_t *idx = malloc(sizeof(uint32_t) * index_count);
        if (!pos || !nrm || !uv || !wt || !jt || !idx)
            tpb_die("out of memory");
        skp_mesh m;
        memset(&m, 0, sizeof m);
        for (int c = 0; c < 3; ++c) {
            m.bounds_min[c] = INFINITY;
            m.bounds_max[c] = -INFINITY;
        }
        for (uint32_t r = 0; r < rings; ++r) {
            const float f = (float)r / (float)(rings - 1);
            const float h = f * length, rad = radius + (radius_top - radius) * f;
            float t1 = (f - 0.3f) / 0.4f;
            t1 = t1 < 0.0f ? 0.0f : t1 > 1.0f ? 1.0f : t1;
            for (uint32_t k = 0; k < sides; ++k) {
                const uint32_t i = r * sides + k;
                const double a = 2.0 * 3.14159265358979323846 * k / sides;
                float *pp = pos + 3 * i, *nn = nrm + 3 * i;
                pp[ax] = sign * h;
                pp[au] = rad * (float)cos(a);
                pp[av] = rad * (float)sin(a);
                nn[ax] = 0.0f;
                nn[au] = (float)cos(a);
                nn[av] = (float)sin(a);
                uv[2 * i] = (float)k / (float)sides;
                uv[2 * i + 1] = f;
                jt[4 * i] = 0;
                jt[4 * i + 1] = 1;
                jt[4 * i + 2] = jt[4 * i + 3] = 0;
                wt[4 * i] = 1.0f - t1;
                wt[4 * i + 1] = t1;
                wt[4 * i + 2] = wt[4 * i + 3] = 0.0f;
                for (int c = 0; c < 3; ++c) {
                    if (pp[c] < m.bounds_min[c])
                        m.bounds_min[c] = pp[c];
                    if (pp[c] > m.bounds_max[c])
                        m.bounds_max[c] = pp[c];
                }
            }
        }
        uint32_t q = 0;
        for (uint32_t r = 0; r + 1 < rings; ++r)
            for (uint32_t k = 0; k < sides; ++k) {
                const uint32_t a = r * sides + k, b = r * sides + (k + 1) % sides;
                const uint32_t c = a + sides, d = b + sides;
                /* counter-clockwise seen from outside; along -axis the
                 * rings run the other way, so the winding flips */
                const uint32_t tri[6] = {a, b, d, a, d, c}, flip[6] = {a, d, b, a, c, d};
                memcpy(idx + q, opt->negative ? flip : tri, sizeof tri);
                q += 6;
            }
        tpb_section *s = tpb_add(p, SKP_TAG_MESHES, SKP_ENCODING_RAW);
        tpb_payload_begin(&w, s, 1, sizeof(skp_mesh), 0, 0);
        m.name = tpb_string(strs, "tube");
        m.material = 0;
        m.vertex_count = n;
        m.index_count = index_count;
        m.flags = SKP_MESH_HAS_UVS;
        m.positions = tpb_blob(&w, pos, sizeof(float) * 3 * n);
        m.normals = tpb_blob(&w, nrm, sizeof(float) * 3 * n);
        m.uvs = tpb_blob(&w, uv, sizeof(float) * 2 * n);
        m.joints = tpb_blob(&w, jt, sizeof(uint16_t) * 4 * n);
        m.weights = tpb_blob(&w, wt, sizeof(float) * 4 * n);
        m.indices = tpb_blob(&w, idx, sizeof(uint32_t) * index_count);
        {
            /* Float streams, stored as they are (the 1.0 formats). */
            static const uint8_t formats[SKP_STREAM_COUNT] = {SKP_FORMAT_F32X3, SKP_FORMAT_F32X3,
                                                              SKP_FORMAT_F32X2, SKP_FORMAT_U16X4,
                                                              SKP_FORMAT_F32X4, SKP_FORMAT_U32};
            const uint32_t sizes[SKP_STREAM_COUNT] = {12 * n, 12 * n, 8 * n,
                                                      8 * n,  16 * n, 4 * index_count};
            for (int i = 0; i < SKP_STREAM_COUNT; ++i) {
                m.streams[i].format = formats[i];
                m.streams[i].codec = SKP_CODEC_NONE;
                m.streams[i].size = sizes[i];
            }
        }
        tpb_record(&w, 0, &m, sizeof m);
        free(pos);
        free(nrm);
        free(uv);
        free(wt);
        free(jt);
        free(idx);
    }

    {
        skp_material m;
        tpb_section *s = tpb_add(p, SKP_TAG_MATERIALS, SKP_ENCODING_RAW);
        tpb_payload_begin(&w, s, 1, sizeof(skp_material), 0, 0);
        memset(&m, 0, sizeof m);
        m.name = tpb_string(strs, "clay");
        m.texture = SKP_NONE;
        m.diffuse[0] = 0.85f;
        m.diffuse[1] = 0.55f;
        m.diffuse[2] = 0.3f;
        m.diffuse[3] = 1.0f;
        tpb_record(&w, 0, &m, sizeof m);
    }
}
