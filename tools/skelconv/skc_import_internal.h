/*
 * skc_import_internal.h - what the importer's files share (private).
 *
 * The importer is the only part of the converter that sees assimp
 * (../../shared/STYLE.md section 8). It is split by concern:
 *
 *   skc_import.c           entry point: path checks, the import and its
 *                          post-processing, assimp's messages, the scene walk
 *   skc_import_survey.c    what the file holds beyond triangle meshes
 *   skc_import_oom.c       explaining an import that ran out of memory
 *   skc_import_guard.c     files that crash assimp 5.2 or claim what they do
 *                          not hold, refused first
 *   skc_import_up.c        the up axis the file or its format states
 *   skc_import_io.c        assimp's file access, recording what it reads
 *   skc_import_nodes.c     node table, unique names, which nodes are joints
 *   skc_import_mesh.c      meshes into model space, raw influences
 *   skc_import_material.c  materials and their textures
 *   skc_import_anim.c      animations, key times in seconds
 *   skc_source.c           the independent source evaluator of --verify
 *
 * and uses the assimp-free skc_utf8.h (UTF-8 names) and
 * skc_texture_file.h (finding texture files).
 * Nothing outside these files includes this header.
 */
#ifndef SKC_IMPORT_INTERNAL_H
#define SKC_IMPORT_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include <assimp/cfileio.h>
#include <assimp/cimport.h>
#include <assimp/scene.h>

#include "skc_file_list.h"
#include "skc_pipeline.h"

typedef struct skc_imp_node {
    const struct aiNode *ai;
    int32_t parent;   /* index into the node table, -1 for the root */
    char *name;       /* unique UTF-8: later duplicates get ".1", ".2", ... */
    float global[16]; /* bind pose, model space */
    int keep;
    int name_fixed; /* the file's name was not UTF-8 and was converted */
    int32_t joint;  /* index into model->joints, or -1 */
} skc_imp_node;

typedef struct skc_imp_tex_key {
    char *real_path; /* canonical path of a file, or NULL */
    int embedded;    /* index into scene->mTextures, or -1 */
} skc_imp_tex_key;

/* What skc_imp_survey found. */
typedef struct skc_imp_survey_result {
    int stand_in;             /* scene mesh 0 is assimp's stick figure (reported) */
    size_t polygon_meshes;    /* meshes with triangles */
    size_t without_triangles; /* meshes of points and lines (reported) */
} skc_imp_survey_result;

typedef struct skc_imp_ctx {
    const char *path;
    char *dir; /* the model's directory, no trailing slash */
    skc_logger *log;
    const struct aiScene *scene;
    double ticks_per_second; /* from the desc, 0 if not given */
    uint64_t max_memory;     /* from the desc: the ceiling in force, 0 if none */
    skc_file_list *files;    /* from the desc: where reads are recorded, or NULL */
    struct aiFileIO io;      /* skc_imp_io_init: what assimp reads through */
    skc_imp_node *nodes;
    size_t node_count;
    size_t node_cap;
    int *skip_mesh;            /* per scene mesh: 1 if not converted */
    uint32_t *material_map;    /* scene material -> model material, or SKP_NONE */
    skc_imp_tex_key *tex_keys; /* parallel to model->textures */
    skc_model *model;
    skc_imp_survey_result survey; /* skc_imp_survey: the raw scene */
} skc_imp_ctx;

/* ---- small helpers (skc_import.c) ---------------------------------------- */

void skc_imp_oom(skc_imp_ctx *c);
/* aiMatrix4x4 (row-major) -> column-major m[col * 4 + row]. */
void skc_imp_mat_from_ai(float m[16], const struct aiMatrix4x4 *a);
int skc_imp_mat_finite(const float m[16]);
/* fmt with one string and one unsigned ("%s.%u"), in a new string. */
char *skc_imp_printf(const char *fmt, const char *a, unsigned n);

/* raw (a name from the file) as valid UTF-8 (skc_utf8.h), with a warning
 * naming what it is ("node", "material", ...) when it had to be converted.
 * NULL when out of memory. */
char *skc_imp_name(skc_imp_ctx *c, const char *raw, const char *what);

/* Is name already used by an earlier item? */
typedef int (*skc_imp_taken_fn)(const void *user, const char *name);

/* The rule for names that must be unique (nodes, animations): an empty orig
 * becomes "<empty_prefix><N>" with the smallest N >= index that is free; a
 * taken one "orig.N" with the smallest N >= 1 that is free (then *renamed
 * is set); any other is orig itself. NULL when out of memory. */
char *skc_imp_unique_name(const char *orig, const char *empty_prefix, unsigned index,
                          skc_imp_taken_fn taken, const void *user, int *renamed);

/* The ticks per second an animation's keys are read at: override when > 0,
 * else the file's (when finite and positive), else
 * SKC_DEFAULT_TICKS_PER_SECOND (*defaulted set); within 0.01% of a whole
 * number, the whole number. */
double skc_imp_ticks_per_second(double file_tps, double override, int *defaulted);
/* An animation's duration in seconds: the file's, or the last key's time
 * when keys run more than 0.0001 tick past it. */
double skc_imp_anim_duration(double duration_ticks, double last_key_seconds, double tps);

/* ---- nodes (skc_import_nodes.c) -------------------------------------------- */

/* Append n and its subtree in pre-order, with global bind transforms. */
int skc_imp_nodes_add(skc_imp_ctx *c, const struct aiNode *n, int32_t parent);
/* Give every node its unique UTF-8 name (tools/skelconv/README.md). */
int skc_imp_nodes_name(skc_imp_ctx *c);
/* The first node in pre-order whose assimp name is ai_name, or -1. */
int32_t skc_imp_node_find(const skc_imp_ctx *c, const char *ai_name);
void skc_imp_nodes_free(skc_imp_ctx *c);
/* Mark the joints (bones, animated nodes, mesh nodes and their ancestors)
 * and fill model->joints. */
int skc_imp_skeleton_build(skc_imp_ctx *c);

/* ---- meshes (skc_import_mesh.c) ---------------------------------------------- */

int skc_imp_mesh_triangle_count(const struct aiMesh *m);
/* The triangles of s that skc_imp_mesh_convert leaves out as degenerate. */
size_t skc_imp_scene_degenerate(const struct aiScene *s);
/* Convert scene mesh index hung on node; a mesh without triangles is
 * dropped with a warning. */
int skc_imp_mesh_convert(skc_imp_ctx *c, const skc_imp_node *node, unsigned index);

/* ---- materials (skc_import_material.c) ----------------------------------------- */

/* Append scene material index (and its texture) to model->materials. */
int skc_imp_material_convert(skc_imp_ctx *c, unsigned index);
void skc_imp_tex_keys_free(skc_imp_ctx *c);

/* ---- animations (skc_import_anim.c) ---------------------------------------------- */

/* Append scene animation index to model->anims (room for it allocated). */
int skc_imp_anim_convert(skc_imp_ctx *c, unsigned index);

/* ---- beyond triangle meshes (skc_import_survey.c) ------------------------------ */

/* Look at the imported scene: find assimp's stand-in mesh, report the
 * meshes of points and lines that will be left out, and fail (after an
 * error) when the file holds nothing else. */
int skc_imp_survey(skc_imp_ctx *c, const struct aiScene *s, skc_imp_survey_result *out);

/* assimp's validation refused c->path: read it again without validation
 * and, when a mesh explains why, report that (1); 0 when it does not. */
int skc_imp_survey_refused(skc_imp_ctx *c, struct aiPropertyStore *props);

/* ---- known assimp crashes (skc_import_guard.c) ------------------------------- */

/* Refuse (after an error) a file known to crash assimp 5.2's reader for its
 * format (CSM), or one that claims frames it does not hold (BVH); 0 for any
 * other. */
int skc_imp_guard(skc_imp_ctx *c);

/* ---- up axis (skc_import_up.c) ------------------------------------------------- */

/* Set c->model->up and up_source from the scene's metadata or the format's
 * convention; leave them NONE when neither says. */
void skc_imp_up(skc_imp_ctx *c);

/* ---- file access (skc_import_io.c) ---------------------------------------------- */

/* An aiFileIO over stdio that records each file assimp opens, or looks for
 * and does not find, in files (which may be NULL). */
void skc_imp_io_init(struct aiFileIO *io, skc_file_list *files);

/* ---- out of memory (skc_import_oom.c) ------------------------------------------ */

/* Report that assimp ran out of memory reading c->path: the ceiling, the
 * file's size, and what an OFF or PLY header claims. */
void skc_imp_report_out_of_memory(skc_imp_ctx *c);

/* ---- the source file (skc_import.c) -------------------------------------------------- */

/* A path skc_import_file and skc_source_open can read: exists, not a
 * directory, readable, not empty. Reports and returns -1 otherwise. */
int skc_imp_check_path(const char *path, skc_logger *log);

#endif /* SKC_IMPORT_INTERNAL_H */
