/*
 * skv_main.c - the player: command line, window and input, and the
 * headless screenshot, contact-sheet, smoke and frame-time (--bench-frames)
 * modes.
 *
 * Headless modes create an invisible GLFW window only for its GL context
 * and draw into a multisampled framebuffer object of the requested size,
 * so the output does not depend on a window manager or screen size. They
 * still need an X display; under CI use xvfb-run (Mesa's llvmpipe).
 */
#define _POSIX_C_SOURCE 200809L /* getpid, clock_gettime */

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <stb/stb_image_write.h>

#include "skr.h"
#include "skr_math.h"
#include "skv_camera.h"
#include "skv_gl.h"
#include "skv_render.h"
#include "skv_scene.h"

#define SKV_FOV_Y 40.0f
#define SKV_MSAA_SAMPLES 4

typedef struct skv_options {
    const char *pack_path;
    const char *screenshot;
    const char *contact_sheet;
    const char *clip;
    int frames;       /* contact-sheet cells, or smoke-mode frames */
    int bench_frames; /* --bench-frames: timed frames, 0 if not benchmarking */
    double start_s;   /* skv_now_s() when main() began, */
    double loaded_s;  /* when the pack was loaded and the scene set up, */
    double ready_s;   /* when GL and the renderer were ready */
    double time;
    int width, height;      /* 0: mode default */
    float yaw, pitch, dist; /* --camera */
    float speed;
    int up_axis;
    int print_joints;
    skv_draw_options draw;
} skv_options;

/* Everything the window callbacks change. */
typedef struct skv_app {
    skv_scene scene;
    skv_options *opt;
    float yaw, pitch, dist;
    int quit;
} skv_app;

static void skv_usage(FILE *f)
{
    fprintf(f, "usage: player PACK [options]\n"
               "\n"
               "Plays a skelconv pack: its meshes skinned and textured, standing on a\n"
               "checkered floor with planar shadows, or its skeleton for motion-only packs.\n"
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
               "  --cpu-skinning          skin on the CPU (skr_skin_job) instead of the GPU\n"
               "  --no-shadow             start with shadows off\n"
               "  --skeleton              start with the skeleton overlay on\n"
               "  --wireframe             start in wireframe\n"
               "  --up y|z                the model's up axis (default: guessed from bounds)\n"
               "  --size WxH              window or image size (default 1280x720 window,\n"
               "                          640x480 screenshot, 320x240 per contact-sheet cell)\n"
               "  -h, --help              this text\n"
               "\n"
               "headless (no window shown; needs a display, e.g. xvfb-run):\n"
               "  --screenshot OUT.png    render one frame at --time and write a PNG\n"
               "  --contact-sheet OUT.png render --frames frames spread over the clip into\n"
               "                          a grid, left to right, top to bottom\n"
               "  --frames N              cells of the contact sheet (default 9); without\n"
               "                          --screenshot/--contact-sheet: smoke mode, render N\n"
               "                          frames at 30 frames per second offscreen, crossfading\n"
               "                          to the next clip every second, and exit\n"
               "  --bench-frames N        time N frames offscreen (update, draw, glFinish; 30\n"
               "                          frames per second of clip time, no crossfades) and\n"
               "                          print the mean and median frame time and the time\n"
               "                          from start-up to the first finished frame; with\n"
               "                          --cpu-skinning, of CPU skinning\n"
               "  --no-model              draw the floor only (a reference image)\n"
               "  --print-joints          with --screenshot: print every joint's world\n"
               "                          position and pixel position in the image\n"
               "\n"
               "keys:\n"
               "  UP / DOWN     move towards / away from the character\n"
               "  LEFT / RIGHT  orbit around the character\n"
               "  SPACE / X     move the camera up / down\n"
               "  1 .. 9        switch to clip 1 .. 9 (crossfade)\n"
               "  P             pause / resume\n"
               "  + / -         playback speed up / down\n"
               "  S             shadows on / off\n"
               "  B             skeleton overlay on / off\n"
               "  W             wireframe on / off\n"
               "  C             CPU / GPU skinning\n"
               "  R             reset camera, speed and position\n"
               "  ESC           quit\n");
}

static int skv_parse_int(const char *s, int *out)
{
    char *end = NULL;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < 0 || v > 1000000)
        return -1;
    *out = (int)v;
    return 0;
}

static int skv_parse_args(int argc, char **argv, skv_options *o)
{
    memset(o, 0, sizeof(*o));
    o->yaw = 30.0f;
    o->pitch = 15.0f;
    o->dist = 1.0f;
    o->draw.shadow = 1;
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
            exit(0);
        } else if (!strcmp(a, "--screenshot")) {
            SKV_NEED_VALUE();
            o->screenshot = v;
        } else if (!strcmp(a, "--contact-sheet")) {
            SKV_NEED_VALUE();
            o->contact_sheet = v;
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
            if (!strcmp(v, "y") || !strcmp(v, "Y"))
                o->up_axis = 1;
            else if (!strcmp(v, "z") || !strcmp(v, "Z"))
                o->up_axis = 2;
            else {
                fprintf(stderr, "player: error: --up wants y or z, not '%s'\n", v);
                return -1;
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
    if (o->screenshot && o->contact_sheet) {
        fprintf(stderr, "player: error: use --screenshot or --contact-sheet, not both\n");
        return -1;
    }
    if (o->bench_frames && (o->screenshot || o->contact_sheet || o->frames)) {
        fprintf(stderr, "player: error: --bench-frames is a mode of its own; drop --screenshot, "
                        "--contact-sheet and --frames\n");
        return -1;
    }
    if (o->print_joints && !o->screenshot) {
        fprintf(stderr, "player: error: --print-joints needs --screenshot\n");
        return -1;
    }
    return 0;
}

static skr_pack *skv_load_pack(const char *path)
{
    skr_load_report report;
    memset(&report, 0, sizeof(report));
    const skr_load_desc desc = {.report = &report};
    skr_pack *pack = NULL;
    const skr_result r = skr_pack_load_file(path, &desc, &pack);
    if (r == SKR_OK)
        return pack;
    fprintf(stderr, "player: error: %s: %s", path, skr_result_str(r));
    if (report.section_tag) {
        char tag[5];
        skr_tag_str(report.section_tag, tag);
        fprintf(stderr, " (section %s, offset %llu)", tag, (unsigned long long)report.offset);
    } else if (r != SKR_ERR_IO && r != SKR_ERR_OUT_OF_MEMORY) {
        fprintf(stderr, " (offset %llu)", (unsigned long long)report.offset);
    }
    if (r == SKR_ERR_VERSION_TOO_NEW || r == SKR_ERR_VERSION_TOO_OLD)
        fprintf(stderr, " (file version %u.%u, this player reads %u.x)", report.file_major,
                report.file_minor, (unsigned)SKP_VERSION_MAJOR);
    fprintf(stderr, "\n");
    return NULL;
}

static int skv_select_clip(const skr_pack *pack, const char *path, const char *want)
{
    if (!want)
        return pack->clip_count > 0 ? 0 : -1;
    const int32_t by_name = skr_pack_find_clip(pack, want);
    if (by_name >= 0)
        return by_name;
    int index = 0;
    if (skv_parse_int(want, &index) == 0 && (uint32_t)index < pack->clip_count)
        return index;
    fprintf(stderr, "player: error: %s: no clip '%s'; the pack has %u clip%s", path, want,
            pack->clip_count, pack->clip_count == 1 ? "" : "s");
    for (uint32_t c = 0; c < pack->clip_count && c < 20; ++c)
        fprintf(stderr, "%s%u '%s'", c ? ", " : ": ", c, pack->clips[c].name);
    fprintf(stderr, "\n");
    return -2;
}

static const char *skv_glfw_error(void)
{
    const char *desc = NULL;
    glfwGetError(&desc);
    return desc ? desc : "no details";
}

/* A 3.3 core context; visible or not. */
static GLFWwindow *skv_open_window(int width, int height, int visible, const char *title)
{
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    glfwWindowHint(GLFW_STENCIL_BITS, 8);
    glfwWindowHint(GLFW_SAMPLES, visible ? SKV_MSAA_SAMPLES : 0);
    return glfwCreateWindow(width, height, title, NULL, NULL);
}

/* ---- offscreen target ------------------------------------------------- */

typedef struct skv_target {
    GLuint msaa_fbo, msaa_color, msaa_depth;
    GLuint fbo, color, depth;
    int width, height, samples;
} skv_target;

static void skv_target_free(const skv_gl *gl, skv_target *t)
{
    const GLuint fbos[2] = {t->msaa_fbo, t->fbo};
    const GLuint rbs[4] = {t->msaa_color, t->msaa_depth, t->color, t->depth};
    gl->DeleteFramebuffers(2, fbos);
    gl->DeleteRenderbuffers(4, rbs);
    memset(t, 0, sizeof(*t));
}

static int skv_make_fbo(const skv_gl *gl, int w, int h, int samples, GLuint *fbo, GLuint *color,
                        GLuint *depth)
{
    gl->GenFramebuffers(1, fbo);
    gl->BindFramebuffer(GL_FRAMEBUFFER, *fbo);
    gl->GenRenderbuffers(1, color);
    gl->BindRenderbuffer(GL_RENDERBUFFER, *color);
    gl->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
    gl->GenRenderbuffers(1, depth);
    gl->BindRenderbuffer(GL_RENDERBUFFER, *depth);
    gl->RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                                *depth);
    return gl->CheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE ? 0 : -1;
}

static int skv_target_init(const skv_gl *gl, skv_target *t, int w, int h)
{
    memset(t, 0, sizeof(*t));
    t->width = w;
    t->height = h;
    if (skv_make_fbo(gl, w, h, 0, &t->fbo, &t->color, &t->depth) != 0) {
        skv_target_free(gl, t);
        return -1;
    }
    /* Multisampling smooths silhouettes; without it, draw into the plain
     * target directly. */
    if (skv_make_fbo(gl, w, h, SKV_MSAA_SAMPLES, &t->msaa_fbo, &t->msaa_color, &t->msaa_depth) ==
        0) {
        t->samples = SKV_MSAA_SAMPLES;
    } else {
        const GLuint fbo = t->msaa_fbo;
        const GLuint rbs[2] = {t->msaa_color, t->msaa_depth};
        gl->DeleteFramebuffers(1, &fbo);
        gl->DeleteRenderbuffers(2, rbs);
        t->msaa_fbo = t->msaa_color = t->msaa_depth = 0;
    }
    gl->GetError();
    gl->BindFramebuffer(GL_FRAMEBUFFER, t->msaa_fbo ? t->msaa_fbo : t->fbo);
    return 0;
}

/* Read the last frame as RGB rows, top row first, into rgb (w * h * 3). */
static void skv_target_read(const skv_gl *gl, const skv_target *t, unsigned char *rgba,
                            unsigned char *rgb, int stride, int x0, int y0)
{
    if (t->msaa_fbo) {
        gl->BindFramebuffer(GL_READ_FRAMEBUFFER, t->msaa_fbo);
        gl->BindFramebuffer(GL_DRAW_FRAMEBUFFER, t->fbo);
        gl->BlitFramebuffer(0, 0, t->width, t->height, 0, 0, t->width, t->height,
                            GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    gl->BindFramebuffer(GL_READ_FRAMEBUFFER, t->fbo);
    gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl->ReadPixels(0, 0, t->width, t->height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    gl->BindFramebuffer(GL_FRAMEBUFFER, t->msaa_fbo ? t->msaa_fbo : t->fbo);
    /* GL's rows start at the bottom; PNG's at the top. */
    for (int y = 0; y < t->height; ++y) {
        const unsigned char *src = rgba + (size_t)(t->height - 1 - y) * t->width * 4;
        unsigned char *dst = rgb + (size_t)(y0 + y) * stride + (size_t)x0 * 3;
        for (int x = 0; x < t->width; ++x) {
            dst[3 * x + 0] = src[4 * x + 0];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
        }
    }
}

/* Write through a temporary name in the same directory and rename, so a
 * reader never sees half a PNG and a failure leaves nothing behind. */
static int skv_write_png(const char *path, int w, int h, const unsigned char *rgb)
{
    const size_t n = strlen(path) + 32;
    char *tmp = malloc(n);
    if (!tmp) {
        fprintf(stderr, "player: error: %s: out of memory\n", path);
        return -1;
    }
    snprintf(tmp, n, "%s.tmp-%ld", path, (long)getpid());
    if (!stbi_write_png(tmp, w, h, 3, rgb, w * 3)) {
        fprintf(stderr, "player: error: %s: cannot write the image (%s)\n", path,
                strerror(errno ? errno : EIO));
        remove(tmp);
        free(tmp);
        return -1;
    }
    if (rename(tmp, path) != 0) {
        fprintf(stderr, "player: error: %s: cannot rename %s into place: %s\n", path, tmp,
                strerror(errno));
        remove(tmp);
        free(tmp);
        return -1;
    }
    free(tmp);
    return 0;
}

/* ---- camera ------------------------------------------------------------ */

static void skv_place_camera(const skv_scene *scene, float yaw, float pitch, float dist,
                             skv_camera *cam)
{
    const float front = atan2f(scene->forward[0], scene->forward[2]) * 180.0f / 3.14159265f;
    const float fit = skv_camera_fit_distance(scene->radius, SKV_FOV_Y);
    cam->yaw = front + yaw;
    cam->pitch = pitch;
    cam->distance = fit * dist;
    memcpy(cam->target, scene->focus, sizeof(cam->target));
    cam->fov_y = SKV_FOV_Y;
    cam->near_z = 0.01f * scene->radius;
    if (cam->near_z > 0.25f * cam->distance)
        cam->near_z = 0.25f * cam->distance;
    cam->far_z = 4.0f * (cam->distance + 2.0f * scene->floor_half);
}

/* ---- headless ---------------------------------------------------------- */

static double skv_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int skv_cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int skv_render_frame(skv_renderer *r, skv_scene *scene, const skv_options *o, int w, int h,
                            skv_camera *cam)
{
    const skr_result res = skv_scene_update(scene);
    if (res != SKR_OK) {
        fprintf(stderr, "player: error: %s: posing the character failed: %s\n", o->pack_path,
                skr_result_str(res));
        return -1;
    }
    skv_place_camera(scene, o->yaw, o->pitch, o->dist, cam);
    const skr_result dr = skv_renderer_draw(r, scene, cam, w, h, &o->draw);
    if (dr != SKR_OK) {
        fprintf(stderr, "player: error: %s: skinning failed: %s\n", o->pack_path,
                skr_result_str(dr));
        return -1;
    }
    return 0;
}

static void skv_print_joints(const skv_scene *scene, const skv_camera *cam, int w, int h)
{
    float vp[16];
    skv_camera_view_projection(cam, (float)w / (float)h, vp);
    for (uint32_t j = 0; j < scene->joint_count; ++j) {
        float p[3], px[3] = {-1, -1, -1};
        skv_scene_joint_world(scene, j, p);
        const int front = skv_camera_project(vp, p, w, h, px);
        printf("joint %u %s world %.6g %.6g %.6g pixel %.2f %.2f%s\n", j,
               scene->pack->joints[j].name, p[0], p[1], p[2], px[0], px[1], front ? "" : " behind");
    }
}

/* --bench-frames: each frame is posing, drawing and glFinish(), so the
 * figure is the time the frame takes to be finished, not to be queued. */
static int skv_run_bench(skv_renderer *r, skv_scene *scene, const skv_gl *gl, const skv_options *o,
                         const skv_target *target)
{
    const int frames = o->bench_frames;
    assert(frames >= 1); /* skv_parse_args allows 1..100000 */
    double *ms = malloc(sizeof(double) * (size_t)frames);
    if (!ms) {
        fprintf(stderr, "player: error: out of memory\n");
        return 1;
    }
    const char *renderer = (const char *)gl->GetString(GL_RENDERER);
    if (!renderer)
        renderer = "unknown";
    /* Mesa's software rasterisers, as Xvfb gives them: frame times measure
     * the CPU drawing pixels, not a GPU. */
    const int software = strstr(renderer, "llvmpipe") || strstr(renderer, "softpipe") ||
                         strstr(renderer, "Software") || strstr(renderer, "software");
    skv_camera cam;
    double first_frame = 0.0;
    skv_scene_seek(scene, o->time);
    int status = 0;
    for (int f = 0; f < frames && !status; ++f) {
        const double t0 = skv_now_s();
        status = skv_render_frame(r, scene, o, target->width, target->height, &cam) ? 1 : 0;
        gl->Finish();
        const double t1 = skv_now_s();
        if (f == 0)
            first_frame = t1 - o->start_s;
        ms[f] = (t1 - t0) * 1e3;
        skv_scene_advance(scene, 1.0 / 30.0);
    }
    if (!status && gl->GetError() != GL_NO_ERROR) {
        fprintf(stderr, "player: error: OpenGL reported an error while drawing\n");
        status = 1;
    }
    if (!status) {
        double sum = 0.0;
        for (int f = 0; f < frames; ++f)
            sum += ms[f];
        const double first = ms[0];
        qsort(ms, (size_t)frames, sizeof(double), skv_cmp_double);
        const double median =
            frames % 2 ? ms[frames / 2] : 0.5 * (ms[frames / 2 - 1] + ms[frames / 2]);
        printf("player bench: %s, %dx%d offscreen%s, %s skinning, %d frames\n", o->pack_path,
               target->width, target->height, target->samples ? " (4x MSAA)" : "",
               o->draw.cpu_skinning ? "CPU (skr_skin_job)" : "GPU", frames);
        printf("  GL renderer: %s%s\n", renderer,
               software ? " -- a software rasteriser: frame times are CPU time spent drawing "
                          "pixels, not GPU time"
                        : "");
        printf("  start-up to first frame: %8.2f ms  (main() entry to the first frame finished: "
               "pack load and scene %.2f ms, GL context, shaders and textures %.2f ms, "
               "offscreen target and first frame %.2f ms)\n",
               first_frame * 1e3, (o->loaded_s - o->start_s) * 1e3,
               (o->ready_s - o->loaded_s) * 1e3, (first_frame - (o->ready_s - o->start_s)) * 1e3);
        printf("  frame time:  mean %.3f ms, median %.3f ms, min %.3f ms, max %.3f ms, "
               "first %.3f ms  (pose + draw + glFinish)\n",
               sum / frames, median, ms[0], ms[frames - 1], first);
    }
    free(ms);
    return status;
}

static int skv_run_headless(skv_renderer *r, skv_scene *scene, const skv_gl *gl,
                            const skv_options *o)
{
    const int sheet = o->contact_sheet != NULL;
    const int w = o->width ? o->width : sheet ? 320 : 640;
    const int h = o->height ? o->height : sheet ? 240 : 480;
    skv_target target;
    if (skv_target_init(gl, &target, w, h) != 0) {
        fprintf(stderr, "player: error: cannot create a %dx%d offscreen framebuffer\n", w, h);
        return 1;
    }
    const int cells = sheet ? (o->frames ? o->frames : 9) : 1;
    const int cols = sheet ? (int)ceil(sqrt((double)cells)) : 1;
    const int rows = (cells + cols - 1) / cols;
    const int out_w = w * cols, out_h = h * rows;
    unsigned char *rgba = malloc((size_t)w * h * 4);
    unsigned char *rgb = calloc((size_t)out_w * out_h, 3);
    int status = 0;
    if (!rgba || !rgb) {
        fprintf(stderr, "player: error: out of memory for a %dx%d image\n", out_w, out_h);
        status = 1;
    }
    if (!status) {
        const skr_pack *pack = scene->pack;
        printf("player: %s: %u mesh%s, %u/%u texture%s decoded, %u joint%s, ", o->pack_path,
               pack->mesh_count, pack->mesh_count == 1 ? "" : "es", r->textures_decoded,
               pack->texture_count, pack->texture_count == 1 ? "" : "s", pack->joint_count,
               pack->joint_count == 1 ? "" : "s");
        if (scene->clip >= 0)
            printf("clip %d '%s' of %u%s\n", scene->clip, pack->clips[scene->clip].name,
                   pack->clip_count, skv_scene_clip_travels(scene, scene->clip) ? ", travels" : "");
        else
            printf("no clips\n");
    }
    skv_camera cam;
    if (!status && o->bench_frames) {
        status = skv_run_bench(r, scene, gl, o, &target);
    } else if (!status && !o->screenshot && !sheet) {
        /* Smoke mode: real frames, as the window loop would run them. */
        const int frames = o->frames ? o->frames : 60;
        skv_scene_seek(scene, o->time);
        for (int f = 0; f < frames && !status; ++f) {
            /* Every second, crossfade to the next clip, as the number keys do. */
            if (f > 0 && f % 30 == 0 && scene->pack->clip_count > 1)
                skv_scene_play(scene, scene->clip + 1, 1);
            status = skv_render_frame(r, scene, o, w, h, &cam) ? 1 : 0;
            skv_scene_advance(scene, 1.0 / 30.0);
        }
        if (!status)
            skv_target_read(gl, &target, rgba, rgb, w * 3, 0, 0);
        if (!status && gl->GetError() != GL_NO_ERROR) {
            fprintf(stderr, "player: error: OpenGL reported an error while drawing\n");
            status = 1;
        }
        if (!status)
            printf("player: %s: %d frame%s drawn\n", o->pack_path, frames, frames == 1 ? "" : "s");
    }
    for (int c = 0; !status && (o->screenshot || sheet) && c < cells; ++c) {
        double t = o->time;
        if (sheet && scene->clip >= 0)
            t = scene->pack->clips[scene->clip].duration * (double)c / cells;
        skv_scene_seek(scene, t);
        if (skv_render_frame(r, scene, o, w, h, &cam) != 0) {
            status = 1;
            break;
        }
        skv_target_read(gl, &target, rgba, rgb, out_w * 3, (c % cols) * w, (c / cols) * h);
        if (o->print_joints)
            skv_print_joints(scene, &cam, w, h);
    }
    if (!status && (o->screenshot || sheet)) {
        if (gl->GetError() != GL_NO_ERROR) {
            fprintf(stderr, "player: error: OpenGL reported an error while drawing\n");
            status = 1;
        } else if (skv_write_png(sheet ? o->contact_sheet : o->screenshot, out_w, out_h, rgb)) {
            status = 1;
        }
    }
    free(rgba);
    free(rgb);
    skv_target_free(gl, &target);
    return status;
}

/* ---- window ------------------------------------------------------------ */

static void skv_key(GLFWwindow *window, int key, int scancode, int action, int mods)
{
    (void)scancode;
    (void)mods;
    skv_app *app = glfwGetWindowUserPointer(window);
    if (action != GLFW_PRESS && action != GLFW_REPEAT)
        return;
    skv_scene *s = &app->scene;
    skv_draw_options *d = &app->opt->draw;
    if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && action == GLFW_PRESS) {
        const int clip = key - GLFW_KEY_1;
        if ((uint32_t)clip < s->pack->clip_count)
            skv_scene_play(s, clip, 1);
        return;
    }
    switch (key) {
    case GLFW_KEY_ESCAPE:
        app->quit = 1;
        break;
    case GLFW_KEY_P:
        s->paused = !s->paused;
        break;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
        if (s->playback_speed < 16.0f)
            s->playback_speed *= 1.25f;
        break;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
        if (s->playback_speed > 1.0f / 16.0f)
            s->playback_speed /= 1.25f;
        break;
    case GLFW_KEY_S:
        d->shadow = !d->shadow;
        break;
    case GLFW_KEY_B:
        d->skeleton = !d->skeleton;
        break;
    case GLFW_KEY_W:
        d->wireframe = !d->wireframe;
        break;
    case GLFW_KEY_C:
        d->cpu_skinning = !d->cpu_skinning;
        break;
    case GLFW_KEY_R:
        app->yaw = app->opt->yaw;
        app->pitch = app->opt->pitch;
        app->dist = app->opt->dist;
        s->playback_speed = 1.0f;
        s->position[0] = s->position[2] = 0.0f;
        break;
    default:
        break;
    }
}

static const char *skv_basename(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

static void skv_title(GLFWwindow *window, const skv_scene *s, const char *path)
{
    char title[512];
    if (s->clip < 0) {
        snprintf(title, sizeof(title), "player - %s - no clips", skv_basename(path));
    } else {
        const skr_clip *c = &s->pack->clips[s->clip];
        snprintf(title, sizeof(title), "player - %s - [%d/%u] %s - %.2f / %.2f s - x%.2f%s",
                 skv_basename(path), s->clip + 1, s->pack->clip_count, c->name, s->time,
                 c->duration, s->playback_speed, s->paused ? " - paused" : "");
    }
    glfwSetWindowTitle(window, title);
}

static int skv_run_window(GLFWwindow *window, skv_renderer *r, skv_app *app)
{
    skv_scene *s = &app->scene;
    double last = glfwGetTime(), last_title = -1.0;
    glfwSwapInterval(1);
    while (!app->quit && !glfwWindowShouldClose(window)) {
        glfwPollEvents();
        const double now = glfwGetTime();
        double dt = now - last;
        last = now;
        if (dt > 0.1)
            dt = 0.1; /* after a stall, do not jump */
        const float fdt = (float)dt;
        if (glfwGetKey(window, GLFW_KEY_LEFT) == GLFW_PRESS)
            app->yaw -= 90.0f * fdt;
        if (glfwGetKey(window, GLFW_KEY_RIGHT) == GLFW_PRESS)
            app->yaw += 90.0f * fdt;
        if (glfwGetKey(window, GLFW_KEY_UP) == GLFW_PRESS)
            app->dist *= expf(-1.0f * fdt);
        if (glfwGetKey(window, GLFW_KEY_DOWN) == GLFW_PRESS)
            app->dist *= expf(1.0f * fdt);
        if (glfwGetKey(window, GLFW_KEY_SPACE) == GLFW_PRESS)
            app->pitch += 45.0f * fdt;
        if (glfwGetKey(window, GLFW_KEY_X) == GLFW_PRESS)
            app->pitch -= 45.0f * fdt;
        if (app->pitch > 85.0f)
            app->pitch = 85.0f;
        if (app->pitch < -20.0f)
            app->pitch = -20.0f;
        if (app->dist < 0.1f)
            app->dist = 0.1f;
        if (app->dist > 20.0f)
            app->dist = 20.0f;

        skv_scene_advance(s, dt);
        const skr_result res = skv_scene_update(s);
        if (res != SKR_OK) {
            fprintf(stderr, "player: error: %s: posing the character failed: %s\n",
                    app->opt->pack_path, skr_result_str(res));
            return 1;
        }
        int w = 0, h = 0;
        glfwGetFramebufferSize(window, &w, &h);
        if (w > 0 && h > 0) {
            skv_camera cam;
            skv_place_camera(s, app->yaw, app->pitch, app->dist, &cam);
            const skr_result dr = skv_renderer_draw(r, s, &cam, w, h, &app->opt->draw);
            if (dr != SKR_OK) {
                fprintf(stderr, "player: error: %s: skinning failed: %s\n", app->opt->pack_path,
                        skr_result_str(dr));
                return 1;
            }
        }
        glfwSwapBuffers(window);
        if (now - last_title > 0.1) {
            skv_title(window, s, app->opt->pack_path);
            last_title = now;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    const double start = skv_now_s();
    skv_options opt;
    if (skv_parse_args(argc, argv, &opt) != 0)
        return 2;
    opt.start_s = start;

    /* The pack first: a bad file is reported the same with or without GL. */
    skr_pack *pack = skv_load_pack(opt.pack_path);
    if (!pack)
        return 1;
    const int clip = skv_select_clip(pack, opt.pack_path, opt.clip);
    if (clip == -2) {
        skr_pack_free(pack);
        return 1;
    }
    if (pack->mesh_count == 0 && pack->joint_count == 0) {
        fprintf(stderr, "player: error: %s: the pack has neither meshes nor joints to show\n",
                opt.pack_path);
        skr_pack_free(pack);
        return 1;
    }

    skv_app app;
    memset(&app, 0, sizeof(app));
    app.opt = &opt;
    const skv_scene_desc scene_desc = {.speed = opt.speed, .up_axis = opt.up_axis};
    if (skv_scene_init(&app.scene, pack, &scene_desc) != 0) {
        fprintf(stderr, "player: error: %s: out of memory\n", opt.pack_path);
        skr_pack_free(pack);
        return 1;
    }
    if (clip >= 0)
        skv_scene_play(&app.scene, clip, 0);
    opt.loaded_s = skv_now_s();

    const int headless = opt.screenshot || opt.contact_sheet || opt.frames || opt.bench_frames;
    if (!glfwInit()) {
        fprintf(stderr,
                "player: error: OpenGL is not available: GLFW cannot start (%s); "
                "for headless use run under xvfb-run\n",
                skv_glfw_error());
        skv_scene_free(&app.scene);
        skr_pack_free(pack);
        return 1;
    }
    const int win_w = opt.width ? opt.width : 1280, win_h = opt.height ? opt.height : 720;
    GLFWwindow *window =
        skv_open_window(headless ? 64 : win_w, headless ? 64 : win_h, !headless, "player");
    if (!window) {
        fprintf(stderr, "player: error: cannot create an OpenGL 3.3 core context (%s)\n",
                skv_glfw_error());
        glfwTerminate();
        skv_scene_free(&app.scene);
        skr_pack_free(pack);
        return 1;
    }
    glfwMakeContextCurrent(window);

    int status = 0;
    skv_gl gl;
    const char *missing = NULL;
    if (skv_gl_load(&gl, glfwGetProcAddress, &missing) != 0) {
        fprintf(stderr, "player: error: the OpenGL driver lacks %s\n", missing);
        status = 1;
    }
    skv_renderer renderer;
    memset(&renderer, 0, sizeof(renderer));
    if (!status) {
        char err[1200];
        if (skv_renderer_init(&renderer, &gl, pack, &app.scene, opt.pack_path, err, sizeof(err)) !=
            0) {
            fprintf(stderr, "player: error: %s: %s\n", opt.pack_path, err);
            status = 1;
        }
    }
    if (!status) {
        opt.ready_s = skv_now_s();
        if (headless) {
            status = skv_run_headless(&renderer, &app.scene, &gl, &opt);
        } else {
            app.yaw = opt.yaw;
            app.pitch = opt.pitch;
            app.dist = opt.dist;
            skv_scene_seek(&app.scene, opt.time);
            glfwSetWindowUserPointer(window, &app);
            glfwSetKeyCallback(window, skv_key);
            status = skv_run_window(window, &renderer, &app);
        }
        skv_renderer_free(&renderer);
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    skv_scene_free(&app.scene);
    skr_pack_free(pack);
    return status;
}
