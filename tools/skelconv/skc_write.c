/*
 * skc_write.c - the pack writer: skc_model -> bytes of formats/skelpack.h.
 *
 * Outline:
 *   1. check the whole model against every limit and rule the reader
 *      enforces (skc_validate.c);
 *   2. build each payload (META, SKEL, MESH, MATL, TEXS, CLIP) in memory,
 *      interning strings into one table in a fixed order;
 *   3. compress each section with zstd unless that does not shrink it;
 *   4. lay out header, table and sections, fill in checksums;
 *   5. load the result with the runtime as a self-check.
 *
 * The output depends only on the model: no clocks, no pointers, every pad
 * and reserved byte zero, one zstd level.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_pipeline.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zstd.h>

#include "skc_buf.h"
#include "skc_validate.h"
#include "skelpack.h"
#include "skr.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "skc_write.c copies records as they are in memory; it needs a little-endian host"
#endif

/* Level 19 compresses a 3 MB character in well under a second here; the
 * long-range levels above it gain almost nothing on float streams. */
#define SKC_ZSTD_LEVEL 19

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

static void build_meta(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->meta_count, sizeof(skp_meta), 0, 0);
    for (size_t i = 0; i < m->meta_count; ++i) {
        skp_meta r;
        memset(&r, 0, sizeof(r));
        r.key = skc_strtab_add(st, m->meta[i].key);
        r.value = skc_strtab_add(st, m->meta[i].value);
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

static void build_meshes(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->mesh_count, sizeof(skp_mesh), 0, 0);
    size_t records = skc_buf_zeros(b, m->mesh_count * sizeof(skp_mesh));
    for (size_t i = 0; i < m->mesh_count && !b->failed; ++i) {
        const skc_mesh *me = &m->meshes[i];
        size_t n = me->vertex_count;
        skp_mesh r;
        memset(&r, 0, sizeof(r));
        r.name = skc_strtab_add(st, me->name);
        r.material = me->material;
        r.vertex_count = me->vertex_count;
        r.index_count = me->index_count;
        r.flags = me->uvs ? SKP_MESH_HAS_UVS : 0;
        r.positions = skc_buf_blob(b, me->positions, n * 3 * sizeof(float));
        r.normals = skc_buf_blob(b, me->normals, n * 3 * sizeof(float));
        if (me->uvs) {
            r.uvs = skc_buf_blob(b, me->uvs, n * 2 * sizeof(float));
        } else {
            /* The stream is always present; without the flag it is zeros. */
            skc_buf_align(b);
            r.uvs = (uint32_t)skc_buf_zeros(b, n * 2 * sizeof(float));
        }
        r.joints = skc_buf_blob(b, me->joints, n * 4 * sizeof(uint16_t));
        r.weights = skc_buf_blob(b, me->weights, n * 4 * sizeof(float));
        r.indices = skc_buf_blob(b, me->indices, (size_t)me->index_count * sizeof(uint32_t));
        for (int k = 0; k < 3; ++k) {
            r.bounds_min[k] = me->positions[k];
            r.bounds_max[k] = me->positions[k];
        }
        for (size_t v = 1; v < n; ++v) {
            for (int k = 0; k < 3; ++k) {
                float p = me->positions[v * 3 + k];
                r.bounds_min[k] = p < r.bounds_min[k] ? p : r.bounds_min[k];
                r.bounds_max[k] = p > r.bounds_max[k] ? p : r.bounds_max[k];
            }
        }
        skc_buf_put(b, records + i * sizeof(r), &r, sizeof(r));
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

static void build_clips(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    size_t total = clips_track_total(m);
    payload_header(b, (uint32_t)m->clip_count, sizeof(skp_clip), (uint32_t)total,
                   sizeof(skp_track));
    size_t clip_records = skc_buf_zeros(b, m->clip_count * sizeof(skp_clip));
    size_t track_records = skc_buf_zeros(b, total * sizeof(skp_track));
    size_t first = 0;
    for (size_t i = 0; i < m->clip_count && !b->failed; ++i) {
        const skc_clip *cl = &m->clips[i];
        skp_clip r;
        memset(&r, 0, sizeof(r));
        r.name = skc_strtab_add(st, cl->name);
        r.duration = cl->duration;
        r.sample_rate = cl->sample_rate;
        r.frame_count = cl->frame_count;
        r.first_track = (uint32_t)first;
        r.track_count = (uint32_t)cl->track_count;
        r.root_joint = cl->root_joint;
        r.flags = cl->flags;
        if (cl->stream) {
            r.stream = skc_buf_blob(b, cl->stream, cl->stream_size);
            r.stream_size = (uint32_t)cl->stream_size;
            r.segment_log2 = cl->segment_log2;
        }
        r.max_error = cl->max_error;
        skc_buf_put(b, clip_records + i * sizeof(r), &r, sizeof(r));
        for (size_t t = 0; t < cl->track_count && !b->failed; ++t) {
            const skc_track *tr = &cl->tracks[t];
            size_t width = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
            size_t count = tr->encoding == SKP_TRACK_UNIFORM ? cl->frame_count : 1;
            skp_track tk;
            memset(&tk, 0, sizeof(tk));
            tk.joint = tr->joint;
            tk.kind = tr->kind;
            tk.encoding = tr->encoding;
            if (tr->encoding == SKP_TRACK_QUANTIZED) {
                tk.step = tr->step;
                memcpy(tk.base, tr->base, sizeof(tk.base));
                tk.key_bits = tr->key_bits;
                tk.flags = tr->flags;
            } else {
                tk.data = skc_buf_blob(b, tr->values, width * count * sizeof(float));
            }
            skc_buf_put(b, track_records + (first + t) * sizeof(tk), &tk, sizeof(tk));
        }
        first += cl->track_count;
    }
}

/* ---- assembly -------------------------------------------------------------- */

enum { SKC_SECTION_SLOTS = 7 };

typedef struct skc_section {
    uint32_t tag;
    uint32_t item_count;
    uint32_t aux_count;
    skc_buf raw;
    uint8_t *zstd; /* compressed bytes, NULL when stored RAW */
    size_t zstd_size;
} skc_section;

static const char *tag_name(uint32_t tag, char out[5])
{
    for (int i = 0; i < 4; ++i) {
        out[i] = (char)((tag >> (8 * i)) & 0xFF);
    }
    out[4] = '\0';
    return out;
}

static int compress_section(skc_section *s)
{
    size_t bound = ZSTD_compressBound(s->raw.size);
    uint8_t *dst = malloc(bound ? bound : 1);
    if (!dst) {
        return -1;
    }
    size_t n = ZSTD_compress(dst, bound, s->raw.data, s->raw.size, SKC_ZSTD_LEVEL);
    if (ZSTD_isError(n) || n >= s->raw.size) {
        free(dst); /* incompressible (images): store as is */
        return 0;
    }
    s->zstd = dst;
    s->zstd_size = n;
    return 0;
}

static size_t align16(size_t n)
{
    return (n + SKP_ALIGN - 1) / SKP_ALIGN * SKP_ALIGN;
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
    if (skc_strtab_init(&st) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                "out of memory building the string table");
        skc_strtab_free(&st);
        return -1;
    }

    /* Payloads in file order after STRS; each interns its strings as it goes,
     * which fixes the string table's order. */
    size_t count = 1;
    sec[0].tag = SKP_TAG_STRINGS;
    sec[count].tag = SKP_TAG_META;
    sec[count].item_count = (uint32_t)model->meta_count;
    build_meta(&sec[count++].raw, &st, model);
    sec[count].tag = SKP_TAG_SKELETON;
    sec[count].item_count = (uint32_t)model->joint_count;
    build_skeleton(&sec[count++].raw, &st, model);
    if (model->mesh_count) {
        sec[count].tag = SKP_TAG_MESHES;
        sec[count].item_count = (uint32_t)model->mesh_count;
        build_meshes(&sec[count++].raw, &st, model);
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
        if (compress_section(&sec[i]) != 0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                    "out of memory compressing section %s", tag_name(sec[i].tag, tag));
            goto done;
        }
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
    return rc;
}

int skc_write_pack_memory(const skc_model *model, uint8_t **out, size_t *size, skc_logger *log)
{
    return write_memory(model, out, size, log, NULL);
}

/* ---- file output ---------------------------------------------------------- */

static int write_all(int fd, const uint8_t *data, size_t size)
{
    while (size) {
        ssize_t n = write(fd, data, size);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            return -1;
        }
        data += n;
        size -= (size_t)n;
    }
    return 0;
}

/* mkstemp creates 0600; a pack is an ordinary file, so honour the umask as
 * fopen would. The converter is single-threaded, so the umask round trip is
 * safe. */
static mode_t file_mode(void)
{
    mode_t mask = umask(022);
    umask(mask);
    return (mode_t)(0666 & ~mask);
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

    size_t tmp_len = strlen(path) + sizeof(".tmp-XXXXXX");
    char *tmp = malloc(tmp_len);
    if (!tmp) {
        free(bytes);
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        return -1;
    }
    snprintf(tmp, tmp_len, "%s.tmp-XXXXXX", path);

    int fd = mkstemp(tmp);
    if (fd < 0) {
        int err = errno;
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path,
                "cannot create a temporary file next to it: %s", strerror(err));
        free(tmp);
        free(bytes);
        return -1;
    }

    const char *step = NULL;
    int err = 0;
    if (fchmod(fd, file_mode()) != 0) {
        step = "cannot set the permissions of";
    } else if (write_all(fd, bytes, size) != 0) {
        step = "cannot write";
    } else if (fsync(fd) != 0) {
        step = "cannot flush";
    }
    if (step) {
        err = errno;
    }
    if (close(fd) != 0 && !step) {
        step = "cannot close";
        err = errno;
    }
    if (!step && rename(tmp, path) != 0) {
        step = "cannot rename into place";
        err = errno;
    }
    if (step) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_WRITE_FAILED, path, "%s '%s': %s", step, tmp,
                strerror(err));
        unlink(tmp);
        free(tmp);
        free(bytes);
        return -1;
    }

    /* Make the rename itself durable; not every file system allows fsync on
     * a directory, so failure here is not an error. */
    char *dir = skc_strdup(path);
    if (dir) {
        char *slash = strrchr(dir, '/');
        const char *dir_path = ".";
        if (slash) {
            slash[slash == dir ? 1 : 0] = '\0';
            dir_path = dir;
        }
        int dfd = open(dir_path, O_RDONLY);
        if (dfd >= 0) {
            (void)fsync(dfd);
            close(dfd);
        }
        free(dir);
    }
    free(tmp);
    free(bytes);
    return 0;
}
