/* test_solver.c - the pieces of radau, the solver made for this model
 * (src/integrate_radau.c, src/integrate_sample.c): the order of its
 * stepping where the model is smooth, and the exact fixed-step update of
 * the anti-aliasing filters against the Butterworth gain.  Its accuracy on
 * the full model against a tight msbdf reference is tests/solver.exp. */
#include "check.h"
#include "gearbox.h"
#include "integrate_step.h"
#include "session.h"

#include <stdlib.h>


static int smooth_model(gs_session *s, gearbox_model *m)
{
    gs_err e;
    session_init(s);
    if (gearbox_model_build(&s->stiffness, &s->params, m, &e) != GS_OK) {
        printf("# model: %s\n", e.msg);
        return GS_ERR;
    }
    /* no jumps and no contact changes: the stepping's own order shows */
    m->constant_stiffness = 1;
    m->contact_linear = 1;
    return GS_OK;
}

static int run_radau(const gearbox_model *m, int spp, double duration, signal_set *sg)
{
    run_config c = {SOLVER_RADAU, 1e-6, 1e-12, duration, 20000, 0, 1e9, NULL, NULL, NULL, 0, spp, 1e-16};
    run_report r;
    gs_err e;
    if (gearbox_run(m, &c, sg, &r, &e) != GS_OK) {
        printf("# run: %s\n", e.msg);
        return GS_ERR;
    }
    return GS_OK;
}

static double max_diff(const signal_set *a, const signal_set *b, int sig)
{
    double d = 0;
    for (size_t k = 0; k < a->n && k < b->n; k++)
        d = fmax(d, fabs(a->v[sig][k] - b->v[sig][k]));
    return d;
}

/* One, two and four steps per sample against sixteen: each halving of the
 * step must cut dte1's error by at least 2^4 (Radau IIA is of order 5;
 * observed 30.9 and 31.7, orders 4.95 and 4.99: the stiff couplings cost
 * it nothing, being damped, not followed). */
static void stepping_order(void)
{
    gs_session s;
    gearbox_model m;
    if (smooth_model(&s, &m) != GS_OK)
        return;
    signal_set ref, run[3];
    const double duration = 0.02;
    int ok = run_radau(&m, 16, duration, &ref) == GS_OK;
    const int spp[3] = {1, 2, 4};
    double err[3] = {0, 0, 0};
    for (int i = 0; i < 3 && ok; i++) {
        ok = run_radau(&m, spp[i], duration, &run[i]) == GS_OK;
        if (ok)
            err[i] = max_diff(&run[i], &ref, S_DTE1);
    }
    check_true(ok, "radau runs the smooth model with 1, 2, 4 and 16 steps per sample");
    if (ok) {
        printf("# dte1 error against 16 steps per sample: %.3g, %.3g, %.3g m (orders %.2f, %.2f)\n", err[0],
               err[1], err[2], log2(err[0] / err[1]), log2(err[1] / err[2]));
        char what[160];
        snprintf(what, sizeof what, "halving radau's step cuts dte1's error by 16 or more (observed %.1f and %.1f)",
                 err[0] / err[1], err[1] / err[2]);
        check_true(err[0] > 0 && err[0] / err[1] >= 16 && err[1] / err[2] >= 16, what);
        snprintf(what, sizeof what, "two steps per sample: dte1 within 1e-4 of a 5 um deflection (observed %.3g m)",
                 err[1]);
        check_true(err[1] < 1e-4 * 5e-6, what);
    }
    if (ok) {
        signal_set_free(&ref);
        for (int i = 0; i < 3; i++)
            signal_set_free(&run[i]);
    }
    session_free(&s);
}

/* The filter's gain for a sine velocity stepped at the fixed step (the
 * filtered acceleration's amplitude over the input acceleration's). */
static double fixed_step_gain(const gearbox_model *m, double w, int fixed)
{
    const double h = 1 / 40000.0;
    run_sampler smp;
    double y0[STATE_MAX] = {0}, y1[STATE_MAX] = {0}, f0[STATE_MAX] = {0}, f1[STATE_MAX] = {0};
    /* no samples: only the filters run (first = total = 1) */
    sampler_init(&smp, m, NULL, 20000, 1, 1, y0);
    if (fixed)
        sampler_fixed_step(&smp, h);
    double peak = 0;
    const int n = (int)(0.02 / h);
    for (int k = 0; k < n; k++) {
        double t0 = k * h, t1 = (k + 1) * h;
        y0[DOF + Y1] = sin(w * t0) / w;
        f0[DOF + Y1] = cos(w * t0);
        y1[DOF + Y1] = sin(w * t1) / w;
        f1[DOF + Y1] = cos(w * t1);
        sampler_step(&smp, t0, y0, f0, t1, y1, f1, NULL);
        if (t1 > 0.01)
            peak = fmax(peak, fabs(aa_filter_rate(&smp.aa[0], y1[DOF + Y1])));
    }
    return peak;
}

static void filter_fixed_step(void)
{
    gs_session s;
    gearbox_model m;
    if (smooth_model(&s, &m) != GS_OK)
        return;
    const double f[3] = {0.5, 1, 1.5}, tol[3] = {1e-3, 5e-3, 0.05};
    for (int i = 0; i < 3; i++) {
        const double w = f[i] * m.aa_wc;
        const double exact = 1 / sqrt(1 + pow(f[i], 2 * m.aa_order));
        double fixed = fixed_step_gain(&m, w, 1), sub = fixed_step_gain(&m, w, 0);
        char what[160];
        snprintf(what, sizeof what, "fixed-step filter map: the Butterworth gain at %.1f wc, order %d", f[i],
                 m.aa_order);
        check_rel(fixed, exact, tol[i], what);
        snprintf(what, sizeof what, "fixed-step filter map against the trapezoidal substeps at %.1f wc", f[i]);
        check_rel(fixed, sub, 3e-3 + tol[i], what);
    }
    session_free(&s);
}

void test_solver(void)
{
    stepping_order();
    filter_fixed_step();
}
