/* integrate.h - running the gearbox model in time with GSL odeiv2.
 *
 * Samples the signals at fs after the settle span, anti-aliased
 * accelerations from the filter states integrated with the model.  Chooses
 * an implicit stepper when an explicit one would be held to tiny steps by
 * stability ("auto").  Stops at the next step when *interrupt becomes
 * non-zero, keeping what it has (marked partial).  Never prints: progress
 * goes to a callback, failures to the gs_err with the simulated time. */
#ifndef INTEGRATE_H
#define INTEGRATE_H

#include <signal.h>

#include "dynamics.h"
#include "signals.h"

typedef enum solver_kind {
    SOLVER_AUTO, SOLVER_RKF45, SOLVER_RK8PD, SOLVER_MSBDF, SOLVER_RK4IMP, SOLVER_BSIMP, SOLVER_RADAU
} solver_kind;

typedef struct run_config {
    solver_kind solver;
    double rtol, atol;
    double duration, fs, settle;
    double maxmem;                        /* bytes the signals may take */
    volatile sig_atomic_t *interrupt;     /* may be NULL */
    /* Called about every progress_every s of wall time (0: 0.2 s) with the
     * simulated time and the signals so far: so_far->n samples are written
     * and stay where they are (the set is allocated whole before the run),
     * so another thread may read them while the run goes on. */
    void (*progress)(void *arg, double t, double duration, const signal_set *so_far);
    void *progress_arg;
    double progress_every;
    /* radau only: its steps per output sample (1, 2 or 4; 0: 2) and
     * Newton's tolerance, m on the line of action (0: 1e-14) */
    int steps_per_sample;
    double newton_tol;
} run_config;

typedef struct run_report {
    char solver[16];
    char why[320];          /* why auto chose it */
    long steps;
    long restarts;          /* at stiffness jumps */
    long hops;              /* Euler hops across other discontinuities (impacts) */
    double wall;            /* s */
    double t_reached;       /* simulated time reached */
    int partial;
} run_report;

/* The stepper `auto` would choose and why (from the model's fastest
 * eigenvalue against the step the output and the mesh need). */
solver_kind solver_choose(const gearbox_model *m, const run_config *c, char *why, size_t n, gs_err *e);
const char *solver_name(solver_kind k);

int gearbox_run(const gearbox_model *m, const run_config *c, signal_set *out, run_report *r,
                gs_err *e);

#endif
