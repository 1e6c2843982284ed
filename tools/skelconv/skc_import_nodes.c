/*
 * skc_import_nodes.c - the importer's node table: assimp's node tree
 * flattened in pre-order (parents before children) with global bind
 * transforms and unique names, and the choice of which nodes become joints
 * (tools/skelconv/README.md, "Skeleton: the node tree, not only the bones").
 */
#include "skc_import_internal.h"

#include <stdlib.h>
#include <string.h>

#include "skc_utf8.h"
#include "skelpack.h"
#include "skr_math.h"

/* ---- node table --------------------------------------------------------- */

int skc_imp_nodes_add(skc_imp_ctx *c, const struct aiNode *n, int32_t parent)
{
    if (c->node_count == c->node_cap) {
        size_t cap = c->node_cap ? c->node_cap * 2 : 64;
        skc_imp_node *grown = realloc(c->nodes, cap * sizeof(*grown));
        if (!grown) {
            skc_imp_oom(c);
            return -1;
        }
        c->nodes = grown;
        c->node_cap = cap;
    }
    int32_t self = (int32_t)c->node_count++;
    skc_imp_node *node = &c->nodes[self];
    memset(node, 0, sizeof(*node));
    node->ai = n;
    node->parent = parent;
    node->joint = -1;
    float local[16];
    skc_imp_mat_from_ai(local, &n->mTransformation);
    if (!skc_imp_mat_finite(local)) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                "node '%s': transformation has a NaN or infinite value", n->mName.data);
        return -1;
    }
    if (parent >= 0) {
        skr_mat4_mul(node->global, c->nodes[parent].global, local);
    } else {
        memcpy(node->global, local, sizeof(local));
    }
    for (unsigned i = 0; i < n->mNumChildren; ++i) {
        if (skc_imp_nodes_add(c, n->mChildren[i], self) != 0) {
            return -1;
        }
    }
    return 0;
}

typedef struct node_names {
    const skc_imp_ctx *c;
    size_t upto; /* nodes before this one are named */
} node_names;

static int node_name_taken(const void *user, const char *name)
{
    const node_names *nn = user;
    for (size_t i = 0; i < nn->upto; ++i) {
        if (strcmp(nn->c->nodes[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

/* The first node in pre-order named name renames nothing; each later one
 * becomes "name.N" with the smallest N >= 1 that is free. Pre-order is also
 * the order of aiNode::FindNode, which is how assimp itself (and the players
 * built on it) bind bones and channels to nodes by name, so a bone or a
 * channel naming a duplicate binds to the first one here too. */
int skc_imp_nodes_name(skc_imp_ctx *c)
{
    for (size_t i = 0; i < c->node_count; ++i) {
        /* Converted silently here; skc_imp_skeleton_build warns for the
         * nodes that become joints. */
        skc_name_fix how = SKC_NAME_UTF8;
        char *orig = skc_name_utf8(c->nodes[i].ai->mName.data, &how);
        c->nodes[i].name_fixed = how != SKC_NAME_UTF8;
        const node_names nn = {c, i};
        int renamed = 0;
        char *name =
            orig ? skc_imp_unique_name(orig, "node", (unsigned)i, node_name_taken, &nn, &renamed)
                 : NULL;
        if (!name) {
            free(orig);
            skc_imp_oom(c);
            return -1;
        }
        if (renamed) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_NODE, c->path,
                    "node '%s' appears more than once; this one is renamed '%s' "
                    "(bones and channels naming '%s' bind to the first one)",
                    orig, name, orig);
        }
        free(orig);
        c->nodes[i].name = name;
    }
    return 0;
}

int32_t skc_imp_node_find(const skc_imp_ctx *c, const char *ai_name)
{
    for (size_t i = 0; i < c->node_count; ++i) {
        if (strcmp(c->nodes[i].ai->mName.data, ai_name) == 0) {
            return (int32_t)i;
        }
    }
    return -1;
}

void skc_imp_nodes_free(skc_imp_ctx *c)
{
    for (size_t i = 0; i < c->node_count; ++i) {
        free(c->nodes[i].name);
    }
    free(c->nodes);
    c->nodes = NULL;
    c->node_count = c->node_cap = 0;
}

/* ---- skeleton --------------------------------------------------------------- */

static void mark_with_ancestors(skc_imp_ctx *c, int32_t i)
{
    for (; i >= 0 && !c->nodes[i].keep; i = c->nodes[i].parent) {
        c->nodes[i].keep = 1;
    }
}

int skc_imp_skeleton_build(skc_imp_ctx *c)
{
    const struct aiScene *s = c->scene;
    for (size_t i = 0; i < c->node_count; ++i) {
        const struct aiNode *n = c->nodes[i].ai;
        for (unsigned k = 0; k < n->mNumMeshes; ++k) {
            unsigned mi = n->mMeshes[k];
            if (mi >= s->mNumMeshes || c->skip_mesh[mi]) {
                continue;
            }
            mark_with_ancestors(c, (int32_t)i);
            const struct aiMesh *m = s->mMeshes[mi];
            for (unsigned b = 0; b < m->mNumBones; ++b) {
                int32_t bn = skc_imp_node_find(c, m->mBones[b]->mName.data);
                if (bn >= 0) {
                    mark_with_ancestors(c, bn);
                }
            }
        }
    }
    for (unsigned a = 0; a < s->mNumAnimations; ++a) {
        const struct aiAnimation *anim = s->mAnimations[a];
        for (unsigned ch = 0; ch < anim->mNumChannels; ++ch) {
            int32_t n = skc_imp_node_find(c, anim->mChannels[ch]->mNodeName.data);
            if (n >= 0) {
                mark_with_ancestors(c, n);
            }
        }
    }

    size_t count = 0;
    for (size_t i = 0; i < c->node_count; ++i) {
        count += c->nodes[i].keep != 0;
    }
    if (count > SKP_MAX_JOINTS) {
        skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_TOO_MANY_JOINTS, c->path,
                "the skeleton has %zu joints; a pack holds at most %u", count, SKP_MAX_JOINTS);
        return -1;
    }
    skc_model *model = c->model;
    if (count == 0) {
        return 0;
    }
    model->joints = calloc(count, sizeof(*model->joints));
    if (!model->joints) {
        skc_imp_oom(c);
        return -1;
    }
    for (size_t i = 0; i < c->node_count; ++i) {
        skc_imp_node *n = &c->nodes[i];
        if (!n->keep) {
            continue;
        }
        if (n->name_fixed) {
            char *again = skc_imp_name(c, n->ai->mName.data, "node");
            free(again);
        }
        n->joint = (int32_t)model->joint_count;
        skc_joint *j = &model->joints[model->joint_count++];
        j->name = skc_strdup(n->name);
        if (!j->name) {
            skc_imp_oom(c);
            return -1;
        }
        /* Every ancestor of a kept node is kept, so the parent is a joint. */
        j->parent = n->parent >= 0 ? c->nodes[n->parent].joint : -1;
        float local[16];
        skc_imp_mat_from_ai(local, &n->ai->mTransformation);
        skr_mat4_to_trs(local, j->translation, j->rotation, j->scale);
        if (!skr_mat4_invert(j->inverse_bind, n->global)) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BAD_NUMBER, c->path,
                    "node '%s': bind transform is singular; its inverse bind is identity", n->name);
        }
        j->has_inverse_bind = 0;
    }
    return 0;
}
