/*
 * test_player_text.h - checks that the player's pictures show the text it
 * says it drew (--print-text: "text X Y SCALE TEXT" per line), and only
 * there: each line is drawn again here with stb_easy_font, the font the
 * player uses, and the picture's pixels under the glyphs must be the
 * text's white, those between them the dark backing box. Header-only, on
 * top of test_player_common.h.
 */
#ifndef TEST_PLAYER_TEXT_H
#define TEST_PLAYER_TEXT_H

#include "test_player_common.h"

/* stb_easy_font's functions are static; the ones not called would warn. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#define TT_MAX_ITEMS 128

typedef struct tt_item {
    float x, y, scale;
    char text[128];
} tt_item;

typedef struct tt_items {
    int count;
    tt_item items[TT_MAX_ITEMS];
} tt_items;

/* The "text X Y SCALE TEXT" lines of a player's stdout. */
static inline void tt_parse(const char *out, tt_items *items)
{
    items->count = 0;
    for (const char *line = out; line && *line;
         line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        tt_item it;
        int used = 0;
        if (strncmp(line, "text ", 5) != 0 ||
            sscanf(line, "text %f %f %f %n", &it.x, &it.y, &it.scale, &used) != 3 || used == 0)
            continue;
        const char *t = line + used;
        size_t n = strcspn(t, "\n");
        if (n >= sizeof(it.text))
            n = sizeof(it.text) - 1;
        memcpy(it.text, t, n);
        it.text[n] = '\0';
        if (items->count < TT_MAX_ITEMS)
            items->items[items->count++] = it;
    }
}

/* The item whose text contains needle, or NULL. */
static inline const tt_item *tt_find(const tt_items *items, const char *needle)
{
    for (int i = 0; i < items->count; ++i)
        if (strstr(items->items[i].text, needle))
            return &items->items[i];
    return NULL;
}

/* Mask (w x h bytes) of the pixels whose centres lie in the glyph quads of
 * text drawn at x, y, scale; returns how many. */
static inline size_t tt_glyph_mask(const char *text, float x, float y, float scale, int w, int h,
                                   unsigned char *mask)
{
    char buf[128];
    snprintf(buf, sizeof(buf), "%s", text);
    static char vbuf[128 * 16 * 64];
    const int quads = stb_easy_font_print(0.0f, 0.0f, buf, NULL, vbuf, (int)sizeof(vbuf));
    memset(mask, 0, (size_t)w * h);
    size_t count = 0;
    for (int q = 0; q < quads; ++q) {
        float c0[2], c2[2];
        memcpy(c0, vbuf + (size_t)q * 64, sizeof(c0));
        memcpy(c2, vbuf + (size_t)q * 64 + 32, sizeof(c2));
        const float x0 = x + c0[0] * scale, y0 = y + c0[1] * scale;
        const float x1 = x + c2[0] * scale, y1 = y + c2[1] * scale;
        for (int py = (int)floorf(y0); py < (int)ceilf(y1); ++py)
            for (int px = (int)floorf(x0); px < (int)ceilf(x1); ++px) {
                if (px < 0 || py < 0 || px >= w || py >= h)
                    continue;
                const float cx = px + 0.5f, cy = py + 0.5f;
                if (cx > x0 && cx < x1 && cy > y0 && cy < y1 && !mask[(size_t)py * w + px]) {
                    mask[(size_t)py * w + px] = 1;
                    ++count;
                }
            }
    }
    return count;
}

/* How well im shows the item's text: the share of its glyph pixels that
 * are white (every channel >= 230), and of the pixels of its box (the
 * glyphs' bounds) at least two pixels away from any glyph that are dark
 * (every channel < 140). */
static inline void tt_shown(const tp_image *im, const tt_item *it, double *white, double *dark)
{
    unsigned char *mask = malloc((size_t)im->w * im->h);
    const size_t glyphs = tt_glyph_mask(it->text, it->x, it->y, it->scale, im->w, im->h, mask);
    size_t lit = 0, gaps = 0, shaded = 0;
    int x0 = im->w, y0 = im->h, x1 = -1, y1 = -1;
    for (int y = 0; y < im->h; ++y)
        for (int x = 0; x < im->w; ++x) {
            if (!mask[(size_t)y * im->w + x])
                continue;
            const unsigned char *p = im->rgb + 3 * ((size_t)y * im->w + x);
            lit += p[0] >= 230 && p[1] >= 230 && p[2] >= 230;
            x0 = x < x0 ? x : x0;
            x1 = x > x1 ? x : x1;
            y0 = y < y0 ? y : y0;
            y1 = y > y1 ? y : y1;
        }
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            int near_glyph = 0;
            for (int dy = -2; dy <= 2 && !near_glyph; ++dy)
                for (int dx = -2; dx <= 2; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < im->w && yy < im->h &&
                        mask[(size_t)yy * im->w + xx]) {
                        near_glyph = 1;
                        break;
                    }
                }
            if (near_glyph)
                continue;
            const unsigned char *p = im->rgb + 3 * ((size_t)y * im->w + x);
            ++gaps;
            shaded += p[0] < 140 && p[1] < 140 && p[2] < 140;
        }
    *white = glyphs ? (double)lit / (double)glyphs : 0.0;
    *dark = gaps ? (double)shaded / (double)gaps : 1.0;
    free(mask);
}

/* 1 when im shows the item (>= 97% of its glyph pixels white, >= 90% of
 * the gaps dark). */
static inline int tt_present(const tp_image *im, const tt_item *it)
{
    double white = 0.0, dark = 0.0;
    tt_shown(im, it, &white, &dark);
    return white >= 0.97 && dark >= 0.9;
}

/* 1 when im does not show the item (under 30% of its glyph pixels
 * white). */
static inline int tt_absent(const tp_image *im, const tt_item *it)
{
    double white = 0.0, dark = 0.0;
    tt_shown(im, it, &white, &dark);
    return white < 0.3;
}

#endif /* TEST_PLAYER_TEXT_H */
