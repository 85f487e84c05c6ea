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
    const char *as;             /* the set it makes (NULL: "run") */
    const char *command;        /* the command line, for the set's provenance */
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
 * signals become the set called `as` (NULL: "run"), replacing one of that
 * name, whose views become stale; it is the current set.  On failure the
 * session's sets are untouched. */
int session_run(gs_session *s, const gs_params *p, const char *as, const gs_hooks *h, run_result *r,
                gs_err *e);

/* ---- signal sets (sigset.h) ------------------------------------------------ */

/* The set called name, or NULL; the current set when name is NULL or "". */
gs_sigset *session_set_find(gs_session *s, const char *name);
const gs_sigset *session_set_find_const(const gs_session *s, const char *name);

/* Make *set the session's set of its name (replacing one of that name and
 * the views of it), and the current set.  On success the session owns the
 * samples and *set is zeroed; on failure (a bad name, too many sets, the
 * sets would take more than maxmem) nothing changes and the caller still
 * owns *set. */
int session_set_insert(gs_session *s, gs_sigset *set, gs_err *e);

/* Remove a set, or one signal of it ("SET.NAME"); the views of it become
 * stale. */
int session_drop(gs_session *s, const char *what, gs_err *e);

/* A derived signal (filter, envelope, tsa, tacho, integrate ...) added to
 * the set called set (NULL: the current one), or replacing the one of that
 * name it made before; takes x (malloc'd) on success.  Refused when the
 * sets would take more than maxmem, or the name is one of a run's own
 * signals. */
int session_signal_put(gs_session *s, const char *set, const char *name, const char *unit, double *x,
                       size_t n, double fs, double t0, sig_domain dom, const char *source, gs_err *e);

/* session_set_insert for a run: the set keeps a copy of the parameters it
 * ran with (titles and provenance of its views name them). */
int session_set_insert_params(gs_session *s, gs_sigset *set, const gs_params *run_params, gs_err *e);

/* A run set's parameters, NULL for an imported set. */
const gs_params *session_params_of_set(const gs_session *s, const gs_sigset *set);

/* Would `need` more bytes (replacing the set called `replacing`, or NULL)
 * keep all sets within maxmem?  The message names cmd. */
int session_memory_check(const gs_session *s, const char *cmd, const char *replacing, size_t need, gs_err *e);
size_t session_sets_bytes(const gs_session *s, const char *except);

/* Give the set and its columns a new serial (their views become stale). */
void session_set_stamp(gs_session *s, gs_sigset *set);

void session_sets_free(gs_session *s);

/* ---- measured signals -------------------------------------------------- */

typedef struct import_request {
    const char *file;           /* CSV, or a level-5 MAT-file (.mat) */
    double fs;                  /* Hz, 0: from the file's time column, or none */
    double rpm;                 /* a constant speed for the labels, rad/s, 0: none */
    const char *columns;        /* LIST to keep, in that order, or NULL */
    const char *unit;           /* the columns' unit, or NULL */
    const char *prefix;         /* put before every name, or NULL */
    const char *as;             /* the set's name, or NULL: the file's base name */
} import_request;

typedef struct import_result {
    size_t ncols, n;
    double fs;                  /* 0: no sampling rate */
    char names[512];            /* the signals' names, space separated */
    char scalars[512];          /* a MAT-file's scalars, not used */
    char empties[256];          /* its empty variables, not used */
    char set[SIGSET_NAME_MAX];  /* the set made */
} import_result;

/* Read a file's signals into a new set (session_set_insert), only when
 * all of it was read. */
int session_import(gs_session *s, const import_request *rq, import_result *r, gs_err *e);

/* ---- what the model's parameters imply ---------------------------------- */

/* The dynamic model of the session's parameters (its tables made current). */
int session_model(gs_session *s, gearbox_model *m, gs_err *e);

/* Natural frequencies of the linearised model (modes). */
int session_modes(gs_session *s, gearbox_modes *out, gs_err *e);

#define MAX_ECC 16

/* The session's tables made current and, when want_stage1, a stage-1
 * table for each eccentricity (n = 0: the session's own): the session's
 * cached table where the eccentricity is the session's, a fresh one
 * otherwise (the session's ecc is not changed). */
typedef struct ecc_tables {
    int n;
    double ecc[MAX_ECC];        /* m */
    mesh_table t1[MAX_ECC];
    int owned[MAX_ECC];         /* t1[i] is a fresh table, freed by ecc_tables_free */
    const mesh_table *t2;       /* stage 2, the session's */
} ecc_tables;
int session_ecc_tables(gs_session *s, const double *ecc, int n, int want_stage1, ecc_tables *out,
                       gs_err *e);
void ecc_tables_free(ecc_tables *t);

/* Stage 1 per eccentricity and stage 2 over one pinion revolution at the
 * table's resolution: the data of the paper's Fig. 19. */
typedef struct stiffness_curves {
    int n, rows;
    double ecc[MAX_ECC];        /* m */
    double *angle_deg;          /* pinion angle over one revolution */
    double *k1[MAX_ECC];        /* stage 1 per eccentricity, N/m */
    double *k2;                 /* stage 2 against the same pinion angle */
} stiffness_curves;
int session_stiffness_curves(gs_session *s, const double *ecc, int n, stiffness_curves *out, gs_err *e);
void stiffness_curves_free(stiffness_curves *c);

/* The Campbell (interference) table: the damped natural frequencies beside
 * the excitation lines against the pinion speed. */
#define CAMPBELL_LINES 9
typedef struct campbell_table {
    double rpm_lo, rpm_hi;
    int z[4];
    gearbox_modes modes;
} campbell_table;
/* rpm_range: LO, HI in rad/s, or NULL for 0 .. 1.5 x speed (1.2 x the
 * run-up's top speed when a run-up is set). */
int session_campbell(gs_session *s, const double *rpm_range, campbell_table *out, gs_err *e);
/* The excitation lines at a pinion speed: fr1 fr2 fr3 fm1 2fm1 3fm1 fm2 2fm2 3fm2. */
void campbell_lines(const campbell_table *c, double rpm, double out[CAMPBELL_LINES]);
extern const char *const campbell_line_names[CAMPBELL_LINES];

#endif
