/*
 * test_player_seed.c - the player on the course's seed characters: each
 * bakes, renders without errors or warnings, covers a plausible share of
 * the image, shows its texture colours (ArmyPilot, dwarf) or stays grey
 * (mannequin), and casts a shadow. SKIPs when SKELCONV_SEED_DIR is absent.
 *
 * usage: test_player_seed PLAYER SKELCONV WORKDIR   (run under xvfb-run)
 */
#include "test_player_common.h"

typedef struct seed_case {
    const char *source; /* under SKELCONV_SEED_DIR */
    const char *name;
    uint32_t textures; /* expected to decode */
    int grey;          /* untextured: the character should stay grey */
} seed_case;

static void check_seed(const tp_context *ctx, const char *seed_dir, const seed_case *c)
{
    printf("-- %s\n", c->source);
    char *source = tp_path(seed_dir, c->source);
    char pack_name[256], name[256];
    snprintf(pack_name, sizeof(pack_name), "%s.pack", c->name);
    char *pack_path = tp_path(ctx->work, pack_name);
    const int baked = tp_bake(ctx, source, pack_path);
    TP_CHECK(baked == 0, "%s bakes with skelconv", c->source);
    if (baked != 0) {
        free(source);
        free(pack_path);
        return;
    }
    skr_pack *pack = NULL;
    TP_CHECK(skr_pack_load_file(pack_path, NULL, &pack) == SKR_OK, "%s loads", pack_name);
    if (!pack) {
        free(source);
        free(pack_path);
        return;
    }

    snprintf(name, sizeof(name), "%s.png", c->name);
    char *shot = tp_path(ctx->work, name);
    snprintf(name, sizeof(name), "%s_empty.png", c->name);
    char *empty = tp_path(ctx->work, name);
    snprintf(name, sizeof(name), "%s_noshadow.png", c->name);
    char *noshadow = tp_path(ctx->work, name);

    spawn_result r;
    const int status = tp_shot(ctx, pack_path, shot, NULL, &r);
    char expect[64];
    snprintf(expect, sizeof(expect), "%u/%u textures decoded", c->textures, c->textures);
    TP_CHECK(status == 0 && r.err[0] == '\0', "%s renders with nothing on stderr", c->name);
    TP_CHECK(strstr(r.out, expect) != NULL, "%s: player reports '%s'", c->name, expect);
    spawn_result_free(&r);
    const char *no_model[] = {"--no-model", NULL};
    const char *no_shadow[] = {"--no-shadow", NULL};
    TP_CHECK(tp_shot(ctx, pack_path, empty, no_model, NULL) == 0, "%s: floor-only render", c->name);
    TP_CHECK(tp_shot(ctx, pack_path, noshadow, no_shadow, NULL) == 0, "%s: render without shadow",
             c->name);

    tp_image im = tp_load(shot), em = tp_load(empty), ns = tp_load(noshadow);
    if (tp_same_size(&im, &em) && tp_same_size(&im, &ns)) {
        const size_t n = (size_t)im.w * im.h;
        unsigned char *mask = malloc(n), *core = malloc(n);
        const size_t covered = tp_diff_mask(&ns, &em, 24, mask);
        const double share = (double)covered / (double)n;
        TP_CHECK(share > 0.02 && share < 0.6, "%s covers %.1f%% of the image (2..60%%)", c->name,
                 100.0 * share);
        tp_erode(mask, core, im.w, im.h);
        if (c->textures > 0) {
            tp_palette pal;
            memset(&pal, 0, sizeof(pal));
            tp_palette_add_textures(&pal, pack);
            size_t judged = 0, distinct = 0;
            const double in = tp_palette_share(&pal, &ns, core, &judged, &distinct);
            TP_CHECK(judged > 500 && in > 0.85 && distinct >= 8,
                     "%s: %.1f%% of %zu character pixels have texture colours, "
                     "%zu distinct (want > 85%%, >= 8)",
                     c->name, 100.0 * in, judged, distinct);
            size_t main_count = 0, shown = 0;
            tp_main_colours(pack, &ns, core, &main_count, &shown);
            TP_CHECK(main_count >= 1 && shown * 2 >= main_count,
                     "%s: %zu of the textures' %zu main colours show on the character", c->name,
                     shown, main_count);
        }
        if (c->grey) {
            size_t grey = 0, judged = 0;
            for (size_t i = 0; i < n; ++i) {
                if (!core[i])
                    continue;
                const unsigned char *p = ns.rgb + 3 * i;
                const int lo =
                    p[0] < p[1] ? (p[0] < p[2] ? p[0] : p[2]) : (p[1] < p[2] ? p[1] : p[2]);
                const int hi =
                    p[0] > p[1] ? (p[0] > p[2] ? p[0] : p[2]) : (p[1] > p[2] ? p[1] : p[2]);
                ++judged;
                grey += hi - lo <= 12;
            }
            TP_CHECK(judged > 500 && grey > 0.95 * judged, "%s: %zu of %zu character pixels grey",
                     c->name, grey, judged);
        }
        size_t darker = 0, lighter = 0;
        for (size_t i = 0; i < n; ++i) {
            if (mask[i] || tp_pixel_diff(&im, &ns, i) <= 8)
                continue;
            const int s_on = im.rgb[3 * i] + im.rgb[3 * i + 1] + im.rgb[3 * i + 2];
            const int s_off = ns.rgb[3 * i] + ns.rgb[3 * i + 1] + ns.rgb[3 * i + 2];
            if (s_on < s_off)
                ++darker;
            else
                ++lighter;
        }
        TP_CHECK(darker > n / 500 && lighter == 0,
                 "%s: shadow darkens %zu floor pixels, lightens %zu", c->name, darker, lighter);
        free(mask);
        free(core);
    } else {
        TP_CHECK(0, "%s: the three images load with the same size", c->name);
    }
    if (pack->clip_count > 1) {
        /* Smoke mode crossfades to the next clip every 30 frames. */
        const char *smoke[] = {ctx->player, pack_path, "--frames", "100", NULL};
        spawn_result sr = tp_run(smoke);
        TP_CHECK(sr.status == 0 && sr.err[0] == '\0' && strstr(sr.out, "100 frames drawn"),
                 "%s: smoke mode plays 100 frames through %u clips with crossfades", c->name,
                 pack->clip_count < 4 ? pack->clip_count : 4);
        spawn_result_free(&sr);
    }
    tp_free(&im);
    tp_free(&em);
    tp_free(&ns);
    skr_pack_free(pack);
    free(shot);
    free(empty);
    free(noshadow);
    free(source);
    free(pack_path);
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: test_player_seed PLAYER SKELCONV WORKDIR\n");
        return 1;
    }
    const char *seed = getenv("SKELCONV_SEED_DIR");
    char probe[4096];
    snprintf(probe, sizeof(probe), "%s/dwarf/dwarf.x", seed ? seed : "");
    if (!seed || !spawn_exists(probe)) {
        printf("SKIP: seed characters not found (SKELCONV_SEED_DIR=%s)\n", seed ? seed : "");
        return 77;
    }
    if (!spawn_exists(argv[2])) {
        printf("SKIP: skelconv not built (%s)\n", argv[2]);
        return 77;
    }
    tp_require_display();
    const tp_context ctx = {argv[1], argv[2], argv[3]};
    tp_mkdirs(ctx.work);
    static const seed_case cases[] = {
        {"armypilot/ArmyPilot.x", "ArmyPilot", 3, 0},
        {"dwarf/dwarf.x", "dwarf", 2, 0},
        {"mannequin/mannequin.fbx", "mannequin", 0, 1},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); ++i)
        check_seed(&ctx, seed, &cases[i]);
    printf("%s: %d failure(s)\n", argv[0], tp_failures);
    return tp_failures ? 1 : 0;
}
