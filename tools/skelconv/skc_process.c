/*
 * skc_process.c - raw influences -> 4 weights per vertex, rigid binding,
 * cleanup of what the importer produced.
 *
 * Per mesh:
 *   - meshes without a triangle are dropped (warning);
 *   - positions and texture coordinates must be finite (error);
 *   - normals are renormalised; zero or non-finite ones are rebuilt from the
 *     faces around the vertex, or become +Z when those are degenerate too;
 *   - per vertex the influences of one joint are summed, non-positive ones
 *     ignored, the 4 largest kept (ties: lower joint index first) and scaled
 *     to sum to 1; a vertex without any usable weight, and every vertex of a
 *     mesh without influences, is bound with weight 1 to the mesh's node
 *     joint (rigid binding).
 * Per joint: inverse bind matrices get an exact last row 0 0 0 1, bind
 * poses and matrices must be finite.
 *
 * The result depends only on the input: no hashing, no pointer order, and
 * calling skc_process twice gives the same model.
 */
#include "skc_pipeline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skelpack.h"
#include "skr_math.h"

typedef struct proc_inf {
    uint32_t joint;
    float weight;
} proc_inf;

static int inf_by_vertex_joint(const void *a, const void *b)
{
    const skc_influence *x = a, *y = b;
    if (x->vertex != y->vertex) {
        return x->vertex < y->vertex ? -1 : 1;
    }
    if (x->joint != y->joint) {
        return x->joint < y->joint ? -1 : 1;
    }
    return 0;
}

/* Heavier first; equal weights: lower joint first. A total order, so the
 * outcome does not depend on qsort's algorithm. */
static int inf_by_weight(const void *a, const void *b)
{
    const proc_inf *x = a, *y = b;
    if (x->weight != y->weight) {
        return x->weight > y->weight ? -1 : 1;
    }
    if (x->joint != y->joint) {
        return x->joint < y->joint ? -1 : 1;
    }
    return 0;
}

static void mesh_free_arrays(skc_mesh *m)
{
    free(m->name);
    free(m->positions);
    free(m->normals);
    free(m->uvs);
    free(m->indices);
    free(m->influences);
    free(m->joints);
    free(m->weights);
}

static int check_finite(const float *v, size_t n, size_t *bad)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            *bad = i;
            return 0;
        }
    }
    return 1;
}

static void fix_normals(skc_mesh *m, uint32_t *fixed)
{
    *fixed = 0;
    int any = 0;
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        float *n = &m->normals[v * 3];
        const float len = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (isfinite(len) && len > 1e-12f) {
            n[0] /= len;
            n[1] /= len;
            n[2] /= len;
        } else {
            /* Mark for rebuilding; NaN never survives the sums below. */
            n[0] = n[1] = n[2] = NAN;
            any = 1;
        }
    }
    if (!any) {
        return;
    }
    /* Area-weighted face normals of the triangles around each bad vertex. */
    float *acc = calloc((size_t)m->vertex_count * 3, sizeof(float));
    if (acc) {
        for (uint32_t i = 0; i + 2 < m->index_count; i += 3) {
            const uint32_t a = m->indices[i], b = m->indices[i + 1], c = m->indices[i + 2];
            const float *pa = &m->positions[a * 3], *pb = &m->positions[b * 3],
                        *pc = &m->positions[c * 3];
            const float e1[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
            const float e2[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
            const float fn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                 e1[0] * e2[1] - e1[1] * e2[0]};
            const uint32_t tri[3] = {a, b, c};
            for (int k = 0; k < 3; ++k) {
                for (int j = 0; j < 3; ++j) {
                    acc[tri[k] * 3 + j] += fn[j];
                }
            }
        }
    }
    for (uint32_t v = 0; v < m->vertex_count; ++v) {
        float *n = &m->normals[v * 3];
        if (!isnan(n[0])) {
            continue;
        }
        ++*fixed;
        const float *s = acc ? &acc[v * 3] : NULL;
        const float len = s ? sqrtf(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) : 0.0f;
        if (s && isfinite(len) && len > 1e-20f) {
            n[0] = s[0] / len;
            n[1] = s[1] / len;
            n[2] = s[2] / len;
        } else {
            n[0] = 0.0f;
            n[1] = 0.0f;
            n[2] = 1.0f;
        }
    }
    free(acc);
}

static int process_weights(skc_mesh *m, size_t joint_count, const char *file, skc_logger *log)
{
    const uint32_t nv = m->vertex_count;
    free(m->joints);
    free(m->weights);
    m->joints = calloc((size_t)nv * 4, sizeof(uint16_t));
    m->weights = calloc((size_t)nv * 4, sizeof(float));
    if (!m->joints || !m->weights) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
        return -1;
    }

    uint32_t rigid_joint = 0;
    if (m->node_joint >= 0 && (size_t)m->node_joint < joint_count) {
        rigid_joint = (uint32_t)m->node_joint;
    }

    /* Sorting a copy keeps m->influences as the importer gave them, so a
     * second run sees the same input. */
    skc_influence *infs = NULL;
    if (m->influence_count > 0) {
        infs = malloc(m->influence_count * sizeof(*infs));
        if (!infs) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            return -1;
        }
        memcpy(infs, m->influences, m->influence_count * sizeof(*infs));
        qsort(infs, m->influence_count, sizeof(*infs), inf_by_vertex_joint);
    }
    for (size_t i = 0; i < m->influence_count; ++i) {
        if (infs[i].vertex >= nv || infs[i].joint >= joint_count) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "mesh '%s': influence names vertex %u (of %u) and joint %u (of %zu)", m->name,
                    infs[i].vertex, nv, infs[i].joint, joint_count);
            free(infs);
            return -1;
        }
        if (!isfinite(infs[i].weight)) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "mesh '%s': vertex %u weight for joint %u is NaN or infinite", m->name,
                    infs[i].vertex, infs[i].joint);
            free(infs);
            return -1;
        }
    }

    uint32_t dropped = 0, zero = 0;
    size_t at = 0;
    proc_inf *list = NULL;
    size_t list_cap = 0;
    for (uint32_t v = 0; v < nv; ++v) {
        size_t count = 0;
        /* Gather this vertex's influences, one entry per joint. */
        while (at < m->influence_count && infs[at].vertex == v) {
            const skc_influence *in = &infs[at++];
            if (count > 0 && list[count - 1].joint == in->joint) {
                list[count - 1].weight += in->weight;
                continue;
            }
            if (count == list_cap) {
                size_t cap = list_cap ? list_cap * 2 : 16;
                proc_inf *grown = realloc(list, cap * sizeof(*grown));
                if (!grown) {
                    free(list);
                    free(infs);
                    skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
                    return -1;
                }
                list = grown;
                list_cap = cap;
            }
            list[count].joint = in->joint;
            list[count].weight = in->weight;
            ++count;
        }
        size_t usable = 0;
        for (size_t i = 0; i < count; ++i) {
            if (list[i].weight > 0.0f && isfinite(list[i].weight)) {
                list[usable++] = list[i];
            }
        }
        uint16_t *oj = &m->joints[v * 4];
        float *ow = &m->weights[v * 4];
        if (usable == 0) {
            if (m->influence_count > 0) {
                ++zero;
            }
            for (int k = 0; k < 4; ++k) {
                oj[k] = (uint16_t)rigid_joint;
                ow[k] = 0.0f;
            }
            ow[0] = 1.0f;
            continue;
        }
        qsort(list, usable, sizeof(*list), inf_by_weight);
        if (usable > SKP_MAX_INFLUENCES) {
            ++dropped;
            usable = SKP_MAX_INFLUENCES;
        }
        double sum = 0.0;
        for (size_t i = 0; i < usable; ++i) {
            sum += list[i].weight;
        }
        float total = 0.0f;
        for (size_t k = 0; k < 4; ++k) {
            if (k < usable) {
                oj[k] = (uint16_t)list[k].joint;
                ow[k] = (float)(list[k].weight / sum);
                total += ow[k];
            } else {
                /* Unused slots repeat the main joint with no weight. */
                oj[k] = (uint16_t)list[0].joint;
                ow[k] = 0.0f;
            }
        }
        /* Rounding leftovers go to the largest weight, so the float sum is
         * 1 to within an ulp or two. */
        ow[0] += 1.0f - total;
    }
    free(list);
    free(infs);

    if (m->influence_count == 0) {
        skc_log(log, SKC_LEVEL_INFO, SKC_MSG_RIGID_MESH, file,
                "mesh '%s' has no bone weights; bound rigidly to joint %u", m->name, rigid_joint);
    }
    if (zero > 0) {
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_WEIGHTS_ZERO, file,
                "mesh '%s': %u of %u vertices have no usable bone weight; bound to joint %u",
                m->name, zero, nv, rigid_joint);
    }
    if (dropped > 0) {
        skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_WEIGHTS_DROPPED, file,
                "mesh '%s': %u of %u vertices had more than %u bone influences; the %u "
                "largest were kept and scaled to sum to 1",
                m->name, dropped, nv, SKP_MAX_INFLUENCES, SKP_MAX_INFLUENCES);
    }
    return 0;
}

static int process_mesh(skc_mesh *m, size_t joint_count, const char *file, skc_logger *log)
{
    size_t bad = 0;
    if (!check_finite(m->positions, (size_t)m->vertex_count * 3, &bad)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                "mesh '%s': vertex %zu position is NaN or infinite", m->name, bad / 3);
        return -1;
    }
    if (m->uvs && !check_finite(m->uvs, (size_t)m->vertex_count * 2, &bad)) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                "mesh '%s': vertex %zu texture coordinate is NaN or infinite", m->name, bad / 2);
        return -1;
    }
    for (uint32_t i = 0; i < m->index_count; ++i) {
        if (m->indices[i] >= m->vertex_count) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "mesh '%s': index %u is %u, past the %u vertices", m->name, i, m->indices[i],
                    m->vertex_count);
            return -1;
        }
    }
    if (!m->normals) {
        m->normals = calloc((size_t)m->vertex_count * 3, sizeof(float));
        if (!m->normals) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_OUT_OF_MEMORY, file, "out of memory");
            return -1;
        }
    }
    uint32_t fixed = 0;
    fix_normals(m, &fixed);
    if (fixed > 0) {
        skc_log(log, SKC_LEVEL_INFO, SKC_MSG_NORMALS_GENERATED, file,
                "mesh '%s': %u zero or invalid normals rebuilt from the faces", m->name, fixed);
    }
    return process_weights(m, joint_count, file, log);
}

static int process_joints(skc_model *model, const char *file, skc_logger *log)
{
    for (size_t i = 0; i < model->joint_count; ++i) {
        skc_joint *j = &model->joints[i];
        if (j->parent >= (int32_t)i || j->parent < -1) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "joint '%s': parent %d does not come before it", j->name, j->parent);
            return -1;
        }
        float *m = j->inverse_bind;
        size_t bad = 0;
        if (!check_finite(m, 16, &bad)) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "joint '%s': inverse bind matrix element %zu is NaN or infinite", j->name, bad);
            return -1;
        }
        if (!check_finite(j->translation, 3, &bad) || !check_finite(j->rotation, 4, &bad) ||
            !check_finite(j->scale, 3, &bad)) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "joint '%s': bind pose has a NaN or infinite value", j->name);
            return -1;
        }
        /* Column-major: the last row is elements 3, 7, 11, 15. Decomposition
         * and products leave dust there; the format wants it exact. */
        m[3] = 0.0f;
        m[7] = 0.0f;
        m[11] = 0.0f;
        m[15] = 1.0f;
        skr_quat_normalize(j->rotation, j->rotation);
    }
    return 0;
}

int skc_process(skc_model *model, const skc_process_desc *desc, const char *file, skc_logger *log)
{
    (void)desc; /* no settings yet */
    if (!model) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_USAGE, file, "skc_process: model is required");
        return -1;
    }
    if (model->joint_count > SKP_MAX_JOINTS) {
        skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_JOINTS, file,
                "the skeleton has %zu joints; a pack holds at most %u", model->joint_count,
                SKP_MAX_JOINTS);
        return -1;
    }
    if (process_joints(model, file, log) != 0) {
        return -1;
    }

    size_t kept = 0;
    for (size_t i = 0; i < model->mesh_count; ++i) {
        skc_mesh *m = &model->meshes[i];
        if (m->vertex_count == 0 || m->index_count < 3 || !m->positions || !m->indices) {
            skc_log(log, SKC_LEVEL_WARNING, SKC_MSG_MESH_EMPTY, file,
                    "mesh '%s' has no triangles; dropped", m->name ? m->name : "");
            mesh_free_arrays(m);
            continue;
        }
        if (m->index_count % 3 != 0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file,
                    "mesh '%s': %u indices is not a whole number of triangles", m->name,
                    m->index_count);
            return -1;
        }
        if (m->material != SKP_NONE && m->material >= model->material_count) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, file, "mesh '%s': material %u of %zu",
                    m->name, m->material, model->material_count);
            return -1;
        }
        if (model->joint_count == 0) {
            skc_log(log, SKC_LEVEL_ERROR, SKC_MSG_RIGID_MESH, file,
                    "mesh '%s' cannot be bound: the model has no joints", m->name);
            return -1;
        }
        if (process_mesh(m, model->joint_count, file, log) != 0) {
            return -1;
        }
        model->meshes[kept++] = *m;
    }
    model->mesh_count = kept;
    return 0;
}
