/* sweep_int.h - what sweep.c, sweep_engine.c and sweep_table.c share;
 * private to them (sweep.h is the interface). */
#ifndef SWEEP_INT_H
#define SWEEP_INT_H

#include <stddef.h>

#include "sweep.h"

/* A growing text in memory. */
typedef struct sweep_text {
    char *s;
    size_t len, cap;
    int failed;
} sweep_text;


void sweep_printf(sweep_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Write t atomically to path and free it (also on error). */
int sweep_text_commit(sweep_text *t, const char *path, gs_err *e);
/* A CSV cell: as is, or in double quotes when it holds a comma, a quote or a line end. */
void sweep_csv_cell(sweep_text *t, const char *v);

/* A whole regular file into a malloc'd string (at most max bytes), NULL when it cannot be read. */
char *sweep_slurp(const char *path, size_t max, size_t *len);
double sweep_now(void);     /* monotonic, s */

/* The value index of axis a in case k (1-based; the first axis varies slowest). */
int sweep_case_index(const sweep_study *st, long k, int a);
/* "ecc [um]", and a value in the parameter's display unit (%.9g) */
void sweep_axis_header(sweep_text *t, param_id id);
void sweep_axis_value(sweep_text *t, param_id id, double si);
/* Count the cases by their state from the files. */
void sweep_tally_files(const sweep_study *st, sweep_tally *t);

#endif
