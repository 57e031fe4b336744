/* The work pool (parallel.h): every job runs exactly once, on a thread
 * number below T, results by index equal a one-thread run's; the lowest
 * failing index is reported for every T; pools are reused across runs;
 * T = 1, a NULL pool and zero jobs; jobs really overlap when T > 1. */
#include <math.h>
#include <pthread.h>
#include <string.h>
#include "check.h"
#include "ridefrf/parallel.h"

#define NJOBS 5000

typedef struct {
    int runs[NJOBS];            /* how often each job ran */
    double out[NJOBS];          /* its result */
    unsigned max_thread;
    pthread_mutex_t mu;
    size_t fail_from;           /* jobs >= this fail, and multiples of 7 above it */
} ctx_t;

/* some arithmetic whose result depends only on the index */
static double work(size_t i)
{
    double x = (double)i * 0.001 + 0.5, s = 0;
    int k;
    for (k = 1; k < 200; k++) s += sin(x * k) / k;
    return s;
}

static int job(void *arg, size_t i, unsigned thread)
{
    ctx_t *c = arg;
    c->out[i] = work(i);
    pthread_mutex_lock(&c->mu);
    c->runs[i]++;
    if (thread > c->max_thread) c->max_thread = thread;
    pthread_mutex_unlock(&c->mu);
    return i >= c->fail_from && i % 7 == 3;
}

/* jobs that wait for each other: only possible when they overlap */
typedef struct {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int arrived;
} meet_t;

static int meet(void *arg, size_t i, unsigned thread)
{
    meet_t *m = arg;
    int ok;
    (void)i; (void)thread;
    pthread_mutex_lock(&m->mu);
    m->arrived++;
    pthread_cond_broadcast(&m->cv);
    while (m->arrived < 2) pthread_cond_wait(&m->cv, &m->mu);   /* both jobs at once */
    ok = m->arrived >= 2;
    pthread_mutex_unlock(&m->mu);
    return !ok;
}

int main(void)
{
    static ctx_t ref, c;
    static const unsigned ts[] = {1, 2, 3, 8, 33};
    size_t i, t, r;
    memset(&ref, 0, sizeof ref);
    pthread_mutex_init(&ref.mu, NULL);
    ref.fail_from = NJOBS;
    CHECK(rf_parallel_run(NULL, NJOBS, job, &ref) == NJOBS);   /* NULL pool: caller's thread */
    CHECK(ref.max_thread == 0);
    {
        int once = 1;
        for (i = 0; i < NJOBS; i++) once &= ref.runs[i] == 1;
        CHECK(once);
    }
    CHECK_CLOSE(ref.out[17], work(17), 0, 0);

    for (t = 0; t < sizeof ts / sizeof ts[0]; t++) {
        rf_parallel *p = rf_parallel_alloc(ts[t]);
        int same = 1, once = 1;
        CHECK(p != NULL);
        if (!p) continue;
        CHECK(rf_parallel_threads(p) == ts[t]);
        for (r = 0; r < 3; r++) {   /* the pool reused */
            memset(c.runs, 0, sizeof c.runs);
            memset(c.out, 0, sizeof c.out);
            c.max_thread = 0;
            pthread_mutex_init(&c.mu, NULL);
            c.fail_from = r == 0 ? NJOBS : r == 1 ? 2000 : 0;
            i = rf_parallel_run(p, NJOBS, job, &c);
            /* the lowest failing index, whichever thread got there first */
            if (r == 0) CHECK(i == NJOBS);
            if (r == 1) {
                size_t want = 2000;
                while (want % 7 != 3) want++;
                CHECK(i == want);
            }
            if (r == 2) CHECK(i == 3);
            for (i = 0; i < NJOBS; i++) {
                if (c.runs[i] != 1) once = 0;
                if (memcmp(&c.out[i], &ref.out[i], sizeof c.out[i]) != 0) same = 0;
            }
            CHECK(c.max_thread < ts[t]);
            pthread_mutex_destroy(&c.mu);
        }
        CHECK(once);
        CHECK(same);
        CHECK(rf_parallel_run(p, 0, job, &c) == 0);   /* no jobs */
        CHECK(rf_parallel_run(p, 1, job, &ref) == 1);
        if (ts[t] >= 2) {   /* two jobs that need each other: run concurrently */
            meet_t m;
            pthread_mutex_init(&m.mu, NULL);
            pthread_cond_init(&m.cv, NULL);
            m.arrived = 0;
            CHECK(rf_parallel_run(p, 2, meet, &m) == 2);
            pthread_cond_destroy(&m.cv);
            pthread_mutex_destroy(&m.mu);
        }
        rf_parallel_free(p);
    }
    {   /* 0 threads: the number of cores; more than the maximum: the maximum */
        rf_parallel *p = rf_parallel_alloc(0);
        CHECK(p && rf_parallel_threads(p) == rf_parallel_ncores());
        rf_parallel_free(p);
        CHECK(rf_parallel_ncores() >= 1);
        p = rf_parallel_alloc(RF_PARALLEL_MAX_THREADS + 5);
        CHECK(p && rf_parallel_threads(p) == RF_PARALLEL_MAX_THREADS);
        rf_parallel_free(p);
        rf_parallel_free(NULL);
        CHECK(rf_parallel_threads(NULL) == 1);
    }
    return check_summary();
}
