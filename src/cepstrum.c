/* cepstrum.c - the real cepstrum real(IDFT(log |DFT(x)|)) of a record
 * (docs/analysis.md, "Cepstrum"). */
#include "dsp.h"

#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int cepstrum_compute(const double *x, size_t n, double fs, spectrum *out, gs_err *e)
{
    if (n < 4)
        return gs_fail(e, "the signal has %zu sample%s; a cepstrum needs at least 4", n, n == 1 ? "" : "s");
    if (!(fs > 0) || !isfinite(fs))
        return gs_fail(e, "sampling rate '%g' Hz is not allowed: a cepstrum needs a positive fs", fs);
    size_t nb = n / 2 + 1;
    double *in = fftw_malloc(n * sizeof *in);
    fftw_complex *X = fftw_malloc(nb * sizeof *X);
    double *q = malloc(nb * sizeof *q), *c = malloc(nb * sizeof *c);
    fftw_plan fwd = NULL, inv = NULL;
    if (in && X && q && c) {
        fwd = fftw_plan_dft_r2c_1d((int)n, in, X, FFTW_ESTIMATE);
        inv = fftw_plan_dft_c2r_1d((int)n, X, in, FFTW_ESTIMATE);
    }
    int rc = fwd && inv ? GS_OK : gs_fail(e, "out of memory for an FFT of %zu points", n);
    if (rc == GS_OK) {
        memcpy(in, x, n * sizeof *in);
        fftw_execute(fwd);
        double top = 0;
        for (size_t k = 0; k < nb; k++)
            if (cabs(X[k]) > top)
                top = cabs(X[k]);
        if (!(top > 0) || !isfinite(top))
            rc = gs_fail(e, "the signal is %s; its cepstrum is not defined",
                         top > 0 ? "not finite" : "zero throughout");
        /* log|X| is real and even: the inverse of its half spectrum is
         * the real, even cepstrum */
        double floor = top * CEPSTRUM_FLOOR;
        for (size_t k = 0; rc == GS_OK && k < nb; k++) {
            double a = cabs(X[k]);
            X[k] = log(a > floor ? a : floor);
        }
        if (rc == GS_OK) {
            fftw_execute(inv);
            for (size_t k = 0; k < nb; k++) {
                q[k] = (double)k / fs;
                c[k] = in[k] / (double)n;
            }
        }
    }
    if (fwd)
        fftw_destroy_plan(fwd);
    if (inv)
        fftw_destroy_plan(inv);
    fftw_free(in);
    fftw_free(X);
    if (rc != GS_OK) {
        free(q);
        free(c);
        return rc;
    }
    memset(out, 0, sizeof *out);
    out->nfft = n;
    out->nbins = nb;
    out->segments = 1;
    out->fs = fs;
    out->df = 1 / fs;
    out->enbw = 1;
    out->opts.window = WIN_RECT;
    out->opts.nfft = n;
    out->opts.scale = SCALE_PEAK;
    out->freq = q;
    out->value = c;
    return GS_OK;
}
