/*
 * skc_import_survey.c - what a file holds beyond the triangle meshes
 * skelconv bakes, said plainly:
 *
 *   - assimp's stand-in stick figure of a skeleton-only file (BVH, CSM, ...),
 *     recognised the same way whatever the format;
 *   - meshes of points and lines, which skelconv does not bake (a file of
 *     nothing else is refused, saying so);
 *   - when assimp's validation refuses a file, a look at the scene as the
 *     format's importer left it, to say which mesh is wrong and how
 *     ("Mesh  contains no faces" names neither).
 */
#include "skc_import_internal.h"

#include <assimp/cimport.h>
#include <assimp/material.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The name assimp's SkeletonMeshBuilder gives the material of the stick
 * figure it invents for files that have a skeleton but no geometry. */
#define SKC_SKELETON_MATERIAL "SkeletonMaterial"

/* assimp's SkeletonMeshBuilder adds a stick figure to scenes with a node
 * tree but no geometry (BVH, CSM and others). It is the scene's only mesh,
 * unnamed, hung on the root node, uses a material named "SkeletonMaterial",
 * has no texture coordinates or colours, binds every vertex to a bone and
 * every weight is exactly 1 (one bone per vertex as built;
 * JoinIdenticalVertices may merge the vertices of touching pieces, CSM's
 * marker "knobs" for one). All of that together identifies it, for every
 * format alike. (The importer option AI_CONFIG_IMPORT_NO_SKELETON_MESHES
 * would avoid it, but then assimp's own validation rejects BVH files, which
 * have no mesh.) */
static int is_stand_in(const struct aiScene *s)
{
    if (s->mNumMeshes != 1) {
        return 0;
    }
    const struct aiMesh *m = s->mMeshes[0];
    if (m->mName.length != 0 || m->mTextureCoords[0] || m->mColors[0] ||
        m->mMaterialIndex >= s->mNumMaterials) {
        return 0;
    }
    const struct aiNode *root = s->mRootNode;
    if (root->mNumMeshes != 1 || root->mMeshes[0] != 0) {
        return 0;
    }
    struct aiString name;
    if (aiGetMaterialString(s->mMaterials[m->mMaterialIndex], AI_MATKEY_NAME, &name) !=
            aiReturn_SUCCESS ||
        strcmp(name.data, SKC_SKELETON_MATERIAL) != 0) {
        return 0;
    }
    unsigned char *seen = calloc(m->mNumVertices ? m->mNumVertices : 1, 1);
    if (!seen) {
        return 0;
    }
    int ok = 1;
    for (unsigned b = 0; ok && b < m->mNumBones; ++b) {
        const struct aiBone *bone = m->mBones[b];
        for (unsigned w = 0; ok && w < bone->mNumWeights; ++w) {
            ok = bone->mWeights[w].mWeight == 1.0f && bone->mWeights[w].mVertexId < m->mNumVertices;
            if (ok) {
                seen[bone->mWeights[w].mVertexId] = 1;
            }
        }
    }
    for (unsigned v = 0; ok && v < m->mNumVertices; ++v) {
        ok = seen[v];
    }
    free(seen);
    return ok;
}

/* A name for mesh i in messages: its own, else the first node holding it. */
static const char *mesh_label(const struct aiScene *s, unsigned i, const struct aiNode *n)
{
    if (s->mMeshes[i]->mName.length) {
        return s->mMeshes[i]->mName.data;
    }
    if (!n) {
        return NULL;
    }
    for (unsigned k = 0; k < n->mNumMeshes; ++k) {
        if (n->mMeshes && n->mMeshes[k] == i) {
            return n->mName.data;
        }
    }
    for (unsigned k = 0; k < n->mNumChildren; ++k) {
        const char *found = n->mChildren ? mesh_label(s, i, n->mChildren[k]) : NULL;
        if (found) {
            return found;
        }
    }
    return NULL;
}

/* "3 points", "2 lines", "3 points and 2 lines". */
static const char *describe(size_t points, size_t lines, char *buf, size_t size)
{
    char p[48] = "", l[48] = "";
    if (points) {
        snprintf(p, sizeof(p), "%zu point%s", points, points == 1 ? "" : "s");
    }
    if (lines) {
        snprintf(l, sizeof(l), "%zu line%s", lines, lines == 1 ? "" : "s");
    }
    snprintf(buf, size, "%s%s%s", p, points && lines ? " and " : "", l);
    return buf;
}

typedef struct face_counts {
    size_t points, lines, polygons;
} face_counts;

/* The faces of m by kind; a mesh of vertices without faces (a PLY point
 * cloud) counts its vertices as points. */
static face_counts count_faces(const struct aiMesh *m)
{
    face_counts n = {0, 0, 0};
    for (unsigned f = 0; f < m->mNumFaces && m->mFaces; ++f) {
        const unsigned k = m->mFaces[f].mNumIndices;
        n.points += k == 1;
        n.lines += k == 2;
        n.polygons += k >= 3;
    }
    if (m->mNumFaces == 0) {
        n.points = m->mNumVertices;
    }
    return n;
}

/* "'Body'", or "3 (unnamed)" for mesh 3 with no name and no node. */
static const char *mesh_name(const struct aiScene *s, unsigned i, char *buf, size_t size)
{
    const char *label = mesh_label(s, i, s->mRootNode);
    if (label && label[0]) {
        snprintf(buf, size, "'%s'", label);
    } else {
        snprintf(buf, size, "%u (unnamed)", i);
    }
    return buf;
}

int skc_imp_survey(skc_imp_ctx *c, const struct aiScene *s, skc_imp_survey_result *out)
{
    memset(out, 0, sizeof(*out));
    out->stand_in = is_stand_in(s);
    if (out->stand_in) {
        skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_SKELETON_MESH_DROPPED, c->path,
                "the file has a skeleton but no mesh; assimp's stand-in stick figure "
                "is left out");
        return 0;
    }
    face_counts total = {0, 0, 0};
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
        const face_counts n = count_faces(s->mMeshes[i]);
        total.points += n.points;
        total.lines += n.lines;
        out->polygon_meshes += n.polygons > 0;
    }
    char what[128];
    if (out->polygon_meshes == 0 && s->mNumAnimations == 0 && (total.points || total.lines)) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "the file holds only points and lines (%s); skelconv bakes triangle meshes",
                describe(total.points, total.lines, what, sizeof(what)));
        return -1;
    }
    /* SortByPType splits a mesh's points and lines off into meshes of
     * their own, with its name: one note per mesh that also has triangles,
     * one warning per mesh that has none. */
    unsigned char *done = calloc(s->mNumMeshes ? s->mNumMeshes : 1, 1);
    if (!done) {
        skc_imp_oom(c);
        return -1;
    }
    for (unsigned i = 0; i < s->mNumMeshes; ++i) {
        const face_counts n = count_faces(s->mMeshes[i]);
        if (n.polygons || done[i]) {
            continue;
        }
        char name[300], other[300];
        mesh_name(s, i, name, sizeof(name));
        face_counts sum = n;
        int with_triangles = 0;
        for (unsigned k = 0; k < s->mNumMeshes; ++k) {
            if (k == i || strcmp(mesh_name(s, k, other, sizeof(other)), name) != 0) {
                continue;
            }
            const face_counts nk = count_faces(s->mMeshes[k]);
            if (nk.polygons) {
                with_triangles = 1;
            } else if (k > i) {
                sum.points += nk.points;
                sum.lines += nk.lines;
                done[k] = 1;
            }
        }
        out->without_triangles++;
        if (with_triangles) {
            skc_log(c->log, SKC_LEVEL_INFO, SKC_MSG_POINTS_LINES_DROPPED, c->path,
                    "mesh %s: %s left out; skelconv bakes triangles", name,
                    describe(sum.points, sum.lines, what, sizeof(what)));
        } else {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_MESH_EMPTY, c->path,
                    "mesh %s holds only %s; dropped (skelconv bakes triangle meshes)", name,
                    describe(sum.points, sum.lines, what, sizeof(what)));
        }
    }
    free(done);
    return 0;
}

int skc_imp_survey_refused(skc_imp_ctx *c, struct aiPropertyStore *props)
{
    /* The same importer, without post-processing or validation: every count
     * and pointer is checked before use. */
    const struct aiScene *s = aiImportFileExWithProperties(c->path, 0, &c->io, props);
    if (!s) {
        return 0;
    }
    int explained = 0;
    face_counts total = {0, 0, 0};
    size_t empty = 0;
    for (unsigned i = 0; s->mMeshes && i < s->mNumMeshes; ++i) {
        if (s->mMeshes[i]) {
            const face_counts n = count_faces(s->mMeshes[i]);
            total.points += n.points;
            total.lines += n.lines;
            total.polygons += n.polygons;
            empty += s->mMeshes[i]->mNumVertices == 0 && s->mMeshes[i]->mNumFaces == 0;
        }
    }
    char what[128], name[300];
    if (total.polygons == 0 && s->mNumAnimations == 0 && (total.points || total.lines)) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "the file holds only points and lines (%s); skelconv bakes triangle meshes",
                describe(total.points, total.lines, what, sizeof(what)));
        explained = 1;
    } else if (total.polygons == 0 && s->mNumAnimations == 0 && empty) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_EMPTY, c->path,
                "nothing to convert: the file's mesh%s no vertices and no faces",
                s->mNumMeshes == 1 ? " has" : "es have");
        explained = 1;
    }
    for (unsigned i = 0; !explained && s->mMeshes && i < s->mNumMeshes; ++i) {
        const struct aiMesh *m = s->mMeshes[i];
        if (m && m->mNumFaces == 0) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_FILE_UNSUPPORTED, c->path,
                    "mesh %s has %u vertices and no faces, which assimp refuses; the rest of "
                    "the file cannot be read",
                    s->mRootNode ? mesh_name(s, i, name, sizeof(name)) : "(unnamed)",
                    m->mNumVertices);
            explained = 1;
        }
    }
    aiReleaseImport(s);
    return explained;
}
