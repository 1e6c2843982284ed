/*
 * fuzz_check.h - what the fuzz targets share: the libFuzzer entry point's
 * declaration, a check that aborts, so libFuzzer (or the replay driver, or
 * a sanitizer) reports the input that broke a promise of the headers, and
 * a finiteness test for what they sample.
 *
 * A target must never abort on bad input; it aborts only when the library
 * breaks its own contract (a crash-worthy bug).
 */
#ifndef FUZZ_CHECK_H
#define FUZZ_CHECK_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#ifdef __cplusplus
extern "C" {
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The target's name, for the replay driver's messages. */
extern const char *const fuzz_target_name;

#ifdef __cplusplus
}
#endif

#define FUZZ_CHECK(cond)                                                                           \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "%s:%d: %s: contract broken: %s\n", __FILE__, __LINE__,                \
                    fuzz_target_name, #cond);                                                      \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

/* Whether the n floats at v are all finite. */
static inline int fuzz_finite(const float *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i]))
            return 0;
    }
    return 1;
}

#endif /* FUZZ_CHECK_H */
