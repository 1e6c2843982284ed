/*
 * skv_hud.h - what the player writes over its picture: the heads-up
 * display (clip, time, speed, pause and sample, skinning mode, frame time,
 * travel speed, up axis), the key help overlay, and contact-sheet labels
 * ("walk @ 0.73 s").
 *
 * Each is laid out first (skv_hud_layout: text items and the boxes behind
 * them, in pixels of one picture), then drawn with skv_text, or printed
 * (--print-text) so that tests know exactly what was written where.
 */
#ifndef SKV_HUD_H
#define SKV_HUD_H

#include <stdio.h>

#include "skv_render.h"
#include "skv_scene.h"
#include "skv_text.h"

/* What the HUD shows (skv_draw_options.hud); H steps through them. */
typedef enum skv_hud_mode {
    SKV_HUD_OFF = 0,
    SKV_HUD_ON,        /* the HUD */
    SKV_HUD_WITH_KEYS, /* the HUD and the key help */
    SKV_HUD_MODE_COUNT
} skv_hud_mode;

#define SKV_HUD_MAX_ITEMS 64
#define SKV_HUD_MAX_BOXES 4
#define SKV_HUD_ITEM_CHARS 96

typedef struct skv_hud_item {
    float x, y; /* top left, pixels */
    char text[SKV_HUD_ITEM_CHARS];
} skv_hud_item;

typedef struct skv_hud_box {
    float x, y, w, h;
} skv_hud_box;

typedef struct skv_hud_layout {
    float scale; /* of every item */
    int item_count, box_count;
    skv_hud_item items[SKV_HUD_MAX_ITEMS];
    skv_hud_box boxes[SKV_HUD_MAX_BOXES];
} skv_hud_layout;

/* The state the HUD describes. */
typedef struct skv_hud_state {
    const skv_scene *scene;
    const skv_draw_options *draw;
    double frame_ms; /* the last frame's time; < 0 when none was measured yet */
} skv_hud_state;

/* Text scale for a width x height picture: 1 up to 719 pixels high, 2 from
 * 720, 3 from 1080. */
float skv_hud_scale(int width, int height);

/* The HUD (and with SKV_HUD_WITH_KEYS the key help below it) in the top
 * left corner of a width x height picture; nothing for SKV_HUD_OFF. */
void skv_hud_layout_panel(skv_hud_layout *l, const skv_hud_state *state, skv_hud_mode mode,
                          int width, int height);

/* A contact-sheet cell's label, "CLIP @ T s", in its bottom left corner. */
void skv_hud_layout_label(skv_hud_layout *l, const skv_scene *scene, int width, int height);

/* Draw l over the bound framebuffer (width x height). */
void skv_hud_draw(skv_text *t, const skv_hud_layout *l, int width, int height);

/* One line per item, "text X Y SCALE TEXT", with x0, y0 added (the cell's
 * place in a contact sheet). */
void skv_hud_print(const skv_hud_layout *l, int x0, int y0, FILE *out);

#endif /* SKV_HUD_H */
