/* cmd_params.c - set, show, reset: the parameter registry at the prompt. */
#include "cmd.h"
#include "session_ops.h"
#include "strutil.h"

#include <string.h>

/* The value as shown, with what "auto" stands for. */
static void shown_value(const gs_params *p, int id, char *buf, size_t n)
{
    param_format(id, &p->v[id], buf, n);
    if (id == P_TOUT && p->v[id].off) {
        char tmp[64];
        snprintf(tmp, sizeof tmp, "auto (%g Nm)", params_effective_tout(p));
        str_copy(buf, tmp, n);
    }
}

/* Column widths of a listing: wide enough for every row of the groups it
 * shows (a long path or range only widens its own row past the cap). */
typedef struct show_widths {
    int name, value, range;
} show_widths;

#define SHOW_VALUE_MAX 24
#define SHOW_RANGE_MAX 40

static void show_row_texts(const gs_params *p, int id, char *value, size_t nv, char *range, size_t nr)
{
    shown_value(p, id, value, nv);
    param_format_range(id, range, nr);
}

static void widen_for_group(const gs_params *p, const char *group, show_widths *w)
{
    for (int i = 0; i < P_COUNT; i++) {
        if (strcmp(param_def_of(i)->group, group) != 0)
            continue;
        char value[PARAM_TEXT_MAX + 32], range[96];
        show_row_texts(p, i, value, sizeof value, range, sizeof range);
        int nn = (int)strlen(param_def_of(i)->name), nv = (int)strlen(value), nr = (int)strlen(range);
        w->name = nn > w->name ? nn : w->name;
        w->value = nv > w->value && nv <= SHOW_VALUE_MAX ? nv : w->value;
        w->range = nr > w->range && nr <= SHOW_RANGE_MAX ? nr : w->range;
    }
}

static void show_one_line(gs_ctx *ctx, int id, const show_widths *w)
{
    const gs_params *p = &ctx->session->params;
    const param_def *d = param_def_of(id);
    char value[PARAM_TEXT_MAX + 32], range[96];
    param_value def;
    param_default(id, &def);
    show_row_texts(p, id, value, sizeof value, range, sizeof range);
    int changed = !param_equal(id, &p->v[id], &def);
    fprintf(ctx->out, "  %-*s = %-*s %c %-*s  %s\n", w->name, d->name, w->value, value, changed ? '*' : ' ',
            w->range, range, d->source);
}

void show_param_details(gs_ctx *ctx, int id)
{
    const gs_params *p = &ctx->session->params;
    const param_def *d = param_def_of(id);
    char value[PARAM_TEXT_MAX + 32], range[96], defs[PARAM_TEXT_MAX + 32];
    param_value def;
    param_default(id, &def);
    shown_value(p, id, value, sizeof value);
    param_format_range(id, range, sizeof range);
    param_format(id, &def, defs, sizeof defs);
    fprintf(ctx->out, "%s = %s\n", d->name, value);
    fprintf(ctx->out, "  %s\n", d->help);
    fprintf(ctx->out, "  group %s; range %s; default %s\n", d->group, range, defs);
    fprintf(ctx->out, "  source: %s\n", d->source);
}

static void show_group(gs_ctx *ctx, const char *group, const show_widths *w)
{
    fprintf(ctx->out, "%s\n", group);
    for (int i = 0; i < P_COUNT; i++)
        if (strcmp(param_def_of(i)->group, group) == 0)
            show_one_line(ctx, i, w);
}

static int not_a_name(gs_ctx *ctx, const char *what)
{
    const char *near = param_suggest(what);
    if (near)
        return cmd_fail(ctx, "unknown parameter '%s' (did you mean '%s'?)", what, near);
    return cmd_fail(ctx, "'%s' is neither a parameter nor a group (groups: geometry inertia "
                    "support mesh fault operation run analysis output)", what);
}

static int do_show(gs_ctx *ctx, int argc, lex_word *argv)
{
    const char *const *groups = param_groups();
    for (int i = 0; i < argc; i++)
        if (param_find(argv[i].text) < 0 && !param_is_group(argv[i].text))
            return not_a_name(ctx, argv[i].text);
    const gs_params *p = &ctx->session->params;
    show_widths w = {0, 0, 0};
    if (argc == 0) {
        for (int g = 0; groups[g]; g++)
            widen_for_group(p, groups[g], &w);
        for (int g = 0; groups[g]; g++)
            show_group(ctx, groups[g], &w);
        fprintf(ctx->out, "(* differs from the default; help NAME describes a parameter)\n");
        return GS_OK;
    }
    for (int i = 0; i < argc; i++)
        if (param_find(argv[i].text) < 0)
            widen_for_group(p, argv[i].text, &w);
    for (int i = 0; i < argc; i++) {
        int id = param_find(argv[i].text);
        if (id >= 0)
            show_param_details(ctx, id);
        else
            show_group(ctx, argv[i].text, &w);
    }
    return GS_OK;
}

const command_def cmd_show = {
    "show", do_show, "show [NAME|GROUP ...]",
    "show parameters with their units, ranges and sources",
    "Without arguments, lists every parameter by group: value, range and\n"
    "where its default comes from (the paper's Table 1, the project's model\n"
    "spec, or an assumption); a '*' marks values that differ from the\n"
    "default.  With a group name (geometry inertia support mesh fault\n"
    "operation run analysis output) lists that group; with a parameter name\n"
    "prints its value, meaning, range, default and source.",
    COMPLETE_SHOW,
    0,
    NULL, NULL, NULL,
};

static int do_set(gs_ctx *ctx, int argc, lex_word *argv)
{
    char *words[256];
    if (argc > 256)
        return cmd_fail(ctx, "set takes at most 256 words");
    for (int i = 0; i < argc; i++)
        words[i] = argv[i].text;
    return session_set_words(ctx->session, argc, words, &ctx->err);
}

const command_def cmd_set = {
    "set", do_set, "set NAME VALUE [NAME VALUE ...]",
    "change parameters (values take units: 50um, 1240rpm, 20kHz, 75%)",
    "Sets one or more parameters; NAME=VALUE works too.  A number without a\n"
    "unit is read in the parameter's display unit (show lists them); with a\n"
    "unit it is converted: lengths um mm m, speeds rpm Hz rad/s, frequencies\n"
    "Hz kHz, times s ms, angles deg rad, moduli Pa MPa GPa, and SI prefixes\n"
    "where sensible (MN/m, kNm).  A ratio is a fraction or a percentage with\n"
    "its %: overlap 0.75 and overlap 75% are the same, and a bare ratio is\n"
    "always a fraction, as scipy and MATLAB read it.  Switches take on or off,\n"
    "choices one of their names, ranges LO:HI (runup 300:3000rpm) or off.\n"
    "A value outside the allowed range, a unit of the wrong kind or an\n"
    "unknown name is refused with what is allowed, and then nothing of the\n"
    "command is applied.",
    COMPLETE_SET,
    0,
    NULL, NULL, NULL,
};

static int do_reset(gs_ctx *ctx, int argc, lex_word *argv)
{
    gs_params next = ctx->session->params;
    for (int i = 0; i < argc; i++)
        if (param_find(argv[i].text) < 0 && !param_is_group(argv[i].text))
            return not_a_name(ctx, argv[i].text);
    for (int id = 0; id < P_COUNT; id++) {
        int hit = argc == 0;
        for (int i = 0; i < argc; i++)
            hit |= !strcmp(argv[i].text, param_def_of(id)->name) ||
                   !strcmp(argv[i].text, param_def_of(id)->group);
        if (hit)
            param_default(id, &next.v[id]);
    }
    return session_set_params(ctx->session, &next, &ctx->err);
}

const command_def cmd_reset = {
    "reset", do_reset, "reset [NAME|GROUP ...]",
    "return parameters to their defaults (all of them without arguments)",
    "Returns the named parameters, or every parameter of the named groups, to\n"
    "the defaults of the paper session; without arguments, all of them.",
    COMPLETE_SHOW,
    0,
    NULL, NULL, NULL,
};
