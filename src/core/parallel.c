/* ridefrf — work pool on POSIX threads (parallel.h).
 *
 * One mutex guards the run's state: the next index to hand out, the lowest
 * failed index, the number of workers still busy and a generation counter
 * that wakes the workers for a new run (a worker sleeps until the
 * generation differs from the last one it worked on, so no wake-up is
 * lost). Indices are taken one at a time under the mutex: the pool is
 * meant for jobs of a millisecond or more (a curve, a fit, a rig run). */
#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>
#include "ridefrf/parallel.h"

struct rf_parallel {
    unsigned nthreads;
    pthread_t *workers;          /* nthreads − 1 */
    pthread_mutex_t mu;
    pthread_cond_t wake, done;
    unsigned long generation;    /* one per run */
    int quit;
    /* the current run */
    rf_parallel_fn fn;
    void *ctx;
    size_t njobs, next, failed;
    unsigned busy;               /* workers not yet through this run */
};

typedef struct {
    rf_parallel *pool;
    unsigned thread;
} worker_arg;

/* Take and run jobs until none is left; called with the mutex held,
 * returns with it held. */
static void drain(rf_parallel *p, unsigned thread)
{
    while (p->next < p->njobs) {
        size_t i = p->next++;
        int r;
        pthread_mutex_unlock(&p->mu);
        r = p->fn(p->ctx, i, thread);
        pthread_mutex_lock(&p->mu);
        if (r != 0 && i < p->failed) p->failed = i;
    }
}

static void *worker(void *arg)
{
    worker_arg *w = arg;
    rf_parallel *p = w->pool;
    unsigned thread = w->thread;
    unsigned long seen = 0;
    free(w);
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->quit && p->generation == seen) pthread_cond_wait(&p->wake, &p->mu);
        if (p->quit) break;
        seen = p->generation;
        drain(p, thread);
        if (--p->busy == 0) pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

unsigned rf_parallel_ncores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1) return 1;
    return n > RF_PARALLEL_MAX_THREADS ? RF_PARALLEL_MAX_THREADS : (unsigned)n;
}

static void stop_workers(rf_parallel *p, unsigned started)
{
    unsigned t;
    pthread_mutex_lock(&p->mu);
    p->quit = 1;
    pthread_cond_broadcast(&p->wake);
    pthread_mutex_unlock(&p->mu);
    for (t = 0; t < started; t++) pthread_join(p->workers[t], NULL);
}

rf_parallel *rf_parallel_alloc(unsigned nthreads)
{
    rf_parallel *p;
    unsigned t;
    if (nthreads == 0) nthreads = rf_parallel_ncores();
    if (nthreads > RF_PARALLEL_MAX_THREADS) nthreads = RF_PARALLEL_MAX_THREADS;
    p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->nthreads = nthreads;
    if (nthreads > 1 && !(p->workers = calloc(nthreads - 1, sizeof *p->workers))) {
        free(p);
        return NULL;
    }
    if (pthread_mutex_init(&p->mu, NULL) != 0) goto fail_mem;
    if (pthread_cond_init(&p->wake, NULL) != 0) goto fail_mutex;
    if (pthread_cond_init(&p->done, NULL) != 0) goto fail_wake;
    for (t = 0; t + 1 < nthreads; t++) {
        worker_arg *w = malloc(sizeof *w);
        if (w) {
            w->pool = p;
            w->thread = t + 1;
        }
        if (!w || pthread_create(&p->workers[t], NULL, worker, w) != 0) {
            free(w);
            stop_workers(p, t);
            pthread_cond_destroy(&p->done);
            goto fail_wake;
        }
    }
    return p;
fail_wake:
    pthread_cond_destroy(&p->wake);
fail_mutex:
    pthread_mutex_destroy(&p->mu);
fail_mem:
    free(p->workers);
    free(p);
    return NULL;
}

void rf_parallel_free(rf_parallel *p)
{
    if (!p) return;
    stop_workers(p, p->nthreads - 1);
    pthread_cond_destroy(&p->done);
    pthread_cond_destroy(&p->wake);
    pthread_mutex_destroy(&p->mu);
    free(p->workers);
    free(p);
}

unsigned rf_parallel_threads(const rf_parallel *p)
{
    return p ? p->nthreads : 1;
}

size_t rf_parallel_run(rf_parallel *p, size_t njobs, rf_parallel_fn fn, void *ctx)
{
    size_t failed;
    if (njobs == 0 || !fn) return njobs;
    if (!p || p->nthreads == 1) {
        size_t i;
        failed = njobs;
        for (i = 0; i < njobs; i++)
            if (fn(ctx, i, 0) != 0 && failed == njobs) failed = i;
        return failed;
    }
    pthread_mutex_lock(&p->mu);
    p->fn = fn;
    p->ctx = ctx;
    p->njobs = njobs;
    p->next = 0;
    p->failed = njobs;
    p->busy = p->nthreads - 1;
    p->generation++;
    pthread_cond_broadcast(&p->wake);
    drain(p, 0);
    while (p->busy > 0) pthread_cond_wait(&p->done, &p->mu);
    failed = p->failed;
    pthread_mutex_unlock(&p->mu);
    return failed;
}
