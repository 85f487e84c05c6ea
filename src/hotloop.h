/* hotloop.h - what the numerical modules' hot loops share (analysis.c,
 * ordertrack.c): the AVX2 clones and the vector type their partial sums
 * are kept in.  Included by .c files only, which the Makefile builds with
 * HOT_OPT. */
#ifndef HOTLOOP_H
#define HOTLOOP_H

#include <math.h>
#include <stddef.h>

/* The hot loops are also compiled for AVX2 and picked at run time (GCC's
 * target_clones, on x86-64 with glibc's ifunc).  No clone contracts a*b+c
 * into an FMA (ISO C mode: -ffp-contract=off) or reorders a sum, so every
 * clone gives the same numbers, bit for bit; only the vector width differs.
 * (-DHOT_CLONES= builds without them, for the sanitizers, whose run time
 * the resolvers would run before.) */
#if !defined(HOT_CLONES) && defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__GLIBC__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define HOT_CLONES __attribute__((target_clones("avx2", "default")))
#define HOT_CLONES_AVX2 1
#endif
#endif
#ifndef HOT_CLONES
#define HOT_CLONES
#endif

/* VW doubles as one value (the vector extension of GCC and clang), loaded
 * from any address: 4 (a ymm register) where the hot loops have an AVX2
 * clone, else 2, the width every x86-64 (SSE2) and ARM64 CPU has.  Its
 * operations are the scalar ones lane by lane, so partial sums kept in the
 * lanes give the numbers of as many scalar ones, whatever VW.  (Vectors
 * wider than the CPU's registers are kept in memory: the default clone,
 * which x86-64 CPUs without AVX2 run, is slower for it than a build with
 * -DHOT_CLONES= would be: 19 against 11 ms for the benchmark's
 * order_resample, 34 before any of this.) */
#if defined(__GNUC__)
#define HAVE_VD 1
#ifdef HOT_CLONES_AVX2
#define VW 4
#else
#define VW 2
#endif
typedef double vd __attribute__((vector_size(VW * 8), aligned(8), may_alias));
#define LDV(p) (*(const vd *)(p))
#endif

/* the smallest and largest of v[0..n) (inf, -inf when n is 0) */
static inline void range_of(const double *v, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (v[i] < *lo)
            *lo = v[i];
        if (v[i] > *hi)
            *hi = v[i];
    }
}

#endif
