/*
 * skv_text.h - text and boxes over the 3D picture, in the same GL context:
 * stb_easy_font's glyphs (made of quads, no texture) and translucent boxes
 * behind them, in pixel coordinates with the origin at the top left.
 *
 * Draw calls queue triangles; skv_text_flush() draws them, boxes before
 * the text of the same flush, without depth test, blending over whatever
 * the bound framebuffer holds. The renderer owns its GL objects; a current
 * context with the functions of gl must exist from skv_text_init to
 * skv_text_free.
 */
#ifndef SKV_TEXT_H
#define SKV_TEXT_H

#include <stddef.h>

#include "skv_gl.h"

/* Height of one line of text at scale 1, in pixels (glyphs and spacing). */
#define SKV_TEXT_LINE_HEIGHT 12

typedef struct skv_text {
    const skv_gl *gl;
    GLuint program, vao, buffer;
    GLint u_viewport, u_color;
    float *boxes, *glyphs; /* x y per vertex, 6 vertices per quad */
    size_t box_floats, glyph_floats, box_cap, glyph_cap;
    float box_color[4], text_color[4];
    int width, height; /* viewport of the current batch */
} skv_text;

/* Returns 0, or -1 with a message in err. */
int skv_text_init(skv_text *t, const skv_gl *gl, char *err, size_t err_size);
void skv_text_free(skv_text *t);

/* Start a batch for a width x height viewport; text in text_rgba (0..1),
 * boxes in box_rgba (alpha blends). */
void skv_text_begin(skv_text *t, int width, int height, const float text_rgba[4],
                    const float box_rgba[4]);
/* Width and height in pixels of text (which may hold newlines) at scale. */
float skv_text_width(const char *text, float scale);
float skv_text_height(const char *text, float scale);
/* Queue text with its top left at x, y; returns 0, or -1 when out of
 * memory (nothing queued). */
int skv_text_print(skv_text *t, float x, float y, float scale, const char *text);
/* Queue a box. */
int skv_text_box(skv_text *t, float x, float y, float w, float h);
/* Draw and empty the batch. */
void skv_text_flush(skv_text *t);

#endif /* SKV_TEXT_H */
