/* test_dynamics.c - the nine-DOF model against what physics demands of it:
 * energy conservation without damping, the static load path, modes seen in
 * a ring-down, the anti-aliasing filter's response, the smooth stiffness
 * against the direct sum, and the spectral lines of the kinematics. */
#include "aafilter.h"
#include "check.h"
#include "gearbox.h"
#include "integrate.h"
#include "session.h"

#include <fftw3.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <stdlib.h>

static int model_of(gs_session *s, gearbox_model *m)
{
    gs_err e;
    if (gearbox_model_build(&s->stiffness, &s->params, m, &e) != GS_OK) {
        printf("# model: %s\n", e.msg);
        return GS_ERR;
    }
    return GS_OK;
}

static void energy_conservation(void)
{
    gs_session s;
    session_init(&s);
    gearbox_model m;
    if (model_of(&s, &m) != GS_OK)
        return;
    /* conservative variant: no damping anywhere, no TE, no eccentricity,
     * constant mesh stiffness, linear contact */
    for (int i = 0; i < 3; i++)
        m.cy[i] = 0;
    m.cp = m.cs = m.cg = m.cm1 = m.cm2 = 0;
    m.ste1 = m.ste2 = m.ecc = 0;
    m.constant_stiffness = 1;
    m.contact_linear = 1;
    double y[STATE_MAX];
    gs_err e;
    check_int(gearbox_initial_state(&m, y, &e), GS_OK, "conservative model: initial state");
    /* set it vibrating: a kick to every velocity */
    for (int i = 0; i < DOF; i++)
        y[DOF + i] += 1e-3 * (i % 3 + 1) * (i == TM ? 0.1 : 1);
    const double E0 = gearbox_energy(&m, 0, y);
    double ykin[STATE_MAX];
    memcpy(ykin, y, sizeof y);
    gsl_odeiv2_system sys = {gearbox_rhs, gearbox_jacobian, gearbox_state_size(&m), &m};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-7, 1e-16, 1e-12);
    double t = 0, worst = 0, vib = 0;
    for (int i = 0; i < DOF; i++)
        vib += 0.5 * m.mass[i] * pow(1e-3 * (i % 3 + 1) * (i == TM ? 0.1 : 1), 2);
    /* 50 mesh periods at 620 Hz */
    const double T = 50 / 620.0;
    int ok = 1;
    for (int k = 1; k <= 200 && ok; k++) {
        ok = gsl_odeiv2_driver_apply(d, &t, T * k / 200, y) == GSL_SUCCESS;
        worst = fmax(worst, fabs(gearbox_energy(&m, t, y) - E0));
    }
    gsl_odeiv2_driver_free(d);
    check_true(ok, "conservative model integrates over 50 mesh periods");
    printf("# energy drift over 50 mesh periods: %.3g J of %.3g J of vibration energy\n", worst, vib);
    check_true(worst < 1e-8 * vib + 1e-15,
               "without damping the total energy stays constant to the solver tolerance (1e-8 of the vibration energy)");
    session_free(&s);
}

static double mean_of(const double *v, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += v[i];
    return s / n;
}

static int run_session(gs_session *s, double duration, double settle, signal_set *sg, run_report *r)
{
    gearbox_model m;
    if (model_of(s, &m) != GS_OK)
        return GS_ERR;
    run_config c = {SOLVER_AUTO, params_num(&s->params, P_RTOL), params_num(&s->params, P_ATOL),
                    duration, params_num(&s->params, P_FS), settle, 1e9, NULL, NULL, NULL, 0, 0, 0};
    gs_err e;
    if (gearbox_run(&m, &c, sg, r, &e) != GS_OK) {
        printf("# run: %s\n", e.msg);
        return GS_ERR;
    }
    return GS_OK;
}

static void static_load_path(void)
{
    gs_session s;
    session_init(&s);
    signal_set sg;
    run_report r;
    if (run_session(&s, 0.15, 0.05, &sg, &r) != GS_OK) {
        check_true(0, "healthy run");
        return;
    }
    gearbox_model m;
    model_of(&s, &m);
    double F1 = mean_of(sg.v[S_F1], sg.n), F2 = mean_of(sg.v[S_F2], sg.n);
    check_rel(F1, m.Tin / m.R1, 0.01, "steady run: mean F1 = Tin / R1 (1%)");
    check_rel(F2, m.Tin * m.z2 / m.z1 / m.R3, 0.01, "steady run: mean F2 = Tin (z2/z1) / R3 (1%)");
    /* the mean deflection: F = k (d - b) with a varying k, so the mean of
     * d - b is Tin/R1 times the mean of 1/k, not 1/mean(k) */
    double inv_k = 0;
    for (size_t i = 0; i < sg.n; i++)
        inv_k += 1 / sg.v[S_K1][i];
    inv_k /= sg.n;
    double d_mean = mean_of(sg.v[S_DTE1], sg.n) - m.backlash;
    printf("# mean dte1 - b = %.6g m; Tin/(R1 k_mean) = %.6g m; Tin/R1 mean(1/k) = %.6g m\n", d_mean,
           m.Tin / (m.R1 * m.k1_mean), m.Tin / m.R1 * inv_k);
    check_rel(d_mean, m.Tin / m.R1 * inv_k, 0.03, "mean dte1 - b = Tin/R1 mean(1/k1) (3%: the force varies too)");
    check_rel(mean_of(sg.v[S_RPM1], sg.n), 1240, 1e-4, "mean rpm1 = the set speed");
    check_int(sg.contact_loss[0] == 0 && sg.contact_loss[1] == 0, 1, "healthy steady run keeps both meshes in contact");
    signal_set_free(&sg);
    session_free(&s);
}

/* Amplitude spectrum (Hann, peak-scaled) of n samples at fs. */
static double *hann_spectrum(const double *x, size_t n)
{
    double *in = fftw_alloc_real(n);
    fftw_complex *out = fftw_alloc_complex(n / 2 + 1);
    fftw_plan p = fftw_plan_dft_r2c_1d((int)n, in, out, FFTW_ESTIMATE);
    double mean = mean_of(x, n), wsum = 0;
    for (size_t i = 0; i < n; i++) {
        double w = 0.5 - 0.5 * cos(2 * M_PI * i / n);
        in[i] = (x[i] - mean) * w;
        wsum += w;
    }
    fftw_execute(p);
    double *a = malloc((n / 2 + 1) * sizeof *a);
    for (size_t k = 0; k <= n / 2; k++)
        a[k] = 2 * sqrt(out[k][0] * out[k][0] + out[k][1] * out[k][1]) / wsum;
    fftw_destroy_plan(p);
    fftw_free(in);
    fftw_free(out);
    return a;
}

/* Largest amplitude within +-halfwidth Hz of f. */
static double amp_near(const double *a, size_t n, double fs, double f, double halfwidth)
{
    double best = 0;
    for (long k = (long)((f - halfwidth) * n / fs); k <= (long)((f + halfwidth) * n / fs); k++)
        if (k >= 0 && (size_t)k <= n / 2 && a[k] > best)
            best = a[k];
    return best;
}

static double median_between(const double *a, size_t n, double fs, double f0, double f1)
{
    size_t k0 = (size_t)(f0 * n / fs), k1 = (size_t)(f1 * n / fs), m = k1 - k0;
    double *v = malloc(m * sizeof *v);
    for (size_t k = 0; k < m; k++)
        v[k] = a[k0 + k];
    for (size_t i = 0; i < m; i++)
        for (size_t j = i + 1; j < m; j++)
            if (v[j] < v[i]) {
                double t = v[i];
                v[i] = v[j];
                v[j] = t;
            }
    double med = v[m / 2];
    free(v);
    return med;
}

static void ring_down(void)
{
    gs_session s;
    session_init(&s);
    gearbox_model m;
    if (model_of(&s, &m) != GS_OK)
        return;
    m.constant_stiffness = 1;
    m.contact_linear = 1;
    m.ste1 = m.ste2 = m.ecc = 0;
    m.Tin = m.Tout = 0;
    gearbox_modes md;
    gs_err e;
    check_int(gearbox_compute_modes(&m, &md, &e), GS_OK, "modes of the linear model");
    check_true(md.n_damped >= 2, "the paper session has at least two oscillatory damped modes");
    double y[STATE_MAX] = {0};
    /* free vibration from a twist between the gears */
    y[T2] = 1e-5;
    y[T4] = -1e-5;
    gsl_odeiv2_system sys = {gearbox_rhs, gearbox_jacobian, gearbox_state_size(&m), &m};
    gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_msbdf, 1e-8, 1e-14, 1e-8);
    const size_t n = 4000;
    const double fs = 20000;
    double *x = malloc(n * sizeof *x), t = 0;
    int ok = 1;
    for (size_t k = 0; k < n && ok; k++) {
        ok = gsl_odeiv2_driver_apply(d, &t, k / fs, y) == GSL_SUCCESS;
        gearbox_eval o;
        gearbox_evaluate(&m, t, y, &o);
        x[k] = o.d1 + o.d2;
    }
    gsl_odeiv2_driver_free(d);
    check_true(ok, "ring-down integrates");
    double *a = hann_spectrum(x, n);
    /* each damped mode below fs/2 shows as a local peak within 2 bins
     * (5 Hz) plus its damping's width, well above the spectrum around */
    for (int i = 0; i < md.n_damped; i++) {
        double f = md.f_damped[i];
        if (f > 0.45 * fs)
            continue;
        size_t kpk = 0;
        double best = 0;
        for (size_t k = 1; k < n / 2; k++)
            if (fabs(k * fs / n - f) < 10 + 2 * md.zeta[i] * f && a[k] > best) {
                best = a[k];
                kpk = k;
            }
        double fp = kpk * fs / n;
        double floor_ = median_between(a, n, fs, 100, 0.45 * fs);
        char what[128];
        snprintf(what, sizeof what, "ring-down peak at the damped mode %.1f Hz (zeta %.3f)", f, md.zeta[i]);
        check_abs(fp, f, 2 * fs / n + 2 * md.zeta[i] * f, what);
        snprintf(what, sizeof what, "the %.0f Hz peak stands 10x above the spectrum's median", f);
        check_true(best > 10 * floor_, what);
    }
    free(a);
    free(x);
    session_free(&s);
}

static void filter_response(void)
{
    /* a sine velocity v = sin(w t)/w: the filtered acceleration has the
     * Butterworth magnitude 1/sqrt(1 + (w/wc)^(2n)) */
    const double wc = 2 * M_PI * 6000;
    const int orders[] = {8, 3};
    for (int oi = 0; oi < 2; oi++) {
        int n = orders[oi];
        const double ratios[] = {0.1, 0.5, 1.0, 1.5};
        for (int ri = 0; ri < 4; ri++) {
            double w = ratios[ri] * wc;
            aa_filter f;
            aa_filter_init(&f, n, wc, 0);
            double h = 2e-6, t = 0, peak = 0;
            int steps = (int)(40 * 2 * M_PI / w / h);
            for (int k = 0; k < steps; k++) {
                double t1 = t + h;
                aa_filter_step(&f, h, sin(w * t) / w, cos(w * t), sin(w * t1) / w, cos(w * t1));
                t = t1;
                if (k > steps / 2)
                    peak = fmax(peak, fabs(aa_filter_rate(&f, sin(w * t) / w)));
            }
            char what[128];
            snprintf(what, sizeof what, "Butterworth order %d at %.1f wc: gain", n, ratios[ri]);
            check_rel(peak, 1 / sqrt(1 + pow(ratios[ri], 2 * n)), 2e-3, what);
        }
    }
}

static void smooth_stiffness(void)
{
    gs_params p;
    params_defaults(&p);
    gearbox_geom g;
    gs_err e;
    gearbox_geom_from_params(&p, &g, &e);
    const double eccs[] = {0, 100e-6};
    for (int i = 0; i < 2; i++) {
        mesh_eval me;
        check_int(mesh_eval_build(&me, &g.stage[0], eccs[i], 0, 256, 1, &e), GS_OK, "mesh_eval builds");
        double worst = 0;
        int same_pairs = 1;
        for (int k = 0; k < 3000; k++) {
            double beta = 2 * M_PI * (k + 0.37) / 3000;
            pair_geom q = g.stage[0];
            pair_geom_init(&q, &g.gear[0], &g.gear[1], g.stage[0].a + eccs[i] * cos(beta), &e);
            int np1, np2;
            double kd = mesh_stiffness_direct(&g.stage[0], &q, beta, 1, &np1);
            double ks = mesh_eval_at(&me, beta, &np2);
            same_pairs &= np1 == np2;
            worst = fmax(worst, fabs(ks - kd) / kd);
        }
        char what[128];
        /* the spline in s is good to ~1e-8; the quadratic in the centre
         * distance leaves a third-order term, ~1e-6 at 100 um: both far
         * below the 1e-2 modulation the eccentricity itself causes */
        snprintf(what, sizeof what, "e = %g um: spline stiffness within 1e-5 of the direct sum (observed %.2g)",
                 eccs[i] * 1e6, worst);
        check_true(worst < 1e-5, what);
        snprintf(what, sizeof what, "e = %g um: same pairs in contact as the direct sum", eccs[i] * 1e6);
        check_true(same_pairs, what);
        mesh_eval_free(&me);
    }
}

static void kinematic_lines(void)
{
    /* the ay1 spectrum of a healthy run is made of mesh-harmonic lines;
     * with ecc = 100 um sidebands at fm1 +- fr1 rise clearly above the
     * healthy spectrum there */
    double side[2][2], line[2];
    for (int c = 0; c < 2; c++) {
        gs_session s;
        session_init(&s);
        s.params.v[P_ECC].num = c ? 100e-6 : 0;
        signal_set sg;
        run_report r;
        if (run_session(&s, 0.45, 0.05, &sg, &r) != GS_OK) {
            check_true(0, "kinematics run");
            return;
        }
        double *a = hann_spectrum(sg.v[S_AY1], sg.n);
        double fr1 = 1240 / 60.0, fm1 = 30 * fr1;
        line[c] = amp_near(a, sg.n, sg.fs, fm1, 3);
        side[c][0] = amp_near(a, sg.n, sg.fs, fm1 - fr1, 3);
        side[c][1] = amp_near(a, sg.n, sg.fs, fm1 + fr1, 3);
        printf("# ecc %s: ay1 at fm1 %.4g, fm1-fr1 %.4g, fm1+fr1 %.4g m/s^2\n", c ? "100 um" : "0",
               line[c], side[c][0], side[c][1]);
        free(a);
        signal_set_free(&sg);
        session_free(&s);
    }
    check_true(line[0] > 30 * fmax(side[0][0], side[0][1]),
               "healthy: nothing at fm1 +- fr1 within 1/30 of the fm1 line (window leakage floor)");
    check_true(side[1][0] > 10 * side[0][0] && side[1][1] > 10 * side[0][1],
               "ecc 100 um: both sidebands fm1 +- fr1 rise 10x above the healthy spectrum");
}

/* The hand-written Jacobian against forward differences of the
 * right-hand side, at states off the equilibrium, eccentric, in both drive
 * modes.  Tolerance 2e-3 relative (entries above 1e-3): forward differences
 * of steps 1e-7 of a state's size carry rounding of eps |f| / (h |entry|),
 * up to ~1e-3 on the smaller entries (observed 6e-4); a missing or wrong
 * term shows as an error of order 1. */
static void jacobian(void)
{
    for (int drive = 0; drive < 2; drive++) {
        gs_session s;
        session_init(&s);
        s.params.v[P_ECC].num = 100e-6;
        s.params.v[P_DRIVE].num = drive;
        gearbox_model m;
        if (model_of(&s, &m) != GS_OK)
            return;
        double y[STATE_MAX];
        gs_err e;
        gearbox_initial_state(&m, y, &e);
        for (int i = 0; i < 2 * DOF; i++)
            y[i] *= 1.01;
        y[DOF + T1] += 1e-3;
        double A[4 * DOF * DOF], B[4 * DOF * DOF], fa[2 * DOF], fb[2 * DOF], worst = 0;
        for (double t = 0.001; t < 0.003; t += 0.00037) {
            gearbox_jacobian(t, y, A, fa, &m);
            gearbox_jacobian_fd(t, y, B, fb, &m);
            for (int i = 0; i < 4 * DOF * DOF; i++) {
                double err = fabs(A[i] - B[i]);
                if (err > 1e-3)
                    worst = fmax(worst, err / fabs(B[i]));
            }
        }
        char what[128];
        snprintf(what, sizeof what, "drive %s: the Jacobian by hand equals the difference one (worst %.2g)",
                 drive ? "speed" : "torque", worst);
        check_true(worst < 2e-3, what);
        session_free(&s);
    }
}

void test_dynamics(void)
{
    jacobian();
    filter_response();
    smooth_stiffness();
    energy_conservation();
    static_load_path();
    ring_down();
    kinematic_lines();
}
