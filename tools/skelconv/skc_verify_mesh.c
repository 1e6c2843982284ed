/*
 * skc_verify_mesh.c - --verify's mesh part; see skc_verify_mesh.h.
 */
#include "skc_verify_mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The bounds formats/pack.md gives for what m stores, with float slack. */
static skc_mesh_error bounds_of(const skr_mesh *m)
{
    skc_mesh_error b;
    memset(&b, 0, sizeof(b));
    double extent = 0.0, big = 0.0;
    for (int c = 0; c < 3; ++c) {
        extent = fmax(extent, (double)m->bounds_max[c] - m->bounds_min[c]);
        big = fmax(big, fmax(fabs(m->bounds_min[c]), fabs(m->bounds_max[c])));
    }
    if (m->streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_UNORM16X4) {
        /* Half a step on each axis: sqrt(3) of it as a distance. */
        b.position = sqrt(3.0) * extent / 131070.0 * 1.0001 + 4e-7 * big;
    }
    b.normal = m->streams[SKP_STREAM_NORMALS].format == SKP_FORMAT_OCT8    ? 0.76
               : m->streams[SKP_STREAM_NORMALS].format == SKP_FORMAT_OCT16 ? 0.01
                                                                           : 1e-4;
    if (m->streams[SKP_STREAM_UVS].format == SKP_FORMAT_UNORM16X2) {
        const skr_stream *s = &m->streams[SKP_STREAM_UVS];
        b.uv = fmax(fabs((double)s->scale[0]), fabs((double)s->scale[1])) / 131070.0 * 1.0001 +
               4e-7 * (fabs((double)s->offset[0]) + fabs((double)s->offset[1]) +
                       fabs((double)s->scale[0]) + fabs((double)s->scale[1]));
    }
    /* Per joint: up to the four influences of both sides may name it. */
    b.weight = m->streams[SKP_STREAM_WEIGHTS].format == SKP_FORMAT_UNORM8X4 ? 4.0 / 255.0 : 1e-6;
    return b;
}

static const float *sort_x; /* qsort has no user pointer */

static int cmp_x(const void *a, const void *b)
{
    const float x = sort_x[3 * *(const uint32_t *)a], y = sort_x[3 * *(const uint32_t *)b];
    return (x > y) - (x < y);
}

static void verify_one(const skc_mesh *src, const skr_mesh *dst, const uint32_t *order,
                       skc_verify_mesh *out)
{
    const skc_mesh_error b = bounds_of(dst);
    const double window = b.position + 1e-30;
    uint8_t *used = calloc(src->vertex_count ? src->vertex_count : 1, 1);
    out->bound = b;
    out->pack_vertices = dst->vertex_count;
    if (!used) {
        out->unmatched = src->vertex_count;
        return;
    }
    for (uint32_t i = 0; i < src->index_count; ++i) {
        used[src->indices[i]] = 1;
    }
    for (uint32_t s = 0; s < src->vertex_count; ++s) {
        if (!used[s]) {
            continue;
        }
        out->source_vertices++;
        const float *sp = src->positions + 3 * (size_t)s;
        const skc_mesh_vertex a = {sp, src->normals + 3 * (size_t)s,
                                   src->uvs ? src->uvs + 2 * (size_t)s : NULL,
                                   src->joints + 4 * (size_t)s, src->weights + 4 * (size_t)s};
        /* First candidate: binary search on x. */
        uint32_t lo = 0, hi = dst->vertex_count;
        while (lo < hi) {
            const uint32_t mid = lo + (hi - lo) / 2;
            if ((double)dst->positions[3 * order[mid]] < (double)sp[0] - window) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        double best_cost = INFINITY;
        skc_mesh_error best;
        memset(&best, 0, sizeof(best));
        for (uint32_t i = lo; i < dst->vertex_count &&
                              (double)dst->positions[3 * order[i]] <= (double)sp[0] + window;
             ++i) {
            const uint32_t d = order[i];
            const skc_mesh_vertex bv = {dst->positions + 3 * (size_t)d,
                                        dst->normals + 3 * (size_t)d,
                                        src->uvs ? dst->uvs + 2 * (size_t)d : NULL,
                                        dst->joints + 4 * (size_t)d, dst->weights + 4 * (size_t)d};
            skc_mesh_error e;
            memset(&e, 0, sizeof(e));
            skc_mesh_error_add(&e, &a, &bv);
            if (e.position > window) {
                continue;
            }
            /* Each error in units of its bound, so no attribute outweighs. */
            const double cost = e.position / window + e.normal / b.normal +
                                (b.uv > 0.0 ? e.uv / b.uv : e.uv * 1e12) + e.weight / b.weight;
            if (cost < best_cost) {
                best_cost = cost;
                best = e;
            }
        }
        if (best_cost == INFINITY) {
            out->unmatched++;
        } else {
            skc_mesh_error_merge(&out->error, &best);
        }
    }
    free(used);
    out->pass = out->unmatched == 0 && out->error.position <= b.position &&
                out->error.normal <= b.normal && out->error.uv <= b.uv &&
                out->error.weight <= b.weight;
}

int skc_verify_meshes_run(const skr_pack *pack, const char *model, const skc_import_desc *desc,
                          skc_verify_meshes *out, skc_logger *log)
{
    memset(out, 0, sizeof(*out));
    out->pass = 1;
    if (pack->mesh_count == 0) {
        return 0;
    }
    skc_model m;
    memset(&m, 0, sizeof(m));
    if (skc_import_file(model, desc, &m, log) != 0 || skc_process(&m, NULL, model, log) != 0) {
        skc_model_free(&m);
        return -1;
    }
    out->meshes = calloc(pack->mesh_count, sizeof(*out->meshes));
    if (!out->meshes) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, model, "out of memory");
        skc_model_free(&m);
        return -1;
    }
    out->count = pack->mesh_count;
    out->checked = m.mesh_count == pack->mesh_count;
    for (size_t i = 0; i < out->count && out->checked; ++i) {
        out->checked = pack->meshes[i].index_count == m.meshes[i].index_count;
    }
    if (!out->checked) {
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_VERIFY_FAILED, model,
                "its meshes (%zu) do not line up with the pack's (%u); meshes not compared",
                m.mesh_count, pack->mesh_count);
        out->pass = 0;
        skc_model_free(&m);
        return 0;
    }
    for (size_t i = 0; i < out->count; ++i) {
        const skr_mesh *dst = &pack->meshes[i];
        uint32_t *order = malloc((dst->vertex_count ? dst->vertex_count : 1) * sizeof(uint32_t));
        if (!order) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, model, "out of memory");
            skc_model_free(&m);
            return -1;
        }
        for (uint32_t v = 0; v < dst->vertex_count; ++v) {
            order[v] = v;
        }
        sort_x = dst->positions;
        qsort(order, dst->vertex_count, sizeof(uint32_t), cmp_x);
        verify_one(&m.meshes[i], dst, order, &out->meshes[i]);
        free(order);
        out->pass &= out->meshes[i].pass;
    }
    skc_model_free(&m);
    return 0;
}

void skc_verify_meshes_print(const skc_verify_meshes *m, FILE *out, int json)
{
    if (json) {
        fprintf(out, "  \"meshes\": {\"checked\": %s, \"pass\": %s, \"list\": [",
                m->checked ? "true" : "false", m->pass ? "true" : "false");
        for (size_t i = 0; i < m->count; ++i) {
            const skc_verify_mesh *v = &m->meshes[i];
            fprintf(
                out,
                "%s\n    {\"source_vertices\": %zu, \"pack_vertices\": %zu, \"unmatched\": %zu, "
                "\"position\": %.6g, \"normal_deg\": %.6g, \"uv\": %.6g, \"weight\": %.6g, "
                "\"bound_position\": %.6g, \"bound_normal_deg\": %.6g, \"bound_uv\": %.6g, "
                "\"bound_weight\": %.6g, \"pass\": %s}",
                i ? "," : "", v->source_vertices, v->pack_vertices, v->unmatched, v->error.position,
                v->error.normal, v->error.uv, v->error.weight, v->bound.position, v->bound.normal,
                v->bound.uv, v->bound.weight, v->pass ? "true" : "false");
        }
        fprintf(out, "]},\n");
        return;
    }
    if (m->count == 0) {
        return;
    }
    if (!m->checked) {
        fprintf(out, "\nmeshes: not compared (the source's meshes do not line up): FAIL\n");
        return;
    }
    fprintf(out, "\nmeshes: max error against the source (bound of the pack's format)\n");
    for (size_t i = 0; i < m->count; ++i) {
        const skc_verify_mesh *v = &m->meshes[i];
        fprintf(out,
                "  mesh %zu: %zu -> %zu vertices, position %.3g (%.3g), normal %.3g deg (%.3g), "
                "uv %.3g (%.3g), weight %.3g (%.3g)%s: %s\n",
                i, v->source_vertices, v->pack_vertices, v->error.position, v->bound.position,
                v->error.normal, v->bound.normal, v->error.uv, v->bound.uv, v->error.weight,
                v->bound.weight, v->unmatched ? ", some vertices unmatched" : "",
                v->pass ? "PASS" : "FAIL");
    }
}

void skc_verify_meshes_free(skc_verify_meshes *m)
{
    if (m) {
        free(m->meshes);
        memset(m, 0, sizeof(*m));
    }
}
