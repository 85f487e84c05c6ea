/* analysis.h - the diagnosis views of a sampled signal, on FFTW3: the
 * calibrated single-sided spectrum (averaged over segments, Welch), the
 * STFT, the waterfall, the RPM-frequency map, computed order tracking
 * (order spectrum and order map), and the spectrum's peaks with their
 * kinematic labels.
 *
 * Conventions (docs/analysis.md has the formulas): windows are periodic
 * ("DFT-even", scipy's get_window default); with S1 = sum w and S2 =
 * sum w^2, a segment's power is P_k = 2 |X_k|^2 / S1^2 (not doubled at DC
 * and Nyquist), averaged over segments; peak = sqrt(2 P) (a sine of
 * amplitude A at a bin centre reads A), rms = sqrt(P), power = P, psd =
 * 2 |X_k|^2 / (fs S2) (so that sum psd df is the windowed mean square).
 * Frames of the STFT and the maps are centred on their time stamps, with no
 * padding (MATLAB's spectrogram, scipy's stft with boundary=None,
 * padded=False).  Values are linear; dB is the caller's display choice.
 *
 * Contract: never prints; returns GS_OK or GS_ERR with a message.  Results
 * are allocated by the call and freed by the matching _free.  FFTW plans
 * are made once per length and kept (analysis_cleanup frees them). */
#ifndef ANALYSIS_H
#define ANALYSIS_H

#include <stddef.h>

#include "gs.h"

/* in the order of the `window` and `scale` parameters' choices */
typedef enum window_kind { WIN_HANN, WIN_HAMMING, WIN_BLACKMAN, WIN_FLATTOP, WIN_RECT } window_kind;
typedef enum spectrum_scale { SCALE_PEAK, SCALE_RMS, SCALE_POWER, SCALE_PSD } spectrum_scale;

/* Powers read in 10 log10, amplitudes in 20 log10. */
static inline int scale_is_power(spectrum_scale s)
{
    return s == SCALE_POWER || s == SCALE_PSD;
}

typedef struct spectrum_opts {
    window_kind window;
    size_t nfft;            /* segment length; 0: the whole span in one segment */
    double overlap;         /* of segments and frames, 0 <= overlap < 1 */
    spectrum_scale scale;
    int detrend;            /* remove each segment's mean */
} spectrum_opts;

typedef struct spectrum {
    size_t nfft, nbins;     /* nbins = nfft / 2 + 1 */
    size_t segments;        /* averaged */
    double fs;              /* samples per unit of the abscissa (Hz, or per revolution) */
    double df;              /* bin spacing fs / nfft */
    double enbw;            /* equivalent noise bandwidth of the window, in bins */
    spectrum_opts opts;
    double *freq, *value;   /* nbins each */
} spectrum;

/* A matrix of spectra: x the frame axis (time, rpm), y the frequency or
 * order axis, v[i * ny + j] the value of frame i at y[j]. */
typedef struct tf_map {
    size_t nx, ny;
    double *x, *y, *v;
    size_t nfft;
    double df;
    spectrum_opts opts;
} tf_map;

const char *window_name(window_kind w);
/* Fill w[0..n-1] with the periodic window. */
void window_fill(window_kind w, size_t n, double *out);
/* The window's equivalent noise bandwidth in bins, n sum w^2 / (sum w)^2. */
double window_enbw(window_kind w, size_t n);

/* The spectrum of x[0..n-1] sampled at fs.  Fails when nfft > n or n < 2. */
int spectrum_compute(const double *x, size_t n, double fs, const spectrum_opts *o, spectrum *out,
                     gs_err *e);
void spectrum_free(spectrum *s);

/* STFT: frames of nfft with the overlap, x = t0 + frame centre. */
int stft_compute(const double *x, size_t n, double fs, double t0, const spectrum_opts *o,
                 tf_map *out, gs_err *e);
void tf_map_free(tf_map *m);

/* Waterfall: `slices` spectra of nfft samples each, centred at evenly
 * spaced times (rpm == NULL), or at the first instants where rpm[] reaches
 * evenly spaced speeds between its extremes (x is then rpm). */
int waterfall_compute(const double *x, size_t n, double fs, double t0, const double *rpm,
                      const spectrum_opts *o, size_t slices, tf_map *out, gs_err *e);

/* The range of a speed's trend: the extremes of its means over twentieths
 * of the span, so that the torsional vibration in a run's rpm1 (about
 * 1 % at the mesh frequency) does not count as a change of speed. */
void speed_trend_range(const double *rpm, size_t n, double *lo, double *hi);

typedef enum rpmmap_mode { RPMMAP_TIME, RPMMAP_BINS } rpmmap_mode;
/* RPM-frequency map.  RPMMAP_TIME: STFT frames, each at the rpm of its
 * centre (x is that rpm, MATLAB's rpmfreqmap).  RPMMAP_BINS: the powers
 * of all frames whose centre rpm falls in a bin of binwidth rpm averaged,
 * x the bin centres, empty bins left out (ABRAVIBE's rpmmap).  Fails on a
 * signal whose speed trend varies by less than 2 % (there is no map to
 * make). */
int rpmmap_compute(const double *x, const double *rpm, size_t n, double fs, const spectrum_opts *o,
                   rpmmap_mode mode, double binwidth, tf_map *out, gs_err *e);

/* Computed order tracking: x resampled at constant increments of the shaft
 * angle, which is the integral of rpm/60.  The angle rate is chosen so that
 * its Nyquist order, at the lowest speed, lies at or above fs/2: no
 * frequency the signal holds folds over (the resampling is by a 20-tap
 * Kaiser-windowed sinc, flat within ~1e-3 up to 0.3 fs, where the
 * measurement's anti-aliasing filter already ends the band).  When
 * max_order > 0 the angle signal is then low-passed by a zero-phase
 * windowed-sinc FIR, flat (1e-4) up to max_order and about -80 dB where
 * an order would fold below it, and decimated to about 2.56 samples per
 * order.  Fails when the speed is not positive throughout. */
typedef struct order_signal {
    size_t n;
    double spr;             /* samples per revolution */
    double *x, *rpm;        /* the resampled signal and speed */
    double revs;            /* revolutions covered */
} order_signal;
int order_resample(const double *x, const double *rpm, size_t n, double fs, double max_order,
                   order_signal *out, gs_err *e);
void order_signal_free(order_signal *o);

/* Order map: frames of the angle-domain signal, x the rpm at each frame's
 * centre, y in orders. */
int ordermap_compute(const order_signal *s, const spectrum_opts *o, tf_map *out, gs_err *e);

/* ---- peaks ---------------------------------------------------------- */

typedef struct spectral_peak {
    double freq;            /* refined between bins */
    double value;           /* refined, in the spectrum's scale */
    size_t bin;
    char label[96];         /* "" when unlabelled */
} spectral_peak;

/* Local maxima of the spectrum above min_value (0: any), strongest
 * first, at most nmax; frequencies and values refined by the parabola
 * through the log values of the three bins around each maximum (for a
 * power scale on the square root, so the rule is the same).  Returns the
 * count found. */
size_t peaks_find(const spectrum *s, double min_value, spectral_peak *out, size_t nmax);

/* The gear train's kinematic frequencies at a pinion speed. */
typedef struct kinematics {
    double fr[3];           /* fr1 fr2 fr3: the three shafts, Hz */
    double fm[2];           /* fm1 fm2: the meshes */
} kinematics;
void kinematics_at(double rpm1, int z1, int z2, int z3, int z4, kinematics *k);

/* Labels: peaks_label_machine (labels.h), from the machine's gears, bearing
 * and shafts. */

/* The threads the analyses share their work among: OMP_NUM_THREADS when it
 * is set to a positive number, else one per CPU the process may run on (at
 * most 64); read once.  The results do not depend on it. */
int analysis_threads(void);

/* Free the kept FFTW plans and stop the worker threads. */
void analysis_cleanup(void);

#endif
