/*
 * skc_model.c - ownership helpers for the converter's intermediate model.
 */
#include "skc_model.h"

#include <stdlib.h>
#include <string.h>

char *skc_strdup(const char *s)
{
    if (!s) {
        return NULL;
    }
    size_t n = strlen(s) + 1;
    char *copy = malloc(n);
    if (copy) {
        memcpy(copy, s, n);
    }
    return copy;
}

static void skc_mesh_free(skc_mesh *mesh)
{
    free(mesh->name);
    free(mesh->positions);
    free(mesh->normals);
    free(mesh->uvs);
    free(mesh->indices);
    free(mesh->influences);
    free(mesh->joints);
    free(mesh->weights);
}

void skc_anim_free(skc_anim *anim)
{
    if (!anim) {
        return;
    }
    free(anim->name);
    for (size_t i = 0; i < anim->channel_count; ++i) {
        free(anim->channels[i].translation);
        free(anim->channels[i].rotation);
        free(anim->channels[i].scale);
    }
    free(anim->channels);
    memset(anim, 0, sizeof(*anim));
}

static void skc_clip_free(skc_clip *clip)
{
    free(clip->name);
    for (size_t i = 0; i < clip->track_count; ++i) {
        free(clip->tracks[i].values);
    }
    free(clip->tracks);
    free(clip->stream);
}

void skc_model_free(skc_model *model)
{
    if (!model) {
        return;
    }
    for (size_t i = 0; i < model->joint_count; ++i) {
        free(model->joints[i].name);
    }
    free(model->joints);
    for (size_t i = 0; i < model->mesh_count; ++i) {
        skc_mesh_free(&model->meshes[i]);
    }
    free(model->meshes);
    for (size_t i = 0; i < model->material_count; ++i) {
        free(model->materials[i].name);
    }
    free(model->materials);
    for (size_t i = 0; i < model->texture_count; ++i) {
        free(model->textures[i].name);
        free(model->textures[i].resolved_path);
        free(model->textures[i].data);
    }
    free(model->textures);
    for (size_t i = 0; i < model->anim_count; ++i) {
        skc_anim_free(&model->anims[i]);
    }
    free(model->anims);
    for (size_t i = 0; i < model->clip_count; ++i) {
        skc_clip_free(&model->clips[i]);
    }
    free(model->clips);
    for (size_t i = 0; i < model->meta_count; ++i) {
        free(model->meta[i].key);
        free(model->meta[i].value);
    }
    free(model->meta);
    /* A freed model is an empty one, so a second free is harmless. */
    memset(model, 0, sizeof(*model));
}

int skc_model_add_meta(skc_model *model, const char *key, const char *value)
{
    char *k = skc_strdup(key ? key : "");
    char *v = skc_strdup(value ? value : "");
    skc_meta *grown = NULL;
    if (k && v) {
        grown = realloc(model->meta, (model->meta_count + 1) * sizeof(*grown));
    }
    if (!grown) {
        free(k);
        free(v);
        return -1;
    }
    model->meta = grown;
    model->meta[model->meta_count].key = k;
    model->meta[model->meta_count].value = v;
    model->meta_count++;
    return 0;
}

int32_t skc_model_find_joint(const skc_model *model, const char *name)
{
    if (!model || !name) {
        return -1;
    }
    for (size_t i = 0; i < model->joint_count; ++i) {
        if (model->joints[i].name && strcmp(model->joints[i].name, name) == 0) {
            return (int32_t)i;
        }
    }
    return -1;
}
