/* freqint.c - integration of an acceleration in the frequency domain:
 * the DFT divided by (j 2 pi f)^k inside a band, zero outside
 * (docs/analysis.md, "Integration"). */
#include "dsp.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int freq_integrate(const double *x, size_t n, double fs, double to_mps2, int times, double lo,
                   double hi, double *y, gs_err *e)
{
    if (times != 1 && times != 2)
        return gs_fail(e, "integration '%d' times is not allowed: 1 (velocity) or 2 (displacement)", times);
    if (!(fs > 0) || !isfinite(fs))
        return gs_fail(e, "sampling rate '%g' Hz is not allowed: integration needs a positive fs", fs);
    if (!(lo > 0 && lo < hi && hi < fs / 2))
        return gs_fail(e, "band '%g:%g' Hz is not allowed: it needs 0 < lo < hi < %g Hz (fs/2)", lo, hi,
                       fs / 2);
    if (n < 2)
        return gs_fail(e, "the signal has %zu sample%s; integration needs at least 2", n, n == 1 ? "" : "s");
    size_t nb = n / 2 + 1;
    double *in = fftw_malloc(n * sizeof *in);
    fftw_complex *X = fftw_malloc(nb * sizeof *X);
    fftw_plan fwd = NULL, inv = NULL;
    if (in && X) {
        fwd = fftw_plan_dft_r2c_1d((int)n, in, X, FFTW_ESTIMATE);
        inv = fftw_plan_dft_c2r_1d((int)n, X, in, FFTW_ESTIMATE);
    }
    if (!fwd || !inv) {
        if (fwd)
            fftw_destroy_plan(fwd);
        if (inv)
            fftw_destroy_plan(inv);
        fftw_free(in);
        fftw_free(X);
        return gs_fail(e, "out of memory for an FFT of %zu points", n);
    }
    memcpy(in, x, n * sizeof *in);
    fftw_execute(fwd);
    /* m/s -> mm/s (1e3), m -> um (1e6); 1/n undoes FFTW's unnormalised pair */
    double unit = times == 1 ? 1e3 : 1e6;
    double scale = to_mps2 * unit / (double)n;
    for (size_t k = 0; k < nb; k++) {
        double f = (double)k * fs / (double)n;
        if (f < lo || f > hi) {
            X[k] = 0;
            continue;
        }
        double complex jw = I * 2 * PI * f;
        X[k] *= scale / (times == 1 ? jw : jw * jw);
    }
    fftw_execute(inv);                      /* c2r destroys X: it is not read again */
    memcpy(y, in, n * sizeof *y);
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
    fftw_free(in);
    fftw_free(X);
    return GS_OK;
}

int iso_velocity_rms(const double *acc, size_t n, double fs, double to_mps2, double *rms_mm_s, gs_err *e)
{
    if (!(fs > 2 * ISO_VELOCITY_HI))
        return gs_fail(e, "the iso 10816 velocity needs fs above %g Hz (its band is %g-%g Hz), got %g Hz",
                       2 * ISO_VELOCITY_HI, ISO_VELOCITY_LO, ISO_VELOCITY_HI, fs);
    double *v = malloc((n ? n : 1) * sizeof *v);
    if (!v)
        return gs_fail(e, "out of memory for %zu samples", n);
    int rc = freq_integrate(acc, n, fs, to_mps2, 1, ISO_VELOCITY_LO, ISO_VELOCITY_HI, v, e);
    if (rc == GS_OK) {
        double s = 0;
        for (size_t i = 0; i < n; i++)
            s += v[i] * v[i];
        *rms_mm_s = sqrt(s / (double)n);
    }
    free(v);
    return rc;
}
