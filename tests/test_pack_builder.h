/*
 * test_pack_builder.h - a small, test-only pack writer.
 *
 * Tests build packs in memory, break them in precise ways and feed them to
 * the reader. Payloads are kept raw in the builder; tpb_assemble() lays the
 * file out, compresses zstd sections and fills in every checksum, so a test
 * that edits a payload gets a file whose checksums still pass and that only
 * the semantic checks can reject. tpb_entry_set() rewrites a table entry of
 * an assembled file and recomputes the table checksum.
 *
 * This is deliberately independent of the converter's writer: the reader
 * is tested against the spec, not against another implementation of it.
 */
#ifndef TEST_PACK_BUILDER_H
#define TEST_PACK_BUILDER_H

#include <stddef.h>
#include <stdint.h>

#include "skr.h"

typedef struct tpb_buf {
    uint8_t *data;
    size_t size, cap;
} tpb_buf;

void tpb_buf_put(tpb_buf *b, const void *data, size_t size);
void tpb_buf_zeros(tpb_buf *b, size_t size);
/* Zero-pads to a multiple of 16 and returns the new size. */
size_t tpb_buf_align(tpb_buf *b);
void tpb_buf_free(tpb_buf *b);

#define TPB_MAX_SECTIONS 16

typedef struct tpb_section {
    uint32_t tag;
    uint32_t encoding;   /* SKP_ENCODING_RAW or _ZSTD (others stored raw) */
    uint32_t item_count; /* written to the table as is */
    uint32_t aux_count;
    uint32_t decoded_size; /* written to the table as is */
    tpb_buf payload;       /* decoded bytes */
} tpb_section;

typedef struct tpb_pack {
    uint16_t version_major, version_minor;
    uint32_t section_count;
    tpb_section sections[TPB_MAX_SECTIONS];
} tpb_pack;

tpb_section *tpb_add(tpb_pack *p, uint32_t tag, uint32_t encoding);
tpb_section *tpb_find(tpb_pack *p, uint32_t tag);
void tpb_remove(tpb_pack *p, uint32_t tag);
/* Deep copy; free both with tpb_pack_free(). */
void tpb_pack_copy(tpb_pack *dst, const tpb_pack *src);
void tpb_pack_free(tpb_pack *p);
/* Pointer to byte offset of the section's raw payload (aborts if absent
 * or out of range, so a broken test cannot pass by accident). */
void *tpb_at(tpb_pack *p, uint32_t tag, size_t offset);

/* The whole file in one malloc of exactly *size bytes. */
uint8_t *tpb_assemble(const tpb_pack *p, size_t *size);

/* Section table editing on an assembled file. */
skp_section_entry tpb_entry_get(const uint8_t *file, uint32_t index);
void tpb_entry_set(uint8_t *file, uint32_t index, const skp_section_entry *e);
void tpb_fix_table_checksum(uint8_t *file);

/* ---- the sample character ----------------------------------------------
 * Three joints root <- spine <- head, one quad mesh, one material, one
 * texture blob, two clips ("walk": looping, 5 samples at 4 Hz, uniform and
 * constant tracks; "idle": one sample, no loop) and two meta pairs. */

typedef struct tpb_options {
    uint32_t encoding;           /* 0: RAW */
    uint32_t extra_record_bytes; /* appended to every record, as a newer minor might */
    /* 1: the mesh in the 2.0 quantised formats (UNORM16X4, OCT8, UNORM16X2,
     * U8X4, UNORM8X4, U16), uncoded, quantised here independently of the
     * converter; 2: the same, every stream with its meshopt codec (encoded
     * here with meshoptimizer, to craft inputs for the reader); 0: its
     * streams in the 1.0 formats. */
    int quantized_mesh;
} tpb_options;

void tpb_make_sample(tpb_pack *p, const tpb_options *opt);

#define TPB_JOINT_COUNT 3
#define TPB_VERTEX_COUNT 4
#define TPB_INDEX_COUNT 6
#define TPB_TEXTURE_BYTES 37
#define TPB_WALK_FRAMES 5
#define TPB_WALK_TRACKS 4

extern const char *const tpb_joint_names[TPB_JOINT_COUNT];
extern const int32_t tpb_joint_parents[TPB_JOINT_COUNT];
extern const float tpb_joint_t[TPB_JOINT_COUNT][3];
extern const float tpb_joint_r[TPB_JOINT_COUNT][4];
extern const float tpb_joint_s[TPB_JOINT_COUNT][3];

extern const char *const tpb_mesh_name;
extern const float tpb_positions[TPB_VERTEX_COUNT][3];
extern const float tpb_normals[TPB_VERTEX_COUNT][3];
extern const float tpb_uvs[TPB_VERTEX_COUNT][2];
extern const uint16_t tpb_joints[TPB_VERTEX_COUNT][4];
extern const float tpb_weights[TPB_VERTEX_COUNT][4];
extern const uint32_t tpb_indices[TPB_INDEX_COUNT];
/* What quantized_mesh stores, and what it decodes to (the bounds are
 * (0 0 0)..(1 2 0), the uv range (0 0)..(1 1); the weights 0.5 0.5 become
 * 128 127, 0.75 0.25 become 191 64). */
extern const uint16_t tpb_q_positions[TPB_VERTEX_COUNT][4];
extern const uint16_t tpb_q_uvs[TPB_VERTEX_COUNT][2];
extern const uint8_t tpb_q_weights[TPB_VERTEX_COUNT][4];
#define TPB_Q_DECODED_SIZE 256u  /* decoded_size of the quantised MESH */
#define TPB_QM_DECODED_SIZE 368u /* ... with meshopt codecs (+ the stored forms) */

extern const char *const tpb_material_name;
extern const float tpb_diffuse[4];
extern const char *const tpb_texture_name;
extern const uint8_t tpb_texture_bytes[TPB_TEXTURE_BYTES];

/* walk: tracks (0,T,uniform) (1,R,uniform) (1,S,constant) (2,R,constant).
 * Spine rotations turn about Z by 0, 30, 60, 90, 120 degrees; sample 2 is
 * stored negated, so only shortest-arc interpolation gets 45 degrees
 * halfway between samples 1 and 2. */
extern const float tpb_walk_root_t[TPB_WALK_FRAMES][3];
extern const float tpb_walk_spine_r[TPB_WALK_FRAMES][4];
extern const float tpb_walk_spine_s[3];
extern const float tpb_walk_head_r[4];
/* idle: one track (2,T,constant). */
extern const float tpb_idle_head_t[3];

/* ---- skeletons and clips from arrays -----------------------------------
 * A pack with STRS, SKEL and CLIP only (version SKP_VERSION_MAJOR), for
 * sampling, root-motion and bench packs. Track values are frame_count
 * values (encodings 2 and 3) or one value (encoding 1), 3 floats, or 4 for
 * a rotation. A quantized track (encoding 3) is coded here from the spec,
 * independently of the converter's encoder: per component the lattice index
 * n = round(v / step) - base, base = the smallest round(v / step); a
 * rotation stores x y z of the quaternion made w >= 0 (first turned into
 * the joint's bind frame when relative is set); each segment is coded in
 * levels mode with exact residuals or, with keys_mode, with every frame a
 * key. So every sample the reader gives is the track's lattice point,
 * tpb_lattice_value() below. A clip's stream is made only when it has a
 * quantized track. */
typedef struct tpb_joint_desc {
    const char *name;
    int32_t parent;
    float t[3], r[4], s[3];
} tpb_joint_desc;

typedef struct tpb_track_desc {
    uint16_t joint;
    uint8_t kind;     /* enum skp_track_kind */
    uint8_t encoding; /* enum skp_track_encoding */
    const float *values;
    int relative;    /* quantized rotation: relative to the bind rotation */
    int four;        /* quantized rotation: four components, sign kept continuous */
    uint32_t shifts; /* quantized (2.1): residual width shifts, as skp_track's */
    int tight_keys;  /* quantized (2.1): each component's key bits the least that hold its
                        indices (key shifts) */
} tpb_track_desc;

typedef struct tpb_clip_desc {
    const char *name;
    float duration, sample_rate;
    uint32_t frame_count, flags, root_joint;
    const tpb_track_desc *tracks;
    uint32_t track_count;
    float step;            /* quantized tracks' lattice step */
    uint32_t segment_log2; /* 0: 3 */
    int keys_mode;         /* segments in keys mode, every frame a key */
    int short_end;         /* 2.1: the last segment ends at the last frame (clip flag bit 1) */
    int closing;           /* 2.2: the last key coded against the first (clip flag bit 2), on
                              every track but every third (slots 2, 5, ...) */
} tpb_clip_desc;

void tpb_make_clips(tpb_pack *p, const tpb_joint_desc *joints, uint32_t joint_count,
                    const tpb_clip_desc *clips, uint32_t clip_count);

/* Rewrites p's CLIP section (2.2) with the compact track table instead of
 * track records, written here from the spec (formats/pack.md, "The compact
 * track table"), independently of the converter's writer: the same clips,
 * tracks and values, the blobs moved as one block to just after the table
 * (every stream and data offset moved with them). A pack without CLIP, or
 * without tracks, is left as it is. */
void tpb_compact_tracks(tpb_pack *p);

/* tpb_assemble() and skr_pack_load_memory(); aborts if the pack does not
 * load. Free with skr_pack_free(). */
skr_pack *tpb_load(const tpb_pack *p);

/* tpb_make_clips() and tpb_load(): the loaded pack. */
skr_pack *tpb_load_clips(const tpb_joint_desc *joints, uint32_t joint_count,
                         const tpb_clip_desc *clips, uint32_t clip_count);

/* The sample the reader gives at frame f of the quantized track td (of a
 * clip with this step, and bind rotation bind): its lattice point. */
void tpb_lattice_value(const tpb_track_desc *td, uint32_t f, float step, const float bind[4],
                       float out[4]);

/* ---- a skinned tube ----------------------------------------------------
 * Two joints, "base" at the origin and "twist" halfway along the tube's
 * axis; a tube (open ends) of rings x sides vertices along that axis from
 * the origin to length, its radius going from radius at the base to
 * radius_top at the end (so that a picture shows which end is which); the
 * weights go linearly from base to twist over the middle 40% of the
 * length, half and half at the middle ring. One material of a flat colour,
 * no texture. One clip "twist" (1 s, 2 samples, looping) in which "twist"
 * turns by twist_degrees about the axis for the whole clip: linear-blend
 * skinning pinches the middle ring to cos(twist / 2) of its radius, dual
 * quaternions keep it. META holds "converter" and, when up is not NULL,
 * "up". */
typedef struct tpb_tube_options {
    int axis;              /* model axis of the tube: 0 x, 1 y, 2 z */
    int negative;          /* 1: along -axis */
    const char *up;        /* META "up", or NULL for none */
    float length;          /* 0: 2 */
    float radius;          /* 0: 0.25 */
    float radius_top;      /* 0: radius */
    float twist_degrees;   /* of the clip */
    uint32_t rings, sides; /* 0: 21 rings, 24 sides */
} tpb_tube_options;

void tpb_make_tube(tpb_pack *p, const tpb_tube_options *opt);

#endif /* TEST_PACK_BUILDER_H */
