/*
 * skc_verify.c - skelconv --verify: compare a pack with its source.
 *
 * The pack side goes through the runtime exactly as a player would
 * (skr_sample_job with clamping, skr_model_job, skr_palette_job,
 * skr_skin_job). The source side is the independent evaluator in
 * skc_import.c (skc_source_*), which reads the file's own keys through
 * assimp. Both are evaluated at every original key time of the source
 * animation and at the midpoint between each two consecutive key times;
 * the errors are collected per clip, separately for the two kinds of time
 * (resampling to a uniform rate can be exact at evenly spaced keys, but the
 * runtime interpolates between samples, not between keys), and reduced to
 * a maximum and a nearest-rank 99th percentile. docs/verify.md is the user
 * documentation.
 */
#include "skc_verify.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_map.h"
#include "skc_model.h"
#include "skc_retarget.h"
#include "skelpack.h"
#include "skr_math.h"
#include "skr_pose.h"

#define VERIFY_PI 3.14159265358979323846

/* ---- defaults ------------------------------------------------------------ */

skc_verify_limits skc_verify_default_limits(int between)
{
    /* Measured on assets/sample and the seed characters and given headroom;
     * docs/verify.md has the table and the reasoning. */
    skc_verify_limits l;
    if (!between) {
        l.value[SKC_VERIFY_POSITION] = 0.25;
        l.value[SKC_VERIFY_ROTATION] = 2.0;
        l.value[SKC_VERIFY_VERTEX] = 0.25;
        l.value[SKC_VERIFY_SKIN] = 0.25;
    } else {
        l.value[SKC_VERIFY_POSITION] = 0.5;
        l.value[SKC_VERIFY_ROTATION] = 4.0;
        l.value[SKC_VERIFY_VERTEX] = 0.5;
        l.value[SKC_VERIFY_SKIN] = 0.5;
    }
    return l;
}

const char *skc_verify_metric_name(skc_verify_metric metric)
{
    switch (metric) {
    case SKC_VERIFY_POSITION:
        return "position";
    case SKC_VERIFY_ROTATION:
        return "rotation";
    case SKC_VERIFY_VERTEX:
        return "vertex";
    case SKC_VERIFY_SKIN:
        return "skin";
    default:
        return "?";
    }
}

int skc_verify_parse_tolerance(const char *text, skc_verify_limits *keys,
                               skc_verify_limits *between, char *error, size_t error_size)
{
    skc_verify_limits k = *keys, b = *between;
    const char *p = text ? text : "";
    if (!*p) {
        snprintf(error, error_size, "empty; expected NAME=VALUE, e.g. rotation=1");
        return -1;
    }
    for (;;) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char item[128];
        if (len == 0 || len >= sizeof(item)) {
            snprintf(error, error_size, "'%.*s' is not NAME=VALUE", (int)(len < 64 ? len : 64), p);
            return -1;
        }
        memcpy(item, p, len);
        item[len] = '\0';
        char *eq = strchr(item, '=');
        if (!eq) {
            snprintf(error, error_size, "'%s' is not NAME=VALUE", item);
            return -1;
        }
        *eq = '\0';
        const char *name = item;
        int which = 3; /* 1 keys, 2 between */
        if (strncmp(name, "keys.", 5) == 0) {
            which = 1;
            name += 5;
        } else if (strncmp(name, "between.", 8) == 0) {
            which = 2;
            name += 8;
        }
        int metric = -1;
        for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
            if (strcmp(name, skc_verify_metric_name((skc_verify_metric)m)) == 0) {
                metric = m;
            }
        }
        if (metric < 0) {
            snprintf(error, error_size,
                     "unknown metric '%s' (position, rotation, vertex or skin, optionally "
                     "prefixed keys. or between.)",
                     name);
            return -1;
        }
        char *vend = NULL;
        double v = strtod(eq + 1, &vend);
        if (vend && *vend == '%' && metric != SKC_VERIFY_ROTATION) {
            ++vend;
        }
        if (vend == eq + 1 || !vend || *vend != '\0' || !isfinite(v) || !(v > 0.0)) {
            snprintf(error, error_size, "%s: '%s' is not a number > 0 (%s)", item, eq + 1,
                     metric == SKC_VERIFY_ROTATION ? "degrees" : "percent of the height");
            return -1;
        }
        if (which & 1) {
            k.value[metric] = v;
        }
        if (which & 2) {
            b.value[metric] = v;
        }
        if (!end) {
            break;
        }
        p = end + 1;
    }
    *keys = k;
    *between = b;
    return 0;
}

/* ---- value lists ------------------------------------------------------------ */

typedef struct fvec {
    float *v;
    size_t n, cap;
} fvec;

static int fvec_push(fvec *a, float x)
{
    if (a->n == a->cap) {
        size_t cap = a->cap ? a->cap * 2 : 1024;
        float *grown = realloc(a->v, cap * sizeof(float));
        if (!grown) {
            return -1;
        }
        a->v = grown;
        a->cap = cap;
    }
    a->v[a->n++] = x;
    return 0;
}

static int cmp_float(const void *a, const void *b)
{
    const float x = *(const float *)a, y = *(const float *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

static skc_verify_stat fvec_stat(fvec *a)
{
    skc_verify_stat s = {0, 0.0, 0.0};
    if (a->n == 0) {
        return s;
    }
    qsort(a->v, a->n, sizeof(float), cmp_float);
    s.count = a->n;
    s.max = a->v[a->n - 1];
    size_t rank = (size_t)ceil(0.99 * (double)a->n);
    s.p99 = a->v[rank > 0 ? rank - 1 : 0];
    return s;
}

/* ---- context ------------------------------------------------------------------ */

typedef struct vctx {
    const skc_verify_desc *desc;
    skc_logger *log;
    skr_pack *pack;
    skc_verify_report *rep;
    int oom;

    uint32_t nj;
    skr_transform *pose;   /* pack sample */
    skr_transform *expect; /* expected locals (by name) */
    skr_transform *bind;   /* pack bind pose */
    float *model_p, *model_s;
    float *pal_p, *pal_s;
    float *skin_p, *skin_s;
    uint8_t *claimed; /* per pack clip */

    fvec acc[2][SKC_VERIFY_METRIC_COUNT];
    /* A lossy pack with the default skin tolerance: each vertex is judged
     * against that tolerance plus the codec's allowance at the vertex
     * (skin_allow[m][v], model units); skin_excess is the largest error
     * less its vertex's allowance, at keys and between, in the current
     * clip, and skin_base the tolerance without allowance. */
    float **skin_allow;
    double skin_excess[2];
    double skin_base[2];
} vctx;

static void vctx_oom(vctx *v, const char *file)
{
    if (!v->oom) {
        skc_log(v->log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
    }
    v->oom = 1;
}

static void mat_origin(const float m[16], float out[3])
{
    out[0] = m[12];
    out[1] = m[13];
    out[2] = m[14];
}

static float dist3(const float a[3], const float b[3])
{
    const float d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

static void mat_rotation(const float m[16], float q[4])
{
    float t[3], s[3];
    skr_mat4_to_trs(m, t, q, s);
}

static float degrees(float radians)
{
    return (float)(radians * 180.0 / VERIFY_PI);
}

/* ---- height and units ------------------------------------------------------ */

static void measure_height(vctx *v)
{
    const skr_pack *p = v->pack;
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (uint32_t m = 0; m < p->mesh_count; ++m) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = fminf(lo[a], p->meshes[m].bounds_min[a]);
            hi[a] = fmaxf(hi[a], p->meshes[m].bounds_max[a]);
        }
    }
    v->rep->height_from_skeleton = p->mesh_count == 0;
    if (p->mesh_count == 0) {
        skr_model_job mj = {p, v->bind, v->nj, v->model_p, v->nj};
        if (skr_model_job_run(&mj) == SKR_OK) {
            for (uint32_t j = 0; j < v->nj; ++j) {
                for (int a = 0; a < 3; ++a) {
                    lo[a] = fminf(lo[a], v->model_p[j * 16 + 12 + a]);
                    hi[a] = fmaxf(hi[a], v->model_p[j * 16 + 12 + a]);
                }
            }
        }
    }
    double h = 0.0;
    for (int a = 0; a < 3; ++a) {
        if (hi[a] >= lo[a]) {
            h = fmax(h, (double)hi[a] - (double)lo[a]);
        }
    }
    v->rep->height = h > 0.0 ? h : 1.0;
    if (v->desc->units_per_metre > 0.0) {
        v->rep->units_per_metre = v->desc->units_per_metre;
        v->rep->units_guessed = 0;
    } else {
        /* A character is taken to be about 1.7 m tall; the power of ten of
         * model units per metre nearest to that (in log scale) is the unit:
         * 1.8 tall -> metres, 180 -> centimetres, 1800 -> millimetres. */
        double e = floor(log10(v->rep->height / 1.7) + 0.5);
        v->rep->units_per_metre = pow(10.0, e);
        v->rep->units_guessed = 1;
    }
    v->rep->vertex_distance = 0.03 * v->rep->units_per_metre;
}

/* ---- measuring one pose ------------------------------------------------------ */

/* Pack pose at time t into v->pose and v->model_p. */
static int sample_pack(vctx *v, const skr_clip *clip, double t)
{
    skr_sample_job sj = {v->pack, clip, (float)t, SKR_WRAP_CLAMP, v->pose, v->nj};
    if (skr_sample_job_run(&sj) != SKR_OK) {
        return -1;
    }
    skr_model_job mj = {v->pack, v->pose, v->nj, v->model_p, v->nj};
    return skr_model_job_run(&mj) == SKR_OK ? 0 : -1;
}

/* Joint, virtual-vertex and skinned-vertex errors between model_p and
 * model_s; use[j] says which joints count (NULL: all). */
static void measure_full(vctx *v, int between, const uint8_t *use)
{
    const float d = (float)v->rep->vertex_distance;
    for (uint32_t j = 0; j < v->nj; ++j) {
        if (use && !use[j]) {
            continue;
        }
        const float *a = &v->model_p[j * 16], *b = &v->model_s[j * 16];
        float pa[3], pb[3], qa[4], qb[4];
        mat_origin(a, pa);
        mat_origin(b, pb);
        mat_rotation(a, qa);
        mat_rotation(b, qb);
        /* The points sit d model units from the joint along its rotated
         * axes; the joint's scale is left out, so that a skeleton scaled by
         * 100 (run.fbx) still has them 3 cm away. */
        float vv = 0.0f;
        for (int axis = 0; axis < 3; ++axis) {
            float local[3] = {0.0f, 0.0f, 0.0f}, wa[3], wb[3];
            local[axis] = d;
            skr_quat_rotate(wa, qa, local);
            skr_quat_rotate(wb, qb, local);
            for (int k = 0; k < 3; ++k) {
                wa[k] += pa[k];
                wb[k] += pb[k];
            }
            vv = fmaxf(vv, dist3(wa, wb));
        }
        if (fvec_push(&v->acc[between][SKC_VERIFY_POSITION], dist3(pa, pb)) ||
            fvec_push(&v->acc[between][SKC_VERIFY_ROTATION], degrees(skr_quat_angle(qa, qb))) ||
            fvec_push(&v->acc[between][SKC_VERIFY_VERTEX], vv)) {
            v->oom = 1;
            return;
        }
    }
    if (v->pack->mesh_count == 0) {
        return;
    }
    skr_palette_job pa = {v->pack, v->model_p, v->nj, v->pal_p, v->nj};
    skr_palette_job pb = {v->pack, v->model_s, v->nj, v->pal_s, v->nj};
    if (skr_palette_job_run(&pa) != SKR_OK || skr_palette_job_run(&pb) != SKR_OK) {
        return;
    }
    for (uint32_t m = 0; m < v->pack->mesh_count; ++m) {
        const skr_mesh *mesh = &v->pack->meshes[m];
        skr_skin_job sk = {0};
        sk.vertex_count = mesh->vertex_count;
        sk.palette_count = v->nj;
        sk.joints = mesh->joints;
        sk.weights = mesh->weights;
        sk.in_positions = mesh->positions;
        sk.palette = v->pal_p;
        sk.out_positions = v->skin_p;
        if (skr_skin_job_run(&sk) != SKR_OK) {
            continue;
        }
        sk.palette = v->pal_s;
        sk.out_positions = v->skin_s;
        if (skr_skin_job_run(&sk) != SKR_OK) {
            continue;
        }
        for (uint32_t i = 0; i < mesh->vertex_count; ++i) {
            const float dv = dist3(&v->skin_p[i * 3], &v->skin_s[i * 3]);
            if (fvec_push(&v->acc[between][SKC_VERIFY_SKIN], dv)) {
                v->oom = 1;
                return;
            }
            if (v->skin_allow) {
                const double x = (double)dv - v->skin_allow[m][i];
                v->skin_excess[between] = fmax(v->skin_excess[between], x);
            }
        }
    }
}

/* ---- times ------------------------------------------------------------------- */

typedef struct vtime {
    double src;  /* seconds in the source animation */
    double pack; /* seconds in the pack clip */
    int between; /* 1 for a midpoint */
} vtime;

/* Key times of anim within [start, end] (both included) and the midpoints
 * between consecutive ones; pack time = source time - start, clamped into
 * [0, clip duration]. */
static vtime *make_times(const skc_source *src, size_t anim, double start, double end,
                         double clip_duration, size_t *count)
{
    double *keys = NULL;
    size_t n = 0;
    if (skc_source_key_times(src, anim, &keys, &n) != 0) {
        return NULL;
    }
    double *sel = malloc((n + 2) * sizeof(double));
    vtime *out = malloc((2 * n + 4) * sizeof(vtime));
    if (!sel || !out) {
        free(keys);
        free(sel);
        free(out);
        return NULL;
    }
    size_t m = 0;
    sel[m++] = start;
    for (size_t i = 0; i < n; ++i) {
        if (keys[i] > start && keys[i] < end) {
            sel[m++] = keys[i];
        }
    }
    if (end > start) {
        sel[m++] = end;
    }
    size_t k = 0;
    for (size_t i = 0; i < m; ++i) {
        for (int mid = 0; mid < 2; ++mid) {
            if (mid && i + 1 == m) {
                break;
            }
            double ts = mid ? 0.5 * (sel[i] + sel[i + 1]) : sel[i];
            double tp = ts - start;
            tp = tp < 0.0 ? 0.0 : tp > clip_duration ? clip_duration : tp;
            out[k].src = ts;
            out[k].pack = tp;
            out[k].between = mid;
            ++k;
        }
    }
    free(keys);
    free(sel);
    *count = k;
    return out;
}

/* ---- report entries ------------------------------------------------------------ */

static skc_verify_clip *add_clip(vctx *v, const skr_clip *clip, skc_verify_kind kind,
                                 const char *source, const char *anim)
{
    skc_verify_report *r = v->rep;
    skc_verify_clip *grown = realloc(r->clips, (r->clip_count + 1) * sizeof(*grown));
    if (!grown) {
        return NULL;
    }
    r->clips = grown;
    skc_verify_clip *c = &r->clips[r->clip_count];
    memset(c, 0, sizeof(*c));
    c->name = skc_strdup(clip->name);
    c->source = skc_strdup(source);
    c->anim = skc_strdup(anim);
    if (!c->name || !c->source || !c->anim) {
        free(c->name);
        free(c->source);
        free(c->anim);
        return NULL;
    }
    c->kind = kind;
    c->duration = clip->duration;
    c->sample_rate = clip->sample_rate;
    r->clip_count++;
    return c;
}

static void finish_clip(vctx *v, skc_verify_clip *c)
{
    c->within_tolerance = 1;
    for (int b = 0; b < 2; ++b) {
        const skc_verify_limits *lim = b ? &v->rep->between : &v->rep->keys;
        for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
            skc_verify_stat s = fvec_stat(&v->acc[b][m]);
            v->acc[b][m].n = 0;
            (b ? c->between : c->keys)[m] = s;
            double limit =
                m == SKC_VERIFY_ROTATION ? lim->value[m] : lim->value[m] * v->rep->height / 100.0;
            if (s.count && !(s.max <= limit)) {
                c->within_tolerance = 0;
            }
            /* Skin, per vertex: its error less its own allowance. */
            if (m == SKC_VERIFY_SKIN && v->skin_allow && s.count &&
                !(v->skin_excess[b] <= v->skin_base[b])) {
                c->within_tolerance = 0;
            }
        }
        v->skin_excess[b] = -INFINITY;
    }
    c->pass = c->within_tolerance;
}

/* ---- own and by-name clips --------------------------------------------------- */

/* The travel a map for the model's own clips adds to one of them
 * (skc_retarget_own): speed * t * direction in model space, on the
 * translation of the root joint, so on everything below it too. */
typedef struct vtravel {
    int has;
    double speed;
    float direction[3];
    char *joint; /* the root joint's name */
} vtravel;

/* One clip of the model as its own map leaves it. */
typedef struct vown {
    char *anim; /* the model's animation, as imported */
    char *clip; /* the pack clip: anim, or the map's rename */
    vtravel travel;
} vown;

static const vown *find_own(const vown *owns, size_t count, const char *anim)
{
    for (size_t i = 0; i < count; ++i) {
        if (strcmp(owns[i].anim, anim) == 0) {
            return &owns[i];
        }
    }
    return NULL;
}

static const char *meta_value(const skr_pack *p, const char *key)
{
    for (uint32_t i = 0; i < p->meta_count; ++i) {
        if (strcmp(p->meta[i].key, key) == 0) {
            return p->meta[i].value;
        }
    }
    return NULL;
}

/* Does the pack's META (clip.NAME.speed, clip.NAME.direction, written with
 * %.9g, so a float reads back exactly) record travel (may be NULL)? Both
 * or neither must be there; a small slack absorbs a reader's rounding. */
static int meta_travel_agrees(const skr_pack *p, const char *clip, const vtravel *travel,
                              const char **speed_text, const char **direction_text)
{
    char key[320];
    snprintf(key, sizeof(key), "clip.%s.speed", clip);
    *speed_text = meta_value(p, key);
    snprintf(key, sizeof(key), "clip.%s.direction", clip);
    *direction_text = meta_value(p, key);
    if (!travel || !travel->has) {
        return !*speed_text && !*direction_text;
    }
    if (!*speed_text || !*direction_text) {
        return 0;
    }
    char *end = NULL;
    double speed = strtod(*speed_text, &end);
    if (end == *speed_text || *end != '\0' || !isfinite(speed) ||
        fabs(speed - travel->speed) > 1e-6 * fmax(1.0, fabs(travel->speed))) {
        return 0;
    }
    const char *q = *direction_text;
    for (int a = 0; a < 3; ++a) {
        double d = strtod(q, &end);
        if (end == q || !isfinite(d) || fabs(d - (double)travel->direction[a]) > 1e-6) {
            return 0;
        }
        q = end;
    }
    while (*q == ' ') {
        ++q;
    }
    return *q == '\0';
}

/* Record travel on the report's clip and check the META against it.
 * Returns 0, or -1 out of memory. */
static int note_travel(vctx *v, skc_verify_clip *c, const skr_clip *clip, const vtravel *travel,
                       const char *file)
{
    if (travel && travel->has) {
        c->has_travel = 1;
        c->speed = travel->speed;
        memcpy(c->direction, travel->direction, sizeof(c->direction));
        c->travel_joint = skc_strdup(travel->joint);
        if (!c->travel_joint) {
            return -1;
        }
    }
    const char *speed = NULL, *direction = NULL;
    if (meta_travel_agrees(v->pack, clip->name, travel, &speed, &direction)) {
        return 0;
    }
    c->travel_meta_mismatch = 1;
    if (travel && travel->has) {
        skc_log(v->log, SKC_LEVEL_WARNING, SKC_MSG_VERIFY_TRAVEL_MISMATCH, v->desc->pack,
                "clip '%s': the pack's META says speed %s, direction %s, but the --map for "
                "the model's own clips (%s) gives %.9g towards %.9g %.9g %.9g for '%s'; the clip "
                "fails (was the pack baked with another map?)",
                clip->name, speed ? speed : "(none)", direction ? direction : "(none)",
                v->desc->own_map, travel->speed, (double)travel->direction[0],
                (double)travel->direction[1], (double)travel->direction[2], file);
    } else {
        skc_log(v->log, SKC_LEVEL_WARNING, SKC_MSG_VERIFY_TRAVEL_MISMATCH, v->desc->pack,
                "clip '%s': the pack's META gives it travel (speed %s, direction %s) that %s; "
                "the clip fails (give the --map the bake had before any --anim)",
                clip->name, speed ? speed : "(none)", direction ? direction : "(none)",
                v->desc->own_map ? "the --map for the model's own clips does not add"
                                 : "no --map for the model's own clips was given to add");
    }
    return 0;
}

/* moved[n] = 1 for node root and every node below it. */
static void mark_subtree(const skc_source *src, int32_t root, uint8_t *moved)
{
    const size_t nn = skc_source_node_count(src);
    for (size_t n = 0; n < nn; ++n) {
        int32_t k = (int32_t)n;
        while (k >= 0 && k != root) {
            k = skc_source_node_parent(src, (size_t)k);
        }
        moved[n] = k == root;
    }
}

/* Map pack joints to source nodes by name. Returns the number found. */
static size_t map_joints(const vctx *v, const skc_source *src, int32_t *node_of)
{
    size_t found = 0;
    for (uint32_t j = 0; j < v->nj; ++j) {
        node_of[j] = skc_source_find_node(src, v->pack->joints[j].name);
        found += node_of[j] >= 0;
    }
    return found;
}

/* travel (own clips; may be NULL) is added to the source side. */
static int verify_full(vctx *v, const skc_source *src, size_t anim, const skr_clip *clip,
                       skc_verify_kind kind, const char *file, const vtravel *travel)
{
    skc_verify_clip *c = add_clip(v, clip, kind, file, skc_source_anim_name(src, anim));
    size_t nn = skc_source_node_count(src);
    const double duration = skc_source_anim_duration(src, anim);
    int32_t *node_of = malloc((v->nj ? v->nj : 1) * sizeof(int32_t));
    uint8_t *use = calloc(v->nj ? v->nj : 1, 1);
    uint8_t *moved = calloc(nn ? nn : 1, 1);
    skr_transform *src_local = malloc((nn ? nn : 1) * sizeof(skr_transform));
    float *src_global = malloc((nn ? nn : 1) * 16 * sizeof(float));
    size_t time_count = 0;
    vtime *times = make_times(src, anim, 0.0, duration, clip->duration, &time_count);
    int rc = -1;
    if (!c || !node_of || !use || !moved || !src_local || !src_global || !times) {
        vctx_oom(v, file);
        goto done;
    }
    if (kind == SKC_VERIFY_KIND_OWN && note_travel(v, c, clip, travel, file) != 0) {
        vctx_oom(v, file);
        goto done;
    }
    const int travels = kind == SKC_VERIFY_KIND_OWN && travel && travel->has;
    if (travels) {
        const int32_t root = skc_source_find_node(src, travel->joint);
        if (root < 0) {
            skc_log(v->log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_JOINT_MISSING, file,
                    "clip '%s': the joint '%s' that the --map's travel is on is not a node "
                    "of the file",
                    clip->name, travel->joint);
            goto done;
        }
        mark_subtree(src, root, moved);
    }
    size_t found = map_joints(v, src, node_of);
    if (kind == SKC_VERIFY_KIND_OWN && found < v->nj) {
        for (uint32_t j = 0; j < v->nj; ++j) {
            if (node_of[j] < 0) {
                skc_log(v->log, SKC_LEVEL_WARNING, SKC_MSG_VERIFY_JOINT_MISSING, file,
                        "pack joint '%s' is not a node of the source; it is left out of the "
                        "comparison (is this the file the pack was baked from?)",
                        v->pack->joints[j].name);
            }
        }
    }
    for (uint32_t j = 0; j < v->nj; ++j) {
        use[j] = kind == SKC_VERIFY_KIND_BY_NAME || node_of[j] >= 0;
        c->joint_count += use[j];
    }
    for (size_t i = 0; i < time_count && !v->oom; ++i) {
        if (sample_pack(v, clip, times[i].pack) != 0 ||
            skc_source_eval(src, (int)anim, times[i].src, src_local, src_global) != 0) {
            vctx_oom(v, file);
            goto done;
        }
        if (travels) {
            /* As skc_retarget_own: the travel at the clip's time, in model
             * space, moves the root joint and everything below it. */
            const double t = times[i].src < 0.0        ? 0.0
                             : times[i].src > duration ? duration
                                                       : times[i].src;
            for (size_t n = 0; n < nn; ++n) {
                for (int a = 0; moved[n] && a < 3; ++a) {
                    src_global[n * 16 + 12 + a] +=
                        (float)(travel->speed * t * (double)travel->direction[a]);
                }
            }
        }
        if (kind == SKC_VERIFY_KIND_OWN) {
            for (uint32_t j = 0; j < v->nj; ++j) {
                const float *g =
                    node_of[j] >= 0 ? &src_global[node_of[j] * 16] : &v->model_p[j * 16];
                memcpy(&v->model_s[j * 16], g, 16 * sizeof(float));
            }
        } else {
            /* The bake copies each matched channel's local keys onto the
             * joint; everything else keeps the pack's bind pose. */
            for (uint32_t j = 0; j < v->nj; ++j) {
                v->expect[j] = v->bind[j];
                if (node_of[j] < 0) {
                    continue;
                }
                unsigned kinds = skc_source_anim_kinds(src, anim, (size_t)node_of[j]);
                const skr_transform *s = &src_local[node_of[j]];
                if (kinds & SKC_SOURCE_TRANSLATION) {
                    memcpy(v->expect[j].translation, s->translation, sizeof(s->translation));
                }
                if (kinds & SKC_SOURCE_ROTATION) {
                    memcpy(v->expect[j].rotation, s->rotation, sizeof(s->rotation));
                }
                if (kinds & SKC_SOURCE_SCALE) {
                    memcpy(v->expect[j].scale, s->scale, sizeof(s->scale));
                }
            }
            skr_model_job mj = {v->pack, v->expect, v->nj, v->model_s, v->nj};
            if (skr_model_job_run(&mj) != SKR_OK) {
                goto done;
            }
        }
        measure_full(v, times[i].between, use);
        if (times[i].between) {
            c->between_times++;
        } else {
            c->key_times++;
        }
    }
    if (v->oom) {
        vctx_oom(v, file);
        goto done;
    }
    finish_clip(v, c);
    c->pass = c->within_tolerance && !c->travel_meta_mismatch;
    rc = 0;

done:
    free(node_of);
    free(use);
    free(moved);
    free(src_local);
    free(src_global);
    free(times);
    return rc;
}

/* ---- mapped clips ------------------------------------------------------------- */

typedef struct vbone {
    int32_t joint; /* pack joint */
    int32_t node;  /* source node */
    int copy;      /* rest "copy": compare local rotations */
} vbone;

/* With a map, a mapped joint's model-space rotation is
 *     G_target(t) = R(t) K,   R(t) = C G_source(t) G_source0^-1 C^-1,
 * where K (the rest alignment, the target rest pose and the bone's offset:
 * A G_target0 O in skc_retarget.h) does not depend on t. The source side
 * R(t) is computed from assimp's keys; K(t) = R(t)^-1 G_pack(t) is then
 * constant up to the bake's error, so the error at t is the angle between
 * K(t) and the mean of K over the clip's times. With rest "copy" the local
 * rotation is the source's times the offset, and the same is done with
 * local rotations. */
static int verify_mapped(vctx *v, const skc_source *src, const skc_model *target,
                         const skc_model *source, const skc_map *map, const skc_map_clip *mc,
                         const skr_clip *clip, const char *file)
{
    size_t anim = (size_t)mc->source_anim;
    skc_verify_clip *c =
        add_clip(v, clip, SKC_VERIFY_KIND_MAPPED, file, skc_source_anim_name(src, anim));
    size_t nn = skc_source_node_count(src);
    vbone *bones = malloc((map->bone_count ? map->bone_count : 1) * sizeof(*bones));
    skr_transform *src_local = malloc((nn ? nn : 1) * sizeof(skr_transform));
    float *src_global = malloc((nn ? nn : 1) * 16 * sizeof(float));
    float *rest_global = malloc((nn ? nn : 1) * 16 * sizeof(float));
    double start = mc->has_start ? mc->start : 0.0;
    double end = mc->has_end ? mc->end : skc_source_anim_duration(src, anim);
    if (end < start) {
        end = start;
    }
    size_t time_count = 0;
    vtime *times = make_times(src, anim, start, end, clip->duration, &time_count);
    float(*k)[4] = NULL;
    int rc = -1;
    if (!c || !bones || !src_local || !src_global || !rest_global || !times) {
        vctx_oom(v, file);
        goto done;
    }
    size_t nb = 0;
    for (size_t i = 0; i < map->bone_count; ++i) {
        const skc_map_bone *b = &map->bones[i];
        if (b->target_joint < 0 || b->source_joint < 0) {
            continue;
        }
        vbone *vb = &bones[nb];
        vb->joint = skr_pack_find_joint(v->pack, target->joints[b->target_joint].name);
        vb->node = skc_source_find_node(src, source->joints[b->source_joint].name);
        skc_map_rest rest = b->rest != SKC_MAP_REST_DEFAULT ? b->rest : map->rest;
        vb->copy = rest == SKC_MAP_REST_COPY;
        if (vb->joint >= 0 && vb->node >= 0) {
            ++nb;
        }
    }
    c->joint_count = nb;
    k = malloc((time_count * nb > 0 ? time_count * nb : 1) * sizeof(*k));
    if (!k || skc_source_eval(src, -1, 0.0, NULL, rest_global) != 0) {
        vctx_oom(v, file);
        goto done;
    }
    float cq[4], ci[4];
    skr_quat_normalize(cq, map->source_rotation);
    skr_quat_conjugate(ci, cq);
    for (size_t i = 0; i < time_count; ++i) {
        if (sample_pack(v, clip, times[i].pack) != 0 ||
            skc_source_eval(src, (int)anim, times[i].src, src_local, src_global) != 0) {
            vctx_oom(v, file);
            goto done;
        }
        for (size_t b = 0; b < nb; ++b) {
            float qp[4], r[4], ri[4], *kk = k[i * nb + b];
            if (bones[b].copy) {
                skr_quat_normalize(qp, v->pose[bones[b].joint].rotation);
                skr_quat_normalize(r, src_local[bones[b].node].rotation);
            } else {
                float gs[4], gs0[4], gs0i[4], t1[4], t2[4];
                mat_rotation(&v->model_p[bones[b].joint * 16], qp);
                mat_rotation(&src_global[bones[b].node * 16], gs);
                mat_rotation(&rest_global[bones[b].node * 16], gs0);
                skr_quat_conjugate(gs0i, gs0);
                skr_quat_mul(t1, gs, gs0i);
                skr_quat_mul(t2, cq, t1);
                skr_quat_mul(r, t2, ci);
            }
            skr_quat_conjugate(ri, r);
            skr_quat_mul(kk, ri, qp);
            skr_quat_normalize(kk, kk);
        }
        if (times[i].between) {
            c->between_times++;
        } else {
            c->key_times++;
        }
    }
    for (size_t b = 0; b < nb; ++b) {
        float mean[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        const float *ref = k[b];
        for (size_t i = 0; i < time_count; ++i) {
            const float *kk = k[i * nb + b];
            float sign = skr_quat_dot(kk, ref) < 0.0f ? -1.0f : 1.0f;
            for (int a = 0; a < 4; ++a) {
                mean[a] += sign * kk[a];
            }
        }
        skr_quat_normalize(mean, mean);
        for (size_t i = 0; i < time_count; ++i) {
            float e = degrees(skr_quat_angle(k[i * nb + b], mean));
            if (fvec_push(&v->acc[times[i].between][SKC_VERIFY_ROTATION], e)) {
                vctx_oom(v, file);
                goto done;
            }
        }
    }
    finish_clip(v, c);
    rc = 0;

done:
    free(bones);
    free(src_local);
    free(src_global);
    free(rest_global);
    free(times);
    free(k);
    return rc;
}

/* ---- putting it together --------------------------------------------------------- */

static int name_claimed(const vctx *v, const char *name)
{
    int32_t i = skr_pack_find_clip(v->pack, name);
    return i >= 0 && v->claimed[i];
}

/* The clip name skc_retarget_by_name gives: the anim's own name if free,
 * else the motion file's stem, else stem_2, stem_3, ... */
static int32_t by_name_clip(const vctx *v, const char *anim_name, const char *file, size_t index)
{
    if (anim_name[0] && !name_claimed(v, anim_name)) {
        return skr_pack_find_clip(v->pack, anim_name);
    }
    const char *base = file;
    for (const char *s = file; *s; ++s) {
        if (*s == '/' || *s == '\\') {
            base = s + 1;
        }
    }
    char stem[256], buf[300];
    size_t len = strlen(base);
    const char *dot = strrchr(base, '.');
    if (dot && dot != base) {
        len = (size_t)(dot - base);
    }
    if (len == 0 || len > 200) {
        snprintf(stem, sizeof(stem), "anim%zu", index);
    } else {
        snprintf(stem, sizeof(stem), "%.*s", (int)len, base);
    }
    snprintf(buf, sizeof(buf), "%s", stem);
    for (int n = 2; name_claimed(v, buf) && n < 100000; ++n) {
        snprintf(buf, sizeof(buf), "%s_%d", stem, n);
    }
    return skr_pack_find_clip(v->pack, buf);
}

/* Forwards errors only: the bake has already shown the warnings of
 * importing these files again. */

static int verify_anim_file(vctx *v, const skc_verify_anim *va, const skc_model *target,
                            size_t index)
{
    const skc_verify_desc *d = v->desc;
    const char *path = va->path;
    /* As the bake: --ticks-per-second is for the model, motion files use
     * their own. */
    skc_import_desc id = {0.0};
    skc_logger quiet = {skc_log_errors_only, v->log, 0, 0, 0};
    skc_source *src = skc_source_open(path, &id, v->log);
    if (!src) {
        return -1;
    }
    int rc = 0;
    if (!va->map) {
        for (size_t a = 0; a < skc_source_anim_count(src) && rc == 0; ++a) {
            const char *name = skc_source_anim_name(src, a);
            int32_t ci = by_name_clip(v, name, path, index);
            if (ci < 0 || v->claimed[ci]) {
                skc_log(v->log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_CLIP_MISSING, d->pack,
                        "no clip for animation '%s' of '%s' (applied by name)", name, path);
                rc = -1;
                break;
            }
            v->claimed[ci] = 1;
            rc = verify_full(v, src, a, &v->pack->clips[ci], SKC_VERIFY_KIND_BY_NAME, path, NULL);
        }
        skc_source_free(src);
        return rc;
    }

    skc_model source;
    memset(&source, 0, sizeof(source));
    skc_map *map = NULL;
    if (skc_import_file(path, &id, &source, &quiet) != 0 || quiet.error_count) {
        rc = -1;
        goto done;
    }
    map = skc_map_load(va->map, &quiet);
    if (!map || skc_map_validate(map, target, &source, &quiet) != 0 || quiet.error_count) {
        rc = -1;
        goto done;
    }
    for (size_t i = 0; i < map->clip_count && rc == 0; ++i) {
        const skc_map_clip *mc = &map->clips[i];
        int32_t ci = mc->name ? skr_pack_find_clip(v->pack, mc->name) : -1;
        if (ci < 0 || v->claimed[ci] || mc->source_anim < 0 ||
            (size_t)mc->source_anim >= skc_source_anim_count(src)) {
            skc_log(v->log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_CLIP_MISSING, d->pack,
                    "no clip '%s' for map '%s' with '%s'", mc->name ? mc->name : "?", va->map,
                    path);
            rc = -1;
            break;
        }
        v->claimed[ci] = 1;
        rc = verify_mapped(v, src, target, &source, map, mc, &v->pack->clips[ci], path);
    }

done:
    skc_map_free(map);
    skc_model_free(&source);
    skc_source_free(src);
    return rc;
}

static int check_limits(const skc_verify_limits *given, skc_verify_limits *out, int between,
                        skc_logger *log)
{
    skc_verify_limits def = skc_verify_default_limits(between);
    for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
        double x = given->value[m];
        if (!isfinite(x) || x < 0.0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, "",
                    "tolerance %s%s must be a number >= 0, not %g", between ? "between." : "",
                    skc_verify_metric_name((skc_verify_metric)m), x);
            return -1;
        }
        out->value[m] = x > 0.0 ? x : def.value[m];
    }
    return 0;
}

/* The default tolerances cover importing and resampling; a pack whose
 * clips are compressed may be off by what its codec's tolerance allows on
 * top (skc_verify_codec_allow), so each default, and no tolerance the
 * caller gave, grows by that. */
static void widen_for_codec(vctx *v)
{
    skc_verify_report *r = v->rep;
    r->allowance = skc_verify_codec_allow(v->pack, r->vertex_distance);
    if (!r->allowance.lossy) {
        return;
    }
    const double add[SKC_VERIFY_METRIC_COUNT] = {
        [SKC_VERIFY_POSITION] = 100.0 * r->allowance.position / r->height,
        [SKC_VERIFY_ROTATION] = r->allowance.rotation,
        [SKC_VERIFY_VERTEX] = 100.0 * r->allowance.vertex / r->height,
        [SKC_VERIFY_SKIN] = 100.0 * r->allowance.skin / r->height,
    };
    for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
        if (!(v->desc->keys.value[m] > 0.0)) {
            r->keys.value[m] += add[m];
        }
        if (!(v->desc->between.value[m] > 0.0)) {
            r->between.value[m] += add[m];
        }
    }
    /* Skin with its default tolerance is judged per vertex, against the
     * allowance at the vertex's own distance from its joints: the reported
     * limit (the largest allowance) holds them all. */
    if (v->desc->keys.value[SKC_VERIFY_SKIN] > 0.0 ||
        v->desc->between.value[SKC_VERIFY_SKIN] > 0.0 || v->pack->mesh_count == 0) {
        return;
    }
    v->skin_allow = calloc(v->pack->mesh_count, sizeof(*v->skin_allow));
    if (!v->skin_allow) {
        vctx_oom(v, v->desc->pack);
        return;
    }
    for (uint32_t m = 0; m < v->pack->mesh_count; ++m) {
        const uint32_t n = v->pack->meshes[m].vertex_count;
        v->skin_allow[m] = malloc((n ? n : 1) * sizeof(float));
        if (!v->skin_allow[m]) {
            vctx_oom(v, v->desc->pack);
            return;
        }
        for (uint32_t i = 0; i < n; ++i) {
            v->skin_allow[m][i] = (float)skc_verify_codec_skin_allow(v->pack, &r->allowance, m, i);
        }
    }
    for (int b = 0; b < 2; ++b) {
        v->skin_base[b] = (b ? r->between : r->keys).value[SKC_VERIFY_SKIN] * r->height / 100.0 -
                          r->allowance.skin;
        v->skin_excess[b] = -INFINITY;
    }
}

static void owns_free(vown *owns, size_t count)
{
    for (size_t i = 0; owns && i < count; ++i) {
        free(owns[i].anim);
        free(owns[i].clip);
        free(owns[i].travel.joint);
    }
    free(owns);
}

/* Apply the map for the model's own clips to target (the importer's model
 * of it) as the bake does, and collect per map clip the original animation
 * name, the clip's name and the travel added. target is changed as in the
 * bake (renames, travel keys), so --anim maps see the same model. Returns
 * 0, or -1 after an error was reported. */
static int apply_own_map(vctx *v, skc_model *target, skc_logger *quiet, vown **out, size_t *count)
{
    const skc_verify_desc *d = v->desc;
    skc_retarget_result result;
    memset(&result, 0, sizeof(result));
    vown *owns = NULL;
    size_t n = 0;
    int rc = -1;
    skc_map *map = skc_map_load(d->own_map, quiet);
    if (!map || skc_map_validate_own(map, target, quiet) != 0 || quiet->error_count) {
        goto done;
    }
    n = map->clip_count;
    owns = calloc(n ? n : 1, sizeof(*owns));
    if (!owns) {
        vctx_oom(v, d->own_map);
        goto done;
    }
    for (size_t i = 0; i < n; ++i) {
        owns[i].anim = skc_strdup(target->anims[map->clips[i].source_anim].name);
        owns[i].clip = skc_strdup(map->clips[i].name);
        if (!owns[i].anim || !owns[i].clip) {
            vctx_oom(v, d->own_map);
            goto done;
        }
    }
    if (skc_retarget_own(target, map, d->model, &result, quiet) != 0 || quiet->error_count) {
        goto done;
    }
    for (size_t r = 0; r < result.clip_count; ++r) {
        const skc_retarget_clip *rc_clip = &result.clips[r];
        for (size_t i = 0; i < n; ++i) {
            if (!rc_clip->has_speed || rc_clip->root_joint >= target->joint_count ||
                strcmp(owns[i].clip, rc_clip->name) != 0) {
                continue;
            }
            vtravel *t = &owns[i].travel;
            t->has = 1;
            t->speed = rc_clip->speed;
            memcpy(t->direction, rc_clip->direction, sizeof(t->direction));
            t->joint = skc_strdup(target->joints[rc_clip->root_joint].name);
            if (!t->joint) {
                vctx_oom(v, d->own_map);
                goto done;
            }
        }
    }
    rc = 0;

done:
    skc_retarget_result_free(&result);
    skc_map_free(map);
    if (rc != 0) {
        owns_free(owns, n);
        owns = NULL;
        n = 0;
    }
    *out = owns;
    *count = n;
    return rc;
}

/* The codec's error per clip (skc_verify_codec.h), against a lossless bake
 * of the same sources with the settings the pack records. */
static int verify_codec(vctx *v, const skc_import_desc *id, double rate)
{
    const skc_verify_desc *desc = v->desc;
    skc_bake_anim *anims = desc->anim_count ? calloc(desc->anim_count, sizeof(*anims)) : NULL;
    if (desc->anim_count && !anims) {
        vctx_oom(v, desc->pack);
        return -1;
    }
    for (size_t i = 0; i < desc->anim_count; ++i) {
        anims[i].path = desc->anims[i].path;
        anims[i].map = desc->anims[i].map;
    }
    skc_verify_codec_desc cd;
    memset(&cd, 0, sizeof(cd));
    cd.model = desc->model;
    cd.own_map = desc->own_map;
    cd.anims = anims;
    cd.anim_count = desc->anim_count;
    cd.ticks_per_second = id->ticks_per_second;
    cd.rate = rate;
    const int rc = skc_verify_codec_run(v->pack, desc->pack, &cd, &v->rep->codec, v->log);
    free(anims);
    return rc;
}

int skc_verify(const skc_verify_desc *desc, skc_verify_report *report, skc_logger *log)
{
    if (!report) {
        return -1;
    }
    memset(report, 0, sizeof(*report));
    if (!desc || !desc->pack || !desc->model || (desc->anim_count && !desc->anims)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, "", "skc_verify: pack and model are required");
        return -1;
    }
    if (!isfinite(desc->units_per_metre) || desc->units_per_metre < 0.0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, "",
                "units per metre must be a positive number, not %g", desc->units_per_metre);
        return -1;
    }
    if (check_limits(&desc->keys, &report->keys, 0, log) != 0 ||
        check_limits(&desc->between, &report->between, 1, log) != 0) {
        return -1;
    }

    vctx v;
    memset(&v, 0, sizeof(v));
    v.desc = desc;
    v.log = log;
    v.rep = report;
    skc_model target;
    memset(&target, 0, sizeof(target));
    skc_source *own = NULL;
    vown *owns = NULL;
    size_t own_count = 0;
    skc_logger quiet = {skc_log_errors_only, log, 0, 0, 0};
    int rc = -1;

    skr_result lr = skr_pack_load_file(desc->pack, NULL, &v.pack);
    if (lr != SKR_OK) {
        skc_log(log, SKC_LEVEL_ERROR,
                lr == SKR_ERR_IO ? SKC_MSG_FILE_UNREADABLE : SKC_MSG_PACK_INVALID, desc->pack,
                "cannot load the pack: %s", skr_result_str(lr));
        goto done;
    }
    report->pack = skc_strdup(desc->pack);
    report->model = skc_strdup(desc->model);
    v.nj = v.pack->joint_count;
    uint32_t nj1 = v.nj ? v.nj : 1;
    uint32_t max_vertices = 1;
    for (uint32_t m = 0; m < v.pack->mesh_count; ++m) {
        if (v.pack->meshes[m].vertex_count > max_vertices) {
            max_vertices = v.pack->meshes[m].vertex_count;
        }
    }
    v.pose = malloc(nj1 * sizeof(skr_transform));
    v.expect = malloc(nj1 * sizeof(skr_transform));
    v.bind = malloc(nj1 * sizeof(skr_transform));
    v.model_p = malloc((size_t)nj1 * 16 * sizeof(float));
    v.model_s = malloc((size_t)nj1 * 16 * sizeof(float));
    v.pal_p = malloc((size_t)nj1 * 16 * sizeof(float));
    v.pal_s = malloc((size_t)nj1 * 16 * sizeof(float));
    v.skin_p = malloc((size_t)max_vertices * 3 * sizeof(float));
    v.skin_s = malloc((size_t)max_vertices * 3 * sizeof(float));
    v.claimed = calloc(v.pack->clip_count ? v.pack->clip_count : 1, 1);
    if (!report->pack || !report->model || !v.pose || !v.expect || !v.bind || !v.model_p ||
        !v.model_s || !v.pal_p || !v.pal_s || !v.skin_p || !v.skin_s || !v.claimed) {
        vctx_oom(&v, desc->pack);
        goto done;
    }
    if (v.nj > 0 && skr_pack_bind_pose(v.pack, v.bind, v.nj) != SKR_OK) {
        goto done;
    }
    measure_height(&v);
    widen_for_codec(&v);

    /* The bake records the options that change the output in META; a
     * --ticks-per-second it used applies here too unless one is given. */
    skc_import_desc id = {desc->ticks_per_second};
    double rate = 0.0; /* the bake's --rate, for the codec's reference bake */
    for (uint32_t i = 0; i < v.pack->meta_count; ++i) {
        const skr_meta *m = &v.pack->meta[i];
        const char *model_base = strrchr(desc->model, '/');
        model_base = model_base ? model_base + 1 : desc->model;
        if (id.ticks_per_second == 0.0 && strcmp(m->key, "option") == 0 &&
            strncmp(m->value, "ticks-per-second=", 17) == 0) {
            char *end = NULL;
            double tps = strtod(m->value + 17, &end);
            if (end && *end == '\0' && isfinite(tps) && tps > 0.0) {
                id.ticks_per_second = tps;
            }
        } else if (strcmp(m->key, "option") == 0 && strncmp(m->value, "rate=", 5) == 0) {
            char *end = NULL;
            double hz = strtod(m->value + 5, &end);
            if (end && *end == '\0' && isfinite(hz) && hz > 0.0) {
                rate = hz;
            }
        } else if (strcmp(m->key, "source") == 0 && strcmp(m->value, model_base) != 0) {
            skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_VERIFY_OTHER_SOURCE, desc->pack,
                    "was baked from '%s', not '%s'", m->value, model_base);
        }
    }
    report->ticks_per_second = id.ticks_per_second;
    own = skc_source_open(desc->model, &id, log);
    if (!own) {
        goto done;
    }
    int any_map = desc->own_map != NULL;
    for (size_t i = 0; i < desc->anim_count; ++i) {
        any_map |= desc->anims[i].map != NULL;
        if (!desc->anims[i].path) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, "", "skc_verify: anim %zu has no path", i);
            goto done;
        }
    }
    /* Maps name the model's joints and clips; they are resolved against
     * the importer's model of it, as in the bake, the own map first. */
    if (any_map && (skc_import_file(desc->model, &id, &target, &quiet) != 0 || quiet.error_count)) {
        goto done;
    }
    if (desc->own_map && apply_own_map(&v, &target, &quiet, &owns, &own_count) != 0) {
        goto done;
    }
    for (size_t a = 0; a < skc_source_anim_count(own); ++a) {
        const char *name = skc_source_anim_name(own, a);
        const vown *o = find_own(owns, own_count, name);
        const char *clip_name = o ? o->clip : name;
        int32_t ci = skr_pack_find_clip(v.pack, clip_name);
        if (ci < 0 || v.claimed[ci]) {
            if (o && strcmp(o->clip, name) != 0) {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_CLIP_MISSING, desc->pack,
                        "has no clip '%s', the animation '%s' of '%s' as '%s' renames it",
                        clip_name, name, desc->model, desc->own_map);
            } else {
                skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_VERIFY_CLIP_MISSING, desc->pack,
                        "has no clip '%s', an animation of '%s'%s", name, desc->model,
                        desc->own_map ? ""
                                      : " (if a --map renamed it, give that --map before any "
                                        "--anim)");
            }
            goto done;
        }
        v.claimed[ci] = 1;
        if (verify_full(&v, own, a, &v.pack->clips[ci], SKC_VERIFY_KIND_OWN, desc->model,
                        o ? &o->travel : NULL) != 0) {
            goto done;
        }
    }
    if (desc->anim_count > 0) {
        for (size_t i = 0; i < desc->anim_count; ++i) {
            if (verify_anim_file(&v, &desc->anims[i], &target, i) != 0) {
                goto done;
            }
        }
    }
    for (uint32_t c = 0; c < v.pack->clip_count; ++c) {
        if (v.claimed[c]) {
            continue;
        }
        char **grown = realloc(report->unverified, (report->unverified_count + 1) * sizeof(char *));
        if (!grown) {
            vctx_oom(&v, desc->pack);
            goto done;
        }
        report->unverified = grown;
        report->unverified[report->unverified_count] = skc_strdup(v.pack->clips[c].name);
        if (!report->unverified[report->unverified_count]) {
            vctx_oom(&v, desc->pack);
            goto done;
        }
        report->unverified_count++;
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_VERIFY_NO_SOURCE, desc->pack,
                "clip '%s' comes from none of the sources given; not verified (give the "
                "--anim and --map the bake had)",
                v.pack->clips[c].name);
    }
    report->pass = report->unverified_count == 0;
    for (size_t i = 0; i < report->clip_count; ++i) {
        report->pass &= report->clips[i].pass;
    }
    if (skc_verify_meshes_run(v.pack, desc->model, &id, &report->meshes, &quiet) != 0) {
        goto done;
    }
    report->pass &= report->meshes.pass;
    if (verify_codec(&v, &id, rate) != 0) {
        goto done;
    }
    report->pass &= report->codec.pass;
    rc = 0;

done:
    for (int b = 0; b < 2; ++b) {
        for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
            free(v.acc[b][m].v);
        }
    }
    free(v.pose);
    free(v.expect);
    free(v.bind);
    free(v.model_p);
    free(v.model_s);
    free(v.pal_p);
    free(v.pal_s);
    free(v.skin_p);
    free(v.skin_s);
    for (uint32_t m = 0; v.skin_allow && m < v.pack->mesh_count; ++m) {
        free(v.skin_allow[m]);
    }
    free(v.skin_allow);
    free(v.claimed);
    skc_source_free(own);
    owns_free(owns, own_count);
    skc_model_free(&target);
    skr_pack_free(v.pack);
    if (rc != 0) {
        skc_verify_report_free(report);
    }
    return rc;
}

void skc_verify_report_free(skc_verify_report *report)
{
    if (!report) {
        return;
    }
    for (size_t i = 0; i < report->clip_count; ++i) {
        free(report->clips[i].name);
        free(report->clips[i].source);
        free(report->clips[i].anim);
        free(report->clips[i].travel_joint);
    }
    skc_verify_meshes_free(&report->meshes);
    skc_verify_codec_free(&report->codec);
    for (size_t i = 0; i < report->unverified_count; ++i) {
        free(report->unverified[i]);
    }
    free(report->clips);
    free(report->unverified);
    free(report->pack);
    free(report->model);
    memset(report, 0, sizeof(*report));
}

/* ---- printing ----------------------------------------------------------------- */

static const char *kind_name(skc_verify_kind kind)
{
    switch (kind) {
    case SKC_VERIFY_KIND_OWN:
        return "own";
    case SKC_VERIFY_KIND_BY_NAME:
        return "by-name";
    case SKC_VERIFY_KIND_MAPPED:
        return "mapped";
    default:
        return "?";
    }
}

void skc_verify_json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (; s && *s; ++s) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\') {
            fprintf(out, "\\%c", ch);
        } else if (ch < 0x20) {
            fprintf(out, "\\u%04x", ch);
        } else {
            fputc(ch, out);
        }
    }
    fputc('"', out);
}

static double limit_units(const skc_verify_report *r, int m, const skc_verify_limits *l)
{
    return m == SKC_VERIFY_ROTATION ? l->value[m] : l->value[m] * r->height / 100.0;
}

static void print_json(const skc_verify_report *r, FILE *out)
{
    fprintf(out, "{\n  \"pack\": ");
    skc_verify_json_string(out, r->pack);
    fprintf(out, ",\n  \"model\": ");
    skc_verify_json_string(out, r->model);
    fprintf(out,
            ",\n  \"height\": %.9g,\n  \"height_from\": \"%s\",\n  \"units_per_metre\": %.9g,"
            "\n  \"units_guessed\": %s,\n  \"vertex_distance\": %.9g,\n"
            "  \"ticks_per_second\": %.9g,\n  \"pass\": %s,\n",
            r->height, r->height_from_skeleton ? "skeleton" : "meshes", r->units_per_metre,
            r->units_guessed ? "true" : "false", r->vertex_distance, r->ticks_per_second,
            r->pass ? "true" : "false");
    skc_verify_meshes_print(&r->meshes, out, 1);
    skc_verify_codec_print(&r->codec, out, 1);
    fprintf(out, "  \"tolerances\": {");
    for (int b = 0; b < 2; ++b) {
        const skc_verify_limits *l = b ? &r->between : &r->keys;
        fprintf(out, "%s\"%s\": {", b ? ", " : "", b ? "between" : "keys");
        for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
            fprintf(out, "%s\"%s\": %.9g", m ? ", " : "",
                    skc_verify_metric_name((skc_verify_metric)m), l->value[m]);
        }
        fprintf(out, "}");
    }
    fprintf(out, "},\n  \"codec_allowance\": ");
    if (r->allowance.lossy) {
        fprintf(out, "{\"position\": %.9g, \"rotation\": %.9g, \"vertex\": %.9g, \"skin\": %.9g}",
                r->allowance.position, r->allowance.rotation, r->allowance.vertex,
                r->allowance.skin);
    } else {
        fprintf(out, "null");
    }
    fprintf(out, ",\n  \"clips\": [");
    for (size_t i = 0; i < r->clip_count; ++i) {
        const skc_verify_clip *c = &r->clips[i];
        fprintf(out, "%s\n    {\"name\": ", i ? "," : "");
        skc_verify_json_string(out, c->name);
        fprintf(out, ", \"kind\": \"%s\", \"source\": ", kind_name(c->kind));
        skc_verify_json_string(out, c->source);
        fprintf(out, ", \"anim\": ");
        skc_verify_json_string(out, c->anim);
        fprintf(out,
                ", \"duration\": %.9g, \"sample_rate\": %.9g, \"key_times\": %zu, "
                "\"between_times\": %zu, \"joints\": %zu, \"pass\": %s",
                c->duration, c->sample_rate, c->key_times, c->between_times, c->joint_count,
                c->pass ? "true" : "false");
        if (c->has_travel) {
            fprintf(out,
                    ", \"travel\": {\"speed\": %.9g, \"direction\": [%.9g, %.9g, %.9g], "
                    "\"joint\": ",
                    c->speed, (double)c->direction[0], (double)c->direction[1],
                    (double)c->direction[2]);
            skc_verify_json_string(out, c->travel_joint);
            fprintf(out, "}");
        } else {
            fprintf(out, ", \"travel\": null");
        }
        fprintf(out, ", \"travel_meta_agrees\": %s", c->travel_meta_mismatch ? "false" : "true");
        for (int b = 0; b < 2; ++b) {
            const skc_verify_stat *s = b ? c->between : c->keys;
            const skc_verify_limits *l = b ? &r->between : &r->keys;
            fprintf(out, ",\n     \"%s\": {", b ? "between" : "keys");
            int first = 1;
            for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
                if (!s[m].count) {
                    continue;
                }
                fprintf(out, "%s\"%s\": {\"max\": %.9g, \"p99\": %.9g, \"limit\": %.9g",
                        first ? "" : ", ", skc_verify_metric_name((skc_verify_metric)m), s[m].max,
                        s[m].p99, limit_units(r, m, l));
                if (m != SKC_VERIFY_ROTATION) {
                    fprintf(out, ", \"max_percent\": %.9g, \"p99_percent\": %.9g",
                            100.0 * s[m].max / r->height, 100.0 * s[m].p99 / r->height);
                }
                fprintf(out, "}");
                first = 0;
            }
            fprintf(out, "}");
        }
        fprintf(out, "}");
    }
    fprintf(out, "%s],\n  \"unverified\": [", r->clip_count ? "\n  " : "");
    for (size_t i = 0; i < r->unverified_count; ++i) {
        fprintf(out, "%s", i ? ", " : "");
        skc_verify_json_string(out, r->unverified[i]);
    }
    fprintf(out, "]\n}\n");
}

static void print_cell(FILE *out, const skc_verify_report *r, int m, const skc_verify_stat *s,
                       double limit)
{
    char cell[64];
    if (!s->count) {
        snprintf(cell, sizeof(cell), "-");
    } else if (m == SKC_VERIFY_ROTATION) {
        snprintf(cell, sizeof(cell), "%.4f / %.4f deg%s", s->max, s->p99,
                 s->max <= limit ? "" : " !");
    } else {
        snprintf(cell, sizeof(cell), "%.3g / %.3g (%.4f%%)%s", s->max, s->p99,
                 100.0 * s->max / r->height, s->max <= limit ? "" : " !");
    }
    fprintf(out, "  %-36s", cell);
}

void skc_verify_print(const skc_verify_report *r, FILE *out, int json)
{
    if (!r || !out) {
        return;
    }
    if (json) {
        print_json(r, out);
        return;
    }
    fprintf(out, "verify %s against %s\n", r->pack ? r->pack : "?", r->model ? r->model : "?");
    fprintf(out,
            "  height %.6g units (%s); %.6g units per metre (%s); virtual vertices %.6g units "
            "(3 cm) from each joint\n",
            r->height, r->height_from_skeleton ? "skeleton extent" : "bind-pose mesh bounds",
            r->units_per_metre, r->units_guessed ? "guessed from the height" : "given",
            r->vertex_distance);
    fprintf(out, "  tolerances (max): at keys");
    for (int b = 0; b < 2; ++b) {
        const skc_verify_limits *l = b ? &r->between : &r->keys;
        if (b) {
            fprintf(out, "; between keys");
        }
        fprintf(out, " position %g%%, rotation %g deg, vertex %g%%, skin %g%%",
                l->value[SKC_VERIFY_POSITION], l->value[SKC_VERIFY_ROTATION],
                l->value[SKC_VERIFY_VERTEX], l->value[SKC_VERIFY_SKIN]);
    }
    fprintf(out, "\n");
    if (r->allowance.lossy) {
        const skc_verify_codec_allowance *a = &r->allowance;
        fprintf(
            out,
            "  (each default includes what the codec's tolerance allows: position %.3g%%, "
            "rotation %.3g deg, vertex %.3g%%, skin up to %.3g%%, each vertex at its own distance "
            "from its joints)\n",
            100.0 * a->position / r->height, a->rotation, 100.0 * a->vertex / r->height,
            100.0 * a->skin / r->height);
    }
    for (size_t i = 0; i < r->clip_count; ++i) {
        const skc_verify_clip *c = &r->clips[i];
        fprintf(out,
                "\nclip '%s' (%s, from '%s' of %s): %.4g s at %.6g Hz, %zu key time%s + %zu "
                "midpoint%s, %zu joint%s: %s\n",
                c->name, kind_name(c->kind), c->anim, c->source, c->duration, c->sample_rate,
                c->key_times, c->key_times == 1 ? "" : "s", c->between_times,
                c->between_times == 1 ? "" : "s", c->joint_count, c->joint_count == 1 ? "" : "s",
                c->pass ? "PASS" : "FAIL");
        if (c->has_travel) {
            fprintf(out,
                    "  travel %.6g units/s towards %.4f %.4f %.4f on joint '%s' (--map), "
                    "added to the source%s\n",
                    c->speed, (double)c->direction[0], (double)c->direction[1],
                    (double)c->direction[2], c->travel_joint,
                    c->travel_meta_mismatch ? "; the pack's META disagrees !" : "");
        } else if (c->travel_meta_mismatch) {
            fprintf(out, "  travel: the pack's META gives some, the sources none !\n");
        }
        fprintf(out, "  %-10s  %-36s  %-36s\n", "max / p99", "at keys", "between keys");
        for (int m = 0; m < SKC_VERIFY_METRIC_COUNT; ++m) {
            if (!c->keys[m].count && !c->between[m].count) {
                continue;
            }
            fprintf(out, "  %-10s", skc_verify_metric_name((skc_verify_metric)m));
            print_cell(out, r, m, &c->keys[m], limit_units(r, m, &r->keys));
            print_cell(out, r, m, &c->between[m], limit_units(r, m, &r->between));
            fprintf(out, "\n");
        }
    }
    for (size_t i = 0; i < r->unverified_count; ++i) {
        fprintf(out, "\nclip '%s': not verified (no source given for it)\n", r->unverified[i]);
    }
    skc_verify_meshes_print(&r->meshes, out, 0);
    skc_verify_codec_print(&r->codec, out, 0);
    fprintf(out, "\nverify: %s (%zu clip%s checked, %zu not verified)\n", r->pass ? "PASS" : "FAIL",
            r->clip_count, r->clip_count == 1 ? "" : "s", r->unverified_count);
}
