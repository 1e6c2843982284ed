/*
 * embed.c - what an engine does with a pack each frame, on the CPU: load
 * it, sample two clips, blend them, turn the pose into a skinning palette
 * and skin the first mesh; and say what came out.
 *
 * Usage: embed PACK [SECONDS]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <skr.h>
#include <skr_pose.h>

static int fail(const char *what, skr_result r)
{
    fprintf(stderr, "embed: %s: %s\n", what, skr_result_str(r));
    return 1;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: embed PACK [SECONDS]\n");
        return 2;
    }
    const float t = argc > 2 ? strtof(argv[2], NULL) : 0.5f;
    skr_pack *pack = NULL;
    skr_result r = skr_pack_load_file(argv[1], NULL, &pack);
    if (r != SKR_OK) {
        return fail(argv[1], r);
    }
    printf("pack %s: format %u.%u, %u joints, %u mesh%s, %u clips\n", argv[1],
           (unsigned)pack->version_major, (unsigned)pack->version_minor, pack->joint_count,
           pack->mesh_count, pack->mesh_count == 1 ? "" : "es", pack->clip_count);
    if (pack->clip_count < 2 || pack->mesh_count < 1) {
        fprintf(stderr, "embed: the pack needs two clips and a mesh\n");
        skr_pack_free(pack);
        return 1;
    }

    const uint32_t n = pack->joint_count;
    skr_transform *a = malloc(n * sizeof(*a)), *b = malloc(n * sizeof(*b));
    skr_transform *rest = malloc(n * sizeof(*rest)), *pose = malloc(n * sizeof(*pose));
    float *model = malloc((size_t)n * 16 * sizeof(float));
    float *palette = malloc((size_t)n * 16 * sizeof(float));
    const skr_mesh *mesh = &pack->meshes[0];
    float *positions = malloc((size_t)mesh->vertex_count * 3 * sizeof(float));
    float *normals = malloc((size_t)mesh->vertex_count * 3 * sizeof(float));
    int rc = 1;
    if (!a || !b || !rest || !pose || !model || !palette || !positions || !normals) {
        fprintf(stderr, "embed: out of memory\n");
        goto done;
    }

    /* Two clips at time t, half and half. */
    const skr_clip *clips[2] = {&pack->clips[0], &pack->clips[1]};
    skr_transform *out[2] = {a, b};
    for (int i = 0; i < 2; ++i) {
        const skr_sample_job sample = {pack, clips[i], t, SKR_WRAP_DEFAULT, out[i], n};
        if ((r = skr_sample_job_run(&sample)) != SKR_OK) {
            fail("sample", r);
            goto done;
        }
        printf("sampled '%s' (%.2f s, %.0f Hz) at %.2f s\n", clips[i]->name,
               (double)clips[i]->duration, (double)clips[i]->sample_rate, (double)t);
    }
    if ((r = skr_pack_bind_pose(pack, rest, n)) != SKR_OK) {
        fail("bind pose", r);
        goto done;
    }
    const skr_blend_layer layers[2] = {{a, 0.5f, NULL}, {b, 0.5f, NULL}};
    const skr_blend_job blend = {layers, 2, rest, 0.0f, n, pose};
    const skr_model_job to_model = {pack, pose, n, model, n};
    const skr_palette_job to_palette = {pack, model, n, palette, n};
    if ((r = skr_blend_job_run(&blend)) != SKR_OK || (r = skr_model_job_run(&to_model)) != SKR_OK ||
        (r = skr_palette_job_run(&to_palette)) != SKR_OK) {
        fail("blend, model or palette", r);
        goto done;
    }
    /* Where the walk's root joint (its hips) is in the blended pose. */
    const uint32_t root = clips[1]->root_joint < n ? clips[1]->root_joint : 0;
    printf("blended them 50/50: joint '%s' at (%.3f, %.3f, %.3f)\n", pack->joints[root].name,
           (double)model[root * 16 + 12], (double)model[root * 16 + 13],
           (double)model[root * 16 + 14]);

    skr_skin_job skin;
    memset(&skin, 0, sizeof(skin));
    skin.vertex_count = mesh->vertex_count;
    skin.palette = palette;
    skin.palette_count = n;
    skin.joints = mesh->joints;
    skin.weights = mesh->weights;
    skin.in_positions = mesh->positions;
    skin.in_normals = mesh->normals;
    skin.out_positions = positions;
    skin.out_normals = normals;
    if ((r = skr_skin_job_run(&skin)) != SKR_OK) {
        fail("skin", r);
        goto done;
    }
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double moved = 0.0;
    for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
        for (int k = 0; k < 3; ++k) {
            const float p = positions[v * 3 + k];
            lo[k] = p < lo[k] ? p : lo[k];
            hi[k] = p > hi[k] ? p : hi[k];
            const double d = p - mesh->positions[v * 3 + k];
            moved += d * d;
        }
    }
    printf("skinned mesh '%s' on the CPU: %u vertices, bounds (%.3f %.3f %.3f) to "
           "(%.3f %.3f %.3f), %.3f rms from the bind pose\n",
           mesh->name, mesh->vertex_count, (double)lo[0], (double)lo[1], (double)lo[2],
           (double)hi[0], (double)hi[1], (double)hi[2],
           sqrt(moved / (mesh->vertex_count ? mesh->vertex_count : 1)));
    rc = 0;

done:
    free(a);
    free(b);
    free(rest);
    free(pose);
    free(model);
    free(palette);
    free(positions);
    free(normals);
    skr_pack_free(pack);
    return rc;
}
