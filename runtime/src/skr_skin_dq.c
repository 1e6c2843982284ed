/* skr_skin_dq.c - dual-quaternion palettes and CPU dual-quaternion skinning
 * (see skr_pose.h for the contract).
 *
 * Per vertex: the four influences' dual quaternions (real part r, dual part
 * d) are summed with the weights, an influence whose real part has a
 * negative dot product with the first one's entering negated, so that the
 * sum takes the shorter way round; dividing by the length of the summed
 * real part gives a unit dual quaternion, a rigid motion. The point is
 * rotated by r, c = 2 r.xyz x p, p' = p + r.w c + r.xyz x c, then moved by
 * the translation 2 (r.w d.xyz - d.w r.xyz + r.xyz x d.xyz). The normal is
 * rotated the same way and renormalised. When the palette carries scale or
 * shear (its K matrices, see skr_dq_palette_job), the four K are blended
 * linearly and applied first, to the position directly and to the normal
 * through K's cofactor matrix, as the linear path does with its blended
 * matrix.
 *
 * Three implementations of the same arithmetic, each in two variants (with
 * and without the K step, chosen once per run from the palette):
 *   - dq_range_c: portable C, one vertex at a time;
 *   - dq_range_avx2: eight vertices at a time. Each vertex's dual
 *     quaternion is blended in AoS form (one palette record's r and d are
 *     eight consecutive floats, one ymm); the hemisphere test is one dpps
 *     per influence, its sign bit broadcast and XORed into the record.
 *     Eight blended
 *     dual quaternions are transposed to SoA and the normalisation and
 *     transform run eight-wide.
 *   - dq_range_avx512: sixteen vertices, two per zmm during the blend
 *     (vertex v in the low half, v + 8 in the high half), so the AoS work
 *     per vertex halves; the transposes work on each 256-bit half.
 * All three sum the dot products as (x x' + y y') + (z z' + w w') and test
 * their sign bit, so they take the same hemisphere decisions.
 */
#include "skr_pose.h"
#include "skr_skin_internal.h"
#include "skr_skin_simd.h"

#include <math.h>
#include <string.h>

#include "skr_math.h"

/* Offsets into a palette record (SKR_DQ_PALETTE_FLOATS floats). */
#define DQ_REAL 0
#define DQ_DUAL 4
#define DQ_K 8

/* How far K may lie from the identity and still be written as it. */
#define DQ_RIGID_TOLERANCE 1e-6

/* ---- palette ------------------------------------------------------------ */

skr_result skr_dq_palette_job_validate(const skr_dq_palette_job *job)
{
    if (!job || !job->palette || !job->output || job->palette_count == 0)
        return SKR_ERR_INVALID_ARGUMENT;
    return SKR_OK;
}

skr_result skr_dq_palette_job_run(const skr_dq_palette_job *job)
{
    const skr_result r = skr_dq_palette_job_validate(job);
    if (r != SKR_OK)
        return r;
    for (uint32_t i = 0; i < job->palette_count; ++i) {
        const float *m = job->palette + 16 * (size_t)i;
        float *o = job->output + SKR_DQ_PALETTE_FLOATS * (size_t)i;
        float t[3], q[4], s[3];
        skr_mat4_to_trs(m, t, q, s);
        const double x = q[0], y = q[1], z = q[2], w = q[3];
        /* columns of the rotation matrix of q */
        const double rot[3][3] = {
            {1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)},
            {2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z + w * x)},
            {2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)}};
        /* K = R^T A: K[col j][row i] = R column i . A column j */
        double k[3][3];
        int rigid = 1;
        for (int j = 0; j < 3; ++j)
            for (int row = 0; row < 3; ++row) {
                k[j][row] = rot[row][0] * m[4 * j + 0] + rot[row][1] * m[4 * j + 1] +
                            rot[row][2] * m[4 * j + 2];
                rigid &= fabs(k[j][row] - (j == row ? 1.0 : 0.0)) <= DQ_RIGID_TOLERANCE;
            }
        o[DQ_REAL + 0] = q[0];
        o[DQ_REAL + 1] = q[1];
        o[DQ_REAL + 2] = q[2];
        o[DQ_REAL + 3] = q[3];
        /* 0.5 * (t, 0) * q */
        o[DQ_DUAL + 0] = (float)(0.5 * (w * t[0] + t[1] * z - t[2] * y));
        o[DQ_DUAL + 1] = (float)(0.5 * (w * t[1] + t[2] * x - t[0] * z));
        o[DQ_DUAL + 2] = (float)(0.5 * (w * t[2] + t[0] * y - t[1] * x));
        o[DQ_DUAL + 3] = (float)(-0.5 * (t[0] * x + t[1] * y + t[2] * z));
        for (int j = 0; j < 3; ++j) {
            for (int row = 0; row < 3; ++row)
                o[DQ_K + 4 * j + row] = rigid ? (j == row ? 1.0f : 0.0f) : (float)k[j][row];
            o[DQ_K + 4 * j + 3] = 0.0f;
        }
    }
    return SKR_OK;
}

/* 1 when every K of the palette is exactly the identity. */
static int dq_palette_rigid(const float *palette, uint32_t count)
{
    static const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    for (uint32_t i = 0; i < count; ++i)
        if (memcmp(palette + SKR_DQ_PALETTE_FLOATS * (size_t)i + DQ_K, identity,
                   sizeof(identity)) != 0)
            return 0;
    return 1;
}

/* ---- portable C --------------------------------------------------------- */

static float dq_dot4(const float *a, const float *b)
{
    return (a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3]);
}

static void dq_range_c(const skin_streams *s, int rigid, size_t begin, size_t end)
{
    for (size_t i = begin; i < end; ++i) {
        const uint16_t *jv = (const uint16_t *)(const void *)(s->joints + i * s->joints_stride);
        const float *wv = (const float *)(const void *)(s->weights + i * s->weights_stride);
        const float *p = (const float *)(const void *)(s->in_pos + i * s->in_pos_stride);
        float *op = (float *)(void *)(s->out_pos + i * s->out_pos_stride);
        const float *q[4];
        for (int k = 0; k < 4; ++k)
            q[k] = s->palette + SKR_DQ_PALETTE_FLOATS * (size_t)jv[k];

        float b[8];
        for (int c = 0; c < 8; ++c)
            b[c] = wv[0] * q[0][c];
        for (int k = 1; k < 4; ++k) {
            const float wk = signbit(dq_dot4(q[k], q[0])) ? -wv[k] : wv[k];
            for (int c = 0; c < 8; ++c)
                b[c] += wk * q[k][c];
        }
        const float len2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3];
        const float inv = len2 > 0.0f ? 1.0f / sqrtf(len2) : 0.0f;
        const float rx = b[0] * inv, ry = b[1] * inv, rz = b[2] * inv, rw = b[3] * inv;
        const float dx = b[4] * inv, dy = b[5] * inv, dz = b[6] * inv, dw = b[7] * inv;

        /* K step: p1 = K p, n1 = cofactor(K) n, det K for the normal's sign */
        float k[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        if (!rigid)
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) {
                    const int e = DQ_K + 4 * c + r;
                    k[3 * c + r] =
                        wv[0] * q[0][e] + wv[1] * q[1][e] + wv[2] * q[2][e] + wv[3] * q[3][e];
                }
        const float px = k[0] * p[0] + k[3] * p[1] + k[6] * p[2];
        const float py = k[1] * p[0] + k[4] * p[1] + k[7] * p[2];
        const float pz = k[2] * p[0] + k[5] * p[1] + k[8] * p[2];

        const float cx = 2.0f * (ry * pz - rz * py);
        const float cy = 2.0f * (rz * px - rx * pz);
        const float cz = 2.0f * (rx * py - ry * px);
        const float tx = 2.0f * (rw * dx - dw * rx + (ry * dz - rz * dy));
        const float ty = 2.0f * (rw * dy - dw * ry + (rz * dx - rx * dz));
        const float tz = 2.0f * (rw * dz - dw * rz + (rx * dy - ry * dx));
        op[0] = px + rw * cx + (ry * cz - rz * cy) + tx;
        op[1] = py + rw * cy + (rz * cx - rx * cz) + ty;
        op[2] = pz + rw * cz + (rx * cy - ry * cx) + tz;

        if (!s->in_nrm)
            continue;
        const float *n = (const float *)(const void *)(s->in_nrm + i * s->in_nrm_stride);
        float *on = (float *)(void *)(s->out_nrm + i * s->out_nrm_stride);
        float nx = n[0], ny = n[1], nz = n[2], det = 1.0f;
        if (!rigid) {
            const float *a = k, *bb = k + 3, *c = k + 6;
            const float r0[3] = {bb[1] * c[2] - bb[2] * c[1], bb[2] * c[0] - bb[0] * c[2],
                                 bb[0] * c[1] - bb[1] * c[0]};
            const float r1[3] = {c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2],
                                 c[0] * a[1] - c[1] * a[0]};
            const float r2[3] = {a[1] * bb[2] - a[2] * bb[1], a[2] * bb[0] - a[0] * bb[2],
                                 a[0] * bb[1] - a[1] * bb[0]};
            det = a[0] * r0[0] + a[1] * r0[1] + a[2] * r0[2];
            nx = r0[0] * n[0] + r1[0] * n[1] + r2[0] * n[2];
            ny = r0[1] * n[0] + r1[1] * n[1] + r2[1] * n[2];
            nz = r0[2] * n[0] + r1[2] * n[1] + r2[2] * n[2];
        }
        const float ex = 2.0f * (ry * nz - rz * ny);
        const float ey = 2.0f * (rz * nx - rx * nz);
        const float ez = 2.0f * (rx * ny - ry * nx);
        const float vx = nx + rw * ex + (ry * ez - rz * ey);
        const float vy = ny + rw * ey + (rz * ex - rx * ez);
        const float vz = nz + rw * ez + (rx * ey - ry * ex);
        const float l2 = vx * vx + vy * vy + vz * vz;
        const float e = copysignf(l2 > 0.0f ? 1.0f / sqrtf(l2) : 0.0f, det);
        on[0] = vx * e;
        on[1] = vy * e;
        on[2] = vz * e;
    }
}

#ifdef SKR_SKIN_AVX2

/* ---- the transform, eight or sixteen wide ------------------------------- */

/* The SoA arithmetic after the blend is the same at both widths; it is
 * written once as a macro over the vector type's operations. V is the
 * vector type, P the intrinsic prefix (_mm256 or _mm512). */
#define DQ_CROSS(P, ax, ay, az, bx, by, bz, ox, oy, oz)                                            \
    do {                                                                                           \
        ox = P##_fmsub_ps(ay, bz, P##_mul_ps(az, by));                                             \
        oy = P##_fmsub_ps(az, bx, P##_mul_ps(ax, bz));                                             \
        oz = P##_fmsub_ps(ax, by, P##_mul_ps(ay, bx));                                             \
    } while (0)

/* v' = v + rw c + r x c with c = 2 r x v (r unit), in place. */
#define DQ_ROTATE(V, P, rx, ry, rz, rw, vx, vy, vz)                                                \
    do {                                                                                           \
        V cx_, cy_, cz_, ux_, uy_, uz_;                                                            \
        DQ_CROSS(P, rx, ry, rz, vx, vy, vz, cx_, cy_, cz_);                                        \
        cx_ = P##_add_ps(cx_, cx_);                                                                \
        cy_ = P##_add_ps(cy_, cy_);                                                                \
        cz_ = P##_add_ps(cz_, cz_);                                                                \
        DQ_CROSS(P, rx, ry, rz, cx_, cy_, cz_, ux_, uy_, uz_);                                     \
        vx = P##_add_ps(P##_fmadd_ps(rw, cx_, vx), ux_);                                           \
        vy = P##_add_ps(P##_fmadd_ps(rw, cy_, vy), uy_);                                           \
        vz = P##_add_ps(P##_fmadd_ps(rw, cz_, vz), uz_);                                           \
    } while (0)

/* ---- AVX2 + FMA --------------------------------------------------------- */

/* Rows r[0..7] (8 floats each) to columns out[0..7]. */
SKR_AVX2_FN static inline void dq_transpose_8x8(const __m256 r[8], __m256 out[8])
{
    const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]);
    const __m256 t1 = _mm256_unpackhi_ps(r[0], r[1]);
    const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]);
    const __m256 t3 = _mm256_unpackhi_ps(r[2], r[3]);
    const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]);
    const __m256 t5 = _mm256_unpackhi_ps(r[4], r[5]);
    const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]);
    const __m256 t7 = _mm256_unpackhi_ps(r[6], r[7]);
    const __m256 s0 = _mm256_shuffle_ps(t0, t2, 0x44);
    const __m256 s1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    const __m256 s2 = _mm256_shuffle_ps(t1, t3, 0x44);
    const __m256 s3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    const __m256 s4 = _mm256_shuffle_ps(t4, t6, 0x44);
    const __m256 s5 = _mm256_shuffle_ps(t4, t6, 0xEE);
    const __m256 s6 = _mm256_shuffle_ps(t5, t7, 0x44);
    const __m256 s7 = _mm256_shuffle_ps(t5, t7, 0xEE);
    out[0] = _mm256_permute2f128_ps(s0, s4, 0x20);
    out[1] = _mm256_permute2f128_ps(s1, s5, 0x20);
    out[2] = _mm256_permute2f128_ps(s2, s6, 0x20);
    out[3] = _mm256_permute2f128_ps(s3, s7, 0x20);
    out[4] = _mm256_permute2f128_ps(s0, s4, 0x31);
    out[5] = _mm256_permute2f128_ps(s1, s5, 0x31);
    out[6] = _mm256_permute2f128_ps(s2, s6, 0x31);
    out[7] = _mm256_permute2f128_ps(s3, s7, 0x31);
}

/* Vertices [begin, end); end must be < the vertex count (see the loads). */
SKR_AVX2_FN static inline __attribute__((always_inline)) void
dq_range_avx2_body(const skin_streams *s, const int rigid, size_t begin, size_t end)
{
    const __m128 sign4 = _mm_set1_ps(-0.0f);

    for (size_t i = begin; i + 8 <= end; i += 8) {
        __m256 b[8], klo[8], khi[8];
        SKR_UNROLL8
        for (int v = 0; v < 8; ++v) {
            const uint16_t *jv =
                (const uint16_t *)(const void *)(s->joints + (i + v) * s->joints_stride);
            const float *wv =
                (const float *)(const void *)(s->weights + (i + v) * s->weights_stride);
            const float *q0 = s->palette + SKR_DQ_PALETTE_FLOATS * (size_t)jv[0];
            const float *q1 = s->palette + SKR_DQ_PALETTE_FLOATS * (size_t)jv[1];
            const float *q2 = s->palette + SKR_DQ_PALETTE_FLOATS * (size_t)jv[2];
            const float *q3 = s->palette + SKR_DQ_PALETTE_FLOATS * (size_t)jv[3];
            const __m256 Q0 = _mm256_loadu_ps(q0), Q1 = _mm256_loadu_ps(q1);
            const __m256 Q2 = _mm256_loadu_ps(q2), Q3 = _mm256_loadu_ps(q3);
            /* dpps sums as (x x' + y y') + (z z' + w w'); its sign bit,
             * spread over all eight lanes, turns Q into -Q */
            const __m128 r0 = _mm256_castps256_ps128(Q0);
            const __m256 f1 = _mm256_broadcastss_ps(
                _mm_and_ps(_mm_dp_ps(_mm256_castps256_ps128(Q1), r0, 0xF1), sign4));
            const __m256 f2 = _mm256_broadcastss_ps(
                _mm_and_ps(_mm_dp_ps(_mm256_castps256_ps128(Q2), r0, 0xF1), sign4));
            const __m256 f3 = _mm256_broadcastss_ps(
                _mm_and_ps(_mm_dp_ps(_mm256_castps256_ps128(Q3), r0, 0xF1), sign4));
            __m256 acc = _mm256_mul_ps(_mm256_broadcast_ss(wv + 0), Q0);
            acc = _mm256_fmadd_ps(_mm256_broadcast_ss(wv + 1), _mm256_xor_ps(Q1, f1), acc);
            acc = _mm256_fmadd_ps(_mm256_broadcast_ss(wv + 2), _mm256_xor_ps(Q2, f2), acc);
            acc = _mm256_fmadd_ps(_mm256_broadcast_ss(wv + 3), _mm256_xor_ps(Q3, f3), acc);
            b[v] = acc;
            if (!rigid) {
                const __m256 w0 = _mm256_broadcast_ss(wv + 0), w1 = _mm256_broadcast_ss(wv + 1);
                const __m256 w2 = _mm256_broadcast_ss(wv + 2), w3 = _mm256_broadcast_ss(wv + 3);
                __m256 l = _mm256_mul_ps(w0, _mm256_loadu_ps(q0 + DQ_K));
                l = _mm256_fmadd_ps(w1, _mm256_loadu_ps(q1 + DQ_K), l);
                l = _mm256_fmadd_ps(w2, _mm256_loadu_ps(q2 + DQ_K), l);
                l = _mm256_fmadd_ps(w3, _mm256_loadu_ps(q3 + DQ_K), l);
                __m128 h = _mm_mul_ps(_mm256_castps256_ps128(w0), _mm_loadu_ps(q0 + DQ_K + 8));
                h = _mm_fmadd_ps(_mm256_castps256_ps128(w1), _mm_loadu_ps(q1 + DQ_K + 8), h);
                h = _mm_fmadd_ps(_mm256_castps256_ps128(w2), _mm_loadu_ps(q2 + DQ_K + 8), h);
                h = _mm_fmadd_ps(_mm256_castps256_ps128(w3), _mm_loadu_ps(q3 + DQ_K + 8), h);
                klo[v] = l;
                khi[v] = _mm256_castps128_ps256(h);
            }
        }
        __m256 c[8];
        dq_transpose_8x8(b, c);
        const __m256 len2 = _mm256_fmadd_ps(
            c[0], c[0],
            _mm256_fmadd_ps(c[1], c[1], _mm256_fmadd_ps(c[2], c[2], _mm256_mul_ps(c[3], c[3]))));
        const __m256 inv = rsqrt_x8(len2);
        const __m256 rx = _mm256_mul_ps(c[0], inv), ry = _mm256_mul_ps(c[1], inv);
        const __m256 rz = _mm256_mul_ps(c[2], inv), rw = _mm256_mul_ps(c[3], inv);
        const __m256 dx = _mm256_mul_ps(c[4], inv), dy = _mm256_mul_ps(c[5], inv);
        const __m256 dz = _mm256_mul_ps(c[6], inv), dw = _mm256_mul_ps(c[7], inv);

        __m256 px, py, pz;
        load_float3x8(s->in_pos + i * s->in_pos_stride, s->in_pos_stride, &px, &py, &pz);
        __m256 ka[6], kc[6];
        if (!rigid) {
            transpose_8x6(klo, ka);
            transpose_8x6(khi, kc);
            const __m256 x = px, y = py, z = pz;
            px = _mm256_fmadd_ps(ka[0], x, _mm256_fmadd_ps(ka[3], y, _mm256_mul_ps(kc[0], z)));
            py = _mm256_fmadd_ps(ka[1], x, _mm256_fmadd_ps(ka[4], y, _mm256_mul_ps(kc[1], z)));
            pz = _mm256_fmadd_ps(ka[2], x, _mm256_fmadd_ps(ka[5], y, _mm256_mul_ps(kc[2], z)));
        }
        /* translation 2 (rw d - dw r + r x d) */
        __m256 tx, ty, tz;
        DQ_CROSS(_mm256, rx, ry, rz, dx, dy, dz, tx, ty, tz);
        tx = _mm256_add_ps(_mm256_fmsub_ps(rw, dx, _mm256_mul_ps(dw, rx)), tx);
        ty = _mm256_add_ps(_mm256_fmsub_ps(rw, dy, _mm256_mul_ps(dw, ry)), ty);
        tz = _mm256_add_ps(_mm256_fmsub_ps(rw, dz, _mm256_mul_ps(dw, rz)), tz);
        DQ_ROTATE(__m256, _mm256, rx, ry, rz, rw, px, py, pz);
        store_float3x8(s->out_pos + i * s->out_pos_stride, s->out_pos_stride,
                       _mm256_add_ps(px, _mm256_add_ps(tx, tx)),
                       _mm256_add_ps(py, _mm256_add_ps(ty, ty)),
                       _mm256_add_ps(pz, _mm256_add_ps(tz, tz)));

        if (!s->in_nrm)
            continue;
        __m256 nx, ny, nz, det = _mm256_set1_ps(1.0f);
        load_float3x8(s->in_nrm + i * s->in_nrm_stride, s->in_nrm_stride, &nx, &ny, &nz);
        if (!rigid) {
            const __m256 ax = ka[0], ay = ka[1], az = ka[2];
            const __m256 bx = ka[3], by = ka[4], bz = ka[5];
            const __m256 cx = kc[0], cy = kc[1], cz = kc[2];
            __m256 r0x, r0y, r0z, r1x, r1y, r1z, r2x, r2y, r2z;
            DQ_CROSS(_mm256, bx, by, bz, cx, cy, cz, r0x, r0y, r0z);
            DQ_CROSS(_mm256, cx, cy, cz, ax, ay, az, r1x, r1y, r1z);
            DQ_CROSS(_mm256, ax, ay, az, bx, by, bz, r2x, r2y, r2z);
            det = _mm256_fmadd_ps(ax, r0x, _mm256_fmadd_ps(ay, r0y, _mm256_mul_ps(az, r0z)));
            const __m256 x = nx, y = ny, z = nz;
            nx = _mm256_fmadd_ps(r0x, x, _mm256_fmadd_ps(r1x, y, _mm256_mul_ps(r2x, z)));
            ny = _mm256_fmadd_ps(r0y, x, _mm256_fmadd_ps(r1y, y, _mm256_mul_ps(r2y, z)));
            nz = _mm256_fmadd_ps(r0z, x, _mm256_fmadd_ps(r1z, y, _mm256_mul_ps(r2z, z)));
        }
        DQ_ROTATE(__m256, _mm256, rx, ry, rz, rw, nx, ny, nz);
        store_normals_x8(s->out_nrm + i * s->out_nrm_stride, s->out_nrm_stride, nx, ny, nz, det);
    }
}

/* One copy of the loop per variant, so the K step costs nothing when the
 * palette is rigid. */
SKR_AVX2_FN static void dq_range_avx2(const skin_streams *s, int rigid, size_t begin, size_t end)
{
    if (rigid)
        dq_range_avx2_body(s, 1, begin, end);
    else
        dq_range_avx2_body(s, 0, begin, end);
}

/* ---- AVX-512 ------------------------------------------------------------ */

/* Columns of two 8x8 blocks at once: r[v] holds row v of the block of
 * vertices 0..7 in its low 256 bits and row v of vertices 8..15 in its
 * high 256 bits; out[c] holds column c of both, so lane L of out[c] is
 * element c of vertex L. */
SKR_AVX512_INLINE void dq_transpose_2x8x8(const __m512 r[8], __m512 out[8])
{
    static const int32_t lo_idx[16] = {0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27};
    static const int32_t hi_idx[16] = {4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31};
    const __m512i lo = _mm512_loadu_si512((const void *)lo_idx);
    const __m512i hi = _mm512_loadu_si512((const void *)hi_idx);
    __m512 t[8], u[8];
    SKR_UNROLL16
    for (int g = 0; g < 4; ++g) {
        t[2 * g] = _mm512_unpacklo_ps(r[2 * g], r[2 * g + 1]);
        t[2 * g + 1] = _mm512_unpackhi_ps(r[2 * g], r[2 * g + 1]);
    }
    SKR_UNROLL16
    for (int g = 0; g < 2; ++g) {
        u[4 * g + 0] = _mm512_shuffle_ps(t[4 * g], t[4 * g + 2], 0x44);
        u[4 * g + 1] = _mm512_shuffle_ps(t[4 * g], t[4 * g + 2], 0xEE);
        u[4 * g + 2] = _mm512_shuffle_ps(t[4 * g + 1], t[4 * g + 3], 0x44);
        u[4 * g + 3] = _mm512_shuffle_ps(t[4 * g + 1], t[4 * g + 3], 0xEE);
    }
    SKR_UNROLL16
    for (int k = 0; k < 4; ++k) {
        out[k] = _mm512_permutex2var_ps(u[k], lo, u[4 + k]);
        out[4 + k] = _mm512_permutex2var_ps(u[k], hi, u[4 + k]);
    }
}

/* 256 bits at a (low half) and at b (high half). */
SKR_AVX512_INLINE __m512 dq_load_pair(const float *a, const float *b)
{
    return _mm512_castpd_ps(
        _mm512_insertf64x4(_mm512_castps_pd(_mm512_castps256_ps512(_mm256_loadu_ps(a))),
                           _mm256_castps_pd(_mm256_loadu_ps(b)), 1));
}

SKR_AVX512_INLINE void dq_range_avx512_body(const skin_streams *s, const int rigid, size_t begin,
                                            size_t end)
{
    const __m512i sign_mask = _mm512_set1_epi32((int32_t)0x80000000u);
    const __m512 zero = _mm512_setzero_ps();
    /* lane k of each vertex's weights to its half: weights of v sit in
     * lanes 0..3, those of v + 8 in lanes 8..11 */
    __m512i lane[4];
    SKR_UNROLL16
    for (int k = 0; k < 4; ++k)
        lane[k] = _mm512_set_epi32(8 + k, 8 + k, 8 + k, 8 + k, 8 + k, 8 + k, 8 + k, 8 + k, k, k, k,
                                   k, k, k, k, k);

    for (size_t i = begin; i + 16 <= end; i += 16) {
        __m512 b[8], klo[8], khi[8];
        SKR_UNROLL16
        for (int v = 0; v < 8; ++v) {
            const float *q[2][4], *wv[2];
            SKR_UNROLL16
            for (int h = 0; h < 2; ++h) {
                const size_t vi = i + (size_t)v + 8 * (size_t)h;
                const uint16_t *jv =
                    (const uint16_t *)(const void *)(s->joints + vi * s->joints_stride);
                wv[h] = (const float *)(const void *)(s->weights + vi * s->weights_stride);
                SKR_UNROLL16
                for (int k = 0; k < 4; ++k)
                    q[h][k] = s->palette + SKR_DQ_PALETTE_FLOATS * (size_t)jv[k];
            }
            __m512 Q[4];
            SKR_UNROLL16
            for (int k = 0; k < 4; ++k)
                Q[k] = dq_load_pair(q[0][k], q[1][k]);
            const __m512 w = _mm512_insertf32x4(_mm512_castps128_ps512(_mm_loadu_ps(wv[0])),
                                                _mm_loadu_ps(wv[1]), 2);
            __m512 acc = _mm512_mul_ps(_mm512_permutexvar_ps(lane[0], w), Q[0]);
            SKR_UNROLL16
            for (int k = 1; k < 4; ++k) {
                /* each lane: the dot product of its 128-bit group, summed
                 * (x x' + y y') + (z z' + w w'); then the real part's to
                 * the dual part's lanes */
                const __m512 m = _mm512_mul_ps(Q[k], Q[0]);
                const __m512 m2 = _mm512_add_ps(m, _mm512_permute_ps(m, 0xB1));
                const __m512 d4 = _mm512_add_ps(m2, _mm512_permute_ps(m2, 0x4E));
                const __m512 d = _mm512_shuffle_f32x4(d4, d4, 0xA0);
                const __m512 wk = _mm512_castsi512_ps(_mm512_ternarylogic_epi32(
                    _mm512_castps_si512(_mm512_permutexvar_ps(lane[k], w)), _mm512_castps_si512(d),
                    sign_mask, 0x78));
                acc = _mm512_fmadd_ps(wk, Q[k], acc);
            }
            b[v] = acc;
            if (!rigid) {
                __m512 l = zero, hk = zero;
                SKR_UNROLL16
                for (int k = 0; k < 4; ++k) {
                    const __m512 wk = _mm512_permutexvar_ps(lane[k], w);
                    l = _mm512_fmadd_ps(wk, dq_load_pair(q[0][k] + DQ_K, q[1][k] + DQ_K), l);
                    const __m512 k2 =
                        _mm512_insertf32x4(_mm512_castps128_ps512(_mm_loadu_ps(q[0][k] + DQ_K + 8)),
                                           _mm_loadu_ps(q[1][k] + DQ_K + 8), 2);
                    hk = _mm512_fmadd_ps(wk, k2, hk);
                }
                klo[v] = l;
                khi[v] = hk;
            }
        }
        __m512 c[8];
        dq_transpose_2x8x8(b, c);
        const __m512 len2 = _mm512_fmadd_ps(
            c[0], c[0],
            _mm512_fmadd_ps(c[1], c[1], _mm512_fmadd_ps(c[2], c[2], _mm512_mul_ps(c[3], c[3]))));
        const __m512 inv = rsqrt_x16(len2);
        const __m512 rx = _mm512_mul_ps(c[0], inv), ry = _mm512_mul_ps(c[1], inv);
        const __m512 rz = _mm512_mul_ps(c[2], inv), rw = _mm512_mul_ps(c[3], inv);
        const __m512 dx = _mm512_mul_ps(c[4], inv), dy = _mm512_mul_ps(c[5], inv);
        const __m512 dz = _mm512_mul_ps(c[6], inv), dw = _mm512_mul_ps(c[7], inv);

        __m512 px, py, pz;
        load_float3x16(s->in_pos + i * s->in_pos_stride, s->in_pos_stride, &px, &py, &pz);
        __m512 ka[8], kc[8];
        if (!rigid) {
            /* columns 0..2 of k0, 4..6 of k1 (klo); 0..2 of k2 (khi) */
            dq_transpose_2x8x8(klo, ka);
            dq_transpose_2x8x8(khi, kc);
            const __m512 x = px, y = py, z = pz;
            px = _mm512_fmadd_ps(ka[0], x, _mm512_fmadd_ps(ka[4], y, _mm512_mul_ps(kc[0], z)));
            py = _mm512_fmadd_ps(ka[1], x, _mm512_fmadd_ps(ka[5], y, _mm512_mul_ps(kc[1], z)));
            pz = _mm512_fmadd_ps(ka[2], x, _mm512_fmadd_ps(ka[6], y, _mm512_mul_ps(kc[2], z)));
        }
        __m512 tx, ty, tz;
        DQ_CROSS(_mm512, rx, ry, rz, dx, dy, dz, tx, ty, tz);
        tx = _mm512_add_ps(_mm512_fmsub_ps(rw, dx, _mm512_mul_ps(dw, rx)), tx);
        ty = _mm512_add_ps(_mm512_fmsub_ps(rw, dy, _mm512_mul_ps(dw, ry)), ty);
        tz = _mm512_add_ps(_mm512_fmsub_ps(rw, dz, _mm512_mul_ps(dw, rz)), tz);
        DQ_ROTATE(__m512, _mm512, rx, ry, rz, rw, px, py, pz);
        store_float3x16(s->out_pos + i * s->out_pos_stride, s->out_pos_stride,
                        _mm512_add_ps(px, _mm512_add_ps(tx, tx)),
                        _mm512_add_ps(py, _mm512_add_ps(ty, ty)),
                        _mm512_add_ps(pz, _mm512_add_ps(tz, tz)));

        if (!s->in_nrm)
            continue;
        __m512 nx, ny, nz, det = _mm512_set1_ps(1.0f);
        load_float3x16(s->in_nrm + i * s->in_nrm_stride, s->in_nrm_stride, &nx, &ny, &nz);
        if (!rigid) {
            const __m512 ax = ka[0], ay = ka[1], az = ka[2];
            const __m512 bx = ka[4], by = ka[5], bz = ka[6];
            const __m512 cx = kc[0], cy = kc[1], cz = kc[2];
            __m512 r0x, r0y, r0z, r1x, r1y, r1z, r2x, r2y, r2z;
            DQ_CROSS(_mm512, bx, by, bz, cx, cy, cz, r0x, r0y, r0z);
            DQ_CROSS(_mm512, cx, cy, cz, ax, ay, az, r1x, r1y, r1z);
            DQ_CROSS(_mm512, ax, ay, az, bx, by, bz, r2x, r2y, r2z);
            det = _mm512_fmadd_ps(ax, r0x, _mm512_fmadd_ps(ay, r0y, _mm512_mul_ps(az, r0z)));
            const __m512 x = nx, y = ny, z = nz;
            nx = _mm512_fmadd_ps(r0x, x, _mm512_fmadd_ps(r1x, y, _mm512_mul_ps(r2x, z)));
            ny = _mm512_fmadd_ps(r0y, x, _mm512_fmadd_ps(r1y, y, _mm512_mul_ps(r2y, z)));
            nz = _mm512_fmadd_ps(r0z, x, _mm512_fmadd_ps(r1z, y, _mm512_mul_ps(r2z, z)));
        }
        DQ_ROTATE(__m512, _mm512, rx, ry, rz, rw, nx, ny, nz);
        store_normals_x16(s->out_nrm + i * s->out_nrm_stride, s->out_nrm_stride, nx, ny, nz, det);
    }
}

SKR_AVX512_FN static void dq_range_avx512(const skin_streams *s, int rigid, size_t begin,
                                          size_t end)
{
    if (rigid)
        dq_range_avx512_body(s, 1, begin, end);
    else
        dq_range_avx512_body(s, 0, begin, end);
}
#endif /* SKR_SKIN_AVX2 */

/* ---- dispatch ----------------------------------------------------------- */

/* The kernels as skin_kernels; ctx points to the palette's rigid flag. */
static void dq_c(const skin_streams *s, const void *ctx, size_t begin, size_t end)
{
    dq_range_c(s, *(const int *)ctx, begin, end);
}

#ifdef SKR_SKIN_AVX2
static void dq_avx2(const skin_streams *s, const void *ctx, size_t begin, size_t end)
{
    dq_range_avx2(s, *(const int *)ctx, begin, end);
}

static void dq_avx512(const skin_streams *s, const void *ctx, size_t begin, size_t end)
{
    dq_range_avx512(s, *(const int *)ctx, begin, end);
}

static const skin_kernels dq_kernels = {dq_c, dq_avx2, dq_avx512};
#else
static const skin_kernels dq_kernels = {dq_c, NULL, NULL};
#endif

void skr_skin_dq_run(const skin_streams *s, uint32_t palette_count, skr_skin_impl impl)
{
    const int rigid = dq_palette_rigid(s->palette, palette_count);
    skr_skin_batches(s, impl, &dq_kernels, &rigid);
}
