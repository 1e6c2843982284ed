/*
 * skv_gif.h - writes an animated GIF with giflib: one global palette, a
 * loop forever (NETSCAPE2.0), and each frame after the first stored as the
 * rectangle that changed, its unchanged pixels transparent, so that a
 * mostly still scene costs little.
 *
 * The file is written under a temporary name next to the output and
 * renamed into place by skv_gif_finish(), so a failure leaves nothing
 * behind.
 */
#ifndef SKV_GIF_H
#define SKV_GIF_H

#include <stddef.h>
#include <stdint.h>

typedef struct skv_gif {
    void *file; /* GifFileType */
    char *path, *tmp_path;
    int width, height;
    int transparent;   /* palette index of "unchanged" */
    uint8_t *previous; /* the picture so far */
    uint8_t *rect;     /* scratch for one frame's rectangle */
    int frames;
} skv_gif;

/* Open path for a width x height GIF with palette (count 1..255 RGB
 * colours; index count becomes the transparent one). Returns 0, or -1 with
 * a message in err (nothing is left on disk). */
int skv_gif_open(skv_gif *g, const char *path, int width, int height,
                 const unsigned char palette[][3], int count, char *err, size_t err_size);

/* Append a frame of width x height palette indices (< count), shown for
 * delay_cs hundredths of a second. Returns 0, or -1 with a message. */
int skv_gif_add(skv_gif *g, const uint8_t *indices, int delay_cs, char *err, size_t err_size);

/* Close the file and rename it into place. Returns 0, or -1 with a
 * message (and the temporary file removed). */
int skv_gif_finish(skv_gif *g, char *err, size_t err_size);

/* Close and remove the temporary file; safe on a failed or finished g. */
void skv_gif_discard(skv_gif *g);

#endif /* SKV_GIF_H */
