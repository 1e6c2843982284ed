/*
 * skv_main.c - the player: loads the pack, opens GL, and runs the window
 * (input, title, frames) or one of the headless modes (skv_headless.c).
 * The command line is skv_options.c; what keys do is skv_app.c.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "skr.h"
#include "skv_app.h"
#include "skv_gl.h"
#include "skv_headless.h"
#include "skv_options.h"
#include "skv_render.h"
#include "skv_scene.h"
#include "skv_text.h"

#define SKV_MSAA_SAMPLES 4
/* --window-shot: frames run before the one written */
#define SKV_WINDOW_SHOT_FRAMES 10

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
    else if (report.file_major == SKP_VERSION_MAJOR && report.file_minor > SKP_VERSION_MINOR)
        fprintf(stderr,
                " (file version %u.%u, newer than this player's %u.%u: a newer player "
                "may read it)",
                report.file_major, report.file_minor, (unsigned)SKP_VERSION_MAJOR,
                (unsigned)SKP_VERSION_MINOR);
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

static void skv_key(GLFWwindow *window, int key, int scancode, int action, int mods)
{
    (void)scancode;
    (void)mods;
    skv_app *app = glfwGetWindowUserPointer(window);
    /* clips switch on the press only; other keys repeat while held */
    if (action == GLFW_PRESS ||
        (action == GLFW_REPEAT && !(key >= GLFW_KEY_1 && key <= GLFW_KEY_9)))
        skv_app_key(app, key);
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

/* --window-shot: the frame in the window's back buffer, as a PNG. */
static int skv_window_shot(const skv_gl *gl, const char *path, int w, int h)
{
    unsigned char *rgba = malloc((size_t)w * h * 4), *rgb = malloc((size_t)w * h * 3);
    int status = 1;
    if (rgba && rgb) {
        gl->ReadBuffer(GL_BACK);
        gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl->ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                memcpy(rgb + ((size_t)y * w + x) * 3, rgba + ((size_t)(h - 1 - y) * w + x) * 4, 3);
        status = gl->GetError() != GL_NO_ERROR || skv_write_png(path, w, h, rgb) ? 1 : 0;
        if (status && gl->GetError() == GL_NO_ERROR)
            fprintf(stderr, "player: error: %s: cannot read the window\n", path);
    } else {
        fprintf(stderr, "player: error: out of memory for a %dx%d image\n", w, h);
    }
    free(rgba);
    free(rgb);
    return status;
}

static int skv_run_window(GLFWwindow *window, skv_renderer *r, skv_text *text, skv_app *app)
{
    skv_scene *s = &app->scene;
    double last = glfwGetTime(), last_title = -1.0;
    int shots = 0;
    glfwSwapInterval(1);
    while (!app->quit && !glfwWindowShouldClose(window)) {
        glfwPollEvents();
        const double now = glfwGetTime();
        double dt = now - last;
        last = now;
        app->frame_ms = dt * 1e3;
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
        int w = 0, h = 0;
        glfwGetFramebufferSize(window, &w, &h);
        if (w > 0 && h > 0) {
            skv_camera cam;
            if (skv_app_frame(app, r, text, w, h, &cam) != 0)
                return 1;
        }
        if (app->opt->window_shot && ++shots == SKV_WINDOW_SHOT_FRAMES) {
            if (app->opt->print_text)
                skv_hud_print(&app->layout, 0, 0, stdout);
            return skv_window_shot(r->gl, app->opt->window_shot, w, h);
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
    const int parsed = skv_parse_args(argc, argv, &opt);
    if (parsed != 0)
        return parsed > 0 ? 0 : 2;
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
    const skv_scene_desc scene_desc = {.speed = opt.speed, .up = opt.up};
    const char *bad_up = NULL;
    if (skv_scene_init(&app.scene, pack, &scene_desc, &bad_up) != 0) {
        fprintf(stderr, "player: error: %s: out of memory\n", opt.pack_path);
        skr_pack_free(pack);
        return 1;
    }
    if (bad_up)
        fprintf(stderr,
                "player: warning: %s: META up '%s' is none of +y -y +z -z +x -x; the up axis "
                "is guessed from the bounds (%s)\n",
                opt.pack_path, bad_up, skv_up_name(app.scene.up));
    if (clip >= 0)
        skv_scene_play(&app.scene, clip, 0);
    opt.loaded_s = skv_now_s();

    const int headless = skv_options_headless(&opt);
    app.yaw = opt.yaw;
    app.pitch = opt.pitch;
    app.dist = opt.dist;
    app.hud = headless && !opt.hud ? SKV_HUD_OFF : SKV_HUD_ON;
    app.frame_ms = -1.0;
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
    skv_text text;
    memset(&renderer, 0, sizeof(renderer));
    memset(&text, 0, sizeof(text));
    if (!status) {
        char err[1200];
        if (skv_renderer_init(&renderer, &gl, pack, &app.scene, opt.pack_path, err, sizeof(err)) !=
                0 ||
            skv_text_init(&text, &gl, err, sizeof(err)) != 0) {
            fprintf(stderr, "player: error: %s: %s\n", opt.pack_path, err);
            status = 1;
        }
    }
    if (!status) {
        opt.ready_s = skv_now_s();
        if (headless) {
            status = skv_run_headless(&app, &renderer, &text, &gl);
        } else {
            skv_scene_seek(&app.scene, opt.time);
            skv_app_apply_keys(&app);
            glfwSetWindowUserPointer(window, &app);
            glfwSetKeyCallback(window, skv_key);
            status = skv_run_window(window, &renderer, &text, &app);
        }
    }
    skv_text_free(&text);
    skv_renderer_free(&renderer);
    glfwDestroyWindow(window);
    glfwTerminate();
    skv_scene_free(&app.scene);
    skr_pack_free(pack);
    return status;
}
