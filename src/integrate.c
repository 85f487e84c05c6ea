/* integrate.c - see integrate.h */
#define _POSIX_C_SOURCE 200809L
#include "integrate.h"
#include "integrate_step.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>

#define MAX_STEPS_PER_SAMPLE 10000

static const char *const names[] = {"auto", "rkf45", "rk8pd", "msbdf", "rk4imp", "bsimp", "radau"};

const char *solver_name(solver_kind k)
{
    return names[k];
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

solver_kind solver_choose(const gearbox_model *m, const run_config *c, char *why, size_t n, gs_err *e)
{
    gearbox_modes md;
    if (gearbox_compute_modes(m, &md, e) != GS_OK)
        return SOLVER_AUTO;
    /* the step the answer needs: the output interval, and a twentieth of
     * the fastest mesh period */
    double fm = fmax(m->omega0, m->omega1) / (2 * PI) * m->z1;
    double h_need = fmin(1 / c->fs, 1 / (20 * fm));
    /* explicit Runge-Kutta steppers are stable up to about 3 / |lambda| */
    double h_stable = 3 / md.fastest;
    if (h_stable < 0.1 * h_need) {
        /* radau's fixed steps (two per sample) must resolve the output's
         * fastest oscillatory mode and the mesh (tests/solver.exp holds it
         * to a tight msbdf reference where they do) */
        double h_radau = 1 / (2 * c->fs), f_osc = 0;
        for (int k = 0; k < md.n_damped; k++)
            if (md.f_damped[k] < c->fs / 2)
                f_osc = fmax(f_osc, md.f_damped[k]);
        double hw = h_radau * 2 * PI * f_osc;
        const int mesh_ok = h_radau <= 1 / (20 * fm);
        if (hw <= 0.5 && mesh_ok) {
            snprintf(why, n, "stiff: the fastest eigenvalue, %.3g 1/s, limits an explicit step to %.2g s "
                     "against the %.2g s the output needs; radau's fixed %.2g s steps resolve the "
                     "%.0f Hz mode (h w = %.2f <= 0.5) and the mesh", md.fastest, h_stable, h_need,
                     h_radau, f_osc, hw);
            return SOLVER_RADAU;
        }
        if (!mesh_ok)
            snprintf(why, n, "stiff: the fastest eigenvalue, %.3g 1/s, limits an explicit step to %.2g s "
                     "against the %.2g s the output needs; radau's fixed %.2g s steps are longer than "
                     "a twentieth of the %.0f Hz mesh period", md.fastest, h_stable, h_need, h_radau, fm);
        else
            snprintf(why, n, "stiff: the fastest eigenvalue, %.3g 1/s, limits an explicit step to %.2g s "
                     "against the %.2g s the output needs; radau's fixed %.2g s steps would not resolve "
                     "the %.0f Hz mode (h w = %.2f > 0.5)", md.fastest, h_stable, h_need, h_radau, f_osc, hw);
        return SOLVER_MSBDF;
    }
    snprintf(why, n, "not stiff: the fastest eigenvalue, %.3g 1/s, allows explicit steps of %.2g s",
             md.fastest, h_stable);
    return SOLVER_RKF45;
}

static const stepper_type *stepper_for(solver_kind k)
{
    switch (k) {
    case SOLVER_RKF45: return &stepper_gsl_rkf45;
    case SOLVER_RK8PD: return &stepper_gsl_rk8pd;
    case SOLVER_MSBDF: return &stepper_gsl_msbdf;
    case SOLVER_RK4IMP: return &stepper_gsl_rk4imp;
    case SOLVER_BSIMP: return &stepper_gsl_bsimp;
    case SOLVER_RADAU: return &stepper_radau;
    default: return NULL;
    }
}

int gearbox_run(const gearbox_model *m, const run_config *c, signal_set *out, run_report *r,
                gs_err *e)
{
    memset(r, 0, sizeof *r);
    const size_t total = (size_t)floor(c->duration * c->fs + 1e-9);
    const size_t first = (size_t)ceil(c->settle * c->fs - 1e-9);
    if (total < 2 || first >= total)
        return gs_fail(e, "a run needs at least 2 samples after the settle time");
    const size_t keep = total - first;
    const double bytes = (double)signal_set_bytes(keep);
    if (bytes > c->maxmem)
        return gs_fail(e, "a run of %g s at %g Hz keeps %zu samples of %d signals, %.2f MiB, "
                       "more than maxmem %.2f MiB (shorten duration, lower fs or raise maxmem)",
                       c->duration, c->fs, keep, S_COUNT, bytes / 1048576, c->maxmem / 1048576);
    solver_kind kind = c->solver;
    if (kind == SOLVER_AUTO) {
        kind = solver_choose(m, c, r->why, sizeof r->why, e);
        if (kind == SOLVER_AUTO)
            return GS_ERR;
    }
    snprintf(r->solver, sizeof r->solver, "%s", solver_name(kind));

    double y[STATE_MAX];
    if (gearbox_initial_state(m, y, e) != GS_OK)
        return GS_ERR;
    if (signal_set_alloc(out, keep, c->fs, e) != GS_OK)
        return GS_ERR;
    snprintf(out->solver, sizeof out->solver, "%s", r->solver);

    const stepper_type *type = stepper_for(kind);
    stepper *st = type->alloc(type, m, c, e);
    if (!st) {
        signal_set_free(out);
        return GS_ERR;
    }
    const size_t dim = gearbox_state_size(m);
    double t0 = now(), last_report = t0, t = 0;
    int rc = GS_OK;
    run_sampler smp;
    sampler_init(&smp, m, out, c->fs, first, total, y);
    if (kind == SOLVER_RADAU)
        sampler_fixed_step(&smp, st->h);     /* its grid's step */
    /* the state, its derivative and the model's evaluation at the start of
     * the present step */
    double y0[STATE_MAX], f0[STATE_MAX], f1[STATE_MAX];
    gearbox_eval o;
    gearbox_evaluate(m, 0, y, &o);
    run_derivative(m, y, &o, f0);
    long steps_at_sample = 0;
    while (t < c->duration) {
        /* a stepper held to tiny steps (an explicit one on this stiff
         * model takes ~2.5 ns) would take hours: say so instead */
        if (r->steps - steps_at_sample > MAX_STEPS_PER_SAMPLE) {
            rc = gs_fail(e, "solver %s failed at t = %.6g s: more than %d steps in one sample "
                         "interval, its step down to %.3g s (tolerances too tight, or the model "
                         "too stiff for this solver)", r->solver, t, MAX_STEPS_PER_SAMPLE, st->h);
            break;
        }
        double t_before = t;
        memcpy(y0, y, dim * sizeof *y);
        int status = type->advance(st, &t, c->duration, y, f0, &o, r);
        if (status == GSL_SUCCESS && t > t_before) {
            gearbox_evaluate(m, t, y, &o);
            run_derivative(m, y, &o, f1);
            /* the filters' input slopes from the method's polynomial where
             * it has one: the model's acceleration at a step's end
             * multiplies the velocity's error by c_y / M = 2e7 1/s */
            const double *fa0 = f0, *fa1 = f1;
            double g0[STATE_MAX], g1[STATE_MAX], du0[3], du1[3];
            if (type->slopes && type->slopes(st, du0, du1)) {
                memcpy(g0, f0, dim * sizeof *f0);
                memcpy(g1, f1, dim * sizeof *f1);
                for (int i = 0; i < 3; i++) {
                    g0[DOF + Y1 + i] = du0[i];
                    g1[DOF + Y1 + i] = du1[i];
                }
                fa0 = g0;
                fa1 = g1;
            }
            if (sampler_step(&smp, t_before, y0, fa0, t, y, fa1, &o))
                steps_at_sample = r->steps;
            memcpy(f0, f1, dim * sizeof *f1);
        }
        r->steps++;
        if (status != GSL_SUCCESS || !isfinite(y[T1]) || !isfinite(y[Y1])) {
            rc = gs_fail(e, "solver %s failed at t = %.6g s: %s", r->solver, t,
                         status != GSL_SUCCESS ? gsl_strerror(status) : "the state is not finite");
            break;
        }
        if (st->h < 1e-15 * fmax(t, 1e-3)) {
            rc = gs_fail(e, "solver %s failed at t = %.6g s: its step fell to %.3g s", r->solver, t, st->h);
            break;
        }
        if (c->interrupt && *c->interrupt) {
            r->partial = 1;
            break;
        }
        if ((r->steps & 255) == 0 && c->progress) {
            double w = now();
            if (w - last_report > (c->progress_every > 0 ? c->progress_every : 0.2)) {
                last_report = w;
                c->progress(c->progress_arg, t, c->duration, out);
            }
        }
    }
    type->free(st);
    r->wall = now() - t0;
    r->t_reached = t;
    if (rc != GS_OK) {
        signal_set_free(out);
        return GS_ERR;
    }
    out->partial = r->partial;
    for (int i = 0; i < 2; i++)
        out->contact_loss[i] = out->n ? (double)smp.apart[i] / out->n : 0;
    return GS_OK;
}
