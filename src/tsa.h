/* tsa.h - the time-synchronous average of a signal on a shaft's angle,
 * and its regular, residual and difference signals.
 *
 * The angle is the integral of the speed (trapezoidal, from 0 at the first
 * sample) in revolutions; the signal is resampled at N points per
 * revolution, N the smallest power of two at or above the samples per
 * revolution at the lowest speed (no sample is lost, and the parts below
 * are FFTs of length N), by a natural cubic spline through the samples
 * (GSL's cspline; a point that falls on a sample takes its value
 * exactly), and the first R whole revolutions are averaged point by point
 * (McFadden 1987; Decker & Zakrajsek 1999, NASA TM-1999-209086).
 *
 * The parts, from the TSA's orders (its DFT: bin k is order k of the
 * shaft), following Zakrajsek, Townsend & Decker 1993 (NASA TM-105950)
 * and Lebold et al. 2000:
 *   regular    = the shaft orders 1..S and the mesh harmonics hZ
 *                (h >= 1, Z the mesh order: the tooth count of the gear
 *                on this shaft);
 *   residual   = TSA - mean - regular;
 *   difference = residual - the first-order sidebands hZ +- 1.
 * S = 2 by default (the shaft frequency and its second harmonic, Lebold's
 * choice; they are kept apart from the mesh since a 1x/2x line is
 * unbalance or misalignment, not the gear).
 *
 * Never prints; GS_ERR with a one-line message; _free frees. */
#ifndef TSA_H
#define TSA_H

#include <stddef.h>

#include "gs.h"

#define TSA_NPR_MAX (1u << 20)

typedef struct tsa_result {
    size_t npr;             /* points per revolution, a power of two */
    size_t revs;            /* revolutions averaged */
    size_t revs_avail;      /* whole revolutions the signal holds */
    double spr_max;         /* samples per revolution at the lowest speed */
    double *tsa;            /* npr points, point j at angle j/npr rev */
} tsa_result;

/* speed: revolutions per sample at each of the n samples, or NULL for the
 * constant speed_const (rev/sample); revs: 0 for every whole revolution. */
int tsa_compute(const double *x, size_t n, const double *speed, double speed_const, size_t revs,
                tsa_result *out, gs_err *e);
void tsa_free(tsa_result *t);

typedef struct tsa_parts {
    size_t npr;
    int mesh_order, shaft_orders;
    double *reg, *res, *dif;    /* npr each */
} tsa_parts;

/* mesh_order Z >= 2 and below npr/2; shaft_orders S >= 0, below Z - 1. */
int tsa_parts_compute(const double *tsa, size_t npr, int mesh_order, int shaft_orders, tsa_parts *out,
                      gs_err *e);
void tsa_parts_free(tsa_parts *p);

/* The amplitude of order k of x[0..npr-1] (2 |X_k| / npr; |X_0| / npr at
 * 0 and npr/2), k <= npr/2; amp receives npr/2 + 1 values.  GS_ERR when
 * out of memory. */
int tsa_order_amplitudes(const double *x, size_t npr, double *amp, gs_err *e);

/* The envelope |x + i H(x)| of x band-passed to the orders lo..hi
 * (0 < lo <= hi < npr/2) through the analytic signal. */
int tsa_band_envelope(const double *x, size_t npr, size_t lo, size_t hi, double *env, gs_err *e);

#endif
