/*
 * test_player_dq.c - dual-quaternion skinning in the player's pictures.
 *
 * A tube the test builds (test_pack_builder's tpb_make_tube) twists its top
 * half by 150 degrees about its axis, the weights blending over the middle:
 *   - linear-blend skinning pinches the middle (the candy wrapper): the
 *     silhouette's width there drops well below the base's, on the GPU and
 *     the CPU alike;
 *   - dual-quaternion skinning (--skinning dq) keeps the width;
 *   - GPU and CPU dual-quaternion pictures agree, for the tube and for the
 *     project's sample character (baked/sample.pack);
 *   - key Q switches to dual quaternions (the same picture as --skinning
 *     dq) and the HUD says which skinning is on.
 *
 * usage: test_player_dq PLAYER WORKDIR   (under xvfb-run; SKIPs without a display)
 */
#include "test_pack_builder.h"
#include "test_player_text.h"

static const tp_context *ctx;

static int shot(const char *pack, const char *out, const char *const *extra, spawn_result *r)
{
    return tp_shot(ctx, pack, out, extra, r);
}

/* Width of the tube's silhouette at its middle and at its base. */
static void tube_widths(const tp_image *im, const tp_image *floor, double *mid, double *base)
{
    int *w = calloc((size_t)im->h, sizeof(int)), top = -1, bottom = -1;
    tp_row_widths(im, floor, w, &top, &bottom);
    *mid = top < 0 ? 0.0 : tp_mean_width(w, top, bottom, 0.48, 0.52);
    *base = top < 0 ? 0.0 : tp_mean_width(w, top, bottom, 0.8, 0.9);
    free(w);
}

static void check_tube(const char *work)
{
    tpb_pack p;
    const tpb_tube_options opt = {.axis = 1, .twist_degrees = 150.0f};
    tpb_make_tube(&p, &opt);
    size_t size = 0;
    uint8_t *bytes = tpb_assemble(&p, &size);
    char *pack = tp_path(work, "tube.pack");
    TP_CHECK(spawn_write_file(pack, bytes, size) == 0, "tube pack written (%zu bytes)", size);
    free(bytes);
    tpb_pack_free(&p);

    static const char *const names[5] = {"floor", "linear-gpu", "linear-cpu", "dq-gpu", "dq-cpu"};
    const char *args[5][12] = {
        {"--no-model", NULL},
        {"--skinning", "linear", NULL},
        {"--skinning", "linear", "--cpu-skinning", NULL},
        {"--skinning", "dq", NULL},
        {"--skinning", "dq", "--cpu-skinning", NULL},
    };
    tp_image im[5];
    for (int i = 0; i < 5; ++i) {
        const char *extra[16];
        int n = 0;
        extra[n++] = "--camera";
        extra[n++] = "0,5,1";
        extra[n++] = "--no-shadow";
        extra[n++] = "--size";
        extra[n++] = "320x400";
        for (int k = 0; args[i][k]; ++k)
            extra[n++] = args[i][k];
        extra[n] = NULL;
        char name[64];
        snprintf(name, sizeof(name), "tube-%s.png", names[i]);
        char *out = tp_path(work, name);
        const int s = shot(pack, out, extra, NULL);
        im[i] = tp_load(out);
        TP_CHECK(s == 0 && im[i].rgb && im[i].w == 320 && im[i].h == 400, "tube, %s: %s", names[i],
                 out);
        free(out);
    }
    if (im[0].rgb && im[1].rgb && im[2].rgb && im[3].rgb && im[4].rgb) {
        double mid[5], base[5];
        for (int i = 1; i < 5; ++i) {
            tube_widths(&im[i], &im[0], &mid[i], &base[i]);
            printf("  %-10s middle %.1f px, base %.1f px (%.0f%%)\n", names[i], mid[i], base[i],
                   base[i] > 0 ? 100.0 * mid[i] / base[i] : 0.0);
        }
        /* cos(75 degrees) = 0.26 of the radius at the middle ring */
        for (int i = 1; i <= 2; ++i)
            TP_CHECK(base[i] > 20 && mid[i] < 0.45 * base[i],
                     "%s skinning pinches the twisted tube: middle %.1f px of %.1f px (candy "
                     "wrapper)",
                     names[i], mid[i], base[i]);
        for (int i = 3; i <= 4; ++i)
            TP_CHECK(base[i] > 20 && mid[i] > 0.9 * base[i] && mid[i] < 1.1 * base[i],
                     "%s skinning keeps the twisted tube's width: middle %.1f px of %.1f px",
                     names[i], mid[i], base[i]);
        size_t big = 0;
        double mean = 0.0;
        tp_compare(&im[3], &im[4], &big, &mean);
        const size_t n = (size_t)im[3].w * im[3].h;
        TP_CHECK(big <= n / 2000 && mean < 0.5,
                 "tube: GPU and CPU dual quaternions agree: %zu pixels off by > 40, mean %.3f", big,
                 mean);
        tp_compare(&im[1], &im[3], &big, &mean);
        TP_CHECK(big > n / 100, "tube: linear and dual-quaternion pictures differ (%zu pixels)",
                 big);
    }
    for (int i = 0; i < 5; ++i)
        tp_free(&im[i]);
    free(pack);
}

static void check_sample(const char *work, const char *pack)
{
    char *gpu = tp_path(work, "sample-dq-gpu.png"), *cpu = tp_path(work, "sample-dq-cpu.png");
    char *lin = tp_path(work, "sample-linear.png"), *key = tp_path(work, "sample-key-q.png");
    const char *a_gpu[] = {"--clip", "walk",  "--time",       "0.6", "--skinning",
                           "dq",     "--hud", "--print-text", NULL};
    const char *a_cpu[] = {"--clip", "walk",           "--time", "0.6",          "--skinning",
                           "dq",     "--cpu-skinning", "--hud",  "--print-text", NULL};
    const char *a_lin[] = {"--clip", "walk", "--time", "0.6", "--hud", "--print-text", NULL};
    const char *a_key[] = {"--clip", "walk",  "--time",       "0.6", "--keys",
                           "Q",      "--hud", "--print-text", NULL};
    spawn_result rg, rc, rl, rk;
    int ok = shot(pack, gpu, a_gpu, &rg) == 0;
    ok &= shot(pack, cpu, a_cpu, &rc) == 0;
    ok &= shot(pack, lin, a_lin, &rl) == 0;
    ok &= shot(pack, key, a_key, &rk) == 0;
    TP_CHECK(ok, "sample: dual-quaternion GPU and CPU, linear, and key Q screenshots");
    tp_image g = tp_load(gpu), c = tp_load(cpu), l = tp_load(lin), k = tp_load(key);
    if (ok && tp_same_size(&g, &c) && tp_same_size(&g, &l) && tp_same_size(&g, &k)) {
        /* the HUD lines differ ("GPU" / "CPU"); compare below the HUD */
        tt_items items;
        tt_parse(rg.out, &items);
        const tt_item *last = items.count ? &items.items[items.count - 1] : NULL;
        const int skip = last ? (int)(last->y + 20.0f * last->scale) : 0;
        tp_image gb = {g.w, g.h - skip, g.rgb + (size_t)skip * g.w * 3};
        tp_image cb = {c.w, c.h - skip, c.rgb + (size_t)skip * c.w * 3};
        size_t big = 0;
        double mean = 0.0;
        tp_compare(&gb, &cb, &big, &mean);
        const size_t n = (size_t)gb.w * gb.h;
        TP_CHECK(big <= n / 2000 && mean < 0.5,
                 "sample: GPU and CPU dual quaternions agree below the HUD: %zu pixels off by > "
                 "40, mean %.3f",
                 big, mean);
        tp_compare(&g, &k, &big, &mean);
        TP_CHECK(big == 0 && mean < 0.05,
                 "sample: key Q gives the --skinning dq picture (%zu pixels off, mean %.3f)", big,
                 mean);
        const struct {
            const spawn_result *r;
            const tp_image *im;
            const char *want;
        } huds[4] = {{&rg, &g, "skinning: GPU, dual quaternion"},
                     {&rc, &c, "skinning: CPU, dual quaternion"},
                     {&rl, &l, "skinning: GPU, linear"},
                     {&rk, &k, "skinning: GPU, dual quaternion"}};
        for (int i = 0; i < 4; ++i) {
            tt_items it;
            tt_parse(huds[i].r->out, &it);
            const tt_item *line = tt_find(&it, "skinning:");
            TP_CHECK(line && strcmp(line->text, huds[i].want) == 0 && tt_present(huds[i].im, line),
                     "the HUD shows '%s' (it says '%s')", huds[i].want, line ? line->text : "");
        }
    }
    tp_free(&g);
    tp_free(&c);
    tp_free(&l);
    tp_free(&k);
    spawn_result_free(&rg);
    spawn_result_free(&rc);
    spawn_result_free(&rl);
    spawn_result_free(&rk);
    free(gpu);
    free(cpu);
    free(lin);
    free(key);
}

int main(int argc, char **argv)
{
    const tp_context c = tp_start(argc, argv, "test_player_dq");
    ctx = &c;
    check_tube(c.work);
    check_sample(c.work, tp_baked_sample());
    return tp_finish(argv[0]);
}
