/*
 * skelpack.h - on-disk layout of a skelconv pack, format version 2.0 (and
 * what a reader needs to read 1.0).
 *
 * This header is the machine-readable half of formats/pack.md, which is
 * normative: where the two disagree, fix the header. Both the writer
 * (tools/skelconv) and the reader (runtime/) include this file and nothing
 * else redefines these structures.
 *
 * All values are little-endian. Every record size below is pinned by a
 * static assertion; a record may grow in a later minor version (the payload
 * header says how large each record is), never shrink.
 *
 * File layout:
 *
 *     skp_file_header                       32 bytes
 *     skp_section_entry[section_count]      48 bytes each
 *     zero padding to a multiple of 16
 *     section 0 stored bytes, zero padding to a multiple of 16
 *     section 1 ...
 *
 * Every byte of a valid file is covered: the header and section table by
 * table_checksum, each section by its own checksum, padding by being zero.
 */
#ifndef SKELPACK_H
#define SKELPACK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- identification ---------------------------------------------------- */

/* 8 bytes. The high first byte and the trailing newline catch transfers that
 * strip the top bit or rewrite line endings, as PNG's signature does. */
#define SKP_MAGIC "\x89SKPACK\n"
#define SKP_MAGIC_SIZE 8

/* The version a writer writes. A reader reads every major version from
 * SKP_VERSION_MAJOR_OLDEST to SKP_VERSION_MAJOR; version 1 files use only
 * the encodings version 1 defined (formats/pack.md, "Compatibility"). */
#define SKP_VERSION_MAJOR 2
#define SKP_VERSION_MINOR 2
#define SKP_VERSION_MAJOR_OLDEST 1

/* Section tags are four ASCII characters read as a little-endian uint32. */
#define SKP_TAG(a, b, c, d)                                                                        \
    ((uint32_t)(uint8_t)(a) | ((uint32_t)(uint8_t)(b) << 8) | ((uint32_t)(uint8_t)(c) << 16) |     \
     ((uint32_t)(uint8_t)(d) << 24))

#define SKP_TAG_STRINGS SKP_TAG('S', 'T', 'R', 'S')
#define SKP_TAG_META SKP_TAG('M', 'E', 'T', 'A')
#define SKP_TAG_SKELETON SKP_TAG('S', 'K', 'E', 'L')
#define SKP_TAG_MESHES SKP_TAG('M', 'E', 'S', 'H')
#define SKP_TAG_MATERIALS SKP_TAG('M', 'A', 'T', 'L')
#define SKP_TAG_TEXTURES SKP_TAG('T', 'E', 'X', 'S')
#define SKP_TAG_CLIPS SKP_TAG('C', 'L', 'I', 'P')

/* Section and blob alignment, in bytes, within the file and within a
 * decompressed payload. */
#define SKP_ALIGN 16

/* "No index" in any uint32 index field. */
#define SKP_NONE 0xFFFFFFFFu

/* ---- hard limits ---------------------------------------------------------
 * A reader refuses a file that exceeds any of these before it allocates;
 * a writer refuses to produce one. */
#define SKP_MAX_SECTIONS 64u
#define SKP_MAX_SECTION_BYTES (1u << 30) /* raw or stored size of one section */
#define SKP_MAX_STRING_BYTES (16u << 20) /* whole string table */
#define SKP_MAX_JOINTS 4096u
#define SKP_MAX_MESHES 1024u
#define SKP_MAX_VERTICES (1u << 24) /* per mesh */
#define SKP_MAX_INDICES (3u << 24)  /* per mesh */
#define SKP_MAX_MATERIALS 1024u
#define SKP_MAX_TEXTURES 256u
#define SKP_MAX_TEXTURE_BYTES (64u << 20) /* one embedded image */
#define SKP_MAX_TEXTURE_SIZE 16384u       /* width or height in pixels */
#define SKP_MAX_CLIPS 4096u
#define SKP_MAX_TRACKS (1u << 20) /* all clips together */
#define SKP_MAX_FRAMES (1u << 20) /* per clip */
#define SKP_MAX_META 256u
#define SKP_MAX_INFLUENCES 4u /* joint influences per vertex */
/* A section entry's decoded_size (2.0): at most this, and at most
 * SKP_MAX_DECODE_RATIO times the section's stored bytes. */
#define SKP_MAX_DECODED_BYTES (1u << 31)
#define SKP_MAX_DECODE_RATIO 4096u

/* ---- file header and section table ------------------------------------- */

typedef struct skp_file_header {
    uint8_t magic[SKP_MAGIC_SIZE]; /* SKP_MAGIC */
    uint16_t version_major;        /* a reader refuses a larger major */
    uint16_t version_minor;        /* a larger minor loads; unknown sections are skipped */
    uint32_t section_count;        /* 1 .. SKP_MAX_SECTIONS */
    uint32_t table_checksum;       /* CRC-32 of this header (this field as 0) and the table */
    uint32_t flags;                /* 0 in versions 1 and 2 */
    uint64_t file_size;            /* exact size of the file; trailing bytes are an error */
} skp_file_header;

enum skp_encoding {
    SKP_ENCODING_INVALID = 0,
    SKP_ENCODING_RAW = 1, /* stored bytes are the payload */
    SKP_ENCODING_ZSTD = 2 /* stored bytes are one zstd frame holding the payload */
};

typedef struct skp_section_entry {
    uint32_t tag;         /* SKP_TAG_* */
    uint32_t encoding;    /* enum skp_encoding */
    uint64_t offset;      /* from the start of the file; multiple of SKP_ALIGN */
    uint64_t stored_size; /* bytes in the file */
    uint64_t raw_size;    /* bytes of the payload after decoding */
    uint32_t checksum;    /* CRC-32 of the stored bytes */
    uint32_t item_count;  /* records in the section (see each section) */
    uint32_t aux_count;   /* secondary records (tracks for CLIP), else 0 */
    /* 2.0: bytes the section's encoded streams decode to beyond raw_size, as
     * the section defines (MESH only; see SKP_MESH_* below), else 0; at most
     * SKP_MAX_DECODED_BYTES and SKP_MAX_DECODE_RATIO * stored_size. 1.0:
     * reserved, 0. */
    uint32_t decoded_size;
} skp_section_entry;

/* ---- payloads ------------------------------------------------------------
 * Every payload except STRS starts with this header. Records follow at byte
 * 16, then the auxiliary records, then data blobs. Blob offsets in records
 * are byte offsets from the start of the payload, multiples of SKP_ALIGN.
 * count and aux_count equal the section entry's item_count and aux_count.
 */
typedef struct skp_payload_header {
    uint32_t count;           /* records */
    uint32_t record_size;     /* >= sizeof the record in this header, multiple of 4 */
    uint32_t aux_count;       /* auxiliary records */
    uint32_t aux_record_size; /* >= sizeof the auxiliary record, multiple of 4; 0 if none */
} skp_payload_header;

/* STRS: the string table, no payload header. UTF-8 strings, each ended by a
 * NUL. The first byte is NUL, so string offset 0 is the empty string.
 * Strings are referenced by byte offset; every reference must point at the
 * start of a string inside the table. item_count is 0. */

/* META: key/value pairs of strings, in the order written. Keys used by
 * skelconv: "converter", "source", "anim", "option". */
typedef struct skp_meta {
    uint32_t key;   /* string offset */
    uint32_t value; /* string offset */
} skp_meta;

/* SKEL: joints in topological order (a parent comes before its children). */
typedef struct skp_joint {
    uint32_t name;          /* string offset, unique in the skeleton */
    int32_t parent;         /* -1 for a root, else < this joint's index */
    float translation[3];   /* bind pose, local to the parent */
    float rotation[4];      /* bind pose, unit quaternion x, y, z, w */
    float scale[3];         /* bind pose */
    float inverse_bind[16]; /* column-major; model space -> joint space; row 3 is 0 0 0 1 */
} skp_joint;

/* MESH: triangle lists. Each stream is a blob of vertex_count elements
 * (indices: index_count). In a 1.0 file a record is the first 72 bytes
 * below and every stream is in its 1.0 format, uncoded; in a 2.0 file a
 * record is at least sizeof(skp_mesh) and streams[] says how each blob is
 * stored. */
enum skp_mesh_flags {
    SKP_MESH_HAS_UVS = 1u << 0 /* uvs hold texture coordinates; else they are 0 */
};

/* The order of skp_mesh's blob fields and of streams[]. */
enum skp_stream_kind {
    SKP_STREAM_POSITIONS = 0,
    SKP_STREAM_NORMALS = 1,
    SKP_STREAM_UVS = 2,
    SKP_STREAM_JOINTS = 3,
    SKP_STREAM_WEIGHTS = 4,
    SKP_STREAM_INDICES = 5,
    SKP_STREAM_COUNT = 6
};

/* What one element of a stream is (formats/pack.md, MESH). The 1.0 formats
 * come first; each stream allows its 1.0 format and the 2.0 ones named. */
enum skp_stream_format {
    SKP_FORMAT_INVALID = 0,
    SKP_FORMAT_F32X3 = 1,     /* 12 B: positions, normals (1.0) */
    SKP_FORMAT_F32X2 = 2,     /* 8 B: uvs (1.0) */
    SKP_FORMAT_U16X4 = 3,     /* 8 B: joints (1.0) */
    SKP_FORMAT_F32X4 = 4,     /* 16 B: weights (1.0) */
    SKP_FORMAT_U32 = 5,       /* 4 B: indices (1.0) */
    SKP_FORMAT_UNORM16X4 = 6, /* 8 B: positions in bounds_min..bounds_max, 4th 0 (2.0) */
    SKP_FORMAT_OCT8 = 7,      /* 4 B: normals, octahedral snorm8 x y, 2 zero bytes (2.0) */
    SKP_FORMAT_OCT16 = 8,     /* 4 B: normals, octahedral snorm16 x y (2.0) */
    SKP_FORMAT_UNORM16X2 = 9, /* 4 B: uvs in uv_min..uv_max (2.0) */
    SKP_FORMAT_U8X4 = 10,     /* 4 B: joints (2.0) */
    SKP_FORMAT_UNORM8X4 = 11, /* 4 B: weights / 255, summing to exactly 255 (2.0) */
    SKP_FORMAT_U16 = 12,      /* 2 B: indices, vertex_count <= 65536 (2.0) */
    SKP_FORMAT_COUNT = 13
};

/* How a stream's blob holds its elements (2.0). */
enum skp_stream_codec {
    SKP_CODEC_INVALID = 0,
    SKP_CODEC_NONE = 1,           /* the elements as they are */
    SKP_CODEC_MESHOPT_VERTEX = 2, /* meshoptimizer vertex buffer encoding v0 (vertex streams) */
    SKP_CODEC_MESHOPT_INDEX = 3   /* meshoptimizer index buffer encoding v0/v1 (indices) */
};

typedef struct skp_stream {
    uint8_t format;    /* enum skp_stream_format */
    uint8_t codec;     /* enum skp_stream_codec */
    uint16_t reserved; /* 0 */
    uint32_t size;     /* bytes of the blob; codec NONE: count * element size */
} skp_stream;

typedef struct skp_mesh {
    uint32_t name;         /* string offset */
    uint32_t material;     /* index into MATL, or SKP_NONE */
    uint32_t vertex_count; /* 1 .. SKP_MAX_VERTICES */
    uint32_t index_count;  /* multiple of 3, 3 .. SKP_MAX_INDICES */
    uint32_t flags;        /* enum skp_mesh_flags */
    uint32_t positions;    /* blob: bind pose, model space */
    uint32_t normals;      /* blob: unit length */
    uint32_t uvs;          /* blob: origin top-left (v down) */
    uint32_t joints;       /* blob: indices into SKEL */
    uint32_t weights;      /* blob: >= 0, sum to 1 (1e-3) */
    uint32_t indices;      /* blob: each < vertex_count */
    uint32_t reserved;     /* 0 */
    float bounds_min[3];   /* of positions */
    float bounds_max[3];
    /* ---- 2.0 ---- */
    skp_stream streams[SKP_STREAM_COUNT]; /* indexed by enum skp_stream_kind */
    float uv_min[2];                      /* range of a UNORM16X2 uvs stream */
    float uv_max[2];
} skp_mesh;

/* Bytes of a 1.0 mesh record. */
#define SKP_MESH_RECORD_SIZE_1 72u

/* MATL */
typedef struct skp_material {
    uint32_t name;     /* string offset */
    uint32_t texture;  /* diffuse texture, index into TEXS, or SKP_NONE */
    float diffuse[4];  /* linear RGBA, each 0..1 */
    uint32_t flags;    /* 0 */
    uint32_t reserved; /* 0 */
} skp_material;

/* TEXS: images embedded as the original file bytes. */
enum skp_image_format {
    SKP_IMAGE_INVALID = 0,
    SKP_IMAGE_PNG = 1,
    SKP_IMAGE_JPEG = 2,
    SKP_IMAGE_OTHER = 3 /* another format stb_image decodes (BMP, TGA, ...) */
};

typedef struct skp_texture {
    uint32_t name;   /* string offset: the path as written in the source file */
    uint32_t format; /* enum skp_image_format */
    uint32_t width;  /* 1 .. SKP_MAX_TEXTURE_SIZE, as decoded at bake time */
    uint32_t height;
    uint32_t channels; /* 1 .. 4, as stored in the image */
    uint32_t data;     /* blob: the image file's bytes */
    uint32_t size;     /* bytes in the blob, 1 .. SKP_MAX_TEXTURE_BYTES */
    uint32_t reserved; /* 0 */
} skp_texture;

/* CLIP: records are clips, auxiliary records are tracks. A clip's tracks are
 * tracks[first_track .. first_track + track_count), sorted by joint then
 * kind, at most one per (joint, kind). A joint/kind without a track keeps
 * the bind pose. Sample i of a clip lies at time i / sample_rate seconds;
 * (frame_count - 1) / sample_rate equals duration to float precision. */
enum skp_clip_flags {
    SKP_CLIP_LOOP = 1u << 0,       /* meant to loop */
    SKP_CLIP_SHORT_END = 1u << 1,  /* 2.1: the last segment ends at the last frame */
    SKP_CLIP_CLOSING_KEY = 1u << 2 /* 2.2: the last key may be coded against the first */
};

typedef struct skp_clip {
    uint32_t name;        /* string offset, unique among clips */
    float duration;       /* seconds, >= 0, finite */
    float sample_rate;    /* samples per second, > 0, finite */
    uint32_t frame_count; /* 1 .. SKP_MAX_FRAMES */
    uint32_t first_track; /* index into the track records */
    uint32_t track_count;
    uint32_t root_joint; /* joint whose translation is root motion, or SKP_NONE */
    uint32_t flags;      /* enum skp_clip_flags */
    /* 2.0 (a version 1 record ends here, at 32 bytes) */
    uint32_t stream;      /* blob: the quantized tracks (pack.md), or 0 without any */
    uint32_t stream_size; /* bytes of the blob, its 8 closing zero bytes included */
    uint8_t segment_log2; /* 1 .. SKP_MAX_SEGMENT_LOG2 with a stream, else 0 */
    uint8_t reserved0[3];
    float max_error; /* the writer's measured error, model units; informational */
} skp_clip;

/* A version 1 clip record is the first 32 bytes of skp_clip. */
#define SKP_CLIP_V1_SIZE 32u

enum skp_track_kind {
    SKP_TRACK_INVALID = 0,
    SKP_TRACK_TRANSLATION = 1, /* 3 floats per value */
    SKP_TRACK_ROTATION = 2,    /* 4 floats per value: unit quaternion x, y, z, w */
    SKP_TRACK_SCALE = 3        /* 3 floats per value */
};

enum skp_track_encoding {
    SKP_TRACK_ENCODING_INVALID = 0,
    SKP_TRACK_CONSTANT = 1, /* one value for the whole clip */
    SKP_TRACK_UNIFORM = 2,  /* frame_count values, one per sample */
    SKP_TRACK_QUANTIZED = 3 /* 2.0: lattice indices in the clip's stream */
};

enum skp_track_flags {
    SKP_TRACK_RELATIVE_TO_BIND = 1u << 0, /* quantized rotation: bind * stored */
    SKP_TRACK_FOUR_COMPONENTS = 1u << 1   /* quantized rotation: x y z w stored, w not rebuilt */
};

typedef struct skp_track {
    uint16_t joint;   /* index into SKEL */
    uint8_t kind;     /* enum skp_track_kind */
    uint8_t encoding; /* enum skp_track_encoding */
    union {
        uint32_t data;       /* encodings 1, 2: blob of float values */
        uint32_t key_shifts; /* 2.1, quantized: component c's key width shift in bits 4c .. 4c + 3
                                (SKP_TRACK_SHIFT); 0 before 2.1 */
    };
    /* 2.0 (a version 1 record ends here, at 8 bytes) */
    float step;       /* quantized: lattice step, > 0 */
    int32_t base[4];  /* quantized: value = (base + n) * step, |base| <= 2^24; [3] only with
                         SKP_TRACK_FOUR_COMPONENTS, else 0 */
    uint8_t key_bits; /* quantized: bits of a lattice index n, 0 .. 24 */
    uint8_t flags;    /* enum skp_track_flags */
    uint16_t shifts;  /* 2.1, quantized: component c's residual width shift in bits 4c .. 4c + 3
                         (SKP_TRACK_SHIFT); else 0, and 0 before 2.1 */
} skp_track;

/* Component c's residual width shift (shifts): its residuals take max(0, w
 * - shift) bits where the segment header says w; or its key width shift
 * (key_shifts): its indices take max(0, key_bits - shift) bits. */
#define SKP_TRACK_SHIFT(shifts, c) (((uint32_t)(shifts) >> (4u * (uint32_t)(c))) & 15u)
#define SKP_MAX_WIDTH_SHIFT 15u
/* The first minor version of major 2 with width shifts, key shifts and clip
 * flag bit 1 (SKP_CLIP_SHORT_END). */
#define SKP_VERSION_MINOR_SHIFTS 1

/* 2.2: the compact track table (formats/pack.md, "The compact track
 * table"): a CLIP payload header with aux_record_size 0 and tracks keeps
 * them as columns after the clip records. Each track takes at least
 * SKP_TRACK_TABLE_MIN_BYTES there (its joint and kind entries); a varint is
 * at most SKP_VARINT_MAX_BYTES long. */
#define SKP_VERSION_MINOR_TRACK_TABLE 2
#define SKP_TRACK_TABLE_MIN_BYTES 2u
#define SKP_VARINT_MAX_BYTES 5u
/* The kind column's byte: kind, encoding and flags of one track. */
#define SKP_TRACK_TABLE_KIND(kind, encoding, flags)                                                \
    ((uint8_t)((uint32_t)(kind) | ((uint32_t)(encoding) << 2) | ((uint32_t)(flags) << 4)))
#define SKP_TRACK_TABLE_KIND_OF(b) ((uint32_t)(b)&3u)
#define SKP_TRACK_TABLE_ENCODING_OF(b) (((uint32_t)(b) >> 2) & 3u)
#define SKP_TRACK_TABLE_FLAGS_OF(b) (((uint32_t)(b) >> 4) & 3u)
#define SKP_TRACK_TABLE_RESERVED_BITS 0xC0u

/* 2.2, clip flag bit 2 (SKP_CLIP_CLOSING_KEY): the stream's closing widths,
 * one byte per quantized track, 0 .. SKP_MAX_RESIDUAL_BITS, padded to a
 * multiple of 4 bytes. */
#define SKP_VERSION_MINOR_CLOSING_KEY 2
#define SKP_CLOSING_WIDTHS_BYTES(quantized) (((quantized) + 3u) / 4u * 4u)

/* A version 1 track record is the first 8 bytes of skp_track. */
#define SKP_TRACK_V1_SIZE 8u

/* Quantized streams (formats/pack.md, "Quantized tracks"). */
#define SKP_MAX_SEGMENT_LOG2 5u   /* segments of 2 .. 32 frames */
#define SKP_MAX_KEY_BITS 24u      /* bits of a lattice index */
#define SKP_MAX_RESIDUAL_BITS 25u /* bits of one residual */
#define SKP_MAX_LATTICE_BASE (1 << 24)
#define SKP_STREAM_TAIL 8u /* zero bytes that end a stream */
/* Header bytes of one track in one segment block, for segment_log2 g. */
#define SKP_SEGMENT_HEADER_BYTES(g)                                                                \
    ((1u + (5u * (g) > 4u + (1u << (g)) ? 5u * (g) : 4u + (1u << (g))) + 7u) / 8u)

/* ---- record sizes are part of the format -------------------------------- */
#if defined(__cplusplus)
#define SKP_STATIC_ASSERT(c, m) static_assert(c, m)
#else
#define SKP_STATIC_ASSERT(c, m) _Static_assert(c, m)
#endif
SKP_STATIC_ASSERT(sizeof(skp_file_header) == 32, "skp_file_header is 32 bytes");
SKP_STATIC_ASSERT(sizeof(skp_section_entry) == 48, "skp_section_entry is 48 bytes");
SKP_STATIC_ASSERT(sizeof(skp_payload_header) == 16, "skp_payload_header is 16 bytes");
SKP_STATIC_ASSERT(sizeof(skp_meta) == 8, "skp_meta is 8 bytes");
SKP_STATIC_ASSERT(sizeof(skp_joint) == 112, "skp_joint is 112 bytes");
SKP_STATIC_ASSERT(sizeof(skp_stream) == 8, "skp_stream is 8 bytes");
SKP_STATIC_ASSERT(sizeof(skp_mesh) == 136, "skp_mesh is 136 bytes");
SKP_STATIC_ASSERT(offsetof(skp_mesh, streams) == SKP_MESH_RECORD_SIZE_1,
                  "streams follow the 1.0 record");
SKP_STATIC_ASSERT(sizeof(skp_material) == 32, "skp_material is 32 bytes");
SKP_STATIC_ASSERT(sizeof(skp_texture) == 32, "skp_texture is 32 bytes");
SKP_STATIC_ASSERT(sizeof(skp_clip) == 48, "skp_clip is 48 bytes");
SKP_STATIC_ASSERT(sizeof(skp_track) == 32, "skp_track is 32 bytes");

#ifdef __cplusplus
}
#endif

#endif /* SKELPACK_H */
