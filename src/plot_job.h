/* plot_job.h - one picture being drawn: what cmd_plot.c (the command, the
 * job's opening and finish, time, stiffness, campbell) and cmd_plot_views.c
 * (the analysis views' pictures) share.  Private to those two files. */
#ifndef PLOT_JOB_H
#define PLOT_JOB_H

#include "gnuplot.h"
#include "viewtable.h"

#define PI 3.14159265358979323846

/* plot's options: the same for every kind; signals= orders= ecc= rpm=
 * each belong to one (view_kind.plot_option). */
typedef struct plot_request {
    opt_text file, from, to;
    opt_num db;
    opt_text size, signals, orders, ecc, rpm;
} plot_request;


typedef struct plot_job {
    gs_ctx *ctx;
    const char *kind;
    const plot_request *rq;
    const view_meta *m;         /* the view plotted, or NULL */
    quantity_kind range;        /* what from= and to= are in (Q_NONE: not taken) */
    int opened;                 /* plot_open started gnuplot: plot_end finishes */
    char path[1024];            /* the target */
    char tmp[1100];             /* rendered here, then renamed */
    int width, height;
    int db, db_given;
    double from, to;            /* the x range asked for, or NAN */
    gp_proc *gp;
    gs_err e;
    int own;                    /* e holds a whole message, not the driver's */
    double started;             /* wall clock, s */
} plot_job;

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
/* "paper: ecc 100 um, 1240 rpm, Tin 50 N m" for a run's view (its run's
 * parameters), "paper: imported FILE" for an imported one. */
void plot_title_head(const gs_session *s, const view_meta *m, char *buf, size_t n);

#endif
