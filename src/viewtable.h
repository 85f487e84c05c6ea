/* viewtable.h - the one table of what can be exported and plotted: the
 * analysis views and the model's data (signals, stiffness, Campbell).
 *
 * export, plot, status and the completion iterate over it, so adding a
 * view kind is one descriptor here (and its compute, export and plot
 * functions where they belong).  It names functions of several layers (the
 * session's views, the commands' exports, the gnuplot pictures), so it is
 * part of the command layer; the session layer never reads it. */
#ifndef VIEWTABLE_H
#define VIEWTABLE_H

#include "cmd.h"

#include <stdio.h>
#include <string.h>

typedef struct plot_job plot_job;   /* cmd_plot.c: one picture being drawn */

typedef struct view_kind {
    const char *name;                   /* the export family and plot kind */
    /* the view's meta in the session; NULL: the model's data, not a view */
    const view_meta *(*meta)(const analysis_views *v);
    const command_def *computed_by;     /* views: the command that computes it */
    int (*export)(gs_ctx *ctx, int argc, lex_word *argv);   /* NULL: not exported */
    const opt_def *export_opts;         /* the options after `export NAME` */
    int (*plot)(plot_job *j);           /* NULL: not plotted */
    quantity_kind plot_range;           /* what plot's from= to= are in (Q_NONE: not taken) */
    const char *plot_option;            /* plot options only some kinds take, space separated, or NULL */
    const char *summary;                /* what it is, for help plot KIND and help export KIND */
} view_kind;

/* Does the kind list option `name` among its own plot options? */
static inline int view_kind_lists(const view_kind *k, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = k->plot_option; p && *p;) {
        const char *end = strchr(p, ' ');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if (len == n && !strncmp(p, name, n))
            return 1;
        p = end ? end + 1 : p + len;
    }
    return 0;
}

/* Does plot option `name` apply to kind k?  One that some kind lists
 * applies only to the kinds that list it; any other to every kind. */
static inline int view_kind_takes(const view_kind *k, const char *name);

/* Plot lists its kinds in the table's order; export lists the model's data
 * first.  Ends with a NULL name. */
extern const view_kind view_kinds[];

static inline const view_kind *view_kind_find(const char *name)
{
    for (const view_kind *k = view_kinds; k->name; k++)
        if (!strcmp(k->name, name))
            return k;
    return NULL;
}

/* The i-th kind export writes (the model's data, then the views), or the
 * i-th kind plot draws, or the i-th analysis view; NULL past the last. */
static inline const view_kind *export_kind_at(int i)
{
    for (int pass = 0; pass < 2; pass++)
        for (const view_kind *k = view_kinds; k->name; k++)
            if (k->export && (k->meta != NULL) == pass && i-- == 0)
                return k;
    return NULL;
}

static inline const view_kind *plot_kind_at(int i)
{
    for (const view_kind *k = view_kinds; k->name; k++)
        if (k->plot && i-- == 0)
            return k;
    return NULL;
}

static inline const view_kind *view_at(int i)
{
    for (const view_kind *k = view_kinds; k->name; k++)
        if (k->meta && i-- == 0)
            return k;
    return NULL;
}

static inline int view_kind_takes(const view_kind *k, const char *name)
{
    int owned = 0;
    for (const view_kind *o = view_kinds; o->name; o++)
        owned |= view_kind_lists(o, name);
    return !owned || view_kind_lists(k, name);
}

/* "a, b, c" or "a, b or c": the names of the kinds `at` lists. */
static inline void view_kinds_list(const view_kind *(*at)(int), const char *last_sep, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; at(i) && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i == 0 ? "" : at(i + 1) ? ", " : last_sep,
                                 at(i)->name);
}

/* export's file=PATH request and the view exports' options (cmd_analysis.c). */
typedef struct export_file_request { opt_text file; } export_file_request;
extern const opt_def export_file_options[];

/* Each kind's picture (cmd_plot.c). */
int plot_kind_time(plot_job *j);
int plot_kind_spectrum(plot_job *j);
int plot_kind_stft(plot_job *j);
int plot_kind_waterfall(plot_job *j);
int plot_kind_rpmmap(plot_job *j);
int plot_kind_ordermap(plot_job *j);
int plot_kind_orderspectrum(plot_job *j);
int plot_kind_stiffness(plot_job *j);
int plot_kind_campbell(plot_job *j);
/* measured-record diagnosis (cmd_plot_dsp.c) */
int plot_kind_envelope(plot_job *j);
int plot_kind_kurtogram(plot_job *j);
int plot_kind_cepstrum(plot_job *j);
/* model-based diagnosis (cmd_plot_fit.c) */
int plot_kind_fit(plot_job *j);
/* a sweep's feature against a parameter (cmd_plot_sweep.c) */
int plot_kind_sweep(plot_job *j);

#endif
