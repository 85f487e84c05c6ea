/* fitcore.c - features, objective and the one-parameter search of `fit`
 * (fitcore.h states the method). */
#include "fitcore.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fit_feature_line(const fit_lines *L, int i, int *h, int *k)
{
    int per = 2 * L->kmax, j = i % per;
    *h = L->harm[i / per];
    *k = j < L->kmax ? j - L->kmax : j - L->kmax + 1;
}

void fit_feature_name(const fit_lines *L, int i, char *buf, size_t n)
{
    int h, k;
    fit_feature_line(L, i, &h, &k);
    int a = k < 0 ? -k : k;
    if (a == 1)
        snprintf(buf, n, "%dfm1%cfr1", h, k < 0 ? '-' : '+');
    else
        snprintf(buf, n, "%dfm1%c%dfr1", h, k < 0 ? '-' : '+', a);
}

static long line_bin(const spectrum *s, double f)
{
    if (!(f >= 0) || s->df <= 0)
        return -1;
    double b = floor(f / s->df + 0.5);
    if (b < 1 || b + 1 >= (double)s->nbins)
        return -1;
    return (long)b;
}

double fit_line_power(const spectrum *s, double f)
{
    long b = line_bin(s, f);
    if (b < 0)
        return 0;
    return s->value[b - 1] + s->value[b] + s->value[b + 1];
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double fit_line_floor(const spectrum *s, double f)
{
    long b = line_bin(s, f);
    if (b < 0)
        return 0;
    double v[2 * FIT_FLOOR_HALF];
    int n = 0;
    for (long j = b - FIT_FLOOR_HALF; j <= b + FIT_FLOOR_HALF; j++) {
        if (j < 1 || j >= (long)s->nbins || labs(j - b) <= 2)
            continue;
        v[n++] = s->value[j];
    }
    if (n == 0)
        return 0;
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    double med = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    return 3 * med;
}

int fit_power_spectrum(const double *x, size_t n, double fs, size_t seglen, size_t nseg_max, spectrum *out,
                       gs_err *e)
{
    if (seglen < 16 || seglen > n)
        return gs_fail(e, "fit: segments of %zu samples need a signal at least that long (it has %zu)",
                       seglen, n);
    size_t nseg = n / seglen;
    if (nseg_max && nseg > nseg_max)
        nseg = nseg_max;
    spectrum_opts o = {.window = WIN_HANN, .nfft = seglen, .overlap = 0, .scale = SCALE_POWER, .detrend = 1};
    return spectrum_compute(x + (n - nseg * seglen), nseg * seglen, fs, &o, out, e);
}

static double db_ratio(double num, double den)
{
    return 10 * log10(num / den);
}

/* The features of one power spectrum, without a model's floor. */
static int features_of(const spectrum *s, const fit_lines *L, double *f, double *carrier, gs_err *e)
{
    for (int j = 0; j < L->nharm; j++) {
        double fc = L->harm[j] * L->fm1;
        carrier[j] = fit_line_power(s, fc);
        double top = fc + (L->kmax + 1) * L->fr1 + (FIT_FLOOR_HALF + 1) * s->df;
        if (line_bin(s, top) < 0)
            return gs_fail(e, "fit: the line %dfm1 + %dfr1 (%.6g Hz) is beyond the record's band (%.6g Hz)",
                           L->harm[j], L->kmax, fc + L->kmax * L->fr1, s->fs / 2);
        if (!(carrier[j] > 0))
            return gs_fail(e, "fit: the record has no power at %dfm1 (%.6g Hz)", L->harm[j], fc);
    }
    int nf = fit_nfeat(L);
    for (int i = 0; i < nf; i++) {
        int h, k;
        fit_feature_line(L, i, &h, &k);
        double p = fit_line_power(s, h * L->fm1 + k * L->fr1);
        double c = carrier[i / (2 * L->kmax)];
        f[i] = p > 0 ? db_ratio(p, c) : -400;
    }
    return GS_OK;
}

/* The variance, in dB^2, that noise of floor N (the three bins' sum) gives
 * the power P of a line measured over nseg segments.  Per segment: the
 * three Hann bins of noise alone have a variance of 0.537 N^2 (their
 * complex values correlate by -2/3 and 1/6 at one and two bins); a line
 * of power S = P - N adds 2 mu sum_jk a_j a_k rho_jk = 1.30 S N (a
 * bin-centred line's bins are A, -A/2, -A/2; mu = N / 3, S = 1.5 A^2);
 * in dB by the delta method. */
static double noise_var(double P, double N, size_t nseg)
{
    if (!(P > 0) || !(N > 0))
        return 0;
    double S = fmax(P - N, 0), rel = (0.537 * N * N + 1.30 * S * N) / (P * P) / (double)nseg;
    double c = 10 / log(10);
    return c * c * rel;
}

int fit_record_make(const double *x, size_t n, double fs, size_t seglen, const fit_lines *L, fit_record *out,
                    gs_err *e)
{
    memset(out, 0, sizeof *out);
    int nf = fit_nfeat(L);
    if (L->nharm < 1 || L->nharm > FIT_HARM_MAX || L->kmax < 1 || L->kmax > FIT_K_MAX)
        return gs_fail(e, "fit: from 1 to %d harmonics and sideband orders 1 to %d, got %d and %d", FIT_HARM_MAX,
                       FIT_K_MAX, L->nharm, L->kmax);
    size_t nseg = seglen ? n / seglen : 0;
    if (nseg < 3)
        return gs_fail(e, "fit: the record has %zu samples, %zu segment(s) of %zu; its variance needs "
                       "at least 3 (%.4g s)", n, nseg, seglen, 3.0 * (double)seglen / fs);
    double *segf = malloc(nseg * (size_t)nf * sizeof *segf);
    if (!segf)
        return gs_fail(e, "fit: out of memory");
    spectrum one;
    double carrier[FIT_HARM_MAX];
    size_t off = n - nseg * seglen;     /* the last nseg segments, as the average's */
    for (size_t s = 0; s < nseg; s++) {
        if (fit_power_spectrum(x + off + s * seglen, seglen, fs, seglen, 1, &one, e) != GS_OK) {
            free(segf);
            return GS_ERR;
        }
        int rc = features_of(&one, L, segf + s * (size_t)nf, carrier, e);
        spectrum_free(&one);
        if (rc != GS_OK) {
            free(segf);
            return GS_ERR;
        }
    }
    if (fit_power_spectrum(x, n, fs, seglen, nseg, &out->avg, e) != GS_OK) {
        free(segf);
        return GS_ERR;
    }
    if (features_of(&out->avg, L, out->f, out->carrier, e) != GS_OK) {
        free(segf);
        fit_record_free(out);
        return GS_ERR;
    }
    out->nf = nf;
    out->nseg = nseg;
    out->seglen = seglen;
    out->fs = fs;
    for (int i = 0; i < nf; i++) {
        double m = 0, v = 0;
        for (size_t s = 0; s < nseg; s++)
            m += segf[s * (size_t)nf + i];
        m /= (double)nseg;
        for (size_t s = 0; s < nseg; s++) {
            double d = segf[s * (size_t)nf + i] - m;
            v += d * d;
        }
        v /= (double)(nseg - 1) * (double)nseg;
        int h, k;
        fit_feature_line(L, i, &h, &k);
        out->floor_sb[i] = fit_line_floor(&out->avg, h * L->fm1 + k * L->fr1);
        double pred = noise_var(fit_line_power(&out->avg, h * L->fm1 + k * L->fr1), out->floor_sb[i], nseg) +
                      noise_var(out->carrier[i / (2 * L->kmax)], fit_line_floor(&out->avg, h * L->fm1), nseg);
        out->var[i] = fmax(fmax(v, pred), FIT_SD_MIN * FIT_SD_MIN);
    }
    for (int j = 0; j < L->nharm; j++) {
        double fl = fit_line_floor(&out->avg, L->harm[j] * L->fm1);
        out->carrier_snr[j] = fl > 0 ? db_ratio(out->carrier[j], fl) : 400;
    }
    free(segf);
    return GS_OK;
}

void fit_record_free(fit_record *r)
{
    spectrum_free(&r->avg);
}

void fit_model_features(const spectrum *mod, const fit_lines *L, const fit_record *rec, double *f)
{
    for (int j = 0; j < L->nharm; j++) {
        double fc = L->harm[j] * L->fm1, pc = fit_line_power(mod, fc);
        double g = pc > 0 ? rec->carrier[j] / pc : 0;  /* the model's level to the record's */
        for (int k = 0; k < 2 * L->kmax; k++) {
            int i = j * 2 * L->kmax + k, h, kk;
            fit_feature_line(L, i, &h, &kk);
            double p = g * fit_line_power(mod, h * L->fm1 + kk * L->fr1) + rec->floor_sb[i];
            f[i] = p > 0 ? db_ratio(p, rec->carrier[j]) : -400;
        }
    }
}

double fit_objective(const fit_record *rec, const double *fmod)
{
    double J = 0;
    for (int i = 0; i < rec->nf; i++) {
        double d = rec->f[i] - fmod[i];
        J += d * d / rec->var[i];
    }
    return J;
}

double fit_threshold(int nf)
{
    return gsl_cdf_chisq_Qinv(0.001, nf);
}

/* ---- the search -------------------------------------------------------------- */

typedef struct search_ctx {
    fit_search *s;
    fit_eval_fn f;
    void *arg;
    gs_err *e;
    int failed;
} search_ctx;

/* J at x, from the points already evaluated or through f; kept in order. */
static int eval_at(search_ctx *c, double x, double *J)
{
    fit_search *s = c->s;
    int i = 0;
    while (i < s->npts && s->x[i] < x)
        i++;
    if (i < s->npts && s->x[i] == x) {
        *J = s->J[i];
        return GS_OK;
    }
    if (s->npts >= FIT_PTS_MAX)
        return gs_fail(c->e, "fit: the search took more than %d points", FIT_PTS_MAX);
    if (c->f(c->arg, x, J, c->e) != GS_OK)
        return GS_ERR;
    memmove(s->x + i + 1, s->x + i, (size_t)(s->npts - i) * sizeof s->x[0]);
    memmove(s->J + i + 1, s->J + i, (size_t)(s->npts - i) * sizeof s->J[0]);
    s->x[i] = x;
    s->J[i] = *J;
    s->npts++;
    return GS_OK;
}

static double brent_fn(double x, void *p)
{
    search_ctx *c = p;
    double J;
    if (c->failed)
        return 0;
    if (eval_at(c, x, &J) != GS_OK) {
        c->failed = 1;
        return 0;
    }
    return J;
}

static void gsl_quiet(const char *reason, const char *file, int line, int err)
{
    (void)reason, (void)file, (void)line, (void)err;
}

/* The least evaluated point. */
static void least(const fit_search *s, double *x, double *J)
{
    int m = 0;
    for (int i = 1; i < s->npts; i++)
        if (s->J[i] < s->J[m])
            m = i;
    *x = s->x[m];
    *J = s->J[m];
}

/* One end of the interval: from the best point in direction dir (-1, +1),
 * the first point above the level bounds the crossing; regula falsi on
 * J - level between it and the last point below, to the tolerance. */
static int interval_end(search_ctx *c, int dir, double level, double *end, int *open)
{
    fit_search *s = c->s;
    for (int iter = 0; iter < 8; iter++) {
        int b = 0;
        while (b < s->npts && s->x[b] != s->best)
            b++;
        int i = b, out = -1;
        while (i + dir >= 0 && i + dir < s->npts) {
            i += dir;
            if (s->J[i] > level) {
                out = i;
                break;
            }
        }
        if (out < 0) {
            *end = dir < 0 ? s->lo : s->hi;
            *open = 1;
            return GS_OK;
        }
        int in = out - dir;
        double xa = s->x[in], ja = s->J[in] - level, xb = s->x[out], jb = s->J[out] - level;
        double xc = xa + (xb - xa) * (-ja) / (jb - ja);
        *end = xc;
        *open = 0;
        if (fabs(xb - xa) <= fmax(s->tol, FIT_CI_RTOL * fabs(xc - s->best)))
            return GS_OK;
        /* keep each step away from the ends, so the bracket shrinks on both sides */
        double m = 0.1 * fabs(xb - xa);
        if (fabs(xc - xa) < m)
            xc = xa + (xb > xa ? m : -m);
        if (fabs(xb - xc) < m)
            xc = xb - (xb > xa ? m : -m);
        double J;
        if (eval_at(c, xc, &J) != GS_OK)
            return GS_ERR;
        if (J < s->Jmin) {          /* a lower point than Brent's: the interval is about it */
            s->best = xc;
            s->Jmin = J;
            level = J + s->dJ;
        }
    }
    return GS_OK;
}

int fit_search_run(fit_search *s, fit_eval_fn f, void *arg, gs_err *e)
{
    search_ctx c = {s, f, arg, e, 0};
    s->npts = 0;
    s->brent_iter = 0;
    if (!(s->dJ > 0))
        s->dJ = FIT_DCHI2;
    if (s->ngrid < 3 || s->ngrid > FIT_GRID_MAX || !(s->hi > s->lo) || !(s->tol > 0))
        return gs_fail(e, "fit: a range LO < HI and from 3 to %d grid points, got %.6g .. %.6g and %d",
                       FIT_GRID_MAX, s->lo, s->hi, s->ngrid);
    double *gx = s->gx, *gJ = s->gJ;
    for (int i = 0; i < s->ngrid; i++) {
        double u = (double)i / (s->ngrid - 1);
        gx[i] = s->lo + (s->hi - s->lo) * u * u;
        if (eval_at(&c, gx[i], &gJ[i]) != GS_OK)
            return GS_ERR;
    }
    s->grid_minima = 0;
    int m = 0;
    for (int i = 0; i < s->ngrid; i++) {
        int lower_left = i == 0 || gJ[i] < gJ[i - 1], lower_right = i == s->ngrid - 1 || gJ[i] < gJ[i + 1];
        if (lower_left && lower_right)
            s->grid_minima++;
        if (gJ[i] < gJ[m])
            m = i;
    }
    /* a bracket a < x < b with J(x) below both ends, for Brent */
    double a, b, x, Jx;
    int bracket = 0;
    if (m > 0 && m < s->ngrid - 1) {
        a = gx[m - 1], b = gx[m + 1], x = gx[m], Jx = gJ[m];
        bracket = 1;
    } else {
        int n = m == 0 ? 1 : s->ngrid - 2;
        a = fmin(gx[m], gx[n]), b = fmax(gx[m], gx[n]), x = 0.5 * (a + b);
        if (eval_at(&c, x, &Jx) != GS_OK)
            return GS_ERR;
        bracket = Jx < gJ[m];
    }
    if (bracket) {
        gsl_error_handler_t *old = gsl_set_error_handler(gsl_quiet);
        gsl_min_fminimizer *mz = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
        gsl_function F = {brent_fn, &c};
        int rc = mz ? gsl_min_fminimizer_set_with_values(mz, &F, x, Jx, a, brent_fn(a, &c), b, brent_fn(b, &c))
                    : GSL_ENOMEM;
        int status = GSL_CONTINUE;
        while (rc == GSL_SUCCESS && !c.failed && status == GSL_CONTINUE && s->brent_iter < 40) {
            s->brent_iter++;
            if (gsl_min_fminimizer_iterate(mz) != GSL_SUCCESS)
                break;
            status = gsl_min_test_interval(gsl_min_fminimizer_x_lower(mz), gsl_min_fminimizer_x_upper(mz),
                                           s->tol, FIT_RTOL);
        }
        if (mz)
            gsl_min_fminimizer_free(mz);
        gsl_set_error_handler(old);
        if (c.failed)
            return GS_ERR;
        if (rc == GSL_ENOMEM)
            return gs_fail(e, "fit: out of memory");
    }
    least(s, &s->best, &s->Jmin);
    if (s->explain_max > 0 && s->Jmin > s->explain_max) {
        s->ci_lo = s->ci_hi = NAN;
        s->lo_open = s->hi_open = 0;
        return GS_OK;
    }
    if (interval_end(&c, -1, s->Jmin + s->dJ, &s->ci_lo, &s->lo_open) != GS_OK)
        return GS_ERR;
    double best = s->best;
    if (interval_end(&c, +1, s->Jmin + s->dJ, &s->ci_hi, &s->hi_open) != GS_OK)
        return GS_ERR;
    if (s->best != best && interval_end(&c, -1, s->Jmin + s->dJ, &s->ci_lo, &s->lo_open) != GS_OK)
        return GS_ERR;
    return GS_OK;
}

int fit_search_minima(const fit_search *s, double below)
{
    int n = 0;
    for (int i = 0; i < s->npts; i++)
        if (s->J[i] < below && (i == 0 || s->J[i] < s->J[i - 1]) && (i == s->npts - 1 || s->J[i] < s->J[i + 1]))
            n++;
    return n;
}

double fit_interval_level(size_t nseg)
{
    if (nseg < 2)
        return NAN;
    double t = gsl_cdf_tdist_Pinv(0.975, (double)(nseg - 1));
    return t * t;
}

double fit_search_profile(const fit_search *s, double x)
{
    if (s->npts == 0)
        return NAN;
    if (x <= s->x[0])
        return s->J[0];
    for (int i = 1; i < s->npts; i++)
        if (x <= s->x[i])
            return s->J[i - 1] + (s->J[i] - s->J[i - 1]) * (x - s->x[i - 1]) / (s->x[i] - s->x[i - 1]);
    return s->J[s->npts - 1];
}
