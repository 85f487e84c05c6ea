/* analysis.c - see analysis.h; the formulas are in docs/analysis.md. */
#include "analysis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fftw3.h>

#define PI 3.14159265358979323846

/* ---- FFTW plans, one per length, kept ---------------------------------- */

typedef struct fft_plan {
    size_t n;
    double *in;
    fftw_complex *out;
    fftw_plan plan;
    unsigned long used;
} fft_plan;

#define PLANS_MAX 12
static fft_plan plans[PLANS_MAX];
static unsigned long plan_clock;

static void plan_drop(fft_plan *p)
{
    if (p->plan)
        fftw_destroy_plan(p->plan);
    fftw_free(p->in);
    fftw_free(p->out);
    memset(p, 0, sizeof *p);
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
    slot->in = fftw_malloc(n * sizeof *slot->in);
    slot->out = fftw_malloc((n / 2 + 1) * sizeof *slot->out);
    if (slot->in && slot->out)
        slot->plan = fftw_plan_dft_r2c_1d((int)n, slot->in, slot->out, FFTW_ESTIMATE);
    if (!slot->plan) {
        plan_drop(slot);
        gs_fail(e, "out of memory for an FFT of %zu points", n);
        return NULL;
    }
    slot->n = n;
    slot->used = ++plan_clock;
    return slot;
}

void analysis_cleanup(void)
{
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

double window_enbw(window_kind w, size_t n)
{
    double *buf = malloc(n * sizeof *buf);
    if (!buf)
        return NAN;
    window_fill(w, n, buf);
    double s1 = 0, s2 = 0;
    for (size_t i = 0; i < n; i++) {
        s1 += buf[i];
        s2 += buf[i] * buf[i];
    }
    free(buf);
    return (double)n * s2 / (s1 * s1);
}

/* ---- segments ------------------------------------------------------------- */

/* What every segment transform needs, set up once per call. */
typedef struct segmenter {
    size_t nfft, nbins, step;
    double *w;
    double denom;           /* S1^2, or fs S2 for psd */
    fft_plan *plan;
    spectrum_opts opts;
} segmenter;

static void segmenter_free(segmenter *g)
{
    free(g->w);
    g->w = NULL;
}

static int segmenter_init(segmenter *g, size_t nfft, double fs, const spectrum_opts *o, gs_err *e)
{
    memset(g, 0, sizeof *g);
    g->opts = *o;
    g->nfft = nfft;
    g->nbins = nfft / 2 + 1;
    size_t ov = (size_t)llround(o->overlap * (double)nfft);
    g->step = ov < nfft ? nfft - ov : 1;
    g->w = malloc(nfft * sizeof *g->w);
    if (!g->w)
        return gs_fail(e, "out of memory for a window of %zu points", nfft);
    window_fill(o->window, nfft, g->w);
    double s1 = 0, s2 = 0;
    for (size_t i = 0; i < nfft; i++) {
        s1 += g->w[i];
        s2 += g->w[i] * g->w[i];
    }
    g->denom = o->scale == SCALE_PSD ? fs * s2 : s1 * s1;
    g->plan = plan_for(nfft, e);
    if (!g->plan) {
        segmenter_free(g);
        return GS_ERR;
    }
    return GS_OK;
}

/* Add the one-sided power-like values q_k = c_k |X_k|^2 / denom of the
 * segment x[0..nfft-1] to acc (c_k = 2 but at DC and Nyquist). */
static void segment_add(const segmenter *g, const double *x, double *acc)
{
    const size_t n = g->nfft;
    double mean = 0;
    if (g->opts.detrend) {
        for (size_t i = 0; i < n; i++)
            mean += x[i];
        mean /= (double)n;
    }
    double *in = g->plan->in;
    for (size_t i = 0; i < n; i++)
        in[i] = (x[i] - mean) * g->w[i];
    fftw_execute(g->plan->plan);
    const fftw_complex *X = g->plan->out;
    for (size_t k = 0; k < g->nbins; k++) {
        double c = (k == 0 || (n % 2 == 0 && k == n / 2)) ? 1 : 2;
        acc[k] += c * (X[k][0] * X[k][0] + X[k][1] * X[k][1]) / g->denom;
    }
}

/* q (already averaged) to the scale's values, in place. */
static void finish_scale(double *q, size_t nbins, size_t nfft, spectrum_scale scale)
{
    for (size_t k = 0; k < nbins; k++) {
        double c = (k == 0 || (nfft % 2 == 0 && k == nfft / 2)) ? 1 : 2;
        switch (scale) {
        case SCALE_PEAK: q[k] = sqrt(c * q[k]); break;
        case SCALE_RMS: q[k] = sqrt(q[k]); break;
        case SCALE_POWER:
        case SCALE_PSD: break;
        }
    }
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

int spectrum_compute(const double *x, size_t n, double fs, const spectrum_opts *o, spectrum *out,
                     gs_err *e)
{
    memset(out, 0, sizeof *out);
    size_t nfft = o->nfft ? o->nfft : n;
    if (check_opts(n, nfft, o, e) != GS_OK)
        return GS_ERR;
    segmenter g;
    if (segmenter_init(&g, nfft, fs, o, e) != GS_OK)
        return GS_ERR;
    out->freq = malloc(g.nbins * sizeof *out->freq);
    out->value = calloc(g.nbins, sizeof *out->value);
    if (!out->freq || !out->value) {
        segmenter_free(&g);
        spectrum_free(out);
        return gs_fail(e, "out of memory for a spectrum of %zu bins", g.nbins);
    }
    size_t segs = 1 + (n - nfft) / g.step;
    for (size_t s = 0; s < segs; s++)
        segment_add(&g, x + s * g.step, out->value);
    for (size_t k = 0; k < g.nbins; k++) {
        out->value[k] /= (double)segs;
        out->freq[k] = (double)k * fs / (double)nfft;
    }
    finish_scale(out->value, g.nbins, nfft, o->scale);
    out->nfft = nfft;
    out->nbins = g.nbins;
    out->segments = segs;
    out->fs = fs;
    out->df = fs / (double)nfft;
    out->enbw = window_enbw(o->window, nfft);
    out->opts = *o;
    out->opts.nfft = nfft;
    segmenter_free(&g);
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

static int map_alloc(tf_map *m, size_t nx, size_t ny, gs_err *e)
{
    memset(m, 0, sizeof *m);
    m->x = malloc(nx * sizeof *m->x);
    m->y = malloc(ny * sizeof *m->y);
    m->v = calloc(nx * ny, sizeof *m->v);
    if (!m->x || !m->y || !m->v) {
        tf_map_free(m);
        return gs_fail(e, "out of memory for a map of %zu x %zu", nx, ny);
    }
    m->nx = nx;
    m->ny = ny;
    return GS_OK;
}

/* Frames starting at start[i], one row of m each, with the frequency axis
 * filled; no averaging. */
static int frames_fill(const double *x, double fs, const segmenter *g, const size_t *start, size_t nx,
                       tf_map *m, gs_err *e)
{
    if (map_alloc(m, nx, g->nbins, e) != GS_OK)
        return GS_ERR;
    for (size_t j = 0; j < g->nbins; j++)
        m->y[j] = (double)j * fs / (double)g->nfft;
    for (size_t i = 0; i < nx; i++) {
        double *row = m->v + i * g->nbins;
        segment_add(g, x + start[i], row);
        finish_scale(row, g->nbins, g->nfft, g->opts.scale);
    }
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
    segmenter g;
    if (segmenter_init(&g, nfft, fs, o, e) != GS_OK)
        return GS_ERR;
    size_t nx = 1 + (n - nfft) / g.step;
    size_t *start = calloc(nx, sizeof *start);
    if (!start) {
        segmenter_free(&g);
        return gs_fail(e, "out of memory for %zu frames", nx);
    }
    for (size_t i = 0; i < nx; i++)
        start[i] = i * g.step;
    int rc = frames_fill(x, fs, &g, start, nx, out, e);
    if (rc == GS_OK)
        for (size_t i = 0; i < nx; i++)
            out->x[i] = t0 + ((double)start[i] + 0.5 * (double)nfft) / fs;
    free(start);
    segmenter_free(&g);
    return rc;
}

static void range_of(const double *v, size_t n, double *lo, double *hi)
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
    if (segmenter_init(&g, nfft, fs, o, e) != GS_OK)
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
    segmenter_free(&g);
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
 * anti-aliasing filter already ends the signal's band. */
#define TAPS_HALF 10
#define PHASES 512
static double kernel[PHASES + 1][2 * TAPS_HALF];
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
        for (int k = 0; k < 2 * TAPS_HALF; k++) {
            kernel[p][k] = kaiser_sinc(u - (k - TAPS_HALF + 1), TAPS_HALF, 6.0);
            sum += kernel[p][k];
        }
        for (int k = 0; k < 2 * TAPS_HALF; k++)
            kernel[p][k] /= sum;   /* DC exact */
    }
    kernel_ready = 1;
}

/* x at the fractional sample position i + u (0 <= u < 1); the ends are
 * held at the first and last samples. */
static double interp_at(const double *x, size_t n, size_t i, double u)
{
    double pu = u * PHASES;
    int p = (int)pu;
    if (p >= PHASES)
        p = PHASES - 1;
    double a = pu - p, sum = 0;
    for (int k = 0; k < 2 * TAPS_HALF; k++) {
        long j = (long)i + k - TAPS_HALF + 1;
        double v = x[j < 0 ? 0 : (j >= (long)n ? (long)n - 1 : j)];
        sum += v * ((1 - a) * kernel[p][k] + a * kernel[p + 1][k]);
    }
    return sum;
}

int order_resample(const double *x, const double *rpm, size_t n, double fs, double max_order,
                   order_signal *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    if (n < 4)
        return gs_fail(e, "order tracking needs at least 4 samples, got %zu", n);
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
    size_t i = 0;
    for (size_t j = 0; j < m; j++) {
        double target = (double)j / spr;
        while (i + 2 < n && rev[i + 1] <= target)
            i++;
        /* the time between the two samples whose angles bracket the target,
         * with the speed taken linear between them: solve the quadratic
         * the trapezoidal angle becomes */
        double r0 = rpm[i] / 60, r1 = rpm[i + 1] / 60, d = (target - rev[i]) * fs;
        double slope = r1 - r0, u;
        if (fabs(slope) < 1e-12 * r0)
            u = d / r0;
        else
            u = (-r0 + sqrt(fmax(r0 * r0 + 2 * slope * d, 0))) / slope;
        u = u < 0 ? 0 : u > 1 ? 1 : u;   /* (rounding) */
        xa[j] = interp_at(x, n, i, u);
        ra[j] = rpm[i] + u * (rpm[i + 1] - rpm[i]);
    }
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
            for (size_t j = 0; j < md; j++) {
                long c = (long)(j * D);
                double acc = 0;
                for (size_t k = 0; k < taps; k++) {
                    long q = c + (long)k - (long)half;
                    acc += h[k] * xa[q < 0 ? 0 : (q >= (long)m ? (long)m - 1 : q)];
                }
                xd[j] = acc;
                rd[j] = ra[c];
            }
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

/* ---- peaks ------------------------------------------------------------------------ */

static int peak_cmp(const void *a, const void *b)
{
    const spectral_peak *p = a, *q = b;
    return p->value < q->value ? 1 : p->value > q->value ? -1 : (p->bin > q->bin) - (p->bin < q->bin);
}

size_t peaks_find(const spectrum *s, double min_value, spectral_peak *out, size_t nmax)
{
    if (s->nbins < 3 || nmax == 0)
        return 0;
    size_t count = 0, cap = 0;
    spectral_peak *all = NULL;
    const double *v = s->value;
    const int power = s->opts.scale == SCALE_POWER || s->opts.scale == SCALE_PSD;
    for (size_t k = 1; k + 1 < s->nbins; k++) {
        if (!(v[k] > v[k - 1] && v[k] >= v[k + 1]) || v[k] < min_value)
            continue;
        if (count == cap) {
            cap = cap ? 2 * cap : 256;
            spectral_peak *grown = realloc(all, cap * sizeof *all);
            if (!grown)
                break;
            all = grown;
        }
        spectral_peak *p = &all[count++];
        memset(p, 0, sizeof *p);
        p->bin = k;
        p->freq = s->freq[k];
        p->value = v[k];
        if (v[k - 1] > 0 && v[k + 1] > 0) {
            /* the parabola through the log amplitudes (half the log power) */
            double f = power ? 0.5 : 1;
            double a = f * log(v[k - 1]), b = f * log(v[k]), c = f * log(v[k + 1]);
            double den = a - 2 * b + c;
            if (den < 0) {
                double d = 0.5 * (a - c) / den;
                p->freq = ((double)k + d) * s->df;
                p->value = exp((b - 0.25 * (a - c) * d) / f);
            }
        }
    }
    if (count)
        qsort(all, count, sizeof *all, peak_cmp);
    size_t n = count < nmax ? count : nmax;
    if (n)
        memcpy(out, all, n * sizeof *all);
    free(all);
    return n;
}

void kinematics_at(double rpm1, int z1, int z2, int z3, int z4, kinematics *k)
{
    k->fr[0] = rpm1 / 60;
    k->fr[1] = k->fr[0] * z1 / z2;
    k->fr[2] = k->fr[1] * z3 / z4;
    k->fm[0] = z1 * k->fr[0];
    k->fm[1] = z3 * k->fr[1];
}

typedef struct label_cand {
    double freq;            /* the source's kinematic frequency */
    int complexity;
    int order;              /* generation order, for equal complexity */
    char name[32];
} label_cand;

static int cand_cmp(const void *a, const void *b)
{
    const label_cand *p = a, *q = b;
    if (p->complexity != q->complexity)
        return p->complexity - q->complexity;
    return p->order - q->order;
}

static void multiple(char *buf, size_t n, int k, const char *what)
{
    if (k == 1)
        snprintf(buf, n, "%s", what);
    else
        snprintf(buf, n, "%d%s", k, what);
}

#define CANDS_MAX 16

static void add_cand(label_cand *c, int *nc, double freq, int complexity, const char *name)
{
    if (*nc >= CANDS_MAX)
        return;
    c[*nc].freq = freq;
    c[*nc].complexity = complexity;
    c[*nc].order = *nc;
    snprintf(c[*nc].name, sizeof c[*nc].name, "%s", name);
    (*nc)++;
}

void peaks_label(spectral_peak *p, size_t n, const kinematics *k, double tol)
{
    static const char *const fr_names[3] = {"fr1", "fr2", "fr3"};
    static const char *const fm_names[2] = {"fm1", "fm2"};
    /* the shafts each mesh turns with: stage 1 fr1 fr2, stage 2 fr2 fr3 */
    static const int mesh_shafts[2][2] = {{0, 1}, {1, 2}};
    for (size_t i = 0; i < n; i++) {
        label_cand c[CANDS_MAX];
        int nc = 0;
        const double f = p[i].freq;
        char name[32], base[16], side[16];
        for (int j = 0; j < 3; j++)
            for (int h = 1; h <= 5; h++)
                if (fabs(f - h * k->fr[j]) <= tol) {
                    multiple(name, sizeof name, h, fr_names[j]);
                    add_cand(c, &nc, h * k->fr[j], h, name);
                }
        for (int m = 0; m < 2; m++) {
            int hmax = (int)floor((f + 3 * k->fr[mesh_shafts[m][0]] + tol) / k->fm[m]);
            for (int h = 1; h <= hmax + 1; h++) {
                double fh = h * k->fm[m];
                multiple(base, sizeof base, h, fm_names[m]);
                if (fabs(f - fh) <= tol)
                    add_cand(c, &nc, fh, h, base);
                for (int s = 0; s < 2; s++) {
                    int j = mesh_shafts[m][s];
                    for (int q = 1; q <= 3; q++)
                        for (int sign = -1; sign <= 1; sign += 2)
                            if (fabs(f - (fh + sign * q * k->fr[j])) <= tol) {
                                multiple(side, sizeof side, q, fr_names[j]);
                                snprintf(name, sizeof name, "%s%c%s", base, sign > 0 ? '+' : '-', side);
                                add_cand(c, &nc, fh + sign * q * k->fr[j], h + q + 1, name);
                            }
                }
            }
        }
        qsort(c, (size_t)nc, sizeof *c, cand_cmp);
        p[i].label[0] = 0;
        size_t used = 0;
        /* the simplest source that fits, and those at exactly its
         * frequency (coincidences of the train, fm1 = 3 fm2); others that
         * only fall within the tolerance are not told apart by this
         * resolution, and the simplest stands for them */
        for (int j = 0, named = 0; j < nc && named < 4; j++) {
            if (fabs(c[j].freq - c[0].freq) > 1e-9 * c[0].freq)
                continue;
            int w = snprintf(p[i].label + used, sizeof p[i].label - used, "%s%s", named++ ? "=" : "",
                             c[j].name);
            if (w < 0 || (size_t)w >= sizeof p[i].label - used)
                break;
            used += (size_t)w;
        }
    }
}
