/* skv_app.c - key actions and frames; see skv_app.h. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */

#include "skv_app.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

int skv_app_key_for_char(char c)
{
    const int u = toupper((unsigned char)c);
    if (u >= 'A' && u <= 'Z')
        return GLFW_KEY_A + (u - 'A');
    if (u >= '0' && u <= '9')
        return GLFW_KEY_0 + (u - '0');
    switch (u) {
    case ',':
        return GLFW_KEY_COMMA;
    case '.':
        return GLFW_KEY_PERIOD;
    case '[':
        return GLFW_KEY_LEFT_BRACKET;
    case ']':
        return GLFW_KEY_RIGHT_BRACKET;
    case '+':
        return GLFW_KEY_KP_ADD;
    case '=':
        return GLFW_KEY_EQUAL;
    case '-':
        return GLFW_KEY_MINUS;
    default:
        return -1;
    }
}

void skv_app_key(skv_app *app, int key)
{
    skv_scene *s = &app->scene;
    skv_draw_options *d = &app->opt->draw;
    if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9) {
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
    case GLFW_KEY_COMMA:
        skv_scene_step_samples(s, -1);
        break;
    case GLFW_KEY_PERIOD:
        skv_scene_step_samples(s, 1);
        break;
    case GLFW_KEY_LEFT_BRACKET:
        skv_scene_scrub(s, -0.1);
        break;
    case GLFW_KEY_RIGHT_BRACKET:
        skv_scene_scrub(s, 0.1);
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
    case GLFW_KEY_Q:
        d->skinning = d->skinning == SKR_SKINNING_DUAL_QUATERNION ? SKR_SKINNING_LINEAR
                                                                  : SKR_SKINNING_DUAL_QUATERNION;
        break;
    case GLFW_KEY_H:
        app->hud = (skv_hud_mode)((app->hud + 1) % SKV_HUD_MODE_COUNT);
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

void skv_app_apply_keys(skv_app *app)
{
    for (int k = 0; k < app->opt->key_count; ++k)
        skv_app_key(app, app->opt->keys[k]);
}

double skv_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

#define SKV_FOV_Y 40.0f

void skv_app_camera(const skv_app *app, skv_camera *cam)
{
    const skv_scene *scene = &app->scene;
    const float front = atan2f(scene->forward[0], scene->forward[2]) * 180.0f / 3.14159265f;
    const float fit = skv_camera_fit_distance(scene->radius, SKV_FOV_Y);
    cam->yaw = front + app->yaw;
    cam->pitch = app->pitch;
    cam->distance = fit * app->dist;
    memcpy(cam->target, scene->focus, sizeof(cam->target));
    cam->fov_y = SKV_FOV_Y;
    cam->near_z = 0.01f * scene->radius;
    if (cam->near_z > 0.25f * cam->distance)
        cam->near_z = 0.25f * cam->distance;
    cam->far_z = 4.0f * (cam->distance + 2.0f * scene->floor_half);
}

int skv_app_frame(skv_app *app, skv_renderer *r, skv_text *text, int width, int height,
                  skv_camera *cam)
{
    const skr_result res = skv_scene_update(&app->scene);
    if (res != SKR_OK) {
        fprintf(stderr, "player: error: %s: posing the character failed: %s\n", app->opt->pack_path,
                skr_result_str(res));
        return -1;
    }
    skv_app_camera(app, cam);
    const skr_result dr = skv_renderer_draw(r, &app->scene, cam, width, height, &app->opt->draw);
    if (dr != SKR_OK) {
        fprintf(stderr, "player: error: %s: skinning failed: %s\n", app->opt->pack_path,
                skr_result_str(dr));
        return -1;
    }
    const skv_hud_state state = {&app->scene, &app->opt->draw, app->frame_ms};
    skv_hud_layout_panel(&app->layout, &state, app->hud, width, height);
    skv_hud_draw(text, &app->layout, width, height);
    return 0;
}
