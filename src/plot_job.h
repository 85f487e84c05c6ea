/* plot_job.h - one picture being drawn: what cmd_plot.c (the command, the
 * job's opening and finish, time, stiffness, campbell) and cmd_plot_views.c
 * (the analysis views' pictures) share.  Private to those two files. */
#ifndef PLOT_JOB_H
#define PLOT_JOB_H

#include "gnuplot.h"
#include "viewtable.h"
#include "session.h"


/* plot's options: the same for every kind; signals= orders= ecc= rpm=
 * each belong to one (view_kind.plot_option). */
typedef struct plot_request {
    opt_text file, t0, t1, f0, f1, rpm0, rpm1;
    opt_num db;
    opt_text size, signals, orders, ecc, rpm;
    opt_text study, x, y;       /* plot sweep (cmd_plot_sweep.c) */
} plot_request;


/* A text placed on the picture, kept so that GEARSCOPE_PLOT_LAYOUT can
 * report it beside gnuplot's own geometry (docs/rendering.md, "Layout"). */
#define PLOT_MAX_LABELS 96
/* the name of an overlay picture: its sets, "a+b+...", each a set name */
#define PLOT_NAME_BASE_MAX (8 * SIGSET_NAME_MAX)
typedef struct plot_label {
    char text[128];
    double x, y;                /* its anchor: data (first) or screen 0..1 */
    int screen;
    char align;                 /* 'l', 'c', 'r'; vertically centred */
    double font;                /* points */
    double rot;                 /* degrees */
    const char *role;           /* "peak", "legend", "crossing", ... */
} plot_label;

typedef struct plot_job {
    gs_ctx *ctx;
    const char *kind;
    const plot_request *rq;
    const view_meta *m;         /* the view plotted, or NULL */
    const gs_sigset *set;       /* the one set the picture shows (names the file), or NULL */
    char name_base[PLOT_NAME_BASE_MAX]; /* else what names the file (overlays: "a+b"), or "" */
    quantity_kind range;        /* what from= and to= are in (Q_NONE: not taken) */
    int opened;                 /* plot_open started gnuplot: plot_end finishes */
    char path[PATH_MAX];        /* the target */
    file_target target;         /* where it leads (session.h, file targets) */
    char tmp[PATH_MAX + 32];    /* rendered here, then renamed (or copied into a stream) */
    int width, height;
    int db, db_given;
    double from, to;            /* the x range asked for, or NAN */
    gp_proc *gp;
    gs_err e;
    int own;                    /* e holds a whole message, not the driver's */
    double started;             /* wall clock, s */
    /* the plot area when the kind fixed it (plot_frame): pixels from the
     * picture's bottom left, and the data ranges set on it */
    int framed, hknown;         /* plot_frame ran; plot_hmargins ran */
    double px0, px1, py0, py1, x0, x1, y0, y1;
    double font;                /* the terminal's font, points */
    plot_label labels[PLOT_MAX_LABELS];
    int nlabels;
    int title_lines;            /* what plot_title wrapped the title into */
} plot_job;

/* gnuplot's character cell per point of font (pngcairo: GPVAL_TERM_HCHAR
 * and VCHAR are 11 and 20.2 px at 13 pt, 8 and 15.5 px at 10 pt): a
 * label's box is its length in these cells, as gnuplot reckons it. */
#define PLOT_CHAR_W 0.85
#define PLOT_CHAR_H 1.56

/* Fix the plot area at these screen fractions and its x and y ranges, so
 * that labels can be placed in pixels before gnuplot draws. */
int plot_frame(plot_job *j, double l, double r, double b, double t, double x0, double x1, double y0,
               double y1);
/* Fix only the left and right edges (before the title, which is centred
 * over the plot area); plot_frame then takes the same l and r. */
void plot_hmargins(plot_job *j, double l, double r);
/* The bins [*k0, *k1) of an ascending axis inside the range asked for
 * (t0/t1, f0/f1 or rpm0/rpm1); fails when fewer than 2 remain. */
int plot_axis_range(plot_job *j, const double *axis, size_t n, const char *unit, size_t *k0, size_t *k1);

/* A spectrum-like view as a line over its abscissa (xname [xunit]), the
 * peaks marked when they were found in this very view (peaks_kind: its
 * spectral_kind, 0: never); `what` names it in the title. */
int plot_spectrum_like(plot_job *j, const view_meta *m, const spectrum *sp, const char *what,
                       const char *xname, const char *xunit, int peaks_kind);

/* Several spectra of one kind in one picture, with a key (overlays). */
#define PLOT_OVERLAYS_MAX 8
_Static_assert(PLOT_NAME_BASE_MAX >= PLOT_OVERLAYS_MAX * SIGSET_NAME_MAX, "an overlay picture names all its sets");
int plot_spectra(plot_job *j, int n, const view_meta *const *m, const spectrum *const *sp, const char *what,
                 const char *xname, const char *xunit, int peaks_kind);
/* A spectrum-like view kind, or its overlays of plot's signals=A,B. */
int plot_spectral_kind(plot_job *j, spectral_kind k, const char *what, const char *xname, const char *xunit);

/* Data to picture pixels in a framed job. */
double plot_px(const plot_job *j, double x);
double plot_py(const plot_job *j, double y);
double plot_ydata(const plot_job *j, double py);
/* Would a text of n characters at font pt, its anchor at pixel (px, py)
 * aligned al, stay inside the plot area and clear of every label placed
 * so far?  (pad: pixels kept free around it) */
int plot_label_free(const plot_job *j, double px, double py, char al, size_t n, double pt, double pad);
/* Set and record a label (the text is quoted here).  extra: more of the
 * `set label` command (colour, point). */
int plot_label_add(plot_job *j, const char *role, const char *text, double x, double y, int screen, char al,
                   double pt, const char *extra);
/* Record a label drawn some other way (rot: degrees). */
void plot_label_record(plot_job *j, const char *role, const char *text, double x, double y, int screen, char al,
                       double pt, double rot);
/* The title, wrapped at ", " or " | " into lines that fit the picture's
 * width in gnuplot's character cells. */
int plot_title(plot_job *j, const char *text);
/* "0.2 .. 1 s": a span of samples at rate fs, each end rounded to 4
 * significant digits only when that moves it by less than one sample. */
void plot_span(char *buf, size_t n, double a, double b, double fs, const char *unit);

/* Open the job: the target path, the output directory made if needed, the
 * file checked, gnuplot started with the terminal set.  Each kind opens its
 * job once its own checks have passed, so that a refused plot makes no
 * directory and starts no gnuplot.  Fails through cmd_fail. */
int plot_open(plot_job *j);

/* Fail a plot step with a whole message ("plot time: ..."). */
int plot_fail(plot_job *j, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Send gnuplot text; on failure the job's error holds why. */
int plot_gp(plot_job *j, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A string for gnuplot, quoted (text from the user or a file, or our own). */
int plot_quote(plot_job *j, char *buf, size_t n, const char *s);
/* set title/xlabel/... to text, noenhanced */
int plot_set_text(plot_job *j, const char *what, const char *text);
int plot_send_doubles(plot_job *j, const double *v, size_t n);
/* The sampling rate of the signal a view came from (1 per sample). */
double plot_view_fs(const gs_session *s, const view_meta *m);
/* "paper: ecc 100 um, 1240 rpm, Tin 50 N m" for a run's view (its run's
 * parameters), "paper: imported FILE" for an imported one. */
void plot_title_head(const gs_session *s, const view_meta *m, char *buf, size_t n);

#endif
