/* tsa.c - see tsa.h */
#include "tsa.h"

#include <complex.h>
#include <fftw3.h>
#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int tsa_compute(const double *x, size_t n, const double *speed, double speed_const, size_t revs,
                tsa_result *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    if (n < 4)
        return gs_fail(e, "tsa needs at least 4 samples, got %zu", n);
    double smin = speed ? speed[0] : speed_const;
    if (speed) {
        for (size_t i = 0; i < n; i++) {
            if (!(speed[i] > 0) || !isfinite(speed[i]))
                return gs_fail(e, "tsa needs a speed above 0 throughout, got %g at sample %zu",
                               speed[i], i);
            if (speed[i] < smin)
                smin = speed[i];
        }
    } else if (!(speed_const > 0) || !isfinite(speed_const)) {
        return gs_fail(e, "tsa needs a speed above 0, got %g", speed_const);
    }
    double spr = 1 / smin;
    if (spr > TSA_NPR_MAX)
        return gs_fail(e, "tsa: %.0f samples per revolution is more than the %u allowed", spr,
                       TSA_NPR_MAX);
    size_t npr = 8;
    while (npr < spr * (1 - 1e-12))
        npr *= 2;
    double *th = malloc(n * sizeof *th);
    if (!th)
        return gs_fail(e, "out of memory for the shaft angle");
    th[0] = 0;
    for (size_t i = 1; i < n; i++)
        th[i] = speed ? th[i - 1] + (speed[i - 1] + speed[i]) / 2 : i * speed_const;
    size_t avail = (size_t)floor(th[n - 1] * (1 + 1e-12));
    if (avail < 1) {
        double held = th[n - 1];
        free(th);
        return gs_fail(e, "tsa needs at least one whole revolution, the signal holds %.3g", held);
    }
    if (revs == 0)
        revs = avail;
    if (revs > avail) {
        free(th);
        return gs_fail(e, "revs=%zu but the signal holds %zu whole revolutions", revs, avail);
    }
    double *idx = malloc(n * sizeof *idx), *acc = calloc(npr, sizeof *acc);
    gsl_interp *sp = gsl_interp_alloc(gsl_interp_cspline, n);
    gsl_interp_accel *ac = gsl_interp_accel_alloc();
    if (!idx || !acc || !sp || !ac) {
        free(th), free(idx), free(acc);
        if (sp)
            gsl_interp_free(sp);
        if (ac)
            gsl_interp_accel_free(ac);
        return gs_fail(e, "out of memory for the resampling");
    }
    for (size_t i = 0; i < n; i++)
        idx[i] = (double)i;
    gsl_interp_init(sp, idx, x, n);
    size_t i = 0;
    for (size_t r = 0; r < revs; r++)
        for (size_t j = 0; j < npr; j++) {
            double target = r + (double)j / npr;
            while (i + 2 < n && th[i + 1] <= target)
                i++;
            /* the fractional sample where the angle reaches target (the
             * angle linear between samples) */
            double t = i + (target - th[i]) / (th[i + 1] - th[i]);
            if (t > n - 1)
                t = (double)(n - 1);
            acc[j] += gsl_interp_eval(sp, idx, x, t, ac);
        }
    for (size_t j = 0; j < npr; j++)
        acc[j] /= (double)revs;
    gsl_interp_free(sp);
    gsl_interp_accel_free(ac);
    free(th), free(idx);
    out->npr = npr;
    out->revs = revs;
    out->revs_avail = avail;
    out->spr_max = spr;
    out->tsa = acc;
    return GS_OK;
}

void tsa_free(tsa_result *t)
{
    free(t->tsa);
    t->tsa = NULL;
}

/* X = DFT(x), npr/2 + 1 bins; NULL when out of memory */
static fftw_complex *forward(const double *x, size_t npr)
{
    double *in = fftw_malloc(npr * sizeof *in);
    fftw_complex *X = fftw_malloc((npr / 2 + 1) * sizeof *X);
    if (!in || !X) {
        fftw_free(in), fftw_free(X);
        return NULL;
    }
    fftw_plan p = fftw_plan_dft_r2c_1d((int)npr, in, X, FFTW_ESTIMATE);
    memcpy(in, x, npr * sizeof *in);
    fftw_execute(p);
    fftw_destroy_plan(p);
    fftw_free(in);
    return X;
}

/* out = IDFT(X) (X is overwritten by FFTW's c2r) */
static int backward(fftw_complex *X, size_t npr, double *out)
{
    double *o = fftw_malloc(npr * sizeof *o);
    fftw_complex *c = fftw_malloc((npr / 2 + 1) * sizeof *c);
    if (!o || !c) {
        fftw_free(o), fftw_free(c);
        return GS_ERR;
    }
    fftw_plan p = fftw_plan_dft_c2r_1d((int)npr, c, o, FFTW_ESTIMATE);
    memcpy(c, X, (npr / 2 + 1) * sizeof *c);
    fftw_execute(p);
    fftw_destroy_plan(p);
    for (size_t j = 0; j < npr; j++)
        out[j] = o[j] / (double)npr;
    fftw_free(o), fftw_free(c);
    return GS_OK;
}

enum { K_DC, K_SHAFT, K_MESH, K_SIDE, K_OTHER };

static int kind_of(size_t k, int Z, int S)
{
    if (k == 0)
        return K_DC;
    if (k % (size_t)Z == 0)
        return K_MESH;
    if (k <= (size_t)S)
        return K_SHAFT;
    if ((k + 1) % (size_t)Z == 0 || (k - 1) % (size_t)Z == 0)
        return K_SIDE;
    return K_OTHER;
}

int tsa_parts_compute(const double *tsa, size_t npr, int mesh_order, int shaft_orders, tsa_parts *out,
                      gs_err *e)
{
    memset(out, 0, sizeof *out);
    if (mesh_order < 2 || (size_t)mesh_order >= npr / 2)
        return gs_fail(e, "the mesh order must be between 2 and %zu (below half the %zu points per "
                          "revolution), got %d", npr / 2 - 1, npr, mesh_order);
    if (shaft_orders < 0 || shaft_orders >= mesh_order - 1)
        return gs_fail(e, "the shaft orders kept apart must be between 0 and %d, got %d",
                       mesh_order - 2, shaft_orders);
    fftw_complex *X = forward(tsa, npr), *Y = fftw_malloc((npr / 2 + 1) * sizeof *Y);
    out->reg = malloc(npr * sizeof(double));
    out->res = malloc(npr * sizeof(double));
    out->dif = malloc(npr * sizeof(double));
    int ok = X && Y && out->reg && out->res && out->dif;
    /* each part keeps the bins of its kinds and zeroes the others */
    static const int keep[3][5] = {
        {0, 1, 1, 0, 0},    /* regular */
        {0, 0, 0, 1, 1},    /* residual */
        {0, 0, 0, 0, 1},    /* difference */
    };
    double *dst[3] = {out->reg, out->res, out->dif};
    for (int p = 0; ok && p < 3; p++) {
        for (size_t k = 0; k <= npr / 2; k++)
            Y[k] = keep[p][kind_of(k, mesh_order, shaft_orders)] ? X[k] : 0;
        ok = backward(Y, npr, dst[p]) == GS_OK;
    }
    fftw_free(X), fftw_free(Y);
    if (!ok) {
        tsa_parts_free(out);
        return gs_fail(e, "out of memory for the tsa's parts");
    }
    out->npr = npr;
    out->mesh_order = mesh_order;
    out->shaft_orders = shaft_orders;
    return GS_OK;
}

void tsa_parts_free(tsa_parts *p)
{
    free(p->reg), free(p->res), free(p->dif);
    p->reg = p->res = p->dif = NULL;
}

int tsa_order_amplitudes(const double *x, size_t npr, double *amp, gs_err *e)
{
    fftw_complex *X = forward(x, npr);
    if (!X)
        return gs_fail(e, "out of memory for the tsa's orders");
    for (size_t k = 0; k <= npr / 2; k++)
        amp[k] = cabs(X[k]) * (k == 0 || 2 * k == npr ? 1 : 2) / (double)npr;
    fftw_free(X);
    return GS_OK;
}

int tsa_band_envelope(const double *x, size_t npr, size_t lo, size_t hi, double *env, gs_err *e)
{
    if (lo < 1 || hi < lo || 2 * hi >= npr)
        return gs_fail(e, "the band of orders %zu..%zu is not inside 1..%zu", lo, hi, npr / 2 - 1);
    fftw_complex *X = forward(x, npr);
    fftw_complex *z = fftw_malloc(npr * sizeof *z);
    if (!X || !z) {
        fftw_free(X), fftw_free(z);
        return gs_fail(e, "out of memory for the envelope");
    }
    /* the analytic signal of the band: its positive orders doubled, the
     * rest zero */
    for (size_t k = 0; k < npr; k++)
        z[k] = k >= lo && k <= hi ? 2 * X[k] : 0;
    fftw_plan p = fftw_plan_dft_1d((int)npr, z, z, FFTW_BACKWARD, FFTW_ESTIMATE);
    fftw_execute(p);
    fftw_destroy_plan(p);
    for (size_t j = 0; j < npr; j++)
        env[j] = cabs(z[j]) / (double)npr;
    fftw_free(X), fftw_free(z);
    return GS_OK;
}
