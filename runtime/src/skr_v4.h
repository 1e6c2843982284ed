/*
 * skr_v4.h - not part of the runtime's API and not installed: four lanes of
 * int32 or float, for the clip decoder (skr_clip_decode.c), which keeps a
 * lattice point's components, or one component of four rotation tracks, in
 * one of them. SSE2 where the compiler has it (every x86-64), else plain C
 * with the same results: every float operation here is one IEEE operation
 * per lane (SSE2's add, sub, mul, div and sqrt are correctly rounded), so
 * the two give the same bits, and the same bits as scalar C code that runs
 * the same operations in the same order. Defining SKR_V4_PORTABLE picks
 * the plain C on any machine (to test it).
 */
#ifndef SKR_V4_H
#define SKR_V4_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#if !defined(SKR_V4_PORTABLE) &&                                                                   \
    (defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2))
#define SKR_V4_SSE2 1
#include <emmintrin.h>
#endif

#if defined(__GNUC__) || defined(__clang__)
#define SKR_V4_INLINE static inline __attribute__((always_inline))
#else
#define SKR_V4_INLINE static inline
#endif

#ifdef SKR_V4_SSE2

typedef __m128i skr_v4i;
typedef __m128 skr_v4f;
typedef __m128 skr_v4m; /* a lane is all ones or all zeros */

/* Four fields of w bits (w <= 25) one after the other at bit offset bit of
 * p, as two 8-byte little-endian reads (the caller guarantees 8 readable
 * bytes from the byte of bit and of bit + 2 w). */
SKR_V4_INLINE skr_v4i skr_v4i_fields(const uint8_t *p, uint64_t bit, uint32_t w)
{
    const uint64_t bit2 = bit + 2u * w;
    uint64_t v01, v23;
    __m128i t, u;

    memcpy(&v01, p + (bit >> 3), sizeof v01);
    memcpy(&v23, p + (bit2 >> 3), sizeof v23);
    t = _mm_set_epi64x((long long)(v23 >> (bit2 & 7u)), (long long)(v01 >> (bit & 7u)));
    u = _mm_srl_epi64(t, _mm_cvtsi32_si128((int)w));
    /* Dwords 0 and 2 of t (fields 0, 2) and of u (fields 1, 3). */
    t = _mm_castps_si128(
        _mm_shuffle_ps(_mm_castsi128_ps(t), _mm_castsi128_ps(u), _MM_SHUFFLE(2, 0, 2, 0)));
    t = _mm_shuffle_epi32(t, _MM_SHUFFLE(3, 1, 2, 0));
    return _mm_and_si128(t, _mm_set1_epi32((int)(((uint32_t)1 << w) - 1u)));
}

/* Four fields one after the other at bit offset bit of p, of w0, w1, w2
 * and a fourth width bits (each <= 25), cut with mask (lane c: 2^w_c - 1).
 * Two 8-byte little-endian reads (the caller guarantees 8 readable bytes
 * from the byte of bit and of bit + w0 + w1). SSE2 has no shift by lane:
 * the two 64-bit halves are shifted as scalars. */
SKR_V4_INLINE skr_v4i skr_v4i_fields_masked(const uint8_t *p, uint64_t bit, uint32_t w0,
                                            uint32_t w1, uint32_t w2, skr_v4i mask)
{
    const uint64_t bit2 = bit + w0 + w1;
    uint64_t v01, v23;
    __m128i t, u;

    memcpy(&v01, p + (bit >> 3), sizeof v01);
    memcpy(&v23, p + (bit2 >> 3), sizeof v23);
    v01 >>= bit & 7u;
    v23 >>= bit2 & 7u;
    t = _mm_set_epi64x((long long)v23, (long long)v01);
    u = _mm_set_epi64x((long long)(v23 >> w2), (long long)(v01 >> w0));
    t = _mm_castps_si128(
        _mm_shuffle_ps(_mm_castsi128_ps(t), _mm_castsi128_ps(u), _MM_SHUFFLE(2, 0, 2, 0)));
    return _mm_and_si128(_mm_shuffle_epi32(t, _MM_SHUFFLE(3, 1, 2, 0)), mask);
}

/* The residuals of one node of a track with width shifts (formats/pack.md
 * 2.1): fields of w_c = max(0, W - shift[c]) bits (w0, w1, w2 given, the
 * caller's scalars), each less 2^(w_c - 1) (0 when w_c = 0); 2^w_c comes
 * from a float's exponent. */
SKR_V4_INLINE skr_v4i skr_v4i_residuals_shifted(const uint8_t *p, uint64_t bit, uint32_t W,
                                                skr_v4i shift, uint32_t w0, uint32_t w1,
                                                uint32_t w2)
{
    __m128i w = _mm_sub_epi32(_mm_set1_epi32((int)W), shift);
    __m128i pow2;

    w = _mm_andnot_si128(_mm_cmpgt_epi32(_mm_setzero_si128(), w), w);
    pow2 = _mm_cvttps_epi32(
        _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(w, _mm_set1_epi32(127)), 23)));
    return _mm_sub_epi32(
        skr_v4i_fields_masked(p, bit, w0, w1, w2, _mm_sub_epi32(pow2, _mm_set1_epi32(1))),
        _mm_srli_epi32(pow2, 1));
}

SKR_V4_INLINE skr_v4i skr_v4i_load(const int32_t v[4])
{
    return _mm_loadu_si128((const __m128i *)(const void *)v);
}

SKR_V4_INLINE skr_v4i skr_v4i_set1(int32_t a)
{
    return _mm_set1_epi32(a);
}

SKR_V4_INLINE skr_v4i skr_v4i_add(skr_v4i a, skr_v4i b)
{
    return _mm_add_epi32(a, b);
}

SKR_V4_INLINE skr_v4i skr_v4i_sub(skr_v4i a, skr_v4i b)
{
    return _mm_sub_epi32(a, b);
}

/* floor(a / 2^g), g <= 5. */
SKR_V4_INLINE skr_v4i skr_v4i_floor_shift(skr_v4i a, uint32_t g)
{
    return _mm_sra_epi32(a, _mm_cvtsi32_si128((int)g));
}

/* a * k, |a * k| < 2^31. */
SKR_V4_INLINE skr_v4i skr_v4i_mul(skr_v4i a, uint32_t k)
{
    const __m128i kk = _mm_set1_epi32((int)k);
    const __m128i even = _mm_mul_epu32(a, kk);
    const __m128i odd = _mm_mul_epu32(_mm_srli_si128(a, 4), kk);
    return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                              _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}

/* Each lane c into 0 .. top[c]. */
SKR_V4_INLINE skr_v4i skr_v4i_clamp(skr_v4i a, skr_v4i t)
{
    const __m128i over = _mm_cmpgt_epi32(a, t);
    a = _mm_andnot_si128(_mm_srai_epi32(a, 31), a);
    return _mm_or_si128(_mm_andnot_si128(over, a), _mm_and_si128(over, t));
}

SKR_V4_INLINE skr_v4f skr_v4i_to_f(skr_v4i a)
{
    return _mm_cvtepi32_ps(a);
}

SKR_V4_INLINE skr_v4f skr_v4f_load(const float v[4])
{
    return _mm_loadu_ps(v);
}

SKR_V4_INLINE void skr_v4f_store(float v[4], skr_v4f a)
{
    _mm_storeu_ps(v, a);
}

/* Lanes 0 .. 2 only. */
SKR_V4_INLINE void skr_v4f_store3(float v[3], skr_v4f a)
{
    _mm_storel_pi((__m64 *)(void *)v, a);
    _mm_store_ss(v + 2, _mm_movehl_ps(a, a));
}

SKR_V4_INLINE skr_v4f skr_v4f_set1(float a)
{
    return _mm_set1_ps(a);
}

SKR_V4_INLINE skr_v4f skr_v4f_add(skr_v4f a, skr_v4f b)
{
    return _mm_add_ps(a, b);
}

SKR_V4_INLINE skr_v4f skr_v4f_sub(skr_v4f a, skr_v4f b)
{
    return _mm_sub_ps(a, b);
}

SKR_V4_INLINE skr_v4f skr_v4f_mul(skr_v4f a, skr_v4f b)
{
    return _mm_mul_ps(a, b);
}

SKR_V4_INLINE skr_v4f skr_v4f_div(skr_v4f a, skr_v4f b)
{
    return _mm_div_ps(a, b);
}

SKR_V4_INLINE skr_v4f skr_v4f_sqrt(skr_v4f a)
{
    return _mm_sqrt_ps(a);
}

SKR_V4_INLINE skr_v4m skr_v4f_lt(skr_v4f a, skr_v4f b)
{
    return _mm_cmplt_ps(a, b);
}

SKR_V4_INLINE skr_v4m skr_v4f_le(skr_v4f a, skr_v4f b)
{
    return _mm_cmple_ps(a, b);
}

/* m ? x : y per lane. */
SKR_V4_INLINE skr_v4f skr_v4f_sel(skr_v4m m, skr_v4f x, skr_v4f y)
{
    return _mm_or_ps(_mm_and_ps(m, x), _mm_andnot_ps(m, y));
}

SKR_V4_INLINE skr_v4m skr_v4m_and(skr_v4m a, skr_v4m b)
{
    return _mm_and_ps(a, b);
}

/* The lanes from four flags, each 0 or not. */
SKR_V4_INLINE skr_v4m skr_v4m_flags(const uint32_t f[4])
{
    const __m128i v = _mm_loadu_si128((const __m128i *)(const void *)f);
    return _mm_castsi128_ps(
        _mm_xor_si128(_mm_cmpeq_epi32(v, _mm_setzero_si128()), _mm_set1_epi32(-1)));
}

SKR_V4_INLINE int skr_v4m_any(skr_v4m m)
{
    return _mm_movemask_ps(m) != 0;
}

/* Rows to columns. */
SKR_V4_INLINE void skr_v4f_transpose(skr_v4f r[4])
{
    _MM_TRANSPOSE4_PS(r[0], r[1], r[2], r[3]);
}

#else /* plain C */

typedef struct skr_v4i {
    int32_t v[4];
} skr_v4i;
typedef struct skr_v4f {
    float v[4];
} skr_v4f;
typedef struct skr_v4m {
    uint32_t v[4];
} skr_v4m;

/* See the SSE2 versions. */
SKR_V4_INLINE skr_v4i skr_v4i_fields_masked(const uint8_t *p, uint64_t bit, uint32_t w0,
                                            uint32_t w1, uint32_t w2, skr_v4i mask)
{
    const uint64_t bit2 = bit + w0 + w1;
    uint64_t v01, v23;
    skr_v4i r;

    memcpy(&v01, p + (bit >> 3), sizeof v01);
    memcpy(&v23, p + (bit2 >> 3), sizeof v23);
    v01 >>= bit & 7u;
    v23 >>= bit2 & 7u;
    r.v[0] = (int32_t)(v01 & (uint32_t)mask.v[0]);
    r.v[1] = (int32_t)((v01 >> w0) & (uint32_t)mask.v[1]);
    r.v[2] = (int32_t)(v23 & (uint32_t)mask.v[2]);
    r.v[3] = (int32_t)((v23 >> w2) & (uint32_t)mask.v[3]);
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_residuals_shifted(const uint8_t *p, uint64_t bit, uint32_t W,
                                                skr_v4i shift, uint32_t w0, uint32_t w1,
                                                uint32_t w2)
{
    skr_v4i mask, r;
    int c;

    for (c = 0; c < 4; ++c) {
        const uint32_t w = W > (uint32_t)shift.v[c] ? W - (uint32_t)shift.v[c] : 0u;
        mask.v[c] = (int32_t)(((uint32_t)1 << w) - 1u);
    }
    r = skr_v4i_fields_masked(p, bit, w0, w1, w2, mask);
    for (c = 0; c < 4; ++c)
        r.v[c] -= (int32_t)(((uint32_t)mask.v[c] + 1u) >> 1);
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_load(const int32_t v[4])
{
    skr_v4i r;
    memcpy(r.v, v, sizeof r.v);
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_set1(int32_t a)
{
    skr_v4i r = {{a, a, a, a}};
    return r;
}

/* Every field of w bits: the masked read with one width. */
SKR_V4_INLINE skr_v4i skr_v4i_fields(const uint8_t *p, uint64_t bit, uint32_t w)
{
    return skr_v4i_fields_masked(p, bit, w, w, w, skr_v4i_set1((int32_t)(((uint32_t)1 << w) - 1u)));
}

#define SKR_V4_LANES(T, expr)                                                                      \
    do {                                                                                           \
        int c_;                                                                                    \
        for (c_ = 0; c_ < 4; ++c_)                                                                 \
            r.v[c_] = (T)(expr);                                                                   \
    } while (0)

SKR_V4_INLINE skr_v4i skr_v4i_add(skr_v4i a, skr_v4i b)
{
    skr_v4i r;
    SKR_V4_LANES(int32_t, (uint32_t)a.v[c_] + (uint32_t)b.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_sub(skr_v4i a, skr_v4i b)
{
    skr_v4i r;
    SKR_V4_LANES(int32_t, (uint32_t)a.v[c_] - (uint32_t)b.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_floor_shift(skr_v4i a, uint32_t g)
{
    const int32_t d = (int32_t)1 << g;
    skr_v4i r;
    SKR_V4_LANES(int32_t, a.v[c_] >= 0 ? a.v[c_] >> g : -((-a.v[c_] + d - 1) >> g));
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_mul(skr_v4i a, uint32_t k)
{
    skr_v4i r;
    SKR_V4_LANES(int32_t, a.v[c_] * (int32_t)k);
    return r;
}

SKR_V4_INLINE skr_v4i skr_v4i_clamp(skr_v4i a, skr_v4i top)
{
    skr_v4i r;
    SKR_V4_LANES(int32_t, a.v[c_] < 0 ? 0 : (a.v[c_] > top.v[c_] ? top.v[c_] : a.v[c_]));
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4i_to_f(skr_v4i a)
{
    skr_v4f r;
    SKR_V4_LANES(float, a.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4f_load(const float v[4])
{
    skr_v4f r;
    memcpy(r.v, v, sizeof r.v);
    return r;
}

SKR_V4_INLINE void skr_v4f_store(float v[4], skr_v4f a)
{
    memcpy(v, a.v, sizeof a.v);
}

SKR_V4_INLINE void skr_v4f_store3(float v[3], skr_v4f a)
{
    memcpy(v, a.v, 3 * sizeof a.v[0]);
}

SKR_V4_INLINE skr_v4f skr_v4f_set1(float a)
{
    skr_v4f r = {{a, a, a, a}};
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4f_add(skr_v4f a, skr_v4f b)
{
    skr_v4f r;
    SKR_V4_LANES(float, a.v[c_] + b.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4f_sub(skr_v4f a, skr_v4f b)
{
    skr_v4f r;
    SKR_V4_LANES(float, a.v[c_] - b.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4f_mul(skr_v4f a, skr_v4f b)
{
    skr_v4f r;
    SKR_V4_LANES(float, a.v[c_] * b.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4f_div(skr_v4f a, skr_v4f b)
{
    skr_v4f r;
    SKR_V4_LANES(float, a.v[c_] / b.v[c_]);
    return r;
}

/* Only called on lanes that a mask then keeps when they are >= 0. */
SKR_V4_INLINE skr_v4f skr_v4f_sqrt(skr_v4f a)
{
    skr_v4f r;
    SKR_V4_LANES(float, a.v[c_] >= 0.0f ? sqrtf(a.v[c_]) : 0.0f);
    return r;
}

SKR_V4_INLINE skr_v4m skr_v4f_lt(skr_v4f a, skr_v4f b)
{
    skr_v4m r;
    SKR_V4_LANES(uint32_t, a.v[c_] < b.v[c_] ? ~0u : 0u);
    return r;
}

SKR_V4_INLINE skr_v4m skr_v4f_le(skr_v4f a, skr_v4f b)
{
    skr_v4m r;
    SKR_V4_LANES(uint32_t, a.v[c_] <= b.v[c_] ? ~0u : 0u);
    return r;
}

SKR_V4_INLINE skr_v4f skr_v4f_sel(skr_v4m m, skr_v4f x, skr_v4f y)
{
    skr_v4f r;
    SKR_V4_LANES(float, m.v[c_] ? x.v[c_] : y.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4m skr_v4m_and(skr_v4m a, skr_v4m b)
{
    skr_v4m r;
    SKR_V4_LANES(uint32_t, a.v[c_] & b.v[c_]);
    return r;
}

SKR_V4_INLINE skr_v4m skr_v4m_flags(const uint32_t f[4])
{
    skr_v4m r;
    SKR_V4_LANES(uint32_t, f[c_] ? ~0u : 0u);
    return r;
}

SKR_V4_INLINE int skr_v4m_any(skr_v4m m)
{
    return (m.v[0] | m.v[1] | m.v[2] | m.v[3]) != 0;
}

SKR_V4_INLINE void skr_v4f_transpose(skr_v4f r[4])
{
    skr_v4f t[4];
    int i, j;

    for (i = 0; i < 4; ++i)
        for (j = 0; j < 4; ++j)
            t[i].v[j] = r[j].v[i];
    memcpy(r, t, sizeof t);
}

#undef SKR_V4_LANES

#endif

/* -x where m, else x. */
SKR_V4_INLINE skr_v4f skr_v4f_negate_where(skr_v4m m, skr_v4f x)
{
    return skr_v4f_sel(m, skr_v4f_sub(skr_v4f_set1(-0.0f), x), x);
}

#endif /* SKR_V4_H */
