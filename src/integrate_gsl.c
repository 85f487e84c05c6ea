/* integrate_gsl.c - GSL odeiv2's steppers (rkf45, rk8pd, msbdf, rk4imp,
 * bsimp) behind the stepper interface, with their error control and their
 * handling of the stiffness jumps and impacts (see integrate_step.h). */
#include "integrate_step.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>


typedef struct gsl_stepper {
    stepper base;
    const gearbox_model *m;
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *d;
    int pairs1, pairs2, have_pairs;
} gsl_stepper;

static const gsl_odeiv2_step_type *step_type(const stepper_type *t)
{
    if (t == &stepper_gsl_rkf45) return gsl_odeiv2_step_rkf45;
    if (t == &stepper_gsl_rk8pd) return gsl_odeiv2_step_rk8pd;
    if (t == &stepper_gsl_msbdf) return gsl_odeiv2_step_msbdf;
    if (t == &stepper_gsl_rk4imp) return gsl_odeiv2_step_rk4imp;
    return gsl_odeiv2_step_bsimp;
}

static stepper *gsl_alloc(const stepper_type *type, const gearbox_model *m, const run_config *c, gs_err *e)
{
    gsl_stepper *s = calloc(1, sizeof *s);
    if (!s) {
        gs_fail(e, "out of memory for the %s solver", type->name);
        return NULL;
    }
    s->base.type = type;
    s->base.h = 1e-7;
    s->m = m;
    s->sys = (gsl_odeiv2_system){gearbox_rhs, gearbox_jacobian, gearbox_state_size(m), (void *)m};
    s->d = gsl_odeiv2_driver_alloc_y_new(&s->sys, step_type(type), 1e-7, c->atol, c->rtol);
    /* The error of every state is weighed as a displacement on the line of
     * action: angles times their base radius, velocities over the Nyquist
     * angular frequency pi fs (a velocity error dv moves a component the
     * output can still show by dv / (pi fs)).  With a plain atol on every
     * component, the ~1e-9 and ~5e-8 s velocity transients of the stiff
     * couplings after each mesh jump were resolved to 1e-12 m/s and held
     * msbdf to 2 us steps: measured, 2.1x the steps (docs/model.md). */
    double scale[STATE_MAX];
    const double radius[DOF] = {1, 1, 1, m->R1, m->R1, m->R2, m->R3, m->R4, m->R4};
    for (int i = 0; i < DOF; i++) {
        scale[i] = 1 / radius[i];
        scale[DOF + i] = PI * c->fs / radius[i];
    }
    gsl_odeiv2_control *control =
        s->d ? gsl_odeiv2_control_scaled_new(c->atol, c->rtol, 1, 0, scale, s->sys.dimension) : NULL;
    if (!control) {
        if (s->d)
            gsl_odeiv2_driver_free(s->d);
        free(s);
        gs_fail(e, "out of memory for the %s solver", type->name);
        return NULL;
    }
    gsl_odeiv2_control_free(s->d->c);
    s->d->c = control;
    gsl_odeiv2_control_set_driver(s->d->c, s->d);
    return &s->base;
}

static void gsl_free(stepper *b)
{
    gsl_stepper *s = (gsl_stepper *)b;
    gsl_odeiv2_driver_free(s->d);
    free(s);
}

static int gsl_advance(stepper *b, double *tp, double t_end, double *y, const double *f, const gearbox_eval *o,
                       run_report *r)
{
    gsl_stepper *s = (gsl_stepper *)b;
    const gearbox_model *m = s->m;
    const size_t n = s->sys.dimension;
    double t = *tp, h = b->h;
    /* a pair entered or left in the last step: restart the multistep
     * method on this side of the jump (2.7x faster than carrying its
     * history across, docs/model.md) */
    if (s->have_pairs && (o->pairs1 != s->pairs1 || o->pairs2 != s->pairs2)) {
        gsl_odeiv2_driver_reset(s->d);
        h = fmin(h, 1e-6);
        r->restarts++;
    }
    s->pairs1 = o->pairs1;
    s->pairs2 = o->pairs2;
    s->have_pairs = 1;
    /* The stiffness jumps where a pair enters or leaves.  An implicit
     * step that ends past a jump takes the new right-hand side for
     * the whole step and is rejected down to ~1e-14 s (measured: 150
     * rejections per jump).  So: approach to 0.1 us short of the
     * predicted jump (the prediction assumes the present speed and
     * is late or early by up to ~1e-7 s from 50 us away), land 10 ps
     * short of it from there (exact to ~1e-12 s), hop across it by an
     * explicit Euler step of ~20 ps (its error, the force jump over
     * M times 20 ps, is ~1e-8 of the velocities), and restart the
     * multistep method on the far side. */
    double stop = t_end;
    int status = GSL_SUCCESS;
    double dt = run_next_jump(m, o);
    if (dt < 2e-11 && t + dt + 1e-11 < stop) {
        double hop = dt + 1e-11;
        for (size_t i = 0; i < n; i++)
            y[i] += hop * f[i];
        t += hop;
    } else {
        if (dt < INFINITY) {
            double margin = fmax(1e-7, 1e-3 * dt);
            double tj = dt > 2 * margin ? t + dt - margin : t + dt - 1e-11;
            if (tj < stop && tj > t)
                stop = tj;
        }
        status = gsl_odeiv2_evolve_apply(s->d->e, s->d->c, s->d->s, &s->sys, &t, stop, &h, y);
        /* Any other discontinuity (an impact: the damping term makes
         * the contact force jump when the teeth meet) collapses the
         * step the same way: hop across it the same way (from the
         * state the step reached, so its derivative is evaluated). */
        if (status == GSL_SUCCESS && h < 1e-12 && t + 2e-11 < t_end) {
            double fh[STATE_MAX];
            gearbox_rhs(t, y, fh, (void *)m);
            for (size_t i = 0; i < n; i++)
                y[i] += 2e-11 * fh[i];
            t += 2e-11;
            gsl_odeiv2_driver_reset(s->d);
            h = 1e-9;
            r->hops++;
        }
    }
    *tp = t;
    b->h = h;
    return status;
}

#define GSL_STEPPER(var, label) \
    const stepper_type var = {label, gsl_alloc, gsl_advance, gsl_free, NULL};
GSL_STEPPER(stepper_gsl_rkf45, "rkf45")
GSL_STEPPER(stepper_gsl_rk8pd, "rk8pd")
GSL_STEPPER(stepper_gsl_msbdf, "msbdf")
GSL_STEPPER(stepper_gsl_rk4imp, "rk4imp")
GSL_STEPPER(stepper_gsl_bsimp, "bsimp")
