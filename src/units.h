/* units.h - physical quantities at the user interface.
 *
 * Inside gearscope every value is SI (m, kg, s, rad, N, rad/s).  Units exist
 * only where people type or read numbers: a value such as "50um", "1240rpm"
 * or "75%" is parsed against the quantity kind its parameter or option
 * expects, and a bare number is taken in that parameter's display unit.
 * A unit of another kind is refused with the units that are allowed. */
#ifndef UNITS_H
#define UNITS_H

#include "gs.h"

typedef enum quantity_kind {
    Q_NONE,        /* dimensionless: no unit accepted */
    Q_LENGTH,      /* m */
    Q_SPEED,       /* rotational speed, rad/s */
    Q_FREQ,        /* Hz */
    Q_TIME,        /* s */
    Q_ANGLE,       /* rad */
    Q_MASS,        /* kg */
    Q_INERTIA,     /* kg m^2 */
    Q_STIFFNESS,   /* N/m */
    Q_DAMPING,     /* N s/m */
    Q_TSTIFFNESS,  /* N m/rad */
    Q_TDAMPING,    /* N m s/rad */
    Q_TORQUE,      /* N m */
    Q_PRESSURE,    /* Pa */
    Q_MEMORY,      /* bytes */
    Q_RATIO,       /* a fraction: 0.75 = 75% */
    Q_KIND_COUNT
} quantity_kind;

/* Factor that converts a value in unit `symbol` of kind `kind` to SI.
 * Accepts the kind's named units and SI prefixes on prefixable ones
 * ("kHz", "MN/m", "GPa").  Returns GS_OK or GS_ERR (unit not of this kind). */
int unit_factor(quantity_kind kind, const char *symbol, double *factor);

/* The units a user is told about for a kind, e.g. "um, mm or m". */
const char *unit_choices(quantity_kind kind);

/* A short name of the kind, e.g. "a length". */
const char *unit_kind_name(quantity_kind kind);

/* Parse "50um", "50 um", "0.05mm", "1e-5" (display unit).  `what` names the
 * thing being set for the message ("ecc").  On success *si holds the SI
 * value. */
int quantity_parse(const char *text, quantity_kind kind,
                   const char *display_unit, const char *what,
                   double *si, gs_err *e);

/* A plain number above 0 ("ref must be a positive number in m/s^2, got
 * 'x'"); `unit` only names what the number is in ("" for none). */
int positive_parse(const char *text, const char *what, const char *unit, double *out, gs_err *e);

/* Split "50um" into its number and unit text.  Returns GS_ERR when the text
 * does not start with a number; *unit points into text (may be ""). */
int number_split(const char *text, double *number, const char **unit);

#endif
