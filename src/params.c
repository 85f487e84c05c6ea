/* params.c - the parameter table and value parsing (see params.h). */
#include "params.h"
#include "strutil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const param_def table[P_COUNT] = {
#define P(id, name, group, type, kind, unit, def, min, max, text, help, source) \
    [P_##id] = {name, group, type, kind, unit, def, min, max, text, help, source},
#include "params.def"
#undef P
};

static const char *const groups[] = {
    "geometry", "inertia", "support", "mesh", "fault", "operation", "run",
    "analysis", "output", "bearing", NULL,
};

const param_def *param_def_of(param_id id)
{
    return (id >= 0 && id < P_COUNT) ? &table[id] : NULL;
}

int param_find(const char *name)
{
    for (int i = 0; i < P_COUNT; i++)
        if (strcmp(table[i].name, name) == 0)
            return i;
    return -1;
}

const char *param_suggest(const char *name)
{
    const char *best = NULL;
    int bestd = 1000;
    for (int i = 0; i < P_COUNT; i++) {
        int d = edit_distance(name, table[i].name);
        if (better_suggestion(name, table[i].name, d, best, bestd)) {
            bestd = d;
            best = table[i].name;
        }
    }
    return best && close_enough(name, bestd) ? best : NULL;
}

const char *const *param_groups(void)
{
    return groups;
}

int param_is_group(const char *name)
{
    for (int i = 0; groups[i]; i++)
        if (strcmp(groups[i], name) == 0)
            return 1;
    return 0;
}

/* Display-unit to SI factor of a parameter. */
static double factor_of(const param_def *d)
{
    double f = 1;
    if (d->unit[0] && unit_factor(d->kind, d->unit, &f) != GS_OK)
        f = NAN; /* a broken declaration: caught by the unit tests */
    return f;
}

int param_choice_count(param_id id)
{
    const param_def *d = &table[id];
    if (d->type == T_BOOL)
        return 2;
    if (d->type != T_ENUM)
        return 0;
    int n = 1;
    for (const char *c = d->text; *c; c++)
        n += *c == '|';
    return n;
}

const char *param_choice(param_id id, int i, char *buf, size_t n)
{
    const param_def *d = &table[id];
    if (d->type == T_BOOL) {
        str_copy(buf, i ? "on" : "off", n);
        return buf;
    }
    const char *c = d->text;
    for (int k = 0; k < i; k++) {
        c = strchr(c, '|');
        if (!c)
            return NULL;
        c++;
    }
    size_t l = strcspn(c, "|");
    if (l >= n)
        l = n - 1;
    memcpy(buf, c, l);
    buf[l] = '\0';
    return buf;
}

void param_default(param_id id, param_value *out)
{
    const param_def *d = &table[id];
    memset(out, 0, sizeof *out);
    switch (d->type) {
    case T_TEXT:
        str_copy(out->text, d->text, sizeof out->text);
        break;
    case T_AUTO:
    case T_RANGE:
        out->off = 1;
        break;
    case T_DBL:
        out->num = d->def * factor_of(d);
        break;
    default:
        out->num = d->def;
        break;
    }
}

void params_defaults(gs_params *p)
{
    for (int i = 0; i < P_COUNT; i++)
        param_default(i, &p->v[i]);
}

/* A range's bound as short as %g gives it, unless %g would round it
 * (16777216 is not 1.67772e+07). */
static void format_bound(double v, char *buf, size_t n)
{
    snprintf(buf, n, "%g", v);
    if (strtod(buf, NULL) != v)
        snprintf(buf, n, "%.15g", v);
}

/* "between 0 and 500 um" */
static void range_phrase(const param_def *d, char *buf, size_t n)
{
    char lo[32], hi[32];
    format_bound(d->min, lo, sizeof lo);
    format_bound(d->max, hi, sizeof hi);
    snprintf(buf, n, "between %s and %s%s%s", lo, hi, d->unit[0] ? " " : "", d->unit);
}

/* Parse one number of a parameter's kind and check it against the range. */
static int parse_number(const param_def *d, const char *text, double *si, gs_err *e)
{
    double v;
    if (number_beyond_range(text)) {
        /* 1e999: past the largest double, so past any range, said as typed */
        char range[96];
        range_phrase(d, range, sizeof range);
        return gs_fail(e, "%s must be %s, got %s", d->name, range, text);
    }
    v = 0;
    if (quantity_parse(text, d->kind, d->unit, d->name, &v, e) != GS_OK) {
        if (v == HUGE_VAL) {   /* 1e308km: past any range too, said as typed */
            char range[96];
            range_phrase(d, range, sizeof range);
            return gs_fail(e, "%s must be %s, got %s", d->name, range, text);
        }
        return GS_ERR;
    }
    double f = factor_of(d);
    double shown = v / f;
    /* Compare in the display unit with a relative slack of a few ulps, so
     * that "500um" is not refused as a hair above 500 um after conversion. */
    double slack = 1e-12 * fmax(fabs(d->min), fabs(d->max));
    if (shown < d->min - slack || shown > d->max + slack) {
        char range[96];
        range_phrase(d, range, sizeof range);
        double x;
        const char *unit;
        int bare_ratio = d->kind == Q_RATIO && number_split(text, &x, &unit) == GS_OK && !*unit;
        return gs_fail(e, "%s must be %s, got %g%s%s%s", d->name, range, shown,
                       d->unit[0] ? " " : "", d->unit,
                       bare_ratio && x > 1 ? " (a bare ratio is a fraction, 0.5 is 50 %: write 50% for a "
                                             "percentage)" : "");
    }
    *si = v;
    return GS_OK;
}

int param_parse(param_id id, const char *text, param_value *out, gs_err *e)
{
    const param_def *d = &table[id];
    param_value v;
    memset(&v, 0, sizeof v);
    char buf[128];

    switch (d->type) {
    case T_INT: {
        double x;
        const char *unit;
        char *end;
        errno = 0;
        long k = strtol(text, &end, 10);
        int overflow = errno == ERANGE;
        if (*end != '\0' || end == text)
            return gs_fail(e, "%s takes a whole number, got '%s'", d->name, text);
        if (!overflow && (number_split(text, &x, &unit) != GS_OK || *unit))
            return gs_fail(e, "%s takes a whole number, got '%s'", d->name, text);
        if (overflow || k < d->min || k > d->max) {
            /* beyond a long the number is said as typed, never as LONG_MAX */
            range_phrase(d, buf, sizeof buf);
            if (overflow)
                return gs_fail(e, "%s must be %s, got %s", d->name, buf, text);
            return gs_fail(e, "%s must be %s, got %ld", d->name, buf, k);
        }
        v.num = (double)k;
        break;
    }
    case T_DBL:
        if (parse_number(d, text, &v.num, e) != GS_OK)
            return GS_ERR;
        break;
    case T_AUTO:
        if (strcmp(text, "auto") == 0)
            v.off = 1;
        else if (parse_number(d, text, &v.num, e) != GS_OK)
            return GS_ERR;
        break;
    case T_BOOL:
        if (!strcmp(text, "on") || !strcmp(text, "yes") || !strcmp(text, "true") || !strcmp(text, "1"))
            v.num = 1;
        else if (!strcmp(text, "off") || !strcmp(text, "no") || !strcmp(text, "false") || !strcmp(text, "0"))
            v.num = 0;
        else
            return gs_fail(e, "%s takes on or off, got '%s'", d->name, text);
        break;
    case T_ENUM: {
        int n = param_choice_count(id), found = -1;
        for (int i = 0; i < n; i++)
            if (strcmp(param_choice(id, i, buf, sizeof buf), text) == 0)
                found = i;
        if (found < 0) {
            char list[256] = "";
            for (int i = 0; i < n; i++) {
                if (i)
                    strncat(list, i == n - 1 ? " or " : ", ", sizeof list - strlen(list) - 1);
                strncat(list, param_choice(id, i, buf, sizeof buf), sizeof list - strlen(list) - 1);
            }
            return gs_fail(e, "%s takes %s, got '%s'", d->name, list, text);
        }
        v.num = found;
        break;
    }
    case T_TEXT:
        if (text[0] == '\0')
            return gs_fail(e, "%s takes a non-empty value", d->name);
        if (strlen(text) >= sizeof v.text)
            return gs_fail(e, "%s is longer than %d characters", d->name, PARAM_TEXT_MAX - 1);
        for (const char *c = text; *c; c++)
            if ((unsigned char)*c < 0x20 || *c == 0x7f)
                return gs_fail(e, "%s must not contain control characters", d->name);
        str_copy(v.text, text, sizeof v.text);
        break;
    case T_RANGE: {
        if (strcmp(text, "off") == 0) {
            v.off = 1;
            break;
        }
        const char *colon = strchr(text, ':');
        if (!colon || colon == text || colon[1] == '\0')
            return gs_fail(e, "%s takes LO:HI such as 300:3000%s, or off, got '%s'",
                           d->name, d->unit, text);
        char first[128];
        size_t l = (size_t)(colon - text);
        if (l >= sizeof first)
            return gs_fail(e, "%s: value too long", d->name);
        memcpy(first, text, l);
        first[l] = '\0';
        /* "300:3000rpm": a bare first number takes the second one's unit */
        double x;
        const char *u1, *u2;
        if (number_split(first, &x, &u1) == GS_OK && *u1 == '\0' &&
            number_split(colon + 1, &x, &u2) == GS_OK && *u2) {
            snprintf(buf, sizeof buf, "%s%s", first, u2);
            str_copy(first, buf, sizeof first);
        }
        if (parse_number(d, first, &v.lo, e) != GS_OK ||
            parse_number(d, colon + 1, &v.hi, e) != GS_OK)
            return GS_ERR;
        if (v.lo == v.hi)
            return gs_fail(e, "%s needs two different speeds (a constant speed is the speed parameter)",
                           d->name);
        break;
    }
    }
    *out = v;
    return GS_OK;
}

/* The exact form of an SI value: the shortest number in the display unit
 * that reads back as si, else (no decimal number times the unit's factor
 * is si: 70.36398 Hz as rpm) the value in the kind's SI unit, whose factor
 * is 1, with that unit written.  Returns 1 when the display unit is used. */
static int format_exact_value(const param_def *d, double si, double f, char *buf, size_t n)
{
    static const char *const si_unit[Q_KIND_COUNT] = {
        [Q_LENGTH] = "m", [Q_SPEED] = "rad/s", [Q_FREQ] = "Hz", [Q_TIME] = "s", [Q_ANGLE] = "rad",
        [Q_MASS] = "kg", [Q_INERTIA] = "kgm^2", [Q_STIFFNESS] = "N/m", [Q_DAMPING] = "Ns/m",
        [Q_TSTIFFNESS] = "Nm/rad", [Q_TDAMPING] = "Nms/rad", [Q_TORQUE] = "Nm", [Q_PRESSURE] = "Pa",
        [Q_MEMORY] = "B", [Q_RATIO] = "",   /* a bare ratio is a fraction */
    };
    format_exact_scaled(buf, n, si, f);
    if (strtod(buf, NULL) * f == si || !si_unit[d->kind])
        return 1;
    char num[40];
    format_exact(num, sizeof num, si);
    snprintf(buf, n, "%s%s", num, si_unit[d->kind]);
    return 0;
}

static void format_with(param_id id, const param_value *v, char *buf, size_t n, int exact)
{
    const param_def *d = &table[id];
    char a[40], b[40];
    double f = factor_of(d);
    const char *sep = exact ? "" : " ";
    switch (d->type) {
    case T_INT:
        snprintf(buf, n, "%d", (int)v->num);
        return;
    case T_BOOL:
    case T_ENUM:
        param_choice(id, (int)v->num, buf, n);
        return;
    case T_TEXT:
        str_copy(buf, v->text, n);
        return;
    case T_AUTO:
        if (v->off) {
            str_copy(buf, "auto", n);
            return;
        }
        /* fall through */
    case T_DBL:
        if (exact && !format_exact_value(d, v->num, f, a, sizeof a)) {
            str_copy(buf, a, n);
            return;
        }
        if (!exact)
            snprintf(a, sizeof a, "%g", v->num / f);
        snprintf(buf, n, "%s%s%s", a, d->unit[0] ? sep : "", d->unit);
        return;
    case T_RANGE:
        if (v->off) {
            str_copy(buf, "off", n);
            return;
        }
        if (exact) {
            int da = format_exact_value(d, v->lo, f, a, sizeof a);
            int db = format_exact_value(d, v->hi, f, b, sizeof b);
            if (!da || !db) {
                /* each end with its own unit: a bare first end would take the second's */
                snprintf(buf, n, "%s%s:%s%s", a, da ? d->unit : "", b, db ? d->unit : "");
                return;
            }
        } else {
            snprintf(a, sizeof a, "%g", v->lo / f);
            snprintf(b, sizeof b, "%g", v->hi / f);
        }
        snprintf(buf, n, "%s:%s%s%s", a, b, sep, d->unit);
        return;
    }
}

void param_format(param_id id, const param_value *v, char *buf, size_t n)
{
    format_with(id, v, buf, n, 0);
}

void param_format_exact(param_id id, const param_value *v, char *buf, size_t n)
{
    format_with(id, v, buf, n, 1);
}

void param_format_range(param_id id, char *buf, size_t n)
{
    const param_def *d = &table[id];
    switch (d->type) {
    case T_BOOL:
        str_copy(buf, "on|off", n);
        return;
    case T_ENUM:
        str_copy(buf, d->text, n);
        return;
    case T_TEXT:
        str_copy(buf, "text", n);
        return;
    default:
        break;
    }
    char lo[32], hi[32];
    format_bound(d->min, lo, sizeof lo);
    format_bound(d->max, hi, sizeof hi);
    snprintf(buf, n, "%s%s .. %s%s%s%s", d->type == T_AUTO ? "auto or " : "",
             lo, hi, d->unit[0] ? " " : "", d->unit, d->type == T_RANGE ? ", LO:HI or off" : "");
}

int param_equal(param_id id, const param_value *a, const param_value *b)
{
    switch (table[id].type) {
    case T_TEXT:
        return strcmp(a->text, b->text) == 0;
    case T_AUTO:
        return a->off == b->off && (a->off || a->num == b->num);
    case T_RANGE:
        return a->off == b->off && (a->off || (a->lo == b->lo && a->hi == b->hi));
    default:
        return a->num == b->num;
    }
}

int params_equal(const gs_params *a, const gs_params *b)
{
    for (int i = 0; i < P_COUNT; i++)
        if (!param_equal(i, &a->v[i], &b->v[i]))
            return 0;
    return 1;
}

int params_check(const gs_params *p, gs_err *e)
{
    double duration = params_num(p, P_DURATION), settle = params_num(p, P_SETTLE);
    if (settle >= duration)
        return gs_fail(e, "settle (%g s) must be shorter than duration (%g s)", settle, duration);
    double fs = params_num(p, P_FS);
    if (duration * fs < 2)
        return gs_fail(e, "duration x fs gives fewer than 2 samples (%g s at %g Hz)", duration, fs);
    return GS_OK;
}

double params_effective_tout(const gs_params *p)
{
    if (!p->v[P_TOUT].off)
        return params_num(p, P_TOUT);
    return params_num(p, P_TIN) * params_num(p, P_Z2) / params_num(p, P_Z1) *
           params_num(p, P_Z4) / params_num(p, P_Z3);
}
