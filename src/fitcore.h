/* fitcore.h - the numerical core of `fit` (issue 15): the features of a
 * vibration signal that do not depend on the sensor's gain or the
 * transfer path's level, the objective that compares a record's with a
 * model's, and the search for the eccentricity that minimises it, with its
 * 95 % interval.  docs/diagnosis.md states the method.
 *
 * Features: for each mesh harmonic h of fm1 and each sideband order
 * k = +-1 .. +-K of fr1, the sideband-to-carrier ratio in dB,
 * 10 log10(P(h fm1 + k fr1) / P(h fm1)), where P is the power of the
 * Welch-averaged spectrum (Hann window, segments of seglen samples, no
 * overlap) summed over the three bins around the line: a small speed
 * difference moves a line within them.  A record's feature has a variance,
 * from its segments' own spread (the sample variance over the segments,
 * divided by their count: the variance of the average), at least
 * FIT_SD_MIN^2.  A model's feature adds the record's local noise floor
 * (the median power of the bins near the line, away from the line, times
 * the three bins summed) to the model's sideband power scaled to the
 * record's carrier, so that a healthy record (its sidebands at its noise
 * floor) is compared with a model whose sidebands are at the numerical
 * floor without a -inf dB.
 *
 * Objective: J = sum_i (f_rec,i - f_mod,i)^2 / var_i, a chi-square with nf
 * degrees of freedom at the truth when the model is right.
 *
 * Contract: never prints; returns GS_OK or GS_ERR with a message. */
#ifndef FITCORE_H
#define FITCORE_H

#include <stddef.h>

#include "analysis.h"
#include "gs.h"

#define FIT_HARM_MAX 6
#define FIT_K_MAX 3
#define FIT_FEAT_MAX (FIT_HARM_MAX * 2 * FIT_K_MAX)
#define FIT_SD_MIN 0.1          /* dB: the least standard deviation of a feature */
#define FIT_FLOOR_HALF 25       /* bins each side of a line whose median is its floor */
#define FIT_DCHI2 3.84          /* J - Jmin of the 95 % interval (chi-square, 1 dof) */
#define FIT_SEG_FR1_BINS 5      /* segments of 5 / fr1: the first sidebands 5 bins from the carrier */

/* The lines the features read. */
typedef struct fit_lines {
    double fm1, fr1;            /* Hz */
    int nharm;
    int harm[FIT_HARM_MAX];     /* the harmonics h of fm1 */
    int kmax;                   /* sideband orders 1 .. kmax each side */
} fit_lines;

static inline int fit_nfeat(const fit_lines *L)
{
    return L->nharm * 2 * L->kmax;
}

/* Feature i: harmonic harm[i / (2 kmax)], sideband order *k (-kmax .. -1, 1 .. kmax). */
void fit_feature_line(const fit_lines *L, int i, int *h, int *k);
/* Its name, "4fm1-fr1", "5fm1+2fr1". */
void fit_feature_name(const fit_lines *L, int i, char *buf, size_t n);

/* The power of the line at f in a power spectrum: the three bins around it
 * summed (0 when f is outside the spectrum). */
double fit_line_power(const spectrum *s, double f);
/* The noise floor there: the median of the bins within FIT_FLOOR_HALF of
 * the line but more than 2 from it, times 3 (the bins a line sums). */
double fit_line_floor(const spectrum *s, double f);

/* The Welch-averaged power spectrum of x over floor(n / seglen) segments
 * of seglen (at most nseg_max of them, the last ones: 0 for all). */
int fit_power_spectrum(const double *x, size_t n, double fs, size_t seglen, size_t nseg_max, spectrum *out,
                       gs_err *e);

/* A record's features, their variances and floors. */
typedef struct fit_record {
    int nf;
    size_t nseg, seglen;
    double fs;
    double f[FIT_FEAT_MAX];     /* dB, of the averaged spectrum */
    double var[FIT_FEAT_MAX];   /* dB^2, of the average */
    double floor_sb[FIT_FEAT_MAX];  /* the floor at each sideband (power) */
    double carrier[FIT_HARM_MAX];   /* the carriers' powers */
    double carrier_snr[FIT_HARM_MAX];   /* each carrier over its floor, dB */
    spectrum avg;               /* the averaged power spectrum (owned) */
} fit_record;

/* The features of x (n samples at fs) in segments of seglen; at least 3
 * segments (their spread is the variance).  Fails when a line is above
 * the spectrum's band or a carrier has no power. */
int fit_record_make(const double *x, size_t n, double fs, size_t seglen, const fit_lines *L, fit_record *out,
                    gs_err *e);
void fit_record_free(fit_record *r);

/* The model's features against the record (its power spectrum mod). */
void fit_model_features(const spectrum *mod, const fit_lines *L, const fit_record *rec, double *f);

/* J of the model's features. */
double fit_objective(const fit_record *rec, const double *fmod);

/* The threshold above which J says the model does not explain the record:
 * the chi-square 99.9 % quantile for nf degrees of freedom. */
double fit_threshold(int nf);

/* J - Jmin of a 95 % interval when each feature's variance comes from nseg
 * segments: t(0.975, nseg - 1)^2 (10.13 for 4 segments; FIT_DCHI2 = 3.84
 * as nseg grows).  The t quantile, not the normal's, because the
 * variances are estimated from nseg - 1 degrees of freedom. */
double fit_interval_level(size_t nseg);

/* ---- the search over one parameter ------------------------------------ */

/* J at x (the caller runs the model); GS_ERR stops the search. */
typedef int (*fit_eval_fn)(void *arg, double x, double *J, gs_err *e);

#define FIT_GRID_MAX 33
#define FIT_RTOL 0.01
#define FIT_CI_RTOL 0.1
#define FIT_PTS_MAX 128

typedef struct fit_search {
    /* the request */
    double lo, hi;              /* the range searched */
    int ngrid;                  /* grid points, lo + (hi - lo) (i / (ngrid - 1))^2: denser at small x */
    double dJ;                  /* J - Jmin of the interval; 0: FIT_DCHI2 */
    double explain_max;         /* no interval when Jmin is above it (0: always one) */
    double tol;                 /* absolute tolerance of the minimum and the interval's ends, with a
                                 * relative one: FIT_RTOL of the estimate, FIT_CI_RTOL of an end's
                                 * distance from it */
    /* the result */
    int npts;                   /* every point evaluated, ascending x */
    double x[FIT_PTS_MAX], J[FIT_PTS_MAX];
    double best, Jmin;
    double ci_lo, ci_hi;        /* J - Jmin <= dJ; a range end when the profile stays below; NAN
                                 * when Jmin is above explain_max */
    int lo_open, hi_open;       /* the interval reaches the range's end */
    int grid_minima;            /* local minima of J over the grid */
    double gx[FIT_GRID_MAX], gJ[FIT_GRID_MAX];  /* the grid */
    int brent_iter;
} fit_search;

/* Grid, then Brent (gsl_min_fminimizer_brent) in the grid's bracket of
 * its least point, then (unless Jmin is above explain_max: the model does
 * not explain the record, no run is spent on an interval) each end of the
 * interval by regula falsi between the points about it. */
int fit_search_run(fit_search *s, fit_eval_fn f, void *arg, gs_err *e);

/* The profile's local minima (over every point evaluated) whose J is
 * below `below` (identifiability: one minimum below fit_threshold's). */
int fit_search_minima(const fit_search *s, double below);

/* The search's profile, interpolated linearly between its points. */
double fit_search_profile(const fit_search *s, double x);

#endif
