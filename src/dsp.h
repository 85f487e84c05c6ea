/* dsp.h - the signal processing of measured-record diagnosis (issue 12):
 * zero-phase Butterworth filters, the analytic signal and the envelope
 * spectrum, Antoni's fast kurtogram, frequency-domain integration and the
 * real cepstrum.  docs/analysis.md ("Filters and envelope", "Kurtogram",
 * "Integration", "Cepstrum") gives the formulas and their sources.
 *
 * Contract: numerics only; never prints, never exits.  Every call returns
 * GS_OK or GS_ERR with a one-line message in *e, and on failure leaves its
 * outputs untouched or freed.  Results allocated by a call are freed by the
 * matching _free.  Transforms are FFTW's (plans made with FFTW_ESTIMATE per
 * call: these views are computed once per command, not per frame). */
#ifndef DSP_H
#define DSP_H

#include <stddef.h>

#include "analysis.h"
#include "gs.h"

/* ---- Butterworth filters as second-order sections (filter.c) ---------- */

typedef enum filter_kind { FILTER_LOW, FILTER_HIGH, FILTER_BAND } filter_kind;

#define FILTER_ORDER_MAX 10

/* Sections in scipy's layout: s[i] = {b0, b1, b2, 1, a1, a2}, applied in
 * cascade, H(z) = prod (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
 * A band-pass of design order N has N sections (2N poles); a low- or
 * high-pass has ceil(N/2), the odd pole in a first-order section. */
typedef struct sos_filter {
    filter_kind kind;
    int order;              /* the design order N (the zero-phase filter's is 2N) */
    double f1, f2;          /* cutoffs, Hz: f1 alone for low and high */
    double fs;
    size_t nsec;
    double (*s)[6];
} sos_filter;

/* Digital Butterworth of order 1..FILTER_ORDER_MAX by the bilinear
 * transform with prewarped cutoffs (scipy.signal.butter(output='sos')'s
 * transfer function; the sections' pairing and gains may differ, which a
 * cascade's response does not see).  f2 is used by FILTER_BAND only.
 * Fails on cutoffs outside (0, fs/2), or f1 >= f2 for a band. */
int butter_design(filter_kind kind, int order, double f1, double f2, double fs, sos_filter *out,
                  gs_err *e);
void sos_filter_free(sos_filter *f);

/* The edge padding sos_filtfilt uses: 3 (2 nsec + 1 - first-order
 * sections), scipy's padlen default.  The signal must be longer. */
size_t sos_padlen(const sos_filter *f);

/* Forward-backward filtering, scipy.signal.sosfiltfilt(padtype='odd'):
 * odd extension by sos_padlen samples at each end, each pass started from
 * the steady state of a step (sosfilt_zi) scaled by its first sample.
 * y[0..n-1] may be x itself.  Fails when n <= sos_padlen(f). */
int sos_filtfilt(const sos_filter *f, const double *x, size_t n, double *y, gs_err *e);

/* ---- analytic signal and envelope (envelope.c) ------------------------ */

/* The analytic signal of x[0..n-1], scipy.signal.hilbert's construction:
 * the DFT's positive frequencies doubled, DC (and Nyquist for even n)
 * kept, the negative ones zeroed, transformed back.  re[] and im[] get
 * n values each (re equals x to rounding). */
int analytic_signal(const double *x, size_t n, double *re, double *im, gs_err *e);

/* The envelope |analytic signal| into env[0..n-1]. */
int envelope_of(const double *x, size_t n, double *env, gs_err *e);

/* The envelope spectrum: x band-passed in [band[0], band[1]] Hz by a
 * zero-phase Butterworth of design order `order` (0 <= band[0] < band[1]
 * <= fs/2; band[0] = 0: a low-pass at band[1]; band[1] = fs/2: a
 * high-pass at band[0]; both, or band NULL: no filter, which is what a
 * kurtogram's level 0 proposes),
 * its envelope, the envelope's mean removed, and spectrum_compute with *o
 * (so the scale is the spectrum's: a modulation of amplitude a at a bin
 * centre reads a in SCALE_PEAK).  env_out, when not NULL, receives the
 * envelope (mean kept) and must hold n values. */
int envelope_spectrum(const double *x, size_t n, double fs, const double *band, int order,
                      const spectrum_opts *o, spectrum *out, double *env_out, gs_err *e);

/* ---- fast kurtogram (kurtogram.c) -------------------------------------- */

/* Antoni's fast kurtogram to nlevel: rows at the levels 0, 1, 1.6, 2,
 * 2.6, ..., nlevel (2 nlevel rows; level L has bands of fs 2^-(L+1) Hz),
 * columns the 3 2^nlevel cells of the finest grid across 0 .. fs/2, each
 * band's spectral kurtosis (negative values set to 0, as Antoni does)
 * spread over the cells it covers. */
typedef struct kurtogram {
    int nlevel;
    size_t nrows, ncols;
    double fs;
    double *level;          /* nrows */
    double *freq;           /* ncols: cell centres, Hz */
    double *k;              /* nrows x ncols, k[row * ncols + col] */
    /* the band of highest kurtosis (the first in frequency, then level, on a tie) */
    size_t best_row;
    double best_level, best_fc, best_bw, best_k;
} kurtogram;

/* The largest level a record of n samples allows: floor(log2(n)) - 7
 * (Antoni's bound, so that the deepest bands keep >= 128 samples); < 1
 * when the record is too short for any. */
int kurtogram_max_level(size_t n);

/* The default level for n samples: the maximum, at most 7. */
int kurtogram_default_level(size_t n);

int kurtogram_compute(const double *x, size_t n, double fs, int nlevel, kurtogram *out, gs_err *e);
void kurtogram_free(kurtogram *k);

/* ---- frequency-domain integration (freqint.c) -------------------------- */

#define STANDARD_GRAVITY 9.80665   /* m/s^2 per g */

/* Integrate an acceleration `times` times (1: velocity, 2: displacement)
 * by dividing its DFT by (j 2 pi f)^times for lo <= f <= hi and zeroing
 * every other bin (DC, and Nyquist, always).  x is multiplied by to_mps2
 * first (9.80665 for g, 1 for m/s^2); y[0..n-1] is in mm/s (times 1) or
 * um (times 2), and may be x.  Fails unless 0 < lo < hi < fs/2. */
int freq_integrate(const double *x, size_t n, double fs, double to_mps2, int times, double lo,
                   double hi, double *y, gs_err *e);

/* The ISO 10816 / 20816 velocity figure: the rms, in mm/s, of the velocity
 * integrated in 10 .. 1000 Hz.  Fails when fs <= 2 kHz (the band would
 * reach Nyquist) or n < 2. */
#define ISO_VELOCITY_LO 10.0
#define ISO_VELOCITY_HI 1000.0
int iso_velocity_rms(const double *acc, size_t n, double fs, double to_mps2, double *rms_mm_s,
                     gs_err *e);

/* ---- real cepstrum (cepstrum.c) ---------------------------------------- */

/* The real cepstrum c = real(IDFT(log |DFT(x)|)) of the whole record, into
 * a spectrum whose freq[] holds the quefrency k/fs (s) and value[] c[k]
 * for k = 0 .. n/2 (the rest mirrors it); df is 1/fs, nfft n.  |X_k| below
 * 1e-12 max |X| (a zero, or -240 dB) is raised to that floor before the
 * logarithm, so that the record's exact zeros give a finite floor instead
 * of -inf.  Fails on fewer than 4 samples or a record that is zero
 * throughout. */
#define CEPSTRUM_FLOOR 1e-12
int cepstrum_compute(const double *x, size_t n, double fs, spectrum *out, gs_err *e);

#endif
