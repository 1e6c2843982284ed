/* skv_headless.c - pictures and timings without a window; see
 * skv_headless.h. */
#define _POSIX_C_SOURCE 200809L /* getpid */

#include "skv_headless.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <stb/stb_image_write.h>

#include "skv_gif.h"
#include "skv_palette.h"

#define SKV_MSAA_SAMPLES 4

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
int skv_write_png(const char *path, int w, int h, const unsigned char *rgb)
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

static int skv_cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* --bench-frames: each frame is posing, drawing and glFinish(), so the
 * figure is the time the frame takes to be finished, not to be queued. */
static int skv_run_bench(skv_app *app, skv_renderer *r, skv_text *text, const skv_gl *gl,
                         const skv_target *target)
{
    skv_scene *scene = &app->scene;
    const skv_options *o = app->opt;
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
    skv_app_apply_keys(app);
    int status = 0;
    for (int f = 0; f < frames && !status; ++f) {
        const double t0 = skv_now_s();
        status = skv_app_frame(app, r, text, target->width, target->height, &cam) ? 1 : 0;
        gl->Finish();
        const double t1 = skv_now_s();
        if (f == 0)
            first_frame = t1 - o->start_s;
        ms[f] = (t1 - t0) * 1e3;
        app->frame_ms = ms[f];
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
        printf("player bench: %s, %dx%d offscreen%s, %s skinning (%s), %d frames\n", o->pack_path,
               target->width, target->height, target->samples ? " (4x MSAA)" : "",
               o->draw.cpu_skinning ? "CPU (skr_skin_job)" : "GPU",
               o->draw.skinning == SKR_SKINNING_DUAL_QUATERNION ? "dual quaternion" : "linear",
               frames);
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

/* One frame of the app at scene time t (seeking first unless t is NAN),
 * drawn and read into rgb at cell (x0, y0) of a stride-wide picture, with
 * the frame's time kept for the next HUD; the cell's label when asked. */
static int skv_shoot(skv_app *app, skv_renderer *r, skv_text *text, const skv_gl *gl,
                     const skv_target *target, unsigned char *rgba, unsigned char *rgb, int stride,
                     int x0, int y0, int label, skv_camera *cam)
{
    const int w = target->width, h = target->height;
    const double t0 = skv_now_s();
    if (skv_app_frame(app, r, text, w, h, cam) != 0)
        return -1;
    skv_hud_layout lab;
    lab.item_count = 0;
    if (label) {
        skv_hud_layout_label(&lab, &app->scene, w, h);
        skv_hud_draw(text, &lab, w, h);
    }
    /* the frame's time includes reading it back, which waits for it */
    skv_target_read(gl, target, rgba, rgb, stride, x0, y0);
    app->frame_ms = (skv_now_s() - t0) * 1e3;
    if (app->opt->print_text) {
        skv_hud_print(&app->layout, x0, y0, stdout);
        skv_hud_print(&lab, x0, y0, stdout);
    }
    return 0;
}

static int skv_gl_failed(const skv_gl *gl)
{
    if (gl->GetError() == GL_NO_ERROR)
        return 0;
    fprintf(stderr, "player: error: OpenGL reported an error while drawing\n");
    return 1;
}

/* --gif: the frames' times are start + i * step; a first pass over them
 * builds the palette, a second writes them (rendering is deterministic,
 * so both passes see the same pictures, and no frame is kept). */
static int skv_run_gif(skv_app *app, skv_renderer *r, skv_text *text, const skv_gl *gl,
                       const skv_target *target, unsigned char *rgba, unsigned char *rgb)
{
    const skv_options *o = app->opt;
    skv_scene *scene = &app->scene;
    const int w = target->width, h = target->height;
    const double duration = scene->clip >= 0 ? scene->pack->clips[scene->clip].duration : 0.0;
    int frames = 1;
    double step = 1.0 / o->fps;
    if (o->seconds > 0.0) {
        frames = (int)lround(o->seconds * o->fps);
    } else if (duration > 0.0) {
        /* one loop, evenly: the last frame's successor is the first */
        frames = (int)lround(duration * o->fps);
        frames = frames < 1 ? 1 : frames;
        step = duration / frames;
    }
    if (frames < 1)
        frames = 1;
    skv_palette_hist *hist = calloc(1, sizeof(skv_palette_hist));
    uint8_t *table = malloc(SKV_PALETTE_BINS);
    uint8_t *indices = malloc((size_t)w * h);
    if (!hist || !table || !indices) {
        fprintf(stderr, "player: error: out of memory for a %dx%d GIF\n", w, h);
        free(hist);
        free(table);
        free(indices);
        return 1;
    }
    skv_camera cam;
    int status = 0;
    skv_scene_seek(scene, o->time);
    skv_app_apply_keys(app);
    const int print_text = app->opt->print_text;
    for (int pass = 0; pass < 2 && !status; ++pass) {
        unsigned char palette[256][3];
        int colors = 0;
        skv_gif gif;
        char err[512];
        if (pass == 1) {
            colors = skv_palette_build(hist, 255, palette);
            if (colors < 1) {
                fprintf(stderr, "player: error: out of memory for the GIF's palette\n");
                status = 1;
                break;
            }
            skv_palette_lookup((const unsigned char(*)[3])palette, colors, table);
            if (skv_gif_open(&gif, o->gif, w, h, (const unsigned char(*)[3])palette, colors, err,
                             sizeof(err)) != 0) {
                fprintf(stderr, "player: error: %s: %s\n", o->gif, err);
                status = 1;
                break;
            }
        }
        int shown_cs = 0;
        for (int f = 0; f < frames && !status; ++f) {
            skv_scene_seek(scene, o->time + f * step);
            /* the HUD's text is printed for the first written frame only */
            app->opt->print_text = print_text && pass == 1 && f == 0;
            if (skv_shoot(app, r, text, gl, target, rgba, rgb, w * 3, 0, 0, 0, &cam) != 0) {
                status = 1;
                break;
            }
            if (pass == 0) {
                skv_palette_hist_add(hist, rgb, (size_t)w * h);
                continue;
            }
            for (size_t i = 0; i < (size_t)w * h; ++i)
                indices[i] = table[skv_palette_bin(rgb + 3 * i)];
            /* whole hundredths, rounded so that the delays add up */
            const int until = (int)lround((f + 1) * step * 100.0);
            if (skv_gif_add(&gif, indices, until - shown_cs, err, sizeof(err)) != 0) {
                fprintf(stderr, "player: error: %s: %s\n", o->gif, err);
                status = 1;
            }
            shown_cs = until;
        }
        app->opt->print_text = print_text;
        if (pass == 1 && !status)
            status = skv_gl_failed(gl);
        if (pass == 1 && status)
            skv_gif_discard(&gif);
        if (pass == 1 && !status) {
            if (skv_gif_finish(&gif, err, sizeof(err)) != 0) {
                fprintf(stderr, "player: error: %s: %s\n", o->gif, err);
                status = 1;
            } else {
                printf("player: %s: %d frame%s of %dx%d, %.2f s at %.3g frames per second, %d "
                       "colours\n",
                       o->gif, frames, frames == 1 ? "" : "s", w, h, shown_cs / 100.0, 1.0 / step,
                       colors);
            }
        }
    }
    free(hist);
    free(table);
    free(indices);
    return status;
}

int skv_run_headless(skv_app *app, skv_renderer *r, skv_text *text, const skv_gl *gl)
{
    const skv_options *o = app->opt;
    skv_scene *scene = &app->scene;
    const int sheet = o->contact_sheet != NULL;
    const int small = sheet || o->gif;
    const int w = o->width ? o->width : small ? 320 : 640;
    const int h = o->height ? o->height : small ? 240 : 480;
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
    } else if (cells < cols * rows) {
        /* Cells past the last frame show the sky, not black. */
        const unsigned char sky[3] = {(unsigned char)(SKV_SKY_R * 255.0f + 0.5f),
                                      (unsigned char)(SKV_SKY_G * 255.0f + 0.5f),
                                      (unsigned char)(SKV_SKY_B * 255.0f + 0.5f)};
        for (size_t i = 0; i < (size_t)out_w * out_h; ++i)
            memcpy(rgb + 3 * i, sky, 3);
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
        status = skv_run_bench(app, r, text, gl, &target);
    } else if (!status && o->gif) {
        status = skv_run_gif(app, r, text, gl, &target, rgba, rgb);
    } else if (!status && !o->screenshot && !sheet) {
        /* Smoke mode: real frames, as the window loop would run them. */
        const int frames = o->frames ? o->frames : 60;
        skv_scene_seek(scene, o->time);
        skv_app_apply_keys(app);
        for (int f = 0; f < frames && !status; ++f) {
            /* Every second, crossfade to the next clip, as the number keys do. */
            if (f > 0 && f % 30 == 0 && scene->pack->clip_count > 1)
                skv_scene_play(scene, scene->clip + 1, 1);
            status = skv_app_frame(app, r, text, w, h, &cam) ? 1 : 0;
            skv_scene_advance(scene, 1.0 / 30.0);
        }
        if (!status)
            skv_target_read(gl, &target, rgba, rgb, w * 3, 0, 0);
        if (!status)
            status = skv_gl_failed(gl);
        if (!status)
            printf("player: %s: %d frame%s drawn\n", o->pack_path, frames, frames == 1 ? "" : "s");
    } else if (!status) {
        /* A screenshot at --time after --keys; a contact sheet's cells
         * spread over the clip (--keys' toggles carry over, each cell
         * seeks its own time). */
        skv_scene_seek(scene, o->time);
        skv_app_apply_keys(app);
        for (int c = 0; c < cells && !status; ++c) {
            if (sheet) {
                const double t =
                    scene->clip >= 0 ? scene->pack->clips[scene->clip].duration * c / cells : 0.0;
                skv_scene_seek(scene, t);
            }
            status = skv_shoot(app, r, text, gl, &target, rgba, rgb, out_w * 3, (c % cols) * w,
                               (c / cols) * h, sheet && o->labels, &cam)
                         ? 1
                         : 0;
            if (!status && o->print_joints)
                skv_print_joints(scene, &cam, w, h);
        }
        if (!status)
            status = skv_gl_failed(gl);
        if (!status && skv_write_png(sheet ? o->contact_sheet : o->screenshot, out_w, out_h, rgb))
            status = 1;
    }
    free(rgba);
    free(rgb);
    skv_target_free(gl, &target);
    return status;
}
