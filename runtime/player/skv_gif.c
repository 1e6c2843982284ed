/* skv_gif.c - animated GIF output with giflib; see skv_gif.h. */
#define _POSIX_C_SOURCE 200809L /* getpid */

#include "skv_gif.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gif_lib.h>

static void skv_gif_message(char *err, size_t size, const char *what, int code)
{
    const char *why = GifErrorString(code);
    snprintf(err, size, "%s (%s)", what, why ? why : "unknown giflib error");
}

void skv_gif_discard(skv_gif *g)
{
    if (g->file) {
        int code = 0;
        EGifCloseFile((GifFileType *)g->file, &code);
        g->file = NULL;
    }
    if (g->tmp_path)
        remove(g->tmp_path);
    free(g->tmp_path);
    free(g->path);
    free(g->previous);
    free(g->rect);
    memset(g, 0, sizeof(*g));
}

int skv_gif_open(skv_gif *g, const char *path, int width, int height,
                 const unsigned char palette[][3], int count, char *err, size_t err_size)
{
    memset(g, 0, sizeof(*g));
    if (count < 1 || count > 255 || width < 1 || height < 1 || width > 65535 || height > 65535) {
        snprintf(err, err_size, "cannot make a %dx%d GIF of %d colours", width, height, count);
        return -1;
    }
    const size_t n = strlen(path);
    g->path = malloc(n + 1);
    g->tmp_path = malloc(n + 32);
    g->previous = malloc((size_t)width * height);
    g->rect = malloc((size_t)width * height);
    if (!g->path || !g->tmp_path || !g->previous || !g->rect) {
        free(g->path);
        free(g->tmp_path);
        free(g->previous);
        free(g->rect);
        memset(g, 0, sizeof(*g));
        snprintf(err, err_size, "out of memory");
        return -1;
    }
    memcpy(g->path, path, n + 1);
    snprintf(g->tmp_path, n + 32, "%s.tmp-%ld", path, (long)getpid());
    g->width = width;
    g->height = height;
    g->transparent = count;

    /* open() with 0666 (less the umask), as fopen() makes the PNGs;
     * giflib's own EGifOpenFileName() would make it 0600 */
    const int fd = open(g->tmp_path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0) {
        snprintf(err, err_size, "cannot create the file: %s", strerror(errno));
        free(g->tmp_path); /* nothing was created */
        g->tmp_path = NULL;
        skv_gif_discard(g);
        return -1;
    }
    int code = 0;
    GifFileType *gif = EGifOpenFileHandle(fd, &code);
    if (!gif) {
        close(fd);
        skv_gif_message(err, err_size, "cannot start the GIF", code);
        skv_gif_discard(g);
        return -1;
    }
    g->file = gif;
    EGifSetGifVersion(gif, true);
    /* The colour table holds a power of two entries: the palette, the
     * transparent index, then black. */
    int size = 2;
    while (size < count + 1)
        size *= 2;
    GifColorType colors[256];
    memset(colors, 0, sizeof(colors));
    for (int i = 0; i < count; ++i) {
        colors[i].Red = palette[i][0];
        colors[i].Green = palette[i][1];
        colors[i].Blue = palette[i][2];
    }
    ColorMapObject *map = GifMakeMapObject(size, colors);
    if (!map) {
        snprintf(err, err_size, "out of memory");
        skv_gif_discard(g);
        return -1;
    }
    int bits = 1;
    while ((1 << bits) < size)
        ++bits;
    const int ok = EGifPutScreenDesc(gif, width, height, bits, 0, map) == GIF_OK;
    GifFreeMapObject(map);
    /* loop forever: the NETSCAPE2.0 application extension, count 0 */
    static const unsigned char loop[3] = {1, 0, 0};
    if (!ok || EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
        EGifPutExtensionBlock(gif, 11, "NETSCAPE2.0") != GIF_OK ||
        EGifPutExtensionBlock(gif, 3, loop) != GIF_OK || EGifPutExtensionTrailer(gif) != GIF_OK) {
        skv_gif_message(err, err_size, "cannot write the GIF header", gif->Error);
        skv_gif_discard(g);
        return -1;
    }
    return 0;
}

int skv_gif_add(skv_gif *g, const uint8_t *indices, int delay_cs, char *err, size_t err_size)
{
    GifFileType *gif = (GifFileType *)g->file;
    const int w = g->width, h = g->height;
    /* the rectangle that changed; the whole picture for the first frame */
    int x0 = 0, y0 = 0, x1 = w - 1, y1 = h - 1;
    if (g->frames > 0) {
        x0 = w;
        y0 = h;
        x1 = y1 = -1;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (indices[(size_t)y * w + x] != g->previous[(size_t)y * w + x]) {
                    x0 = x < x0 ? x : x0;
                    x1 = x > x1 ? x : x1;
                    y0 = y < y0 ? y : y0;
                    y1 = y > y1 ? y : y1;
                }
        if (x1 < 0) /* nothing changed: one transparent pixel keeps the time */
            x0 = x1 = y0 = y1 = 0;
    }
    const int rw = x1 - x0 + 1, rh = y1 - y0 + 1;
    for (int y = 0; y < rh; ++y)
        for (int x = 0; x < rw; ++x) {
            const size_t i = (size_t)(y0 + y) * w + (size_t)(x0 + x);
            g->rect[(size_t)y * rw + x] = g->frames > 0 && indices[i] == g->previous[i]
                                              ? (uint8_t)g->transparent
                                              : indices[i];
        }
    memcpy(g->previous, indices, (size_t)w * h);

    GraphicsControlBlock gcb;
    memset(&gcb, 0, sizeof(gcb));
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.DelayTime = delay_cs;
    gcb.TransparentColor = g->frames > 0 ? g->transparent : NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    const size_t len = EGifGCBToExtension(&gcb, ext);
    int ok = EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, (int)len, ext) == GIF_OK &&
             EGifPutImageDesc(gif, x0, y0, rw, rh, false, NULL) == GIF_OK;
    for (int y = 0; ok && y < rh; ++y)
        ok = EGifPutLine(gif, g->rect + (size_t)y * rw, rw) == GIF_OK;
    if (!ok) {
        skv_gif_message(err, err_size, "cannot write a frame", gif->Error);
        return -1;
    }
    ++g->frames;
    return 0;
}

int skv_gif_finish(skv_gif *g, char *err, size_t err_size)
{
    int code = 0;
    const int closed = EGifCloseFile((GifFileType *)g->file, &code) == GIF_OK;
    g->file = NULL;
    if (!closed) {
        skv_gif_message(err, err_size, "cannot finish the file", code);
        skv_gif_discard(g);
        return -1;
    }
    if (rename(g->tmp_path, g->path) != 0) {
        snprintf(err, err_size, "cannot rename %s into place: %s", g->tmp_path, strerror(errno));
        skv_gif_discard(g);
        return -1;
    }
    free(g->tmp_path);
    g->tmp_path = NULL; /* renamed: nothing to remove */
    skv_gif_discard(g);
    return 0;
}
