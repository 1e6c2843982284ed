/*
 * skc_import.c - source file -> skc_model, through assimp's C API.
 *
 * The importer's files (skc_import_internal.h lists them) are the only ones
 * of the project that include assimp headers: every assimp type is
 * translated into the converter's own model, so the later stages and their
 * tests never see assimp (../../shared/STYLE.md section 8).
 * tools/skelconv/README.md documents the rules for users.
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
#include "skc_import_internal.h"
#include "skc_texture_decode.h"

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "skc_utf8.h"
#include "skelpack.h"

/* ---- small helpers ------------------------------------------------------ */

void skc_imp_oom(skc_imp_ctx *c)
{
    skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, c->path, "out of memory");
}

/* aiMatrix4x4 is row-major (a1 a2 a3 a4 is the first row); ours is
 * column-major, m[col * 4 + row]. */
void skc_imp_mat_from_ai(float m[16], const struct aiMatrix4x4 *a)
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

int skc_imp_mat_finite(const float m[16])
{
    for (int i = 0; i < 16; ++i) {
        if (!isfinite(m[i])) {
            return 0;
        }
    }
    return 1;
}

char *skc_imp_printf(const char *fmt, const char *a, unsigned n)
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

char *skc_imp_name(skc_imp_ctx *c, const char *raw, const char *what)
{
    skc_name_fix how = SKC_NAME_UTF8;
    char *name = skc_name_utf8(raw, &how);
    if (name && how != SKC_NAME_UTF8) {
        char escaped[300];
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_NAME_NOT_UTF8, c->path,
                "%s '%s' is not UTF-8; %s: '%s'", what,
                skc_name_escaped(raw, escaped, sizeof(escaped)),
                how == SKC_NAME_CP1252 ? "read as Latin-1 (Windows-1252)"
                                       : "its bytes that are not UTF-8 become U+FFFD",
                name);
    }
    return name;
}

char *skc_imp_unique_name(const char *orig, const char *empty_prefix, unsigned index,
                          skc_imp_taken_fn taken, const void *user, int *renamed)
{
    *renamed = 0;
    char *name = NULL;
    if (orig[0] == '\0') {
        for (unsigned k = index;; ++k) {
            free(name);
            name = skc_imp_printf("%s%u", empty_prefix, k);
            if (!name || !taken(user, name)) {
                return name;
            }
        }
    }
    if (!taken(user, orig)) {
        return skc_strdup(orig);
    }
    for (unsigned k = 1;; ++k) {
        free(name);
        name = skc_imp_printf("%s.%u", orig, k);
        if (!name || !taken(user, name)) {
            *renamed = name != NULL;
            return name;
        }
    }
}

double skc_imp_ticks_per_second(double file_tps, double override, int *defaulted)
{
    *defaulted = 0;
    double tps = override > 0.0 ? override : file_tps;
    if (!isfinite(tps) || tps <= 0.0) {
        tps = SKC_DEFAULT_TICKS_PER_SECOND;
        *defaulted = 1;
    }
    /* BVH stores a rounded frame time (0.066667 s), so assimp reports
     * 14.9999 ticks per second; within 0.01% of a whole number the whole
     * number is meant, and clip lengths then come out whole frames. */
    const double whole = floor(tps + 0.5);
    if (whole >= 1.0 && fabs(tps - whole) <= 1e-4 * whole) {
        tps = whole;
    }
    return tps;
}

/* FBX key times come through a float conversion and overshoot by a few
 * millionths of a tick (run.fbx: 22.0000005 for a 22-tick clip), which must
 * not add a frame. */
double skc_imp_anim_duration(double duration_ticks, double last_key_seconds, double tps)
{
    double duration = duration_ticks / tps;
    if (!isfinite(duration) || duration < 0.0) {
        duration = 0.0;
    }
    if (last_key_seconds > duration + 1e-4 / tps) {
        duration = last_key_seconds;
    }
    return duration > 0.0 ? duration : 0.0;
}

/* ---- entry point ------------------------------------------------------------------ */

static void ctx_free(skc_imp_ctx *c)
{
    skc_imp_nodes_free(c);
    free(c->skip_mesh);
    free(c->material_map);
    skc_imp_tex_keys_free(c);
    free(c->dir);
    if (c->scene) {
        aiReleaseImport(c->scene);
    }
}

int skc_imp_check_path(const char *path, skc_logger *log)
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

static int import_scene(skc_imp_ctx *c, const skc_imp_survey_result *survey)
{
    const struct aiScene *s = c->scene;
    if (skc_imp_nodes_add(c, s->mRootNode, -1) != 0 || skc_imp_nodes_name(c) != 0) {
        return -1;
    }
    c->skip_mesh = calloc(s->mNumMeshes ? s->mNumMeshes : 1, sizeof(int));
    c->material_map = malloc((s->mNumMaterials ? s->mNumMaterials : 1) * sizeof(uint32_t));
    if (!c->skip_mesh || !c->material_map) {
        skc_imp_oom(c);
        return -1;
    }
    /* The survey reported the stand-in and the meshes without triangles
     * (SortByPType splits a mesh's points and lines off into meshes of
     * their own). The stand-in is the scene's only mesh, made of triangles,
     * so post-processing leaves it mesh 0. */
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
        c->skip_mesh[i] = (survey->stand_in && s->mNumMeshes == 1) ||
                          skc_imp_mesh_triangle_count(s->mMeshes[i]) == 0;
    }
    if (skc_imp_skeleton_build(c) != 0) {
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
        if (skc_imp_material_convert(c, i) != 0) {
            return -1;
        }
    }

    /* One skc_mesh per (node, mesh) reference, in node pre-order. */
    for (size_t i = 0; i < c->node_count; ++i) {
        const struct aiNode *n = c->nodes[i].ai;
        for (unsigned k = 0; k < n->mNumMeshes; ++k) {
            unsigned mi = n->mMeshes[k];
            if (mi < s->mNumMeshes && !c->skip_mesh[mi] &&
                skc_imp_mesh_convert(c, &c->nodes[i], mi) != 0) {
                return -1;
            }
        }
    }

    if (s->mNumAnimations > 0) {
        c->model->anims = calloc(s->mNumAnimations, sizeof(*c->model->anims));
        if (!c->model->anims) {
            skc_imp_oom(c);
            return -1;
        }
        for (unsigned i = 0; i < s->mNumAnimations; ++i) {
            if (skc_imp_anim_convert(c, i) != 0) {
                return -1;
            }
        }
    }

    skc_imp_up(c);
    if (c->model->mesh_count == 0 && c->model->anim_count == 0) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "nothing to convert: no mesh with triangles and no animation");
        return -1;
    }
    return 0;
}

/* ---- the import --------------------------------------------------------------- */

/* assimp reports why an import or a post-processing step failed through its
 * logger (aiGetErrorString covers the import only). Its lines look like
 * "Error, T0: No meshes remaining\n"; the last error is kept. */
typedef struct assimp_messages {
    char last_error[512];
} assimp_messages;

static void assimp_log_cb(const char *message, char *user)
{
    assimp_messages *m = (assimp_messages *)(void *)user;
    if (strncmp(message, "Error,", 6) != 0) {
        return;
    }
    const char *text = strstr(message, ": ");
    text = text ? text + 2 : message + 6;
    snprintf(m->last_error, sizeof(m->last_error), "%s", text);
    size_t n = strlen(m->last_error);
    while (n > 0 && (m->last_error[n - 1] == '\n' || m->last_error[n - 1] == '\r')) {
        m->last_error[--n] = '\0';
    }
}

static void report_failure(skc_imp_ctx *c, const char *reason)
{
    if (!reason || !reason[0]) {
        reason = "assimp gave no reason";
    }
    if (strstr(reason, "bad_alloc")) {
        skc_imp_report_out_of_memory(c);
        return;
    }
    /* assimp's validation, after a reader dropped every mesh it found
     * unusable (an .x mesh without faces): say what that means. */
    if (strstr(reason, "mNumMeshes is 0")) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "cannot import: no mesh of the file has faces (assimp leaves such a mesh out, "
                "then refuses a file with no mesh left); skelconv bakes triangle meshes");
        return;
    }
    skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, c->path, "cannot import: %s",
            reason);
}

/* Post-processing: triangles (points and lines are split off by
 * SortByPType, and left out), shared vertices joined, normals generated only
 * where the file has none, UVs flipped to a top-left origin, the result
 * validated. Bone weights are deliberately left alone (no
 * LimitBoneWeights): skc_process picks 4 per vertex deterministically. FBX
 * pivots are folded into their nodes so node names stay those the
 * animations and bones use. No FindDegenerates: its area check is an
 * absolute threshold (1e-6) that removes every triangle of a small model;
 * skc_import_mesh.c leaves out only triangles that are degenerate at the
 * mesh's own size. */
static const unsigned import_flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                     aiProcess_GenSmoothNormals | aiProcess_SortByPType |
                                     aiProcess_FlipUVs | aiProcess_ValidateDataStructure;

/* Read c->path into c->scene (reporting why not). assimp's messages go to
 * a log stream meanwhile, so a failure's reason is known (aiGetErrorString
 * may be stale). */
static int read_scene(skc_imp_ctx *c)
{
    if (skc_imp_guard(c) != 0) {
        return -1;
    }
    struct aiPropertyStore *props = aiCreatePropertyStore();
    if (!props) {
        skc_imp_oom(c);
        return -1;
    }
    aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, 0);
    assimp_messages messages;
    memset(&messages, 0, sizeof(messages));
    struct aiLogStream stream;
    stream.callback = assimp_log_cb;
    stream.user = (char *)(void *)&messages;
    aiAttachLogStream(&stream);
    int rc = -1;
    const struct aiScene *s = aiImportFileExWithProperties(c->path, import_flags, &c->io, props);
    if (!s) {
        const char *reason = messages.last_error[0] ? messages.last_error : aiGetErrorString();
        if (!(strstr(reason, "Validation failed") && skc_imp_survey_refused(c, props))) {
            report_failure(c, reason);
        }
    } else if (!s->mRootNode) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "nothing to convert: the file has no node tree");
        aiReleaseImport(s);
        s = NULL;
    }
    /* JoinIdenticalVertices joins positions within a fixed 1e-5 of each
     * other, whatever the model's size, so the corners of a small model's
     * triangles can become one. When the joined scene has degenerate
     * triangles, the file is read again without joining, and that scene is
     * kept when it has fewer. */
    const size_t degenerate = s ? skc_imp_scene_degenerate(s) : 0;
    if (degenerate > 0) {
        const struct aiScene *apart = aiImportFileExWithProperties(
            c->path, import_flags & ~(unsigned)aiProcess_JoinIdenticalVertices, &c->io, props);
        const size_t still = apart ? skc_imp_scene_degenerate(apart) : degenerate;
        if (apart && still < degenerate) {
            skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_VERTICES_NOT_JOINED, c->path,
                    "%zu triangle%s would lose a corner to assimp's JoinIdenticalVertices, "
                    "which joins vertices within 1e-05 of each other; the file's vertices are "
                    "kept as they are, not joined",
                    degenerate - still, degenerate - still == 1 ? "" : "s");
            aiReleaseImport(s);
            s = apart;
        } else if (apart) {
            aiReleaseImport(apart);
        }
    }
    aiReleasePropertyStore(props);
    if (s && skc_imp_survey(c, s, &c->survey) == 0) {
        c->scene = s;
        rc = 0;
    } else if (s) {
        aiReleaseImport(s);
    }
    aiDetachLogStream(&stream);
    return rc;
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
    if (skc_imp_check_path(path, log) != 0) {
        return -1;
    }

    skc_model model = {0};
    skc_imp_ctx c = {0};
    c.path = path;
    c.log = log;
    c.model = &model;
    c.ticks_per_second = d.ticks_per_second;
    c.max_memory = d.max_memory;
    c.files = d.files;
    skc_imp_io_init(&c.io, d.files);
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
        skc_imp_oom(&c);
        return -1;
    }

    if (read_scene(&c) != 0) {
        ctx_free(&c);
        return -1;
    }
    int rc = import_scene(&c, &c.survey);
    ctx_free(&c);
    if (rc == 0 && !d.defer_texture_check) {
        skc_texture_check check;
        rc = skc_texture_check_start(&check, &model);
        if (rc == 0) {
            skc_texture_check_finish(&check, &model, path, log);
        } else {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        }
    }
    if (rc != 0) {
        skc_model_free(&model);
        return -1;
    }
    *out = model;
    return 0;
}
