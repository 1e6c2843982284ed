/*
 * test_texture_decode.c - the full decode of a model's textures
 * (tools/skelconv/skc_texture_decode.c): on one thread and on four the
 * same verdicts; in the background, a texture whose header reads but whose
 * pixels do not (a PNG cut short) is dropped with one warning naming the
 * first material that uses it, that material keeps its colour, and the
 * others' indices move down with the textures after it.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image_write.h>

#include "skc_model.h"
#include "skc_texture_decode.h"
#include "skelpack.h"
#include "test_check.h"

typedef struct sink {
    unsigned char *data;
    size_t size;
} sink;

static void png_sink(void *user, void *data, int size)
{
    sink *s = user;
    unsigned char *grown = realloc(s->data, s->size + (size_t)size);
    if (!grown) {
        return;
    }
    memcpy(grown + s->size, data, (size_t)size);
    s->data = grown;
    s->size += (size_t)size;
}

/* A w x h RGB PNG of noise (so zlib cannot shrink it to nothing). */
static void make_png(skc_texture *t, const char *name, int w, int h, unsigned seed)
{
    unsigned char *px = malloc((size_t)w * (size_t)h * 3);
    for (int i = 0; i < w * h * 3; ++i) {
        seed = seed * 1664525u + 1013904223u;
        px[i] = (unsigned char)(seed >> 24);
    }
    sink s = {NULL, 0};
    stbi_write_png_to_func(png_sink, &s, w, h, 3, px, w * 3);
    free(px);
    memset(t, 0, sizeof(*t));
    t->name = skc_strdup(name);
    t->data = s.data;
    t->size = s.size;
    t->format = SKP_IMAGE_PNG;
    t->width = (uint32_t)w;
    t->height = (uint32_t)h;
    t->channels = 3;
}

typedef struct capture {
    int warnings;
    char last[512];
} capture;

static void capture_fn(void *user, skc_level level, skc_msg id, const char *file,
                       const char *message)
{
    capture *c = user;
    if (level == SKC_LEVEL_WARNING && id == SKC_MSG_TEXTURE_UNDECODABLE) {
        ++c->warnings;
        snprintf(c->last, sizeof(c->last), "%s: %s", file ? file : "", message);
    }
}

int main(void)
{
    skc_model m;
    memset(&m, 0, sizeof(m));
    m.texture_count = 4;
    m.textures = calloc(4, sizeof(skc_texture));
    make_png(&m.textures[0], "a.png", 64, 32, 1u);
    make_png(&m.textures[1], "cut.png", 64, 64, 2u);
    make_png(&m.textures[2], "b.png", 16, 16, 3u);
    make_png(&m.textures[3], "c.png", 8, 8, 4u);
    m.textures[1].size /= 2; /* the header reads; the pixels end early */

    int ok1[4], ok4[4];
    const char *why1[4], *why4[4];
    skc_texture_decode_check(m.textures, 4, 1, ok1, why1);
    skc_texture_decode_check(m.textures, 4, 4, ok4, why4);
    CHECK(ok1[0] && !ok1[1] && ok1[2] && ok1[3], "one thread: only the cut PNG fails (%d %d %d %d)",
          ok1[0], ok1[1], ok1[2], ok1[3]);
    CHECK(memcmp(ok1, ok4, sizeof(ok1)) == 0 && why4[1] && strcmp(why1[1], why4[1]) == 0,
          "four threads: the same verdicts and reason ('%s')", why4[1] ? why4[1] : "");

    m.material_count = 4;
    m.materials = calloc(4, sizeof(skc_material));
    static const char *const names[4] = {"Skin", "Cloth", "Eyes", "Plain"};
    static const uint32_t uses[4] = {1, 0, 3, SKP_NONE};
    for (int i = 0; i < 4; ++i) {
        m.materials[i].name = skc_strdup(names[i]);
        m.materials[i].texture = uses[i];
        m.materials[i].diffuse[0] = 0.25f * (float)i;
    }
    capture cap = {0, ""};
    skc_logger log = {capture_fn, &cap, 0, 0, 0};
    skc_texture_check job;
    CHECK(skc_texture_check_start(&job, &m) == 0, "the check starts");
    skc_texture_check_finish(&job, &m, "model.x", &log);
    CHECK(cap.warnings == 1 && strstr(cap.last, "model.x: material 'Skin': texture 'cut.png'") &&
              strstr(cap.last, "cannot be decoded"),
          "one warning naming the file, the first material and the texture: %s", cap.last);
    CHECK(m.texture_count == 3 && strcmp(m.textures[0].name, "a.png") == 0 &&
              strcmp(m.textures[1].name, "b.png") == 0 && strcmp(m.textures[2].name, "c.png") == 0,
          "the cut texture is dropped, the others keep their order (%zu left)", m.texture_count);
    CHECK(m.materials[0].texture == SKP_NONE && m.materials[0].diffuse[0] == 0.0f &&
              m.materials[1].texture == 0 && m.materials[2].texture == 2 &&
              m.materials[3].texture == SKP_NONE,
          "materials: Skin keeps its colour, Cloth still a.png, Eyes follows c.png down to 2 "
          "(%u %u %u %u)",
          m.materials[0].texture, m.materials[1].texture, m.materials[2].texture,
          m.materials[3].texture);

    /* Started and abandoned (a bake that failed meanwhile): nothing changes. */
    CHECK(skc_texture_check_start(&job, &m) == 0, "a second check starts");
    skc_texture_check_abandon(&job);
    CHECK(m.texture_count == 3, "abandoned: the textures stay");

    /* No textures: nothing to start. */
    skc_model empty;
    memset(&empty, 0, sizeof(empty));
    CHECK(skc_texture_check_start(&job, &empty) == 0, "a model without textures");
    skc_texture_check_finish(&job, &empty, "empty.x", &log);
    CHECK(cap.warnings == 1, "and no warning for it");

    skc_model_free(&m);
    return tc_summary("test_texture_decode");
}
