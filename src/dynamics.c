/* dynamics.c - the nine-DOF model (see dynamics.h and docs/model.md). */
#include "dynamics.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>


static const char *const dof_names[DOF] = {"y1", "y2", "y3", "theta_m", "theta1",
                                           "theta2", "theta3", "theta4", "theta_l"};

const char *gearbox_dof_name(int i)
{
    return i >= 0 && i < DOF ? dof_names[i] : "?";
}

size_t gearbox_state_size(const gearbox_model *m)
{
    (void)m;
    return 2 * DOF;
}

void gearbox_nominal(const gearbox_model *m, double t, double *angle, double *speed, double *accel)
{
    double a = m->drive_speed ? (m->omega1 - m->omega0) / m->duration : 0;
    *angle = m->omega0 * t + 0.5 * a * t * t;
    *speed = m->omega0 + a * t;
    *accel = a;
}

/* Speed ratio of each body to pinion 1 (nominal rotation). */
static void ratios(const gearbox_model *m, double r[DOF])
{
    double r2 = (double)m->z1 / m->z2, r4 = r2 * m->z3 / m->z4;
    double v[DOF] = {0, 0, 0, 1, 1, r2, r2, r4, r4};
    memcpy(r, v, sizeof v);
}

/* Mesh force with backlash: pushes on the drive side (d > b), on the back
 * side (d < -b), never pulls (the damping term is not allowed to make it
 * change sign while the teeth touch). */
static double mesh_force(double k, double c, double d, double dd, double b, int linear, int *state)
{
    if (linear) {
        *state = 1;
        return k * d + c * dd;
    }
    if (d > b) {
        *state = 1;
        double f = k * (d - b) + c * dd;
        return f > 0 ? f : 0;
    }
    if (d < -b) {
        *state = -1;
        double f = k * (d + b) + c * dd;
        return f < 0 ? f : 0;
    }
    *state = 0;
    return 0;
}

void gearbox_evaluate(const gearbox_model *m, double t, const double *y, gearbox_eval *o)
{
    const double *q = y, *v = y + DOF;
    double ang, spd, acc;
    gearbox_nominal(m, t, &ang, &spd, &acc);
    const double r2 = (double)m->z1 / m->z2, r4 = r2 * m->z3 / m->z4;
    const double beta1 = ang + q[T1], w1 = spd + v[T1];
    const double beta3 = ang * r2 + q[T3], w3 = spd * r2 + v[T3];
    const double c1 = m->cos_phi1, c2 = m->cos_phi2;

    /* transmission errors: eccentric (paper eq. 10) and static, with the
     * absolute gear angles so that they stay right in a run-up (each sine
     * only where its amplitude is not zero: the trigonometry is a tenth of
     * a step's time) */
    const double pe = beta1 - m->phi1 + m->gamma;
    double spe = 0, cpe = 0, s1 = 0, k1 = 0, s3 = 0, k3 = 0;
    if (m->ecc != 0) {
        spe = sin(pe);
        cpe = cos(pe);
    }
    if (m->ste1 != 0) {
        s1 = sin(m->z1 * beta1);
        k1 = cos(m->z1 * beta1);
    }
    if (m->ste2 != 0) {
        s3 = sin(m->z3 * beta3);
        k3 = cos(m->z3 * beta3);
    }
    const double te1 = m->ecc * spe + m->ste1 * s1;
    const double te1_rate = (m->ecc * cpe + m->ste1 * m->z1 * k1) * w1;
    const double te2 = m->ste2 * s3;
    const double te2_rate = m->ste2 * m->z3 * k3 * w3;

    o->d1 = (q[Y1] - q[Y2]) * c1 + m->R1 * q[T1] - m->R2 * q[T2] + te1;
    o->d2 = (q[Y2] - q[Y3]) * c2 + m->R3 * q[T3] - m->R4 * q[T4] + te2;
    o->dd1 = (v[Y1] - v[Y2]) * c1 + m->R1 * v[T1] - m->R2 * v[T2] + te1_rate;
    o->dd2 = (v[Y2] - v[Y3]) * c2 + m->R3 * v[T3] - m->R4 * v[T4] + te2_rate;
    o->pairs1 = o->pairs2 = 0;
    o->k1 = m->constant_stiffness ? m->k1_mean : mesh_eval_at(m->k1, beta1, &o->pairs1);
    o->k2 = m->constant_stiffness ? m->k2_mean : mesh_eval_at(m->k2, beta3, &o->pairs2);
    o->F1 = mesh_force(o->k1, m->cm1, o->d1, o->dd1, m->backlash, m->contact_linear, &o->contact1);
    o->F2 = mesh_force(o->k2, m->cm2, o->d2, o->dd2, m->backlash, m->contact_linear, &o->contact2);
    o->beta1 = beta1;
    o->beta3 = beta3;
    o->omega1 = w1;

    /* unbalance of the eccentric pinion (paper eqs. 22-23); F_T uses the
     * nominal angular acceleration, which keeps the mass matrix diagonal */
    const double FC = m->M1 * m->ecc * w1 * w1, FT = m->M1 * m->ecc * acc;
    const double F1 = o->F1, F2 = o->F2;
    const double *M = m->mass;
    /* beta1 + gamma = pe + phi1 */
    const double sbg = spe * c1 + cpe * m->sin_phi1, cbg = cpe * c1 - spe * m->sin_phi1;
    o->acc[Y1] = (-m->cy[0] * v[Y1] - m->ky[0] * q[Y1] - F1 * c1 + FC * sbg + FT * cbg) / M[Y1];
    o->acc[Y2] = (-m->cy[1] * v[Y2] - m->ky[1] * q[Y2] + F1 * c1 - F2 * c2) / M[Y2];
    o->acc[Y3] = (-m->cy[2] * v[Y3] - m->ky[2] * q[Y3] + F2 * c2) / M[Y3];
    const double Tp = m->cp * (v[TM] - v[T1]) + m->kp * (q[TM] - q[T1]);
    const double Ts = m->cs * (v[T2] - v[T3]) + m->ks * (q[T2] - q[T3]);
    const double Tg = m->cg * (v[T4] - v[TL]) + m->kg * (q[T4] - q[TL]);
    /* each deviation carries its body's nominal angular acceleration as an
     * inertial load (zero at constant speed) */
    o->acc[TM] = m->drive_speed ? 0 : (m->Tin - Tp) / M[TM] - acc;
    o->acc[T1] = (Tp - m->R1 * F1) / M[T1] - acc;
    o->acc[T2] = (-Ts + m->R2 * F1) / M[T2] - acc * r2;
    o->acc[T3] = (Ts - m->R3 * F2) / M[T3] - acc * r2;
    o->acc[T4] = (-Tg + m->R4 * F2) / M[T4] - acc * r4;
    o->acc[TL] = (Tg - m->Tout) / M[TL] - acc * r4;
}

int gearbox_rhs(double t, const double y[], double dydt[], void *model)
{
    const gearbox_model *m = model;
    gearbox_eval o;
    gearbox_evaluate(m, t, y, &o);
    for (int i = 0; i < DOF; i++) {
        dydt[i] = y[DOF + i];
        dydt[DOF + i] = o.acc[i];
    }
    if (m->drive_speed)
        dydt[TM] = 0;
    return GSL_SUCCESS;
}

/* Typical size of each state, for the difference steps of the Jacobian. */
static double state_scale(size_t i)
{
    return i < DOF ? 1e-6 : 1e-3;   /* m or rad; m/s or rad/s */
}

/* Forward differences of the right-hand side.  The model is linear in the
 * state but for the mesh forces, which are piecewise linear in d and d':
 * a difference step of 1e-7 of a state's typical size gives the slopes to
 * about 1e-8 relative, plenty for the Newton iterations of the implicit
 * steppers, and keeps the Jacobian the exact slope of the same code. */
int gearbox_jacobian_fd(double t, const double y[], double *dfdy, double dfdt[], void *model)
{
    const gearbox_model *m = model;
    const size_t n = gearbox_state_size(m);
    double f0[STATE_MAX], f1[STATE_MAX], yy[STATE_MAX];
    gearbox_rhs(t, y, f0, model);
    memcpy(yy, y, n * sizeof *yy);
    for (size_t j = 0; j < n; j++) {
        double h = 1e-7 * fmax(fabs(y[j]), state_scale(j));
        yy[j] = y[j] + h;
        gearbox_rhs(t, yy, f1, model);
        yy[j] = y[j];
        for (size_t i = 0; i < n; i++)
            dfdy[i * n + j] = (f1[i] - f0[i]) / h;
    }
    double ht = 1e-9;
    gearbox_rhs(t + ht, y, f1, model);
    for (size_t i = 0; i < n; i++)
        dfdt[i] = (f1[i] - f0[i]) / ht;
    return GSL_SUCCESS;
}

/* The mesh direction vectors: d = w . q + TE. */
static void mesh_vectors(const gearbox_model *m, double w1[DOF], double w2[DOF])
{
    memset(w1, 0, DOF * sizeof *w1);
    memset(w2, 0, DOF * sizeof *w2);
    w1[Y1] = cos(m->phi1);
    w1[Y2] = -cos(m->phi1);
    w1[T1] = m->R1;
    w1[T2] = -m->R2;
    w2[Y2] = cos(m->phi2);
    w2[Y3] = -cos(m->phi2);
    w2[T3] = m->R3;
    w2[T4] = -m->R4;
}

/* Stiffness (or, with damp, damping) matrix of the linearised model. */
static void linear_matrix_of(const gearbox_model *m, int damp, int mesh, double K[DOF][DOF]);

static void linear_matrix(const gearbox_model *m, int damp, double K[DOF][DOF])
{
    linear_matrix_of(m, damp, 1, K);
}

/* Slope of a mesh force: dF/dq and dF/dv given the deflection's slopes. */
static void force_slopes(double k, double dk_dbeta, double c, double d, double b, int state, int linear,
                         double F, const double w[DOF], int ti, double dd_dth, double ddr_dth,
                         double ddr_dw, double dFq[DOF], double dFv[DOF])
{
    memset(dFq, 0, DOF * sizeof *dFq);
    memset(dFv, 0, DOF * sizeof *dFv);
    if (state == 0 || (!linear && F == 0))
        return;   /* apart, or clamped: the force does not move with the state */
    double off = linear ? 0 : (state > 0 ? b : -b);
    for (int j = 0; j < DOF; j++) {
        dFq[j] = k * w[j];
        dFv[j] = c * w[j];
    }
    dFq[ti] += k * dd_dth + dk_dbeta * (d - off) + c * ddr_dth;
    dFv[ti] += c * ddr_dw;
}

/* The Jacobian by hand: the model is linear in the state but for the mesh
 * forces (piecewise linear in d, d', with k and the transmission errors
 * depending on the pinion angles) and the unbalance. */
int gearbox_jacobian(double t, const double y[], double *dfdy, double dfdt[], void *model)
{
    const gearbox_model *m = model;
    const int n = 2 * DOF;
    const double *v = y + DOF;
    double Ks[DOF][DOF], Cs[DOF][DOF];   /* supports and shafts: cheap to rebuild */
    linear_matrix_of(m, 0, 0, Ks);
    linear_matrix_of(m, 1, 0, Cs);
    gearbox_eval o;
    gearbox_evaluate(m, t, y, &o);
    double ang, spd, acc;
    gearbox_nominal(m, t, &ang, &spd, &acc);
    const double r2 = (double)m->z1 / m->z2;
    double w1[DOF], w2[DOF];
    mesh_vectors(m, w1, w2);
    /* transmission errors' slopes in theta1, theta3 */
    const double beta1 = o.beta1, beta3 = o.beta3, om1 = spd + v[T1], om3 = spd * r2 + v[T3];
    const double pe = beta1 - m->phi1 + m->gamma;
    const double g1 = m->ecc * cos(pe) + m->ste1 * m->z1 * cos(m->z1 * beta1);
    const double g1p = -m->ecc * sin(pe) - m->ste1 * m->z1 * m->z1 * sin(m->z1 * beta1);
    const double g3 = m->ste2 * m->z3 * cos(m->z3 * beta3);
    const double g3p = -m->ste2 * m->z3 * m->z3 * sin(m->z3 * beta3);
    double dk1 = 0, dk3 = 0;
    if (!m->constant_stiffness) {
        const double h = 1e-7;
        dk1 = (mesh_eval_at(m->k1, beta1 + h, NULL) - mesh_eval_at(m->k1, beta1 - h, NULL)) / (2 * h);
        dk3 = (mesh_eval_at(m->k2, beta3 + h, NULL) - mesh_eval_at(m->k2, beta3 - h, NULL)) / (2 * h);
        /* across a jump the difference is no slope: leave it out */
        if (fabs(dk1) * h > 1e-3 * o.k1)
            dk1 = 0;
        if (fabs(dk3) * h > 1e-3 * o.k2)
            dk3 = 0;
    }
    double F1q[DOF], F1v[DOF], F2q[DOF], F2v[DOF];
    force_slopes(o.k1, dk1, m->cm1, o.d1, m->backlash, o.contact1, m->contact_linear, o.F1, w1, T1, g1,
                 g1p * om1, g1, F1q, F1v);
    force_slopes(o.k2, dk3, m->cm2, o.d2, m->backlash, o.contact2, m->contact_linear, o.F2, w2, T3, g3,
                 g3p * om3, g3, F2q, F2v);
    memset(dfdy, 0, sizeof(double) * n * n);
    for (int i = 0; i < DOF; i++) {
        if (!(m->drive_speed && i == TM))
            dfdy[i * n + DOF + i] = 1;
        if (m->drive_speed && i == TM)
            continue;
        for (int j = 0; j < DOF; j++) {
            dfdy[(DOF + i) * n + j] = (-Ks[i][j] - w1[i] * F1q[j] - w2[i] * F2q[j]) / m->mass[i];
            dfdy[(DOF + i) * n + DOF + j] = (-Cs[i][j] - w1[i] * F1v[j] - w2[i] * F2v[j]) / m->mass[i];
        }
    }
    /* the unbalance on y1 moves with theta1 and its rate */
    const double FC = m->M1 * m->ecc * om1 * om1, FT = m->M1 * m->ecc * acc, bg = beta1 + m->gamma;
    dfdy[(DOF + Y1) * n + T1] += (FC * cos(bg) - FT * sin(bg)) / m->mass[Y1];
    dfdy[(DOF + Y1) * n + DOF + T1] += 2 * m->M1 * m->ecc * om1 * sin(bg) / m->mass[Y1];
    double f0[STATE_MAX], f1[STATE_MAX], ht = 1e-9;
    gearbox_rhs(t, y, f0, model);
    gearbox_rhs(t + ht, y, f1, model);
    for (int i = 0; i < n; i++)
        dfdt[i] = (f1[i] - f0[i]) / ht;
    return GSL_SUCCESS;
}

static void linear_matrix_of(const gearbox_model *m, int damp, int mesh, double K[DOF][DOF])
{
    memset(K, 0, sizeof(double) * DOF * DOF);
    double w1[DOF], w2[DOF];
    mesh_vectors(m, w1, w2);
    const double *ky = damp ? m->cy : m->ky;
    for (int i = 0; i < 3; i++)
        K[Y1 + i][Y1 + i] += ky[i];
    struct { int a, b; double k; } springs[3] = {
        {TM, T1, damp ? m->cp : m->kp}, {T2, T3, damp ? m->cs : m->ks}, {T4, TL, damp ? m->cg : m->kg}};
    for (int s = 0; s < 3; s++) {
        K[springs[s].a][springs[s].a] += springs[s].k;
        K[springs[s].b][springs[s].b] += springs[s].k;
        K[springs[s].a][springs[s].b] -= springs[s].k;
        K[springs[s].b][springs[s].a] -= springs[s].k;
    }
    double k1 = damp ? m->cm1 : m->k1_mean, k2 = damp ? m->cm2 : m->k2_mean;
    if (!mesh)
        k1 = k2 = 0;
    for (int i = 0; i < DOF; i++)
        for (int j = 0; j < DOF; j++)
            K[i][j] += k1 * w1[i] * w1[j] + k2 * w2[i] * w2[j];
}

int gearbox_initial_state(const gearbox_model *m, double *y, gs_err *e)
{
    const size_t n = gearbox_state_size(m);
    memset(y, 0, n * sizeof *y);
    if (!m->drive_speed) {
        double balance = m->Tin * m->R2 * m->R4 / (m->R1 * m->R3);
        if (fabs(m->Tout - balance) > 1e-9 * fmax(balance, 1))
            return gs_fail(e, "in drive torque the load must balance the input: Tout must be auto or "
                           "Tin (z2/z1)(z4/z3) = %g Nm, got %g Nm (drive speed takes any load)",
                           balance, m->Tout);
    }
    /* Static equilibrium with theta_m = 0, the drive-side contact g(d) = d - b
     * (or d for a linear contact) and the mean stiffnesses: K q = f on the
     * eight DOFs other than theta_m.  The transmission errors depend on
     * theta1 a little: three fixed-point passes settle them. */
    double K[DOF][DOF], w1[DOF], w2[DOF];
    linear_matrix(m, 0, K);
    mesh_vectors(m, w1, w2);
    double ang, spd, acc;
    gearbox_nominal(m, 0, &ang, &spd, &acc);
    const double b = m->contact_linear ? 0 : m->backlash;
    const int idx[DOF - 1] = {Y1, Y2, Y3, T1, T2, T3, T4, TL};
    double q[DOF] = {0};
    for (int pass = 0; pass < 3; pass++) {
        double beta1 = ang + q[T1], beta3 = ang * m->z1 / m->z2 + q[T3];
        double te1 = m->ecc * sin(beta1 - m->phi1 + m->gamma) + m->ste1 * sin(m->z1 * beta1);
        double te2 = m->ste2 * sin(m->z3 * beta3);
        double f[DOF] = {0};
        /* the mesh force k (w.q + te - b): its constant part moves right */
        for (int i = 0; i < DOF; i++)
            f[i] -= m->k1_mean * (te1 - b) * w1[i] + m->k2_mean * (te2 - b) * w2[i];
        f[Y1] += m->M1 * m->ecc * spd * spd * sin(beta1 + m->gamma);
        f[TL] -= m->Tout;
        gsl_matrix *A = gsl_matrix_alloc(DOF - 1, DOF - 1);
        gsl_vector *rhs = gsl_vector_alloc(DOF - 1), *x = gsl_vector_alloc(DOF - 1);
        gsl_permutation *perm = gsl_permutation_alloc(DOF - 1);
        if (!A || !rhs || !x || !perm) {
            gsl_matrix_free(A);
            gsl_vector_free(rhs);
            gsl_vector_free(x);
            gsl_permutation_free(perm);
            return gs_fail(e, "out of memory");
        }
        for (int i = 0; i < DOF - 1; i++) {
            gsl_vector_set(rhs, i, f[idx[i]]);
            for (int j = 0; j < DOF - 1; j++)
                gsl_matrix_set(A, i, j, K[idx[i]][idx[j]]);
        }
        int sign, rc = gsl_linalg_LU_decomp(A, perm, &sign);
        if (rc == GSL_SUCCESS)
            rc = gsl_linalg_LU_solve(A, perm, rhs, x);
        for (int i = 0; i < DOF - 1 && rc == GSL_SUCCESS; i++)
            q[idx[i]] = gsl_vector_get(x, i);
        gsl_matrix_free(A);
        gsl_vector_free(rhs);
        gsl_vector_free(x);
        gsl_permutation_free(perm);
        if (rc != GSL_SUCCESS || !isfinite(q[T1]))
            return gs_fail(e, "the static equilibrium has no solution (%s)", gsl_strerror(rc));
    }
    memcpy(y, q, sizeof q);

    /* velocities that make d1' = d2' = 0, with no rigid-body rotation */
    double *v = y + DOF;
    gearbox_eval o;
    gearbox_evaluate(m, 0, y, &o);
    /* with all velocities 0, d' is the rate of the transmission errors */
    v[T2] = v[T3] = o.dd1 / m->R2;
    v[T4] = v[TL] = (m->R3 * v[T3] + o.dd2) / m->R4;
    if (!m->drive_speed) {
        double r[DOF], p = 0, jr = 0;
        ratios(m, r);
        for (int i = TM; i < DOF; i++) {
            p += m->mass[i] * r[i] * v[i];
            jr += m->mass[i] * r[i] * r[i];
        }
        for (int i = TM; i < DOF; i++)
            v[i] -= p / jr * r[i];
    }
    return GS_OK;
}

double gearbox_energy(const gearbox_model *m, double t, const double *y)
{
    const double *q = y, *v = y + DOF;
    double E = 0;
    for (int i = 0; i < DOF; i++)
        E += 0.5 * m->mass[i] * v[i] * v[i];
    for (int i = 0; i < 3; i++)
        E += 0.5 * m->ky[i] * q[Y1 + i] * q[Y1 + i];
    E += 0.5 * m->kp * pow(q[TM] - q[T1], 2) + 0.5 * m->ks * pow(q[T2] - q[T3], 2) +
         0.5 * m->kg * pow(q[T4] - q[TL], 2);
    gearbox_eval o;
    gearbox_evaluate(m, t, y, &o);
    double b = m->contact_linear ? 0 : m->backlash;
    double g1 = o.d1 > b ? o.d1 - b : o.d1 < -b ? o.d1 + b : 0;
    double g2 = o.d2 > b ? o.d2 - b : o.d2 < -b ? o.d2 + b : 0;
    E += 0.5 * o.k1 * g1 * g1 + 0.5 * o.k2 * g2 * g2;
    E -= (m->drive_speed ? 0 : m->Tin * q[TM]) - m->Tout * q[TL];
    return E;
}

int gearbox_compute_modes(const gearbox_model *m, gearbox_modes *out, gs_err *e)
{
    double K[DOF][DOF], C[DOF][DOF];
    linear_matrix(m, 0, K);
    linear_matrix(m, 1, C);
    /* in drive speed the motor's angle is held: its DOF drops out */
    int idx[DOF], n = 0;
    for (int i = 0; i < DOF; i++)
        if (!(m->drive_speed && i == TM))
            idx[n++] = i;
    memset(out, 0, sizeof *out);

    gsl_matrix *A = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n), *V = gsl_matrix_alloc(n, n);
    gsl_vector *eval = gsl_vector_alloc(n);
    gsl_eigen_gensymmv_workspace *w = gsl_eigen_gensymmv_alloc(n);
    gsl_matrix *S = gsl_matrix_calloc(2 * n, 2 * n);
    gsl_vector_complex *lam = gsl_vector_complex_alloc(2 * n);
    gsl_eigen_nonsymm_workspace *wn = gsl_eigen_nonsymm_alloc(2 * n);
    int rc = GSL_ENOMEM;
    if (A && B && V && eval && w && S && lam && wn) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                gsl_matrix_set(A, i, j, K[idx[i]][idx[j]]);
                gsl_matrix_set(B, i, j, i == j ? m->mass[idx[i]] : 0);
            }
        rc = gsl_eigen_gensymmv(A, B, eval, V, w);
    }
    if (rc == GSL_SUCCESS) {
        gsl_eigen_gensymmv_sort(eval, V, GSL_EIGEN_SORT_VAL_ASC);
        /* a rigid-body eigenvalue comes out as +-rounding of the largest */
        double scale = fabs(gsl_vector_get(eval, n - 1));
        out->n_undamped = n;
        for (int k = 0; k < n; k++) {
            double lam2 = gsl_vector_get(eval, k);
            out->f_undamped[k] = lam2 > 1e-9 * scale ? sqrt(lam2) / (2 * PI) : 0;
            double best = -1;
            for (int i = 0; i < n; i++) {
                double share = m->mass[idx[i]] * pow(gsl_matrix_get(V, i, k), 2);
                if (share > best) {
                    best = share;
                    out->dominant[k] = idx[i];
                }
            }
        }
        /* first-order state matrix [0 I; -M^-1 K, -M^-1 C] */
        for (int i = 0; i < n; i++) {
            gsl_matrix_set(S, i, n + i, 1);
            for (int j = 0; j < n; j++) {
                gsl_matrix_set(S, n + i, j, -K[idx[i]][idx[j]] / m->mass[idx[i]]);
                gsl_matrix_set(S, n + i, n + j, -C[idx[i]][idx[j]] / m->mass[idx[i]]);
            }
        }
        gsl_eigen_nonsymm_params(0, 1, wn);   /* balance: the entries span 1e-3 .. 1e14 */
        rc = gsl_eigen_nonsymm(S, lam, wn);
    }
    if (rc == GSL_SUCCESS) {
        double biggest = 0;
        for (int k = 0; k < 2 * n; k++)
            biggest = fmax(biggest, gsl_complex_abs(gsl_vector_complex_get(lam, k)));
        out->fastest = biggest;
        for (int k = 0; k < 2 * n; k++) {
            gsl_complex z = gsl_vector_complex_get(lam, k);
            double re = GSL_REAL(z), im = GSL_IMAG(z), mag = gsl_complex_abs(z);
            if (mag < 1e-9 * biggest)
                continue;                       /* the rigid-body pair */
            if (fabs(im) > 1e-9 * mag) {
                if (im > 0 && out->n_damped < DOF) {
                    out->f_damped[out->n_damped] = im / (2 * PI);
                    out->zeta[out->n_damped++] = -re / mag;
                }
            } else {
                out->n_overdamped++;
            }
        }
        /* ascending frequency */
        for (int a = 0; a < out->n_damped; a++)
            for (int c = a + 1; c < out->n_damped; c++)
                if (out->f_damped[c] < out->f_damped[a]) {
                    double t = out->f_damped[a];
                    out->f_damped[a] = out->f_damped[c];
                    out->f_damped[c] = t;
                    t = out->zeta[a];
                    out->zeta[a] = out->zeta[c];
                    out->zeta[c] = t;
                }
    }
    gsl_matrix_free(A);
    gsl_matrix_free(B);
    gsl_matrix_free(V);
    gsl_vector_free(eval);
    if (w)
        gsl_eigen_gensymmv_free(w);
    gsl_matrix_free(S);
    gsl_vector_complex_free(lam);
    if (wn)
        gsl_eigen_nonsymm_free(wn);
    if (rc != GSL_SUCCESS)
        return gs_fail(e, "modal analysis failed: %s", gsl_strerror(rc));
    return GS_OK;
}
