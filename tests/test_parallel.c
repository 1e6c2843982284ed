/*
 * test_parallel.c - skc_parallel_run (tools/skelconv/skc_parallel.c): every
 * item runs once, on one thread or several, each thread's state begins and
 * ends once; a failing item or a thread that cannot begin fails the run.
 */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "skc_parallel.h"
#include "test_check.h"

enum { ITEMS = 1000 };

typedef struct counts {
    int ran[ITEMS];
    int begun, ended, fail_at, refuse_begin;
    pthread_mutex_t lock;
} counts;

static void *begin(void *ctx)
{
    counts *c = ctx;
    pthread_mutex_lock(&c->lock);
    const int refuse = c->refuse_begin;
    ++c->begun;
    pthread_mutex_unlock(&c->lock);
    return refuse ? NULL : malloc(1);
}

static void end(void *ctx, void *state)
{
    counts *c = ctx;
    pthread_mutex_lock(&c->lock);
    ++c->ended;
    pthread_mutex_unlock(&c->lock);
    free(state);
}

static int run(void *ctx, void *state, size_t i)
{
    counts *c = ctx;
    if (!state) {
        return -1;
    }
    c->ran[i]++; /* each item is its own slot */
    return (int)i == c->fail_at ? -1 : 0;
}

static int run_all(int threads, int fail_at, int refuse_begin, counts *c)
{
    memset(c->ran, 0, sizeof(c->ran));
    c->begun = c->ended = 0;
    c->fail_at = fail_at;
    c->refuse_begin = refuse_begin;
    skc_parallel_desc d;
    memset(&d, 0, sizeof(d));
    d.count = ITEMS;
    d.threads = threads;
    d.ctx = c;
    d.begin = begin;
    d.end = end;
    d.run = run;
    return skc_parallel_run(&d);
}

int main(void)
{
    counts c;
    pthread_mutex_init(&c.lock, NULL);
    static const int threads[] = {1, 2, 4, 0};
    for (size_t k = 0; k < sizeof(threads) / sizeof(threads[0]); ++k) {
        CHECK(run_all(threads[k], -1, 0, &c) == 0, "%d threads: the run succeeds", threads[k]);
        int once = 1;
        for (int i = 0; i < ITEMS; ++i) {
            once &= c.ran[i] == 1;
        }
        CHECK(once, "%d threads: every item ran exactly once", threads[k]);
        CHECK(c.begun == c.ended && c.begun >= 1 && c.begun <= SKC_PARALLEL_MAX_THREADS &&
                  (threads[k] == 0 || c.begun <= threads[k]),
              "%d threads: %d states begun, %d ended", threads[k], c.begun, c.ended);
    }
    CHECK(run_all(4, 500, 0, &c) == -1, "a failing item fails the run");
    CHECK(run_all(2, -1, 1, &c) == -1 && c.ended == 0,
          "a thread that cannot begin fails the run (and ends nothing)");
    skc_parallel_desc none;
    memset(&none, 0, sizeof(none));
    none.run = run;
    CHECK(skc_parallel_run(&none) == 0, "no items: nothing runs");
    CHECK(skc_parallel_run(NULL) == -1, "no desc: refused");
    pthread_mutex_destroy(&c.lock);
    return tc_summary("test_parallel");
}
