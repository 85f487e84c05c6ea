/* session_fit.h - `fit` in the session layer (issue 15): the eccentricity
 * of the model that best explains a record, simulated or measured.
 *
 * The record's operating point (its set's speed, or rpm=; Tin from tin=,
 * a run set's own, or the session's) fixes the model's; the model runs
 * with the session's other parameters at each eccentricity the search
 * (fitcore.h) asks for, in-process, each run for settle 0.2 s (the
 * session's settle when longer) plus FIT_MODEL_SEGS segments of 5 / fr1
 * (0.968 s at 1240 rpm), and its spectrum is kept in a cache keyed by the
 * run's whole parameter set and segment length: a re-fit, or another
 * record at the same operating point, costs no run twice.
 *
 * Never prints; returns GS_OK or GS_ERR with a one-line message starting
 * "fit: ".  A failed fit leaves the last one in place. */
#ifndef SESSION_FIT_H
#define SESSION_FIT_H

#include "fitcore.h"
#include "session_ops.h"

#define FIT_MODEL_SEGS 4
#define FIT_SETTLE 0.2          /* s: the least settle of a model run */
#define FIT_CACHE_MAX 256
#define FIT_SNR_MIN 10          /* dB: a carrier must stand this far above the record's floor */

typedef struct fit_request {
    const char *signal;         /* SET.NAME or NAME; NULL: the signal parameter */
    const char *model;          /* the model's signal compared; NULL: the record's name if a run has it, else ay1 */
    int range_given;
    double lo, hi;              /* m; default 0 .. 500 um */
    double rpm;                 /* rpm; 0: the set's speed */
    int tin_given;
    double tin;                 /* N m */
    int nharm;                  /* the strongest mesh harmonics used; 0: 3 */
    int kmax;                   /* sideband orders; 0: 2 */
    int grid;                   /* grid points; 0: 9 */
    const char *command;
} fit_request;

/* The last fit: what cmd_fit prints and plot fit draws. */
typedef struct fit_view {
    int valid;
    char signal[2 * SIGSET_NAME_MAX + 2];   /* "SET.NAME" */
    char model_signal[SIGSET_NAME_MAX];
    char command[512];
    fit_lines lines;
    fit_record rec;             /* the record's features and spectrum (owned) */
    fit_search search;          /* the profile, the estimate, the interval */
    double fmod[FIT_FEAT_MAX];  /* the best model's features */
    spectrum model_spec;        /* the best model's power spectrum (owned), at the record's carrier level */
    double model_gain;          /* the model's power scaled by this to the record's (the strongest carrier) */
    double rpm, tin;
    char rpm_source[192], tin_source[64];
    double model_duration, settle, seg_seconds;
    double threshold;           /* J above it: not explained */
    int explained;
    int minima;                 /* the grid's local minima below the threshold: 1 is identifiable */
    char why[320];              /* when not explained: why */
    double contact_loss[2];     /* the best model's */
    char solver[16];            /* the stepper of the best model's run */
    int runs, hits;             /* model runs made, spectra from the cache, in this fit */
    double wall;                /* s */
} fit_view;

int session_fit(gs_session *s, const fit_request *rq, const gs_hooks *h, const fit_view **out, gs_err *e);

/* The last fit, or NULL. */
const fit_view *session_fit_last(const gs_session *s);

/* Model runs the session's fit cache holds. */
int session_fit_cached(const gs_session *s);

#endif
