/* labels.c - see labels.h */
#include "labels.h"

#include <string.h>

size_t peaks_label_machine(spectral_peak *p, size_t n, const machine *m, double shaft_hz, double tol,
                           label_domain d)
{
    for (size_t i = 0; i < n; i++)
        p[i].label[0] = 0;
    if (!m->has_gears || d == LABEL_QUEFRENCY || shaft_hz <= 0)
        return 0;
    /* orders of the reference shaft are Hz at one revolution per second */
    if (d == LABEL_ORDER)
        shaft_hz = 1;
    kinematics kin;
    kinematics_at(shaft_hz * 60, m->z[0], m->z[1], m->z[2], m->z[3], &kin);
    peaks_label(p, n, &kin, tol);
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        k += p[i].label[0] != 0;
    return k;
}
