/*
 * test_check.h - what every test program shares: CHECK, its counters, the
 * summary line that ends a run, near-equality for floats, vectors and
 * rotations, and a fixed random sequence (tc_rand01). Header-only (static
 * functions) so each test stays one .c file.
 *
 *   CHECK(cond)                  counts a check; prints "FAIL FILE:LINE: cond"
 *   CHECK(cond, fmt, ...)        the same, followed by ": " and the message
 *
 * A failing check never stops the run. The message arguments are evaluated
 * only when the check fails, unless the file defines TEST_CHECK_VERBOSE
 * before including this header: then every passing check prints
 * "ok:   message" too (a check without a message prints its condition).
 *
 * main() ends with `return tc_summary("test_name");`: it prints
 * "test_name: N passed, N failed" and returns the exit status (0 or 1).
 */
#ifndef TEST_CHECK_H
#define TEST_CHECK_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int tc_checks;   /* checks run */
static int tc_failures; /* checks that failed */

#ifdef TEST_CHECK_VERBOSE
#define TC_PASSED_(cond, ...)                                                                      \
    do {                                                                                           \
        printf("ok:   ");                                                                          \
        printf(__VA_ARGS__);                                                                       \
        printf("\n");                                                                              \
    } while (0)
#else
#define TC_PASSED_(cond, ...) ((void)0)
#endif

#define TC_CHECK_MSG_(cond, ...)                                                                   \
    do {                                                                                           \
        ++tc_checks;                                                                               \
        if (cond) {                                                                                \
            TC_PASSED_(cond, __VA_ARGS__);                                                         \
        } else {                                                                                   \
            ++tc_failures;                                                                         \
            printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                                 \
            printf(__VA_ARGS__);                                                                   \
            printf("\n");                                                                          \
            fflush(stdout);                                                                        \
        }                                                                                          \
    } while (0)

#define TC_CHECK_EXPR_(cond)                                                                       \
    do {                                                                                           \
        ++tc_checks;                                                                               \
        if (cond) {                                                                                \
            TC_PASSED_(cond, "%s", #cond);                                                         \
        } else {                                                                                   \
            ++tc_failures;                                                                         \
            printf("FAIL %s:%d: %s\n", __FILE__, __LINE__, #cond);                                 \
            fflush(stdout);                                                                        \
        }                                                                                          \
    } while (0)

/* CHECK(cond) or CHECK(cond, fmt, ...): the argument count picks the form
 * (up to 31 message arguments). */
#define TC_PICK_(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15, _16, _17, _18,  \
                 _19, _20, _21, _22, _23, _24, _25, _26, _27, _28, _29, _30, _31, _32, _33, name,  \
                 ...)                                                                              \
    name
#define CHECK(...)                                                                                 \
    TC_PICK_(__VA_ARGS__, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_,              \
             TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_,            \
             TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_,            \
             TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_,            \
             TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_,            \
             TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_,            \
             TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_MSG_, TC_CHECK_EXPR_, tc_no_arguments_)        \
    (__VA_ARGS__)

/* The line that ends a run; returns the exit status. */
static inline int tc_summary(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, tc_checks - tc_failures, tc_failures);
    return tc_failures ? 1 : 0;
}

/* ---- near-equality --------------------------------------------------------- */

/* A fixed sequence of floats in [0, 1) (a linear congruential generator
 * seeded with 12345), the same in every run of a test. */
static inline float tc_rand01(void)
{
    static uint32_t state = 12345u;
    state = state * 1664525u + 1013904223u;
    return (float)(state >> 8) / 16777216.0f;
}

static inline int near(float a, float b, float tol)
{
    return fabsf(a - b) <= tol;
}

static inline int vec_near(const float *a, const float *b, int n, float tol)
{
    for (int i = 0; i < n; ++i) {
        if (!near(a[i], b[i], tol)) {
            return 0;
        }
    }
    return 1;
}

static inline int near3(const float a[3], float x, float y, float z, float tol)
{
    return near(a[0], x, tol) && near(a[1], y, tol) && near(a[2], z, tol);
}

/* The same rotation: q or -q (both unit). */
static inline int quat_same(const float a[4], const float b[4], float tol)
{
    const float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    return fabsf(fabsf(d) - 1.0f) <= tol;
}

/* tc_track_samples_are: the samples of a loaded pack's track are exactly
 * the given floats (test_track_samples.h; needs skr.h before this header). */
#ifdef SKR_H
#include "test_track_samples.h"
#endif

#endif /* TEST_CHECK_H */
