/* bearing.h - rolling-element bearing kinematics: the defect frequencies
 * as multiples of the shaft speed (the inner race turning with the shaft,
 * the outer race fixed), from the bearing's geometry.
 *
 * With n rolling elements of diameter d on the pitch diameter D at the
 * contact angle phi, and r = (d/D) cos phi (Harris, "Rolling Bearing
 * Analysis", ch. 10; Randall & Antoni 2011, MSSP 25, eq. 1-4):
 *   FTF  = (1 - r) / 2              cage (fundamental train)
 *   BPFO = n/2 (1 - r)              ball pass, outer race
 *   BPFI = n/2 (1 + r)              ball pass, inner race
 *   BSF  = D / (2 d) (1 - r^2)      ball spin (one spin; a spall on a ball
 *                                   strikes both races: 2 BSF)
 * Never prints; GS_ERR with a message on a geometry that is not a bearing. */
#ifndef BEARING_H
#define BEARING_H

#include "gs.h"

typedef struct bearing_factors {
    double bpfi, bpfo, bsf, ftf;    /* multiples of the shaft speed */
} bearing_factors;

/* n >= 1, 0 < d < D (same unit, only d/D matters), 0 <= phi < pi/2 rad. */
int bearing_factors_compute(int n, double d, double D, double phi, bearing_factors *out, gs_err *e);

#endif
