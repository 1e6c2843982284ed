/*
 * test_player_hud.c - what the player writes over its pictures, checked in
 * the pictures (test_player_text.h draws each line the player reports with
 * --print-text again and compares pixels) on baked/sample.pack:
 *   - the HUD is off in pictures, on with --hud, on at first in the window
 *     (--window-shot); H steps through HUD, HUD and key help, nothing;
 *   - its lines say the clip and its index, time, speed, pause, skinning,
 *     frame time, travel speed and up axis;
 *   - contact-sheet cells carry "CLIP @ T s" labels at their times, and
 *     --no-labels leaves them out;
 *   - frame stepping (, .) and scrubbing ([ ]) pause and move the time by
 *     one sample or a tenth of the clip, wrapping round the loop, the HUD
 *     shows it, and the picture is the one of that time.
 *
 * usage: test_player_hud PLAYER WORKDIR   (under xvfb-run; SKIPs without a display)
 */
#include "test_player_text.h"

static const tp_context *ctx;
static const char *pack;

/* A screenshot with --print-text and extra args; returns its lines. */
static int shot_text(const char *name, const char *const *extra, tp_image *im, tt_items *items)
{
    const char *args[40];
    int n = 0;
    args[n++] = "--print-text";
    for (int i = 0; extra[i] && n < 38; ++i)
        args[n++] = extra[i];
    args[n] = NULL;
    char *out = tp_path(ctx->work, name);
    spawn_result r;
    const int s = tp_shot(ctx, pack, out, args, &r);
    *im = tp_load(out);
    tt_parse(r.out, items);
    spawn_result_free(&r);
    free(out);
    return s == 0 && im->rgb ? 0 : -1;
}

static int all_present(const tp_image *im, const tt_items *items, int first, int end)
{
    int ok = end > first;
    for (int i = first; i < end; ++i)
        if (!tt_present(im, &items->items[i])) {
            printf("  '%s' at %g %g is not shown\n", items->items[i].text, items->items[i].x,
                   items->items[i].y);
            ok = 0;
        }
    return ok;
}

static int all_absent(const tp_image *im, const tt_items *items, int first, int end)
{
    int ok = 1;
    for (int i = first; i < end; ++i)
        if (!tt_absent(im, &items->items[i])) {
            printf("  '%s' at %g %g is shown\n", items->items[i].text, items->items[i].x,
                   items->items[i].y);
            ok = 0;
        }
    return ok;
}

static void check_hud(const skr_pack *pk)
{
    tp_image on, off, keys, twice, plain;
    tt_items t_on, t_off, t_keys, t_twice, t_plain;
    const char *a_on[] = {"--clip", "walk", "--time", "0.5", "--hud", NULL};
    const char *a_off[] = {"--clip", "walk", "--time", "0.5", NULL};
    const char *a_keys[] = {"--clip", "walk", "--time", "0.5", "--hud", "--keys", "H", NULL};
    const char *a_twice[] = {"--clip", "walk", "--time", "0.5", "--hud", "--keys", "HH", NULL};
    const char *a_plain[] = {"--clip", "walk", "--time", "0.5", "--keys", "H", NULL};
    int ok = shot_text("hud-on.png", a_on, &on, &t_on) == 0;
    ok &= shot_text("hud-off.png", a_off, &off, &t_off) == 0;
    ok &= shot_text("hud-keys.png", a_keys, &keys, &t_keys) == 0;
    ok &= shot_text("hud-twice.png", a_twice, &twice, &t_twice) == 0;
    ok &= shot_text("hud-plain-h.png", a_plain, &plain, &t_plain) == 0;
    TP_CHECK(ok, "screenshots with and without --hud, H, HH");
    if (!ok)
        return;
    TP_CHECK(t_on.count == 7, "--hud reports 7 HUD lines (%d)", t_on.count);
    TP_CHECK(all_present(&on, &t_on, 0, t_on.count), "--hud: every HUD line is in the picture");
    TP_CHECK(t_off.count == 0 && all_absent(&off, &t_on, 0, t_on.count),
             "without --hud no HUD line is drawn (%d reported)", t_off.count);
    static const char *const want[] = {"walk   clip 2 of 2",
                                       "0.50 / 2.20 s   x1.00   playing",
                                       "skinning: GPU, linear",
                                       "frame -",
                                       "(root motion)",
                                       "up +y (guessed from the bounds)",
                                       "H: keys"};
    for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); ++i)
        TP_CHECK(tt_find(&t_on, want[i]) != NULL, "the HUD says '%s'", want[i]);
    /* the travel speed: the clip's root motion per second, against a
     * character taken as 1.8 m tall */
    const tt_item *travel = tt_find(&t_on, "travel");
    float mps = 0.0f;
    TP_CHECK(travel && sscanf(travel->text, "travel %f m/s", &mps) == 1 && mps > 0.8f && mps < 2.0f,
             "walk travels at a walking speed: '%s'", travel ? travel->text : "");
    (void)pk;

    /* H: HUD and key help; HH: nothing; H without --hud: the HUD */
    TP_CHECK(t_keys.count == 7 + 32 && all_present(&keys, &t_keys, 0, t_keys.count),
             "--hud --keys H: the HUD and the key help (%d lines), all in the picture",
             t_keys.count);
    TP_CHECK(tt_find(&t_keys, "linear / dual-quaternion skinning") &&
                 tt_find(&t_keys, "pause, one sample back / on") && tt_find(&t_keys, "H: hide"),
             "the key help lists Q and the stepping keys");
    TP_CHECK(t_twice.count == 0 && all_absent(&twice, &t_keys, 0, t_keys.count),
             "--hud --keys HH: nothing drawn");
    TP_CHECK(t_plain.count == 7 && all_present(&plain, &t_plain, 0, t_plain.count),
             "--keys H without --hud: the HUD");
    /* from above the HUD lies over the floor: its box keeps it readable */
    tp_image over;
    tt_items t_over;
    const char *a_over[] = {"--clip", "walk", "--hud", "--camera", "30,60,0.7", NULL};
    TP_CHECK(shot_text("hud-over-floor.png", a_over, &over, &t_over) == 0 && t_over.count == 7 &&
                 all_present(&over, &t_over, 0, t_over.count),
             "seen from above, the HUD over the floor is readable");
    tp_free(&over);
    tp_free(&on);
    tp_free(&off);
    tp_free(&keys);
    tp_free(&twice);
    tp_free(&plain);

    /* the window: HUD on from the start, at twice the scale at 720 lines */
    char *win = tp_path(ctx->work, "window.png");
    const char *a_win[] = {ctx->player,     pack, "--clip",       "walk",
                           "--window-shot", win,  "--print-text", NULL};
    spawn_result r = tp_run(a_win);
    tp_image wi = tp_load(win);
    tt_items t_win;
    tt_parse(r.out, &t_win);
    TP_CHECK(r.status == 0 && wi.rgb && wi.w == 1280 && wi.h == 720,
             "--window-shot writes the 1280x720 window");
    TP_CHECK(wi.rgb && t_win.count == 7 && t_win.items[0].scale == 2.0f &&
                 all_present(&wi, &t_win, 0, t_win.count),
             "the window shows the HUD at start (%d lines, scale %g)", t_win.count,
             t_win.count ? t_win.items[0].scale : 0.0);
    TP_CHECK(tt_find(&t_win, "frame ") && !tt_find(&t_win, "frame -"),
             "the window's HUD has a measured frame time");
    tp_free(&wi);
    spawn_result_free(&r);
    free(win);
}

static void check_labels(const skr_pack *pk)
{
    const int walk = skr_pack_find_clip(pk, "walk");
    const double duration = walk >= 0 ? pk->clips[walk].duration : 0.0;
    char *sheet = tp_path(ctx->work, "labels.png"), *bare = tp_path(ctx->work, "no-labels.png");
    const char *a_sheet[] = {ctx->player, pack,       "--clip", "walk",         "--contact-sheet",
                             sheet,       "--frames", "6",      "--print-text", NULL};
    const char *a_bare[] = {ctx->player,       pack,           "--clip",   "walk",
                            "--contact-sheet", bare,           "--frames", "6",
                            "--no-labels",     "--print-text", NULL};
    spawn_result rs = tp_run(a_sheet), rb = tp_run(a_bare);
    tp_image s = tp_load(sheet), b = tp_load(bare);
    tt_items ts, tb;
    tt_parse(rs.out, &ts);
    tt_parse(rb.out, &tb);
    TP_CHECK(rs.status == 0 && rb.status == 0 && s.rgb && b.rgb && s.w == 960 && s.h == 480,
             "6-cell sheets with and without labels (960x480)");
    if (s.rgb && b.rgb) {
        int right = ts.count == 6;
        for (int c = 0; c < ts.count && right; ++c) {
            char want[64];
            snprintf(want, sizeof(want), "walk @ %.2f s", duration * c / 6);
            const tt_item *it = &ts.items[c];
            /* the cell's bottom left corner */
            const float cx = (float)(c % 3) * 320.0f, cy = (float)(c / 3) * 240.0f;
            right &= strcmp(it->text, want) == 0 && it->x > cx && it->x < cx + 40.0f &&
                     it->y > cy + 200.0f && it->y < cy + 240.0f;
            if (!right)
                printf("  cell %d: '%s' at %g %g, want '%s'\n", c, it->text, it->x, it->y, want);
        }
        TP_CHECK(right, "each cell is labelled with the clip and its time, in its bottom left");
        TP_CHECK(all_present(&s, &ts, 0, ts.count), "the labels are in the picture (%d)", ts.count);
        TP_CHECK(tb.count == 0 && all_absent(&b, &ts, 0, ts.count), "--no-labels: no label drawn");
    }
    tp_free(&s);
    tp_free(&b);
    spawn_result_free(&rs);
    spawn_result_free(&rb);
    free(sheet);
    free(bare);
}

/* The clip time and sample the HUD reports. */
static int hud_time(const tt_items *t, double *time, unsigned *sample, unsigned *samples)
{
    const tt_item *line = tt_find(t, " s   x");
    if (!line)
        return -1;
    double dur = 0.0, speed = 0.0;
    *sample = *samples = 0;
    const int got = sscanf(line->text, "%lf / %lf s x%lf paused, sample %u of %u", time, &dur,
                           &speed, sample, samples);
    return got >= 3 ? got : -1;
}

static void check_stepping(const skr_pack *pk)
{
    const int walk = skr_pack_find_clip(pk, "walk");
    if (walk < 0) {
        TP_CHECK(0, "the sample has a walk");
        return;
    }
    const skr_clip *c = &pk->clips[walk];
    const double dt = 1.0 / c->sample_rate, tenth = 0.1 * c->duration;
    char t_sample[32], t_three[32], t_tenth[32], t_back[32];
    snprintf(t_sample, sizeof(t_sample), "%.6f", dt);
    snprintf(t_three, sizeof(t_three), "%.6f", 0.5 + 2 * dt);
    snprintf(t_tenth, sizeof(t_tenth), "%.6f", 0.5 + tenth);
    /* stepping back moves the character back: the reference seeks to the
     * negative time, which places it the same way */
    snprintf(t_back, sizeof(t_back), "%.6f", -tenth);
    struct {
        const char *time, *keys;
        double want_time;
        const char *same_time; /* the picture must equal a paused shot at this time */
        const char *what;
    } cases[] = {
        {"0", "P", 0.0, NULL, "P pauses at sample 1"},
        {"0", ".", dt, t_sample, ". pauses and steps one sample on"},
        {"0.5", "...,", 0.5 + 2 * dt, t_three, "... then , : two samples on"},
        {"0.5", "]", 0.5 + tenth, t_tenth, "] goes a tenth of the clip on"},
        {"0", "[", c->duration - tenth, t_back, "[ from 0 wraps round to the last tenth"},
    };
    for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); ++k) {
        tp_image im;
        tt_items t;
        char name[64];
        snprintf(name, sizeof(name), "step-%zu.png", k);
        const char *a[] = {"--clip", "walk",        "--time", cases[k].time,
                           "--keys", cases[k].keys, "--hud",  NULL};
        const int s = shot_text(name, a, &im, &t);
        double time = -1.0;
        unsigned sample = 0, samples = 0;
        const int got = hud_time(&t, &time, &sample, &samples);
        const unsigned want_sample = (unsigned)floor(cases[k].want_time * c->sample_rate + 0.5) + 1;
        TP_CHECK(s == 0 && got == 5 && fabs(time - cases[k].want_time) < 0.006 &&
                     sample == want_sample && samples == c->frame_count,
                 "%s: the HUD says %.2f s, paused, sample %u of %u (want %.2f s, sample %u of %u)",
                 cases[k].what, time, sample, samples, cases[k].want_time, want_sample,
                 c->frame_count);
        const tt_item *line = tt_find(&t, "paused, sample");
        TP_CHECK(line && tt_present(&im, line), "%s: that HUD line is in the picture",
                 cases[k].what);
        if (cases[k].same_time) {
            tp_image ref;
            tt_items tr;
            snprintf(name, sizeof(name), "step-%zu-ref.png", k);
            const char *ar[] = {"--clip", "walk", "--time", cases[k].same_time,
                                "--keys", "P",    "--hud",  NULL};
            shot_text(name, ar, &ref, &tr);
            size_t big = 0;
            double mean = 0.0;
            if (tp_same_size(&im, &ref))
                tp_compare(&im, &ref, &big, &mean);
            TP_CHECK(tp_same_size(&im, &ref) && big <= (size_t)im.w * im.h / 2000 && mean < 0.5,
                     "%s: the picture is the one at %s s (%zu pixels off, mean %.3f)",
                     cases[k].what, cases[k].same_time, big, mean);
            tp_free(&ref);
        }
        tp_free(&im);
    }
}

int main(int argc, char **argv)
{
    const tp_context c = tp_start(argc, argv, "test_player_hud");
    ctx = &c;
    pack = tp_baked_sample();
    skr_pack *pk = NULL;
    TP_CHECK(skr_pack_load_file(pack, NULL, &pk) == SKR_OK, "%s loads", pack);
    if (pk) {
        check_hud(pk);
        check_labels(pk);
        check_stepping(pk);
    }
    skr_pack_free(pk);
    return tp_finish(argv[0]);
}
