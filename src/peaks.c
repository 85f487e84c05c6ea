/* peaks.c - the spectrum's peaks, refined between bins, and their labels
 * from a gear train's kinematics (see analysis.h). */
#include "analysis.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int peak_cmp(const void *a, const void *b)
{
    const spectral_peak *p = a, *q = b;
    return p->value < q->value ? 1 : p->value > q->value ? -1 : (p->bin > q->bin) - (p->bin < q->bin);
}

size_t peaks_find(const spectrum *s, double min_value, spectral_peak *out, size_t nmax)
{
    if (s->nbins < 3 || nmax == 0)
        return 0;
    size_t count = 0, cap = 0;
    spectral_peak *all = NULL;
    const double *v = s->value;
    const int power = s->opts.scale == SCALE_POWER || s->opts.scale == SCALE_PSD;
    for (size_t k = 1; k + 1 < s->nbins; k++) {
        if (!(v[k] > v[k - 1] && v[k] >= v[k + 1]) || v[k] < min_value)
            continue;
        if (count == cap) {
            cap = cap ? 2 * cap : 256;
            spectral_peak *grown = realloc(all, cap * sizeof *all);
            if (!grown)
                break;
            all = grown;
        }
        spectral_peak *p = &all[count++];
        memset(p, 0, sizeof *p);
        p->bin = k;
        p->freq = s->freq[k];
        p->value = v[k];
        if (v[k - 1] > 0 && v[k + 1] > 0) {
            /* the parabola through the log amplitudes (half the log power) */
            double f = power ? 0.5 : 1;
            double a = f * log(v[k - 1]), b = f * log(v[k]), c = f * log(v[k + 1]);
            double den = a - 2 * b + c;
            if (den < 0) {
                double d = 0.5 * (a - c) / den;
                p->freq = s->freq[k] + d * s->df;
                p->value = exp((b - 0.25 * (a - c) * d) / f);
            }
        }
    }
    if (count)
        qsort(all, count, sizeof *all, peak_cmp);
    size_t n = count < nmax ? count : nmax;
    if (n)
        memcpy(out, all, n * sizeof *all);
    free(all);
    return n;
}

void kinematics_at(double rpm1, int z1, int z2, int z3, int z4, kinematics *k)
{
    k->fr[0] = rpm1 / 60;
    k->fr[1] = k->fr[0] * z1 / z2;
    k->fr[2] = k->fr[1] * z3 / z4;
    k->fm[0] = z1 * k->fr[0];
    k->fm[1] = z3 * k->fr[1];
}
