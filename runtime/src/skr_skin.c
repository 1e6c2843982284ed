/* skr_skin.c - skinning palettes and CPU linear-blend skinning.
 *
 * Per vertex: blend the upper 3x4 of four palette matrices with the
 * weights, transform the position by it, and transform the normal by the
 * cofactor matrix of its 3x3. The cofactor matrix is det * inverse-
 * transpose, so after renormalising and fixing the sign with det it gives
 * exactly the inverse-transpose direction, without a division or a
 * singular-matrix case.
 *
 * Two implementations of the same arithmetic:
 *   - skin_range_c: portable C, one vertex at a time, no branches;
 *   - skin_range_avx2 (x86-64, GCC/clang, chosen at run time): eight
 *     vertices at a time. Each vertex's matrix is blended in AoS form
 *     (two 8-float halves of the column-major palette entry per joint),
 *     then eight blended matrices, positions and normals are transposed to
 *     SoA so the transform, cofactors and normalisation run eight-wide, and
 *     transposed back for the stores.
 */
#include "skr_pose.h"

#include <math.h>

#include "skr_math.h"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define SKR_SKIN_AVX2 1
#include <immintrin.h>
#endif

/* ---- palette ------------------------------------------------------------ */

skr_result skr_palette_job_validate(const skr_palette_job *job)
{
    if (!job || !job->pack || !job->model || !job->output ||
        job->model_count < job->pack->joint_count ||
        job->output_count < job->pack->joint_count)
        return SKR_ERR_INVALID_ARGUMENT;
    return SKR_OK;
}

skr_result skr_palette_job_run(const skr_palette_job *job)
{
    skr_result r = skr_palette_job_validate(job);
    if (r != SKR_OK)
        return r;
    for (uint32_t i = 0; i < job->pack->joint_count; ++i)
        skr_mat4_mul(job->output + 16 * (size_t)i, job->model + 16 * (size_t)i,
                     job->pack->joints[i].inverse_bind);
    return SKR_OK;
}

/* ---- skinning: validation ----------------------------------------------- */

/* stride 0 -> packed; else at least the element and a multiple of the
 * scalar size. Writes the effective stride. */
static int stride_ok(size_t stride, size_t element, size_t scalar, size_t *out)
{
    if (stride == 0)
        stride = element;
    if (stride < element || stride % scalar != 0)
        return 0;
    *out = stride;
    return 1;
}

static int aligned(const void *p, size_t a)
{
    return ((uintptr_t)p % a) == 0;
}

/* The job with every stride made explicit. */
typedef struct skin_streams {
    size_t n;
    const float *palette;
    const unsigned char *joints, *weights, *in_pos, *in_nrm;
    unsigned char *out_pos, *out_nrm;
    size_t joints_stride, weights_stride, in_pos_stride, in_nrm_stride;
    size_t out_pos_stride, out_nrm_stride;
} skin_streams;

static skr_result skin_resolve(const skr_skin_job *job, skin_streams *s)
{
    if (!job || !job->palette || job->palette_count == 0 || !job->joints ||
        !job->weights || !job->in_positions || !job->out_positions ||
        !job->in_normals != !job->out_normals)
        return SKR_ERR_INVALID_ARGUMENT;
    if (!aligned(job->palette, 4) || !aligned(job->joints, 2) ||
        !aligned(job->weights, 4) || !aligned(job->in_positions, 4) ||
        !aligned(job->out_positions, 4) || !aligned(job->in_normals, 4) ||
        !aligned(job->out_normals, 4))
        return SKR_ERR_INVALID_ARGUMENT;
    if (!stride_ok(job->joints_stride, 8, 2, &s->joints_stride) ||
        !stride_ok(job->weights_stride, 16, 4, &s->weights_stride) ||
        !stride_ok(job->in_positions_stride, 12, 4, &s->in_pos_stride) ||
        !stride_ok(job->out_positions_stride, 12, 4, &s->out_pos_stride) ||
        !stride_ok(job->in_normals_stride, 12, 4, &s->in_nrm_stride) ||
        !stride_ok(job->out_normals_stride, 12, 4, &s->out_nrm_stride))
        return SKR_ERR_INVALID_ARGUMENT;
    s->n = job->vertex_count;
    s->palette = job->palette;
    s->joints = (const unsigned char *)job->joints;
    s->weights = (const unsigned char *)job->weights;
    s->in_pos = (const unsigned char *)job->in_positions;
    s->in_nrm = (const unsigned char *)job->in_normals;
    s->out_pos = (unsigned char *)job->out_positions;
    s->out_nrm = (unsigned char *)job->out_normals;
    return SKR_OK;
}

skr_result skr_skin_job_validate(const skr_skin_job *job)
{
    skin_streams s;
    return skin_resolve(job, &s);
}

/* ---- skinning: portable C ----------------------------------------------- */

/* Blended upper 3x4 of the palette matrices: m[col * 3 + row]. */
static void blend_matrix(float m[12], const float *palette, const uint16_t *jv,
                         const float *wv)
{
    const float *p0 = palette + 16 * (size_t)jv[0];
    const float *p1 = palette + 16 * (size_t)jv[1];
    const float *p2 = palette + 16 * (size_t)jv[2];
    const float *p3 = palette + 16 * (size_t)jv[3];
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) {
            int k = c * 4 + r;
            m[c * 3 + r] = wv[0] * p0[k] + wv[1] * p1[k] + wv[2] * p2[k] + wv[3] * p3[k];
        }
}

static void skin_range_c(const skin_streams *s, size_t begin, size_t end)
{
    for (size_t i = begin; i < end; ++i) {
        const uint16_t *jv = (const uint16_t *)(const void *)(s->joints + i * s->joints_stride);
        const float *wv = (const float *)(const void *)(s->weights + i * s->weights_stride);
        const float *p = (const float *)(const void *)(s->in_pos + i * s->in_pos_stride);
        float *op = (float *)(void *)(s->out_pos + i * s->out_pos_stride);

        float m[12];
        blend_matrix(m, s->palette, jv, wv);
        float x = p[0], y = p[1], z = p[2];
        op[0] = m[0] * x + m[3] * y + m[6] * z + m[9];
        op[1] = m[1] * x + m[4] * y + m[7] * z + m[10];
        op[2] = m[2] * x + m[5] * y + m[8] * z + m[11];

        if (!s->in_nrm)
            continue;
        const float *n = (const float *)(const void *)(s->in_nrm + i * s->in_nrm_stride);
        float *on = (float *)(void *)(s->out_nrm + i * s->out_nrm_stride);
        /* columns a, b, c; cofactor columns b x c, c x a, a x b */
        const float *a = m, *b = m + 3, *c = m + 6;
        float r0[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
        float r1[3] = {c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2], c[0] * a[1] - c[1] * a[0]};
        float r2[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
        float det = a[0] * r0[0] + a[1] * r0[1] + a[2] * r0[2];
        float v[3];
        for (int k = 0; k < 3; ++k)
            v[k] = r0[k] * n[0] + r1[k] * n[1] + r2[k] * n[2];
        float len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        float inv = len2 > 0.0f ? 1.0f / sqrtf(len2) : 0.0f;
        inv = copysignf(inv, det);
        on[0] = v[0] * inv;
        on[1] = v[1] * inv;
        on[2] = v[2] * inv;
    }
}

/* ---- skinning: AVX2 + FMA ----------------------------------------------- */

#ifdef SKR_SKIN_AVX2
#define SKR_AVX2_FN __attribute__((target("avx2,fma")))
/* GCC -O2 keeps the per-vertex loops rolled, which costs about 15% here. */
#define SKR_UNROLL8 _Pragma("GCC unroll 8")

/* Rows r[0..7] (8 floats each) to columns; only columns 0-2 and 4-6 are
 * needed (3 and 7 are the matrices' bottom row). out[0..2] = columns 0-2,
 * out[3..5] = columns 4-6. */
SKR_AVX2_FN static inline void transpose_8x6(const __m256 r[8], __m256 out[6])
{
    __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]);
    __m256 t1 = _mm256_unpackhi_ps(r[0], r[1]);
    __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]);
    __m256 t3 = _mm256_unpackhi_ps(r[2], r[3]);
    __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]);
    __m256 t5 = _mm256_unpackhi_ps(r[4], r[5]);
    __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]);
    __m256 t7 = _mm256_unpackhi_ps(r[6], r[7]);
    __m256 s0 = _mm256_shuffle_ps(t0, t2, 0x44);
    __m256 s1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    __m256 s2 = _mm256_shuffle_ps(t1, t3, 0x44);
    __m256 s4 = _mm256_shuffle_ps(t4, t6, 0x44);
    __m256 s5 = _mm256_shuffle_ps(t4, t6, 0xEE);
    __m256 s6 = _mm256_shuffle_ps(t5, t7, 0x44);
    out[0] = _mm256_permute2f128_ps(s0, s4, 0x20);
    out[1] = _mm256_permute2f128_ps(s1, s5, 0x20);
    out[2] = _mm256_permute2f128_ps(s2, s6, 0x20);
    out[3] = _mm256_permute2f128_ps(s0, s4, 0x31);
    out[4] = _mm256_permute2f128_ps(s1, s5, 0x31);
    out[5] = _mm256_permute2f128_ps(s2, s6, 0x31);
}

/* Eight float3 at base + v * stride to SoA x, y, z. Each load takes 16
 * bytes; the caller guarantees a next vertex follows, so the extra 4 bytes
 * lie inside the caller's buffer (and are discarded). */
SKR_AVX2_FN static inline void load_float3x8(const unsigned char *base, size_t stride,
                                             __m256 *x, __m256 *y, __m256 *z)
{
    __m256 a[4];
    SKR_UNROLL8
    for (int v = 0; v < 4; ++v) {
        __m128 lo = _mm_loadu_ps((const float *)(const void *)(base + (size_t)v * stride));
        __m128 hi = _mm_loadu_ps((const float *)(const void *)(base + (size_t)(v + 4) * stride));
        a[v] = _mm256_insertf128_ps(_mm256_castps128_ps256(lo), hi, 1);
    }
    __m256 u0 = _mm256_unpacklo_ps(a[0], a[1]);
    __m256 u1 = _mm256_unpackhi_ps(a[0], a[1]);
    __m256 u2 = _mm256_unpacklo_ps(a[2], a[3]);
    __m256 u3 = _mm256_unpackhi_ps(a[2], a[3]);
    *x = _mm256_shuffle_ps(u0, u2, 0x44);
    *y = _mm256_shuffle_ps(u0, u2, 0xEE);
    *z = _mm256_shuffle_ps(u1, u3, 0x44);
}

/* SoA x, y, z to eight float3 at base + v * stride. With packed data
 * (stride 12) each vertex is one 16-byte store whose last 4 bytes land on
 * the next vertex's x, which is written afterwards (the caller guarantees a
 * next vertex); otherwise 8 + 4 bytes, touching nothing else in an
 * interleaved buffer. */
SKR_AVX2_FN static inline void store_float3x8(unsigned char *base, size_t stride,
                                              __m256 x, __m256 y, __m256 z)
{
    __m256 u0 = _mm256_unpacklo_ps(x, y);
    __m256 u1 = _mm256_unpackhi_ps(x, y);
    __m256 u2 = _mm256_unpacklo_ps(z, z);
    __m256 u3 = _mm256_unpackhi_ps(z, z);
    __m256 o[4];
    o[0] = _mm256_shuffle_ps(u0, u2, 0x44);
    o[1] = _mm256_shuffle_ps(u0, u2, 0xEE);
    o[2] = _mm256_shuffle_ps(u1, u3, 0x44);
    o[3] = _mm256_shuffle_ps(u1, u3, 0xEE);
    if (stride == 12) {
        SKR_UNROLL8
        for (int v = 0; v < 4; ++v)
            _mm_storeu_ps((float *)(void *)(base + (size_t)v * 12), _mm256_castps256_ps128(o[v]));
        SKR_UNROLL8
        for (int v = 0; v < 4; ++v)
            _mm_storeu_ps((float *)(void *)(base + (size_t)(v + 4) * 12), _mm256_extractf128_ps(o[v], 1));
    } else {
        SKR_UNROLL8
        for (int v = 0; v < 8; ++v) {
            __m128 q = v < 4 ? _mm256_castps256_ps128(o[v]) : _mm256_extractf128_ps(o[v - 4], 1);
            float *d = (float *)(void *)(base + (size_t)v * stride);
            _mm_storel_pi((__m64 *)(void *)d, q);
            _mm_store_ss(d + 2, _mm_movehl_ps(q, q));
        }
    }
}

/* Vertices [begin, end); end must be < the vertex count (see the loads). */
SKR_AVX2_FN static void skin_range_avx2(const skin_streams *s, size_t begin, size_t end)
{
    const __m256 sign_mask = _mm256_set1_ps(-0.0f);
    const __m256 half = _mm256_set1_ps(0.5f);
    const __m256 three_halves = _mm256_set1_ps(1.5f);
    const __m256 zero = _mm256_setzero_ps();

    for (size_t i = begin; i + 8 <= end; i += 8) {
        /* blend: lo = columns 0,1; hi = columns 2,3 of each vertex's matrix */
        __m256 lo[8], hi[8];
        SKR_UNROLL8
        for (int v = 0; v < 8; ++v) {
            const uint16_t *jv = (const uint16_t *)(const void *)(s->joints + (i + v) * s->joints_stride);
            const float *wv = (const float *)(const void *)(s->weights + (i + v) * s->weights_stride);
            const float *p0 = s->palette + 16 * (size_t)jv[0];
            const float *p1 = s->palette + 16 * (size_t)jv[1];
            const float *p2 = s->palette + 16 * (size_t)jv[2];
            const float *p3 = s->palette + 16 * (size_t)jv[3];
            __m256 w0 = _mm256_broadcast_ss(wv + 0);
            __m256 w1 = _mm256_broadcast_ss(wv + 1);
            __m256 w2 = _mm256_broadcast_ss(wv + 2);
            __m256 w3 = _mm256_broadcast_ss(wv + 3);
            __m256 l = _mm256_mul_ps(w0, _mm256_loadu_ps(p0));
            __m256 h = _mm256_mul_ps(w0, _mm256_loadu_ps(p0 + 8));
            l = _mm256_fmadd_ps(w1, _mm256_loadu_ps(p1), l);
            h = _mm256_fmadd_ps(w1, _mm256_loadu_ps(p1 + 8), h);
            l = _mm256_fmadd_ps(w2, _mm256_loadu_ps(p2), l);
            h = _mm256_fmadd_ps(w2, _mm256_loadu_ps(p2 + 8), h);
            l = _mm256_fmadd_ps(w3, _mm256_loadu_ps(p3), l);
            h = _mm256_fmadd_ps(w3, _mm256_loadu_ps(p3 + 8), h);
            lo[v] = l;
            hi[v] = h;
        }
        __m256 ab[6], ct[6];
        transpose_8x6(lo, ab);
        transpose_8x6(hi, ct);
        const __m256 ax = ab[0], ay = ab[1], az = ab[2];
        const __m256 bx = ab[3], by = ab[4], bz = ab[5];
        const __m256 cx = ct[0], cy = ct[1], cz = ct[2];

        __m256 px, py, pz;
        load_float3x8(s->in_pos + i * s->in_pos_stride, s->in_pos_stride, &px, &py, &pz);
        __m256 ox = _mm256_fmadd_ps(ax, px, _mm256_fmadd_ps(bx, py, _mm256_fmadd_ps(cx, pz, ct[3])));
        __m256 oy = _mm256_fmadd_ps(ay, px, _mm256_fmadd_ps(by, py, _mm256_fmadd_ps(cy, pz, ct[4])));
        __m256 oz = _mm256_fmadd_ps(az, px, _mm256_fmadd_ps(bz, py, _mm256_fmadd_ps(cz, pz, ct[5])));
        store_float3x8(s->out_pos + i * s->out_pos_stride, s->out_pos_stride, ox, oy, oz);

        if (!s->in_nrm)
            continue;
        __m256 nx, ny, nz;
        load_float3x8(s->in_nrm + i * s->in_nrm_stride, s->in_nrm_stride, &nx, &ny, &nz);
        /* cofactor columns r0 = b x c, r1 = c x a, r2 = a x b */
        __m256 r0x = _mm256_fmsub_ps(by, cz, _mm256_mul_ps(bz, cy));
        __m256 r0y = _mm256_fmsub_ps(bz, cx, _mm256_mul_ps(bx, cz));
        __m256 r0z = _mm256_fmsub_ps(bx, cy, _mm256_mul_ps(by, cx));
        __m256 r1x = _mm256_fmsub_ps(cy, az, _mm256_mul_ps(cz, ay));
        __m256 r1y = _mm256_fmsub_ps(cz, ax, _mm256_mul_ps(cx, az));
        __m256 r1z = _mm256_fmsub_ps(cx, ay, _mm256_mul_ps(cy, ax));
        __m256 r2x = _mm256_fmsub_ps(ay, bz, _mm256_mul_ps(az, by));
        __m256 r2y = _mm256_fmsub_ps(az, bx, _mm256_mul_ps(ax, bz));
        __m256 r2z = _mm256_fmsub_ps(ax, by, _mm256_mul_ps(ay, bx));
        __m256 det = _mm256_fmadd_ps(ax, r0x, _mm256_fmadd_ps(ay, r0y, _mm256_mul_ps(az, r0z)));
        __m256 vx = _mm256_fmadd_ps(r0x, nx, _mm256_fmadd_ps(r1x, ny, _mm256_mul_ps(r2x, nz)));
        __m256 vy = _mm256_fmadd_ps(r0y, nx, _mm256_fmadd_ps(r1y, ny, _mm256_mul_ps(r2y, nz)));
        __m256 vz = _mm256_fmadd_ps(r0z, nx, _mm256_fmadd_ps(r1z, ny, _mm256_mul_ps(r2z, nz)));
        __m256 len2 = _mm256_fmadd_ps(vx, vx, _mm256_fmadd_ps(vy, vy, _mm256_mul_ps(vz, vz)));
        /* rsqrt (12 bits) and one Newton step (about 23 bits) */
        __m256 e = _mm256_rsqrt_ps(len2);
        e = _mm256_mul_ps(e, _mm256_fnmadd_ps(_mm256_mul_ps(half, len2), _mm256_mul_ps(e, e), three_halves));
        e = _mm256_and_ps(e, _mm256_cmp_ps(len2, zero, _CMP_GT_OQ));
        e = _mm256_xor_ps(e, _mm256_and_ps(det, sign_mask));
        store_float3x8(s->out_nrm + i * s->out_nrm_stride, s->out_nrm_stride,
                       _mm256_mul_ps(vx, e), _mm256_mul_ps(vy, e), _mm256_mul_ps(vz, e));
    }
}

static int have_avx2(void)
{
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#endif /* SKR_SKIN_AVX2 */

skr_result skr_skin_job_run(const skr_skin_job *job)
{
    skin_streams s;
    skr_result r = skin_resolve(job, &s);
    if (r != SKR_OK)
        return r;
    size_t done = 0;
#ifdef SKR_SKIN_AVX2
    /* Whole batches of eight that leave at least one vertex after them, so
     * the 16-byte loads and packed stores never pass the last vertex. */
    if (s.n > 8 && have_avx2()) {
        done = (s.n - 1) / 8 * 8;
        skin_range_avx2(&s, 0, done);
    }
#endif
    skin_range_c(&s, done, s.n);
    return SKR_OK;
}
