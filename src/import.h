/* import.h - the readers of measured records: one file into a fresh
 * gs_sigset (sigset.h), and what the file held besides its signals.
 *
 * Session layer (files are read, nothing is printed).  Each reader fills
 * the set's columns (name, unit, n, fs, t0, source), its origin (the path)
 * and its format ("CSV", "MAT v5", "MAT v7.3", "WAV", "FLAC", "UFF 58"), or
 * returns GS_ERR with a one-line message that names the file and leaves the
 * set empty.  A rate is never invented: a column's fs is the file's (a
 * header, a time column, an abscissa increment) or 0.  The formats and their
 * rules are in docs/analysis.md, "Measured records: formats". */
#ifndef IMPORT_H
#define IMPORT_H

#include "gs.h"
#include "sigset.h"

#define IMPORT_SCALARS_MAX 32

typedef struct import_scalar {
    char name[64];
    double v;
} import_scalar;

typedef struct import_info {
    size_t nscalars;            /* a MAT-file's real scalars, in file order */
    import_scalar scalar[IMPORT_SCALARS_MAX];
    char speed_scalar[64];      /* the first scalar that looks like a speed (name ends in rpm), or "" */
    char unused[512];           /* what was named but not read, with why: "s (a struct), m (3 x 4 matrix)" */
    char note[256];             /* what the reader decided that the user should know, or "" */
    double time_fs;             /* the rate a CSV time column gave (fs= must agree with it), or 0 */
} import_info;

/* The file's kind from its first bytes (MAT, HDF5, RIFF, FLAC, UFF's "-1"
 * line), else its extension, else CSV; then that reader.  Refuses what is
 * not a regular file (a directory, a FIFO, a device) before opening it, so
 * a FIFO never blocks. */
int import_read(const char *path, gs_sigset *set, import_info *info, gs_err *e);

int import_read_csv(const char *path, gs_sigset *set, import_info *info, gs_err *e);
int import_read_mat(const char *path, gs_sigset *set, import_info *info, gs_err *e);
int import_read_snd(const char *path, gs_sigset *set, import_info *info, gs_err *e);
int import_read_uff(const char *path, gs_sigset *set, import_info *info, gs_err *e);

/* Shared by the readers. */

/* Half a unit in the last digit of a number as printed ("10.0000833" ->
 * 5e-8, "8.33333e-05" -> 5e-11, "12" -> 0.5). */
double import_half_ulp(const char *text);

/* The rate with the fewest significant digits whose period lies within
 * [dt - u, dt + u]: the rate a grid printed with that precision was made
 * at.  0 when dt <= u. */
double import_grid_rate(double dt, double u);

/* matio logs its errors to stderr unless told otherwise: this sends them
 * to import_matio_last (the last message) instead; call before any matio
 * function. */
void import_matio_quiet(void);
extern char import_matio_last[256];

/* A level 5 MAT-file's elements walked before matio reads it: GS_ERR, with
 * why, when the file is cut or a byte count inside it claims more than
 * its array holds (matio would allocate it); GS_OK for anything else,
 * other levels included (import_mat_check.c). */
int import_mat_check(const char *path, gs_err *e);

/* Append "text" to a comma separated list in buf. */
void import_list_add(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* ---- what import's options do to a set just read ------------------------- */

typedef struct import_opts {
    double fs;                  /* Hz > 0: the rate of every column (the file's is replaced), 0: the file's */
    const char *columns;        /* the columns kept, comma separated, in that order; NULL: all */
    const char *unit;           /* the unit wanted: declares it where the file has none, else converts */
    const char *sensitivity;    /* "100mV/g": a voltage record divided into the sensor's unit */
    const char *rpm;            /* a constant speed ("1797", "30Hz") or a scalar's name ("X105RPM") */
    double spr;                 /* > 0: the reference shaft's samples per revolution (no rate needed) */
    const char *as;             /* the set's name; NULL: from the file's base name */
} import_opts;

/* The set's name from a path: the base name without its extension, every
 * character that is not a letter, digit or _ made _, an 's' put before a
 * leading digit, at most SIGSET_NAME_MAX - 1 ("IR007_0.mat" -> "IR007_0"). */
void import_set_name(const char *path, char *name, size_t size);

/* Apply the options, all or nothing: on GS_ERR the set is as it was read.
 * Sets the set's name, the columns' fs, units and samples, and its speed
 * (SPEED_CONST in rpm with speed_source, from rpm=). */
int import_apply(gs_sigset *set, const import_info *info, const import_opts *o, gs_err *e);

#endif
