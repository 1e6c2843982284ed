/*
 * test_player_gif.c - --gif on baked/sample.pack, read back with giflib:
 *   - one loop of the clip by default: round(duration * fps) frames at 15
 *     frames per second, their delays adding up to the clip's duration;
 *     --seconds and --fps change both; --size the picture's size;
 *   - it loops forever (NETSCAPE2.0, count 0), one global palette;
 *   - each frame, composed as a viewer does (unchanged pixels are
 *     transparent), is the player's screenshot at that frame's time, to
 *     the palette's rounding, and the frames move;
 *   - the HUD only with --hud;
 *   - a GIF that cannot be written leaves no file.
 *
 * usage: test_player_gif PLAYER WORKDIR   (under xvfb-run; SKIPs without a display)
 */
#include <gif_lib.h>

#include "test_player_text.h"

static const tp_context *ctx;
static const char *pack;

typedef struct gif_read {
    int ok, width, height, frames, loops, delay_cs, global_colors;
    int delays_equal_min, delays_max;
    unsigned char **pictures; /* frames composed, RGB */
} gif_read;

static void gif_read_free(gif_read *g)
{
    for (int f = 0; g->pictures && f < g->frames; ++f)
        free(g->pictures[f]);
    free(g->pictures);
    memset(g, 0, sizeof(*g));
}

static gif_read gif_load(const char *path)
{
    gif_read g;
    memset(&g, 0, sizeof(g));
    int err = 0;
    GifFileType *gif = DGifOpenFileName(path, &err);
    if (!gif)
        return g;
    if (DGifSlurp(gif) != GIF_OK) {
        DGifCloseFile(gif, &err);
        return g;
    }
    g.width = gif->SWidth;
    g.height = gif->SHeight;
    g.frames = gif->ImageCount;
    g.global_colors = gif->SColorMap ? gif->SColorMap->ColorCount : 0;
    /* the loop extension comes before the first image, so giflib files it
     * with that image's extension blocks */
    g.loops = -1;
    const ExtensionBlock *blocks = gif->ExtensionBlocks;
    int block_count = gif->ExtensionBlockCount;
    if (gif->ImageCount > 0 && gif->SavedImages[0].ExtensionBlockCount > 0) {
        blocks = gif->SavedImages[0].ExtensionBlocks;
        block_count = gif->SavedImages[0].ExtensionBlockCount;
    }
    for (int i = 0; i + 1 < block_count; ++i) {
        const ExtensionBlock *e = &blocks[i], *d = &blocks[i + 1];
        if (e->Function == APPLICATION_EXT_FUNC_CODE && e->ByteCount == 11 &&
            memcmp(e->Bytes, "NETSCAPE2.0", 11) == 0 && d->ByteCount == 3 && d->Bytes[0] == 1)
            g.loops = d->Bytes[1] | d->Bytes[2] << 8;
    }
    g.pictures = calloc((size_t)g.frames, sizeof(unsigned char *));
    unsigned char *canvas = calloc((size_t)g.width * g.height, 3);
    g.delays_equal_min = 1 << 30;
    int ok = g.pictures && canvas && g.frames > 0;
    for (int f = 0; ok && f < g.frames; ++f) {
        const SavedImage *si = &gif->SavedImages[f];
        GraphicsControlBlock gcb;
        if (DGifSavedExtensionToGCB(gif, f, &gcb) != GIF_OK) {
            ok = 0;
            break;
        }
        g.delay_cs += gcb.DelayTime;
        g.delays_equal_min =
            gcb.DelayTime < g.delays_equal_min ? gcb.DelayTime : g.delays_equal_min;
        g.delays_max = gcb.DelayTime > g.delays_max ? gcb.DelayTime : g.delays_max;
        const ColorMapObject *cm = si->ImageDesc.ColorMap ? si->ImageDesc.ColorMap : gif->SColorMap;
        const GifImageDesc *d = &si->ImageDesc;
        if (!cm || d->Left + d->Width > g.width || d->Top + d->Height > g.height) {
            ok = 0;
            break;
        }
        for (int y = 0; y < d->Height; ++y)
            for (int x = 0; x < d->Width; ++x) {
                const int c = si->RasterBits[(size_t)y * d->Width + x];
                if (c == gcb.TransparentColor || c >= cm->ColorCount)
                    continue;
                unsigned char *p = canvas + 3 * ((size_t)(d->Top + y) * g.width + d->Left + x);
                p[0] = cm->Colors[c].Red;
                p[1] = cm->Colors[c].Green;
                p[2] = cm->Colors[c].Blue;
            }
        g.pictures[f] = malloc((size_t)g.width * g.height * 3);
        if (!g.pictures[f]) {
            ok = 0;
            break;
        }
        memcpy(g.pictures[f], canvas, (size_t)g.width * g.height * 3);
    }
    free(canvas);
    DGifCloseFile(gif, &err);
    g.ok = ok;
    if (!ok)
        gif_read_free(&g);
    return g;
}

static spawn_result run_gif(const char *out, const char *const *extra)
{
    const char *args[32] = {ctx->player, pack, "--gif", out};
    int n = 4;
    for (int i = 0; extra && extra[i] && n < 30; ++i)
        args[n++] = extra[i];
    args[n] = NULL;
    return tp_run(args);
}

static void check_loop(const skr_pack *pk)
{
    const int walk = skr_pack_find_clip(pk, "walk");
    const double duration = pk->clips[walk].duration;
    char *out = tp_path(ctx->work, "walk.gif");
    const char *a[] = {"--clip", "walk", NULL};
    spawn_result r = run_gif(out, a);
    gif_read g = gif_load(out);
    const int want = (int)lround(duration * 15.0);
    TP_CHECK(r.status == 0 && g.ok, "--gif writes a GIF that giflib reads");
    TP_CHECK(g.frames == want && g.width == 320 && g.height == 240,
             "one loop of walk (%.2f s) at 15 frames per second: %d frames of %dx%d (want %d of "
             "320x240)",
             duration, g.frames, g.width, g.height, want);
    TP_CHECK(g.delay_cs == (int)lround(duration * 100.0) && g.delays_equal_min >= 6 &&
                 g.delays_max <= 7,
             "its delays add up to %d hundredths (want %ld), each 6 or 7", g.delay_cs,
             lround(duration * 100.0));
    TP_CHECK(g.loops == 0 && g.global_colors == 256,
             "it loops forever (%d), one global palette "
             "of %d entries",
             g.loops, g.global_colors);
    long size = 0;
    FILE *f = fopen(out, "rb");
    if (f) {
        fseek(f, 0, SEEK_END);
        size = ftell(f);
        fclose(f);
    }
    printf("  %s: %ld bytes\n", out, size);
    TP_CHECK(spawn_count_entries(ctx->work, ".tmp-") == 0, "no temporary file is left");

    /* frames are the screenshots at their times */
    if (g.ok && g.frames == want) {
        const int picks[3] = {0, want / 3, want - 1};
        double worst = 0.0;
        for (int k = 0; k < 3; ++k) {
            char t[32], name[64];
            snprintf(t, sizeof(t), "%.6f", duration * picks[k] / want);
            snprintf(name, sizeof(name), "gif-ref-%d.png", k);
            char *ref = tp_path(ctx->work, name);
            const char *ra[] = {"--clip", "walk", "--time", t, "--size", "320x240", NULL};
            tp_shot(ctx, pack, ref, ra, NULL);
            tp_image im = tp_load(ref);
            const tp_image fr = {g.width, g.height, g.pictures[picks[k]]};
            size_t big = 0;
            double mean = 0.0;
            if (tp_same_size(&im, &fr))
                tp_compare(&im, &fr, &big, &mean);
            else
                mean = 1e9;
            worst = fmax(worst, mean);
            TP_CHECK(mean < 4.0 && big < (size_t)g.width * g.height / 100,
                     "frame %d is the screenshot at %s s to the palette's rounding (mean "
                     "difference %.2f, %zu pixels off by > 40)",
                     picks[k], t, mean, big);
            tp_free(&im);
            free(ref);
        }
        const tp_image f0 = {g.width, g.height, g.pictures[0]};
        const tp_image f1 = {g.width, g.height, g.pictures[want / 2]};
        const size_t moved = tp_diff_mask(&f0, &f1, 40, NULL);
        TP_CHECK(moved > (size_t)g.width * g.height / 50, "the frames move (%zu pixels differ)",
                 moved);
    }
    gif_read_free(&g);
    spawn_result_free(&r);
    free(out);
}

static void check_options(void)
{
    char *out = tp_path(ctx->work, "seconds.gif");
    const char *a[] = {"--clip", "wave",   "--seconds", "1", "--fps",
                       "10",     "--size", "160x120",   NULL};
    spawn_result r = run_gif(out, a);
    gif_read g = gif_load(out);
    TP_CHECK(r.status == 0 && g.ok && g.frames == 10 && g.width == 160 && g.height == 120 &&
                 g.delay_cs == 100 && g.delays_equal_min == 10 && g.delays_max == 10,
             "--seconds 1 --fps 10 --size 160x120: %d frames of %dx%d, %d hundredths", g.frames,
             g.width, g.height, g.delay_cs);
    gif_read_free(&g);
    spawn_result_free(&r);
    free(out);

    /* the HUD only with --hud */
    char *hud = tp_path(ctx->work, "hud.gif"), *plain = tp_path(ctx->work, "plain.gif");
    const char *ah[] = {"--clip", "walk", "--seconds", "0.2", "--hud", "--print-text", NULL};
    const char *ap[] = {"--clip", "walk", "--seconds", "0.2", "--print-text", NULL};
    spawn_result rh = run_gif(hud, ah), rp = run_gif(plain, ap);
    gif_read gh = gif_load(hud), gp = gif_load(plain);
    tt_items th, tpl;
    tt_parse(rh.out, &th);
    tt_parse(rp.out, &tpl);
    TP_CHECK(gh.ok && gp.ok && gh.frames == 3 && gp.frames == 3,
             "0.2 s GIFs with and without --hud");
    if (gh.ok && gp.ok && gh.frames > 0 && gp.frames > 0) {
        const tp_image fh = {gh.width, gh.height, gh.pictures[0]};
        const tp_image fp = {gp.width, gp.height, gp.pictures[0]};
        int shown = th.count == 7, hidden = tpl.count == 0;
        for (int i = 0; i < th.count; ++i) {
            shown &= tt_present(&fh, &th.items[i]);
            hidden &= tt_absent(&fp, &th.items[i]);
        }
        TP_CHECK(shown, "--gif --hud: the HUD's %d lines are in the first frame", th.count);
        TP_CHECK(hidden, "--gif without --hud: no HUD");
    }
    gif_read_free(&gh);
    gif_read_free(&gp);
    spawn_result_free(&rh);
    spawn_result_free(&rp);
    free(hud);
    free(plain);

    /* nowhere to write: an error, and nothing left */
    char *bad = tp_path(ctx->work, "no-such-dir/out.gif");
    spawn_result rb = run_gif(bad, NULL);
    TP_CHECK(rb.status == 1 && strstr(rb.err, "player: error: ") && strstr(rb.err, bad) &&
                 !spawn_exists(bad),
             "a GIF in a missing directory: exit %d, '%s'", rb.status, rb.err);
    spawn_result_free(&rb);
    free(bad);
}

int main(int argc, char **argv)
{
    const tp_context c = tp_start(argc, argv, "test_player_gif");
    ctx = &c;
    pack = tp_baked_sample();
    skr_pack *pk = NULL;
    TP_CHECK(skr_pack_load_file(pack, NULL, &pk) == SKR_OK && skr_pack_find_clip(pk, "walk") >= 0,
             "%s loads, with a walk", pack);
    if (pk && skr_pack_find_clip(pk, "walk") >= 0) {
        check_loop(pk);
        check_options();
    }
    skr_pack_free(pk);
    return tp_finish(argv[0]);
}
