/* integrate_sample.c - the samples of a run and the anti-aliasing filters
 * through every step (see integrate_step.h). */
#include "integrate_step.h"

#include <math.h>
#include <string.h>


/* o: the model's evaluation at (t, y) if the caller has it, or NULL */
static void record(run_sampler *s, double t, const double *y, const gearbox_eval *known)
{
    const gearbox_model *m = s->m;
    signal_set *out = s->out;
    gearbox_eval o;
    if (known)
        o = *known;
    else
        gearbox_evaluate(m, t, y, &o);
    size_t k = out->n++;
    out->v[S_T][k] = t;
    out->v[S_RPM1][k] = o.omega1 * 60 / (2 * PI);
    for (int i = 0; i < 3; i++) {
        out->v[S_Y1 + i][k] = y[Y1 + i];
        out->v[S_VY1 + i][k] = y[DOF + Y1 + i];
        out->v[S_AY1_RAW + i][k] = o.acc[Y1 + i];
        out->v[S_AY1 + i][k] = aa_filter_rate(&s->aa[i], y[DOF + Y1 + i]);
    }
    for (int i = 0; i < 4; i++)
        out->v[S_TH1 + i][k] = y[T1 + i];
    out->v[S_DTE1][k] = o.d1;
    out->v[S_DTE2][k] = o.d2;
    out->v[S_F1][k] = o.F1;
    out->v[S_F2][k] = o.F2;
    out->v[S_K1][k] = o.k1;
    out->v[S_K2][k] = o.k2;
    s->apart[0] += o.contact1 != 1;
    s->apart[1] += o.contact2 != 1;
}

void sampler_init(run_sampler *s, const gearbox_model *m, signal_set *out, double fs, size_t first,
                  size_t total, const double *y)
{
    memset(s, 0, sizeof *s);
    s->m = m;
    s->out = out;
    s->fs = fs;
    s->first = first;
    s->total = total;
    s->next = 1;
    s->dim = gearbox_state_size(m);
    for (int i = 0; i < 3; i++)
        aa_filter_init(&s->aa[i], m->aa_order, m->aa_wc, y[DOF + Y1 + i]);
    if (first == 0)
        record(s, 0, y, NULL);
}

/* The filter's states as one vector: x, xd of every section, then the
 * first-order section of odd orders. */
static int filter_get(const aa_filter *f, double *x)
{
    int n = 0;
    for (int k = 0; k < f->nsec; k++) {
        x[n++] = f->x[k];
        x[n++] = f->xd[k];
    }
    if (f->order % 2)
        x[n++] = f->first;
    return n;
}

static void filter_put(aa_filter *f, const double *x)
{
    int n = 0;
    for (int k = 0; k < f->nsec; k++) {
        f->x[k] = x[n++];
        f->xd[k] = x[n++];
    }
    if (f->order % 2)
        f->first = x[n++];
}

/* The filter's derivative x' = A x + B u. */
static void filter_rate(const aa_filter *f, const double *x, double u, double *dx)
{
    const double wc = f->wc, w2 = wc * wc;
    double in = u;
    int n = 0;
    for (int k = 0; k < f->nsec; k++) {
        dx[n] = x[n + 1];
        dx[n + 1] = w2 * (in - x[n]) - 2 * f->zeta[k] * wc * x[n + 1];
        in = x[n];
        n += 2;
    }
    if (f->order % 2)
        dx[n] = wc * (in - x[n]);
}

/* The Hermite basis on [0, 1]: u(t) = sum b_k(t) p_k with p = (u0, h du0,
 * u1, h du1). */
static void hermite(double t, double b[4])
{
    double t2 = t * t, t3 = t2 * t;
    b[0] = 2 * t3 - 3 * t2 + 1;
    b[1] = t3 - 2 * t2 + t;
    b[2] = -2 * t3 + 3 * t2;
    b[3] = t3 - t2;
}

/* One linear response over [0, h] by classical Runge-Kutta with n substeps:
 * from the state x with the input sum_k b_k(t/h) p_k. */
static void filter_response(const aa_filter *f, int nx, double h, int n, double *x, const double p[4])
{
    const double dt = h / n;
    double k1[2 * AA_SECTIONS_MAX + 1], k2[2 * AA_SECTIONS_MAX + 1], k3[2 * AA_SECTIONS_MAX + 1],
        k4[2 * AA_SECTIONS_MAX + 1], xt[2 * AA_SECTIONS_MAX + 1], b[4];
    for (int i = 0; i < n; i++) {
        double u[3];
        for (int j = 0; j < 3; j++) {
            hermite((i + 0.5 * j) / n, b);
            u[j] = b[0] * p[0] + b[1] * p[1] + b[2] * p[2] + b[3] * p[3];
        }
        filter_rate(f, x, u[0], k1);
        for (int j = 0; j < nx; j++)
            xt[j] = x[j] + 0.5 * dt * k1[j];
        filter_rate(f, xt, u[1], k2);
        for (int j = 0; j < nx; j++)
            xt[j] = x[j] + 0.5 * dt * k2[j];
        filter_rate(f, xt, u[1], k3);
        for (int j = 0; j < nx; j++)
            xt[j] = x[j] + dt * k3[j];
        filter_rate(f, xt, u[2], k4);
        for (int j = 0; j < nx; j++)
            x[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
}

void sampler_fixed_step(run_sampler *s, double h)
{
    /* x(h) = phi x(0) + gam p, found column by column from the linear
     * responses (RK4 with 400 substeps: exact to ~1e-12 for h wc <= 2) */
    const aa_filter *f = &s->aa[0];
    double x[2 * AA_SECTIONS_MAX + 1];
    const double zero[4] = {0, 0, 0, 0};
    s->nx = filter_get(f, x);
    for (int j = 0; j < s->nx; j++) {
        memset(x, 0, sizeof x);
        x[j] = 1;
        filter_response(f, s->nx, h, 400, x, zero);
        for (int i = 0; i < s->nx; i++)
            s->phi[i][j] = x[i];
    }
    /* the sections are a cascade: a state depends on its own section's and
     * the earlier ones' (phi is block lower triangular) */
    for (int i = 0; i < s->nx; i++) {
        s->ncol[i] = 0;
        for (int j = 0; j < s->nx; j++)
            if (s->phi[i][j] != 0)
                s->ncol[i] = j + 1;
    }
    for (int k = 0; k < 4; k++) {
        double p[4] = {0, 0, 0, 0};
        p[k] = 1;
        memset(x, 0, sizeof x);
        filter_response(f, s->nx, h, 400, x, p);
        for (int i = 0; i < s->nx; i++)
            s->gam[i][k] = x[i];
    }
    s->h_fixed = h;
}

/* The filters over one whole step of h_fixed. */
static void filters_fixed(run_sampler *s, double h, const double *y0, const double *f0, const double *y1,
                          const double *f1)
{
    for (int i = 0; i < 3; i++) {
        const size_t j = DOF + Y1 + i;
        const double p[4] = {y0[j], h * f0[j], y1[j], h * f1[j]};
        double x[2 * AA_SECTIONS_MAX + 1], xn[2 * AA_SECTIONS_MAX + 1];
        filter_get(&s->aa[i], x);
        for (int a = 0; a < s->nx; a++) {
            double v = s->gam[a][0] * p[0] + s->gam[a][1] * p[1] + s->gam[a][2] * p[2] + s->gam[a][3] * p[3];
            for (int b = 0; b < s->ncol[a]; b++)
                v += s->phi[a][b] * x[b];
            xn[a] = v;
        }
        filter_put(&s->aa[i], xn);
    }
}

size_t sampler_step(run_sampler *s, double t0, const double *y0, const double *f0, double t1,
                    const double *y1, const double *f1, const gearbox_eval *o1)
{
    const double hs = t1 - t0;
    size_t passed = 0;
    if (s->h_fixed > 0 && fabs(hs - s->h_fixed) <= 1e-9 * s->h_fixed &&
        !(s->next < s->total && s->next / s->fs < t1)) {
        /* a fixed step that ends on a sample or short of it */
        filters_fixed(s, hs, y0, f0, y1, f1);
        if (s->next < s->total && s->next / s->fs <= t1) {
            if (s->next >= s->first)
                record(s, t1, y1, o1);
            s->next++;
            passed++;
        }
        return passed;
    }
    /* the samples this step passed, and the filters through them */
    double tf = t0, vf[3], af[3];
    for (int i = 0; i < 3; i++) {
        vf[i] = y0[DOF + Y1 + i];
        af[i] = f0[DOF + Y1 + i];
    }
    while (s->next < s->total && s->next / s->fs <= t1) {
        const double ts = s->next / s->fs, u = (ts - t0) / hs;
        const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
        const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
        const double g0 = 6 * u * (u - 1) / hs, g10 = (1 - u) * (1 - 3 * u), g11 = u * (3 * u - 2);
        double ys[STATE_MAX];
        for (size_t i = 0; i < s->dim; i++)
            ys[i] = h00 * y0[i] + h10 * hs * f0[i] + h01 * y1[i] + h11 * hs * f1[i];
        for (int i = 0; i < 3; i++) {
            const size_t j = DOF + Y1 + i;
            double a_s = g0 * (y0[j] - y1[j]) + g10 * f0[j] + g11 * f1[j];
            if (ts > tf)
                aa_filter_step(&s->aa[i], ts - tf, vf[i], af[i], ys[j], a_s);
            vf[i] = ys[j];
            af[i] = a_s;
        }
        tf = ts;
        if (s->next >= s->first)
            record(s, ts, ys, NULL);
        s->next++;
        passed++;
    }
    if (t1 > tf)
        for (int i = 0; i < 3; i++)
            aa_filter_step(&s->aa[i], t1 - tf, vf[i], af[i], y1[DOF + Y1 + i], f1[DOF + Y1 + i]);
    return passed;
}
