/*
 * skc_automap.c - pairing two bodies into a retarget map (skc_automap.h).
 *
 * Candidates come from the labels of skc_body: the same part on the same
 * side, spine and neck joints matched in order by how far up they are.
 * They are checked in order of importance (hips, legs, spine, arms, neck,
 * head, toes, fingers), each against the pairs already kept, so a doubtful
 * pair can never push out a sure one.
 */
#include "skc_automap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pose.h"
#include "skc_retarget.h"
#include "skr_math.h"

/* A source bone's rest direction may differ from its target's by this
 * much (degrees) before the pair is refused; arms more (T against A). */
static float direction_limit(skc_part part)
{
    switch (part) {
    case SKC_PART_THIGH:
    case SKC_PART_SHIN:
        return 50.0f;
    case SKC_PART_SPINE:
    case SKC_PART_CHEST:
    case SKC_PART_NECK:
    case SKC_PART_FOOT:
    case SKC_PART_TOE:
        return 60.0f;
    case SKC_PART_CLAVICLE:
        return 75.0f;
    case SKC_PART_UPPERARM:
    case SKC_PART_FOREARM:
        return 110.0f;
    default:
        return 90.0f;
    }
}

/* Bone lengths, as parts of each skeleton's legs, may differ by this
 * factor (a dwarf's arms are short). */
#define LENGTH_FACTOR 2.5f
/* Spine and neck joints pair only this close in how far up they are. */
#define FRACTION_LIMIT 0.5f
/* Below this many leg lengths per second the motion walks in place. */
#define IN_PLACE_SPEED 0.25f

static int is_torso(skc_part part)
{
    return part >= SKC_PART_ROOT && part <= SKC_PART_HEAD;
}

/* ---- axes ---------------------------------------------------------------- */

static void quat_from_matrix(float q[4], const float m[3][3])
{
    /* m[row][col] */
    float tr = m[0][0] + m[1][1] + m[2][2];
    if (tr > 0.0f) {
        float s = sqrtf(tr + 1.0f) * 2.0f;
        q[3] = 0.25f * s;
        q[0] = (m[2][1] - m[1][2]) / s;
        q[1] = (m[0][2] - m[2][0]) / s;
        q[2] = (m[1][0] - m[0][1]) / s;
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        float s = sqrtf(1.0f + m[0][0] - m[1][1] - m[2][2]) * 2.0f;
        q[3] = (m[2][1] - m[1][2]) / s;
        q[0] = 0.25f * s;
        q[1] = (m[0][1] + m[1][0]) / s;
        q[2] = (m[0][2] + m[2][0]) / s;
    } else if (m[1][1] > m[2][2]) {
        float s = sqrtf(1.0f + m[1][1] - m[0][0] - m[2][2]) * 2.0f;
        q[3] = (m[0][2] - m[2][0]) / s;
        q[0] = (m[0][1] + m[1][0]) / s;
        q[1] = 0.25f * s;
        q[2] = (m[1][2] + m[2][1]) / s;
    } else {
        float s = sqrtf(1.0f + m[2][2] - m[0][0] - m[1][1]) * 2.0f;
        q[3] = (m[1][0] - m[0][1]) / s;
        q[0] = (m[0][2] + m[2][0]) / s;
        q[1] = (m[1][2] + m[2][1]) / s;
        q[2] = 0.25f * s;
    }
    skr_quat_normalize(q, q);
}

static float round_degrees(double d)
{
    double r = floor(d + 0.5);
    if (fabs(d - r) < 0.01) {
        d = r;
    }
    if (d <= -180.0) {
        d += 360.0; /* half a turn reads as 180, not -180 */
    }
    return d == 0.0 ? 0.0f : (float)d; /* no -0 */
}

/* The rotation taking the source's (left, up, forward) onto the target's,
 * and its Euler angles in the map's convention (R = Rz Ry Rx). */
static void find_rotation(skc_automap *map)
{
    const skc_body *t = &map->target, *s = &map->source;
    const float *tf[3] = {t->left, t->up, t->forward}, *sf[3] = {s->left, s->up, s->forward};
    float r[3][3];
    for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 3; ++k) {
            r[i][k] = 0.0f;
            for (int a = 0; a < 3; ++a) {
                r[i][k] += tf[a][i] * sf[a][k];
            }
        }
    }
    quat_from_matrix(map->source_rotation, r);
    double x, y, z;
    double sy = -r[2][0];
    sy = sy > 1.0 ? 1.0 : sy < -1.0 ? -1.0 : sy;
    y = asin(sy);
    if (fabs(sy) < 0.99999) {
        x = atan2(r[2][1], r[2][2]);
        z = atan2(r[1][0], r[0][0]);
    } else {
        x = atan2(-r[1][2], r[1][1]);
        z = 0.0;
    }
    const double deg = 57.29577951308232, pi = 3.14159265358979323846;
    /* (x + 180, 180 - y, z + 180) is the same rotation; say it with the
     * smaller angles ([0, 180, 0] rather than [180, 0, 180]). */
    double ax = x > 0.0 ? x - pi : x + pi, ay = y > 0.0 ? pi - y : -pi - y;
    double az = z > 0.0 ? z - pi : z + pi;
    if (fabs(ax) + fabs(ay) + fabs(az) < fabs(x) + fabs(y) + fabs(z) - 1e-6) {
        x = ax;
        y = ay;
        z = az;
    }
    map->euler[0] = round_degrees(x * deg);
    map->euler[1] = round_degrees(y * deg);
    map->euler[2] = round_degrees(z * deg);
    /* Use what the map will say, so the checks see what the bake does. */
    skc_map_euler_to_quat(map->source_rotation, map->euler);
    const float ident[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    map->has_rotation = skr_quat_angle(map->source_rotation, ident) > 1e-4f;
}

/* ---- candidates ------------------------------------------------------------ */

typedef struct candidate {
    int target, source;
    skc_part part;
    skc_side side;
    int index;
} candidate;

typedef struct list {
    candidate *items;
    size_t count, cap;
    int failed;
} list;

static void push(list *l, int target, int source, skc_part part, skc_side side, int index)
{
    if (l->count == l->cap) {
        size_t cap = l->cap ? l->cap * 2 : 32;
        candidate *grown = realloc(l->items, cap * sizeof(*grown));
        if (!grown) {
            l->failed = 1;
            return;
        }
        l->items = grown;
        l->cap = cap;
    }
    l->items[l->count++] = (candidate){target, source, part, side, index};
}

static int left_out_add(skc_automap *map, int target, int source, skc_part part, skc_side side,
                        const char *why)
{
    skc_automap_unpaired *grown =
        realloc(map->left_out, (map->left_out_count + 1) * sizeof(*grown));
    if (!grown) {
        return -1;
    }
    map->left_out = grown;
    skc_automap_unpaired *u = &map->left_out[map->left_out_count++];
    memset(u, 0, sizeof(*u));
    u->target = target;
    u->source = source;
    u->part = part;
    u->side = side;
    snprintf(u->why, sizeof(u->why), "%s", why);
    return 0;
}

static void part_text(char *out, size_t size, skc_part part, skc_side side, int index)
{
    if (part == SKC_PART_SPINE || part == SKC_PART_NECK) {
        snprintf(out, size, "%s %d", skc_part_name(part), index + 1);
    } else if (part == SKC_PART_CHEST && index > 0) {
        snprintf(out, size, "upper chest %d", index);
    } else if (part >= SKC_PART_THUMB) {
        snprintf(out, size, "%s %s %d", skc_side_name(side), skc_part_name(part), index);
    } else if (side != SKC_SIDE_NONE) {
        snprintf(out, size, "%s %s", skc_side_name(side), skc_part_name(part));
    } else {
        snprintf(out, size, "%s", skc_part_name(part));
    }
}

/* Joints of body labelled part (midline), in index order. */
static int collect(const skc_body *b, skc_part part, int *out, int max)
{
    int n = 0;
    for (int index = 0; n < max; ++index) {
        int j = skc_body_find_part(b, part, SKC_SIDE_NONE, index);
        if (j < 0) {
            break;
        }
        out[n++] = j;
    }
    return n;
}

/* Spine or neck joints paired one to one, in order, by how far up they
 * are: the fewer side all matched, the other's closest kept. */
static void chain_candidates(skc_automap *map, list *l, skc_part part)
{
    enum { MAX = 32 };
    int t[MAX], s[MAX];
    const int nt = collect(&map->target, part, t, MAX), ns = collect(&map->source, part, s, MAX);
    const int swap = ns > nt;
    const int *a = swap ? t : s, *b = swap ? s : t; /* a: the fewer */
    const int na = swap ? nt : ns, nb = swap ? ns : nt;
    const skc_body *ba = swap ? &map->target : &map->source;
    const skc_body *bb = swap ? &map->source : &map->target;
    if (na == 0) {
        for (int j = 0; j < nb; ++j) {
            push(l, swap ? -1 : b[j], swap ? b[j] : -1, part, SKC_SIDE_NONE,
                 bb->joints[b[j]].index);
        }
        return;
    }
    /* cost[i][j]: a[0..i] matched within b[0..j], a[i] to b[j] or earlier. */
    float cost[MAX + 1][MAX + 1];
    unsigned char take[MAX + 1][MAX + 1];
    memset(take, 0, sizeof(take));
    for (int j = 0; j <= nb; ++j) {
        cost[0][j] = 0.0f;
    }
    for (int i = 1; i <= na; ++i) {
        cost[i][i - 1] = INFINITY;
        for (int j = i; j <= nb; ++j) {
            float with = cost[i - 1][j - 1] +
                         fabsf(ba->joints[a[i - 1]].fraction - bb->joints[b[j - 1]].fraction);
            float without = j > i ? cost[i][j - 1] : INFINITY;
            take[i][j] = with <= without;
            cost[i][j] = take[i][j] ? with : without;
        }
    }
    /* Back from the end; once as many joints are left on both sides,
     * each takes the next. */
    int match[MAX];
    for (int i = na, j = nb; i > 0; --j) {
        if (j == i || take[i][j]) {
            match[i - 1] = j - 1;
            --i;
        }
    }
    unsigned char used[MAX] = {0};
    for (int i = 0; i < na; ++i) {
        int ta = swap ? a[i] : b[match[i]], sa = swap ? b[match[i]] : a[i];
        push(l, ta, sa, part, SKC_SIDE_NONE, map->target.joints[ta].index);
        used[match[i]] = 1;
    }
    /* The rest of the longer side pairs with nothing; say so. */
    for (int j = 0; j < nb; ++j) {
        if (!used[j]) {
            push(l, swap ? -1 : b[j], swap ? b[j] : -1, part, SKC_SIDE_NONE,
                 bb->joints[b[j]].index);
        }
    }
}

static void limb_candidates(skc_automap *map, list *l, const skc_part *parts, int count)
{
    const skc_body *t = &map->target, *s = &map->source;
    for (int k = 0; k < count; ++k) {
        for (int side = SKC_SIDE_LEFT; side <= SKC_SIDE_RIGHT; ++side) {
            int tj = skc_body_find_part(t, parts[k], (skc_side)side, 0);
            int sj = skc_body_find_part(s, parts[k], (skc_side)side, 0);
            push(l, tj, sj, parts[k], (skc_side)side, 0);
        }
    }
}

static void finger_candidates(skc_automap *map, list *l)
{
    for (size_t j = 0; j < map->target.joint_count; ++j) {
        const skc_body_joint *bj = &map->target.joints[j];
        if (bj->part >= SKC_PART_THUMB) {
            int sj = skc_body_find_part(&map->source, bj->part, bj->side, bj->index);
            if (sj >= 0) {
                push(l, (int)j, sj, bj->part, bj->side, bj->index);
            }
        }
    }
}

/* ---- checks -------------------------------------------------------------- */

static const char *name_of(const skc_model *m, int j)
{
    return j >= 0 && m->joints[j].name ? m->joints[j].name : "";
}

/* Whether the pair keeps the skeletons' order with every pair kept so
 * far; *with receives the pair it would break. */
static int keeps_order(const skc_automap *map, int t, int s, int *with)
{
    for (size_t i = 0; i < map->pair_count; ++i) {
        const skc_automap_pair *p = &map->pairs[i];
        if (skc_body_is_ancestor(&map->target, p->target, t) !=
                skc_body_is_ancestor(&map->source, p->source, s) ||
            skc_body_is_ancestor(&map->target, t, p->target) !=
                skc_body_is_ancestor(&map->source, s, p->source)) {
            *with = (int)i;
            return 0;
        }
    }
    return 1;
}

static void name_evidence(char *out, size_t size, const skc_model *m, const skc_body_joint *bj,
                          int j)
{
    if (bj->name_agrees > 0) {
        snprintf(out, size, "'%s' says %s", name_of(m, j), bj->name.words);
    } else {
        snprintf(out, size, "'%s' says nothing of it", name_of(m, j));
    }
}

/* Check one candidate; keep it as a pair or list it as left out. */
static int check(skc_automap *map, const candidate *c, skc_logger *log)
{
    const skc_body *tb = &map->target, *sb = &map->source;
    char part[64], why[320];
    part_text(part, sizeof(part), c->part, c->side, c->index);
    if (c->target < 0 || c->source < 0) {
        /* Found on one side only: nothing to check, just say so. */
        if (c->target < 0 && c->source < 0) {
            return 0;
        }
        snprintf(why, sizeof(why), "the %s has no %s", c->target < 0 ? "target" : "source", part);
        return left_out_add(map, c->target, c->source, c->part, c->side, why);
    }
    const skc_body_joint *tj = &tb->joints[c->target], *sj = &sb->joints[c->source];
    const char *tn = name_of(map->target_model, c->target);
    const char *sn = name_of(map->source_model, c->source);
    why[0] = '\0';
    float degrees = -1.0f;
    if (tj->name_agrees < 0 || sj->name_agrees < 0) {
        const skc_body_joint *bad = tj->name_agrees < 0 ? tj : sj;
        snprintf(why, sizeof(why), "'%s' lies where the %s is, but its name says %s",
                 bad == tj ? tn : sn, part, bad->name.words);
    }
    int with = -1;
    if (!why[0] && !keeps_order(map, c->target, c->source, &with)) {
        const skc_automap_pair *p = &map->pairs[with];
        snprintf(why, sizeof(why),
                 "it would turn the skeletons' order around with %s <- %s (one is above the "
                 "other in one file only)",
                 name_of(map->target_model, p->target), name_of(map->source_model, p->source));
    }
    if (!why[0] && tj->length > 0.0f && sj->length > 0.0f) {
        float ds[3];
        skr_quat_rotate(ds, map->source_rotation, sj->dir);
        float d = skc_v3_dot(tj->dir, ds);
        d = d > 1.0f ? 1.0f : d < -1.0f ? -1.0f : d;
        degrees = acosf(d) * 57.2957795f;
        if (degrees > direction_limit(c->part)) {
            snprintf(why, sizeof(why),
                     "their rest directions differ by %.0f degrees (more than %.0f for a %s)",
                     (double)degrees, (double)direction_limit(c->part), skc_part_name(c->part));
        }
        /* Limbs only: where a spine's pivots sit says little. */
        float rt = tj->length / tb->leg_length, rs = sj->length / sb->leg_length;
        if (!why[0] && !is_torso(c->part) && (rt > LENGTH_FACTOR * rs || rs > LENGTH_FACTOR * rt)) {
            snprintf(why, sizeof(why),
                     "their lengths are out of proportion (%.2f and %.2f of the legs)", (double)rt,
                     (double)rs);
        }
    }
    if (!why[0] && (c->part == SKC_PART_SPINE || c->part == SKC_PART_NECK) &&
        fabsf(tj->fraction - sj->fraction) > FRACTION_LIMIT) {
        snprintf(why, sizeof(why), "they are at different heights of the %s (%.2f and %.2f)",
                 skc_part_name(c->part), (double)tj->fraction, (double)sj->fraction);
    }
    if (why[0]) {
        char pair[96];
        snprintf(pair, sizeof(pair), "%s <- %s", tn, sn);
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_SUGGEST_LEFT_OUT, map->target_file,
                "%s (%s) left out: %s", pair, part, why);
        return left_out_add(map, c->target, c->source, c->part, c->side, why);
    }

    skc_automap_pair *grown = realloc(map->pairs, (map->pair_count + 1) * sizeof(*grown));
    if (!grown) {
        return -1;
    }
    map->pairs = grown;
    skc_automap_pair *p = &map->pairs[map->pair_count++];
    memset(p, 0, sizeof(*p));
    p->target = c->target;
    p->source = c->source;
    p->part = c->part;
    p->side = c->side;
    p->index = c->index;
    p->rest_degrees = degrees;
    p->is_root = c->part == SKC_PART_ROOT;
    p->rest = is_torso(c->part) ? SKC_MAP_REST_DELTA : SKC_MAP_REST_DEFAULT;
    p->sure = tj->name_agrees > 0 && sj->name_agrees > 0 ? SKC_AUTOMAP_SURE_HIGH
                                                         : SKC_AUTOMAP_SURE_MEDIUM;
    /* Why, in words. */
    char tw[128], sw[128];
    name_evidence(tw, sizeof(tw), map->target_model, tj, c->target);
    name_evidence(sw, sizeof(sw), map->source_model, sj, c->source);
    size_t used = (size_t)snprintf(p->why, sizeof(p->why), "%s (%s): %s; %s; %s", part,
                                   p->sure == SKC_AUTOMAP_SURE_HIGH ? "sure" : "likely",
                                   tj->how ? tj->how : "", tw, sw);
    if (used < sizeof(p->why) && c->side != SKC_SIDE_NONE &&
        ((tj->name.side && tj->name.side != c->side) ||
         (sj->name.side && sj->name.side != c->side))) {
        used += (size_t)snprintf(p->why + used, sizeof(p->why) - used,
                                 "; both on the %s by geometry (the names' sides are those "
                                 "of a mirrored file)",
                                 skc_side_name(c->side));
    }
    if (used < sizeof(p->why) && degrees >= 0.0f) {
        snprintf(p->why + used, sizeof(p->why) - used, "; rest directions %.0f degrees apart",
                 (double)degrees);
    }
    return 0;
}

/* ---- settings ------------------------------------------------------------------ */

/* The motion's own travel: its hips' horizontal path from the first to the
 * last time, in leg lengths per second. */
static int source_speed(const skc_automap *map, float *out)
{
    const skc_model *m = map->source_model;
    const skc_anim *anim = &m->anims[0];
    *out = 0.0f;
    if (!(anim->duration > 0.0) || map->source.root < 0) {
        return 0;
    }
    skc_pose p;
    int *chan = skc_pose_channel_table(anim, m->joint_count);
    if (!chan || skc_pose_alloc(&p, m->joint_count) != 0) {
        free(chan);
        return -1;
    }
    float a[3], b[3], d[3], h[3];
    skc_pose_sample(&p, m, anim, chan, 0.0);
    skc_mat_origin(a, p.gm[map->source.root]);
    skc_pose_sample(&p, m, anim, chan, anim->duration);
    skc_mat_origin(b, p.gm[map->source.root]);
    skc_v3_sub(d, b, a);
    skc_v3_horizontal(h, d, map->source.up);
    *out = skc_v3_len(h) / (float)anim->duration / map->source.leg_length;
    skc_pose_free(&p);
    free(chan);
    return 0;
}

static int name_clips(skc_automap *map)
{
    const skc_model *s = map->source_model;
    map->clip_names = calloc(s->anim_count, sizeof(char *));
    skc_anim *made = calloc(s->anim_count, sizeof(*made));
    if (!map->clip_names || !made) {
        free(made);
        return -1;
    }
    map->clip_count = s->anim_count;
    int rc = 0;
    for (size_t a = 0; a < s->anim_count; ++a) {
        map->clip_names[a] =
            skc_retarget_unique_name(map->target_model, made, a, NULL, map->source_file, a);
        made[a].name = map->clip_names[a];
        if (!map->clip_names[a]) {
            rc = -1;
            break;
        }
    }
    free(made); /* the names belong to clip_names */
    return rc;
}

int skc_automap_suggest(const skc_model *target, const skc_model *source,
                        const skc_automap_desc *desc, skc_automap *out, skc_logger *log)
{
    memset(out, 0, sizeof(*out));
    out->target_model = target;
    out->source_model = source;
    out->target_file = skc_strdup(desc && desc->target_file ? desc->target_file : "");
    out->source_file = skc_strdup(desc && desc->source_file ? desc->source_file : "");
    if (!out->target_file || !out->source_file) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, "", "out of memory");
        return -1;
    }
    if (source->anim_count == 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, out->source_file,
                "has no animation; --suggest-map wants a motion file with motion in it");
        return -1;
    }
    char why[256];
    const skc_model *models[2] = {target, source};
    skc_body *bodies[2] = {&out->target, &out->source};
    const char *files[2] = {out->target_file, out->source_file};
    for (int k = 0; k < 2; ++k) {
        if (skc_body_find(models[k], bodies[k], why, sizeof(why)) != 0) {
            skc_msg id =
                strcmp(why, "out of memory") == 0 ? SKC_MSG_OUT_OF_MEMORY : SKC_MSG_SUGGEST_NO_BODY;
            skc_log(log, SKC_LEVEL_ERROR, id, files[k], "%s%s",
                    id == SKC_MSG_SUGGEST_NO_BODY ? "no body found: " : "", why);
            return -1;
        }
        if (bodies[k]->mirrored) {
            skc_log(log, SKC_LEVEL_INFO, SKC_MSG_SUGGEST_MIRRORED, files[k],
                    "its names put left on the right of the body (%s; a file mirrored between "
                    "left- and right-handed axes): sides follow geometry",
                    bodies[k]->facing_why);
        }
        if (bodies[k]->facing_assumed) {
            skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_SUGGEST_GUESSED, files[k],
                    "neither geometry nor names show which way it faces; assumed %.0f %.0f %.0f: "
                    "check the suggested map's sides",
                    (double)bodies[k]->forward[0], (double)bodies[k]->forward[1],
                    (double)bodies[k]->forward[2]);
        }
    }
    find_rotation(out);

    /* Candidates in order of importance. */
    list l = {0};
    const skc_body *t = &out->target, *s = &out->source;
    push(&l, t->root, s->root, SKC_PART_ROOT, SKC_SIDE_NONE, 0);
    static const skc_part legs[] = {SKC_PART_THIGH, SKC_PART_SHIN, SKC_PART_FOOT};
    limb_candidates(out, &l, legs, 3);
    chain_candidates(out, &l, SKC_PART_SPINE);
    int tc = skc_body_find_part(t, SKC_PART_CHEST, SKC_SIDE_NONE, 0);
    int sc = skc_body_find_part(s, SKC_PART_CHEST, SKC_SIDE_NONE, 0);
    push(&l, tc, sc, SKC_PART_CHEST, SKC_SIDE_NONE, 0);
    static const skc_part arms[] = {SKC_PART_CLAVICLE, SKC_PART_UPPERARM, SKC_PART_FOREARM,
                                    SKC_PART_HAND};
    limb_candidates(out, &l, arms, 4);
    chain_candidates(out, &l, SKC_PART_NECK);
    push(&l, t->head, s->head, SKC_PART_HEAD, SKC_SIDE_NONE, 0);
    static const skc_part toes[] = {SKC_PART_TOE};
    limb_candidates(out, &l, toes, 1);
    for (int index = 1;; ++index) {
        int a = skc_body_find_part(t, SKC_PART_CHEST, SKC_SIDE_NONE, index);
        int b = skc_body_find_part(s, SKC_PART_CHEST, SKC_SIDE_NONE, index);
        if (a < 0 || b < 0) {
            break;
        }
        push(&l, a, b, SKC_PART_CHEST, SKC_SIDE_NONE, index);
    }
    finger_candidates(out, &l);
    int rc = l.failed ? -1 : 0;
    for (size_t i = 0; rc == 0 && i < l.count; ++i) {
        rc = check(out, &l.items[i], log);
    }
    free(l.items);
    if (rc == 0 && (out->pair_count == 0 || !out->pairs[0].is_root)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_MAP_NO_MATCH, out->target_file,
                "the hips of %s and %s do not pair; no map to suggest", out->target_file,
                out->source_file);
        return -1;
    }

    /* The root's scale: each skeleton's hips above its lowest joint, at
     * rest (as "height_ratio": "auto" measures it). */
    out->height_ratio = t->height > 0.0f && s->height > 0.0f ? (double)t->height / s->height : 1.0;
    for (int k = 0; k < 2; ++k) {
        int toe = t->legs[k][SKC_LEG_TOE];
        int both = t->legs[0][SKC_LEG_TOE] >= 0 && t->legs[1][SKC_LEG_TOE] >= 0;
        out->feet[out->foot_count++] = both ? toe : t->legs[k][SKC_LEG_FOOT];
    }
    if (rc == 0 && source_speed(out, &out->source_speed) != 0) {
        rc = -1;
    }
    out->in_place = out->source_speed < IN_PLACE_SPEED;
    if (rc == 0) {
        rc = name_clips(out);
    }
    if (rc != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, out->target_file, "out of memory");
    }
    return rc;
}

void skc_automap_free(skc_automap *map)
{
    if (!map) {
        return;
    }
    skc_body_free(&map->target);
    skc_body_free(&map->source);
    free(map->pairs);
    free(map->left_out);
    for (size_t i = 0; i < map->clip_count; ++i) {
        free(map->clip_names[i]);
    }
    free(map->clip_names);
    free(map->target_file);
    free(map->source_file);
    memset(map, 0, sizeof(*map));
}

/* ---- self-check ------------------------------------------------------------------ */

typedef struct first_error {
    char text[512];
    int errors;
} first_error;

static void keep_first_error(void *user, skc_level level, skc_msg id, const char *file,
                             const char *message)
{
    first_error *e = user;
    (void)id;
    (void)file;
    if (level == SKC_LEVEL_ERROR && e->errors++ == 0) {
        snprintf(e->text, sizeof(e->text), "%s", message);
    }
}

int skc_automap_check(const skc_automap *map, const char *text, size_t size, skc_logger *log)
{
    first_error e;
    memset(&e, 0, sizeof(e));
    skc_logger quiet;
    memset(&quiet, 0, sizeof(quiet));
    quiet.fn = keep_first_error;
    quiet.user = &e;
    skc_map *parsed = skc_map_parse(text, size, "suggested map", &quiet);
    if (parsed) {
        skc_map_validate(parsed, map->target_model, map->source_model, &quiet);
    }
    int rc = parsed && e.errors == 0 ? 0 : -1;
    if (rc != 0) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_SELF_CHECK_FAILED, map->target_file,
                "the suggested map does not read back: %s", e.errors ? e.text : "out of memory");
    }
    skc_map_free(parsed);
    return rc;
}
