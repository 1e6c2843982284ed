/*
 * skc_parallel.h - the converter's one way to spread independent items over
 * the cores: a counter handing out item indices to a few threads, each with
 * its own state (a zstd context, say), the calling thread among them. What
 * each item produces goes to its own slot, so a result never depends on how
 * many threads there were or which took what (the pack's bytes are the same
 * on one core as on many).
 */
#ifndef SKC_PARALLEL_H
#define SKC_PARALLEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SKC_PARALLEL_MAX_THREADS 8

typedef struct skc_parallel_desc {
    size_t count; /* items 0 .. count - 1 */
    /* Threads wanted (0: one per core), at most max_threads (0:
     * SKC_PARALLEL_MAX_THREADS) and never more than count. */
    int threads;
    int max_threads;
    void *ctx;
    /* Once per thread before its first item (NULL: no state); a thread whose
     * begin returns NULL while begin is set takes no item and the run
     * fails. */
    void *(*begin)(void *ctx);
    void (*end)(void *ctx, void *state); /* once per thread after its last item; may be NULL */
    /* Item i, on some thread; 0, or -1 to fail the run (items not yet
     * handed out are not run). */
    int (*run)(void *ctx, void *state, size_t i);
} skc_parallel_desc;

/* Runs desc->run for every item (if none fails). Returns 0, or -1 when an
 * item or a thread's begin failed. Threads that cannot be started leave
 * their share to the others. */
int skc_parallel_run(const skc_parallel_desc *desc);

#ifdef __cplusplus
}
#endif

#endif /* SKC_PARALLEL_H */
