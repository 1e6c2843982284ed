/*
 * skc_body.c - finding the body parts of a skeleton (skc_body.h has the
 * outline of the method).
 */
#include "skc_body.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skc_pose.h"
#include "skr_math.h"

/* A limb chain is at least this part of the skeleton's size (its bounding
 * box diagonal): fingers, braids and shoulder pads are shorter. */
#define LIMB_MIN_FRACTION 0.16f
/* Two chains are mirror images when each sample of one, mirrored, lies
 * within this part of the chain's length of the other's. */
#define MIRROR_TOLERANCE 0.3f
/* Joints closer than this part of a limb stand on the same spot. */
#define SAME_SPOT 0.02f
/* A skipped joint that turns the chain by more than this is a bend. */
#define BEND_DEGREES 25.0f
/* An axis within this many degrees of a coordinate axis is snapped to it. */
#define SNAP_DEGREES 25.0f

#define MAX_CHAIN 64
/* Children of one joint tried as limbs, the longest first. */
#define MAX_LIMB_CANDIDATES 16

typedef struct chain {
    int j[MAX_CHAIN];
    int count;
} chain;

typedef struct finder {
    skc_body *b;
    const skc_model *m;
    size_t n;
    int *first_child, *next_sibling;
    unsigned char *allowed; /* relevant and not a face, prop or end marker */
    float *far;             /* length of the longest allowed chain below */
    int *main_child;        /* the child that chain goes through, -1 */
    float extent;
    int leg_parent, arm_parent;
    chain legs[2], arms[2];
    float across[3]; /* the legs' mirror normal, across up */
} finder;

/* ---- geometry ------------------------------------------------------------ */

static float dist(const float a[3], const float b[3])
{
    float d[3];
    skc_v3_sub(d, a, b);
    return skc_v3_len(d);
}

static void normalize(float v[3])
{
    float len = skc_v3_len(v);
    if (len > 1e-12f) {
        skc_v3_scale(v, v, 1.0f / len);
    }
}

static void cross(float out[3], const float a[3], const float b[3])
{
    float r[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(out, r, sizeof(r));
}

static float angle_deg(const float a[3], const float b[3])
{
    float la = skc_v3_len(a), lb = skc_v3_len(b);
    if (!(la > 1e-12f) || !(lb > 1e-12f)) {
        return 0.0f;
    }
    float c = skc_v3_dot(a, b) / (la * lb);
    c = c > 1.0f ? 1.0f : c < -1.0f ? -1.0f : c;
    return acosf(c) * 57.2957795f;
}

/* v onto the nearest coordinate axis if it is within SNAP_DEGREES of it. */
static void snap_axis(float v[3])
{
    int best = 0;
    for (int a = 1; a < 3; ++a) {
        if (fabsf(v[a]) > fabsf(v[best])) {
            best = a;
        }
    }
    float axis[3] = {0.0f, 0.0f, 0.0f};
    axis[best] = v[best] < 0.0f ? -1.0f : 1.0f;
    if (angle_deg(v, axis) < SNAP_DEGREES) {
        memcpy(v, axis, sizeof(axis));
    }
}

static const float *pos(const finder *f, int j)
{
    return f->b->joints[j].pos;
}

static float height(const finder *f, int j)
{
    return skc_v3_dot(pos(f, j), f->b->up);
}

/* ---- the tree ---------------------------------------------------------------- */

static int build_tree(finder *f)
{
    const skc_model *m = f->m;
    size_t n = f->n ? f->n : 1;
    f->first_child = malloc(n * sizeof(int));
    f->next_sibling = malloc(n * sizeof(int));
    f->allowed = calloc(n, 1);
    f->far = calloc(n, sizeof(float));
    f->main_child = malloc(n * sizeof(int));
    unsigned char *used = calloc(n, 1);
    if (!f->first_child || !f->next_sibling || !f->allowed || !f->far || !f->main_child || !used) {
        free(used);
        return -1;
    }
    /* Relevant: skinned or with a bind matrix, animated, and everything
     * above such a joint; mesh holder nodes and other leaves are not. In a
     * file that skins nothing (a motion file) every joint is. */
    int any = 0;
    for (size_t k = 0; k < m->mesh_count; ++k) {
        for (size_t i = 0; i < m->meshes[k].influence_count; ++i) {
            if (m->meshes[k].influences[i].joint < f->n) {
                used[m->meshes[k].influences[i].joint] = 1;
            }
        }
    }
    for (size_t j = 0; j < f->n; ++j) {
        used[j] |= (unsigned char)(m->joints[j].has_inverse_bind != 0);
        any |= used[j];
    }
    for (size_t a = 0; any && a < m->anim_count; ++a) {
        for (size_t c = 0; c < m->anims[a].channel_count; ++c) {
            if (m->anims[a].channels[c].joint < f->n) {
                used[m->anims[a].channels[c].joint] = 1;
            }
        }
    }
    for (size_t j = f->n; j-- > 0;) {
        if (used[j] || !any) {
            f->b->joints[j].relevant = 1;
            int p = skc_joint_parent(m, j);
            if (p >= 0) {
                used[p] = 1;
            }
        }
    }
    free(used);
    for (size_t j = 0; j < f->n; ++j) {
        f->first_child[j] = -1;
        f->next_sibling[j] = -1;
        unsigned flags = f->b->joints[j].name.flags;
        f->allowed[j] =
            f->b->joints[j].relevant && !(flags & (SKC_NAME_FACE | SKC_NAME_PROP | SKC_NAME_END));
    }
    for (size_t j = f->n; j-- > 0;) {
        int p = skc_joint_parent(m, j);
        if (p >= 0) {
            f->next_sibling[j] = f->first_child[p];
            f->first_child[p] = (int)j;
        }
    }
    for (size_t j = f->n; j-- > 0;) {
        f->far[j] = 0.0f;
        f->main_child[j] = -1;
        for (int c = f->first_child[j]; c >= 0; c = f->next_sibling[c]) {
            if (!f->allowed[c]) {
                continue;
            }
            float v = dist(pos(f, (int)j), pos(f, c)) + f->far[c];
            if (f->main_child[j] < 0 || v > f->far[j]) {
                f->far[j] = v;
                f->main_child[j] = c;
            }
        }
    }
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t j = 0; j < f->n; ++j) {
        if (!f->allowed[j]) {
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            lo[a] = fminf(lo[a], pos(f, (int)j)[a]);
            hi[a] = fmaxf(hi[a], pos(f, (int)j)[a]);
        }
    }
    float d[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    f->extent = isfinite(d[0]) ? skc_v3_len(d) : 0.0f;
    return 0;
}

static void main_chain(const finder *f, int start, chain *out)
{
    out->count = 0;
    for (int j = start; j >= 0 && out->count < MAX_CHAIN; j = f->main_child[j]) {
        out->j[out->count++] = j;
    }
}

static float chain_length(const finder *f, const chain *c)
{
    float len = 0.0f;
    for (int i = 1; i < c->count; ++i) {
        len += dist(pos(f, c->j[i - 1]), pos(f, c->j[i]));
    }
    return len;
}

/* The point at fraction t of the chain's length. */
static void chain_point(const finder *f, const chain *c, float t, float out[3])
{
    float total = chain_length(f, c), want = t * total, run = 0.0f;
    memcpy(out, pos(f, c->j[c->count - 1]), sizeof(float) * 3);
    for (int i = 1; i < c->count; ++i) {
        const float *a = pos(f, c->j[i - 1]), *b = pos(f, c->j[i]);
        float seg = dist(a, b);
        if (run + seg >= want && seg > 0.0f) {
            float u = (want - run) / seg;
            for (int k = 0; k < 3; ++k) {
                out[k] = a[k] + (b[k] - a[k]) * u;
            }
            return;
        }
        run += seg;
    }
}

/* ---- limbs: mirrored sibling chains -------------------------------------------- */

typedef struct limb_pair {
    int parent, a, b;
    float length;
    float normal[3]; /* from a's side to b's */
    int leg_votes, arm_votes;
} limb_pair;

static int subtree_size(const finder *f, int j)
{
    int n = 1;
    for (int c = f->first_child[j]; c >= 0; c = f->next_sibling[c]) {
        if (f->allowed[c]) {
            n += subtree_size(f, c);
        }
    }
    return n;
}

static int mirror_pair(const finder *f, int parent, int a, int b, limb_pair *out)
{
    chain ca, cb;
    main_chain(f, a, &ca);
    main_chain(f, b, &cb);
    float la = chain_length(f, &ca) + dist(pos(f, parent), pos(f, a));
    float lb = chain_length(f, &cb) + dist(pos(f, parent), pos(f, b));
    float len = fmaxf(la, lb);
    if (ca.count < 2 || cb.count < 2 || abs(ca.count - cb.count) > 1 ||
        len < LIMB_MIN_FRACTION * f->extent || fminf(la, lb) < 0.7f * len) {
        return 0;
    }
    /* Mirror images branch alike: about as many joints below each. */
    int na = subtree_size(f, a), nb = subtree_size(f, b);
    if (na < 0.6f * nb || nb < 0.6f * na) {
        return 0;
    }
    enum { SAMPLES = 5 };
    float pa[SAMPLES][3], pb[SAMPLES][3], normal[3] = {0, 0, 0}, mid[3] = {0, 0, 0};
    for (int s = 0; s < SAMPLES; ++s) {
        chain_point(f, &ca, (float)s / (SAMPLES - 1), pa[s]);
        chain_point(f, &cb, (float)s / (SAMPLES - 1), pb[s]);
        for (int k = 0; k < 3; ++k) {
            normal[k] += pa[s][k] - pb[s][k];
            mid[k] += 0.5f * (pa[s][k] + pb[s][k]) / SAMPLES;
        }
    }
    if (skc_v3_len(normal) < 0.05f * len) {
        return 0;
    }
    normalize(normal);
    for (int s = 0; s < SAMPLES; ++s) {
        float d[3], mirrored[3];
        skc_v3_sub(d, pa[s], mid);
        float off = skc_v3_dot(d, normal);
        for (int k = 0; k < 3; ++k) {
            mirrored[k] = pa[s][k] - 2.0f * off * normal[k];
        }
        if (dist(mirrored, pb[s]) > MIRROR_TOLERANCE * len) {
            return 0;
        }
    }
    float d[3];
    skc_v3_sub(d, pos(f, parent), mid);
    if (fabsf(skc_v3_dot(d, normal)) > MIRROR_TOLERANCE * len) {
        return 0;
    }
    memset(out, 0, sizeof(*out));
    out->parent = parent;
    out->a = a;
    out->b = b;
    out->length = len;
    skc_v3_scale(out->normal, normal, -1.0f); /* a -> b */
    const unsigned legs = SKC_PART_BIT(SKC_PART_THIGH) | SKC_PART_BIT(SKC_PART_SHIN) |
                          SKC_PART_BIT(SKC_PART_FOOT) | SKC_PART_BIT(SKC_PART_TOE);
    const unsigned arms = SKC_PART_BIT(SKC_PART_CLAVICLE) | SKC_PART_BIT(SKC_PART_UPPERARM) |
                          SKC_PART_BIT(SKC_PART_FOREARM) | SKC_PART_BIT(SKC_PART_HAND);
    const chain *both[2] = {&ca, &cb};
    for (int c = 0; c < 2; ++c) {
        for (int i = 0; i < both[c]->count; ++i) {
            unsigned parts = f->b->joints[both[c]->j[i]].name.parts;
            out->leg_votes += (parts & legs) && !(parts & arms);
            out->arm_votes += (parts & arms) && !(parts & legs);
        }
    }
    return 1;
}

static int is_ancestor(const skc_model *m, int a, int b)
{
    if (a < 0 || b < 0 || a == b) {
        return 0;
    }
    for (int k = skc_joint_parent(m, (size_t)b); k >= 0; k = skc_joint_parent(m, (size_t)k)) {
        if (k == a) {
            return 1;
        }
    }
    return 0;
}

static int under(const skc_model *m, int a, int b)
{
    return a == b || is_ancestor(m, a, b);
}

/* Better leg (or arm) candidate: named ones first, then the shallower,
 * then the longer. */
static int better_pair(const finder *f, const limb_pair *x, const limb_pair *y, int legs)
{
    int vx = legs ? x->leg_votes - x->arm_votes : x->arm_votes - x->leg_votes;
    int vy = legs ? y->leg_votes - y->arm_votes : y->arm_votes - y->leg_votes;
    if ((vx > 0) != (vy > 0)) {
        return vx > 0;
    }
    if (vx > 0 && vx != vy) {
        return vx > vy;
    }
    int dx = skc_joint_depth(f->m, (size_t)x->parent),
        dy = skc_joint_depth(f->m, (size_t)y->parent);
    if (dx != dy) {
        return dx < dy;
    }
    return x->length > y->length;
}

static int find_limbs(finder *f, char *why, size_t why_size)
{
    limb_pair *pairs = NULL;
    size_t count = 0, cap = 0;
    for (size_t p = 0; p < f->n; ++p) {
        if (!f->allowed[p]) {
            continue;
        }
        /* Only children with a chain long enough for a limb, and of those
         * the MAX_LIMB_CANDIDATES longest: a joint with thousands of
         * children (a hostile file) costs no more than a body. */
        int cand[MAX_LIMB_CANDIDATES], nc = 0;
        for (int c = f->first_child[(int)p]; c >= 0; c = f->next_sibling[c]) {
            float len = f->far[c] + dist(pos(f, (int)p), pos(f, c));
            if (!f->allowed[c] || len < LIMB_MIN_FRACTION * f->extent) {
                continue;
            }
            int at;
            if (nc < MAX_LIMB_CANDIDATES) {
                at = nc++;
            } else if (f->far[c] > f->far[cand[MAX_LIMB_CANDIDATES - 1]]) {
                at = MAX_LIMB_CANDIDATES - 1;
            } else {
                continue;
            }
            cand[at] = c;
            for (; at > 0 && f->far[cand[at - 1]] < f->far[cand[at]]; --at) {
                int t = cand[at];
                cand[at] = cand[at - 1];
                cand[at - 1] = t;
            }
        }
        for (int ia = 0; ia < nc; ++ia) {
            for (int ib = ia + 1; ib < nc; ++ib) {
                /* Keep the tree's order: a is the earlier joint. */
                int a = cand[ia] < cand[ib] ? cand[ia] : cand[ib];
                int b = cand[ia] < cand[ib] ? cand[ib] : cand[ia];
                limb_pair lp;
                if (!mirror_pair(f, (int)p, a, b, &lp)) {
                    continue;
                }
                if (count == cap) {
                    cap = cap ? cap * 2 : 8;
                    limb_pair *grown = realloc(pairs, cap * sizeof(*pairs));
                    if (!grown) {
                        free(pairs);
                        snprintf(why, why_size, "out of memory");
                        return -1;
                    }
                    pairs = grown;
                }
                pairs[count++] = lp;
            }
        }
    }
    int legs = -1;
    for (size_t i = 0; i < count; ++i) {
        if (pairs[i].arm_votes > pairs[i].leg_votes) {
            continue;
        }
        if (legs < 0 || better_pair(f, &pairs[i], &pairs[legs], 1)) {
            legs = (int)i;
        }
    }
    if (legs < 0) {
        free(pairs);
        snprintf(why, why_size,
                 "no legs: no two sibling chains of joints mirror each other (%zu joints)", f->n);
        return -1;
    }
    const limb_pair *lp = &pairs[legs];
    f->leg_parent = lp->parent;
    main_chain(f, lp->a, &f->legs[0]);
    main_chain(f, lp->b, &f->legs[1]);

    /* Up: from the feet to the hips. Legs that do not hang below the hips
     * (some BVH files keep every offset along one axis and stand only
     * through their motion) leave nothing to measure the body by. */
    float up[3];
    for (int k = 0; k < 3; ++k) {
        up[k] = 2.0f * pos(f, lp->parent)[k] - pos(f, f->legs[0].j[f->legs[0].count - 1])[k] -
                pos(f, f->legs[1].j[f->legs[1].count - 1])[k];
    }
    if (skc_v3_len(up) < 0.5f * (chain_length(f, &f->legs[0]) + chain_length(f, &f->legs[1]))) {
        snprintf(why, why_size,
                 "its rest pose does not stand: the legs from '%s' and '%s' do not hang below "
                 "'%s'",
                 f->m->joints[lp->a].name, f->m->joints[lp->b].name, f->m->joints[lp->parent].name);
        free(pairs);
        return -1;
    }
    normalize(up);
    snap_axis(up);
    memcpy(f->b->up, up, sizeof(up));
    skc_v3_horizontal(f->across, lp->normal, up);
    normalize(f->across);

    int arms = -1;
    const float hips = height(f, lp->parent);
    for (size_t i = 0; i < count; ++i) {
        const limb_pair *c = &pairs[i];
        if ((int)i == legs || c->leg_votes > c->arm_votes || under(f->m, lp->a, c->parent) ||
            under(f->m, lp->b, c->parent) || is_ancestor(f->m, c->parent, lp->parent) ||
            0.5f * (height(f, c->a) + height(f, c->b)) <= hips) {
            continue;
        }
        if (arms < 0 || better_pair(f, c, &pairs[arms], 0)) {
            arms = (int)i;
        }
    }
    f->arm_parent = -1;
    if (arms >= 0) {
        f->arm_parent = pairs[arms].parent;
        main_chain(f, pairs[arms].a, &f->arms[0]);
        main_chain(f, pairs[arms].b, &f->arms[1]);
    }
    free(pairs);
    return 0;
}

/* ---- cutting a limb into its parts ------------------------------------------------ */

static const unsigned leg_family = SKC_PART_BIT(SKC_PART_THIGH) | SKC_PART_BIT(SKC_PART_SHIN) |
                                   SKC_PART_BIT(SKC_PART_FOOT) | SKC_PART_BIT(SKC_PART_TOE);
static const unsigned arm_family = SKC_PART_BIT(SKC_PART_CLAVICLE) |
                                   SKC_PART_BIT(SKC_PART_UPPERARM) |
                                   SKC_PART_BIT(SKC_PART_FOREARM) | SKC_PART_BIT(SKC_PART_HAND);

/* What choosing joint j for slot costs by its name: less when the name
 * says the slot, more when it says another part, more for a twist bone. */
static float name_cost(const finder *f, int j, skc_part slot, unsigned family)
{
    const skc_name_info *n = &f->b->joints[j].name;
    float c = n->flags & (SKC_NAME_TWIST | SKC_NAME_HELPER) ? 0.6f : 0.0f;
    if (!n->parts) {
        return c;
    }
    if (n->parts & SKC_PART_BIT(slot)) {
        return c - 0.6f;
    }
    return c + (n->parts & family ? 1.2f : 0.8f);
}

/* Joints strictly between chain positions lo and hi are skipped: a bend
 * among them means a real joint was missed; a name that says a part of
 * this limb (and is no twist bone) means the same. */
static float skip_cost(const finder *f, const chain *c, int lo, int hi, float scale,
                       unsigned family)
{
    float cost = 0.0f;
    for (int i = lo + 1; i < hi; ++i) {
        float d0[3], d1[3];
        skc_v3_sub(d0, pos(f, c->j[i]), pos(f, c->j[i - 1]));
        skc_v3_sub(d1, pos(f, c->j[i + 1]), pos(f, c->j[i]));
        if (skc_v3_len(d0) > SAME_SPOT * scale && skc_v3_len(d1) > SAME_SPOT * scale &&
            angle_deg(d0, d1) > BEND_DEGREES) {
            cost += 1.0f;
        }
        const skc_name_info *n = &f->b->joints[c->j[i]].name;
        if ((n->parts & family) && !(n->flags & (SKC_NAME_TWIST | SKC_NAME_HELPER))) {
            cost += 0.4f;
        }
    }
    return cost;
}

/* A slot on a joint that stands on the same spot as the next one gives the
 * limb to the next (the bone that carries it). */
static float spot_cost(const finder *f, const chain *c, int i, float scale)
{
    if (i + 1 < c->count && dist(pos(f, c->j[i]), pos(f, c->j[i + 1])) < SAME_SPOT * scale) {
        return 0.3f;
    }
    return 0.0f;
}

static float ratio_cost(float a, float b)
{
    return fabsf(logf(a / b));
}

static void cut_leg(const finder *f, const chain *c, int out[SKC_LEG_SLOTS])
{
    float best = INFINITY;
    for (int s = 0; s < SKC_LEG_SLOTS; ++s) {
        out[s] = -1;
    }
    float down[3];
    skc_v3_scale(down, f->b->up, -1.0f);
    const float *hips = pos(f, f->leg_parent);
    for (int t = 0; t < c->count; ++t) {
        for (int s = t + 1; s < c->count; ++s) {
            for (int ft = s + 1; ft < c->count; ++ft) {
                const float *pt = pos(f, c->j[t]), *ps = pos(f, c->j[s]), *pf = pos(f, c->j[ft]);
                float l1 = dist(pt, ps), l2 = dist(ps, pf), leg = l1 + l2;
                if (!(l1 > 0.05f * leg) || !(l2 > 0.05f * leg)) {
                    continue;
                }
                float cost = 2.0f * ratio_cost(l1, l2);
                float d1[3], d2[3];
                skc_v3_sub(d1, ps, pt);
                skc_v3_sub(d2, pf, ps);
                cost += skc_v3_dot(d1, down) < 0.4f * l1 ? 1.0f : 0.0f;
                cost += skc_v3_dot(d2, down) < 0.4f * l2 ? 1.0f : 0.0f;
                /* The foot is at the bottom, with little below it. */
                float low = height(f, c->j[ft]);
                for (int i = ft; i < c->count; ++i) {
                    low = fminf(low, height(f, c->j[i]));
                }
                cost += 2.0f * fmaxf(0.0f, (height(f, c->j[ft]) - low) / leg - 0.15f);
                cost += f->far[c->j[ft]] > 0.8f * l2 ? 1.0f : 0.0f;
                /* What comes before the thigh is a hip helper, not a part
                 * of the leg's length. */
                cost += dist(hips, pt) > 0.35f * leg ? 1.0f : 0.0f;
                cost += skip_cost(f, c, t, s, leg, leg_family) +
                        skip_cost(f, c, s, ft, leg, leg_family);
                cost +=
                    spot_cost(f, c, t, leg) + spot_cost(f, c, s, leg) + spot_cost(f, c, ft, leg);
                cost += name_cost(f, c->j[t], SKC_PART_THIGH, leg_family) +
                        name_cost(f, c->j[s], SKC_PART_SHIN, leg_family) +
                        name_cost(f, c->j[ft], SKC_PART_FOOT, leg_family);
                if (cost < best) {
                    best = cost;
                    out[SKC_LEG_THIGH] = c->j[t];
                    out[SKC_LEG_SHIN] = c->j[s];
                    out[SKC_LEG_FOOT] = c->j[ft];
                    out[SKC_LEG_TOE] = -1;
                    if (ft + 1 < c->count) {
                        /* A toe points forwards, not down, and is short. */
                        float d[3];
                        skc_v3_sub(d, pos(f, c->j[ft + 1]), pf);
                        float len = skc_v3_len(d);
                        if (len > SAME_SPOT * leg && len < 0.8f * l2 &&
                            fabsf(skc_v3_dot(d, f->b->up)) < 0.85f * len &&
                            name_cost(f, c->j[ft + 1], SKC_PART_TOE, leg_family) < 0.5f) {
                            out[SKC_LEG_TOE] = c->j[ft + 1];
                        }
                    }
                }
            }
        }
    }
}

static void cut_arm(const finder *f, const chain *c, int out[SKC_ARM_SLOTS])
{
    float best = INFINITY;
    for (int s = 0; s < SKC_ARM_SLOTS; ++s) {
        out[s] = -1;
    }
    const float *base = pos(f, f->arm_parent);
    for (int u = 0; u < c->count; ++u) {
        for (int fo = u + 1; fo < c->count; ++fo) {
            for (int h = fo + 1; h < c->count; ++h) {
                const float *pu = pos(f, c->j[u]), *pf = pos(f, c->j[fo]), *ph = pos(f, c->j[h]);
                float lu = dist(pu, pf), lf = dist(pf, ph), arm = lu + lf;
                if (!(lu > 0.05f * arm) || !(lf > 0.05f * arm)) {
                    continue;
                }
                float cost = 2.0f * ratio_cost(lu, lf);
                cost += fmaxf(0.0f, f->far[c->j[h]] / lf - 1.2f);
                cost += skip_cost(f, c, u, fo, arm, arm_family) +
                        skip_cost(f, c, fo, h, arm, arm_family);
                cost +=
                    spot_cost(f, c, u, arm) + spot_cost(f, c, fo, arm) + spot_cost(f, c, h, arm);
                cost += name_cost(f, c->j[u], SKC_PART_UPPERARM, arm_family) +
                        name_cost(f, c->j[fo], SKC_PART_FOREARM, arm_family) +
                        name_cost(f, c->j[h], SKC_PART_HAND, arm_family);
                /* The clavicle, if any: a joint before the upper arm that
                 * starts near the midline and is no longer than it. */
                /* The upper arm starts at the shoulder, away from the
                 * midline; a clavicle starts near it. */
                float d[3];
                skc_v3_sub(d, pu, base);
                float side_u = fabsf(skc_v3_dot(d, f->across));
                skc_v3_sub(d, pf, base);
                cost += side_u < 0.3f * fabsf(skc_v3_dot(d, f->across)) ? 1.0f : 0.0f;
                for (int k = -1; k < u; ++k) {
                    float ck = cost;
                    if (k < 0) {
                        ck += 0.4f * (float)u;
                    } else {
                        skc_v3_sub(d, pos(f, c->j[k]), base);
                        float side_k = fabsf(skc_v3_dot(d, f->across));
                        ck += side_k > 0.6f * side_u ? 1.5f : 0.0f;
                        ck += dist(pos(f, c->j[k]), pu) > 1.5f * lu ? 1.0f : 0.0f;
                        ck += 0.1f * (float)(u - k - 1) + 0.2f * (float)k;
                        ck += spot_cost(f, c, k, arm);
                        ck += name_cost(f, c->j[k], SKC_PART_CLAVICLE, arm_family);
                    }
                    if (ck < best) {
                        best = ck;
                        out[SKC_ARM_CLAVICLE] = k >= 0 ? c->j[k] : -1;
                        out[SKC_ARM_UPPER] = c->j[u];
                        out[SKC_ARM_FORE] = c->j[fo];
                        out[SKC_ARM_HAND] = c->j[h];
                    }
                }
            }
        }
    }
}

/* ---- labels --------------------------------------------------------------------- */

static void label(finder *f, int j, skc_part part, skc_side side, int index, const char *how)
{
    if (j < 0) {
        return;
    }
    skc_body_joint *bj = &f->b->joints[j];
    bj->part = part;
    bj->side = side;
    bj->index = index;
    bj->how = how;
    bj->skipped = 0;
    unsigned m = bj->name.parts;
    if (m & SKC_PART_BIT(part)) {
        bj->name_agrees = 1;
    } else if (!m || (!(m & ~SKC_PART_FINGERS) && part < SKC_PART_THUMB)) {
        /* Finger words outside a hand mean something else: the dwarf's
         * hips are called "middle". */
        bj->name_agrees = 0;
    } else {
        bj->name_agrees = -1;
    }
}

/* Joints of chain c between its first and the last labelled one that got
 * no part are helpers or twist bones. */
static void mark_skipped(finder *f, const chain *c)
{
    int last = -1;
    for (int i = 0; i < c->count; ++i) {
        if (f->b->joints[c->j[i]].part != SKC_PART_NONE) {
            last = i;
        }
    }
    for (int i = 0; i < last; ++i) {
        if (f->b->joints[c->j[i]].part == SKC_PART_NONE) {
            f->b->joints[c->j[i]].skipped = 1;
        }
    }
}

static skc_side name_side_of(const finder *f, const int *slots, int count)
{
    int l = 0, r = 0;
    for (int s = 0; s < count; ++s) {
        if (slots[s] >= 0) {
            l += f->b->joints[slots[s]].name.side == SKC_SIDE_LEFT;
            r += f->b->joints[slots[s]].name.side == SKC_SIDE_RIGHT;
        }
    }
    return l > r ? SKC_SIDE_LEFT : r > l ? SKC_SIDE_RIGHT : SKC_SIDE_NONE;
}

/* ---- the torso ---------------------------------------------------------------- */

static int path_up(const skc_model *m, int from, int to, int *out, int max)
{
    /* Joints from `from` (exclusive) down to `to` (inclusive), top first. */
    int n = 0;
    for (int k = to; k >= 0 && k != from; k = skc_joint_parent(m, (size_t)k)) {
        if (n == max) {
            return -1;
        }
        out[n++] = k;
    }
    for (int i = 0; i < n / 2; ++i) {
        int t = out[i];
        out[i] = out[n - 1 - i];
        out[n - 1 - i] = t;
    }
    return n;
}

static void find_torso(finder *f)
{
    skc_body *b = f->b;
    const skc_model *m = f->m;
    int root = f->leg_parent;
    /* A joint on the same spot above the legs' parent that is named the
     * hips is the hips (Biped's thighs hang from "Bip01 Spine"). */
    const unsigned hips_bit = SKC_PART_BIT(SKC_PART_ROOT);
    if (!(b->joints[root].name.parts & hips_bit)) {
        for (int k = skc_joint_parent(m, (size_t)root); k >= 0;
             k = skc_joint_parent(m, (size_t)k)) {
            if (dist(pos(f, k), pos(f, root)) > 0.15f * b->leg_length) {
                break;
            }
            if (b->joints[k].name.parts & hips_bit) {
                root = k;
                break;
            }
        }
    }
    b->root = root;
    label(f, root, SKC_PART_ROOT, SKC_SIDE_NONE, 0, "the joint the legs and the spine hang from");

    int path[MAX_CHAIN];
    int top = f->arm_parent;
    int n = top >= 0 && is_ancestor(m, root, top) ? path_up(m, root, top, path, MAX_CHAIN) : -1;
    if (n > 0) {
        /* The chest: the last joint towards the arms below the shoulders
         * (a neck that the clavicles hang from, as in Biped, is no chest). */
        int chest = n - 1;
        const float shoulders = height(f, root) + b->shoulder_height;
        for (int i = n - 1; i >= 0; --i) {
            unsigned parts = b->joints[path[i]].name.parts;
            int neck = (parts & (SKC_PART_BIT(SKC_PART_NECK) | SKC_PART_BIT(SKC_PART_HEAD))) &&
                       !(parts & (SKC_PART_BIT(SKC_PART_CHEST) | SKC_PART_BIT(SKC_PART_SPINE)));
            if (height(f, path[i]) < shoulders && !neck) {
                chest = i;
                break;
            }
        }
        b->chest = path[chest];
        label(f, b->chest, SKC_PART_CHEST, SKC_SIDE_NONE, 0,
              "the last joint below the shoulders on the way from the hips to the arms");
        for (int i = chest + 1, k = 1; i < n; ++i) {
            label(f, path[i], SKC_PART_CHEST, SKC_SIDE_NONE, k++, "between the chest and the arms");
        }
        /* The spine: between hips and chest, except joints the legs hang
         * from (they are the hips' helpers). */
        float total = 0.0f, run = 0.0f;
        for (int i = 0; i <= chest; ++i) {
            total += dist(pos(f, i ? path[i - 1] : root), pos(f, path[i]));
        }
        for (int i = 0, k = 0; i < chest; ++i) {
            run += dist(pos(f, i ? path[i - 1] : root), pos(f, path[i]));
            if (under(m, path[i], f->leg_parent)) {
                b->joints[path[i]].skipped = 1;
                continue;
            }
            label(f, path[i], SKC_PART_SPINE, SKC_SIDE_NONE, k++, "between the hips and the chest");
            b->joints[path[i]].fraction = total > 0.0f ? run / total : 0.0f;
        }
    }
    /* Neck and head: the chain that rises from the top of the torso. */
    int from = n > 0 ? top : root;
    int chain_j[MAX_CHAIN], count = 0;
    for (int j = from; count < MAX_CHAIN;) {
        int next = -1;
        float best = height(f, j);
        for (int c = f->first_child[j]; c >= 0; c = f->next_sibling[c]) {
            int limb = 0;
            for (int s = 0; s < 2; ++s) {
                limb |= (f->arms[s].count && under(m, c, f->arms[s].j[0])) ||
                        (f->legs[s].count && under(m, c, f->legs[s].j[0]));
            }
            if (!f->allowed[c] || limb) {
                continue;
            }
            /* The child whose chain reaches highest. */
            float reach = height(f, c);
            for (int k = f->main_child[c]; k >= 0; k = f->main_child[k]) {
                reach = fmaxf(reach, height(f, k));
            }
            if (reach > best) {
                best = reach;
                next = c;
            }
        }
        if (next < 0 || height(f, next) < height(f, j) - 0.02f * b->leg_length) {
            break;
        }
        chain_j[count++] = next;
        j = next;
    }
    if (count == 0) {
        return;
    }
    int head = -1;
    for (int i = 0; i < count; ++i) {
        if (b->joints[chain_j[i]].name.parts & SKC_PART_BIT(SKC_PART_HEAD)) {
            head = i;
            break;
        }
    }
    const char *how = "named head, on the chain that rises from the torso";
    const unsigned neck_bit = SKC_PART_BIT(SKC_PART_NECK);
    if (head < 0) {
        /* Unnamed, the top of the chain is the head, unless it is named
         * the neck (a motion file without a head bone). */
        head = b->joints[chain_j[count - 1]].name.parts == neck_bit ? count : count - 1;
        how = "the top of the chain that rises from the torso";
    }
    if (head < count) {
        b->head = chain_j[head];
        label(f, b->head, SKC_PART_HEAD, SKC_SIDE_NONE, 0, how);
    }
    const float base = n > 0 ? height(f, b->chest) : height(f, root);
    const float span = height(f, chain_j[head < count ? head : count - 1]) - base;
    for (int i = 0; i < head; ++i) {
        label(f, chain_j[i], SKC_PART_NECK, SKC_SIDE_NONE, i, "between the torso and the head");
        b->joints[chain_j[i]].fraction = span > 0.0f ? (height(f, chain_j[i]) - base) / span : 0.0f;
    }
}

/* Fingers: chains under each hand whose names say which finger. */
static void find_fingers(finder *f, int hand, skc_side side)
{
    for (int c = f->first_child[hand]; c >= 0; c = f->next_sibling[c]) {
        int segment = 1;
        for (int j = c; j >= 0; j = f->first_child[j]) {
            const skc_name_info *n = &f->b->joints[j].name;
            unsigned fingers = n->parts & SKC_PART_FINGERS;
            if (!f->allowed[j] || !fingers || (fingers & (fingers - 1))) {
                break;
            }
            skc_part part = SKC_PART_THUMB;
            while (!(fingers & SKC_PART_BIT(part))) {
                part = (skc_part)(part + 1);
            }
            label(f, j, part, side, segment++, "named so, under the hand");
            /* Follow the finger only where it does not branch. */
            if (f->first_child[j] >= 0 && f->next_sibling[f->first_child[j]] >= 0) {
                break;
            }
        }
    }
}

/* ---- facing --------------------------------------------------------------------- */

/* How far joint b lies off the line from a to c, along dir. */
static float bend_offset(const float a[3], const float b[3], const float c[3], const float dir[3])
{
    float ac[3], ab[3];
    skc_v3_sub(ac, c, a);
    skc_v3_sub(ab, b, a);
    float len2 = skc_v3_dot(ac, ac);
    float t = len2 > 0.0f ? skc_v3_dot(ab, ac) / len2 : 0.0f;
    float off[3];
    for (int k = 0; k < 3; ++k) {
        off[k] = ab[k] - ac[k] * t;
    }
    return skc_v3_dot(off, dir);
}

static void add_why(char *out, size_t size, const char *text)
{
    size_t used = strlen(out);
    snprintf(out + used, size - used, "%s%s", used ? ", " : "", text);
}

/* Knees (forwards) and elbows (backwards) of the anims, averaged over 12
 * samples each of the first 8 anims. */
static int motion_bends(finder *f, const float fwd[3], float *knees, float *elbows)
{
    const skc_model *m = f->m;
    *knees = 0.0f;
    *elbows = 0.0f;
    if (m->anim_count == 0) {
        return 0;
    }
    skc_pose p;
    if (skc_pose_alloc(&p, m->joint_count) != 0) {
        return -1;
    }
    int kn = 0, en = 0;
    for (size_t a = 0; a < m->anim_count && a < 8; ++a) {
        int *chan = skc_pose_channel_table(&m->anims[a], m->joint_count);
        if (!chan) {
            skc_pose_free(&p);
            return -1;
        }
        for (int s = 0; s < 12; ++s) {
            skc_pose_sample(&p, m, &m->anims[a], chan, m->anims[a].duration * s / 12.0);
            float o[3][3];
            for (int side = 0; side < 2; ++side) {
                const int *leg = f->b->legs[side];
                for (int k = 0; k < 3; ++k) {
                    skc_mat_origin(o[k], p.gm[leg[k]]);
                }
                *knees += bend_offset(o[0], o[1], o[2], fwd);
                kn++;
                const int *arm = f->b->arms[side];
                if (arm[SKC_ARM_UPPER] >= 0) {
                    for (int k = 0; k < 3; ++k) {
                        skc_mat_origin(o[k], p.gm[arm[SKC_ARM_UPPER + k]]);
                    }
                    *elbows += bend_offset(o[0], o[1], o[2], fwd);
                    en++;
                }
            }
        }
        free(chan);
    }
    skc_pose_free(&p);
    *knees = kn ? *knees / (float)kn : 0.0f;
    *elbows = en ? *elbows / (float)en : 0.0f;
    return 0;
}

/* Vertices mostly bound to the foot, its toe or below: their middle lies
 * ahead of the ankle (a shoe, a foot). */
static int mesh_feet(const finder *f, int foot, float out[3])
{
    const skc_model *m = f->m;
    double sum[3] = {0, 0, 0};
    size_t count = 0;
    for (size_t k = 0; k < m->mesh_count; ++k) {
        const skc_mesh *mesh = &m->meshes[k];
        if (!mesh->positions) {
            continue;
        }
        if (mesh->influence_count == 0) {
            if (mesh->node_joint >= 0 && under(m, foot, mesh->node_joint)) {
                for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
                    for (int a = 0; a < 3; ++a) {
                        sum[a] += mesh->positions[3 * v + a];
                    }
                }
                count += mesh->vertex_count;
            }
            continue;
        }
        /* Influences are grouped by nothing in particular: keep the
         * heaviest per vertex. */
        float *weight = calloc(mesh->vertex_count ? mesh->vertex_count : 1, sizeof(float));
        unsigned char *on = calloc(mesh->vertex_count ? mesh->vertex_count : 1, 1);
        if (!weight || !on) {
            free(weight);
            free(on);
            return -1;
        }
        for (size_t i = 0; i < mesh->influence_count; ++i) {
            const skc_influence *in = &mesh->influences[i];
            if (in->vertex < mesh->vertex_count && in->weight > weight[in->vertex]) {
                weight[in->vertex] = in->weight;
                on[in->vertex] = in->joint < m->joint_count && under(m, foot, (int)in->joint);
            }
        }
        for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
            if (on[v]) {
                for (int a = 0; a < 3; ++a) {
                    sum[a] += mesh->positions[3 * v + a];
                }
                count++;
            }
        }
        free(weight);
        free(on);
    }
    if (count < 4) {
        return 0;
    }
    for (int a = 0; a < 3; ++a) {
        out[a] = (float)(sum[a] / (double)count) - pos(f, foot)[a];
    }
    return 1;
}

static int find_facing(finder *f)
{
    skc_body *b = f->b;
    float fwd0[3], left0[3];
    cross(fwd0, f->across, b->up); /* a candidate; the evidence picks its sign */
    normalize(fwd0);
    cross(left0, b->up, fwd0);
    const float leg = b->leg_length > 0.0f ? b->leg_length : 1.0f;
    int votes = 0;
    char *why = b->facing_why;
    const size_t wsize = sizeof(b->facing_why);
    int toes = 0, feet = 0, knees = 0;
    for (int s = 0; s < 2; ++s) {
        const int *l = b->legs[s];
        if (l[SKC_LEG_TOE] >= 0) {
            float d[3];
            skc_v3_sub(d, pos(f, l[SKC_LEG_TOE]), pos(f, l[SKC_LEG_FOOT]));
            float along = skc_v3_dot(d, fwd0);
            if (fabsf(along) > 0.3f * skc_v3_len(d)) {
                toes += along > 0.0f ? 2 : -2;
            }
        }
        float c[3];
        int got = mesh_feet(f, l[SKC_LEG_FOOT], c);
        if (got < 0) {
            return -1;
        }
        if (got) {
            float h[3];
            skc_v3_horizontal(h, c, b->up);
            float along = skc_v3_dot(h, fwd0);
            if (fabsf(along) > 0.03f * leg && fabsf(along) > 0.5f * skc_v3_len(h)) {
                feet += along > 0.0f ? 2 : -2;
            }
        }
        float k = bend_offset(pos(f, l[0]), pos(f, l[1]), pos(f, l[2]), fwd0);
        if (fabsf(k) > 0.02f * leg) {
            knees += k > 0.0f ? 1 : -1;
        }
    }
    float mk = 0.0f, me = 0.0f;
    if (motion_bends(f, fwd0, &mk, &me) != 0) {
        return -1;
    }
    int motion = 0;
    if (fabsf(mk) > 0.02f * leg) {
        motion += mk > 0.0f ? 3 : -3;
    }
    if (fabsf(me) > 0.02f * leg) {
        motion += me < 0.0f ? 1 : -1;
    }
    votes = toes + feet + knees + motion;
    /* Name the evidence that agrees with the outcome. */
    const int sign = votes >= 0 ? 1 : -1;
    if (toes * sign > 0) {
        add_why(why, wsize, "toes point forwards");
    }
    if (feet * sign > 0) {
        add_why(why, wsize, "the mesh of the feet reaches forwards");
    }
    if (knees * sign > 0) {
        add_why(why, wsize, "the knees bend forwards at rest");
    }
    if (motion * sign > 0) {
        add_why(why, wsize, "knees and elbows bend so in the motion");
    }
    /* The names' sides: left is up x forward. */
    int names = 0;
    for (int s = 0; s < 2; ++s) {
        const int *limb[2] = {b->legs[s], b->arms[s]};
        const int count[2] = {SKC_LEG_SLOTS, SKC_ARM_SLOTS};
        const int at[2] = {b->legs[s][SKC_LEG_THIGH], b->arms[s][SKC_ARM_UPPER]};
        const int from[2] = {f->leg_parent, f->arm_parent};
        for (int k = 0; k < 2; ++k) {
            skc_side ns = at[k] >= 0 ? name_side_of(f, limb[k], count[k]) : SKC_SIDE_NONE;
            if (ns == SKC_SIDE_NONE) {
                continue;
            }
            float d[3];
            skc_v3_sub(d, pos(f, at[k]), pos(f, from[k]));
            int geo_left = skc_v3_dot(d, left0) > 0.0f;
            names += (ns == SKC_SIDE_LEFT) == geo_left ? 1 : -1;
            b->names_sided++;
        }
    }
    b->facing_votes = votes;
    int forward_sign;
    if (abs(votes) >= 2) {
        forward_sign = votes > 0 ? 1 : -1;
        b->mirrored = names != 0 && (names > 0 ? 1 : -1) != forward_sign;
    } else if (names != 0) {
        forward_sign = names > 0 ? 1 : -1;
        b->facing_from_names = 1;
        snprintf(why, wsize, "the names' left and right (no geometric evidence)");
    } else {
        /* Nothing to go by: +Z for a Y-up skeleton, -Y for a Z-up one. */
        float guess[3] = {0.0f, 0.0f, 1.0f};
        if (fabsf(b->up[2]) > 0.7f) {
            guess[1] = -1.0f;
            guess[2] = 0.0f;
        }
        forward_sign = skc_v3_dot(fwd0, guess) >= 0.0f ? 1 : -1;
        b->facing_assumed = 1;
        snprintf(why, wsize, "assumed: neither geometry nor names say");
    }
    skc_v3_scale(b->forward, fwd0, (float)forward_sign);
    snap_axis(b->forward);
    skc_v3_horizontal(b->forward, b->forward, b->up);
    normalize(b->forward);
    cross(b->left, b->up, b->forward);
    normalize(b->left);
    return 0;
}

/* ---- putting it together ----------------------------------------------------------- */

static void set_direction(skc_body *b, int j, int next)
{
    if (j < 0 || next < 0) {
        return;
    }
    skc_body_joint *bj = &b->joints[j];
    skc_v3_sub(bj->dir, b->joints[next].pos, bj->pos);
    bj->length = skc_v3_len(bj->dir);
    if (bj->length > 0.0f) {
        skc_v3_scale(bj->dir, bj->dir, 1.0f / bj->length);
    }
}

/* Each labelled joint's direction: towards the next part of its chain. */
static void set_directions(skc_body *b)
{
    for (int s = 0; s < 2; ++s) {
        for (int k = 0; k + 1 < SKC_LEG_SLOTS; ++k) {
            set_direction(b, b->legs[s][k], b->legs[s][k + 1]);
        }
        int prev = -1;
        for (int k = 0; k < SKC_ARM_SLOTS; ++k) {
            if (b->arms[s][k] >= 0) {
                set_direction(b, prev, b->arms[s][k]);
                prev = b->arms[s][k];
            }
        }
    }
    /* Torso and fingers: towards the nearest labelled joint of the same
     * kind below, in chain order. */
    for (size_t j = 0; j < b->joint_count; ++j) {
        skc_body_joint *bj = &b->joints[j];
        if (bj->part == SKC_PART_NONE || bj->length > 0.0f) {
            continue;
        }
        int next = -1;
        for (size_t k = j + 1; k < b->joint_count && next < 0; ++k) {
            const skc_body_joint *bk = &b->joints[k];
            int torso =
                bj->part <= SKC_PART_HEAD && bk->part > SKC_PART_ROOT && bk->part <= SKC_PART_HEAD;
            int finger = bj->part >= SKC_PART_THUMB && bk->part == bj->part &&
                         bk->side == bj->side && bk->index == bj->index + 1;
            if ((torso || finger) && skc_body_is_ancestor(b, (int)j, (int)k)) {
                next = (int)k;
            }
        }
        set_direction(b, (int)j, next);
    }
}

int skc_body_find(const skc_model *model, skc_body *b, char *why, size_t why_size)
{
    memset(b, 0, sizeof(*b));
    b->model = model;
    b->root = b->chest = b->head = -1;
    for (int s = 0; s < 2; ++s) {
        for (int k = 0; k < SKC_LEG_SLOTS; ++k) {
            b->legs[s][k] = -1;
        }
        for (int k = 0; k < SKC_ARM_SLOTS; ++k) {
            b->arms[s][k] = -1;
        }
        b->leg_chain[s] = b->arm_chain[s] = -1;
    }
    b->up[1] = 1.0f;
    b->forward[2] = 1.0f;
    b->left[0] = 1.0f;
    if (why_size) {
        why[0] = '\0';
    }
    finder f;
    memset(&f, 0, sizeof(f));
    f.b = b;
    f.m = model;
    f.n = model->joint_count;
    int rc = -1;
    skc_pose rest;
    memset(&rest, 0, sizeof(rest));
    b->joints = calloc(f.n ? f.n : 1, sizeof(*b->joints));
    if (!b->joints || skc_pose_alloc(&rest, f.n) != 0) {
        snprintf(why, why_size, "out of memory");
        goto done;
    }
    b->joint_count = f.n;
    skc_pose_bind(&rest, model);
    for (size_t j = 0; j < f.n; ++j) {
        skc_mat_origin(b->joints[j].pos, rest.gm[j]);
        skc_name_read(model->joints[j].name, &b->joints[j].name);
    }
    if (build_tree(&f) != 0) {
        snprintf(why, why_size, "out of memory");
        goto done;
    }
    if (f.n < 4 || find_limbs(&f, why, why_size) != 0) {
        if (f.n < 4) {
            snprintf(why, why_size, "%zu joints are too few for a body", f.n);
        }
        goto done;
    }

    int legs[2][SKC_LEG_SLOTS], arms[2][SKC_ARM_SLOTS];
    for (int s = 0; s < 2; ++s) {
        cut_leg(&f, &f.legs[s], legs[s]);
        if (legs[s][SKC_LEG_FOOT] < 0) {
            snprintf(why, why_size,
                     "no legs: the chain from '%s' cannot be cut into thigh, shin and foot",
                     model->joints[f.legs[s].j[0]].name);
            goto done;
        }
        for (int k = 0; k < SKC_ARM_SLOTS; ++k) {
            arms[s][k] = -1;
        }
        if (f.arm_parent >= 0) {
            cut_arm(&f, &f.arms[s], arms[s]);
        }
    }
    if (arms[0][SKC_ARM_HAND] < 0 || arms[1][SKC_ARM_HAND] < 0) {
        f.arm_parent = -1;
        f.arms[0].count = f.arms[1].count = 0;
        for (int s = 0; s < 2; ++s) {
            for (int k = 0; k < SKC_ARM_SLOTS; ++k) {
                arms[s][k] = -1;
            }
        }
    }
    /* Provisional sides (chain a, chain b) for the facing; fixed below. */
    memcpy(b->legs, legs, sizeof(legs));
    memcpy(b->arms, arms, sizeof(arms));
    float ankles = 0.0f, shoulders = 0.0f;
    for (int s = 0; s < 2; ++s) {
        ankles += 0.5f * height(&f, legs[s][SKC_LEG_FOOT]);
        if (arms[s][SKC_ARM_UPPER] >= 0) {
            shoulders += 0.5f * height(&f, arms[s][SKC_ARM_UPPER]);
        }
    }
    b->leg_length = height(&f, f.leg_parent) - ankles;
    b->shoulder_height = arms[0][SKC_ARM_UPPER] >= 0 ? shoulders - height(&f, f.leg_parent) : 0.0f;
    if (find_facing(&f) != 0) {
        snprintf(why, why_size, "out of memory");
        goto done;
    }
    /* Sides from geometry. */
    for (int s = 0; s < 2; ++s) {
        float d[3];
        skc_v3_sub(d, pos(&f, legs[s][SKC_LEG_THIGH]), pos(&f, f.leg_parent));
        int side = skc_v3_dot(d, b->left) > 0.0f ? 0 : 1;
        memcpy(b->legs[side], legs[s], sizeof(legs[s]));
        b->leg_chain[side] = f.legs[s].j[0];
        if (arms[s][SKC_ARM_UPPER] >= 0) {
            skc_v3_sub(d, pos(&f, arms[s][SKC_ARM_UPPER]), pos(&f, f.arm_parent));
            side = skc_v3_dot(d, b->left) > 0.0f ? 0 : 1;
            memcpy(b->arms[side], arms[s], sizeof(arms[s]));
            b->arm_chain[side] = f.arms[s].j[0];
        }
    }
    if (b->legs[0][0] == b->legs[1][0] ||
        (b->arms[0][SKC_ARM_UPPER] >= 0 &&
         b->arms[0][SKC_ARM_UPPER] == b->arms[1][SKC_ARM_UPPER])) {
        snprintf(why, why_size, "both legs (or both arms) lie on one side of the body");
        goto done;
    }
    for (int s = 0; s < 2; ++s) {
        const skc_side side = s == 0 ? SKC_SIDE_LEFT : SKC_SIDE_RIGHT;
        static const skc_part leg_parts[SKC_LEG_SLOTS] = {SKC_PART_THIGH, SKC_PART_SHIN,
                                                          SKC_PART_FOOT, SKC_PART_TOE};
        static const skc_part arm_parts[SKC_ARM_SLOTS] = {SKC_PART_CLAVICLE, SKC_PART_UPPERARM,
                                                          SKC_PART_FOREARM, SKC_PART_HAND};
        for (int k = 0; k < SKC_LEG_SLOTS; ++k) {
            label(&f, b->legs[s][k], leg_parts[k], side, 0,
                  k == SKC_LEG_TOE ? "after the foot, pointing forwards"
                                   : "cut from a leg chain of three");
        }
        for (int k = 0; k < SKC_ARM_SLOTS; ++k) {
            label(&f, b->arms[s][k], arm_parts[k], side, 0,
                  k == SKC_ARM_CLAVICLE ? "before the upper arm, from near the midline"
                                        : "cut from an arm chain of three");
        }
    }
    for (int s = 0; s < 2; ++s) {
        chain c;
        main_chain(&f, f.legs[s].j[0], &c);
        mark_skipped(&f, &c);
        if (f.arm_parent >= 0) {
            main_chain(&f, f.arms[s].j[0], &c);
            mark_skipped(&f, &c);
        }
    }
    find_torso(&f);
    for (int s = 0; s < 2; ++s) {
        if (b->arms[s][SKC_ARM_HAND] >= 0) {
            find_fingers(&f, b->arms[s][SKC_ARM_HAND], s == 0 ? SKC_SIDE_LEFT : SKC_SIDE_RIGHT);
        }
    }
    set_directions(b);
    /* The root's height above the lowest joint below it, at rest. */
    float low = height(&f, b->root);
    for (size_t j = 0; j < f.n; ++j) {
        if (under(model, b->root, (int)j)) {
            low = fminf(low, height(&f, (int)j));
        }
    }
    b->height = height(&f, b->root) - low;
    rc = 0;

done:
    skc_pose_free(&rest);
    free(f.first_child);
    free(f.next_sibling);
    free(f.allowed);
    free(f.far);
    free(f.main_child);
    return rc;
}

void skc_body_free(skc_body *body)
{
    if (body) {
        free(body->joints);
        body->joints = NULL;
        body->joint_count = 0;
    }
}

int skc_body_find_part(const skc_body *body, skc_part part, skc_side side, int index)
{
    for (size_t j = 0; j < body->joint_count; ++j) {
        const skc_body_joint *bj = &body->joints[j];
        if (bj->part == part && bj->side == side && bj->index == index) {
            return (int)j;
        }
    }
    return -1;
}

int skc_body_is_ancestor(const skc_body *body, int a, int b)
{
    return is_ancestor(body->model, a, b);
}
