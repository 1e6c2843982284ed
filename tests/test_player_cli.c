/*
 * test_player_cli.c - the player's command line without a display: --help
 * lists every flag and key; bad packs, bad options (each new one too:
 * --skinning, --up, --gif, --fps, --seconds, --keys) and a missing display
 * give "player: error: ..." and a non-zero exit, never a crash; a failed
 * screenshot leaves no file behind.
 *
 * usage: test_player_cli PLAYER WORKDIR [SKELCONV SAMPLE.x]
 */
#include "test_player_common.h"

static void expect_error(const char *what, const char *const *args, int want_status,
                         const char *want_text)
{
    spawn_result r = tp_run_ex(args, 0);
    TP_CHECK(r.status == want_status && strstr(r.err, want_text) != NULL,
             "%s: exit %d (want %d), stderr has '%s'", what, r.status, want_status, want_text);
    spawn_result_free(&r);
}

int main(int argc, char **argv)
{
    if (argc != 3 && argc != 5) {
        fprintf(stderr, "usage: test_player_cli PLAYER WORKDIR [SKELCONV SAMPLE.x]\n");
        return 1;
    }
    const char *player = argv[1];
    const char *work = argv[2];
    tp_mkdirs(work);
    /* The error paths must not depend on a display; make sure there is none. */
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");

    const char *help[] = {player, "--help", NULL};
    spawn_result r = tp_run(help);
    TP_CHECK(r.status == 0, "--help exits 0");
    static const char *const listed[] = {"--clip",
                                         "--time",
                                         "--speed",
                                         "--camera",
                                         "--cpu-skinning",
                                         "--no-shadow",
                                         "--skeleton",
                                         "--wireframe",
                                         "--up",
                                         "--size",
                                         "--screenshot",
                                         "--contact-sheet",
                                         "--frames",
                                         "--bench-frames",
                                         "--no-model",
                                         "--print-joints",
                                         "--skinning linear|dq",
                                         "--gif OUT.gif",
                                         "--seconds",
                                         "--fps",
                                         "--hud",
                                         "--no-labels",
                                         "--keys",
                                         "--print-text",
                                         "--window-shot",
                                         "UP / DOWN",
                                         "LEFT / RIGHT",
                                         "SPACE / X",
                                         "1 .. 9",
                                         "P ",
                                         "+ / -",
                                         "S ",
                                         "B ",
                                         "W ",
                                         "C ",
                                         "Q ",
                                         "H ",
                                         ", / .",
                                         "[ / ]",
                                         "ESC"};
    int missing = 0;
    for (size_t i = 0; i < sizeof(listed) / sizeof(listed[0]); ++i)
        if (!strstr(r.out, listed[i])) {
            printf("  --help does not mention '%s'\n", listed[i]);
            ++missing;
        }
    TP_CHECK(missing == 0, "--help lists all %zu flags and keys",
             sizeof(listed) / sizeof(listed[0]));
    spawn_result_free(&r);

    char *garbage = tp_path(work, "garbage.pack");
    char *empty = tp_path(work, "empty.pack");
    char *truncated = tp_path(work, "truncated.pack");
    char *absent = tp_path(work, "does-not-exist.pack");
    char *shot = tp_path(work, "cli-shot.png");
    static const char junk[] = "this is not a pack, just text long enough to hold a header";
    spawn_write_file(garbage, junk, sizeof(junk));
    spawn_write_file(empty, "", 0);
    /* A pack header that promises more than the file holds. */
    unsigned char head[32] = {0x89, 'S', 'K', 'P', 'A', 'C', 'K', '\n', 1, 0, 0, 0, 3};
    head[24] = 200;
    spawn_write_file(truncated, head, sizeof(head));
    remove(absent);
    remove(shot);

    char want[4200];
    const char *a1[] = {player, garbage, "--screenshot", shot, NULL};
    snprintf(want, sizeof(want), "player: error: %s: ", garbage);
    expect_error("not a pack", a1, 1, want);
    const char *a2[] = {player, empty, NULL};
    snprintf(want, sizeof(want), "player: error: %s: ", empty);
    expect_error("empty file", a2, 1, want);
    const char *a3[] = {player, truncated, NULL};
    snprintf(want, sizeof(want), "player: error: %s: ", truncated);
    expect_error("truncated pack", a3, 1, want);
    const char *a4[] = {player, absent, NULL};
    snprintf(want, sizeof(want), "player: error: %s: ", absent);
    expect_error("missing file", a4, 1, want);
    TP_CHECK(!spawn_exists(shot), "no screenshot is left after a failed load");
    TP_CHECK(spawn_count_entries(work, ".tmp-") == 0, "no temporary file is left behind");

    const char *a5[] = {player, NULL};
    expect_error("no pack", a5, 2, "player: error: no pack given");
    const char *a6[] = {player, garbage, "--no-such-flag", NULL};
    expect_error("unknown flag", a6, 2, "unknown option '--no-such-flag'");
    const char *a7[] = {player, garbage, "--size", "12", NULL};
    expect_error("bad --size", a7, 2, "--size wants WxH");
    const char *a8[] = {player, garbage, "--camera", "1,2", NULL};
    expect_error("bad --camera", a8, 2, "--camera wants YAW,PITCH,DIST");
    const char *a9[] = {player, garbage, "--time", "soon", NULL};
    expect_error("bad --time", a9, 2, "--time wants seconds");
    const char *a10[] = {player,  garbage, "--screenshot", "a.png", "--contact-sheet",
                         "b.png", NULL};
    expect_error("two outputs", a10, 2, "not both");
    const char *a14[] = {player, garbage, "--gif", "a.gif", "--screenshot", "b.png", NULL};
    expect_error("--gif and --screenshot", a14, 2, "not both");
    const char *a15[] = {player, garbage, "--skinning", "cubic", NULL};
    expect_error("bad --skinning", a15, 2, "--skinning wants linear or dq, not 'cubic'");
    const char *a16[] = {player, garbage, "--up", "w", NULL};
    expect_error("bad --up", a16, 2, "--up wants +y, -y, +z, -z, +x or -x, not 'w'");
    const char *a17[] = {player, garbage, "--gif", "a.gif", "--fps", "60", NULL};
    expect_error("bad --fps", a17, 2, "--fps wants frames per second 1..50");
    const char *a18[] = {player, garbage, "--gif", "a.gif", "--seconds", "-1", NULL};
    expect_error("bad --seconds", a18, 2, "--seconds wants a length > 0");
    const char *a19[] = {player, garbage, "--seconds", "2", NULL};
    expect_error("--seconds without --gif", a19, 2, "--seconds and --fps are for --gif");
    const char *a20[] = {player, garbage, "--keys", "P?", NULL};
    expect_error("bad --keys", a20, 2, "--keys: '?' is not a key the player knows");
    const char *a21[] = {player, garbage, "--gif", "a.gif", "--frames", "3", NULL};
    expect_error("--gif with --frames", a21, 2, "--gif takes its frames from --fps");
    const char *a22[] = {player, garbage, "--window-shot", "a.png", "--screenshot", "b.png", NULL};
    expect_error("--window-shot with --screenshot", a22, 2, "--window-shot is for the window");
    const char *a12[] = {player, garbage, "--bench-frames", "0", NULL};
    expect_error("bad --bench-frames", a12, 2, "--bench-frames wants a count");
    const char *a13[] = {player, garbage, "--bench-frames", "3", "--frames", "3", NULL};
    expect_error("--bench-frames with --frames", a13, 2, "--bench-frames is a mode of its own");

    /* A valid pack without a display: the error names the missing GL. */
    if (argc == 5 && spawn_exists(argv[3])) {
        char *sample = tp_path(work, "cli-sample.pack");
        const char *bake[] = {argv[3], argv[4], "-o", sample, "-q", NULL};
        spawn_result b = tp_run(bake);
        TP_CHECK(b.status == 0, "%s bakes", argv[4]);
        spawn_result_free(&b);
        const char *a11[] = {player, sample, "--screenshot", shot, NULL};
        expect_error("no display", a11, 1, "OpenGL is not available");
        TP_CHECK(!spawn_exists(shot), "no screenshot is written without GL");
        free(sample);
    } else {
        printf("note: skelconv not built; the no-display check on a valid pack is skipped\n");
    }

    free(garbage);
    free(empty);
    free(truncated);
    free(absent);
    free(shot);
    printf("%s: %d failure(s)\n", argv[0], tp_failures);
    return tp_failures ? 1 : 0;
}
