/*
 * skc_mesh_quant.c - the quantisers of the 2.0 mesh streams; see
 * skc_mesh_quant.h. The octahedral search decodes its candidates with the
 * runtime's skr_oct_decode, so "closest" is measured on what a reader gets.
 */
#include "skc_mesh_quant.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "skr.h"

static uint16_t unorm16(float v, float min, float max)
{
    const double e = (double)max - (double)min;
    double t;

    if (!(e > 0.0))
        return 0;
    t = ((double)v - (double)min) / e * 65535.0;
    if (!(t > 0.0))
        return 0;
    if (t >= 65535.0)
        return 65535;
    return (uint16_t)lrint(t);
}

void skc_quant_position(const float p[3], const float min[3], const float max[3], uint16_t out[4])
{
    for (int c = 0; c < 3; ++c) {
        out[c] = unorm16(p[c], min[c], max[c]);
    }
    out[3] = 0;
}

void skc_quant_uv(const float uv[2], const float min[2], const float max[2], uint16_t out[2])
{
    out[0] = unorm16(uv[0], min[0], max[0]);
    out[1] = unorm16(uv[1], min[1], max[1]);
}

static int clamp127(double v)
{
    return v < -127.0 ? -127 : v > 127.0 ? 127 : (int)v;
}

void skc_quant_oct8(const float n[3], int8_t out[4])
{
    const double len = fabs((double)n[0]) + fabs((double)n[1]) + fabs((double)n[2]);
    double x = 0.0, y = 0.0;

    memset(out, 0, 4);
    if (!(len > 0.0) || !isfinite(len)) {
        return;
    }
    x = n[0] / len;
    y = n[1] / len;
    if (n[2] < 0.0f) {
        const double ox = (1.0 - fabs(y)) * (x >= 0.0 ? 1.0 : -1.0);
        const double oy = (1.0 - fabs(x)) * (y >= 0.0 ? 1.0 : -1.0);
        x = ox;
        y = oy;
    }
    const int fx = clamp127(floor(x * 127.0)), fy = clamp127(floor(y * 127.0));
    double best = -2.0;
    for (int dx = 0; dx < 2; ++dx) {
        for (int dy = 0; dy < 2; ++dy) {
            const int qx = clamp127(fx + dx), qy = clamp127(fy + dy);
            float d[3];
            skr_oct_decode((float)qx / 127.0f, (float)qy / 127.0f, d);
            const double dot = ((double)d[0] * n[0] + (double)d[1] * n[1] + (double)d[2] * n[2]);
            if (dot > best) {
                best = dot;
                out[0] = (int8_t)qx;
                out[1] = (int8_t)qy;
            }
        }
    }
}

void skc_quant_weights(const float w[4], uint8_t out[4])
{
    double rest[4];
    int sum = 0;

    for (int c = 0; c < 4; ++c) {
        double s = (double)w[c] * 255.0;
        s = s < 0.0 ? 0.0 : s > 255.0 ? 255.0 : s;
        const double f = floor(s);
        out[c] = (uint8_t)f;
        rest[c] = s - f;
        sum += out[c];
    }
    /* The spare units, one at a time to the largest remainder; a sum over
     * 255 (weights summing to a little more than 1) takes units back from
     * the smallest remainders of non-zero weights. */
    while (sum < 255) {
        int best = -1;
        for (int c = 0; c < 4; ++c) {
            if (out[c] < 255 && (best < 0 || rest[c] > rest[best])) {
                best = c;
            }
        }
        out[best]++;
        rest[best] -= 1.0;
        sum++;
    }
    while (sum > 255) {
        int best = -1;
        for (int c = 0; c < 4; ++c) {
            if (out[c] > 0 && (best < 0 || rest[c] < rest[best])) {
                best = c;
            }
        }
        out[best]--;
        rest[best] += 1.0;
        sum--;
    }
}

static int cmp_float(const void *a, const void *b)
{
    const float x = *(const float *)a, y = *(const float *)b;
    return (x > y) - (x < y);
}

int skc_quant_positions_need_floats(const float *positions, const uint32_t *indices,
                                    size_t index_count, const float min[3], const float max[3])
{
    float *edges = malloc((index_count ? index_count : 1) * sizeof(float));
    size_t n = 0;
    if (!edges) {
        return -1;
    }
    for (size_t t = 0; t + 2 < index_count; t += 3) {
        for (int e = 0; e < 3; ++e) {
            const float *a = positions + 3 * (size_t)indices[t + e];
            const float *b = positions + 3 * (size_t)indices[t + (e + 1) % 3];
            const double dx = (double)a[0] - b[0], dy = (double)a[1] - b[1],
                         dz = (double)a[2] - b[2];
            const double len = sqrt(dx * dx + dy * dy + dz * dz);
            if (len > 0.0) {
                edges[n++] = (float)len;
            }
        }
    }
    int need = 0;
    if (n > 0) {
        qsort(edges, n, sizeof(float), cmp_float);
        double extent = 0.0;
        for (int c = 0; c < 3; ++c) {
            extent = fmax(extent, (double)max[c] - (double)min[c]);
        }
        need = extent / 131070.0 > edges[n / 2] / 100.0;
    }
    free(edges);
    return need;
}
