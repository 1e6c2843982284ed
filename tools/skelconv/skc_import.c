/*
 * skc_import.c - source file -> skc_model, through assimp's C API.
 *
 * This is the only file of the project that includes assimp headers: every
 * assimp type is translated here into the converter's own model, so the
 * later stages and their tests never see assimp (../../shared/STYLE.md
 * section 8). tools/skelconv/README.md documents the rules below for users.
 *
 * Outline:
 *   1. check the path, import with a fixed set of post-processing steps;
 *   2. flatten the node tree in pre-order (parents before children), give
 *      duplicate names a suffix, compute global bind transforms;
 *   3. mark the nodes the character needs (skinning bones, animated nodes,
 *      nodes that carry a mesh, and their ancestors); they become joints;
 *   4. meshes into model space with raw influences, materials, textures;
 *   5. animations with key times in seconds.
 */
/* realpath (XSI), opendir: POSIX.1-2008 with the X/Open extensions. */
#define _XOPEN_SOURCE 700

#include "skc_pipeline.h"
#include "skc_verify.h"

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "skelpack.h"
#include "skr_math.h"

/* The name assimp's SkeletonMeshBuilder gives the material of the stick
 * figure it invents for files that have a skeleton but no geometry (BVH). */
#define SKC_SKELETON_MATERIAL "SkeletonMaterial"

typedef struct imp_node {
    const struct aiNode *ai;
    int32_t parent;   /* index into the node table, -1 for the root */
    char *name;       /* unique: later duplicates get ".1", ".2", ... */
    float global[16]; /* bind pose, model space */
    int keep;
    int32_t joint; /* index into model->joints, or -1 */
} imp_node;

typedef struct imp_tex_key {
    char *real_path; /* canonical path of a file, or NULL */
    int embedded;    /* index into scene->mTextures, or -1 */
} imp_tex_key;

typedef struct imp_ctx {
    const char *path;
    char *dir; /* the model's directory, no trailing slash */
    skc_logger *log;
    const struct aiScene *scene;
    double ticks_per_second; /* from the desc, 0 if not given */
    imp_node *nodes;
    size_t node_count;
    size_t node_cap;
    int *skip_mesh;         /* per scene mesh: 1 if not converted */
    uint32_t *material_map; /* scene material -> model material, or SKP_NONE */
    imp_tex_key *tex_keys;  /* parallel to model->textures */
    skc_model *model;
} imp_ctx;

/* ---- small helpers ------------------------------------------------------ */

static void oom(imp_ctx *c)
{
    skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, c->path, "out of memory");
}

/* aiMatrix4x4 is row-major (a1 a2 a3 a4 is the first row); ours is
 * column-major, m[col * 4 + row]. */
static void mat_from_ai(float m[16], const struct aiMatrix4x4 *a)
{
    const float rows[4][4] = {
        {a->a1, a->a2, a->a3, a->a4},
        {a->b1, a->b2, a->b3, a->b4},
        {a->c1, a->c2, a->c3, a->c4},
        {a->d1, a->d2, a->d3, a->d4},
    };
    for (int col = 0; col < 4; ++col) {
        for (int row = 0; row < 4; ++row) {
            m[col * 4 + row] = rows[row][col];
        }
    }
}

static int mat_finite(const float m[16])
{
    for (int i = 0; i < 16; ++i) {
        if (!isfinite(m[i])) {
            return 0;
        }
    }
    return 1;
}

static int mat_is_identity(const float m[16])
{
    for (int i = 0; i < 16; ++i) {
        if (m[i] != ((i % 5) == 0 ? 1.0f : 0.0f)) {
            return 0;
        }
    }
    return 1;
}

static char *str_printf(const char *fmt, const char *a, unsigned n)
{
    int len = snprintf(NULL, 0, fmt, a, n);
    if (len < 0) {
        return NULL;
    }
    char *s = malloc((size_t)len + 1);
    if (s) {
        snprintf(s, (size_t)len + 1, fmt, a, n);
    }
    return s;
}

static char *path_join(const char *dir, const char *name)
{
    size_t a = strlen(dir), b = strlen(name);
    char *s = malloc(a + b + 2);
    if (!s) {
        return NULL;
    }
    memcpy(s, dir, a);
    s[a] = '/';
    memcpy(s + a + 1, name, b + 1);
    return s;
}

static int is_regular_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static int str_ieq(const char *a, const char *b)
{
    for (; *a && *b; ++a, ++b) {
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) {
            return 0;
        }
    }
    return *a == *b;
}

/* The entry of dir whose name equals name ignoring case, joined to dir.
 * An exact match wins; among case-insensitive ones the smallest name in
 * strcmp order wins, so the result does not depend on readdir's order. */
static char *find_entry_ci(const char *dir, const char *name, int want_dir)
{
    char *exact = path_join(dir, name);
    struct stat st;
    if (exact && stat(exact, &st) == 0 && (want_dir ? S_ISDIR(st.st_mode) : S_ISREG(st.st_mode))) {
        return exact;
    }
    free(exact);
    DIR *d = opendir(dir);
    if (!d) {
        return NULL;
    }
    char *best = NULL;
    const struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!str_ieq(e->d_name, name) || (best && strcmp(e->d_name, best) >= 0)) {
            continue;
        }
        char *full = path_join(dir, e->d_name);
        if (full && stat(full, &st) == 0 &&
            (want_dir ? S_ISDIR(st.st_mode) : S_ISREG(st.st_mode))) {
            free(best);
            best = skc_strdup(e->d_name);
        }
        free(full);
    }
    closedir(d);
    if (!best) {
        return NULL;
    }
    char *full = path_join(dir, best);
    free(best);
    return full;
}

/* Walk rel (already '/'-separated) from dir one component at a time,
 * matching each ignoring case. */
static char *resolve_relative_ci(const char *dir, const char *rel)
{
    char *copy = skc_strdup(rel);
    char *cur = skc_strdup(dir);
    if (!copy || !cur) {
        free(copy);
        free(cur);
        return NULL;
    }
    char *save = copy;
    for (;;) {
        char *slash = strchr(save, '/');
        if (slash) {
            *slash = '\0';
        }
        char *next = NULL;
        if (save[0] == '\0' || strcmp(save, ".") == 0) {
            next = skc_strdup(cur);
        } else if (strcmp(save, "..") == 0) {
            next = path_join(cur, "..");
        } else {
            next = find_entry_ci(cur, save, slash != NULL);
        }
        free(cur);
        cur = next;
        if (!cur || !slash) {
            break;
        }
        save = slash + 1;
    }
    free(copy);
    if (cur && !is_regular_file(cur)) {
        free(cur);
        cur = NULL;
    }
    return cur;
}

static const char *base_name(const char *p)
{
    const char *slash = strrchr(p, '/');
    return slash ? slash + 1 : p;
}

static int read_file(const char *path, uint8_t **out, size_t *size, size_t limit, int *too_large)
{
    *too_large = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        return -1;
    }
    if (fseek(f, 0, SEEK_END) != 0) {
        fclose(f);
        return -1;
    }
    long len = ftell(f);
    if (len < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f);
        return -1;
    }
    if ((unsigned long)len > limit) {
        fclose(f);
        *too_large = 1;
        return -1;
    }
    uint8_t *data = malloc(len > 0 ? (size_t)len : 1);
    if (!data) {
        fclose(f);
        return -1;
    }
    if (len > 0 && fread(data, 1, (size_t)len, f) != (size_t)len) {
        free(data);
        fclose(f);
        return -1;
    }
    fclose(f);
    *out = data;
    *size = (size_t)len;
    return 0;
}

/* ---- node table --------------------------------------------------------- */

static int add_nodes(imp_ctx *c, const struct aiNode *n, int32_t parent)
{
    if (c->node_count == c->node_cap) {
        size_t cap = c->node_cap ? c->node_cap * 2 : 64;
        imp_node *grown = realloc(c->nodes, cap * sizeof(*grown));
        if (!grown) {
            oom(c);
            return -1;
        }
        c->nodes = grown;
        c->node_cap = cap;
    }
    int32_t self = (int32_t)c->node_count++;
    imp_node *node = &c->nodes[self];
    memset(node, 0, sizeof(*node));
    node->ai = n;
    node->parent = parent;
    node->joint = -1;
    float local[16];
    mat_from_ai(local, &n->mTransformation);
    if (!mat_finite(local)) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                "node '%s': transformation has a NaN or infinite value", n->mName.data);
        return -1;
    }
    if (parent >= 0) {
        skr_mat4_mul(node->global, c->nodes[parent].global, local);
    } else {
        memcpy(node->global, local, sizeof(local));
    }
    for (unsigned i = 0; i < n->mNumChildren; ++i) {
        if (add_nodes(c, n->mChildren[i], self) != 0) {
            return -1;
        }
    }
    return 0;
}

static int name_taken(const imp_ctx *c, size_t upto, const char *name)
{
    for (size_t i = 0; i < upto; ++i) {
        if (strcmp(c->nodes[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The first node in pre-order named name renames nothing; each later one
 * becomes "name.N" with the smallest N >= 1 that is free. Pre-order is also
 * the order of aiNode::FindNode, which is how assimp itself (and the players
 * built on it) bind bones and channels to nodes by name, so a bone or a
 * channel naming a duplicate binds to the first one here too. */
static int name_nodes(imp_ctx *c)
{
    for (size_t i = 0; i < c->node_count; ++i) {
        const char *orig = c->nodes[i].ai->mName.data;
        char *name = NULL;
        if (orig[0] == '\0') {
            for (unsigned k = (unsigned)i;; ++k) {
                free(name);
                name = str_printf("%s%u", "node", k);
                if (!name || !name_taken(c, i, name)) {
                    break;
                }
            }
        } else if (name_taken(c, i, orig)) {
            for (unsigned k = 1;; ++k) {
                free(name);
                name = str_printf("%s.%u", orig, k);
                if (!name || !name_taken(c, i, name)) {
                    break;
                }
            }
            if (name) {
                skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_NODE, c->path,
                        "node '%s' appears more than once; this one is renamed '%s' "
                        "(bones and channels naming '%s' bind to the first one)",
                        orig, name, orig);
            }
        } else {
            name = skc_strdup(orig);
        }
        if (!name) {
            oom(c);
            return -1;
        }
        c->nodes[i].name = name;
    }
    return 0;
}

static int32_t find_node(const imp_ctx *c, const char *ai_name)
{
    for (size_t i = 0; i < c->node_count; ++i) {
        if (strcmp(c->nodes[i].ai->mName.data, ai_name) == 0) {
            return (int32_t)i;
        }
    }
    return -1;
}

/* ---- which meshes --------------------------------------------------------- */

static int mesh_triangle_count(const struct aiMesh *m)
{
    int n = 0;
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
        n += m->mFaces[f].mNumIndices == 3;
    }
    return n;
}

/* assimp's SkeletonMeshBuilder adds a stick figure to scenes with a node
 * tree but no geometry (BVH, and some others). It is the scene's only mesh,
 * unnamed, hung on the root node, uses a material named "SkeletonMaterial",
 * has no texture coordinates or colours, and binds every vertex to exactly
 * one bone with weight 1. All of that together identifies it. (The
 * importer option AI_CONFIG_IMPORT_NO_SKELETON_MESHES would avoid it, but
 * then assimp's own validation rejects BVH files, which have no mesh.) */
static int is_skeleton_mesh(const struct aiScene *s, unsigned index)
{
    const struct aiMesh *m = s->mMeshes[index];
    if (s->mNumMeshes != 1 || m->mName.length != 0 || m->mTextureCoords[0] || m->mColors[0] ||
        m->mMaterialIndex >= s->mNumMaterials) {
        return 0;
    }
    const struct aiNode *root = s->mRootNode;
    if (root->mNumMeshes != 1 || root->mMeshes[0] != index) {
        return 0;
    }
    struct aiString name;
    if (aiGetMaterialString(s->mMaterials[m->mMaterialIndex], AI_MATKEY_NAME, &name) !=
            aiReturn_SUCCESS ||
        strcmp(name.data, SKC_SKELETON_MATERIAL) != 0) {
        return 0;
    }
    unsigned weights = 0;
    for (unsigned b = 0; b < m->mNumBones; ++b) {
        const struct aiBone *bone = m->mBones[b];
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
            if (bone->mWeights[w].mWeight != 1.0f) {
                return 0;
            }
        }
        weights += bone->mNumWeights;
    }
    return weights == m->mNumVertices;
}

/* ---- skeleton --------------------------------------------------------------- */

static void mark_with_ancestors(imp_ctx *c, int32_t i)
{
    for (; i >= 0 && !c->nodes[i].keep; i = c->nodes[i].parent) {
        c->nodes[i].keep = 1;
    }
}

static int build_skeleton(imp_ctx *c)
{
    const struct aiScene *s = c->scene;
    for (size_t i = 0; i < c->node_count; ++i) {
        const struct aiNode *n = c->nodes[i].ai;
        for (unsigned k = 0; k < n->mNumMeshes; ++k) {
            unsigned mi = n->mMeshes[k];
            if (mi >= s->mNumMeshes || c->skip_mesh[mi]) {
                continue;
            }
            mark_with_ancestors(c, (int32_t)i);
            const struct aiMesh *m = s->mMeshes[mi];
            for (unsigned b = 0; b < m->mNumBones; ++b) {
                int32_t bn = find_node(c, m->mBones[b]->mName.data);
                if (bn >= 0) {
                    mark_with_ancestors(c, bn);
                }
            }
        }
    }
    for (unsigned a = 0; a < s->mNumAnimations; ++a) {
        const struct aiAnimation *anim = s->mAnimations[a];
        for (unsigned ch = 0; ch < anim->mNumChannels; ++ch) {
            int32_t n = find_node(c, anim->mChannels[ch]->mNodeName.data);
            if (n >= 0) {
                mark_with_ancestors(c, n);
            }
        }
    }

    size_t count = 0;
    for (size_t i = 0; i < c->node_count; ++i) {
        count += c->nodes[i].keep != 0;
    }
    if (count > SKP_MAX_JOINTS) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_JOINTS, c->path,
                "the skeleton has %zu joints; a pack holds at most %u", count, SKP_MAX_JOINTS);
        return -1;
    }
    skc_model *model = c->model;
    if (count == 0) {
        return 0;
    }
    model->joints = calloc(count, sizeof(*model->joints));
    if (!model->joints) {
        oom(c);
        return -1;
    }
    for (size_t i = 0; i < c->node_count; ++i) {
        imp_node *n = &c->nodes[i];
        if (!n->keep) {
            continue;
        }
        n->joint = (int32_t)model->joint_count;
        skc_joint *j = &model->joints[model->joint_count++];
        j->name = skc_strdup(n->name);
        if (!j->name) {
            oom(c);
            return -1;
        }
        /* Every ancestor of a kept node is kept, so the parent is a joint. */
        j->parent = n->parent >= 0 ? c->nodes[n->parent].joint : -1;
        float local[16];
        mat_from_ai(local, &n->ai->mTransformation);
        skr_mat4_to_trs(local, j->translation, j->rotation, j->scale);
        if (!skr_mat4_invert(j->inverse_bind, n->global)) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BAD_NUMBER, c->path,
                    "node '%s': bind transform is singular; its inverse bind is identity", n->name);
        }
        j->has_inverse_bind = 0;
    }
    return 0;
}

/* ---- materials and textures -------------------------------------------------- */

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

/* Check that bytes decode (header and a full decode) and fill the texture.
 * Returns 0 when usable; otherwise logs a warning and returns -1. */
static int texture_validate(imp_ctx *c, skc_texture *t, const char *mat_name)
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
    if (w < 1 || h < 1 || w > (int)SKP_MAX_TEXTURE_SIZE || h > (int)SKP_MAX_TEXTURE_SIZE) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_TOO_LARGE, c->path,
                "material '%s': texture '%s' is %dx%d pixels; a pack holds at most %u", mat_name,
                t->name, w, h, SKP_MAX_TEXTURE_SIZE);
        return -1;
    }
    int dw = 0, dh = 0, dc = 0;
    unsigned char *pixels = stbi_load_from_memory(t->data, (int)t->size, &dw, &dh, &dc, 0);
    if (!pixels) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_UNDECODABLE, c->path,
                "material '%s': texture '%s' (%s) cannot be decoded: %s", mat_name, t->name,
                t->resolved_path ? t->resolved_path : "embedded",
                stbi_failure_reason() ? stbi_failure_reason() : "corrupt data");
        return -1;
    }
    stbi_image_free(pixels);
    t->width = (uint32_t)dw;
    t->height = (uint32_t)dh;
    t->channels = (uint32_t)(comp >= 1 && comp <= 4 ? comp : dc);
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
        if (f[0] && (strcmp(f, p) == 0 || str_ieq(base_name(f), base_name(p)))) {
            return (int)i;
        }
    }
    return -1;
}

static int embedded_bytes(imp_ctx *c, const struct aiTexture *t, uint8_t **out, size_t *size)
{
    if (t->mHeight == 0) {
        /* Compressed: mWidth bytes of a file in the format achFormatHint names. */
        if (t->mWidth == 0) {
            return -1;
        }
        *out = malloc(t->mWidth);
        if (!*out) {
            oom(c);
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
        oom(c);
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
static int resolve_texture(imp_ctx *c, const char *written, const char *mat_name, uint32_t *out)
{
    skc_model *model = c->model;
    *out = SKP_NONE;
    char *norm = skc_strdup(written);
    if (!norm) {
        oom(c);
        return -1;
    }
    for (char *p = norm; *p; ++p) {
        if (*p == '\\') {
            *p = '/';
        }
    }

    int emb = embedded_index(c->scene, written);
    char *found = NULL;
    char *real = NULL;
    if (emb < 0) {
        /* Windows absolute paths ("C:/Users/...") and UNC paths cannot be
         * followed here; only their base name is tried. */
        int windows_abs = (isalpha((unsigned char)norm[0]) && norm[1] == ':') ||
                          (norm[0] == '/' && norm[1] == '/');
        if (!windows_abs) {
            if (norm[0] == '/') {
                if (is_regular_file(norm)) {
                    found = skc_strdup(norm);
                }
            } else {
                found = resolve_relative_ci(c->dir, norm);
            }
        }
        if (!found) {
            found = find_entry_ci(c->dir, base_name(norm), 0);
        }
        if (!found && windows_abs) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_MISSING, c->path,
                    "material '%s': texture '%s' not found (a Windows path; looked for '%s' "
                    "in '%s', ignoring case); the material keeps its colour",
                    mat_name, written, base_name(norm), c->dir);
        } else if (!found) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_MISSING, c->path,
                    "material '%s': texture '%s' not found (looked for '%s' relative to "
                    "'%s' and for '%s' in '%s', ignoring case); the material keeps its colour",
                    mat_name, written, norm, c->dir, base_name(norm), c->dir);
        }
        if (!found) {
            free(norm);
            return 0;
        }
        real = realpath(found, NULL);
        if (!real) {
            real = skc_strdup(found);
        }
    }
    free(norm);

    for (size_t i = 0; i < model->texture_count; ++i) {
        const imp_tex_key *k = &c->tex_keys[i];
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
                written, SKP_MAX_TEXTURES);
        free(found);
        free(real);
        return 0;
    }

    skc_texture t = {0};
    int too_large = 0;
    t.name = skc_strdup(written);
    if (!t.name) {
        free(found);
        free(real);
        oom(c);
        return -1;
    }
    int got;
    if (emb >= 0) {
        got = embedded_bytes(c, c->scene->mTextures[emb], &t.data, &t.size);
    } else {
        got = read_file(found, &t.data, &t.size, SKP_MAX_TEXTURE_BYTES, &too_large);
        t.resolved_path = found;
        found = NULL;
        if (got != 0 && too_large) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_TOO_LARGE, c->path,
                    "material '%s': texture '%s' (%s) is larger than %u bytes", mat_name, written,
                    t.resolved_path, SKP_MAX_TEXTURE_BYTES);
        } else if (got != 0) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_MISSING, c->path,
                    "material '%s': texture '%s' found at '%s' but cannot be read: %s", mat_name,
                    written, t.resolved_path, strerror(errno));
        }
    }
    if (got == 0 && emb >= 0 && !t.data) {
        got = -1;
    }
    if (got != 0 && emb >= 0) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_TEXTURE_UNDECODABLE, c->path,
                "material '%s': embedded texture '%s' cannot be used", mat_name, written);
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
    imp_tex_key *keys =
        grown ? realloc(c->tex_keys, (model->texture_count + 1) * sizeof(*keys)) : NULL;
    if (grown) {
        model->textures = grown;
    }
    if (!keys) {
        free(t.name);
        free(t.resolved_path);
        free(t.data);
        free(real);
        oom(c);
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

static int convert_material(imp_ctx *c, unsigned index)
{
    const struct aiMaterial *am = c->scene->mMaterials[index];
    skc_model *model = c->model;
    skc_material *grown = realloc(model->materials, (model->material_count + 1) * sizeof(*grown));
    if (!grown) {
        oom(c);
        return -1;
    }
    model->materials = grown;
    skc_material *mat = &model->materials[model->material_count];
    memset(mat, 0, sizeof(*mat));
    mat->texture = SKP_NONE;

    struct aiString name;
    if (aiGetMaterialString(am, AI_MATKEY_NAME, &name) == aiReturn_SUCCESS && name.length) {
        mat->name = skc_strdup(name.data);
    } else {
        mat->name = str_printf("%s%u", "material", index);
    }
    if (!mat->name) {
        oom(c);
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
        if (resolve_texture(c, tex.data, mat->name, &mat->texture) != 0) {
            return -1;
        }
    }
    return 0;
}

/* ---- meshes --------------------------------------------------------------------- */

static int mat_close(const float a[16], const float b[16], float tolerance)
{
    for (int i = 0; i < 16; ++i) {
        if (fabsf(a[i] - b[i]) > tolerance) {
            return 0;
        }
    }
    return 1;
}

/* The transform from the mesh's vertex space to model space.
 *
 * assimp documents aiBone::mOffsetMatrix as mesh space -> bone space, which
 * makes the mesh node's global transform the mesh-to-model transform. FBX
 * files follow that (mannequin.fbx: node * offset = mesh node). DirectX .x
 * files do not: D3DX skinning ignores the frame that holds a skinned mesh,
 * and exporters write offsets that map model space to bone space
 * (ArmyPilot.x hangs its meshes on 'Pelvis', yet bone global * offset is the
 * identity). The bones say which is meant: when every weighted bone's
 * global bind transform times its offset gives the same matrix M, the
 * skeleton's rest pose is the bind pose and M is where the mesh sits; only
 * when they disagree (a rest pose that is not the bind pose) the node's
 * global transform is used. */
static void mesh_to_model(imp_ctx *c, const struct aiMesh *am, const imp_node *node,
                          const char *mesh_name, float out[16])
{
    memcpy(out, node->global, sizeof(float) * 16);
    float first[16];
    int have = 0;
    float extent = 1.0f;
    for (size_t i = 0; i < c->node_count; ++i) {
        for (int k = 12; k < 15; ++k) {
            extent = fmaxf(extent, fabsf(c->nodes[i].global[k]));
        }
    }
    for (unsigned b = 0; b < am->mNumBones; ++b) {
        const struct aiBone *bone = am->mBones[b];
        int32_t bn = find_node(c, bone->mName.data);
        if (bn < 0 || bone->mNumWeights == 0) {
            continue;
        }
        float offset[16], m[16];
        mat_from_ai(offset, &bone->mOffsetMatrix);
        skr_mat4_mul(m, c->nodes[bn].global, offset);
        if (!mat_finite(m)) {
            return;
        }
        if (!have) {
            memcpy(first, m, sizeof(m));
            have = 1;
            continue;
        }
        if (!mat_close(m, first, 1e-3f * extent)) {
            return;
        }
    }
    if (!have || mat_close(first, node->global, 1e-4f * extent)) {
        return;
    }
    memcpy(out, first, sizeof(first));
    float identity[16];
    skr_mat4_identity(identity);
    skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_MESH_PLACED_BY_BONES, c->path,
            "mesh '%s': its bones' offset matrices place it %s, not under node '%s'; "
            "the bones' placement is used",
            mesh_name, mat_close(first, identity, 1e-5f) ? "in model space" : "elsewhere",
            node->name);
}

static int convert_mesh(imp_ctx *c, const imp_node *node, unsigned index)
{
    const struct aiMesh *am = c->scene->mMeshes[index];
    skc_model *model = c->model;
    const unsigned nv = am->mNumVertices;
    const int tris = mesh_triangle_count(am);
    const char *mesh_name = am->mName.length ? am->mName.data : node->name;

    if (nv > SKP_MAX_VERTICES) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_VERTICES, c->path,
                "mesh '%s': %u vertices; a pack mesh holds at most %u", mesh_name, nv,
                SKP_MAX_VERTICES);
        return -1;
    }
    if ((size_t)tris * 3 > SKP_MAX_INDICES) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_VERTICES, c->path,
                "mesh '%s': %d triangles; a pack mesh holds at most %u indices", mesh_name, tris,
                SKP_MAX_INDICES);
        return -1;
    }
    if (tris == 0 || nv == 0) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_MESH_EMPTY, c->path,
                "mesh '%s' (on node '%s') has no triangles; dropped", mesh_name, node->name);
        return 0;
    }

    skc_mesh *grown = realloc(model->meshes, (model->mesh_count + 1) * sizeof(*grown));
    if (!grown) {
        oom(c);
        return -1;
    }
    model->meshes = grown;
    skc_mesh *m = &model->meshes[model->mesh_count++];
    memset(m, 0, sizeof(*m));
    m->node_joint = node->joint;
    m->material = am->mMaterialIndex < c->scene->mNumMaterials ? c->material_map[am->mMaterialIndex]
                                                               : SKP_NONE;
    m->vertex_count = nv;
    m->index_count = (uint32_t)tris * 3;
    m->name = skc_strdup(mesh_name);
    m->positions = malloc((size_t)nv * 3 * sizeof(float));
    m->normals = malloc((size_t)nv * 3 * sizeof(float));
    m->indices = malloc((size_t)m->index_count * sizeof(uint32_t));
    /* uvs is non-NULL exactly when the source has coordinates. */
    const struct aiVector3D *const tc = am->mTextureCoords[0];
    float *const uvs = tc ? malloc((size_t)nv * 2 * sizeof(float)) : NULL;
    m->uvs = uvs;
    if (!m->name || !m->positions || !m->normals || !m->indices || (tc && !uvs)) {
        oom(c);
        return -1;
    }

    /* Positions go to model space, normals with the inverse transpose. */
    float g[16];
    mesh_to_model(c, am, node, mesh_name, g);
    const int identity = mat_is_identity(g);
    float inv[16];
    skr_mat4_invert(inv, g);
    for (unsigned v = 0; v < nv; ++v) {
        const float p[3] = {am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z};
        float n[3] = {0.0f, 0.0f, 0.0f};
        if (am->mNormals) {
            n[0] = am->mNormals[v].x;
            n[1] = am->mNormals[v].y;
            n[2] = am->mNormals[v].z;
        }
        if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "mesh '%s': vertex %u position is NaN or infinite", mesh_name, v);
            return -1;
        }
        float *op = &m->positions[v * 3];
        float *on = &m->normals[v * 3];
        if (identity) {
            memcpy(op, p, sizeof(p));
            memcpy(on, n, sizeof(n));
        } else {
            skr_mat4_transform_point(op, g, p);
            for (int i = 0; i < 3; ++i) {
                on[i] = inv[i * 4 + 0] * n[0] + inv[i * 4 + 1] * n[1] + inv[i * 4 + 2] * n[2];
            }
        }
        float len = sqrtf(on[0] * on[0] + on[1] * on[1] + on[2] * on[2]);
        if (len > 0.0f && isfinite(len)) {
            on[0] /= len;
            on[1] /= len;
            on[2] /= len;
        }
        if (uvs) {
            uvs[v * 2 + 0] = tc[v].x;
            uvs[v * 2 + 1] = tc[v].y;
            if (!isfinite(uvs[v * 2]) || !isfinite(uvs[v * 2 + 1])) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': vertex %u texture coordinate is NaN or infinite", mesh_name, v);
                return -1;
            }
        }
    }

    /* A mirroring transform turns the winding around; undo that so front
     * faces stay front faces. */
    const float det = g[0] * (g[5] * g[10] - g[9] * g[6]) - g[4] * (g[1] * g[10] - g[9] * g[2]) +
                      g[8] * (g[1] * g[6] - g[5] * g[2]);
    uint32_t k = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const struct aiFace *face = &am->mFaces[f];
        if (face->mNumIndices != 3) {
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            if (face->mIndices[i] >= nv) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': face %u index %u out of range", mesh_name, f,
                        face->mIndices[i]);
                return -1;
            }
        }
        m->indices[k + 0] = face->mIndices[0];
        m->indices[k + 1] = det < 0.0f ? face->mIndices[2] : face->mIndices[1];
        m->indices[k + 2] = det < 0.0f ? face->mIndices[1] : face->mIndices[2];
        k += 3;
    }

    /* Raw influences, as the file gives them; skc_process picks 4. */
    size_t total = 0;
    for (unsigned b = 0; b < am->mNumBones; ++b) {
        total += am->mBones[b]->mNumWeights;
    }
    if (total > 0) {
        m->influences = malloc(total * sizeof(*m->influences));
        if (!m->influences) {
            oom(c);
            return -1;
        }
    }
    for (unsigned b = 0; b < am->mNumBones; ++b) {
        const struct aiBone *bone = am->mBones[b];
        int32_t bn = find_node(c, bone->mName.data);
        if (bn < 0 || c->nodes[bn].joint < 0) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BONE_WITHOUT_NODE, c->path,
                    "mesh '%s': bone '%s' names no node; its %u weights are ignored", mesh_name,
                    bone->mName.data, bone->mNumWeights);
            continue;
        }
        skc_joint *j = &model->joints[c->nodes[bn].joint];
        if (!j->has_inverse_bind) {
            /* mOffsetMatrix maps the mesh's own space to bone space; the
             * vertices are now in model space, so go back to mesh space
             * first. The first mesh that names a bone gives its matrix. */
            float offset[16];
            mat_from_ai(offset, &bone->mOffsetMatrix);
            if (!mat_finite(offset)) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': bone '%s' offset matrix has a NaN or infinite value", mesh_name,
                        bone->mName.data);
                return -1;
            }
            if (identity) {
                memcpy(j->inverse_bind, offset, sizeof(offset));
            } else {
                skr_mat4_mul(j->inverse_bind, offset, inv);
            }
            j->has_inverse_bind = 1;
        }
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
            const struct aiVertexWeight *vw = &bone->mWeights[w];
            if (vw->mVertexId >= nv) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': bone '%s' weight %u names vertex %u of %u", mesh_name,
                        bone->mName.data, w, vw->mVertexId, nv);
                return -1;
            }
            if (!isfinite(vw->mWeight)) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': bone '%s' weight %u is NaN or infinite", mesh_name,
                        bone->mName.data, w);
                return -1;
            }
            skc_influence *inf = &m->influences[m->influence_count++];
            inf->vertex = vw->mVertexId;
            inf->joint = (uint32_t)c->nodes[bn].joint;
            inf->weight = vw->mWeight;
        }
    }
    return 0;
}

/* ---- animations ------------------------------------------------------------------ */

static int key_cmp3(const void *a, const void *b)
{
    const skc_key3 *x = a, *y = b;
    return x->time < y->time ? -1 : x->time > y->time ? 1 : 0;
}

static int key_cmp4(const void *a, const void *b)
{
    const skc_key4 *x = a, *y = b;
    return x->time < y->time ? -1 : x->time > y->time ? 1 : 0;
}

/* Keys whose times are not ascending are sorted stably (an insertion sort,
 * since qsort is not stable and files are nearly sorted); keys at an equal
 * time keep the first. Returns the new count. */
static size_t keys_fix3(imp_ctx *c, skc_key3 *k, size_t n, const char *anim, const char *node,
                        const char *kind)
{
    int unsorted = 0;
    for (size_t i = 1; i < n; ++i) {
        if (k[i].time < k[i - 1].time) {
            unsorted = 1;
            skc_key3 t = k[i];
            size_t j = i;
            while (j > 0 && key_cmp3(&k[j - 1], &t) > 0) {
                k[j] = k[j - 1];
                --j;
            }
            k[j] = t;
        }
    }
    size_t out = n ? 1 : 0;
    for (size_t i = 1; i < n; ++i) {
        if (k[i].time > k[out - 1].time) {
            k[out++] = k[i];
        }
    }
    if (unsorted || out != n) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_KEYS_UNSORTED, c->path,
                "animation '%s', node '%s': %s keys %s%zu duplicate times dropped", anim, node,
                kind, unsorted ? "were out of order (sorted); " : "", n - out);
    }
    return out;
}

static size_t keys_fix4(imp_ctx *c, skc_key4 *k, size_t n, const char *anim, const char *node)
{
    int unsorted = 0;
    for (size_t i = 1; i < n; ++i) {
        if (k[i].time < k[i - 1].time) {
            unsorted = 1;
            skc_key4 t = k[i];
            size_t j = i;
            while (j > 0 && key_cmp4(&k[j - 1], &t) > 0) {
                k[j] = k[j - 1];
                --j;
            }
            k[j] = t;
        }
    }
    size_t out = n ? 1 : 0;
    for (size_t i = 1; i < n; ++i) {
        if (k[i].time > k[out - 1].time) {
            k[out++] = k[i];
        }
    }
    if (unsorted || out != n) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_KEYS_UNSORTED, c->path,
                "animation '%s', node '%s': rotation keys %s%zu duplicate times dropped", anim,
                node, unsorted ? "were out of order (sorted); " : "", n - out);
    }
    return out;
}

static int vec_keys(imp_ctx *c, const struct aiVectorKey *src, unsigned n, double tps,
                    skc_key3 **out, size_t *count, const char *anim, const char *node,
                    const char *kind)
{
    *out = NULL;
    *count = 0;
    if (n == 0) {
        return 0;
    }
    skc_key3 *k = malloc((size_t)n * sizeof(*k));
    if (!k) {
        oom(c);
        return -1;
    }
    for (unsigned i = 0; i < n; ++i) {
        k[i].time = src[i].mTime / tps;
        k[i].value[0] = src[i].mValue.x;
        k[i].value[1] = src[i].mValue.y;
        k[i].value[2] = src[i].mValue.z;
        if (!isfinite(k[i].time) || !isfinite(k[i].value[0]) || !isfinite(k[i].value[1]) ||
            !isfinite(k[i].value[2])) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "animation '%s', node '%s': %s key %u has a NaN or infinite value", anim, node,
                    kind, i);
            free(k);
            return -1;
        }
    }
    *count = keys_fix3(c, k, n, anim, node, kind);
    *out = k;
    return 0;
}

static int quat_keys(imp_ctx *c, const struct aiQuatKey *src, unsigned n, double tps,
                     skc_key4 **out, size_t *count, const char *anim, const char *node)
{
    *out = NULL;
    *count = 0;
    if (n == 0) {
        return 0;
    }
    skc_key4 *k = malloc((size_t)n * sizeof(*k));
    size_t degenerate = 0;
    if (!k) {
        oom(c);
        return -1;
    }
    for (unsigned i = 0; i < n; ++i) {
        /* aiQuaternion is w x y z; ours is x y z w. */
        const float q[4] = {src[i].mValue.x, src[i].mValue.y, src[i].mValue.z, src[i].mValue.w};
        k[i].time = src[i].mTime / tps;
        if (!isfinite(k[i].time) || !isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2]) ||
            !isfinite(q[3])) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "animation '%s', node '%s': rotation key %u has a NaN or infinite value", anim,
                    node, i);
            free(k);
            return -1;
        }
        if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] < 1e-12f) {
            ++degenerate;
        }
        skr_quat_normalize(k[i].value, q);
    }
    if (degenerate) {
        /* skr_quat_normalize turns them into the identity; say so, since it
         * is a guess about what the exporter meant. */
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BAD_NUMBER, c->path,
                "animation '%s', node '%s': %zu rotation key%s of zero length, taken as "
                "no rotation",
                anim, node, degenerate, degenerate == 1 ? " is" : "s are");
    }
    *count = keys_fix4(c, k, n, anim, node);
    *out = k;
    return 0;
}

static int anim_name_taken(const skc_model *model, size_t upto, const char *name)
{
    for (size_t i = 0; i < upto; ++i) {
        if (strcmp(model->anims[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

static int convert_anim(imp_ctx *c, unsigned index)
{
    const struct aiAnimation *aa = c->scene->mAnimations[index];
    skc_model *model = c->model;
    skc_anim *a = &model->anims[model->anim_count];
    memset(a, 0, sizeof(*a));

    /* Unique names: an empty one becomes "anim<index>", a repeated one
     * "name.N" with the smallest free N. */
    const char *orig = aa->mName.data;
    char *name = NULL;
    if (orig[0] == '\0') {
        for (unsigned k = index;; ++k) {
            free(name);
            name = str_printf("%s%u", "anim", k);
            if (!name || !anim_name_taken(model, model->anim_count, name)) {
                break;
            }
        }
    } else if (anim_name_taken(model, model->anim_count, orig)) {
        for (unsigned k = 1;; ++k) {
            free(name);
            name = str_printf("%s.%u", orig, k);
            if (!name || !anim_name_taken(model, model->anim_count, name)) {
                break;
            }
        }
        if (name) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_CLIP, c->path,
                    "animation %u is named '%s' like an earlier one; renamed '%s'", index, orig,
                    name);
        }
    } else {
        name = skc_strdup(orig);
    }
    if (!name) {
        oom(c);
        return -1;
    }
    a->name = name;
    model->anim_count++;

    double file_tps = aa->mTicksPerSecond;
    if (!isfinite(file_tps) || file_tps < 0.0) {
        file_tps = 0.0;
    }
    a->source_ticks_per_second = file_tps;
    double tps = c->ticks_per_second > 0.0 ? c->ticks_per_second : file_tps;
    if (tps <= 0.0) {
        tps = SKC_DEFAULT_TICKS_PER_SECOND;
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_NO_TICKS_PER_SECOND, c->path,
                "animation '%s' does not say how many ticks make a second; using %g "
                "(its %g ticks last %.3f s); pass --ticks-per-second N if it plays too "
                "fast or too slow",
                a->name, tps, aa->mDuration, aa->mDuration / tps);
    }
    /* BVH stores a rounded frame time (0.066667 s), so assimp reports
     * 14.9999 ticks per second; within 0.01% of a whole number the whole
     * number is meant, and clip lengths then come out whole frames. */
    const double whole = floor(tps + 0.5);
    if (whole >= 1.0 && fabs(tps - whole) <= 1e-4 * whole) {
        tps = whole;
    }
    a->ticks_per_second = tps;

    a->channels = calloc(aa->mNumChannels ? aa->mNumChannels : 1, sizeof(*a->channels));
    if (!a->channels) {
        oom(c);
        return -1;
    }
    double last = 0.0;
    for (unsigned ci = 0; ci < aa->mNumChannels; ++ci) {
        const struct aiNodeAnim *na = aa->mChannels[ci];
        int32_t n = find_node(c, na->mNodeName.data);
        if (n < 0) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_CHANNEL_WITHOUT_NODE, c->path,
                    "animation '%s': channel %u animates node '%s', which does not exist; "
                    "ignored",
                    a->name, ci, na->mNodeName.data);
            continue;
        }
        const uint32_t joint = (uint32_t)c->nodes[n].joint;
        int dup = 0;
        for (size_t k = 0; k < a->channel_count; ++k) {
            dup |= a->channels[k].joint == joint;
        }
        if (dup) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_CHANNEL, c->path,
                    "animation '%s': node '%s' is animated by more than one channel; "
                    "channel %u ignored",
                    a->name, na->mNodeName.data, ci);
            continue;
        }
        skc_channel *ch = &a->channels[a->channel_count++];
        ch->joint = joint;
        const char *nn = c->nodes[n].name;
        if (vec_keys(c, na->mPositionKeys, na->mNumPositionKeys, tps, &ch->translation,
                     &ch->translation_count, a->name, nn, "translation") != 0 ||
            quat_keys(c, na->mRotationKeys, na->mNumRotationKeys, tps, &ch->rotation,
                      &ch->rotation_count, a->name, nn) != 0 ||
            vec_keys(c, na->mScalingKeys, na->mNumScalingKeys, tps, &ch->scale, &ch->scale_count,
                     a->name, nn, "scale") != 0) {
            return -1;
        }
        if (ch->translation_count && ch->translation[ch->translation_count - 1].time > last) {
            last = ch->translation[ch->translation_count - 1].time;
        }
        if (ch->rotation_count && ch->rotation[ch->rotation_count - 1].time > last) {
            last = ch->rotation[ch->rotation_count - 1].time;
        }
        if (ch->scale_count && ch->scale[ch->scale_count - 1].time > last) {
            last = ch->scale[ch->scale_count - 1].time;
        }
    }
    /* Channels in joint order, as the resampler writes tracks. */
    for (size_t i = 1; i < a->channel_count; ++i) {
        skc_channel t = a->channels[i];
        size_t j = i;
        while (j > 0 && a->channels[j - 1].joint > t.joint) {
            a->channels[j] = a->channels[j - 1];
            --j;
        }
        a->channels[j] = t;
    }
    /* The file's duration, unless keys run past it. FBX key times come
     * through a float conversion and overshoot by a few millionths of a
     * tick (run.fbx: 22.0000005 for a 22-tick clip), which must not add a
     * frame. */
    double duration = aa->mDuration / tps;
    if (!isfinite(duration) || duration < 0.0) {
        duration = 0.0;
    }
    if (last > duration + 1e-4 / tps) {
        duration = last;
    }
    a->duration = duration > 0.0 ? duration : 0.0;
    return 0;
}

/* ---- entry point ------------------------------------------------------------------ */

static void ctx_free(imp_ctx *c)
{
    for (size_t i = 0; i < c->node_count; ++i) {
        free(c->nodes[i].name);
    }
    free(c->nodes);
    free(c->skip_mesh);
    free(c->material_map);
    if (c->tex_keys) {
        for (size_t i = 0; i < c->model->texture_count; ++i) {
            free(c->tex_keys[i].real_path);
        }
    }
    free(c->tex_keys);
    free(c->dir);
    if (c->scene) {
        aiReleaseImport(c->scene);
    }
}

static int check_path(const char *path, skc_logger *log)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        skc_log(log, SKC_LEVEL_ERROR,
                errno == ENOENT || errno == ENOTDIR ? SKC_MSG_FILE_NOT_FOUND
                                                    : SKC_MSG_FILE_UNREADABLE,
                path, "cannot open: %s", strerror(errno));
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_IS_DIRECTORY, path,
                "is a directory, not a model file");
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNREADABLE, path, "cannot open: %s",
                strerror(errno));
        return -1;
    }
    fclose(f);
    if (st.st_size == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, path,
                "cannot import: the file is empty");
        return -1;
    }
    return 0;
}

static int import_scene(imp_ctx *c)
{
    const struct aiScene *s = c->scene;
    if (add_nodes(c, s->mRootNode, -1) != 0 || name_nodes(c) != 0) {
        return -1;
    }
    c->skip_mesh = calloc(s->mNumMeshes ? s->mNumMeshes : 1, sizeof(int));
    c->material_map = malloc((s->mNumMaterials ? s->mNumMaterials : 1) * sizeof(uint32_t));
    if (!c->skip_mesh || !c->material_map) {
        oom(c);
        return -1;
    }
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
        const struct aiMesh *m = s->mMeshes[i];
        if (is_skeleton_mesh(s, i)) {
            c->skip_mesh[i] = 1;
            skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_SKELETON_MESH_DROPPED, c->path,
                    "the file has a skeleton but no mesh; assimp's stand-in stick figure "
                    "is left out");
        } else if (mesh_triangle_count(m) == 0) {
            c->skip_mesh[i] = 1;
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_MESH_EMPTY, c->path,
                    "mesh '%s' has no triangles; dropped", m->mName.data);
        }
    }
    if (build_skeleton(c) != 0) {
        return -1;
    }

    /* Materials in scene order, only those a converted mesh uses (so a
     * material nothing uses, like dwarf.x's Material2, does not send us
     * looking for its texture). */
    for (unsigned i = 0; i < s->mNumMaterials; ++i) {
        c->material_map[i] = SKP_NONE;
    }
    for (unsigned i = 0; i < s->mNumMaterials; ++i) {
        int used = 0;
        for (unsigned k = 0; k < s->mNumMeshes && !used; ++k) {
            used = !c->skip_mesh[k] && s->mMeshes[k]->mMaterialIndex == i;
        }
        if (!used) {
            continue;
        }
        c->material_map[i] = (uint32_t)c->model->material_count;
        if (convert_material(c, i) != 0) {
            return -1;
        }
    }

    /* One skc_mesh per (node, mesh) reference, in node pre-order. */
    for (size_t i = 0; i < c->node_count; ++i) {
        const struct aiNode *n = c->nodes[i].ai;
        for (unsigned k = 0; k < n->mNumMeshes; ++k) {
            unsigned mi = n->mMeshes[k];
            if (mi < s->mNumMeshes && !c->skip_mesh[mi] && convert_mesh(c, &c->nodes[i], mi) != 0) {
                return -1;
            }
        }
    }

    if (s->mNumAnimations > 0) {
        c->model->anims = calloc(s->mNumAnimations, sizeof(*c->model->anims));
        if (!c->model->anims) {
            oom(c);
            return -1;
        }
        for (unsigned i = 0; i < s->mNumAnimations; ++i) {
            if (convert_anim(c, i) != 0) {
                return -1;
            }
        }
    }

    if (c->model->mesh_count == 0 && c->model->anim_count == 0) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "nothing to convert: no mesh with triangles and no animation");
        return -1;
    }
    return 0;
}

int skc_import_file(const char *path, const skc_import_desc *desc, skc_model *out, skc_logger *log)
{
    skc_import_desc d = {0};
    if (desc) {
        d = *desc;
    }
    if (!path || !out) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, path ? path : "(null)",
                "skc_import_file: path and out are required");
        return -1;
    }
    if (!isfinite(d.ticks_per_second) || d.ticks_per_second < 0.0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_RATE, path,
                "ticks per second must be a positive number, not %g", d.ticks_per_second);
        return -1;
    }
    if (check_path(path, log) != 0) {
        return -1;
    }

    skc_model model = {0};
    imp_ctx c = {0};
    c.path = path;
    c.log = log;
    c.model = &model;
    c.ticks_per_second = d.ticks_per_second;
    /* Textures are looked for relative to the model's directory. */
    const char *slash = strrchr(path, '/');
    if (!slash) {
        c.dir = skc_strdup(".");
    } else if (slash == path) {
        c.dir = skc_strdup("/");
    } else {
        c.dir = malloc((size_t)(slash - path) + 1);
        if (c.dir) {
            memcpy(c.dir, path, (size_t)(slash - path));
            c.dir[slash - path] = '\0';
        }
    }
    if (!c.dir) {
        oom(&c);
        return -1;
    }

    /* Post-processing: triangles only (points and lines dropped), shared
     * vertices joined, normals generated only where the file has none, UVs
     * flipped to a top-left origin, the result validated. Bone weights are
     * deliberately left alone (no LimitBoneWeights): skc_process picks 4 per
     * vertex deterministically. FBX pivots are folded into their nodes so
     * node names stay those the animations and bones use. */
    struct aiPropertyStore *props = aiCreatePropertyStore();
    if (!props) {
        oom(&c);
        ctx_free(&c);
        return -1;
    }
    aiSetImportPropertyInteger(props, AI_CONFIG_PP_SBP_REMOVE,
                               aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    aiSetImportPropertyInteger(props, AI_CONFIG_PP_FD_REMOVE, 1);
    aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                           aiProcess_GenSmoothNormals | aiProcess_SortByPType |
                           aiProcess_FindDegenerates | aiProcess_FlipUVs |
                           aiProcess_ValidateDataStructure;
    c.scene = aiImportFileExWithProperties(path, flags, NULL, props);
    aiReleasePropertyStore(props);
    if (!c.scene) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, path, "cannot import: %s",
                aiGetErrorString());
        ctx_free(&c);
        return -1;
    }
    if (!c.scene->mRootNode) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, path,
                "nothing to convert: the file has no node tree");
        ctx_free(&c);
        return -1;
    }

    int rc = import_scene(&c);
    ctx_free(&c);
    if (rc != 0) {
        skc_model_free(&model);
        return -1;
    }
    *out = model;
    return 0;
}

/* ---- independent source evaluator (skelconv --verify) ------------------------------
 *
 * skc_verify.c checks a pack against its source. It must not trust anything
 * the bake computed, so this evaluator reads the aiNodeAnim keys itself (in
 * ticks, as the file has them), finds the key pair by time, interpolates with
 * assimp's own quaternion slerp and composes matrices with assimp's matrix
 * functions. What it shares with the importer is only what must agree for
 * the comparison to mean anything: the node names (duplicates renamed the
 * same way, channels bound to the first node of a name), the ticks per
 * second rule, the duration rule and the clamping outside the keys. */

typedef struct src_channel {
    int32_t node;
    struct aiVectorKey *pos; /* sorted by time, equal times dropped (the first kept) */
    size_t pos_count;
    struct aiQuatKey *rot;
    size_t rot_count;
    struct aiVectorKey *scl;
    size_t scl_count;
} src_channel;

typedef struct src_anim {
    char *name;
    double tps;      /* ticks per second actually used */
    double duration; /* seconds */
    src_channel *channels;
    size_t channel_count;
    int32_t *channel_of_node; /* node -> channel, or -1 */
} src_anim;

struct skc_source {
    size_t node_count;
    char **names;
    int32_t *parents;
    struct aiMatrix4x4 *bind_local;
    src_anim *anims;
    size_t anim_count;
};

void skc_source_free(skc_source *src)
{
    if (!src) {
        return;
    }
    for (size_t i = 0; i < src->node_count; ++i) {
        free(src->names ? src->names[i] : NULL);
    }
    for (size_t a = 0; a < src->anim_count; ++a) {
        src_anim *an = &src->anims[a];
        for (size_t c = 0; c < an->channel_count; ++c) {
            free(an->channels[c].pos);
            free(an->channels[c].rot);
            free(an->channels[c].scl);
        }
        free(an->channels);
        free(an->channel_of_node);
        free(an->name);
    }
    free(src->anims);
    free(src->names);
    free(src->parents);
    free(src->bind_local);
    free(src);
}

/* A copy of one kind of keys (aiVectorKey or aiQuatKey: both start with
 * double mTime), stably sorted by time with later keys of an equal time
 * dropped, as the importer reads them (README: "Animations"). */
static void *src_copy_keys(const void *keys, unsigned n, size_t key_size, size_t *count)
{
    *count = 0;
    if (n == 0) {
        return NULL;
    }
    unsigned char *out = malloc((size_t)n * key_size);
    if (!out) {
        return NULL;
    }
    const unsigned char *in = keys;
    size_t m = 0;
    for (unsigned i = 0; i < n; ++i) {
        const unsigned char *key = in + (size_t)i * key_size;
        double t, prev = 0.0;
        memcpy(&t, key, sizeof t);
        size_t j = m;
        for (; j > 0; --j) {
            memcpy(&prev, out + (j - 1) * key_size, sizeof prev);
            if (prev <= t) {
                break;
            }
        }
        if (j > 0 && prev == t) {
            continue;
        }
        memmove(out + (j + 1) * key_size, out + j * key_size, (m - j) * key_size);
        memcpy(out + j * key_size, key, key_size);
        ++m;
    }
    *count = m;
    return out;
}

static struct aiVectorKey *src_copy_vec(const struct aiVectorKey *k, unsigned n, size_t *count)
{
    return src_copy_keys(k, n, sizeof(*k), count);
}

static struct aiQuatKey *src_copy_quat(const struct aiQuatKey *k, unsigned n, size_t *count)
{
    struct aiQuatKey *out = src_copy_keys(k, n, sizeof(*k), count);
    for (size_t i = 0; out && i < *count; ++i) {
        aiQuaternionNormalize(&out[i].mValue);
    }
    return out;
}

static int src_anim_name_taken(const skc_source *src, size_t upto, const char *name)
{
    for (size_t i = 0; i < upto; ++i) {
        if (strcmp(src->anims[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

static int src_read_anim(skc_source *src, const struct aiScene *s, unsigned index, const imp_ctx *c,
                         double tps_override)
{
    const struct aiAnimation *aa = s->mAnimations[index];
    src_anim *an = &src->anims[index];
    const char *orig = aa->mName.data;
    if (orig[0] == '\0') {
        for (unsigned k = index;; ++k) {
            free(an->name);
            an->name = str_printf("%s%u", "anim", k);
            if (!an->name || !src_anim_name_taken(src, index, an->name)) {
                break;
            }
        }
    } else if (src_anim_name_taken(src, index, orig)) {
        for (unsigned k = 1;; ++k) {
            free(an->name);
            an->name = str_printf("%s.%u", orig, k);
            if (!an->name || !src_anim_name_taken(src, index, an->name)) {
                break;
            }
        }
    } else {
        an->name = skc_strdup(orig);
    }
    an->channel_of_node = malloc((src->node_count ? src->node_count : 1) * sizeof(int32_t));
    an->channels = calloc(aa->mNumChannels ? aa->mNumChannels : 1, sizeof(*an->channels));
    if (!an->name || !an->channel_of_node || !an->channels) {
        return -1;
    }
    for (size_t i = 0; i < src->node_count; ++i) {
        an->channel_of_node[i] = -1;
    }

    double tps = aa->mTicksPerSecond;
    if (!isfinite(tps) || tps < 0.0) {
        tps = 0.0;
    }
    if (tps_override > 0.0) {
        tps = tps_override;
    }
    if (tps <= 0.0) {
        tps = SKC_DEFAULT_TICKS_PER_SECOND;
    }
    const double whole = floor(tps + 0.5);
    if (whole >= 1.0 && fabs(tps - whole) <= 1e-4 * whole) {
        tps = whole;
    }
    an->tps = tps;

    double last = 0.0;
    for (unsigned ci = 0; ci < aa->mNumChannels; ++ci) {
        const struct aiNodeAnim *na = aa->mChannels[ci];
        int32_t node = find_node(c, na->mNodeName.data);
        if (node < 0 || an->channel_of_node[node] >= 0) {
            continue; /* the importer ignores these too, with a warning */
        }
        src_channel *ch = &an->channels[an->channel_count];
        ch->node = node;
        ch->pos = src_copy_vec(na->mPositionKeys, na->mNumPositionKeys, &ch->pos_count);
        ch->rot = src_copy_quat(na->mRotationKeys, na->mNumRotationKeys, &ch->rot_count);
        ch->scl = src_copy_vec(na->mScalingKeys, na->mNumScalingKeys, &ch->scl_count);
        an->channel_of_node[node] = (int32_t)an->channel_count++;
        if ((na->mNumPositionKeys && !ch->pos) || (na->mNumRotationKeys && !ch->rot) ||
            (na->mNumScalingKeys && !ch->scl)) {
            return -1;
        }
        if (ch->pos_count) {
            last = fmax(last, ch->pos[ch->pos_count - 1].mTime / tps);
        }
        if (ch->rot_count) {
            last = fmax(last, ch->rot[ch->rot_count - 1].mTime / tps);
        }
        if (ch->scl_count) {
            last = fmax(last, ch->scl[ch->scl_count - 1].mTime / tps);
        }
    }
    double duration = aa->mDuration / tps;
    if (!isfinite(duration) || duration < 0.0) {
        duration = 0.0;
    }
    if (last > duration + 1e-4 / tps) {
        duration = last;
    }
    an->duration = duration;
    return 0;
}

skc_source *skc_source_open(const char *path, const skc_import_desc *desc, skc_logger *log)
{
    const double tps = desc ? desc->ticks_per_second : 0.0;
    if (!path) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, "(null)", "skc_source_open: no path");
        return NULL;
    }
    if (!isfinite(tps) || tps < 0.0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_RATE, path,
                "ticks per second must be a positive number, not %g", tps);
        return NULL;
    }
    if (check_path(path, log) != 0) {
        return NULL;
    }
    /* Only the node tree and the animations matter here; the one import
     * setting that changes the node tree (FBX pivots) is the importer's. */
    struct aiPropertyStore *props = aiCreatePropertyStore();
    if (!props) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        return NULL;
    }
    aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    const struct aiScene *scene =
        aiImportFileExWithProperties(path, aiProcess_ValidateDataStructure, NULL, props);
    aiReleasePropertyStore(props);
    if (!scene) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, path, "cannot import: %s",
                aiGetErrorString());
        return NULL;
    }
    if (!scene->mRootNode) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, path, "the file has no node tree");
        aiReleaseImport(scene);
        return NULL;
    }

    /* The importer's node table gives the same pre-order and the same
     * unique names; its duplicate-name warnings were already shown by the
     * bake, so they are only counted here. */
    skc_logger quiet = {0};
    imp_ctx c = {0};
    c.path = path;
    c.log = &quiet;
    c.scene = scene;
    skc_source *src = calloc(1, sizeof(*src));
    int ok = src && add_nodes(&c, scene->mRootNode, -1) == 0 && name_nodes(&c) == 0;
    if (ok) {
        src->node_count = c.node_count;
        src->names = calloc(c.node_count ? c.node_count : 1, sizeof(char *));
        src->parents = malloc((c.node_count ? c.node_count : 1) * sizeof(int32_t));
        src->bind_local = malloc((c.node_count ? c.node_count : 1) * sizeof(*src->bind_local));
        ok = src->names && src->parents && src->bind_local;
    }
    for (size_t i = 0; ok && i < c.node_count; ++i) {
        src->names[i] = c.nodes[i].name;
        c.nodes[i].name = NULL;
        src->parents[i] = c.nodes[i].parent;
        src->bind_local[i] = c.nodes[i].ai->mTransformation;
    }
    if (ok && scene->mNumAnimations > 0) {
        src->anims = calloc(scene->mNumAnimations, sizeof(*src->anims));
        ok = src->anims != NULL;
        for (unsigned a = 0; ok && a < scene->mNumAnimations; ++a) {
            src->anim_count = a + 1;
            ok = src_read_anim(src, scene, a, &c, tps) == 0;
        }
    }
    for (size_t i = 0; i < c.node_count; ++i) {
        free(c.nodes[i].name);
    }
    free(c.nodes);
    aiReleaseImport(scene);
    if (!ok) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        skc_source_free(src);
        return NULL;
    }
    return src;
}

size_t skc_source_node_count(const skc_source *src)
{
    return src ? src->node_count : 0;
}

const char *skc_source_node_name(const skc_source *src, size_t node)
{
    return src && node < src->node_count ? src->names[node] : NULL;
}

int32_t skc_source_node_parent(const skc_source *src, size_t node)
{
    return src && node < src->node_count ? src->parents[node] : -1;
}

int32_t skc_source_find_node(const skc_source *src, const char *name)
{
    for (size_t i = 0; src && name && i < src->node_count; ++i) {
        if (strcmp(src->names[i], name) == 0) {
            return (int32_t)i;
        }
    }
    return -1;
}

size_t skc_source_anim_count(const skc_source *src)
{
    return src ? src->anim_count : 0;
}

const char *skc_source_anim_name(const skc_source *src, size_t anim)
{
    return src && anim < src->anim_count ? src->anims[anim].name : NULL;
}

double skc_source_anim_duration(const skc_source *src, size_t anim)
{
    return src && anim < src->anim_count ? src->anims[anim].duration : 0.0;
}

unsigned skc_source_anim_kinds(const skc_source *src, size_t anim, size_t node)
{
    if (!src || anim >= src->anim_count || node >= src->node_count) {
        return 0;
    }
    const src_anim *an = &src->anims[anim];
    if (an->channel_of_node[node] < 0) {
        return 0;
    }
    const src_channel *ch = &an->channels[an->channel_of_node[node]];
    return (ch->pos_count ? SKC_SOURCE_TRANSLATION : 0u) |
           (ch->rot_count ? SKC_SOURCE_ROTATION : 0u) | (ch->scl_count ? SKC_SOURCE_SCALE : 0u);
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

int skc_source_key_times(const skc_source *src, size_t anim, double **out, size_t *count)
{
    if (!src || anim >= src->anim_count || !out || !count) {
        return -1;
    }
    const src_anim *an = &src->anims[anim];
    size_t total = 2;
    for (size_t c = 0; c < an->channel_count; ++c) {
        total += an->channels[c].pos_count + an->channels[c].rot_count + an->channels[c].scl_count;
    }
    double *t = malloc(total * sizeof(double));
    if (!t) {
        return -1;
    }
    size_t n = 0;
    for (size_t c = 0; c < an->channel_count; ++c) {
        const src_channel *ch = &an->channels[c];
        for (size_t k = 0; k < ch->pos_count; ++k) {
            t[n++] = ch->pos[k].mTime / an->tps;
        }
        for (size_t k = 0; k < ch->rot_count; ++k) {
            t[n++] = ch->rot[k].mTime / an->tps;
        }
        for (size_t k = 0; k < ch->scl_count; ++k) {
            t[n++] = ch->scl[k].mTime / an->tps;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        t[i] = t[i] < 0.0 ? 0.0 : t[i] > an->duration ? an->duration : t[i];
    }
    t[n++] = 0.0;
    t[n++] = an->duration;
    qsort(t, n, sizeof(double), cmp_double);
    /* Times within a microsecond are one key: FBX key times come through a
     * float conversion, so one frame's keys differ by millionths of a tick
     * between channels. */
    size_t m = 0;
    for (size_t i = 0; i < n; ++i) {
        if (m == 0 || t[i] > t[m - 1] + 1e-6) {
            t[m++] = t[i];
        }
    }
    if (m >= 2 && t[m - 1] < an->duration) {
        t[m - 1] = an->duration;
    }
    *out = t;
    *count = m;
    return 0;
}

/* The key pair around t (seconds): the first key at or after t and the one
 * before it; before the first key the first, after the last the last. */
static size_t src_find(double t, double tps, const void *keys, size_t stride, size_t n,
                       float *factor)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        const double km = *(const double *)((const char *)keys + mid * stride) / tps;
        if (km < t) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    if (lo == 0 || lo == n) {
        *factor = 0.0f;
        return lo == 0 ? 0 : n - 1;
    }
    const double t0 = *(const double *)((const char *)keys + (lo - 1) * stride) / tps;
    const double t1 = *(const double *)((const char *)keys + lo * stride) / tps;
    *factor = (float)((t - t0) / (t1 - t0));
    return lo - 1;
}

static struct aiVector3D src_vec_at(const struct aiVectorKey *k, size_t n, double t, double tps)
{
    float f;
    size_t i = src_find(t, tps, k, sizeof(*k), n, &f);
    struct aiVector3D v = k[i].mValue;
    if (f > 0.0f) {
        const struct aiVector3D b = k[i + 1].mValue;
        v.x += (b.x - v.x) * f;
        v.y += (b.y - v.y) * f;
        v.z += (b.z - v.z) * f;
    }
    return v;
}

static struct aiQuaternion src_quat_at(const struct aiQuatKey *k, size_t n, double t, double tps)
{
    float f;
    size_t i = src_find(t, tps, k, sizeof(*k), n, &f);
    struct aiQuaternion q = k[i].mValue;
    if (f > 0.0f) {
        aiQuaternionInterpolate(&q, &k[i].mValue, &k[i + 1].mValue, f);
        aiQuaternionNormalize(&q);
    }
    return q;
}

int skc_source_eval(const skc_source *src, int anim, double seconds, skr_transform *local,
                    float *global)
{
    if (!src || anim >= (int)src->anim_count || !isfinite(seconds)) {
        return -1;
    }
    const src_anim *an = anim >= 0 ? &src->anims[anim] : NULL;
    struct aiMatrix4x4 *g = malloc((src->node_count ? src->node_count : 1) * sizeof(*g));
    if (!g) {
        return -1;
    }
    for (size_t i = 0; i < src->node_count; ++i) {
        struct aiVector3D s, p;
        struct aiQuaternion q;
        aiDecomposeMatrix(&src->bind_local[i], &s, &q, &p);
        struct aiMatrix4x4 m = src->bind_local[i];
        const int32_t ci = an ? an->channel_of_node[i] : -1;
        if (ci >= 0) {
            const src_channel *ch = &an->channels[ci];
            if (ch->pos_count) {
                p = src_vec_at(ch->pos, ch->pos_count, seconds, an->tps);
            }
            if (ch->rot_count) {
                q = src_quat_at(ch->rot, ch->rot_count, seconds, an->tps);
            }
            if (ch->scl_count) {
                s = src_vec_at(ch->scl, ch->scl_count, seconds, an->tps);
            }
            aiMatrix4FromScalingQuaternionPosition(&m, &s, &q, &p);
        }
        if (local) {
            const float lv[10] = {p.x, p.y, p.z, q.x, q.y, q.z, q.w, s.x, s.y, s.z};
            memcpy(local[i].translation, lv, 3 * sizeof(float));
            memcpy(local[i].rotation, lv + 3, 4 * sizeof(float));
            memcpy(local[i].scale, lv + 7, 3 * sizeof(float));
        }
        if (src->parents[i] >= 0) {
            g[i] = g[src->parents[i]];
            aiMultiplyMatrix4(&g[i], &m);
        } else {
            g[i] = m;
        }
        if (global) {
            mat_from_ai(&global[i * 16], &g[i]);
        }
    }
    free(g);
    return 0;
}
