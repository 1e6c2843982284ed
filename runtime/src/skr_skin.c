/* skr_skin.c - skinning palettes, CPU linear-blend skinning, and the
 * dispatch of skr_skin_job to its method and implementation.
 *
 * Per vertex: blend the upper 3x4 of four palette matrices with the
 * weights, transform the position by it, and transform the normal by the
 * cofactor matrix of its 3x3. The cofactor matrix is det * inverse-
 * transpose, so after renormalising and fixing the sign with det it gives
 * exactly the inverse-transpose direction, without a division or a
 * singular-matrix case.
 *
 * Three implementations of the same arithmetic:
 *   - skin_range_c: portable C, one vertex at a time, no branches;
 *   - skin_range_avx2 (x86-64, GCC/clang, chosen at run time): eight
 *     vertices at a time. Each vertex's matrix is blended in AoS form
 *     (two 8-float halves of the column-major palette entry per joint),
 *     then eight blended matrices, positions and normals are transposed to
 *     SoA so the transform, cofactors and normalisation run eight-wide, and
 *     transposed back for the stores.
 *   - skin_range_avx512 (the same, when the CPU has AVX-512 F and VL):
 *     sixteen vertices at a time, a whole palette entry per zmm.
 * skr_skin_job_run_impl (skr_skin_internal.h) picks one; the best one runs
 * the bulk of a mesh and the narrower ones its last few vertices. Jobs
 * with SKR_SKINNING_DUAL_QUATERNION go to skr_skin_dq.c, whose kernels
 * share the stream helpers of skr_skin_simd.h.
 *
 * Where the AVX-512 path's time goes (Sapphire Rapids, 100k vertices, about
 * 11 cycles per vertex at 3.5 GHz): per 16 vertices it issues some 190
 * vector operations that only ports 0 and 5 execute (64 blend FMAs, 52
 * transpose shuffles, 24 stream permutes, about 50 for the transform,
 * cofactors and normalisation), 64 scalar joint loads and shifts, and 64
 * 64-byte palette loads next to 64 weight broadcasts. Removing the joint
 * index loads (constant addresses) gains 20%, fewer vector operations gain
 * in proportion; latency is not the limit (a software-pipelined variant was
 * slower), and neither is the bandwidth below 1 MB of mesh.
 */
#include "skr_pose.h"
#include "skr_skin_internal.h"
#include "skr_skin_simd.h"

#include <math.h>
#include <string.h>

#include "skr_math.h"

/* ---- palette ------------------------------------------------------------ */

skr_result skr_palette_job_validate(const skr_palette_job *job)
{
    if (!job || !job->pack || !job->model || !job->output ||
        job->model_count < job->pack->joint_count || job->output_count < job->pack->joint_count)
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

skr_result skr_skin_resolve(const skr_skin_job *job, skin_streams *s)
{
    if (!job || !job->palette || job->palette_count == 0 || !job->joints || !job->weights ||
        !job->in_positions || !job->out_positions || !job->in_normals != !job->out_normals ||
        (unsigned)job->method >= SKR_SKINNING_COUNT)
        return SKR_ERR_INVALID_ARGUMENT;
    if (!aligned(job->palette, 4) || !aligned(job->joints, 2) || !aligned(job->weights, 4) ||
        !aligned(job->in_positions, 4) || !aligned(job->out_positions, 4) ||
        !aligned(job->in_normals, 4) || !aligned(job->out_normals, 4))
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
    return skr_skin_resolve(job, &s);
}

/* ---- skinning: portable C ----------------------------------------------- */

/* Blended upper 3x4 of the palette matrices: m[col * 3 + row]. */
static void blend_matrix(float m[12], const float *palette, const uint16_t *jv, const float *wv)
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
        float r0[3] = {b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2],
                       b[0] * c[1] - b[1] * c[0]};
        float r1[3] = {c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2],
                       c[0] * a[1] - c[1] * a[0]};
        float r2[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                       a[0] * b[1] - a[1] * b[0]};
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

/* Vertices [begin, end); end must be < the vertex count (see the loads). */
SKR_AVX2_FN static void skin_range_avx2(const skin_streams *s, size_t begin, size_t end)
{

    for (size_t i = begin; i + 8 <= end; i += 8) {
        /* blend: lo = columns 0,1; hi = columns 2,3 of each vertex's matrix */
        __m256 lo[8], hi[8];
        SKR_UNROLL8
        for (int v = 0; v < 8; ++v) {
            const uint16_t *jv =
                (const uint16_t *)(const void *)(s->joints + (i + v) * s->joints_stride);
            const float *wv =
                (const float *)(const void *)(s->weights + (i + v) * s->weights_stride);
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
        __m256 ox =
            _mm256_fmadd_ps(ax, px, _mm256_fmadd_ps(bx, py, _mm256_fmadd_ps(cx, pz, ct[3])));
        __m256 oy =
            _mm256_fmadd_ps(ay, px, _mm256_fmadd_ps(by, py, _mm256_fmadd_ps(cy, pz, ct[4])));
        __m256 oz =
            _mm256_fmadd_ps(az, px, _mm256_fmadd_ps(bz, py, _mm256_fmadd_ps(cz, pz, ct[5])));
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
        store_normals_x8(s->out_nrm + i * s->out_nrm_stride, s->out_nrm_stride, vx, vy, vz, det);
    }
}

/* Sixteen column-major 4x4 matrices r[v] (one per vertex) to the twelve
 * SoA vectors of their upper three rows: out[4 * q + c] holds component q
 * (x, y, z) of column c (a, b, c, translation) for vertices 0..15. The
 * usual 16x16 transpose (unpack, shuffle, two 128-bit lane shuffles) with
 * the bottom row's work left out: 52 shuffles instead of 64. */
SKR_AVX512_INLINE void transpose_16x12(const __m512 r[16], __m512 out[12])
{
    __m512 lo[8], hi[8];
    SKR_UNROLL16
    for (int g = 0; g < 8; ++g) {
        lo[g] = _mm512_unpacklo_ps(r[2 * g], r[2 * g + 1]);
        hi[g] = _mm512_unpackhi_ps(r[2 * g], r[2 * g + 1]);
    }
    /* q[k][h]: component k of each column (one per 128-bit lane) for
     * vertices 4h .. 4h + 3 */
    __m512 q[3][4];
    SKR_UNROLL16
    for (int h = 0; h < 4; ++h) {
        q[0][h] = _mm512_shuffle_ps(lo[2 * h], lo[2 * h + 1], 0x44);
        q[1][h] = _mm512_shuffle_ps(lo[2 * h], lo[2 * h + 1], 0xEE);
        q[2][h] = _mm512_shuffle_ps(hi[2 * h], hi[2 * h + 1], 0x44);
    }
    /* 4x4 transpose of 128-bit lanes: lane h of column c = lane c of q[k][h] */
    SKR_UNROLL16
    for (int k = 0; k < 3; ++k) {
        __m512 t0 = _mm512_shuffle_f32x4(q[k][0], q[k][1], 0x44);
        __m512 t1 = _mm512_shuffle_f32x4(q[k][0], q[k][1], 0xEE);
        __m512 t2 = _mm512_shuffle_f32x4(q[k][2], q[k][3], 0x44);
        __m512 t3 = _mm512_shuffle_f32x4(q[k][2], q[k][3], 0xEE);
        out[4 * k + 0] = _mm512_shuffle_f32x4(t0, t2, 0x88);
        out[4 * k + 1] = _mm512_shuffle_f32x4(t0, t2, 0xDD);
        out[4 * k + 2] = _mm512_shuffle_f32x4(t1, t3, 0x88);
        out[4 * k + 3] = _mm512_shuffle_f32x4(t1, t3, 0xDD);
    }
}

/* Vertices [begin, end); end must be < the vertex count (see the loads).
 * Each vertex's matrix is blended whole: one 4x4 palette entry is one zmm,
 * so four loads and four FMAs with broadcast weights; sixteen blended
 * matrices are then transposed to SoA and the rest runs sixteen-wide with
 * the AVX2 path's arithmetic. palette is s->palette or a 64-byte aligned
 * copy of it (see skr_skin_job_run_impl). */
SKR_AVX512_INLINE void skin_range_avx512_strides(const skin_streams *s, const float *palette,
                                                 size_t begin, size_t end, size_t joints_stride,
                                                 size_t weights_stride)
{

    for (size_t i = begin; i + 16 <= end; i += 16) {
        __m512 m[16];
        const unsigned char *jb = s->joints + i * joints_stride;
        const unsigned char *wb = s->weights + i * weights_stride;
        /* Packed streams: ask for the lines eight batches ahead (about 3%;
         * the hardware prefetcher alone leaves some L2 misses). */
        if (i + SKR_SKIN_PREFETCH + 16 <= end) {
            const size_t f = i + SKR_SKIN_PREFETCH;
            if (s->in_pos_stride == 12)
                for (int k = 0; k < 3; ++k)
                    _mm_prefetch((const char *)(s->in_pos + f * 12 + 64 * k), _MM_HINT_T0);
            if (s->in_nrm && s->in_nrm_stride == 12)
                for (int k = 0; k < 3; ++k)
                    _mm_prefetch((const char *)(s->in_nrm + f * 12 + 64 * k), _MM_HINT_T0);
            if (joints_stride == 8)
                for (int k = 0; k < 2; ++k)
                    _mm_prefetch((const char *)(s->joints + f * 8 + 64 * k), _MM_HINT_T0);
            if (weights_stride == 16)
                for (int k = 0; k < 4; ++k)
                    _mm_prefetch((const char *)(s->weights + f * 16 + 64 * k), _MM_HINT_T0);
        }
        SKR_UNROLL16
        for (int v = 0; v < 16; ++v) {
            const uint16_t *jv = (const uint16_t *)(const void *)(jb + (size_t)v * joints_stride);
            const float *wv = (const float *)(const void *)(wb + (size_t)v * weights_stride);
            __m512 acc =
                _mm512_mul_ps(_mm512_set1_ps(wv[0]), _mm512_loadu_ps(palette + 16 * (size_t)jv[0]));
            acc = _mm512_fmadd_ps(_mm512_set1_ps(wv[1]),
                                  _mm512_loadu_ps(palette + 16 * (size_t)jv[1]), acc);
            acc = _mm512_fmadd_ps(_mm512_set1_ps(wv[2]),
                                  _mm512_loadu_ps(palette + 16 * (size_t)jv[2]), acc);
            acc = _mm512_fmadd_ps(_mm512_set1_ps(wv[3]),
                                  _mm512_loadu_ps(palette + 16 * (size_t)jv[3]), acc);
            m[v] = acc;
        }
        __m512 c[12];
        transpose_16x12(m, c);
        const __m512 ax = c[0], bx = c[1], cx = c[2];
        const __m512 ay = c[4], by = c[5], cy = c[6];
        const __m512 az = c[8], bz = c[9], cz = c[10];

        __m512 px, py, pz;
        load_float3x16(s->in_pos + i * s->in_pos_stride, s->in_pos_stride, &px, &py, &pz);
        const __m512 ox =
            _mm512_fmadd_ps(ax, px, _mm512_fmadd_ps(bx, py, _mm512_fmadd_ps(cx, pz, c[3])));
        const __m512 oy =
            _mm512_fmadd_ps(ay, px, _mm512_fmadd_ps(by, py, _mm512_fmadd_ps(cy, pz, c[7])));
        const __m512 oz =
            _mm512_fmadd_ps(az, px, _mm512_fmadd_ps(bz, py, _mm512_fmadd_ps(cz, pz, c[11])));
        store_float3x16(s->out_pos + i * s->out_pos_stride, s->out_pos_stride, ox, oy, oz);

        if (!s->in_nrm)
            continue;
        __m512 nx, ny, nz;
        load_float3x16(s->in_nrm + i * s->in_nrm_stride, s->in_nrm_stride, &nx, &ny, &nz);
        /* The cofactor matrix (columns b x c, c x a, a x b) times n, as
         * c x (a ny - b nx) + (a x b) nz, and det = c . (a x b): the same
         * quantities in 24 operations instead of 30. */
        const __m512 dx = _mm512_fmsub_ps(ax, ny, _mm512_mul_ps(bx, nx));
        const __m512 dy = _mm512_fmsub_ps(ay, ny, _mm512_mul_ps(by, nx));
        const __m512 dz = _mm512_fmsub_ps(az, ny, _mm512_mul_ps(bz, nx));
        const __m512 r2x = _mm512_fmsub_ps(ay, bz, _mm512_mul_ps(az, by));
        const __m512 r2y = _mm512_fmsub_ps(az, bx, _mm512_mul_ps(ax, bz));
        const __m512 r2z = _mm512_fmsub_ps(ax, by, _mm512_mul_ps(ay, bx));
        const __m512 det =
            _mm512_fmadd_ps(cx, r2x, _mm512_fmadd_ps(cy, r2y, _mm512_mul_ps(cz, r2z)));
        const __m512 vx = _mm512_fmadd_ps(r2x, nz, _mm512_fmsub_ps(cy, dz, _mm512_mul_ps(cz, dy)));
        const __m512 vy = _mm512_fmadd_ps(r2y, nz, _mm512_fmsub_ps(cz, dx, _mm512_mul_ps(cx, dz)));
        const __m512 vz = _mm512_fmadd_ps(r2z, nz, _mm512_fmsub_ps(cx, dy, _mm512_mul_ps(cy, dx)));
        store_normals_x16(s->out_nrm + i * s->out_nrm_stride, s->out_nrm_stride, vx, vy, vz, det);
    }
}

/* Packed joints and weights (the pack's own layout) get their own copy of
 * the loop, with constant offsets instead of per-vertex address
 * arithmetic. */
SKR_AVX512_FN static void skin_range_avx512(const skin_streams *s, const float *palette,
                                            size_t begin, size_t end)
{
    if (s->joints_stride == 8 && s->weights_stride == 16)
        skin_range_avx512_strides(s, palette, begin, end, 8, 16);
    else
        skin_range_avx512_strides(s, palette, begin, end, s->joints_stride, s->weights_stride);
}

#endif /* SKR_SKIN_AVX2 */

/* ---- skinning: dispatch ------------------------------------------------- */

int skr_skin_impl_available(skr_skin_impl impl)
{
    switch (impl) {
    case SKR_SKIN_IMPL_AUTO:
    case SKR_SKIN_IMPL_PORTABLE:
        return 1;
#ifdef SKR_SKIN_AVX2
    case SKR_SKIN_IMPL_AVX2:
        return have_avx2();
    case SKR_SKIN_IMPL_AVX512:
        return have_avx512();
#endif
    default:
        return 0;
    }
}

skr_skin_impl skr_skin_impl_best(void)
{
    if (skr_skin_impl_available(SKR_SKIN_IMPL_AVX512))
        return SKR_SKIN_IMPL_AVX512;
    if (skr_skin_impl_available(SKR_SKIN_IMPL_AVX2))
        return SKR_SKIN_IMPL_AVX2;
    return SKR_SKIN_IMPL_PORTABLE;
}

const char *skr_skin_impl_name(skr_skin_impl impl)
{
    switch (impl) {
    case SKR_SKIN_IMPL_AUTO:
        return "auto";
    case SKR_SKIN_IMPL_PORTABLE:
        return "portable";
    case SKR_SKIN_IMPL_AVX2:
        return "avx2";
    case SKR_SKIN_IMPL_AVX512:
        return "avx512";
    default:
        return "unknown";
    }
}

#ifdef SKR_SKIN_AVX2
/* A misaligned palette makes every 64-byte palette load of the AVX-512 path
 * straddle two cache lines, which costs it about 14% (malloc aligns to 16);
 * the palette is small next to a mesh, so copy it to an aligned stack
 * buffer when the mesh has at least four vertices per joint. Palettes above
 * 256 joints stay where they are. */
#define SKR_SKIN_ALIGNED_PALETTE_MAX 256
#endif

void skr_skin_batches(const skin_streams *s, skr_skin_impl impl, const skin_kernels *k,
                      const void *ctx)
{
    size_t done = 0;
#ifdef SKR_SKIN_AVX2
    /* Whole batches that leave at least one vertex after them, so the
     * 16-byte loads and packed stores never pass the last vertex. */
    if (impl == SKR_SKIN_IMPL_AVX512 && s->n > 16) {
        /* Packed positions: start where the output is 64-byte aligned, so
         * the 64-byte stores (and in the common case of equally aligned
         * buffers, the loads) do not straddle cache lines; 4-byte aligned
         * 12-byte strides reach every 4-byte residue within 16 vertices. */
        if (s->out_pos_stride == 12 && s->n >= 256)
            while (!aligned(s->out_pos + done * 12, 64))
                ++done;
        k->c(s, ctx, 0, done);
        const size_t end = done + (s->n - 1 - done) / 16 * 16;
        k->avx512(s, ctx, done, end);
        done = end;
    }
    if ((impl == SKR_SKIN_IMPL_AVX512 || impl == SKR_SKIN_IMPL_AVX2) && s->n - done > 8) {
        const size_t end = done + (s->n - done - 1) / 8 * 8;
        k->avx2(s, ctx, done, end);
        done = end;
    }
#else
    (void)impl;
#endif
    k->c(s, ctx, done, s->n);
}

/* The linear kernels as skin_kernels; ctx is the palette the AVX-512 path
 * reads (s->palette or an aligned copy). */
static void linear_c(const skin_streams *s, const void *ctx, size_t begin, size_t end)
{
    (void)ctx;
    skin_range_c(s, begin, end);
}

#ifdef SKR_SKIN_AVX2
static void linear_avx2(const skin_streams *s, const void *ctx, size_t begin, size_t end)
{
    (void)ctx;
    skin_range_avx2(s, begin, end);
}

static void linear_avx512(const skin_streams *s, const void *ctx, size_t begin, size_t end)
{
    skin_range_avx512(s, (const float *)ctx, begin, end);
}
#endif

/* Linear skinning of the resolved streams with impl (never AUTO). */
static void skin_linear_run(const skin_streams *s, uint32_t palette_count, skr_skin_impl impl)
{
#ifdef SKR_SKIN_AVX2
    static const skin_kernels kernels = {linear_c, linear_avx2, linear_avx512};
    _Alignas(64) float local[16 * SKR_SKIN_ALIGNED_PALETTE_MAX];
    const float *palette = s->palette;
    if (impl == SKR_SKIN_IMPL_AVX512 && !aligned(palette, 64) &&
        palette_count <= SKR_SKIN_ALIGNED_PALETTE_MAX && s->n >= 4 * (size_t)palette_count + 32) {
        memcpy(local, palette, sizeof(float) * 16 * palette_count);
        palette = local;
    }
    skr_skin_batches(s, impl, &kernels, palette);
#else
    static const skin_kernels kernels = {linear_c, NULL, NULL};
    (void)palette_count;
    skr_skin_batches(s, impl, &kernels, NULL);
#endif
}

skr_result skr_skin_job_run_impl(const skr_skin_job *job, skr_skin_impl impl)
{
    skin_streams s;
    skr_result r = skr_skin_resolve(job, &s);
    if (r != SKR_OK)
        return r;
    if ((unsigned)impl >= SKR_SKIN_IMPL_COUNT || !skr_skin_impl_available(impl))
        return SKR_ERR_INVALID_ARGUMENT;
    if (impl == SKR_SKIN_IMPL_AUTO)
        impl = skr_skin_impl_best();
    if (job->method == SKR_SKINNING_DUAL_QUATERNION)
        skr_skin_dq_run(&s, job->palette_count, impl);
    else
        skin_linear_run(&s, job->palette_count, impl);
    return SKR_OK;
}

skr_result skr_skin_job_run(const skr_skin_job *job)
{
    return skr_skin_job_run_impl(job, SKR_SKIN_IMPL_AUTO);
}
