/* skr_math.c - vectors, quaternions and 4x4 matrices (see skr_math.h for
 * the conventions). Intermediate sums that lose precision easily (the
 * inverse, the decomposition) are done in double. */
#include "skr_math.h"

#include <math.h>
#include <string.h>

void skr_quat_identity(float out[4])
{
    out[0] = 0.0f;
    out[1] = 0.0f;
    out[2] = 0.0f;
    out[3] = 1.0f;
}

void skr_quat_normalize(float out[4], const float q[4])
{
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    const double len2 = x * x + y * y + z * z + w * w;
    double inv;

    /* Also catches NaN and infinity: neither compares as finite and > 0. */
    if (!(len2 > 0.0) || !isfinite(len2)) {
        skr_quat_identity(out);
        return;
    }
    inv = 1.0 / sqrt(len2);
    out[0] = (float)(x * inv);
    out[1] = (float)(y * inv);
    out[2] = (float)(z * inv);
    out[3] = (float)(w * inv);
}

/* The clip decoder (skr_clip_decode.c) runs these same operations in the
 * same order on four tracks at a time, and the converter's encoder calls
 * these two to measure its error the way the runtime decodes:
 * tests/test_clip_decode_ref.c checks that the bits agree. */
void skr_quat_normalize_f(float out[4], const float q[4])
{
    const float len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    float inv;

    if (!(len2 > 0.0f) || !isfinite(len2)) {
        skr_quat_identity(out);
        return;
    }
    inv = 1.0f / sqrtf(len2);
    out[0] = q[0] * inv;
    out[1] = q[1] * inv;
    out[2] = q[2] * inv;
    out[3] = q[3] * inv;
}

void skr_quat_mul(float out[4], const float a[4], const float b[4])
{
    const float ax = a[0], ay = a[1], az = a[2], aw = a[3];
    const float bx = b[0], by = b[1], bz = b[2], bw = b[3];

    out[0] = aw * bx + ax * bw + ay * bz - az * by;
    out[1] = aw * by - ax * bz + ay * bw + az * bx;
    out[2] = aw * bz + ax * by - ay * bx + az * bw;
    out[3] = aw * bw - ax * bx - ay * by - az * bz;
}

void skr_quat_conjugate(float out[4], const float q[4])
{
    out[0] = -q[0];
    out[1] = -q[1];
    out[2] = -q[2];
    out[3] = q[3];
}

float skr_quat_dot(const float a[4], const float b[4])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

void skr_quat_nlerp(float out[4], const float a[4], const float b[4], float t)
{
    /* q and -q are the same rotation; flipping b when the dot product is
     * negative makes the blend take the short way round. */
    const float sign = skr_quat_dot(a, b) < 0.0f ? -1.0f : 1.0f;
    const float u = 1.0f - t;
    float r[4];
    int i;

    for (i = 0; i < 4; ++i)
        r[i] = u * a[i] + t * sign * b[i];
    skr_quat_normalize(out, r);
}

void skr_quat_slerp(float out[4], const float a[4], const float b[4], float t)
{
    double d = (double)skr_quat_dot(a, b);
    double sign = 1.0, theta, s, wa, wb;
    float r[4];
    int i;

    if (d < 0.0) {
        d = -d;
        sign = -1.0;
    }
    /* Close to each other sin(theta) vanishes and the weights lose all
     * precision; there the chord and the arc agree, so nlerp is exact
     * enough. */
    if (d > 0.9995) {
        skr_quat_nlerp(out, a, b, t);
        return;
    }
    theta = acos(d);
    s = sin(theta);
    wa = sin((1.0 - t) * theta) / s;
    wb = sign * sin(t * theta) / s;
    for (i = 0; i < 4; ++i)
        r[i] = (float)(wa * a[i] + wb * b[i]);
    skr_quat_normalize(out, r);
}

void skr_quat_rotate(float out[3], const float q[4], const float v[3])
{
    /* v' = v + w * t + u x t, with t = 2 (u x v) and u the vector part. */
    const float ux = q[0], uy = q[1], uz = q[2], w = q[3];
    const float vx = v[0], vy = v[1], vz = v[2];
    const float tx = 2.0f * (uy * vz - uz * vy);
    const float ty = 2.0f * (uz * vx - ux * vz);
    const float tz = 2.0f * (ux * vy - uy * vx);

    out[0] = vx + w * tx + (uy * tz - uz * ty);
    out[1] = vy + w * ty + (uz * tx - ux * tz);
    out[2] = vz + w * tz + (ux * ty - uy * tx);
}

float skr_quat_angle(const float a[4], const float b[4])
{
    /* The relative rotation conj(a) * b, measured with atan2, stays accurate
     * for tiny angles, where acos(dot) loses all its digits. */
    float ca[4], r[4];
    double v, w;

    skr_quat_conjugate(ca, a);
    skr_quat_mul(r, ca, b);
    v = sqrt((double)r[0] * r[0] + (double)r[1] * r[1] + (double)r[2] * r[2]);
    w = fabs((double)r[3]);
    return (float)(2.0 * atan2(v, w));
}

void skr_mat4_identity(float out[16])
{
    int i;

    for (i = 0; i < 16; ++i)
        out[i] = (i % 5 == 0) ? 1.0f : 0.0f;
}

void skr_mat4_mul(float out[16], const float a[16], const float b[16])
{
    int c, r;

    for (c = 0; c < 4; ++c) {
        for (r = 0; r < 4; ++r) {
            out[c * 4 + r] = a[0 * 4 + r] * b[c * 4 + 0] + a[1 * 4 + r] * b[c * 4 + 1] +
                             a[2 * 4 + r] * b[c * 4 + 2] + a[3 * 4 + r] * b[c * 4 + 3];
        }
    }
}

int skr_mat4_invert(float out[16], const float m[16])
{
    /* Cofactor expansion through the 2x2 sub-determinants of the first two
     * and last two rows, in double. */
    double a[16], inv[16], det, s0, s1, s2, s3, s4, s5, c0, c1, c2, c3, c4, c5;
    int i;

    for (i = 0; i < 16; ++i)
        a[i] = m[i];
        /* Element (row r, col c) is a[c * 4 + r]. */
#define M(r, c) a[(c)*4 + (r)]
    s0 = M(0, 0) * M(1, 1) - M(1, 0) * M(0, 1);
    s1 = M(0, 0) * M(1, 2) - M(1, 0) * M(0, 2);
    s2 = M(0, 0) * M(1, 3) - M(1, 0) * M(0, 3);
    s3 = M(0, 1) * M(1, 2) - M(1, 1) * M(0, 2);
    s4 = M(0, 1) * M(1, 3) - M(1, 1) * M(0, 3);
    s5 = M(0, 2) * M(1, 3) - M(1, 2) * M(0, 3);
    c5 = M(2, 2) * M(3, 3) - M(3, 2) * M(2, 3);
    c4 = M(2, 1) * M(3, 3) - M(3, 1) * M(2, 3);
    c3 = M(2, 1) * M(3, 2) - M(3, 1) * M(2, 2);
    c2 = M(2, 0) * M(3, 3) - M(3, 0) * M(2, 3);
    c1 = M(2, 0) * M(3, 2) - M(3, 0) * M(2, 2);
    c0 = M(2, 0) * M(3, 1) - M(3, 0) * M(2, 1);
    det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
    if (det == 0.0 || !isfinite(det)) {
        skr_mat4_identity(out);
        return 0;
    }
    det = 1.0 / det;
#define INV(r, c) inv[(c)*4 + (r)]
    INV(0, 0) = (M(1, 1) * c5 - M(1, 2) * c4 + M(1, 3) * c3) * det;
    INV(0, 1) = (-M(0, 1) * c5 + M(0, 2) * c4 - M(0, 3) * c3) * det;
    INV(0, 2) = (M(3, 1) * s5 - M(3, 2) * s4 + M(3, 3) * s3) * det;
    INV(0, 3) = (-M(2, 1) * s5 + M(2, 2) * s4 - M(2, 3) * s3) * det;
    INV(1, 0) = (-M(1, 0) * c5 + M(1, 2) * c2 - M(1, 3) * c1) * det;
    INV(1, 1) = (M(0, 0) * c5 - M(0, 2) * c2 + M(0, 3) * c1) * det;
    INV(1, 2) = (-M(3, 0) * s5 + M(3, 2) * s2 - M(3, 3) * s1) * det;
    INV(1, 3) = (M(2, 0) * s5 - M(2, 2) * s2 + M(2, 3) * s1) * det;
    INV(2, 0) = (M(1, 0) * c4 - M(1, 1) * c2 + M(1, 3) * c0) * det;
    INV(2, 1) = (-M(0, 0) * c4 + M(0, 1) * c2 - M(0, 3) * c0) * det;
    INV(2, 2) = (M(3, 0) * s4 - M(3, 1) * s2 + M(3, 3) * s0) * det;
    INV(2, 3) = (-M(2, 0) * s4 + M(2, 1) * s2 - M(2, 3) * s0) * det;
    INV(3, 0) = (-M(1, 0) * c3 + M(1, 1) * c1 - M(1, 2) * c0) * det;
    INV(3, 1) = (M(0, 0) * c3 - M(0, 1) * c1 + M(0, 2) * c0) * det;
    INV(3, 2) = (-M(3, 0) * s3 + M(3, 1) * s1 - M(3, 2) * s0) * det;
    INV(3, 3) = (M(2, 0) * s3 - M(2, 1) * s1 + M(2, 2) * s0) * det;
#undef INV
#undef M
    for (i = 0; i < 16; ++i) {
        if (!isfinite(inv[i]) || fabs(inv[i]) > 3.4e38) {
            skr_mat4_identity(out);
            return 0;
        }
    }
    for (i = 0; i < 16; ++i)
        out[i] = (float)inv[i];
    return 1;
}

void skr_mat4_from_trs(float out[16], const float t[3], const float r[4], const float s[3])
{
    const float x = r[0], y = r[1], z = r[2], w = r[3];
    const float len2 = x * x + y * y + z * z + w * w;
    /* 2 / |q|^2 instead of 2 keeps a slightly denormalised quaternion a
     * pure rotation. */
    const float k = len2 > 0.0f ? 2.0f / len2 : 0.0f;
    const float xx = x * x * k, yy = y * y * k, zz = z * z * k;
    const float xy = x * y * k, xz = x * z * k, yz = y * z * k;
    const float wx = w * x * k, wy = w * y * k, wz = w * z * k;

    out[0] = (1.0f - (yy + zz)) * s[0];
    out[1] = (xy + wz) * s[0];
    out[2] = (xz - wy) * s[0];
    out[3] = 0.0f;
    out[4] = (xy - wz) * s[1];
    out[5] = (1.0f - (xx + zz)) * s[1];
    out[6] = (yz + wx) * s[1];
    out[7] = 0.0f;
    out[8] = (xz + wy) * s[2];
    out[9] = (yz - wx) * s[2];
    out[10] = (1.0f - (xx + yy)) * s[2];
    out[11] = 0.0f;
    out[12] = t[0];
    out[13] = t[1];
    out[14] = t[2];
    out[15] = 1.0f;
}

void skr_mat4_from_transform(float out[16], const skr_transform *x)
{
    skr_mat4_from_trs(out, x->translation, x->rotation, x->scale);
}

static double skr_dot3d(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void skr_cross3d(double out[3], const double a[3], const double b[3])
{
    const double x = a[1] * b[2] - a[2] * b[1];
    const double y = a[2] * b[0] - a[0] * b[2];
    const double z = a[0] * b[1] - a[1] * b[0];

    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* Scales v to unit length; returns 0 (and leaves v) if it is too short. */
static int skr_normalize3d(double v[3])
{
    const double len = sqrt(skr_dot3d(v, v));

    if (!(len > 1e-30) || !isfinite(len))
        return 0;
    v[0] /= len;
    v[1] /= len;
    v[2] /= len;
    return 1;
}

/* Any unit vector perpendicular to unit vector a. */
static void skr_perpendicular3d(double out[3], const double a[3])
{
    /* Cross with the axis a is least aligned with. */
    double axis[3] = {0.0, 0.0, 0.0};
    const double ax = fabs(a[0]), ay = fabs(a[1]), az = fabs(a[2]);

    if (ax <= ay && ax <= az)
        axis[0] = 1.0;
    else if (ay <= az)
        axis[1] = 1.0;
    else
        axis[2] = 1.0;
    skr_cross3d(out, a, axis);
    skr_normalize3d(out);
}

/* Unit quaternion of the rotation matrix with orthonormal columns x y z. */
static void skr_quat_from_basis(float out[4], const double x[3], const double y[3],
                                const double z[3])
{
    /* Shepperd: divide by the largest of the four candidate components so
     * the square root never sees a small, error-dominated number. */
    const double m00 = x[0], m10 = x[1], m20 = x[2];
    const double m01 = y[0], m11 = y[1], m21 = y[2];
    const double m02 = z[0], m12 = z[1], m22 = z[2];
    const double trace = m00 + m11 + m22;
    double q[4], s;
    float f[4];

    if (trace > 0.0) {
        s = 2.0 * sqrt(trace + 1.0);
        q[3] = 0.25 * s;
        q[0] = (m21 - m12) / s;
        q[1] = (m02 - m20) / s;
        q[2] = (m10 - m01) / s;
    } else if (m00 > m11 && m00 > m22) {
        s = 2.0 * sqrt(1.0 + m00 - m11 - m22);
        q[3] = (m21 - m12) / s;
        q[0] = 0.25 * s;
        q[1] = (m01 + m10) / s;
        q[2] = (m02 + m20) / s;
    } else if (m11 > m22) {
        s = 2.0 * sqrt(1.0 + m11 - m00 - m22);
        q[3] = (m02 - m20) / s;
        q[0] = (m01 + m10) / s;
        q[1] = 0.25 * s;
        q[2] = (m12 + m21) / s;
    } else {
        s = 2.0 * sqrt(1.0 + m22 - m00 - m11);
        q[3] = (m10 - m01) / s;
        q[0] = (m02 + m20) / s;
        q[1] = (m12 + m21) / s;
        q[2] = 0.25 * s;
    }
    /* Prefer w >= 0 so equal rotations decompose to equal quaternions. */
    if (q[3] < 0.0) {
        q[0] = -q[0];
        q[1] = -q[1];
        q[2] = -q[2];
        q[3] = -q[3];
    }
    f[0] = (float)q[0];
    f[1] = (float)q[1];
    f[2] = (float)q[2];
    f[3] = (float)q[3];
    skr_quat_normalize(out, f);
}

void skr_mat4_to_trs(const float m[16], float t[3], float r[4], float s[3])
{
    double c[3][3], len[3], x[3], y[3], z[3], det;
    int i, j;

    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j)
            c[i][j] = m[i * 4 + j];
        len[i] = sqrt(skr_dot3d(c[i], c[i]));
    }
    t[0] = m[12];
    t[1] = m[13];
    t[2] = m[14];

    /* A negative determinant is a mirror; folding it into scale.x leaves a
     * proper rotation. */
    skr_cross3d(x, c[1], c[2]);
    det = skr_dot3d(c[0], x);
    if (det < 0.0) {
        len[0] = -len[0];
        for (j = 0; j < 3; ++j)
            c[0][j] = -c[0][j];
    }

    /* Gram-Schmidt on the columns gives an orthonormal, right-handed basis
     * even for a sheared or degenerate (zero-scale) matrix. */
    memcpy(x, c[0], sizeof x);
    if (!skr_normalize3d(x)) {
        skr_cross3d(x, c[1], c[2]);
        if (!skr_normalize3d(x)) {
            x[0] = 1.0;
            x[1] = 0.0;
            x[2] = 0.0;
        }
    }
    memcpy(y, c[1], sizeof y);
    {
        const double d = skr_dot3d(x, y);
        for (j = 0; j < 3; ++j)
            y[j] -= d * x[j];
    }
    if (!skr_normalize3d(y)) {
        /* Column 1 is zero or parallel to x: take z's direction if it has
         * one, else anything perpendicular. */
        double zc[3];
        memcpy(zc, c[2], sizeof zc);
        {
            const double d = skr_dot3d(x, zc);
            for (j = 0; j < 3; ++j)
                zc[j] -= d * x[j];
        }
        if (skr_normalize3d(zc))
            skr_cross3d(y, zc, x);
        else
            skr_perpendicular3d(y, x);
    }
    skr_cross3d(z, x, y);

    skr_quat_from_basis(r, x, y, z);
    s[0] = (float)len[0];
    s[1] = (float)len[1];
    s[2] = (float)len[2];
}

void skr_mat4_transform_point(float out[3], const float m[16], const float p[3])
{
    const float x = p[0], y = p[1], z = p[2];

    out[0] = m[0] * x + m[4] * y + m[8] * z + m[12];
    out[1] = m[1] * x + m[5] * y + m[9] * z + m[13];
    out[2] = m[2] * x + m[6] * y + m[10] * z + m[14];
}

void skr_mat4_transform_vector(float out[3], const float m[16], const float v[3])
{
    const float x = v[0], y = v[1], z = v[2];

    out[0] = m[0] * x + m[4] * y + m[8] * z;
    out[1] = m[1] * x + m[5] * y + m[9] * z;
    out[2] = m[2] * x + m[6] * y + m[10] * z;
}
