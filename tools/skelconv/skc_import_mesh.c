/*
 * skc_import_mesh.c - the importer's meshes: vertices moved into model
 * space (which transform: the bones decide), normals, texture coordinates,
 * triangles with the winding kept, raw bone influences
 * (tools/skelconv/README.md, "Meshes").
 */
#include "skc_import_internal.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skc_utf8.h"
#include "skelpack.h"
#include "skr_math.h"

int skc_imp_mesh_triangle_count(const struct aiMesh *m)
{
    int n = 0;
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
        n += m->mFaces[f].mNumIndices == 3;
    }
    return n;
}

/* A triangle that is truly degenerate: two equal indices, or a height (twice
 * its area over its longest edge) no larger than resolution, the float
 * resolution at the mesh's own size. An absolute area threshold (assimp's
 * FindDegenerates with its area check) removes every triangle of a model
 * that is merely small: an OBJ scaled by 0.01 lost 95% of them. */
static int triangle_degenerate(const struct aiVector3D *v, const unsigned idx[3], double resolution)
{
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2]) {
        return 1;
    }
    const struct aiVector3D *a = &v[idx[0]], *b = &v[idx[1]], *c = &v[idx[2]];
    const double e1[3] = {(double)b->x - a->x, (double)b->y - a->y, (double)b->z - a->z};
    const double e2[3] = {(double)c->x - a->x, (double)c->y - a->y, (double)c->z - a->z};
    const double e3[3] = {(double)c->x - b->x, (double)c->y - b->y, (double)c->z - b->z};
    const double cross[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                             e1[0] * e2[1] - e1[1] * e2[0]};
    const double twice_area = sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
    double longest = 0.0;
    const double *edges[3] = {e1, e2, e3};
    for (int i = 0; i < 3; ++i) {
        const double *e = edges[i];
        longest = fmax(longest, sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    }
    return longest == 0.0 || twice_area / longest <= resolution;
}

/* The float resolution at the mesh's size: 4 units in the last place of its
 * largest coordinate; below that a height is rounding noise, not geometry. */
static double mesh_resolution(const struct aiMesh *am)
{
    double largest = 0.0;
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
        const struct aiVector3D *p = &am->mVertices[v];
        largest = fmax(largest, fmax(fabs(p->x), fmax(fabs(p->y), fabs(p->z))));
    }
    return 4.0 * FLT_EPSILON * largest;
}

/* Check every triangle's indices (an error names the first bad one) and
 * mark in keep the triangles that are not degenerate. Returns the number
 * kept, or -1 after an error. Faces that are not triangles are not kept
 * (Triangulate leaves only points and lines). */
static long mesh_keep_triangles(skc_imp_ctx *c, const struct aiMesh *am, const char *mesh_name,
                                unsigned char *keep, size_t *degenerate)
{
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
        const struct aiVector3D *p = &am->mVertices[v];
        if (!isfinite(p->x) || !isfinite(p->y) || !isfinite(p->z)) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "mesh '%s': vertex %u position is NaN or infinite", mesh_name, v);
            return -1;
        }
    }
    const double resolution = mesh_resolution(am);
    long kept = 0;
    *degenerate = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const struct aiFace *face = &am->mFaces[f];
        keep[f] = 0;
        if (face->mNumIndices != 3) {
            continue;
        }
        for (int i = 0; i < 3; ++i) {
            if (face->mIndices[i] >= am->mNumVertices) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': face %u index %u out of range", mesh_name, f,
                        face->mIndices[i]);
                return -1;
            }
        }
        if (triangle_degenerate(am->mVertices, face->mIndices, resolution)) {
            ++*degenerate;
            continue;
        }
        keep[f] = 1;
        ++kept;
    }
    return kept;
}

size_t skc_imp_scene_degenerate(const struct aiScene *s)
{
    size_t n = 0;
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
        const struct aiMesh *m = s->mMeshes[i];
        const double resolution = mesh_resolution(m);
        for (unsigned f = 0; f < m->mNumFaces; ++f) {
            const struct aiFace *face = &m->mFaces[f];
            n += face->mNumIndices == 3 && face->mIndices[0] < m->mNumVertices &&
                 face->mIndices[1] < m->mNumVertices && face->mIndices[2] < m->mNumVertices &&
                 triangle_degenerate(m->mVertices, face->mIndices, resolution);
        }
    }
    return n;
}

static int mat_is_identity(const float m[16])
{
    for (int i = 0; i < 16; ++i) {
        if (m[i] != ((i % 5) == 0 ? 1.0f : 0.0f)) {
            return 0;
        }
    }
    return 1;
}

static int mat_close(const float a[16], const float b[16], float tolerance)
{
    for (int i = 0; i < 16; ++i) {
        if (fabsf(a[i] - b[i]) > tolerance) {
            return 0;
        }
    }
    return 1;
}

/* The transform from the mesh's vertex space to model space.
 *
 * assimp documents aiBone::mOffsetMatrix as mesh space -> bone space, which
 * makes the mesh node's global transform the mesh-to-model transform. FBX
 * files follow that (mannequin.fbx: node * offset = mesh node). DirectX .x
 * files do not: D3DX skinning ignores the frame that holds a skinned mesh,
 * and exporters write offsets that map model space to bone space
 * (ArmyPilot.x hangs its meshes on 'Pelvis', yet bone global * offset is the
 * identity). The bones say which is meant: when every weighted bone's
 * global bind transform times its offset gives the same matrix M, the
 * skeleton's rest pose is the bind pose and M is where the mesh sits; only
 * when they disagree (a rest pose that is not the bind pose) the node's
 * global transform is used. */
static void mesh_to_model(skc_imp_ctx *c, const struct aiMesh *am, const skc_imp_node *node,
                          const char *mesh_name, float out[16])
{
    memcpy(out, node->global, sizeof(float) * 16);
    float first[16];
    int have = 0;
    float extent = 1.0f;
    for (size_t i = 0; i < c->node_count; ++i) {
        for (int k = 12; k < 15; ++k) {
            extent = fmaxf(extent, fabsf(c->nodes[i].global[k]));
        }
    }
    for (unsigned b = 0; b < am->mNumBones; ++b) {
        const struct aiBone *bone = am->mBones[b];
        int32_t bn = skc_imp_node_find(c, bone->mName.data);
        if (bn < 0 || bone->mNumWeights == 0) {
            continue;
        }
        float offset[16], m[16];
        skc_imp_mat_from_ai(offset, &bone->mOffsetMatrix);
        skr_mat4_mul(m, c->nodes[bn].global, offset);
        if (!skc_imp_mat_finite(m)) {
            return;
        }
        if (!have) {
            memcpy(first, m, sizeof(m));
            have = 1;
            continue;
        }
        if (!mat_close(m, first, 1e-3f * extent)) {
            return;
        }
    }
    if (!have || mat_close(first, node->global, 1e-4f * extent)) {
        return;
    }
    memcpy(out, first, sizeof(first));
    float identity[16];
    skr_mat4_identity(identity);
    skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_MESH_PLACED_BY_BONES, c->path,
            "mesh '%s': its bones' offset matrices place it %s, not under node '%s'; "
            "the bones' placement is used",
            mesh_name, mat_close(first, identity, 1e-5f) ? "in model space" : "elsewhere",
            node->name);
}

/* Append the mesh: keep marks its tris triangles (mesh_keep_triangles). */
static int mesh_fill(skc_imp_ctx *c, const skc_imp_node *node, const struct aiMesh *am,
                     const char *mesh_name, const unsigned char *keep, long tris)
{
    skc_model *model = c->model;
    const unsigned nv = am->mNumVertices;
    skc_mesh *grown = realloc(model->meshes, (model->mesh_count + 1) * sizeof(*grown));
    if (!grown) {
        skc_imp_oom(c);
        return -1;
    }
    model->meshes = grown;
    skc_mesh *m = &model->meshes[model->mesh_count++];
    memset(m, 0, sizeof(*m));
    m->node_joint = node->joint;
    m->material = am->mMaterialIndex < c->scene->mNumMaterials ? c->material_map[am->mMaterialIndex]
                                                               : SKP_NONE;
    m->vertex_count = nv;
    m->index_count = (uint32_t)tris * 3;
    m->name = skc_strdup(mesh_name);
    m->positions = malloc((size_t)nv * 3 * sizeof(float));
    m->normals = malloc((size_t)nv * 3 * sizeof(float));
    m->indices = malloc((size_t)m->index_count * sizeof(uint32_t));
    /* uvs is non-NULL exactly when the source has coordinates. */
    const struct aiVector3D *const tc = am->mTextureCoords[0];
    float *const uvs = tc ? malloc((size_t)nv * 2 * sizeof(float)) : NULL;
    m->uvs = uvs;
    if (!m->name || !m->positions || !m->normals || !m->indices || (tc && !uvs)) {
        skc_imp_oom(c);
        return -1;
    }

    /* Positions go to model space, normals with the inverse transpose. */
    float g[16];
    mesh_to_model(c, am, node, mesh_name, g);
    const int identity = mat_is_identity(g);
    float inv[16];
    skr_mat4_invert(inv, g);
    for (unsigned v = 0; v < nv; ++v) {
        const float p[3] = {am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z};
        float n[3] = {0.0f, 0.0f, 0.0f};
        if (am->mNormals) {
            n[0] = am->mNormals[v].x;
            n[1] = am->mNormals[v].y;
            n[2] = am->mNormals[v].z;
        }
        if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2])) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "mesh '%s': vertex %u position is NaN or infinite", mesh_name, v);
            return -1;
        }
        float *op = &m->positions[v * 3];
        float *on = &m->normals[v * 3];
        if (identity) {
            memcpy(op, p, sizeof(p));
            memcpy(on, n, sizeof(n));
        } else {
            skr_mat4_transform_point(op, g, p);
            for (int i = 0; i < 3; ++i) {
                on[i] = inv[i * 4 + 0] * n[0] + inv[i * 4 + 1] * n[1] + inv[i * 4 + 2] * n[2];
            }
        }
        float len = sqrtf(on[0] * on[0] + on[1] * on[1] + on[2] * on[2]);
        if (len > 0.0f && isfinite(len)) {
            on[0] /= len;
            on[1] /= len;
            on[2] /= len;
        }
        if (uvs) {
            uvs[v * 2 + 0] = tc[v].x;
            uvs[v * 2 + 1] = tc[v].y;
            if (!isfinite(uvs[v * 2]) || !isfinite(uvs[v * 2 + 1])) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': vertex %u texture coordinate is NaN or infinite", mesh_name, v);
                return -1;
            }
        }
    }

    /* A mirroring transform turns the winding around; undo that so front
     * faces stay front faces. */
    const float det = g[0] * (g[5] * g[10] - g[9] * g[6]) - g[4] * (g[1] * g[10] - g[9] * g[2]) +
                      g[8] * (g[1] * g[6] - g[5] * g[2]);
    uint32_t k = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const struct aiFace *face = &am->mFaces[f];
        if (!keep[f]) {
            continue;
        }
        m->indices[k + 0] = face->mIndices[0];
        m->indices[k + 1] = det < 0.0f ? face->mIndices[2] : face->mIndices[1];
        m->indices[k + 2] = det < 0.0f ? face->mIndices[1] : face->mIndices[2];
        k += 3;
    }

    /* Raw influences, as the file gives them; skc_process picks 4. */
    size_t total = 0;
    for (unsigned b = 0; b < am->mNumBones; ++b) {
        total += am->mBones[b]->mNumWeights;
    }
    if (total > 0) {
        m->influences = malloc(total * sizeof(*m->influences));
        if (!m->influences) {
            skc_imp_oom(c);
            return -1;
        }
    }
    for (unsigned b = 0; b < am->mNumBones; ++b) {
        const struct aiBone *bone = am->mBones[b];
        int32_t bn = skc_imp_node_find(c, bone->mName.data);
        if (bn < 0 || c->nodes[bn].joint < 0) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BONE_WITHOUT_NODE, c->path,
                    "mesh '%s': bone '%s' names no node; its %u weights are ignored", mesh_name,
                    bone->mName.data, bone->mNumWeights);
            continue;
        }
        skc_joint *j = &model->joints[c->nodes[bn].joint];
        if (!j->has_inverse_bind) {
            /* mOffsetMatrix maps the mesh's own space to bone space; the
             * vertices are now in model space, so go back to mesh space
             * first. The first mesh that names a bone gives its matrix. */
            float offset[16];
            skc_imp_mat_from_ai(offset, &bone->mOffsetMatrix);
            if (!skc_imp_mat_finite(offset)) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': bone '%s' offset matrix has a NaN or infinite value", mesh_name,
                        bone->mName.data);
                return -1;
            }
            if (identity) {
                memcpy(j->inverse_bind, offset, sizeof(offset));
            } else {
                skr_mat4_mul(j->inverse_bind, offset, inv);
            }
            j->has_inverse_bind = 1;
        }
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
            const struct aiVertexWeight *vw = &bone->mWeights[w];
            if (vw->mVertexId >= nv) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': bone '%s' weight %u names vertex %u of %u", mesh_name,
                        bone->mName.data, w, vw->mVertexId, nv);
                return -1;
            }
            if (!isfinite(vw->mWeight)) {
                skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                        "mesh '%s': bone '%s' weight %u is NaN or infinite", mesh_name,
                        bone->mName.data, w);
                return -1;
            }
            skc_influence *inf = &m->influences[m->influence_count++];
            inf->vertex = vw->mVertexId;
            inf->joint = (uint32_t)c->nodes[bn].joint;
            inf->weight = vw->mWeight;
        }
    }
    return 0;
}

static int mesh_convert(skc_imp_ctx *c, const skc_imp_node *node, const struct aiMesh *am,
                        const char *mesh_name);

int skc_imp_mesh_convert(skc_imp_ctx *c, const skc_imp_node *node, unsigned index)
{
    const struct aiMesh *am = c->scene->mMeshes[index];
    /* A mesh without a name of its own takes its node's; .x meshes are
     * named after their frame, whose name was checked as the node's. */
    char *own = NULL;
    if (am->mName.length) {
        own = strcmp(am->mName.data, node->ai->mName.data) == 0
                  ? skc_name_utf8(am->mName.data, NULL)
                  : skc_imp_name(c, am->mName.data, "mesh");
        if (!own) {
            skc_imp_oom(c);
            return -1;
        }
    }
    const int rc = mesh_convert(c, node, am, own ? own : node->name);
    free(own);
    return rc;
}

static int mesh_convert(skc_imp_ctx *c, const skc_imp_node *node, const struct aiMesh *am,
                        const char *mesh_name)
{
    const unsigned nv = am->mNumVertices;

    if (nv > SKP_MAX_VERTICES) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_VERTICES, c->path,
                "mesh '%s': %u vertices; a pack mesh holds at most %u", mesh_name, nv,
                SKP_MAX_VERTICES);
        return -1;
    }
    unsigned char *keep = malloc(am->mNumFaces ? am->mNumFaces : 1);
    if (!keep) {
        skc_imp_oom(c);
        return -1;
    }
    size_t degenerate = 0;
    const long tris = mesh_keep_triangles(c, am, mesh_name, keep, &degenerate);
    if (tris < 0) {
        free(keep);
        return -1;
    }
    if (degenerate) {
        skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_TRIANGLES_DEGENERATE, c->path,
                "mesh '%s': %zu degenerate triangle%s (two corners the same, or no area at "
                "the mesh's size) left out, %ld kept",
                mesh_name, degenerate, degenerate == 1 ? "" : "s", tris);
    }
    if ((size_t)tris * 3 > SKP_MAX_INDICES) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_VERTICES, c->path,
                "mesh '%s': %ld triangles; a pack mesh holds at most %u indices", mesh_name, tris,
                SKP_MAX_INDICES);
        free(keep);
        return -1;
    }
    if (tris > 0 && nv > 0) {
        const int rc = mesh_fill(c, node, am, mesh_name, keep, tris);
        free(keep);
        return rc;
    }
    skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_MESH_EMPTY, c->path,
            "mesh '%s' (on node '%s') has no triangles%s; dropped", mesh_name, node->name,
            degenerate ? " that are not degenerate" : "");
    free(keep);
    return 0;
}
