/*
 * skr_skin_internal.h - not part of the runtime's API and not installed:
 * lets tests (and the bench) run one particular CPU skinning
 * implementation, so that every one of them is checked on a machine that
 * has them all. skr_skin_job_run() is skr_skin_job_run_impl() with
 * SKR_SKIN_IMPL_AUTO.
 */
#ifndef SKR_SKIN_INTERNAL_H
#define SKR_SKIN_INTERNAL_H

#include "skr_pose.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum skr_skin_impl {
    SKR_SKIN_IMPL_AUTO = 0,     /* the best this build and CPU have */
    SKR_SKIN_IMPL_PORTABLE = 1, /* portable C, one vertex at a time */
    SKR_SKIN_IMPL_AVX2 = 2,     /* AVX2+FMA batches of 8, the rest portable */
    SKR_SKIN_IMPL_AVX512 = 3,   /* AVX-512 batches of 16, then AVX2 batches of
                                   8, the rest portable */
    SKR_SKIN_IMPL_COUNT
} skr_skin_impl;

/* 1 if impl can run in this build on this CPU (AUTO and PORTABLE always
 * can), else 0. */
int skr_skin_impl_available(skr_skin_impl impl);

/* The implementation AUTO picks here; never AUTO. */
skr_skin_impl skr_skin_impl_best(void);

/* A fixed name for impl ("portable", "avx2", "avx512", "auto"). */
const char *skr_skin_impl_name(skr_skin_impl impl);

/* skr_skin_job_run() with the implementation chosen by the caller.
 * SKR_ERR_INVALID_ARGUMENT as skr_skin_job_run(), and also when impl is not
 * a skr_skin_impl or not available (nothing is written then). */
skr_result skr_skin_job_run_impl(const skr_skin_job *job, skr_skin_impl impl);

#ifdef __cplusplus
}
#endif

#endif /* SKR_SKIN_INTERNAL_H */
