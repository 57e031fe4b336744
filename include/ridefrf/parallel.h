/* ridefrf — a small work pool on POSIX threads: N independent jobs on T
 * threads, for work a user waits on (sweep curves; diagnosis candidates
 * and rig runs).
 *
 * A job is fn(ctx, index, thread): index is the job's number, 0..njobs−1,
 * thread the number of the thread running it, 0..T−1 (0 is the caller's
 * own thread), so that a job can use a workspace allocated per thread
 * beforehand (ws[thread]) and write its results by index (out[index]).
 * Jobs are handed out in increasing index order, any job to any thread,
 * so a job must not depend on another's result or on which thread runs
 * it: then what the caller does with out[0..njobs) afterwards is the same
 * for every T, byte for byte. Jobs run concurrently: whatever they share
 * must be read-only (a model, a grid, a sweep) or their own.
 *
 * Typical use, with a workspace per thread:
 *
 *     rf_parallel *pool = rf_parallel_alloc(nthreads);   // once
 *     for (t = 0; t < rf_parallel_threads(pool); t++) ws[t] = rf_frf_alloc(sys);
 *     failed = rf_parallel_run(pool, njobs, job, &ctx);   // as often as needed
 *     if (failed < njobs) ... the lowest index whose job returned non-zero
 *     rf_parallel_free(pool);
 *
 * The pool keeps its T − 1 worker threads between runs (started by
 * rf_parallel_alloc, asleep on a condition variable in between, joined by
 * rf_parallel_free). One pool serves one caller at a time: rf_parallel_run
 * is not reentrant (a job must not call it on its own pool). With T = 1
 * there are no worker threads and jobs run in index order on the caller's
 * thread. Nothing is allocated per run or per job. Link with -pthread. */
#ifndef RIDEFRF_PARALLEL_H
#define RIDEFRF_PARALLEL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RF_PARALLEL_MAX_THREADS 256   /* more threads than this are taken as this */

typedef struct rf_parallel rf_parallel;

/* A job: returns 0 on success, anything else on failure (the value is the
 * job's business; rf_parallel_run reports only which index failed). */
typedef int (*rf_parallel_fn)(void *ctx, size_t index, unsigned thread);

/* A pool of nthreads threads (the caller's and nthreads − 1 workers);
 * nthreads 0 means rf_parallel_ncores(), and more than
 * RF_PARALLEL_MAX_THREADS means that many. NULL if memory or a thread
 * could not be had (nothing left running). */
rf_parallel *rf_parallel_alloc(unsigned nthreads);

/* Stop and join the workers, free the pool. NULL is accepted. */
void rf_parallel_free(rf_parallel *pool);

/* The pool's thread count T (1 for a NULL pool). */
unsigned rf_parallel_threads(const rf_parallel *pool);

/* Run fn(ctx, i, thread) for every i in 0..njobs−1 and wait for all of
 * them. Every job runs, even after one has failed. Returns njobs when all
 * returned 0, else the lowest index whose job returned non-zero (the same
 * index for every T). A NULL pool runs the jobs on the caller's thread. */
size_t rf_parallel_run(rf_parallel *pool, size_t njobs, rf_parallel_fn fn, void *ctx);

/* The number of processors online (sysconf _SC_NPROCESSORS_ONLN), at
 * least 1. */
unsigned rf_parallel_ncores(void);

#ifdef __cplusplus
}
#endif

#endif
