/* ordertrack.c - computed order tracking (analysis.h): a signal resampled
 * at constant increments of shaft angle, and its order map.  The formulas
 * are in docs/analysis.md.  Built like analysis.c (HOT_OPT, hotloop.h);
 * the work is shared among threads only over independent outputs (angle
 * samples, decimation outputs), so the results are the same, bit for bit,
 * whatever the number of threads. */
#include "analysis.h"
#include "hotloop.h"
#include "workpool.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- computed order tracking ------------------------------------------------- */

void order_signal_free(order_signal *o)
{
    free(o->x);
    free(o->rpm);
    o->x = o->rpm = NULL;
    o->n = 0;
}

/* Interpolation by a Kaiser-windowed sinc of 2 * TAPS_HALF taps, from a
 * table of PHASES fractional positions (linear between them): flat within
 * ~1e-3 up to 0.3 of the sample rate, where the measurement's own
 * anti-aliasing filter already ends the signal's band.  kdiff holds the
 * differences of consecutive phases, so that the taps between phases p and
 * p + 1 are kernel[p] + a kdiff[p]. */
#define TAPS_HALF 10
#define TAPS (2 * TAPS_HALF)
#define PHASES 512
static double kernel[PHASES + 1][TAPS];
static double kdiff[PHASES][TAPS];
static int kernel_ready;

static double bessel_i0(double x)
{
    double sum = 1, term = 1;
    for (int k = 1; k < 40; k++) {
        term *= (x / (2 * k)) * (x / (2 * k));
        sum += term;
    }
    return sum;
}

static double kaiser_sinc(double t, double half, double beta)
{
    if (fabs(t) >= half)
        return 0;
    double s = t == 0 ? 1 : sin(PI * t) / (PI * t);
    double r = t / half;
    return s * bessel_i0(beta * sqrt(1 - r * r)) / bessel_i0(beta);
}

static void kernel_init(void)
{
    if (kernel_ready)
        return;
    for (int p = 0; p <= PHASES; p++) {
        double u = (double)p / PHASES, sum = 0;
        for (int k = 0; k < TAPS; k++) {
            kernel[p][k] = kaiser_sinc(u - (k - TAPS_HALF + 1), TAPS_HALF, 6.0);
            sum += kernel[p][k];
        }
        for (int k = 0; k < TAPS; k++)
            kernel[p][k] /= sum;   /* DC exact */
    }
    for (int p = 0; p < PHASES; p++)
        for (int k = 0; k < TAPS; k++)
            kdiff[p][k] = kernel[p + 1][k] - kernel[p][k];
    kernel_ready = 1;
}

/* The phase row and the fraction between it and the next for 0 <= u <= 1. */
static inline __attribute__((always_inline)) int phase_of(double u, double *a)
{
    double pu = u * PHASES;
    int p = (int)pu;
    if (p >= PHASES)
        p = PHASES - 1;
    *a = pu - p;
    return p;
}

/* x at the fractional sample position i + u (0 <= u <= 1) from the 20
 * samples x[i - 9 .. i + 10], all inside the signal, with the taps
 * interpolated linearly between the two phases around u: four interleaved
 * partial sums, added in a fixed order. */
static inline __attribute__((always_inline)) double interp_inner(const double *restrict v, double u)
{
    double a;
    const int p = phase_of(u, &a);
    const double *restrict k0 = kernel[p], *restrict kd = kdiff[p];
#ifdef HAVE_VD
    vd acc[4 / VW] = {{0}};
    for (int k = 0; k < TAPS; k += 4)       /* (a scalar times a vd: each lane) */
        for (int q = 0; q < 4 / VW; q++)
            acc[q] += LDV(v + k + q * VW) * (LDV(k0 + k + q * VW) + a * LDV(kd + k + q * VW));
    double s[4];
    for (int l = 0; l < 4; l++)
        s[l] = acc[l / VW][l % VW];
#else
    double s[4] = {0, 0, 0, 0};
    for (int k = 0; k < TAPS; k += 4)
        for (int l = 0; l < 4; l++)
            s[l] += v[k + l] * (k0[k + l] + a * kd[k + l]);
#endif
    return (s[0] + s[1]) + (s[2] + s[3]);
}

/* The same near the ends, which are held at the first and last samples. */
static inline __attribute__((always_inline)) double interp_edge(const double *x, size_t n, size_t i, double u)
{
    double v[TAPS];
    for (int k = 0; k < TAPS; k++) {
        long j = (long)i + k - TAPS_HALF + 1;
        v[k] = x[j < 0 ? 0 : (j >= (long)n ? (long)n - 1 : j)];
    }
    return interp_inner(v, u);
}

/* The first i in 0 .. n-2 whose interval's end rev[i + 1] lies beyond t
 * (n - 2 when none does): where the scan of the angle samples stands at
 * target t, rev being non-decreasing.  The answer is known to be at least
 * from: galloping from there (unless 0), then bisecting. */
static size_t bracket_of(const double *rev, size_t n, size_t from, double t)
{
    size_t lo = from, hi = n - 2, step = 1;
    while (from && lo < hi) {
        size_t probe = hi - lo > step ? lo + step : hi;
        if (rev[probe + 1] <= t) {
            lo = probe + 1;
            step *= 2;
        } else {
            hi = probe;
            break;
        }
    }
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (rev[mid + 1] <= t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Angle samples j0 .. j1-1 (at most RESAMPLE_BLOCK) in three passes: the
 * targets; the sample interval each falls in, found by LANES scans of
 * consecutive runs of the block, interleaved (each scan waits on its own
 * loads, so that the scans overlap) and each starting where a search puts
 * it; the fraction of the interval (the root) and the rpm there; then the
 * interpolation. */
#define RESAMPLE_BLOCK 512
#define LANES 4
HOT_CLONES static void resample_block(const double *x, const double *rpm, const double *rev, size_t n, double fs,
                           double spr, size_t j0, size_t j1, double *restrict xa, double *restrict ra)
{
    size_t idx[RESAMPLE_BLOCK];
    double tgt[RESAMPLE_BLOCK], r0[RESAMPLE_BLOCK], r1[RESAMPLE_BLOCK], rv[RESAMPLE_BLOCK];
    double frac[RESAMPLE_BLOCK];
    const size_t cnt = j1 - j0;
    const double jd0 = (double)j0;
    for (int b = 0; b < (int)cnt; b++)
        tgt[b] = (jd0 + b) / spr;
    /* lane l covers the block's entries l len .. (l + 1) len - 1 */
    const size_t len = (cnt + LANES - 1) / LANES;
    size_t at[LANES];
    at[0] = bracket_of(rev, n, 0, tgt[0]);
    for (int l = 1; l < LANES; l++)
        at[l] = (size_t)l * len < cnt ? bracket_of(rev, n, at[l - 1], tgt[(size_t)l * len]) : 0;
    for (size_t q = 0; q < len; q++)
        for (int l = 0; l < LANES; l++) {
            const size_t b = (size_t)l * len + q;
            if (b >= cnt)
                break;
            size_t i = at[l];
            const double t = tgt[b];
            /* one step at most, but for rounding: the angle rate's samples
             * are at most as far apart as the signal's */
            i += (i + 2 < n) & (rev[i + 1] <= t);
            while (i + 2 < n && rev[i + 1] <= t)
                i++;
            at[l] = i;
            idx[b] = i;
            rv[b] = rev[i];
            r0[b] = rpm[i];
            r1[b] = rpm[i + 1];
        }
    /* the time between the two samples whose angles bracket the target,
     * with the speed taken linear between them: the root of the quadratic
     * the trapezoidal angle becomes, in the form that does not cancel,
     * u = 2 d / (r0 + sqrt(r0^2 + 2 (r1 - r0) d)), speeds in rpm and
     * d = 60 fs (target - rev[i]) */
    const double k60 = 60 * fs;
    for (size_t b = 0; b < cnt; b++) {
        const double d = (tgt[b] - rv[b]) * k60;
        double disc = r0[b] * r0[b] + 2 * (r1[b] - r0[b]) * d;
        disc = disc > 0 ? disc : 0;
        double u = 2 * d / (r0[b] + sqrt(disc));
        u = u > 0 ? u : 0;               /* (rounding; a NaN to 0, so that */
        u = u < 1 ? u : 1;               /* the phase stays in the table) */
        frac[b] = u;
        ra[j0 + b] = r0[b] + u * (r1[b] - r0[b]);
    }
    for (size_t b = 0; b < cnt; b++) {
        const size_t i = idx[b];
        xa[j0 + b] = i >= TAPS_HALF - 1 && i + TAPS_HALF < n ? interp_inner(x + i - (TAPS_HALF - 1), frac[b])
                                                             : interp_edge(x, n, i, frac[b]);
    }
}

/* The decimation's output at xa[c], from the taps h[0 .. taps-1] centred
 * there: eight interleaved partial sums, added in a fixed order. */
static inline __attribute__((always_inline)) double fir_inner(const double *restrict v,
                                                              const double *restrict h, size_t taps)
{
    size_t k = 0;
#ifdef HAVE_VD
    vd acc[8 / VW] = {{0}};
    for (; k + 8 <= taps; k += 8)
        for (int q = 0; q < 8 / VW; q++)
            acc[q] += LDV(h + k + q * VW) * LDV(v + k + q * VW);
    double s[8];
    for (int l = 0; l < 8; l++)
        s[l] = acc[l / VW][l % VW];
#else
    double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (; k + 8 <= taps; k += 8)
        for (int l = 0; l < 8; l++)
            s[l] += h[k + l] * v[k + l];
#endif
    double t = 0;
    for (; k < taps; k++)
        t += h[k] * v[k];
    return (((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) + t;
}

/* Decimation outputs j0 .. j1-1: xd[j] the low-passed xa at c = j D, the
 * inner ones (all taps inside the signal) without the clamping. */
HOT_CLONES static void fir_block(const double *restrict xa, const double *restrict ra, size_t m,
                                 const double *restrict h, size_t half, size_t D, size_t j0, size_t j1,
                                 double *restrict xd, double *restrict rd)
{
    const size_t taps = 2 * half + 1;
    for (size_t j = j0; j < j1; j++) {
        const size_t c = j * D;
        if (c >= half && c + half < m) {
            xd[j] = fir_inner(xa + (c - half), h, taps);
        } else {
            double s[8] = {0, 0, 0, 0, 0, 0, 0, 0}, t = 0;
            size_t k = 0;
            for (; k + 8 <= taps; k += 8)
                for (int l = 0; l < 8; l++) {
                    long q = (long)(c + k + (size_t)l) - (long)half;
                    s[l] += h[k + (size_t)l] * xa[q < 0 ? 0 : (q >= (long)m ? (long)m - 1 : q)];
                }
            for (; k < taps; k++) {
                long q = (long)(c + k) - (long)half;
                t += h[k] * xa[q < 0 ? 0 : (q >= (long)m ? (long)m - 1 : q)];
            }
            xd[j] = (((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) + t;
        }
        rd[j] = ra[c];
    }
}

typedef struct resample_job {
    const double *x, *rpm, *rev;
    size_t n;
    double fs, spr;
    size_t m;
    double *xa, *ra;
} resample_job;

static void resample_item(void *ctx, size_t b, int w)
{
    (void)w;
    const resample_job *j = ctx;
    const size_t j0 = b * RESAMPLE_BLOCK, j1 = j0 + RESAMPLE_BLOCK < j->m ? j0 + RESAMPLE_BLOCK : j->m;
    resample_block(j->x, j->rpm, j->rev, j->n, j->fs, j->spr, j0, j1, j->xa, j->ra);
}

typedef struct fir_job {
    const double *xa, *ra;
    size_t m;
    const double *h;
    size_t half, D, block, md;
    double *xd, *rd;
} fir_job;

static void fir_item(void *ctx, size_t b, int w)
{
    (void)w;
    const fir_job *j = ctx;
    const size_t j0 = b * j->block, j1 = j0 + j->block < j->md ? j0 + j->block : j->md;
    fir_block(j->xa, j->ra, j->m, j->h, j->half, j->D, j0, j1, j->xd, j->rd);
}

int order_resample(const double *x, const double *rpm, size_t n, double fs, double max_order,
                   order_signal *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    if (n < 4)
        return gs_fail(e, "order tracking needs at least 4 samples, got %zu", n);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(rpm[i]))
            return gs_fail(e, "order tracking needs a finite speed, and sample %zu of it is %g", i, rpm[i]);
    double lo, hi;
    range_of(rpm, n, &lo, &hi);
    if (!(lo > 0))
        return gs_fail(e, "order tracking needs a positive speed throughout; it falls to %g rpm", lo);
    /* shaft angle in revolutions: the trapezoidal integral of rpm / 60 */
    double *rev = malloc(n * sizeof *rev);
    if (!rev)
        return gs_fail(e, "out of memory for %zu samples", n);
    rev[0] = 0;
    for (size_t i = 1; i < n; i++)
        rev[i] = rev[i - 1] + (rpm[i - 1] + rpm[i]) / (2 * 60 * fs);
    /* an angle rate whose Nyquist order, at the lowest speed, reaches fs/2 */
    double spr = 2 * ceil(0.5 * fs / (lo / 60));
    size_t m = (size_t)floor(rev[n - 1] * spr) + 1;
    if (m < 4) {
        double revs = rev[n - 1];
        free(rev);
        return gs_fail(e, "the signal covers only %.3g revolutions", revs);
    }
    double *xa = malloc(m * sizeof *xa), *ra = malloc(m * sizeof *ra);
    if (!xa || !ra) {
        free(rev);
        free(xa);
        free(ra);
        return gs_fail(e, "out of memory for %zu angle samples", m);
    }
    kernel_init();
    /* blocks of angle samples, each independent (its scan starts at the
     * interval a search finds): shared among the threads */
    const size_t nblocks = (m + RESAMPLE_BLOCK - 1) / RESAMPLE_BLOCK;
    resample_job rj = {x, rpm, rev, n, fs, spr, m, xa, ra};
    workpool_run(workpool_threads_for(m * TAPS), nblocks, resample_item, &rj);
    double revs = rev[n - 1];
    free(rev);
    /* low-pass at max_order and decimate to ~2.56 samples per order */
    if (max_order > 0) {
        size_t D = (size_t)floor(spr / (2.56 * max_order));
        if (D >= 2) {
            /* flat (1e-4) up to max_order, stopband (Kaiser beta 8, about
             * -80 dB) from spr / D - max_order, the lowest order that folds
             * below max_order: the cutoff midway, at the new Nyquist, and
             * the transition of 1 / D - 2 max_order / spr >= 0.22 / D
             * cycles per angle sample needs about 23 D taps */
            double fc = 0.5 / (double)D;          /* cycles per angle sample */
            size_t half = 12 * D, taps = 2 * half + 1;
            double *h = malloc(taps * sizeof *h);
            size_t md = (m - 1) / D + 1;
            double *xd = malloc(md * sizeof *xd), *rd = malloc(md * sizeof *rd);
            if (!h || !xd || !rd) {
                free(h);
                free(xd);
                free(rd);
                free(xa);
                free(ra);
                return gs_fail(e, "out of memory for decimating %zu angle samples", m);
            }
            double sum = 0;
            for (size_t k = 0; k < taps; k++) {
                double t = (double)k - (double)half;
                h[k] = (t == 0 ? 2 * fc : sin(2 * PI * fc * t) / (PI * t)) *
                       bessel_i0(8 * sqrt(fmax(0, 1 - (t / half) * (t / half)))) / bessel_i0(8);
                sum += h[k];
            }
            for (size_t k = 0; k < taps; k++)
                h[k] /= sum;
            /* outputs independent: blocks of them shared among the threads */
            const size_t fb = 256, nfb = (md + fb - 1) / fb;
            fir_job fj = {xa, ra, m, h, half, D, fb, md, xd, rd};
            workpool_run(workpool_threads_for(md * taps), nfb, fir_item, &fj);
            free(h);
            free(xa);
            free(ra);
            xa = xd;
            ra = rd;
            m = md;
            spr /= (double)D;
        }
    }
    out->x = xa;
    out->rpm = ra;
    out->n = m;
    out->spr = spr;
    out->revs = revs;
    return GS_OK;
}

int ordermap_compute(const order_signal *s, const spectrum_opts *o, tf_map *out, gs_err *e)
{
    if (stft_compute(s->x, s->n, s->spr, 0, o, out, e) != GS_OK)
        return GS_ERR;
    const size_t half = out->nfft / 2;
    for (size_t i = 0; i < out->nx; i++) {
        size_t c = (size_t)llround(out->x[i] * s->spr - 0.5 * (double)out->nfft) + half;
        out->x[i] = s->rpm[c < s->n ? c : s->n - 1];
    }
    return GS_OK;
}

