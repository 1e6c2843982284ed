/*
 * skr_quat_inline.h - the float quaternion steps a sampler runs for every
 * rotation track, as inline functions (a call each was a fifth of the time
 * spent sampling compressed clips). skr_math.c's exported
 * skr_quat_normalize_f and skr_quat_mul are these same functions, so the
 * converter's encoder, which calls the exported ones to measure its error
 * the way the runtime decodes, runs the same operations.
 */
#ifndef SKR_QUAT_INLINE_H
#define SKR_QUAT_INLINE_H

#include <math.h>

#if defined(__GNUC__) || defined(__clang__)
#define SKR_QUAT_INLINE static inline __attribute__((always_inline))
#else
#define SKR_QUAT_INLINE static inline
#endif

/* q / |q|; the identity for a zero, infinite or NaN q. out may alias q. */
SKR_QUAT_INLINE void skr_quat_normalize_fi(float out[4], const float q[4])
{
    const float len2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    float inv;

    if (!(len2 > 0.0f) || !isfinite(len2)) {
        out[0] = 0.0f;
        out[1] = 0.0f;
        out[2] = 0.0f;
        out[3] = 1.0f;
        return;
    }
    inv = 1.0f / sqrtf(len2);
    out[0] = q[0] * inv;
    out[1] = q[1] * inv;
    out[2] = q[2] * inv;
    out[3] = q[3] * inv;
}

/* a * b (apply b, then a). out may alias a or b. */
SKR_QUAT_INLINE void skr_quat_mul_i(float out[4], const float a[4], const float b[4])
{
    const float ax = a[0], ay = a[1], az = a[2], aw = a[3];
    const float bx = b[0], by = b[1], bz = b[2], bw = b[3];

    out[0] = aw * bx + ax * bw + ay * bz - az * by;
    out[1] = aw * by - ax * bz + ay * bw + az * bx;
    out[2] = aw * bz + ax * by - ay * bx + az * bw;
    out[3] = aw * bw - ax * bx - ay * by - az * bz;
}

#endif /* SKR_QUAT_INLINE_H */
