/*
 * test_player_mesh.c - the 2.0 mesh encodings leave the picture as it was:
 * the sample baked now (quantised streams, uploaded by the player as they
 * are) and baked/sample.pack (format 1.0, float streams) are rendered with
 * the same clip, time and camera, GPU- and CPU-skinned, and each pair must
 * differ by at most one grey level on average (Rec. 601 luma, the measure of
 * tools/shotdiff). The new pack must really hold quantised streams, and the
 * pictures must show the character, so the check cannot pass by accident.
 *
 * usage: test_player_mesh PLAYER SKELCONV WORKDIR SAMPLE_DIR MAPS_DIR BAKED_PACK
 *        (run under xvfb-run)
 */
#include "test_player_common.h"

static double mean_grey_diff(const tp_image *a, const tp_image *b)
{
    const size_t n = (size_t)a->w * a->h;
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
        const unsigned char *p = a->rgb + 3 * i, *q = b->rgb + 3 * i;
        const double d = (0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]) -
                         (0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2]);
        sum += d < 0.0 ? -d : d;
    }
    return n ? sum / (double)n : 0.0;
}

static void compare(const tp_context *ctx, const char *old_pack, const char *new_pack,
                    const char *what, const char *const *extra)
{
    char name[128];
    snprintf(name, sizeof(name), "old_%s.png", what);
    char *old_shot = tp_path(ctx->work, name);
    snprintf(name, sizeof(name), "new_%s.png", what);
    char *new_shot = tp_path(ctx->work, name);
    snprintf(name, sizeof(name), "floor_%s.png", what);
    char *floor_shot = tp_path(ctx->work, name);
    const char *no_model[] = {"--no-model", "--time", "0.6", NULL};

    TP_CHECK(tp_shot(ctx, old_pack, old_shot, extra, NULL) == 0, "%s: 1.0 pack renders", what);
    TP_CHECK(tp_shot(ctx, new_pack, new_shot, extra, NULL) == 0, "%s: 2.0 pack renders", what);
    TP_CHECK(tp_shot(ctx, new_pack, floor_shot, no_model, NULL) == 0, "%s: floor renders", what);
    tp_image a = tp_load(old_shot), b = tp_load(new_shot), f = tp_load(floor_shot);
    if (tp_same_size(&a, &b) && tp_same_size(&a, &f)) {
        const size_t n = (size_t)a.w * a.h;
        const size_t covered = tp_diff_mask(&a, &f, 24, NULL);
        const double mean = mean_grey_diff(&a, &b);
        TP_CHECK(covered > n / 50, "%s: the character covers %zu of %zu pixels", what, covered, n);
        TP_CHECK(mean <= 1.0, "%s: mean grey difference %.3f <= 1", what, mean);
        printf("  %s: mean grey difference %.3f over %zu pixels (character on %zu)\n", what, mean,
               n, covered);
    } else {
        TP_CHECK(0, "%s: the pictures load and have one size", what);
    }
    tp_free(&a);
    tp_free(&b);
    tp_free(&f);
    free(old_shot);
    free(new_shot);
    free(floor_shot);
}

int main(int argc, char **argv)
{
    if (argc != 7) {
        fprintf(stderr, "usage: test_player_mesh PLAYER SKELCONV WORKDIR SAMPLE_DIR MAPS_DIR "
                        "BAKED_PACK\n");
        return 1;
    }
    if (!spawn_exists(argv[2])) {
        printf("SKIP: skelconv not built (%s)\n", argv[2]);
        return 77;
    }
    tp_require_display();
    const tp_context ctx = {argv[1], argv[2], argv[3]};
    tp_mkdirs(ctx.work);
    char *model = tp_path(argv[4], "sample.x");
    char *walk = tp_path(argv[4], "sample_walk.bvh");
    char *map = tp_path(argv[5], "sample.json");
    char *pack = tp_path(ctx.work, "sample-2.pack");
    const char *bake[] = {ctx.skelconv, model, "--anim", walk, "--map",
                          map,          "-o",  pack,     "-q", NULL};
    spawn_result r = tp_run(bake);
    TP_CHECK(r.status == 0, "the sample bakes as in baked/README.md");
    spawn_result_free(&r);

    skr_pack *p = NULL;
    TP_CHECK(skr_pack_load_file(pack, NULL, &p) == SKR_OK, "the new pack loads");
    if (p) {
        TP_CHECK(p->version_major == 2 && p->mesh_count == 1 &&
                     p->meshes[0].streams[SKP_STREAM_POSITIONS].format == SKP_FORMAT_UNORM16X4 &&
                     p->meshes[0].streams[SKP_STREAM_NORMALS].format == SKP_FORMAT_OCT8 &&
                     p->meshes[0].streams[SKP_STREAM_INDICES].format == SKP_FORMAT_U16,
                 "the new pack's mesh is quantised");
        skr_pack_free(p);
    }
    const char *gpu[] = {"--clip", "walk", "--time", "0.6", NULL};
    const char *cpu[] = {"--clip", "walk", "--time", "0.6", "--cpu-skinning", NULL};
    const char *bind[] = {"--clip", "wave", "--time", "0", NULL};
    compare(&ctx, argv[6], pack, "walk_gpu", gpu);
    compare(&ctx, argv[6], pack, "walk_cpu", cpu);
    compare(&ctx, argv[6], pack, "wave_gpu", bind);
    free(model);
    free(walk);
    free(map);
    free(pack);
    printf("%s: %d failure(s)\n", argv[0], tp_failures);
    return tp_failures ? 1 : 0;
}
