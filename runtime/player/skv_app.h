/*
 * skv_app.h - the player's interactive state (the scene, the camera's
 * orbit, the HUD mode) and what each key does to it. The window's key
 * callback and --keys both go through skv_app_key(), so scripted key
 * presses test the same code a person's do.
 */
#ifndef SKV_APP_H
#define SKV_APP_H

#include "skv_camera.h"
#include "skv_hud.h"
#include "skv_options.h"
#include "skv_render.h"
#include "skv_scene.h"
#include "skv_text.h"

typedef struct skv_app {
    skv_scene scene;
    skv_options *opt; /* draw options live in opt->draw */
    float yaw, pitch, dist;
    skv_hud_mode hud;
    double frame_ms;       /* the last frame's time for the HUD; < 0: none yet */
    skv_hud_layout layout; /* the HUD of the last frame drawn */
    int quit;
} skv_app;

/* Seconds on a monotonic clock. */
double skv_now_s(void);

/* The camera for the app's orbit around the scene's focus. */
void skv_app_camera(const skv_app *app, skv_camera *cam);

/* One frame into the bound framebuffer (width x height): pose the scene,
 * draw it, then the HUD as app->hud says (laid out in app->layout).
 * Returns 0, or -1 after printing "player: error: ..." (posing or CPU
 * skinning failed). */
int skv_app_frame(skv_app *app, skv_renderer *r, skv_text *text, int width, int height,
                  skv_camera *cam);

/* The GLFW key code --keys takes a character for (letters in either case,
 * digits and , . [ ] + - =), or -1. */
int skv_app_key_for_char(char c);

/* One press of key (a GLFW key code). Keys without an action are ignored. */
void skv_app_key(skv_app *app, int key);

/* The presses --keys asked for, in order. */
void skv_app_apply_keys(skv_app *app);

#endif /* SKV_APP_H */
