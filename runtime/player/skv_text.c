/* skv_text.c - text and boxes over the picture; see skv_text.h. */
#include "skv_text.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* stb_easy_font's functions are static; the ones not called here would
 * warn. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#include "skv_shaders.h"

/* stb_easy_font writes 4 vertices of 16 bytes per quad; the glyph with the
 * most segments needs fewer than 16 quads. */
#define SKV_TEXT_QUAD_BYTES 64
#define SKV_TEXT_MAX_QUADS_PER_CHAR 16

int skv_text_init(skv_text *t, const skv_gl *gl, char *err, size_t err_size)
{
    memset(t, 0, sizeof(*t));
    t->gl = gl;
    t->program = skv_program_build(gl, skv_text_vs, skv_text_fs, err, err_size);
    if (!t->program)
        return -1;
    t->u_viewport = gl->GetUniformLocation(t->program, "u_viewport");
    t->u_color = gl->GetUniformLocation(t->program, "u_color");
    gl->GenVertexArrays(1, &t->vao);
    gl->BindVertexArray(t->vao);
    gl->GenBuffers(1, &t->buffer);
    gl->BindBuffer(GL_ARRAY_BUFFER, t->buffer);
    gl->EnableVertexAttribArray(SKV_ATTRIB_POSITION);
    gl->VertexAttribPointer(SKV_ATTRIB_POSITION, 2, GL_FLOAT, GL_FALSE, 8, NULL);
    gl->BindVertexArray(0);
    return 0;
}

void skv_text_free(skv_text *t)
{
    if (!t->gl)
        return;
    if (t->program)
        t->gl->DeleteProgram(t->program);
    t->gl->DeleteVertexArrays(1, &t->vao);
    t->gl->DeleteBuffers(1, &t->buffer);
    free(t->boxes);
    free(t->glyphs);
    memset(t, 0, sizeof(*t));
}

void skv_text_begin(skv_text *t, int width, int height, const float text_rgba[4],
                    const float box_rgba[4])
{
    t->width = width;
    t->height = height;
    memcpy(t->text_color, text_rgba, sizeof(t->text_color));
    memcpy(t->box_color, box_rgba, sizeof(t->box_color));
    t->box_floats = t->glyph_floats = 0;
}

/* Room for n more floats in *buf. */
static int skv_text_reserve(float **buf, size_t *cap, size_t used, size_t n)
{
    if (used + n <= *cap)
        return 0;
    size_t c = *cap ? *cap : 1024;
    while (c < used + n)
        c *= 2;
    float *grown = realloc(*buf, c * sizeof(float));
    if (!grown)
        return -1;
    *buf = grown;
    *cap = c;
    return 0;
}

/* Two triangles of the rectangle x0..x1, y0..y1. */
static void skv_text_quad(float *o, float x0, float y0, float x1, float y1)
{
    const float v[12] = {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1};
    memcpy(o, v, sizeof(v));
}

/* text as stb_easy_font draws it: printable ASCII only (anything else,
 * which would index outside its tables, becomes '?'). Returns a malloc'd
 * copy, or NULL. */
static char *skv_text_ascii(const char *text)
{
    const size_t n = strlen(text);
    char *s = malloc(n + 1);
    if (!s)
        return NULL;
    for (size_t i = 0; i < n; ++i) {
        const unsigned char c = (unsigned char)text[i];
        s[i] = (char)(c == '\n' || (c >= 32 && c < 127) ? c : '?');
    }
    s[n] = '\0';
    return s;
}

float skv_text_width(const char *text, float scale)
{
    char *s = skv_text_ascii(text);
    if (!s)
        return 0.0f;
    const float w = (float)stb_easy_font_width(s) * scale;
    free(s);
    return w;
}

float skv_text_height(const char *text, float scale)
{
    int lines = 1;
    for (const char *c = text; *c; ++c)
        lines += *c == '\n';
    /* glyphs are 7 pixels tall; lines start SKV_TEXT_LINE_HEIGHT apart */
    return ((float)(lines - 1) * SKV_TEXT_LINE_HEIGHT + 7.0f) * scale;
}

int skv_text_print(skv_text *t, float x, float y, float scale, const char *text)
{
    char *s = skv_text_ascii(text);
    if (!s)
        return -1;
    const size_t n = strlen(s);
    const size_t bytes = (n * SKV_TEXT_MAX_QUADS_PER_CHAR + 1) * SKV_TEXT_QUAD_BYTES;
    char *vbuf = bytes / SKV_TEXT_QUAD_BYTES > (size_t)0x7fffffff / SKV_TEXT_QUAD_BYTES
                     ? NULL
                     : malloc(bytes);
    if (!vbuf) {
        free(s);
        return -1;
    }
    const int quads = stb_easy_font_print(0.0f, 0.0f, s, NULL, vbuf, (int)bytes);
    int status = skv_text_reserve(&t->glyphs, &t->glyph_cap, t->glyph_floats, (size_t)quads * 12);
    for (int q = 0; !status && q < quads; ++q) {
        /* corners 0 and 2 of the quad span it */
        float c0[2], c2[2];
        memcpy(c0, vbuf + (size_t)q * SKV_TEXT_QUAD_BYTES, sizeof(c0));
        memcpy(c2, vbuf + (size_t)q * SKV_TEXT_QUAD_BYTES + 32, sizeof(c2));
        skv_text_quad(t->glyphs + t->glyph_floats, x + c0[0] * scale, y + c0[1] * scale,
                      x + c2[0] * scale, y + c2[1] * scale);
        t->glyph_floats += 12;
    }
    free(vbuf);
    free(s);
    return status;
}

int skv_text_box(skv_text *t, float x, float y, float w, float h)
{
    if (skv_text_reserve(&t->boxes, &t->box_cap, t->box_floats, 12) != 0)
        return -1;
    skv_text_quad(t->boxes + t->box_floats, x, y, x + w, y + h);
    t->box_floats += 12;
    return 0;
}

static void skv_text_draw(skv_text *t, const float *v, size_t floats, const float color[4])
{
    const skv_gl *gl = t->gl;
    if (floats == 0)
        return;
    gl->Uniform4fv(t->u_color, 1, color);
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(floats * sizeof(float)), v, GL_STREAM_DRAW);
    gl->DrawArrays(GL_TRIANGLES, 0, (GLsizei)(floats / 2));
}

void skv_text_flush(skv_text *t)
{
    const skv_gl *gl = t->gl;
    gl->Viewport(0, 0, t->width, t->height);
    gl->Disable(GL_DEPTH_TEST);
    gl->Disable(GL_STENCIL_TEST);
    gl->Disable(GL_CULL_FACE);
    gl->PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    gl->Enable(GL_BLEND);
    gl->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl->UseProgram(t->program);
    gl->Uniform2f(t->u_viewport, (float)t->width, (float)t->height);
    gl->BindVertexArray(t->vao);
    gl->BindBuffer(GL_ARRAY_BUFFER, t->buffer);
    skv_text_draw(t, t->boxes, t->box_floats, t->box_color);
    skv_text_draw(t, t->glyphs, t->glyph_floats, t->text_color);
    gl->BindVertexArray(0);
    gl->Disable(GL_BLEND);
    gl->Enable(GL_DEPTH_TEST);
    t->box_floats = t->glyph_floats = 0;
}
