/* opts.c - typed key=value options (see opts.h). */
#include "opts.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const opt_def *opts_find(const opt_def *opts, const char *name)
{
    for (const opt_def *o = opts; o && o->name; o++)
        if (!strcmp(o->name, name))
            return o;
    return NULL;
}

int opts_given(const opt_def *o, const void *request)
{
    return *(const int *)((const char *)request + o->offset);
}

void opts_names(const opt_def *opts, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (const opt_def *o = opts; o && o->name; o++) {
        if (used + strlen(o->name) + 3 >= n)
            break;
        used += (size_t)snprintf(buf + used, n - used, "%s%s=", used ? " " : "", o->name);
    }
}

const char *opts_default_text(const opt_def *o)
{
    return o->def ? o->def : o->def_note;
}

void opts_describe(const opt_def *o, char *buf, size_t n)
{
    const char *help = o->help ? o->help : o->type == OPT_PARAM ? param_def_of(o->param)->help : "";
    const char *def = opts_default_text(o);
    if (def)
        snprintf(buf, n, "%s (default %s)", help, def);
    else
        snprintf(buf, n, "%s", help);
}

/* "time or rpm", "a, b or c" */
static void choice_list(const char *const *choices, char *buf, size_t n)
{
    size_t used = 0, count = 0;
    while (choices[count])
        count++;
    buf[0] = '\0';
    for (size_t i = 0; i < count && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i == 0 ? "" : i + 1 == count ? " or " : ", ",
                                 choices[i]);
}

static void opt_reset(const opt_def *o, void *field)
{
    switch (o->type) {
    case OPT_TEXT: ((opt_text *)field)->v = NULL; break;
    case OPT_INT:
    case OPT_CHOICE: ((opt_int *)field)->v = 0; break;
    case OPT_PARAM:
    case OPT_QUANTITY:
    case OPT_POSITIVE: ((opt_num *)field)->v = 0; break;
    }
}

static int parse_value(const char *cmd, const opt_def *o, const char *text, void *field, gs_err *e)
{
    gs_err inner;
    switch (o->type) {
    case OPT_TEXT:
        ((opt_text *)field)->v = text;
        return GS_OK;
    case OPT_INT: {
        char *end;
        errno = 0;
        long v = strtol(text, &end, 10);
        if (!*text || *end || errno || v < o->lo || v > o->hi)
            return gs_fail(e, "%s: %s must be a whole number from %ld to %ld, got '%s'", cmd, o->name, o->lo,
                           o->hi, text);
        ((opt_int *)field)->v = v;
        return GS_OK;
    }
    case OPT_PARAM: {
        param_value v;
        if (param_parse(o->param, text, &v, &inner) != GS_OK)
            return gs_fail(e, "%s: %s", cmd, inner.msg);
        ((opt_num *)field)->v = v.num;
        return GS_OK;
    }
    case OPT_QUANTITY:
        if (quantity_parse(text, o->kind, o->unit, o->name, &((opt_num *)field)->v, &inner) != GS_OK)
            return gs_fail(e, "%s: %s", cmd, inner.msg);
        return GS_OK;
    case OPT_POSITIVE:
        if (positive_parse(text, o->name, o->unit ? o->unit : "", &((opt_num *)field)->v, &inner) != GS_OK)
            return gs_fail(e, "%s: %s", cmd, inner.msg);
        return GS_OK;
    case OPT_CHOICE: {
        for (long i = 0; o->choices[i]; i++)
            if (!strcmp(o->choices[i], text)) {
                ((opt_int *)field)->v = i;
                return GS_OK;
            }
        char list[256];
        choice_list(o->choices, list, sizeof list);
        return gs_fail(e, "%s: %s must be %s, got '%s'", cmd, o->name, list, text);
    }
    }
    return gs_fail(e, "%s: %s has an unknown type", cmd, o->name);
}

int opts_parse(const char *cmd, const opt_def *opts, int argc, lex_word *argv, void *request,
               gs_err *e)
{
    /* the structure first, as every key=value command checks it: the
     * words, then each value in the table's order */
    char allowed[256];
    opts_names(opts, allowed, sizeof allowed);
    size_t nopts = 0;
    while (opts[nopts].name)
        nopts++;
    const char *text[64] = {0};
    if (nopts > sizeof text / sizeof text[0])
        return gs_fail(e, "%s: too many options in its table", cmd);
    for (int i = 0; i < argc; i++) {
        const char *w = argv[i].text;
        if (argv[i].eq <= 0)
            return gs_fail(e, "%s: '%s' is not an option (options are key=value: %s)", cmd, w, allowed);
        size_t k;
        for (k = 0; k < nopts; k++)
            if (strlen(opts[k].name) == (size_t)argv[i].eq && !strncmp(w, opts[k].name, (size_t)argv[i].eq))
                break;
        if (k == nopts && ((argv[i].eq == 4 && !strncmp(w, "from", 4)) || (argv[i].eq == 2 && !strncmp(w, "to", 2))))
            /* the names every range had before issue 12 */
            return gs_fail(e, "%s: unknown option '%.*s' (ranges are named by their axis: t0= t1= for time, "
                           "f0= f1= for frequency, rpm0= rpm1= for speed; takes %s)", cmd, argv[i].eq, w, allowed);
        if (k == nopts)
            return gs_fail(e, "%s: unknown option '%.*s' (takes %s)", cmd, argv[i].eq, w, allowed);
        if (text[k])
            return gs_fail(e, "%s: %s= is given twice", cmd, opts[k].name);
        text[k] = w + argv[i].eq + 1;
    }
    for (size_t k = 0; k < nopts; k++) {
        void *field = (char *)request + opts[k].offset;
        int *given = field;     /* every opt_* starts with it */
        *given = text[k] != NULL;
        opt_reset(&opts[k], field);
        if (!text[k] && !opts[k].def)
            continue;
        if (parse_value(cmd, &opts[k], text[k] ? text[k] : opts[k].def, field, e) != GS_OK)
            return GS_ERR;
    }
    return GS_OK;
}
