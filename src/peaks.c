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

typedef struct label_cand {
    double freq;            /* the source's kinematic frequency */
    int complexity;
    int order;              /* generation order, for equal complexity */
    char name[32];
} label_cand;

static int cand_cmp(const void *a, const void *b)
{
    const label_cand *p = a, *q = b;
    if (p->complexity != q->complexity)
        return p->complexity - q->complexity;
    return p->order - q->order;
}

static void multiple(char *buf, size_t n, int k, const char *what)
{
    if (k == 1)
        snprintf(buf, n, "%s", what);
    else
        snprintf(buf, n, "%d%s", k, what);
}

#define CANDS_MAX 16

static void add_cand(label_cand *c, int *nc, double freq, int complexity, const char *name)
{
    if (*nc >= CANDS_MAX)
        return;
    c[*nc].freq = freq;
    c[*nc].complexity = complexity;
    c[*nc].order = *nc;
    snprintf(c[*nc].name, sizeof c[*nc].name, "%s", name);
    (*nc)++;
}

void peaks_label(spectral_peak *p, size_t n, const kinematics *k, double tol)
{
    static const char *const fr_names[3] = {"fr1", "fr2", "fr3"};
    static const char *const fm_names[2] = {"fm1", "fm2"};
    /* the shafts each mesh turns with: stage 1 fr1 fr2, stage 2 fr2 fr3 */
    static const int mesh_shafts[2][2] = {{0, 1}, {1, 2}};
    for (size_t i = 0; i < n; i++) {
        label_cand c[CANDS_MAX];
        int nc = 0;
        const double f = p[i].freq;
        char name[32], base[16], side[16];
        for (int j = 0; j < 3; j++)
            for (int h = 1; h <= 5; h++)
                if (fabs(f - h * k->fr[j]) <= tol) {
                    multiple(name, sizeof name, h, fr_names[j]);
                    add_cand(c, &nc, h * k->fr[j], h, name);
                }
        for (int m = 0; m < 2; m++) {
            int hmax = (int)floor((f + 3 * k->fr[mesh_shafts[m][0]] + tol) / k->fm[m]);
            for (int h = 1; h <= hmax + 1; h++) {
                double fh = h * k->fm[m];
                multiple(base, sizeof base, h, fm_names[m]);
                if (fabs(f - fh) <= tol)
                    add_cand(c, &nc, fh, h, base);
                for (int s = 0; s < 2; s++) {
                    int j = mesh_shafts[m][s];
                    for (int q = 1; q <= 3; q++)
                        for (int sign = -1; sign <= 1; sign += 2)
                            if (fabs(f - (fh + sign * q * k->fr[j])) <= tol) {
                                multiple(side, sizeof side, q, fr_names[j]);
                                snprintf(name, sizeof name, "%s%c%s", base, sign > 0 ? '+' : '-', side);
                                add_cand(c, &nc, fh + sign * q * k->fr[j], h + q + 1, name);
                            }
                }
            }
        }
        qsort(c, (size_t)nc, sizeof *c, cand_cmp);
        p[i].label[0] = 0;
        size_t used = 0;
        /* the simplest source that fits, and those at exactly its
         * frequency (coincidences of the train, fm1 = 3 fm2); others that
         * only fall within the tolerance are not told apart by this
         * resolution, and the simplest stands for them */
        for (int j = 0, named = 0; j < nc && named < 4; j++) {
            if (fabs(c[j].freq - c[0].freq) > 1e-9 * c[0].freq)
                continue;
            int w = snprintf(p[i].label + used, sizeof p[i].label - used, "%s%s", named++ ? "=" : "",
                             c[j].name);
            if (w < 0 || (size_t)w >= sizeof p[i].label - used)
                break;
            used += (size_t)w;
        }
    }
}
