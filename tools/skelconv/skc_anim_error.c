/* skc_anim_error.c - the animation error metric (skc_anim_error.h). */
#include "skc_anim_error.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

void skc_xform_from_trs(skc_xform *out, const float t[3], const float r[4], const float s[3])
{
    const double x = r[0], y = r[1], z = r[2], w = r[3];
    const double n2 = x * x + y * y + z * z + w * w;
    const double k = n2 > 0.0 ? 2.0 / n2 : 0.0;
    const double m[9] = {
        1.0 - k * (y * y + z * z), k * (x * y + z * w),       k * (x * z - y * w),
        k * (x * y - z * w),       1.0 - k * (x * x + z * z), k * (y * z + x * w),
        k * (x * z + y * w),       k * (y * z - x * w),       1.0 - k * (x * x + y * y),
    };
    for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < 3; ++row)
            out->a[c * 3 + row] = m[c * 3 + row] * (double)s[c];
        out->p[c] = t[c];
    }
}

void skc_xform_mul(skc_xform *out, const skc_xform *pa, const skc_xform *lo)
{
    for (int c = 0; c < 3; ++c) {
        for (int row = 0; row < 3; ++row) {
            out->a[c * 3 + row] = pa->a[row] * lo->a[c * 3] + pa->a[3 + row] * lo->a[c * 3 + 1] +
                                  pa->a[6 + row] * lo->a[c * 3 + 2];
        }
    }
    for (int row = 0; row < 3; ++row) {
        out->p[row] = pa->a[row] * lo->p[0] + pa->a[3 + row] * lo->p[1] +
                      pa->a[6 + row] * lo->p[2] + pa->p[row];
    }
}

void skc_vertex_offsets(const skc_xform *ref, double shell, double o[3])
{
    for (int c = 0; c < 3; ++c) {
        const double *ra = &ref->a[c * 3];
        const double len = sqrt(ra[0] * ra[0] + ra[1] * ra[1] + ra[2] * ra[2]);
        /* The vertex's local offset puts it shell units from the joint in
         * the reference; a joint scaled to nothing has no axis to follow. */
        o[c] = len > 0.0 ? shell / len : 0.0;
    }
}

double skc_vertex_error_at(const skc_xform *ref, const skc_xform *lossy, const double o[3])
{
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double *ra = &ref->a[c * 3], *la = &lossy->a[c * 3];
        double d2 = 0.0;
        for (int row = 0; row < 3; ++row) {
            const double d = (la[row] - ra[row]) * o[c] + (lossy->p[row] - ref->p[row]);
            d2 += d * d;
        }
        if (d2 > worst)
            worst = d2;
    }
    return sqrt(worst);
}

double skc_point_error(const skc_xform *ref, const skc_xform *lossy, const double q[3])
{
    double d2 = 0.0;
    for (int row = 0; row < 3; ++row) {
        const double d =
            (lossy->a[row] - ref->a[row]) * q[0] + (lossy->a[3 + row] - ref->a[3 + row]) * q[1] +
            (lossy->a[6 + row] - ref->a[6 + row]) * q[2] + (lossy->p[row] - ref->p[row]);
        d2 += d * d;
    }
    return sqrt(d2);
}

double skc_vertex_error(const skc_xform *ref, const skc_xform *lossy, double shell)
{
    double o[3];
    skc_vertex_offsets(ref, shell, o);
    return skc_vertex_error_at(ref, lossy, o);
}

void skc_model_space(const int32_t *parents, size_t joint_count, const skc_xform *local,
                     skc_xform *model)
{
    for (size_t j = 0; j < joint_count; ++j) {
        if (parents[j] < 0)
            model[j] = local[j];
        else
            skc_xform_mul(&model[j], &model[parents[j]], &local[j]);
    }
}

/* The largest extent of n points (3 doubles each). */
static double extent(const double *pts, size_t n)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    double h = 0.0;
    for (size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = fmin(lo[a], pts[3 * i + a]);
            hi[a] = fmax(hi[a], pts[3 * i + a]);
        }
    }
    for (int a = 0; a < 3; ++a) {
        if (hi[a] >= lo[a] && isfinite(hi[a] - lo[a]))
            h = fmax(h, hi[a] - lo[a]);
    }
    return h;
}

/* Bind-pose joint extent of n joint records of stride bytes from first,
 * with the int32 parent and the translation, rotation and scale floats at
 * the given offsets; 0 for no joints or out of memory. */
static double joint_extent(size_t n, const void *first, size_t stride, size_t off_p, size_t off_t,
                           size_t off_r, size_t off_s)
{
    if (n == 0)
        return 0.0;
    int32_t *parents = calloc(n, sizeof(*parents));
    skc_xform *local = calloc(n, sizeof(*local));
    skc_xform *model = calloc(n, sizeof(*model));
    double *pts = calloc(n, 3 * sizeof(double));
    double h = 0.0;
    if (parents && local && model && pts) {
        for (size_t j = 0; j < n; ++j) {
            const unsigned char *rec = (const unsigned char *)first + j * stride;
            float t[3], r[4], sc[3];
            memcpy(&parents[j], rec + off_p, sizeof(parents[j]));
            memcpy(t, rec + off_t, sizeof(t));
            memcpy(r, rec + off_r, sizeof(r));
            memcpy(sc, rec + off_s, sizeof(sc));
            skc_xform_from_trs(&local[j], t, r, sc);
        }
        skc_model_space(parents, n, local, model);
        for (size_t j = 0; j < n; ++j)
            memcpy(&pts[3 * j], model[j].p, sizeof(model[j].p));
        h = extent(pts, n);
    }
    free(parents);
    free(local);
    free(model);
    free(pts);
    return h;
}

static double bounds_extent(const float lo[3], const float hi[3])
{
    const double pts[6] = {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
    return extent(pts, 2);
}

double skc_model_height(const skc_model *model)
{
    double h = joint_extent(model->joint_count, model->joints, sizeof(skc_joint),
                            offsetof(skc_joint, parent), offsetof(skc_joint, translation),
                            offsetof(skc_joint, rotation), offsetof(skc_joint, scale));
    if (!(h > 0.0) && model->mesh_count) {
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (size_t m = 0; m < model->mesh_count; ++m) {
            const skc_mesh *me = &model->meshes[m];
            for (uint32_t v = 0; v < me->vertex_count; ++v) {
                for (int a = 0; a < 3; ++a) {
                    lo[a] = fminf(lo[a], me->positions[3 * v + a]);
                    hi[a] = fmaxf(hi[a], me->positions[3 * v + a]);
                }
            }
        }
        h = bounds_extent(lo, hi);
    }
    return h > 0.0 ? h : 1.0;
}

double skc_pack_height(const skr_pack *pack)
{
    double h = joint_extent(pack->joint_count, pack->joints, sizeof(skr_joint),
                            offsetof(skr_joint, parent), offsetof(skr_joint, translation),
                            offsetof(skr_joint, rotation), offsetof(skr_joint, scale));
    if (!(h > 0.0) && pack->mesh_count) {
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (uint32_t m = 0; m < pack->mesh_count; ++m) {
            for (int a = 0; a < 3; ++a) {
                lo[a] = fminf(lo[a], pack->meshes[m].bounds_min[a]);
                hi[a] = fmaxf(hi[a], pack->meshes[m].bounds_max[a]);
            }
        }
        h = bounds_extent(lo, hi);
    }
    return h > 0.0 ? h : 1.0;
}

double skc_clip_error(const skr_pack *pack, const skr_clip *clip, const skr_pack *ref,
                      const skr_clip *ref_clip, double shell, int between)
{
    if (!pack || !clip || !ref || !ref_clip || between < 0 ||
        pack->joint_count != ref->joint_count || clip->frame_count != ref_clip->frame_count ||
        fabsf(clip->duration - ref_clip->duration) > 1e-6f * fmaxf(1.0f, ref_clip->duration)) {
        return -1.0;
    }
    for (uint32_t j = 0; j < pack->joint_count; ++j) {
        if (pack->joints[j].parent != ref->joints[j].parent) {
            return -1.0;
        }
    }
    /* Once, so that nothing below depends on reading it again. */
    const uint32_t nj = pack->joint_count;
    const size_t n = nj ? nj : 1;
    skr_transform *a = malloc(n * sizeof(*a));
    skr_transform *b = malloc(n * sizeof(*b));
    skc_xform *x = malloc(4 * n * sizeof(*x));
    int32_t *parents = calloc(n, sizeof(*parents));
    double worst = -1.0;
    if (!a || !b || !x || !parents) {
        goto done;
    }
    for (uint32_t j = 0; j < nj; ++j) {
        parents[j] = pack->joints[j].parent;
    }
    worst = 0.0;
    /* Sample i at duration x i / (frames - 1), as the writer placed it. */
    const uint32_t steps =
        clip->frame_count > 1 ? (clip->frame_count - 1) * (uint32_t)(between + 1) : 0;
    for (uint32_t i = 0; i <= steps; ++i) {
        const float t = steps ? (float)((double)clip->duration * i / steps) : 0.0f;
        skr_sample_job ja = {pack, clip, t, SKR_WRAP_CLAMP, a, nj};
        skr_sample_job jb = {ref, ref_clip, t, SKR_WRAP_CLAMP, b, nj};
        if (skr_sample_job_run(&ja) != SKR_OK || skr_sample_job_run(&jb) != SKR_OK) {
            worst = -1.0;
            goto done;
        }
        skc_xform *la = x, *lb = x + n, *ma = x + 2 * n, *mb = x + 3 * n;
        for (uint32_t j = 0; j < nj; ++j) {
            skc_xform_from_trs(&la[j], a[j].translation, a[j].rotation, a[j].scale);
            skc_xform_from_trs(&lb[j], b[j].translation, b[j].rotation, b[j].scale);
        }
        skc_model_space(parents, nj, la, ma);
        skc_model_space(parents, nj, lb, mb);
        for (uint32_t j = 0; j < nj; ++j) {
            worst = fmax(worst, skc_vertex_error(&mb[j], &ma[j], shell));
        }
    }
done:
    free(a);
    free(b);
    free(x);
    free(parents);
    return worst;
}
