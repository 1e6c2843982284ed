/*
 * skc_write.c - the pack writer: skc_model -> bytes of formats/skelpack.h.
 *
 * Outline:
 *   1. check the whole model against every limit and rule the reader
 *      enforces (skc_validate.c);
 *   2. encode every mesh (skc_mesh_encode.c), then build each payload
 *      (META, SKEL, MESH, MATL, TEXS, CLIP) in memory, interning strings
 *      into one table in a fixed order;
 *   3. compress each section with zstd where that shrinks it, on several
 *      threads (skc_sections.c);
 *   4. lay out header, table and sections, fill in checksums;
 *   5. load the result with the runtime as a self-check, and measure each
 *      mesh it decoded against the model (a note under --verbose);
 *   6. write it atomically (skc_file.c).
 *
 * The output depends only on the model: no clocks, no pointers, every pad
 * and reserved byte zero, the same zstd levels whatever the threads.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_pipeline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_buf.h"
#include "skc_file.h"
#include "skc_mesh_encode.h"
#include "skc_mesh_error.h"
#include "skc_sections.h"
#include "skc_track_table.h"
#include "skc_validate.h"
#include "skelpack.h"
#include "skr.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "skc_write.c copies records as they are in memory; it needs a little-endian host"
#endif

/* ---- payloads ------------------------------------------------------------- */

static void payload_header(skc_buf *b, uint32_t count, uint32_t record_size, uint32_t aux_count,
                           uint32_t aux_record_size)
{
    skp_payload_header h;
    memset(&h, 0, sizeof(h));
    h.count = count;
    h.record_size = record_size;
    h.aux_count = aux_count;
    h.aux_record_size = aux_record_size;
    skc_buf_append(b, &h, sizeof(h));
}

/* The model's pairs, then the writer's own (mesh_meta). */
static void build_meta(skc_buf *b, skc_strtab *st, const skc_model *m, const skc_meta *extra,
                       size_t extra_count)
{
    payload_header(b, (uint32_t)(m->meta_count + extra_count), sizeof(skp_meta), 0, 0);
    for (size_t i = 0; i < m->meta_count + extra_count; ++i) {
        const skc_meta *pair = i < m->meta_count ? &m->meta[i] : &extra[i - m->meta_count];
        skp_meta r;
        memset(&r, 0, sizeof(r));
        r.key = skc_strtab_add(st, pair->key);
        r.value = skc_strtab_add(st, pair->value);
        skc_buf_append(b, &r, sizeof(r));
    }
}

static void build_skeleton(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->joint_count, sizeof(skp_joint), 0, 0);
    for (size_t i = 0; i < m->joint_count; ++i) {
        const skc_joint *j = &m->joints[i];
        skp_joint r;
        memset(&r, 0, sizeof(r));
        r.name = skc_strtab_add(st, j->name);
        r.parent = j->parent;
        memcpy(r.translation, j->translation, sizeof(r.translation));
        memcpy(r.rotation, j->rotation, sizeof(r.rotation));
        memcpy(r.scale, j->scale, sizeof(r.scale));
        memcpy(r.inverse_bind, j->inverse_bind, sizeof(r.inverse_bind));
        /* The spec pins row 3; validation allowed only a tiny drift. */
        r.inverse_bind[3] = r.inverse_bind[7] = r.inverse_bind[11] = 0.0f;
        r.inverse_bind[15] = 1.0f;
        skc_buf_append(b, &r, sizeof(r));
    }
}

/* ---- meshes ------------------------------------------------------------------ */

/* Every mesh encoded (skc_mesh_encode.c) before the payloads are built, so
 * that META can carry their source-order cache figures and the table
 * their decoded size. */
typedef struct mesh_set {
    skc_encoded_mesh *meshes;
    size_t count;
    uint64_t decoded_size;
    skc_meta *meta; /* "mesh.N.source_cache" pairs, one per mesh */
    size_t meta_count;
} mesh_set;

static void mesh_set_free(mesh_set *ms)
{
    for (size_t i = 0; i < ms->count; ++i) {
        skc_encoded_mesh_free(&ms->meshes[i]);
    }
    for (size_t i = 0; i < ms->meta_count; ++i) {
        free(ms->meta[i].key);
        free(ms->meta[i].value);
    }
    free(ms->meshes);
    free(ms->meta);
    memset(ms, 0, sizeof(*ms));
}

/* 0, or -1 when out of memory. */
static int encode_meshes(const skc_model *m, mesh_set *ms)
{
    memset(ms, 0, sizeof(*ms));
    if (m->mesh_count == 0) {
        return 0;
    }
    ms->meshes = calloc(m->mesh_count, sizeof(*ms->meshes));
    ms->meta = calloc(m->mesh_count, sizeof(*ms->meta));
    if (!ms->meshes || !ms->meta) {
        return -1;
    }
    skc_mesh_encode_desc desc;
    memset(&desc, 0, sizeof(desc));
    desc.joint_count = (uint32_t)m->joint_count;
    for (size_t i = 0; i < m->mesh_count; ++i) {
        if (skc_mesh_encode(&m->meshes[i], &desc, &ms->meshes[i]) != 0) {
            return -1;
        }
        ms->count = i + 1;
        ms->decoded_size += ms->meshes[i].decoded_size;
        char key[48], value[64];
        snprintf(key, sizeof(key), "mesh.%zu.source_cache", i);
        snprintf(value, sizeof(value), "%.3f %.3f", ms->meshes[i].before.acmr,
                 ms->meshes[i].before.atvr);
        ms->meta[i].key = skc_strdup(key);
        ms->meta[i].value = skc_strdup(value);
        ms->meta_count = i + 1;
        if (!ms->meta[i].key || !ms->meta[i].value) {
            return -1;
        }
    }
    return 0;
}

static void build_meshes(skc_buf *b, skc_strtab *st, const skc_model *m, const mesh_set *ms)
{
    payload_header(b, (uint32_t)m->mesh_count, sizeof(skp_mesh), 0, 0);
    size_t records = skc_buf_zeros(b, m->mesh_count * sizeof(skp_mesh));
    for (size_t i = 0; i < m->mesh_count && !b->failed; ++i) {
        const skc_mesh *me = &m->meshes[i];
        const skc_encoded_mesh *en = &ms->meshes[i];
        uint32_t blob[SKP_STREAM_COUNT];
        skp_mesh r;
        memset(&r, 0, sizeof(r));
        r.name = skc_strtab_add(st, me->name);
        r.material = me->material;
        r.vertex_count = en->vertex_count;
        r.index_count = en->index_count;
        r.flags = me->uvs ? SKP_MESH_HAS_UVS : 0;
        for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
            const skc_encoded_stream *es = &en->streams[k];
            blob[k] = skc_buf_blob(b, es->data, es->size);
            r.streams[k].format = es->format;
            r.streams[k].codec = es->codec;
            r.streams[k].size = (uint32_t)es->size;
        }
        r.positions = blob[SKP_STREAM_POSITIONS];
        r.normals = blob[SKP_STREAM_NORMALS];
        r.uvs = blob[SKP_STREAM_UVS];
        r.joints = blob[SKP_STREAM_JOINTS];
        r.weights = blob[SKP_STREAM_WEIGHTS];
        r.indices = blob[SKP_STREAM_INDICES];
        memcpy(r.bounds_min, en->bounds_min, sizeof(r.bounds_min));
        memcpy(r.bounds_max, en->bounds_max, sizeof(r.bounds_max));
        memcpy(r.uv_min, en->uv_min, sizeof(r.uv_min));
        memcpy(r.uv_max, en->uv_max, sizeof(r.uv_max));
        skc_buf_put(b, records + i * sizeof(r), &r, sizeof(r));
    }
}

/* The bake's own check of each mesh: the errors of what the runtime
 * decoded from the pack against the model's floats (skc_mesh_error.c),
 * reported as a note with the mesh's sizes and cache figures. */
static void report_meshes(const skc_model *m, const mesh_set *ms, const skr_pack *pack,
                          skc_logger *log, const char *file)
{
    for (size_t i = 0; i < m->mesh_count && i < pack->mesh_count; ++i) {
        const skc_mesh *src = &m->meshes[i];
        const skc_encoded_mesh *en = &ms->meshes[i];
        const skr_mesh *dst = &pack->meshes[i];
        skc_mesh_error e;
        memset(&e, 0, sizeof(e));
        for (uint32_t v = 0; v < src->vertex_count; ++v) {
            const uint32_t d = en->remap[v];
            if (d == UINT32_MAX || d >= dst->vertex_count) {
                continue;
            }
            const skc_mesh_vertex a = {src->positions + 3 * (size_t)v, src->normals + 3 * (size_t)v,
                                       src->uvs ? src->uvs + 2 * (size_t)v : NULL,
                                       src->joints + 4 * (size_t)v, src->weights + 4 * (size_t)v};
            const skc_mesh_vertex b = {dst->positions + 3 * (size_t)d, dst->normals + 3 * (size_t)d,
                                       src->uvs ? dst->uvs + 2 * (size_t)d : NULL,
                                       dst->joints + 4 * (size_t)d, dst->weights + 4 * (size_t)d};
            skc_mesh_error_add(&e, &a, &b);
        }
        size_t gpu = 0, stored = 0;
        for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
            gpu += dst->streams[k].stride;
            stored += dst->streams[k].stored_size;
        }
        skc_log(log, SKC_LEVEL_INFO, SKC_MSG_MESH_ENCODED, file,
                "mesh %zu '%s': %u -> %u vertices, %u B/vertex to upload (%u as floats), %.2f "
                "B/vertex and %.2f B/triangle stored before zstd; ACMR %.3f -> %.3f, ATVR %.3f -> "
                "%.3f; max error: position %.3g, normal %.3g deg, uv %.3g, weight %.3g",
                i, src->name ? src->name : "", src->vertex_count, dst->vertex_count, (unsigned)gpu,
                56u, (double)stored / dst->vertex_count,
                (double)dst->streams[SKP_STREAM_INDICES].stored_size / (dst->index_count / 3),
                en->before.acmr, en->after.acmr, en->before.atvr, en->after.atvr, e.position,
                e.normal, e.uv, e.weight);
    }
}

static void build_materials(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->material_count, sizeof(skp_material), 0, 0);
    for (size_t i = 0; i < m->material_count; ++i) {
        const skc_material *ma = &m->materials[i];
        skp_material r;
        memset(&r, 0, sizeof(r));
        r.name = skc_strtab_add(st, ma->name);
        r.texture = ma->texture;
        memcpy(r.diffuse, ma->diffuse, sizeof(r.diffuse));
        skc_buf_append(b, &r, sizeof(r));
    }
}

static void build_textures(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->texture_count, sizeof(skp_texture), 0, 0);
    size_t records = skc_buf_zeros(b, m->texture_count * sizeof(skp_texture));
    for (size_t i = 0; i < m->texture_count && !b->failed; ++i) {
        const skc_texture *t = &m->textures[i];
        skp_texture r;
        memset(&r, 0, sizeof(r));
        r.name = skc_strtab_add(st, t->name);
        r.format = t->format;
        r.width = t->width;
        r.height = t->height;
        r.channels = t->channels;
        r.size = (uint32_t)t->size;
        r.data = skc_buf_blob(b, t->data, t->size);
        skc_buf_put(b, records + i * sizeof(r), &r, sizeof(r));
    }
}

static size_t clips_track_total(const skc_model *m)
{
    size_t n = 0;
    for (size_t i = 0; i < m->clip_count; ++i) {
        n += m->clips[i].track_count;
    }
    return n;
}

static size_t align16(size_t n)
{
    return (n + SKP_ALIGN - 1) / SKP_ALIGN * SKP_ALIGN;
}

/* Bytes of a float track's values: one value, or one per frame. */
static size_t float_track_bytes(const skc_clip *cl, const skc_track *tr)
{
    const size_t width = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
    const size_t count = tr->encoding == SKP_TRACK_UNIFORM ? cl->frame_count : 1;
    return width * count * sizeof(float);
}

/* The CLIP payload (format 2.2): the clip records, the compact track table
 * (skc_track_table.c), then every clip's stream and float values as blobs,
 * clip by clip. The table gives float values from B, the first multiple of
 * 16 after it, so the blobs' places are known before it is written. */
static void build_clips(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    const size_t total = clips_track_total(m);
    payload_header(b, (uint32_t)m->clip_count, sizeof(skp_clip), (uint32_t)total, 0);
    const size_t clip_records = skc_buf_zeros(b, m->clip_count * sizeof(skp_clip));
    skp_track *tracks = calloc(total ? total : 1, sizeof(*tracks));
    skp_clip *clips = calloc(m->clip_count ? m->clip_count : 1, sizeof(*clips));
    if (!tracks || !clips) {
        b->failed = 1;
        free(tracks);
        free(clips);
        return;
    }
    size_t first = 0, rel = 0; /* rel: the next blob's offset from B */
    for (size_t i = 0; i < m->clip_count; ++i) {
        const skc_clip *cl = &m->clips[i];
        skp_clip *r = &clips[i];
        r->name = skc_strtab_add(st, cl->name);
        r->duration = cl->duration;
        r->sample_rate = cl->sample_rate;
        r->frame_count = cl->frame_count;
        r->first_track = (uint32_t)first;
        r->track_count = (uint32_t)cl->track_count;
        r->root_joint = cl->root_joint;
        r->flags = cl->flags;
        if (cl->stream) {
            r->stream = (uint32_t)rel; /* from B until B is known */
            r->stream_size = (uint32_t)cl->stream_size;
            r->segment_log2 = cl->segment_log2;
            rel += align16(cl->stream_size);
        }
        r->max_error = cl->max_error;
        for (size_t t = 0; t < cl->track_count; ++t) {
            const skc_track *tr = &cl->tracks[t];
            skp_track *tk = &tracks[first + t];
            tk->joint = tr->joint;
            tk->kind = tr->kind;
            tk->encoding = tr->encoding;
            if (tr->encoding == SKP_TRACK_QUANTIZED) {
                tk->step = tr->step;
                memcpy(tk->base, tr->base, sizeof(tk->base));
                tk->key_bits = tr->key_bits;
                tk->flags = tr->flags;
                tk->shifts = tr->shifts;
                tk->key_shifts = tr->key_shifts;
            } else {
                tk->data = (uint32_t)rel;
                rel += align16(float_track_bytes(cl, tr));
            }
        }
        first += cl->track_count;
    }
    skc_track_table_write(b, tracks, total);
    skc_buf_align(b);
    const size_t base = b->size;
    for (size_t i = 0; i < m->clip_count && !b->failed; ++i) {
        const skc_clip *cl = &m->clips[i];
        skp_clip *r = &clips[i];
        if (cl->stream) {
            r->stream = skc_buf_blob(b, cl->stream, cl->stream_size);
        }
        for (size_t t = 0; t < cl->track_count && !b->failed; ++t) {
            const skc_track *tr = &cl->tracks[t];
            if (tr->encoding != SKP_TRACK_QUANTIZED) {
                const uint32_t at = skc_buf_blob(b, tr->values, float_track_bytes(cl, tr));
                if (at != base + tracks[r->first_track + t].data) {
                    b->failed = 1; /* the table's offsets and the blobs disagree */
                }
            }
        }
        skc_buf_put(b, clip_records + i * sizeof(*r), r, sizeof(*r));
    }
    free(tracks);
    free(clips);
}

/* ---- assembly -------------------------------------------------------------- */

enum { SKC_SECTION_SLOTS = 7 };

static const char *tag_name(uint32_t tag, char out[5])
{
    for (int i = 0; i < 4; ++i) {
        out[i] = (char)((tag >> (8 * i)) & 0xFF);
    }
    out[4] = '\0';
    return out;
}

static int write_memory(const skc_model *model, uint8_t **out, size_t *out_size, skc_logger *log,
                        const char *file)
{
    if (!model || !out || !out_size) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, file,
                "internal error: NULL model or output");
        return -1;
    }

    if (skc_validate(model, file, log) != 0) {
        return -1;
    }

    skc_strtab st;
    skc_section sec[SKC_SECTION_SLOTS];
    memset(sec, 0, sizeof(sec));
    int rc = -1;
    uint8_t *bytes = NULL;
    mesh_set ms;
    if (encode_meshes(model, &ms) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory encoding meshes");
        mesh_set_free(&ms);
        return -1;
    }
    if (ms.decoded_size > SKP_MAX_DECODED_BYTES) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_LIMIT_EXCEEDED, file,
                "the meshes decode to %llu bytes, over the pack limit of %u",
                (unsigned long long)ms.decoded_size, SKP_MAX_DECODED_BYTES);
        mesh_set_free(&ms);
        return -1;
    }
    if (skc_strtab_init(&st) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                "out of memory building the string table");
        skc_strtab_free(&st);
        mesh_set_free(&ms);
        return -1;
    }

    /* Payloads in file order after STRS; each interns its strings as it goes,
     * which fixes the string table's order. */
    size_t count = 1;
    sec[0].tag = SKP_TAG_STRINGS;
    sec[count].tag = SKP_TAG_META;
    sec[count].item_count = (uint32_t)model->meta_count;
    sec[count].item_count += (uint32_t)ms.meta_count;
    build_meta(&sec[count++].raw, &st, model, ms.meta, ms.meta_count);
    sec[count].tag = SKP_TAG_SKELETON;
    sec[count].item_count = (uint32_t)model->joint_count;
    build_skeleton(&sec[count++].raw, &st, model);
    if (model->mesh_count) {
        sec[count].tag = SKP_TAG_MESHES;
        sec[count].item_count = (uint32_t)model->mesh_count;
        sec[count].decoded_size = (uint32_t)ms.decoded_size;
        build_meshes(&sec[count++].raw, &st, model, &ms);
    }
    if (model->material_count) {
        sec[count].tag = SKP_TAG_MATERIALS;
        sec[count].item_count = (uint32_t)model->material_count;
        build_materials(&sec[count++].raw, &st, model);
    }
    if (model->texture_count) {
        sec[count].tag = SKP_TAG_TEXTURES;
        sec[count].item_count = (uint32_t)model->texture_count;
        build_textures(&sec[count++].raw, &st, model);
    }
    if (model->clip_count) {
        sec[count].tag = SKP_TAG_CLIPS;
        sec[count].item_count = (uint32_t)model->clip_count;
        sec[count].aux_count = (uint32_t)clips_track_total(model);
        build_clips(&sec[count++].raw, &st, model);
    }

    if (st.bytes.failed || st.bytes.size > SKP_MAX_STRING_BYTES) {
        skc_log(log, SKC_LEVEL_ERROR,
                st.bytes.failed && st.bytes.size <= SKP_MAX_STRING_BYTES ? SKC_MSG_OUT_OF_MEMORY
                                                                         : SKC_MSG_LIMIT_EXCEEDED,
                file,
                "the string table is over the pack limit of %u bytes, or "
                "memory ran out building it",
                SKP_MAX_STRING_BYTES);
        goto done;
    }
    sec[0].raw = st.bytes;
    memset(&st.bytes, 0, sizeof(st.bytes)); /* now owned by sec[0] */

    for (size_t i = 0; i < count; ++i) {
        char tag[5];
        if (sec[i].raw.failed) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_LIMIT_EXCEEDED, file,
                    "section %s is over the pack limit of %u bytes, or memory ran "
                    "out building it",
                    tag_name(sec[i].tag, tag), SKP_MAX_SECTION_BYTES);
            goto done;
        }
    }
    if (skc_sections_compress(sec, count, 0) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                "out of memory compressing the sections");
        goto done;
    }

    size_t table_end = sizeof(skp_file_header) + count * sizeof(skp_section_entry);
    size_t total = align16(table_end);
    skp_section_entry entries[SKC_SECTION_SLOTS];
    memset(entries, 0, sizeof(entries));
    for (size_t i = 0; i < count; ++i) {
        const uint8_t *stored = sec[i].zstd ? sec[i].zstd : sec[i].raw.data;
        size_t stored_size = sec[i].zstd ? sec[i].zstd_size : sec[i].raw.size;
        entries[i].tag = sec[i].tag;
        entries[i].encoding = sec[i].zstd ? SKP_ENCODING_ZSTD : SKP_ENCODING_RAW;
        entries[i].offset = total;
        entries[i].stored_size = stored_size;
        entries[i].raw_size = sec[i].raw.size;
        entries[i].checksum = skr_crc32(0, stored, stored_size);
        entries[i].item_count = sec[i].item_count;
        entries[i].aux_count = sec[i].aux_count;
        entries[i].decoded_size = sec[i].decoded_size;
        total += align16(stored_size);
    }

    bytes = calloc(1, total);
    if (!bytes) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                "out of memory for a %zu byte pack", total);
        goto done;
    }
    skp_file_header header;
    memset(&header, 0, sizeof(header));
    memcpy(header.magic, SKP_MAGIC, SKP_MAGIC_SIZE);
    header.version_major = SKP_VERSION_MAJOR;
    header.version_minor = SKP_VERSION_MINOR;
    header.section_count = (uint32_t)count;
    header.flags = 0;
    header.file_size = total;
    memcpy(bytes, &header, sizeof(header));
    memcpy(bytes + sizeof(header), entries, count * sizeof(skp_section_entry));
    header.table_checksum = skr_crc32(0, bytes, table_end);
    memcpy(bytes, &header, sizeof(header));
    for (size_t i = 0; i < count; ++i) {
        const uint8_t *stored = sec[i].zstd ? sec[i].zstd : sec[i].raw.data;
        memcpy(bytes + entries[i].offset, stored, entries[i].stored_size);
    }

    /* The runtime is the judge of what a valid pack is. */
    skr_load_report report;
    memset(&report, 0, sizeof(report));
    skr_load_desc desc;
    memset(&desc, 0, sizeof(desc));
    desc.report = &report;
    skr_pack *pack = NULL;
    skr_result res = skr_pack_load_memory(bytes, total, &desc, &pack);
    if (res != SKR_OK) {
        char tag[5];
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_SELF_CHECK_FAILED, file,
                "the written pack does not load back: %s (section %s, offset %llu); "
                "this is a converter bug",
                skr_result_str(res), report.section_tag ? tag_name(report.section_tag, tag) : "-",
                (unsigned long long)report.offset);
        goto done;
    }
    report_meshes(model, &ms, pack, log, file);
    skr_pack_free(pack);

    *out = bytes;
    *out_size = total;
    bytes = NULL;
    rc = 0;

done:
    free(bytes);
    for (size_t i = 0; i < SKC_SECTION_SLOTS; ++i) {
        free(sec[i].raw.data);
        free(sec[i].zstd);
    }
    skc_strtab_free(&st);
    mesh_set_free(&ms);
    return rc;
}

int skc_write_pack_memory(const skc_model *model, uint8_t **out, size_t *size, skc_logger *log)
{
    return write_memory(model, out, size, log, NULL);
}

int skc_write_pack(const skc_model *model, const char *path, skc_logger *log)
{
    if (!path || !*path) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path, "no output path given");
        return -1;
    }
    uint8_t *bytes = NULL;
    size_t size = 0;
    if (write_memory(model, &bytes, &size, log, path) != 0) {
        return -1;
    }
    int rc = skc_file_write_atomic(path, bytes, size, log);
    free(bytes);
    return rc;
}
