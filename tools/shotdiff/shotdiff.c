/*
 * shotdiff.c - how different two pictures of the same scene are, in grey
 * levels: the mean over all pixels of |grey(a) - grey(b)| (grey is the
 * Rec. 601 luma, 0 .. 255), its maximum, and the share of pixels that
 * differ by more than 8 levels. Used to check that the 2.0 mesh encodings
 * leave the player's pictures as they were (tools/skelconv/README.md,
 * "Meshes"; the limit is a mean of at most one grey level).
 *
 * Usage: shotdiff A.png B.png [--max-mean LEVELS]
 * Exit 0 (within --max-mean when given), 1 over it, 2 for a usage or file
 * error. Prints one line: "mean 0.123 max 41 over8 0.05%".
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image.h>

static double grey(const unsigned char *p)
{
    return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}

int main(int argc, char **argv)
{
    double limit = -1.0;
    if (argc == 5 && strcmp(argv[3], "--max-mean") == 0) {
        char *end = NULL;
        limit = strtod(argv[4], &end);
        if (!end || *end || !(limit >= 0.0)) {
            fprintf(stderr, "shotdiff: error: --max-mean wants a number >= 0, not '%s'\n", argv[4]);
            return 2;
        }
    } else if (argc != 3) {
        fprintf(stderr, "usage: shotdiff A.png B.png [--max-mean LEVELS]\n");
        return 2;
    }
    int w[2], h[2], n;
    unsigned char *im[2];
    for (int i = 0; i < 2; ++i) {
        im[i] = stbi_load(argv[1 + i], &w[i], &h[i], &n, 3);
        if (!im[i]) {
            fprintf(stderr, "shotdiff: error: %s: cannot read the picture (%s)\n", argv[1 + i],
                    stbi_failure_reason());
            stbi_image_free(im[0]);
            return 2;
        }
    }
    if (w[0] != w[1] || h[0] != h[1]) {
        fprintf(stderr, "shotdiff: error: %s is %dx%d, %s is %dx%d\n", argv[1], w[0], h[0], argv[2],
                w[1], h[1]);
        stbi_image_free(im[0]);
        stbi_image_free(im[1]);
        return 2;
    }
    const size_t count = (size_t)w[0] * (size_t)h[0];
    double sum = 0.0, max = 0.0;
    size_t over = 0;
    for (size_t i = 0; i < count; ++i) {
        double d = grey(im[0] + 3 * i) - grey(im[1] + 3 * i);
        d = d < 0.0 ? -d : d;
        sum += d;
        max = d > max ? d : max;
        over += d > 8.0;
    }
    const double mean = count ? sum / (double)count : 0.0;
    printf("mean %.3f max %.0f over8 %.2f%%\n", mean, max, count ? 100.0 * over / count : 0.0);
    stbi_image_free(im[0]);
    stbi_image_free(im[1]);
    return limit >= 0.0 && mean > limit ? 1 : 0;
}
