/* stiffness.h - time-varying mesh stiffness (TVMS) tables, spec model.md
 * sections 3 and 4.
 *
 * A table holds the mesh stiffness of one stage against the absolute angle
 * of its driving pinion: over one mesh cycle (2 pi / z) for a healthy stage,
 * over one pinion revolution when the pinion is eccentric (the centre
 * distance then follows a0 + e cos(beta + gamma)).  Building it does the
 * quadrature; looking it up is a periodic linear interpolation with no
 * allocation and no branch beyond the wrap, cheap enough for an ODE
 * right-hand side.
 *
 * Contract: never prints; build returns GS_ERR with a message on bad
 * geometry (nothing allocated then); the caller owns the table and frees it
 * with mesh_table_free. */
#ifndef STIFFNESS_H
#define STIFFNESS_H

#include <math.h>

#include "gear.h"

typedef struct mesh_table {
    int n;              /* points over the period */
    double period;      /* rad of pinion angle: 2 pi / z or 2 pi */
    double scale;       /* n / period */
    double *k;          /* n + 1 values, k[n] = k[0] */
    double k_mean, k_min, k_max;
    double eps_min, eps_max;   /* contact ratio over the period */
    double ecc, gamma;  /* the eccentricity it was built for */
} mesh_table;

/* Mesh stiffness at pinion angle beta with the pair at its own centre
 * distance (p->a), relative to the nominal pair `nominal` that fixes where
 * beta = 0 is: the sum over the tooth pairs in contact (model.md sec. 3). */
double mesh_stiffness_direct(const pair_geom *nominal, const pair_geom *p, double beta,
                             int foundation, int *pairs_in_contact);

/* Build the table of a stage.  ecc = 0 gives one mesh cycle, ecc > 0 one
 * revolution, at points_per_cycle points per mesh cycle. */
int mesh_table_build(mesh_table *t, const pair_geom *nominal, double ecc, double gamma,
                     int points_per_cycle, int foundation, gs_err *e);
void mesh_table_free(mesh_table *t);

/* Stiffness at pinion angle beta (any real angle). */
static inline double mesh_stiffness_at(const mesh_table *t, double beta)
{
    double u = beta * t->scale;
    u -= t->n * floor(u / t->n);
    int i = (int)u;
    if (i >= t->n)      /* u rounded up to n */
        i = t->n - 1;
    double f = u - i;
    return t->k[i] + f * (t->k[i + 1] - t->k[i]);
}

/* ---- the mesh stiffness for the equations of motion ------------------
 *
 * A look-up table over the pinion angle with linear interpolation puts a
 * kink in k at every table point (256 per mesh cycle), and an implicit
 * solver spends a dozen steps on each (measured: docs/model.md).  The
 * equations of motion instead evaluate the sum over pairs of section 3
 * directly, with the single-pair stiffness k_pair(s) tabulated along the
 * line of action as a cubic spline (smooth: the pair stiffness is smooth in
 * s) and, for the eccentric pinion, interpolated quadratically in the
 * centre distance between a0 - e, a0 and a0 + e.  The jumps where a pair
 * enters or leaves stay exact discontinuities, at angles the solver can
 * stop at (mesh_next_jump). */
typedef struct mesh_eval {
    pair_geom nominal;      /* a0 */
    double ecc, gamma;
    double rbs, tip2;       /* rb1 + rb2, sqrt(ra2^2 - rb2^2) */
    int nodes;              /* 1 (e = 0) or 3 centre distances */
    double s_lo, s_hi;      /* the spline's span along the line of action */
    /* k_pair(s) at a0 - e, a0, a0 + e: GSL's natural cubic spline through
     * nknots equally spaced knots from s_lo (dx apart), kept as its
     * polynomial a + b t + c t^2 + d t^3 on each interval (4 per interval)
     * so that an evaluation indexes the interval instead of searching it */
    double *cubic[3];
    int nknots;
    double dx;
    double k_mean;          /* mean over one mesh cycle (e = 0) or revolution */
} mesh_eval;

int mesh_eval_build(mesh_eval *m, const pair_geom *nominal, double ecc, double gamma,
                    int points_per_cycle, int foundation, gs_err *e);
void mesh_eval_free(mesh_eval *m);

/* Mesh stiffness at pinion angle beta (and the pairs in contact). */
double mesh_eval_at(const mesh_eval *m, double beta, int *pairs);

/* Pinion angle still to turn, from beta, before the next pair enters or
 * leaves contact (to within the slow drift of the centre distance). */
double mesh_next_jump(const mesh_eval *m, double beta);

#endif
