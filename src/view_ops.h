/* view_ops.h - the session layer's analysis views: the signal and span an
 * analysis reads (views.c), and the operations that compute a view and
 * keep it in the session (view_ops.c).
 *
 * Like every session operation these never print: each returns GS_OK or
 * GS_ERR with a one-line message that names the command ("spectrum: ..."),
 * stores the view and its view_meta in s->views only on success (a failed
 * command leaves the last view in place), and fills a result with the
 * numbers its summary line states that the view itself does not hold.
 *
 * A request holds options already read (optval.h); where `given` is 0 the
 * default comes from the session's parameters or from the signal.  Values
 * whose check needs the signal (ref= names its unit) are text. */
#ifndef VIEW_OPS_H
#define VIEW_OPS_H

#include "optval.h"
#include "session.h"

/* ---- signals and spans (views.c) ----------------------------------------- */

/* One signal an analysis reads: a run's or an imported or derived one. */
typedef struct signal_view {
    const double *x, *rpm;      /* rpm: the set's speed signal (a run's rpm1), or NULL */
    size_t n;
    double fs;                  /* 1 when per_sample */
    int per_sample;
    double t0;
    sig_domain domain;          /* DOM_ANGLE: fs per revolution, t0 in rev */
    double rpm_const;           /* the set's constant speed, rpm, or 0 */
    double spr_const;           /* its samples per revolution (a record without a rate), or 0 */
    int from_run;
    const gs_sigset *set;       /* the set it belongs to */
    unsigned serial;            /* of its samples (a view names it: view_current) */
    char name[32], unit[24];
    char ref[2 * SIGSET_NAME_MAX];  /* "SET.NAME" */
} signal_view;

/* The signal a reference names: "SET.NAME", or "NAME" in the current set
 * (else in the only set that has it). */
int view_find_signal(const gs_session *s, const char *cmd, const char *name, signal_view *out, gs_err *e);

/* The speed signal of a map: name (NULL: the run's rpm1), as long as sv. */
int view_find_speed(const gs_session *s, const char *cmd, const signal_view *sv, const char *name,
                    const double **rpm, gs_err *e);

/* The samples [i0, i1) an analysis reads, and the times of the first and
 * last of them. */
typedef struct view_span {
    size_t i0, i1;
    double from, to;
} view_span;

/* from..to (each given or not; s), by default the whole signal. */
int view_pick_span(const signal_view *sv, const char *cmd, const opt_num *from, const opt_num *to,
                   view_span *out, gs_err *e);

/* What every view's meta says of its signal and span (linear, ref 1, no
 * speed yet): the set, serial and origin that view_current and the titles read. */
void view_meta_fill(view_meta *m, const signal_view *sv, const view_span *sp, const char *command);

/* The speed over the span into m (rpm_lo, rpm_hi, rpm_mean). */
void view_speed_over(const signal_view *sv, const view_span *sp, view_meta *m);

/* ---- the analysis operations (view_ops.c) -------------------------------- */

/* Defaults that are not parameters; the option tables show them as text. */
#define PEAKS_N_DEFAULT 10
#define PEAKS_MIN_DB_MAX 1000.0     /* min_db= from -1000 to 1000 dB: its level 10^(d/20) is finite */
#define STFT_NFFT_DEFAULT 1024
#define WATERFALL_NFFT_DEFAULT 4096
#define WATERFALL_SLICES_DEFAULT 20
#define RPMMAP_NFFT_DEFAULT 1024
#define MAP_OVERLAP_DEFAULT 0.75
#define ORDERMAP_RES_DEFAULT 0.5
#define ORDERSPECTRUM_RES_DEFAULT 0.1
#define GS_STR(x) GS_STR_(x)
#define GS_STR_(x) #x

/* What every analysis reads besides its own options. */
typedef struct analysis_request {
    opt_text signal;            /* default: the signal parameter */
    opt_num window, scale, detrend, db;     /* as the parameters of those names read */
    opt_int nfft;               /* default: the nfft parameter, or the command's */
    opt_num overlap;            /* default: the overlap parameter, or the command's */
    opt_text ref;               /* a positive number in the signal's unit (default 1) */
    opt_num from, to;           /* s */
    const char *command;        /* the command line, kept in the view's meta */
} analysis_request;

/* What every analysis used besides what its view holds. */
typedef struct analysis_result {
    size_t samples;             /* in the span */
    double fs;                  /* the signal's (1 when per_sample) */
    spectrum_opts so;           /* the options, defaults resolved */
} analysis_result;

typedef struct spectrum_request { analysis_request a; } spectrum_request;
typedef struct spectrum_result {
    analysis_result a;
    size_t strongest;           /* the bin of the largest value above DC */
} spectrum_result;
int view_spectrum_compute(gs_session *s, const spectrum_request *rq, spectrum_result *r, gs_err *e);
/* The same spectrum, returned and not kept (overlays of several signals). */
int view_spectrum_make(const gs_session *s, const spectrum_request *rq, spectrum *out, view_meta *m,
                       spectrum_result *r, gs_err *e);

typedef struct peaks_request {
    opt_int n;                  /* how many, strongest first */
    opt_text min_db;            /* a level in dB re the spectrum's ref */
    opt_text f0, f1;            /* the band searched, in the view's abscissa (Hz, orders or s) */
    const char *command;
} peaks_request;

/* The spectrum-like view of kind k (spectrum, order spectrum, envelope
 * spectrum, cepstrum): its meta and values (NULL when k has none), what
 * its abscissa is called ("freq", "order", "quefrency") and its unit. */
typedef struct spectral_view {
    spectral_kind kind;
    const char *name;           /* the command that makes it */
    const view_meta *m;
    const spectrum *sp;
    const char *axis;           /* "freq", "order", "quefrency" */
    const char *axis_unit;      /* "Hz" (or "cycles/sample"), "order", "s" (or "samples") */
} spectral_view;
int view_spectral(const analysis_views *v, spectral_kind k, spectral_view *out);
typedef struct peaks_result {
    char note[256];             /* why the peaks are unlabelled, when they are */
} peaks_result;
int view_peaks_compute(gs_session *s, const peaks_request *rq, peaks_result *r, gs_err *e);

typedef struct stft_request { analysis_request a; } stft_request;
typedef struct stft_result { analysis_result a; } stft_result;
int view_stft_compute(gs_session *s, const stft_request *rq, stft_result *r, gs_err *e);

enum { WATERFALL_TIME, WATERFALL_RPM };
typedef struct waterfall_request {
    analysis_request a;
    opt_int slices;
    opt_int axis;               /* WATERFALL_TIME or WATERFALL_RPM */
} waterfall_request;
typedef struct waterfall_result { analysis_result a; } waterfall_result;
int view_waterfall_compute(gs_session *s, const waterfall_request *rq, waterfall_result *r, gs_err *e);

typedef struct rpmmap_request {
    analysis_request a;
    opt_text rpm;               /* the speed signal (default rpm1) */
    opt_num res;                /* Hz: sets nfft */
    opt_int mode;               /* an rpmmap_mode */
    opt_num binwidth;           /* rad/s (default a fiftieth of the speed range) */
} rpmmap_request;
typedef struct rpmmap_result {
    analysis_result a;
    double binwidth;            /* rpm */
} rpmmap_result;
int view_rpmmap_compute(gs_session *s, const rpmmap_request *rq, rpmmap_result *r, gs_err *e);

typedef struct order_request {
    analysis_request a;
    opt_text rpm;               /* the speed signal (default rpm1) */
    opt_num res;                /* orders: frames of 1/res revolutions */
    opt_num orders;             /* the highest order kept (default: all every speed shows) */
} order_request;
typedef struct order_result {
    analysis_result a;
    double revs;                /* revolutions in the span */
    double spr;                 /* samples per revolution after resampling */
    double orders;              /* the highest order kept */
    size_t strongest;           /* orderspectrum: the bin of the largest value above DC */
} order_result;
int view_ordermap_compute(gs_session *s, const order_request *rq, order_result *r, gs_err *e);
int view_orderspectrum_compute(gs_session *s, const order_request *rq, order_result *r, gs_err *e);
int view_orderspectrum_make(const gs_session *s, const order_request *rq, spectrum *out, view_meta *m,
                            order_result *r, gs_err *e);

/* ---- measured-record diagnosis: filters, envelope, kurtogram,
 * integration, cepstrum (view_dsp.c, on dsp.h) ------------------------------ */

#define FILTER_ORDER_DEFAULT 4

/* "LO:HI" (each "2000", "2kHz" or "2000Hz") into Hz; plain numbers in
 * cycles/sample when per_sample.  A signal without a sampling rate is
 * filtered, enveloped, kurtogrammed in cycles/sample (fs 1); integrate
 * alone needs one. */
int view_band_parse(const char *cmd, const char *text, int per_sample, double band[2], gs_err *e);

/* A zero-phase Butterworth of the signal as a new signal of its set:
 * band=LO:HI (band-pass), low=F alone (high-pass above F), high=F alone
 * (low-pass below F); named as= or NAME_bp, _hp, _lp. */
typedef struct filter_request {
    opt_text signal, band, as;
    opt_num low, high;          /* Hz */
    opt_int order;              /* the design order (default FILTER_ORDER_DEFAULT) */
    const char *command;
} filter_request;
typedef struct filter_result {
    int kind;                   /* a filter_kind */
    double f1, f2;              /* the band's edges, Hz (0: none) */
    int order;                  /* design; the zero-phase filter's is twice it */
    size_t padlen, n;
    double fs;
    int per_sample;             /* no sampling rate: the band in cycles/sample */
    char name[SIGSET_NAME_MAX], set[SIGSET_NAME_MAX], from[SIGSET_NAME_MAX];
} filter_result;
int view_filter_compute(gs_session *s, const filter_request *rq, filter_result *r, gs_err *e);

/* The envelope spectrum (views.env, spectral_last = SPECTRAL_ENVELOPE):
 * band=LO:HI, or auto (the default: the kurtogram's band, whose view is
 * kept too); as= also keeps the envelope as a signal. */
typedef struct envelope_request {
    analysis_request a;
    opt_text band, as;
    opt_int order, level;
} envelope_request;
typedef struct envelope_result {
    double band[2];             /* Hz */
    int filtered;               /* 0: the band is all of 0 .. fs/2 (no filter) */
    int order;
    int auto_band, nlevel;      /* from a kurtogram of nlevel levels: */
    double kurt_level, kurtosis;
    size_t samples, strongest;  /* the bin of the largest value above DC */
    double fs;
    int per_sample;
    spectrum_opts so;
    char as[SIGSET_NAME_MAX];
} envelope_result;
int view_envelope_compute(gs_session *s, const envelope_request *rq, envelope_result *r, gs_err *e);
/* The same envelope spectrum into *out and *m, nothing kept and no signal
 * made (as= ignored): an overlay of plot envelope signals=A,B. */
int view_envelope_make(const gs_session *s, const envelope_request *rq, spectrum *out, view_meta *m,
                       envelope_result *r, gs_err *e);

typedef struct kurtogram_request {
    opt_text signal;
    opt_int level;              /* default kurtogram_default_level */
    opt_num from, to;
    const char *command;
} kurtogram_request;
typedef struct kurtogram_result {
    size_t samples;
    double fs;
    int per_sample;
    int nlevel;
    double best_level, fc, bw, kurtosis;
} kurtogram_result;
int view_kurtogram_compute(gs_session *s, const kurtogram_request *rq, kurtogram_result *r, gs_err *e);

/* An acceleration (g, m/s^2) integrated in the frequency domain in band=
 * (default 10:1000 Hz) to mm/s or um, as a new signal (as=, or NAME_vel,
 * NAME_disp); with the ISO 10816 velocity rms of the acceleration. */
enum { INTEGRATE_TO_VELOCITY, INTEGRATE_TO_DISPLACEMENT };
typedef struct integrate_request {
    opt_text signal, band, as;
    opt_int to;
    const char *command;
} integrate_request;
typedef struct integrate_result {
    int times;
    double band[2], rms, iso_rms, fs, to_mps2;
    int iso_ok;
    char iso_note[160];
    size_t n;
    char name[SIGSET_NAME_MAX], set[SIGSET_NAME_MAX], from[SIGSET_NAME_MAX], unit[24], from_unit[24];
} integrate_result;
int view_integrate_compute(gs_session *s, const integrate_request *rq, integrate_result *r, gs_err *e);

/* m/s^2 per unit of an acceleration ("g", "m/s^2", "mm/s^2"), 0 for any
 * other unit (integrate's, and the iso_velocity indicator's test). */
double view_accel_factor(const char *unit);

/* The real cepstrum (views.cep, spectral_last = SPECTRAL_CEPSTRUM). */
typedef struct cepstrum_request {
    opt_text signal;
    opt_num from, to;
    const char *command;
} cepstrum_request;
typedef struct cepstrum_result {
    size_t samples, strongest;  /* the largest past 1 ms (2 samples without fs) */
    double fs;
    int per_sample;
} cepstrum_result;
int view_cepstrum_compute(gs_session *s, const cepstrum_request *rq, cepstrum_result *r, gs_err *e);

/* ---- machines, tacho, TSA, indicators (view_diag.c) ---------------------- */

/* The bearing of the session's parameters (group bearing): the factors
 * bpfi.. as set, or, where they are all 0 and nballs is given, from the
 * geometry (bearing.h); none when both are 0.  Tooth counts (teeth, NULL
 * or "": none) give the gears: "z1,z2,z3,z4". */
int machine_from_params(const gs_params *p, const char *teeth, machine *out, gs_err *e);

/* import's machine options: each given one replaces its parameter (group
 * bearing) for this import only; teeth=z1,z2,z3,z4 gives the gears. */
typedef struct machine_request {
    opt_num bpfi, bpfo, bsf, ftf, nballs, dball, dpitch, ball_contact;
    opt_text teeth;
} machine_request;
int machine_for_import(const gs_params *p, const machine_request *rq, machine *out, gs_err *e);

typedef struct tacho_request {
    opt_text signal;            /* the pulse train (required) */
    opt_int ppr;                /* pulses per revolution (1) */
    opt_text level, hyst;       /* numbers in the signal's unit (default: tacho.h's) */
    opt_text as;                /* the speed signal's name (default rpm) */
    const char *command;
} tacho_request;
typedef struct tacho_op_result {
    size_t pulses;
    double rpm_min, rpm_max, level, hyst;
    char set[SIGSET_NAME_MAX], name[SIGSET_NAME_MAX];
} tacho_op_result;
/* The rpm signal into the pulse train's set, which takes it as its speed. */
int view_tacho_compute(gs_session *s, const tacho_request *rq, tacho_op_result *r, gs_err *e);

/* What a TSA is taken on, shared by tsa and indicators. */
typedef struct tsa_opts {
    opt_int revs;               /* revolutions averaged (0/none: all) */
    opt_int shaft;              /* 1..3: the shaft of a gear train (1) */
    opt_int teeth;              /* the mesh order (default: the machine's gear on the shaft) */
    opt_num spr;                /* samples per revolution of that shaft (a record without fs) */
    opt_num rpm;                /* its constant speed, rad/s */
} tsa_opts;

typedef struct tsa_request {
    opt_text signal;
    tsa_opts t;
    const char *command;
} tsa_request;
typedef struct tsa_op_result {
    size_t npr, revs, revs_avail;
    double spr_max;
    int mesh_order;             /* 0: none known, only the TSA was made */
    char speed[160];            /* where the speed came from */
    char set[SIGSET_NAME_MAX];
    char names[4][SIGSET_NAME_MAX];     /* _tsa _reg _res _dif ("" when not made) */
} tsa_op_result;
int view_tsa_compute(gs_session *s, const tsa_request *rq, tsa_op_result *r, gs_err *e);

#define INDICATOR_SIGNALS_MAX 16
#define INDICATOR_ROWS 14
extern const char *const indicator_names[INDICATOR_ROWS];   /* rms peak crest ... ser iso_velocity */

typedef struct indicators_request {
    opt_text signal;            /* LIST, comma separated */
    tsa_opts t;
    opt_text file;              /* also write the table as CSV */
    const char *command;
} indicators_request;
typedef struct indicators_table {
    int ncols;
    char name[INDICATOR_SIGNALS_MAX][2 * SIGSET_NAME_MAX];
    double v[INDICATOR_SIGNALS_MAX][INDICATOR_ROWS];    /* NAN: not computed (see note) */
    char note[INDICATOR_SIGNALS_MAX][256];
} indicators_table;
int view_indicators_compute(const gs_session *s, const indicators_request *rq, indicators_table *out,
                            gs_err *e);

#endif
