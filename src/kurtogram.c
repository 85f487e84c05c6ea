/* kurtogram.c - Antoni's fast kurtogram: the 1/3-binary tree of
 * quasi-analytic FIR filters and the spectral kurtosis of every band
 * (J. Antoni, "Fast computation of the kurtogram for the detection of
 * transient faults", MSSP 21 (2007) 108-124, and his Fast_Kurtogram.m,
 * revision 12-2014; docs/analysis.md, "Kurtogram").
 *
 * The tree: a node (a complex signal covering one band, decimated so the
 * band is its whole positive half) splits into two by h (lower half) and
 * g (upper half), each decimated by 2, which are the next dyadic level;
 * and, for the levels k + log2(3) - 1 between, into three by h1, h2, h3,
 * each decimated by 3.  The upper half is brought back to positive
 * frequencies by (-1)^n, so children stay in frequency order. */
#include "dsp.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int kurtogram_max_level(size_t n)
{
    int l = 0;
    while (l < 62 && ((size_t)1 << (l + 1)) <= n)
        l++;
    return l - 7;           /* floor(log2 n) - 7 */
}

int kurtogram_default_level(size_t n)
{
    int m = kurtogram_max_level(n);
    return m < 7 ? m : 7;
}

/* MATLAB's fir1(order, wn): a Hamming-windowed (symmetric) ideal low-pass
 * of cutoff wn (relative to Nyquist), scaled to unit gain at DC. */
static void fir1(int order, double wn, double *b)
{
    double sum = 0;
    for (int k = 0; k <= order; k++) {
        double t = k - order / 2.0, x = PI * wn * t;
        double ideal = t == 0 ? wn : wn * sin(x) / x;
        double w = 0.54 - 0.46 * cos(2 * PI * k / order);
        b[k] = ideal * w;
        sum += b[k];
    }
    for (int k = 0; k <= order; k++)
        b[k] /= sum;
}

#define LH 17               /* h: fir1(16, 0.4) */
#define LG 16               /* g: h time-reversed, one tap shorter */
#define L3 25               /* h1, h2, h3: fir1(24, 0.4 * 2/3) */

typedef struct kctx {
    double complex h[LH], g[LG], h3[3][L3];
    kurtogram *out;
    int nlevel;
} kctx;

static void make_filters(kctx *c)
{
    double b[L3];
    fir1(LH - 1, 0.4, b);
    for (int k = 0; k < LH; k++)
        c->h[k] = b[k] * cexp(2 * PI * I * k * 0.125);
    /* Antoni's g = h(1 + mod(1 - n, 16)) .* (-1).^(1 - n), n = 2..17 */
    for (int j = 0; j < LG; j++)
        c->g[j] = c->h[LG - 1 - j] * ((j + 1) % 2 ? -1.0 : 1.0);
    fir1(L3 - 1, 0.4 * 2 / 3, b);
    for (int k = 0; k < L3; k++) {
        double complex h1 = b[k] * cexp(2 * PI * I * k * 0.25 / 3);
        c->h3[0][k] = h1;
        c->h3[1][k] = h1 * cexp(2 * PI * I * k / 6);
        c->h3[2][k] = h1 * cexp(2 * PI * I * k / 3);
    }
}

/* MATLAB's filter(h, 1, x) kept at samples phase, phase + step, ...
 * (0-based): y[t] = sum_k h[k] x[phase + step t - k]. */
static size_t fir_decimate(const double complex *x, size_t n, const double complex *h, int lh, size_t phase,
                           size_t step, double complex *y)
{
    size_t m = 0;
    for (size_t i = phase; i < n; i += step) {
        double complex acc = 0;
        size_t kmax = i + 1 < (size_t)lh ? i + 1 : (size_t)lh;
        for (size_t k = 0; k < kmax; k++)
            acc += h[k] * x[i - k];
        y[m++] = acc;
    }
    return m;
}

/* The kurtosis of x[skip..n-1] as Antoni's kurt(.., 'kurt2'):
 * E|x - m|^4 / (E|x - m|^2)^2 - 2 for a complex signal (- 3 for a real
 * one); 0 when the band is empty or exactly zero. */
static double kurt(const double complex *x, size_t n, size_t skip, int real)
{
    if (n <= skip)
        return 0;
    x += skip;
    n -= skip;
    double complex mean = 0;
    for (size_t i = 0; i < n; i++)
        mean += x[i];
    mean /= (double)n;
    double m2 = 0, m4 = 0;
    for (size_t i = 0; i < n; i++) {
        double complex d = x[i] - mean;
        double a2 = creal(d) * creal(d) + cimag(d) * cimag(d);
        m2 += a2;
        m4 += a2 * a2;
    }
    m2 /= (double)n;
    m4 /= (double)n;
    if (m2 == 0)
        return 0;
    return m4 / (m2 * m2) - (real ? 3 : 2);
}

static size_t row_bands(size_t row)
{
    if (row == 0)
        return 1;
    size_t d = (row + 1) / 2;           /* row 2d-1: level d; row 2d: level d + log2(3) - 1 */
    return row % 2 ? (size_t)1 << d : 3 * ((size_t)1 << (d - 1));
}

/* Band b of a row (of nb) set over its cells, negatives as 0. */
static void put(kurtogram *k, size_t row, size_t b, double v)
{
    size_t nb = row_bands(row), w = k->ncols / nb;
    if (v < 0)
        v = 0;
    for (size_t j = b * w; j < (b + 1) * w; j++)
        k->k[row * k->ncols + j] = v;
}

/* A node at dyadic depth d, band `index` of 2^d. */
static int node(kctx *c, const double complex *x, size_t n, int d, size_t index)
{
    if (d >= c->nlevel)
        return GS_OK;
    if (d <= c->nlevel - 2) {
        /* the ternary split: the level d + log2(3), row 2 (d + 1) */
        double complex *t = malloc((n / 3 + 1) * sizeof *t);
        if (!t)
            return GS_ERR;
        for (int j = 0; j < 3; j++) {
            size_t m = fir_decimate(x, n, c->h3[j], L3, 2, 3, t);
            put(c->out, 2 * (size_t)(d + 1), 3 * index + (size_t)j, kurt(t, m, LH - 1, 0));
        }
        free(t);
    }
    double complex *a = malloc((n / 2 + 1) * sizeof *a), *dd = malloc((n / 2 + 1) * sizeof *dd);
    if (!a || !dd) {
        free(a);
        free(dd);
        return GS_ERR;
    }
    size_t m = fir_decimate(x, n, c->h, LH, 1, 2, a);
    fir_decimate(x, n, c->g, LG, 1, 2, dd);
    for (size_t i = 0; i < m; i += 2)   /* (-1)^(i+1), i 0-based */
        dd[i] = -dd[i];
    size_t row = 2 * (size_t)(d + 1) - 1;
    put(c->out, row, 2 * index, kurt(a, m, LH - 1, 0));
    put(c->out, row, 2 * index + 1, kurt(dd, m, LG - 1, 0));
    int rc = node(c, a, m, d + 1, 2 * index);
    if (rc == GS_OK)
        rc = node(c, dd, m, d + 1, 2 * index + 1);
    free(a);
    free(dd);
    return rc;
}

void kurtogram_free(kurtogram *k)
{
    free(k->level);
    free(k->freq);
    free(k->k);
    k->level = k->freq = k->k = NULL;
    k->nrows = k->ncols = 0;
}

int kurtogram_compute(const double *x, size_t n, double fs, int nlevel, kurtogram *out, gs_err *e)
{
    int lmax = kurtogram_max_level(n);
    if (lmax < 1)
        return gs_fail(e, "the signal has %zu samples; a kurtogram needs at least 256", n);
    if (nlevel < 1 || nlevel > lmax)
        return gs_fail(e, "level '%d' is not allowed: 1 to %d for %zu samples (floor(log2 n) - 7)", nlevel,
                       lmax, n);
    if (!(fs > 0) || !isfinite(fs))
        return gs_fail(e, "sampling rate '%g' Hz is not allowed: a kurtogram needs a positive fs", fs);

    kurtogram k = {0};
    k.nlevel = nlevel;
    k.fs = fs;
    k.nrows = 2 * (size_t)nlevel;
    k.ncols = 3 * ((size_t)1 << nlevel);
    k.level = malloc(k.nrows * sizeof *k.level);
    k.freq = malloc(k.ncols * sizeof *k.freq);
    k.k = calloc(k.nrows * k.ncols, sizeof *k.k);
    double complex *xc = malloc(n * sizeof *xc);
    kctx *c = malloc(sizeof *c);
    int rc = k.level && k.freq && k.k && xc && c ? GS_OK : GS_ERR;
    if (rc == GS_OK) {
        k.level[0] = 0;
        for (size_t r = 1; r < k.nrows; r++)
            k.level[r] = r % 2 ? (double)((r + 1) / 2) : (double)(r / 2) + log2(3) - 1;
        for (size_t j = 0; j < k.ncols; j++)
            k.freq[j] = fs * ((double)j + 0.5) / (2.0 * (double)k.ncols);
        double mean = 0;
        for (size_t i = 0; i < n; i++)
            mean += x[i];
        mean /= (double)n;
        for (size_t i = 0; i < n; i++)
            xc[i] = x[i] - mean;
        make_filters(c);
        c->out = &k;
        c->nlevel = nlevel;
        /* level 0: the whole (real) signal */
        double k0 = kurt(xc, n, 0, 1);
        put(&k, 0, 0, k0);
        rc = node(c, xc, n, 0, 0);
    }
    free(xc);
    free(c);
    if (rc != GS_OK) {
        kurtogram_free(&k);
        return gs_fail(e, "out of memory for a kurtogram of %zu samples", n);
    }
    /* the maximum: the first column, then the first row, that holds it
     * (MATLAB's max over columns of the column maxima) */
    size_t br = 0, bc = 0;
    for (size_t j = 0; j < k.ncols; j++)
        for (size_t r = 0; r < k.nrows; r++)
            if (k.k[r * k.ncols + j] > k.k[br * k.ncols + bc])
                br = r, bc = j;
    size_t nb = row_bands(br);
    size_t b = bc * nb / k.ncols;
    k.best_row = br;
    k.best_level = k.level[br];
    k.best_bw = fs / 2 / (double)nb;
    k.best_fc = ((double)b + 0.5) * k.best_bw;
    k.best_k = k.k[br * k.ncols + bc];
    *out = k;
    return GS_OK;
}
