/*
 * skc_mesh_error.c - the mesh error metric; see skc_mesh_error.h.
 */
#include "skc_mesh_error.h"

#include <math.h>

double skc_normal_angle(const float a[3], const float b[3])
{
    const double la = sqrt((double)a[0] * a[0] + (double)a[1] * a[1] + (double)a[2] * a[2]);
    const double lb = sqrt((double)b[0] * b[0] + (double)b[1] * b[1] + (double)b[2] * b[2]);
    if (!(la > 0.0) || !(lb > 0.0)) {
        return 0.0;
    }
    /* atan2 of |a x b| and a . b stays accurate for tiny angles. */
    const double cx = (double)a[1] * b[2] - (double)a[2] * b[1];
    const double cy = (double)a[2] * b[0] - (double)a[0] * b[2];
    const double cz = (double)a[0] * b[1] - (double)a[1] * b[0];
    const double dot = (double)a[0] * b[0] + (double)a[1] * b[1] + (double)a[2] * b[2];
    return atan2(sqrt(cx * cx + cy * cy + cz * cz), dot) * (180.0 / 3.14159265358979323846);
}

/* The total weight of joint j among the four influences. */
static double joint_weight(const uint16_t joints[4], const float weights[4], uint16_t j)
{
    double w = 0.0;
    for (int c = 0; c < 4; ++c) {
        if (joints[c] == j) {
            w += weights[c];
        }
    }
    return w;
}

void skc_mesh_error_add(skc_mesh_error *e, const skc_mesh_vertex *a, const skc_mesh_vertex *b)
{
    double d2 = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double d = (double)a->position[c] - b->position[c];
        d2 += d * d;
    }
    e->position = fmax(e->position, sqrt(d2));
    e->normal = fmax(e->normal, skc_normal_angle(a->normal, b->normal));
    if (a->uv && b->uv) {
        for (int c = 0; c < 2; ++c) {
            e->uv = fmax(e->uv, fabs((double)a->uv[c] - b->uv[c]));
        }
    }
    for (int c = 0; c < 4; ++c) {
        const uint16_t ja = a->joints[c], jb = b->joints[c];
        e->weight = fmax(e->weight, fabs(joint_weight(a->joints, a->weights, ja) -
                                         joint_weight(b->joints, b->weights, ja)));
        e->weight = fmax(e->weight, fabs(joint_weight(a->joints, a->weights, jb) -
                                         joint_weight(b->joints, b->weights, jb)));
    }
    e->vertices++;
}

void skc_mesh_error_merge(skc_mesh_error *e, const skc_mesh_error *other)
{
    e->vertices += other->vertices;
    e->position = fmax(e->position, other->position);
    e->normal = fmax(e->normal, other->normal);
    e->uv = fmax(e->uv, other->uv);
    e->weight = fmax(e->weight, other->weight);
}
