/* workpool.c - the analyses' pool of POSIX threads (see workpool.h). */
#define _GNU_SOURCE             /* sched_getaffinity */
#include "analysis.h"
#include "workpool.h"

#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sched.h>
#endif


/* Work (samples transformed or output taps) below which a call stays on
 * one thread: waking the others would cost more than it saves. */
#define PARALLEL_MIN_WORK 65536

/* OMP_NUM_THREADS when it is set to a positive number (the first of a
 * list), else the CPUs this process may run on; read once. */
int analysis_threads(void)
{
    static int count;
    if (count)
        return count;
    long n = 0;
    const char *env = getenv("OMP_NUM_THREADS");
    if (env) {
        char *end;
        n = strtol(env, &end, 10);
        if (end == env || n < 1)
            n = 0;
    }
#ifdef __linux__
    cpu_set_t set;
    if (!n && sched_getaffinity(0, sizeof set, &set) == 0)
        n = CPU_COUNT(&set);
#endif
    if (!n)
        n = sysconf(_SC_NPROCESSORS_ONLN);
    count = n < 1 ? 1 : n > THREADS_MAX ? THREADS_MAX : (int)n;
    return count;
}

/* A pool of workers (started at the first call that wants them, kept until
 * analysis_cleanup) that share a job's items with the calling thread:
 * runs of items are claimed by whoever comes first, by an atomic counter,
 * and the items are independent, so who computes which changes nothing.
 * A job waits only for the workers that joined it, not for those that had
 * no CPU to wake up on: on a busy machine a job falls back to the calling
 * thread's speed instead of waiting a scheduler slice for every job (a
 * fork-join team, OpenMP's, waits for all its threads at every join: with
 * two CPU-bound processes beside it on a 2-CPU VM, a 0.6 ms STFT took
 * 12 ms and a 0.45 ms spectrum 24 ms; this pool, 0.6 and 0.45).  Worker
 * w (0 the calling thread) uses the buffers of index w. */

static struct {
    pthread_mutex_t mu;
    pthread_cond_t wake, done;
    int started;                /* workers 1 .. started run */
    pthread_t tid[THREADS_MAX];
    unsigned long gen;          /* the job's number */
    int open;                   /* the job takes workers */
    int width;                  /* workers below it may join */
    atomic_int active;          /* workers in the job (changed under mu) */
    int stop;
    job_fn fn;
    void *ctx;
    size_t items;
    atomic_size_t next;         /* the next item to claim */
    atomic_ulong posted;        /* gen, for the workers spinning */
    int forked_handler;
} pool = {.mu = PTHREAD_MUTEX_INITIALIZER, .wake = PTHREAD_COND_INITIALIZER,
          .done = PTHREAD_COND_INITIALIZER};

/* Claim and run items until none is left: runs of consecutive items, each
 * a 2 width-th of what remains (so that each thread works along the
 * arrays, and the last items still balance). */
static void pool_items(job_fn fn, void *ctx, size_t items, int width, int worker)
{
    size_t cur = atomic_load_explicit(&pool.next, memory_order_relaxed);
    while (cur < items) {
        size_t take = (items - cur) / (2 * (size_t)width);
        take = take < 1 ? 1 : take;
        if (!atomic_compare_exchange_weak_explicit(&pool.next, &cur, cur + take, memory_order_relaxed,
                                                   memory_order_relaxed))
            continue;           /* cur is the counter's value now */
        for (size_t i = cur; i < cur + take; i++)
            fn(ctx, i, worker);
        cur = atomic_load_explicit(&pool.next, memory_order_relaxed);
    }
}

/* How long a worker stays awake after a job, watching for the next: an
 * analysis is often several jobs in a row, and waking a sleeping thread
 * costs tens of microseconds. */
#define SPIN_NS 300000L

static void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

static long now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long)t.tv_sec * 1000000000L + t.tv_nsec;
}

static void spin_for_job(unsigned long seen)
{
    const long until = now_ns() + SPIN_NS;
    do {
        for (int k = 0; k < 64; k++) {
            if (atomic_load_explicit(&pool.posted, memory_order_relaxed) != seen)
                return;
            cpu_relax();
        }
    } while (now_ns() < until);
}

static void *pool_worker(void *arg)
{
    const int id = (int)(intptr_t)arg;
    unsigned long seen = 0;
    pthread_mutex_lock(&pool.mu);
    for (;;) {
        if (!pool.stop && !(pool.open && pool.gen != seen && id < pool.width)) {
            pthread_mutex_unlock(&pool.mu);
            spin_for_job(seen);
            pthread_mutex_lock(&pool.mu);
        }
        while (!pool.stop && !(pool.open && pool.gen != seen && id < pool.width))
            pthread_cond_wait(&pool.wake, &pool.mu);
        if (pool.stop)
            break;
        seen = pool.gen;
        atomic_fetch_add_explicit(&pool.active, 1, memory_order_relaxed);
        job_fn fn = pool.fn;
        void *ctx = pool.ctx;
        size_t items = pool.items;
        int width = pool.width;
        pthread_mutex_unlock(&pool.mu);
        pool_items(fn, ctx, items, width, id);
        pthread_mutex_lock(&pool.mu);
        if (atomic_fetch_sub_explicit(&pool.active, 1, memory_order_release) == 1)
            pthread_cond_signal(&pool.done);
    }
    pthread_mutex_unlock(&pool.mu);
    return NULL;
}

/* In a child of fork() only the forking thread exists. */
static void pool_after_fork(void)
{
    pthread_mutex_init(&pool.mu, NULL);
    pthread_cond_init(&pool.wake, NULL);
    pthread_cond_init(&pool.done, NULL);
    pool.started = pool.open = pool.stop = 0;
    atomic_store(&pool.active, 0);
}

/* Workers 1 .. nt-1, started if need be (with every signal blocked: the
 * program's handlers run on its own threads); the count running. */
static int pool_start(int nt)
{
    if (!pool.forked_handler) {
        pthread_atfork(NULL, NULL, pool_after_fork);
        pool.forked_handler = 1;
    }
    if (pool.started >= nt - 1)
        return pool.started;
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    while (pool.started < nt - 1) {
        const int id = pool.started + 1;
        if (pthread_create(&pool.tid[id], NULL, pool_worker, (void *)(intptr_t)id) != 0)
            break;
        pool.started = id;
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    return pool.started;
}

/* fn(ctx, i, worker) for every item i < items, on up to nt threads. */
void workpool_run(int nt, size_t items, job_fn fn, void *ctx)
{
    if (nt < 2 || items < 2 || pool_start(nt) < 1) {
        for (size_t i = 0; i < items; i++)
            fn(ctx, i, 0);
        return;
    }
    pthread_mutex_lock(&pool.mu);
    pool.fn = fn;
    pool.ctx = ctx;
    pool.items = items;
    atomic_store_explicit(&pool.next, 0, memory_order_relaxed);
    pool.width = nt;
    pool.gen++;
    pool.open = 1;
    atomic_store_explicit(&pool.posted, pool.gen, memory_order_relaxed);
    pthread_cond_broadcast(&pool.wake);
    pthread_mutex_unlock(&pool.mu);
    pool_items(fn, ctx, items, nt, 0);
    pthread_mutex_lock(&pool.mu);
    pool.open = 0;              /* no one joins now: active only falls */
    if (atomic_load_explicit(&pool.active, memory_order_acquire) > 0) {
        /* the last workers are about to finish: wait on the CPU first, so
         * as not to give it away (to another process) and wait for it */
        pthread_mutex_unlock(&pool.mu);
        const long until = now_ns() + SPIN_NS;
        while (atomic_load_explicit(&pool.active, memory_order_acquire) > 0 && now_ns() < until)
            for (int k = 0; k < 64; k++)
                cpu_relax();
        pthread_mutex_lock(&pool.mu);
    }
    while (atomic_load_explicit(&pool.active, memory_order_relaxed) > 0)
        pthread_cond_wait(&pool.done, &pool.mu);
    pthread_mutex_unlock(&pool.mu);
}

void workpool_stop(void)
{
    pthread_mutex_lock(&pool.mu);
    pool.stop = 1;
    pthread_cond_broadcast(&pool.wake);
    pthread_mutex_unlock(&pool.mu);
    for (int id = 1; id <= pool.started; id++)
        pthread_join(pool.tid[id], NULL);
    pool.started = 0;
    pool.stop = 0;
}

/* The threads for `work` units (samples transformed, taps applied). */
int workpool_threads_for(size_t work)
{
    return work >= PARALLEL_MIN_WORK ? analysis_threads() : 1;
}

