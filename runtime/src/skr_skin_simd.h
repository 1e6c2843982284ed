/*
 * skr_skin_simd.h - not part of the runtime's API and not installed: what
 * the linear (skr_skin.c) and dual-quaternion (skr_skin_dq.c) skinning
 * kernels share: the job's streams with every stride made explicit, and
 * the x86-64 helpers that move float3 streams between AoS memory and SoA
 * registers (AVX2: eight vertices, AVX-512: sixteen).
 */
#ifndef SKR_SKIN_SIMD_H
#define SKR_SKIN_SIMD_H

#include <stddef.h>
#include <stdint.h>

#include "skr_pose.h"
#include "skr_skin_internal.h"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define SKR_SKIN_AVX2 1
#include <immintrin.h>
#endif

/* The job with every stride made explicit. */
typedef struct skin_streams {
    size_t n;
    const float *palette;
    const unsigned char *joints, *weights, *in_pos, *in_nrm;
    unsigned char *out_pos, *out_nrm;
    size_t joints_stride, weights_stride, in_pos_stride, in_nrm_stride;
    size_t out_pos_stride, out_nrm_stride;
} skin_streams;

/* Checks the job (the rules skr_skin_job_validate() lists) and fills s. */
skr_result skr_skin_resolve(const skr_skin_job *job, skin_streams *s);

/* The kernels of one skinning method, each skinning vertices [begin, end)
 * of s with the method's own ctx; avx2 and avx512 (unused without
 * SKR_SKIN_AVX2) need end < s->n, since their loads read a little past a
 * vertex. */
typedef struct skin_kernels {
    void (*c)(const skin_streams *s, const void *ctx, size_t begin, size_t end);
    void (*avx2)(const skin_streams *s, const void *ctx, size_t begin, size_t end);
    void (*avx512)(const skin_streams *s, const void *ctx, size_t begin, size_t end);
} skin_kernels;

/* All of s's vertices with impl (never AUTO): the AVX-512 kernel over
 * batches of 16 from where packed outputs are 64-byte aligned, AVX2 over
 * batches of 8, portable C over the rest. */
void skr_skin_batches(const skin_streams *s, skr_skin_impl impl, const skin_kernels *k,
                      const void *ctx);

/* Dual-quaternion skinning of the resolved streams with impl (never AUTO,
 * and available); skr_skin_job_run_impl() calls it for
 * SKR_SKINNING_DUAL_QUATERNION. */
void skr_skin_dq_run(const skin_streams *s, uint32_t palette_count, skr_skin_impl impl);

static inline int aligned(const void *p, size_t a)
{
    return ((uintptr_t)p % a) == 0;
}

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
SKR_AVX2_FN static inline void load_float3x8(const unsigned char *base, size_t stride, __m256 *x,
                                             __m256 *y, __m256 *z)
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
SKR_AVX2_FN static inline void store_float3x8(unsigned char *base, size_t stride, __m256 x,
                                              __m256 y, __m256 z)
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
            _mm_storeu_ps((float *)(void *)(base + (size_t)(v + 4) * 12),
                          _mm256_extractf128_ps(o[v], 1));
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

/* 1 / sqrt(x): rsqrt (12 bits) and one Newton step (about 23 bits); 0
 * where x is not > 0. */
SKR_AVX2_FN static inline __m256 rsqrt_x8(__m256 x)
{
    const __m256 e = _mm256_rsqrt_ps(x);
    const __m256 r = _mm256_mul_ps(e, _mm256_fnmadd_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), x),
                                                       _mm256_mul_ps(e, e), _mm256_set1_ps(1.5f)));
    return _mm256_and_ps(r, _mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GT_OQ));
}

/* Eight normals v, made unit length (zero where v is) and given the sign
 * of det, stored as float3 at base + i * stride. */
SKR_AVX2_FN static inline void store_normals_x8(unsigned char *base, size_t stride, __m256 vx,
                                                __m256 vy, __m256 vz, __m256 det)
{
    const __m256 len2 = _mm256_fmadd_ps(vx, vx, _mm256_fmadd_ps(vy, vy, _mm256_mul_ps(vz, vz)));
    const __m256 e = _mm256_xor_ps(rsqrt_x8(len2), _mm256_and_ps(det, _mm256_set1_ps(-0.0f)));
    store_float3x8(base, stride, _mm256_mul_ps(vx, e), _mm256_mul_ps(vy, e), _mm256_mul_ps(vz, e));
}

static inline int have_avx2(void)
{
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

/* ---- skinning: AVX-512 -------------------------------------------------- */

/* avx2 and fma are listed so the 128-bit helpers and FMA contraction are
 * the same as in the AVX2 path; every AVX-512F CPU has both. */
#define SKR_AVX512_FN __attribute__((target("avx2,fma,avx512f,avx512vl")))
#define SKR_UNROLL16 _Pragma("GCC unroll 16")
#define SKR_SKIN_PREFETCH 128 /* vertices */
/* The helpers pass arrays of vectors; only when inlined do those stay in
 * registers (GCC stops inlining them once the loop has two copies). */
#define SKR_AVX512_INLINE SKR_AVX512_FN static inline __attribute__((always_inline))

/* vpermt2ps tables for 16 packed float3 (three zmm of 16 floats, f[48]).
 * Loading component c: t = perm(v0, load_idx_a[c], v1) gathers the elements
 * f[3i + c] that lie in v0 and v1, then perm(t, load_idx_b[c], v2) keeps
 * those and fetches the rest from v2. Storing output vector k (f[16k ..
 * 16k + 15]) is the reverse: x and y elements first, then z. Read-only. */
static const int32_t load_idx_a[3][16] = {
    {0, 3, 6, 9, 12, 15, 18, 21, 24, 27, 30, 0, 0, 0, 0, 0},
    {1, 4, 7, 10, 13, 16, 19, 22, 25, 28, 31, 0, 0, 0, 0, 0},
    {2, 5, 8, 11, 14, 17, 20, 23, 26, 29, 0, 0, 0, 0, 0, 0},
};
static const int32_t load_idx_b[3][16] = {
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 17, 20, 23, 26, 29},
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 18, 21, 24, 27, 30},
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 16, 19, 22, 25, 28, 31},
};
static const int32_t store_idx_a[3][16] = {
    {0, 16, 0, 1, 17, 0, 2, 18, 0, 3, 19, 0, 4, 20, 0, 5},
    {21, 0, 6, 22, 0, 7, 23, 0, 8, 24, 0, 9, 25, 0, 10, 26},
    {0, 11, 27, 0, 12, 28, 0, 13, 29, 0, 14, 30, 0, 15, 31, 0},
};
static const int32_t store_idx_b[3][16] = {
    {0, 1, 16, 3, 4, 17, 6, 7, 18, 9, 10, 19, 12, 13, 20, 15},
    {0, 21, 2, 3, 22, 5, 6, 23, 8, 9, 24, 11, 12, 25, 14, 15},
    {26, 1, 2, 27, 4, 5, 28, 7, 8, 29, 10, 11, 30, 13, 14, 31},
};

SKR_AVX512_INLINE __m512i idx_load(const int32_t t[16])
{
    return _mm512_loadu_si512((const void *)t);
}

/* Sixteen float3 at base + v * stride to SoA x, y, z. Packed (stride 12):
 * three 64-byte loads and six permutes. Otherwise one 16-byte load per
 * vertex, as in the AVX2 path: the caller guarantees a next vertex follows,
 * so the extra 4 bytes lie inside the caller's buffer (and are discarded). */
SKR_AVX512_INLINE void load_float3x16(const unsigned char *base, size_t stride, __m512 *x,
                                      __m512 *y, __m512 *z)
{
    if (stride == 12) {
        const float *f = (const float *)(const void *)base;
        const __m512 v0 = _mm512_loadu_ps(f);
        const __m512 v1 = _mm512_loadu_ps(f + 16);
        const __m512 v2 = _mm512_loadu_ps(f + 32);
        __m512 c[3];
        SKR_UNROLL16
        for (int k = 0; k < 3; ++k) {
            __m512 t = _mm512_permutex2var_ps(v0, idx_load(load_idx_a[k]), v1);
            c[k] = _mm512_permutex2var_ps(t, idx_load(load_idx_b[k]), v2);
        }
        *x = c[0];
        *y = c[1];
        *z = c[2];
        return;
    }
    /* a[k] holds vertices k, k + 4, k + 8, k + 12 in its four lanes */
    __m512 a[4];
    SKR_UNROLL16
    for (int k = 0; k < 4; ++k) {
        const unsigned char *p = base + (size_t)k * stride;
        __m512 t = _mm512_castps128_ps512(_mm_loadu_ps((const float *)(const void *)p));
        t = _mm512_insertf32x4(t, _mm_loadu_ps((const float *)(const void *)(p + 4 * stride)), 1);
        t = _mm512_insertf32x4(t, _mm_loadu_ps((const float *)(const void *)(p + 8 * stride)), 2);
        t = _mm512_insertf32x4(t, _mm_loadu_ps((const float *)(const void *)(p + 12 * stride)), 3);
        a[k] = t;
    }
    const __m512 u0 = _mm512_unpacklo_ps(a[0], a[1]);
    const __m512 u1 = _mm512_unpackhi_ps(a[0], a[1]);
    const __m512 u2 = _mm512_unpacklo_ps(a[2], a[3]);
    const __m512 u3 = _mm512_unpackhi_ps(a[2], a[3]);
    *x = _mm512_shuffle_ps(u0, u2, 0x44);
    *y = _mm512_shuffle_ps(u0, u2, 0xEE);
    *z = _mm512_shuffle_ps(u1, u3, 0x44);
}

/* SoA x, y, z to sixteen float3 at base + v * stride. Packed: six permutes
 * and three 64-byte stores of exactly the 192 bytes. Otherwise a masked
 * 12-byte store per vertex, touching nothing else in an interleaved
 * buffer. */
SKR_AVX512_INLINE void store_float3x16(unsigned char *base, size_t stride, __m512 x, __m512 y,
                                       __m512 z)
{
    if (stride == 12) {
        float *f = (float *)(void *)base;
        SKR_UNROLL16
        for (int k = 0; k < 3; ++k) {
            __m512 t = _mm512_permutex2var_ps(x, idx_load(store_idx_a[k]), y);
            _mm512_storeu_ps(f + 16 * k, _mm512_permutex2var_ps(t, idx_load(store_idx_b[k]), z));
        }
        return;
    }
    const __m512 u0 = _mm512_unpacklo_ps(x, y);
    const __m512 u1 = _mm512_unpackhi_ps(x, y);
    const __m512 u2 = _mm512_unpacklo_ps(z, z);
    const __m512 u3 = _mm512_unpackhi_ps(z, z);
    /* o[e], lane L: x y z z of vertex 4L + e */
    __m512 o[4];
    o[0] = _mm512_shuffle_ps(u0, u2, 0x44);
    o[1] = _mm512_shuffle_ps(u0, u2, 0xEE);
    o[2] = _mm512_shuffle_ps(u1, u3, 0x44);
    o[3] = _mm512_shuffle_ps(u1, u3, 0xEE);
    SKR_UNROLL16
    for (int e = 0; e < 4; ++e) {
        _mm_mask_storeu_ps((float *)(void *)(base + (size_t)e * stride), 0x7,
                           _mm512_castps512_ps128(o[e]));
        _mm_mask_storeu_ps((float *)(void *)(base + (size_t)(e + 4) * stride), 0x7,
                           _mm512_extractf32x4_ps(o[e], 1));
        _mm_mask_storeu_ps((float *)(void *)(base + (size_t)(e + 8) * stride), 0x7,
                           _mm512_extractf32x4_ps(o[e], 2));
        _mm_mask_storeu_ps((float *)(void *)(base + (size_t)(e + 12) * stride), 0x7,
                           _mm512_extractf32x4_ps(o[e], 3));
    }
}

/* 1 / sqrt(x): rsqrt14 (14 bits) and one Newton step (about 27 bits); 0
 * where x is not > 0. */
SKR_AVX512_INLINE __m512 rsqrt_x16(__m512 x)
{
    const __m512 e = _mm512_rsqrt14_ps(x);
    return _mm512_maskz_mul_ps(_mm512_cmp_ps_mask(x, _mm512_setzero_ps(), _CMP_GT_OQ), e,
                               _mm512_fnmadd_ps(_mm512_mul_ps(_mm512_set1_ps(0.5f), x),
                                                _mm512_mul_ps(e, e), _mm512_set1_ps(1.5f)));
}

/* Sixteen normals v, made unit length (zero where v is) and given the
 * sign of det, stored as float3 at base + i * stride. */
SKR_AVX512_INLINE void store_normals_x16(unsigned char *base, size_t stride, __m512 vx, __m512 vy,
                                         __m512 vz, __m512 det)
{
    const __m512 len2 = _mm512_fmadd_ps(vx, vx, _mm512_fmadd_ps(vy, vy, _mm512_mul_ps(vz, vz)));
    /* e ^ (det & sign bit) in one instruction */
    const __m512 e = _mm512_castsi512_ps(
        _mm512_ternarylogic_epi32(_mm512_castps_si512(rsqrt_x16(len2)), _mm512_castps_si512(det),
                                  _mm512_set1_epi32((int32_t)0x80000000u), 0x78));
    store_float3x16(base, stride, _mm512_mul_ps(vx, e), _mm512_mul_ps(vy, e), _mm512_mul_ps(vz, e));
}

static inline int have_avx512(void)
{
    return have_avx2() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
}
#endif /* SKR_SKIN_AVX2 */

#endif /* SKR_SKIN_SIMD_H */
