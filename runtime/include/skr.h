/*
 * skr.h - the skelconv runtime: load a pack, sample its clips, pose its
 * skeleton.
 *
 * Overview
 *   A pack (formats/pack.md) holds one character: a skeleton, skinned
 *   meshes, materials, embedded textures and animation clips. The runtime
 *   loads it into one block of memory, checks every byte of it, and offers
 *   plain arrays that point into that block. Work on the data (sampling a
 *   clip, local-to-model conversion) is done by job structs: fill in the
 *   inputs and caller-owned outputs, call *_validate() to learn what is
 *   wrong, or *_run(), which validates first and does nothing on failure.
 *
 * Build
 *   Needs libc, libm, libzstd's decompressor and libmeshoptimizer's
 *   decoders (2.0 mesh streams); never OpenGL, assimp or the converter.
 *   Link the static library `skr`.
 *
 * Lifetime
 *   skr_pack_load_*() returns a pack that owns all the memory every pointer
 *   in it refers to; skr_pack_free() releases it. With
 *   skr_pack_load_into() the caller owns the memory instead, and
 *   skr_pack_free() on such a pack does nothing.
 *
 * Threading
 *   No global or static mutable state. A loaded pack is read-only and may be
 *   shared between threads; jobs write only their outputs.
 *
 * Errors
 *   Every call that can fail returns skr_result. SKR_OK is 0; output
 *   pointers are written only on success. skr_result_str() gives a fixed
 *   message for each code. Code numbers never change.
 */
#ifndef SKR_H
#define SKR_H

#include <stddef.h>
#include <stdint.h>

#include "skelpack.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- results ------------------------------------------------------------ */

typedef enum skr_result {
    SKR_OK = 0,
    SKR_ERR_INVALID_ARGUMENT = 1,  /* NULL where a pointer is needed, bad job field */
    SKR_ERR_OUT_OF_MEMORY = 2,     /* the allocator returned NULL */
    SKR_ERR_IO = 3,                /* a file could not be opened or read */
    SKR_ERR_TRUNCATED = 4,         /* the data ends before the header, table or a section */
    SKR_ERR_BAD_MAGIC = 5,         /* not a pack */
    SKR_ERR_VERSION_TOO_OLD = 6,   /* major version below SKP_VERSION_MAJOR_OLDEST (0) */
    SKR_ERR_VERSION_TOO_NEW = 7,   /* major version above SKP_VERSION_MAJOR */
    SKR_ERR_TABLE_CHECKSUM = 8,    /* the header or section table was altered */
    SKR_ERR_SECTION_CHECKSUM = 9,  /* a section's stored bytes were altered */
    SKR_ERR_DECOMPRESS = 10,       /* zstd refused a section, or its size differs */
    SKR_ERR_CORRUPT_SECTION = 11,  /* a decoded section breaks a rule of the spec */
    SKR_ERR_OUT_OF_RANGE = 12,     /* an offset, index or size points outside its data */
    SKR_ERR_LIMIT_EXCEEDED = 13,   /* a count is above a SKP_MAX_* limit */
    SKR_ERR_TRAILING_BYTES = 14,   /* bytes after the end the header declares */
    SKR_ERR_MISSING_SECTION = 15,  /* a required section is absent, or one appears twice */
    SKR_ERR_BAD_LAYOUT = 16,       /* sections overlap, are misaligned, or padding is not zero */
    SKR_ERR_BUFFER_TOO_SMALL = 17, /* skr_pack_load_into() was given too little memory */
    SKR_RESULT_COUNT
} skr_result;

/* A fixed English message for the code; never NULL. */
const char *skr_result_str(skr_result result);

/* ---- memory ------------------------------------------------------------- */

/* Optional allocator. alloc must return memory aligned for any type (as
 * malloc does); free accepts what alloc returned. NULL means malloc/free. */
typedef struct skr_allocator {
    void *(*alloc)(size_t size, void *user);
    void (*free)(void *ptr, void *user);
    void *user;
} skr_allocator;

/* ---- the loaded pack ---------------------------------------------------- */

typedef struct skr_joint {
    const char *name;
    int32_t parent;       /* -1 for a root, else < this joint's index */
    float translation[3]; /* bind pose, local */
    float rotation[4];    /* x y z w */
    float scale[3];
    float inverse_bind[16]; /* column-major */
} skr_joint;

/* The scalar type of a stream's components. */
typedef enum skr_scalar {
    SKR_SCALAR_INVALID = 0,
    SKR_SCALAR_F32 = 1,
    SKR_SCALAR_U8 = 2,
    SKR_SCALAR_S8 = 3,
    SKR_SCALAR_U16 = 4,
    SKR_SCALAR_S16 = 5,
    SKR_SCALAR_U32 = 6
} skr_scalar;

/* One stream of a mesh as the pack stores it, after any codec: what a
 * renderer uploads as it is (formats/pack.md, MESH). A component's value is
 * offset[c] + scale[c] * v, where v is the stored number as a GPU reads it:
 * a float as it is, an integer divided by its type's maximum when
 * normalized (u16 / 65535, u8 / 255, s8 / 127 and s16 / 32767 clamped to
 * -1), a plain integer otherwise (joints, indices). Identity: offset 0,
 * scale 1. When octahedral is 1, the two components (after offset and
 * scale) are an octahedral unit vector: n = (x, y, 1 - |x| - |y|); if
 * n.z < 0, (n.x, n.y) = ((1 - |y|) * sign(x), (1 - |x|) * sign(y)) with
 * sign(0) = 1; then normalise n. A 1.0 pack's streams are its floats
 * (F32X3 ...), with identity offset and scale. */
typedef struct skr_stream {
    const void *data;     /* count elements, stride bytes each, 16-aligned */
    uint32_t count;       /* vertex_count, or index_count for the indices */
    uint32_t stride;      /* bytes per element */
    uint32_t format;      /* enum skp_stream_format */
    uint32_t scalar;      /* enum skr_scalar */
    uint32_t components;  /* components that carry data (UNORM16X4 positions: 3 of 4) */
    uint32_t normalized;  /* 1: read integers as normalized (see above) */
    uint32_t octahedral;  /* 1: OCT8 / OCT16 normals */
    uint32_t codec;       /* enum skp_stream_codec the pack stored it with */
    uint32_t stored_size; /* bytes of it in the decoded section payload */
    float offset[4];
    float scale[4];
} skr_stream;

/* A mesh in both forms. The float arrays (positions ... indices) are the
 * 1.0 form, which CPU work (skinning, picking) reads; for a 2.0 pack they
 * are decoded from the quantised streams at load time, within the decoded
 * error bounds of formats/pack.md. streams[] (indexed by enum
 * skp_stream_kind) is the form the pack stores, for a renderer. */
typedef struct skr_mesh {
    const char *name;
    uint32_t material; /* index into pack->materials, or SKP_NONE */
    uint32_t flags;    /* enum skp_mesh_flags */
    uint32_t vertex_count;
    uint32_t index_count;
    const float *positions; /* 3 per vertex */
    const float *normals;   /* 3 per vertex */
    const float *uvs;       /* 2 per vertex */
    const uint16_t *joints; /* 4 per vertex */
    const float *weights;   /* 4 per vertex */
    const uint32_t *indices;
    float bounds_min[3];
    float bounds_max[3];
    skr_stream streams[SKP_STREAM_COUNT];
} skr_mesh;

typedef struct skr_material {
    const char *name;
    uint32_t texture; /* index into pack->textures, or SKP_NONE */
    float diffuse[4];
} skr_material;

typedef struct skr_texture {
    const char *name; /* path as written in the source model */
    uint32_t format;  /* enum skp_image_format */
    uint32_t width, height, channels;
    const uint8_t *data; /* the image file's bytes */
    uint32_t size;
} skr_texture;

/* How a track's values are stored is private to the runtime (ozz and ACL
 * keep theirs private too): a program asks for samples (skr_sample_job,
 * skr_track_unpack), never for the bits. */
typedef struct skr_track_data skr_track_data;
typedef struct skr_clip_stream skr_clip_stream;

typedef struct skr_track {
    uint16_t joint;
    uint8_t kind;               /* enum skp_track_kind */
    uint8_t encoding;           /* enum skp_track_encoding: how it is stored */
    const skr_track_data *data; /* private */
} skr_track;

typedef struct skr_clip {
    const char *name;
    float duration;    /* seconds */
    float sample_rate; /* samples per second */
    uint32_t frame_count;
    uint32_t flags;      /* enum skp_clip_flags */
    uint32_t root_joint; /* or SKP_NONE */
    uint32_t track_count;
    const skr_track *tracks;       /* sorted by joint, then kind */
    float max_error;               /* what the writer measured (model units); 0 if lossless */
    uint32_t stream_size;          /* bytes of quantized data (0: every track is floats) */
    const skr_clip_stream *stream; /* private */
} skr_clip;

typedef struct skr_meta {
    const char *key;
    const char *value;
} skr_meta;

/* What the file said about each section, known or not, in file order. */
typedef struct skr_section_info {
    uint32_t tag;
    uint32_t encoding;
    uint64_t offset;
    uint64_t stored_size;
    uint64_t raw_size;
    uint32_t item_count;
    uint32_t known; /* 1 if this reader decoded it, 0 if skipped */
} skr_section_info;

/* A local transform: translation, rotation (unit quaternion x y z w), scale. */
typedef struct skr_transform {
    float translation[3];
    float rotation[4];
    float scale[3];
} skr_transform;

typedef struct skr_pack {
    uint16_t version_major, version_minor;
    uint64_t file_size;

    uint32_t joint_count;
    const skr_joint *joints;
    uint32_t mesh_count;
    const skr_mesh *meshes;
    uint32_t material_count;
    const skr_material *materials;
    uint32_t texture_count;
    const skr_texture *textures;
    uint32_t clip_count;
    const skr_clip *clips;
    uint32_t meta_count;
    const skr_meta *meta;
    uint32_t section_count;
    const skr_section_info *sections;
    /* The joints' bind poses as local transforms (joint_count of them), what
     * skr_pack_bind_pose() copies; NULL in a pack made by hand. */
    const skr_transform *bind_pose;

    /* private: how the pack was allocated */
    skr_allocator allocator;
    int owns_memory;
} skr_pack;

/* Where loading failed, for messages such as "section SKEL: checksum
 * mismatch". Filled on failure when skr_load_desc.report is set (left
 * untouched on success). offset is the header field, table field or padding
 * byte at fault; for a payload rule it is the file offset of the offending
 * field in a raw section, and the section's offset in a zstd section. */
typedef struct skr_load_report {
    uint32_t section_tag;            /* 0 if the failure is not inside a section */
    uint64_t offset;                 /* byte offset in the file where the problem was seen */
    uint16_t file_major, file_minor; /* versions the file claims, once read */
} skr_load_report;

/* Load settings; a zeroed desc means:
 *   allocator NULL -> malloc/free
 *   report    NULL -> no report */
typedef struct skr_load_desc {
    const skr_allocator *allocator;
    skr_load_report *report;
} skr_load_desc;

/* The desc with every zero replaced by its default. desc may be NULL. */
skr_load_desc skr_load_desc_defaults(const skr_load_desc *desc);

/* Validate and load a pack from size bytes at data. data is not kept.
 * On success *out is a pack to release with skr_pack_free().
 * The pack is one allocation from desc->allocator, sized with
 * skr_pack_size() and made only after every check that needs no decoding
 * has passed; nothing is allocated for a file that exceeds a limit. It
 * holds the decoded payloads and, for a 2.0 pack, the decoded mesh streams
 * in both forms (skr_mesh), whose size the section table states
 * (decoded_size). (For
 * compressed sections zstd allocates one decoding context per load, about
 * 100 KB, with malloc, and frees it before returning; SKR_ERR_OUT_OF_MEMORY
 * if that fails.) Unknown sections are checked and listed in
 * pack->sections but not copied.
 * Results: SKR_OK, SKR_ERR_INVALID_ARGUMENT (out NULL, data NULL with a
 * nonzero size, an allocator without alloc or free), SKR_ERR_OUT_OF_MEMORY,
 * and every format error (SKR_ERR_TRUNCATED .. SKR_ERR_BAD_LAYOUT). */
skr_result skr_pack_load_memory(const void *data, size_t size, const skr_load_desc *desc,
                                skr_pack **out);

/* Read the whole file at path and load it as skr_pack_load_memory() does.
 * The file's bytes go to a temporary buffer from the same allocator, freed
 * before returning. Adds SKR_ERR_IO (cannot open, seek or read, or the file
 * changed size while being read). */
skr_result skr_pack_load_file(const char *path, const skr_load_desc *desc, skr_pack **out);

/* Bytes that skr_pack_load_into() needs for this data, computed from the
 * section table's counts and sizes. Runs every check that needs no decoding:
 * header, versions, table checksum, limits, layout and padding, section
 * checksums and zstd frame headers; it never allocates. A later
 * skr_pack_load_into() can then fail only on a payload's contents (or
 * SKR_ERR_DECOMPRESS). Results: as skr_pack_load_memory() except
 * SKR_ERR_OUT_OF_MEMORY, which it returns only when the size does not fit a
 * size_t. */
skr_result skr_pack_size(const void *data, size_t size, size_t *out_size);

/* As skr_pack_load_memory(), but places the pack in buffer, which must be at
 * least skr_pack_size() bytes and aligned to 16; the caller owns it and the
 * pack's pointers point into it. Allocates nothing itself (zstd's decoding
 * context aside, as above). buffer NULL or not 16-aligned is
 * SKR_ERR_INVALID_ARGUMENT. Adds SKR_ERR_BUFFER_TOO_SMALL (after the checks
 * skr_pack_size() runs). On failure buffer holds garbage. */
skr_result skr_pack_load_into(const void *data, size_t size, void *buffer, size_t buffer_size,
                              skr_load_report *report, skr_pack **out);

/* Release a pack from skr_pack_load_memory/_file. NULL is allowed. */
void skr_pack_free(skr_pack *pack);

/* Index of the joint or clip called name, or -1. */
int32_t skr_pack_find_joint(const skr_pack *pack, const char *name);
int32_t skr_pack_find_clip(const skr_pack *pack, const char *name);

/* The samples of clip->tracks[track_index] as floats: frame_count values of
 * 3 floats (translation, scale) or 4 (rotation, a unit quaternion x y z w),
 * exactly what skr_sample_job gives at whole samples; a constant track is
 * repeated. *needed receives the number of floats the track needs (it may
 * be NULL); with out NULL nothing else happens, so a caller can size its
 * buffer first (as cgltf_accessor_unpack_floats does). Results: SKR_OK;
 * SKR_ERR_INVALID_ARGUMENT (pack or clip NULL, clip not one of pack->clips,
 * track_index out of range); SKR_ERR_BUFFER_TOO_SMALL (out_count below the
 * need; nothing written). */
skr_result skr_track_unpack(const skr_pack *pack, const skr_clip *clip, uint32_t track_index,
                            float *out, size_t out_count, size_t *needed);

/* Bits clip->tracks[track_index] takes in the pack: its float values, or,
 * for a quantized track, its key indices, segment headers and residuals in
 * the clip's stream. Results: SKR_OK, or SKR_ERR_INVALID_ARGUMENT when an
 * argument is NULL or the index is out of range. */
skr_result skr_track_stored_bits(const skr_clip *clip, uint32_t track_index, uint64_t *bits);

/* A quantized track's lattice (formats/pack.md, "Quantized tracks"): sample
 * values are (base[c] + n) * step with n in 0 .. 2^key_bits_of[c] - 1 (at
 * most key_bits), for components c < components; rotations store x y z (w >= 0 rebuilt) or, with
 * 4 components, x y z w, relative to the joint's bind rotation when
 * relative_to_bind is 1. */
typedef struct skr_track_lattice {
    float step;
    int32_t base[4];
    uint32_t key_bits;
    uint32_t components; /* 3, or 4 */
    uint32_t relative_to_bind;
    uint32_t width_shift[4]; /* 2.1: a component's residuals take max(0, w - this) bits of the
                                header's w; 0 past components */
    uint32_t key_bits_of[4]; /* 2.1: bits of each component's indices (key_bits less its key
                                shift); 0 past components */
} skr_track_lattice;

/* The lattice of clip->tracks[track_index] into *out. Results: SKR_OK, or
 * SKR_ERR_INVALID_ARGUMENT when an argument is NULL, the index is out of
 * range or the track is not quantized. */
skr_result skr_track_quantization(const skr_clip *clip, uint32_t track_index,
                                  skr_track_lattice *out);

/* The octahedral decode of skr_stream (OCT8, OCT16 normals): (x, y), each
 * in [-1, 1], to a unit vector in out. */
void skr_oct_decode(float x, float y, float out[3]);

/* Tag as four characters and a NUL, e.g. "SKEL"; bytes outside printable
 * ASCII become '?'. */
void skr_tag_str(uint32_t tag, char out[5]);

/* CRC-32 (ISO-HDLC: reflected 0xEDB88320, init and xorout 0xFFFFFFFF), the
 * checksum the format uses. Pass 0 as crc to start; chain by passing the
 * previous result. */
uint32_t skr_crc32(uint32_t crc, const void *data, size_t size);

/* ---- poses and jobs ----------------------------------------------------- */

typedef enum skr_wrap {
    SKR_WRAP_DEFAULT = 0, /* the clip's own flag: loop if SKP_CLIP_LOOP, else clamp */
    SKR_WRAP_CLAMP = 1,   /* times outside [0, duration] use the first or last sample */
    SKR_WRAP_LOOP = 2     /* time is taken modulo duration */
} skr_wrap;

/* Sample a clip at one time into local transforms, one per joint.
 * Between samples rotations are interpolated along the shortest arc
 * (normalised lerp), translations and scales linearly. Joints and kinds
 * without a track take the bind pose of pack->joints. Sample i lies at
 * i / sample_rate; with LOOP the time is wrapped into [0, duration)
 * (negative times too; a clip of duration 0 always gives sample 0), so the
 * time duration gives sample 0. Costs the same at any time, in any order;
 * no state is kept between runs.
 * _validate() rejects (SKR_ERR_INVALID_ARGUMENT): pack, clip or output NULL;
 * clip not one of pack->clips; output_count < pack->joint_count; time not
 * finite; wrap not a skr_wrap. */
typedef struct skr_sample_job {
    const skr_pack *pack;
    const skr_clip *clip;
    float time; /* seconds */
    skr_wrap wrap;
    skr_transform *output; /* caller-owned, output_count entries */
    uint32_t output_count;
} skr_sample_job;

skr_result skr_sample_job_validate(const skr_sample_job *job);
skr_result skr_sample_job_run(const skr_sample_job *job);

/* Fill output with the bind pose of pack (output_count >= joint_count).
 * SKR_ERR_INVALID_ARGUMENT when pack or output is NULL or output_count is
 * too small. */
skr_result skr_pack_bind_pose(const skr_pack *pack, skr_transform *output, uint32_t output_count);

/* Local transforms to model-space matrices (column-major, 16 floats per
 * joint): model[i] = model[parent[i]] * local[i].
 * _validate() rejects (SKR_ERR_INVALID_ARGUMENT): pack, local or output NULL;
 * local_count or output_count < pack->joint_count; pack->joints NULL with
 * joints; a joint whose parent is neither -1 nor below its own index (only
 * a hand-made skr_pack can have that, a loaded one never does). */
typedef struct skr_model_job {
    const skr_pack *pack;
    const skr_transform *local;
    uint32_t local_count;
    float *output; /* caller-owned, 16 * output_count floats */
    uint32_t output_count;
} skr_model_job;

skr_result skr_model_job_validate(const skr_model_job *job);
skr_result skr_model_job_run(const skr_model_job *job);

#ifdef __cplusplus
}
#endif

#endif /* SKR_H */
