/*
 * fuzz_roundtrip.c - libFuzzer target: the fuzzer's bytes describe a small
 * skc_model (joints, meshes, materials, a texture, clips, meta), the writer
 * turns it into a pack, and the runtime reads it back.
 *
 * The generator normally builds a model that follows every rule of
 * formats/pack.md; then skc_write_pack_memory() must accept it and the pack
 * must read back with every field equal. When the input asks for it, one
 * rule is broken on purpose (a NaN, a bad parent, a duplicate name, an
 * index out of range, ...); then the writer must refuse, with an error
 * through the logger and *out untouched, never hand out a pack and never
 * report its own self-check failing (that would be a writer bug).
 *
 * A valid model then goes through the clip codec when a byte after the
 * model's asks for it (inputs that end before it never do): skc_compress
 * must succeed at the tolerance that byte picks, on one thread or two, the
 * pack must load, every clip must sample at and halfway between its
 * samples to finite values, and the error each clip records (the codec's
 * own measure) must be within the tolerance.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"
#include "skc_anim_error.h"
#include "skc_pipeline.h"
#include "skr.h"
#include "../test_mesh_match.h"
#include "../test_track_samples.h"

const char *const fuzz_target_name = "fuzz_roundtrip";

#define RT_MAX_JOINTS 12
#define RT_MAX_MESHES 2
#define RT_MAX_VERTICES 24
#define RT_MAX_TRIANGLES 12
#define RT_MAX_MATERIALS 2
#define RT_MAX_CLIPS 3
#define RT_MAX_FRAMES 12

/* ---- reading the fuzzer's bytes ------------------------------------------ */

typedef struct rt_src {
    const uint8_t *p;
    size_t n, at;
} rt_src;

static uint8_t rt_u8(rt_src *s)
{
    return s->at < s->n ? s->p[s->at++] : 0;
}

static uint16_t rt_u16(rt_src *s)
{
    const uint16_t lo = rt_u8(s);
    return (uint16_t)(lo | (uint16_t)(rt_u8(s) << 8));
}

static uint32_t rt_u32(rt_src *s)
{
    const uint32_t lo = rt_u16(s);
    return lo | ((uint32_t)rt_u16(s) << 16);
}

/* A float in [lo, hi]. */
static float rt_range(rt_src *s, float lo, float hi)
{
    return lo + (hi - lo) * ((float)rt_u16(s) / 65535.0f);
}

/* Usually a tame value; sometimes any finite float bit pattern, so extreme
 * magnitudes and denormals reach the writer and reader too. */
static float rt_value(rt_src *s)
{
    const uint8_t mode = rt_u8(s);
    if (mode < 224)
        return rt_range(s, -10.0f, 10.0f);
    {
        const uint32_t bits = rt_u32(s);
        float f;
        memcpy(&f, &bits, 4);
        return isfinite(f) ? f : 0.0f;
    }
}

static void rt_unit(rt_src *s, float *v, int n)
{
    double len = 0.0;
    int i;
    for (i = 0; i < n; ++i) {
        v[i] = rt_range(s, -1.0f, 1.0f);
        len += (double)v[i] * v[i];
    }
    len = sqrt(len);
    if (len < 1e-3) {
        for (i = 0; i < n; ++i)
            v[i] = i == n - 1 ? 1.0f : 0.0f;
        return;
    }
    for (i = 0; i < n; ++i)
        v[i] = (float)(v[i] / len);
}

/* "PREFIX<index>-<suffix>": unique per index, suffix ASCII or UTF-8. */
static char *rt_name(rt_src *s, const char *prefix, size_t index)
{
    static const char *const pieces[] = {
        "a", "Z", "_", " ", ".", "\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\xa6\xb4", "Hips", ":"};
    char buf[96];
    int len = snprintf(buf, sizeof buf, "%s%zu-", prefix, index);
    const int count = rt_u8(s) % 4;
    int i;
    for (i = 0; i < count; ++i) {
        const char *piece = pieces[rt_u8(s) % (sizeof pieces / sizeof pieces[0])];
        const size_t pl = strlen(piece);
        if ((size_t)len + pl + 1 > sizeof buf)
            break;
        memcpy(buf + len, piece, pl + 1);
        len += (int)pl;
    }
    return skc_strdup(buf);
}

static void *rt_calloc(size_t count, size_t size)
{
    void *p = calloc(count ? count : 1, size);
    FUZZ_CHECK(p != NULL);
    return p;
}

/* ---- a tiny real image ----------------------------------------------------- */

static void rt_put32(uint8_t *at, uint32_t v)
{
    memcpy(at, &v, 4);
}

/* An uncompressed 24-bit BMP, w x h, for stb_image's header check. */
static uint8_t *rt_bmp(uint32_t w, uint32_t h, size_t *size)
{
    const uint32_t row = (w * 3 + 3) & ~3u;
    const uint32_t total = 54 + row * h;
    uint8_t *b = (uint8_t *)rt_calloc(total, 1);
    b[0] = 'B';
    b[1] = 'M';
    rt_put32(b + 2, total);
    rt_put32(b + 10, 54);
    rt_put32(b + 14, 40);
    rt_put32(b + 18, w);
    rt_put32(b + 22, h);
    b[26] = 1;  /* planes */
    b[28] = 24; /* bits per pixel */
    rt_put32(b + 34, row * h);
    *size = total;
    return b;
}

/* ---- the model ------------------------------------------------------------- */

static void rt_make(rt_src *s, skc_model *m)
{
    size_t i, k;

    m->joint_count = 1 + rt_u8(s) % RT_MAX_JOINTS;
    m->joints = (skc_joint *)rt_calloc(m->joint_count, sizeof(skc_joint));
    for (i = 0; i < m->joint_count; ++i) {
        skc_joint *j = &m->joints[i];
        j->name = rt_name(s, "j", i);
        j->parent = i == 0 ? -1 : (int32_t)(rt_u8(s) % (i + 1)) - 1;
        for (k = 0; k < 3; ++k)
            j->translation[k] = rt_value(s);
        rt_unit(s, j->rotation, 4);
        for (k = 0; k < 3; ++k)
            j->scale[k] = rt_range(s, 0.01f, 4.0f);
        for (k = 0; k < 16; ++k)
            j->inverse_bind[k] = (k % 4 == 3) ? 0.0f : rt_value(s);
        j->inverse_bind[15] = 1.0f;
        j->has_inverse_bind = 1;
    }

    if (rt_u8(s) & 1) {
        size_t bytes;
        const uint32_t w = 1 + rt_u8(s) % 4, h = 1 + rt_u8(s) % 4;
        m->texture_count = 1;
        m->textures = (skc_texture *)rt_calloc(1, sizeof(skc_texture));
        m->textures[0].name = rt_name(s, "tex", 0);
        m->textures[0].format = SKP_IMAGE_OTHER;
        m->textures[0].width = w;
        m->textures[0].height = h;
        m->textures[0].channels = 3;
        m->textures[0].data = rt_bmp(w, h, &bytes);
        m->textures[0].size = bytes;
    }
    m->material_count = rt_u8(s) % (RT_MAX_MATERIALS + 1);
    m->materials = (skc_material *)rt_calloc(m->material_count, sizeof(skc_material));
    for (i = 0; i < m->material_count; ++i) {
        skc_material *ma = &m->materials[i];
        ma->name = rt_name(s, "mat", i);
        for (k = 0; k < 4; ++k)
            ma->diffuse[k] = rt_range(s, 0.0f, 1.0f);
        ma->texture = (m->texture_count && (rt_u8(s) & 1)) ? 0 : SKP_NONE;
    }

    m->mesh_count = rt_u8(s) % (RT_MAX_MESHES + 1);
    m->meshes = (skc_mesh *)rt_calloc(m->mesh_count, sizeof(skc_mesh));
    for (i = 0; i < m->mesh_count; ++i) {
        skc_mesh *me = &m->meshes[i];
        const uint32_t vc = 1 + rt_u8(s) % RT_MAX_VERTICES;
        const uint32_t ic = 3 * (1 + rt_u8(s) % RT_MAX_TRIANGLES);
        uint32_t v;

        me->name = rt_name(s, "mesh", i);
        me->material =
            (m->material_count && (rt_u8(s) & 3)) ? rt_u8(s) % m->material_count : SKP_NONE;
        me->vertex_count = vc;
        me->index_count = ic;
        me->node_joint = -1;
        me->positions = (float *)rt_calloc(vc * 3, sizeof(float));
        me->normals = (float *)rt_calloc(vc * 3, sizeof(float));
        me->uvs = (rt_u8(s) & 1) ? (float *)rt_calloc(vc * 2, sizeof(float)) : NULL;
        me->indices = (uint32_t *)rt_calloc(ic, sizeof(uint32_t));
        me->joints = (uint16_t *)rt_calloc(vc * 4, sizeof(uint16_t));
        me->weights = (float *)rt_calloc(vc * 4, sizeof(float));
        for (v = 0; v < vc; ++v) {
            float raw[4], sum = 0.0f;
            for (k = 0; k < 3; ++k)
                me->positions[v * 3 + k] = rt_value(s);
            rt_unit(s, me->normals + v * 3, 3);
            if (me->uvs) {
                me->uvs[v * 2] = rt_range(s, 0.0f, 1.0f);
                me->uvs[v * 2 + 1] = rt_range(s, 0.0f, 1.0f);
            }
            for (k = 0; k < 4; ++k) {
                raw[k] = (float)(rt_u8(s) % 5);
                sum += raw[k];
            }
            if (sum == 0.0f) {
                raw[0] = 1.0f;
                sum = 1.0f;
            }
            for (k = 0; k < 4; ++k) {
                me->weights[v * 4 + k] = raw[k] / sum;
                me->joints[v * 4 + k] = raw[k] > 0.0f ? (uint16_t)(rt_u8(s) % m->joint_count) : 0;
            }
        }
        for (k = 0; k < ic; ++k)
            me->indices[k] = rt_u8(s) % vc;
    }

    m->clip_count = rt_u8(s) % (RT_MAX_CLIPS + 1);
    m->clips = (skc_clip *)rt_calloc(m->clip_count, sizeof(skc_clip));
    for (i = 0; i < m->clip_count; ++i) {
        static const float rates[] = {30.0f, 24.0f, 60.0f, 4.0f, 1.0f, 0.5f, 1000.0f, 7.0f};
        skc_clip *c = &m->clips[i];
        const uint8_t rate_pick = rt_u8(s);
        size_t cap = m->joint_count * 3, t = 0;
        uint32_t joint;

        c->name = rt_name(s, "clip", i);
        c->frame_count = 1 + rt_u8(s) % RT_MAX_FRAMES;
        c->sample_rate = rate_pick < 200 ? rates[rate_pick % 8] : rt_range(s, 0.1f, 240.0f);
        c->duration = (float)((double)(c->frame_count - 1) / (double)c->sample_rate);
        c->flags = rt_u8(s) & SKP_CLIP_LOOP;
        c->root_joint = (rt_u8(s) & 1) ? rt_u8(s) % m->joint_count : SKP_NONE;
        c->tracks = (skc_track *)rt_calloc(cap, sizeof(skc_track));
        for (joint = 0; joint < m->joint_count; ++joint) {
            uint8_t kind;
            for (kind = SKP_TRACK_TRANSLATION; kind <= SKP_TRACK_SCALE; ++kind) {
                skc_track *tr;
                size_t width, count, f;
                if ((rt_u8(s) % 3) != 0)
                    continue;
                tr = &c->tracks[t++];
                tr->joint = (uint16_t)joint;
                tr->kind = kind;
                tr->encoding = (rt_u8(s) & 1) ? SKP_TRACK_UNIFORM : SKP_TRACK_CONSTANT;
                width = kind == SKP_TRACK_ROTATION ? 4 : 3;
                count = tr->encoding == SKP_TRACK_UNIFORM ? c->frame_count : 1;
                tr->values = (float *)rt_calloc(width * count, sizeof(float));
                for (f = 0; f < count; ++f) {
                    if (kind == SKP_TRACK_ROTATION)
                        rt_unit(s, tr->values + f * 4, 4);
                    else
                        for (k = 0; k < 3; ++k)
                            tr->values[f * 3 + k] = rt_value(s);
                }
            }
        }
        c->track_count = t;
    }

    {
        const size_t meta = rt_u8(s) % 4;
        for (i = 0; i < meta; ++i) {
            char *key = rt_name(s, "key", i);
            char *value = rt_name(s, "value", i);
            FUZZ_CHECK(key && value && skc_model_add_meta(m, key, value) == 0);
            free(key);
            free(value);
        }
    }
}

/* Breaks one rule the writer must refuse; returns 0 when the chosen rule
 * does not apply to this model (it is then still valid). */
static int rt_corrupt(rt_src *s, skc_model *m, size_t *hidden_joints)
{
    const uint8_t pick = rt_u8(s);
    const size_t jn = rt_u8(s) % m->joint_count;
    skc_joint *j = &m->joints[jn];
    skc_mesh *me = m->mesh_count ? &m->meshes[0] : NULL;
    skc_clip *c = m->clip_count ? &m->clips[0] : NULL;
    size_t t;

    switch (pick % 26) {
    case 0:
        j->translation[rt_u8(s) % 3] = NAN;
        return 1;
    case 1:
        j->rotation[3] = 2.0f;
        j->rotation[0] = j->rotation[1] = j->rotation[2] = 0.0f;
        return 1;
    case 2:
        j->parent = (int32_t)jn;
        return 1;
    case 3:
        if (m->joint_count < 2)
            return 0;
        free(m->joints[1].name);
        m->joints[1].name = skc_strdup(m->joints[0].name);
        return 1;
    case 4:
        j->name[0] = '\0';
        return 1;
    case 5:
        j->name[0] = (char)0xFF;
        return 1;
    case 6:
        j->inverse_bind[3 + 4 * (rt_u8(s) % 4)] = 0.5f;
        return 1;
    case 7:
        /* No joints at all; the real count is restored before freeing. */
        *hidden_joints = m->joint_count;
        m->joint_count = 0;
        return 1;
    case 8:
        if (!me)
            return 0;
        me->indices[rt_u8(s) % me->index_count] = me->vertex_count;
        return 1;
    case 9:
        if (!me)
            return 0;
        me->index_count -= 1 + rt_u8(s) % 2;
        return 1;
    case 10:
        if (!me)
            return 0;
        me->joints[0] = (uint16_t)(m->joint_count + rt_u8(s));
        me->weights[0] = 1.0f;
        me->weights[1] = me->weights[2] = me->weights[3] = 0.0f;
        return 1;
    case 11:
        if (!me)
            return 0;
        me->weights[4 * (rt_u8(s) % me->vertex_count) + 1] = -0.25f;
        return 1;
    case 12:
        if (!me)
            return 0;
        memset(me->weights, 0, 4 * sizeof(float)); /* weights summing to 0 */
        return 1;
    case 13:
        if (!me)
            return 0;
        me->positions[rt_u8(s) % (me->vertex_count * 3)] = (rt_u8(s) & 1) ? INFINITY : NAN;
        return 1;
    case 14:
        if (!me)
            return 0;
        me->material = (uint32_t)m->material_count;
        return 1;
    case 15:
        if (!m->material_count)
            return 0;
        m->materials[0].diffuse[rt_u8(s) % 4] = (rt_u8(s) & 1) ? 1.5f : -0.1f;
        return 1;
    case 16:
        if (!m->material_count)
            return 0;
        m->materials[0].texture = (uint32_t)m->texture_count;
        return 1;
    case 17:
        if (!c)
            return 0;
        c->duration = 2.0f * c->duration + 1.0f;
        return 1;
    case 18:
        if (!c)
            return 0;
        c->sample_rate = (rt_u8(s) & 1) ? 0.0f : NAN;
        return 1;
    case 19:
        if (!c)
            return 0;
        c->frame_count = 0;
        return 1;
    case 20:
        if (!c)
            return 0;
        c->root_joint = (uint32_t)m->joint_count;
        return 1;
    case 21:
        if (!c)
            return 0;
        c->flags = 2;
        return 1;
    case 22:
        if (m->clip_count < 2)
            return 0;
        free(m->clips[1].name);
        m->clips[1].name = skc_strdup(m->clips[0].name);
        return 1;
    case 23:
        if (!c || c->track_count < 2)
            return 0;
        {
            const skc_track tmp = c->tracks[0];
            c->tracks[0] = c->tracks[1];
            c->tracks[1] = tmp;
        }
        return 1;
    case 24:
        if (!c || c->track_count == 0)
            return 0;
        t = rt_u8(s) % c->track_count;
        if (c->tracks[t].kind == SKP_TRACK_ROTATION && (rt_u8(s) & 1)) {
            c->tracks[t].values[0] = 0.9f; /* with the rest, not unit */
            c->tracks[t].values[1] = 0.9f;
        } else {
            c->tracks[t].values[0] = NAN;
        }
        return 1;
    default:
        if (m->texture_count) {
            m->textures[0].width += 1; /* says more than the image holds */
            return 1;
        }
        if (m->meta_count) {
            m->meta[0].value[0] = (char)0xC3; /* a lead byte, then ASCII */
            return 1;
        }
        return 0;
    }
}

/* ---- the clip codec ----------------------------------------------------------- */

/* The codec's and the writer's errors, printed: any is a broken contract. */
static void rt_print_fn(void *user, skc_level level, skc_msg id, const char *file,
                        const char *message)
{
    (void)user;
    (void)id;
    (void)file;
    if (level == SKC_LEVEL_ERROR)
        fprintf(stderr, "fuzz_roundtrip: codec: %s\n", message);
}

static void rt_compress(rt_src *s, skc_model *m)
{
    const uint8_t ask = rt_u8(s);
    skc_compress_desc d;
    skc_logger log;
    uint8_t *bytes = NULL;
    size_t size = 0;
    skr_pack *p = NULL;
    if (!(ask & 1) || m->clip_count == 0)
        return;
    memset(&d, 0, sizeof d);
    memset(&log, 0, sizeof log);
    log.fn = rt_print_fn;
    d.max_error = SKC_DEFAULT_MAX_ERROR * (double)(1u << ((ask >> 1) & 7)); /* up to 128x */
    d.threads = 1 + ((ask >> 4) & 1);
    const double eps = d.max_error * skc_model_height(m);
    FUZZ_CHECK(skc_compress(m, &d, "fuzz", &log) == 0 && log.error_count == 0);
    FUZZ_CHECK(skc_write_pack_memory(m, &bytes, &size, &log) == 0);
    FUZZ_CHECK(skr_pack_load_memory(bytes, size, NULL, &p) == SKR_OK);
    for (uint32_t i = 0; i < p->clip_count; ++i) {
        const skr_clip *c = &p->clips[i];
        skr_transform out[RT_MAX_JOINTS];
        FUZZ_CHECK(c->max_error >= 0.0f && (double)c->max_error <= eps * (1.0 + 1e-6));
        const uint32_t steps = c->frame_count > 1 ? 2 * (c->frame_count - 1) : 0;
        for (uint32_t k = 0; k <= steps; ++k) {
            const float t = steps ? (float)((double)c->duration * k / steps) : 0.0f;
            skr_sample_job job = {p, c, t, SKR_WRAP_CLAMP, out, p->joint_count};
            FUZZ_CHECK(skr_sample_job_run(&job) == SKR_OK);
            for (uint32_t j = 0; j < p->joint_count; ++j) {
                FUZZ_CHECK(fuzz_finite(out[j].translation, 3) && fuzz_finite(out[j].rotation, 4) &&
                           fuzz_finite(out[j].scale, 3));
            }
        }
    }
    skr_pack_free(p);
    free(bytes);
}

/* ---- the round trip ---------------------------------------------------------- */

typedef struct rt_log {
    int errors, self_check;
} rt_log;

static void rt_log_fn(void *user, skc_level level, skc_msg id, const char *file,
                      const char *message)
{
    rt_log *l = (rt_log *)user;
    (void)file;
    (void)message;
    if (level == SKC_LEVEL_ERROR)
        ++l->errors;
    if (id == SKC_MSG_SELF_CHECK_FAILED) {
        fprintf(stderr, "fuzz_roundtrip: writer self-check: %s\n", message);
        ++l->self_check;
    }
}

static void rt_compare(const skc_model *m, const skr_pack *p)
{
    size_t i, k;

    FUZZ_CHECK(p->joint_count == m->joint_count);
    for (i = 0; i < m->joint_count; ++i) {
        const skc_joint *a = &m->joints[i];
        const skr_joint *b = &p->joints[i];
        FUZZ_CHECK(strcmp(a->name, b->name) == 0);
        FUZZ_CHECK(a->parent == b->parent);
        FUZZ_CHECK(memcmp(a->translation, b->translation, sizeof b->translation) == 0);
        FUZZ_CHECK(memcmp(a->rotation, b->rotation, sizeof b->rotation) == 0);
        FUZZ_CHECK(memcmp(a->scale, b->scale, sizeof b->scale) == 0);
        FUZZ_CHECK(memcmp(a->inverse_bind, b->inverse_bind, sizeof b->inverse_bind) == 0);
    }
    FUZZ_CHECK(p->mesh_count == m->mesh_count);
    for (i = 0; i < m->mesh_count; ++i) {
        const skc_mesh *a = &m->meshes[i];
        const skr_mesh *b = &p->meshes[i];
        FUZZ_CHECK(strcmp(a->name, b->name) == 0);
        FUZZ_CHECK(a->material == b->material);
        FUZZ_CHECK(b->vertex_count <= a->vertex_count && a->index_count == b->index_count);
        FUZZ_CHECK(b->flags == (a->uvs ? (uint32_t)SKP_MESH_HAS_UVS : 0u));
        if (!a->uvs) {
            for (k = 0; k < (size_t)b->vertex_count * 2; ++k)
                FUZZ_CHECK(b->uvs[k] == 0.0f);
        }
        {
            /* Quantised, merged and reordered (formats/pack.md, MESH). */
            const tmm_source src = {a->vertex_count, a->index_count, a->positions, a->normals,
                                    a->uvs,          a->joints,      a->weights,   a->indices};
            FUZZ_CHECK(tmm_check(&src, b) == NULL);
        }
        for (k = 0; k < a->index_count; ++k) {
            const uint32_t v = a->indices[k];
            for (size_t c = 0; c < 3; ++c) {
                FUZZ_CHECK(a->positions[3 * v + c] >= b->bounds_min[c]);
                FUZZ_CHECK(a->positions[3 * v + c] <= b->bounds_max[c]);
            }
        }
    }
    FUZZ_CHECK(p->material_count == m->material_count);
    for (i = 0; i < m->material_count; ++i) {
        FUZZ_CHECK(strcmp(m->materials[i].name, p->materials[i].name) == 0);
        FUZZ_CHECK(m->materials[i].texture == p->materials[i].texture);
        FUZZ_CHECK(memcmp(m->materials[i].diffuse, p->materials[i].diffuse, 16) == 0);
    }
    FUZZ_CHECK(p->texture_count == m->texture_count);
    for (i = 0; i < m->texture_count; ++i) {
        const skc_texture *a = &m->textures[i];
        const skr_texture *b = &p->textures[i];
        FUZZ_CHECK(strcmp(a->name, b->name) == 0);
        FUZZ_CHECK(a->format == b->format && a->width == b->width && a->height == b->height &&
                   a->channels == b->channels && a->size == b->size);
        FUZZ_CHECK(memcmp(a->data, b->data, a->size) == 0);
    }
    FUZZ_CHECK(p->clip_count == m->clip_count);
    for (i = 0; i < m->clip_count; ++i) {
        const skc_clip *a = &m->clips[i];
        const skr_clip *b = &p->clips[i];
        FUZZ_CHECK(strcmp(a->name, b->name) == 0);
        FUZZ_CHECK(a->duration == b->duration && a->sample_rate == b->sample_rate);
        FUZZ_CHECK(a->frame_count == b->frame_count && a->flags == b->flags);
        FUZZ_CHECK(a->root_joint == b->root_joint && a->track_count == b->track_count);
        for (k = 0; k < a->track_count; ++k) {
            const skc_track *ta = &a->tracks[k];
            const skr_track *tb = &b->tracks[k];
            const size_t width = ta->kind == SKP_TRACK_ROTATION ? 4 : 3;
            const size_t count = ta->encoding == SKP_TRACK_UNIFORM ? a->frame_count : 1;
            FUZZ_CHECK(ta->joint == tb->joint && ta->kind == tb->kind &&
                       ta->encoding == tb->encoding);
            FUZZ_CHECK(tc_track_samples_are(p, b, (uint32_t)k, ta->values, width, count));
        }
    }
    FUZZ_CHECK(p->meta_count == m->meta_count + m->mesh_count); /* + mesh.N.source_cache */
    for (i = 0; i < m->meta_count; ++i) {
        FUZZ_CHECK(strcmp(m->meta[i].key, p->meta[i].key) == 0);
        FUZZ_CHECK(strcmp(m->meta[i].value, p->meta[i].value) == 0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rt_src s;
    skc_model model;
    rt_log counts = {0, 0};
    skc_logger log;
    uint8_t sentinel = 0;
    uint8_t *bytes = &sentinel;
    size_t bytes_size = 12345, hidden_joints = 0;
    int corrupt = 0, rc;

    s.p = data;
    s.n = size;
    s.at = 0;
    memset(&model, 0, sizeof model);
    memset(&log, 0, sizeof log);
    log.fn = rt_log_fn;
    log.user = &counts;

    /* The first byte picks a broken rule one time in four. */
    {
        const uint8_t mode = rt_u8(&s);
        rt_make(&s, &model);
        if ((mode & 3) == 3)
            corrupt = rt_corrupt(&s, &model, &hidden_joints);
    }

    rc = skc_write_pack_memory(&model, &bytes, &bytes_size, &log);
    FUZZ_CHECK(counts.self_check == 0);
    if (corrupt) {
        FUZZ_CHECK(rc != 0);
    }
    if (rc != 0) {
        if (!corrupt)
            fprintf(stderr, "fuzz_roundtrip: a model that keeps every rule was refused\n");
        FUZZ_CHECK(corrupt);
        FUZZ_CHECK(counts.errors > 0 && log.error_count > 0);
        FUZZ_CHECK(bytes == &sentinel && bytes_size == 12345);
    } else {
        skr_pack *pack = NULL;
        uint8_t *again = NULL;
        size_t again_size = 0;

        FUZZ_CHECK(counts.errors == 0);
        FUZZ_CHECK(bytes != &sentinel && bytes_size >= sizeof(skp_file_header));
        FUZZ_CHECK(skr_pack_load_memory(bytes, bytes_size, NULL, &pack) == SKR_OK);
        rt_compare(&model, pack);
        skr_pack_free(pack);
        /* The output depends only on the model. */
        FUZZ_CHECK(skc_write_pack_memory(&model, &again, &again_size, &log) == 0);
        FUZZ_CHECK(again_size == bytes_size && memcmp(again, bytes, bytes_size) == 0);
        free(again);
        free(bytes);
        rt_compress(&s, &model);
    }
    if (hidden_joints)
        model.joint_count = hidden_joints;
    skc_model_free(&model);
    return 0;
}
