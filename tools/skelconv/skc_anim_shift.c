/*
 * skc_anim_shift.c - a quantized track's residual width shifts
 * (skc_anim_internal.h; formats/pack.md 2.1, "Quantized tracks"). A
 * segment header gives one width per level (or per segment, in keys mode);
 * component c's residuals take that width less its shift. Once a track is
 * coded, the shifts that make its data smallest are chosen, and each
 * header width becomes the least that holds every component's residuals
 * under them. The residuals themselves, and so the samples, do not change.
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_anim_internal.h"

#include <stdlib.h>
#include <string.h>

/* The rows of a track's data that share one header width (a level of a
 * segment, or a keys segment), grouped by the width each component's
 * residuals need; rows whose residuals are all 0 cost nothing under any
 * shifts and are left out. */
enum { MAX_GROUPS = 1024 };

typedef struct shift_groups {
    uint8_t need[MAX_GROUPS][4];
    uint64_t nodes[MAX_GROUPS]; /* nodes (or keys) of the rows with these needs */
    size_t count;
    int full; /* more distinct needs than MAX_GROUPS */
} shift_groups;

/* The widths that residuals res[first * C ..] of count nodes need, per
 * component. */
static void row_needs(const int32_t *res, size_t first, size_t count, uint32_t C, uint8_t need[4])
{
    memset(need, 0, 4);
    for (uint32_t k = 0; k < C; ++k) {
        int64_t lo = 0, hi = 0;
        for (size_t i = 0; i < count; ++i) {
            const int64_t r = res[(first + i) * C + k];
            lo = r < lo ? r : lo;
            hi = r > hi ? r : hi;
        }
        need[k] = skc_enc_residual_width(lo, hi);
    }
}

static void add_row(shift_groups *g, const uint8_t need[4], size_t nodes)
{
    if (!(need[0] | need[1] | need[2] | need[3]) || nodes == 0)
        return;
    for (size_t i = 0; i < g->count; ++i) {
        if (memcmp(g->need[i], need, 4) == 0) {
            g->nodes[i] += nodes;
            return;
        }
    }
    if (g->count == MAX_GROUPS) {
        g->full = 1;
        return;
    }
    memcpy(g->need[g->count], need, 4);
    g->nodes[g->count++] = nodes;
}

/* The header width of a row with these needs under shifts sh: the least W
 * with W - sh[k] >= need[k] wherever need[k] > 0. */
static uint32_t header_width(const uint8_t need[4], const uint32_t sh[4], uint32_t C)
{
    uint32_t W = 0;
    for (uint32_t k = 0; k < C; ++k) {
        const uint32_t at = need[k] ? need[k] + sh[k] : 0u;
        W = at > W ? at : W;
    }
    return W;
}

/* Bits of one node's residuals at header width W. */
static uint32_t node_bits(uint32_t W, const uint32_t sh[4], uint32_t C)
{
    uint32_t bits = 0;
    for (uint32_t k = 0; k < C; ++k)
        bits += W > sh[k] ? W - sh[k] : 0u;
    return bits;
}

/* Data bits of the grouped rows under shifts sh, or UINT64_MAX when a
 * header width would pass SKP_MAX_RESIDUAL_BITS. */
static uint64_t groups_bits(const shift_groups *g, const uint32_t sh[4], uint32_t C)
{
    uint64_t bits = 0;
    for (size_t i = 0; i < g->count; ++i) {
        const uint32_t W = header_width(g->need[i], sh, C);
        if (W > SKP_MAX_RESIDUAL_BITS)
            return UINT64_MAX;
        bits += g->nodes[i] * node_bits(W, sh, C);
    }
    return bits;
}

/* Calls row(ctx, sg, width slot, first node, nodes) for each row of
 * segment s coded as sg (C components): its levels, or its keys. */
typedef void (*row_fn)(void *ctx, skc_enc_seg *sg, uint32_t slot, size_t first, size_t nodes);

static void each_row(const skc_enc_clip *e, size_t s, skc_enc_seg *sg, uint32_t C, row_fn row,
                     void *ctx)
{
    const size_t nodes = sg->res_count / C;
    if (sg->keys) {
        row(ctx, sg, 0, 0, nodes);
        return;
    }
    size_t first = 0;
    for (uint32_t d = 1; d <= e->g; ++d) {
        const size_t count = skc_enc_level_count(e, s, d);
        row(ctx, sg, d, first, count);
        first += count;
    }
}

typedef struct shift_ctx {
    shift_groups *groups;
    uint32_t C;
    uint32_t sh[4];
} shift_ctx;

static void collect_row(void *ctx, skc_enc_seg *sg, uint32_t slot, size_t first, size_t nodes)
{
    shift_ctx *x = ctx;
    uint8_t need[4];
    (void)slot;
    row_needs(sg->res, first, nodes, x->C, need);
    add_row(x->groups, need, nodes);
}

static void apply_row(void *ctx, skc_enc_seg *sg, uint32_t slot, size_t first, size_t nodes)
{
    shift_ctx *x = ctx;
    const uint32_t C = x->C;
    uint8_t need[4];
    row_needs(sg->res, first, nodes, C, need);
    const uint32_t W = header_width(need, x->sh, C);
    sg->width[slot] = (uint8_t)W;
    for (size_t i = first; i < first + nodes; ++i) {
        for (uint32_t k = 0; k < C; ++k) {
            const uint8_t w = (uint8_t)(W > x->sh[k] ? W - x->sh[k] : 0u);
            sg->res_width[i * C + k] = w;
            sg->bits += w;
        }
    }
}

int skc_enc_code_shift(const skc_enc_clip *e, skc_enc_code *c)
{
    const uint32_t C = c->comps;
    shift_groups *groups = malloc(sizeof(*groups));
    if (!groups)
        return -1;
    groups->count = 0;
    groups->full = 0;
    shift_ctx x = {groups, C, {0, 0, 0, 0}};
    for (size_t s = 0; s < e->N; ++s)
        each_row(e, s, &c->segs[s], C, collect_row, &x);
    uint64_t best = groups_bits(groups, x.sh, C);
    /* Coordinate descent: each component's shift in turn, 0 .. 15, until
     * none helps, at most four rounds. */
    for (int round = 0; round < 4 && !groups->full; ++round) {
        int better = 0;
        for (uint32_t k = 0; k < C; ++k) {
            uint32_t trial[4];
            memcpy(trial, x.sh, sizeof(trial));
            for (uint32_t v = 0; v <= SKP_MAX_WIDTH_SHIFT; ++v) {
                trial[k] = v;
                const uint64_t bits = groups_bits(groups, trial, C);
                if (bits < best) {
                    best = bits;
                    x.sh[k] = v;
                    better = 1;
                }
            }
        }
        if (!better)
            break;
    }
    free(groups);
    /* Shifting every component by one more changes no width but the
     * header's. */
    uint32_t least = x.sh[0];
    for (uint32_t k = 1; k < C; ++k)
        least = x.sh[k] < least ? x.sh[k] : least;
    c->shifts = 0;
    for (uint32_t k = 0; k < C; ++k) {
        x.sh[k] -= least;
        c->shifts |= (uint16_t)(x.sh[k] << (4 * k));
    }
    if (!c->shifts)
        return 0;
    c->bits = (uint64_t)(e->N + 1) * c->key_row_bits;
    for (size_t s = 0; s < e->N; ++s) {
        c->segs[s].bits = 0;
        each_row(e, s, &c->segs[s], C, apply_row, &x);
        c->bits += 8u * SKP_SEGMENT_HEADER_BYTES(e->g) + c->segs[s].bits;
    }
    return 0;
}
