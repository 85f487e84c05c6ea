/* tui_int.h - the dashboard's state, shared by its loop (tui.c) and its
 * drawing (tui_draw.c).  Not for other modules. */
#ifndef TUI_INT_H
#define TUI_INT_H

#include <pthread.h>
#include <signal.h>
#include <wchar.h>

#include "tui.h"
#include "tui_edit.h"
#include "tui_log.h"
#include "tui_plot.h"

enum { FOCUS_PARAMS, FOCUS_PLOT, FOCUS_LOG, FOCUS_COUNT };
enum { VIEW_TIME, VIEW_SPECTRUM };
enum { ASK_NONE, ASK_COMMAND, ASK_VALUE, ASK_SAVE, ASK_LOAD };

/* the smallest screen with every pane, and the smallest at all */
#define TUI_FULL_W 80
#define TUI_FULL_H 24
#define TUI_MIN_W 60
#define TUI_MIN_H 16

/* A row of the parameters panel: a group's title or a parameter. */
typedef struct tui_row {
    int group;              /* index in param_groups(), for a title */
    int param;              /* -1 for a title */
} tui_row;

typedef struct tui_state {
    gs_ctx *ctx;
    gs_session *s;
    int from_shell;
    int utf8, colours;
    tui_log log;

    /* panes */
    int focus;
    tui_row rows[P_COUNT + 16];
    int nrows, sel, ptop;   /* selected row, first row shown */
    int view;
    double zoom[2][2];      /* per view: x span shown, or lo >= hi for all of it */
    int help;

    /* the bottom line's editor */
    int ask;
    int ask_param;
    tui_edit edit;
    tui_history hist;

    /* a run in the background */
    int running;
    pthread_t worker;
    pthread_mutex_t mu;
    double prog_t, prog_duration, run_started;
    size_t prog_n;
    /* the growing signal, copied by the progress callback in the worker
     * (where the run's buffers are surely alive) into the dashboard's own:
     * the screen never reads memory the run owns; all under mu */
    int live_id;                    /* the signal shown, or -1 */
    double *live_t, *live_y;
    size_t live_n, live_cap;
    gs_params run_p;                /* what the run uses */
    char run_as[SIGSET_NAME_MAX];   /* the set it makes */
    gs_params shown;                /* the session's parameters while it runs */
    char shown_name[128];
    run_result res;
    int run_rc;
    gs_err run_err;

    /* the spectrum as displayed (display_value of each bin), for the pane */
    double *spec_y;
    size_t spec_n;
    const double *spec_of;          /* the value array it was made from */
    int spec_scale, spec_db;
    double spec_ref;

    tp_grid grid;
    int quit;
} tui_state;

/* tui.c: the self-pipe that wakes the main loop (async-signal-safe), and
 * what the signal handlers must know of a run */
extern volatile sig_atomic_t tui_run_active, tui_worker_done;

/* tui_act.c */
void tui_say(tui_state *t, int cls, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* run a command line as the shell does, echoed in the log */
int tui_run_line(tui_state *t, const char *line);
/* join a finished run (cancel: stop it first) and log its summary */
void tui_run_finish(tui_state *t, int cancel);
void tui_run_poll(tui_state *t);
void tui_rows_build(tui_state *t);
void tui_select_param(tui_state *t, int id);
void tui_on_key(tui_state *t, int is_key, wint_t k);

/* tui_draw.c */
void tui_draw(tui_state *t);
/* the parameters the screen shows: the session's, or their copy during a run */
const gs_params *tui_params(const tui_state *t);
/* is parameter id changed since the last run (marked '*')? */
int tui_param_stale(const tui_state *t, int id);
/* the x span a view shows in full */
int tui_view_span(tui_state *t, int view, double *lo, double *hi);
/* rows of the parameters panel visible on this screen */
int tui_params_rows(const tui_state *t);
/* screen rows of the log pane's text */
int tui_log_rows(const tui_state *t);

#endif
