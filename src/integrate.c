/* integrate.c - see integrate.h */
#define _POSIX_C_SOURCE 200809L
#include "integrate.h"
#include "aafilter.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#define PI 3.14159265358979323846
#define MAX_STEPS_PER_SAMPLE 10000

static const char *const names[] = {"auto", "rkf45", "rk8pd", "msbdf", "rk4imp", "bsimp"};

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
        snprintf(why, n, "stiff: the fastest eigenvalue, %.3g 1/s, limits an explicit step to %.2g s "
                 "against the %.2g s the output needs", md.fastest, h_stable, h_need);
        return SOLVER_MSBDF;
    }
    snprintf(why, n, "not stiff: the fastest eigenvalue, %.3g 1/s, allows explicit steps of %.2g s",
             md.fastest, h_stable);
    return SOLVER_RKF45;
}

static const gsl_odeiv2_step_type *step_type(solver_kind k)
{
    switch (k) {
    case SOLVER_RKF45: return gsl_odeiv2_step_rkf45;
    case SOLVER_RK8PD: return gsl_odeiv2_step_rk8pd;
    case SOLVER_MSBDF: return gsl_odeiv2_step_msbdf;
    case SOLVER_RK4IMP: return gsl_odeiv2_step_rk4imp;
    case SOLVER_BSIMP: return gsl_odeiv2_step_bsimp;
    default: return NULL;
    }
}

static void record(const gearbox_model *m, double t, const double *y, const aa_filter *aa,
                   signal_set *s, long *apart)
{
    gearbox_eval o;
    gearbox_evaluate(m, t, y, &o);
    size_t k = s->n++;
    s->v[S_T][k] = t;
    s->v[S_RPM1][k] = o.omega1 * 60 / (2 * PI);
    for (int i = 0; i < 3; i++) {
        s->v[S_Y1 + i][k] = y[Y1 + i];
        s->v[S_VY1 + i][k] = y[DOF + Y1 + i];
        s->v[S_AY1_RAW + i][k] = o.acc[Y1 + i];
        s->v[S_AY1 + i][k] = aa_filter_rate(&aa[i], y[DOF + Y1 + i]);
    }
    for (int i = 0; i < 4; i++)
        s->v[S_TH1 + i][k] = y[T1 + i];
    s->v[S_DTE1][k] = o.d1;
    s->v[S_DTE2][k] = o.d2;
    s->v[S_F1][k] = o.F1;
    s->v[S_F2][k] = o.F2;
    s->v[S_K1][k] = o.k1;
    s->v[S_K2][k] = o.k2;
    apart[0] += o.contact1 != 1;
    apart[1] += o.contact2 != 1;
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

    gsl_odeiv2_system sys = {gearbox_rhs, gearbox_jacobian, gearbox_state_size(m), (void *)m};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, step_type(kind), 1e-7, c->atol, c->rtol);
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
    gsl_odeiv2_control *control = d ? gsl_odeiv2_control_scaled_new(c->atol, c->rtol, 1, 0, scale, sys.dimension) : NULL;
    if (!control) {
        if (d)
            gsl_odeiv2_driver_free(d);
        signal_set_free(out);
        return gs_fail(e, "out of memory for the %s solver", r->solver);
    }
    gsl_odeiv2_control_free(d->c);
    d->c = control;
    gsl_odeiv2_control_set_driver(d->c, d);

    double t0 = now(), last_report = t0, t = 0, h = 1e-7;
    long apart[2] = {0, 0};
    int rc = GS_OK;
    aa_filter aa[3];
    /* the state and its derivative at the start of the present step, for
     * the samples inside it (cubic Hermite: O(h^4) with h of a few us) */
    double y0[STATE_MAX], f0[STATE_MAX], f1[STATE_MAX];
    double beta1, beta3, omega1;
    int pairs1 = 0, pairs2 = 0;
    {
        gearbox_eval o;
        gearbox_evaluate(m, 0, y, &o);
        beta1 = o.beta1;
        beta3 = o.beta3;
        omega1 = o.omega1;
        pairs1 = o.pairs1;
        pairs2 = o.pairs2;
        for (int i = 0; i < 3; i++)
            aa_filter_init(&aa[i], m->aa_order, m->aa_wc, y[DOF + Y1 + i]);
        for (int i = 0; i < DOF; i++) {
            f0[i] = y[DOF + i];
            f0[DOF + i] = o.acc[i];
        }
        if (m->drive_speed)
            f0[TM] = 0;
    }
    size_t next = 1;          /* the next sample */
    if (first == 0)
        record(m, 0, y, aa, out, apart);
    long steps_at_sample = 0;
    while (t < c->duration) {
        /* a stepper held to tiny steps (an explicit one on this stiff
         * model takes ~2.5 ns) would take hours: say so instead */
        if (r->steps - steps_at_sample > MAX_STEPS_PER_SAMPLE) {
            rc = gs_fail(e, "solver %s failed at t = %.6g s: more than %d steps in one sample "
                         "interval, its step down to %.3g s (tolerances too tight, or the model "
                         "too stiff for this solver)", r->solver, t, MAX_STEPS_PER_SAMPLE, h);
            break;
        }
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
        double stop = c->duration, t_before = t;
        memcpy(y0, y, sys.dimension * sizeof *y);
        int status = GSL_SUCCESS;
        double dt = INFINITY;
        if (!m->constant_stiffness && omega1 > 0) {
            /* (a pinion turning backwards, as at a few rpm in a start
             * transient, has no jump ahead that this could predict) */
            double w3 = omega1 * m->z1 / m->z2;
            dt = fmin(mesh_next_jump(m->k1, beta1) / omega1, mesh_next_jump(m->k2, beta3) / w3);
            if (!(dt >= 0))
                dt = INFINITY;
        }
        if (dt < 2e-11 && t + dt + 1e-11 < stop) {
            double hop = dt + 1e-11;
            for (size_t i = 0; i < sys.dimension; i++)
                y[i] += hop * f0[i];
            t += hop;
        } else {
            if (dt < INFINITY) {
                double margin = fmax(1e-7, 1e-3 * dt);
                double tj = dt > 2 * margin ? t + dt - margin : t + dt - 1e-11;
                if (tj < stop && tj > t)
                    stop = tj;
            }
            status = gsl_odeiv2_evolve_apply(d->e, d->c, d->s, &sys, &t, stop, &h, y);
            /* Any other discontinuity (an impact: the damping term makes
             * the contact force jump when the teeth meet) collapses the
             * step the same way: hop across it the same way (from the
             * state the step reached, so its derivative is evaluated). */
            if (status == GSL_SUCCESS && h < 1e-12 && t + 2e-11 < c->duration) {
                double f[STATE_MAX];
                gearbox_rhs(t, y, f, (void *)m);
                for (size_t i = 0; i < sys.dimension; i++)
                    y[i] += 2e-11 * f[i];
                t += 2e-11;
                gsl_odeiv2_driver_reset(d);
                h = 1e-9;
                r->hops++;
            }
        }
        if (status == GSL_SUCCESS && t > t_before) {
            gearbox_eval o;
            gearbox_evaluate(m, t, y, &o);
            for (int i = 0; i < DOF; i++) {
                f1[i] = y[DOF + i];
                f1[DOF + i] = o.acc[i];
            }
            if (m->drive_speed)
                f1[TM] = 0;
            /* the samples this step passed, and the filters through them */
            double tf = t_before, vf[3], af[3];
            for (int i = 0; i < 3; i++) {
                vf[i] = y0[DOF + Y1 + i];
                af[i] = f0[DOF + Y1 + i];
            }
            const double hs = t - t_before;
            while (next < total && next / c->fs <= t) {
                const double ts = next / c->fs, u = (ts - t_before) / hs;
                const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
                const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
                const double g0 = 6 * u * (u - 1) / hs, g10 = (1 - u) * (1 - 3 * u), g11 = u * (3 * u - 2);
                double ys[STATE_MAX];
                for (size_t i = 0; i < sys.dimension; i++)
                    ys[i] = h00 * y0[i] + h10 * hs * f0[i] + h01 * y[i] + h11 * hs * f1[i];
                for (int i = 0; i < 3; i++) {
                    const size_t j = DOF + Y1 + i;
                    double a_s = g0 * (y0[j] - y[j]) + g10 * f0[j] + g11 * f1[j];
                    if (ts > tf)
                        aa_filter_step(&aa[i], ts - tf, vf[i], af[i], ys[j], a_s);
                    vf[i] = ys[j];
                    af[i] = a_s;
                }
                tf = ts;
                if (next >= first)
                    record(m, ts, ys, aa, out, apart);
                next++;
                steps_at_sample = r->steps;
            }
            if (t > tf)
                for (int i = 0; i < 3; i++)
                    aa_filter_step(&aa[i], t - tf, vf[i], af[i], y[DOF + Y1 + i], f1[DOF + Y1 + i]);
            memcpy(f0, f1, sys.dimension * sizeof *f1);
            beta1 = o.beta1;
            beta3 = o.beta3;
            omega1 = o.omega1;
            int p1 = pairs1, p2 = pairs2;
            pairs1 = o.pairs1;
            pairs2 = o.pairs2;
            if (pairs1 != p1 || pairs2 != p2) {
                gsl_odeiv2_driver_reset(d);
                h = fmin(h, 1e-6);
                r->restarts++;
            }
        }
        r->steps++;
        if (status != GSL_SUCCESS || !isfinite(y[T1]) || !isfinite(y[Y1])) {
            rc = gs_fail(e, "solver %s failed at t = %.6g s: %s", r->solver, t,
                         status != GSL_SUCCESS ? gsl_strerror(status) : "the state is not finite");
            break;
        }
        if (h < 1e-15 * fmax(t, 1e-3)) {
            rc = gs_fail(e, "solver %s failed at t = %.6g s: its step fell to %.3g s", r->solver, t, h);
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
    gsl_odeiv2_driver_free(d);
    r->wall = now() - t0;
    r->t_reached = t;
    if (rc != GS_OK) {
        signal_set_free(out);
        return GS_ERR;
    }
    out->partial = r->partial;
    for (int i = 0; i < 2; i++)
        out->contact_loss[i] = out->n ? (double)apart[i] / out->n : 0;
    return GS_OK;
}
