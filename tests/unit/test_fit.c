/* test_fit.c - the numerical core of `fit` (src/fitcore.c):
 *   - features of a synthetic record (carriers at h fm1 with sidebands of
 *     known amplitude ratios, placed off the bin centres) equal the ratios
 *     in dB, and do not change when the gain is scaled by 0.37;
 *   - the noise floor of white noise of known variance against its
 *     expected power per bin (Hann, power scaling);
 *   - a healthy record (no sidebands) against a model with none: the
 *     record's floor added to the model's sideband makes J small, not
 *     infinite; the same record against a model with -10 dB sidebands
 *     makes it large;
 *   - the search (grid, Brent, regula falsi) on closed-form objectives:
 *     an interior minimum and its interval, a minimum at the range's end
 *     (the interval open there), two minima counted on the grid and
 *     below a level, each point evaluated once;
 *   - the chi-square threshold and the interval's t-quantile level
 *     against their tabulated values;
 *   - bad input refused with its exact message. */
#include "check.h"
#include "fitcore.h"

#include <stdlib.h>

#define FS 20000.0
#define FR1 20.6667
#define FM1 (30 * FR1)

static double gauss(unsigned long long *s)
{
    double u1, u2;
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    u1 = ((*s >> 11) + 0.5) / 9007199254740992.0;
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    u2 = ((*s >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2 * log(u1)) * cos(2 * PI * u2);
}

/* carriers at 3, 4, 5 fm1 with amplitude 1, sidebands +-fr1 at r1, +-2fr1 at r2 */
static double *synth(size_t n, double gain, double r1, double r2, double noise, unsigned long long seed)
{
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) {
        double t = i / FS, v = 0;
        for (int h = 3; h <= 5; h++) {
            double fc = h * FM1;
            v += cos(2 * PI * fc * t + h);
            v += r1 * (cos(2 * PI * (fc + FR1) * t) + cos(2 * PI * (fc - FR1) * t + 1));
            v += r2 * (cos(2 * PI * (fc + 2 * FR1) * t + 2) + cos(2 * PI * (fc - 2 * FR1) * t));
        }
        x[i] = gain * v;
    }
    for (size_t i = 0; noise > 0 && i < n; i++)
        x[i] += gain * noise * gauss(&seed);
    return x;
}

static const fit_lines lines = {FM1, FR1, 3, {3, 4, 5}, 2};

static void test_features(void)
{
    size_t seglen = (size_t)lround(FIT_SEG_FR1_BINS / FR1 * FS), n = 6 * seglen;
    double *x = synth(n, 1, 0.2, 0.05, 0, 1);
    fit_record r, g;
    gs_err e;
    check_int(fit_record_make(x, n, FS, seglen, &lines, &r, &e), GS_OK, "fit_record_make on a synthetic record");
    check_int(r.nf, 12, "12 features: 3 harmonics, sidebands +-1, +-2");
    check_int((long)r.nseg, 6, "6 segments");
    char name[32];
    fit_feature_name(&lines, 0, name, sizeof name);
    check_str(name, "3fm1-2fr1", "feature 0's name");
    fit_feature_name(&lines, 6, name, sizeof name);
    check_str(name, "4fm1+fr1", "feature 6's name");
    double worst = 0;
    for (int i = 0; i < r.nf; i++) {
        int h, k;
        fit_feature_line(&lines, i, &h, &k);
        double want = 20 * log10(abs(k) == 1 ? 0.2 : 0.05);
        worst = fmax(worst, fabs(r.f[i] - want));
    }
    check_abs(worst, 0, 0.3, "features: worst |dB - 20 log10 ratio| (lines off the bin centres)");
    for (int i = 0; i < (int)n; i++)
        x[i] *= 0.37;
    check_int(fit_record_make(x, n, FS, seglen, &lines, &g, &e), GS_OK, "the record at a gain of 0.37");
    worst = 0;
    for (int i = 0; i < r.nf; i++)
        worst = fmax(worst, fabs(r.f[i] - g.f[i]));
    check_abs(worst, 0, 1e-9, "features do not depend on the gain (worst difference, dB)");
    /* the record against itself as the model: J is 0 plus the floor's share */
    double fm[FIT_FEAT_MAX];
    fit_model_features(&r.avg, &lines, &r, fm);
    check_abs(fit_objective(&r, fm), 0, 0.5, "a noiseless record against itself: J near 0");
    fit_record_free(&r);
    fit_record_free(&g);
    free(x);
}

static void test_floor(void)
{
    size_t seglen = 4096, n = 16 * seglen;
    double sigma = 0.3, *x = malloc(n * sizeof *x);
    unsigned long long seed = 7;
    for (size_t i = 0; i < n; i++)
        x[i] = sigma * gauss(&seed);
    spectrum s;
    gs_err e;
    check_int(fit_power_spectrum(x, n, FS, seglen, 0, &s, &e), GS_OK, "power spectrum of white noise");
    /* E P_k = 2 sigma^2 S2 / S1^2 = 2 sigma^2 enbw / nfft; the median of a
     * chi-square of 32 degrees of freedom is 0.979 of its mean */
    double want = 3 * 0.979 * 2 * sigma * sigma * window_enbw(WIN_HANN, seglen) / seglen;
    check_rel(fit_line_floor(&s, 2500), want, 0.15, "floor of white noise at 2500 Hz (3 bins)");
    check_rel(fit_line_floor(&s, 1000), want, 0.15, "floor of white noise at 1000 Hz (3 bins)");
    spectrum_free(&s);
    free(x);
}

static void test_healthy(void)
{
    size_t seglen = (size_t)lround(FIT_SEG_FR1_BINS / FR1 * FS), n = 4 * seglen;
    double *rec = synth(n, 0.37, 0, 0, 0.05, 3), *mod0 = synth(4 * seglen, 1, 0, 0, 0, 0),
           *mod1 = synth(4 * seglen, 1, 0.316, 0.1, 0, 0);
    fit_record r;
    gs_err e;
    check_int(fit_record_make(rec, n, FS, seglen, &lines, &r, &e), GS_OK, "a noisy healthy record");
    spectrum s0, s1;
    fit_power_spectrum(mod0, 4 * seglen, FS, seglen, 0, &s0, &e);
    fit_power_spectrum(mod1, 4 * seglen, FS, seglen, 0, &s1, &e);
    double f0[FIT_FEAT_MAX], f1[FIT_FEAT_MAX];
    fit_model_features(&s0, &lines, &r, f0);
    fit_model_features(&s1, &lines, &r, f1);
    double J0 = fit_objective(&r, f0), J1 = fit_objective(&r, f1), thr = fit_threshold(r.nf);
    int finite = 1;
    for (int i = 0; i < r.nf; i++)
        finite &= isfinite(f0[i]) && f0[i] > -200;
    check_true(finite, "a model without sidebands: its features are finite (the record's floor added)");
    CHECK_REPORT(J0 < thr, "healthy record, healthy model: J %.3g below the threshold %.3g", J0, thr);
    CHECK_REPORT(J1 > 10 * thr, "healthy record, -10 dB sidebands: J %.3g above 10 x the threshold %.3g", J1, thr);
    fit_record_free(&r);
    spectrum_free(&s0);
    spectrum_free(&s1);
    free(rec);
    free(mod0);
    free(mod1);
}

typedef struct counter {
    int calls;
    int kind;
} counter;

static int objective(void *arg, double x, double *J, gs_err *e)
{
    (void)e;
    counter *c = arg;
    c->calls++;
    if (c->kind == 0)
        *J = pow((x - 70e-6) / 5e-6, 2) + 3;
    else if (c->kind == 1)
        *J = pow(x / 10e-6, 2) + 1;
    else
        *J = fmin(pow((x - 100e-6) / 20e-6, 2), pow((x - 400e-6) / 20e-6, 2) + 2);
    return GS_OK;
}

static void test_search(void)
{
    gs_err e;
    counter c = {0, 0};
    fit_search s = {.lo = 0, .hi = 500e-6, .ngrid = 9, .tol = 0.5e-6};
    check_int(fit_search_run(&s, objective, &c, &e), GS_OK, "search of an interior minimum");
    check_abs(s.best * 1e6, 70, 0.5, "its minimum, um");
    check_abs(s.Jmin, 3, 0.01, "J at the minimum");
    check_abs(s.ci_lo * 1e6, 70 - 5 * sqrt(FIT_DCHI2), 0.5, "interval's low end, um");
    check_abs(s.ci_hi * 1e6, 70 + 5 * sqrt(FIT_DCHI2), 0.5, "interval's high end, um");
    check_int(s.lo_open + s.hi_open, 0, "both ends inside the range");
    check_int(s.grid_minima, 1, "one minimum on the grid");
    check_int(c.calls, s.npts, "each point evaluated once");
    CHECK_REPORT(c.calls <= 30, "points evaluated: %d (at most 30)", c.calls);

    c = (counter){0, 1};
    s = (fit_search){.lo = 0, .hi = 500e-6, .ngrid = 9, .tol = 0.5e-6};
    check_int(fit_search_run(&s, objective, &c, &e), GS_OK, "search of a minimum at the range's end");
    check_abs(s.best * 1e6, 0, 0.5, "its minimum, um");
    check_int(s.lo_open, 1, "the interval reaches the range's low end");
    check_abs(s.ci_lo, 0, 0, "its low end is the range's");
    check_abs(s.ci_hi * 1e6, 10 * sqrt(FIT_DCHI2), 0.5, "its high end, um");

    c = (counter){0, 2};
    s = (fit_search){.lo = 0, .hi = 500e-6, .ngrid = 9, .tol = 0.5e-6};
    check_int(fit_search_run(&s, objective, &c, &e), GS_OK, "search of two minima");
    check_int(s.grid_minima, 2, "two minima on the grid");
    check_int(fit_search_minima(&s, 1), 1, "one minimum of the profile below J = 1 (the other's J is 2)");
    check_int(fit_search_minima(&s, 5), 2, "two below J = 5");
    check_abs(s.best * 1e6, 100, 0.5, "the lower one found, um");

    s = (fit_search){.lo = 0, .hi = 500e-6, .ngrid = 2, .tol = 0.5e-6};
    check_int(fit_search_run(&s, objective, &c, &e), GS_ERR, "two grid points refused");
    check_str(e.msg, "fit: a range LO < HI and from 3 to 33 grid points, got 0 .. 0.0005 and 2", "its message");
}

static void test_bad(void)
{
    gs_err e;
    fit_record r;
    double x[3000] = {0};
    check_int(fit_record_make(x, 3000, FS, 1000, &lines, &r, &e), GS_ERR, "a record of a silent signal");
    check_str(e.msg, "fit: the record has no power at 3fm1 (1860 Hz)", "its message");
    check_int(fit_record_make(x, 2000, FS, 1000, &lines, &r, &e), GS_ERR, "a record of 2 segments");
    check_str(e.msg, "fit: the record has 2000 samples, 2 segment(s) of 1000; its variance needs at least 3 (0.15 s)",
              "its message");
    fit_lines hi = {FM1, FR1, 1, {20}, 1};
    check_int(fit_record_make(x, 3000, FS, 1000, &hi, &r, &e), GS_ERR, "a line above the band");
    check_str(e.msg, "fit: the line 20fm1 + 1fr1 (12420.7 Hz) is beyond the record's band (10000 Hz)", "its message");
    check_rel(fit_threshold(12), 32.909, 1e-4, "chi-square 99.9 % quantile, 12 dof");
    check_rel(fit_interval_level(4), 3.182446 * 3.182446, 1e-6, "interval level of 4 segments: t(0.975, 3)^2");
    check_rel(fit_interval_level(100000), FIT_DCHI2, 1e-3, "... of many: the chi-square's 3.84");
}

void test_fit(void)
{
    test_features();
    test_floor();
    test_healthy();
    test_search();
    test_bad();
}
