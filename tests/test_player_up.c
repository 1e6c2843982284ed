/*
 * test_player_up.c - the up axis from the pack's META "up", in pictures.
 *
 * Each pack is a tapered tube (test_pack_builder's tpb_make_tube, wide at
 * its base, narrow at its end) lying along one model axis, so a picture
 * shows whether the player stood it up the right way: upright, taller than
 * wide, the wide end at the bottom.
 *   - META "up" names the tube's axis (+y, -y, +z, -z, +x, -x): upright,
 *     and the HUD says "up AXIS (from the pack)";
 *   - --up overrides it (the HUD says "(--up)"): --up naming another axis
 *     lays the tube down;
 *   - without META "up" the bounds guess remains: a tube along -y is taken
 *     as +y (upside down), and the HUD says "guessed from the bounds";
 *   - a META "up" that names no axis is reported on stderr and guessed.
 *
 * usage: test_player_up PLAYER WORKDIR   (under xvfb-run; SKIPs without a display)
 */
#include "test_pack_builder.h"
#include "test_player_text.h"

static const tp_context *ctx;

static char *write_tube(const char *name, int axis, int negative, const char *up)
{
    tpb_pack p;
    const tpb_tube_options opt = {
        .axis = axis, .negative = negative, .up = up, .radius = 0.3f, .radius_top = 0.12f};
    tpb_make_tube(&p, &opt);
    size_t size = 0;
    uint8_t *bytes = tpb_assemble(&p, &size);
    char *path = tp_path(ctx->work, name);
    TP_CHECK(spawn_write_file(path, bytes, size) == 0, "%s written", name);
    free(bytes);
    tpb_pack_free(&p);
    return path;
}

typedef struct shape {
    int height, width;  /* of the silhouette's bounds */
    double bottom, top; /* mean widths of its lowest and highest fifth */
} shape;

/* Screenshot the pack from the front with extra args; its silhouette's
 * shape and the HUD's up line. */
static int look(const char *pack, const char *name, const char *const *extra, shape *sh,
                char *up_line, size_t up_size, char *err, size_t err_size)
{
    char *out = tp_path(ctx->work, name), *floor_out = tp_path(ctx->work, "up-floor.png");
    const char *args[24] = {"--camera", "0,10,1.2", "--no-shadow", "--hud", "--print-text"};
    int n = 5;
    for (int i = 0; extra && extra[i] && n < 22; ++i)
        args[n++] = extra[i];
    args[n] = NULL;
    spawn_result r;
    int status = tp_shot(ctx, pack, out, args, &r);
    args[2] = "--no-model";
    status |= tp_shot(ctx, pack, floor_out, args, NULL);
    tp_image im = tp_load(out), fl = tp_load(floor_out);
    tt_items items;
    tt_parse(r.out, &items);
    const tt_item *up = tt_find(&items, "up ");
    snprintf(up_line, up_size, "%s", up ? up->text : "");
    snprintf(err, err_size, "%s", r.err);
    memset(sh, 0, sizeof(*sh));
    if (status == 0 && tp_same_size(&im, &fl)) {
        int *w = calloc((size_t)im.h, sizeof(int)), top = -1, bottom = -1;
        /* below the HUD only */
        const float hud_end = items.count ? items.items[items.count - 1].y + 16.0f : 0.0f;
        tp_row_widths(&im, &fl, w, &top, &bottom);
        for (int y = 0; y < (int)hud_end && y < im.h; ++y)
            w[y] = 0;
        top = -1;
        for (int y = 0; y < im.h; ++y)
            if (w[y] > 0) {
                top = y;
                break;
            }
        if (top >= 0) {
            sh->height = bottom - top + 1;
            for (int y = top; y <= bottom; ++y)
                sh->width = w[y] > sh->width ? w[y] : sh->width;
            sh->top = tp_mean_width(w, top, bottom, 0.05, 0.2);
            sh->bottom = tp_mean_width(w, top, bottom, 0.8, 0.95);
        }
        free(w);
        if (up && !tt_present(&im, up))
            status = -1;
    } else {
        status = -1;
    }
    tp_free(&im);
    tp_free(&fl);
    spawn_result_free(&r);
    free(out);
    free(floor_out);
    return status;
}

static int upright(const shape *s)
{
    return s->height > 2 * s->width && s->bottom > 1.5 * s->top;
}

static int upside_down(const shape *s)
{
    return s->height > 2 * s->width && s->top > 1.5 * s->bottom;
}

/* Lying down, along the view or across it: far less tall than upright. */
static int lying(const shape *s, const shape *standing)
{
    return s->height > 0 && s->height < standing->height / 2;
}

int main(int argc, char **argv)
{
    const tp_context c = tp_start(argc, argv, "test_player_up");
    ctx = &c;

    static const char *const axes[6] = {"+y", "-y", "+z", "-z", "+x", "-x"};
    char line[256], err[4096];
    shape sh;
    for (int a = 0; a < 6; ++a) {
        const int axis = a < 2 ? 1 : a < 4 ? 2 : 0, negative = a % 2;
        char name[64], png[64], want[64];
        snprintf(name, sizeof(name), "tube-up%d.pack", a);
        snprintf(png, sizeof(png), "up-%d.png", a);
        char *pack = write_tube(name, axis, negative, axes[a]);
        const int s = look(pack, png, NULL, &sh, line, sizeof(line), err, sizeof(err));
        const shape standing = sh;
        snprintf(want, sizeof(want), "up %s (from the pack)", axes[a]);
        TP_CHECK(s == 0 && upright(&sh) && strcmp(line, want) == 0 && err[0] == '\0',
                 "tube along %s, META up %s: upright (%dx%d, base %.0f px, end %.0f px), the HUD "
                 "says '%s'",
                 axes[a], axes[a], sh.width, sh.height, sh.bottom, sh.top, line);
        /* --up naming a perpendicular axis lays it down */
        const char *other = axis == 1 ? "+z" : "+y";
        const char *a_up[] = {"--up", other, NULL};
        snprintf(png, sizeof(png), "up-%d-override.png", a);
        const int so = look(pack, png, a_up, &sh, line, sizeof(line), err, sizeof(err));
        snprintf(want, sizeof(want), "up %s (--up)", other);
        TP_CHECK(so == 0 && lying(&sh, &standing) && strcmp(line, want) == 0,
                 "--up %s overrides META up %s: the tube lies (%dx%d), the HUD says '%s'", other,
                 axes[a], sh.width, sh.height, line);
        free(pack);
    }

    /* no META up: the bounds decide, and -y passes for +y */
    char *plain = write_tube("tube-no-up.pack", 1, 1, NULL);
    int s = look(plain, "up-none.png", NULL, &sh, line, sizeof(line), err, sizeof(err));
    TP_CHECK(s == 0 && upside_down(&sh) && strcmp(line, "up +y (guessed from the bounds)") == 0,
             "tube along -y without META up: guessed +y, so upside down (base %.0f px, end %.0f "
             "px), the HUD says '%s'",
             sh.bottom, sh.top, line);
    const char *a_flip[] = {"--up", "-y", NULL};
    s = look(plain, "up-none-flag.png", a_flip, &sh, line, sizeof(line), err, sizeof(err));
    TP_CHECK(s == 0 && upright(&sh) && strcmp(line, "up -y (--up)") == 0,
             "the same with --up -y: upright, the HUD says '%s'", line);
    char *z_plain = write_tube("tube-z-no-up.pack", 2, 0, NULL);
    s = look(z_plain, "up-z-none.png", NULL, &sh, line, sizeof(line), err, sizeof(err));
    TP_CHECK(s == 0 && upright(&sh) && strcmp(line, "up +z (guessed from the bounds)") == 0,
             "tube along +z without META up: the guess finds +z, the HUD says '%s'", line);

    /* a META up that is no axis: a warning naming it, then the guess */
    char *bad = write_tube("tube-bad-up.pack", 2, 0, "sideways");
    s = look(bad, "up-bad.png", NULL, &sh, line, sizeof(line), err, sizeof(err));
    TP_CHECK(s == 0 && upright(&sh) && strcmp(line, "up +z (guessed from the bounds)") == 0 &&
                 strstr(err, "player: warning: ") && strstr(err, "'sideways'"),
             "META up 'sideways': warned (%s), guessed", err);
    free(plain);
    free(z_plain);
    free(bad);
    return tp_finish(argv[0]);
}
