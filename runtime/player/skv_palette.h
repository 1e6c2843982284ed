/*
 * skv_palette.h - a palette of at most 256 colours for a run of RGB
 * pictures (a GIF's frames share one): a histogram of 5-bit-per-channel
 * colours over all of them, median cut into boxes, each box's colour the
 * mean of its pixels; and the table that maps every 5-bit colour to its
 * nearest palette entry.
 */
#ifndef SKV_PALETTE_H
#define SKV_PALETTE_H

#include <stddef.h>
#include <stdint.h>

#define SKV_PALETTE_BINS 32768 /* 5 bits each of red, green, blue */

typedef struct skv_palette_hist {
    uint32_t count[SKV_PALETTE_BINS]; /* saturates at UINT32_MAX */
} skv_palette_hist;

/* The bin of an RGB pixel: r >> 3 in bits 10..14, g >> 3 in 5..9, b >> 3. */
static inline uint32_t skv_palette_bin(const unsigned char rgb[3])
{
    return ((uint32_t)(rgb[0] >> 3) << 10) | ((uint32_t)(rgb[1] >> 3) << 5) | (rgb[2] >> 3);
}

/* Count pixels RGB pixels (3 bytes each) into h. */
void skv_palette_hist_add(skv_palette_hist *h, const unsigned char *rgb, size_t pixels);

/* Median cut of the histogram into at most max_colors (1..256) colours,
 * written to out as RGB triples; returns how many (0 for an empty
 * histogram). Allocates a working copy; -1 when out of memory. */
int skv_palette_build(const skv_palette_hist *h, int max_colors, unsigned char out[256][3]);

/* table[bin] = the index of the palette colour nearest to the bin's
 * centre (squared RGB distance), for every bin. count >= 1. */
void skv_palette_lookup(const unsigned char palette[][3], int count,
                        uint8_t table[SKV_PALETTE_BINS]);

#endif /* SKV_PALETTE_H */
