/*
 * skc_import_up.c - the source's up axis, as the file or its format says
 * (skc_up.h; META "up" and "up.source" in formats/pack.md).
 *
 *   - the file's own metadata: assimp puts FBX's GlobalSettings UpAxis
 *     (0 x, 1 y, 2 z) and UpAxisSign into the scene's metadata, and leaves
 *     the axes as the file has them; any format whose importer fills those
 *     keys is read the same way;
 *   - the format's convention, where it has one that survives import:
 *     DirectX .x, BVH and glTF are Y up; assimp turns Collada files Y up
 *     whatever their up_axis says (it rotates the root node).
 * Anything else records nothing here; the bake guesses (skc_up_guess).
 */
#include "skc_import_internal.h"

#include <assimp/metadata.h>

#include <string.h>
#include <strings.h>

static int metadata_int(const struct aiMetadata *md, const char *key, int *out)
{
    for (unsigned i = 0; md && i < md->mNumProperties; ++i) {
        if (strcmp(md->mKeys[i].data, key) == 0 && md->mValues[i].mType == AI_INT32 &&
            md->mValues[i].mData) {
            memcpy(out, md->mValues[i].mData, sizeof(int));
            return 0;
        }
    }
    return -1;
}

static int has_extension(const char *path, const char *ext)
{
    const char *dot = strrchr(path, '.');
    const char *slash = strrchr(path, '/');
    return dot && (!slash || dot > slash) && strcasecmp(dot + 1, ext) == 0;
}

void skc_imp_up(skc_imp_ctx *c)
{
    skc_model *m = c->model;
    int axis = -1, sign = 1;
    if (metadata_int(c->scene->mMetaData, "UpAxis", &axis) == 0 && axis >= 0 && axis <= 2) {
        if (metadata_int(c->scene->mMetaData, "UpAxisSign", &sign) != 0) {
            sign = 1;
        }
        m->up = (skc_axis)(1 + axis * 2 + (sign < 0));
        m->up_source = SKC_UP_SOURCE_FILE;
        return;
    }
    static const char *const y_up[] = {"x", "bvh", "gltf", "glb", "dae"};
    for (size_t i = 0; i < sizeof(y_up) / sizeof(y_up[0]); ++i) {
        if (has_extension(c->path, y_up[i])) {
            m->up = SKC_AXIS_POS_Y;
            m->up_source = SKC_UP_SOURCE_FORMAT;
            return;
        }
    }
}
