/* integrate_step.h - the pieces of a run that every solver uses: the
 * stepper interface (GSL's step types are the model), the sampler with the
 * anti-aliasing filters, and the jump and contact handling.
 *
 * gearbox_run (integrate.c) owns the loop: it asks the stepper for one step
 * at a time, evaluates the model at the step's end and hands the step to
 * the sampler, which records the samples it passed and advances the
 * filters through it.  A stepper handles the discontinuities of the model
 * itself, with the helpers below: the stiffness jumps (a pair of teeth
 * entering or leaving, predicted from the pinion angles) and the contact
 * changes (d = +-b, and the force clamp of a separating contact).
 * Nothing here prints. */
#ifndef INTEGRATE_STEP_H
#define INTEGRATE_STEP_H

#include "aafilter.h"
#include "integrate.h"

/* ---- the stepper interface ---- */

typedef struct stepper stepper;

typedef struct stepper_type {
    const char *name;
    /* NULL with the message in e when it cannot be made */
    stepper *(*alloc)(const struct stepper_type *type, const gearbox_model *m, const run_config *c,
                      gs_err *e);
    /* One step from (*t, y) towards t_end, never past it.  f is the
     * derivative and o the evaluation at (*t, y), as the loop computed them
     * after the previous step.  Updates *t and y, counts restarts and hops
     * into r.  Returns a GSL status (GSL_SUCCESS). */
    int (*advance)(stepper *s, double *t, double t_end, double *y, const double *f, const gearbox_eval *o,
                   run_report *r);
    void (*free)(stepper *s);
    /* Optional (NULL): the slopes of the lateral velocities at both ends of
     * the last step, from the method's own polynomial; 0 when it has none
     * for that step (the sampler then takes the model's accelerations). */
    int (*slopes)(const stepper *s, double du0[3], double du1[3]);
} stepper_type;

struct stepper {
    const stepper_type *type;
    double h;                  /* the step it would take next (for messages) */
};

extern const stepper_type stepper_gsl_rkf45, stepper_gsl_rk8pd, stepper_gsl_msbdf, stepper_gsl_rk4imp,
    stepper_gsl_bsimp, stepper_radau;

/* ---- the sampler and the anti-aliasing filters ---- */

typedef struct run_sampler {
    const gearbox_model *m;
    signal_set *out;
    size_t next, first, total;   /* the next sample's index; the first kept; all */
    double fs;
    size_t dim;
    aa_filter aa[3];
    long apart[2];               /* samples out of contact, per mesh */
    /* the exact update of the filters over one step of h_fixed with a
     * cubic Hermite input (made for a fixed-step solver; 0: none) */
    double h_fixed;
    int nx;                      /* filter states */
    double phi[2 * AA_SECTIONS_MAX + 1][2 * AA_SECTIONS_MAX + 1];
    double gam[2 * AA_SECTIONS_MAX + 1][4];
    int ncol[2 * AA_SECTIONS_MAX + 1];   /* phi's nonzero columns per row */
} run_sampler;

/* Filters settled on the start's velocities; records sample 0 if kept. */
void sampler_init(run_sampler *s, const gearbox_model *m, signal_set *out, double fs, size_t first,
                  size_t total, const double *y);
/* Prepares the exact filter update for steps of h (sampler_step uses it for
 * every step of that length). */
void sampler_fixed_step(run_sampler *s, double h);
/* The samples in (t0, t1] (cubic Hermite in the state and its derivative
 * at the step's ends) and the filters through the step; o1 is the model's
 * evaluation at (t1, y1), for a sample that falls on it.  Returns how many
 * samples it passed. */
size_t sampler_step(run_sampler *s, double t0, const double *y0, const double *f0, double t1,
                    const double *y1, const double *f1, const gearbox_eval *o1);

/* ---- jumps and contacts ---- */

/* The time to the next stiffness jump at the present angles and speed
 * (INFINITY when there is none to predict). */
double run_next_jump(const gearbox_model *m, const gearbox_eval *o);
/* The same, dt, made exact to prec by bisection on the tooth pairs along
 * the pinion angles extrapolated with their speeds and accelerations from
 * (t, y) (run_next_jump holds the present speed and the contact frame of the
 * present centre distance: at 100 um eccentricity the frame moves by 1 % of
 * the approach). */
double run_jump_refine(const gearbox_model *m, double t, const double *y, const gearbox_eval *o, double dt,
                       double prec);

/* The contact mode of each mesh: 1 drive side, 2 drive side clamped at
 * F = 0, 0 apart, -1 back side, -2 back side clamped.  A change of either is
 * a discontinuity of the force or of its slope. */
void run_contact_modes(const gearbox_model *m, const gearbox_eval *o, int mode[2]);

/* The derivative from an evaluation (y' = v, v' = acc). */
void run_derivative(const gearbox_model *m, const double *y, const gearbox_eval *o, double *f);

#endif
