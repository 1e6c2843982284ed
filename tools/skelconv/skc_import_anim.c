/*
 * skc_import_anim.c - the importer's animations: channels bound to joints
 * by node name, key times in seconds, keys sorted, unique clip names
 * (tools/skelconv/README.md, "Animations").
 */
#include "skc_import_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skr_math.h"

/* skc_key3 and skc_key4 both start with the double time. */
static double key_time(const unsigned char *key)
{
    double t;
    memcpy(&t, key, sizeof(t));
    return t;
}

/* Keys whose times are not ascending are sorted stably (an insertion sort,
 * since qsort is not stable and files are nearly sorted); keys at an equal
 * time keep the first. keys holds n keys of key_size bytes (skc_key3 or
 * skc_key4). Returns the new count. */
static size_t keys_fix(skc_imp_ctx *c, void *keys, size_t n, size_t key_size, const char *anim,
                       const char *node, const char *kind)
{
    unsigned char *k = keys;
    unsigned char held[sizeof(skc_key4) > sizeof(skc_key3) ? sizeof(skc_key4) : sizeof(skc_key3)];
    int unsorted = 0;
    for (size_t i = 1; i < n; ++i) {
        if (key_time(k + i * key_size) < key_time(k + (i - 1) * key_size)) {
            unsorted = 1;
            memcpy(held, k + i * key_size, key_size);
            size_t j = i;
            while (j > 0 && key_time(k + (j - 1) * key_size) > key_time(held)) {
                memcpy(k + j * key_size, k + (j - 1) * key_size, key_size);
                --j;
            }
            memcpy(k + j * key_size, held, key_size);
        }
    }
    size_t out = n ? 1 : 0;
    for (size_t i = 1; i < n; ++i) {
        if (key_time(k + i * key_size) > key_time(k + (out - 1) * key_size)) {
            memmove(k + out++ * key_size, k + i * key_size, key_size);
        }
    }
    if (unsorted || out != n) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_KEYS_UNSORTED, c->path,
                "animation '%s', node '%s': %s keys %s%zu duplicate times dropped", anim, node,
                kind, unsorted ? "were out of order (sorted); " : "", n - out);
    }
    return out;
}

static int vec_keys(skc_imp_ctx *c, const struct aiVectorKey *src, unsigned n, double tps,
                    skc_key3 **out, size_t *count, const char *anim, const char *node,
                    const char *kind)
{
    *out = NULL;
    *count = 0;
    if (n == 0) {
        return 0;
    }
    skc_key3 *k = malloc((size_t)n * sizeof(*k));
    if (!k) {
        skc_imp_oom(c);
        return -1;
    }
    for (unsigned i = 0; i < n; ++i) {
        k[i].time = src[i].mTime / tps;
        k[i].value[0] = src[i].mValue.x;
        k[i].value[1] = src[i].mValue.y;
        k[i].value[2] = src[i].mValue.z;
        if (!isfinite(k[i].time) || !isfinite(k[i].value[0]) || !isfinite(k[i].value[1]) ||
            !isfinite(k[i].value[2])) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "animation '%s', node '%s': %s key %u has a NaN or infinite value", anim, node,
                    kind, i);
            free(k);
            return -1;
        }
    }
    *count = keys_fix(c, k, n, sizeof(*k), anim, node, kind);
    *out = k;
    return 0;
}

static int quat_keys(skc_imp_ctx *c, const struct aiQuatKey *src, unsigned n, double tps,
                     skc_key4 **out, size_t *count, const char *anim, const char *node)
{
    *out = NULL;
    *count = 0;
    if (n == 0) {
        return 0;
    }
    skc_key4 *k = malloc((size_t)n * sizeof(*k));
    size_t degenerate = 0;
    if (!k) {
        skc_imp_oom(c);
        return -1;
    }
    for (unsigned i = 0; i < n; ++i) {
        /* aiQuaternion is w x y z; ours is x y z w. */
        const float q[4] = {src[i].mValue.x, src[i].mValue.y, src[i].mValue.z, src[i].mValue.w};
        k[i].time = src[i].mTime / tps;
        if (!isfinite(k[i].time) || !isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2]) ||
            !isfinite(q[3])) {
            skc_log(c->log, SKC_LEVEL_ERROR, SKC_MSG_BAD_NUMBER, c->path,
                    "animation '%s', node '%s': rotation key %u has a NaN or infinite value", anim,
                    node, i);
            free(k);
            return -1;
        }
        if (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] < 1e-12f) {
            ++degenerate;
        }
        skr_quat_normalize(k[i].value, q);
    }
    if (degenerate) {
        /* skr_quat_normalize turns them into the identity; say so, since it
         * is a guess about what the exporter meant. */
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_BAD_NUMBER, c->path,
                "animation '%s', node '%s': %zu rotation key%s of zero length, taken as "
                "no rotation",
                anim, node, degenerate, degenerate == 1 ? " is" : "s are");
    }
    *count = keys_fix(c, k, n, sizeof(*k), anim, node, "rotation");
    *out = k;
    return 0;
}

static int anim_name_taken(const void *user, const char *name)
{
    const skc_model *model = user;
    for (size_t i = 0; i < model->anim_count; ++i) {
        if (strcmp(model->anims[i].name, name) == 0) {
            return 1;
        }
    }
    return 0;
}

int skc_imp_anim_convert(skc_imp_ctx *c, unsigned index)
{
    const struct aiAnimation *aa = c->scene->mAnimations[index];
    skc_model *model = c->model;
    skc_anim *a = &model->anims[model->anim_count];
    memset(a, 0, sizeof(*a));

    /* Unique names: an empty one becomes "anim<index>", a repeated one
     * "name.N" with the smallest free N. */
    char *orig = skc_imp_name(c, aa->mName.data, "animation");
    int renamed = 0;
    char *name =
        orig ? skc_imp_unique_name(orig, "anim", index, anim_name_taken, model, &renamed) : NULL;
    if (!name) {
        free(orig);
        skc_imp_oom(c);
        return -1;
    }
    if (renamed) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_CLIP, c->path,
                "animation %u is named '%s' like an earlier one; renamed '%s'", index, orig, name);
    }
    free(orig);
    a->name = name;
    model->anim_count++;

    double file_tps = aa->mTicksPerSecond;
    if (!isfinite(file_tps) || file_tps < 0.0) {
        file_tps = 0.0;
    }
    a->source_ticks_per_second = file_tps;
    int defaulted = 0;
    const double tps = skc_imp_ticks_per_second(file_tps, c->ticks_per_second, &defaulted);
    if (defaulted) {
        skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_NO_TICKS_PER_SECOND, c->path,
                "animation '%s' does not say how many ticks make a second; using %g "
                "(its %g ticks last %.3f s); pass --ticks-per-second N if it plays too "
                "fast or too slow",
                a->name, tps, aa->mDuration, aa->mDuration / tps);
    }
    a->ticks_per_second = tps;

    a->channels = calloc(aa->mNumChannels ? aa->mNumChannels : 1, sizeof(*a->channels));
    if (!a->channels) {
        skc_imp_oom(c);
        return -1;
    }
    double last = 0.0;
    for (unsigned ci = 0; ci < aa->mNumChannels; ++ci) {
        const struct aiNodeAnim *na = aa->mChannels[ci];
        int32_t n = skc_imp_node_find(c, na->mNodeName.data);
        if (n < 0) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_CHANNEL_WITHOUT_NODE, c->path,
                    "animation '%s': channel %u animates node '%s', which does not exist; "
                    "ignored",
                    a->name, ci, na->mNodeName.data);
            continue;
        }
        const uint32_t joint = (uint32_t)c->nodes[n].joint;
        int dup = 0;
        for (size_t k = 0; k < a->channel_count; ++k) {
            dup |= a->channels[k].joint == joint;
        }
        if (dup) {
            skc_log(c->log, SKC_LEVEL_WARNING, SKC_MSG_DUPLICATE_CHANNEL, c->path,
                    "animation '%s': node '%s' is animated by more than one channel; "
                    "channel %u ignored",
                    a->name, na->mNodeName.data, ci);
            continue;
        }
        skc_channel *ch = &a->channels[a->channel_count++];
        ch->joint = joint;
        const char *nn = c->nodes[n].name;
        if (vec_keys(c, na->mPositionKeys, na->mNumPositionKeys, tps, &ch->translation,
                     &ch->translation_count, a->name, nn, "translation") != 0 ||
            quat_keys(c, na->mRotationKeys, na->mNumRotationKeys, tps, &ch->rotation,
                      &ch->rotation_count, a->name, nn) != 0 ||
            vec_keys(c, na->mScalingKeys, na->mNumScalingKeys, tps, &ch->scale, &ch->scale_count,
                     a->name, nn, "scale") != 0) {
            return -1;
        }
        if (ch->translation_count && ch->translation[ch->translation_count - 1].time > last) {
            last = ch->translation[ch->translation_count - 1].time;
        }
        if (ch->rotation_count && ch->rotation[ch->rotation_count - 1].time > last) {
            last = ch->rotation[ch->rotation_count - 1].time;
        }
        if (ch->scale_count && ch->scale[ch->scale_count - 1].time > last) {
            last = ch->scale[ch->scale_count - 1].time;
        }
    }
    /* Channels in joint order, as the resampler writes tracks. */
    for (size_t i = 1; i < a->channel_count; ++i) {
        skc_channel t = a->channels[i];
        size_t j = i;
        while (j > 0 && a->channels[j - 1].joint > t.joint) {
            a->channels[j] = a->channels[j - 1];
            --j;
        }
        a->channels[j] = t;
    }
    a->duration = skc_imp_anim_duration(aa->mDuration, last, tps);
    return 0;
}
