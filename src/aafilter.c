/* aafilter.c - see aafilter.h */
#include "aafilter.h"
#include "gs.h"

#include <math.h>
#include <string.h>

void aa_filter_init(aa_filter *f, int order, double wc, double u0)
{
    memset(f, 0, sizeof *f);
    f->order = order;
    f->wc = wc;
    f->nsec = order / 2;
    for (int s = 0; s < f->nsec; s++) {
        f->zeta[s] = sin((2 * s + 1) * PI / (2 * order));
        f->x[s] = u0;
    }
    f->first = u0;
}

/* One trapezoidal step of every section, inputs u0 -> u1 over h. */
static void trapezoid(aa_filter *f, double h, double u0, double u1)
{
    const double w2 = f->wc * f->wc;
    for (int s = 0; s < f->nsec; s++) {
        /* x' = xd, xd' = w2 (u - x) - 2 zeta wc xd */
        const double a = 2 * f->zeta[s] * f->wc;
        const double x0 = f->x[s], v0 = f->xd[s];
        /* (I - h A/2) z1 = (I + h A/2) z0 + h/2 B (u0 + u1) */
        const double r0 = x0 + 0.5 * h * v0;
        const double r1 = v0 + 0.5 * h * (-w2 * x0 - a * v0) + 0.5 * h * w2 * (u0 + u1);
        /* [1, -h/2; h w2/2, 1 + h a/2] z1 = r */
        const double m11 = 1 + 0.5 * h * a, det = m11 + 0.25 * h * h * w2;
        const double x1 = (r0 * m11 + 0.5 * h * r1) / det;
        const double v1 = (r1 - 0.5 * h * w2 * r0) / det;
        f->x[s] = x1;
        f->xd[s] = v1;
        u0 = x0;
        u1 = x1;
    }
    if (f->order % 2) {
        const double c = 0.5 * h * f->wc;
        f->first = ((1 - c) * f->first + c * (u0 + u1)) / (1 + c);
    }
}

void aa_filter_step(aa_filter *f, double h, double u0, double du0, double u1, double du1)
{
    if (h <= 0)
        return;
    int n = (int)ceil(h * f->wc / 0.05);
    if (n < 1)
        n = 1;
    double prev = u0;
    for (int i = 1; i <= n; i++) {
        /* cubic Hermite interpolation of the input at i/n of the step */
        double t = (double)i / n, t2 = t * t, t3 = t2 * t;
        double u = (2 * t3 - 3 * t2 + 1) * u0 + (t3 - 2 * t2 + t) * h * du0 +
                   (-2 * t3 + 3 * t2) * u1 + (t3 - t2) * h * du1;
        trapezoid(f, h / n, prev, u);
        prev = u;
    }
}

double aa_filter_rate(const aa_filter *f, double u)
{
    if (f->order % 2) {
        double in = f->nsec ? f->x[f->nsec - 1] : u;
        return f->wc * (in - f->first);
    }
    return f->xd[f->nsec - 1];
}
