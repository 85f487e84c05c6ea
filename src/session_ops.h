/* session_ops.h - the session layer: what can be done to a session.
 *
 * Every view of a session (the Readline shell through its commands, the
 * dashboard, scripts) changes it only through these operations, so that
 * what one view can do the other can, with the same checks and the same
 * messages.  The layer sits between the commands (parse options, call,
 * print) and the numerical modules (gear, stiffness, dynamics, integrate,
 * analysis):
 *
 *   - it never prints, never exits and never touches the terminal: each
 *     operation returns GS_OK or GS_ERR with a one-line message in a gs_err,
 *     and fills a result struct that the caller formats;
 *   - a failed operation leaves the session as it found it (copy, check,
 *     assign);
 *   - long operations take a gs_hooks: an interrupt flag polled at every
 *     step (Ctrl-C at the prompt, Esc in the dashboard) and a progress
 *     callback, which may be called from the thread the operation runs in.
 *
 * Thread use: one operation at a time per session.  The dashboard runs
 * session_run in a worker thread and, while it runs, only reads what the
 * progress callback hands it (the growing signals, which the run writes
 * ahead of the sample count it reports). */
#ifndef SESSION_OPS_H
#define SESSION_OPS_H

#include <signal.h>

#include "integrate.h"
#include "session.h"

/* Interruption and progress of a long operation.  Any field may be NULL. */
typedef struct gs_hooks {
    volatile sig_atomic_t *interrupt;
    /* t of duration simulated; so_far->n samples of so_far are written */
    void (*progress)(void *arg, double t, double duration, const signal_set *so_far);
    void *arg;
    double progress_every;      /* s of wall time between calls (0: 0.2 s) */
} gs_hooks;

/* ---- parameters and session files ------------------------------------- */

/* Make *next the session's parameters if the cross-parameter checks pass
 * (marks the session modified when anything changed). */
int session_set_params(gs_session *s, const gs_params *next, gs_err *e);

/* set's words (NAME VALUE ... or NAME=VALUE ...) applied to a copy of the
 * session's parameters, then session_set_params: all or nothing. */
int session_set_words(gs_session *s, int argc, char *const *words, gs_err *e);

/* Replace the parameters with a session file's; the session takes the
 * file's path and base name, unmodified.  On error nothing changes. */
int session_load_file(gs_session *s, const char *path, gs_err *e);

/* Save the parameters to path (NULL or "": the file the session came from
 * or was last saved to).  *replaced says whether a session file was
 * there before.  The session takes the file's path and name. */
int session_save_file(gs_session *s, const char *path, int *replaced, gs_err *e);

/* ---- the dynamic model ------------------------------------------------- */

/* run's options applied to the session's parameters (the ones given, each
 * NULL when not): what the run will use. */
typedef struct run_request {
    const char *duration, *fs, *speed, *runup, *settle, *solver;
} run_request;

/* The parameters a run with these options uses, checked (a run-up given
 * here turns the drive to speed; one set without drive speed is refused). */
int session_run_params(const gs_session *s, const run_request *rq, gs_params *out, gs_err *e);

typedef struct run_result {
    run_report report;          /* solver, why auto chose it, steps, wall, t reached, partial */
    size_t samples;
    double fs;
    double contact_loss[2];
} run_result;

/* Integrate the model with parameters p (from session_run_params).  On
 * success, also when interrupted (the samples so far, marked partial), the
 * signals replace the session's and its views of earlier signals become
 * stale.  On failure the session's signals are untouched. */
int session_run(gs_session *s, const gs_params *p, const gs_hooks *h, run_result *r, gs_err *e);

#endif
