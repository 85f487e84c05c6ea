/* signals.h - the sampled signals of a run (spec model.md section 5).
 *
 * One column per signal, all sampled at fs from t0; the accelerations ay*
 * through the anti-aliasing filter, ay*_raw the model's value at the
 * sample instants (aliased: see docs/model.md). */
#ifndef SIGNALS_H
#define SIGNALS_H

#include <stddef.h>

#include "gs.h"

typedef enum signal_id {
    S_T, S_RPM1, S_Y1, S_Y2, S_Y3, S_VY1, S_VY2, S_VY3, S_AY1, S_AY2, S_AY3,
    S_AY1_RAW, S_AY2_RAW, S_AY3_RAW, S_TH1, S_TH2, S_TH3, S_TH4, S_DTE1, S_DTE2,
    S_F1, S_F2, S_K1, S_K2, S_COUNT
} signal_id;

typedef struct signal_set {
    size_t n, cap;          /* samples held, allocated */
    double fs;              /* Hz */
    int partial;            /* the run was stopped before its end */
    double *v[S_COUNT];
    /* what the run was */
    double contact_loss[2]; /* share of the samples each mesh was apart or on its back side */
    char solver[16];
} signal_set;

const char *signal_name(signal_id i);
const char *signal_unit(signal_id i);
const char *signal_help(signal_id i);
/* -1 when unknown */
int signal_find(const char *name);

/* Mean, rms, minimum and maximum of n samples (n > 0). */
typedef struct signal_stats {
    double mean, rms, min, max;
} signal_stats;
void signal_stats_of(const double *x, size_t n, signal_stats *out);

int signal_set_alloc(signal_set *s, size_t cap, double fs, gs_err *e);
void signal_set_free(signal_set *s);
/* bytes a run of n samples needs */
size_t signal_set_bytes(size_t n);

#endif
