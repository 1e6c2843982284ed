/*
 * test_mesh_match.h - does a loaded mesh hold a source mesh, within the
 * error bounds formats/pack.md gives for the formats it was stored in?
 *
 * The writer merges vertices that quantise alike, drops unused ones and
 * reorders vertices and triangles, so nothing is compared by index. A
 * source vertex and a pack vertex "match" when every attribute is within
 * its bound; the check asks that every used source vertex has a match,
 * that every pack vertex matches some source vertex, and that the pack's
 * triangles are the source's (each pack triangle matched to a distinct
 * source triangle of the same winding, corner by corner). Candidates are
 * found by a sweep over vertices sorted by x, so a seed character takes a
 * moment; written independently of the converter's own code. Header-only
 * (its sort keeps the positions in a static: one check at a time).
 */
#ifndef TEST_MESH_MATCH_H
#define TEST_MESH_MATCH_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "skr.h"

typedef struct tmm_source {
    uint32_t vertex_count, index_count;
    const float *positions, *normals, *uvs; /* uvs NULL: none */
    const uint16_t *joints;
    const float *weights;
    const uint32_t *indices;
} tmm_source;

typedef struct tmm_bounds {
    double position[3]; /* per axis */
    double normal_deg;
    double uv[2];
    double weight; /* per influence */
} tmm_bounds;

/* The normal bound of OCT8 in degrees: the spec's 0.75 plus float slack. */
#define TMM_OCT8_DEGREES 0.76

static tmm_bounds tmm_bounds_of(const skr_mesh *d)
{
    tmm_bounds b;
    memset(&b, 0, sizeof b);
    for (int c = 0; c < 3; ++c) {
        const double lo = d->bounds_min[c], hi = d->bounds_max[c];
        const double slack = 4e-7 * fmax(fabs(lo), fabs(hi)) + 1e-30;
        b.position[c] = d->streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_UNORM16X4
                            ? (hi - lo) / 131070.0 * (1.0 + 1e-4) + slack
                            : 0.0;
    }
    b.normal_deg = d->streams[SKP_STREAM_NORMALS].format == SKP_FORMAT_OCT8    ? TMM_OCT8_DEGREES
                   : d->streams[SKP_STREAM_NORMALS].format == SKP_FORMAT_OCT16 ? 0.01
                                                                               : 1e-6;
    for (int c = 0; c < 2; ++c) {
        const skr_stream *s = &d->streams[SKP_STREAM_UVS];
        b.uv[c] = s->format == SKP_FORMAT_UNORM16X2
                      ? fabs((double)s->scale[c]) / 131070.0 * (1.0 + 1e-4) +
                            4e-7 * (fabs((double)s->offset[c]) + fabs((double)s->scale[c])) + 1e-30
                      : 0.0;
    }
    b.weight =
        d->streams[SKP_STREAM_WEIGHTS].format == SKP_FORMAT_UNORM8X4 ? 1.0 / 255.0 + 1e-6 : 0.0;
    return b;
}

static double tmm_angle(const float *a, const float *b)
{
    const double la = sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
    const double lb = sqrt((double)b[0] * b[0] + (double)b[1] * b[1] + (double)b[2] * b[2]);
    double c;
    if (la == 0.0 || lb == 0.0)
        return 0.0;
    c = ((double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2]) / (la * lb);
    c = c > 1.0 ? 1.0 : c < -1.0 ? -1.0 : c;
    return acos(c) * (180.0 / 3.14159265358979323846);
}

/* 1 when source vertex s and pack vertex v of d match within b. */
static int tmm_vertex_match(const tmm_source *src, uint32_t s, const skr_mesh *d, uint32_t v,
                            const tmm_bounds *b)
{
    for (int c = 0; c < 3; ++c) {
        if (fabs((double)src->positions[3 * s + c] - d->positions[3 * v + c]) > b->position[c])
            return 0;
    }
    if (tmm_angle(src->normals + 3 * s, d->normals + 3 * v) > b->normal_deg)
        return 0;
    for (int c = 0; c < 2; ++c) {
        const double want = src->uvs ? src->uvs[2 * s + c] : 0.0;
        if (fabs(want - d->uvs[2 * v + c]) > b->uv[c])
            return 0;
    }
    /* Per joint: the total weight each side gives it, within one bound per
     * influence that names it. */
    for (int c = 0; c < 8; ++c) {
        const uint16_t j = c < 4 ? src->joints[4 * s + c] : d->joints[4 * v + c - 4];
        double ws = 0.0, wd = 0.0;
        int slots = 0;
        for (int k = 0; k < 4; ++k) {
            if (src->joints[4 * s + k] == j) {
                ws += src->weights[4 * s + k];
                ++slots;
            }
            if (d->joints[4 * v + k] == j) {
                wd += d->weights[4 * v + k];
                ++slots;
            }
        }
        if (fabs(ws - wd) > slots * b->weight + 1e-6)
            return 0;
    }
    return 1;
}

/* Vertices sorted by x, to find the candidates of a match by a sweep. */
typedef struct tmm_sorted {
    uint32_t *order;
    const float *positions;
    uint32_t count;
} tmm_sorted;

static const float *tmm_sort_positions;

static int tmm_cmp_x(const void *a, const void *b)
{
    const float x = tmm_sort_positions[3 * *(const uint32_t *)a];
    const float y = tmm_sort_positions[3 * *(const uint32_t *)b];
    return (x > y) - (x < y);
}

static int tmm_sort(tmm_sorted *t, const float *positions, uint32_t count)
{
    t->positions = positions;
    t->count = count;
    t->order = (uint32_t *)malloc((count + 1) * sizeof(uint32_t));
    if (!t->order)
        return -1;
    for (uint32_t i = 0; i < count; ++i)
        t->order[i] = i;
    tmm_sort_positions = positions;
    qsort(t->order, count, sizeof(uint32_t), tmm_cmp_x);
    return 0;
}

/* The first position in t->order whose x is >= x. */
static uint32_t tmm_lower(const tmm_sorted *t, double x)
{
    uint32_t lo = 0, hi = t->count;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if ((double)t->positions[3 * t->order[mid]] < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* NULL when d holds src; else a message (in a static buffer) naming the
 * first thing that does not match. */
static const char *tmm_check(const tmm_source *src, const skr_mesh *d)
{
    static char msg[160];
    const tmm_bounds b = tmm_bounds_of(d);
    const uint32_t ts = src->index_count / 3;
    unsigned char *used = (unsigned char *)calloc(src->vertex_count + 1, 1);
    uint32_t *first = (uint32_t *)calloc(src->vertex_count + 2, sizeof(uint32_t));
    uint32_t *tris = (uint32_t *)malloc((src->index_count + 1) * sizeof(uint32_t));
    tmm_sorted ss = {NULL, NULL, 0}, ds = {NULL, NULL, 0};
    const char *result = NULL;
    uint32_t s, v, t, i, w;

    if (!used || !first || !tris || tmm_sort(&ss, src->positions, src->vertex_count) ||
        tmm_sort(&ds, d->positions, d->vertex_count)) {
        result = "out of memory";
        goto done;
    }
    if (d->index_count != src->index_count) {
        snprintf(msg, sizeof msg, "index_count %u, source %u", d->index_count, src->index_count);
        result = msg;
        goto done;
    }
    /* The triangles of each source vertex (CSR: first[v] .. first[v+1]). */
    for (i = 0; i < src->index_count; ++i) {
        used[src->indices[i]] = 1;
        first[src->indices[i] + 1]++;
    }
    for (s = 0; s < src->vertex_count; ++s)
        first[s + 1] += first[s];
    {
        uint32_t *fill = (uint32_t *)calloc(src->vertex_count + 1, sizeof(uint32_t));
        if (!fill) {
            result = "out of memory";
            goto done;
        }
        for (i = 0; i < src->index_count; ++i) {
            const uint32_t sv = src->indices[i];
            tris[first[sv] + fill[sv]++] = i / 3;
        }
        free(fill);
    }
    for (s = 0; s < src->vertex_count && !result; ++s) {
        const double x = src->positions[3 * s];
        int found = 0;
        if (!used[s])
            continue;
        for (i = tmm_lower(&ds, x - b.position[0]);
             i < ds.count && (double)d->positions[3 * ds.order[i]] <= x + b.position[0] && !found;
             ++i)
            found = tmm_vertex_match(src, s, d, ds.order[i], &b);
        if (!found) {
            snprintf(msg, sizeof msg, "source vertex %u has no match", s);
            result = msg;
        }
    }
    for (v = 0; v < d->vertex_count && !result; ++v) {
        const double x = d->positions[3 * v];
        int found = 0;
        for (i = tmm_lower(&ss, x - b.position[0]);
             i < ss.count && (double)src->positions[3 * ss.order[i]] <= x + b.position[0] && !found;
             ++i)
            found = used[ss.order[i]] && tmm_vertex_match(src, ss.order[i], d, v, &b);
        if (!found) {
            snprintf(msg, sizeof msg, "pack vertex %u matches no source vertex", v);
            result = msg;
        }
    }
    /* Each pack triangle matched to its own source triangle: the candidates
     * of a pack triangle are found among the triangles of the source
     * vertices that match its first corner; then a bipartite matching
     * (augmenting paths, Kuhn's), because a greedy choice can take the one
     * source triangle another pack triangle needed when corners at one
     * position match more than one pack vertex (normals a rounding apart). */
    {
        uint32_t *cand_first = (uint32_t *)calloc((size_t)ts + 2, sizeof(uint32_t));
        uint32_t *cand = NULL, cand_count = 0, cand_cap = 0;
        uint32_t *owner = (uint32_t *)malloc(((size_t)ts + 1) * sizeof(uint32_t));
        uint32_t *stamp = (uint32_t *)calloc((size_t)ts + 1, sizeof(uint32_t));
        uint32_t *stack = (uint32_t *)malloc(((size_t)ts + 1) * 2 * sizeof(uint32_t));
        if (!cand_first || !owner || !stamp || !stack) {
            result = "out of memory";
        }
        for (t = 0; t < d->index_count / 3 && !result; ++t) {
            const uint32_t *dt = d->indices + 3 * t;
            const double x = d->positions[3 * dt[0]];
            cand_first[t] = cand_count;
            for (i = tmm_lower(&ss, x - b.position[0]);
                 i < ss.count && (double)src->positions[3 * ss.order[i]] <= x + b.position[0] &&
                 !result;
                 ++i) {
                const uint32_t sv = ss.order[i];
                if (!used[sv] || !tmm_vertex_match(src, sv, d, dt[0], &b))
                    continue;
                for (uint32_t k = first[sv]; k < first[sv + 1]; ++k) {
                    const uint32_t u = tris[k];
                    const uint32_t *st = src->indices + 3 * u;
                    int found = 0;
                    for (int rot = 0; rot < 3 && !found; ++rot)
                        found = st[rot] == sv &&
                                tmm_vertex_match(src, st[(rot + 1) % 3], d, dt[1], &b) &&
                                tmm_vertex_match(src, st[(rot + 2) % 3], d, dt[2], &b);
                    if (!found)
                        continue;
                    if (cand_count == cand_cap) {
                        const uint32_t cap = cand_cap ? 2 * cand_cap : 64;
                        uint32_t *grown = (uint32_t *)realloc(cand, cap * sizeof(uint32_t));
                        if (!grown) {
                            result = "out of memory";
                            break;
                        }
                        cand = grown;
                        cand_cap = cap;
                    }
                    cand[cand_count++] = u;
                }
            }
            if (!result && cand_count == cand_first[t]) {
                snprintf(msg, sizeof msg, "pack triangle %u matches no source triangle", t);
                result = msg;
            }
        }
        cand_first[d->index_count / 3] = cand_count;
        for (w = 0; w < ts && !result; ++w)
            owner[w] = UINT32_MAX;
        /* One augmenting search per pack triangle, iterative (a stack of
         * (pack triangle, next candidate) pairs). */
        for (t = 0; t < d->index_count / 3 && !result; ++t) {
            uint32_t depth = 0, ok = 0;
            stack[0] = t;
            stack[1] = cand_first[t];
            depth = 1;
            while (depth && !ok) {
                uint32_t *top = stack + 2 * (depth - 1);
                if (top[1] == cand_first[top[0] + 1]) {
                    --depth; /* no candidate left here */
                    continue;
                }
                const uint32_t cu = cand[top[1]++];
                if (stamp[cu] == t + 1)
                    continue;
                stamp[cu] = t + 1;
                if (owner[cu] == UINT32_MAX) {
                    /* Free: flip the path. */
                    for (uint32_t level = depth; level-- > 0;) {
                        const uint32_t pt = stack[2 * level];
                        const uint32_t took = cand[stack[2 * level + 1] - 1];
                        owner[took] = pt;
                    }
                    ok = 1;
                } else {
                    stack[2 * depth] = owner[cu];
                    stack[2 * depth + 1] = cand_first[owner[cu]];
                    ++depth;
                }
            }
            if (!ok) {
                snprintf(msg, sizeof msg,
                         "pack triangle %u has no source triangle of its own (more pack "
                         "triangles than source ones match)",
                         t);
                result = msg;
            }
        }
        free(cand_first);
        free(cand);
        free(owner);
        free(stamp);
        free(stack);
    }
done:
    free(used);
    free(first);
    free(tris);
    free(ss.order);
    free(ds.order);
    return result;
}

#endif /* TEST_MESH_MATCH_H */
