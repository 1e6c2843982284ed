/*
 * skv_options.h - the player's command line: every option, its checks and
 * the --help text.
 */
#ifndef SKV_OPTIONS_H
#define SKV_OPTIONS_H

#include <stdio.h>

#include "skv_render.h"
#include "skv_scene.h"

#define SKV_MAX_KEYS 256

typedef struct skv_options {
    const char *pack_path;
    const char *screenshot;
    const char *contact_sheet;
    const char *gif;
    const char *window_shot; /* --window-shot: the window's tenth frame as a PNG, then quit */
    const char *clip;
    int frames;       /* contact-sheet cells, or smoke-mode frames */
    int bench_frames; /* --bench-frames: timed frames, 0 if not benchmarking */
    double seconds;   /* --seconds: GIF length, 0 for one loop of the clip */
    int fps;          /* --fps: GIF frames per second */
    double start_s;   /* skv_now_s() when main() began, */
    double loaded_s;  /* when the pack was loaded and the scene set up, */
    double ready_s;   /* when GL and the renderer were ready */
    double time;
    int width, height;      /* 0: mode default */
    float yaw, pitch, dist; /* --camera */
    float speed;
    skv_up up;
    int print_joints;
    int print_text;         /* --print-text: every HUD line and label drawn, with its place */
    int hud;                /* --hud: the HUD in pictures too */
    int labels;             /* contact-sheet labels (on unless --no-labels) */
    int keys[SKV_MAX_KEYS]; /* --keys, as GLFW key codes */
    int key_count;
    skv_draw_options draw;
} skv_options;

void skv_usage(FILE *f);

/* A decimal count 0..1000000 into *out; returns 0, or -1 (out untouched). */
int skv_parse_int(const char *s, int *out);

/* Fill o from argv. Returns 0; 1 after --help (printed to stdout); or -1
 * after printing "player: error: ..." to stderr. */
int skv_parse_args(int argc, char **argv, skv_options *o);

/* 1 when the options ask for pictures or timings instead of a window. */
int skv_options_headless(const skv_options *o);

#endif /* SKV_OPTIONS_H */
