/*
 * test_player_common.h - helpers for the player tests: run the player (and
 * skelconv to bake packs), load its PNGs, compare images, and check that
 * rendered colours come from a pack's textures. Header-only (static
 * functions) like test_spawn.h, which it builds on.
 */
#ifndef TEST_PLAYER_COMMON_H
#define TEST_PLAYER_COMMON_H

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image.h>

#include "skr.h"
#include "test_spawn.h"

static int tp_failures = 0;

#define TP_CHECK(cond, ...)                                                                        \
    do {                                                                                           \
        if (cond) {                                                                                \
            printf("ok: ");                                                                        \
        } else {                                                                                   \
            printf("FAIL: ");                                                                      \
            ++tp_failures;                                                                         \
        }                                                                                          \
        printf(__VA_ARGS__);                                                                       \
        printf("\n");                                                                              \
        fflush(stdout);                                                                            \
    } while (0)

typedef struct tp_image {
    int w, h;
    unsigned char *rgb; /* NULL when loading failed */
} tp_image;

static inline tp_image tp_load(const char *path)
{
    tp_image im = {0, 0, NULL};
    int n = 0;
    im.rgb = stbi_load(path, &im.w, &im.h, &n, 3);
    return im;
}

static inline void tp_free(tp_image *im)
{
    stbi_image_free(im->rgb);
    im->rgb = NULL;
}

static inline int tp_pixel_diff(const tp_image *a, const tp_image *b, size_t i)
{
    int d = 0;
    for (int c = 0; c < 3; ++c) {
        const int e = abs((int)a->rgb[3 * i + c] - (int)b->rgb[3 * i + c]);
        if (e > d)
            d = e;
    }
    return d;
}

/* Mask (1 byte per pixel) of pixels whose largest channel difference is
 * above threshold; returns the count. Images must have the same size. */
static inline size_t tp_diff_mask(const tp_image *a, const tp_image *b, int threshold,
                                  unsigned char *mask)
{
    size_t count = 0;
    const size_t n = (size_t)a->w * a->h;
    for (size_t i = 0; i < n; ++i) {
        const int on = tp_pixel_diff(a, b, i) > threshold;
        if (mask)
            mask[i] = (unsigned char)on;
        count += (size_t)on;
    }
    return count;
}

static inline int tp_same_size(const tp_image *a, const tp_image *b)
{
    return a->rgb && b->rgb && a->w == b->w && a->h == b->h;
}

/* ---- running programs ----------------------------------------------------- */

typedef struct tp_context {
    const char *player;
    const char *skelconv; /* NULL when the converter is not built */
    const char *work;     /* scratch directory for packs and images */
} tp_context;

/* Run a NULL-terminated argument list; with loud, a non-zero exit prints
 * the command and its stderr so a failure explains itself. */
static inline spawn_result tp_run_ex(const char *const *args, int loud)
{
    char *argv[64];
    size_t n = 0;
    for (; args[n] && n + 1 < 64; ++n)
        argv[n] = (char *)(uintptr_t)args[n];
    argv[n] = NULL;
    spawn_result r = spawn_run(argv);
    if (loud && r.status != 0) {
        printf("  command:");
        for (size_t i = 0; i < n; ++i)
            printf(" %s", args[i]);
        printf("\n  exit %d, stderr: %s\n", r.status, r.err);
    }
    return r;
}

static inline spawn_result tp_run(const char *const *args)
{
    return tp_run_ex(args, 1);
}

/* mkdir -p */
static inline void tp_mkdirs(const char *path)
{
    char buf[4096];
    snprintf(buf, sizeof(buf), "%s", path);
    for (char *p = buf + 1; *p; ++p)
        if (*p == '/') {
            *p = '\0';
            mkdir(buf, 0755);
            *p = '/';
        }
    mkdir(buf, 0755);
}

/* The player on pack with "--screenshot out" and the extra args (a
 * NULL-terminated list, may be NULL). Returns the exit status; *result keeps
 * the streams when given (free it), else they are freed. */
static inline int tp_shot(const tp_context *ctx, const char *pack, const char *out,
                          const char *const *extra, spawn_result *result)
{
    const char *args[64] = {ctx->player, pack, "--screenshot", out};
    size_t n = 4;
    for (size_t i = 0; extra && extra[i] && n + 1 < 64; ++i)
        args[n++] = extra[i];
    args[n] = NULL;
    spawn_result r = tp_run(args);
    const int status = r.status;
    if (result)
        *result = r;
    else
        spawn_result_free(&r);
    return status;
}

/* Bake source into pack with skelconv; 0 on success. */
static inline int tp_bake(const tp_context *ctx, const char *source, const char *pack)
{
    const char *args[] = {ctx->skelconv, source, "-o", pack, "-q", NULL};
    spawn_result r = tp_run(args);
    const int status = r.status;
    spawn_result_free(&r);
    return status;
}

static inline char *tp_path(const char *dir, const char *name)
{
    const size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    if (!p) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* ---- silhouettes ------------------------------------------------------------ */

/* The character's silhouette in im: pixels that differ from the floor-only
 * picture floor by more than 24. Per row, its width (leftmost to rightmost
 * covered pixel, 0 for none) into widths[im->h]; returns the first and
 * last covered rows in *top, *bottom (-1 when none). */
static inline void tp_row_widths(const tp_image *im, const tp_image *floor, int *widths, int *top,
                                 int *bottom)
{
    *top = *bottom = -1;
    for (int y = 0; y < im->h; ++y) {
        int x0 = -1, x1 = -1;
        for (int x = 0; x < im->w; ++x)
            if (tp_pixel_diff(im, floor, (size_t)y * im->w + x) > 24) {
                if (x0 < 0)
                    x0 = x;
                x1 = x;
            }
        widths[y] = x0 < 0 ? 0 : x1 - x0 + 1;
        if (x0 >= 0) {
            if (*top < 0)
                *top = y;
            *bottom = y;
        }
    }
}

/* Mean width over rows from fraction a to b of the way from top to bottom. */
static inline double tp_mean_width(const int *widths, int top, int bottom, double a, double b)
{
    const int r0 = top + (int)((bottom - top) * a), r1 = top + (int)((bottom - top) * b);
    double sum = 0.0;
    int n = 0;
    for (int y = r0; y <= r1; ++y, ++n)
        sum += widths[y];
    return n ? sum / n : 0.0;
}

/* Pixels differing by more than 40, and the mean difference, of two
 * pictures of the same size. */
static inline void tp_compare(const tp_image *a, const tp_image *b, size_t *big, double *mean)
{
    const size_t n = (size_t)a->w * a->h;
    double sum = 0.0;
    *big = 0;
    for (size_t i = 0; i < n; ++i) {
        const int d = tp_pixel_diff(a, b, i);
        sum += d;
        *big += d > 40;
    }
    *mean = n ? sum / (double)n : 0.0;
}

/* ---- texture colours ------------------------------------------------------ */

/* Chromaticity bins: (r, g) / (r + g + b) quantised to TP_BINS steps. Light
 * intensity scales r, g, b alike, so a lit texel keeps its bin. */
#define TP_BINS 48

static inline int tp_chroma_bin(const unsigned char *p, int *out)
{
    const int sum = p[0] + p[1] + p[2];
    if (sum < 60)
        return 0; /* too dark for a stable ratio */
    const int r = p[0] * TP_BINS / sum, g = p[1] * TP_BINS / sum;
    *out = r * (TP_BINS + 1) + g;
    return 1;
}

typedef struct tp_palette {
    unsigned char used[(TP_BINS + 1) * (TP_BINS + 1)];
    size_t texels;
} tp_palette;

static inline void tp_palette_mark(tp_palette *pal, const unsigned char *p)
{
    int bin;
    if (!tp_chroma_bin(p, &bin))
        return;
    const int r = bin / (TP_BINS + 1), g = bin % (TP_BINS + 1);
    for (int dr = -1; dr <= 1; ++dr)
        for (int dg = -1; dg <= 1; ++dg) {
            const int rr = r + dr, gg = g + dg;
            if (rr >= 0 && gg >= 0 && rr <= TP_BINS && gg <= TP_BINS)
                pal->used[rr * (TP_BINS + 1) + gg] = 1;
        }
    ++pal->texels;
}

/* Mark every colour the pack's decodable textures can show: each texel,
 * the blends bilinear filtering makes between neighbours, and the same for
 * every mipmap level (box-filtered halves, as glGenerateMipmap makes them).
 * Each bin also marks its neighbours, for rounding. */
static inline void tp_palette_add_textures(tp_palette *pal, const skr_pack *pack)
{
    for (uint32_t t = 0; t < pack->texture_count; ++t) {
        int w = 0, h = 0, n = 0;
        unsigned char *px = stbi_load_from_memory(pack->textures[t].data,
                                                  (int)pack->textures[t].size, &w, &h, &n, 3);
        if (!px)
            continue;
        unsigned char *level = malloc((size_t)w * h * 3);
        memcpy(level, px, (size_t)w * h * 3);
        stbi_image_free(px);
        for (;;) {
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const unsigned char *a = level + 3 * ((size_t)y * w + x);
                    const unsigned char *b = level + 3 * ((size_t)y * w + (x + 1) % w);
                    const unsigned char *c = level + 3 * ((size_t)((y + 1) % h) * w + x);
                    const unsigned char *d = level + 3 * ((size_t)((y + 1) % h) * w + (x + 1) % w);
                    unsigned char m[3];
                    tp_palette_mark(pal, a);
                    for (int k = 1; k < 4; ++k) {
                        /* a blended with its right, lower and diagonal
                         * neighbours at 1/4, 1/2, 3/4 */
                        for (int i = 0; i < 3; ++i)
                            m[i] = (unsigned char)((a[i] * (4 - k) + b[i] * k) / 4);
                        tp_palette_mark(pal, m);
                        for (int i = 0; i < 3; ++i)
                            m[i] = (unsigned char)((a[i] * (4 - k) + c[i] * k) / 4);
                        tp_palette_mark(pal, m);
                        for (int i = 0; i < 3; ++i)
                            m[i] = (unsigned char)((a[i] * (4 - k) + d[i] * k) / 4);
                        tp_palette_mark(pal, m);
                    }
                    for (int i = 0; i < 3; ++i)
                        m[i] = (unsigned char)((a[i] + b[i] + c[i] + d[i]) / 4);
                    tp_palette_mark(pal, m);
                }
            if (w == 1 && h == 1)
                break;
            const int nw = w > 1 ? w / 2 : 1, nh = h > 1 ? h / 2 : 1;
            unsigned char *next = malloc((size_t)nw * nh * 3);
            for (int y = 0; y < nh; ++y)
                for (int x = 0; x < nw; ++x)
                    for (int i = 0; i < 3; ++i) {
                        const int x0 = 2 * x < w ? 2 * x : w - 1,
                                  x1 = 2 * x + 1 < w ? 2 * x + 1 : x0;
                        const int y0 = 2 * y < h ? 2 * y : h - 1,
                                  y1 = 2 * y + 1 < h ? 2 * y + 1 : y0;
                        next[3 * ((size_t)y * nw + x) + i] =
                            (unsigned char)((level[3 * ((size_t)y0 * w + x0) + i] +
                                             level[3 * ((size_t)y0 * w + x1) + i] +
                                             level[3 * ((size_t)y1 * w + x0) + i] +
                                             level[3 * ((size_t)y1 * w + x1) + i]) /
                                            4);
                    }
            free(level);
            level = next;
            w = nw;
            h = nh;
        }
        free(level);
    }
}

/* Share of bins in the palette: a palette that covers nearly every colour
 * would prove nothing. */
static inline double tp_palette_fill(const tp_palette *pal)
{
    size_t used = 0, all = 0;
    for (int r = 0; r <= TP_BINS; ++r)
        for (int g = 0; g + r <= TP_BINS; ++g) {
            ++all;
            used += pal->used[r * (TP_BINS + 1) + g];
        }
    return (double)used / (double)all;
}

/* Share of masked pixels (bright enough to judge) whose colour lies in the
 * palette; *judged receives how many were judged and *distinct how many
 * different bins they span. */
static inline double tp_palette_share(const tp_palette *pal, const tp_image *im,
                                      const unsigned char *mask, size_t *judged, size_t *distinct)
{
    static unsigned char seen[(TP_BINS + 1) * (TP_BINS + 1)];
    memset(seen, 0, sizeof(seen));
    size_t in = 0, all = 0, kinds = 0;
    for (size_t i = 0; i < (size_t)im->w * im->h; ++i) {
        int bin;
        if (!mask[i] || !tp_chroma_bin(im->rgb + 3 * i, &bin))
            continue;
        ++all;
        in += pal->used[bin];
        if (!seen[bin]) {
            seen[bin] = 1;
            ++kinds;
        }
    }
    *judged = all;
    *distinct = kinds;
    return all ? (double)in / (double)all : 0.0;
}

/* The texture's main colours (chroma bins holding at least 4% of a
 * texture's texels) and how many of them appear on at least 0.3% of the
 * masked pixels: a flat-coloured, untextured character shows one at most. */
static inline void tp_main_colours(const skr_pack *pack, const tp_image *im,
                                   const unsigned char *mask, size_t *main_count, size_t *shown)
{
    enum { nb = (TP_BINS + 1) * (TP_BINS + 1) };
    static size_t tex_hist[nb], img_hist[nb];
    static unsigned char is_main[nb];
    memset(is_main, 0, sizeof(is_main));
    memset(img_hist, 0, sizeof(img_hist));
    for (uint32_t t = 0; t < pack->texture_count; ++t) {
        int w = 0, h = 0, n = 0;
        unsigned char *px = stbi_load_from_memory(pack->textures[t].data,
                                                  (int)pack->textures[t].size, &w, &h, &n, 3);
        if (!px)
            continue;
        memset(tex_hist, 0, sizeof(tex_hist));
        for (size_t i = 0; i < (size_t)w * h; ++i) {
            int bin;
            if (tp_chroma_bin(px + 3 * i, &bin))
                ++tex_hist[bin];
        }
        for (int b = 0; b < nb; ++b)
            if (tex_hist[b] * 25 >= (size_t)w * h)
                is_main[b] = 1;
        stbi_image_free(px);
    }
    size_t judged = 0;
    for (size_t i = 0; i < (size_t)im->w * im->h; ++i) {
        int bin;
        if (mask[i] && tp_chroma_bin(im->rgb + 3 * i, &bin)) {
            ++img_hist[bin];
            ++judged;
        }
    }
    *main_count = *shown = 0;
    for (int b = 0; b < nb; ++b) {
        if (!is_main[b])
            continue;
        ++*main_count;
        const int r = b / (TP_BINS + 1), g = b % (TP_BINS + 1);
        size_t near = 0;
        for (int dr = -1; dr <= 1; ++dr)
            for (int dg = -1; dg <= 1; ++dg) {
                const int rr = r + dr, gg = g + dg;
                if (rr >= 0 && gg >= 0 && rr <= TP_BINS && gg <= TP_BINS)
                    near += img_hist[rr * (TP_BINS + 1) + gg];
            }
        *shown += near * 1000 >= judged * 3 && judged > 0;
    }
}

/* The mask eroded by one pixel, so that edge pixels (antialiasing mixes
 * them with the floor) are left out of colour checks. */
static inline void tp_erode(const unsigned char *mask, unsigned char *out, int w, int h)
{
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int all = 1;
            for (int dy = -1; dy <= 1 && all; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h || !mask[yy * w + xx]) {
                        all = 0;
                        break;
                    }
                }
            out[y * w + x] = (unsigned char)all;
        }
}

/* Skip unless the tests can reach an X display. */
static inline void tp_require_display(void)
{
    const char *d = getenv("DISPLAY");
    if (!d || !*d) {
        printf("SKIP: no X display (install xvfb so ctest runs this under xvfb-run)\n");
        exit(77);
    }
}

/* The start of a test run as "NAME PLAYER WORKDIR" (under xvfb-run):
 * exits 1 with the usage on other arguments, SKIPs without a display, and
 * makes WORKDIR. */
static inline tp_context tp_start(int argc, char **argv, const char *name)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s PLAYER WORKDIR\n", name);
        exit(1);
    }
    tp_require_display();
    const tp_context c = {argv[1], NULL, argv[2]};
    tp_mkdirs(c.work);
    return c;
}

/* The committed baked/sample.pack, under $SKELCONV_SOURCE_DIR (else the
 * current directory). */
static inline const char *tp_baked_sample(void)
{
    static char path[4096];
    const char *src = getenv("SKELCONV_SOURCE_DIR");
    snprintf(path, sizeof(path), "%s/baked/sample.pack", src ? src : ".");
    return path;
}

/* The end of a run: the failure count, and the exit status. */
static inline int tp_finish(const char *name)
{
    printf("%s: %d failure(s)\n", name, tp_failures);
    return tp_failures ? 1 : 0;
}

#endif /* TEST_PLAYER_COMMON_H */
