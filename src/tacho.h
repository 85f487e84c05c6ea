/* tacho.h - a tachometer's (or key-phasor's) pulse train turned into a
 * speed signal.
 *
 * A pulse is a rising crossing of `level`: counted when the signal reaches
 * level after having been at or below level - hyst since the last pulse
 * (the hysteresis keeps noise on a slow edge from counting twice); its
 * time is interpolated linearly between the two samples that straddle the
 * level.  With ppr pulses per revolution, each period between consecutive
 * pulses gives the speed 60 / (ppr T) rpm at its mid-time (exact for a
 * speed that is linear in time over the period: the mean speed over an
 * interval is the speed at its middle).  Those points are interpolated onto
 * every sample by PCHIP (Fritsch & Carlson 1980, with scipy's
 * PchipInterpolator end slopes: shape-preserving, no overshoot between
 * pulses), and extended linearly before the first and after the last
 * mid-time by the end slopes (a run-up keeps its rate to the ends).
 *
 * Never prints; GS_ERR with a one-line message; tacho_free frees. */
#ifndef TACHO_H
#define TACHO_H

#include <stddef.h>

#include "gs.h"

typedef struct tacho_result {
    size_t n;               /* samples of rpm, as the pulse signal */
    double *rpm;
    size_t pulses;          /* counted */
    double rpm_min, rpm_max;    /* of the speed points at the periods' mid-times */
    double level, hyst;     /* as used */
} tacho_result;

/* x[0..n-1] sampled at fs > 0.  level: NAN for the midpoint of the
 * signal's extremes; hyst: NAN for a tenth of the extremes' span. */
int tacho_compute(const double *x, size_t n, double fs, double level, double hyst, int ppr,
                  tacho_result *out, gs_err *e);
void tacho_free(tacho_result *t);

/* PCHIP through (xs[i], ys[i]), i < m (xs increasing, m >= 2), evaluated
 * at the points at[0..na-1], linear beyond the ends with the end slopes. */
void pchip_eval(const double *xs, const double *ys, size_t m, const double *at, size_t na,
                double *out);

#endif
