/* test_dsp.c - filters, envelope, kurtogram, integration and cepstrum
 * (src/filter.c, envelope.c, kurtogram.c, freqint.c, cepstrum.c) against
 * scipy/numpy and closed forms:
 *   - zero-phase Butterworth low/high/band-pass against scipy's
 *     sosfiltfilt(butter(.., output='sos')) on the same input (offset and
 *     ramp included, so the odd padding and the initial states count);
 *     the cascade's |H|^2 against the Butterworth closed form through the
 *     bilinear map; refusals with their exact messages;
 *   - the analytic signal against scipy.signal.hilbert (even and odd n);
 *     the envelope of an AM carrier against A (1 + m cos); the envelope
 *     spectrum's line at the modulation frequency against m A;
 *   - the kurtogram against a numpy translation of Antoni's K_wpQ, and the
 *     band it picks for an impulse train in noise;
 *   - integration of bin-centred sines against A / (2 pi f)^k (closed
 *     form), the band's edges, the ISO velocity rms;
 *   - the real cepstrum against numpy, and an echo's rahmonics against
 *     the series of log|1 + a e^{-j w tau}|.
 * References in tests/ref/dsp/, written by
 *     /usr/bin/python3 tests/ref/make_dsp_refs.py
 * which regenerates the inputs from the same LCG as lcg_noise() here. */
#include "dsp.h"
#include "check.h"

#include <complex.h>
#include <stdlib.h>

#define REF_DIR "tests/ref/dsp/"

static void check_le(double obs, double tol, const char *what)
{
    CHECK_REPORT(isfinite(obs) && obs <= tol, "%s: observed %.3g, tolerance %.3g", what, obs, tol);
}

/* Knuth's MMIX LCG in [-1, 1), as make_dsp_refs.py's lcg_noise */
static double *lcg_noise(size_t n, unsigned long long seed)
{
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; x && i < n; i++) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        x[i] = (double)(seed >> 11) / 4503599627370496.0 - 1.0;
    }
    return x;
}

/* A comma-separated table, '#' lines skipped; NULL (a failed check) when
 * unreadable or ragged. */
static double *read_table(const char *name, size_t *rows, size_t *cols)
{
    char path[256];
    snprintf(path, sizeof path, REF_DIR "%s", name);
    FILE *f = fopen(path, "r");
    if (!f) {
        check_true(0, "reference file opens (run from the repository's top; regenerate with "
                      "/usr/bin/python3 tests/ref/make_dsp_refs.py)");
        printf("# cannot open %s\n", path);
        return NULL;
    }
    size_t cap = 1024, n = 0, r = 0, c = 0;
    double *v = malloc(cap * sizeof *v);
    static char line[16384];
    int ok = v != NULL;
    while (ok && fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        size_t here = 0;
        char *p = line, *end;
        for (;;) {
            double d = strtod(p, &end);
            if (end == p)
                break;
            if (n == cap) {
                double *g = realloc(v, 2 * cap * sizeof *v);
                if (!g) {
                    ok = 0;
                    break;
                }
                v = g, cap *= 2;
            }
            v[n++] = d;
            here++;
            p = end;
            while (*p == ',')
                p++;
        }
        if (r == 0)
            c = here;
        else if (here != c)
            ok = 0;
        r++;
    }
    fclose(f);
    if (!ok || r == 0) {
        free(v);
        check_true(0, "reference file is a rectangular table of numbers");
        return NULL;
    }
    *rows = r, *cols = c;
    return v;
}

/* max |a - b| / max |b| (strides sa, sb) */
static double err_rel_to_max(const double *a, size_t sa, const double *b, size_t sb, size_t n)
{
    double emax = 0, bmax = 0;
    for (size_t i = 0; i < n; i++) {
        emax = fmax(emax, fabs(a[i * sa] - b[i * sb]));
        bmax = fmax(bmax, fabs(b[i * sb]));
    }
    return bmax > 0 ? emax / bmax : emax;
}

static double complex cascade_at(const sos_filter *f, double w)
{
    double complex z1 = cexp(-I * w), z2 = z1 * z1, h = 1;
    for (size_t i = 0; i < f->nsec; i++) {
        const double *s = f->s[i];
        h *= (s[0] + s[1] * z1 + s[2] * z2) / (s[3] + s[4] * z1 + s[5] * z2);
    }
    return h;
}

/* ---- filters ------------------------------------------------------------ */

static void test_filters(void)
{
    const double fs = 10000;
    const size_t n = 600;
    static const struct {
        filter_kind kind;
        int order;
        double f1, f2;
        const char *what;
    } cs[] = {
        {FILTER_LOW, 4, 1000, 0, "low-pass order 4 at 1 kHz"},
        {FILTER_HIGH, 3, 500, 0, "high-pass order 3 at 500 Hz"},
        {FILTER_BAND, 4, 1000, 3000, "band-pass order 4, 1-3 kHz"},
        {FILTER_BAND, 5, 200, 400, "band-pass order 5, 200-400 Hz"},
        {FILTER_LOW, 1, 2500, 0, "low-pass order 1 at 2.5 kHz"},
        {FILTER_HIGH, 2, 4000, 0, "high-pass order 2 at 4 kHz"},
    };
    size_t nc = sizeof cs / sizeof cs[0], rows = 0, cols = 0;
    double *ref = read_table("filters.csv", &rows, &cols);
    double *x = lcg_noise(n, 1), *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; i++)
        x[i] += 0.5 + 1e-3 * (double)i;
    if (ref) {
        check_int((long)rows, (long)n, "scipy filter reference: 600 rows");
        check_int((long)cols, (long)nc, "scipy filter reference: one column per case");
    }
    for (size_t c = 0; c < nc; c++) {
        sos_filter f;
        gs_err e = {{0}};
        char what[200];
        if (butter_design(cs[c].kind, cs[c].order, cs[c].f1, cs[c].f2, fs, &f, &e) != GS_OK) {
            check_true(0, cs[c].what);
            printf("# %s\n", e.msg);
            continue;
        }
        /* |H|^2 of the digital Butterworth: 1 / (1 + r^2N), r the ratio of
         * prewarped frequencies W = tan(pi f / fs) (low: W / Wc, high:
         * Wc / W, band: (W^2 - W1 W2) / (W (W2 - W1))) */
        double emax = 0;
        for (int j = 1; j < 50; j++) {
            double fr = fs / 2 * j / 50.0, W = tan(PI * fr / fs), W1 = tan(PI * cs[c].f1 / fs),
                   W2 = tan(PI * cs[c].f2 / fs);
            double r = cs[c].kind == FILTER_LOW ? W / W1 : cs[c].kind == FILTER_HIGH ? W1 / W
                                                                                     : (W * W - W1 * W2) / (W * (W2 - W1));
            double h2 = 1 / (1 + pow(r * r, cs[c].order)), got = cabs(cascade_at(&f, 2 * PI * fr / fs));
            emax = fmax(emax, fabs(got * got - h2));
        }
        snprintf(what, sizeof what, "%s: |H|^2 at 49 frequencies against the Butterworth closed form "
                 "1/(1 + r^2N) through the bilinear map", cs[c].what);
        check_le(emax, 1e-12, what);
        if (ref && cols == nc && rows == n) {
            if (sos_filtfilt(&f, x, n, y, &e) != GS_OK) {
                check_true(0, cs[c].what);
                printf("# %s\n", e.msg);
            } else {
                snprintf(what, sizeof what, "%s: zero-phase output against scipy sosfiltfilt, "
                         "max error relative to max", cs[c].what);
                check_le(err_rel_to_max(y, 1, ref + c, nc, n), 1e-10, what);
            }
        }
        sos_filter_free(&f);
    }
    /* padlen: scipy's 3 (2 nsec + 1 - first-order sections) */
    sos_filter f;
    gs_err e = {{0}};
    if (butter_design(FILTER_LOW, 5, 1000, 0, fs, &f, &e) == GS_OK) {
        check_int((long)f.nsec, 3, "low-pass order 5: 3 sections");
        check_int((long)sos_padlen(&f), 18, "low-pass order 5: padlen 3 x 6 (one first-order section)");
        check_int(sos_filtfilt(&f, x, 18, y, &e), GS_ERR, "a signal no longer than padlen is refused");
        check_str(e.msg, "the signal has 18 samples; this filter's edge padding needs more than 18",
                  "short-signal message");
        sos_filter_free(&f);
    }
    if (butter_design(FILTER_BAND, 4, 1000, 2000, fs, &f, &e) == GS_OK) {
        check_int((long)sos_padlen(&f), 27, "band-pass order 4: padlen 3 x 9");
        sos_filter_free(&f);
    }
    static const struct {
        filter_kind k;
        int order;
        double f1, f2;
        const char *msg;
    } bad[] = {
        {FILTER_BAND, 4, 0, 1000, "band '0:1000' Hz is not allowed: it needs 0 < lo < hi < 5000 Hz (fs/2)"},
        {FILTER_BAND, 4, 3000, 1000, "band '3000:1000' Hz is not allowed: it needs 0 < lo < hi < 5000 Hz (fs/2)"},
        {FILTER_BAND, 4, 1000, 5000, "band '1000:5000' Hz is not allowed: it needs 0 < lo < hi < 5000 Hz (fs/2)"},
        {FILTER_LOW, 4, 6000, 0, "cutoff '6000' Hz is not allowed: it needs 0 < f < 5000 Hz (fs/2)"},
        {FILTER_HIGH, 4, -1, 0, "cutoff '-1' Hz is not allowed: it needs 0 < f < 5000 Hz (fs/2)"},
        {FILTER_LOW, 0, 1000, 0, "order '0' is not allowed: 1 to 10 (the zero-phase filter's order is twice that)"},
        {FILTER_BAND, 11, 1000, 2000, "order '11' is not allowed: 1 to 10 (the zero-phase filter's order is twice that)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        f.s = NULL;
        check_int(butter_design(bad[i].k, bad[i].order, bad[i].f1, bad[i].f2, fs, &f, &e), GS_ERR,
                  "bad filter refused");
        check_str(e.msg, bad[i].msg, "its message");
        check_true(f.s == NULL, "nothing allocated on refusal");
    }
    free(x);
    free(y);
    free(ref);
}

/* ---- analytic signal and envelope --------------------------------------- */

static void test_envelope(void)
{
    for (size_t n = 600; n <= 601; n++) {
        size_t rows = 0, cols = 0;
        char name[32], what[160];
        snprintf(name, sizeof name, "hilbert%zu.csv", n);
        double *ref = read_table(name, &rows, &cols);
        double *x = lcg_noise(n, 2), *re = malloc(n * sizeof *re), *im = malloc(n * sizeof *im);
        gs_err e = {{0}};
        if (ref && rows == n && cols == 1 && analytic_signal(x, n, re, im, &e) == GS_OK) {
            snprintf(what, sizeof what, "analytic signal, n = %zu: imaginary part against scipy.signal.hilbert", n);
            check_le(err_rel_to_max(im, 1, ref, 1, n), 1e-13, what);
            snprintf(what, sizeof what, "analytic signal, n = %zu: real part equals the signal", n);
            check_le(err_rel_to_max(re, 1, x, 1, n), 1e-14, what);
        } else {
            check_true(0, "analytic signal against scipy");
        }
        free(ref), free(x), free(re), free(im);
    }

    /* AM: x = A (1 + m cos 2 pi fm t) cos 2 pi fc t, whole cycles of both
     * in the record, so its analytic signal is exact: the envelope is
     * A (1 + m cos 2 pi fm t) to rounding. */
    const double fs = 10000, fc = 3000, fm = 97, m = 0.5, A = 2;
    const size_t n = 10000;
    double *x = malloc(n * sizeof *x), *env = malloc(n * sizeof *env), *want = malloc(n * sizeof *want);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        want[i] = A * (1 + m * cos(2 * PI * fm * t));
        x[i] = want[i] * cos(2 * PI * fc * t);
    }
    gs_err e = {{0}};
    if (envelope_of(x, n, env, &e) == GS_OK)
        check_le(err_rel_to_max(env, 1, want, 1, n), 1e-11,
                 "envelope of an AM carrier (3 kHz, 97 Hz, m 0.5) against A (1 + m cos)");
    else
        check_true(0, e.msg);

    /* The envelope spectrum: band-passed at 2-4 kHz (order 4; |H|^2 at
     * 3000 +- 97 Hz differs from 1 by < 1e-9), the envelope's mean
     * removed leaves A m cos(2 pi fm t), a bin-centred line (df 1 Hz)
     * which the peak scale reads as A m = 1, and no harmonic at 2 fm. */
    spectrum_opts o = {WIN_HANN, n, 0, SCALE_PEAK, 0};
    spectrum s;
    double band[2] = {2000, 4000};
    if (envelope_spectrum(x, n, fs, band, 4, &o, &s, env, &e) == GS_OK) {
        check_rel(s.value[97], A * m, 1e-4, "envelope spectrum at 97 Hz reads m A (hann, peak scale)");
        check_le(s.value[194] / (A * m), 1e-4, "envelope spectrum: no line at 2 fm (relative to m A)");
        check_le(s.value[0] / (A * m), 1e-3, "envelope spectrum: the mean removed (DC bin, relative to m A)");
        spectral_peak p[3];
        size_t np = peaks_find(&s, 0, p, 3);
        check_true(np >= 1 && fabs(p[0].freq - fm) < 0.01, "envelope spectrum: its strongest peak is at 97 Hz");
        /* the edges: odd padding and the filter's transients, away from them exact */
        double emid = err_rel_to_max(env + 1000, 1, want + 1000, 1, n - 2000);
        check_le(emid, 1e-3, "band-passed envelope within 1e-3 of A (1 + m cos) away from the first and last 0.1 s "
                 "(the edges' transients reach in through the Hilbert kernel's 1/t tail)");
        spectrum_free(&s);
    } else {
        check_true(0, e.msg);
    }
    double bad[2] = {4000, 6000};
    check_int(envelope_spectrum(x, n, fs, bad, 4, &o, &s, NULL, &e), GS_ERR, "envelope band above fs/2 refused");
    check_str(e.msg, "band '4000:6000' Hz is not allowed: it needs 0 <= lo < hi <= 5000 Hz (fs/2)", "its message");
    free(x), free(env), free(want);
}

/* ---- kurtogram ------------------------------------------------------------ */

/* make_dsp_refs.py's kurt_signal: a decaying resonance at 0.3 cycles per
 * sample every 256 samples in 0.5 noise, n = 4096, fs = 1 */
static double *kurt_signal(size_t n)
{
    double *x = lcg_noise(n, 7);
    for (size_t i = 0; i < n; i++)
        x[i] *= 0.5;
    for (size_t start = 100; start < n; start += 256)
        for (size_t t = 0; t < 200 && start + t < n; t++)
            x[start + t] += exp(-(double)t / 12.0) * sin(2 * PI * 0.3 * (double)t);
    return x;
}

static void test_kurtogram(void)
{
    size_t rows = 0, cols = 0, n = 4096;
    double *ref = read_table("kurtogram.csv", &rows, &cols);
    double *x = kurt_signal(n);
    kurtogram k;
    gs_err e = {{0}};
    if (ref && kurtogram_compute(x, n, 1, 4, &k, &e) == GS_OK) {
        check_int((long)k.nrows, (long)rows, "kurtogram rows: 2 nlevel");
        check_int((long)k.ncols, (long)cols, "kurtogram columns: 3 2^nlevel");
        if (k.nrows == rows && k.ncols == cols)
            check_le(err_rel_to_max(k.k, 1, ref, 1, rows * cols), 1e-10,
                     "kurtogram (nlevel 4) against a numpy translation of Antoni's K_wpQ");
        check_rel(k.level[2], log2(3), 1e-15, "third row is level log2(3) = 1.585");
        check_rel(k.level[7], 4, 0, "last row is level 4");
        printf("# best: level %.3g, centre %.4g, width %.4g, kurtosis %.4g\n", k.best_level, k.best_fc, k.best_bw,
               k.best_k);
        check_true(fabs(k.best_fc - 0.3) <= k.best_bw / 2, "the chosen band contains the resonance at 0.3 fs");
        kurtogram_free(&k);
    } else {
        check_true(0, "kurtogram against numpy");
    }
    free(x), free(ref);

    /* A bearing-like record: a resonance at 3.5 kHz of amplitude 2, struck
     * 100 times a second, decaying in 1 ms (rms 0.32), in uniform white
     * noise of rms 0.29 over 0-6 kHz. */
    const double fs = 12000, fres = 3500, rate = 100;
    n = 1 << 15;
    x = lcg_noise(n, 11);
    for (size_t i = 0; i < n; i++) {
        double t = fmod((double)i / fs, 1 / rate);
        double burst = exp(-t / 1e-3) * sin(2 * PI * fres * t);
        x[i] = 2 * burst + 0.5 * x[i];
    }
    if (kurtogram_compute(x, n, fs, kurtogram_default_level(n), &k, &e) == GS_OK) {
        char what[200];
        snprintf(what, sizeof what, "impulse train at 3.5 kHz in noise: the kurtogram's band (level %.3g, "
                 "%.0f +- %.0f Hz, kurtosis %.3g) contains the resonance", k.best_level, k.best_fc, k.best_bw / 2,
                 k.best_k);
        check_true(fabs(k.best_fc - fres) <= k.best_bw / 2, what);
        check_int(k.nlevel, 7, "default level for 32768 samples: 7");
        kurtogram_free(&k);
    } else {
        check_true(0, e.msg);
    }
    check_int(kurtogram_compute(x, 255, fs, 1, &k, &e), GS_ERR, "kurtogram of 255 samples refused");
    check_str(e.msg, "the signal has 255 samples; a kurtogram needs at least 256", "its message");
    check_int(kurtogram_compute(x, 4096, fs, 6, &k, &e), GS_ERR, "kurtogram level 6 of 4096 samples refused");
    check_str(e.msg, "level '6' is not allowed: 1 to 5 for 4096 samples (floor(log2 n) - 7)", "its message");
    free(x);
}

/* ---- integration ---------------------------------------------------------- */

static void test_integration(void)
{
    const double fs = 10000, f = 80, A = 3;     /* f at bin 80 of a 1 s record */
    const size_t n = 10000;
    double *a = malloc(n * sizeof *a), *v = malloc(n * sizeof *v), *want = malloc(n * sizeof *want);
    gs_err e = {{0}};
    /* a = A cos wt + 0.7 cos(2 pi 3 t) (below the band) + cos(2 pi 3000 t) (above):
     * v = A / w sin wt (m/s -> mm/s), d = -A / w^2 cos wt (m -> um) */
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        a[i] = A * cos(2 * PI * f * t) + 0.7 * cos(2 * PI * 3 * t) + cos(2 * PI * 3000 * t);
    }
    double w = 2 * PI * f;
    if (freq_integrate(a, n, fs, 1, 1, 10, 1000, v, &e) == GS_OK) {
        for (size_t i = 0; i < n; i++)
            want[i] = 1e3 * A / w * sin(w * (double)i / fs);
        check_le(err_rel_to_max(v, 1, want, 1, n), 1e-9,
                 "velocity of A cos(2 pi 80 t) in 10-1000 Hz: A / (2 pi f) sin, mm/s (components outside the band removed)");
        /* its amplitude by projection on sin wt over whole cycles: (2/n) sum v sin wt */
        double amp = 0;
        for (size_t i = 0; i < n; i++)
            amp += v[i] * sin(w * (double)i / fs);
        check_rel(2 * amp / (double)n, 1e3 * A / w, 1e-9, "velocity amplitude A / (2 pi f) in mm/s");
    } else {
        check_true(0, e.msg);
    }
    if (freq_integrate(a, n, fs, STANDARD_GRAVITY, 2, 10, 1000, v, &e) == GS_OK) {
        for (size_t i = 0; i < n; i++)
            want[i] = -1e6 * STANDARD_GRAVITY * A / (w * w) * cos(w * (double)i / fs);
        check_le(err_rel_to_max(v, 1, want, 1, n), 1e-9,
                 "displacement of A g cos(2 pi 80 t): -9.80665 A / (2 pi f)^2 cos, um");
    } else {
        check_true(0, e.msg);
    }
    /* ISO velocity: only the 80 Hz line lies in 10-1000 Hz: rms = A / (w sqrt 2) */
    double rms = 0;
    if (iso_velocity_rms(a, n, fs, 1, &rms, &e) == GS_OK)
        check_rel(rms, 1e3 * A / (w * sqrt(2)), 1e-9, "iso velocity rms: A / (2 pi f sqrt 2) mm/s");
    else
        check_true(0, e.msg);
    check_int(iso_velocity_rms(a, n, 2000, 1, &rms, &e), GS_ERR, "iso velocity at fs 2 kHz refused");
    check_str(e.msg, "the iso 10816 velocity needs fs above 2000 Hz (its band is 10-1000 Hz), got 2000 Hz",
              "its message");
    check_int(freq_integrate(a, n, fs, 1, 1, 10, 5000, v, &e), GS_ERR, "integration band to fs/2 refused");
    check_str(e.msg, "band '10:5000' Hz is not allowed: it needs 0 < lo < hi < 5000 Hz (fs/2)", "its message");
    check_int(freq_integrate(a, n, fs, 1, 3, 10, 1000, v, &e), GS_ERR, "integrating 3 times refused");
    check_str(e.msg, "integration '3' times is not allowed: 1 (velocity) or 2 (displacement)", "its message");
    free(a), free(v), free(want);
}

/* ---- cepstrum ------------------------------------------------------------- */

static void test_cepstrum(void)
{
    size_t rows = 0, cols = 0, n = 600;
    double *ref = read_table("cepstrum.csv", &rows, &cols);
    double *x = lcg_noise(n, 3);
    spectrum c;
    gs_err e = {{0}};
    if (ref && rows == n / 2 + 1 && cepstrum_compute(x, n, 1000, &c, &e) == GS_OK) {
        check_int((long)c.nbins, (long)rows, "cepstrum: n/2 + 1 quefrencies");
        check_le(err_rel_to_max(c.value, 1, ref, 1, rows), 1e-12, "real cepstrum against numpy");
        check_rel(c.freq[10], 0.01, 1e-15, "quefrency of sample 10 at 1 kHz: 0.01 s");
        spectrum_free(&c);
    } else {
        check_true(0, "cepstrum against numpy");
    }
    free(x), free(ref);

    /* y = x + a x(t - tau), circularly: log|Y| = log|X| + log|1 + a e^{-jw tau}|,
     * = log|X| + sum_m (-1)^(m+1) a^m / m cos(m w tau), so the cepstrum of
     * y minus that of x is (-1)^(m+1) a^m / (2m) at +-m tau (mod n). */
    n = 4096;
    const size_t tau = 150;
    const double a = 0.6, fs = 12000;
    x = lcg_noise(n, 5);
    double *y = malloc(n * sizeof *y), *want = calloc(n / 2 + 1, sizeof *want);
    for (size_t i = 0; i < n; i++)
        y[i] = x[i] + a * x[(i + n - tau) % n];
    for (size_t m = 1; m < 400; m++) {
        double cm = (m % 2 ? 1 : -1) * pow(a, (double)m) / (2.0 * (double)m);
        size_t k1 = (m * tau) % n, k2 = (n - k1) % n;
        if (k1 <= n / 2)
            want[k1] += cm;
        if (k2 <= n / 2)
            want[k2] += cm;
    }
    spectrum cx, cy;
    if (cepstrum_compute(x, n, fs, &cx, &e) == GS_OK && cepstrum_compute(y, n, fs, &cy, &e) == GS_OK) {
        double emax = 0;
        for (size_t k = 0; k <= n / 2; k++)
            emax = fmax(emax, fabs(cy.value[k] - cx.value[k] - want[k]));
        check_le(emax, 1e-12, "echo (a 0.6, tau 150 samples): cepstrum difference against the series of log|1 + a e^-jwt|");
        size_t best = 20;
        for (size_t k = 20; k <= n / 2; k++)
            if (cy.value[k] > cy.value[best])
                best = k;
        check_rel(cy.freq[best], tau / fs, 1e-12, "the strongest rahmonic sits at the echo's delay tau (s)");
        spectrum_free(&cx), spectrum_free(&cy);
    } else {
        check_true(0, e.msg);
    }
    double *z = calloc(n, sizeof *z);
    check_int(cepstrum_compute(z, n, fs, &c, &e), GS_ERR, "cepstrum of zeros refused");
    check_str(e.msg, "the signal is zero throughout; its cepstrum is not defined", "its message");
    /* an exact spectral zero is floored: finite values */
    for (size_t i = 0; i < n; i++)
        z[i] = cos(2 * PI * 5 * (double)i / (double)n);
    if (cepstrum_compute(z, n, fs, &c, &e) == GS_OK) {
        int finite = 1;
        for (size_t k = 0; k < c.nbins; k++)
            finite &= isfinite(c.value[k]);
        check_true(finite, "a record with exact spectral zeros gives a finite cepstrum (the 1e-12 floor)");
        spectrum_free(&c);
    }
    free(x), free(y), free(want), free(z);
}

void test_dsp(void)
{
    test_filters();
    test_envelope();
    test_kurtogram();
    test_integration();
    test_cepstrum();
}
