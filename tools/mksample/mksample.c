/*
 * mksample.c - writes the project's own sample character into OUTDIR:
 *
 *   sample.x         a skinned, textured humanoid (19 joints, A-pose) with
 *                    one clip, "wave", in DirectX .x text format;
 *   sample_skin.png  the 256x256 texture it uses;
 *   sample_walk.bvh  a two-cycle walk for a differently named 19-joint
 *                    skeleton whose rest pose is a T-pose (centimetres).
 *
 * Usage: mksample OUTDIR
 *        mksample --mocap FILE [SECONDS]
 *
 * The second form writes the long 120 Hz motion-capture clip of
 * mksample_mocap.c (default 24 s) that the clip codec is measured on; it is
 * not part of assets/ (a few megabytes of text), the benchmark makes it.
 *
 * Everything is computed from the tables below, so two runs write the same
 * bytes. The program is organised as: skeleton table and bind pose, mesh
 * builder (tubes of rings along the bones), texture painter, .x writer,
 * walk solver and .bvh writer.
 *
 * Design space is right-handed, Y up, metres, the character facing +Z with
 * its left side on +X, which is what assimp hands its users. A .x file is
 * left-handed and assimp mirrors it on import (positions, matrices, keys)
 * and reverses the winding, so the .x writer applies that mirror once
 * (xfile_mirror) and writes triangles in reverse order; importing then
 * gives back the design-space model exactly.
 */
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image_write.h>

#include "mksample_mocap.h"
#include "skr_math.h"

#define PI_F 3.14159265358979323846f
#define DEG(d) ((d) * (PI_F / 180.0f))

/* ======================================================================
 * small helpers
 * ====================================================================== */

_Noreturn static void die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("mksample: error: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    exit(1);
}

static void *xrealloc(void *p, size_t size)
{
    void *q = realloc(p, size);
    if (!q)
        die("out of memory (%zu bytes)", size);
    return q;
}

static void v3_set(float out[3], float x, float y, float z)
{
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static void v3_add(float out[3], const float a[3], const float b[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = a[i] + b[i];
}

static void v3_sub(float out[3], const float a[3], const float b[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = a[i] - b[i];
}

static void v3_scale(float out[3], const float a[3], float s)
{
    for (int i = 0; i < 3; ++i)
        out[i] = a[i] * s;
}

/* out = a + b * s */
static void v3_mad(float out[3], const float a[3], const float b[3], float s)
{
    for (int i = 0; i < 3; ++i)
        out[i] = a[i] + b[i] * s;
}

static float v3_dot(const float a[3], const float b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void v3_cross(float out[3], const float a[3], const float b[3])
{
    const float x = a[1] * b[2] - a[2] * b[1];
    const float y = a[2] * b[0] - a[0] * b[2];
    const float z = a[0] * b[1] - a[1] * b[0];
    v3_set(out, x, y, z);
}

static float v3_length(const float a[3])
{
    return sqrtf(v3_dot(a, a));
}

static void v3_normalize(float out[3], const float a[3])
{
    const float len = v3_length(a);
    v3_scale(out, a, len > 0.0f ? 1.0f / len : 0.0f);
}

static void v3_lerp(float out[3], const float a[3], const float b[3], float t)
{
    for (int i = 0; i < 3; ++i)
        out[i] = a[i] + (b[i] - a[i]) * t;
}

static float clampf(float x, float lo, float hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

static float smoothstep01(float x)
{
    x = clampf(x, 0.0f, 1.0f);
    return x * x * (3.0f - 2.0f * x);
}

static void quat_axis_angle(float out[4], float ax, float ay, float az, float radians)
{
    float axis[3] = {ax, ay, az};
    v3_normalize(axis, axis);
    const float s = sinf(radians * 0.5f);
    out[0] = axis[0] * s;
    out[1] = axis[1] * s;
    out[2] = axis[2] * s;
    out[3] = cosf(radians * 0.5f);
}

/* Rz(z) * Ry(y) * Rx(x), angles in degrees: x is applied first. */
static void quat_from_euler_zyx(float out[4], float x_deg, float y_deg, float z_deg)
{
    float qx[4], qy[4], qz[4], t[4];
    quat_axis_angle(qx, 1, 0, 0, DEG(x_deg));
    quat_axis_angle(qy, 0, 1, 0, DEG(y_deg));
    quat_axis_angle(qz, 0, 0, 1, DEG(z_deg));
    skr_quat_mul(t, qy, qx);
    skr_quat_mul(out, qz, t);
}

/* Rz(z) * Rx(x) * Ry(y), degrees: the BVH channel order used below. */
static void quat_from_euler_zxy(float out[4], float z_deg, float x_deg, float y_deg)
{
    float qx[4], qy[4], qz[4], t[4];
    quat_axis_angle(qz, 0, 0, 1, DEG(z_deg));
    quat_axis_angle(qx, 1, 0, 0, DEG(x_deg));
    quat_axis_angle(qy, 0, 1, 0, DEG(y_deg));
    skr_quat_mul(t, qx, qy);
    skr_quat_mul(out, qz, t);
}

/* Inverse of quat_from_euler_zxy. With R = Rz Rx Ry the matrix entries give
 * R21 = sin x, (R20, R22) = cos x (-sin y, cos y), (R01, R11) = cos x
 * (-sin z, cos z). The walk never comes near the x = +-90 degree lock;
 * the result is checked by rebuilding the rotation. */
static void quat_to_euler_zxy(const float q[4], float *z_deg, float *x_deg, float *y_deg)
{
    static const float zero[3] = {0, 0, 0};
    static const float one[3] = {1, 1, 1};
    float m[16];
    skr_mat4_from_trs(m, zero, q, one);
    const float r21 = clampf(m[1 * 4 + 2], -1.0f, 1.0f);
    const float x = asinf(r21);
    const float y = atan2f(-m[0 * 4 + 2], m[2 * 4 + 2]);
    const float z = atan2f(-m[1 * 4 + 0], m[1 * 4 + 1]);
    *z_deg = z * (180.0f / PI_F);
    *x_deg = x * (180.0f / PI_F);
    *y_deg = y * (180.0f / PI_F);

    float back[4];
    quat_from_euler_zxy(back, *z_deg, *x_deg, *y_deg);
    if (skr_quat_angle(back, q) > 1e-3f)
        die("internal: ZXY Euler decomposition lost %.5f rad", (double)skr_quat_angle(back, q));
}

/* Writes a float with fixed decimals and never "-0.000...", so the output
 * does not depend on the sign of values that round to zero. */
static void put_float(FILE *f, double v, int decimals)
{
    char buf[64];
    snprintf(buf, sizeof buf, "%.*f", decimals, v);
    const char *p = buf;
    if (p[0] == '-') {
        int all_zero = 1;
        for (const char *c = p + 1; *c; ++c)
            if (*c != '0' && *c != '.')
                all_zero = 0;
        if (all_zero)
            ++p;
    }
    fputs(p, f);
}

static FILE *open_output(const char *dir, const char *name, char *path, size_t path_size)
{
    const int n = snprintf(path, path_size, "%s/%s", dir, name);
    if (n < 0 || (size_t)n >= path_size)
        die("output path too long: %s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f)
        die("cannot create %s", path);
    return f;
}

static void close_output(FILE *f, const char *path)
{
    const int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        die("write failed: %s", path);
}

/* ======================================================================
 * skeleton of the .x character
 * ====================================================================== */

enum joint_id {
    J_PELVIS,
    J_SPINE,
    J_CHEST,
    J_NECK,
    J_HEAD,
    J_CLAVICLE_L,
    J_UPPERARM_L,
    J_FOREARM_L,
    J_HAND_L,
    J_CLAVICLE_R,
    J_UPPERARM_R,
    J_FOREARM_R,
    J_HAND_R,
    J_THIGH_L,
    J_SHIN_L,
    J_FOOT_L,
    J_THIGH_R,
    J_SHIN_R,
    J_FOOT_R,
    JOINT_COUNT
};

typedef struct joint_def {
    const char *name;
    int parent;
    float translation[3]; /* bind pose, in the parent's frame, metres */
    float bind_z_deg;     /* bind rotation about the local Z axis */
} joint_def;

/* The arms carry the A-pose as a 45 degree bind rotation of the upper arm,
 * so the forearm and hand sit along the upper arm's local X axis. Every
 * other bind rotation is identity. */
static const joint_def k_joints[JOINT_COUNT] = {
    [J_PELVIS] = {"pelvis", -1, {0.0f, 0.98f, 0.0f}, 0},
    [J_SPINE] = {"spine", J_PELVIS, {0.0f, 0.12f, 0.0f}, 0},
    [J_CHEST] = {"chest", J_SPINE, {0.0f, 0.18f, 0.0f}, 0},
    [J_NECK] = {"neck", J_CHEST, {0.0f, 0.22f, 0.0f}, 0},
    [J_HEAD] = {"head", J_NECK, {0.0f, 0.10f, 0.0f}, 0},
    [J_CLAVICLE_L] = {"clavicle_l", J_CHEST, {0.03f, 0.17f, 0.0f}, 0},
    [J_UPPERARM_L] = {"upperarm_l", J_CLAVICLE_L, {0.15f, 0.0f, 0.0f}, -45},
    [J_FOREARM_L] = {"forearm_l", J_UPPERARM_L, {0.28f, 0.0f, 0.0f}, 0},
    [J_HAND_L] = {"hand_l", J_FOREARM_L, {0.25f, 0.0f, 0.0f}, 0},
    [J_CLAVICLE_R] = {"clavicle_r", J_CHEST, {-0.03f, 0.17f, 0.0f}, 0},
    [J_UPPERARM_R] = {"upperarm_r", J_CLAVICLE_R, {-0.15f, 0.0f, 0.0f}, 45},
    [J_FOREARM_R] = {"forearm_r", J_UPPERARM_R, {-0.28f, 0.0f, 0.0f}, 0},
    [J_HAND_R] = {"hand_r", J_FOREARM_R, {-0.25f, 0.0f, 0.0f}, 0},
    [J_THIGH_L] = {"thigh_l", J_PELVIS, {0.10f, -0.06f, 0.0f}, 0},
    [J_SHIN_L] = {"shin_l", J_THIGH_L, {0.0f, -0.43f, 0.0f}, 0},
    [J_FOOT_L] = {"foot_l", J_SHIN_L, {0.0f, -0.41f, 0.0f}, 0},
    [J_THIGH_R] = {"thigh_r", J_PELVIS, {-0.10f, -0.06f, 0.0f}, 0},
    [J_SHIN_R] = {"shin_r", J_THIGH_R, {0.0f, -0.43f, 0.0f}, 0},
    [J_FOOT_R] = {"foot_r", J_SHIN_R, {0.0f, -0.41f, 0.0f}, 0},
};

#define HAND_LENGTH 0.18f

typedef struct skeleton {
    float rotation[JOINT_COUNT][4];      /* bind, local */
    float local[JOINT_COUNT][16];        /* bind, local to the parent */
    float global[JOINT_COUNT][16];       /* bind, model space */
    float inverse_bind[JOINT_COUNT][16]; /* model space -> joint space */
} skeleton;

static void skeleton_build(skeleton *sk)
{
    static const float one[3] = {1, 1, 1};
    for (int j = 0; j < JOINT_COUNT; ++j) {
        const joint_def *d = &k_joints[j];
        if (d->parent >= j)
            die("internal: joint table is not in topological order at %s", d->name);
        quat_axis_angle(sk->rotation[j], 0, 0, 1, DEG(d->bind_z_deg));
        skr_mat4_from_trs(sk->local[j], d->translation, sk->rotation[j], one);
        if (d->parent < 0)
            memcpy(sk->global[j], sk->local[j], sizeof sk->global[j]);
        else
            skr_mat4_mul(sk->global[j], sk->global[d->parent], sk->local[j]);
        if (!skr_mat4_invert(sk->inverse_bind[j], sk->global[j]))
            die("internal: singular bind matrix at %s", d->name);
    }
}

static void joint_position(float out[3], const skeleton *sk, int joint)
{
    v3_set(out, sk->global[joint][12], sk->global[joint][13], sk->global[joint][14]);
}

/* ======================================================================
 * texture layout, shared by the mesh builder and the painter
 *
 * Every body part is a tube whose u runs once around it (u = 0.5 faces the
 * part's "front") and whose v runs along it inside the part's band.
 * ====================================================================== */

#define TEX_SIZE 256

enum band_id {
    BAND_HEAD,
    BAND_TORSO,
    BAND_SLEEVE,
    BAND_HAND,
    BAND_TROUSERS,
    BAND_SHOE,
    BAND_COUNT
};

static const float k_band_v[BAND_COUNT][2] = {
    [BAND_HEAD] = {0.00f, 0.25f}, [BAND_TORSO] = {0.25f, 0.50f},    [BAND_SLEEVE] = {0.50f, 0.64f},
    [BAND_HAND] = {0.64f, 0.72f}, [BAND_TROUSERS] = {0.72f, 0.92f}, [BAND_SHOE] = {0.92f, 1.00f},
};

/* Two texels at each end of a band are left as margin, so that neither
 * filtering nor a cap's centre vertex reaches a neighbouring band. */
#define BAND_MARGIN (2.0f / TEX_SIZE)

static float band_v(int band, float f)
{
    const float v0 = k_band_v[band][0] + BAND_MARGIN, v1 = k_band_v[band][1] - BAND_MARGIN;
    return v0 + clampf(f, 0.0f, 1.0f) * (v1 - v0);
}

/* Inverse of band_v; f runs past 0 .. 1 inside the margins. */
static float band_f(int band, float v)
{
    const float v0 = k_band_v[band][0] + BAND_MARGIN, v1 = k_band_v[band][1] - BAND_MARGIN;
    return (v - v0) / (v1 - v0);
}

/* Head and neck, and torso, map v linearly to model-space height. */
#define HEAD_Y_TOP 1.805f
#define HEAD_Y_BOTTOM 1.46f
#define TORSO_Y_TOP 1.505f
#define TORSO_Y_BOTTOM 0.86f

static float head_f(float y)
{
    return (HEAD_Y_TOP - y) / (HEAD_Y_TOP - HEAD_Y_BOTTOM);
}
static float torso_f(float y)
{
    return (TORSO_Y_TOP - y) / (TORSO_Y_TOP - TORSO_Y_BOTTOM);
}

/* ======================================================================
 * mesh builder
 * ====================================================================== */

#define RING_SIDES 8
#define MAX_INFLUENCES 4

typedef struct vertex {
    float pos[3];
    float normal[3];
    float uv[2]; /* origin top-left, v down, as .x stores it */
    int joint[MAX_INFLUENCES];
    float weight[MAX_INFLUENCES];
    int influence_count;
} vertex;

typedef struct mesh {
    vertex *verts;
    int vert_count, vert_cap;
    int *indices; /* 3 per triangle, counter-clockwise seen from outside */
    int tri_count, tri_cap;
    int (*welds)[2]; /* vertex pairs at one position that share a normal (UV seams) */
    int weld_count, weld_cap;
} mesh;

/* One cross-section of a tube: an ellipse around center in the plane spanned
 * by front and side. */
typedef struct ring {
    float center[3];
    float axis[3];  /* along the tube */
    float front[3]; /* u = 0.5 points this way */
    float side[3];
    float radius_front, radius_side;
    float v;
    int joint[2];
    float weight[2];
    int influence_count;
} ring;

static int mesh_add_vertex(mesh *m, const float pos[3], float u, float v, const ring *r)
{
    if (m->vert_count == m->vert_cap) {
        m->vert_cap = m->vert_cap ? m->vert_cap * 2 : 256;
        m->verts = xrealloc(m->verts, (size_t)m->vert_cap * sizeof *m->verts);
    }
    vertex *out = &m->verts[m->vert_count];
    memset(out, 0, sizeof *out);
    memcpy(out->pos, pos, sizeof out->pos);
    out->uv[0] = u;
    out->uv[1] = v;
    out->influence_count = r->influence_count;
    for (int i = 0; i < r->influence_count; ++i) {
        out->joint[i] = r->joint[i];
        out->weight[i] = r->weight[i];
    }
    return m->vert_count++;
}

/* Adds a triangle facing along outward: the winding is chosen from the
 * geometry, so no part has to get its orientation right by hand. */
static void mesh_add_triangle(mesh *m, int a, int b, int c, const float outward[3])
{
    float e1[3], e2[3], n[3];
    v3_sub(e1, m->verts[b].pos, m->verts[a].pos);
    v3_sub(e2, m->verts[c].pos, m->verts[a].pos);
    v3_cross(n, e1, e2);
    if (v3_length(n) < 1e-9f)
        return; /* degenerate: nothing to draw */
    if (v3_dot(n, outward) < 0.0f) {
        const int t = b;
        b = c;
        c = t;
    }
    if (m->tri_count == m->tri_cap) {
        m->tri_cap = m->tri_cap ? m->tri_cap * 2 : 512;
        m->indices = xrealloc(m->indices, (size_t)m->tri_cap * 3 * sizeof *m->indices);
    }
    int *t = &m->indices[m->tri_count * 3];
    t[0] = a;
    t[1] = b;
    t[2] = c;
    m->tri_count++;
}

static void mesh_add_weld(mesh *m, int a, int b)
{
    if (m->weld_count == m->weld_cap) {
        m->weld_cap = m->weld_cap ? m->weld_cap * 2 : 64;
        m->welds = xrealloc(m->welds, (size_t)m->weld_cap * sizeof *m->welds);
    }
    m->welds[m->weld_count][0] = a;
    m->welds[m->weld_count][1] = b;
    m->weld_count++;
}

/* Makes front and side perpendicular to axis (and to each other). */
static void ring_orthonormalize(ring *r)
{
    float t[3];
    v3_normalize(r->axis, r->axis);
    v3_mad(t, r->front, r->axis, -v3_dot(r->front, r->axis));
    v3_normalize(r->front, t);
    v3_cross(r->side, r->axis, r->front);
}

static void ring_point(float out[3], const ring *r, float angle)
{
    /* angle 0 is the back (u = 0), pi the front (u = 0.5). */
    float p[3];
    v3_mad(p, r->center, r->front, -cosf(angle) * r->radius_front);
    v3_mad(out, p, r->side, sinf(angle) * r->radius_side);
}

/* A closed tube through rings[0..count), with dome caps at both ends when
 * cap_start / cap_end are non-zero (their value is how far the dome sticks
 * out). angle_offset turns the polygon so a flat face, not an edge, can sit
 * at the back. */
static void mesh_add_tube(mesh *m, const ring *rings, int count, float cap_start, float cap_end,
                          float angle_offset)
{
    int base[64];
    if (count < 2 || count > 64)
        die("internal: tube with %d rings", count);
    for (int i = 0; i < count; ++i) {
        base[i] = m->vert_count;
        for (int s = 0; s <= RING_SIDES; ++s) {
            float p[3];
            ring_point(p, &rings[i], angle_offset + 2.0f * PI_F * (float)s / RING_SIDES);
            mesh_add_vertex(m, p, (float)s / RING_SIDES, rings[i].v, &rings[i]);
        }
        mesh_add_weld(m, base[i], base[i] + RING_SIDES);
    }
    for (int i = 0; i + 1 < count; ++i) {
        float mid[3];
        v3_lerp(mid, rings[i].center, rings[i + 1].center, 0.5f);
        for (int s = 0; s < RING_SIDES; ++s) {
            const int a = base[i] + s, b = base[i] + s + 1;
            const int c = base[i + 1] + s + 1, d = base[i + 1] + s;
            float centroid[3], out[3];
            v3_lerp(centroid, m->verts[a].pos, m->verts[c].pos, 0.5f);
            v3_sub(out, centroid, mid);
            mesh_add_triangle(m, a, b, c, out);
            mesh_add_triangle(m, a, c, d, out);
        }
    }
    for (int end = 0; end < 2; ++end) {
        const float extent = end ? cap_end : cap_start;
        if (extent <= 0.0f)
            continue;
        const ring *r = end ? &rings[count - 1] : &rings[0];
        const int rim = end ? base[count - 1] : base[0];
        float outward[3], tip[3];
        v3_scale(outward, r->axis, end ? 1.0f : -1.0f);
        v3_mad(tip, r->center, outward, extent);
        const int center = mesh_add_vertex(m, tip, 0.5f, r->v, r);
        for (int s = 0; s < RING_SIDES; ++s)
            mesh_add_triangle(m, center, rim + s, rim + s + 1, outward);
    }
}

/* Area-weighted face normals, averaged across UV seams. */
static void mesh_compute_normals(mesh *m)
{
    for (int i = 0; i < m->vert_count; ++i)
        v3_set(m->verts[i].normal, 0, 0, 0);
    for (int t = 0; t < m->tri_count; ++t) {
        const int *idx = &m->indices[t * 3];
        float e1[3], e2[3], n[3];
        v3_sub(e1, m->verts[idx[1]].pos, m->verts[idx[0]].pos);
        v3_sub(e2, m->verts[idx[2]].pos, m->verts[idx[0]].pos);
        v3_cross(n, e1, e2);
        for (int k = 0; k < 3; ++k)
            v3_add(m->verts[idx[k]].normal, m->verts[idx[k]].normal, n);
    }
    for (int w = 0; w < m->weld_count; ++w) {
        float sum[3];
        vertex *a = &m->verts[m->welds[w][0]];
        vertex *b = &m->verts[m->welds[w][1]];
        v3_add(sum, a->normal, b->normal);
        memcpy(a->normal, sum, sizeof sum);
        memcpy(b->normal, sum, sizeof sum);
    }
    for (int i = 0; i < m->vert_count; ++i) {
        if (v3_length(m->verts[i].normal) <= 0.0f)
            die("internal: vertex %d has no normal", i);
        v3_normalize(m->verts[i].normal, m->verts[i].normal);
    }
}

/* ---- skin weights along a chain of bones ----------------------------------
 * A part is parameterised by an arc coordinate s along its chain. Bone k
 * owns s between boundary[k-1] and boundary[k]; around each boundary the
 * weight moves from one bone to the next with a smoothstep over
 * 2 * half_width, so a ring on a joint is split 50/50. */
typedef struct chain {
    int bone_count;
    int bone[4];
    float boundary[3];
    float half_width[3];
} chain;

static void chain_weights(const chain *c, float s, ring *r)
{
    int k = 0;
    while (k < c->bone_count - 1 && s >= c->boundary[k])
        ++k;
    r->influence_count = 1;
    r->joint[0] = c->bone[k];
    r->weight[0] = 1.0f;
    for (int b = 0; b < c->bone_count - 1; ++b) {
        const float h = c->half_width[b];
        const float f = smoothstep01((s - (c->boundary[b] - h)) / (2.0f * h));
        if (f > 0.0f && f < 1.0f) {
            r->influence_count = 2;
            r->joint[0] = c->bone[b];
            r->weight[0] = 1.0f - f;
            r->joint[1] = c->bone[b + 1];
            r->weight[1] = f;
            break;
        }
    }
}

/* ---- body parts ---------------------------------------------------------- */

typedef struct height_ring {
    float y, radius_side, radius_front, z;
} height_ring;

static void build_torso(mesh *m, const skeleton *sk)
{
    /* y, half width, half depth, centre z */
    static const height_ring rings_def[] = {
        {0.86f, 0.130f, 0.090f, 0.0f},  {0.90f, 0.155f, 0.100f, 0.0f},
        {0.96f, 0.160f, 0.100f, 0.0f},  {1.02f, 0.150f, 0.092f, 0.0f},
        {1.08f, 0.142f, 0.088f, 0.0f},  {1.14f, 0.145f, 0.092f, 0.005f},
        {1.21f, 0.155f, 0.100f, 0.01f}, {1.28f, 0.165f, 0.105f, 0.01f},
        {1.35f, 0.175f, 0.105f, 0.01f}, {1.41f, 0.180f, 0.100f, 0.0f},
        {1.46f, 0.165f, 0.085f, 0.0f},  {1.49f, 0.110f, 0.065f, 0.0f},
    };
    const int n = (int)(sizeof rings_def / sizeof rings_def[0]);
    const chain c = {3,
                     {J_PELVIS, J_SPINE, J_CHEST},
                     {sk->global[J_SPINE][13], sk->global[J_CHEST][13]},
                     {0.05f, 0.07f}};
    ring rings[16];
    for (int i = 0; i < n; ++i) {
        ring *r = &rings[i];
        v3_set(r->center, 0.0f, rings_def[i].y, rings_def[i].z);
        v3_set(r->axis, 0, 1, 0);
        v3_set(r->front, 0, 0, 1);
        ring_orthonormalize(r);
        r->radius_side = rings_def[i].radius_side;
        r->radius_front = rings_def[i].radius_front;
        r->v = band_v(BAND_TORSO, torso_f(rings_def[i].y));
        chain_weights(&c, rings_def[i].y, r);
    }
    mesh_add_tube(m, rings, n, 0.02f, TORSO_Y_TOP - rings_def[n - 1].y, 0.0f);
}

static void build_head(mesh *m, const skeleton *sk)
{
    static const height_ring rings_def[] = {
        {1.46f, 0.050f, 0.050f, 0.0f},    {1.50f, 0.050f, 0.052f, 0.0f},
        {1.56f, 0.052f, 0.055f, 0.005f},  {1.60f, 0.065f, 0.075f, 0.015f},
        {1.63f, 0.080f, 0.095f, 0.015f},  {1.68f, 0.092f, 0.105f, 0.015f},
        {1.73f, 0.092f, 0.105f, 0.012f},  {1.77f, 0.080f, 0.090f, 0.010f},
        {1.795f, 0.050f, 0.060f, 0.008f},
    };
    const int n = (int)(sizeof rings_def / sizeof rings_def[0]);
    const chain c = {3,
                     {J_CHEST, J_NECK, J_HEAD},
                     {sk->global[J_NECK][13], sk->global[J_HEAD][13]},
                     {0.03f, 0.04f}};
    ring rings[16];
    for (int i = 0; i < n; ++i) {
        ring *r = &rings[i];
        v3_set(r->center, 0.0f, rings_def[i].y, rings_def[i].z);
        v3_set(r->axis, 0, 1, 0);
        v3_set(r->front, 0, 0, 1);
        ring_orthonormalize(r);
        r->radius_side = rings_def[i].radius_side;
        r->radius_front = rings_def[i].radius_front;
        r->v = band_v(BAND_HEAD, head_f(rings_def[i].y));
        chain_weights(&c, rings_def[i].y, r);
    }
    mesh_add_tube(m, rings, n, 0.0f, HEAD_Y_TOP - rings_def[n - 1].y, 0.0f);
}

/* A limb ring placed by segment of the limb's polyline and fraction along
 * it; a negative fraction on segment 0 extends back past the first joint. */
typedef struct limb_ring {
    int segment;
    float fraction;
    float radius_front, radius_side;
    int band;
} limb_ring;

/* points[0..point_count) is the limb's polyline through its joints (and
 * the tip, if any); bones[0] is the part's parent, which owns what lies
 * before points[0], and bones[k] owns segment k-1 .. k. With tip_joint >= 0
 * the last ring is split evenly between the last bone and tip_joint. */
static void build_limb(mesh *m, const float points[][3], int point_count, const int bones[],
                       const float half_width[], const limb_ring *defs, int count,
                       const float front_hint[3], int tip_joint)
{
    float arc[8];
    arc[0] = 0.0f;
    for (int i = 1; i < point_count; ++i) {
        float d[3];
        v3_sub(d, points[i], points[i - 1]);
        arc[i] = arc[i - 1] + v3_length(d);
    }
    chain c = {point_count, {0}, {0}, {0}};
    for (int i = 0; i < point_count && i < 4; ++i)
        c.bone[i] = bones[i];
    for (int i = 0; i + 1 < point_count && i < 3; ++i) {
        c.boundary[i] = arc[i];
        c.half_width[i] = half_width[i];
    }

    /* v runs along each band's stretch of rings. */
    float band_start[BAND_COUNT], band_end[BAND_COUNT];
    for (int b = 0; b < BAND_COUNT; ++b) {
        band_start[b] = 1e9f;
        band_end[b] = -1e9f;
    }
    float s_of[32];
    for (int i = 0; i < count; ++i) {
        const int seg = defs[i].segment;
        s_of[i] = arc[seg] + defs[i].fraction * (arc[seg + 1] - arc[seg]);
        const int b = defs[i].band;
        band_start[b] = s_of[i] < band_start[b] ? s_of[i] : band_start[b];
        band_end[b] = s_of[i] > band_end[b] ? s_of[i] : band_end[b];
    }

    ring rings[32];
    for (int i = 0; i < count; ++i) {
        ring *r = &rings[i];
        const int seg = defs[i].segment;
        v3_sub(r->axis, points[seg + 1], points[seg]);
        v3_lerp(r->center, points[seg], points[seg + 1], defs[i].fraction);
        memcpy(r->front, front_hint, sizeof r->front);
        ring_orthonormalize(r);
        r->radius_front = defs[i].radius_front;
        r->radius_side = defs[i].radius_side;
        const int b = defs[i].band;
        const float span = band_end[b] - band_start[b];
        r->v = band_v(b, span > 0.0f ? (s_of[i] - band_start[b]) / span : 0.5f);
        chain_weights(&c, s_of[i], r);
        if (tip_joint >= 0 && i == count - 1) {
            r->influence_count = 2;
            r->joint[0] = bones[point_count - 1];
            r->weight[0] = 0.5f;
            r->joint[1] = tip_joint;
            r->weight[1] = 0.5f;
        }
    }
    mesh_add_tube(m, rings, count, 0.01f, 0.012f, 0.0f);
}

static void build_arm(mesh *m, const skeleton *sk, int clavicle, int upperarm, int forearm,
                      int hand)
{
    static const limb_ring defs[] = {
        {0, -0.25f, 0.055f, 0.055f, BAND_SLEEVE}, {0, 0.00f, 0.058f, 0.055f, BAND_SLEEVE},
        {0, 0.20f, 0.052f, 0.050f, BAND_SLEEVE},  {0, 0.45f, 0.048f, 0.046f, BAND_SLEEVE},
        {0, 0.70f, 0.044f, 0.042f, BAND_SLEEVE},  {0, 0.90f, 0.040f, 0.040f, BAND_SLEEVE},
        {1, 0.00f, 0.040f, 0.038f, BAND_SLEEVE},  {1, 0.12f, 0.041f, 0.038f, BAND_SLEEVE},
        {1, 0.35f, 0.042f, 0.037f, BAND_SLEEVE},  {1, 0.60f, 0.036f, 0.032f, BAND_SLEEVE},
        {1, 0.88f, 0.032f, 0.027f, BAND_SLEEVE},  {1, 0.94f, 0.029f, 0.024f, BAND_HAND},
        {2, 0.00f, 0.030f, 0.022f, BAND_HAND},    {2, 0.30f, 0.045f, 0.018f, BAND_HAND},
        {2, 0.65f, 0.045f, 0.016f, BAND_HAND},    {2, 0.92f, 0.035f, 0.014f, BAND_HAND},
    };
    float points[4][3];
    joint_position(points[0], sk, upperarm);
    joint_position(points[1], sk, forearm);
    joint_position(points[2], sk, hand);
    /* The fingertip continues along the hand's local X, the way the forearm
     * and hand were placed. */
    const float tip[3] = {k_joints[hand].translation[0] > 0.0f ? HAND_LENGTH : -HAND_LENGTH, 0, 0};
    skr_mat4_transform_point(points[3], sk->global[hand], tip);
    const int bones[4] = {clavicle, upperarm, forearm, hand};
    const float half_width[3] = {0.06f, 0.05f, 0.03f};
    const float front[3] = {0, 0, 1};
    build_limb(m, (const float(*)[3])points, 4, bones, half_width, defs,
               (int)(sizeof defs / sizeof defs[0]), front, -1);
}

static void build_leg(mesh *m, const skeleton *sk, int thigh, int shin, int foot)
{
    static const limb_ring defs[] = {
        {0, -0.18f, 0.085f, 0.085f, BAND_TROUSERS}, {0, 0.00f, 0.088f, 0.088f, BAND_TROUSERS},
        {0, 0.20f, 0.082f, 0.080f, BAND_TROUSERS},  {0, 0.45f, 0.072f, 0.070f, BAND_TROUSERS},
        {0, 0.70f, 0.062f, 0.060f, BAND_TROUSERS},  {0, 0.90f, 0.055f, 0.055f, BAND_TROUSERS},
        {1, 0.00f, 0.054f, 0.052f, BAND_TROUSERS},  {1, 0.10f, 0.056f, 0.052f, BAND_TROUSERS},
        {1, 0.30f, 0.060f, 0.054f, BAND_TROUSERS},  {1, 0.55f, 0.050f, 0.046f, BAND_TROUSERS},
        {1, 0.80f, 0.041f, 0.039f, BAND_TROUSERS},  {1, 1.00f, 0.038f, 0.036f, BAND_TROUSERS},
    };
    float points[3][3];
    joint_position(points[0], sk, thigh);
    joint_position(points[1], sk, shin);
    joint_position(points[2], sk, foot);
    const int bones[3] = {J_PELVIS, thigh, shin};
    const float half_width[2] = {0.07f, 0.05f};
    const float front[3] = {0, 0, 1};
    /* The polyline ends at the ankle; the shoe below belongs to the foot
     * bone, and the leg's last ring is shared between shin and foot. */
    build_limb(m, (const float(*)[3])points, 3, bones, half_width, defs,
               (int)(sizeof defs / sizeof defs[0]), front, foot);
}

/* The shoe: a tube from heel to toe along +Z with its flat bottom face on
 * the ground, all on the foot bone. */
static void build_foot(mesh *m, const skeleton *sk, int foot)
{
    /* z from the ankle, half height, half width */
    static const float defs[][3] = {
        {-0.060f, 0.045f, 0.040f}, {-0.035f, 0.050f, 0.045f}, {0.030f, 0.052f, 0.048f},
        {0.100f, 0.040f, 0.050f},  {0.150f, 0.030f, 0.046f},  {0.185f, 0.024f, 0.036f},
    };
    const int n = (int)(sizeof defs / sizeof defs[0]);
    float ankle[3];
    joint_position(ankle, sk, foot);
    const float flat = cosf(PI_F / RING_SIDES); /* the bottom face's distance at radius 1 */
    ring rings[8];
    for (int i = 0; i < n; ++i) {
        ring *r = &rings[i];
        v3_set(r->center, ankle[0], defs[i][1] * flat, ankle[2] + defs[i][0]);
        v3_set(r->axis, 0, 0, 1);
        v3_set(r->front, 0, 1, 0);
        ring_orthonormalize(r);
        r->radius_front = defs[i][1];
        r->radius_side = defs[i][2];
        r->v = band_v(BAND_SHOE, (float)i / (float)(n - 1));
        r->influence_count = 1;
        r->joint[0] = foot;
        r->weight[0] = 1.0f;
    }
    mesh_add_tube(m, rings, n, 0.015f, 0.015f, PI_F / RING_SIDES);
}

static void mesh_build(mesh *m, const skeleton *sk)
{
    build_torso(m, sk);
    build_head(m, sk);
    build_arm(m, sk, J_CLAVICLE_L, J_UPPERARM_L, J_FOREARM_L, J_HAND_L);
    build_arm(m, sk, J_CLAVICLE_R, J_UPPERARM_R, J_FOREARM_R, J_HAND_R);
    build_leg(m, sk, J_THIGH_L, J_SHIN_L, J_FOOT_L);
    build_leg(m, sk, J_THIGH_R, J_SHIN_R, J_FOOT_R);
    build_foot(m, sk, J_FOOT_L);
    build_foot(m, sk, J_FOOT_R);
    mesh_compute_normals(m);

    for (int i = 0; i < m->vert_count; ++i) {
        float sum = 0.0f;
        for (int k = 0; k < m->verts[i].influence_count; ++k)
            sum += m->verts[i].weight[k];
        if (fabsf(sum - 1.0f) > 1e-5f)
            die("internal: weights of vertex %d sum to %f", i, (double)sum);
    }
}

/* ======================================================================
 * texture painter
 * ====================================================================== */

typedef struct rgb {
    uint8_t r, g, b;
} rgb;

static const rgb k_skin = {236, 188, 150};
static const rgb k_skin_shade = {214, 160, 124};
static const rgb k_hair = {72, 46, 28};
static const rgb k_eye_white = {245, 245, 240};
static const rgb k_pupil = {40, 60, 110};
static const rgb k_mouth = {160, 58, 58};
static const rgb k_shirt = {36, 112, 196};
static const rgb k_stripe = {238, 238, 228};
static const rgb k_belt = {96, 62, 30};
static const rgb k_buckle = {220, 186, 60};
static const rgb k_trousers = {58, 62, 84};
static const rgb k_seam = {92, 98, 126};
static const rgb k_shoe = {44, 34, 30};
static const rgb k_sole = {176, 172, 164};

/* Ellipse test in (u, y) around a face feature. */
static int in_ellipse(float u, float y, float cu, float cy, float ru, float ry)
{
    const float du = (u - cu) / ru, dy = (y - cy) / ry;
    return du * du + dy * dy <= 1.0f;
}

static rgb paint_head(float u, float f)
{
    const float y = HEAD_Y_TOP - f * (HEAD_Y_TOP - HEAD_Y_BOTTOM);
    const float front = fabsf(u - 0.5f); /* 0 at the face, 0.5 at the back */
    if (y > 1.752f || (y > 1.64f && front > 0.29f) || (y > 1.70f && front > 0.2f))
        return k_hair;
    for (int side = -1; side <= 1; side += 2) {
        const float eu = 0.5f + 0.045f * (float)side;
        if (in_ellipse(u, y, eu, 1.727f, 0.024f, 0.0035f))
            return k_hair; /* eyebrow */
        if (in_ellipse(u, y, eu, 1.705f, 0.008f, 0.008f))
            return k_pupil;
        if (in_ellipse(u, y, eu, 1.705f, 0.020f, 0.010f))
            return k_eye_white;
    }
    if (in_ellipse(u, y, 0.5f, 1.645f, 0.035f, 0.0045f))
        return k_mouth;
    if (in_ellipse(u, y, 0.5f, 1.675f, 0.010f, 0.014f))
        return k_skin_shade; /* nose */
    return k_skin;
}

static rgb paint_torso(float u, float f)
{
    const float y = TORSO_Y_TOP - f * (TORSO_Y_TOP - TORSO_Y_BOTTOM);
    if (y < 0.955f)
        return k_trousers;
    if (y < 0.995f)
        return fabsf(u - 0.5f) < 0.025f ? k_buckle : k_belt;
    if (y > 1.40f && fabsf(u - 0.5f) < (y - 1.40f) * 0.9f)
        return k_skin; /* V neck */
    if (fmodf(y - 0.9f, 0.08f) < 0.022f)
        return k_stripe;
    return k_shirt;
}

static rgb paint_sleeve(float u, float f)
{
    (void)u;
    if (f > 0.90f)
        return k_stripe; /* cuff */
    if (fmodf(f, 0.16f) < 0.045f)
        return k_stripe;
    return k_shirt;
}

static rgb paint_trousers(float u, float f)
{
    (void)f;
    if (fabsf(u - 0.25f) < 0.006f || fabsf(u - 0.75f) < 0.006f)
        return k_seam;
    return k_trousers;
}

static rgb paint_shoe(float u, float f)
{
    if (u > 0.875f)
        return k_sole;
    if (f > 0.22f && f < 0.6f && fabsf(u - 0.5f) < 0.05f && fmodf(f, 0.08f) < 0.03f)
        return k_stripe; /* laces */
    return k_shoe;
}

static void texture_paint(uint8_t *pixels)
{
    for (int py = 0; py < TEX_SIZE; ++py) {
        const float v = ((float)py + 0.5f) / TEX_SIZE;
        int band = BAND_COUNT - 1;
        for (int b = 0; b < BAND_COUNT; ++b)
            if (v < k_band_v[b][1]) {
                band = b;
                break;
            }
        const float f = band_f(band, v);
        for (int px = 0; px < TEX_SIZE; ++px) {
            const float u = ((float)px + 0.5f) / TEX_SIZE;
            rgb c;
            switch (band) {
            case BAND_HEAD:
                c = paint_head(u, f);
                break;
            case BAND_TORSO:
                c = paint_torso(u, f);
                break;
            case BAND_SLEEVE:
                c = paint_sleeve(u, f);
                break;
            case BAND_HAND:
                c = k_skin;
                break;
            case BAND_TROUSERS:
                c = paint_trousers(u, f);
                break;
            default:
                c = paint_shoe(u, f);
                break;
            }
            uint8_t *out = &pixels[(py * TEX_SIZE + px) * 3];
            out[0] = c.r;
            out[1] = c.g;
            out[2] = c.b;
        }
    }
}

/* ======================================================================
 * the "wave" clip of the .x character
 *
 * Each key is a rotation relative to the bind pose, Rz * Ry * Rx in the
 * joint's local frame (degrees). Key times are in ticks, deliberately
 * uneven; every track starts and ends on the bind pose so the clip loops.
 * ====================================================================== */

#define WAVE_TICKS_PER_SECOND 30
#define WAVE_LAST_TICK 60

typedef struct rot_key {
    int tick;
    float x, y, z;
} rot_key;

typedef struct rot_track {
    int joint;
    const rot_key *keys;
    int key_count;
} rot_track;

typedef struct pos_key {
    int tick;
    float dx, dy, dz; /* metres, relative to the bind translation */
} pos_key;

#define KEYS(name) name, (int)(sizeof name / sizeof name[0])

static const rot_key k_pelvis_rot[] = {
    {0, 0, 0, 0}, {11, 0, 3, 0}, {26, 0, -2, 0}, {43, 0, 3, 0}, {60, 0, 0, 0}};
static const rot_key k_spine_rot[] = {
    {0, 0, 0, 0}, {13, 2, 0, -1}, {30, -1, 0, 1.5f}, {47, 2, 0, -1}, {60, 0, 0, 0}};
static const rot_key k_chest_rot[] = {{0, 0, 0, 0},       {10, -2.5f, -4, 0}, {24, 1.5f, -6, 0},
                                      {37, -2.5f, -6, 0}, {51, 1, -2, 0},     {60, 0, 0, 0}};
static const rot_key k_neck_rot[] = {{0, 0, 0, 0}, {22, 4, -8, 0}, {40, 0, -10, 0}, {60, 0, 0, 0}};
static const rot_key k_head_rot[] = {{0, 0, 0, 0},     {9, 0, -10, 0},   {20, -6, -28, 4},
                                     {34, 4, -30, -4}, {40, -2, -22, 0}, {53, 3, 8, 0},
                                     {60, 0, 0, 0}};
static const rot_key k_clavicle_r_rot[] = {
    {0, 0, 0, 0}, {13, 0, 0, -12}, {47, 0, 0, -12}, {60, 0, 0, 0}};
static const rot_key k_upperarm_r_rot[] = {{0, 0, 0, 0},     {5, 0, 8, -15},  {13, 0, 20, -58},
                                           {47, 0, 20, -58}, {54, 0, 8, -20}, {60, 0, 0, 0}};
static const rot_key k_forearm_r_rot[] = {
    {0, 0, 0, 0},    {5, 0, 0, -20},   {13, 0, 0, -85}, {20, 0, 0, -55}, {27, 0, 0, -100},
    {34, 0, 0, -55}, {40, 0, 0, -100}, {47, 0, 0, -75}, {54, 0, 0, -30}, {60, 0, 0, 0}};
static const rot_key k_hand_r_rot[] = {{0, 0, 0, 0},    {13, 0, 0, -10}, {20, 0, 0, 15},
                                       {27, 0, 0, -20}, {34, 0, 0, 15},  {40, 0, 0, -20},
                                       {47, 0, 0, 0},   {60, 0, 0, 0}};
static const rot_key k_upperarm_l_rot[] = {
    {0, 0, 0, 0}, {17, 0, -4, 3}, {38, 0, 3, -2}, {60, 0, 0, 0}};
static const rot_key k_forearm_l_rot[] = {{0, 0, 0, 0}, {25, 0, -12, 0}, {60, 0, 0, 0}};

static const rot_track k_wave_rot[] = {
    {J_PELVIS, KEYS(k_pelvis_rot)},
    {J_SPINE, KEYS(k_spine_rot)},
    {J_CHEST, KEYS(k_chest_rot)},
    {J_NECK, KEYS(k_neck_rot)},
    {J_HEAD, KEYS(k_head_rot)},
    {J_CLAVICLE_R, KEYS(k_clavicle_r_rot)},
    {J_UPPERARM_R, KEYS(k_upperarm_r_rot)},
    {J_FOREARM_R, KEYS(k_forearm_r_rot)},
    {J_HAND_R, KEYS(k_hand_r_rot)},
    {J_UPPERARM_L, KEYS(k_upperarm_l_rot)},
    {J_FOREARM_L, KEYS(k_forearm_l_rot)},
};

/* A little weight shift and breathing bob on the root. */
static const pos_key k_pelvis_pos[] = {
    {0, 0, 0, 0},        {8, 0.005f, -0.006f, 0},   {20, 0.012f, 0, 0}, {30, 0.008f, -0.008f, 0},
    {41, -0.006f, 0, 0}, {52, -0.004f, -0.005f, 0}, {60, 0, 0, 0}};

/* ======================================================================
 * .x writer
 * ====================================================================== */

/* The mirror between design space and the .x file; assimp's import undoes
 * it. A point or vector is mirrored componentwise, a matrix as S * M * S,
 * and a key quaternion (which .x stores as the inverse rotation, w first)
 * turns out to be the design quaternion with its vector part mirrored. */
static const float xfile_mirror[3] = {1.0f, 1.0f, -1.0f};

static void x_put_vec3(FILE *f, const float v[3])
{
    for (int i = 0; i < 3; ++i) {
        put_float(f, v[i] * xfile_mirror[i], 6);
        fputc(';', f);
    }
}

static void x_put_matrix(FILE *f, const float m[16], const char *indent)
{
    /* .x stores a row-vector matrix row by row, which is the column-vector
     * matrix column by column: skr's layout, element for element. */
    fputs(indent, f);
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            const float s = (r < 3 ? xfile_mirror[r] : 1.0f) * (c < 3 ? xfile_mirror[c] : 1.0f);
            put_float(f, m[c * 4 + r] * s, 6);
            fputs(c == 3 && r == 3 ? ";;\n" : ",", f);
        }
        if (c == 1)
            fprintf(f, "\n%s", indent);
    }
}

static void x_write_frame(FILE *f, const skeleton *sk, int joint, int depth)
{
    char indent[64];
    const int n = depth * 2 < 60 ? depth * 2 : 60;
    memset(indent, ' ', (size_t)n);
    indent[n] = '\0';
    fprintf(f, "%sFrame %s {\n", indent, k_joints[joint].name);
    fprintf(f, "%s  FrameTransformMatrix {\n", indent);
    char inner[70];
    snprintf(inner, sizeof inner, "%s    ", indent);
    x_put_matrix(f, sk->local[joint], inner);
    fprintf(f, "%s  }\n", indent);
    for (int c = 0; c < JOINT_COUNT; ++c)
        if (k_joints[c].parent == joint)
            x_write_frame(f, sk, c, depth + 1);
    fprintf(f, "%s}\n", indent);
}

static void x_write_mesh(FILE *f, const mesh *m, const skeleton *sk)
{
    fprintf(f, "  Frame body {\n");
    fprintf(f, "    FrameTransformMatrix {\n");
    float identity[16];
    skr_mat4_identity(identity);
    x_put_matrix(f, identity, "      ");
    fprintf(f, "    }\n");
    fprintf(f, "    Mesh body_mesh {\n");

    fprintf(f, "      %d;\n", m->vert_count);
    for (int i = 0; i < m->vert_count; ++i) {
        fputs("      ", f);
        x_put_vec3(f, m->verts[i].pos);
        fputs(i + 1 < m->vert_count ? ",\n" : ";\n", f);
    }
    /* The mirror flips handedness, so the winding is reversed too. */
    fprintf(f, "      %d;\n", m->tri_count);
    for (int t = 0; t < m->tri_count; ++t) {
        const int *idx = &m->indices[t * 3];
        fprintf(f, "      3;%d,%d,%d;%s\n", idx[0], idx[2], idx[1],
                t + 1 < m->tri_count ? "," : ";");
    }

    fprintf(f, "      MeshNormals {\n        %d;\n", m->vert_count);
    for (int i = 0; i < m->vert_count; ++i) {
        fputs("        ", f);
        x_put_vec3(f, m->verts[i].normal);
        fputs(i + 1 < m->vert_count ? ",\n" : ";\n", f);
    }
    fprintf(f, "        %d;\n", m->tri_count);
    for (int t = 0; t < m->tri_count; ++t) {
        const int *idx = &m->indices[t * 3];
        fprintf(f, "        3;%d,%d,%d;%s\n", idx[0], idx[2], idx[1],
                t + 1 < m->tri_count ? "," : ";");
    }
    fprintf(f, "      }\n");

    fprintf(f, "      MeshTextureCoords {\n        %d;\n", m->vert_count);
    for (int i = 0; i < m->vert_count; ++i) {
        fputs("        ", f);
        put_float(f, m->verts[i].uv[0], 6);
        fputc(';', f);
        put_float(f, m->verts[i].uv[1], 6);
        fputs(i + 1 < m->vert_count ? ";,\n" : ";;\n", f);
    }
    fprintf(f, "      }\n");

    /* The texture modulates a white diffuse, the usual .x convention. */
    fprintf(f, "      MeshMaterialList {\n        1;\n        %d;\n", m->tri_count);
    for (int t = 0; t < m->tri_count; ++t)
        fputs(t + 1 < m->tri_count ? "        0,\n" : "        0;;\n", f);
    fprintf(f, "        Material skin_material {\n");
    fprintf(f, "          1.000000;1.000000;1.000000;1.000000;;\n");
    fprintf(f, "          12.000000;\n");
    fprintf(f, "          0.100000;0.100000;0.100000;;\n");
    fprintf(f, "          0.000000;0.000000;0.000000;;\n");
    fprintf(f, "          TextureFilename {\n            \"sample_skin.png\";\n          }\n");
    fprintf(f, "        }\n      }\n");

    /* XSkinMeshHeader: the most bones on one vertex and on one face. */
    int max_per_vertex = 0, max_per_face = 0;
    for (int i = 0; i < m->vert_count; ++i)
        if (m->verts[i].influence_count > max_per_vertex)
            max_per_vertex = m->verts[i].influence_count;
    for (int t = 0; t < m->tri_count; ++t) {
        int seen[JOINT_COUNT] = {0}, distinct = 0;
        for (int k = 0; k < 3; ++k) {
            const vertex *v = &m->verts[m->indices[t * 3 + k]];
            for (int w = 0; w < v->influence_count; ++w)
                if (!seen[v->joint[w]]++)
                    ++distinct;
        }
        if (distinct > max_per_face)
            max_per_face = distinct;
    }
    fprintf(f, "      XSkinMeshHeader {\n        %d;\n        %d;\n        %d;\n      }\n",
            max_per_vertex, max_per_face, JOINT_COUNT);

    for (int j = 0; j < JOINT_COUNT; ++j) {
        int count = 0;
        for (int i = 0; i < m->vert_count; ++i)
            for (int w = 0; w < m->verts[i].influence_count; ++w)
                count += m->verts[i].joint[w] == j;
        if (count == 0)
            die("internal: joint %s skins no vertex", k_joints[j].name);
        fprintf(f, "      SkinWeights {\n        \"%s\";\n        %d;\n", k_joints[j].name, count);
        int written = 0;
        for (int i = 0; i < m->vert_count; ++i)
            for (int w = 0; w < m->verts[i].influence_count; ++w)
                if (m->verts[i].joint[w] == j)
                    fprintf(f, "        %d%s\n", i, ++written < count ? "," : ";");
        written = 0;
        for (int i = 0; i < m->vert_count; ++i)
            for (int w = 0; w < m->verts[i].influence_count; ++w)
                if (m->verts[i].joint[w] == j) {
                    fputs("        ", f);
                    put_float(f, m->verts[i].weight[w], 6);
                    fputs(++written < count ? ",\n" : ";\n", f);
                }
        x_put_matrix(f, sk->inverse_bind[j], "        ");
        fprintf(f, "      }\n");
    }
    fprintf(f, "    }\n  }\n");
}

static void x_write_rotation_key(FILE *f, int tick, const float q[4])
{
    fprintf(f, "        %d;4;", tick);
    put_float(f, q[3], 6);
    for (int i = 0; i < 3; ++i) {
        fputc(',', f);
        put_float(f, q[i] * xfile_mirror[i], 6);
    }
    fputs(";;", f);
}

static void x_write_animation(FILE *f, const skeleton *sk)
{
    fprintf(f, "AnimationSet wave {\n");
    const int track_count = (int)(sizeof k_wave_rot / sizeof k_wave_rot[0]);
    for (int t = 0; t < track_count; ++t) {
        const rot_track *tr = &k_wave_rot[t];
        const char *name = k_joints[tr->joint].name;
        fprintf(f, "  Animation anim_%s {\n    { %s }\n", name, name);
        fprintf(f, "    AnimationKey {\n      0;\n      %d;\n", tr->key_count);
        for (int k = 0; k < tr->key_count; ++k) {
            const rot_key *key = &tr->keys[k];
            float delta[4], q[4];
            quat_from_euler_zyx(delta, key->x, key->y, key->z);
            skr_quat_mul(q, sk->rotation[tr->joint], delta);
            skr_quat_normalize(q, q);
            if (q[3] < 0.0f) /* one sign convention keeps the text stable */
                for (int i = 0; i < 4; ++i)
                    q[i] = -q[i];
            x_write_rotation_key(f, key->tick, q);
            fputs(k + 1 < tr->key_count ? ",\n" : ";\n", f);
        }
        fprintf(f, "    }\n");
        if (tr->joint == J_PELVIS) {
            const int n = (int)(sizeof k_pelvis_pos / sizeof k_pelvis_pos[0]);
            fprintf(f, "    AnimationKey {\n      2;\n      %d;\n", n);
            for (int k = 0; k < n; ++k) {
                const pos_key *key = &k_pelvis_pos[k];
                float p[3];
                const float d[3] = {key->dx, key->dy, key->dz};
                v3_add(p, k_joints[J_PELVIS].translation, d);
                fprintf(f, "        %d;3;", key->tick);
                x_put_vec3(f, p);
                fputs(k + 1 < n ? ";,\n" : ";;\n", f);
            }
            fprintf(f, "    }\n");
        }
        fprintf(f, "  }\n");
    }
    fprintf(f, "}\n");
}

static void x_write(FILE *f, const mesh *m, const skeleton *sk)
{
    fputs("xof 0303txt 0032\n", f);
    fputs("// sample.x - the skelconv project's own sample character, written by\n"
          "// tools/mksample (CC0-1.0). Left-handed, Y up, metres. Joints, skin and\n"
          "// the \"wave\" clip are computed, not modelled; see assets/sample/README.md.\n\n",
          f);
    fprintf(f, "AnimTicksPerSecond {\n  %d;\n}\n\n", WAVE_TICKS_PER_SECOND);
    fputs("Frame sample_root {\n  FrameTransformMatrix {\n", f);
    float identity[16];
    skr_mat4_identity(identity);
    x_put_matrix(f, identity, "    ");
    fputs("  }\n", f);
    x_write_frame(f, sk, J_PELVIS, 1);
    x_write_mesh(f, m, sk);
    fputs("}\n\n", f);
    x_write_animation(f, sk);
}

/* ======================================================================
 * the walk: a differently named T-pose skeleton in centimetres
 * ====================================================================== */

enum bvh_joint_id {
    B_HIPS,
    B_SPINE,
    B_CHEST,
    B_NECK,
    B_HEAD,
    B_LCOLLAR,
    B_LSHOULDER,
    B_LELBOW,
    B_LWRIST,
    B_RCOLLAR,
    B_RSHOULDER,
    B_RELBOW,
    B_RWRIST,
    B_LHIP,
    B_LKNEE,
    B_LANKLE,
    B_RHIP,
    B_RKNEE,
    B_RANKLE,
    BVH_JOINT_COUNT
};

typedef struct bvh_joint_def {
    const char *name;
    int parent;
    float offset[3]; /* cm, rest pose (T-pose), rotations all identity */
    int has_end_site;
    float end_site[3]; /* cm */
} bvh_joint_def;

/* In depth-first order, which is also the order of the motion channels. */
static const bvh_joint_def k_bvh[BVH_JOINT_COUNT] = {
    [B_HIPS] = {"Hips", -1, {0, 0, 0}, 0, {0, 0, 0}},
    [B_SPINE] = {"Spine", B_HIPS, {0, 10, 0}, 0, {0, 0, 0}},
    [B_CHEST] = {"Chest", B_SPINE, {0, 18, 0}, 0, {0, 0, 0}},
    [B_NECK] = {"Neck", B_CHEST, {0, 23, 0}, 0, {0, 0, 0}},
    [B_HEAD] = {"Head", B_NECK, {0, 9, 0}, 1, {0, 20, 0}},
    [B_LCOLLAR] = {"LeftCollar", B_CHEST, {3, 18, 0}, 0, {0, 0, 0}},
    [B_LSHOULDER] = {"LeftShoulder", B_LCOLLAR, {14, 0, 0}, 0, {0, 0, 0}},
    [B_LELBOW] = {"LeftElbow", B_LSHOULDER, {29, 0, 0}, 0, {0, 0, 0}},
    [B_LWRIST] = {"LeftWrist", B_LELBOW, {26, 0, 0}, 1, {18, 0, 0}},
    [B_RCOLLAR] = {"RightCollar", B_CHEST, {-3, 18, 0}, 0, {0, 0, 0}},
    [B_RSHOULDER] = {"RightShoulder", B_RCOLLAR, {-14, 0, 0}, 0, {0, 0, 0}},
    [B_RELBOW] = {"RightElbow", B_RSHOULDER, {-29, 0, 0}, 0, {0, 0, 0}},
    [B_RWRIST] = {"RightWrist", B_RELBOW, {-26, 0, 0}, 1, {-18, 0, 0}},
    [B_LHIP] = {"LeftHip", B_HIPS, {9, -6, 0}, 0, {0, 0, 0}},
    [B_LKNEE] = {"LeftKnee", B_LHIP, {0, -44, 0}, 0, {0, 0, 0}},
    [B_LANKLE] = {"LeftAnkle", B_LKNEE, {0, -42, 0}, 1, {0, -7, 16}},
    [B_RHIP] = {"RightHip", B_HIPS, {-9, -6, 0}, 0, {0, 0, 0}},
    [B_RKNEE] = {"RightKnee", B_RHIP, {0, -44, 0}, 0, {0, 0, 0}},
    [B_RANKLE] = {"RightAnkle", B_RKNEE, {0, -42, 0}, 1, {0, -7, 16}},
};

/* Gait: two cycles of 1.1 s at 60 Hz, 130 cm/s along +Z. Phases are
 * fractions of a cycle from the leg's own heel strike. */
#define WALK_RATE 60
#define WALK_CYCLE_S 1.1f
#define WALK_CYCLES 2
#define WALK_SPEED 130.0f        /* cm/s */
#define WALK_HEEL_AHEAD 36.0f    /* heel ahead of the hips at heel strike, cm */
#define WALK_FLAT_AT 0.08f       /* the foot is flat from here ... */
#define WALK_HEEL_OFF 0.38f      /* ... until the heel lifts ... */
#define WALK_TOE_OFF 0.62f       /* ... and the toe leaves the ground */
#define WALK_STRIKE_PITCH 15.0f  /* toes up at heel strike, degrees */
#define WALK_TOE_OFF_PITCH 35.0f /* heel up at toe off, degrees */
#define WALK_LIFT 7.0f           /* extra ankle lift in mid-swing, cm */
#define WALK_HIP_HEIGHT 91.0f
#define WALK_HIP_BOB 2.5f

/* The foot's ground contact points relative to the ankle, in the foot's
 * frame (equal to the rest frame: the ankle's end site points at the toe). */
static const float k_heel_from_ankle[3] = {0, -7, -5};
static const float k_toe_from_ankle[3] = {0, -7, 16};

typedef struct foot_pose {
    float ankle[3]; /* world, cm */
    float rotation[4];
} foot_pose;

static void foot_rotation(float out[4], float pitch_deg)
{
    /* positive pitch lifts the toes */
    quat_axis_angle(out, 1, 0, 0, DEG(-pitch_deg));
}

/* Ankle from a fixed contact point of the foot. */
static void foot_from_contact(foot_pose *out, const float contact[3],
                              const float contact_from_ankle[3], float pitch_deg)
{
    float r[3];
    foot_rotation(out->rotation, pitch_deg);
    skr_quat_rotate(r, out->rotation, contact_from_ankle);
    v3_sub(out->ankle, contact, r);
}

/* Where a foot is at time t. Between its strikes the heel lands
 * WALK_HEEL_AHEAD in front of the hips, rolls flat, stays planted while the
 * body passes over it, rolls up onto the toe tip, then swings forward in an arc to
 * the next strike one stride ahead. */
static void walk_foot(foot_pose *out, float t, float phase_offset, float lateral)
{
    const float cycles = t / WALK_CYCLE_S - phase_offset;
    const float k = floorf(cycles);
    const float phase = cycles - k;
    const float stride = WALK_SPEED * WALK_CYCLE_S;
    const float strike_z = WALK_SPEED * (k + phase_offset) * WALK_CYCLE_S + WALK_HEEL_AHEAD;
    float heel[3] = {lateral, 0, strike_z};

    if (phase < WALK_HEEL_OFF) {
        const float roll = smoothstep01(phase / WALK_FLAT_AT);
        foot_from_contact(out, heel, k_heel_from_ankle, WALK_STRIKE_PITCH * (1.0f - roll));
        return;
    }
    float toe[3];
    v3_add(toe, heel, (const float[3]){0, 0, k_toe_from_ankle[2] - k_heel_from_ankle[2]});
    if (phase < WALK_TOE_OFF) {
        const float lift = smoothstep01((phase - WALK_HEEL_OFF) / (WALK_TOE_OFF - WALK_HEEL_OFF));
        foot_from_contact(out, toe, k_toe_from_ankle, -WALK_TOE_OFF_PITCH * lift);
        return;
    }
    foot_pose from, to;
    foot_from_contact(&from, toe, k_toe_from_ankle, -WALK_TOE_OFF_PITCH);
    float next_heel[3] = {lateral, 0, strike_z + stride};
    foot_from_contact(&to, next_heel, k_heel_from_ankle, WALK_STRIKE_PITCH);
    const float s = (phase - WALK_TOE_OFF) / (1.0f - WALK_TOE_OFF);
    const float e = smoothstep01(s);
    v3_lerp(out->ankle, from.ankle, to.ankle, e);
    out->ankle[1] += WALK_LIFT * sinf(PI_F * s);
    foot_rotation(out->rotation,
                  -WALK_TOE_OFF_PITCH + (WALK_STRIKE_PITCH + WALK_TOE_OFF_PITCH) * e);
}

typedef struct bvh_frame {
    float hips_position[3];
    float local[BVH_JOINT_COUNT][4];
} bvh_frame;

static void global_rotation(float out[4], const bvh_frame *fr, int joint)
{
    skr_quat_identity(out);
    for (int j = joint; j >= 0; j = k_bvh[j].parent) {
        float t[4];
        skr_quat_mul(t, fr->local[j], out);
        memcpy(out, t, sizeof t);
    }
}

static void global_position(float out[3], const bvh_frame *fr, int joint)
{
    /* p = R_parent * offset + parent position, walked from the root down. */
    int path[BVH_JOINT_COUNT], n = 0;
    for (int j = joint; j >= 0; j = k_bvh[j].parent)
        path[n++] = j;
    float pos[3], rot[4];
    memcpy(pos, fr->hips_position, sizeof pos);
    memcpy(rot, fr->local[B_HIPS], sizeof rot);
    for (int i = n - 2; i >= 0; --i) {
        float o[3], t[4];
        skr_quat_rotate(o, rot, k_bvh[path[i]].offset);
        v3_add(pos, pos, o);
        skr_quat_mul(t, rot, fr->local[path[i]]);
        memcpy(rot, t, sizeof t);
    }
    memcpy(out, pos, sizeof pos);
}

/* local = inverse(parent global) * wanted global */
static void set_global_rotation(bvh_frame *fr, int joint, const float wanted[4])
{
    float parent[4], inv[4];
    global_rotation(parent, fr, k_bvh[joint].parent);
    skr_quat_conjugate(inv, parent);
    skr_quat_mul(fr->local[joint], inv, wanted);
    skr_quat_normalize(fr->local[joint], fr->local[joint]);
}

/* Two-bone IK for hip, knee and ankle: the knee stays in the leg's plane
 * and bends forward; the thigh is Rz(roll) * Rx(-flexion) in the hips'
 * frame and the knee a pure Rx. Returns how far the ankle is from target. */
static float solve_leg(bvh_frame *fr, int hip, int knee, int ankle, const foot_pose *foot)
{
    const float l1 = -k_bvh[knee].offset[1], l2 = -k_bvh[ankle].offset[1];
    float hip_pos[3], hips_rot[4], inv[4], d[3], world_d[3];
    global_position(hip_pos, fr, hip);
    global_rotation(hips_rot, fr, k_bvh[hip].parent);
    skr_quat_conjugate(inv, hips_rot);
    v3_sub(world_d, foot->ankle, hip_pos);
    skr_quat_rotate(d, inv, world_d);

    const float reach = l1 + l2;
    float dist = v3_length(d);
    dist = clampf(dist, fabsf(l1 - l2) + 1.0f, reach * 0.9995f);
    const float roll = atan2f(d[0], -d[1]);
    const float pitch = atan2f(d[2], sqrtf(d[0] * d[0] + d[1] * d[1]));
    const float thigh_off =
        acosf(clampf((l1 * l1 + dist * dist - l2 * l2) / (2 * l1 * dist), -1, 1));
    const float inner = acosf(clampf((l1 * l1 + l2 * l2 - dist * dist) / (2 * l1 * l2), -1, 1));

    float qz[4], qx[4];
    quat_axis_angle(qz, 0, 0, 1, roll);
    quat_axis_angle(qx, 1, 0, 0, -(pitch + thigh_off));
    skr_quat_mul(fr->local[hip], qz, qx);
    quat_axis_angle(fr->local[knee], 1, 0, 0, PI_F - inner);
    set_global_rotation(fr, ankle, foot->rotation);

    float got[3], err[3];
    global_position(got, fr, ankle);
    v3_sub(err, got, foot->ankle);
    return v3_length(err);
}

/* An arm hanging 8 degrees out from the body, swung forward by swing_deg,
 * the elbow bent forward by a further bend_deg. side is +1 left, -1 right. */
static void solve_arm(bvh_frame *fr, int shoulder, int elbow, float side, float swing_deg,
                      float bend_deg)
{
    float down[4], swing[4], upper[4], fore[4];
    quat_axis_angle(down, 0, 0, 1, DEG(-82.0f * side));
    quat_axis_angle(swing, 1, 0, 0, DEG(-swing_deg));
    skr_quat_mul(upper, swing, down);
    set_global_rotation(fr, shoulder, upper);
    quat_axis_angle(swing, 1, 0, 0, DEG(-(swing_deg + bend_deg)));
    skr_quat_mul(fore, swing, down);
    set_global_rotation(fr, elbow, fore);
}

static void walk_pose(bvh_frame *fr, float t, float *worst_error)
{
    const float phase = t / WALK_CYCLE_S - floorf(t / WALK_CYCLE_S);
    const float w = 2.0f * PI_F * phase;
    for (int j = 0; j < BVH_JOINT_COUNT; ++j)
        skr_quat_identity(fr->local[j]);

    /* Hips: forward at constant speed, two bobs per cycle (low in double
     * support), sway over the stance foot, yaw with the swinging leg. */
    fr->hips_position[0] = 2.0f * sinf(w);
    fr->hips_position[1] = WALK_HIP_HEIGHT + WALK_HIP_BOB * cosf(2.0f * w - 4.0f * PI_F * 0.31f);
    fr->hips_position[2] = WALK_SPEED * t;
    float yaw[4], roll[4], tilt[4], tmp[4];
    quat_axis_angle(yaw, 0, 1, 0, DEG(-5.0f * cosf(w)));
    quat_axis_angle(roll, 0, 0, 1, DEG(3.0f * sinf(w)));
    quat_axis_angle(tilt, 1, 0, 0, DEG(3.0f));
    skr_quat_mul(tmp, roll, tilt);
    skr_quat_mul(fr->local[B_HIPS], yaw, tmp);

    /* Spine and chest turn against the hips; the head looks ahead. */
    quat_from_euler_zxy(fr->local[B_SPINE], 0, 2.0f, 3.0f * cosf(w));
    quat_from_euler_zxy(fr->local[B_CHEST], -1.5f * sinf(w), 1.0f, 3.5f * cosf(w));
    float chest[4], ahead[4], rel[4], half[4], identity[4];
    global_rotation(chest, fr, B_CHEST);
    quat_axis_angle(ahead, 1, 0, 0, DEG(-2.0f));
    skr_quat_conjugate(rel, chest);
    skr_quat_mul(tmp, rel, ahead);
    skr_quat_identity(identity);
    skr_quat_slerp(half, identity, tmp, 0.5f);
    memcpy(fr->local[B_NECK], half, sizeof half);
    set_global_rotation(fr, B_HEAD, ahead);

    /* Arms swing against the legs: the left arm is back when the left heel
     * strikes. */
    const float swing_l = -22.0f * cosf(w), swing_r = 22.0f * cosf(w);
    solve_arm(fr, B_LSHOULDER, B_LELBOW, 1.0f, swing_l, 18.0f + 0.5f * swing_l);
    solve_arm(fr, B_RSHOULDER, B_RELBOW, -1.0f, swing_r, 18.0f + 0.5f * swing_r);

    foot_pose left, right;
    walk_foot(&left, t, 0.0f, k_bvh[B_LHIP].offset[0]);
    walk_foot(&right, t, 0.5f, k_bvh[B_RHIP].offset[0]);
    const float el = solve_leg(fr, B_LHIP, B_LKNEE, B_LANKLE, &left);
    const float er = solve_leg(fr, B_RHIP, B_RKNEE, B_RANKLE, &right);
    *worst_error = fmaxf(*worst_error, fmaxf(el, er));
}

static void bvh_write_joint(FILE *f, int joint, int depth)
{
    char indent[64];
    const int n = depth * 2 < 60 ? depth * 2 : 60;
    memset(indent, ' ', (size_t)n);
    indent[n] = '\0';
    const bvh_joint_def *d = &k_bvh[joint];
    fprintf(f, "%s%s %s\n%s{\n", indent, d->parent < 0 ? "ROOT" : "JOINT", d->name, indent);
    fprintf(f, "%s  OFFSET ", indent);
    for (int i = 0; i < 3; ++i) {
        put_float(f, d->offset[i], 4);
        fputc(i < 2 ? ' ' : '\n', f);
    }
    if (d->parent < 0)
        fprintf(f, "%s  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n",
                indent);
    else
        fprintf(f, "%s  CHANNELS 3 Zrotation Xrotation Yrotation\n", indent);
    for (int c = 0; c < BVH_JOINT_COUNT; ++c)
        if (k_bvh[c].parent == joint)
            bvh_write_joint(f, c, depth + 1);
    if (d->has_end_site) {
        fprintf(f, "%s  End Site\n%s  {\n%s    OFFSET ", indent, indent, indent);
        for (int i = 0; i < 3; ++i) {
            put_float(f, d->end_site[i], 4);
            fputc(i < 2 ? ' ' : '\n', f);
        }
        fprintf(f, "%s  }\n", indent);
    }
    fprintf(f, "%s}\n", indent);
}

static int bvh_write(FILE *f)
{
    for (int j = 0; j < BVH_JOINT_COUNT; ++j)
        if (k_bvh[j].parent >= j)
            die("internal: BVH joint table is not in topological order at %s", k_bvh[j].name);
    const int frames = (int)lroundf(WALK_CYCLES * WALK_CYCLE_S * WALK_RATE) + 1;
    fputs("HIERARCHY\n", f);
    bvh_write_joint(f, B_HIPS, 0);
    fprintf(f, "MOTION\nFrames: %d\nFrame Time: %.7f\n", frames, 1.0 / WALK_RATE);
    float worst = 0.0f;
    for (int i = 0; i < frames; ++i) {
        bvh_frame fr;
        walk_pose(&fr, (float)i / WALK_RATE, &worst);
        for (int k = 0; k < 3; ++k) {
            put_float(f, fr.hips_position[k], 4);
            fputc(' ', f);
        }
        for (int j = 0; j < BVH_JOINT_COUNT; ++j) {
            float z, x, y;
            quat_to_euler_zxy(fr.local[j], &z, &x, &y);
            put_float(f, z, 4);
            fputc(' ', f);
            put_float(f, x, 4);
            fputc(' ', f);
            put_float(f, y, 4);
            fputc(j + 1 < BVH_JOINT_COUNT ? ' ' : '\n', f);
        }
    }
    /* The IK clamps reach slightly short of a straight leg; anything more
     * than a few millimetres means the gait asks for too long a stride. */
    if (worst > 1.0f)
        die("internal: walk foot misses its target by %.2f cm", (double)worst);
    return frames;
}

/* ======================================================================
 * main
 * ====================================================================== */

int main(int argc, char **argv)
{
    if (argc >= 3 && argc <= 4 && strcmp(argv[1], "--mocap") == 0) {
        const double seconds = argc == 4 ? atof(argv[3]) : 24.0;
        char out[4096];
        if (!(seconds > 0.0 && seconds <= 600.0))
            die("--mocap: SECONDS must be in (0, 600]");
        FILE *mf = fopen(argv[2], "wb");
        if (!mf)
            die("cannot write %s", argv[2]);
        const int frames = mocap_write(mf, seconds, 120);
        snprintf(out, sizeof out, "%s", argv[2]);
        close_output(mf, out);
        printf("%s: 31 joints, %d frames at 120 Hz, centimetres\n", argv[2], frames);
        return 0;
    }
    if (argc != 2 || argv[1][0] == '-') {
        fprintf(stderr, "usage: mksample OUTDIR\n"
                        "       mksample --mocap FILE [SECONDS]\n"
                        "writes sample.x, sample_skin.png and sample_walk.bvh into OUTDIR, or\n"
                        "a 120 Hz motion-capture clip (default 24 s) to FILE\n");
        return argc == 2 && strcmp(argv[1], "--help") == 0 ? 0 : 2;
    }
    const char *dir = argv[1];
    char path[4096];

    skeleton sk;
    skeleton_build(&sk);

    mesh m = {0};
    mesh_build(&m, &sk);

    FILE *f = open_output(dir, "sample.x", path, sizeof path);
    x_write(f, &m, &sk);
    close_output(f, path);
    printf("%s: %d joints, %d vertices, %d triangles, clip \"wave\" %d ticks at %d/s\n", path,
           JOINT_COUNT, m.vert_count, m.tri_count, WAVE_LAST_TICK, WAVE_TICKS_PER_SECOND);

    uint8_t *pixels = xrealloc(NULL, TEX_SIZE * TEX_SIZE * 3);
    texture_paint(pixels);
    const int n = snprintf(path, sizeof path, "%s/sample_skin.png", dir);
    if (n < 0 || (size_t)n >= sizeof path)
        die("output path too long: %s", dir);
    if (!stbi_write_png(path, TEX_SIZE, TEX_SIZE, 3, pixels, TEX_SIZE * 3))
        die("cannot write %s", path);
    printf("%s: %dx%d RGB\n", path, TEX_SIZE, TEX_SIZE);
    free(pixels);

    f = open_output(dir, "sample_walk.bvh", path, sizeof path);
    const int frames = bvh_write(f);
    close_output(f, path);
    printf("%s: %d joints, %d frames at %d Hz, centimetres\n", path, BVH_JOINT_COUNT, frames,
           WALK_RATE);

    free(m.verts);
    free(m.indices);
    free(m.welds);
    return 0;
}
