/*
 * test_log_capture.h - a converter logger (skc_log.h) for tests: counts
 * each message id, keeps the last level and the last error's, warning's and note's text, and
 * prints every message ("   log ID: text"), leaving out the info ones
 * while quiet is set. Header-only, like test_check.h.
 *
 *   capture cap = {{0}};
 *   skc_logger log = {capture_fn, &cap};
 */
#ifndef TEST_LOG_CAPTURE_H
#define TEST_LOG_CAPTURE_H

#include <stdio.h>

#include "skc_log.h"

typedef struct capture {
    int count[1000];         /* messages seen, by id */
    int last_level;          /* the last message's skc_level */
    char last_error[1024];   /* the last error's text */
    char last_warning[1024]; /* the last warning's text */
    char last_info[1024];    /* the last note's text */
    int quiet;               /* 1: do not print info messages */
} capture;

static inline void capture_fn(void *user, skc_level level, skc_msg id, const char *file,
                              const char *message)
{
    (void)file;
    capture *c = user;
    if ((unsigned)id < 1000) {
        c->count[id]++;
    }
    c->last_level = level;
    char *last = level == SKC_LEVEL_ERROR     ? c->last_error
                 : level == SKC_LEVEL_WARNING ? c->last_warning
                                              : c->last_info;
    snprintf(last, sizeof(c->last_error), "%s", message);
    if (!c->quiet || level != SKC_LEVEL_INFO) {
        printf("   log %d: %s\n", (int)id, message);
    }
}

#endif /* TEST_LOG_CAPTURE_H */
