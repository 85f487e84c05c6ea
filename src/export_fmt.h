/* export_fmt.h - the writers of `export signals`: CSV, WAV (24-bit PCM or
 * 32-bit float), FLAC, MAT v5 and v7.3, UFF 58 ASCII.
 *
 * Session layer: writes a file, prints nothing.  Each writer builds the file
 * beside the target and renames it over, so a failed write leaves what was
 * there.  An existing file is replaced only when it is a gearscope export
 * of that kind (a CSV starting "# gearscope", a sound file whose comment,
 * a MAT-file whose header text, a UFF whose first ID line starts with
 * "gearscope"), or when overwrite is allowed.  The rules of each format
 * (what full scale is, how fs is stored) are in docs/analysis.md,
 * "Measured records: formats". */
#ifndef EXPORT_FMT_H
#define EXPORT_FMT_H

#include <stddef.h>

#include "gs.h"

typedef enum export_format {
    EXPORT_CSV,
    EXPORT_WAV,         /* 24-bit PCM, scaled by a stated full scale */
    EXPORT_WAVF,        /* 32-bit float, unscaled */
    EXPORT_FLAC,        /* 24-bit, scaled as WAV */
    EXPORT_MAT,         /* MAT v5 */
    EXPORT_MAT73,       /* MAT v7.3 (HDF5) */
    EXPORT_UFF,         /* UFF dataset 58, ASCII */
    EXPORT_FORMATS
} export_format;

/* format=NAME (csv, wav, wavf, flac, mat, mat73, uff), or when name is NULL
 * or "" the file's extension (.csv .wav .flac .mat .uff .unv), else CSV. */
int export_format_pick(const char *name, const char *path, export_format *f, gs_err *e);
const char *export_format_name(export_format f);
extern const char *const export_format_choices;    /* "csv, wav, wavf, flac, mat, mat73 or uff" */

typedef struct export_col {
    const char *name, *unit;
    const double *x;
    size_t n;
    double fs;          /* Hz, > 0 for every format but CSV (where 0 writes no time column) */
    double t0;
    int angle;          /* fs samples per revolution, t0 in rev (a TSA): CSV only */
} export_col;

typedef struct export_spec {
    export_format format;
    const char *path;
    int overwrite;              /* replace whatever is there */
    const export_col *col;
    size_t ncols;
    const char *provenance;     /* '#' lines ending in '\n' (csv_begin's): the CSV's head, the others' comment */
} export_spec;

/* Write; *fullscale (may be NULL) gets the WAV/FLAC full scale used (1 for
 * the others). */
int export_write(const export_spec *sp, double *fullscale, gs_err *e);

#endif
