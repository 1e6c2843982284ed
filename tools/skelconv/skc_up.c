/*
 * skc_up.c - which way is up in a model (skc_up.h).
 */
#include "skc_up.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>

#include "skr_math.h"

static const char *const axis_names[] = {NULL, "+x", "-x", "+y", "-y", "+z", "-z"};

const char *skc_axis_name(skc_axis axis)
{
    return (unsigned)axis < 7 ? axis_names[axis] : NULL;
}

int skc_axis_parse(const char *text, skc_axis *out)
{
    if (!text) {
        return -1;
    }
    int sign = 1;
    if (text[0] == '+' || text[0] == '-') {
        sign = text[0] == '-' ? -1 : 1;
        ++text;
    }
    const int c = tolower((unsigned char)text[0]);
    if (text[0] == '\0' || text[1] != '\0' || (c != 'x' && c != 'y' && c != 'z')) {
        return -1;
    }
    *out = (skc_axis)(1 + (c - 'x') * 2 + (sign < 0));
    return 0;
}

const char *skc_up_source_name(skc_up_source source)
{
    static const char *const names[] = {NULL, "file", "format", "guess", "option"};
    return (unsigned)source < 5 ? names[source] : NULL;
}

static skc_axis axis_of(int dim, double sign)
{
    return (skc_axis)(1 + dim * 2 + (sign < 0.0));
}

/* Bind-pose positions of the joints in model space (parents come first). */
static float *joint_positions(const skc_model *m)
{
    float *mats = malloc((m->joint_count ? m->joint_count : 1) * 16 * sizeof(float));
    float *pos = malloc((m->joint_count ? m->joint_count : 1) * 3 * sizeof(float));
    if (!mats || !pos) {
        free(mats);
        free(pos);
        return NULL;
    }
    for (size_t j = 0; j < m->joint_count; ++j) {
        const skc_joint *jt = &m->joints[j];
        float local[16];
        skr_mat4_from_trs(local, jt->translation, jt->rotation, jt->scale);
        if (jt->parent >= 0 && (size_t)jt->parent < j) {
            skr_mat4_mul(&mats[j * 16], &mats[(size_t)jt->parent * 16], local);
        } else {
            memcpy(&mats[j * 16], local, sizeof(local));
        }
        memcpy(&pos[j * 3], &mats[j * 16 + 12], 3 * sizeof(float));
    }
    free(mats);
    return pos;
}

static int is_foot_name(const char *name)
{
    static const char *const words[] = {"foot", "toe", "ankle", "heel", "paw", "hoof"};
    char lower[256];
    size_t n = 0;
    for (; name[n] && n + 1 < sizeof(lower); ++n) {
        lower[n] = (char)tolower((unsigned char)name[n]);
    }
    lower[n] = '\0';
    for (size_t i = 0; i < sizeof(words) / sizeof(words[0]); ++i) {
        if (strstr(lower, words[i])) {
            return 1;
        }
    }
    return 0;
}

/* The largest side of the box around n points. */
static double extent(const float *p, size_t n, double lo[3], double hi[3])
{
    for (int d = 0; d < 3; ++d) {
        lo[d] = INFINITY;
        hi[d] = -INFINITY;
    }
    for (size_t i = 0; i < n; ++i) {
        for (int d = 0; d < 3; ++d) {
            lo[d] = fmin(lo[d], p[i * 3 + d]);
            hi[d] = fmax(hi[d], p[i * 3 + d]);
        }
    }
    double e = 0.0;
    for (int d = 0; d < 3 && n; ++d) {
        e = fmax(e, hi[d] - lo[d]);
    }
    return e;
}

/* 1. Joints named as feet below the rest of the skeleton. */
static skc_axis guess_by_names(const skc_model *m, const float *jp)
{
    if (m->joint_count < 2) {
        return SKC_AXIS_NONE;
    }
    unsigned char *foot = calloc(m->joint_count, 1);
    if (!foot) {
        return SKC_AXIS_NONE;
    }
    /* A foot's children (toes, end sites) are feet too. */
    for (size_t j = 0; j < m->joint_count; ++j) {
        const int32_t p = m->joints[j].parent;
        foot[j] = (m->joints[j].name && is_foot_name(m->joints[j].name)) ||
                  (p >= 0 && (size_t)p < j && foot[p]);
    }
    double feet[3] = {0, 0, 0}, rest[3] = {0, 0, 0};
    size_t nf = 0, nr = 0;
    for (size_t j = 0; j < m->joint_count; ++j) {
        double *sum = foot[j] ? feet : rest;
        for (int d = 0; d < 3; ++d) {
            sum[d] += jp[j * 3 + d];
        }
        nf += foot[j] != 0;
        nr += foot[j] == 0;
    }
    free(foot);
    if (nf == 0 || nr == 0) {
        return SKC_AXIS_NONE;
    }
    double lo[3], hi[3];
    const double size = extent(jp, m->joint_count, lo, hi);
    double v[3], len = 0.0;
    for (int d = 0; d < 3; ++d) {
        v[d] = rest[d] / (double)nr - feet[d] / (double)nf;
        len += v[d] * v[d];
    }
    len = sqrt(len);
    int dim = 0;
    for (int d = 1; d < 3; ++d) {
        if (fabs(v[d]) > fabs(v[dim])) {
            dim = d;
        }
    }
    if (!(len > 0.05 * size) || fabs(v[dim]) < 0.7071 * len) {
        return SKC_AXIS_NONE;
    }
    return axis_of(dim, v[dim]);
}

/* 2. The floor: characters and props are modelled standing on the origin,
 * centred on it the other two ways. When exactly one axis has the origin at
 * (within 5% of) one end of the model's extent and the other two have it
 * well inside (at least 15% from either end), that axis points away from
 * the floor. */
static skc_axis guess_by_floor(const double lo[3], const double hi[3])
{
    int floor_dim = -1;
    double floor_sign = 0.0;
    for (int d = 0; d < 3; ++d) {
        const double side = hi[d] - lo[d];
        if (!(side > 0.0)) {
            return SKC_AXIS_NONE;
        }
        const double t = (0.0 - lo[d]) / side; /* where the origin is, 0 to 1 */
        if (fabs(t) <= 0.05 || fabs(1.0 - t) <= 0.05) {
            if (floor_dim >= 0) {
                return SKC_AXIS_NONE;
            }
            floor_dim = d;
            floor_sign = fabs(t) <= 0.05 ? 1.0 : -1.0;
        } else if (t < 0.15 || t > 0.85) {
            return SKC_AXIS_NONE;
        }
    }
    return floor_dim >= 0 ? axis_of(floor_dim, floor_sign) : SKC_AXIS_NONE;
}

/* The box around the meshes' vertices (has_mesh set), else around the
 * joints; 0 when there is nothing. */
static double model_box(const skc_model *m, const float *jp, double lo[3], double hi[3],
                        int *has_mesh)
{
    for (int d = 0; d < 3; ++d) {
        lo[d] = INFINITY;
        hi[d] = -INFINITY;
    }
    *has_mesh = 0;
    for (size_t i = 0; i < m->mesh_count; ++i) {
        const skc_mesh *mesh = &m->meshes[i];
        for (uint32_t v = 0; v < mesh->vertex_count; ++v) {
            for (int d = 0; d < 3; ++d) {
                lo[d] = fmin(lo[d], mesh->positions[v * 3 + d]);
                hi[d] = fmax(hi[d], mesh->positions[v * 3 + d]);
            }
            *has_mesh = 1;
        }
    }
    if (!*has_mesh) {
        if (!jp) {
            return 0.0;
        }
        return extent(jp, m->joint_count, lo, hi);
    }
    double e = 0.0;
    for (int d = 0; d < 3; ++d) {
        e = fmax(e, hi[d] - lo[d]);
    }
    return e;
}

skc_axis skc_up_guess(const skc_model *model, skc_up_basis *basis)
{
    skc_up_basis why = SKC_UP_BASIS_NONE;
    skc_axis up = SKC_AXIS_NONE;
    float *jp = model->joint_count ? joint_positions(model) : NULL;
    if (jp) {
        up = guess_by_names(model, jp);
        why = up != SKC_AXIS_NONE ? SKC_UP_BASIS_NAMES : why;
    }
    double lo[3], hi[3];
    int has_mesh = 0;
    const double size = up == SKC_AXIS_NONE ? model_box(model, jp, lo, hi, &has_mesh) : 0.0;
    /* A skeleton's origin is wherever its root was put, often the hips. */
    if (size > 0.0 && has_mesh) {
        up = guess_by_floor(lo, hi);
        why = up != SKC_AXIS_NONE ? SKC_UP_BASIS_FLOOR : why;
    }
    if (size > 0.0 && up == SKC_AXIS_NONE) {
        int dim = 0;
        for (int d = 1; d < 3; ++d) {
            if (hi[d] - lo[d] > hi[dim] - lo[dim]) {
                dim = d;
            }
        }
        up = axis_of(dim, 1.0);
        why = SKC_UP_BASIS_EXTENT;
    }
    free(jp);
    if (basis) {
        *basis = why;
    }
    return up;
}
