/* cmd.h - the command table and the context commands run in.
 *
 * Each command family lives in its own file (cmd_params.c, cmd_session.c,
 * cmd_misc.c, ...) with its usage and help text next to its handler, and
 * registers one command_def; command_table (cmdtable.c) lists them all.
 * help, completion and the man page read the same table.
 *
 * A handler reads its words, writes results to ctx->out, and on failure
 * returns cmd_fail(ctx, ...) with a one-line message; the executor adds the
 * location (script FILE:LINE, or "error:" at the prompt).  A failing
 * command must leave the session as it found it. */
#ifndef CMD_H
#define CMD_H

#include <stdio.h>

#include "lexer.h"
#include "dynamics.h"
#include "opts.h"
#include "session_ops.h"

typedef enum completion_kind {
    COMPLETE_NONE,
    COMPLETE_COMMAND,   /* help: commands and parameters */
    COMPLETE_SET,       /* parameter names, then their values */
    COMPLETE_SHOW,      /* parameter and group names */
    COMPLETE_FILE,      /* file names */
} completion_kind;

typedef struct gs_ctx {
    gs_session *session;
    FILE *out;              /* results */
    FILE *err_out;          /* errors with their location, warnings, progress */
    int interactive;        /* at the prompt: errors read "error: ..." */
    const char *src;        /* current command file, or NULL */
    int line;               /* its line */
    int depth;              /* nesting of source */
    lex_args args;          /* script arguments ($0..$9) */
    int quit;               /* quit was asked */
    int quit_warned;        /* unsaved changes were pointed out once */
    int want_tui;           /* tui was asked: the shell opens the dashboard after the line */
    int in_tui;             /* the dashboard owns the terminal */
    int terminated;         /* SIGTERM or SIGHUP ended the dashboard: leave with status 1 */
    int failures;           /* commands that failed so far */
    int runs_total;         /* runs the script or -c line holds (0: not known) */
    int runs_done;          /* runs started so far */
    gs_err err;             /* message of the failing command */
} gs_ctx;

typedef int (*cmd_handler)(gs_ctx *ctx, int argc, lex_word *argv);

typedef struct command_def {
    const char *name;
    cmd_handler run;
    const char *usage;      /* "set NAME VALUE [NAME VALUE ...]" */
    const char *summary;    /* one line for `help` */
    const char *details;    /* paragraphs for `help CMD` and the man page */
    completion_kind complete;
    int no_args;            /* refuse any argument: "NAME takes no arguments" */
    /* the first word's i-th choice (plot's kinds, export's families), NULL
     * past the last: completion reads them */
    const char *(*choice)(int i);
    const opt_def *opts;    /* its key=value options: parsing, help, completion, man page */
    /* the options after a choice, when they depend on it (export's families) */
    const opt_def *(*choice_opts)(const char *choice);
} command_def;

extern const command_def *const command_table[];   /* NULL-terminated */

const command_def *command_find(const char *name);
const char *command_suggest(const char *name);

/* The choices from the i-th on that take the same options after them
 * (export's view families): *opts (NULL: none), their names "a, b, c";
 * returns the index after them, 0 past the last. */
int command_choice_group(const command_def *c, int i, const opt_def **opts, char *names, size_t n);

/* Fail the current command with a message; returns GS_ERR. */
int cmd_fail(gs_ctx *ctx, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Fail with a message a module left in e. */
int cmd_fail_err(gs_ctx *ctx, const gs_err *e);

/* export WHAT's options into *request (opts_parse), with file= required:
 * `file` is the request's file= field. */
int export_parse(gs_ctx *ctx, const char *what, const opt_def *opts, int argc, lex_word *argv,
                 void *request, const opt_text *file);

/* export's families, next to the data they write */
int export_stiffness(gs_ctx *ctx, int argc, lex_word *argv);
int export_signals(gs_ctx *ctx, int argc, lex_word *argv);
int export_campbell(gs_ctx *ctx, int argc, lex_word *argv);
int export_spectrum(gs_ctx *ctx, int argc, lex_word *argv);
int export_peaks(gs_ctx *ctx, int argc, lex_word *argv);
int export_envelope(gs_ctx *ctx, int argc, lex_word *argv);
int export_kurtogram(gs_ctx *ctx, int argc, lex_word *argv);
int export_cepstrum(gs_ctx *ctx, int argc, lex_word *argv);
int export_stft(gs_ctx *ctx, int argc, lex_word *argv);
int export_waterfall(gs_ctx *ctx, int argc, lex_word *argv);
int export_rpmmap(gs_ctx *ctx, int argc, lex_word *argv);
int export_ordermap(gs_ctx *ctx, int argc, lex_word *argv);
int export_orderspectrum(gs_ctx *ctx, int argc, lex_word *argv);
/* and the options of those of the model's data */
extern const opt_def export_stiffness_options[], export_signals_options[], export_campbell_options[];

/* The command-layer openings of the session's stiffness curves and
 * Campbell table: parse ecc=LIST / rpm=LO:HI (NULL: the defaults), then
 * session_stiffness_curves / session_campbell; plot and export share them. */
int stiffness_curves_get(gs_ctx *ctx, const char *cmd, const char *list, stiffness_curves *out);
int campbell_get(gs_ctx *ctx, const char *cmd, const char *rpm_range, campbell_table *out);

/* How the analysis views' values read (cmd_analysis.c): the unit of a
 * value in a scale ("m/s^2", "(m/s^2)^2/Hz", "dB re 1 m/s^2"), the value
 * as shown, and the frequency and time units of a view. */
void value_unit(char *buf, size_t n, const char *unit, spectrum_scale s, int db, double ref,
                const char *xunit);
double display_value(double v, spectrum_scale s, int db, double ref);
const char *freq_unit(const view_meta *m);
const char *time_unit(const view_meta *m);

/* The spectrum-like view of kind k computed again for another signal, with
 * the options the view was computed with (its command line), not kept:
 * plot's overlays (signals=A,B).  Fails with the analysis's own message. */
int spectral_overlay(gs_ctx *ctx, spectral_kind k, const char *signal, spectrum *out, view_meta *m);

/* The prompt's history file (GEARSCOPE_HISTORY, else ~/.gearscope_history)
 * into buf; 0 when there is none (history off, or no HOME). */
int history_file(char *buf, size_t n);

/* run's options into a request, as run reads them (the dashboard's :run too). */
int run_options_parse(gs_ctx *ctx, int argc, lex_word *argv, run_request *rq);

/* run's summary lines, as run prints them (the dashboard's log too). */
void run_print_summary(FILE *out, const run_result *r);

/* The full description of one parameter (show NAME, help NAME). */
void show_param_details(gs_ctx *ctx, int id);

/* The names of a range's options by the axis they cut: t0/t1 (time), f0/f1
 * (frequency), rpm0/rpm1 (speed); every command names ranges so. */
static inline const char *range_option(quantity_kind k, int end)
{
    switch (k) {
    case Q_TIME: return end ? "t1" : "t0";
    case Q_FREQ: return end ? "f1" : "f0";
    case Q_SPEED: return end ? "rpm1" : "rpm0";
    default: return end ? "to" : "from";
    }
}

/* The family entries, defined next to their handlers. */
extern const command_def cmd_help, cmd_set, cmd_show, cmd_reset, cmd_load,
    cmd_save, cmd_source, cmd_status, cmd_quit, cmd_stiffness, cmd_export,
    cmd_run, cmd_signals, cmd_modes, cmd_spectrum, cmd_peaks, cmd_stft, cmd_waterfall,
    cmd_rpmmap, cmd_ordermap, cmd_orderspectrum, cmd_import, cmd_plot, cmd_history, cmd_tui, cmd_drop;
/* measured-record diagnosis (cmd_dsp.c) */
extern const command_def cmd_filter, cmd_envelope, cmd_kurtogram, cmd_integrate, cmd_cepstrum;
/* envelope's options, which an overlay reads its command line back with */
extern const opt_def envelope_options[];
/* measured-record diagnosis (cmd_diag.c) */
extern const command_def cmd_tacho, cmd_tsa, cmd_indicators;
/* model-based diagnosis (cmd_fit.c) */
extern const command_def cmd_fit;
int export_indicators(gs_ctx *ctx, int argc, lex_word *argv);
extern const opt_def indicators_options[];   /* indicators' and export indicators' */
/* parameter studies (cmd_sweep.c); gearscope --case DIR N runs one case:
 * its exit status 0 done, 1 failed, 2 usage */
extern const command_def cmd_sweep;
int sweep_case_main(gs_ctx *ctx, const char *dir, const char *num);

#endif
