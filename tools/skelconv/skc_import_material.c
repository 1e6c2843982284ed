/*
 * skc_import_material.c - the importer's materials: name, diffuse colour
 * and the first diffuse (else base colour) texture, embedded or found on
 * disk, checked by its header as it is read (the full decode of every
 * texture comes after, in skc_texture_decode.c; tools/skelconv/README.md,
 * "Materials and textures").
 */
/* realpath (XSI): POSIX.1-2008 with the X/Open extensions. */
#define _XOPEN_SOURCE 700

#include "skc_import_internal.h"

#include <assimp/material.h>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skc_file.h"
#include "skc_texture_file.h"
#include "skelpack.h"

static uint32_t image_format(const uint8_t *d, size_t n)
{
    static const uint8_t png[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    if (n >= 8 && memcmp(d, png, 8) == 0) {
        return SKP_IMAGE_PNG;
    }
    if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) {
        return SKP_IMAGE_JPEG;
    }
    return SKP_IMAGE_OTHER;
}

typedef struct png_buf {
    uint8_t *data;
    size_t size;
    int failed;
} png_buf;

static void png_write_cb(void *user, void *data, int size)
{
    png_buf *b = user;
    if (b->failed || size <= 0) {
        return;
    }
    uint8_t *grown = realloc(b->data, b->size + (size_t)size);
    if (!grown) {
        b->failed = 1;
        return;
    }
    memcpy(grown + b->size, data, (size_t)size);
    b->data = grown;
    b->size += (size_t)size;
}

/* Check the image's size and header and fill the texture's format and
 * dimensions. Returns 0 when it may be usable (skc_texture_check decodes it
 * in full once every material is read); otherwise logs a warning and
 * returns -1. */
static int texture_validate(skc_imp_ctx *c, skc_texture *t, const char *mat_name)
{
    if (t->size == 0 || t->size > SKP_MAX_TEXTURE_BYTES || t->size > (size_t)INT32_MAX) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_TOO_LARGE, c->path,
                "material '%s': texture '%s' is %zu bytes; a pack holds 1 to %u", mat_name, t->name,
                t->size, SKP_MAX_TEXTURE_BYTES);
        return -1;
    }
    int w = 0, h = 0, comp = 0;
    if (!stbi_info_from_memory(t->data, (int)t->size, &w, &h, &comp)) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_UNDECODABLE, c->path,
                "material '%s': texture '%s' (%s) cannot be decoded: %s", mat_name, t->name,
                t->resolved_path ? t->resolved_path : "embedded",
                stbi_failure_reason() ? stbi_failure_reason() : "unknown format");
        return -1;
    }
    if (w < 1 || h < 1 || w > (int)SKP_MAX_TEXTURE_SIZE || h > (int)SKP_MAX_TEXTURE_SIZE ||
        comp < 1 || comp > 4) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_TOO_LARGE, c->path,
                "material '%s': texture '%s' is %dx%d pixels of %d channels; a pack holds at most "
                "%u pixels a side and 1 to 4 channels",
                mat_name, t->name, w, h, comp, SKP_MAX_TEXTURE_SIZE);
        return -1;
    }
    t->width = (uint32_t)w;
    t->height = (uint32_t)h;
    t->channels = (uint32_t)comp;
    t->format = image_format(t->data, t->size);
    return 0;
}

static int embedded_index(const struct aiScene *s, const char *p)
{
    if (p[0] == '*') {
        char *end = NULL;
        long v = strtol(p + 1, &end, 10);
        if (end != p + 1 && *end == '\0' && v >= 0 && (unsigned long)v < s->mNumTextures) {
            return (int)v;
        }
        return -1;
    }
    /* FBX keeps embedded images under their file names. */
    for (unsigned i = 0; i < s->mNumTextures; ++i) {
        const char *f = s->mTextures[i]->mFilename.data;
        if (f[0] && (strcmp(f, p) == 0 ||
                     skc_texture_name_ieq(skc_texture_base_name(f), skc_texture_base_name(p)))) {
            return (int)i;
        }
    }
    return -1;
}

static int embedded_bytes(skc_imp_ctx *c, const struct aiTexture *t, uint8_t **out, size_t *size)
{
    if (t->mHeight == 0) {
        /* Compressed: mWidth bytes of a file in the format achFormatHint names. */
        if (t->mWidth == 0) {
            return -1;
        }
        *out = malloc(t->mWidth);
        if (!*out) {
            skc_imp_oom(c);
            return -1;
        }
        memcpy(*out, t->pcData, t->mWidth);
        *size = t->mWidth;
        return 0;
    }
    /* Raw aiTexel (BGRA) pixels: encode them as PNG so the pack holds a file. */
    if (t->mWidth > SKP_MAX_TEXTURE_SIZE || t->mHeight > SKP_MAX_TEXTURE_SIZE) {
        return -1;
    }
    size_t n = (size_t)t->mWidth * t->mHeight;
    uint8_t *rgba = malloc(n * 4);
    if (!rgba) {
        skc_imp_oom(c);
        return -1;
    }
    for (size_t i = 0; i < n; ++i) {
        rgba[i * 4 + 0] = t->pcData[i].r;
        rgba[i * 4 + 1] = t->pcData[i].g;
        rgba[i * 4 + 2] = t->pcData[i].b;
        rgba[i * 4 + 3] = t->pcData[i].a;
    }
    png_buf buf = {0};
    int ok = stbi_write_png_to_func(png_write_cb, &buf, (int)t->mWidth, (int)t->mHeight, 4, rgba,
                                    (int)t->mWidth * 4);
    free(rgba);
    if (!ok || buf.failed) {
        free(buf.data);
        return -1;
    }
    *out = buf.data;
    *size = buf.size;
    return 0;
}

/* The texture index for a material's diffuse path, adding the texture when
 * it is new; SKP_NONE (after a warning) when it cannot be used. */
static int resolve_texture(skc_imp_ctx *c, const char *written, const char *shown,
                           const char *mat_name, uint32_t *out);

/* The texture index for a material's diffuse path as the file writes it
 * (bytes, as file names on disk are), adding the texture when it is new;
 * SKP_NONE (after a warning) when it cannot be used. Its name in the pack
 * and in messages is that path as UTF-8. */
static int material_texture(skc_imp_ctx *c, const char *written, const char *mat_name,
                            uint32_t *out)
{
    char what[300];
    snprintf(what, sizeof(what), "material '%s': texture path", mat_name);
    char *shown = skc_imp_name(c, written, what);
    if (!shown) {
        skc_imp_oom(c);
        return -1;
    }
    const int rc = resolve_texture(c, written, shown, mat_name, out);
    free(shown);
    return rc;
}

static int resolve_texture(skc_imp_ctx *c, const char *written, const char *shown,
                           const char *mat_name, uint32_t *out)
{
    skc_model *model = c->model;
    *out = SKP_NONE;
    int emb = embedded_index(c->scene, written);
    char *found = NULL;
    char *real = NULL;
    if (emb < 0) {
        skc_texture_search search;
        if (skc_texture_find(c->dir, written, &search) != 0) {
            skc_imp_oom(c);
            return -1;
        }
        const char *norm = search.normalized;
        if (!search.found && search.windows_path) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_MISSING, c->path,
                    "material '%s': texture '%s' not found (a Windows path; looked for '%s' "
                    "in '%s', ignoring case); the material keeps its colour",
                    mat_name, shown, skc_texture_base_name(norm), c->dir);
        } else if (!search.found) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_MISSING, c->path,
                    "material '%s': texture '%s' not found (looked for '%s' relative to "
                    "'%s' and for '%s' in '%s', ignoring case); the material keeps its colour",
                    mat_name, shown, norm, c->dir, skc_texture_base_name(norm), c->dir);
        }
        /* For a depfile: the paths tried before the one found, which would
         * win if they appeared, and the one found. */
        for (size_t i = 0; i < search.tried_count; ++i) {
            const int is_found = search.found && strcmp(search.tried[i], search.found) == 0;
            if (is_found) {
                break;
            }
            skc_file_list_add(c->files, search.tried[i], 0);
        }
        skc_file_list_add(c->files, search.found, 1);
        found = search.found;
        search.found = NULL;
        skc_texture_search_free(&search);
        if (!found) {
            return 0;
        }
        real = realpath(found, NULL);
        if (!real) {
            real = skc_strdup(found);
        }
    }

    for (size_t i = 0; i < model->texture_count; ++i) {
        const skc_imp_tex_key *k = &c->tex_keys[i];
        if ((emb >= 0 && k->embedded == emb) ||
            (emb < 0 && k->real_path && real && strcmp(k->real_path, real) == 0)) {
            *out = (uint32_t)i;
            free(found);
            free(real);
            return 0;
        }
    }
    if (model->texture_count >= SKP_MAX_TEXTURES) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_TOO_LARGE, c->path,
                "material '%s': texture '%s' skipped: a pack holds at most %u textures", mat_name,
                shown, SKP_MAX_TEXTURES);
        free(found);
        free(real);
        return 0;
    }

    skc_texture t = {0};
    t.name = skc_strdup(shown);
    if (!t.name) {
        free(found);
        free(real);
        skc_imp_oom(c);
        return -1;
    }
    int got;
    if (emb >= 0) {
        got = embedded_bytes(c, c->scene->mTextures[emb], &t.data, &t.size);
    } else {
        char *bytes = NULL;
        const skc_read_status read = skc_file_read(found, SKP_MAX_TEXTURE_BYTES, &bytes, &t.size);
        t.data = (uint8_t *)bytes;
        got = read == SKC_READ_OK ? 0 : -1;
        t.resolved_path = found;
        found = NULL;
        if (read == SKC_READ_TOO_LARGE) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_TOO_LARGE, c->path,
                    "material '%s': texture '%s' (%s) is larger than %u bytes", mat_name, shown,
                    t.resolved_path, SKP_MAX_TEXTURE_BYTES);
        } else if (got != 0) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_MISSING, c->path,
                    "material '%s': texture '%s' found at '%s' but cannot be read: %s", mat_name,
                    shown, t.resolved_path, strerror(errno));
        }
    }
    if (got == 0 && emb >= 0 && !t.data) {
        got = -1;
    }
    if (got != 0 && emb >= 0) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_UNDECODABLE, c->path,
                "material '%s': embedded texture '%s' cannot be used", mat_name, shown);
    }
    if (got != 0 || texture_validate(c, &t, mat_name) != 0) {
        free(t.name);
        free(t.resolved_path);
        free(t.data);
        free(found);
        free(real);
        return 0;
    }
    free(found);

    skc_texture *grown = realloc(model->textures, (model->texture_count + 1) * sizeof(*grown));
    skc_imp_tex_key *keys =
        grown ? realloc(c->tex_keys, (model->texture_count + 1) * sizeof(*keys)) : NULL;
    if (grown) {
        model->textures = grown;
    }
    if (!keys) {
        free(t.name);
        free(t.resolved_path);
        free(t.data);
        free(real);
        skc_imp_oom(c);
        return -1;
    }
    c->tex_keys = keys;
    c->tex_keys[model->texture_count].real_path = real;
    c->tex_keys[model->texture_count].embedded = emb;
    model->textures[model->texture_count] = t;
    *out = (uint32_t)model->texture_count++;
    return 0;
}

static float clamp01(float v)
{
    return v < 0.0f ? 0.0f : v > 1.0f ? 1.0f : v;
}

int skc_imp_material_convert(skc_imp_ctx *c, unsigned index)
{
    const struct aiMaterial *am = c->scene->mMaterials[index];
    skc_model *model = c->model;
    skc_material *grown = realloc(model->materials, (model->material_count + 1) * sizeof(*grown));
    if (!grown) {
        skc_imp_oom(c);
        return -1;
    }
    model->materials = grown;
    skc_material *mat = &model->materials[model->material_count];
    memset(mat, 0, sizeof(*mat));
    mat->texture = SKP_NONE;

    struct aiString name;
    if (aiGetMaterialString(am, AI_MATKEY_NAME, &name) == aiReturn_SUCCESS && name.length) {
        mat->name = skc_imp_name(c, name.data, "material");
    } else {
        mat->name = skc_imp_printf("%s%u", "material", index);
    }
    if (!mat->name) {
        skc_imp_oom(c);
        return -1;
    }
    model->material_count++;

    struct aiColor4D col = {1.0f, 1.0f, 1.0f, 1.0f};
    if (aiGetMaterialColor(am, AI_MATKEY_COLOR_DIFFUSE, &col) != aiReturn_SUCCESS) {
        col.r = col.g = col.b = col.a = 1.0f;
    }
    float opacity = 1.0f;
    unsigned one = 1;
    if (aiGetMaterialFloatArray(am, AI_MATKEY_OPACITY, &opacity, &one) == aiReturn_SUCCESS) {
        col.a = opacity;
    }
    const float rgba[4] = {col.r, col.g, col.b, col.a};
    for (int i = 0; i < 4; ++i) {
        if (!isfinite(rgba[i])) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BAD_NUMBER, c->path,
                    "material '%s': diffuse colour component %d is not finite; using 1", mat->name,
                    i);
            mat->diffuse[i] = 1.0f;
        } else {
            mat->diffuse[i] = clamp01(rgba[i]);
        }
    }

    struct aiString tex;
    enum aiTextureType type = aiTextureType_DIFFUSE;
    if (aiGetMaterialTextureCount(am, type) == 0) {
        type = aiTextureType_BASE_COLOR;
    }
    if (aiGetMaterialTextureCount(am, type) > 0 &&
        aiGetMaterialTexture(am, type, 0, &tex, NULL, NULL, NULL, NULL, NULL, NULL) ==
            aiReturn_SUCCESS &&
        tex.length > 0) {
        if (material_texture(c, tex.data, mat->name, &mat->texture) != 0) {
            return -1;
        }
    }
    return 0;
}

void skc_imp_tex_keys_free(skc_imp_ctx *c)
{
    if (c->tex_keys) {
        for (size_t i = 0; i < c->model->texture_count; ++i) {
            free(c->tex_keys[i].real_path);
        }
    }
    free(c->tex_keys);
    c->tex_keys = NULL;
}
