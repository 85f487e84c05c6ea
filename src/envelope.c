/* envelope.c - the analytic signal through FFTW (scipy.signal.hilbert's
 * construction) and the envelope spectrum (docs/analysis.md, "Filters and
 * envelope"). */
#include "dsp.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int analytic_signal(const double *x, size_t n, double *re, double *im, gs_err *e)
{
    if (n < 2)
        return gs_fail(e, "the signal has %zu sample%s; an analytic signal needs at least 2", n,
                       n == 1 ? "" : "s");
    double *in = fftw_malloc(n * sizeof *in);
    fftw_complex *z = fftw_malloc(n * sizeof *z);
    fftw_plan fwd = NULL, inv = NULL;
    if (in && z) {
        fwd = fftw_plan_dft_r2c_1d((int)n, in, z, FFTW_ESTIMATE);
        inv = fftw_plan_dft_1d((int)n, z, z, FFTW_BACKWARD, FFTW_ESTIMATE);
    }
    if (!fwd || !inv) {
        if (fwd)
            fftw_destroy_plan(fwd);
        if (inv)
            fftw_destroy_plan(inv);
        fftw_free(in);
        fftw_free(z);
        return gs_fail(e, "out of memory for an FFT of %zu points", n);
    }
    memcpy(in, x, n * sizeof *in);
    fftw_execute(fwd);                      /* z[0 .. n/2] */
    /* h: 1 at DC (and at n/2 for even n), 2 up to Nyquist, 0 above */
    size_t half = n / 2;
    for (size_t k = 1; k < (n + 1) / 2; k++)
        z[k] *= 2;
    for (size_t k = half + 1; k < n; k++)
        z[k] = 0;
    fftw_execute(inv);
    double scale = 1.0 / (double)n;
    for (size_t i = 0; i < n; i++) {
        re[i] = creal(z[i]) * scale;
        im[i] = cimag(z[i]) * scale;
    }
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
    fftw_free(in);
    fftw_free(z);
    return GS_OK;
}

int envelope_of(const double *x, size_t n, double *env, gs_err *e)
{
    double *im = malloc((n ? n : 1) * sizeof *im);
    if (!im)
        return gs_fail(e, "out of memory for %zu samples", n);
    int rc = analytic_signal(x, n, env, im, e);
    if (rc == GS_OK)
        for (size_t i = 0; i < n; i++)
            env[i] = hypot(env[i], im[i]);
    free(im);
    return rc;
}

int envelope_spectrum(const double *x, size_t n, double fs, const double *band, int order,
                      const spectrum_opts *o, spectrum *out, double *env_out, gs_err *e)
{
    double *y = malloc((n ? n : 1) * sizeof *y);
    if (!y)
        return gs_fail(e, "out of memory for %zu samples", n);
    int rc = GS_OK;
    /* a band from 0 is a low-pass, one to fs/2 a high-pass, 0 .. fs/2 no filter */
    int lo = band && band[0] > 0, hi = band && band[1] < fs / 2;
    if (band && !(band[0] >= 0 && band[0] < band[1] && band[1] <= fs / 2))
        return free(y), gs_fail(e, "band '%g:%g' Hz is not allowed: it needs 0 <= lo < hi <= %g Hz (fs/2)",
                                band[0], band[1], fs / 2);
    if (lo || hi) {
        sos_filter f;
        rc = butter_design(lo && hi ? FILTER_BAND : lo ? FILTER_HIGH : FILTER_LOW, order, lo ? band[0] : band[1],
                           band[1], fs, &f, e);
        if (rc == GS_OK) {
            rc = sos_filtfilt(&f, x, n, y, e);
            sos_filter_free(&f);
        }
    } else {
        memcpy(y, x, n * sizeof *y);
    }
    if (rc == GS_OK)
        rc = envelope_of(y, n, y, e);
    if (rc == GS_OK && env_out)
        memcpy(env_out, y, n * sizeof *y);
    if (rc == GS_OK) {
        double mean = 0;
        for (size_t i = 0; i < n; i++)
            mean += y[i];
        mean /= (double)n;
        for (size_t i = 0; i < n; i++)
            y[i] -= mean;
        rc = spectrum_compute(y, n, fs, o, out, e);
    }
    free(y);
    return rc;
}
