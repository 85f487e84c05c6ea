/* indicators.c - see indicators.h */
#include "indicators.h"

#include <math.h>
#include <stdlib.h>

#include "tsa.h"

int stat_indicators_compute(const double *x, size_t n, stat_indicators *out, gs_err *e)
{
    if (n < 2)
        return gs_fail(e, "indicators need at least 2 samples, got %zu", n);
    double mean = 0, ms = 0, peak = 0;
    for (size_t i = 0; i < n; i++) {
        mean += x[i];
        ms += x[i] * x[i];
        if (fabs(x[i]) > peak)
            peak = fabs(x[i]);
    }
    mean /= (double)n;
    ms /= (double)n;
    double m2 = 0, m3 = 0, m4 = 0;
    for (size_t i = 0; i < n; i++) {
        double d = x[i] - mean, d2 = d * d;
        m2 += d2;
        m3 += d2 * d;
        m4 += d2 * d2;
    }
    m2 /= (double)n, m3 /= (double)n, m4 /= (double)n;
    if (!(m2 > 0))
        return gs_fail(e, "indicators of a constant signal: it has no variance");
    out->rms = sqrt(ms);
    out->peak = peak;
    out->crest = peak / out->rms;
    out->kurtosis = m4 / (m2 * m2);
    out->skewness = m3 / pow(m2, 1.5);
    return GS_OK;
}

double normalized_moment(const double *x, size_t n, int k)
{
    double mean = 0;
    for (size_t i = 0; i < n; i++)
        mean += x[i];
    mean /= (double)n;
    double s2 = 0, sk = 0;
    for (size_t i = 0; i < n; i++) {
        double d = x[i] - mean;
        s2 += d * d;
        sk += pow(d, k);
    }
    return pow((double)n, k / 2.0 - 1) * sk / pow(s2, k / 2.0);
}

static double rms_of(const double *x, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += x[i] * x[i];
    return sqrt(s / (double)n);
}

int gear_indicators_compute(const double *tsa, size_t npr, int mesh_order, gear_indicators *out,
                            gs_err *e)
{
    int Z = mesh_order;
    if (Z < 2 + SER_SIDEBANDS || (size_t)(Z + SER_SIDEBANDS) >= npr / 2)
        return gs_fail(e, "the gear metrics need a mesh order between %d and %zu at %zu points per "
                          "revolution, got %d", 2 + SER_SIDEBANDS, npr / 2 - SER_SIDEBANDS - 1, npr, Z);
    tsa_parts p;
    if (tsa_parts_compute(tsa, npr, Z, TSA_SHAFT_ORDERS, &p, e) != GS_OK)
        return GS_ERR;
    double *amp = malloc((npr / 2 + 1) * sizeof *amp), *env = malloc(npr * sizeof *env);
    size_t B = (size_t)Z / 2 - 1;
    if (!amp || !env || tsa_order_amplitudes(tsa, npr, amp, e) != GS_OK ||
        tsa_band_envelope(tsa, npr, (size_t)Z - B, (size_t)Z + B, env, e) != GS_OK) {
        if (!amp || !env)
            gs_fail(e, "out of memory for the gear metrics");
        free(amp), free(env);
        tsa_parts_free(&p);
        return GS_ERR;
    }
    double lo = tsa[0], hi = tsa[0];
    for (size_t j = 1; j < npr; j++) {
        if (tsa[j] < lo)
            lo = tsa[j];
        if (tsa[j] > hi)
            hi = tsa[j];
    }
    double mesh = 0;
    for (size_t k = (size_t)Z; k <= npr / 2; k += (size_t)Z)
        mesh += amp[k];
    double side = 0;
    for (int i = 1; i <= SER_SIDEBANDS; i++)
        side += amp[Z - i] + amp[Z + i];
    out->fm0 = (hi - lo) / mesh;
    out->fm4 = normalized_moment(p.dif, npr, 4);
    out->m6a = normalized_moment(p.dif, npr, 6);
    out->m8a = normalized_moment(p.dif, npr, 8);
    out->na4 = normalized_moment(p.res, npr, 4);
    out->nb4 = normalized_moment(env, npr, 4);
    out->er = rms_of(p.dif, npr) / rms_of(p.reg, npr);
    out->ser = side / amp[Z];
    free(amp), free(env);
    tsa_parts_free(&p);
    return GS_OK;
}
