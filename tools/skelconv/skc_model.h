/*
 * skc_model.h - the converter's own model of a character, between the
 * importer and the pack writer.
 *
 * The importer (skc_import.c, the only file that sees assimp) fills a
 * skc_model with what the source file says, in the source's own units and
 * axes, with key times converted to seconds. The processing steps
 * (skc_process.c) turn raw influences into 4 weights per vertex, bind rigid
 * meshes, clean inverse bind matrices; the resampler (skc_resample.c) turns
 * each skc_anim into a uniformly sampled skc_clip. The writer (skc_write.c)
 * writes the model into a pack. Nothing here knows about assimp.
 *
 * Ownership: every pointer is owned by the model and released by
 * skc_model_free(). Strings are NUL-terminated, heap-allocated.
 */
#ifndef SKC_MODEL_H
#define SKC_MODEL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct skc_joint {
    char *name;
    int32_t parent;       /* -1 for a root, else < this joint's index */
    float translation[3]; /* bind pose, local */
    float rotation[4];    /* x y z w */
    float scale[3];
    float inverse_bind[16]; /* column-major, model -> joint space */
    int has_inverse_bind;   /* 1 if a source bone gave inverse_bind */
} skc_joint;

/* One raw skin influence, as the source gives it. */
typedef struct skc_influence {
    uint32_t vertex;
    uint32_t joint;
    float weight;
} skc_influence;

typedef struct skc_mesh {
    char *name;
    uint32_t material; /* index into model->materials, or SKP_NONE */
    uint32_t vertex_count;
    uint32_t index_count; /* multiple of 3 */
    float *positions;     /* 3 per vertex, bind pose, model space */
    float *normals;       /* 3 per vertex */
    float *uvs;           /* 2 per vertex, v down (top-left origin); NULL if none */
    uint32_t *indices;

    /* From the importer: raw influences, any number per vertex, and the
     * joint of the node the mesh hangs from (used when it has no bones). */
    skc_influence *influences;
    size_t influence_count;
    int32_t node_joint; /* -1 if unknown */

    /* From skc_process: exactly 4 per vertex, weights summing to 1. */
    uint16_t *joints;
    float *weights;
} skc_mesh;

typedef struct skc_material {
    char *name;
    float diffuse[4];
    uint32_t texture; /* index into model->textures, or SKP_NONE */
} skc_material;

typedef struct skc_texture {
    char *name;          /* path as written in the source */
    char *resolved_path; /* where it was found; NULL for an embedded one */
    uint32_t format;     /* enum skp_image_format */
    uint32_t width, height, channels;
    uint8_t *data; /* the image file's bytes */
    size_t size;
} skc_texture;

/* Source keyframes of one joint, times in seconds, ascending. */
typedef struct skc_key3 {
    double time;
    float value[3];
} skc_key3;

typedef struct skc_key4 {
    double time;
    float value[4]; /* quaternion x y z w */
} skc_key4;

typedef struct skc_channel {
    uint32_t joint;
    skc_key3 *translation;
    size_t translation_count;
    skc_key4 *rotation;
    size_t rotation_count;
    skc_key3 *scale;
    size_t scale_count;
} skc_channel;

/* An animation as the source has it: non-uniform keys. */
typedef struct skc_anim {
    char *name;
    double duration;                /* seconds */
    double source_ticks_per_second; /* as the file said (0 if it said none) */
    double ticks_per_second;        /* what was used to convert ticks to seconds */
    skc_channel *channels;
    size_t channel_count;
} skc_anim;

/* A clip ready for the pack: uniformly sampled tracks. The resampler
 * makes float tracks (encodings 1 and 2); the compressor (skc_compress)
 * turns them into quantized ones (encoding 3) whose indices live in the
 * clip's stream, keeps a few as constants and drops those that hold the
 * bind pose. */
typedef struct skc_track {
    uint16_t joint;
    uint8_t kind;     /* enum skp_track_kind */
    uint8_t encoding; /* enum skp_track_encoding */
    float *values;    /* encodings 1, 2: 1 or frame_count values of 3 or 4 floats; else NULL */
    /* encoding 3: value = (base + n) * step, n in 0 .. 2^key_bits - 1 */
    float step;
    int32_t base[4]; /* [3]: four-component rotations only, else 0 */
    uint8_t key_bits;
    uint8_t flags;       /* enum skp_track_flags */
    uint16_t shifts;     /* residual width shifts (SKP_TRACK_SHIFT) */
    uint16_t key_shifts; /* key width shifts (SKP_TRACK_SHIFT) */
} skc_track;

typedef struct skc_clip {
    char *name;
    float duration;
    float sample_rate;
    uint32_t frame_count;
    uint32_t flags;      /* enum skp_clip_flags */
    uint32_t root_joint; /* or SKP_NONE */
    skc_track *tracks;   /* sorted by joint, then kind */
    size_t track_count;
    /* From skc_compress: the quantized tracks' stream (formats/pack.md), or
     * NULL when every track is floats. */
    uint8_t *stream;
    size_t stream_size;
    uint8_t segment_log2;
    float max_error; /* the metric's largest error over the clip, model units */
} skc_clip;

typedef struct skc_meta {
    char *key;
    char *value;
} skc_meta;

/* A signed axis of model space (META "up": "+x" ... "-z"). */
typedef enum skc_axis {
    SKC_AXIS_NONE = 0,
    SKC_AXIS_POS_X = 1,
    SKC_AXIS_NEG_X = 2,
    SKC_AXIS_POS_Y = 3,
    SKC_AXIS_NEG_Y = 4,
    SKC_AXIS_POS_Z = 5,
    SKC_AXIS_NEG_Z = 6
} skc_axis;

/* Where a model's up axis came from (META "up.source"). */
typedef enum skc_up_source {
    SKC_UP_SOURCE_NONE = 0,
    SKC_UP_SOURCE_FILE = 1,   /* the file's own metadata (FBX UpAxis, ...) */
    SKC_UP_SOURCE_FORMAT = 2, /* the format's convention (.x, .bvh, glTF, ...) */
    SKC_UP_SOURCE_GUESS = 3,  /* skc_up_guess, from the skeleton and meshes */
    SKC_UP_SOURCE_OPTION = 4  /* skelconv --up */
} skc_up_source;

typedef struct skc_model {
    skc_joint *joints;
    size_t joint_count;
    skc_mesh *meshes;
    size_t mesh_count;
    skc_material *materials;
    size_t material_count;
    skc_texture *textures;
    size_t texture_count;
    skc_anim *anims;
    size_t anim_count;
    skc_clip *clips;
    size_t clip_count;
    skc_meta *meta;
    size_t meta_count;
    /* The source's up axis in model space and what said so, as the importer
     * found it (NONE when the file and its format say nothing). */
    skc_axis up;
    skc_up_source up_source;
} skc_model;

void skc_model_free(skc_model *model);
/* Release what anim owns and zero it (anim itself is not freed; NULL is
 * accepted). */
void skc_anim_free(skc_anim *anim);

/* Helpers that keep the model's invariants; each returns 0 on success and
 * -1 when out of memory. */
int skc_model_add_meta(skc_model *model, const char *key, const char *value);
int32_t skc_model_find_joint(const skc_model *model, const char *name);
char *skc_strdup(const char *s);

#ifdef __cplusplus
}
#endif

#endif /* SKC_MODEL_H */
