/* dynamics.h - the nine-degree-of-freedom lateral-torsional model of the
 * two-stage gearbox (spec model.md section 5), as a right-hand side for
 * GSL's odeiv2, with its Jacobian, its loaded static equilibrium and its
 * modes.
 *
 * State: the deviations q of the nine DOFs from the nominal rigid rotation
 * (y1 y2 y3 in m, theta_m theta1..theta4 theta_l in rad, each gear's
 * positive direction its own driven direction) and their velocities.  The
 * anti-aliasing filters of the accelerations run beside the solver
 * (aafilter.h), outside this state.
 *
 * Contract: never prints, never allocates in the right-hand side; the model
 * struct is filled by the caller (gearbox.c from the session) and points at
 * stiffness tables the caller owns. */
#ifndef DYNAMICS_H
#define DYNAMICS_H

#include "stiffness.h"

enum { DOF = 9 };
enum dof_index { Y1, Y2, Y3, TM, T1, T2, T3, T4, TL };
#define STATE_MAX (2 * DOF)

typedef struct gearbox_model {
    double mass[DOF];        /* M1, M2 + M3, M4, Jm, J1, J2, J3, J4, Jl */
    double ky[3], cy[3];     /* lateral supports */
    double kp, cp, ks, cs, kg, cg;   /* motor coupling, intermediate shaft, load coupling */
    double R1, R2, R3, R4;   /* base radii */
    double phi1, phi2;       /* operating pressure angles */
    double cos_phi1, sin_phi1, cos_phi2;   /* of them, computed once (gearbox.c) */
    double k1_mean, k2_mean; /* revolution / cycle means of the tables */
    double cm1, cm2;         /* mesh damping 2 zeta sqrt(k_mean m_e) */
    const mesh_eval *k1, *k2;
    int constant_stiffness;  /* use k_mean instead of the tables (tests) */
    double ste1, ste2;       /* static TE amplitudes */
    double backlash;         /* half backlash b */
    int contact_linear;      /* F = k d + c d' for every d */
    double ecc, gamma;       /* pinion 1 eccentricity */
    double M1;               /* pinion 1's own mass, for its unbalance */
    int z1, z2, z3, z4;
    int drive_speed;         /* motor angle prescribed by the speed profile */
    double Tin, Tout;
    double omega0, omega1;   /* pinion speed at t = 0 and at t = duration, rad/s */
    double duration;
    int aa_order;            /* anti-aliasing filter order (used by integrate.c) */
    double aa_wc;            /* its cut-off, rad/s */
} gearbox_model;

/* What one evaluation of the model gives (a sample, or a test). */
typedef struct gearbox_eval {
    double d1, d2;           /* mesh deflections */
    double dd1, dd2;         /* their rates */
    double F1, F2;           /* mesh forces */
    double k1, k2;           /* mesh stiffnesses in force */
    double acc[DOF];         /* second derivatives of the deviations */
    double beta1, beta3;     /* absolute pinion angles */
    double omega1;           /* pinion 1's absolute speed */
    int contact1, contact2;  /* 1 drive side, 0 apart, -1 back side */
    int pairs1, pairs2;      /* tooth pairs in contact (0 with constant stiffness) */
} gearbox_eval;

size_t gearbox_state_size(const gearbox_model *m);


/* The nominal rotation of pinion 1: angle, speed, angular acceleration. */
void gearbox_nominal(const gearbox_model *m, double t, double *angle, double *speed, double *accel);

/* Mesh forces, accelerations and the rest at (t, y). */
void gearbox_evaluate(const gearbox_model *m, double t, const double *y, gearbox_eval *out);

/* odeiv2 signatures; `model` is a const gearbox_model *.  Return GSL_SUCCESS. */
int gearbox_rhs(double t, const double y[], double dydt[], void *model);
int gearbox_jacobian(double t, const double y[], double *dfdy, double dfdt[], void *model);
/* The same by forward differences of the right-hand side (the check). */
int gearbox_jacobian_fd(double t, const double y[], double *dfdy, double dfdt[], void *model);

/* The start: loaded static equilibrium under the mean stiffnesses with the
 * backlash offset, the eccentric and static TE at t = 0, theta_m = 0, and
 * velocities that make d1' = d2' = 0.  Fills y (gearbox_state_size). */
int gearbox_initial_state(const gearbox_model *m, double *y, gs_err *e);

/* Total mechanical energy (kinetic + elastic in supports, shafts and
 * meshes, linear contact) of the deviation state: the conservative test. */
double gearbox_energy(const gearbox_model *m, double t, const double *y);

/* Linearised modes at the mean stiffnesses. */
typedef struct gearbox_modes {
    int n_undamped;
    double f_undamped[DOF];     /* Hz, ascending; 0 for a rigid-body mode */
    int dominant[DOF];          /* index of the DOF with the largest kinetic share */
    int n_damped;
    double f_damped[DOF], zeta[DOF];
    int n_overdamped;
    double fastest;             /* largest |eigenvalue| of the state matrix, 1/s */
} gearbox_modes;

int gearbox_compute_modes(const gearbox_model *m, gearbox_modes *out, gs_err *e);

const char *gearbox_dof_name(int i);

#endif
