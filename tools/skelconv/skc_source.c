/*
 * skc_source.c - the independent source evaluator of skelconv --verify
 * (skc_verify.h): the source file's node tree and animations read through
 * assimp, evaluated at any time without the importer's keys.
 */
#include "skc_import_internal.h"

#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skc_verify.h"

/* skc_verify.c checks a pack against its source. It must not trust anything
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

typedef struct src_names {
    const skc_source *src;
    size_t upto; /* animations before this one are named */
} src_names;

static int src_anim_name_taken(const void *user, const char *name)
{
    const src_names *sn = user;
    for (size_t i = 0; i < sn->upto; ++i) {
        if (strcmp(sn->src->anims[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

static int src_read_anim(skc_source *src, const struct aiScene *s, unsigned index, skc_imp_ctx *c,
                         double tps_override)
{
    const struct aiAnimation *aa = s->mAnimations[index];
    src_anim *an = &src->anims[index];
    const src_names sn = {src, index};
    int renamed = 0;
    char *orig = skc_imp_name(c, aa->mName.data, "animation");
    an->name =
        orig ? skc_imp_unique_name(orig, "anim", index, src_anim_name_taken, &sn, &renamed) : NULL;
    free(orig);
    an->channel_of_node = malloc((src->node_count ? src->node_count : 1) * sizeof(int32_t));
    an->channels = calloc(aa->mNumChannels ? aa->mNumChannels : 1, sizeof(*an->channels));
    if (!an->name || !an->channel_of_node || !an->channels) {
        return -1;
    }
    for (size_t i = 0; i < src->node_count; ++i) {
        an->channel_of_node[i] = -1;
    }

    double file_tps = aa->mTicksPerSecond;
    if (!isfinite(file_tps) || file_tps < 0.0) {
        file_tps = 0.0;
    }
    int defaulted = 0;
    const double tps = skc_imp_ticks_per_second(file_tps, tps_override, &defaulted);
    an->tps = tps;

    double last = 0.0;
    for (unsigned ci = 0; ci < aa->mNumChannels; ++ci) {
        const struct aiNodeAnim *na = aa->mChannels[ci];
        int32_t node = skc_imp_node_find(c, na->mNodeName.data);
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
    an->duration = skc_imp_anim_duration(aa->mDuration, last, tps);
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
    if (skc_imp_check_path(path, log) != 0) {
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
    skc_imp_ctx c = {0};
    c.path = path;
    c.log = &quiet;
    c.scene = scene;
    skc_source *src = calloc(1, sizeof(*src));
    int ok = src && skc_imp_nodes_add(&c, scene->mRootNode, -1) == 0 && skc_imp_nodes_name(&c) == 0;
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
    skc_imp_nodes_free(&c);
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
            skc_imp_mat_from_ai(&global[i * 16], &g[i]);
        }
    }
    free(g);
    return 0;
}
