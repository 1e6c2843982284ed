/* skv_hud.c - the HUD, key help and sheet labels; see skv_hud.h. */
#include "skv_hud.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

/* Margins and padding, in pixels at scale 1. */
#define SKV_HUD_MARGIN 6.0f
#define SKV_HUD_PAD 4.0f
/* The key column of the help, at scale 1. */
#define SKV_HUD_KEY_COLUMN 80.0f

static const char *const skv_hud_keys[][2] = {
    {"UP / DOWN", "move closer / farther"},
    {"LEFT / RIGHT", "orbit"},
    {"SPACE / X", "camera up / down"},
    {"1 .. 9", "play clip 1 .. 9 (crossfade)"},
    {"P", "pause / play"},
    {", / .", "pause, one sample back / on"},
    {"[ / ]", "pause, a tenth of the clip back / on"},
    {"+ / -", "playback speed"},
    {"Q", "linear / dual-quaternion skinning"},
    {"C", "CPU / GPU skinning"},
    {"S", "shadow"},
    {"B", "skeleton"},
    {"W", "wireframe"},
    {"H", "HUD, HUD and keys, nothing"},
    {"R", "reset camera, speed and place"},
    {"ESC", "quit"},
};

float skv_hud_scale(int width, int height)
{
    (void)width;
    return height >= 1080 ? 3.0f : height >= 720 ? 2.0f : 1.0f;
}

static void skv_hud_clear(skv_hud_layout *l, float scale)
{
    l->scale = scale;
    l->item_count = l->box_count = 0;
}

#if defined(__GNUC__) || defined(__clang__)
__attribute__((format(printf, 4, 5)))
#endif
static void
skv_hud_add(skv_hud_layout *l, float x, float y, const char *fmt, ...)
{
    if (l->item_count >= SKV_HUD_MAX_ITEMS)
        return;
    skv_hud_item *it = &l->items[l->item_count++];
    it->x = x;
    it->y = y;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(it->text, sizeof(it->text), fmt, ap);
    va_end(ap);
    /* clip names come from the pack: one line of printable ASCII */
    for (char *c = it->text; *c; ++c)
        if ((unsigned char)*c < 32 || (unsigned char)*c >= 127)
            *c = '?';
}

static void skv_hud_add_box(skv_hud_layout *l, float x, float y, float w, float h)
{
    if (l->box_count >= SKV_HUD_MAX_BOXES)
        return;
    const skv_hud_box b = {x, y, w, h};
    l->boxes[l->box_count++] = b;
}

/* A box around items first .. item_count - 1. */
static void skv_hud_box_items(skv_hud_layout *l, int first)
{
    float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int i = first; i < l->item_count; ++i) {
        const skv_hud_item *it = &l->items[i];
        x0 = fminf(x0, it->x);
        y0 = fminf(y0, it->y);
        x1 = fmaxf(x1, it->x + skv_text_width(it->text, l->scale));
        y1 = fmaxf(y1, it->y + skv_text_height(it->text, l->scale));
    }
    if (first >= l->item_count)
        return;
    const float pad = SKV_HUD_PAD * l->scale;
    skv_hud_add_box(l, x0 - pad, y0 - pad, x1 - x0 + 2 * pad, y1 - y0 + 2 * pad);
}

static const char *skv_hud_up_source(skv_up_source s)
{
    switch (s) {
    case SKV_UP_FROM_PACK:
        return "from the pack";
    case SKV_UP_FROM_OPTION:
        return "--up";
    default:
        return "guessed from the bounds";
    }
}

void skv_hud_layout_panel(skv_hud_layout *l, const skv_hud_state *state, skv_hud_mode mode,
                          int width, int height)
{
    const float s = skv_hud_scale(width, height);
    skv_hud_clear(l, s);
    if (mode == SKV_HUD_OFF)
        return;
    const skv_scene *scene = state->scene;
    const skr_pack *pack = scene->pack;
    const float x = (SKV_HUD_MARGIN + SKV_HUD_PAD) * s, line = SKV_TEXT_LINE_HEIGHT * s;
    float y = (SKV_HUD_MARGIN + SKV_HUD_PAD) * s;

    if (scene->clip >= 0) {
        const skr_clip *c = &pack->clips[scene->clip];
        skv_hud_add(l, x, y, "%s   clip %d of %u", c->name, scene->clip + 1, pack->clip_count);
        y += line;
        if (scene->paused)
            skv_hud_add(l, x, y, "%.2f / %.2f s   x%.2f   paused, sample %u of %u", scene->time,
                        c->duration, scene->playback_speed, skv_scene_sample_index(scene) + 1,
                        c->frame_count);
        else
            skv_hud_add(l, x, y, "%.2f / %.2f s   x%.2f   playing", scene->time, c->duration,
                        scene->playback_speed);
    } else {
        skv_hud_add(l, x, y, "no clips: the bind pose");
    }
    y += line;
    const int dq = state->draw->skinning == SKR_SKINNING_DUAL_QUATERNION;
    if (pack->mesh_count == 0 || scene->joint_count == 0)
        skv_hud_add(l, x, y, "skinning: none (%s)", pack->mesh_count ? "no joints" : "bones only");
    else
        skv_hud_add(l, x, y, "skinning: %s, %s", state->draw->cpu_skinning ? "CPU" : "GPU",
                    dq ? "dual quaternion" : "linear");
    y += line;
    if (state->frame_ms >= 0.0)
        skv_hud_add(l, x, y, "frame %.1f ms", state->frame_ms);
    else
        skv_hud_add(l, x, y, "frame -");
    y += line;
    const float speed = skv_scene_travel_speed(scene, scene->clip) * scene->metres_per_unit;
    if (skv_scene_clip_travels(scene, scene->clip))
        skv_hud_add(l, x, y, "travel %.2f m/s (root motion)", speed);
    else if (speed > 0.0f)
        skv_hud_add(l, x, y, "travel %.2f m/s (--speed)", speed);
    else
        skv_hud_add(l, x, y, "travel: in place");
    y += line;
    skv_hud_add(l, x, y, "up %s (%s)", skv_up_name(scene->up), skv_hud_up_source(scene->up_source));
    y += line;
    skv_hud_add(l, x, y, "H: %s", mode == SKV_HUD_WITH_KEYS ? "hide" : "keys");
    y += line;
    skv_hud_box_items(l, 0);

    if (mode != SKV_HUD_WITH_KEYS)
        return;
    y += 2.0f * SKV_HUD_PAD * s + SKV_HUD_MARGIN * s;
    const int first = l->item_count;
    for (size_t k = 0; k < sizeof(skv_hud_keys) / sizeof(skv_hud_keys[0]); ++k) {
        skv_hud_add(l, x, y, "%s", skv_hud_keys[k][0]);
        skv_hud_add(l, x + SKV_HUD_KEY_COLUMN * s, y, "%s", skv_hud_keys[k][1]);
        y += line;
    }
    skv_hud_box_items(l, first);
}

void skv_hud_layout_label(skv_hud_layout *l, const skv_scene *scene, int width, int height)
{
    const float s = skv_hud_scale(width, height);
    skv_hud_clear(l, s);
    const float x = (SKV_HUD_MARGIN + SKV_HUD_PAD) * s;
    const float y = (float)height - (SKV_HUD_MARGIN + SKV_HUD_PAD) * s - skv_text_height("A", s);
    if (scene->clip >= 0)
        skv_hud_add(l, x, y, "%s @ %.2f s", scene->pack->clips[scene->clip].name, scene->time);
    else
        skv_hud_add(l, x, y, "bind pose");
    skv_hud_box_items(l, 0);
}

void skv_hud_draw(skv_text *t, const skv_hud_layout *l, int width, int height)
{
    if (l->item_count == 0)
        return;
    static const float white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    static const float backing[4] = {0.0f, 0.0f, 0.0f, 0.6f};
    skv_text_begin(t, width, height, white, backing);
    for (int b = 0; b < l->box_count; ++b)
        skv_text_box(t, l->boxes[b].x, l->boxes[b].y, l->boxes[b].w, l->boxes[b].h);
    for (int i = 0; i < l->item_count; ++i)
        skv_text_print(t, l->items[i].x, l->items[i].y, l->scale, l->items[i].text);
    skv_text_flush(t);
}

void skv_hud_print(const skv_hud_layout *l, int x0, int y0, FILE *out)
{
    for (int i = 0; i < l->item_count; ++i)
        fprintf(out, "text %g %g %g %s\n", l->items[i].x + (float)x0, l->items[i].y + (float)y0,
                l->scale, l->items[i].text);
}
