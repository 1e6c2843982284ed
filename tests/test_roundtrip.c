/*
 * test_roundtrip.c - the whole converter pipeline against the runtime
 * reader: import -> process -> resample -> write -> load, then every field
 * of the loaded pack must equal the intermediate model it came from, and a
 * second bake from scratch must give the same bytes.
 *
 * Inputs: every model file in assets/sample/ (the project's own character)
 * and, when $SKELCONV_SEED_DIR is set and holds them, the seed characters.
 * Exit 77 only when no input at all was found.
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "skc_pipeline.h"
#include "skelpack.h"
#include "skr.h"
#include "test_check.h"
#include "test_mesh_match.h"

static void print_log(void *user, skc_level level, skc_msg id, const char *file,
                      const char *message)
{
    (void)user;
    if (level == SKC_LEVEL_ERROR) {
        printf("  error [%d] %s: %s\n", (int)id, file ? file : "", message);
    }
}

/* The pipeline the CLI runs, without the CLI. */
static int bake(const char *path, skc_model *model, uint8_t **bytes, size_t *size)
{
    skc_logger log;
    memset(&log, 0, sizeof(log));
    log.fn = print_log;
    memset(model, 0, sizeof(*model));
    skc_import_desc id;
    memset(&id, 0, sizeof(id));
    skc_process_desc pd;
    memset(&pd, 0, sizeof(pd));
    skc_resample_desc rd;
    memset(&rd, 0, sizeof(rd));
    if (skc_import_file(path, &id, model, &log) != 0 || skc_process(model, &pd, path, &log) != 0 ||
        skc_resample(model, &rd, path, &log) != 0 ||
        skc_model_add_meta(model, "source", path) != 0 ||
        skc_write_pack_memory(model, bytes, size, &log) != 0) {
        return -1;
    }
    return 0;
}

static int same(const void *a, const void *b, size_t n)
{
    return n == 0 || memcmp(a, b, n) == 0;
}

static void compare(const char *name, const skc_model *m, const skr_pack *p)
{
    CHECK(p->joint_count == m->joint_count, "%s: joints %u vs %zu", name, p->joint_count,
          m->joint_count);
    for (uint32_t i = 0; i < p->joint_count && i < m->joint_count; ++i) {
        const skr_joint *a = &p->joints[i];
        const skc_joint *b = &m->joints[i];
        CHECK(strcmp(a->name, b->name) == 0, "%s: joint %u name", name, i);
        CHECK(a->parent == b->parent, "%s: joint %u parent", name, i);
        CHECK(same(a->translation, b->translation, 12) && same(a->rotation, b->rotation, 16) &&
                  same(a->scale, b->scale, 12),
              "%s: joint %u '%s' bind TRS", name, i, b->name);
        /* Rows 0-2 as written; row 3 is pinned to 0 0 0 1 by the format. */
        int ib_ok = 1;
        for (int c = 0; c < 4; ++c) {
            ib_ok &= same(a->inverse_bind + c * 4, b->inverse_bind + c * 4, 12);
        }
        ib_ok &= a->inverse_bind[3] == 0.0f && a->inverse_bind[7] == 0.0f &&
                 a->inverse_bind[11] == 0.0f && a->inverse_bind[15] == 1.0f;
        CHECK(ib_ok, "%s: joint %u '%s' inverse bind", name, i, b->name);
    }
    CHECK(p->mesh_count == m->mesh_count, "%s: meshes", name);
    for (uint32_t i = 0; i < p->mesh_count && i < m->mesh_count; ++i) {
        const skr_mesh *a = &p->meshes[i];
        const skc_mesh *b = &m->meshes[i];
        CHECK(strcmp(a->name, b->name ? b->name : "") == 0, "%s: mesh %u name", name, i);
        CHECK(a->material == b->material && a->vertex_count <= b->vertex_count &&
                  a->index_count == b->index_count,
              "%s: mesh %u header", name, i);
        CHECK(!(a->flags & SKP_MESH_HAS_UVS) == !b->uvs, "%s: mesh %u uv flag", name, i);
        /* Quantised, merged and reordered (formats/pack.md, MESH). */
        const tmm_source src = {b->vertex_count, b->index_count, b->positions, b->normals,
                                b->uvs,          b->joints,      b->weights,   b->indices};
        const char *why = tmm_check(&src, a);
        CHECK(why == NULL, "%s: mesh %u holds the model's mesh: %s", name, i, why ? why : "");
    }
    CHECK(p->material_count == m->material_count, "%s: materials", name);
    for (uint32_t i = 0; i < p->material_count && i < m->material_count; ++i) {
        const skr_material *a = &p->materials[i];
        const skc_material *b = &m->materials[i];
        CHECK(strcmp(a->name, b->name ? b->name : "") == 0 && a->texture == b->texture &&
                  same(a->diffuse, b->diffuse, 16),
              "%s: material %u", name, i);
    }
    CHECK(p->texture_count == m->texture_count, "%s: textures", name);
    for (uint32_t i = 0; i < p->texture_count && i < m->texture_count; ++i) {
        const skr_texture *a = &p->textures[i];
        const skc_texture *b = &m->textures[i];
        CHECK(strcmp(a->name, b->name ? b->name : "") == 0 && a->format == b->format &&
                  a->width == b->width && a->height == b->height && a->channels == b->channels,
              "%s: texture %u header", name, i);
        CHECK(a->size == b->size && same(a->data, b->data, b->size), "%s: texture %u bytes", name,
              i);
    }
    CHECK(p->clip_count == m->clip_count, "%s: clips", name);
    for (uint32_t i = 0; i < p->clip_count && i < m->clip_count; ++i) {
        const skr_clip *a = &p->clips[i];
        const skc_clip *b = &m->clips[i];
        CHECK(strcmp(a->name, b->name) == 0 && a->duration == b->duration &&
                  a->sample_rate == b->sample_rate && a->frame_count == b->frame_count &&
                  a->flags == b->flags && a->root_joint == b->root_joint &&
                  a->track_count == b->track_count,
              "%s: clip %u '%s' header", name, i, b->name);
        for (uint32_t t = 0; t < a->track_count && t < b->track_count; ++t) {
            const skr_track *x = &a->tracks[t];
            const skc_track *y = &b->tracks[t];
            size_t width = y->kind == SKP_TRACK_ROTATION ? 4 : 3;
            size_t count = y->encoding == SKP_TRACK_UNIFORM ? b->frame_count : 1;
            CHECK(x->joint == y->joint && x->kind == y->kind && x->encoding == y->encoding &&
                      tc_track_samples_are(p, a, t, y->values, width, count),
                  "%s: clip %u track %u samples", name, i, t);
        }
    }
    CHECK(p->meta_count == m->meta_count + m->mesh_count, "%s: meta (+ mesh.N.source_cache)", name);
    for (uint32_t i = 0; i < p->meta_count && i < m->meta_count; ++i) {
        CHECK(strcmp(p->meta[i].key, m->meta[i].key) == 0 &&
                  strcmp(p->meta[i].value, m->meta[i].value) == 0,
              "%s: meta %u", name, i);
    }
}

static void round_trip(const char *path)
{
    skc_model model;
    uint8_t *bytes = NULL;
    size_t size = 0;
    int before = tc_failures;
    if (bake(path, &model, &bytes, &size) != 0) {
        CHECK(0, "%s: bake failed", path);
        skc_model_free(&model);
        return;
    }
    skr_pack *pack = NULL;
    skr_result res = skr_pack_load_memory(bytes, size, NULL, &pack);
    CHECK(res == SKR_OK, "%s: load: %s", path, skr_result_str(res));
    if (res == SKR_OK) {
        compare(path, &model, pack);
        skr_pack_free(pack);
    }

    skc_model again;
    uint8_t *bytes2 = NULL;
    size_t size2 = 0;
    if (bake(path, &again, &bytes2, &size2) == 0) {
        CHECK(size2 == size && same(bytes2, bytes, size), "%s: re-bake is byte-identical", path);
    } else {
        CHECK(0, "%s: second bake failed", path);
    }
    printf("%s %s: %zu joints, %zu meshes, %zu textures, %zu clips, %zu bytes; fields "
           "equal, re-bake identical\n",
           tc_failures == before ? "ok  " : "FAIL", path, model.joint_count, model.mesh_count,
           model.texture_count, model.clip_count, size);
    free(bytes);
    free(bytes2);
    skc_model_free(&model);
    skc_model_free(&again);
}

static int is_model_file(const char *name)
{
    static const char *const ext[] = {".x", ".fbx", ".bvh", ".dae", ".gltf", ".glb", ".obj"};
    const char *dot = strrchr(name, '.');
    if (!dot) {
        return 0;
    }
    for (size_t i = 0; i < sizeof(ext) / sizeof(ext[0]); ++i) {
        if (strcmp(dot, ext[i]) == 0) {
            return 1;
        }
    }
    return 0;
}

static int name_cmp(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Every model file in dir, in name order; returns how many were tried. */
static int round_trip_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) {
        return 0;
    }
    char *names[64];
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL && n < 64) {
        if (is_model_file(e->d_name)) {
            names[n++] = strdup(e->d_name);
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof(names[0]), name_cmp);
    for (int i = 0; i < n; ++i) {
        char path[8192];
        if (snprintf(path, sizeof(path), "%s/%s", dir, names[i]) < (int)sizeof(path)) {
            round_trip(path);
        }
        free(names[i]);
    }
    return n;
}

int main(void)
{
    int tried = 0;
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    char path[4096];
    snprintf(path, sizeof(path), "%s/assets/sample", src ? src : ".");
    int n = round_trip_dir(path);
    if (n == 0) {
        printf("SKIP: no model files in %s\n", path);
    }
    tried += n;

    static const char *const seeds[] = {"armypilot/ArmyPilot.x", "dwarf/dwarf.x",
                                        "dwarf/avatar_walk.bvh", "mannequin/mannequin.fbx",
                                        "mannequin/run.fbx"};
    const char *seed_dir = getenv("SKELCONV_SEED_DIR");
    for (size_t i = 0; i < sizeof(seeds) / sizeof(seeds[0]); ++i) {
        struct stat st;
        snprintf(path, sizeof(path), "%s/%s", seed_dir ? seed_dir : "", seeds[i]);
        if (!seed_dir || stat(path, &st) != 0) {
            printf("SKIP: seed asset %s not present\n", seeds[i]);
            continue;
        }
        round_trip(path);
        ++tried;
    }
    if (tried == 0) {
        printf("SKIP: no inputs at all\n");
        return 77;
    }
    printf("%d inputs\n", tried);
    return tc_summary("test_roundtrip");
}
