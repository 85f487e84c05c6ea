/* import_apply.c - import's options applied to a set just read (import.h):
 * its name, the columns kept, the rate, units and calibration, the speed.
 *
 * Units (units.h): unit= declares the unit of columns the file gives none,
 * and converts those it gives one in (g to m/s^2 is x 9.80665); units of
 * different dimensions are refused.  sensitivity=S (volts per unit of the
 * sensor, "100mV/g") divides a voltage column (unit V or mV, or none: a
 * column with no unit is taken to be the sensor's output in volts, which
 * is what giving a sensitivity says) by S, leaving it in the sensor's
 * unit, which unit= may then convert.  Everything is checked before any
 * sample changes. */
#define _POSIX_C_SOURCE 200809L
#include "import.h"
#include "strutil.h"
#include "units.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>


void import_set_name(const char *path, char *name, size_t size)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    char buf[SIGSET_NAME_MAX + 1];
    size_t n = 0;
    if (isdigit((unsigned char)base[0]))
        buf[n++] = 's';
    const char *dot = strrchr(base, '.');
    for (const char *p = base; *p && p != dot && n < SIGSET_NAME_MAX - 1; p++)
        buf[n++] = isalnum((unsigned char)*p) ? *p : '_';
    buf[n] = 0;
    if (!n || !isalpha((unsigned char)buf[0]))
        snprintf(buf, sizeof buf, "imported");
    snprintf(name, size, "%s", buf);
}

/* the factor and the unit column c ends in, or GS_ERR */
static int unit_plan(const sig_column *c, const import_opts *o, double sens, const char *sens_unit,
                     double *factor, char *unit, size_t usize, gs_err *e)
{
    *factor = 1;
    snprintf(unit, usize, "%s", c->unit);
    if (o->sensitivity) {
        vib_dim d = VD_VOLTAGE;
        double to_v = 1;
        if (unit[0] && (vib_unit_find(unit, &d, &to_v) != GS_OK || d != VD_VOLTAGE))
            return gs_fail(e, "sensitivity= divides a voltage, but '%s' is in '%s'", c->name, unit);
        *factor = to_v / sens;
        snprintf(unit, usize, "%s", sens_unit);
    }
    if (o->unit && o->unit[0] && strcmp(o->unit, unit)) {
        if (!unit[0]) {
            /* declared, not converted: the file did not say */
            vib_dim d;
            double f;
            if (vib_unit_find(o->unit, &d, &f) != GS_OK && strlen(o->unit) >= usize)
                return gs_fail(e, "unit= takes at most %zu characters, got '%s'", usize - 1, o->unit);
            snprintf(unit, usize, "%s", o->unit);
        } else {
            double f;
            gs_err ce;
            if (vib_convert_factor(unit, o->unit, &f, &ce) != GS_OK)
                return gs_fail(e, "'%s' is in '%s': %s", c->name, unit, ce.msg);
            *factor *= f;
            snprintf(unit, usize, "%s", o->unit);
        }
    }
    return GS_OK;
}

static int speed_plan(const gs_sigset *set, const import_info *info, const char *rpm, double *rpm_out, char *src,
                      size_t ssize, gs_err *e)
{
    (void)set;
    for (size_t i = 0; i < info->nscalars; i++)
        if (!strcmp(info->scalar[i].name, rpm)) {
            double v = info->scalar[i].v;
            if (!(v > 0) || !isfinite(v))
                return gs_fail(e, "rpm=%s: the scalar is %g, not a positive speed", rpm, v);
            *rpm_out = v;
            snprintf(src, ssize, "rpm=%.9g (%s)", v, rpm);
            return GS_OK;
        }
    gs_err qe;
    double rad_s;
    if (quantity_parse(rpm, Q_SPEED, "rpm", "rpm", &rad_s, &qe) == GS_OK) {
        *rpm_out = rad_s * 60 / (2 * PI);     /* a set's constant speed is in rpm (sigset.h) */
        if (!(rad_s > 0))
            return gs_fail(e, "rpm must be a positive speed, got '%s'", rpm);
        snprintf(src, ssize, "rpm=%s", rpm);
        return GS_OK;
    }
    char has[400] = "";
    for (size_t i = 0; i < info->nscalars; i++)
        import_list_add(has, sizeof has, "%s", info->scalar[i].name);
    return gs_fail(e, "rpm= takes a speed (1797, 30Hz) or the name of a scalar in the file (%s%s), got '%s'",
                   has[0] ? "it has: " : "it has none", has, rpm);
}

int import_apply(gs_sigset *set, const import_info *info, const import_opts *o, gs_err *e)
{
    char name[SIGSET_NAME_MAX];
    if (o->as) {
        if (!sigset_name_ok(o->as))
            return gs_fail(e, "as= takes a set name (a letter, then letters, digits or _, at most %d), got '%s'",
                           SIGSET_NAME_MAX - 1, o->as);
        str_copy(name, o->as, sizeof name);
    } else
        import_set_name(set->origin, name, sizeof name);
    /* columns= : which, in what order */
    size_t keep[SIGSET_COLS_MAX], nkeep = 0;
    if (o->columns) {
        /* whole: 64 names of 31 bytes do not fit in a fixed list, and a
         * name cut at its end could be another column's */
        char *list = strdup(o->columns);
        if (!list)
            return gs_fail(e, "out of memory");
        int rc = GS_OK;
        for (char *save, *tok = strtok_r(list, ",", &save); tok && rc == GS_OK; tok = strtok_r(NULL, ",", &save)) {
            size_t i;
            for (i = 0; i < set->ncols && strcmp(set->col[i].name, tok); i++)
                ;
            if (i == set->ncols) {
                char has[600] = "";
                for (size_t j = 0; j < set->ncols; j++)
                    import_list_add(has, sizeof has, "%s", set->col[j].name);
                rc = gs_fail(e, "'%s' has no column '%s' (it has: %s)", set->origin, tok, has);
                break;
            }
            for (size_t j = 0; j < nkeep && rc == GS_OK; j++)
                if (keep[j] == i)
                    rc = gs_fail(e, "columns= names '%s' twice", tok);
            if (rc == GS_OK && nkeep < SIGSET_COLS_MAX)
                keep[nkeep++] = i;
        }
        free(list);
        if (rc != GS_OK)
            return GS_ERR;
        if (nkeep == 0)
            return gs_fail(e, "columns= names no column");
    } else
        for (size_t i = 0; i < set->ncols; i++)
            keep[nkeep++] = i;
    /* units: planned for every kept column before any changes */
    double sens = 0, factor[SIGSET_COLS_MAX];
    char sens_unit[24] = "", unit[SIGSET_COLS_MAX][24];
    if (o->sensitivity && vib_sensitivity_parse(o->sensitivity, &sens, sens_unit, sizeof sens_unit, e) != GS_OK)
        return GS_ERR;
    for (size_t k = 0; k < nkeep; k++)
        if (unit_plan(&set->col[keep[k]], o, sens, sens_unit, &factor[k], unit[k], sizeof unit[k], e) != GS_OK)
            return GS_ERR;
    double rpm = 0;
    char src[128] = "";
    if (o->rpm && speed_plan(set, info, o->rpm, &rpm, src, sizeof src, e) != GS_OK)
        return GS_ERR;
    if (o->spr && o->rpm)
        return gs_fail(e, "give rpm= or spr=, not both (spr= is the speed of a record without a sampling rate)");
    if (o->spr < 0 || !isfinite(o->spr))
        return gs_fail(e, "spr must be a positive number of samples per revolution, got %g", o->spr);
    if (o->fs < 0 || !isfinite(o->fs))
        return gs_fail(e, "fs must be a positive rate, got %g Hz", o->fs);
    /* a time column is data: fs= may not contradict it */
    if (o->fs > 0 && info->time_fs > 0 && fabs(o->fs - info->time_fs) > 1e-6 * o->fs)
        return gs_fail(e, "fs=%g Hz contradicts the file's time column (%.9g Hz)", o->fs, info->time_fs);
    /* nothing can fail from here */
    sig_column kept[SIGSET_COLS_MAX];
    int used[SIGSET_COLS_MAX] = {0};
    for (size_t k = 0; k < nkeep; k++) {
        kept[k] = set->col[keep[k]];
        used[keep[k]] = 1;
        sig_column *c = &kept[k];
        if (factor[k] != 1)
            for (size_t i = 0; i < c->n; i++)
                c->x[i] *= factor[k];
        str_copy(c->unit, unit[k], sizeof c->unit);
        if (o->fs > 0)
            c->fs = o->fs;
    }
    for (size_t i = 0; i < set->ncols; i++)
        if (!used[i])
            free(set->col[i].x);
    for (size_t k = 0; k < nkeep; k++)
        set->col[k] = kept[k];
    for (size_t i = nkeep; i < set->ncols; i++)
        memset(&set->col[i], 0, sizeof set->col[i]);
    set->ncols = nkeep;
    str_copy(set->name, name, sizeof set->name);
    if (o->rpm) {
        set->speed = SPEED_CONST;
        set->rpm_const = rpm;
        str_copy(set->speed_source, src, sizeof set->speed_source);
    } else if (o->spr > 0) {
        set->speed = SPEED_SPR;
        set->spr_const = o->spr;
        snprintf(set->speed_source, sizeof set->speed_source, "spr=%.9g samples per revolution", o->spr);
    }
    return GS_OK;
}
