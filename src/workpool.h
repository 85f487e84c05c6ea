/* workpool.h - a pool of worker threads for the analyses' independent items
 * (analysis.c, dsp): started at the first job that wants it, kept until
 * workpool_stop (analysis_cleanup).  A job's items are claimed by
 * whichever thread comes first; worker w (0 the calling thread) uses the
 * buffers of index w, so who computes which item changes no result.
 * Internal to the numerical modules: never prints, never fails (a pool that
 * cannot start runs the job on the calling thread). */
#ifndef WORKPOOL_H
#define WORKPOOL_H

#include <stddef.h>

#define THREADS_MAX 64

typedef void (*job_fn)(void *ctx, size_t item, int worker);

/* Run fn(ctx, item, worker) for item 0 .. items-1 on nt threads. */
void workpool_run(int nt, size_t items, job_fn fn, void *ctx);

/* The threads a job of this much work gets: 1 below a threshold where
 * waking the others would cost more than it saves, else analysis_threads(). */
int workpool_threads_for(size_t work);

/* Stop the workers (they start again at the next job that wants them). */
void workpool_stop(void);

#endif
