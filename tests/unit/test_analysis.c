/* test_analysis.c - the signal-analysis module (src/analysis.c) against
 * closed forms and against scipy:
 *   - amplitude calibration: bin-centred sines (every window, peak and rms
 *     scale), flat-top scalloping between bins, Parseval for the psd
 *     (one segment and Welch), DC and Nyquist not doubled;
 *   - scipy 1.10 (independent implementation): periodic windows, Welch
 *     'spectrum' and 'density' (hann, flattop, even and odd segments), the
 *     STFT with boundary=None, padded=False; arrays in tests/ref/analysis/,
 *     written by
 *         /usr/bin/python3 tests/ref/make_analysis_refs.py
 *     (its header says what each file holds);
 *   - a linear chirp's STFT ridge;
 *   - synthetic run-ups (linear and non-uniform speed) with tones built from
 *     the exact shaft phase: rpm-frequency maps, computed order tracking
 *     with and without decimation, order maps;
 *   - peaks and their kinematic labels on a signal built from the gear
 *     train's frequencies;
 *   - bad input refused with its exact message.
 * The reference files are opened relative to the repository's top, where
 * tests/run.sh runs build/unit_tests. */
#include "analysis.h"
#include "check.h"
#include "labels.h"

#include <stdlib.h>

#define REF_DIR "tests/ref/analysis/"

/* obs <= tol, printed as observed against the tolerance */
static void check_le(double obs, double tol, const char *what)
{
    CHECK_REPORT(isfinite(obs) && obs <= tol, "%s: observed %.3g, tolerance %.3g", what, obs, tol);
}

static spectrum_opts opts_of(window_kind w, size_t nfft, double overlap, spectrum_scale sc, int detrend)
{
    spectrum_opts o = {w, nfft, overlap, sc, detrend};
    return o;
}

static const window_kind all_windows[] = {WIN_HANN, WIN_HAMMING, WIN_BLACKMAN, WIN_FLATTOP, WIN_RECT};
#define NWIN 5

/* A deterministic pseudo-noise in [-1, 1): a 64-bit LCG (Knuth's MMIX). */
static double lcg_next(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;   /* 2^52 */
}

/* ---- reference files ----------------------------------------------------- */

/* A table of comma-separated numbers, '#' lines skipped; NULL (and a
 * failed check) when the file cannot be read or its rows differ in length. */
static double *read_table(const char *name, size_t *rows, size_t *cols)
{
    char path[256];
    snprintf(path, sizeof path, REF_DIR "%s", name);
    FILE *f = fopen(path, "r");
    if (!f) {
        check_true(0, "reference file opens (run from the repository's top; regenerate with "
                      "/usr/bin/python3 tests/ref/make_analysis_refs.py)");
        printf("# cannot open %s\n", path);
        return NULL;
    }
    size_t cap = 4096, n = 0, r = 0, c = 0;
    double *v = malloc(cap * sizeof *v);
    char line[8192];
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
                v = g;
                cap *= 2;
            }
            v[n++] = d;
            here++;
            p = end;
            while (*p == ',' || *p == ' ')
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
        printf("# bad table in %s\n", path);
        return NULL;
    }
    *rows = r;
    *cols = c;
    return v;
}

/* max |a - b| / max |b| over n values (stride sa, sb) */
static double err_rel_to_max(const double *a, size_t sa, const double *b, size_t sb, size_t n)
{
    double emax = 0, bmax = 0;
    for (size_t i = 0; i < n; i++) {
        emax = fmax(emax, fabs(a[i * sa] - b[i * sb]));
        bmax = fmax(bmax, fabs(b[i * sb]));
    }
    return bmax > 0 ? emax / bmax : emax;
}

/* the largest per-bin relative error among bins above 1e-3 of the maximum
 * (printed only: it shows the per-bin agreement where it is meaningful) */
static double err_rel_big_bins(const double *a, size_t sa, const double *b, size_t sb, size_t n)
{
    double bmax = 0, e = 0;
    for (size_t i = 0; i < n; i++)
        bmax = fmax(bmax, fabs(b[i * sb]));
    for (size_t i = 0; i < n; i++)
        if (fabs(b[i * sb]) > 1e-3 * bmax)
            e = fmax(e, fabs(a[i * sa] - b[i * sb]) / fabs(b[i * sb]));
    return e;
}

/* ---- 1. amplitude calibration -------------------------------------------- */

static void amplitude_bin_centre(void)
{
    /* A sine exactly at bin k0 = 100 of a 1024-point record.  The periodic
     * cosine-sum windows' DFT is nonzero on at most +-4 bins, so the
     * sine's negative-frequency image (200 bins away) adds exactly nothing
     * at k0 and the bin reads A S1 / 2: peak A, rms A / sqrt 2, power
     * A^2 / 2 with no leakage term at all.  What remains is the FFT's and
     * the sums' rounding, ~1e-15 relative: tolerance 1e-12. */
    enum { N = 1024, K0 = 100 };
    const double A = 1.7, phi = 0.7;
    static double x[N];
    for (int i = 0; i < N; i++)
        x[i] = A * sin(2 * PI * K0 * i / (double)N + phi);
    for (int w = 0; w < NWIN; w++) {
        char what[160];
        spectrum s;
        gs_err e;
        spectrum_opts o = opts_of(all_windows[w], 0, 0, SCALE_PEAK, 0);
        if (spectrum_compute(x, N, 1000, &o, &s, &e) != GS_OK) {
            check_true(0, e.msg);
            continue;
        }
        snprintf(what, sizeof what, "%s: sine of amplitude %g at a bin centre, peak scale", window_name(all_windows[w]), A);
        check_rel(s.value[K0], A, 1e-12, what);
        spectrum_free(&s);
        o.scale = SCALE_RMS;
        spectrum_compute(x, N, 1000, &o, &s, &e);
        snprintf(what, sizeof what, "%s: the same sine, rms scale reads A/sqrt(2)", window_name(all_windows[w]));
        check_rel(s.value[K0], A / sqrt(2), 1e-12, what);
        spectrum_free(&s);
        o.scale = SCALE_POWER;
        spectrum_compute(x, N, 1000, &o, &s, &e);
        snprintf(what, sizeof what, "%s: the same sine, power scale reads A^2/2", window_name(all_windows[w]));
        check_rel(s.value[K0], A * A / 2, 1e-12, what);
        spectrum_free(&s);
    }
}

/* |sum w_i e^{-2 pi j d i / N}| / sum w_i for scipy's flattop coefficients
 * typed in here (scipy.signal.windows.flattop): the window's own response
 * to a sine d bins off a bin centre. */
static double flattop_scallop(int n, double d)
{
    static const double a[5] = {0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368};
    double re = 0, im = 0, s1 = 0;
    for (int i = 0; i < n; i++) {
        double x = 2 * PI * i / n, w = 0;
        for (int k = 0; k < 5; k++)
            w += (k % 2 ? -1 : 1) * a[k] * cos(k * x);
        re += w * cos(2 * PI * d * i / n);
        im -= w * sin(2 * PI * d * i / n);
        s1 += w;
    }
    return sqrt(re * re + im * im) / s1;
}

static void flattop_between_bins(void)
{
    enum { N = 1024 };
    const double A = 0.8;
    static double x[N];
    const double offs[2] = {0.25, 0.5};
    for (int t = 0; t < 2; t++) {
        for (int i = 0; i < N; i++)
            x[i] = A * sin(2 * PI * (100 + offs[t]) * i / (double)N + 0.3);
        spectrum s;
        gs_err e;
        spectrum_opts o = opts_of(WIN_FLATTOP, 0, 0, SCALE_PEAK, 0);
        if (spectrum_compute(x, N, 1000, &o, &s, &e) != GS_OK) {
            check_true(0, e.msg);
            continue;
        }
        double vmax = 0;
        for (size_t k = 0; k < s.nbins; k++)
            vmax = fmax(vmax, s.value[k]);
        double err = fabs(vmax - A) / A, sc = flattop_scallop(N, offs[t]);
        printf("# flattop, sine %.2f bin off centre: the largest bin reads A (1 %+.4f %%); "
               "the window's own response there is 1 %+.4f %%\n", offs[t], 100 * (vmax / A - 1), 100 * (sc - 1));
        char what[200];
        if (t == 0) {
            /* the 0.1 % a flat-top window is chosen for */
            snprintf(what, sizeof what, "flattop, sine 0.25 bin off centre: largest bin within 0.1 %% of A "
                     "(error %.4f %%)", 100 * err);
            check_true(err <= 1e-3, what);
        } else {
            /* This flat-top (scipy's = MATLAB's flattopwin coefficients)
             * scallops by 0.1125 % at half a bin: its own DTFT there,
             * flattop_scallop().  So the brief's 0.1 % is not met by the
             * window itself; we assert the measured figure below 0.12 % and
             * equal to the window's response (1e-5: the image's and the
             * other bins' leakage, ~1e-6) rather than loosen silently. */
            snprintf(what, sizeof what, "flattop, sine 0.5 bin off centre: largest bin within 0.12 %% of A "
                     "(error %.4f %%; the window's scalloping is %.4f %%, over the nominal 0.1 %%)",
                     100 * err, 100 * (1 - sc));
            check_true(err <= 1.2e-3, what);
        }
        snprintf(what, sizeof what, "flattop, sine %.2f bin off centre: largest bin / A equals the window's DTFT "
                 "at that offset", offs[t]);
        check_abs(vmax / A, sc, 1e-5, what);
        spectrum_free(&s);
    }
}

static double test_signal(size_t n, double *x)
{
    unsigned long long s = 12345;
    double ms = 0;
    for (size_t i = 0; i < n; i++) {
        x[i] = 0.4 + sin(0.05 * (double)i) + 0.3 * cos(1.3 * (double)i) + 0.5 * lcg_next(&s);
        ms += x[i] * x[i];
    }
    return ms / (double)n;
}

static void parseval(void)
{
    /* sum psd df = sum over segments' one-sided |X_k|^2 c_k / (N S2),
     * which by Parseval (the one-sided sum with c_k = 2 but at DC and
     * Nyquist is the two-sided sum, for odd and even N) is exactly
     * sum (x w)^2 / S2 per segment, averaged over segments.  Only rounding
     * separates the two (sums of a few thousand terms, ~1e-14):
     * tolerance 1e-12. */
    enum { N = 3000 };
    static double x[N], w[N];
    const double fs = 1234.5;
    double ms = test_signal(N, x);
    struct { window_kind win; size_t n, nfft; double ov; int detrend; const char *what; } cs[] = {
        {WIN_RECT, N, 0, 0, 0, "rect, one segment: sum(psd) df = mean(x^2)"},
        {WIN_HANN, N, 0, 0, 0, "hann, one segment: sum(psd) df = sum((x w)^2) / sum(w^2)"},
        {WIN_FLATTOP, N - 1, 0, 0, 1, "flattop, one odd segment, detrended: sum(psd) df = sum(((x - mean) w)^2) / sum(w^2)"},
        {WIN_HANN, N, 512, 0.5, 1, "hann, Welch 512/50 %, detrended: sum(psd) df = the segments' mean of sum(((x - mean) w)^2) / sum(w^2)"},
        {WIN_RECT, N, 600, 0, 0, "rect, Welch 600/0 %: sum(psd) df = mean(x^2) (5 whole segments)"},
    };
    for (size_t c = 0; c < sizeof cs / sizeof cs[0]; c++) {
        spectrum s;
        gs_err e;
        spectrum_opts o = opts_of(cs[c].win, cs[c].nfft, cs[c].ov, SCALE_PSD, cs[c].detrend);
        if (spectrum_compute(x, cs[c].n, fs, &o, &s, &e) != GS_OK) {
            check_true(0, e.msg);
            continue;
        }
        double sum = 0;
        for (size_t k = 0; k < s.nbins; k++)
            sum += s.value[k];
        sum *= s.df;
        /* the reference, segment by segment */
        size_t nf = s.nfft, step = nf - (size_t)llround(cs[c].ov * (double)nf), segs = 1 + (cs[c].n - nf) / step;
        window_fill(cs[c].win, nf, w);
        double s2 = 0, ref = 0;
        for (size_t i = 0; i < nf; i++)
            s2 += w[i] * w[i];
        for (size_t g = 0; g < segs; g++) {
            const double *seg = x + g * step;
            double mean = 0, acc = 0;
            if (cs[c].detrend) {
                for (size_t i = 0; i < nf; i++)
                    mean += seg[i];
                mean /= (double)nf;
            }
            for (size_t i = 0; i < nf; i++)
                acc += pow((seg[i] - mean) * w[i], 2);
            ref += acc / s2;
        }
        ref /= (double)segs;
        check_int((long)s.segments, (long)segs, "Parseval case: segments averaged");
        check_rel(sum, ref, 1e-12, cs[c].what);
        if (c == 0 || c == 4)
            check_rel(sum, ms, 1e-12, "  ... and that is mean(x^2) computed directly");
        spectrum_free(&s);
    }
}

static void dc_nyquist(void)
{
    /* A constant c: X_0 = c S1, so P_0 = c^2 with the factor 1 at DC, and
     * peak = sqrt(P_0) = c (doubling would read c sqrt 2).  A (-1)^i:
     * X_{N/2} = A S1, likewise A.  Exact but for rounding: 1e-12. */
    enum { N = 1024 };
    static double c[N], ny[N];
    const double cv = 0.37, A = 2.5;
    for (int i = 0; i < N; i++) {
        c[i] = cv;
        ny[i] = i % 2 ? -A : A;
    }
    for (int w = 0; w < NWIN; w++) {
        char what[160];
        spectrum s;
        gs_err e;
        spectrum_opts o = opts_of(all_windows[w], 256, 0.5, SCALE_PEAK, 0);
        if (spectrum_compute(c, N, 100, &o, &s, &e) != GS_OK) {
            check_true(0, e.msg);
            continue;
        }
        snprintf(what, sizeof what, "%s: a constant %g reads %g at DC (peak scale, no detrend; not doubled)",
                 window_name(all_windows[w]), cv, cv);
        check_rel(s.value[0], cv, 1e-12, what);
        spectrum_free(&s);
        o.detrend = 1;
        spectrum_compute(c, N, 100, &o, &s, &e);
        snprintf(what, sizeof what, "%s: the same constant detrended reads 0 at DC", window_name(all_windows[w]));
        check_abs(s.value[0], 0, 1e-12, what);
        spectrum_free(&s);
        o.detrend = 0;
        spectrum_compute(ny, N, 100, &o, &s, &e);
        snprintf(what, sizeof what, "%s: A (-1)^n reads A = %g at the Nyquist bin %zu (nfft 256; not doubled)",
                 window_name(all_windows[w]), A, s.nbins - 1);
        check_rel(s.value[s.nbins - 1], A, 1e-12, what);
        spectrum_free(&s);
    }
}

/* ---- 2. against scipy ---------------------------------------------------- */

/* The comparisons below assert 1e-9 relative to the largest value of each
 * array: FFTW against scipy's pocketfft differ by rounding (~1e-15 of the
 * array's scale) and the files carry 13 to 15 significant digits; the
 * smallest bins (window leakage floor, 1e-8 of the maximum for flattop)
 * carry the same absolute rounding, so a per-bin relative error means
 * nothing there.  The per-bin relative error over the bins above 1e-3 of
 * the maximum is printed as well. */
static void against_scipy(void)
{
    size_t nr, nc;
    double *sig = read_table("signal.csv", &nr, &nc);
    if (!sig)
        return;
    const double fs = 2000;
    const size_t n = nr;
    check_int((long)n, 2048, "scipy reference signal: 2048 samples");
    for (size_t i = 0; i < n; i++)
        sig[i] /= 16384.0;   /* k / 2^14, exactly the doubles scipy used */

    /* windows: the same formulas evaluated two ways (cos(2 pi i / N) here,
     * cos(k x) over linspace(-pi, pi) there): a few ulps, 1e-14 */
    double *win = read_table("windows.csv", &nr, &nc);
    if (win && nr == 16 && nc == NWIN) {
        for (int w = 0; w < NWIN; w++) {
            double v[16], err = 0;
            window_fill(all_windows[w], 16, v);
            for (int i = 0; i < 16; i++)
                err = fmax(err, fabs(v[i] - win[i * NWIN + w]));
            char what[160];
            snprintf(what, sizeof what, "window %s (16 points, periodic) against scipy get_window: max abs error %.3g",
                     window_name(all_windows[w]), err);
            check_true(err <= 1e-14, what);
        }
    }
    free(win);

    /* Welch: ours power = welch 'spectrum', ours psd = welch 'density' */
    double *wt = read_table("welch.csv", &nr, &nc);
    if (wt && nr == 129 && nc == 5) {
        const window_kind wk[2] = {WIN_HANN, WIN_FLATTOP};
        for (int w = 0; w < 2; w++)
            for (int sc = 0; sc < 2; sc++) {
                spectrum s;
                gs_err e;
                spectrum_opts o = opts_of(wk[w], 256, 0.5, sc ? SCALE_PSD : SCALE_POWER, 1);
                if (spectrum_compute(sig, n, fs, &o, &s, &e) != GS_OK) {
                    check_true(0, e.msg);
                    continue;
                }
                int col = 1 + 2 * w + sc;
                char what[200];
                if (w == 0 && sc == 0) {
                    check_int((long)s.segments, 15, "welch 256/128 over 2048 samples: 15 segments, as scipy");
                    check_true(err_rel_to_max(s.freq, 1, wt, nc, s.nbins) <= 1e-15, "welch frequency axis equals scipy's");
                }
                double err = err_rel_to_max(s.value, 1, wt + col, nc, s.nbins);
                printf("# per-bin relative error over bins above 1e-3 of the maximum: %.3g\n",
                       err_rel_big_bins(s.value, 1, wt + col, nc, s.nbins));
                snprintf(what, sizeof what, "%s %s, nperseg 256 noverlap 128 detrend constant, against scipy welch "
                         "scaling='%s' (error relative to the array's maximum)", window_name(wk[w]),
                         sc ? "psd" : "power", sc ? "density" : "spectrum");
                check_le(err, 1e-9, what);
                spectrum_free(&s);
            }
    }
    free(wt);

    double *wo = read_table("welch_odd.csv", &nr, &nc);
    if (wo && nr == 128 && nc == 3) {
        for (int sc = 0; sc < 2; sc++) {
            spectrum s;
            gs_err e;
            spectrum_opts o = opts_of(WIN_HANN, 255, 127.0 / 255.0, sc ? SCALE_PSD : SCALE_POWER, 1);
            if (spectrum_compute(sig, n, fs, &o, &s, &e) != GS_OK) {
                check_true(0, e.msg);
                continue;
            }
            check_int((long)s.nbins, 128, "odd segment 255: 128 bins, no Nyquist bin");
            double err = err_rel_to_max(s.value, 1, wo + 1 + sc, nc, s.nbins);
            printf("# per-bin relative error over bins above 1e-3 of the maximum: %.3g\n",
                   err_rel_big_bins(s.value, 1, wo + 1 + sc, nc, s.nbins));
            char what[200];
            snprintf(what, sizeof what, "hann %s, odd nperseg 255 noverlap 127, against scipy welch scaling='%s' "
                     "(error relative to the array's maximum)", sc ? "psd" : "power", sc ? "density" : "spectrum");
            check_le(err, 1e-9, what);
            spectrum_free(&s);
        }
    }
    free(wo);

    /* STFT: scipy's Zxx = FFT(x w) / S1 ('spectrum' scaling), so our peak
     * value is 2 |Zxx| at interior bins and |Zxx| at DC and Nyquist; frame
     * k is centred at (nperseg / 2 + k step) / fs. */
    double *st = read_table("stft.csv", &nr, &nc);
    if (st && nc == 130) {
        tf_map m;
        gs_err e;
        spectrum_opts o = opts_of(WIN_HANN, 256, 0.75, SCALE_PEAK, 0);
        if (stft_compute(sig, n, fs, 0, &o, &m, &e) != GS_OK) {
            check_true(0, e.msg);
        } else {
            check_int((long)m.nx, (long)nr, "stft 256/75 % over 2048 samples: as many frames as scipy (29)");
            check_int((long)m.ny, 129, "stft: 129 frequencies");
            if (m.nx == nr && m.ny == 129) {
                double terr = 0, tc = 0;
                for (size_t i = 0; i < m.nx; i++) {
                    terr = fmax(terr, fabs(m.x[i] - st[i * nc]));
                    tc = fmax(tc, fabs(m.x[i] - (128.0 + 64.0 * (double)i) / fs));
                }
                check_abs(terr, 0, 1e-12, "stft frame times against scipy's t (max abs error, s)");
                check_abs(tc, 0, 1e-12, "stft frame times are (nperseg/2 + k step) / fs (max abs error, s)");
                size_t nv = m.nx * m.ny;
                double *ref = calloc(nv, sizeof *ref);
                if (!ref) {
                    check_true(0, "memory for the stft reference");
                    tf_map_free(&m);
                    free(st);
                    free(sig);
                    return;
                }
                for (size_t i = 0; i < m.nx; i++)
                    for (size_t j = 0; j < m.ny; j++)
                        ref[i * m.ny + j] = (j == 0 || j == 128 ? 1 : 2) * st[i * nc + 1 + j];
                double err = err_rel_to_max(m.v, 1, ref, 1, nv);
                printf("# per-bin relative error over bins above 1e-3 of the maximum: %.3g\n",
                       err_rel_big_bins(m.v, 1, ref, 1, nv));
                check_le(err, 1e-9, "stft hann 256/192, peak scale, against 2|Zxx| of scipy stft "
                                            "boundary=None padded=False (|Zxx| at DC, Nyquist; relative to the map's maximum)");
                free(ref);
            }
            tf_map_free(&m);
        }
    }
    free(st);
    free(sig);
}

/* ---- 3. chirp ridge ------------------------------------------------------- */

static void chirp_ridge(void)
{
    /* f(t) = f0 + k t.  A symmetric window over a linear chirp has its
     * spectral maximum at the frame centre's frequency; quantised to bins,
     * the argmax is within half a bin plus the smearing's asymmetry (the
     * sweep across a frame is 90 Hz = 5.7 bins); asserted: one bin. */
    const double fs = 8000, T = 2, f0 = 200, f1 = 3000, k = (f1 - f0) / T;
    const size_t n = (size_t)(fs * T);
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        x[i] = sin(2 * PI * (f0 * t + 0.5 * k * t * t));
    }
    tf_map m;
    gs_err e;
    spectrum_opts o = opts_of(WIN_HANN, 512, 0.75, SCALE_PEAK, 1);
    if (stft_compute(x, n, fs, 0, &o, &m, &e) != GS_OK) {
        check_true(0, e.msg);
        free(x);
        return;
    }
    double worst = 0;
    for (size_t i = 0; i < m.nx; i++) {
        size_t jm = 1;
        for (size_t j = 1; j < m.ny; j++)
            if (m.v[i * m.ny + j] > m.v[i * m.ny + jm])
                jm = j;
        double fi = f0 + k * m.x[i];
        worst = fmax(worst, fabs(m.y[jm] - fi) / m.df);
    }
    char what[200];
    snprintf(what, sizeof what, "linear chirp 200 -> 3000 Hz in 2 s, stft 512/75 %%: the ridge of all %zu frames "
             "follows f(t) at the frame centre within 1 bin (worst %.3f bin)", m.nx, worst);
    check_true(worst <= 1.0, what);
    tf_map_free(&m);
    free(x);
}

/* ---- 4. run-ups and order tracking ----------------------------------------- */

typedef struct profile {
    const char *name;
    double r0, a, b, fmod;   /* rpm(t) = r0 + a t + b sin(2 pi fmod t) */
} profile;

static double prof_rpm(const profile *p, double t)
{
    return p->r0 + p->a * t + p->b * sin(2 * PI * p->fmod * t);
}

/* revolutions: the exact integral of rpm / 60 */
static double prof_rev(const profile *p, double t)
{
    double r = p->r0 * t + 0.5 * p->a * t * t;
    if (p->b != 0)
        r += p->b * (1 - cos(2 * PI * p->fmod * t)) / (2 * PI * p->fmod);
    return r / 60;
}

typedef struct tone {
    double order, amp;
} tone;

static void build_runup(const profile *p, double fs, size_t n, const tone *tn, int nt, double *x, double *rpm)
{
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs, ph = 2 * PI * prof_rev(p, t);
        rpm[i] = prof_rpm(p, t);
        x[i] = 0;
        for (int k = 0; k < nt; k++)
            x[i] += tn[k].amp * sin(tn[k].order * ph);
    }
}

/* In row v[0..ny-1] (bin spacing df), for each tone's expected frequency
 * f = order * scale: the argmax within +-nb bins of f, its distance from f
 * in bins (worst over the tones in *dev), and whether the largest value
 * outside those neighbourhoods is below the weakest of the tones' maxima
 * (the tones are the strongest lines of the row). */
static int lines_at(const double *v, size_t ny, double df, const tone *tn, int nt, double scale, int nb,
                    double *dev)
{
    double weakest = INFINITY;
    char *near = calloc(ny, 1);
    *dev = 0;
    for (int k = 0; k < nt; k++) {
        double f = tn[k].order * scale;
        long c = lround(f / df), lo = c - nb < 0 ? 0 : c - nb, hi = c + nb >= (long)ny ? (long)ny - 1 : c + nb;
        long jm = lo;
        for (long j = lo; j <= hi; j++) {
            near[j] = 1;
            if (v[j] > v[jm])
                jm = j;
        }
        *dev = fmax(*dev, fabs((double)jm * df - f) / df);
        weakest = fmin(weakest, v[jm]);
    }
    double other = 0;
    for (size_t j = 1; j < ny; j++)
        if (!near[j])
            other = fmax(other, v[j]);
    free(near);
    return other < weakest;
}

static void rpm_maps(const profile *p, const double *x, const double *rpm, size_t n, double fs, const tone *tn,
                     int nt)
{
    /* nfft 2048 at 20 kHz: 9.8 Hz bins, 0.1 s frames, over which order 60
     * sweeps 2.5 bins (linear run-up) to 4.4 bins (the modulated one's
     * steepest); the line's maximum stays within 2 bins of order * rpm/60
     * at the frame centre (asserted), searched within +-6 bins.  Frames
     * below 1000 rpm are left out: there order 1 is within 1.7 bins of
     * DC, which the detrending takes apart. */
    const int nb = 6;
    spectrum_opts o = opts_of(WIN_HANN, 2048, 0.75, SCALE_PEAK, 1);
    tf_map m;
    gs_err e;
    char what[256];
    if (rpmmap_compute(x, rpm, n, fs, &o, RPMMAP_TIME, 0, &m, &e) != GS_OK) {
        check_true(0, e.msg);
        return;
    }
    /* x is the rpm at each frame's centre sample */
    double xerr = 0;
    for (size_t i = 0; i < m.nx; i++) {
        double tc = (double)(i * 512 + 1024) / fs;
        xerr = fmax(xerr, fabs(m.x[i] - prof_rpm(p, tc)));
    }
    snprintf(what, sizeof what, "%s: rpmmap time frames are at the rpm of their centre sample (max error %.3g rpm)",
             p->name, xerr);
    check_true(xerr <= 1e-9, what);
    size_t used = 0, bad = 0;
    double worst = 0;
    for (size_t i = 0; i < m.nx; i++) {
        if (m.x[i] < 1000)
            continue;
        double dev;
        used++;
        if (!lines_at(m.v + i * m.ny, m.ny, m.df, tn, nt, m.x[i] / 60, nb, &dev) || dev > 2)
            bad++;
        worst = fmax(worst, dev);
    }
    snprintf(what, sizeof what, "%s: rpmmap (time) at all %zu frames above 1000 rpm: the strongest lines are "
             "orders 1, 30, 60 at order*rpm/60 within 2 bins (worst %.2f bin, %zu frames off)", p->name, used,
             worst, bad);
    check_true(used > 100 && bad == 0, what);

    /* RPMMAP_BINS, 10 rpm bins: a frame's rpm is within 5 rpm of its bin's
     * centre, so order 60 within 5 Hz = 0.5 bin more: still 2 bins */
    tf_map b;
    if (rpmmap_compute(x, rpm, n, fs, &o, RPMMAP_BINS, 10, &b, &e) != GS_OK) {
        check_true(0, e.msg);
        tf_map_free(&m);
        return;
    }
    used = bad = 0;
    worst = 0;
    for (size_t i = 0; i < b.nx; i++) {
        if (b.x[i] < 1000)
            continue;
        double dev;
        used++;
        if (!lines_at(b.v + i * b.ny, b.ny, b.df, tn, nt, b.x[i] / 60, nb, &dev) || dev > 2)
            bad++;
        worst = fmax(worst, dev);
    }
    snprintf(what, sizeof what, "%s: rpmmap (10 rpm bins) at all %zu bins above 1000 rpm: the strongest lines are "
             "orders 1, 30, 60 within 2 bins (worst %.2f bin, %zu bins off)", p->name, used, worst, bad);
    check_true(used > 100 && bad == 0, what);
    /* one bin against its own definition: sqrt of the mean square of the
     * time frames whose rpm falls in it (same numbers summed: 1e-12) */
    double first = floor(b.x[0] / 10) * 10;   /* b.x[0] is the lowest bin's centre */
    size_t r = b.nx / 2, cnt = 0;
    size_t bi = (size_t)floor((b.x[r] - first) / 10);
    const size_t j0 = 400;   /* 3.9 kHz: any bin will do */
    double acc = 0;
    for (size_t i = 0; i < m.nx; i++)
        if ((size_t)floor((m.x[i] - first) / 10) == bi) {
            acc += pow(m.v[i * m.ny + j0], 2);
            cnt++;
        }
    snprintf(what, sizeof what, "%s: rpm bin at %g rpm is the rms of its %zu time frames", p->name, b.x[r], cnt);
    check_rel(b.v[r * b.ny + j0], cnt ? sqrt(acc / (double)cnt) : NAN, 1e-12, what);
    tf_map_free(&b);
    tf_map_free(&m);
}

/* The order spectrum of s: peaks of the tones below max_order (0: all) at
 * integer orders, which are bin centres since nfft = spr * revs with
 * integer revs.  Returns the spectrum (caller frees). */
static int order_lines(const char *name, const order_signal *s, size_t nfft, const tone *tn, int nt,
                       double max_order, spectrum *sp)
{
    gs_err e;
    spectrum_opts o = opts_of(WIN_HANN, nfft, 0.5, SCALE_PEAK, 1);
    if (spectrum_compute(s->x, s->n, s->spr, &o, sp, &e) != GS_OK) {
        check_true(0, e.msg);
        return GS_ERR;
    }
    tone in[8];
    int ni = 0;
    for (int k = 0; k < nt; k++)
        if (max_order <= 0 || tn[k].order < max_order)
            in[ni++] = tn[k];
    double dev, worst_amp = 0;
    int strongest = lines_at(sp->value, sp->nbins, sp->df, in, ni, 1, 3, &dev);
    char what[300];
    snprintf(what, sizeof what, "%s: order spectrum (hann, %.4g-order bins): the strongest lines are at the "
             "tones' orders (largest offset %.2f bin)", name, sp->df, dev);
    check_true(strongest && dev < 0.5, what);
    for (int k = 0; k < ni; k++) {
        size_t j = (size_t)lround(in[k].order / sp->df);
        worst_amp = fmax(worst_amp, fabs(sp->value[j] - in[k].amp) / in[k].amp);
    }
    /* Tolerance 3e-3: the tones are stationary sines in the angle domain,
     * at bin centres, so hann reads them exactly; what remains is the
     * resampler's (windowed-sinc, 20 taps, normalised per phase) gain
     * ripple, up to 7e-4 at the frequencies used, and the residual
     * leakage of the other tones. */
    snprintf(what, sizeof what, "%s: order spectrum amplitudes at the tones' orders equal the tones' amplitudes "
             "within 0.3 %% (worst %.3g %%)", name, 100 * worst_amp);
    check_true(worst_amp <= 3e-3, what);
    return GS_OK;
}

static void ordermap_check(const char *name, const profile *p, const order_signal *s, const tone *tn, int nt)
{
    /* frames of 16 revolutions: 1/16-order bins, the orders at bin centres */
    gs_err e;
    tf_map m;
    spectrum_opts o = opts_of(WIN_HANN, (size_t)llround(16 * s->spr), 0.5, SCALE_PEAK, 1);
    if (ordermap_compute(s, &o, &m, &e) != GS_OK) {
        check_true(0, e.msg);
        return;
    }
    size_t bad = 0;
    double worst = 0, worst_amp = 0, xerr = 0;
    for (size_t i = 0; i < m.nx; i++) {
        double dev;
        if (!lines_at(m.v + i * m.ny, m.ny, m.df, tn, nt, 1, 3, &dev) || dev > 0.5)
            bad++;
        worst = fmax(worst, dev);
        for (int k = 0; k < nt; k++) {
            size_t j = (size_t)lround(tn[k].order / m.df);
            worst_amp = fmax(worst_amp, fabs(m.v[i * m.ny + j] - tn[k].amp) / tn[k].amp);
        }
        if (p->b == 0) {
            /* linear speed: the frame centre's angle R = rev(t) inverts in
             * closed form, t = (-r0 + sqrt(r0^2 + 2 a 60 R)) / a */
            double R = ((double)i * (double)(o.nfft / 2) + (double)(o.nfft / 2)) / s->spr;
            double t = (-p->r0 + sqrt(p->r0 * p->r0 + 2 * p->a * 60 * R)) / p->a;
            xerr = fmax(xerr, fabs(m.x[i] - prof_rpm(p, t)) / prof_rpm(p, t));
        }
    }
    char what[300];
    snprintf(what, sizeof what, "%s: order map (16-rev frames) shows orders 1, 30, 60 as its strongest lines in "
             "all %zu frames, at the bin of the order (worst %.2f bin, %zu frames off)", name, m.nx, worst, bad);
    check_true(m.nx > 20 && bad == 0, what);
    snprintf(what, sizeof what, "%s: order map amplitudes at the orders within 0.3 %% of the tones' "
             "(worst %.3g %%)", name, 100 * worst_amp);
    check_true(worst_amp <= 3e-3, what);
    if (p->b == 0) {
        /* the frame centre is an angle sample, whose time the resampler
         * solves from the trapezoidal angle, exact for a linear speed, and
         * whose rpm it interpolates linearly, exact too: rounding only,
         * the quadratic's cancellation included: 1e-9 */
        snprintf(what, sizeof what, "%s: order map frames at the rpm of their centre angle (max rel. error)", name);
        check_le(xerr, 1e-9, what);
    }
    tf_map_free(&m);
}

static void runups(void)
{
    const double fs = 20000, T = 10;
    const size_t n = (size_t)(fs * T);
    const tone tn[3] = {{1, 1.0}, {30, 0.5}, {60, 0.25}};
    const profile prof[2] = {
        {"linear run-up 600 -> 3000 rpm", 600, 240, 0, 0},
        {"modulated run-up 900 + 180 t + 150 sin(2 pi 0.25 t) rpm", 900, 180, 150, 0.25},
    };
    double *x = malloc(n * sizeof *x), *rpm = malloc(n * sizeof *rpm);
    for (int pi = 0; pi < 2; pi++) {
        const profile *p = &prof[pi];
        build_runup(p, fs, n, tn, 3, x, rpm);
        rpm_maps(p, x, rpm, n, fs, tn, 3);

        order_signal s;
        gs_err e;
        char what[300];
        if (order_resample(x, rpm, n, fs, 0, &s, &e) != GS_OK) {
            check_true(0, e.msg);
            continue;
        }
        /* spr = 2 ceil(fs/2 / (rpm_min/60)): 2000 at 600 rpm, 1334 at 900 */
        double spr_exp = 2 * ceil(0.5 * fs / (p->r0 / 60));
        snprintf(what, sizeof what, "%s: angle rate puts the Nyquist order at fs/2 at the lowest speed", p->name);
        check_rel(s.spr, spr_exp, 0, what);
        /* revolutions: the trapezoidal integral of the sampled rpm against
         * the closed form; exact for the linear profile, and the sine's
         * curvature costs T h^2 rpm''/720 ~ 1e-8 rev of ~300: 1e-9 */
        double rev_end = prof_rev(p, (double)(n - 1) / fs);
        snprintf(what, sizeof what, "%s: revolutions covered", p->name);
        check_rel(s.revs, rev_end, 1e-9, what);
        spectrum sp;
        if (order_lines(p->name, &s, (size_t)llround(64 * s.spr), tn, 3, 0, &sp) == GS_OK)
            spectrum_free(&sp);
        ordermap_check(p->name, p, &s, tn, 3);
        order_signal_free(&s);
    }
    free(x);
    free(rpm);

    /* Decimation: a slower run-up, 600 -> 1200 rpm in 5 s, so that orders
     * 150 and 200 stay below 0.2 fs in time (the resampler's flat band).
     * max_order 100: spr 2000 / D with D = floor(2000 / 256) = 7, so 285.7
     * samples per revolution, Nyquist order 142.9; order 200 would fold to
     * 85.7 and order 150 to 135.7. */
    const double T2 = 5;
    const size_t n2 = (size_t)(fs * T2);
    const profile slow = {"slow run-up 600 -> 1200 rpm", 600, 120, 0, 0};
    const tone tn5[5] = {{1, 1.0}, {30, 0.5}, {60, 0.25}, {150, 0.5}, {200, 0.5}};
    x = malloc(n2 * sizeof *x);
    rpm = malloc(n2 * sizeof *rpm);
    build_runup(&slow, fs, n2, tn5, 5, x, rpm);
    order_signal full, dec;
    gs_err e;
    if (order_resample(x, rpm, n2, fs, 0, &full, &e) != GS_OK || order_resample(x, rpm, n2, fs, 100, &dec, &e) != GS_OK) {
        check_true(0, e.msg);
        free(x);
        free(rpm);
        return;
    }
    check_rel(dec.spr, 2000.0 / 7, 1e-15, "decimation to max_order 100: 2000/7 samples per revolution (>= 2.56 per order)");
    spectrum sf, sd;
    /* nfft = spr * 14 revolutions in both (28000 and 4000): integer orders at bin centres */
    if (order_lines("slow run-up, no decimation", &full, 28000, tn5, 5, 0, &sf) == GS_OK) {
        if (order_lines("slow run-up, max_order 100", &dec, 4000, tn5, 5, 100, &sd) == GS_OK) {
            /* what lands below max_order from the two tones above it:
             * around 85.7 (order 200 folded), and anywhere else away from
             * the true lines */
            double a150 = sf.value[150 * 14], a200 = sf.value[200 * 14];
            double fold = 0, below = 0;
            for (size_t j = 0; j < sd.nbins && sd.freq[j] < 100; j++) {
                double o = sd.freq[j];
                if (fabs(o - 85.714) <= 0.5)
                    fold = fmax(fold, sd.value[j]);
                if (fabs(o - 1) > 0.5 && fabs(o - 30) > 0.5 && fabs(o - 60) > 0.5 && o > 0.5)
                    below = fmax(below, sd.value[j]);
            }
            double at1357 = 0;
            for (size_t j = 0; j < sd.nbins; j++)
                if (fabs(sd.freq[j] - 135.714) <= 0.5)
                    at1357 = fmax(at1357, sd.value[j]);
            printf("# undecimated: order 150 reads %.6g, order 200 reads %.6g (tones 0.5)\n", a150, a200);
            /* order 150 lies in the FIR's transition band (max_order up to
             * 185.7), above the new Nyquist, and folds to 135.7: above
             * max_order, where the order spectrum is not calibrated (the
             * 2.56 convention); printed, not asserted */
            printf("# decimated: order 200 folded to 85.7 reads %.3g; order 150 folded to 135.7 (above max_order, "
                   "in the transition band) reads %.3g, %.3g of its undecimated value\n", fold, at1357, at1357 / a150);
            char what[300];
            /* the FIR's stopband begins at 285.7 - 100 = 185.7 orders, so
             * that nothing folds below max_order; its Kaiser (beta 8)
             * stopband is ~ -80 dB, 1e-4; asserted 1e-3 of the tone */
            snprintf(what, sizeof what, "max_order 100: order 200 (0.5) folded to 85.7 suppressed by %.3g "
                     "(at least 1000 asserted)", a200 / fold);
            check_true(fold <= 1e-3 * a200, what);
            snprintf(what, sizeof what, "max_order 100: nothing from orders 150 and 200 lands below order 100 "
                     "(largest off-line value %.3g, at most 1e-3 of the 0.5 tones asserted)", below);
            check_true(below <= 5e-4, what);
            spectrum_free(&sd);
        }
        spectrum_free(&sf);
    }
    order_signal_free(&full);
    order_signal_free(&dec);
    free(x);
    free(rpm);
}

/* ---- 5. peaks and labels --------------------------------------------------- */

static void peaks_and_labels(void)
{
    kinematics k;
    kinematics_at(1240, 30, 90, 30, 90, &k);
    /* closed forms: fr1 = 1240/60, fr2 = fr1 30/90, fr3 = fr2 30/90,
     * fm1 = 30 fr1 = 620, fm2 = 30 fr2 = 620/3; products of exact ratios,
     * rounding only: 1e-15 */
    check_rel(k.fr[0], 1240.0 / 60, 1e-15, "kinematics at 1240 rpm: fr1 = 20.6667 Hz");
    check_rel(k.fr[1], 1240.0 / 180, 1e-15, "kinematics: fr2 = fr1 z1/z2 = 6.8889 Hz");
    check_rel(k.fr[2], 1240.0 / 540, 1e-15, "kinematics: fr3 = fr2 z3/z4 = 2.2963 Hz");
    check_rel(k.fm[0], 620, 1e-15, "kinematics: fm1 = z1 fr1 = 620 Hz");
    check_rel(k.fm[1], 620.0 / 3, 1e-15, "kinematics: fm2 = z3 fr2 = 206.667 Hz");

    const double fr1 = k.fr[0], fr3 = k.fr[2], fm1 = k.fm[0], fm2 = k.fm[1];
    /* strongest first; the labels are what the rule "every source within
     * tol, simplest (lowest harmonic + sideband count) first, '='-joined"
     * gives with this train, where fm1 = 3 fm2 and fr1 = 3 fr2 */
    struct { double f, a; const char *label; } c[] = {
        {fm1, 1.0, "fm1=3fm2"},
        {2 * fm1, 0.8, "2fm1=6fm2"},
        {fm2, 0.6, "fm2"},
        {fr1, 0.5, "fr1=3fr2"},
        {fm1 + fr1, 0.4, "fm1+fr1=fm1+3fr2=3fm2+3fr2"},
        {fm1 - fr1, 0.3, "fm1-fr1=fm1-3fr2=3fm2-3fr2"},
        {4 * fm1 - 2 * fr1, 0.2, "4fm1-2fr1"},
        {fm2 + fr3, 0.15, "fm2+fr3"},
    };
    enum { NC = sizeof c / sizeof c[0] };
    /* 10 s at 6.4 kHz: 0.1 Hz bins, fm2 +- fr3 23 bins from fm2 */
    const double fs = 6400;
    const size_t n = 64000;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs;
        x[i] = 0;
        for (int j = 0; j < NC; j++)
            x[i] += c[j].a * sin(2 * PI * c[j].f * t + 0.1 * j);
    }
    spectrum s;
    gs_err e;
    spectrum_opts o = opts_of(WIN_HANN, 0, 0, SCALE_PEAK, 1);
    if (spectrum_compute(x, n, fs, &o, &s, &e) != GS_OK) {
        check_true(0, e.msg);
        free(x);
        return;
    }
    spectral_peak p[NC + 4];
    size_t np = peaks_find(&s, 0, p, NC);
    check_int((long)np, NC, "peaks_find with n = 8 returns 8 peaks");
    machine train = {.has_gears = 1, .z = {30, 90, 30, 90}};
    peaks_label_machine(p, np, &train, k.fr[0], s.df, LABEL_HZ);
    int sorted = 1;
    for (size_t i = 1; i < np; i++)
        sorted &= p[i].value <= p[i - 1].value;
    check_true(sorted, "peaks come strongest first");
    for (size_t i = 0; i < np && i < NC; i++) {
        char what[200];
        snprintf(what, sizeof what, "peak %zu (%.4f Hz, amplitude %g) is the component at %.4f Hz", i + 1, p[i].freq,
                 p[i].value, c[i].f);
        check_true(fabs(p[i].freq - c[i].f) < s.df, what);
        snprintf(what, sizeof what, "peak %zu label", i + 1);
        check_str(p[i].label, c[i].label, what);
        double off = c[i].f / s.df - floor(c[i].f / s.df);
        if (off > 0.05 && off < 0.95) {
            /* the log-parabola's bias for hann is ~1e-2 bin at most */
            snprintf(what, sizeof what, "peak %zu, %.2f bin off a bin centre: refined frequency within 0.1 bin "
                     "(error %.4f bin)", i + 1, off, fabs(p[i].freq - c[i].f) / s.df);
            check_true(fabs(p[i].freq - c[i].f) <= 0.1 * s.df, what);
            /* the same parabola's value is biased up for hann: +1.8 % at a
             * third of a bin, +3.8 % at half a bin (the hann DTFT through
             * the rule); asserted 4 %, documenting the method, not a bound
             * one would choose */
            snprintf(what, sizeof what, "peak %zu: refined amplitude within the log-parabola's hann bias "
                     "(4 %%) of %g (error %+.2f %%)", i + 1, c[i].a, 100 * (p[i].value / c[i].a - 1));
            check_true(fabs(p[i].value / c[i].a - 1) <= 0.04, what);
        }
    }
    spectral_peak q[3];
    size_t nq = peaks_find(&s, 0, q, 3);
    int same = nq == 3;
    for (size_t i = 0; i < nq; i++)
        same &= q[i].bin == p[i].bin;
    check_true(same, "peaks_find with n = 3 returns the same 3 strongest peaks");
    nq = peaks_find(&s, 0.35, p, NC + 4);
    check_int((long)nq, 5, "peaks_find with min_value 0.35 returns the 5 peaks above it");
    spectrum_free(&s);
    free(x);
}

/* ---- 6. bad input -------------------------------------------------------- */

static void bad_input(void)
{
    static double x[1000], rpm[1000], down[1000];
    for (int i = 0; i < 1000; i++) {
        x[i] = sin(0.1 * i);
        rpm[i] = 1240;
        down[i] = 1000 - i;          /* coasts down to 1 rpm ... */
    }
    down[999] = 0;                   /* ... and stops */
    spectrum s;
    tf_map m;
    order_signal os;
    gs_err e;
    spectrum_opts o = opts_of(WIN_HANN, 2048, 0.5, SCALE_PEAK, 1);
    check_int(spectrum_compute(x, 1000, 100, &o, &s, &e), GS_ERR, "nfft longer than the signal is refused");
    check_str(e.msg, "nfft 2048 is longer than the signal's 1000 samples", "  ... with");
    check_true(s.value == NULL && s.freq == NULL, "  ... and leaves no arrays behind");
    check_int(stft_compute(x, 1000, 100, 0, &o, &m, &e), GS_ERR, "stft: nfft longer than the signal is refused");
    check_str(e.msg, "nfft 2048 is longer than the signal's 1000 samples", "  ... with");
    o.nfft = 1;
    check_int(spectrum_compute(x, 1000, 100, &o, &s, &e), GS_ERR, "nfft 1 is refused");
    check_str(e.msg, "nfft must be at least 2, got 1", "  ... with");
    o.nfft = 256;
    o.overlap = 1;
    check_int(spectrum_compute(x, 1000, 100, &o, &s, &e), GS_ERR, "overlap 1 is refused");
    check_str(e.msg, "overlap must be at least 0 and below 100 %, got 100 %", "  ... with");
    o.overlap = -0.1;
    check_int(spectrum_compute(x, 1000, 100, &o, &s, &e), GS_ERR, "overlap -0.1 is refused");
    check_str(e.msg, "overlap must be at least 0 and below 100 %, got -10 %", "  ... with");
    o.overlap = 0.5;
    o.nfft = 0;
    check_int(spectrum_compute(x, 1, 100, &o, &s, &e), GS_ERR, "a signal of one sample is refused");
    check_str(e.msg, "the signal has 1 sample; a spectrum needs at least 2", "  ... with");
    o.nfft = 256;
    check_int(rpmmap_compute(x, rpm, 1000, 100, &o, RPMMAP_TIME, 0, &m, &e), GS_ERR, "rpmmap on a constant speed is refused");
    check_str(e.msg, "this needs a run-up or coast-down, and the speed stays within 1240 .. 1240 rpm "
                     "(run runup=RPM0:RPM1)", "  ... with");
    check_true(m.v == NULL && m.nx == 0, "  ... and leaves no map behind");
    /* a steady speed with a run's torsional vibration, 1 % at the mesh
     * frequency: its trend (means over twentieths, here whole periods)
     * does not move, so there is still no map */
    static double vib[20000], vx[20000];
    for (int i = 0; i < 20000; i++) {
        vib[i] = 1240 * (1 + 0.01 * sin(2 * PI * 620 * i / 20000.0));
        vx[i] = sin(0.1 * i);
    }
    double lo, hi;
    speed_trend_range(vib, 20000, &lo, &hi);
    check_le(fmax(fabs(lo - 1240), fabs(hi - 1240)), 1e-9, "speed trend of 1240 rpm with 1 % torsional vibration "
                                                            "stays at 1240 rpm (max abs deviation, rpm)");
    check_int(rpmmap_compute(vx, vib, 20000, 20000, &o, RPMMAP_TIME, 0, &m, &e), GS_ERR,
              "rpmmap on a steady speed with 1 % torsional vibration is refused");
    check_int(order_resample(x, down, 1000, 100, 0, &os, &e), GS_ERR, "order_resample on a speed that falls to 0 is refused");
    check_str(e.msg, "order tracking needs a positive speed throughout; it falls to 0 rpm", "  ... with");
    check_true(os.x == NULL && os.n == 0, "  ... and leaves no signal behind");
    static double gap[1000];
    for (int i = 0; i < 1000; i++)
        gap[i] = i == 500 ? NAN : 600;
    check_int(order_resample(x, gap, 1000, 100, 0, &os, &e), GS_ERR, "order_resample on a speed with a NaN is refused");
    check_str(e.msg, "order tracking needs a finite speed, and sample 500 of it is nan", "  ... with");
}

void test_analysis(void)
{
    amplitude_bin_centre();
    flattop_between_bins();
    parseval();
    dc_nyquist();
    against_scipy();
    chirp_ridge();
    runups();
    peaks_and_labels();
    bad_input();
    analysis_cleanup();
}
