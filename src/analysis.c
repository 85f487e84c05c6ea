/* analysis.c - see analysis.h; the formulas are in docs/analysis.md.
 *
 * Speed: the Makefile builds this file with -O3 -fno-math-errno
 * -fno-trapping-math (so that the loops below, sqrt and the clamps
 * included, vectorise; no -ffast-math).  The analyses share their work
 * among analysis_threads() threads (workpool.c), and only independent outputs:
 * STFT and map frames, Welch segment transforms (each into its own row, the
 * rows added afterwards in segment order).  No sum is split between
 * threads, so the results are the same, bit for bit, whatever the number of
 * threads (and whichever clone of the hot loops runs, hotloop.h).  Order
 * tracking is in ordertrack.c. */
#define _GNU_SOURCE             /* sched_getaffinity */
#include "analysis.h"
#include "hotloop.h"
#include "workpool.h"

#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sched.h>
#endif

#include <fftw3.h>

/* ---- FFTW plans, one per length, kept ---------------------------------- */

typedef struct fft_plan {
    size_t n;
    fftw_plan plan;
    unsigned long used;
    /* buffers: in[0], out[0] the plan's own, the others for more threads
     * (fftw_execute_dft_r2c on the shared plan is thread-safe; the buffers
     * come from fftw_malloc, with the alignment the plan was made for) */
    int nbuf;
    double *in[THREADS_MAX];
    fftw_complex *out[THREADS_MAX];
    /* the window last asked for at this length, and its sums */
    int wkind;              /* -1: none yet */
    double *w, s1, s2;
} fft_plan;

#define PLANS_MAX 12
static fft_plan plans[PLANS_MAX];
static unsigned long plan_clock;

static void plan_drop(fft_plan *p)
{
    if (p->plan)
        fftw_destroy_plan(p->plan);
    for (int t = 0; t < p->nbuf; t++) {
        fftw_free(p->in[t]);
        fftw_free(p->out[t]);
    }
    free(p->w);
    memset(p, 0, sizeof *p);
}

/* Buffers for nt threads (at least the plan's own); 0 when out of memory. */
static int plan_buffers(fft_plan *p, int nt)
{
    while (p->nbuf < nt) {
        double *in = fftw_malloc(p->n * sizeof *in);
        fftw_complex *out = fftw_malloc((p->n / 2 + 1) * sizeof *out);
        if (!in || !out) {
            fftw_free(in);
            fftw_free(out);
            return 0;
        }
        p->in[p->nbuf] = in;
        p->out[p->nbuf] = out;
        p->nbuf++;
    }
    return 1;
}

/* The kept plan for length n, or a new one in the least recently used
 * slot.  FFTW_ESTIMATE: planning takes microseconds, and a measured plan
 * (FFTW_MEASURE) would cost more than the transforms it saves for the
 * few hundred frames of a typical view. */
static fft_plan *plan_for(size_t n, gs_err *e)
{
    fft_plan *slot = &plans[0];
    for (int i = 0; i < PLANS_MAX; i++) {
        if (plans[i].n == n && plans[i].plan) {
            plans[i].used = ++plan_clock;
            return &plans[i];
        }
        if (plans[i].used < slot->used)
            slot = &plans[i];
    }
    plan_drop(slot);
    slot->n = n;
    slot->wkind = -1;
    if (plan_buffers(slot, 1))
        slot->plan = fftw_plan_dft_r2c_1d((int)n, slot->in[0], slot->out[0], FFTW_ESTIMATE);
    if (!slot->plan) {
        plan_drop(slot);
        gs_fail(e, "out of memory for an FFT of %zu points", n);
        return NULL;
    }
    slot->used = ++plan_clock;
    return slot;
}

void analysis_cleanup(void)
{
    workpool_stop();
    for (int i = 0; i < PLANS_MAX; i++)
        plan_drop(&plans[i]);
    fftw_cleanup();
}

/* ---- windows ------------------------------------------------------------ */

static const char *const window_names[] = {"hann", "hamming", "blackman", "flattop", "rect"};

const char *window_name(window_kind w)
{
    return window_names[w];
}

void window_fill(window_kind w, size_t n, double *out)
{
    /* periodic: the first n points of an (n + 1)-point symmetric window */
    for (size_t i = 0; i < n; i++) {
        double x = 2 * PI * (double)i / (double)n;
        switch (w) {
        case WIN_HANN: out[i] = 0.5 - 0.5 * cos(x); break;
        case WIN_HAMMING: out[i] = 0.54 - 0.46 * cos(x); break;
        case WIN_BLACKMAN: out[i] = 0.42 - 0.5 * cos(x) + 0.08 * cos(2 * x); break;
        case WIN_FLATTOP:
            /* the coefficients of MATLAB's flattopwin and scipy's flattop */
            out[i] = 0.21557895 - 0.41663158 * cos(x) + 0.277263158 * cos(2 * x) -
                     0.083578947 * cos(3 * x) + 0.006947368 * cos(4 * x);
            break;
        case WIN_RECT: out[i] = 1; break;
        }
    }
}

/* S1 = sum w, S2 = sum w^2, summed in order */
static void window_sums(const double *w, size_t n, double *s1, double *s2)
{
    double a = 0, b = 0;
    for (size_t i = 0; i < n; i++) {
        a += w[i];
        b += w[i] * w[i];
    }
    *s1 = a;
    *s2 = b;
}

double window_enbw(window_kind w, size_t n)
{
    double *buf = malloc(n * sizeof *buf);
    if (!buf)
        return NAN;
    window_fill(w, n, buf);
    double s1, s2;
    window_sums(buf, n, &s1, &s2);
    free(buf);
    return (double)n * s2 / (s1 * s1);
}

/* ---- segments ------------------------------------------------------------- */

/* What every segment transform needs, set up once per call. */
typedef struct segmenter {
    size_t nfft, nbins, step;
    const double *w;        /* the plan's cached window */
    double s1, s2;
    double denom;           /* S1^2, or fs S2 for psd */
    fft_plan *plan;
    int nt;                 /* threads, each with its buffers */
    spectrum_opts opts;
} segmenter;

static int segmenter_init(segmenter *g, size_t nfft, double fs, const spectrum_opts *o, size_t frames,
                          gs_err *e)
{
    memset(g, 0, sizeof *g);
    g->opts = *o;
    g->nfft = nfft;
    g->nbins = nfft / 2 + 1;
    size_t ov = (size_t)llround(o->overlap * (double)nfft);
    g->step = ov < nfft ? nfft - ov : 1;
    fft_plan *p = plan_for(nfft, e);
    if (!p)
        return GS_ERR;
    if (p->wkind != (int)o->window) {
        if (!p->w)
            p->w = malloc(nfft * sizeof *p->w);
        if (!p->w)
            return gs_fail(e, "out of memory for a window of %zu points", nfft);
        window_fill(o->window, nfft, p->w);
        window_sums(p->w, nfft, &p->s1, &p->s2);
        p->wkind = (int)o->window;
    }
    g->plan = p;
    g->w = p->w;
    g->s1 = p->s1;
    g->s2 = p->s2;
    g->denom = o->scale == SCALE_PSD ? fs * p->s2 : p->s1 * p->s1;
    size_t work = frames * nfft;
    g->nt = workpool_threads_for(frames > 1 ? work : 0);
    if ((size_t)g->nt > frames)
        g->nt = frames ? (int)frames : 1;
    if (!plan_buffers(p, g->nt))
        return gs_fail(e, "out of memory for FFT buffers of %zu points", nfft);
    return GS_OK;
}

/* The mean of x[0..n-1], in 8 interleaved partial sums (so that the
 * additions need not wait for each other). */
static inline __attribute__((always_inline)) double mean_of(const double *restrict x, size_t n)
{
    size_t i = 0;
#ifdef HAVE_VD
    vd acc[8 / VW] = {{0}};
    for (; i + 8 <= n; i += 8)
        for (int q = 0; q < 8 / VW; q++)
            acc[q] += LDV(x + i + q * VW);
    double s[8];
    for (int l = 0; l < 8; l++)
        s[l] = acc[l / VW][l % VW];
#else
    double s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (; i + 8 <= n; i += 8)
        for (int l = 0; l < 8; l++)
            s[l] += x[i + l];
#endif
    double t = 0;
    for (; i < n; i++)
        t += x[i];
    return ((((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))) + t) / (double)n;
}

/* The transform of the segment x[0..nfft-1], its mean removed (detrend)
 * and windowed, in the buffers in (scratch) and X. */
static inline __attribute__((always_inline)) void segment_fft(const segmenter *g, const double *restrict x,
                                                              double *restrict in, fftw_complex *restrict X)
{
    const size_t n = g->nfft;
    const double *restrict w = g->w;
    const double mean = g->opts.detrend ? mean_of(x, n) : 0;
    for (size_t i = 0; i < n; i++)
        in[i] = (x[i] - mean) * w[i];
    fftw_execute_dft_r2c(g->plan->plan, in, X);
}

/* The scale's values from the bins' |X_k|^2 times f: f_edge at DC and (nfft
 * even) Nyquist, f_in between; the amplitude scales take the square root.
 * With P_k = c_k |X_k|^2 / S1^2 (c_k = 1 at the edges, else 2): peak
 * sqrt(c_k P_k), f = c_k^2 / S1^2; rms sqrt(P_k), f = c_k / S1^2; power P_k,
 * f = c_k / S1^2; psd c_k |X_k|^2 / (fs S2), f = c_k / (fs S2) (denom).
 * `per` divides further (the segments averaged). */
typedef struct bin_scale {
    double f_edge, f_in;
    int root;
    size_t inner_end;       /* bins 1 .. inner_end - 1 are the inner ones */
} bin_scale;

static bin_scale scale_of(const segmenter *g, double per)
{
    bin_scale b;
    double c = g->opts.scale == SCALE_PEAK ? 4 : 2;
    b.f_edge = 1 / (g->denom * per);
    b.f_in = c / (g->denom * per);
    b.root = g->opts.scale == SCALE_PEAK || g->opts.scale == SCALE_RMS;
    b.inner_end = g->nfft % 2 == 0 ? g->nbins - 1 : g->nbins;
    return b;
}

static void scale_edges(const bin_scale *b, size_t nbins, const double *p, double *out)
{
    out[0] = b->root ? sqrt(p[0] * b->f_edge) : p[0] * b->f_edge;
    if (b->inner_end < nbins) {
        size_t k = nbins - 1;
        out[k] = b->root ? sqrt(p[k] * b->f_edge) : p[k] * b->f_edge;
    }
}

/* One frame's values, each written once, from its transform X (re, im
 * interleaved). */
static inline __attribute__((always_inline)) void frame_values(const bin_scale *b, const double *restrict X,
                                                               size_t nbins, double *restrict row)
{
    const double f = b->f_in;
    const size_t ke = b->inner_end;
    const size_t last = nbins - 1;
    const double p0 = X[0] * X[0] + X[1] * X[1];
    const double pn = ke < nbins ? X[2 * last] * X[2 * last] + X[2 * last + 1] * X[2 * last + 1] : 0;
    if (b->root)
        for (size_t k = 1; k < ke; k++)
            row[k] = sqrt((X[2 * k] * X[2 * k] + X[2 * k + 1] * X[2 * k + 1]) * f);
    else
        for (size_t k = 1; k < ke; k++)
            row[k] = (X[2 * k] * X[2 * k] + X[2 * k + 1] * X[2 * k + 1]) * f;
    row[0] = b->root ? sqrt(p0 * b->f_edge) : p0 * b->f_edge;
    if (ke < nbins)
        row[last] = b->root ? sqrt(pn * b->f_edge) : pn * b->f_edge;
}

static int check_opts(size_t n, size_t nfft, const spectrum_opts *o, gs_err *e)
{
    if (n < 2)
        return gs_fail(e, "the signal has %zu sample%s; a spectrum needs at least 2", n, n == 1 ? "" : "s");
    if (nfft < 2)
        return gs_fail(e, "nfft must be at least 2, got %zu", nfft);
    if (nfft > n)
        return gs_fail(e, "nfft %zu is longer than the signal's %zu samples", nfft, n);
    if (!(o->overlap >= 0 && o->overlap < 1))
        return gs_fail(e, "overlap must be at least 0 and below 100 %%, got %g %%", 100 * o->overlap);
    return GS_OK;
}

/* ---- spectrum --------------------------------------------------------------- */

void spectrum_free(spectrum *s)
{
    free(s->freq);
    free(s->value);
    s->freq = s->value = NULL;
    s->nbins = 0;
}

/* Segments s0 .. s1-1: their |X_k|^2 added to acc, in segment order, or
 * (write, one segment) written there. */
HOT_CLONES static void welch_run(const segmenter *g, const double *x, size_t s0, size_t s1, double *in,
                                 fftw_complex *X, double *restrict acc, int write)
{
    const size_t nb = g->nbins;
    const double *restrict c = (const double *)X;
    for (size_t s = s0; s < s1; s++) {
        segment_fft(g, x + s * g->step, in, X);
        if (write)
            for (size_t k = 0; k < nb; k++)
                acc[k] = c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1];
        else
            for (size_t k = 0; k < nb; k++)
                acc[k] += c[2 * k] * c[2 * k] + c[2 * k + 1] * c[2 * k + 1];
    }
}

HOT_CLONES static void rows_add(double *restrict a, const double *restrict p, size_t n)
{
    for (size_t k = 0; k < n; k++)
        a[k] += p[k];
}

/* The jobs of a multi-threaded Welch average. */
#define WELCH_CHUNK 512
typedef struct welch_job {
    const segmenter *g;
    const double *x;
    double *rows, *sum;
    size_t s0, cnt;             /* the block: segments s0 .. s0 + cnt - 1 */
} welch_job;

static void welch_rows_item(void *ctx, size_t b, int w)
{
    const welch_job *j = ctx;
    welch_run(j->g, j->x, j->s0 + b, j->s0 + b + 1, j->g->plan->in[w], j->g->plan->out[w],
              j->rows + b * j->g->nbins, 1);
}

static void welch_add_item(void *ctx, size_t c, int w)
{
    (void)w;
    const welch_job *j = ctx;
    const size_t nb = j->g->nbins, k0 = c * WELCH_CHUNK, k1 = k0 + WELCH_CHUNK < nb ? k0 + WELCH_CHUNK : nb;
    for (size_t b = 0; b < j->cnt; b++)
        rows_add(j->sum + k0, j->rows + b * nb + k0, k1 - k0);
}

/* Segments transformed at a time, each into its own |X_k|^2 row (about
 * 4 MiB of rows, at least one per thread), then added to the sums in
 * segment order. */
static size_t welch_block(size_t segs, size_t nbins, int nt)
{
    size_t b = ((size_t)4 << 20) / (nbins * sizeof(double));
    if (b < (size_t)nt)
        b = (size_t)nt;
    if (b < 1)
        b = 1;
    return b < segs ? b : segs;
}

int spectrum_compute(const double *x, size_t n, double fs, const spectrum_opts *o, spectrum *out,
                     gs_err *e)
{
    memset(out, 0, sizeof *out);
    size_t nfft = o->nfft ? o->nfft : n;
    if (check_opts(n, nfft, o, e) != GS_OK)
        return GS_ERR;
    size_t ov = (size_t)llround(o->overlap * (double)nfft);
    size_t step = ov < nfft ? nfft - ov : 1;
    size_t segs = 1 + (n - nfft) / step;
    segmenter g;
    if (segmenter_init(&g, nfft, fs, o, segs, e) != GS_OK)
        return GS_ERR;
    const size_t nb = g.nbins;
    const size_t block = welch_block(segs, nb, g.nt);
    out->freq = malloc(nb * sizeof *out->freq);
    out->value = malloc(nb * sizeof *out->value);
    double *sum = calloc(nb, sizeof *sum);
    double *rows = g.nt > 1 ? malloc(block * nb * sizeof *rows) : NULL;
    if (!out->freq || !out->value || !sum || (g.nt > 1 && !rows)) {
        free(sum);
        free(rows);
        spectrum_free(out);
        return gs_fail(e, "out of memory for a spectrum of %zu bins", nb);
    }
    if (g.nt == 1) {
        welch_run(&g, x, 0, segs, g.plan->in[0], g.plan->out[0], sum, 0);
    } else {
        /* per block of segments: their |X_k|^2, each into its row, shared
         * among the threads; then the rows added to the sums in segment
         * order (the order of one thread), chunks of bins shared */
        welch_job j = {&g, x, rows, sum, 0, 0};
        const size_t nchunks = (nb + WELCH_CHUNK - 1) / WELCH_CHUNK;
        for (j.s0 = 0; j.s0 < segs; j.s0 += block) {
            j.cnt = segs - j.s0 < block ? segs - j.s0 : block;
            workpool_run(g.nt, j.cnt, welch_rows_item, &j);
            workpool_run(g.nt, nchunks, welch_add_item, &j);
        }
    }
    free(rows);
    /* the mean over the segments, to the scale */
    const bin_scale bs = scale_of(&g, (double)segs);
    if (bs.root)
        for (size_t k = 1; k < bs.inner_end; k++)
            out->value[k] = sqrt(sum[k] * bs.f_in);
    else
        for (size_t k = 1; k < bs.inner_end; k++)
            out->value[k] = sum[k] * bs.f_in;
    scale_edges(&bs, nb, sum, out->value);
    free(sum);
    for (size_t k = 0; k < nb; k++)
        out->freq[k] = (double)k * fs / (double)nfft;
    out->nfft = nfft;
    out->nbins = nb;
    out->segments = segs;
    out->fs = fs;
    out->df = fs / (double)nfft;
    out->enbw = (double)nfft * g.s2 / (g.s1 * g.s1);
    out->opts = *o;
    out->opts.nfft = nfft;
    return GS_OK;
}

/* ---- maps -------------------------------------------------------------------- */

void tf_map_free(tf_map *m)
{
    free(m->x);
    free(m->y);
    free(m->v);
    m->x = m->y = m->v = NULL;
    m->nx = m->ny = 0;
}

/* The map's arrays, uninitialised: every caller writes every value. */
static int map_alloc(tf_map *m, size_t nx, size_t ny, gs_err *e)
{
    memset(m, 0, sizeof *m);
    m->x = malloc(nx * sizeof *m->x);
    m->y = malloc(ny * sizeof *m->y);
    m->v = malloc(nx * ny * sizeof *m->v);
    if (!m->x || !m->y || !m->v) {
        tf_map_free(m);
        return gs_fail(e, "out of memory for a map of %zu x %zu", nx, ny);
    }
    m->nx = nx;
    m->ny = ny;
    return GS_OK;
}

/* Frames i0 .. i1-1 into their rows of v. */
HOT_CLONES static void frames_run(const segmenter *g, const bin_scale *bs, const double *x, const size_t *start,
                                  size_t i0, size_t i1, double *in, fftw_complex *X, double *v)
{
    const size_t nb = g->nbins;
    for (size_t i = i0; i < i1; i++) {
        segment_fft(g, x + start[i], in, X);
        frame_values(bs, (const double *)X, nb, v + i * nb);
    }
}

/* A job's item: `chunk` frames (about 4096 samples, so that claiming an
 * item costs little beside it). */
typedef struct frames_job {
    const segmenter *g;
    const bin_scale *bs;
    const double *x;
    const size_t *start;
    double *v;
    size_t nx, chunk;
} frames_job;

static void frames_item(void *ctx, size_t c, int w)
{
    const frames_job *j = ctx;
    const size_t i0 = c * j->chunk, i1 = i0 + j->chunk < j->nx ? i0 + j->chunk : j->nx;
    frames_run(j->g, j->bs, j->x, j->start, i0, i1, j->g->plan->in[w], j->g->plan->out[w], j->v);
}

/* Frames starting at start[i], one row of m each, with the frequency axis
 * filled; no averaging.  The frames are independent: shared among the
 * threads, each with its own FFTW buffers. */
static int frames_fill(const double *x, double fs, const segmenter *g, const size_t *start, size_t nx,
                       tf_map *m, gs_err *e)
{
    if (map_alloc(m, nx, g->nbins, e) != GS_OK)
        return GS_ERR;
    for (size_t j = 0; j < g->nbins; j++)
        m->y[j] = (double)j * fs / (double)g->nfft;
    const bin_scale bs = scale_of(g, 1);
    double *v = m->v;
    const size_t chunk = g->nfft < 4096 ? 4096 / g->nfft : 1;
    frames_job j = {g, &bs, x, start, v, nx, chunk};
    if (g->nt == 1)
        frames_run(g, &bs, x, start, 0, nx, g->plan->in[0], g->plan->out[0], v);
    else
        workpool_run(g->nt, (nx + chunk - 1) / chunk, frames_item, &j);
    m->nfft = g->nfft;
    m->df = fs / (double)g->nfft;
    m->opts = g->opts;
    return GS_OK;
}

int stft_compute(const double *x, size_t n, double fs, double t0, const spectrum_opts *o,
                 tf_map *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    size_t nfft = o->nfft ? o->nfft : 1024;
    if (check_opts(n, nfft, o, e) != GS_OK)
        return GS_ERR;
    size_t ov = (size_t)llround(o->overlap * (double)nfft);
    size_t step = ov < nfft ? nfft - ov : 1;
    size_t nx = 1 + (n - nfft) / step;
    segmenter g;
    if (segmenter_init(&g, nfft, fs, o, nx, e) != GS_OK)
        return GS_ERR;
    size_t *start = malloc(nx * sizeof *start);
    if (!start)
        return gs_fail(e, "out of memory for %zu frames", nx);
    for (size_t i = 0; i < nx; i++)
        start[i] = i * g.step;
    int rc = frames_fill(x, fs, &g, start, nx, out, e);
    if (rc == GS_OK)
        for (size_t i = 0; i < nx; i++)
            out->x[i] = t0 + ((double)start[i] + 0.5 * (double)nfft) / fs;
    free(start);
    return rc;
}

void speed_trend_range(const double *rpm, size_t n, double *lo, double *hi)
{
    const size_t blocks = n >= 20 ? 20 : 1;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t b = 0; b < blocks; b++) {
        size_t a = n * b / blocks, z = n * (b + 1) / blocks;
        double sum = 0;
        for (size_t i = a; i < z; i++)
            sum += rpm[i];
        double m = sum / (double)(z - a);
        *lo = fmin(*lo, m);
        *hi = fmax(*hi, m);
    }
}

/* A speed whose trend varies by less than 2 % of its mean makes no map. */
static int check_speed_varies(const double *rpm, size_t n, gs_err *e)
{
    double lo, hi;
    speed_trend_range(rpm, n, &lo, &hi);
    if (!(hi - lo > 0.02 * fabs(0.5 * (hi + lo))))
        return gs_fail(e, "this needs a run-up or coast-down, and the speed stays within %.6g .. %.6g rpm "
                       "(run runup=RPM0:RPM1)", lo, hi);
    return GS_OK;
}

int waterfall_compute(const double *x, size_t n, double fs, double t0, const double *rpm,
                      const spectrum_opts *o, size_t slices, tf_map *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    size_t nfft = o->nfft ? o->nfft : 1024;
    if (check_opts(n, nfft, o, e) != GS_OK)
        return GS_ERR;
    if (slices < 2)
        return gs_fail(e, "a waterfall needs at least 2 slices, got %zu", slices);
    if (rpm && check_speed_varies(rpm, n, e) != GS_OK)
        return GS_ERR;
    segmenter g;
    if (segmenter_init(&g, nfft, fs, o, slices, e) != GS_OK)
        return GS_ERR;
    size_t *start = malloc(slices * sizeof *start);
    double *xs = malloc(slices * sizeof *xs);
    int rc = start && xs ? GS_OK : gs_fail(e, "out of memory for %zu slices", slices);
    const size_t half = nfft / 2, span = n - nfft;
    if (rc == GS_OK && !rpm) {
        for (size_t i = 0; i < slices; i++) {
            start[i] = (size_t)llround((double)span * (double)i / (double)(slices - 1));
            xs[i] = t0 + ((double)start[i] + 0.5 * (double)nfft) / fs;
        }
    } else if (rc == GS_OK) {
        /* the speeds the frame centres reach, evenly spaced; each slice at
         * the first centre that reaches its speed */
        double lo, hi;
        range_of(rpm + half, span + 1, &lo, &hi);
        int rising = rpm[n - 1 - half] >= rpm[half];
        for (size_t i = 0; i < slices; i++) {
            double target = rising ? lo + (hi - lo) * (double)i / (double)(slices - 1)
                                   : hi - (hi - lo) * (double)i / (double)(slices - 1);
            size_t c = 0;
            while (c < span && (rising ? rpm[half + c] < target : rpm[half + c] > target))
                c++;
            start[i] = c;
            xs[i] = rpm[half + c];
        }
    }
    if (rc == GS_OK)
        rc = frames_fill(x, fs, &g, start, slices, out, e);
    if (rc == GS_OK)
        memcpy(out->x, xs, slices * sizeof *xs);
    free(start);
    free(xs);
    return rc;
}

int rpmmap_compute(const double *x, const double *rpm, size_t n, double fs, const spectrum_opts *o,
                   rpmmap_mode mode, double binwidth, tf_map *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    if (check_speed_varies(rpm, n, e) != GS_OK)
        return GS_ERR;
    tf_map f;
    if (stft_compute(x, n, fs, 0, o, &f, e) != GS_OK)
        return GS_ERR;
    /* the rpm at each frame's centre: the sample at start + nfft/2, which
     * is the frame's time stamp */
    const size_t half = f.nfft / 2;
    for (size_t i = 0; i < f.nx; i++) {
        size_t c = (size_t)llround(f.x[i] * fs - 0.5 * (double)f.nfft) + half;
        f.x[i] = rpm[c < n ? c : n - 1];
    }
    if (mode == RPMMAP_TIME) {
        *out = f;
        return GS_OK;
    }
    if (!(binwidth > 0))
        return tf_map_free(&f), gs_fail(e, "binwidth must be positive, got %g rpm", binwidth);
    double lo, hi;
    range_of(f.x, f.nx, &lo, &hi);
    double first = floor(lo / binwidth) * binwidth;
    size_t nb = (size_t)floor((hi - first) / binwidth) + 1;
    if (nb > 100000)
        return tf_map_free(&f), gs_fail(e, "binwidth %g rpm makes %zu bins over %g .. %g rpm; "
                                        "at most 100000 are allowed", binwidth, nb, lo, hi);
    double *sum = calloc(nb * f.ny, sizeof *sum);
    size_t *count = calloc(nb, sizeof *count);
    if (!sum || !count) {
        free(sum);
        free(count);
        tf_map_free(&f);
        return gs_fail(e, "out of memory for %zu rpm bins", nb);
    }
    /* average in the power domain (the mean of the squares of peak or rms
     * values), then back to the scale */
    const int squared = o->scale == SCALE_PEAK || o->scale == SCALE_RMS;
    for (size_t i = 0; i < f.nx; i++) {
        size_t b = (size_t)floor((f.x[i] - first) / binwidth);
        if (b >= nb)
            b = nb - 1;
        count[b]++;
        for (size_t j = 0; j < f.ny; j++) {
            double v = f.v[i * f.ny + j];
            sum[b * f.ny + j] += squared ? v * v : v;
        }
    }
    size_t filled = 0;
    for (size_t b = 0; b < nb; b++)
        filled += count[b] > 0;
    int rc = map_alloc(out, filled, f.ny, e);
    if (rc == GS_OK) {
        memcpy(out->y, f.y, f.ny * sizeof *f.y);
        size_t r = 0;
        for (size_t b = 0; b < nb; b++) {
            if (!count[b])
                continue;
            out->x[r] = first + ((double)b + 0.5) * binwidth;
            for (size_t j = 0; j < f.ny; j++) {
                double m = sum[b * f.ny + j] / (double)count[b];
                out->v[r * f.ny + j] = squared ? sqrt(m) : m;
            }
            r++;
        }
        out->nfft = f.nfft;
        out->df = f.df;
        out->opts = f.opts;
    }
    free(sum);
    free(count);
    tf_map_free(&f);
    return rc;
}
