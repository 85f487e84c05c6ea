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
