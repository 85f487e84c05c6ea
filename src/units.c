/* units.c - unit tables and value parsing (see units.h). */
#include "units.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct unit_def {
    const char *symbol;
    double to_si;
    int prefixable;      /* accepts an SI prefix in front of the symbol */
} unit_def;

typedef struct kind_def {
    const char *name;    /* "a length" */
    const char *choices; /* what an error message offers */
    unit_def units[8];   /* terminated by a NULL symbol */
} kind_def;

static const kind_def kinds[Q_KIND_COUNT] = {
    [Q_NONE]       = {"a plain number", "no unit", {{0}}},
    [Q_LENGTH]     = {"a length", "um, mm or m", {{"m", 1, 1}, {"µm", 1e-6, 0}}},
    [Q_SPEED]      = {"a rotational speed", "rpm, Hz or rad/s",
                      {{"rpm", 2 * PI / 60, 0}, {"Hz", 2 * PI, 1}, {"rad/s", 1, 0}}},
    [Q_FREQ]       = {"a frequency", "Hz or kHz", {{"Hz", 1, 1}}},
    [Q_TIME]       = {"a time", "s or ms", {{"s", 1, 1}, {"min", 60, 0}}},
    [Q_ANGLE]      = {"an angle", "deg or rad", {{"deg", PI / 180, 0}, {"rad", 1, 1}}},
    [Q_MASS]       = {"a mass", "kg or g", {{"kg", 1, 0}, {"g", 1e-3, 1}}},
    [Q_INERTIA]    = {"a moment of inertia", "kgm^2",
                      {{"kgm^2", 1, 0}, {"kg*m^2", 1, 0}, {"kg.m^2", 1, 0}, {"gcm^2", 1e-7, 0}}},
    [Q_STIFFNESS]  = {"a stiffness", "N/m, MN/m or N/um",
                      {{"N/m", 1, 1}, {"N/um", 1e6, 0}, {"N/mm", 1e3, 0}, {"N/µm", 1e6, 0}}},
    [Q_DAMPING]    = {"a damping coefficient", "Ns/m or kNs/m", {{"Ns/m", 1, 1}, {"N*s/m", 1, 1}}},
    [Q_TSTIFFNESS] = {"a torsional stiffness", "Nm/rad or MNm/rad",
                      {{"Nm/rad", 1, 1}, {"N*m/rad", 1, 1}}},
    [Q_TDAMPING]   = {"a torsional damping coefficient", "Nms/rad",
                      {{"Nms/rad", 1, 1}, {"N*m*s/rad", 1, 1}}},
    [Q_TORQUE]     = {"a torque", "Nm or kNm", {{"Nm", 1, 1}, {"N*m", 1, 1}}},
    [Q_PRESSURE]   = {"a pressure or modulus", "Pa, MPa or GPa", {{"Pa", 1, 1}}},
    [Q_MEMORY]     = {"an amount of memory", "MB, GB, MiB or GiB",
                      {{"B", 1, 1}, {"KiB", 1024.0, 0}, {"MiB", 1048576.0, 0},
                       {"GiB", 1073741824.0, 0}}},
    [Q_RATIO]      = {"a fraction", "a fraction or %", {{"%", 0.01, 0}}},
};

static const struct { const char *text; double factor; } prefixes[] = {
    {"n", 1e-9}, {"u", 1e-6}, {"µ", 1e-6}, {"m", 1e-3}, {"c", 1e-2},
    {"k", 1e3},  {"M", 1e6},  {"G", 1e9},
};

int unit_factor(quantity_kind kind, const char *symbol, double *factor)
{
    if (kind < 0 || kind >= Q_KIND_COUNT)
        return GS_ERR;
    const unit_def *u = kinds[kind].units;
    for (int i = 0; u[i].symbol; i++)
        if (strcmp(u[i].symbol, symbol) == 0) {
            *factor = u[i].to_si;
            return GS_OK;
        }
    for (size_t p = 0; p < sizeof prefixes / sizeof prefixes[0]; p++) {
        size_t n = strlen(prefixes[p].text);
        if (strncmp(symbol, prefixes[p].text, n) != 0)
            continue;
        for (int i = 0; u[i].symbol; i++)
            if (u[i].prefixable && strcmp(u[i].symbol, symbol + n) == 0) {
                *factor = prefixes[p].factor * u[i].to_si;
                return GS_OK;
            }
    }
    return GS_ERR;
}

const char *unit_choices(quantity_kind kind)
{
    return kinds[kind].choices;
}

const char *unit_kind_name(quantity_kind kind)
{
    return kinds[kind].name;
}

int number_split(const char *text, double *number, const char **unit)
{
    const char *p = text;
    /* strtod would also take "inf", "nan" and hex floats; people type
     * decimal numbers, so only those are accepted. */
    if (!(*p == '-' || *p == '+' || *p == '.' || (*p >= '0' && *p <= '9')))
        return GS_ERR;
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    /* past the largest double is refused (number_beyond_range says so);
     * below the smallest (1e-400) reads as the nearest double, 0 */
    if (end == p || !isfinite(v))
        return GS_ERR;
    for (const char *q = p; q < end; q++)
        if (*q == 'x' || *q == 'X')
            return GS_ERR;
    while (*end == ' ' || *end == '\t')
        end++;
    *number = v;
    *unit = end;
    return GS_OK;
}

int number_beyond_range(const char *text)
{
    const char *p = text;
    if (!(*p == '-' || *p == '+' || *p == '.' || (*p >= '0' && *p <= '9')))
        return 0;
    for (const char *q = p; *q && *q != ' '; q++)
        if (*q == 'x' || *q == 'X')
            return 0;
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    return end != p && errno == ERANGE && isinf(v);
}

int quantity_parse(const char *text, quantity_kind kind,
                   const char *display_unit, const char *what,
                   double *si, gs_err *e)
{
    double v, f = 1;
    const char *unit;
    if (number_split(text, &v, &unit) != GS_OK) {
        if (kind == Q_NONE)
            return gs_fail(e, "%s takes a number, got '%s'", what, text);
        return gs_fail(e, "%s takes a number in %s, got '%s'", what,
                       unit_choices(kind), text);
    }
    if (*unit == '\0') {
        /* a bare ratio is a fraction whatever it is shown in: 0.5 is 50 %,
         * as scipy and MATLAB read an overlap; a percentage carries its % */
        if (kind != Q_RATIO && display_unit && *display_unit &&
            unit_factor(kind, display_unit, &f) != GS_OK)
            return gs_fail(e, "internal: bad display unit '%s' for %s",
                           display_unit, what);
    } else if (kind == Q_NONE) {
        return gs_fail(e, "%s takes a plain number without a unit, got '%s'",
                       what, text);
    } else if (unit_factor(kind, unit, &f) != GS_OK) {
        return gs_fail(e, "%s takes %s, got '%s'", what, unit_choices(kind),
                       unit);
    }
    if (!isfinite(v * f)) {
        /* 1e308km: each part a double, the SI value past the largest */
        *si = HUGE_VAL;
        return gs_fail(e, "%s is past the largest number (about 1.8e308 in SI units), got '%s'", what, text);
    }
    *si = v * f;
    return GS_OK;
}

int positive_parse(const char *text, const char *what, const char *unit, double *out, gs_err *e)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (!*text || *end || errno || !(v > 0) || !isfinite(v))
        return gs_fail(e, "%s must be a positive number%s%s, got '%s'", what, unit[0] ? " in " : "", unit,
                       text);
    *out = v;
    return GS_OK;
}

/* ---- units of measured signals (see units.h) ---------------------------- */

static const struct vib_unit {
    const char *symbol;
    vib_dim dim;
    double to_si;
} vib_units[] = {
    {"g", VD_ACCEL, 9.80665},         {"m/s^2", VD_ACCEL, 1},          {"mm/s^2", VD_ACCEL, 1e-3},
    {"m/s2", VD_ACCEL, 1},            {"m/s", VD_VELOCITY, 1},         {"mm/s", VD_VELOCITY, 1e-3},
    {"in/s", VD_VELOCITY, 0.0254},    {"m", VD_DISPLACEMENT, 1},       {"mm", VD_DISPLACEMENT, 1e-3},
    {"um", VD_DISPLACEMENT, 1e-6},    {"µm", VD_DISPLACEMENT, 1e-6},   {"mil", VD_DISPLACEMENT, 25.4e-6},
    {"V", VD_VOLTAGE, 1},             {"mV", VD_VOLTAGE, 1e-3},
};

static const char *const vib_dim_names[VD_COUNT] = {"an acceleration", "a velocity", "a displacement",
                                                    "a voltage"};
static const char *const vib_dim_unit_lists[VD_COUNT] = {"g, m/s^2 or mm/s^2", "m/s, mm/s or in/s",
                                                         "m, mm, um or mil", "V or mV"};

int vib_unit_find(const char *symbol, vib_dim *dim, double *to_si)
{
    for (size_t i = 0; i < sizeof vib_units / sizeof vib_units[0]; i++)
        if (symbol && strcmp(symbol, vib_units[i].symbol) == 0) {
            *dim = vib_units[i].dim;
            *to_si = vib_units[i].to_si;
            return GS_OK;
        }
    return GS_ERR;
}

const char *vib_dim_name(vib_dim d)
{
    return d >= 0 && d < VD_COUNT ? vib_dim_names[d] : "";
}

const char *vib_dim_units(vib_dim d)
{
    return d >= 0 && d < VD_COUNT ? vib_dim_unit_lists[d] : "";
}

const char *vib_units_all(void)
{
    return "g, m/s^2, mm/s^2, m/s, mm/s, in/s, m, mm, um, mil, V, mV";
}

int vib_convert_factor(const char *from, const char *to, double *factor, gs_err *e)
{
    vib_dim df, dt;
    double ff, ft;
    if (vib_unit_find(from, &df, &ff) != GS_OK)
        return gs_fail(e, "unit '%s' is not one gearscope converts (it knows %s)", from, vib_units_all());
    if (vib_unit_find(to, &dt, &ft) != GS_OK)
        return gs_fail(e, "unit '%s' is not one gearscope converts (it knows %s)", to, vib_units_all());
    if (df != dt)
        return gs_fail(e, "cannot convert '%s' (%s) to '%s' (%s)", from, vib_dim_name(df), to,
                       vib_dim_name(dt));
    *factor = ff / ft;
    return GS_OK;
}

int vib_sensitivity_parse(const char *text, double *volts_per_unit, char *unit, size_t unit_size,
                          gs_err *e)
{
    double v;
    const char *rest;
    const char *slash = text ? strchr(text, '/') : NULL;
    char volt[16] = "";
    if (slash && number_split(text, &v, &rest) == GS_OK && rest < slash &&
        (size_t)(slash - rest) < sizeof volt) {
        memcpy(volt, rest, (size_t)(slash - rest));
        volt[slash - rest] = 0;
        vib_dim dv, ds;
        double fv, fs;
        if (v > 0 && vib_unit_find(volt, &dv, &fv) == GS_OK && dv == VD_VOLTAGE &&
            vib_unit_find(slash + 1, &ds, &fs) == GS_OK && ds != VD_VOLTAGE &&
            strlen(slash + 1) < unit_size) {
            *volts_per_unit = v * fv;
            strcpy(unit, slash + 1);
            return GS_OK;
        }
    }
    return gs_fail(e, "sensitivity takes a positive voltage per unit of the sensor "
                   "(100mV/g, 10mV/mm/s), got '%s'", text ? text : "");
}
