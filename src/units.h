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
 * value, always finite: a value whose SI value is past the largest double
 * (1e308km) is refused ("ecc is past the largest number ..."), with *si
 * set to HUGE_VAL so that a caller with a range may say that instead. */
int quantity_parse(const char *text, quantity_kind kind,
                   const char *display_unit, const char *what,
                   double *si, gs_err *e);

/* A plain number above 0 ("ref must be a positive number in m/s^2, got
 * 'x'"); `unit` only names what the number is in ("" for none). */
int positive_parse(const char *text, const char *what, const char *unit, double *out, gs_err *e);

/* Does text start with a decimal number too large for a double (1e999,
 * -1e400)?  Its message then says the number as typed, never inf. */
int number_beyond_range(const char *text);

/* Split "50um" into its number and unit text.  Returns GS_ERR when the text
 * does not start with a number; *unit points into text (may be ""). */
int number_split(const char *text, double *number, const char **unit);

/* ---- units of measured signals (import unit=, sensitivity=) ----------------
 * A measured record's samples are in one unit of a dimension; converting
 * between units of one dimension is a factor to SI, and units of different
 * dimensions are refused.  Symbols are exact (no prefixes beyond those in
 * the table): g = 9.80665 m/s^2 (standard gravity, CGPM 1901), in = 25.4 mm,
 * mil = 0.001 in (international inch, 1959). */
typedef enum vib_dim {
    VD_ACCEL,           /* m/s^2 */
    VD_VELOCITY,        /* m/s */
    VD_DISPLACEMENT,    /* m */
    VD_VOLTAGE,         /* V */
    VD_COUNT
} vib_dim;

/* The dimension and factor to SI of a unit symbol ("g", "mm/s", "um",
 * "mV"); GS_ERR when it is not one of the table's. */
int vib_unit_find(const char *symbol, vib_dim *dim, double *to_si);

/* The dimension's name ("an acceleration") and its units ("g, m/s^2 or
 * mm/s^2"). */
const char *vib_dim_name(vib_dim d);
const char *vib_dim_units(vib_dim d);

/* Every unit the table knows, for messages: "g, m/s^2, mm/s^2, m/s, ...". */
const char *vib_units_all(void);

/* The factor that takes a value in `from` to `to` (same dimension), or
 * GS_ERR with a message naming both ("cannot convert 'g' (an acceleration)
 * to 'mm/s' (a velocity)"). */
int vib_convert_factor(const char *from, const char *to, double *factor, gs_err *e);

/* "100mV/g" -> volts per sensor unit (0.1) and the sensor's unit ("g"). */
int vib_sensitivity_parse(const char *text, double *volts_per_unit, char *unit, size_t unit_size,
                          gs_err *e);

#endif
