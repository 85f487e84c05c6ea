/* views.h - what the analysis commands computed last, kept in the session
 * for peaks, export and plot; and the signals imported from files.
 *
 * Each view carries what made it (signal, unit, span, display choices,
 * the command line) and the serial of the signals it was computed from:
 * status reports a view of older signals as such, and export and plot
 * refuse it (their provenance and titles name the present run), so it is
 * never passed off as the current one.  Plain data: the session layer's
 * view operations fill it (view_ops.h), views_free (views.c) frees it. */
#ifndef VIEWS_H
#define VIEWS_H

#include "analysis.h"
#include "sigset.h"

typedef struct view_meta {
    int valid;
    char signal[32];
    char set[32];           /* the set it belongs to */
    char unit[24];          /* the signal's unit ("" when it has none) */
    int per_sample;         /* no sampling rate known: frequencies in cycles/sample */
    double fs;              /* the signal's sampling rate (1 when per_sample) */
    int from_run;           /* a run's signal (else imported) */
    double from, to;        /* the span analysed, s (samples when per_sample) */
    int db;                 /* display in dB ... */
    double ref;             /* ... re this value (in the signal's unit) */
    double rpm_lo, rpm_hi, rpm_mean;   /* the speed over the span; 0 when unknown */
    unsigned serial;        /* of the signal it came from (sig_column.serial, or its run set's) */
    char command[512];
    char origin[PATH_MAX];  /* an imported signal's file, whole (as its set's origin) */
} view_meta;

typedef struct analysis_views {
    view_meta spec_m;
    spectrum spec;
    unsigned spectral_made[5];  /* per spectral_kind: how many were computed */
    int peaks_kind;         /* the spectral_kind the peaks were found in ... */
    unsigned peaks_of;      /* ... and which of them (its spectral_made) */
    view_meta peaks_m;
    spectral_peak *peaks;
    size_t npeaks;
    int labelled;
    machine mach;           /* what the labels came from */
    kinematics kin;         /* its gear train's frequencies, when it has one */
    double shaft_hz;        /* the reference shaft's speed the labels used */
    double tol;             /* the labels' tolerance, in the view's abscissa */
    view_meta stft_m;
    tf_map stft;
    view_meta wf_m;
    tf_map wf;
    int wf_rpm;             /* slices against rpm, not time */
    view_meta rpmmap_m;
    tf_map rpmmap;
    int rpmmap_bins;
    view_meta ordermap_m;
    tf_map ordermap;
    view_meta orderspec_m;
    spectrum orderspec;
    /* the views of measured-record diagnosis (issue 12) */
    view_meta env_m;
    spectrum env;           /* envelope spectrum: freq in Hz */
    double env_band[2];     /* the band-pass it was made in, Hz */
    view_meta cep_m;
    spectrum cep;           /* real cepstrum: freq holds the quefrency, s */
    view_meta kurt_m;
    tf_map kurt;            /* kurtogram: x the level, y the band centre (Hz), v the spectral kurtosis */
    double kurt_best[3];    /* the band it proposes: centre, width (Hz), kurtosis */
    int spectral_last;      /* a spectral_kind: the spectrum-like view peaks reads */
} analysis_views;

/* The spectrum-like views, which peaks reads: the one computed last. */
typedef enum spectral_kind { SPECTRAL_NONE, SPECTRAL_SPECTRUM, SPECTRAL_ORDERSPECTRUM, SPECTRAL_ENVELOPE,
                             SPECTRAL_CEPSTRUM } spectral_kind;

/* A spectrum-like view was just stored: peaks reads it next. */
static inline void views_spectral_made(analysis_views *v, spectral_kind k)
{
    v->spectral_made[k]++;
    v->spectral_last = k;
}

/* Were the peaks found in the view of kind k as it is now? */
static inline int views_peaks_of(const analysis_views *v, spectral_kind k)
{
    return v->peaks_m.valid && v->peaks_kind == (int)k && v->peaks_of == v->spectral_made[k];
}

void views_free(analysis_views *v);


#endif
