/* skv_palette.c - median-cut palettes; see skv_palette.h. */
#include "skv_palette.h"

#include <stdlib.h>
#include <string.h>

/* One occupied bin: its colour (5 bits per channel) and pixel count. */
typedef struct skv_bin {
    uint8_t c[3];
    uint32_t count;
} skv_bin;

/* A box: bins [begin, end) of the working array. */
typedef struct skv_box {
    size_t begin, end;
    uint64_t pixels;
    int axis, range; /* the channel with the largest spread, and that spread */
} skv_box;

static void skv_box_measure(skv_box *b, const skv_bin *bins)
{
    int lo[3] = {31, 31, 31}, hi[3] = {0, 0, 0};
    b->pixels = 0;
    for (size_t i = b->begin; i < b->end; ++i) {
        for (int k = 0; k < 3; ++k) {
            if (bins[i].c[k] < lo[k])
                lo[k] = bins[i].c[k];
            if (bins[i].c[k] > hi[k])
                hi[k] = bins[i].c[k];
        }
        b->pixels += bins[i].count;
    }
    b->axis = 0;
    b->range = hi[0] - lo[0];
    for (int k = 1; k < 3; ++k)
        if (hi[k] - lo[k] > b->range) {
            b->axis = k;
            b->range = hi[k] - lo[k];
        }
}

/* Sort bins[0, n) by channel axis (a stable counting sort; values are
 * 0..31), through tmp (n bins). */
static void skv_bins_sort(skv_bin *bins, skv_bin *tmp, size_t n, int axis)
{
    size_t start[33] = {0};
    for (size_t i = 0; i < n; ++i)
        ++start[bins[i].c[axis] + 1];
    for (int v = 1; v < 33; ++v)
        start[v] += start[v - 1];
    for (size_t i = 0; i < n; ++i)
        tmp[start[bins[i].c[axis]]++] = bins[i];
    memcpy(bins, tmp, n * sizeof(skv_bin));
}

void skv_palette_hist_add(skv_palette_hist *h, const unsigned char *rgb, size_t pixels)
{
    for (size_t i = 0; i < pixels; ++i) {
        uint32_t *c = &h->count[skv_palette_bin(rgb + 3 * i)];
        if (*c != UINT32_MAX)
            ++*c;
    }
}

int skv_palette_build(const skv_palette_hist *h, int max_colors, unsigned char out[256][3])
{
    if (max_colors < 1)
        max_colors = 1;
    if (max_colors > 256)
        max_colors = 256;
    size_t n = 0;
    for (uint32_t i = 0; i < SKV_PALETTE_BINS; ++i)
        n += h->count[i] != 0;
    if (n == 0)
        return 0;
    skv_bin *bins = malloc(n * sizeof(skv_bin)), *tmp = malloc(n * sizeof(skv_bin));
    if (!bins || !tmp) {
        free(bins);
        free(tmp);
        return -1;
    }
    n = 0;
    for (uint32_t i = 0; i < SKV_PALETTE_BINS; ++i)
        if (h->count[i]) {
            const skv_bin b = {{(uint8_t)(i >> 10), (uint8_t)((i >> 5) & 31), (uint8_t)(i & 31)},
                               h->count[i]};
            bins[n++] = b;
        }
    skv_box boxes[256];
    int count = 1;
    boxes[0].begin = 0;
    boxes[0].end = n;
    skv_box_measure(&boxes[0], bins);
    while (count < max_colors) {
        /* split the box whose spread, weighted by its pixels, is largest */
        int pick = -1;
        double best = 0.0;
        for (int b = 0; b < count; ++b) {
            if (boxes[b].end - boxes[b].begin < 2 || boxes[b].range == 0)
                continue;
            const double score = (double)boxes[b].range * (double)boxes[b].pixels;
            if (score > best) {
                best = score;
                pick = b;
            }
        }
        if (pick < 0)
            break;
        skv_box *b = &boxes[pick];
        skv_bins_sort(bins + b->begin, tmp, b->end - b->begin, b->axis);
        /* at the median pixel, keeping at least one bin on each side */
        uint64_t acc = 0;
        size_t cut = b->begin + 1;
        for (size_t i = b->begin; i + 1 < b->end; ++i) {
            acc += bins[i].count;
            cut = i + 1;
            if (2 * acc >= b->pixels)
                break;
        }
        skv_box *nb = &boxes[count++];
        nb->begin = cut;
        nb->end = b->end;
        b->end = cut;
        skv_box_measure(b, bins);
        skv_box_measure(nb, bins);
    }
    for (int b = 0; b < count; ++b) {
        double sum[3] = {0, 0, 0};
        for (size_t i = boxes[b].begin; i < boxes[b].end; ++i)
            for (int k = 0; k < 3; ++k)
                sum[k] += (double)bins[i].count * (bins[i].c[k] * 8 + 4);
        for (int k = 0; k < 3; ++k) {
            const double v = sum[k] / (double)boxes[b].pixels + 0.5;
            out[b][k] = (unsigned char)(v > 255.0 ? 255.0 : v);
        }
    }
    free(bins);
    free(tmp);
    return count;
}

void skv_palette_lookup(const unsigned char palette[][3], int count,
                        uint8_t table[SKV_PALETTE_BINS])
{
    for (uint32_t i = 0; i < SKV_PALETTE_BINS; ++i) {
        const int c[3] = {(int)(i >> 10) * 8 + 4, (int)((i >> 5) & 31) * 8 + 4,
                          (int)(i & 31) * 8 + 4};
        int best = 0, best_d = 1 << 30;
        for (int p = 0; p < count; ++p) {
            const int dr = c[0] - palette[p][0], dg = c[1] - palette[p][1],
                      db = c[2] - palette[p][2];
            const int d = dr * dr + dg * dg + db * db;
            if (d < best_d) {
                best_d = d;
                best = p;
            }
        }
        table[i] = (uint8_t)best;
    }
}
