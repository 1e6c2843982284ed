/* test_math.c - quaternion and matrix identities of skr_math.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "skr_math.h"
#include "test_check.h"

static void axis_angle(float q[4], float x, float y, float z, float angle)
{
    const float len = sqrtf(x * x + y * y + z * z);
    const float s = sinf(angle * 0.5f) / len;
    q[0] = x * s;
    q[1] = y * s;
    q[2] = z * s;
    q[3] = cosf(angle * 0.5f);
}

static float quat_len(const float q[4])
{
    return sqrtf(skr_quat_dot(q, q));
}

static void test_quat(void)
{
    const float pi = 3.14159265358979f;
    float id[4], q[4], r[4], c[4], out[4], v[3], w[3], nq[4];
    const float x_axis[3] = {1, 0, 0};
    const float zero[4] = {0, 0, 0, 0};
    float bad[4] = {1, 0, 0, 0};
    int i;

    printf("quaternions: identity, normalise, multiply, conjugate, rotate, angle\n");
    skr_quat_identity(id);
    CHECK(id[0] == 0 && id[1] == 0 && id[2] == 0 && id[3] == 1);

    axis_angle(q, 1, 2, 3, 0.7f);
    skr_quat_mul(out, q, id);
    CHECK(vec_near(out, q, 4, 1e-7f));
    skr_quat_mul(out, id, q);
    CHECK(vec_near(out, q, 4, 1e-7f));
    skr_quat_conjugate(c, q);
    skr_quat_mul(out, q, c);
    CHECK(vec_near(out, id, 4, 1e-6f));

    /* Rotate X by 90 degrees about Z: Y. */
    axis_angle(r, 0, 0, 1, pi / 2);
    skr_quat_rotate(v, r, x_axis);
    CHECK(near(v[0], 0, 1e-6f) && near(v[1], 1, 1e-6f) && near(v[2], 0, 1e-6f));
    /* a * b rotates by b first: Z90 * X90 applied to Y: X90 takes Y to Z,
     * Z90 keeps Z. */
    {
        float x90[4], zx[4];
        const float y_axis[3] = {0, 1, 0};
        axis_angle(x90, 1, 0, 0, pi / 2);
        skr_quat_mul(zx, r, x90);
        skr_quat_rotate(v, zx, y_axis);
        CHECK(near(v[0], 0, 1e-6f) && near(v[1], 0, 1e-6f) && near(v[2], 1, 1e-6f));
        /* and equals rotating twice */
        skr_quat_rotate(w, x90, y_axis);
        skr_quat_rotate(w, r, w);
        CHECK(vec_near(v, w, 3, 1e-6f));
    }

    /* normalise */
    {
        float big[4] = {0, 0, 3, 4};
        skr_quat_normalize(out, big);
        CHECK(near(out[2], 0.6f, 1e-7f) && near(out[3], 0.8f, 1e-7f));
    }
    skr_quat_normalize(out, zero);
    CHECK(vec_near(out, id, 4, 0));
    bad[1] = nanf("");
    skr_quat_normalize(out, bad);
    CHECK(vec_near(out, id, 4, 0));
    bad[1] = INFINITY;
    skr_quat_normalize(out, bad);
    CHECK(vec_near(out, id, 4, 0));
    /* in place */
    {
        float inplace[4] = {2, 0, 0, 0};
        skr_quat_normalize(inplace, inplace);
        CHECK(inplace[0] == 1.0f);
    }

    /* angle, including q vs -q and tiny angles */
    axis_angle(q, 0, 1, 0, 0.5f);
    CHECK(near(skr_quat_angle(id, q), 0.5f, 1e-6f));
    for (i = 0; i < 4; ++i)
        nq[i] = -q[i];
    CHECK(near(skr_quat_angle(id, nq), 0.5f, 1e-6f));
    CHECK(near(skr_quat_angle(q, nq), 0.0f, 1e-6f));
    axis_angle(q, 0, 1, 0, 1e-4f);
    CHECK(near(skr_quat_angle(id, q), 1e-4f, 1e-7f));
    axis_angle(q, 1, 1, 0, pi);
    CHECK(near(skr_quat_angle(id, q), pi, 1e-5f));
}

static void test_interp(void)
{
    const float pi = 3.14159265358979f;
    float a[4], b[4], nb[4], out[4], want[4];
    int i;

    printf("slerp and nlerp: end points, midpoints, shortest arc for q and -q, unit length\n");
    axis_angle(a, 0, 0, 1, 0.2f);
    axis_angle(b, 0, 0, 1, 1.4f);
    for (i = 0; i < 4; ++i)
        nb[i] = -b[i];

    skr_quat_slerp(out, a, b, 0.0f);
    CHECK(quat_same(out, a, 1e-6f));
    skr_quat_slerp(out, a, b, 1.0f);
    CHECK(quat_same(out, b, 1e-6f));
    axis_angle(want, 0, 0, 1, 0.5f);
    skr_quat_slerp(out, a, b, 0.25f);
    CHECK(quat_same(out, want, 1e-6f));
    CHECK(near(quat_len(out), 1, 1e-6f));
    /* -b is the same orientation: slerp must take the same short way. */
    skr_quat_slerp(out, a, nb, 0.25f);
    CHECK(quat_same(out, want, 1e-6f));
    skr_quat_slerp(out, a, nb, 1.0f);
    CHECK(quat_same(out, b, 1e-6f));

    /* nlerp midpoint is exact for symmetric blends */
    axis_angle(want, 0, 0, 1, 0.8f);
    skr_quat_nlerp(out, a, b, 0.5f);
    CHECK(quat_same(out, want, 1e-6f));
    skr_quat_nlerp(out, a, nb, 0.5f);
    CHECK(quat_same(out, want, 1e-6f));
    CHECK(near(quat_len(out), 1, 1e-6f));

    /* Long arc: 170 degrees apart the short way is through 85 degrees
     * from a, not through -95. */
    axis_angle(a, 0, 1, 0, 0.0f);
    axis_angle(b, 0, 1, 0, 190.0f * pi / 180.0f); /* = -170 the short way */
    axis_angle(want, 0, 1, 0, -85.0f * pi / 180.0f);
    skr_quat_slerp(out, a, b, 0.5f);
    CHECK(quat_same(out, want, 1e-5f));
    skr_quat_nlerp(out, a, b, 0.5f);
    CHECK(quat_same(out, want, 1e-5f));

    /* Nearly equal: the nlerp fallback, still unit and between them. */
    axis_angle(a, 1, 0, 0, 0.3f);
    axis_angle(b, 1, 0, 0, 0.3f + 1e-5f);
    skr_quat_slerp(out, a, b, 0.5f);
    CHECK(near(quat_len(out), 1, 1e-6f));
    CHECK(skr_quat_angle(out, a) <= 1e-5f + 1e-6f);
    skr_quat_slerp(out, a, a, 0.5f);
    CHECK(quat_same(out, a, 1e-6f));

    /* Opposite rotations by 180 degrees: still a unit result. */
    axis_angle(a, 1, 0, 0, 0.0f);
    axis_angle(b, 1, 0, 0, pi);
    skr_quat_slerp(out, a, b, 0.5f);
    CHECK(near(quat_len(out), 1, 1e-6f));
    CHECK(near(skr_quat_angle(out, a), pi / 2, 1e-5f));
}

static void test_matrix(void)
{
    const float pi = 3.14159265358979f;
    float m[16], inv[16], p[16], id[16], a[16], b[16], ab[16];
    float t[3] = {1.5f, -2.0f, 3.25f}, r[4], s[3] = {2.0f, 0.5f, 3.0f};
    float t2[3], r2[4], s2[3], m2[16], pt[3], vec[3];
    const float one[3] = {1, 1, 1};
    int i;

    printf("matrices: identity, product, inverse, TRS round trip, mirror, transform\n");
    skr_mat4_identity(id);
    for (i = 0; i < 16; ++i)
        CHECK(id[i] == ((i % 5 == 0) ? 1.0f : 0.0f));

    axis_angle(r, 1, -2, 0.5f, 1.1f);
    skr_mat4_from_trs(m, t, r, s);
    skr_mat4_mul(p, m, id);
    CHECK(vec_near(p, m, 16, 0));
    skr_mat4_mul(p, id, m);
    CHECK(vec_near(p, m, 16, 0));

    /* Column-major, T R S: the point (1,0,0) goes to t + R (sx,0,0). */
    {
        const float px[3] = {1, 0, 0};
        float want[3], sx[3] = {2.0f, 0, 0};
        skr_mat4_transform_point(pt, m, px);
        skr_quat_rotate(want, r, sx);
        want[0] += t[0];
        want[1] += t[1];
        want[2] += t[2];
        CHECK(vec_near(pt, want, 3, 1e-5f));
        CHECK(m[12] == t[0] && m[13] == t[1] && m[14] == t[2] && m[15] == 1.0f);
        CHECK(m[3] == 0 && m[7] == 0 && m[11] == 0);
        skr_mat4_transform_vector(vec, m, px);
        CHECK(vec_near(vec, (float[3]){want[0] - t[0], want[1] - t[1], want[2] - t[2]}, 3, 1e-5f));
    }

    /* (a * b) p == a (b p) */
    {
        float ra[4], rb[4], q1[3], q2[3];
        const float pp[3] = {0.3f, -0.7f, 2.0f};
        axis_angle(ra, 0, 1, 0, 0.4f);
        axis_angle(rb, 1, 0, 0, -1.2f);
        skr_mat4_from_trs(a, t, ra, one);
        skr_mat4_from_trs(b, s, rb, s);
        skr_mat4_mul(ab, a, b);
        skr_mat4_transform_point(q1, ab, pp);
        skr_mat4_transform_point(q2, b, pp);
        skr_mat4_transform_point(q2, a, q2);
        CHECK(vec_near(q1, q2, 3, 1e-5f));
    }

    /* inverse * m = I, m * inverse = I, also for a general projective matrix */
    CHECK(skr_mat4_invert(inv, m) == 1);
    skr_mat4_mul(p, inv, m);
    CHECK(vec_near(p, id, 16, 1e-5f));
    skr_mat4_mul(p, m, inv);
    CHECK(vec_near(p, id, 16, 1e-5f));
    {
        const float g[16] = {2, 1, 0, 0.5f, -1, 3, 1, 0, 0.5f, 0, 4, 1, 1, 2, -1, 3};
        CHECK(skr_mat4_invert(inv, g) == 1);
        skr_mat4_mul(p, g, inv);
        CHECK(vec_near(p, id, 16, 1e-5f));
        skr_mat4_mul(p, inv, g);
        CHECK(vec_near(p, id, 16, 1e-5f));
    }
    /* singular: identity and 0; in place works */
    {
        float sing[16];
        const float zs[3] = {1, 0, 1};
        skr_mat4_from_trs(sing, t, r, zs);
        CHECK(skr_mat4_invert(inv, sing) == 0);
        CHECK(vec_near(inv, id, 16, 0));
        memcpy(inv, m, sizeof m);
        CHECK(skr_mat4_invert(inv, inv) == 1);
        skr_mat4_mul(p, inv, m);
        CHECK(vec_near(p, id, 16, 1e-5f));
    }

    /* TRS round trip */
    skr_mat4_to_trs(m, t2, r2, s2);
    CHECK(vec_near(t2, t, 3, 1e-6f));
    CHECK(vec_near(s2, s, 3, 1e-5f));
    CHECK(quat_same(r2, r, 1e-5f));
    CHECK(r2[3] >= 0.0f);
    {
        /* Rotations near 180 degrees exercise the other Shepperd branches. */
        const float axes[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
        int k;
        for (k = 0; k < 4; ++k) {
            float rr[4], mm[16];
            axis_angle(rr, axes[k][0], axes[k][1], axes[k][2], pi - 0.01f);
            skr_mat4_from_trs(mm, t, rr, one);
            skr_mat4_to_trs(mm, t2, r2, s2);
            CHECK(quat_same(r2, rr, 1e-5f));
            CHECK(vec_near(s2, one, 3, 1e-5f));
        }
    }

    /* Mirror: scale.x comes back negative, and rebuilding gives the same
     * matrix even when the mirror was on another axis. */
    {
        float ms[3] = {-1.5f, 2.0f, 0.5f};
        skr_mat4_from_trs(m, t, r, ms);
        skr_mat4_to_trs(m, t2, r2, s2);
        CHECK(s2[0] < 0.0f);
        CHECK(vec_near(s2, ms, 3, 1e-5f));
        CHECK(quat_same(r2, r, 1e-5f));
        ms[0] = 1.5f;
        ms[1] = -2.0f;
        skr_mat4_from_trs(m, t, r, ms);
        skr_mat4_to_trs(m, t2, r2, s2);
        CHECK(s2[0] < 0.0f && s2[1] > 0.0f && s2[2] > 0.0f);
        skr_mat4_from_trs(m2, t2, r2, s2);
        CHECK(vec_near(m2, m, 16, 1e-5f));
    }
    /* Degenerate scale: rotation stays a unit quaternion. */
    {
        const float zs[3] = {0, 1, 1};
        skr_mat4_from_trs(m, t, r, zs);
        skr_mat4_to_trs(m, t2, r2, s2);
        CHECK(near(quat_len(r2), 1, 1e-5f));
        CHECK(near(s2[0], 0, 1e-6f));
        skr_mat4_from_trs(m2, t2, r2, s2);
        CHECK(vec_near(m2, m, 16, 1e-5f));
    }

    /* from_transform matches from_trs */
    {
        skr_transform x;
        memcpy(x.translation, t, sizeof t);
        memcpy(x.rotation, r, sizeof r);
        memcpy(x.scale, s, sizeof s);
        skr_mat4_from_trs(m, t, r, s);
        skr_mat4_from_transform(m2, &x);
        CHECK(memcmp(m, m2, sizeof m) == 0);
    }
}

int main(void)
{
    test_quat();
    test_interp();
    test_matrix();
    return tc_summary("test_math");
}
