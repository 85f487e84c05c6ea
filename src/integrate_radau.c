/* integrate_radau.c - the solver made for this model: fixed-step Radau IIA
 * of order 5 (three stages, L-stable, stiffly accurate) on a step grid that
 * lands on every output sample, with the model's discontinuities stepped
 * to, not across (see integrate_step.h and docs/model.md).
 *
 * The collocation system is written for the second-order form q' = v,
 * v' = a(t, q, v): with the stage velocities V_i = v0 + Z_i the stage
 * positions are Q_i = q0 + h c_i v0 + h sum_j a_ij Z_j, so the unknowns are
 * the 27 stage increments Z of the velocities (not 54).  Simplified Newton
 * with the Jacobians Jq = da/dq, Jv = da/dv of the step's start, and the
 * standard transformation of A to its eigenvalues (Hairer & Wanner, Solving
 * ODEs II, IV.8): one real 9 x 9 system I - h g Jv - (h g)^2 Jq and one
 * complex I - h l Jv - (h l)^2 Jq instead of one 27 x 27.  The
 * factorisations are kept while h and the Jacobian stay: the Jacobian is
 * taken afresh after every jump or contact change, or when Newton slows.
 *
 * Discontinuities: a step ends short of each predicted stiffness jump
 * (0.1 us, then 10 ps), an explicit Euler hop of ~20 ps crosses it, and a
 * ladder of short steps (20 ns growing x4 up to the grid) resolves the
 * 50 - 200 ns lateral velocity transient it starts.  A contact change
 * (d = +-b, or the force clamp) or an unpredicted jump inside a step is
 * located on the step's collocation polynomial by bisection and the step
 * redone to land on it, then hopped and laddered the same way. */
#include "integrate_step.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>

#define NEWTON_MAX 10
#define HOP 2e-11
#define LADDER_FIRST 2e-8
#define LADDER_GROWTH 4

typedef double complex cplx;

typedef struct radau {
    stepper base;
    const gearbox_model *m;
    double rate;              /* grid points per second: spp fs */
    long k_next;              /* the next grid point */
    double tol;               /* Newton's tolerance on the stage velocities, weighed */
    double wt[DOF];           /* weights: displacement on the line of action per m/s */
    /* the method */
    double A[3][3], c[3];
    double lam1;              /* the real eigenvalue of A */
    cplx lam2;                /* the complex one (its conjugate is the third) */
    cplx T[3][3], Ti[3][3];   /* A = T diag(lam) Ti */
    /* the Jacobian and the factorisations */
    int have_jac;
    double Jq[DOF][DOF], Jv[DOF][DOF];
    double h_lu;
    double LR[DOF][DOF];
    int pR[DOF];
    cplx LC[DOF][DOF];
    int pC[DOF];
    /* the last step's stage velocities, for the next step's first guess */
    int have_prev;
    double h_prev, Vprev[3][DOF], v0prev[DOF];
    /* discontinuities */
    int hop_pending;          /* a contact change right ahead: hop it */
    double ladder;            /* the next ladder step, 0 when on the grid */
    /* the last step's collocation polynomial (positions and velocities at
     * 0, c1, c2, 1 of the step) and its end's state of the discontinuities */
    double P[4][STATE_MAX];
    double h_last;            /* its step; 0 after a hop */
    double D0[4], D1[4];      /* the Lagrange basis' slopes at 0 and 1 */
} radau;

/* ---- small dense LU with partial pivoting ---- */

/* One LU with partial pivoting and its solve for each element type: the
 * real system and the complex one of the transformed Radau matrix.  The
 * diagonal keeps its inverse, so that a solve multiplies; MAG is the size
 * a pivot is chosen by (|x|, or |re| + |im|: no sqrt). */
#define DENSE_LU(T, MAG, lu, solve)                                             \
    static int lu(T a[DOF][DOF], int p[DOF])                                    \
    {                                                                           \
        for (int k = 0; k < DOF; k++) {                                         \
            int piv = k;                                                        \
            for (int i = k + 1; i < DOF; i++)                                   \
                if (MAG(a[i][k]) > MAG(a[piv][k]))                              \
                    piv = i;                                                    \
            p[k] = piv;                                                         \
            if (a[piv][k] == 0)                                                 \
                return -1;                                                      \
            if (piv != k)                                                       \
                for (int j = 0; j < DOF; j++) {                                 \
                    T t = a[k][j];                                              \
                    a[k][j] = a[piv][j];                                        \
                    a[piv][j] = t;                                              \
                }                                                               \
            const T inv = 1 / a[k][k];                                          \
            for (int i = k + 1; i < DOF; i++) {                                 \
                T f = a[i][k] *= inv;                                           \
                if (f != 0)                                                     \
                    for (int j = k + 1; j < DOF; j++)                           \
                        a[i][j] -= f * a[k][j];                                 \
            }                                                                   \
        }                                                                       \
        for (int k = 0; k < DOF; k++)                                           \
            a[k][k] = 1 / a[k][k];                                              \
        return 0;                                                               \
    }                                                                           \
    static void solve(T a[DOF][DOF], const int p[DOF], T b[DOF])                \
    {                                                                           \
        for (int k = 0; k < DOF; k++) {                                         \
            T t = b[k];                                                         \
            b[k] = b[p[k]];                                                     \
            b[p[k]] = t;                                                        \
            for (int i = k + 1; i < DOF; i++)                                   \
                b[i] -= a[i][k] * b[k];                                         \
        }                                                                       \
        for (int k = DOF - 1; k >= 0; k--) {                                    \
            T s = b[k];                                                         \
            for (int j = k + 1; j < DOF; j++)                                   \
                s -= a[k][j] * b[j];                                            \
            b[k] = s * a[k][k];                                                 \
        }                                                                       \
    }

#define MAG_REAL(x) fabs(x)
#define MAG_CPLX(x) (fabs(creal(x)) + fabs(cimag(x)))
DENSE_LU(double, MAG_REAL, lu_real, solve_real)
DENSE_LU(cplx, MAG_CPLX, lu_cplx, solve_cplx)

/* ---- the method ---- */

static int radau_tableau(radau *s)
{
    const double r6 = sqrt(6.0);
    const double A[3][3] = {{(88 - 7 * r6) / 360, (296 - 169 * r6) / 1800, (-2 + 3 * r6) / 225},
                            {(296 + 169 * r6) / 1800, (88 + 7 * r6) / 360, (-2 - 3 * r6) / 225},
                            {(16 - r6) / 36, (16 + r6) / 36, 1.0 / 9}};
    memcpy(s->A, A, sizeof A);
    s->c[0] = (4 - r6) / 10;
    s->c[1] = (4 + r6) / 10;
    s->c[2] = 1;
    /* A's eigenvalues and vectors: one real, one conjugate pair */
    double data[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            data[3 * i + j] = A[i][j];
    gsl_matrix_view mv = gsl_matrix_view_array(data, 3, 3);
    gsl_vector_complex *ev = gsl_vector_complex_alloc(3);
    gsl_matrix_complex *V = gsl_matrix_complex_alloc(3, 3);
    gsl_eigen_nonsymmv_workspace *w = gsl_eigen_nonsymmv_alloc(3);
    int rc = ev && V && w ? gsl_eigen_nonsymmv(&mv.matrix, ev, V, w) : GSL_ENOMEM;
    int real = -1, pos = -1;
    for (int k = 0; rc == GSL_SUCCESS && k < 3; k++) {
        gsl_complex z = gsl_vector_complex_get(ev, k);
        if (fabs(GSL_IMAG(z)) < 1e-12)
            real = k;
        else if (GSL_IMAG(z) > 0)
            pos = k;
    }
    if (rc == GSL_SUCCESS && real >= 0 && pos >= 0) {
        gsl_complex zr = gsl_vector_complex_get(ev, real);
        s->lam1 = GSL_REAL(zr);
        gsl_complex z = gsl_vector_complex_get(ev, pos);
        s->lam2 = GSL_REAL(z) + I * GSL_IMAG(z);
        for (int i = 0; i < 3; i++) {
            gsl_complex a = gsl_matrix_complex_get(V, i, real), b = gsl_matrix_complex_get(V, i, pos);
            s->T[i][0] = GSL_REAL(a);    /* the real eigenvector, real */
            s->T[i][1] = GSL_REAL(b) + I * GSL_IMAG(b);
            s->T[i][2] = conj(s->T[i][1]);
        }
        /* Ti = T^-1 by the adjugate */
        cplx (*T)[3] = s->T;
        cplx det = T[0][0] * (T[1][1] * T[2][2] - T[1][2] * T[2][1]) -
                   T[0][1] * (T[1][0] * T[2][2] - T[1][2] * T[2][0]) +
                   T[0][2] * (T[1][0] * T[2][1] - T[1][1] * T[2][0]);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
                s->Ti[i][j] = (T[i1][j1] * T[i2][j2] - T[i1][j2] * T[i2][j1]) / det;
            }
    } else if (rc == GSL_SUCCESS) {
        rc = GSL_FAILURE;
    }
    gsl_vector_complex_free(ev);
    gsl_matrix_complex_free(V);
    if (w)
        gsl_eigen_nonsymmv_free(w);
    return rc;
}

static stepper *radau_alloc(const stepper_type *type, const gearbox_model *m, const run_config *c, gs_err *e)
{
    radau *s = calloc(1, sizeof *s);
    if (!s) {
        gs_fail(e, "out of memory for the %s solver", type->name);
        return NULL;
    }
    s->base.type = type;
    s->m = m;
    /* the accuracy it trades for speed, from rtol: one step per sample at
     * rtol >= 1e-5 (about 1.5x faster; ay1 8e-4 from the reference
     * healthy, 3e-2 at 100 um: docs/model.md), two below */
    int spp = c->steps_per_sample;
    if (spp <= 0)
        spp = c->rtol >= 1e-5 ? 1 : 2;
    s->rate = spp * c->fs;
    s->base.h = 1 / s->rate;
    s->k_next = 1;
    /* a velocity error dv shows as dv / (pi fs) of displacement in the
     * output band (as the GSL steppers' error weights); angles weigh by
     * their base radius */
    const double radius[DOF] = {1, 1, 1, m->R1, m->R1, m->R2, m->R3, m->R4, m->R4};
    for (int i = 0; i < DOF; i++)
        s->wt[i] = radius[i] / (PI * c->fs);
    s->tol = c->newton_tol > 0 ? c->newton_tol : 1e-14;
    const double nodes[4] = {0, (4 - sqrt(6.0)) / 10, (4 + sqrt(6.0)) / 10, 1};
    for (int k = 0; k < 4; k++) {
        double den = 1;
        for (int j = 0; j < 4; j++)
            if (j != k)
                den *= nodes[k] - nodes[j];
        for (int e01 = 0; e01 < 2; e01++) {
            double x = e01, sum = 0;
            for (int mm = 0; mm < 4; mm++) {
                if (mm == k)
                    continue;
                double p = 1;
                for (int j = 0; j < 4; j++)
                    if (j != k && j != mm)
                        p *= x - nodes[j];
                sum += p;
            }
            (e01 ? s->D1 : s->D0)[k] = sum / den;
        }
    }
    if (radau_tableau(s) != GSL_SUCCESS) {
        free(s);
        gs_fail(e, "the %s solver's tableau has no eigen-decomposition", type->name);
        return NULL;
    }
    return &s->base;
}

static void radau_free(stepper *b)
{
    free(b);
}

/* The Jacobians of the accelerations at (t, y). */
static void jacobian(radau *s, double t, const double *y)
{
    double J[STATE_MAX * STATE_MAX], dfdt[STATE_MAX];
    const int n = 2 * DOF;
    gearbox_jacobian(t, y, J, dfdt, (void *)s->m);
    for (int i = 0; i < DOF; i++)
        for (int j = 0; j < DOF; j++) {
            s->Jq[i][j] = J[(DOF + i) * n + j];
            s->Jv[i][j] = J[(DOF + i) * n + DOF + j];
        }
    s->have_jac = 1;
    s->h_lu = 0;
}

static int factorise(radau *s, double h)
{
    const double g = h * s->lam1;
    const cplx l = h * s->lam2;
    for (int i = 0; i < DOF; i++)
        for (int j = 0; j < DOF; j++) {
            double id = i == j;
            s->LR[i][j] = id - g * s->Jv[i][j] - g * g * s->Jq[i][j];
            s->LC[i][j] = id - l * s->Jv[i][j] - l * l * s->Jq[i][j];
        }
    if (lu_real(s->LR, s->pR) || lu_cplx(s->LC, s->pC))
        return -1;
    s->h_lu = h;
    return 0;
}

static int key_of(const gearbox_model *m, const gearbox_eval *o)
{
    int mode[2];
    run_contact_modes(m, o, mode);
    return ((mode[0] + 2) * 5 + mode[1] + 2) * 64 + o->pairs1 * 8 + o->pairs2;
}

/* One Radau IIA step of h from (t, y): the new state in yn, the
 * collocation polynomial's nodes in s->P, the discontinuities' key at the
 * end in *key.  Returns GSL_SUCCESS, or GSL_EMAXITER when Newton does not
 * converge even with a fresh Jacobian. */
static int radau_step(radau *s, double t, const double *y, double h, double *yn, int *key)
{
    const gearbox_model *m = s->m;
    const double *q0 = y, *v0 = y + DOF;
    double Z[3][DOF];
    /* first guess: the last step's velocity polynomial extrapolated */
    if (s->have_prev) {
        for (int i = 0; i < 3; i++) {
            const double x = 1 + s->c[i] * h / s->h_prev;   /* in the last step's units */
            /* Lagrange on 0, c1, c2, 1 */
            const double n0 = 0, n1 = s->c[0], n2 = s->c[1], n3 = 1;
            const double l0 = (x - n1) * (x - n2) * (x - n3) / ((n0 - n1) * (n0 - n2) * (n0 - n3));
            const double l1 = (x - n0) * (x - n2) * (x - n3) / ((n1 - n0) * (n1 - n2) * (n1 - n3));
            const double l2 = (x - n0) * (x - n1) * (x - n3) / ((n2 - n0) * (n2 - n1) * (n2 - n3));
            const double l3 = (x - n0) * (x - n1) * (x - n2) / ((n3 - n0) * (n3 - n1) * (n3 - n2));
            for (int d = 0; d < DOF; d++)
                Z[i][d] = l0 * s->v0prev[d] + l1 * s->Vprev[0][d] + l2 * s->Vprev[1][d] +
                          l3 * s->Vprev[2][d] - v0[d];
        }
    } else {
        memset(Z, 0, sizeof Z);
    }
    int fresh = 0;
    if (!s->have_jac) {
        jacobian(s, t, y);
        fresh = 1;
    }
    for (int attempt = 0; attempt < 2; attempt++) {
        if (fabs(s->h_lu - h) > 1e-9 * h && factorise(s, h))   /* (the grid's steps differ in their last bits) */
            return GSL_ESING;
        double prev = 0, theta = 0;
        int converged = 0, last_key = 0;
        for (int it = 0; it < NEWTON_MAX; it++) {
            double F[3][DOF];
            for (int i = 0; i < 3; i++) {
                double ys[STATE_MAX];
                for (int d = 0; d < DOF; d++) {
                    double az = s->A[i][0] * Z[0][d] + s->A[i][1] * Z[1][d] + s->A[i][2] * Z[2][d];
                    ys[d] = q0[d] + h * (s->c[i] * v0[d] + az);
                    ys[DOF + d] = v0[d] + Z[i][d];
                }
                gearbox_eval o;
                gearbox_evaluate(m, t + s->c[i] * h, ys, &o);
                memcpy(F[i], o.acc, sizeof F[i]);
                if (m->drive_speed)
                    F[i][TM] = 0;
                if (i == 2)
                    last_key = key_of(m, &o);
            }
            /* the residual, transformed */
            double w1[DOF];
            cplx w2[DOF];
            for (int d = 0; d < DOF; d++) {
                double R[3];
                for (int i = 0; i < 3; i++)
                    R[i] = -Z[i][d] + h * (s->A[i][0] * F[0][d] + s->A[i][1] * F[1][d] + s->A[i][2] * F[2][d]);
                w1[d] = creal(s->Ti[0][0] * R[0] + s->Ti[0][1] * R[1] + s->Ti[0][2] * R[2]);
                w2[d] = s->Ti[1][0] * R[0] + s->Ti[1][1] * R[1] + s->Ti[1][2] * R[2];
            }
            solve_real(s->LR, s->pR, w1);
            solve_cplx(s->LC, s->pC, w2);
            double norm = 0;
            for (int i = 0; i < 3; i++)
                for (int d = 0; d < DOF; d++) {
                    double dz = creal(s->T[i][0]) * w1[d] + 2 * creal(s->T[i][1] * w2[d]);
                    Z[i][d] += dz;
                    double a = fabs(dz) * s->wt[d];
                    if (a > norm)
                        norm = a;
                }
            if (it > 0) {
                theta = norm / prev;
                if (theta >= 1 && it > 1)
                    break;                          /* diverging */
                if (norm * theta / (1 - theta) < s->tol || norm < s->tol) {
                    converged = 1;
                    break;
                }
            } else if (norm < 0.1 * s->tol) {
                converged = 1;
                break;
            }
            prev = norm;
        }
        if (converged) {
            for (int d = 0; d < DOF; d++) {
                s->P[0][d] = q0[d];
                s->P[0][DOF + d] = v0[d];
                for (int i = 0; i < 3; i++) {
                    double az = s->A[i][0] * Z[0][d] + s->A[i][1] * Z[1][d] + s->A[i][2] * Z[2][d];
                    s->P[i + 1][d] = q0[d] + h * (s->c[i] * v0[d] + az);
                    s->P[i + 1][DOF + d] = v0[d] + Z[i][d];
                    s->Vprev[i][d] = v0[d] + Z[i][d];
                }
                s->v0prev[d] = v0[d];
            }
            memcpy(yn, s->P[3], 2 * DOF * sizeof *yn);
            s->h_last = h;
            s->h_prev = h;
            s->have_prev = 1;
            *key = last_key;
            return GSL_SUCCESS;
        }
        if (fresh)
            break;
        jacobian(s, t, y);                          /* slow: try a fresh Jacobian */
        fresh = 1;
        memset(Z, 0, sizeof Z);
    }
    return GSL_EMAXITER;
}

/* The state at tau (0 .. 1) of the last step on its collocation polynomial. */
static void dense(const radau *s, double tau, double *y)
{
    const double n0 = 0, n1 = s->c[0], n2 = s->c[1], n3 = 1, x = tau;
    const double l0 = (x - n1) * (x - n2) * (x - n3) / ((n0 - n1) * (n0 - n2) * (n0 - n3));
    const double l1 = (x - n0) * (x - n2) * (x - n3) / ((n1 - n0) * (n1 - n2) * (n1 - n3));
    const double l2 = (x - n0) * (x - n1) * (x - n3) / ((n2 - n0) * (n2 - n1) * (n2 - n3));
    const double l3 = (x - n0) * (x - n1) * (x - n2) / ((n3 - n0) * (n3 - n1) * (n3 - n2));
    for (int d = 0; d < 2 * DOF; d++)
        y[d] = l0 * s->P[0][d] + l1 * s->P[1][d] + l2 * s->P[2][d] + l3 * s->P[3][d];
}

/* A continuous function that changes sign where the contact mode of one
 * mesh goes from a to b (1 drive, 2 drive clamped, 0 apart, -1 back, -2
 * back clamped); 0 when there is none (a pair entering, or two changes). */
static int event_fn(const gearbox_model *m, int key0, int key1, const gearbox_eval *o, double *g)
{
    const int a1 = key0 / 64 / 5 - 2, a2 = key0 / 64 % 5 - 2, b1 = key1 / 64 / 5 - 2, b2 = key1 / 64 % 5 - 2;
    int a, b, mesh;
    if (a1 != b1 && a2 == b2) {
        a = a1, b = b1, mesh = 0;
    } else if (a2 != b2 && a1 == b1) {
        a = a2, b = b2, mesh = 1;
    } else {
        return 0;
    }
    const double k = mesh ? o->k2 : o->k1, c = mesh ? m->cm2 : m->cm1, bl = m->backlash;
    const double d = mesh ? o->d2 : o->d1, dd = mesh ? o->dd2 : o->dd1;
    if (a > 0 && b > 0)
        *g = k * (d - bl) + c * dd;
    else if (a < 0 && b < 0)
        *g = k * (d + bl) + c * dd;
    else if (a >= 0 && b >= 0)
        *g = d - bl;
    else if (a <= 0 && b <= 0)
        *g = d + bl;
    else
        return 0;
    return 1;
}

/* Where in the last step (t, h) the discontinuities' key first leaves
 * key0 (key1 at the end): the last tau found still at key0, to ~1e-13 s.
 * Regula falsi (Illinois) on the contact's own function where there is
 * one, bisection on the key otherwise. */
static double locate(const radau *s, double t, double h, int key0, int key1)
{
    const gearbox_model *m = s->m;
    double lo = 0, hi = 1, glo = 0, ghi = 0, ym[STATE_MAX];
    gearbox_eval o;
    int falsi = 0, side = 0;
    gearbox_evaluate(m, t, s->P[0], &o);
    if (event_fn(m, key0, key1, &o, &glo)) {
        gearbox_evaluate(m, t + h, s->P[3], &o);
        falsi = event_fn(m, key0, key1, &o, &ghi) && glo * ghi < 0;
    }
    for (int it = 0; (hi - lo) * h > 1e-13 && it < 60; it++) {
        double mid = 0.5 * (lo + hi);
        if (falsi && it < 12) {
            mid = lo + (hi - lo) * glo / (glo - ghi);
            /* keep clear of the ends, where falsi would crawl */
            const double edge = 1e-3 * (hi - lo);
            mid = fmin(fmax(mid, lo + edge), hi - edge);
        }
        dense(s, mid, ym);
        gearbox_evaluate(m, t + mid * h, ym, &o);
        double g = 0;
        const int still = key_of(m, &o) == key0;
        if (falsi && !event_fn(m, key0, key1, &o, &g))
            falsi = 0;
        if (still) {
            lo = mid;
            glo = g;
            if (side == -1)
                ghi *= 0.5;     /* Illinois */
            side = -1;
        } else {
            hi = mid;
            ghi = g;
            if (side == 1)
                glo *= 0.5;
            side = 1;
        }
        if (falsi && !(glo * ghi < 0))
            falsi = 0;
    }
    return lo;
}

static void start_ladder(radau *s)
{
    s->ladder = LADDER_FIRST;
    s->have_jac = 0;
    s->have_prev = 0;
}

static int radau_advance(stepper *b, double *tp, double t_end, double *y, const double *f, const gearbox_eval *o,
                         run_report *r)
{
    radau *s = (radau *)b;
    const gearbox_model *m = s->m;
    const size_t n = gearbox_state_size(m);
    double t = *tp;
    while ((double)s->k_next / s->rate <= t)
        s->k_next++;
    const double tg = fmin((double)s->k_next / s->rate, t_end);
    /* a contact change right ahead (the last step landed on it) */
    if (s->hop_pending) {
        s->hop_pending = 0;
        double hop = fmin(HOP, tg - t);
        for (size_t i = 0; i < n; i++)
            y[i] += hop * f[i];
        *tp = t + hop;
        r->hops++;
        s->h_last = 0;
        start_ladder(s);
        return GSL_SUCCESS;
    }
    /* a stiffness jump: land short of it, hop across, ladder on */
    double h = tg - t;
    int to_grid = 1, ladder_step = 0;
    if (s->ladder > 0 && s->ladder < h) {
        h = s->ladder;
        ladder_step = 1;
        to_grid = 0;
    }
    double dt = run_next_jump(m, o);
    if (dt < h + 1e-6)
        dt = run_jump_refine(m, t, y, o, dt, dt > 2e-6 ? 1e-9 : 1e-13);
    if (dt < 2e-11 && t + dt + 1e-11 < tg) {
        double hop = dt + 1e-11;
        for (size_t i = 0; i < n; i++)
            y[i] += hop * f[i];
        *tp = t + hop;
        r->restarts++;
        s->h_last = 0;
        start_ladder(s);
        return GSL_SUCCESS;
    }
    if (dt < h && dt >= 2e-11) {   /* (nearer, the grid point is nearer still) */
        double margin = fmax(1e-7, 1e-3 * dt);
        h = dt > 2 * margin ? dt - margin : dt - 1e-11;
        ladder_step = to_grid = 0;
    }
    const int key0 = key_of(m, o);
    double yn[STATE_MAX];
    int key = key0, status = GSL_SUCCESS;
    for (int tries = 0;; tries++) {
        status = radau_step(s, t, y, h, yn, &key);
        if (status != GSL_SUCCESS) {
            /* Newton cycling across a change of contact inside the step:
             * a shorter step */
            if (tries > 30 || h < 1e-12)
                return status;
            h *= 0.5;
            ladder_step = to_grid = 0;
            s->have_prev = 0;
            continue;
        }
        if (key == key0)
            break;
        /* a contact change or an unpredicted jump inside: land on it */
        double tau = locate(s, t, h, key0, key);
        if (tau * h < 1e-11) {
            /* right at it: hop across it from here */
            for (size_t i = 0; i < n; i++)
                y[i] += HOP * f[i];
            *tp = t + HOP;
            r->hops++;
            s->h_last = 0;
            s->hop_pending = 0;
            start_ladder(s);
            return GSL_SUCCESS;
        }
        if (tries >= 4) {
            /* found as well as it can be: keep the step across it */
            s->hop_pending = 0;
            break;
        }
        h *= tau;
        ladder_step = to_grid = 0;
        s->have_prev = 0;
        s->hop_pending = 1;     /* the redone step lands on it: hop next */
    }
    memcpy(y, yn, n * sizeof *y);
    *tp = to_grid ? tg : t + h;
    b->h = h;
    if (ladder_step)
        s->ladder *= LADDER_GROWTH;
    else if (to_grid)
        s->ladder = 0;
    if (s->hop_pending || key != key0) {
        s->have_jac = 0;
        s->have_prev = 0;
    }
    return GSL_SUCCESS;
}

static int radau_slopes(const stepper *b, double du0[3], double du1[3])
{
    const radau *s = (const radau *)b;
    if (s->h_last <= 0)
        return 0;
    for (int i = 0; i < 3; i++) {
        const int d = DOF + Y1 + i;
        double a0 = 0, a1 = 0;
        for (int k = 0; k < 4; k++) {
            a0 += s->D0[k] * s->P[k][d];
            a1 += s->D1[k] * s->P[k][d];
        }
        du0[i] = a0 / s->h_last;
        du1[i] = a1 / s->h_last;
    }
    return 1;
}

const stepper_type stepper_radau = {"radau", radau_alloc, radau_advance, radau_free, radau_slopes};
