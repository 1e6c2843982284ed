/* skv_options.c - the player's command line; see skv_options.h. */
#include "skv_options.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skv_app.h"

void skv_usage(FILE *f)
{
    fprintf(f, "usage: player PACK [options]\n"
               "\n"
               "Plays a skelconv pack: its meshes skinned and textured, standing on a\n"
               "checkered floor with planar shadows, or its skeleton for motion-only packs.\n"
               "A HUD in the top left corner names the clip, its time, the playback speed,\n"
               "the skinning mode, the frame time, the travel speed and the up axis.\n"
               "\n"
               "options:\n"
               "  --clip NAME|INDEX       clip to start with (by name, or 0-based index)\n"
               "  --time SECONDS          clip time to start at (default 0)\n"
               "  --speed M_PER_S         walking speed for clips without root travel, in\n"
               "                          metres per second (the character is taken as 1.8 m\n"
               "                          tall); default 0: such clips stay in place\n"
               "  --camera YAW,PITCH,DIST camera around the character: YAW degrees from its\n"
               "                          front, PITCH degrees above, DIST as a multiple of the\n"
               "                          automatic framing distance (default 30,15,1)\n"
               "  --skinning linear|dq    linear-blend (default) or dual-quaternion skinning\n"
               "  --cpu-skinning          skin on the CPU (skr_skin_job) instead of the GPU\n"
               "  --no-shadow             start with shadows off\n"
               "  --skeleton              start with the skeleton overlay on\n"
               "  --wireframe             start in wireframe\n"
               "  --up AXIS               the model's up axis: +y, -y, +z, -z, +x or -x (y, z\n"
               "                          and x mean +); default: the pack's META 'up', else\n"
               "                          guessed from the bounds\n"
               "  --size WxH              window or image size (default 1280x720 window,\n"
               "                          640x480 screenshot, 320x240 per contact-sheet cell\n"
               "                          and GIF)\n"
               "  --keys KEYS             press these keys, in order, before the first frame,\n"
               "                          as if typed (e.g. --keys 'P..' pauses and steps two\n"
               "                          samples on); letters, digits and , . [ ] + - =\n"
               "  --window-shot OUT.png   open the window, and write its tenth frame (the\n"
               "                          HUD as the window shows it) as a PNG and quit; for\n"
               "                          tests and bug reports\n"
               "  -h, --help              this text\n"
               "\n"
               "headless (no window shown; needs a display, e.g. xvfb-run):\n"
               "  --screenshot OUT.png    render one frame at --time and write a PNG\n"
               "  --contact-sheet OUT.png render --frames frames spread over the clip into\n"
               "                          a grid, left to right, top to bottom, each cell\n"
               "                          labelled with the clip and its time\n"
               "  --no-labels             contact-sheet cells without labels\n"
               "  --gif OUT.gif           an animated GIF of one loop of the clip from --time\n"
               "                          (or of --seconds), looping forever\n"
               "  --seconds S             the GIF's length in seconds instead of one loop\n"
               "  --fps N                 the GIF's frames per second (1..50, default 15)\n"
               "  --hud                   draw the HUD in pictures too (always on at first\n"
               "                          in the window)\n"
               "  --frames N              cells of the contact sheet (default 9); without\n"
               "                          --screenshot/--contact-sheet/--gif: smoke mode, render\n"
               "                          N frames at 30 frames per second offscreen,\n"
               "                          crossfading to the next clip every second, and exit\n"
               "  --bench-frames N        time N frames offscreen (update, draw, glFinish; 30\n"
               "                          frames per second of clip time, no crossfades) and\n"
               "                          print the mean and median frame time and the time\n"
               "                          from start-up to the first finished frame; with\n"
               "                          --cpu-skinning, of CPU skinning\n"
               "  --no-model              draw the floor only (a reference image)\n"
               "  --print-joints          with --screenshot: print every joint's world\n"
               "                          position and pixel position in the image\n"
               "  --print-text            print every HUD line and label drawn, as\n"
               "                          'text X Y SCALE TEXT' (pixels of the output image)\n"
               "\n"
               "keys:\n"
               "  UP / DOWN     move towards / away from the character\n"
               "  LEFT / RIGHT  orbit around the character\n"
               "  SPACE / X     move the camera up / down\n"
               "  1 .. 9        switch to clip 1 .. 9 (crossfade)\n"
               "  P             pause / resume\n"
               "  , / .         pause, then step one sample back / on\n"
               "  [ / ]         pause, then step a tenth of the clip back / on\n"
               "  + / -         playback speed up / down\n"
               "  Q             linear / dual-quaternion skinning\n"
               "  C             CPU / GPU skinning\n"
               "  S             shadows on / off\n"
               "  B             skeleton overlay on / off\n"
               "  W             wireframe on / off\n"
               "  H             HUD, HUD with this key list, nothing\n"
               "  R             reset camera, speed and position\n"
               "  ESC           quit\n");
}

int skv_parse_int(const char *s, int *out)
{
    char *end = NULL;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < 0 || v > 1000000)
        return -1;
    *out = (int)v;
    return 0;
}

int skv_options_headless(const skv_options *o)
{
    return o->screenshot || o->contact_sheet || o->gif || o->frames || o->bench_frames;
}

int skv_parse_args(int argc, char **argv, skv_options *o)
{
    memset(o, 0, sizeof(*o));
    o->yaw = 30.0f;
    o->pitch = 15.0f;
    o->dist = 1.0f;
    o->draw.shadow = 1;
    o->labels = 1;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
#define SKV_NEED_VALUE()                                                                           \
    if (!v) {                                                                                      \
        fprintf(stderr, "player: error: %s needs a value (see --help)\n", a);                      \
        return -1;                                                                                 \
    }                                                                                              \
    ++i
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            skv_usage(stdout);
            return 1;
        } else if (!strcmp(a, "--screenshot")) {
            SKV_NEED_VALUE();
            o->screenshot = v;
        } else if (!strcmp(a, "--contact-sheet")) {
            SKV_NEED_VALUE();
            o->contact_sheet = v;
        } else if (!strcmp(a, "--window-shot")) {
            SKV_NEED_VALUE();
            o->window_shot = v;
        } else if (!strcmp(a, "--gif")) {
            SKV_NEED_VALUE();
            o->gif = v;
        } else if (!strcmp(a, "--clip")) {
            SKV_NEED_VALUE();
            o->clip = v;
        } else if (!strcmp(a, "--frames")) {
            SKV_NEED_VALUE();
            if (skv_parse_int(v, &o->frames) || o->frames < 1 || o->frames > 10000) {
                fprintf(stderr, "player: error: --frames wants a count 1..10000, not '%s'\n", v);
                return -1;
            }
        } else if (!strcmp(a, "--bench-frames")) {
            SKV_NEED_VALUE();
            if (skv_parse_int(v, &o->bench_frames) || o->bench_frames < 1 ||
                o->bench_frames > 100000) {
                fprintf(stderr, "player: error: --bench-frames wants a count 1..100000, not '%s'\n",
                        v);
                return -1;
            }
        } else if (!strcmp(a, "--fps")) {
            SKV_NEED_VALUE();
            if (skv_parse_int(v, &o->fps) || o->fps < 1 || o->fps > 50) {
                fprintf(stderr, "player: error: --fps wants frames per second 1..50, not '%s'\n",
                        v);
                return -1;
            }
        } else if (!strcmp(a, "--seconds")) {
            SKV_NEED_VALUE();
            char *end = NULL;
            o->seconds = strtod(v, &end);
            if (end == v || *end || !isfinite(o->seconds) || !(o->seconds > 0.0) ||
                o->seconds > 600.0) {
                fprintf(stderr,
                        "player: error: --seconds wants a length > 0 and <= 600, not '%s'\n", v);
                return -1;
            }
        } else if (!strcmp(a, "--time")) {
            SKV_NEED_VALUE();
            char *end = NULL;
            o->time = strtod(v, &end);
            if (end == v || *end || !isfinite(o->time)) {
                fprintf(stderr, "player: error: --time wants seconds, not '%s'\n", v);
                return -1;
            }
        } else if (!strcmp(a, "--speed")) {
            SKV_NEED_VALUE();
            char *end = NULL;
            o->speed = strtof(v, &end);
            if (end == v || *end || !isfinite(o->speed) || o->speed < 0.0f) {
                fprintf(stderr, "player: error: --speed wants metres per second >= 0, not '%s'\n",
                        v);
                return -1;
            }
        } else if (!strcmp(a, "--size")) {
            SKV_NEED_VALUE();
            int w = 0, h = 0;
            char tail = 0;
            if (sscanf(v, "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 ||
                h > 8192) {
                fprintf(stderr, "player: error: --size wants WxH, 16..8192 each, not '%s'\n", v);
                return -1;
            }
            o->width = w;
            o->height = h;
        } else if (!strcmp(a, "--camera")) {
            SKV_NEED_VALUE();
            float y = 0, p = 0, d = 0;
            char tail = 0;
            if (sscanf(v, "%f,%f,%f%c", &y, &p, &d, &tail) != 3 || !isfinite(y) || !isfinite(p) ||
                !(d > 0.0f) || !isfinite(d) || p <= -89.0f || p >= 89.0f) {
                fprintf(stderr,
                        "player: error: --camera wants YAW,PITCH,DIST (degrees, degrees "
                        "in -89..89, multiple > 0), not '%s'\n",
                        v);
                return -1;
            }
            o->yaw = y;
            o->pitch = p;
            o->dist = d;
        } else if (!strcmp(a, "--up")) {
            SKV_NEED_VALUE();
            o->up = skv_up_parse(v);
            if (o->up == SKV_UP_DEFAULT) {
                fprintf(stderr, "player: error: --up wants +y, -y, +z, -z, +x or -x, not '%s'\n",
                        v);
                return -1;
            }
        } else if (!strcmp(a, "--skinning")) {
            SKV_NEED_VALUE();
            if (!strcmp(v, "linear")) {
                o->draw.skinning = SKR_SKINNING_LINEAR;
            } else if (!strcmp(v, "dq")) {
                o->draw.skinning = SKR_SKINNING_DUAL_QUATERNION;
            } else {
                fprintf(stderr, "player: error: --skinning wants linear or dq, not '%s'\n", v);
                return -1;
            }
        } else if (!strcmp(a, "--keys")) {
            SKV_NEED_VALUE();
            for (const char *c = v; *c; ++c) {
                const int key = skv_app_key_for_char(*c);
                if (key < 0) {
                    fprintf(stderr,
                            "player: error: --keys: '%c' is not a key the player knows "
                            "(letters, digits, and , . [ ] + - =)\n",
                            *c);
                    return -1;
                }
                if (o->key_count >= SKV_MAX_KEYS) {
                    fprintf(stderr, "player: error: --keys: more than %d keys\n", SKV_MAX_KEYS);
                    return -1;
                }
                o->keys[o->key_count++] = key;
            }
        } else if (!strcmp(a, "--cpu-skinning")) {
            o->draw.cpu_skinning = 1;
        } else if (!strcmp(a, "--no-shadow")) {
            o->draw.shadow = 0;
        } else if (!strcmp(a, "--skeleton")) {
            o->draw.skeleton = 1;
        } else if (!strcmp(a, "--wireframe")) {
            o->draw.wireframe = 1;
        } else if (!strcmp(a, "--no-model")) {
            o->draw.hide_model = 1;
        } else if (!strcmp(a, "--print-joints")) {
            o->print_joints = 1;
        } else if (!strcmp(a, "--print-text")) {
            o->print_text = 1;
        } else if (!strcmp(a, "--hud")) {
            o->hud = 1;
        } else if (!strcmp(a, "--no-labels")) {
            o->labels = 0;
        } else if (a[0] == '-' && a[1] != '\0') {
            fprintf(stderr, "player: error: unknown option '%s' (see --help)\n", a);
            return -1;
        } else if (!o->pack_path) {
            o->pack_path = a;
        } else {
            fprintf(stderr, "player: error: more than one pack given ('%s', '%s')\n", o->pack_path,
                    a);
            return -1;
        }
#undef SKV_NEED_VALUE
    }
    if (!o->pack_path) {
        fprintf(stderr, "player: error: no pack given\n");
        skv_usage(stderr);
        return -1;
    }
    if ((o->screenshot != NULL) + (o->contact_sheet != NULL) + (o->gif != NULL) > 1) {
        fprintf(stderr, "player: error: use one of --screenshot, --contact-sheet and --gif, not "
                        "both\n");
        return -1;
    }
    if (o->bench_frames && (o->screenshot || o->contact_sheet || o->gif || o->frames)) {
        fprintf(stderr, "player: error: --bench-frames is a mode of its own; drop --screenshot, "
                        "--contact-sheet, --gif and --frames\n");
        return -1;
    }
    if (o->gif && o->frames) {
        fprintf(stderr, "player: error: --gif takes its frames from --fps and --seconds, not "
                        "--frames\n");
        return -1;
    }
    if ((o->seconds > 0.0 || o->fps) && !o->gif) {
        fprintf(stderr, "player: error: --seconds and --fps are for --gif\n");
        return -1;
    }
    if (o->window_shot && skv_options_headless(o)) {
        fprintf(stderr, "player: error: --window-shot is for the window; drop --screenshot, "
                        "--contact-sheet, --gif, --frames and --bench-frames\n");
        return -1;
    }
    if (o->print_joints && !o->screenshot) {
        fprintf(stderr, "player: error: --print-joints needs --screenshot\n");
        return -1;
    }
    if (!o->fps)
        o->fps = 15;
    return 0;
}
