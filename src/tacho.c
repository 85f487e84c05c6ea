/* tacho.c - see tacho.h */
#include "tacho.h"

#include <math.h>
#include <stdlib.h>

static int sgn(double v)
{
    return (v > 0) - (v < 0);
}

/* scipy's PchipInterpolator end slope: the three-point one-sided
 * estimate, zeroed if its sign differs from the first secant and limited
 * to 3 secants when the secants change sign. */
static double pchip_end(double h0, double h1, double m0, double m1)
{
    double d = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if (sgn(d) != sgn(m0))
        return 0;
    if (sgn(m0) != sgn(m1) && fabs(d) > fabs(3 * m0))
        return 3 * m0;
    return d;
}

void pchip_eval(const double *xs, const double *ys, size_t m, const double *at, size_t na,
                double *out)
{
    double *dy = malloc(m * sizeof *dy);
    if (!dy || m < 2) {
        for (size_t i = 0; i < na; i++)
            out[i] = m ? ys[0] : NAN;
        free(dy);
        return;
    }
    if (m == 2) {
        dy[0] = dy[1] = (ys[1] - ys[0]) / (xs[1] - xs[0]);
    } else {
        for (size_t k = 1; k + 1 < m; k++) {
            double h0 = xs[k] - xs[k - 1], h1 = xs[k + 1] - xs[k];
            double m0 = (ys[k] - ys[k - 1]) / h0, m1 = (ys[k + 1] - ys[k]) / h1;
            if (m0 * m1 <= 0) {
                dy[k] = 0;
            } else {
                /* weighted harmonic mean (Fritsch & Butland) */
                double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
                dy[k] = (w1 + w2) / (w1 / m0 + w2 / m1);
            }
        }
        double h0 = xs[1] - xs[0], h1 = xs[2] - xs[1];
        dy[0] = pchip_end(h0, h1, (ys[1] - ys[0]) / h0, (ys[2] - ys[1]) / h1);
        h0 = xs[m - 1] - xs[m - 2], h1 = xs[m - 2] - xs[m - 3];
        dy[m - 1] = pchip_end(h0, h1, (ys[m - 1] - ys[m - 2]) / h0, (ys[m - 2] - ys[m - 3]) / h1);
    }
    size_t k = 0;
    for (size_t i = 0; i < na; i++) {
        double t = at[i];
        if (t <= xs[0]) {
            out[i] = ys[0] + dy[0] * (t - xs[0]);
            continue;
        }
        if (t >= xs[m - 1]) {
            out[i] = ys[m - 1] + dy[m - 1] * (t - xs[m - 1]);
            continue;
        }
        /* the points are usually asked for in order: walk, else search */
        if (k >= m - 1 || xs[k] > t)
            k = 0;
        while (xs[k + 1] < t)
            k++;
        double h = xs[k + 1] - xs[k], s = (t - xs[k]) / h;
        double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
        double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
        out[i] = h00 * ys[k] + h10 * h * dy[k] + h01 * ys[k + 1] + h11 * h * dy[k + 1];
    }
    free(dy);
}

int tacho_compute(const double *x, size_t n, double fs, double level, double hyst, int ppr,
                  tacho_result *out, gs_err *e)
{
    out->rpm = NULL;
    out->n = 0;
    if (!(fs > 0))
        return gs_fail(e, "tacho needs a sampling rate: the pulse signal has none");
    if (ppr < 1)
        return gs_fail(e, "ppr must be a whole number of pulses per revolution >= 1, got %d", ppr);
    if (n < 3)
        return gs_fail(e, "tacho needs at least 3 samples, got %zu", n);
    double lo = x[0], hi = x[0];
    for (size_t i = 1; i < n; i++) {
        if (x[i] < lo)
            lo = x[i];
        if (x[i] > hi)
            hi = x[i];
    }
    if (isnan(level))
        level = (lo + hi) / 2;
    if (isnan(hyst))
        hyst = (hi - lo) / 10;
    if (!(hyst >= 0))
        return gs_fail(e, "hyst must be >= 0, got %g", hyst);
    size_t cap = 1024, np = 0;
    double *tp = malloc(cap * sizeof *tp);
    if (!tp)
        return gs_fail(e, "out of memory for the pulse times");
    /* armed once the signal has been at or below level - hyst */
    int armed = x[0] <= level - hyst;
    for (size_t i = 1; i < n; i++) {
        if (x[i] <= level - hyst)
            armed = 1;
        if (armed && x[i - 1] < level && x[i] >= level) {
            if (np == cap) {
                double *g = realloc(tp, 2 * cap * sizeof *tp);
                if (!g) {
                    free(tp);
                    return gs_fail(e, "out of memory for the pulse times");
                }
                tp = g, cap *= 2;
            }
            double frac = (level - x[i - 1]) / (x[i] - x[i - 1]);
            tp[np++] = (i - 1 + frac) / fs;
            armed = x[i] <= level - hyst;
        }
    }
    if (np < 3) {
        free(tp);
        return gs_fail(e, "tacho found %zu pulse%s rising through level=%g, needs at least 3", np,
                       np == 1 ? "" : "s", level);
    }
    size_t m = np - 1;
    double *tm = malloc(m * sizeof *tm), *sp = malloc(m * sizeof *sp), *at = malloc(n * sizeof *at);
    double *rpm = malloc(n * sizeof *rpm);
    if (!tm || !sp || !at || !rpm) {
        free(tp), free(tm), free(sp), free(at), free(rpm);
        return gs_fail(e, "out of memory for the speed signal");
    }
    out->rpm_min = INFINITY, out->rpm_max = -INFINITY;
    for (size_t k = 0; k < m; k++) {
        tm[k] = (tp[k] + tp[k + 1]) / 2;
        sp[k] = 60 / (ppr * (tp[k + 1] - tp[k]));
        if (sp[k] < out->rpm_min)
            out->rpm_min = sp[k];
        if (sp[k] > out->rpm_max)
            out->rpm_max = sp[k];
    }
    for (size_t i = 0; i < n; i++)
        at[i] = i / fs;
    pchip_eval(tm, sp, m, at, n, rpm);
    free(tp), free(tm), free(sp), free(at);
    out->rpm = rpm;
    out->n = n;
    out->pulses = np;
    out->level = level;
    out->hyst = hyst;
    return GS_OK;
}

void tacho_free(tacho_result *t)
{
    free(t->rpm);
    t->rpm = NULL;
    t->n = 0;
}
