/* signals.c - see signals.h */
#include "signals.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const struct { const char *name, *unit, *help; } table[S_COUNT] = {
    [S_T] = {"t", "s", "time"},
    [S_RPM1] = {"rpm1", "rpm", "speed of pinion 1"},
    [S_Y1] = {"y1", "m", "lateral displacement of pinion 1"},
    [S_Y2] = {"y2", "m", "lateral displacement of the intermediate shaft"},
    [S_Y3] = {"y3", "m", "lateral displacement of gear 4"},
    [S_VY1] = {"vy1", "m/s", "lateral velocity of pinion 1"},
    [S_VY2] = {"vy2", "m/s", "lateral velocity of the intermediate shaft"},
    [S_VY3] = {"vy3", "m/s", "lateral velocity of gear 4"},
    [S_AY1] = {"ay1", "m/s^2", "lateral acceleration of pinion 1, anti-aliased (the paper's vibration response)"},
    [S_AY2] = {"ay2", "m/s^2", "lateral acceleration of the intermediate shaft, anti-aliased"},
    [S_AY3] = {"ay3", "m/s^2", "lateral acceleration of gear 4, anti-aliased"},
    [S_AY1_RAW] = {"ay1_raw", "m/s^2", "lateral acceleration of pinion 1 at the sample instants (aliased)"},
    [S_AY2_RAW] = {"ay2_raw", "m/s^2", "lateral acceleration of the intermediate shaft (aliased)"},
    [S_AY3_RAW] = {"ay3_raw", "m/s^2", "lateral acceleration of gear 4 (aliased)"},
    [S_TH1] = {"th1", "rad", "torsional deviation of pinion 1"},
    [S_TH2] = {"th2", "rad", "torsional deviation of gear 2"},
    [S_TH3] = {"th3", "rad", "torsional deviation of pinion 3"},
    [S_TH4] = {"th4", "rad", "torsional deviation of gear 4"},
    [S_DTE1] = {"dte1", "m", "dynamic transmission error of stage 1 (mesh deflection d1)"},
    [S_DTE2] = {"dte2", "m", "dynamic transmission error of stage 2 (mesh deflection d2)"},
    [S_F1] = {"F1", "N", "mesh force of stage 1"},
    [S_F2] = {"F2", "N", "mesh force of stage 2"},
    [S_K1] = {"k1", "N/m", "mesh stiffness of stage 1"},
    [S_K2] = {"k2", "N/m", "mesh stiffness of stage 2"},
};

const char *signal_name(signal_id i) { return table[i].name; }
const char *signal_unit(signal_id i) { return table[i].unit; }
const char *signal_help(signal_id i) { return table[i].help; }

int signal_find(const char *name)
{
    for (int i = 0; i < S_COUNT; i++)
        if (strcmp(table[i].name, name) == 0)
            return i;
    return -1;
}

size_t signal_set_bytes(size_t n)
{
    return n * S_COUNT * sizeof(double);
}

int signal_set_alloc(signal_set *s, size_t cap, double fs, gs_err *e)
{
    memset(s, 0, sizeof *s);
    for (int i = 0; i < S_COUNT; i++) {
        s->v[i] = malloc((cap ? cap : 1) * sizeof(double));
        if (!s->v[i]) {
            signal_set_free(s);
            return gs_fail(e, "out of memory for %zu samples", cap);
        }
    }
    s->cap = cap;
    s->fs = fs;
    return GS_OK;
}

void signal_set_free(signal_set *s)
{
    for (int i = 0; i < S_COUNT; i++) {
        free(s->v[i]);
        s->v[i] = NULL;
    }
    s->n = s->cap = 0;
}

void signal_stats_of(const double *x, size_t n, signal_stats *out)
{
    double sum = 0, sq = 0, lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < n; k++) {
        sum += x[k];
        sq += x[k] * x[k];
        lo = fmin(lo, x[k]);
        hi = fmax(hi, x[k]);
    }
    out->mean = sum / (double)n;
    out->rms = sqrt(sq / (double)n);
    out->min = lo;
    out->max = hi;
}
