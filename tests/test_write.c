/*
 * test_write.c - the pack writer (tools/skelconv/skc_write.c).
 *
 * A synthetic model built here (3 joints, a skinned mesh, a material, a PNG
 * made with stb_image_write, two clips with constant and uniform tracks,
 * meta) is written, read back with the runtime and compared field by field.
 * Then: determinism, section order and alignment, every limit and invariant
 * the writer must refuse, and the file path's failure modes.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stb/stb_image_write.h>
#include <zstd.h>

#include "skc_pipeline.h"
#include "skc_sections.h"
#include "skelpack.h"
#include "skr.h"
#include "skr_math.h"
#include "test_check.h"
#include "test_mesh_match.h"
#include "test_spawn.h"

/* ---- a logger that remembers the last message ---------------------------- */

typedef struct capture {
    skc_msg last_id;
    skc_level last_level;
    char last_file[512];
    char last_message[1024];
    char all[8192];  /* every message, one per line */
    int all_same_id; /* 1 while every message had last_id's id */
    int count;
} capture;

static void capture_fn(void *user, skc_level level, skc_msg id, const char *file,
                       const char *message)
{
    capture *c = user;
    c->all_same_id = c->count == 0 ? 1 : (c->all_same_id && id == c->last_id);
    size_t used = strlen(c->all);
    snprintf(c->all + used, sizeof(c->all) - used, "%s\n", message);
    c->last_id = id;
    c->last_level = level;
    snprintf(c->last_file, sizeof(c->last_file), "%s", file ? file : "");
    snprintf(c->last_message, sizeof(c->last_message), "%s", message);
    c->count++;
}

static skc_logger make_logger(capture *c)
{
    memset(c, 0, sizeof(*c));
    skc_logger log;
    memset(&log, 0, sizeof(log));
    log.fn = capture_fn;
    log.user = c;
    return log;
}

/* ---- the synthetic model --------------------------------------------------- */

static void *dup_mem(const void *p, size_t n)
{
    void *q = malloc(n);
    if (!q) {
        abort();
    }
    memcpy(q, p, n);
    return q;
}

static void png_sink(void *context, void *data, int size)
{
    skc_texture *t = context;
    uint8_t *grown = realloc(t->data, t->size + (size_t)size);
    if (!grown) {
        abort();
    }
    memcpy(grown + t->size, data, (size_t)size);
    t->data = grown;
    t->size += (size_t)size;
}

static void make_png(skc_texture *t)
{
    enum { W = 8, H = 4, C = 3 };
    uint8_t pixels[W * H * C];
    for (int i = 0; i < W * H * C; ++i) {
        pixels[i] = (uint8_t)(i * 37);
    }
    if (!stbi_write_png_to_func(png_sink, t, W, H, C, pixels, W * C)) {
        abort();
    }
    t->format = SKP_IMAGE_PNG;
    t->width = W;
    t->height = H;
    t->channels = C;
}

static void set_joint(skc_joint *j, const char *name, int32_t parent, float tx, float ty,
                      float angle)
{
    j->name = skc_strdup(name);
    j->parent = parent;
    j->translation[0] = tx;
    j->translation[1] = ty;
    j->translation[2] = 0.0f;
    j->rotation[0] = 0.0f;
    j->rotation[1] = 0.0f;
    j->rotation[2] = sinf(angle * 0.5f);
    j->rotation[3] = cosf(angle * 0.5f);
    j->scale[0] = j->scale[1] = j->scale[2] = 1.0f;
}

/* Model-space bind matrices from the local bind poses, then inverted. */
static void fill_inverse_binds(skc_model *m)
{
    float model[8][16];
    for (size_t i = 0; i < m->joint_count; ++i) {
        float local[16];
        skc_joint *j = &m->joints[i];
        skr_mat4_from_trs(local, j->translation, j->rotation, j->scale);
        if (j->parent < 0) {
            memcpy(model[i], local, sizeof(local));
        } else {
            skr_mat4_mul(model[i], model[j->parent], local);
        }
        skr_mat4_invert(j->inverse_bind, model[i]);
        j->inverse_bind[3] = j->inverse_bind[7] = j->inverse_bind[11] = 0.0f;
        j->inverse_bind[15] = 1.0f;
        j->has_inverse_bind = 1;
    }
}

static void make_model(skc_model *m)
{
    memset(m, 0, sizeof(*m));

    m->joint_count = 3;
    m->joints = calloc(3, sizeof(skc_joint));
    set_joint(&m->joints[0], "root", -1, 0.0f, 0.0f, 0.0f);
    set_joint(&m->joints[1], "spine", 0, 0.0f, 1.0f, 0.25f);
    set_joint(&m->joints[2], "head", 1, 0.0f, 0.5f, -0.5f);
    fill_inverse_binds(m);

    static const float positions[] = {-1, 0, 0, 1, 0, 0, 1, 2, 0, -1, 2, 0, 0, 3, 0.5f};
    static const float normals[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 1, 0};
    static const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0, 0.5f, 0.5f};
    static const uint32_t indices[] = {0, 1, 2, 0, 2, 3, 3, 2, 4};
    static const uint16_t joints[] = {0, 0, 0, 0, 0, 1, 0, 0, 1, 2, 0, 0, 1, 2, 0, 0, 2, 1, 0, 0};
    static const float weights[] = {1, 0, 0,     0,     0.75f, 0.25f, 0,    0,     0.5f,  0.5f,
                                    0, 0, 0.25f, 0.75f, 0,     0,     0.5f, 0.25f, 0.25f, 0};
    m->mesh_count = 1;
    m->meshes = calloc(1, sizeof(skc_mesh));
    skc_mesh *me = &m->meshes[0];
    me->name = skc_strdup("body");
    me->material = 0;
    me->vertex_count = 5;
    me->index_count = 9;
    me->positions = dup_mem(positions, sizeof(positions));
    me->normals = dup_mem(normals, sizeof(normals));
    me->uvs = dup_mem(uvs, sizeof(uvs));
    me->indices = dup_mem(indices, sizeof(indices));
    me->joints = dup_mem(joints, sizeof(joints));
    me->weights = dup_mem(weights, sizeof(weights));
    me->node_joint = -1;

    m->material_count = 1;
    m->materials = calloc(1, sizeof(skc_material));
    m->materials[0].name = skc_strdup("skin");
    m->materials[0].diffuse[0] = 0.8f;
    m->materials[0].diffuse[1] = 0.6f;
    m->materials[0].diffuse[2] = 0.4f;
    m->materials[0].diffuse[3] = 1.0f;
    m->materials[0].texture = 0;

    m->texture_count = 1;
    m->textures = calloc(1, sizeof(skc_texture));
    m->textures[0].name = skc_strdup("textures/skin.png");
    make_png(&m->textures[0]);

    /* "walk": 10 frames at 30 Hz, a uniform translation and rotation and a
     * constant scale; "idle": one frame, constant tracks only, looping. */
    m->clip_count = 2;
    m->clips = calloc(2, sizeof(skc_clip));
    skc_clip *walk = &m->clips[0];
    walk->name = skc_strdup("walk");
    walk->sample_rate = 30.0f;
    walk->frame_count = 10;
    walk->duration = 9.0f / 30.0f;
    walk->root_joint = 0;
    walk->track_count = 3;
    walk->tracks = calloc(3, sizeof(skc_track));
    walk->tracks[0].joint = 0;
    walk->tracks[0].kind = SKP_TRACK_TRANSLATION;
    walk->tracks[0].encoding = SKP_TRACK_UNIFORM;
    walk->tracks[0].values = calloc(10 * 3, sizeof(float));
    for (int f = 0; f < 10; ++f) {
        walk->tracks[0].values[f * 3 + 2] = 0.1f * (float)f;
    }
    walk->tracks[1].joint = 1;
    walk->tracks[1].kind = SKP_TRACK_ROTATION;
    walk->tracks[1].encoding = SKP_TRACK_UNIFORM;
    walk->tracks[1].values = calloc(10 * 4, sizeof(float));
    for (int f = 0; f < 10; ++f) {
        float a = 0.05f * (float)f;
        walk->tracks[1].values[f * 4 + 0] = sinf(a);
        walk->tracks[1].values[f * 4 + 3] = cosf(a);
    }
    walk->tracks[2].joint = 2;
    walk->tracks[2].kind = SKP_TRACK_SCALE;
    walk->tracks[2].encoding = SKP_TRACK_CONSTANT;
    walk->tracks[2].values = calloc(3, sizeof(float));
    walk->tracks[2].values[0] = walk->tracks[2].values[1] = walk->tracks[2].values[2] = 1.5f;

    skc_clip *idle = &m->clips[1];
    idle->name = skc_strdup("idle");
    idle->sample_rate = 30.0f;
    idle->frame_count = 1;
    idle->duration = 0.0f;
    idle->root_joint = SKP_NONE;
    idle->flags = SKP_CLIP_LOOP;
    idle->track_count = 2;
    idle->tracks = calloc(2, sizeof(skc_track));
    idle->tracks[0].joint = 1;
    idle->tracks[0].kind = SKP_TRACK_TRANSLATION;
    idle->tracks[0].encoding = SKP_TRACK_CONSTANT;
    idle->tracks[0].values = dup_mem((const float[]){0.0f, 1.0f, 0.0f}, 3 * sizeof(float));
    idle->tracks[1].joint = 1;
    idle->tracks[1].kind = SKP_TRACK_ROTATION;
    idle->tracks[1].encoding = SKP_TRACK_CONSTANT;
    idle->tracks[1].values = dup_mem((const float[]){0.0f, 0.0f, 0.0f, 1.0f}, 4 * sizeof(float));

    skc_model_add_meta(m, "converter", "skelconv " SKC_VERSION);
    skc_model_add_meta(m, "source", "synthetic");
    skc_model_add_meta(m, "option", "rate=30");
    /* A repeated value exercises the string table's dedupe. */
    skc_model_add_meta(m, "note", "walk");
}

/* ---- comparison ------------------------------------------------------------- */

static int same_floats(const float *a, const float *b, size_t n)
{
    return memcmp(a, b, n * sizeof(float)) == 0;
}

static void compare_pack(const skc_model *m, const skr_pack *p)
{
    CHECK(p->version_major == SKP_VERSION_MAJOR && p->version_minor == SKP_VERSION_MINOR,
          "version %u.%u", p->version_major, p->version_minor);
    CHECK(p->joint_count == m->joint_count, "joint_count %u", p->joint_count);
    for (uint32_t i = 0; i < p->joint_count && i < m->joint_count; ++i) {
        const skr_joint *a = &p->joints[i];
        const skc_joint *b = &m->joints[i];
        CHECK(strcmp(a->name, b->name) == 0, "joint %u name '%s'", i, a->name);
        CHECK(a->parent == b->parent, "joint %u parent %d", i, a->parent);
        CHECK(same_floats(a->translation, b->translation, 3), "joint %u translation", i);
        CHECK(same_floats(a->rotation, b->rotation, 4), "joint %u rotation", i);
        CHECK(same_floats(a->scale, b->scale, 3), "joint %u scale", i);
        CHECK(same_floats(a->inverse_bind, b->inverse_bind, 16), "joint %u inverse bind", i);
    }
    CHECK(p->mesh_count == m->mesh_count, "mesh_count %u", p->mesh_count);
    for (uint32_t i = 0; i < p->mesh_count && i < m->mesh_count; ++i) {
        const skr_mesh *a = &p->meshes[i];
        const skc_mesh *b = &m->meshes[i];
        CHECK(strcmp(a->name, b->name) == 0, "mesh %u name", i);
        CHECK(a->material == b->material, "mesh %u material", i);
        CHECK(a->vertex_count <= b->vertex_count, "mesh %u vertex_count", i);
        CHECK(a->index_count == b->index_count, "mesh %u index_count", i);
        CHECK(a->flags == (b->uvs ? (uint32_t)SKP_MESH_HAS_UVS : 0u), "mesh %u flags", i);
        /* Quantised, merged and reordered (formats/pack.md, MESH). */
        const tmm_source src = {b->vertex_count, b->index_count, b->positions, b->normals,
                                b->uvs,          b->joints,      b->weights,   b->indices};
        const char *why = tmm_check(&src, a);
        CHECK(why == NULL, "mesh %u holds the model's mesh: %s", i, why ? why : "");
        for (int k = 0; k < 3; ++k) {
            float lo = b->positions[k], hi = b->positions[k];
            for (size_t v = 1; v < b->vertex_count; ++v) {
                lo = fminf(lo, b->positions[v * 3 + k]);
                hi = fmaxf(hi, b->positions[v * 3 + k]);
            }
            CHECK(a->bounds_min[k] == lo && a->bounds_max[k] == hi, "mesh %u bounds %d", i, k);
        }
    }
    CHECK(p->material_count == m->material_count, "material_count %u", p->material_count);
    for (uint32_t i = 0; i < p->material_count && i < m->material_count; ++i) {
        CHECK(strcmp(p->materials[i].name, m->materials[i].name) == 0, "material %u name", i);
        CHECK(p->materials[i].texture == m->materials[i].texture, "material %u texture", i);
        CHECK(same_floats(p->materials[i].diffuse, m->materials[i].diffuse, 4),
              "material %u diffuse", i);
    }
    CHECK(p->texture_count == m->texture_count, "texture_count %u", p->texture_count);
    for (uint32_t i = 0; i < p->texture_count && i < m->texture_count; ++i) {
        const skr_texture *a = &p->textures[i];
        const skc_texture *b = &m->textures[i];
        CHECK(strcmp(a->name, b->name) == 0, "texture %u name", i);
        CHECK(a->format == b->format && a->width == b->width && a->height == b->height &&
                  a->channels == b->channels,
              "texture %u format/size", i);
        CHECK(a->size == b->size && memcmp(a->data, b->data, b->size) == 0, "texture %u bytes", i);
        CHECK(((uintptr_t)a->data & 15u) == 0, "texture %u blob aligned", i);
    }
    CHECK(p->clip_count == m->clip_count, "clip_count %u", p->clip_count);
    for (uint32_t i = 0; i < p->clip_count && i < m->clip_count; ++i) {
        const skr_clip *a = &p->clips[i];
        const skc_clip *b = &m->clips[i];
        CHECK(strcmp(a->name, b->name) == 0, "clip %u name", i);
        CHECK(a->duration == b->duration && a->sample_rate == b->sample_rate &&
                  a->frame_count == b->frame_count && a->flags == b->flags &&
                  a->root_joint == b->root_joint,
              "clip %u header", i);
        CHECK(a->track_count == b->track_count, "clip %u track_count", i);
        for (uint32_t t = 0; t < a->track_count && t < b->track_count; ++t) {
            const skr_track *x = &a->tracks[t];
            const skc_track *y = &b->tracks[t];
            CHECK(x->joint == y->joint && x->kind == y->kind && x->encoding == y->encoding,
                  "clip %u track %u header", i, t);
            size_t width = y->kind == SKP_TRACK_ROTATION ? 4 : 3;
            size_t count = y->encoding == SKP_TRACK_UNIFORM ? b->frame_count : 1;
            CHECK(tc_track_samples_are(p, a, t, y->values, width, count), "clip %u track %u values",
                  i, t);
        }
    }
    /* The model's pairs, then the writer's mesh.N.source_cache ones. */
    CHECK(p->meta_count == m->meta_count + m->mesh_count, "meta_count %u", p->meta_count);
    for (uint32_t i = 0; i < m->mesh_count && m->meta_count + i < p->meta_count; ++i) {
        char key[48];
        double acmr = 0.0, atvr = 0.0;
        snprintf(key, sizeof(key), "mesh.%u.source_cache", i);
        CHECK(strcmp(p->meta[m->meta_count + i].key, key) == 0 &&
                  sscanf(p->meta[m->meta_count + i].value, "%lf %lf", &acmr, &atvr) == 2 &&
                  acmr >= 0.5 && acmr <= 3.0 && atvr >= 1.0 && atvr <= 6.0,
              "meta %s = '%s'", key, p->meta[m->meta_count + i].value);
    }
    for (uint32_t i = 0; i < p->meta_count && i < m->meta_count; ++i) {
        CHECK(strcmp(p->meta[i].key, m->meta[i].key) == 0 &&
                  strcmp(p->meta[i].value, m->meta[i].value) == 0,
              "meta %u", i);
    }
}

static void check_sections(const skr_pack *p, const uint32_t *tags, uint32_t count,
                           const char *what)
{
    CHECK(p->section_count == count, "%s: %u sections, expected %u", what, p->section_count, count);
    for (uint32_t i = 0; i < p->section_count && i < count; ++i) {
        char got[5], want[5];
        skr_tag_str(p->sections[i].tag, got);
        skr_tag_str(tags[i], want);
        CHECK(p->sections[i].tag == tags[i], "%s: section %u is %s, expected %s", what, i, got,
              want);
        CHECK(p->sections[i].offset % SKP_ALIGN == 0, "%s: section %s offset %llu aligned", what,
              got, (unsigned long long)p->sections[i].offset);
        CHECK(p->sections[i].encoding == SKP_ENCODING_RAW ||
                  p->sections[i].encoding == SKP_ENCODING_ZSTD,
              "%s: section %s encoding", what, got);
        if (p->sections[i].encoding == SKP_ENCODING_ZSTD) {
            CHECK(p->sections[i].stored_size < p->sections[i].raw_size,
                  "%s: section %s is compressed only when that makes it smaller", what, got);
        } else {
            CHECK(p->sections[i].stored_size == p->sections[i].raw_size, "%s: raw section %s sizes",
                  what, got);
        }
        CHECK(p->sections[i].known == 1, "%s: section %s known", what, got);
    }
}

/* ---- tests ------------------------------------------------------------------ */

static void test_round_trip(void)
{
    skc_model m;
    make_model(&m);
    capture cap;
    skc_logger log = make_logger(&cap);
    uint8_t *bytes = NULL;
    size_t size = 0;
    int rc = skc_write_pack_memory(&m, &bytes, &size, &log);
    CHECK(rc == 0, "write failed: [%d] %s", (int)cap.last_id, cap.last_message);
    CHECK(log.error_count == 0, "errors %d", log.error_count);
    if (rc == 0) {
        CHECK(size % SKP_ALIGN == 0, "file size %zu is a multiple of 16", size);
        CHECK(memcmp(bytes, SKP_MAGIC, SKP_MAGIC_SIZE) == 0, "magic");
        skr_pack *p = NULL;
        skr_result res = skr_pack_load_memory(bytes, size, NULL, &p);
        CHECK(res == SKR_OK, "load: %s", skr_result_str(res));
        if (res == SKR_OK) {
            compare_pack(&m, p);
            const uint32_t tags[] = {SKP_TAG_STRINGS, SKP_TAG_META,      SKP_TAG_SKELETON,
                                     SKP_TAG_MESHES,  SKP_TAG_MATERIALS, SKP_TAG_TEXTURES,
                                     SKP_TAG_CLIPS};
            check_sections(p, tags, 7, "full model");
            CHECK(p->file_size == size, "file_size %llu", (unsigned long long)p->file_size);
            CHECK(p->sections[6].item_count == 2, "CLIP items");
            skr_pack_free(p);
        }

        /* Same model, second write; and a model built again from scratch. */
        uint8_t *again = NULL;
        size_t again_size = 0;
        CHECK(skc_write_pack_memory(&m, &again, &again_size, &log) == 0, "second write");
        CHECK(again && again_size == size && memcmp(again, bytes, size) == 0,
              "writing twice gives identical bytes");
        free(again);
        skc_model m2;
        make_model(&m2);
        again = NULL;
        CHECK(skc_write_pack_memory(&m2, &again, &again_size, &log) == 0, "rebuilt write");
        CHECK(again && again_size == size && memcmp(again, bytes, size) == 0,
              "an equal model built separately gives identical bytes");
        free(again);
        skc_model_free(&m2);

        /* Every trailing byte of every section is zero padding: flipping any
         * byte must make the runtime refuse the pack. Spot-check one pad. */
        if (size > 32) {
            uint8_t *copy = dup_mem(bytes, size);
            copy[size - 1] ^= 0x55;
            skr_pack *bad = NULL;
            CHECK(skr_pack_load_memory(copy, size, NULL, &bad) != SKR_OK,
                  "a flipped last byte is refused");
            skr_pack_free(bad);
            free(copy);
        }
    }
    free(bytes);
    printf("round trip: %zu bytes, every field compared\n", size);
    skc_model_free(&m);
}

static void test_motion_only(void)
{
    skc_model m;
    make_model(&m);
    /* Drop mesh, material and texture: a pack of skeleton and clips. */
    skc_model stripped = m;
    stripped.mesh_count = 0;
    stripped.material_count = 0;
    stripped.texture_count = 0;
    capture cap;
    skc_logger log = make_logger(&cap);
    uint8_t *bytes = NULL;
    size_t size = 0;
    CHECK(skc_write_pack_memory(&stripped, &bytes, &size, &log) == 0, "motion-only write: %s",
          cap.last_message);
    skr_pack *p = NULL;
    if (bytes && skr_pack_load_memory(bytes, size, NULL, &p) == SKR_OK) {
        const uint32_t tags[] = {SKP_TAG_STRINGS, SKP_TAG_META, SKP_TAG_SKELETON, SKP_TAG_CLIPS};
        check_sections(p, tags, 4, "motion only");
        CHECK(p->mesh_count == 0 && p->clip_count == 2, "motion-only counts");
        skr_pack_free(p);
    } else {
        CHECK(0, "motion-only pack loads");
    }
    free(bytes);

    /* A bare skeleton still has META and SKEL. */
    stripped.clip_count = 0;
    stripped.meta_count = 0;
    bytes = NULL;
    CHECK(skc_write_pack_memory(&stripped, &bytes, &size, &log) == 0, "skeleton-only write");
    p = NULL;
    if (bytes && skr_pack_load_memory(bytes, size, NULL, &p) == SKR_OK) {
        const uint32_t tags[] = {SKP_TAG_STRINGS, SKP_TAG_META, SKP_TAG_SKELETON};
        check_sections(p, tags, 3, "skeleton only");
        skr_pack_free(p);
    } else {
        CHECK(0, "skeleton-only pack loads");
    }
    free(bytes);
    skc_model_free(&m);
    printf("motion-only and skeleton-only packs: sections checked\n");
}

/* A uv-less mesh writes a zero uv stream and no HAS_UVS flag. */
static void test_no_uvs(void)
{
    skc_model m;
    make_model(&m);
    free(m.meshes[0].uvs);
    m.meshes[0].uvs = NULL;
    capture cap;
    skc_logger log = make_logger(&cap);
    uint8_t *bytes = NULL;
    size_t size = 0;
    CHECK(skc_write_pack_memory(&m, &bytes, &size, &log) == 0, "no-uv write: %s", cap.last_message);
    skr_pack *p = NULL;
    if (bytes && skr_pack_load_memory(bytes, size, NULL, &p) == SKR_OK) {
        CHECK(p->meshes[0].flags == 0, "no HAS_UVS flag");
        int zero = p->meshes[0].uvs != NULL;
        for (uint32_t k = 0; zero && k < p->meshes[0].vertex_count * 2; ++k) {
            zero = p->meshes[0].uvs[k] == 0.0f;
        }
        CHECK(zero, "uv stream is zeros");
        skr_pack_free(p);
    } else {
        CHECK(0, "no-uv pack loads");
    }
    free(bytes);
    skc_model_free(&m);
}

/* ---- refusals --------------------------------------------------------------- */

typedef void (*mutator)(skc_model *m);

static void mut_no_joints(skc_model *m)
{
    m->joint_count = 0;
}
static void mut_parent_forward(skc_model *m)
{
    m->joints[1].parent = 2;
}
static void mut_parent_self(skc_model *m)
{
    m->joints[2].parent = 2;
}
static void mut_duplicate_joint(skc_model *m)
{
    free(m->joints[2].name);
    m->joints[2].name = skc_strdup("spine");
}
static void mut_bad_rotation(skc_model *m)
{
    m->joints[1].rotation[3] = 2.0f;
}
static void mut_nan_translation(skc_model *m)
{
    m->joints[0].translation[1] = NAN;
}
static void mut_inverse_bind_row(skc_model *m)
{
    m->joints[1].inverse_bind[7] = 0.5f;
}
static void mut_weight_sum(skc_model *m)
{
    m->meshes[0].weights[4] = 0.25f;
}
static void mut_negative_weight(skc_model *m)
{
    m->meshes[0].weights[8] = 1.5f;
    m->meshes[0].weights[9] = -0.5f;
}
static void mut_index_range(skc_model *m)
{
    m->meshes[0].indices[4] = 5;
}
static void mut_index_count(skc_model *m)
{
    m->meshes[0].index_count = 8;
}
static void mut_joint_range(skc_model *m)
{
    m->meshes[0].joints[5] = 3;
}
static void mut_nan_position(skc_model *m)
{
    m->meshes[0].positions[7] = INFINITY;
}
static void mut_no_skin(skc_model *m)
{
    free(m->meshes[0].weights);
    m->meshes[0].weights = NULL;
}
static void mut_mesh_material(skc_model *m)
{
    m->meshes[0].material = 1;
}
static void mut_material_texture(skc_model *m)
{
    m->materials[0].texture = 4;
}
static void mut_diffuse_range(skc_model *m)
{
    m->materials[0].diffuse[1] = 1.5f;
}
static void mut_texture_size(skc_model *m)
{
    m->textures[0].width = 9;
}
static void mut_texture_format(skc_model *m)
{
    m->textures[0].format = 0;
}
static void mut_texture_bytes(skc_model *m)
{
    m->textures[0].data[1] ^= 0xFF;
}
static void mut_clip_duplicate(skc_model *m)
{
    free(m->clips[1].name);
    m->clips[1].name = skc_strdup("walk");
}
static void mut_clip_duration(skc_model *m)
{
    m->clips[0].duration = 1.0f;
}
static void mut_clip_rate(skc_model *m)
{
    m->clips[0].sample_rate = 0.0f;
}
static void mut_clip_frames(skc_model *m)
{
    m->clips[1].frame_count = 0;
}
static void mut_clip_root(skc_model *m)
{
    m->clips[0].root_joint = 7;
}
static void mut_track_order(skc_model *m)
{
    skc_track t = m->clips[0].tracks[0];
    m->clips[0].tracks[0] = m->clips[0].tracks[1];
    m->clips[0].tracks[1] = t;
}
static void mut_track_repeat(skc_model *m)
{
    m->clips[1].tracks[1].kind = SKP_TRACK_TRANSLATION;
}
static void mut_track_joint(skc_model *m)
{
    m->clips[0].tracks[2].joint = 3;
}
static void mut_track_kind(skc_model *m)
{
    m->clips[0].tracks[2].kind = 4;
}
static void mut_track_quat(skc_model *m)
{
    m->clips[0].tracks[1].values[5 * 4 + 3] = 0.2f;
}
static void mut_track_nan(skc_model *m)
{
    m->clips[0].tracks[0].values[9 * 3] = NAN;
}
static void mut_bad_utf8(skc_model *m)
{
    free(m->meshes[0].name);
    m->meshes[0].name = skc_strdup("b\xC3(dy");
}

static void mut_too_many_joints(skc_model *m)
{
    size_t n = SKP_MAX_JOINTS + 1;
    skc_joint *j = calloc(n, sizeof(*j));
    for (size_t i = 0; i < n; ++i) {
        char name[32];
        snprintf(name, sizeof(name), "j%zu", i);
        set_joint(&j[i], name, (int32_t)i - 1, 0.0f, 0.1f, 0.0f);
        skr_mat4_identity(j[i].inverse_bind);
    }
    for (size_t i = 0; i < m->joint_count; ++i) {
        free(m->joints[i].name);
    }
    free(m->joints);
    m->joints = j;
    m->joint_count = n;
}

static void mut_too_many_meta(skc_model *m)
{
    while (m->meta_count <= SKP_MAX_META) {
        skc_model_add_meta(m, "option", "x");
    }
}

static void mut_too_many_frames(skc_model *m)
{
    skc_clip *c = &m->clips[1];
    c->frame_count = SKP_MAX_FRAMES + 1;
    c->duration = (float)(SKP_MAX_FRAMES) / c->sample_rate;
}

typedef struct refusal {
    const char *what;
    mutator fn;
    const char *needle; /* the message must name this */
    skc_msg id;         /* LIMIT_EXCEEDED above an SKP_MAX_* limit, else INVALID_MODEL */
} refusal;

static const refusal refusals[] = {
    {"no joints", mut_no_joints, "no joints", SKC_MSG_INVALID_MODEL},
    {"parent after child", mut_parent_forward, "joint 1 'spine'", SKC_MSG_INVALID_MODEL},
    {"parent is itself", mut_parent_self, "joint 2 'head'", SKC_MSG_INVALID_MODEL},
    {"duplicate joint name", mut_duplicate_joint, "joint 2 'spine'", SKC_MSG_INVALID_MODEL},
    {"non-unit bind rotation", mut_bad_rotation, "joint 1 'spine'", SKC_MSG_INVALID_MODEL},
    {"NaN bind translation", mut_nan_translation, "joint 0 'root'", SKC_MSG_INVALID_MODEL},
    {"inverse bind row 3", mut_inverse_bind_row, "joint 1 'spine'", SKC_MSG_INVALID_MODEL},
    {"weights do not sum to 1", mut_weight_sum, "mesh 0 'body': vertex 1", SKC_MSG_INVALID_MODEL},
    {"negative weight", mut_negative_weight, "mesh 0 'body': vertex 2", SKC_MSG_INVALID_MODEL},
    {"index out of range", mut_index_range, "mesh 0 'body': index 4", SKC_MSG_INVALID_MODEL},
    {"index count not a multiple of 3", mut_index_count, "mesh 0 'body'", SKC_MSG_INVALID_MODEL},
    {"joint index out of range", mut_joint_range, "mesh 0 'body': vertex 1", SKC_MSG_INVALID_MODEL},
    {"infinite position", mut_nan_position, "mesh 0 'body': vertex 2", SKC_MSG_INVALID_MODEL},
    {"no skin weights", mut_no_skin, "mesh 0 'body'", SKC_MSG_INVALID_MODEL},
    {"mesh material out of range", mut_mesh_material, "mesh 0 'body': material 1",
     SKC_MSG_INVALID_MODEL},
    {"material texture out of range", mut_material_texture, "material 0 'skin'",
     SKC_MSG_INVALID_MODEL},
    {"diffuse out of 0..1", mut_diffuse_range, "material 0 'skin'", SKC_MSG_INVALID_MODEL},
    {"texture size disagrees with image", mut_texture_size, "texture 0 'textures/skin.png'",
     SKC_MSG_INVALID_MODEL},
    {"texture format invalid", mut_texture_format, "texture 0", SKC_MSG_INVALID_MODEL},
    {"texture bytes not an image", mut_texture_bytes, "texture 0", SKC_MSG_INVALID_MODEL},
    {"duplicate clip name", mut_clip_duplicate, "clip 1 'walk'", SKC_MSG_INVALID_MODEL},
    {"duration disagrees with frames", mut_clip_duration, "clip 0 'walk'", SKC_MSG_INVALID_MODEL},
    {"zero sample rate", mut_clip_rate, "clip 0 'walk'", SKC_MSG_INVALID_MODEL},
    {"zero frames", mut_clip_frames, "clip 1 'idle'", SKC_MSG_INVALID_MODEL},
    {"root joint out of range", mut_clip_root, "clip 0 'walk': root joint", SKC_MSG_INVALID_MODEL},
    {"tracks unsorted", mut_track_order, "clip 0 'walk': track 1", SKC_MSG_INVALID_MODEL},
    {"two tracks for one (joint, kind)", mut_track_repeat, "clip 1 'idle': track 1",
     SKC_MSG_INVALID_MODEL},
    {"track joint out of range", mut_track_joint, "clip 0 'walk': track 2", SKC_MSG_INVALID_MODEL},
    {"track kind invalid", mut_track_kind, "clip 0 'walk': track 2", SKC_MSG_INVALID_MODEL},
    {"non-unit track rotation", mut_track_quat, "rotation 5", SKC_MSG_INVALID_MODEL},
    {"NaN track value", mut_track_nan, "value 9", SKC_MSG_INVALID_MODEL},
    {"string not UTF-8", mut_bad_utf8, "not valid UTF-8", SKC_MSG_INVALID_MODEL},
    {"too many joints", mut_too_many_joints, "4097 joints", SKC_MSG_LIMIT_EXCEEDED},
    {"too many meta entries", mut_too_many_meta, "257 meta", SKC_MSG_LIMIT_EXCEEDED},
    {"too many frames", mut_too_many_frames, "clip 1 'idle'", SKC_MSG_LIMIT_EXCEEDED},
};

static void test_refusals(void)
{
    for (size_t i = 0; i < sizeof(refusals) / sizeof(refusals[0]); ++i) {
        const refusal *r = &refusals[i];
        skc_model m;
        make_model(&m);
        size_t real_joints = m.joint_count;
        r->fn(&m);
        capture cap;
        skc_logger log = make_logger(&cap);
        uint8_t *bytes = (uint8_t *)&cap; /* must stay untouched */
        size_t size = 12345;
        int rc = skc_write_pack_memory(&m, &bytes, &size, &log);
        CHECK(rc == -1, "%s: refused", r->what);
        CHECK(bytes == (uint8_t *)&cap && size == 12345, "%s: no output", r->what);
        CHECK(cap.last_id == r->id, "%s: id %d, expected %d (%s)", r->what, (int)cap.last_id,
              (int)r->id, cap.last_message);
        CHECK(cap.last_level == SKC_LEVEL_ERROR && log.error_count >= 1, "%s: an error", r->what);
        CHECK(cap.all_same_id, "%s: every message has the same id", r->what);
        CHECK(strstr(cap.all, r->needle) != NULL, "%s: messages '%s' should name '%s'", r->what,
              cap.all, r->needle);
        if (rc == 0) {
            free(bytes);
        }
        if (m.joint_count == 0) {
            m.joint_count = real_joints; /* so free sees the names */
        }
        skc_model_free(&m);
        printf("refused: %-36s [%d] %s", r->what, (int)cap.last_id, cap.all);
    }
}

/* ---- files -------------------------------------------------------------------- */

static void test_files(void)
{
    char dir[] = "/tmp/skc-test-write-XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0, "mkdtemp: %s", strerror(errno));
        return;
    }
    char path[512];
    skc_model m;
    make_model(&m);
    capture cap;
    skc_logger log = make_logger(&cap);

    /* Success: the file holds exactly the in-memory bytes, nothing else left. */
    uint8_t *bytes = NULL;
    size_t size = 0;
    skc_write_pack_memory(&m, &bytes, &size, &log);
    snprintf(path, sizeof(path), "%s/ok.pack", dir);
    mode_t mask = umask(022);
    CHECK(skc_write_pack(&m, path, &log) == 0, "write to %s: %s", path, cap.last_message);
    umask(mask);
    size_t file_size = 0;
    char *file = spawn_slurp(path, &file_size);
    CHECK(file && bytes && file_size == size && memcmp(file, bytes, size) == 0,
          "file equals the memory bytes");
    free(file);
    struct stat st;
    CHECK(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644, "mode %o honours umask 022",
          (unsigned)(st.st_mode & 0777));
    CHECK(spawn_count_entries(dir, ".tmp-") == 0, "no temporary file left after success");

    /* Overwriting an existing pack works and replaces it. */
    spawn_write_file(path, "old", 3);
    CHECK(skc_write_pack(&m, path, &log) == 0, "overwrite");
    file = spawn_slurp(path, &file_size);
    CHECK(file && file_size == size, "overwritten with the new pack");
    free(file);

    /* A missing directory: an error naming the path, nothing created. */
    snprintf(path, sizeof(path), "%s/missing/out.pack", dir);
    cap.count = 0;
    CHECK(skc_write_pack(&m, path, &log) == -1, "missing directory refused");
    CHECK(cap.last_id == SKC_MSG_WRITE_FAILED, "missing dir id %d", (int)cap.last_id);
    CHECK(strcmp(cap.last_file, path) == 0, "message names the path: '%s'", cap.last_file);
    CHECK(strstr(cap.last_message, "No such file") != NULL, "reason given: %s", cap.last_message);
    snprintf(path, sizeof(path), "%s/missing", dir);
    CHECK(!spawn_exists(path), "directory not created");
    printf("missing directory: %s: %s\n", cap.last_file, cap.last_message);

    /* An invalid model over an existing file keeps the old file. */
    snprintf(path, sizeof(path), "%s/keep.pack", dir);
    spawn_write_file(path, "precious", 8);
    m.meshes[0].indices[0] = 99;
    CHECK(skc_write_pack(&m, path, &log) == -1, "invalid model refused");
    m.meshes[0].indices[0] = 0;
    file = spawn_slurp(path, &file_size);
    CHECK(file && file_size == 8 && memcmp(file, "precious", 8) == 0,
          "existing file untouched after a refused model");
    free(file);

    /* A write that fails half-way (the file size limit stands in for a full
     * disk): the existing file survives and the partial temp file is gone. */
    struct rlimit old_limit;
    if (getrlimit(RLIMIT_FSIZE, &old_limit) == 0) {
        struct rlimit small = old_limit;
        small.rlim_cur = 100;
        void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
        if (setrlimit(RLIMIT_FSIZE, &small) == 0) {
            int rc = skc_write_pack(&m, path, &log);
            setrlimit(RLIMIT_FSIZE, &old_limit);
            CHECK(rc == -1, "a write past the file size limit fails");
            CHECK(cap.last_id == SKC_MSG_WRITE_FAILED && strcmp(cap.last_file, path) == 0,
                  "short write names the path: %s", cap.last_message);
            file = spawn_slurp(path, &file_size);
            CHECK(file && file_size == 8 && memcmp(file, "precious", 8) == 0,
                  "existing file untouched after a failed write");
            free(file);
            CHECK(spawn_count_entries(dir, ".tmp-") == 0, "partial temp file removed");
            printf("short write: %s: %s\n", cap.last_file, cap.last_message);
        } else {
            printf("SKIP: cannot lower RLIMIT_FSIZE\n");
        }
        signal(SIGXFSZ, old_handler);
    }

    /* A failure after the temp file is written: the target is a directory,
     * so the rename fails; the temp file must be gone. */
    snprintf(path, sizeof(path), "%s/adir", dir);
    mkdir(path, 0755);
    CHECK(skc_write_pack(&m, path, &log) == -1, "rename onto a directory fails");
    CHECK(cap.last_id == SKC_MSG_WRITE_FAILED && strcmp(cap.last_file, path) == 0,
          "rename failure names the path: %s", cap.last_message);
    CHECK(spawn_count_entries(path, "") == 0, "directory left empty");
    printf("rename failure: %s: %s\n", cap.last_file, cap.last_message);

    /* A read-only directory (only meaningful when not root). */
    if (geteuid() != 0) {
        snprintf(path, sizeof(path), "%s/ro", dir);
        mkdir(path, 0555);
        snprintf(path, sizeof(path), "%s/ro/out.pack", dir);
        CHECK(skc_write_pack(&m, path, &log) == -1, "read-only directory refused");
        CHECK(strcmp(cap.last_file, path) == 0 &&
                  strstr(cap.last_message, "Permission denied") != NULL,
              "read-only message: %s", cap.last_message);
        snprintf(path, sizeof(path), "%s/ro", dir);
        CHECK(spawn_count_entries(path, "") == 0, "read-only dir left empty");
        chmod(path, 0755);
    } else {
        printf("SKIP: read-only directory check (running as root)\n");
    }

    CHECK(spawn_count_entries(dir, ".tmp-") == 0, "no temporary files at the end");
    free(bytes);
    skc_model_free(&m);
    spawn_remove_tree(dir);
}

static void test_model_helpers(void)
{
    skc_model m;
    make_model(&m);
    CHECK(skc_model_find_joint(&m, "head") == 2, "find head");
    CHECK(skc_model_find_joint(&m, "nope") == -1, "find missing");
    CHECK(skc_model_find_joint(&m, NULL) == -1, "find NULL");
    size_t before = m.meta_count;
    CHECK(skc_model_add_meta(&m, "k", "v") == 0 && m.meta_count == before + 1 &&
              strcmp(m.meta[before].value, "v") == 0,
          "add meta");
    skc_model_free(&m);
    CHECK(m.joint_count == 0 && m.joints == NULL, "free empties the model");
    skc_model_free(&m);
    skc_model_free(NULL);
    char *s = skc_strdup("abc");
    CHECK(s && strcmp(s, "abc") == 0, "strdup");
    free(s);
    CHECK(skc_strdup(NULL) == NULL, "strdup NULL");

    /* Logger: strict turns warnings into errors, counts both. */
    capture cap;
    skc_logger log = make_logger(&cap);
    skc_log(&log, SKC_LEVEL_WARNING, SKC_MSG_WEIGHTS_DROPPED, "f.x", "vertex %d", 7);
    CHECK(log.warning_count == 1 && log.error_count == 0 && cap.last_level == SKC_LEVEL_WARNING,
          "warning counted");
    CHECK(strcmp(cap.last_message, "vertex 7") == 0 && strcmp(cap.last_file, "f.x") == 0,
          "message formatted");
    log.strict = 1;
    skc_log(&log, SKC_LEVEL_WARNING, SKC_MSG_WEIGHTS_DROPPED, "f.x", "again");
    CHECK(log.error_count == 1 && cap.last_level == SKC_LEVEL_ERROR, "strict warning is an error");
    skc_log(NULL, SKC_LEVEL_ERROR, SKC_MSG_NONE, NULL, "ignored");
    skc_logger counting;
    memset(&counting, 0, sizeof(counting));
    skc_log(&counting, SKC_LEVEL_ERROR, SKC_MSG_NONE, NULL, "x");
    CHECK(counting.error_count == 1, "NULL fn still counts");
}

/* ---- section compression (skc_sections.c) ---------------------------------------- */

/* Fills a section with n bytes: kind 0 compresses well (a slow ramp with
 * repeats), 1 is noise (an image already compressed), 2 noise with a
 * compressible tail of 1/100 of it (gains less than the probe asks). */
static void section_fill(skc_section *s, uint32_t tag, size_t n, int kind, uint32_t seed)
{
    memset(s, 0, sizeof(*s));
    s->tag = tag;
    s->raw.data = malloc(n);
    s->raw.size = s->raw.cap = n;
    for (size_t i = 0; i < n; ++i) {
        seed = seed * 1664525u + 1013904223u;
        uint8_t noise = (uint8_t)(seed >> 24);
        uint8_t ramp = (uint8_t)((i / 97) ^ (i % 7));
        s->raw.data[i] = kind == 0 ? ramp : kind == 1 ? noise : (i < n - n / 100 ? noise : 0);
    }
}

static void sections_free(skc_section *s, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        free(s->raw.data);
        free(s->zstd);
        ++s;
    }
}

static void test_sections(void)
{
    enum { N = 7 };
    static const uint32_t tags[N] = {SKP_TAG_STRINGS,  SKP_TAG_META,     SKP_TAG_MESHES,
                                     SKP_TAG_TEXTURES, SKP_TAG_TEXTURES, SKP_TAG_CLIPS,
                                     SKP_TAG_CLIPS};
    static const size_t sizes[N] = {300, 40, 400000, 300000, 200000, 120000, 200000};
    static const int kinds[N] = {0, 1, 0, 1, 2, 0, 2};
    skc_section one[N], many[N];
    for (size_t i = 0; i < N; ++i) {
        section_fill(&one[i], tags[i], sizes[i], kinds[i], 7u + (uint32_t)i);
        section_fill(&many[i], tags[i], sizes[i], kinds[i], 7u + (uint32_t)i);
    }
    CHECK(skc_sections_compress(one, N, 1) == 0, "sections: compressed on one thread");
    CHECK(skc_sections_compress(many, N, 4) == 0, "sections: compressed on four threads");
    int same = 1;
    for (size_t i = 0; i < N; ++i) {
        same &= (one[i].zstd == NULL) == (many[i].zstd == NULL) &&
                one[i].zstd_size == many[i].zstd_size &&
                (!one[i].zstd || memcmp(one[i].zstd, many[i].zstd, one[i].zstd_size) == 0);
    }
    CHECK(same, "sections: the same bytes on one thread and on four");
    CHECK(one[0].zstd && one[2].zstd && one[5].zstd,
          "sections: compressible sections are compressed, small ones without the probe");
    CHECK(!one[1].zstd, "sections: 40 bytes of noise stay raw (zstd does not shrink them)");
    CHECK(!one[3].zstd, "sections: a large incompressible section is stored raw");
    CHECK(!one[4].zstd && one[4].raw.size == 200000,
          "sections: one that would gain 1 %% (under the probe's 1/%d) is stored raw",
          SKC_SECTIONS_MIN_GAIN);
    CHECK(one[6].zstd && one[6].zstd_size < one[6].raw.size,
          "sections: the probe decides for textures alone: a clip section gaining 1 %% is "
          "compressed");
    for (size_t i = 0; i < N; ++i) {
        if (one[i].zstd) {
            uint8_t *back = malloc(one[i].raw.size);
            size_t n = ZSTD_decompress(back, one[i].raw.size, one[i].zstd, one[i].zstd_size);
            CHECK(n == one[i].raw.size && memcmp(back, one[i].raw.data, n) == 0,
                  "sections: section %zu decompresses to its payload", i);
            free(back);
        }
    }
    /* A mesh section whose decoded size would break the reader's ratio to its
     * stored bytes stays raw. */
    skc_section mesh;
    section_fill(&mesh, SKP_TAG_MESHES, 100000, 0, 3u);
    mesh.decoded_size = SKP_MAX_DECODED_BYTES;
    CHECK(skc_sections_compress(&mesh, 1, 0) == 0 && !mesh.zstd,
          "sections: a mesh section over the decode ratio when compressed is stored raw");
    sections_free(&mesh, 1);
    sections_free(one, N);
    sections_free(many, N);
}

int main(void)
{
    test_model_helpers();
    test_round_trip();
    test_motion_only();
    test_no_uvs();
    test_refusals();
    test_files();
    test_sections();
    return tc_summary("test_write");
}
