/* sweep.h - parameter studies: many runs of the model, on the engine the
 * user has (local cores, GNU Parallel, a Slurm job array), and the table
 * of their features (docs/sweep.md).
 *
 * Session layer: writes and reads a study directory, spawns gearscope
 * processes (posix_spawn with an argv, never a shell), prints nothing.
 *
 * A study directory DIR holds
 *   study          what the engines and cases read: the swept parameters,
 *                  the do= commands, the indicator signals, the case count
 *   manifest.csv   one row per case: its number and swept values
 *   do.gsc         the do= commands, the script every case runs
 *   jobs.txt       one self-contained sh command line per case (GNU Parallel's
 *                  input), every path quoted for sh
 *   cases/N/       case N (1-based): session.gss (the session with the
 *                  case's values), attempts (a line per start), log (what
 *                  do= printed), signals.EXT (its signals, when asked),
 *                  features.csv (its result row, complete
 *                  when it ends with SWEEP_CASE_END), error.txt (why it
 *                  failed), time (its wall time)
 *   results.csv    sweep collect's table; timings.csv its wall times
 *   sweep.sbatch, slurm.job   the job array script and its job id
 *
 * A case is done when its features.csv is complete; a rerun skips done
 * cases and redoes failed, interrupted and never-run ones.  Nothing done
 * is ever rewritten. */
#ifndef SWEEP_H
#define SWEEP_H

#include <limits.h>
#include <stddef.h>

#include "params.h"
#include "session.h"

#define SWEEP_AXES_MAX 8
#define SWEEP_VALUES_MAX 100000
#define SWEEP_CASES_MAX 100000
#define SWEEP_DO_MAX 4096
#define SWEEP_CASE_END "# end of case"
#define SWEEP_STUDY_MAGIC "# gearscope sweep study"

/* One swept parameter: n values in SI, in the order typed. */
typedef struct sweep_axis {
    param_id id;
    int n;
    double *si;
} sweep_axis;

/* A study: what `sweep` was asked, and where it lives. */
typedef struct sweep_study {
    char dir[PATH_MAX];             /* absolute */
    int naxes;
    sweep_axis axis[SWEEP_AXES_MAX];
    long ncases;                    /* the product of the axes' n */
    char do_cmds[SWEEP_DO_MAX];     /* the commands each case runs */
    char indicators[256];           /* signals whose indicators are features ("" none) */
    char signals[16];               /* each case's signals exported in this format ("" none) */
} sweep_study;

/* "LO:HI:N" (N values from LO to HI evenly) or "A,B,C" for parameter id;
 * a unit written once (on HI, or on any list value) applies to the bare
 * numbers; each value is read as `set` reads it (range, units,
 * messages).  Numeric parameters only. */
int sweep_axis_parse(param_id id, const char *text, sweep_axis *out, gs_err *e);
void sweep_study_free(sweep_study *st);

/* The values of case k (1-based) applied to *base: the case's parameters,
 * checked as `set` checks them (the message names the case). */
int sweep_case_params(const sweep_study *st, long k, const gs_params *base, gs_params *out, gs_err *e);

/* Write the study directory for the session's parameters (every case's
 * parameters are checked first, and the memory and disk it needs against
 * maxmem and the free disk for `jobs` cases at once).  A directory that
 * holds the same study is kept as it is (a resume: *existing set); one
 * that holds another study, or anything else, is refused.  exe is the
 * gearscope program the job list names. */
int sweep_study_write(const gs_params *base, sweep_study *st, const char *exe, int jobs, int *existing,
                      gs_err *e);

/* Read DIR/study. */
int sweep_study_open(const char *dir, sweep_study *st, gs_err *e);

/* ---- one case ------------------------------------------------------------- */

typedef enum sweep_state {
    CASE_PENDING,       /* never started */
    CASE_DONE,          /* features.csv complete */
    CASE_FAILED,        /* error.txt, no features */
    CASE_RUNNING,       /* started, its process alive (here, or in squeue) */
    CASE_INTERRUPTED,   /* started, no result and no process: redone by a rerun */
} sweep_state;
extern const char *const sweep_state_names[];

/* The case's directory, file paths. */
void sweep_case_path(const sweep_study *st, long k, const char *file, char *buf, size_t n);
/* How many times case k has been started (lines of its attempts file). */
int sweep_case_attempts(const sweep_study *st, long k);
/* State from the files alone (RUNNING when its last start's process is alive on this host). */
sweep_state sweep_case_state(const sweep_study *st, long k);

/* A case begins: records the attempt (pid, host), clears what a failed or
 * interrupted attempt left.  Refuses a done case. */
int sweep_case_begin(const sweep_study *st, long k, gs_err *e);

/* After do= ran in session s: the case's features (docs/sweep.md) written
 * atomically as its features.csv, the wall time as its time file, and the
 * error file of an earlier attempt removed.  A partial run (interrupted)
 * is refused: the case is not done. */
int sweep_case_finish(gs_session *s, const sweep_study *st, long k, double wall, gs_err *e);

/* The case failed with msg (one or more lines): error.txt, atomically. */
int sweep_case_fail(const sweep_study *st, long k, const char *msg, gs_err *e);

/* The first line of a failed case's error (buf "" when none). */
void sweep_case_error(const sweep_study *st, long k, char *buf, size_t n);

/* ---- engines ---------------------------------------------------------------- */

typedef struct sweep_tally {
    long total, done, failed, running, interrupted, pending;
    long ran;           /* started by this call */
    long skipped;       /* done before it */
    double wall;        /* s */
    char jobid[64];     /* slurm */
} sweep_tally;

typedef struct sweep_hooks {
    volatile sig_atomic_t *interrupt;
    void (*progress)(void *arg, const sweep_tally *t);
    void *arg;
} sweep_hooks;

/* Is the engine's program there?  local: always; parallel: `parallel` on
 * PATH; slurm: `sbatch`.  Asked before a study is written. */
int sweep_engine_check(int engine, gs_err *e);   /* 0 local, 1 parallel, 2 slurm */

/* DIR/jobs.txt for program exe: one sh line per case, paths quoted.
 * Written with the study, and again before GNU Parallel reads it (so it
 * names the program that runs it now). */
int sweep_write_jobs(const sweep_study *st, const char *exe, gs_err *e);

/* A pool of `jobs` gearscope processes (exe --case DIR N) over the cases
 * not done.  A case killed by a signal gets an error saying so.  Stops
 * (terminating the cases running) when *interrupt is set. */
int sweep_run_local(const sweep_study *st, const char *exe, int jobs, const sweep_hooks *h, sweep_tally *t,
                    gs_err *e);

/* GNU Parallel on jobs.txt: parallel --joblog DIR/parallel.log
 * --resume-failed -j jobs.  Its failed jobs are failed cases, not an error. */
int sweep_run_parallel(const sweep_study *st, const char *exe, int jobs, sweep_tally *t, gs_err *e);

/* Write DIR/sweep.sbatch and submit the cases not done as one job array
 * (sbatch --array=LIST%jobs); the job id goes to DIR/slurm.job and t->jobid. */
int sweep_submit_slurm(const sweep_study *st, const char *exe, int jobs, sweep_tally *t, gs_err *e);

/* Every case's state: files, and squeue for a submitted study. */
int sweep_status(const sweep_study *st, sweep_tally *t, gs_err *e);

/* ---- the table -------------------------------------------------------------- */

/* The cases' rows side by side: column names "name [unit]", cells as
 * written (text), one row per case (1..ncases). */
typedef struct sweep_table {
    int ncols, colcap;  /* columns, and the room each row has */
    char **col;
    long nrows;
    char ***cell;       /* [row][col], "" when the case has no such value */
} sweep_table;

/* Read every case's result into a table: case, the swept parameters,
 * status, the features (the union of the cases' columns, in order of
 * appearance), error. */
int sweep_table_read(const sweep_study *st, sweep_table *t, gs_err *e);
void sweep_table_free(sweep_table *t);
int sweep_table_column(const sweep_table *t, const char *name);   /* index, -1 */
/* A cell as a number: NAN when empty (a failed case, an indicator not
 * computed) or not a number (a label). */
double sweep_table_number(const sweep_table *t, long row, int col);

/* Running cases for another operation (issue 15's fit): fill a
 * sweep_study (dir, axes, do_cmds, indicators), sweep_study_write it for
 * the session's parameters, sweep_run_local it on N processes, and
 * sweep_table_read the features, one row per case in case order. */

/* sweep collect: DIR/results.csv (the table, identical whatever the
 * engine) and DIR/timings.csv (each case's wall time). */
int sweep_collect(const sweep_study *st, sweep_tally *t, gs_err *e);

/* s quoted for sh: 'text', each ' as '\''.  Fails when it does not fit. */
int sh_quote(const char *s, char *out, size_t n);

#endif
