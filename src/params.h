/* params.h - the typed parameter registry.
 *
 * Every parameter of a session is declared once, in params.def: name, group,
 * type, unit, default, range, help and source.  `set`, `show`, `reset`,
 * `help`, completion, session files and the man page all read this table,
 * so a parameter added there appears everywhere.
 *
 * A gs_params holds one value per parameter, in SI.  It is a plain value
 * type: copy it, change the copy, check it, and assign it back, which is how
 * every command that sets parameters leaves the session untouched when any
 * part of its input is wrong. */
#ifndef PARAMS_H
#define PARAMS_H

#include "gs.h"
#include "units.h"

typedef enum param_type {
    T_INT,    /* whole number, range checked */
    T_DBL,    /* real number with a unit, range checked */
    T_BOOL,   /* on|off */
    T_ENUM,   /* one of the choices in `text` */
    T_TEXT,   /* a word or path (directory, signal name) */
    T_AUTO,   /* like T_DBL, or "auto" (derived from other parameters) */
    T_RANGE,  /* LO:HI with a unit, or "off" */
} param_type;

typedef enum param_id {
#define P(id, ...) P_##id,
#include "params.def"
#undef P
    P_COUNT
} param_id;

typedef struct param_def {
    const char *name;
    const char *group;
    param_type type;
    quantity_kind kind;
    const char *unit;     /* display unit ("" for none) */
    double def, min, max; /* display unit, as declared */
    const char *text;     /* enum choices "a|b|c", or the default text */
    const char *help;
    const char *source;
} param_def;

#define PARAM_TEXT_MAX 1024

typedef struct param_value {
    double num;      /* SI; T_BOOL 0/1, T_ENUM index of the choice */
    double lo, hi;   /* T_RANGE, SI */
    int off;         /* T_AUTO: "auto"; T_RANGE: "off" */
    char text[PARAM_TEXT_MAX];
} param_value;

typedef struct gs_params {
    param_value v[P_COUNT];
} gs_params;

const param_def *param_def_of(param_id id);
/* id of `name`, or -1 */
int param_find(const char *name);
/* closest known name (for "did you mean"), or NULL when nothing is close */
const char *param_suggest(const char *name);
/* NULL-terminated list of the group names, in declaration order */
const char *const *param_groups(void);
int param_is_group(const char *name);

/* Number of choices of an enum (or 2 for a bool) and the i-th one. */
int param_choice_count(param_id id);
const char *param_choice(param_id id, int i, char *buf, size_t n);

void param_default(param_id id, param_value *out);
void params_defaults(gs_params *p);

/* Parse the text form of a value ("50um", "on", "300:3000rpm") into *out,
 * with its range checked.  Nothing is written on failure. */
int param_parse(param_id id, const char *text, param_value *out, gs_err *e);

/* Format for people ("50 um") or for a session file ("50um", exact). */
void param_format(param_id id, const param_value *v, char *buf, size_t n);
void param_format_exact(param_id id, const param_value *v, char *buf, size_t n);
/* The range as a phrase: "0 .. 500 um", "torque|speed", "on|off". */
void param_format_range(param_id id, char *buf, size_t n);

int param_equal(param_id id, const param_value *a, const param_value *b);
int params_equal(const gs_params *a, const gs_params *b);

/* Checks that involve more than one parameter (a settle time inside the
 * duration, ...).  The gearbox's geometry is checked a layer up, by
 * gearbox_check, which also runs these. */
int params_check(const gs_params *p, gs_err *e);

/* The load torque in force: Tout, or Tin (z2/z1)(z4/z3) when it is auto. */
double params_effective_tout(const gs_params *p);

/* Convenience readers. */
static inline double params_num(const gs_params *p, param_id id) { return p->v[id].num; }
static inline int params_int(const gs_params *p, param_id id) { return (int)p->v[id].num; }
static inline const char *params_text(const gs_params *p, param_id id) { return p->v[id].text; }

#endif
