/* sigset.h - a named set of signals: what one run made, what one file
 * held, and what the analyses derived from them (filtered, envelope, TSA).
 *
 * Every run and every import is a set (issue 12): "run" or `run as=NAME`,
 * `import file=... as=NAME`.  The session keeps several side by side
 * (session.h); an analysis names a signal as SET.NAME, or NAME in the
 * current set.
 *
 * A set's columns may differ in length and sampling: a run's all share its
 * fs, but a TSA is in the angle domain (fs samples per revolution) and an
 * import of a UFF file may hold records of different rates.  A column with
 * fs == 0 has no known sampling rate: analyses of it work in cycles/sample
 * and say so; nothing ever invents a rate.
 *
 * Plain data and its bookkeeping: never prints; returns GS_OK or GS_ERR with
 * a one-line message.  A set owns its columns' samples. */
#ifndef SIGSET_H
#define SIGSET_H

#include <limits.h>
#include <stddef.h>

#include "gs.h"
#include "signals.h"

#define SIGSET_COLS_MAX 64
#define SIGSET_NAME_MAX 32

typedef enum sig_domain {
    DOM_TIME,               /* fs samples per second, t0 in s */
    DOM_ANGLE               /* fs samples per revolution of the reference shaft, t0 in rev */
} sig_domain;

typedef struct sig_column {
    char name[SIGSET_NAME_MAX];
    char unit[24];          /* "g", "m/s^2", "V", ...; "" when unknown */
    double *x;              /* n samples, owned by the set */
    size_t n;
    double fs;              /* see sig_domain; 0: not known (cycles/sample) */
    double t0;              /* abscissa of x[0] */
    sig_domain domain;
    char source[160];       /* where it came from: "variable X105_DE_time", "filter of ay1 band=...", ... */
    unsigned serial;        /* given by the session when the samples were put: views name it */
} sig_column;

/* What the set's peaks may be labelled from: only what its machine has.  A
 * run's machine is the model's gear train; an imported record's is what was
 * given at import (bearing factors, tooth counts) or nothing. */
typedef struct machine {
    int has_gears;
    int z[4];               /* z1 z2 (stage 1), z3 z4 (stage 2) */
    int has_bearing;
    double bpfi, bpfo, bsf, ftf;    /* multiples of the shaft speed */
} machine;

typedef enum speed_kind {
    SPEED_NONE,             /* no speed known: no orders, no labels */
    SPEED_CONST,            /* rpm_const */
    SPEED_SIGNAL,           /* the column named `speed` (rpm, as long as the signals it serves) */
    SPEED_SPR               /* spr_const samples per revolution (a record without a sampling rate) */
} speed_kind;

typedef struct gs_sigset {
    char name[SIGSET_NAME_MAX];
    int from_run;           /* made by the model (else read from a file) */
    char origin[PATH_MAX];  /* the file (any path open() takes: never cut), or "the model (session S)" */
    char format[24];        /* "CSV", "MAT v5", "WAV", "UFF 58", "model" ... */
    unsigned serial;        /* unique in the session: views name the set state they came from */
    signal_set *run;        /* a run's signals (owned; their names are signal_name's), or NULL */
    size_t ncols;           /* imported and derived columns, besides the run's */
    sig_column col[SIGSET_COLS_MAX];
    speed_kind speed;
    double rpm_const;       /* rpm when speed == SPEED_CONST */
    double spr_const;       /* samples per revolution of the reference shaft when SPEED_SPR */
    char speed_col[SIGSET_NAME_MAX];    /* the speed column's name when SPEED_SIGNAL */
    char speed_source[128]; /* "run's rpm1", "rpm=1797 (X105RPM)", "tacho of ch4 ppr=1" */
    machine mach;
} gs_sigset;

/* A valid name for a set or a column: a letter, then letters, digits and
 * '_' (no '.', which separates SET.NAME), at most SIGSET_NAME_MAX - 1. */
int sigset_name_ok(const char *name);

/* Add a column, taking ownership of x (malloc'd, n samples) on success;
 * on failure x is not freed and the set is unchanged.  Fails on a bad or
 * duplicate name, a full set, or n == 0. */
int sigset_add(gs_sigset *s, const char *name, const char *unit, double *x, size_t n, double fs,
               double t0, sig_domain dom, const char *source, gs_err *e);

/* Replace the samples of an existing column or add it (derived signals
 * made again: `filter ... as=NAME` twice). */
int sigset_put(gs_sigset *s, const char *name, const char *unit, double *x, size_t n, double fs,
               double t0, sig_domain dom, const char *source, gs_err *e);

/* The column called name among the imported and derived ones, or NULL
 * (a run's own signals are in s->run, found with signal_find). */
sig_column *sigset_find(gs_sigset *s, const char *name);
const sig_column *sigset_find_const(const gs_sigset *s, const char *name);

/* Remove a column (its samples freed); GS_ERR when it is not there. */
int sigset_remove(gs_sigset *s, const char *name, gs_err *e);

/* Bytes the set's samples take (the run's too). */
size_t sigset_bytes(const gs_sigset *s);

void sigset_free(gs_sigset *s);

#endif
