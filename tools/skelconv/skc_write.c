/*
 * skc_write.c - the pack writer: skc_model -> bytes of formats/skelpack.h.
 *
 * Outline:
 *   1. check the whole model against every limit and rule the reader
 *      enforces, so a bad model is refused with a message naming the joint,
 *      mesh or clip instead of producing a pack the runtime rejects;
 *   2. build each payload (META, SKEL, MESH, MATL, TEXS, CLIP) in memory,
 *      interning strings into one table in a fixed order;
 *   3. compress each section with zstd unless that does not shrink it;
 *   4. lay out header, table and sections, fill in checksums;
 *   5. load the result with the runtime as a self-check.
 *
 * The output depends only on the model: no clocks, no pointers, every pad
 * and reserved byte zero, one zstd level. A refusal in step 1 is reported
 * as SKC_MSG_LIMIT_EXCEEDED when a count or size is above an SKP_MAX_*
 * limit, and as SKC_MSG_INVALID_MODEL for every other rule (names, order,
 * ranges, numbers).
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

#include <stb/stb_image.h>
#include <zstd.h>

#include "skelpack.h"
#include "skr.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "skc_write.c copies records as they are in memory; it needs a little-endian host"
#endif

/* Level 19 compresses a 3 MB character in well under a second here; the
 * long-range levels above it gain almost nothing on float streams. */
#define SKC_ZSTD_LEVEL 19

/* Tolerances of formats/pack.md, the same the reader applies. */
#define SKC_WEIGHT_SUM_TOLERANCE 1e-3
#define SKC_UNIT_QUAT_TOLERANCE 1e-3
#define SKC_DURATION_TOLERANCE 1e-4

/* ---- growable byte buffer ----------------------------------------------- */

typedef struct skc_buf {
    uint8_t *data;
    size_t size;
    size_t cap;
    int failed; /* out of memory, or grew past SKP_MAX_SECTION_BYTES */
} skc_buf;

/* Append n zero bytes; returns their offset. */
static size_t buf_zeros(skc_buf *b, size_t n)
{
    size_t at = b->size;
    if (b->failed) {
        return at;
    }
    if (n > (size_t)SKP_MAX_SECTION_BYTES - b->size) {
        b->failed = 1;
        return at;
    }
    if (b->size + n > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->size + n) {
            cap *= 2;
        }
        uint8_t *grown = realloc(b->data, cap);
        if (!grown) {
            b->failed = 1;
            return at;
        }
        b->data = grown;
        b->cap = cap;
    }
    memset(b->data + b->size, 0, n);
    b->size += n;
    return at;
}

static void buf_align(skc_buf *b)
{
    size_t pad = (SKP_ALIGN - b->size % SKP_ALIGN) % SKP_ALIGN;
    buf_zeros(b, pad);
}

static size_t buf_append(skc_buf *b, const void *data, size_t n)
{
    size_t at = buf_zeros(b, n);
    if (!b->failed && n) {
        memcpy(b->data + at, data, n);
    }
    return at;
}

/* A 16-aligned blob; returns its offset as a record stores it. */
static uint32_t buf_blob(skc_buf *b, const void *data, size_t n)
{
    buf_align(b);
    return (uint32_t)buf_append(b, data, n);
}

static void buf_put(skc_buf *b, size_t at, const void *data, size_t n)
{
    if (!b->failed) {
        memcpy(b->data + at, data, n);
    }
}

/* ---- string table with dedupe ------------------------------------------- */

typedef struct skc_strtab {
    skc_buf bytes;
    uint32_t *slots; /* offset + 1 of an interned string; 0 is empty */
    size_t slot_count;
    size_t used;
} skc_strtab;

static uint32_t str_hash(const char *s)
{
    uint32_t h = 2166136261u;
    for (; *s; ++s) {
        h = (h ^ (uint8_t)*s) * 16777619u;
    }
    return h;
}

static int strtab_rehash(skc_strtab *t, size_t slot_count)
{
    uint32_t *slots = calloc(slot_count, sizeof(*slots));
    if (!slots) {
        return -1;
    }
    for (size_t i = 0; i < t->slot_count; ++i) {
        if (t->slots[i]) {
            const char *s = (const char *)t->bytes.data + (t->slots[i] - 1);
            size_t j = str_hash(s) & (slot_count - 1);
            while (slots[j]) {
                j = (j + 1) & (slot_count - 1);
            }
            slots[j] = t->slots[i];
        }
    }
    free(t->slots);
    t->slots = slots;
    t->slot_count = slot_count;
    return 0;
}

static int strtab_init(skc_strtab *t)
{
    memset(t, 0, sizeof(*t));
    buf_zeros(&t->bytes, 1); /* offset 0 is the empty string */
    if (t->bytes.failed || strtab_rehash(t, 64) != 0) {
        t->bytes.failed = 1;
        return -1;
    }
    return 0;
}

static void strtab_free(skc_strtab *t)
{
    free(t->bytes.data);
    free(t->slots);
}

/* Offset of s in the table, adding it the first time. */
static uint32_t strtab_add(skc_strtab *t, const char *s)
{
    if (!s || !*s || t->bytes.failed) {
        return 0;
    }
    uint32_t h = str_hash(s);
    size_t j = h & (t->slot_count - 1);
    while (t->slots[j]) {
        const char *have = (const char *)t->bytes.data + (t->slots[j] - 1);
        if (strcmp(have, s) == 0) {
            return t->slots[j] - 1;
        }
        j = (j + 1) & (t->slot_count - 1);
    }
    size_t at = buf_append(&t->bytes, s, strlen(s) + 1);
    if (t->bytes.failed || at >= UINT32_MAX) {
        t->bytes.failed = 1;
        return 0;
    }
    t->slots[j] = (uint32_t)at + 1;
    if (++t->used * 2 > t->slot_count && strtab_rehash(t, t->slot_count * 2) != 0) {
        t->bytes.failed = 1;
    }
    return (uint32_t)at;
}

/* ---- validation ----------------------------------------------------------- */

typedef struct skc_check {
    skc_logger *log;
    const char *file;
    int ok;
} skc_check;

static void refuse_va(skc_check *c, skc_msg id, const char *fmt, va_list args)
{
    char message[768];
    vsnprintf(message, sizeof(message), fmt, args);
    skc_log(c->log, SKC_LEVEL_ERROR, id, c->file, "%s", message);
    c->ok = 0;
}

/* A rule the reader enforces is broken (SKC_MSG_INVALID_MODEL). */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void
refuse(skc_check *c, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    refuse_va(c, SKC_MSG_INVALID_MODEL, fmt, args);
    va_end(args);
}

/* over_limit: a count or size is above its SKP_MAX_* limit
 * (SKC_MSG_LIMIT_EXCEEDED); else as refuse, for a value below the range
 * the same message gives. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void
refuse_limit(skc_check *c, int over_limit, const char *fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    refuse_va(c, over_limit ? SKC_MSG_LIMIT_EXCEEDED : SKC_MSG_INVALID_MODEL, fmt, args);
    va_end(args);
}

static const char *nm(const char *s)
{
    return s ? s : "";
}

static int all_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* First index of a non-finite value, or n. */
static size_t first_non_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return i;
        }
    }
    return n;
}

static int is_unit_quat(const float q[4])
{
    double len =
        sqrt((double)q[0] * q[0] + (double)q[1] * q[1] + (double)q[2] * q[2] + (double)q[3] * q[3]);
    return isfinite(len) && fabs(len - 1.0) <= SKC_UNIT_QUAT_TOLERANCE;
}

/* Strings must be UTF-8 (the spec says so; JSON dumps and viewers rely on
 * it). Returns 1 when s is well-formed. */
static int is_utf8(const char *s)
{
    const uint8_t *p = (const uint8_t *)s;
    while (*p) {
        uint32_t c = *p;
        size_t extra;
        uint32_t min;
        if (c < 0x80) {
            ++p;
            continue;
        } else if ((c & 0xE0) == 0xC0) {
            extra = 1;
            min = 0x80;
            c &= 0x1F;
        } else if ((c & 0xF0) == 0xE0) {
            extra = 2;
            min = 0x800;
            c &= 0x0F;
        } else if ((c & 0xF8) == 0xF0) {
            extra = 3;
            min = 0x10000;
            c &= 0x07;
        } else {
            return 0;
        }
        ++p;
        for (size_t i = 0; i < extra; ++i, ++p) {
            if ((*p & 0xC0) != 0x80) {
                return 0;
            }
            c = (c << 6) | (*p & 0x3F);
        }
        if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) {
            return 0;
        }
    }
    return 1;
}

static void check_string(skc_check *c, const char *what, const char *s)
{
    if (s && !is_utf8(s)) {
        refuse(c, "%s is not valid UTF-8", what);
    }
}

static void check_joints(skc_check *c, const skc_model *m)
{
    if (m->joint_count == 0) {
        refuse(c, "the skeleton has no joints; a pack needs at least one");
        return;
    }
    if (m->joint_count > SKP_MAX_JOINTS) {
        refuse_limit(c, 1, "%zu joints, more than the pack limit of %u", m->joint_count,
                     SKP_MAX_JOINTS);
        return;
    }
    for (size_t i = 0; i < m->joint_count; ++i) {
        const skc_joint *j = &m->joints[i];
        char what[320];
        snprintf(what, sizeof(what), "joint %zu '%s'", i, nm(j->name));
        if (!j->name || !*j->name) {
            refuse(c, "joint %zu has no name", i);
            continue;
        }
        check_string(c, what, j->name);
        for (size_t k = 0; k < i; ++k) {
            if (m->joints[k].name && strcmp(m->joints[k].name, j->name) == 0) {
                refuse(c, "%s has the same name as joint %zu", what, k);
                break;
            }
        }
        if (j->parent < -1 || j->parent >= (int32_t)i) {
            refuse(c,
                   "%s: parent %d must be -1 or an earlier joint (joints are "
                   "in topological order)",
                   what, (int)j->parent);
        }
        if (!all_finite(j->translation, 3) || !all_finite(j->rotation, 4) ||
            !all_finite(j->scale, 3) || !all_finite(j->inverse_bind, 16)) {
            refuse(c, "%s: bind pose or inverse bind matrix is not finite", what);
        } else if (!is_unit_quat(j->rotation)) {
            refuse(c, "%s: bind rotation (%g %g %g %g) is not a unit quaternion", what,
                   j->rotation[0], j->rotation[1], j->rotation[2], j->rotation[3]);
        }
        const float *ib = j->inverse_bind;
        if (fabsf(ib[3]) > 1e-4f || fabsf(ib[7]) > 1e-4f || fabsf(ib[11]) > 1e-4f ||
            fabsf(ib[15] - 1.0f) > 1e-4f) {
            refuse(c, "%s: inverse bind matrix row 3 is (%g %g %g %g), not (0 0 0 1)", what, ib[3],
                   ib[7], ib[11], ib[15]);
        }
    }
}

static void check_meshes(skc_check *c, const skc_model *m)
{
    if (m->mesh_count > SKP_MAX_MESHES) {
        refuse_limit(c, 1, "%zu meshes, more than the pack limit of %u", m->mesh_count,
                     SKP_MAX_MESHES);
        return;
    }
    for (size_t i = 0; i < m->mesh_count; ++i) {
        const skc_mesh *me = &m->meshes[i];
        char what[320];
        snprintf(what, sizeof(what), "mesh %zu '%s'", i, nm(me->name));
        check_string(c, what, me->name);
        if (me->vertex_count == 0 || me->vertex_count > SKP_MAX_VERTICES) {
            refuse_limit(c, me->vertex_count > SKP_MAX_VERTICES, "%s: %u vertices, must be 1 .. %u",
                         what, me->vertex_count, SKP_MAX_VERTICES);
            continue;
        }
        if (me->index_count < 3 || me->index_count % 3 != 0 || me->index_count > SKP_MAX_INDICES) {
            refuse_limit(c, me->index_count > SKP_MAX_INDICES,
                         "%s: %u indices, must be a multiple of 3 in 3 .. %u", what,
                         me->index_count, SKP_MAX_INDICES);
            continue;
        }
        if (me->material != SKP_NONE && me->material >= m->material_count) {
            refuse(c, "%s: material %u out of range (%zu materials)", what, me->material,
                   m->material_count);
        }
        if (!me->positions || !me->normals || !me->indices) {
            refuse(c, "%s: positions, normals or indices missing", what);
            continue;
        }
        if (!me->joints || !me->weights) {
            refuse(c, "%s: has no 4-weight skin (skc_process did not run)", what);
            continue;
        }
        size_t n = (size_t)me->vertex_count;
        size_t bad;
        if ((bad = first_non_finite(me->positions, n * 3)) < n * 3) {
            refuse(c, "%s: vertex %zu position is not finite", what, bad / 3);
        }
        if ((bad = first_non_finite(me->normals, n * 3)) < n * 3) {
            refuse(c, "%s: vertex %zu normal is not finite", what, bad / 3);
        }
        if (me->uvs && (bad = first_non_finite(me->uvs, n * 2)) < n * 2) {
            refuse(c, "%s: vertex %zu uv is not finite", what, bad / 2);
        }
        for (size_t k = 0; k < me->index_count; ++k) {
            if (me->indices[k] >= me->vertex_count) {
                refuse(c, "%s: index %zu is %u, out of range (%u vertices)", what, k,
                       me->indices[k], me->vertex_count);
                break;
            }
        }
        for (size_t v = 0; v < n; ++v) {
            const uint16_t *vj = me->joints + v * 4;
            const float *vw = me->weights + v * 4;
            double sum = 0.0;
            int bad_weight = 0;
            for (int k = 0; k < 4; ++k) {
                if (vj[k] >= m->joint_count) {
                    refuse(c,
                           "%s: vertex %zu joint index %u out of range (%zu "
                           "joints)",
                           what, v, vj[k], m->joint_count);
                    bad_weight = 1;
                    break;
                }
                if (!isfinite(vw[k]) || vw[k] < 0.0f) {
                    refuse(c, "%s: vertex %zu weight %d is %g, must be >= 0", what, v, k, vw[k]);
                    bad_weight = 1;
                    break;
                }
                sum += vw[k];
            }
            if (bad_weight) {
                break;
            }
            if (fabs(sum - 1.0) > SKC_WEIGHT_SUM_TOLERANCE) {
                refuse(c, "%s: vertex %zu weights sum to %.7g, not 1", what, v, sum);
                break;
            }
        }
    }
}

static void check_materials(skc_check *c, const skc_model *m)
{
    if (m->material_count > SKP_MAX_MATERIALS) {
        refuse_limit(c, 1, "%zu materials, more than the pack limit of %u", m->material_count,
                     SKP_MAX_MATERIALS);
        return;
    }
    for (size_t i = 0; i < m->material_count; ++i) {
        const skc_material *ma = &m->materials[i];
        char what[320];
        snprintf(what, sizeof(what), "material %zu '%s'", i, nm(ma->name));
        check_string(c, what, ma->name);
        if (ma->texture != SKP_NONE && ma->texture >= m->texture_count) {
            refuse(c, "%s: texture %u out of range (%zu textures)", what, ma->texture,
                   m->texture_count);
        }
        for (int k = 0; k < 4; ++k) {
            if (!(ma->diffuse[k] >= 0.0f && ma->diffuse[k] <= 1.0f)) {
                refuse(c, "%s: diffuse component %d is %g, must be 0 .. 1", what, k,
                       ma->diffuse[k]);
                break;
            }
        }
    }
}

static void check_textures(skc_check *c, const skc_model *m)
{
    if (m->texture_count > SKP_MAX_TEXTURES) {
        refuse_limit(c, 1, "%zu textures, more than the pack limit of %u", m->texture_count,
                     SKP_MAX_TEXTURES);
        return;
    }
    for (size_t i = 0; i < m->texture_count; ++i) {
        const skc_texture *t = &m->textures[i];
        char what[320];
        snprintf(what, sizeof(what), "texture %zu '%s'", i, nm(t->name));
        check_string(c, what, t->name);
        if (!t->data || t->size == 0 || t->size > SKP_MAX_TEXTURE_BYTES) {
            refuse_limit(c, t->size > SKP_MAX_TEXTURE_BYTES, "%s: %zu bytes, must be 1 .. %u", what,
                         t->size, SKP_MAX_TEXTURE_BYTES);
            continue;
        }
        if (t->format < SKP_IMAGE_PNG || t->format > SKP_IMAGE_OTHER) {
            refuse(c, "%s: image format %u is not a skp_image_format", what, t->format);
        }
        if (t->width < 1 || t->width > SKP_MAX_TEXTURE_SIZE || t->height < 1 ||
            t->height > SKP_MAX_TEXTURE_SIZE || t->channels < 1 || t->channels > 4) {
            refuse_limit(c, t->width > SKP_MAX_TEXTURE_SIZE || t->height > SKP_MAX_TEXTURE_SIZE,
                         "%s: %ux%ux%u is outside 1 .. %u pixels and 1 .. 4 channels", what,
                         t->width, t->height, t->channels, SKP_MAX_TEXTURE_SIZE);
            continue;
        }
        /* The pack promises the size as decoded at bake time; confirm the
         * bytes agree, so a player never meets a surprise. */
        int w = 0, h = 0, ch = 0;
        if (!stbi_info_from_memory(t->data, (int)t->size, &w, &h, &ch)) {
            refuse(c, "%s: the bytes are not an image stb_image can read", what);
        } else if ((uint32_t)w != t->width || (uint32_t)h != t->height ||
                   (uint32_t)ch != t->channels) {
            refuse(c, "%s: says %ux%ux%u but the image is %dx%dx%d", what, t->width, t->height,
                   t->channels, w, h, ch);
        }
    }
}

static void check_clips(skc_check *c, const skc_model *m)
{
    if (m->clip_count > SKP_MAX_CLIPS) {
        refuse_limit(c, 1, "%zu clips, more than the pack limit of %u", m->clip_count,
                     SKP_MAX_CLIPS);
        return;
    }
    size_t total_tracks = 0;
    for (size_t i = 0; i < m->clip_count; ++i) {
        const skc_clip *cl = &m->clips[i];
        char what[320];
        snprintf(what, sizeof(what), "clip %zu '%s'", i, nm(cl->name));
        total_tracks += cl->track_count;
        if (!cl->name || !*cl->name) {
            refuse(c, "clip %zu has no name", i);
        } else {
            check_string(c, what, cl->name);
            for (size_t k = 0; k < i; ++k) {
                if (m->clips[k].name && strcmp(m->clips[k].name, cl->name) == 0) {
                    refuse(c, "%s has the same name as clip %zu", what, k);
                    break;
                }
            }
        }
        if (!isfinite(cl->duration) || cl->duration < 0.0f) {
            refuse(c, "%s: duration %g must be finite and >= 0", what, cl->duration);
            continue;
        }
        if (!isfinite(cl->sample_rate) || cl->sample_rate <= 0.0f) {
            refuse(c, "%s: sample rate %g must be finite and > 0", what, cl->sample_rate);
            continue;
        }
        if (cl->frame_count < 1 || cl->frame_count > SKP_MAX_FRAMES) {
            refuse_limit(c, cl->frame_count > SKP_MAX_FRAMES, "%s: %u frames, must be 1 .. %u",
                         what, cl->frame_count, SKP_MAX_FRAMES);
            continue;
        }
        double implied = (double)(cl->frame_count - 1) / cl->sample_rate;
        if (fabs(implied - cl->duration) >
            SKC_DURATION_TOLERANCE * fmax(1.0, (double)cl->duration)) {
            refuse(c, "%s: %u frames at %g Hz last %g s, but the duration is %g s", what,
                   cl->frame_count, cl->sample_rate, implied, cl->duration);
        }
        if (cl->root_joint != SKP_NONE && cl->root_joint >= m->joint_count) {
            refuse(c, "%s: root joint %u out of range (%zu joints)", what, cl->root_joint,
                   m->joint_count);
        }
        if (cl->flags & ~(uint32_t)SKP_CLIP_LOOP) {
            refuse(c, "%s: unknown flags 0x%x", what, cl->flags);
        }
        if (cl->track_count && !cl->tracks) {
            refuse(c, "%s: tracks missing", what);
            continue;
        }
        for (size_t t = 0; t < cl->track_count; ++t) {
            const skc_track *tr = &cl->tracks[t];
            if (tr->joint >= m->joint_count) {
                refuse(c, "%s: track %zu joint %u out of range (%zu joints)", what, t, tr->joint,
                       m->joint_count);
                break;
            }
            const char *jn = nm(m->joints[tr->joint].name);
            if (tr->kind < SKP_TRACK_TRANSLATION || tr->kind > SKP_TRACK_SCALE) {
                refuse(c, "%s: track %zu (joint '%s') kind %u is not a track kind", what, t, jn,
                       tr->kind);
                break;
            }
            if (tr->encoding != SKP_TRACK_CONSTANT && tr->encoding != SKP_TRACK_UNIFORM) {
                refuse(c,
                       "%s: track %zu (joint '%s') encoding %u is not a track "
                       "encoding",
                       what, t, jn, tr->encoding);
                break;
            }
            if (t > 0) {
                const skc_track *prev = &cl->tracks[t - 1];
                if (prev->joint > tr->joint ||
                    (prev->joint == tr->joint && prev->kind >= tr->kind)) {
                    refuse(c,
                           "%s: track %zu (joint '%s') is not sorted by joint "
                           "then kind, or repeats a (joint, kind)",
                           what, t, jn);
                    break;
                }
            }
            if (!tr->values) {
                refuse(c, "%s: track %zu (joint '%s') has no values", what, t, jn);
                break;
            }
            size_t width = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
            size_t count = tr->encoding == SKP_TRACK_UNIFORM ? cl->frame_count : 1;
            size_t bad = first_non_finite(tr->values, width * count);
            if (bad < width * count) {
                refuse(c, "%s: track %zu (joint '%s') value %zu is not finite", what, t, jn,
                       bad / width);
                break;
            }
            if (tr->kind == SKP_TRACK_ROTATION) {
                for (size_t k = 0; k < count; ++k) {
                    if (!is_unit_quat(tr->values + k * 4)) {
                        refuse(c,
                               "%s: track %zu (joint '%s') rotation %zu is not a "
                               "unit quaternion",
                               what, t, jn, k);
                        break;
                    }
                }
            }
        }
    }
    if (total_tracks > SKP_MAX_TRACKS) {
        refuse_limit(c, 1, "%zu tracks in all clips, more than the pack limit of %u", total_tracks,
                     SKP_MAX_TRACKS);
    }
}

static void check_meta(skc_check *c, const skc_model *m)
{
    if (m->meta_count > SKP_MAX_META) {
        refuse_limit(c, 1, "%zu meta entries, more than the pack limit of %u", m->meta_count,
                     SKP_MAX_META);
        return;
    }
    for (size_t i = 0; i < m->meta_count; ++i) {
        char what[320];
        snprintf(what, sizeof(what), "meta %zu '%s'", i, nm(m->meta[i].key));
        check_string(c, what, m->meta[i].key);
        check_string(c, what, m->meta[i].value);
    }
}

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
    buf_append(b, &h, sizeof(h));
}

static void build_meta(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->meta_count, sizeof(skp_meta), 0, 0);
    for (size_t i = 0; i < m->meta_count; ++i) {
        skp_meta r;
        memset(&r, 0, sizeof(r));
        r.key = strtab_add(st, m->meta[i].key);
        r.value = strtab_add(st, m->meta[i].value);
        buf_append(b, &r, sizeof(r));
    }
}

static void build_skeleton(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->joint_count, sizeof(skp_joint), 0, 0);
    for (size_t i = 0; i < m->joint_count; ++i) {
        const skc_joint *j = &m->joints[i];
        skp_joint r;
        memset(&r, 0, sizeof(r));
        r.name = strtab_add(st, j->name);
        r.parent = j->parent;
        memcpy(r.translation, j->translation, sizeof(r.translation));
        memcpy(r.rotation, j->rotation, sizeof(r.rotation));
        memcpy(r.scale, j->scale, sizeof(r.scale));
        memcpy(r.inverse_bind, j->inverse_bind, sizeof(r.inverse_bind));
        /* The spec pins row 3; validation allowed only a tiny drift. */
        r.inverse_bind[3] = r.inverse_bind[7] = r.inverse_bind[11] = 0.0f;
        r.inverse_bind[15] = 1.0f;
        buf_append(b, &r, sizeof(r));
    }
}

static void build_meshes(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->mesh_count, sizeof(skp_mesh), 0, 0);
    size_t records = buf_zeros(b, m->mesh_count * sizeof(skp_mesh));
    for (size_t i = 0; i < m->mesh_count && !b->failed; ++i) {
        const skc_mesh *me = &m->meshes[i];
        size_t n = me->vertex_count;
        skp_mesh r;
        memset(&r, 0, sizeof(r));
        r.name = strtab_add(st, me->name);
        r.material = me->material;
        r.vertex_count = me->vertex_count;
        r.index_count = me->index_count;
        r.flags = me->uvs ? SKP_MESH_HAS_UVS : 0;
        r.positions = buf_blob(b, me->positions, n * 3 * sizeof(float));
        r.normals = buf_blob(b, me->normals, n * 3 * sizeof(float));
        if (me->uvs) {
            r.uvs = buf_blob(b, me->uvs, n * 2 * sizeof(float));
        } else {
            /* The stream is always present; without the flag it is zeros. */
            buf_align(b);
            r.uvs = (uint32_t)buf_zeros(b, n * 2 * sizeof(float));
        }
        r.joints = buf_blob(b, me->joints, n * 4 * sizeof(uint16_t));
        r.weights = buf_blob(b, me->weights, n * 4 * sizeof(float));
        r.indices = buf_blob(b, me->indices, (size_t)me->index_count * sizeof(uint32_t));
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
        buf_put(b, records + i * sizeof(r), &r, sizeof(r));
    }
}

static void build_materials(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->material_count, sizeof(skp_material), 0, 0);
    for (size_t i = 0; i < m->material_count; ++i) {
        const skc_material *ma = &m->materials[i];
        skp_material r;
        memset(&r, 0, sizeof(r));
        r.name = strtab_add(st, ma->name);
        r.texture = ma->texture;
        memcpy(r.diffuse, ma->diffuse, sizeof(r.diffuse));
        buf_append(b, &r, sizeof(r));
    }
}

static void build_textures(skc_buf *b, skc_strtab *st, const skc_model *m)
{
    payload_header(b, (uint32_t)m->texture_count, sizeof(skp_texture), 0, 0);
    size_t records = buf_zeros(b, m->texture_count * sizeof(skp_texture));
    for (size_t i = 0; i < m->texture_count && !b->failed; ++i) {
        const skc_texture *t = &m->textures[i];
        skp_texture r;
        memset(&r, 0, sizeof(r));
        r.name = strtab_add(st, t->name);
        r.format = t->format;
        r.width = t->width;
        r.height = t->height;
        r.channels = t->channels;
        r.size = (uint32_t)t->size;
        r.data = buf_blob(b, t->data, t->size);
        buf_put(b, records + i * sizeof(r), &r, sizeof(r));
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
    size_t clip_records = buf_zeros(b, m->clip_count * sizeof(skp_clip));
    size_t track_records = buf_zeros(b, total * sizeof(skp_track));
    size_t first = 0;
    for (size_t i = 0; i < m->clip_count && !b->failed; ++i) {
        const skc_clip *cl = &m->clips[i];
        skp_clip r;
        memset(&r, 0, sizeof(r));
        r.name = strtab_add(st, cl->name);
        r.duration = cl->duration;
        r.sample_rate = cl->sample_rate;
        r.frame_count = cl->frame_count;
        r.first_track = (uint32_t)first;
        r.track_count = (uint32_t)cl->track_count;
        r.root_joint = cl->root_joint;
        r.flags = cl->flags;
        buf_put(b, clip_records + i * sizeof(r), &r, sizeof(r));
        for (size_t t = 0; t < cl->track_count && !b->failed; ++t) {
            const skc_track *tr = &cl->tracks[t];
            size_t width = tr->kind == SKP_TRACK_ROTATION ? 4 : 3;
            size_t count = tr->encoding == SKP_TRACK_UNIFORM ? cl->frame_count : 1;
            skp_track tk;
            memset(&tk, 0, sizeof(tk));
            tk.joint = tr->joint;
            tk.kind = tr->kind;
            tk.encoding = tr->encoding;
            tk.data = buf_blob(b, tr->values, width * count * sizeof(float));
            buf_put(b, track_records + (first + t) * sizeof(tk), &tk, sizeof(tk));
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

    skc_check check = {log, file, 1};
    check_joints(&check, model);
    if (model->joint_count == 0 || model->joint_count > SKP_MAX_JOINTS) {
        /* Every joint index elsewhere would be reported as out of range too. */
        return -1;
    }
    check_meshes(&check, model);
    check_materials(&check, model);
    check_textures(&check, model);
    check_clips(&check, model);
    check_meta(&check, model);
    if (!check.ok) {
        return -1;
    }

    skc_strtab st;
    skc_section sec[SKC_SECTION_SLOTS];
    memset(sec, 0, sizeof(sec));
    int rc = -1;
    uint8_t *bytes = NULL;
    if (strtab_init(&st) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file,
                "out of memory building the string table");
        strtab_free(&st);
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
    strtab_free(&st);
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
