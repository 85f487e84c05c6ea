/* bearing.c - see bearing.h */
#include "bearing.h"

#include <math.h>

int bearing_factors_compute(int n, double d, double D, double phi, bearing_factors *out, gs_err *e)
{
    if (n < 1)
        return gs_fail(e, "a bearing needs at least 1 rolling element, got %d", n);
    if (!(d > 0) || !(D > d))
        return gs_fail(e, "a bearing needs 0 < ball diameter < pitch diameter, got %g and %g", d, D);
    if (!(phi >= 0) || !(phi < PI / 2))
        return gs_fail(e, "the contact angle must be between 0 and 90 deg (excluded), got %g deg",
                       phi * 180 / PI);
    double r = d / D * cos(phi);
    out->ftf = (1 - r) / 2;
    out->bpfo = n / 2.0 * (1 - r);
    out->bpfi = n / 2.0 * (1 + r);
    out->bsf = D / (2 * d) * (1 - r * r);
    return GS_OK;
}
