/* integrate_events.c - the discontinuities of the model a stepper must
 * not step across blindly (see integrate_step.h). */
#include "integrate_step.h"

#include <math.h>

double run_next_jump(const gearbox_model *m, const gearbox_eval *o)
{
    /* (a pinion turning backwards, as at a few rpm in a start transient,
     * has no jump ahead that this could predict) */
    if (m->constant_stiffness || !(o->omega1 > 0))
        return INFINITY;
    double w3 = o->omega1 * m->z1 / m->z2;
    double dt = fmin(mesh_next_jump(m->k1, o->beta1) / o->omega1, mesh_next_jump(m->k2, o->beta3) / w3);
    return dt >= 0 ? dt : INFINITY;
}

static int mode_of(double k, double c, double d, double dd, double b, int linear)
{
    if (linear)
        return 1;
    if (d > b)
        return k * (d - b) + c * dd > 0 ? 1 : 2;
    if (d < -b)
        return k * (d + b) + c * dd < 0 ? -1 : -2;
    return 0;
}

void run_contact_modes(const gearbox_model *m, const gearbox_eval *o, int mode[2])
{
    mode[0] = mode_of(o->k1, m->cm1, o->d1, o->dd1, m->backlash, m->contact_linear);
    mode[1] = mode_of(o->k2, m->cm2, o->d2, o->dd2, m->backlash, m->contact_linear);
}

void run_derivative(const gearbox_model *m, const double *y, const gearbox_eval *o, double *f)
{
    for (int i = 0; i < DOF; i++) {
        f[i] = y[DOF + i];
        f[DOF + i] = o->acc[i];
    }
    if (m->drive_speed)
        f[TM] = 0;
}

/* Whether a pair has entered or left at tau along the extrapolated angles. */
static int pairs_change(const gearbox_model *m, const gearbox_eval *o, const double b1[3], const double b3[3],
                        double tau)
{
    int p;
    mesh_eval_at(m->k1, b1[0] + tau * (b1[1] + 0.5 * tau * b1[2]), &p);
    if (p != o->pairs1)
        return 1;
    mesh_eval_at(m->k2, b3[0] + tau * (b3[1] + 0.5 * tau * b3[2]), &p);
    return p != o->pairs2;
}

double run_jump_refine(const gearbox_model *m, double t, const double *y, const gearbox_eval *o, double dt,
                       double prec)
{
    if (m->constant_stiffness || !(dt < INFINITY))
        return dt;
    double ang, spd, acc;
    gearbox_nominal(m, t, &ang, &spd, &acc);
    const double r2 = (double)m->z1 / m->z2;
    const double b1[3] = {o->beta1, spd + y[DOF + T1], acc + o->acc[T1]};
    const double b3[3] = {o->beta3, spd * r2 + y[DOF + T3], acc * r2 + o->acc[T3]};
    double lo = 0, hi = 1.1 * dt + 1e-10;
    if (!pairs_change(m, o, b1, b3, hi)) {
        hi = 2 * dt + 1e-9;
        if (!pairs_change(m, o, b1, b3, hi))
            return dt;
    }
    while (hi - lo > prec) {
        double mid = 0.5 * (lo + hi);
        if (pairs_change(m, o, b1, b3, mid))
            hi = mid;
        else
            lo = mid;
    }
    return hi;
}
