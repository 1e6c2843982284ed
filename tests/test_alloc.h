/*
 * test_alloc.h - a counting skr_allocator (skr.h) for tests and fuzz
 * targets: how many allocations succeeded, how many were freed, how many
 * are live, and how many bytes were asked for. Header-only, like
 * test_check.h.
 *
 *   test_alloc_counter c = {0};
 *   skr_allocator a = test_alloc_make(&c);
 *   desc.allocator = &a;    ... then check c.live == 0
 */
#ifndef TEST_ALLOC_H
#define TEST_ALLOC_H

#include <stddef.h>
#include <stdlib.h>

#include "skr.h"

typedef struct test_alloc_counter {
    int allocs, frees, live;
    size_t bytes;
} test_alloc_counter;

static inline void *test_alloc_count(size_t size, void *user)
{
    test_alloc_counter *c = (test_alloc_counter *)user;
    void *p = malloc(size);
    if (p) {
        ++c->allocs;
        ++c->live;
        c->bytes += size;
    }
    return p;
}

static inline void test_alloc_free(void *ptr, void *user)
{
    test_alloc_counter *c = (test_alloc_counter *)user;
    if (ptr) {
        ++c->frees;
        --c->live;
    }
    free(ptr);
}

static inline skr_allocator test_alloc_make(test_alloc_counter *c)
{
    skr_allocator a;
    a.alloc = test_alloc_count;
    a.free = test_alloc_free;
    a.user = c;
    return a;
}

#endif /* TEST_ALLOC_H */
