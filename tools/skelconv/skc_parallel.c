/*
 * skc_parallel.c - independent items over the cores (skc_parallel.h).
 */
#define _POSIX_C_SOURCE 200809L

#include "skc_parallel.h"

#include <pthread.h>
#include <unistd.h>

typedef struct parallel_job {
    const skc_parallel_desc *desc;
    size_t next;
    int failed;
    pthread_mutex_t lock;
} parallel_job;

static void job_fail(parallel_job *job)
{
    pthread_mutex_lock(&job->lock);
    job->failed = 1;
    pthread_mutex_unlock(&job->lock);
}

static void *parallel_worker(void *arg)
{
    parallel_job *job = arg;
    const skc_parallel_desc *d = job->desc;
    void *state = d->begin ? d->begin(d->ctx) : NULL;
    if (d->begin && !state) {
        job_fail(job);
        return NULL;
    }
    for (;;) {
        pthread_mutex_lock(&job->lock);
        const size_t i = job->next < d->count && !job->failed ? job->next++ : d->count;
        pthread_mutex_unlock(&job->lock);
        if (i >= d->count) {
            break;
        }
        if (d->run(d->ctx, state, i) != 0) {
            job_fail(job);
        }
    }
    if (d->end) {
        d->end(d->ctx, state);
    }
    return NULL;
}

int skc_parallel_run(const skc_parallel_desc *desc)
{
    if (!desc || !desc->run) {
        return -1;
    }
    if (desc->count == 0) {
        return 0;
    }
    const size_t most = desc->max_threads > 0 && desc->max_threads < SKC_PARALLEL_MAX_THREADS
                            ? (size_t)desc->max_threads
                            : SKC_PARALLEL_MAX_THREADS;
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    size_t want = desc->threads > 0 ? (size_t)desc->threads : (cores > 0 ? (size_t)cores : 1);
    if (want > most) {
        want = most;
    }
    if (want > desc->count) {
        want = desc->count;
    }
    parallel_job job;
    job.desc = desc;
    job.next = 0;
    job.failed = 0;
    pthread_mutex_init(&job.lock, NULL);
    pthread_t tid[SKC_PARALLEL_MAX_THREADS];
    size_t started = 0;
    for (size_t i = 1; i < want; ++i) {
        if (pthread_create(&tid[started], NULL, parallel_worker, &job) == 0) {
            ++started;
        }
    }
    parallel_worker(&job);
    for (size_t i = 0; i < started; ++i) {
        pthread_join(tid[i], NULL);
    }
    pthread_mutex_destroy(&job.lock);
    return job.failed ? -1 : 0;
}
