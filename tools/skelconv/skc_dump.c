/*
 * skc_dump.c - `skelconv --dump`: a pack as text or JSON, and one pose.
 *
 * Only the runtime reads the pack here, so the dump shows what the runtime
 * accepted; nothing in this file parses the format itself.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_dump.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cjson/cJSON.h>

#include "skc_mesh_encode.h"
#include "skr.h"
#include "skr_math.h"

/* ---- shared helpers --------------------------------------------------------- */

static int load(const char *path, skr_pack **out, skc_logger *log)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_NOT_FOUND, path, "no such file");
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_IS_DIRECTORY, path, "is a directory, not a pack");
        return -1;
    }
    skr_load_report report;
    memset(&report, 0, sizeof(report));
    skr_load_desc desc;
    memset(&desc, 0, sizeof(desc));
    desc.report = &report;
    skr_result res = skr_pack_load_file(path, &desc, out);
    if (res == SKR_OK) {
        return 0;
    }
    char where[192] = "";
    if (report.section_tag) {
        char tag[5];
        skr_tag_str(report.section_tag, tag);
        snprintf(where, sizeof(where), " (section %s, file offset %llu)", tag,
                 (unsigned long long)report.offset);
    } else if (res != SKR_ERR_IO && res != SKR_ERR_OUT_OF_MEMORY) {
        snprintf(where, sizeof(where), " (file offset %llu)", (unsigned long long)report.offset);
    }
    /* A newer minor version may give a meaning to what this reader
     * requires to be 0 (formats/pack.md, "Compatibility rules"). */
    const int newer_minor =
        report.file_major == SKP_VERSION_MAJOR && report.file_minor > SKP_VERSION_MINOR;
    if (res == SKR_ERR_VERSION_TOO_NEW || res == SKR_ERR_VERSION_TOO_OLD || newer_minor) {
        size_t n = strlen(where);
        snprintf(where + n, sizeof(where) - n, "; file is format %u.%u, this reader is %u.%u%s",
                 report.file_major, report.file_minor, SKP_VERSION_MAJOR, SKP_VERSION_MINOR,
                 newer_minor && res != SKR_ERR_VERSION_TOO_NEW ? " (a newer skelconv may read it)"
                                                               : "");
    }
    if (res == SKR_ERR_IO) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNREADABLE, path, "cannot read: %s",
                skr_result_str(res));
    } else {
        skc_log(log, SKC_LEVEL_ERROR,
                res == SKR_ERR_OUT_OF_MEMORY ? SKC_MSG_OUT_OF_MEMORY : SKC_MSG_PACK_INVALID, path,
                "not a valid pack: %s%s", skr_result_str(res), where);
    }
    return -1;
}

static const char *encoding_name(uint32_t encoding)
{
    switch (encoding) {
    case SKP_ENCODING_RAW:
        return "raw";
    case SKP_ENCODING_ZSTD:
        return "zstd";
    default:
        return "unknown";
    }
}

static const char *image_format_name(uint32_t format)
{
    switch (format) {
    case SKP_IMAGE_PNG:
        return "PNG";
    case SKP_IMAGE_JPEG:
        return "JPEG";
    case SKP_IMAGE_OTHER:
        return "other";
    default:
        return "unknown";
    }
}

/* The most joints with a non-zero weight on any one vertex. */
static unsigned max_influences(const skr_mesh *m)
{
    unsigned best = 0;
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        unsigned n = 0;
        for (int k = 0; k < 4; ++k) {
            n += m->weights[v * 4 + k] > 0.0f;
        }
        best = n > best ? n : best;
    }
    return best;
}

/* ---- mesh figures --------------------------------------------------------- */

typedef struct mesh_stats {
    unsigned gpu_bytes;  /* per vertex, as stored (what a renderer uploads) */
    double stored;       /* bytes per vertex of the vertex streams, before zstd */
    double index_stored; /* bytes per triangle of the indices, before zstd */
    skc_mesh_cache after;
    int has_source; /* META mesh.N.source_cache was there */
    double source_acmr, source_atvr;
} mesh_stats;

static mesh_stats mesh_stats_of(const skr_pack *p, uint32_t index)
{
    const skr_mesh *m = &p->meshes[index];
    mesh_stats s;
    memset(&s, 0, sizeof(s));
    uint64_t stored = 0;
    for (int k = 0; k < SKP_STREAM_INDICES; ++k) {
        s.gpu_bytes += m->streams[k].stride;
        stored += m->streams[k].stored_size;
    }
    s.stored = (double)stored / m->vertex_count;
    s.index_stored = (double)m->streams[SKP_STREAM_INDICES].stored_size / (m->index_count / 3);
    s.after = skc_mesh_cache_of(m->indices, m->index_count, m->vertex_count);
    char key[48];
    snprintf(key, sizeof(key), "mesh.%u.source_cache", index);
    for (uint32_t i = 0; i < p->meta_count; ++i) {
        if (strcmp(p->meta[i].key, key) == 0 &&
            sscanf(p->meta[i].value, "%lf %lf", &s.source_acmr, &s.source_atvr) == 2) {
            s.has_source = 1;
        }
    }
    return s;
}

static const char *const stream_format_names[SKP_FORMAT_COUNT] = {
    "invalid", "f32x3", "f32x2",     "u16x4", "f32x4",    "u32", "unorm16x4",
    "oct8",    "oct16", "unorm16x2", "u8x4",  "unorm8x4", "u16"};

static const char *const stream_kind_names[SKP_STREAM_COUNT] = {"positions", "normals", "uvs",
                                                                "joints",    "weights", "indices"};

static const char *stream_format_name(uint32_t format)
{
    return format < SKP_FORMAT_COUNT ? stream_format_names[format] : "unknown";
}

static const char *codec_name(uint32_t codec)
{
    return codec == SKP_CODEC_MESHOPT_VERTEX  ? "meshopt-vertex"
           : codec == SKP_CODEC_MESHOPT_INDEX ? "meshopt-index"
                                              : "none";
}

typedef struct clip_stats {
    uint32_t quantized, constant, uniform;
    uint32_t shifted;                     /* quantized tracks with residual width shifts (2.1) */
    uint64_t bytes;                       /* the clip's stream and float values */
    double bits_min, bits_mean, bits_max; /* per quantized track and frame */
} clip_stats;

static clip_stats clip_stats_of(const skr_clip *c)
{
    clip_stats s;
    memset(&s, 0, sizeof(s));
    s.bytes = c->stream_size;
    for (uint32_t i = 0; i < c->track_count; ++i) {
        const skr_track *t = &c->tracks[i];
        uint64_t bits = 0;
        skr_track_stored_bits(c, i, &bits);
        if (t->encoding == SKP_TRACK_QUANTIZED) {
            const double per = (double)bits / c->frame_count;
            s.bits_min = s.quantized == 0 || per < s.bits_min ? per : s.bits_min;
            s.bits_max = per > s.bits_max ? per : s.bits_max;
            s.bits_mean += per;
            s.quantized++;
            skr_track_lattice lat;
            if (skr_track_quantization(c, i, &lat) == SKR_OK) {
                int shifted = 0;
                for (uint32_t k = 0; k < lat.components; ++k)
                    shifted |= lat.width_shift[k] != 0 || lat.key_bits_of[k] != lat.key_bits;
                s.shifted += shifted ? 1u : 0u;
            }
            continue;
        }
        s.bytes += bits / 8;
        if (t->encoding == SKP_TRACK_UNIFORM) {
            s.uniform++;
        } else {
            s.constant++;
        }
    }
    if (s.quantized)
        s.bits_mean /= s.quantized;
    return s;
}

static const char *joint_name(const skr_pack *p, uint32_t index)
{
    return index < p->joint_count ? p->joints[index].name : NULL;
}

/* Children lists in index order, so the tree prints in a fixed order. */
typedef struct joint_tree {
    int32_t *first_child;
    int32_t *next_sibling;
} joint_tree;

static int joint_tree_build(const skr_pack *p, joint_tree *t)
{
    size_t n = p->joint_count ? p->joint_count : 1;
    t->first_child = malloc(n * sizeof(int32_t));
    t->next_sibling = malloc(n * sizeof(int32_t));
    if (!t->first_child || !t->next_sibling) {
        free(t->first_child);
        free(t->next_sibling);
        return -1;
    }
    for (uint32_t i = 0; i < p->joint_count; ++i) {
        t->first_child[i] = -1;
        t->next_sibling[i] = -1;
    }
    /* Walk backwards so each list ends up ascending. */
    for (uint32_t i = p->joint_count; i-- > 0;) {
        int32_t parent = p->joints[i].parent;
        if (parent >= 0) {
            t->next_sibling[i] = t->first_child[parent];
            t->first_child[parent] = (int32_t)i;
        }
    }
    return 0;
}

static void joint_tree_free(joint_tree *t)
{
    free(t->first_child);
    free(t->next_sibling);
}

/* ---- text ---------------------------------------------------------------- */

/* The "s" of a plural noun after count n ("1 frame", "2 frames"). */
static const char *plural(unsigned long long n)
{
    return n == 1 ? "" : "s";
}

static int dump_text(const char *path, const skr_pack *p, FILE *out)
{
    fprintf(out, "pack: %s\n", path);
    fprintf(out, "format: %u.%u, %llu bytes\n", p->version_major, p->version_minor,
            (unsigned long long)p->file_size);

    fprintf(out, "sections: %u\n", p->section_count);
    for (uint32_t i = 0; i < p->section_count; ++i) {
        const skr_section_info *s = &p->sections[i];
        char tag[5];
        skr_tag_str(s->tag, tag);
        fprintf(out, "  %-4s  %-4s  stored %10llu  raw %10llu  items %u%s\n", tag,
                encoding_name(s->encoding), (unsigned long long)s->stored_size,
                (unsigned long long)s->raw_size, s->item_count,
                s->known ? "" : "  (unknown, skipped)");
    }

    fprintf(out, "skeleton: %u joint%s\n", p->joint_count, plural(p->joint_count));
    joint_tree tree;
    if (joint_tree_build(p, &tree) != 0) {
        return -1;
    }
    /* Iterative depth-first walk: skeletons may be chains thousands deep. */
    int32_t *stack = malloc((p->joint_count ? p->joint_count : 1) * sizeof(int32_t));
    uint32_t *depth = malloc((p->joint_count ? p->joint_count : 1) * sizeof(uint32_t));
    if (!stack || !depth) {
        free(stack);
        free(depth);
        joint_tree_free(&tree);
        return -1;
    }
    /* Roots are pushed in reverse so they pop in index order. */
    size_t top = 0;
    for (uint32_t root = p->joint_count; root-- > 0;) {
        if (p->joints[root].parent < 0) {
            stack[top++] = (int32_t)root;
            depth[root] = 0;
        }
    }
    while (top > 0) {
        int32_t j = stack[--top];
        fprintf(out, "  %*s%s [%d]\n", (int)(2 * depth[j]), "", p->joints[j].name, (int)j);
        /* Push children last-first so the first child pops next. */
        size_t mark = top;
        for (int32_t c = tree.first_child[j]; c >= 0; c = tree.next_sibling[c]) {
            stack[top++] = c;
            depth[c] = depth[j] + 1;
        }
        for (size_t a = mark, b = top; a + 1 < b; ++a, --b) {
            int32_t tmp = stack[a];
            stack[a] = stack[b - 1];
            stack[b - 1] = tmp;
        }
    }
    free(stack);
    free(depth);
    joint_tree_free(&tree);

    fprintf(out, "meshes: %u\n", p->mesh_count);
    for (uint32_t i = 0; i < p->mesh_count; ++i) {
        const skr_mesh *m = &p->meshes[i];
        const char *mat =
            m->material < p->material_count ? p->materials[m->material].name : "(none)";
        const unsigned influences = max_influences(m);
        const mesh_stats ms = mesh_stats_of(p, i);
        fprintf(out, "  %s: %u %s, %u triangle%s, max %u influence%s, material %s%s\n", m->name,
                m->vertex_count, m->vertex_count == 1 ? "vertex" : "vertices", m->index_count / 3,
                plural(m->index_count / 3), influences, plural(influences), mat,
                (m->flags & SKP_MESH_HAS_UVS) ? "" : ", no uvs");
        fprintf(out,
                "    %u B/vertex to upload (56 as floats), %.2f B/vertex and %.2f B/triangle "
                "stored before zstd\n",
                ms.gpu_bytes, ms.stored, ms.index_stored);
        if (ms.has_source) {
            fprintf(out, "    ACMR %.3f -> %.3f, ATVR %.3f -> %.3f (source order -> pack)\n",
                    ms.source_acmr, ms.after.acmr, ms.source_atvr, ms.after.atvr);
        } else {
            fprintf(out, "    ACMR %.3f, ATVR %.3f (no source figures in META)\n", ms.after.acmr,
                    ms.after.atvr);
        }
        fprintf(out, "    streams:");
        for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
            fprintf(out, " %s %s/%s %u B%s", stream_kind_names[k],
                    stream_format_name(m->streams[k].format), codec_name(m->streams[k].codec),
                    m->streams[k].stored_size, k + 1 < SKP_STREAM_COUNT ? "," : "\n");
        }
    }

    fprintf(out, "materials: %u\n", p->material_count);
    for (uint32_t i = 0; i < p->material_count; ++i) {
        const skr_material *m = &p->materials[i];
        const char *tex = m->texture < p->texture_count ? p->textures[m->texture].name : "(none)";
        fprintf(out, "  %s: colour %.3f %.3f %.3f %.3f, texture %s\n", m->name, m->diffuse[0],
                m->diffuse[1], m->diffuse[2], m->diffuse[3], tex);
    }

    fprintf(out, "textures: %u\n", p->texture_count);
    for (uint32_t i = 0; i < p->texture_count; ++i) {
        const skr_texture *t = &p->textures[i];
        fprintf(out, "  %s: %s, %u byte%s, %ux%ux%u\n", t->name, image_format_name(t->format),
                t->size, plural(t->size), t->width, t->height, t->channels);
    }

    fprintf(out, "clips: %u\n", p->clip_count);
    for (uint32_t i = 0; i < p->clip_count; ++i) {
        const skr_clip *c = &p->clips[i];
        clip_stats s = clip_stats_of(c);
        const char *root = joint_name(p, c->root_joint);
        /* "2 quantized, 1 constant track": the noun agrees with the count
         * next to it. */
        fprintf(out,
                "  %s: %g s, %g Hz, %u frame%s, %u quantized, %u float, %u constant "
                "track%s, %llu byte%s",
                c->name, c->duration, c->sample_rate, c->frame_count, plural(c->frame_count),
                s.quantized, s.uniform, s.constant, plural(s.constant), (unsigned long long)s.bytes,
                plural(s.bytes));
        if (s.quantized)
            fprintf(out,
                    ", %.3g bits per quantized track and frame (min %.3g, max %.3g), %u with "
                    "width shifts",
                    s.bits_mean, s.bits_min, s.bits_max, s.shifted);
        if (c->flags & SKP_CLIP_CLOSING_KEY)
            fprintf(out, ", closing key");
        fprintf(out, ", error %.3g, root joint %s%s\n", c->max_error, root ? root : "(none)",
                (c->flags & SKP_CLIP_LOOP) ? ", loops" : "");
    }

    fprintf(out, "meta: %u\n", p->meta_count);
    for (uint32_t i = 0; i < p->meta_count; ++i) {
        fprintf(out, "  %s = %s\n", p->meta[i].key, p->meta[i].value);
    }
    return 0;
}

/* ---- JSON ------------------------------------------------------------------- */

/* A float as the shortest decimal that reads back as the same float, so the
 * JSON shows 0.1 rather than 0.10000000149011612. */
static double json_float(float f)
{
    char text[32];
    for (int digits = 6; digits <= 9; ++digits) {
        snprintf(text, sizeof(text), "%.*g", digits, (double)f);
        if ((float)strtod(text, NULL) == f) {
            break;
        }
    }
    return strtod(text, NULL);
}

static cJSON *json_floats(const float *v, int n)
{
    cJSON *a = cJSON_CreateArray();
    for (int i = 0; a && i < n; ++i) {
        cJSON_AddItemToArray(a, cJSON_CreateNumber(json_float(v[i])));
    }
    return a;
}

static cJSON *json_string_or_null(const char *s)
{
    return s ? cJSON_CreateString(s) : cJSON_CreateNull();
}

static cJSON *pack_to_json(const skr_pack *p)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *format = cJSON_AddObjectToObject(root, "format");
    cJSON_AddNumberToObject(format, "major", p->version_major);
    cJSON_AddNumberToObject(format, "minor", p->version_minor);
    cJSON_AddNumberToObject(root, "file_size", (double)p->file_size);

    cJSON *sections = cJSON_AddArrayToObject(root, "sections");
    for (uint32_t i = 0; i < p->section_count; ++i) {
        const skr_section_info *s = &p->sections[i];
        char tag[5];
        skr_tag_str(s->tag, tag);
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "tag", tag);
        cJSON_AddStringToObject(o, "encoding", encoding_name(s->encoding));
        cJSON_AddNumberToObject(o, "stored_size", (double)s->stored_size);
        cJSON_AddNumberToObject(o, "raw_size", (double)s->raw_size);
        cJSON_AddNumberToObject(o, "items", s->item_count);
        cJSON_AddBoolToObject(o, "known", s->known != 0);
        cJSON_AddItemToArray(sections, o);
    }

    cJSON *joints = cJSON_AddArrayToObject(root, "joints");
    for (uint32_t i = 0; i < p->joint_count; ++i) {
        const skr_joint *j = &p->joints[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", j->name);
        cJSON_AddNumberToObject(o, "index", i);
        cJSON_AddNumberToObject(o, "parent", j->parent);
        cJSON_AddItemToObject(
            o, "parent_name",
            json_string_or_null(j->parent >= 0 ? p->joints[j->parent].name : NULL));
        cJSON_AddItemToArray(joints, o);
    }

    cJSON *meshes = cJSON_AddArrayToObject(root, "meshes");
    for (uint32_t i = 0; i < p->mesh_count; ++i) {
        const skr_mesh *m = &p->meshes[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", m->name);
        cJSON_AddNumberToObject(o, "vertices", m->vertex_count);
        cJSON_AddNumberToObject(o, "triangles", m->index_count / 3);
        cJSON_AddNumberToObject(o, "max_influences", max_influences(m));
        cJSON_AddBoolToObject(o, "has_uvs", (m->flags & SKP_MESH_HAS_UVS) != 0);
        cJSON_AddItemToObject(o, "material",
                              json_string_or_null(m->material < p->material_count
                                                      ? p->materials[m->material].name
                                                      : NULL));
        cJSON_AddItemToObject(o, "bounds_min", json_floats(m->bounds_min, 3));
        cJSON_AddItemToObject(o, "bounds_max", json_floats(m->bounds_max, 3));
        const mesh_stats ms = mesh_stats_of(p, i);
        cJSON_AddNumberToObject(o, "gpu_bytes_per_vertex", ms.gpu_bytes);
        cJSON_AddNumberToObject(o, "stored_bytes_per_vertex", ms.stored);
        cJSON_AddNumberToObject(o, "stored_index_bytes_per_triangle", ms.index_stored);
        cJSON_AddNumberToObject(o, "acmr", ms.after.acmr);
        cJSON_AddNumberToObject(o, "atvr", ms.after.atvr);
        if (ms.has_source) {
            cJSON_AddNumberToObject(o, "source_acmr", ms.source_acmr);
            cJSON_AddNumberToObject(o, "source_atvr", ms.source_atvr);
        }
        cJSON *streams = cJSON_AddArrayToObject(o, "streams");
        for (int k = 0; k < SKP_STREAM_COUNT; ++k) {
            cJSON *so = cJSON_CreateObject();
            cJSON_AddStringToObject(so, "stream", stream_kind_names[k]);
            cJSON_AddStringToObject(so, "format", stream_format_name(m->streams[k].format));
            cJSON_AddStringToObject(so, "codec", codec_name(m->streams[k].codec));
            cJSON_AddNumberToObject(so, "stored_bytes", m->streams[k].stored_size);
            cJSON_AddItemToArray(streams, so);
        }
        cJSON_AddItemToArray(meshes, o);
    }

    cJSON *materials = cJSON_AddArrayToObject(root, "materials");
    for (uint32_t i = 0; i < p->material_count; ++i) {
        const skr_material *m = &p->materials[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", m->name);
        cJSON_AddItemToObject(o, "colour", json_floats(m->diffuse, 4));
        cJSON_AddItemToObject(o, "texture",
                              json_string_or_null(m->texture < p->texture_count
                                                      ? p->textures[m->texture].name
                                                      : NULL));
        cJSON_AddItemToArray(materials, o);
    }

    cJSON *textures = cJSON_AddArrayToObject(root, "textures");
    for (uint32_t i = 0; i < p->texture_count; ++i) {
        const skr_texture *t = &p->textures[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", t->name);
        cJSON_AddStringToObject(o, "format", image_format_name(t->format));
        cJSON_AddNumberToObject(o, "bytes", t->size);
        cJSON_AddNumberToObject(o, "width", t->width);
        cJSON_AddNumberToObject(o, "height", t->height);
        cJSON_AddNumberToObject(o, "channels", t->channels);
        cJSON_AddItemToArray(textures, o);
    }

    cJSON *clips = cJSON_AddArrayToObject(root, "clips");
    for (uint32_t i = 0; i < p->clip_count; ++i) {
        const skr_clip *c = &p->clips[i];
        clip_stats s = clip_stats_of(c);
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", c->name);
        cJSON_AddNumberToObject(o, "duration", json_float(c->duration));
        cJSON_AddNumberToObject(o, "sample_rate", json_float(c->sample_rate));
        cJSON_AddNumberToObject(o, "frames", c->frame_count);
        cJSON_AddNumberToObject(o, "quantized_tracks", s.quantized);
        cJSON_AddNumberToObject(o, "shifted_tracks", s.shifted);
        cJSON_AddBoolToObject(o, "closing_key", (c->flags & SKP_CLIP_CLOSING_KEY) != 0);
        cJSON_AddNumberToObject(o, "float_tracks", s.uniform);
        cJSON_AddNumberToObject(o, "constant_tracks", s.constant);
        cJSON_AddNumberToObject(o, "bytes", (double)s.bytes);
        cJSON_AddNumberToObject(o, "stream_bytes", c->stream_size);
        if (s.quantized) {
            cJSON *b = cJSON_AddObjectToObject(o, "bits_per_frame");
            cJSON_AddNumberToObject(b, "min", s.bits_min);
            cJSON_AddNumberToObject(b, "mean", s.bits_mean);
            cJSON_AddNumberToObject(b, "max", s.bits_max);
        }
        cJSON_AddNumberToObject(o, "max_error", json_float(c->max_error));
        cJSON_AddItemToObject(o, "root_joint", json_string_or_null(joint_name(p, c->root_joint)));
        cJSON_AddBoolToObject(o, "loop", (c->flags & SKP_CLIP_LOOP) != 0);
        cJSON_AddItemToArray(clips, o);
    }

    cJSON *meta = cJSON_AddArrayToObject(root, "meta");
    for (uint32_t i = 0; i < p->meta_count; ++i) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "key", p->meta[i].key);
        cJSON_AddStringToObject(o, "value", p->meta[i].value);
        cJSON_AddItemToArray(meta, o);
    }
    return root;
}

/* Print and free doc; -1 if building or printing ran out of memory. */
static int print_json(cJSON *doc, FILE *out)
{
    char *text = doc ? cJSON_Print(doc) : NULL;
    cJSON_Delete(doc);
    if (!text) {
        return -1;
    }
    fputs(text, out);
    fputc('\n', out);
    cJSON_free(text);
    return 0;
}

/* ---- entry points ------------------------------------------------------------ */

int skc_dump_pack(const char *path, FILE *out, int json, skc_logger *log)
{
    skr_pack *pack = NULL;
    if (load(path, &pack, log) != 0) {
        return -1;
    }
    int rc = json ? print_json(pack_to_json(pack), out) : dump_text(path, pack, out);
    skr_pack_free(pack);
    if (rc != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path,
                "out of memory while printing the dump");
    }
    return rc;
}

static void report_unknown_clip(const char *path, const skr_pack *p, const char *clip_name,
                                skc_logger *log)
{
    size_t cap = 64;
    for (uint32_t i = 0; i < p->clip_count; ++i) {
        cap += strlen(p->clips[i].name) + 4;
    }
    char *list = malloc(cap);
    if (!list) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_CLIP_NOT_FOUND, path, "no clip named '%s'",
                clip_name);
        return;
    }
    size_t n = 0;
    list[0] = '\0';
    for (uint32_t i = 0; i < p->clip_count; ++i) {
        n += (size_t)snprintf(list + n, cap - n, "%s'%s'", i ? ", " : "", p->clips[i].name);
    }
    if (p->clip_count == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_CLIP_NOT_FOUND, path,
                "no clip named '%s': the pack has no clips", clip_name);
    } else {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_CLIP_NOT_FOUND, path,
                "no clip named '%s'; the pack has %s", clip_name, list);
    }
    free(list);
}

int skc_dump_pose(const char *path, const char *clip_name, double seconds, FILE *out,
                  skc_logger *log)
{
    if (!isfinite(seconds) || fabs(seconds) > 3.0e38) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, path,
                "pose time %g is not a finite number of seconds", seconds);
        return -1;
    }
    skr_pack *pack = NULL;
    if (load(path, &pack, log) != 0) {
        return -1;
    }
    int32_t ci = skr_pack_find_clip(pack, clip_name);
    if (ci < 0) {
        report_unknown_clip(path, pack, clip_name, log);
        skr_pack_free(pack);
        return -1;
    }
    uint32_t n = pack->joint_count;
    skr_transform *local = calloc(n ? n : 1, sizeof(*local));
    float *model = calloc((size_t)(n ? n : 1) * 16, sizeof(float));
    int rc = -1;
    if (!local || !model) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path, "out of memory");
        goto done;
    }
    skr_sample_job sample;
    memset(&sample, 0, sizeof(sample));
    sample.pack = pack;
    sample.clip = &pack->clips[ci];
    sample.time = (float)seconds;
    sample.wrap = SKR_WRAP_DEFAULT;
    sample.output = local;
    sample.output_count = n;
    skr_result res = skr_sample_job_run(&sample);
    if (res == SKR_OK) {
        skr_model_job mj;
        memset(&mj, 0, sizeof(mj));
        mj.pack = pack;
        mj.local = local;
        mj.local_count = n;
        mj.output = model;
        mj.output_count = n;
        res = skr_model_job_run(&mj);
    }
    if (res != SKR_OK) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_PACK_INVALID, path, "cannot pose clip '%s': %s",
                clip_name, skr_result_str(res));
        goto done;
    }

    cJSON *doc = cJSON_CreateObject();
    cJSON_AddStringToObject(doc, "clip", pack->clips[ci].name);
    cJSON_AddNumberToObject(doc, "time", seconds);
    cJSON *joints = cJSON_AddArrayToObject(doc, "joints");
    for (uint32_t i = 0; i < n; ++i) {
        float t[3], r[4], s[3];
        skr_mat4_to_trs(model + (size_t)i * 16, t, r, s);
        const skr_joint *j = &pack->joints[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", j->name);
        cJSON_AddNumberToObject(o, "index", i);
        cJSON_AddNumberToObject(o, "parent", j->parent);
        cJSON_AddItemToObject(
            o, "parent_name",
            json_string_or_null(j->parent >= 0 ? pack->joints[j->parent].name : NULL));
        cJSON_AddItemToObject(o, "position", json_floats(t, 3));
        cJSON_AddItemToObject(o, "rotation", json_floats(r, 4));
        cJSON_AddItemToArray(joints, o);
    }
    if (print_json(doc, out) != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, path,
                "out of memory while printing the pose");
        goto done;
    }
    rc = 0;

done:
    free(local);
    free(model);
    skr_pack_free(pack);
    return rc;
}
