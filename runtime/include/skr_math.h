/*
 * skr_math.h - the small vector, quaternion and matrix kit shared by the
 * runtime, the converter and the player, so that each convention lives in
 * one place:
 *   - quaternions are x, y, z, w (w the scalar part), unit length;
 *   - matrices are 4x4, column-major, 16 floats: m[col * 4 + row]; a point
 *     is a column vector, so a * b applies b first;
 *   - a transform composes as T * R * S.
 * All functions are pure; outputs may alias inputs unless noted.
 */
#ifndef SKR_MATH_H
#define SKR_MATH_H

#include "skr.h"

#ifdef __cplusplus
extern "C" {
#endif

void skr_quat_identity(float out[4]);
/* Unit length; a zero-length or non-finite quaternion becomes identity. */
void skr_quat_normalize(float out[4], const float q[4]);
/* As skr_quat_normalize, in single precision: the clip decoder's (and so
 * the clip encoder's) normalisation, cheaper by half. */
void skr_quat_normalize_f(float out[4], const float q[4]);
/* a * b: rotate by b, then by a. */
void skr_quat_mul(float out[4], const float a[4], const float b[4]);
void skr_quat_conjugate(float out[4], const float q[4]);
float skr_quat_dot(const float a[4], const float b[4]);
/* Spherical interpolation along the shortest arc (b is negated when
 * dot(a, b) < 0); t in [0, 1]. Falls back to nlerp when a and b are nearly
 * equal. Result is unit length. */
void skr_quat_slerp(float out[4], const float a[4], const float b[4], float t);
/* Normalised lerp along the shortest arc. */
void skr_quat_nlerp(float out[4], const float a[4], const float b[4], float t);
/* Rotate v by unit quaternion q. */
void skr_quat_rotate(float out[3], const float q[4], const float v[3]);
/* Angle in radians (0 .. pi) between two orientations. */
float skr_quat_angle(const float a[4], const float b[4]);

void skr_mat4_identity(float out[16]);
/* out = a * b. out must not alias a or b. */
void skr_mat4_mul(float out[16], const float a[16], const float b[16]);
/* General inverse; returns 0 (and writes identity) when m is singular. */
int skr_mat4_invert(float out[16], const float m[16]);
/* T * R * S. */
void skr_mat4_from_trs(float out[16], const float t[3], const float r[4], const float s[3]);
void skr_mat4_from_transform(float out[16], const skr_transform *x);
/* Split an affine matrix into T, R, S (positive scale, unless the matrix
 * mirrors, when scale.x is negative). */
void skr_mat4_to_trs(const float m[16], float t[3], float r[4], float s[3]);
void skr_mat4_transform_point(float out[3], const float m[16], const float p[3]);
/* Upper 3x3 only. */
void skr_mat4_transform_vector(float out[3], const float m[16], const float v[3]);

#ifdef __cplusplus
}
#endif

#endif /* SKR_MATH_H */
