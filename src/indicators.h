/* indicators.h - condition indicators of a signal and, from its
 * time-synchronous average, of a gear (docs/analysis.md, "Condition
 * indicators", states each formula with its source).
 *
 * Statistics of x[0..n-1] (moments about the mean, m_k = mean (x - mean)^k):
 *   rms = sqrt(mean x^2), peak = max |x|, crest = peak / rms,
 *   kurtosis = m4 / m2^2 (not the excess: a normal signal reads 3),
 *   skewness = m3 / m2^1.5.
 * Gear metrics of a TSA of npr points with mesh order Z (tsa.h's parts:
 * regular, residual r, difference d):
 *   fm0 = (max TSA - min TSA) / sum_h A(hZ)          Stewart 1977
 *   fm4 = N sum (d - d')^4 / (sum (d - d')^2)^2      Stewart 1977
 *   m6a = N^2 sum (d - d')^6 / (sum (d - d')^2)^3    Martin 1989
 *   m8a = N^3 sum (d - d')^8 / (sum (d - d')^2)^4    Martin 1989
 *   na4 = N sum (r - r')^4 / (sum (r - r')^2)^2      Zakrajsek 1993
 *   nb4 = the same of the envelope E of the TSA band-passed to the orders
 *         Z - B .. Z + B, B = Z/2 - 1 (rounded down)  Zakrajsek 1994
 *   er  = rms(d) / rms(regular)                      Swansson 1980
 *   ser = sum_{i=1..6} (A(Z - i) + A(Z + i)) / A(Z)  Hanna et al. 2011
 * (' the mean, A the order amplitudes).  NA4 and NB4 are given for one
 * record: Decker's denominator, the variance averaged over the records of
 * a run so far, is this record's variance (M = 1).
 * Never prints; GS_ERR with a one-line message. */
#ifndef INDICATORS_H
#define INDICATORS_H

#include <stddef.h>

#include "gs.h"

typedef struct stat_indicators {
    double rms, peak, crest, kurtosis, skewness;
} stat_indicators;

/* n >= 2 and not constant (kurtosis and skewness need a variance). */
int stat_indicators_compute(const double *x, size_t n, stat_indicators *out, gs_err *e);

typedef struct gear_indicators {
    double fm0, fm4, m6a, m8a, na4, nb4, er, ser;
} gear_indicators;

#define SER_SIDEBANDS 6
#define TSA_SHAFT_ORDERS 2

/* The normalised moment N^(k/2-1) sum (x - x')^k / (sum (x - x')^2)^(k/2),
 * k even >= 4 (k = 4: the kurtosis). */
double normalized_moment(const double *x, size_t n, int k);

/* tsa[0..npr-1] with mesh order Z: 2 + SER_SIDEBANDS <= Z, Z + SER_SIDEBANDS < npr/2. */
int gear_indicators_compute(const double *tsa, size_t npr, int mesh_order, gear_indicators *out,
                            gs_err *e);

#endif
