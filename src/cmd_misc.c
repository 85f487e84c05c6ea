/* cmd_misc.c - help, status, quit. */
#include "cmd.h"
#include "strutil.h"
#include "viewtable.h"

#include <stdarg.h>
#include <string.h>

static void print_options(gs_ctx *ctx, const opt_def *opts)
{
    int w = 0;
    for (const opt_def *o = opts; o->name; o++)
        if ((int)strlen(o->name) + 1 > w)
            w = (int)strlen(o->name) + 1;
    for (const opt_def *o = opts; o->name; o++) {
        char name[48], line[512];
        snprintf(name, sizeof name, "%s=", o->name);
        opts_describe(o, line, sizeof line);
        fprintf(ctx->out, "  %-*s  %s\n", w, name, line);
    }
}

/* Does plot's option o apply to plot kind k?  from= and to= where the kind
 * has an axis to zoom; an option one kind owns only to that kind. */
static int plot_option_applies(const view_kind *k, const opt_def *o)
{
    static const char *const range_opts[][2] = {{"t0", "t1"}, {"f0", "f1"}, {"rpm0", "rpm1"}};
    static const quantity_kind range_kinds[] = {Q_TIME, Q_FREQ, Q_SPEED};
    for (int i = 0; i < 3; i++)
        if (!strcmp(o->name, range_opts[i][0]) || !strcmp(o->name, range_opts[i][1]))
            return k->plot_range == range_kinds[i];
    return view_kind_takes(k, o->name);
}

/* help CMD WORD: one of the command's choices (plot's kinds, export's
 * families), with the options that follow it. */
static int help_choice(gs_ctx *ctx, const command_def *c, const char *word)
{
    int i;
    for (i = 0; c->choice(i) && strcmp(c->choice(i), word); i++)
        ;
    if (!c->choice(i)) {
        char list[512] = "";
        for (int j = 0; c->choice(j); j++)
            if (strlen(list) + strlen(c->choice(j)) + 3 < sizeof list)
                strcat(strcat(list, j ? ", " : ""), c->choice(j));
        return cmd_fail(ctx, "help %s: no %s '%s' (%s takes: %s)", c->name,
                        c->choice_opts ? "family" : "kind", word, c->name, list);
    }
    const view_kind *k = view_kind_find(word);
    const opt_def *opts = c->choice_opts ? c->choice_opts(word) : c->opts;
    int plot = !c->choice_opts && k;
    fprintf(ctx->out, "usage: %s %s", c->name, word);
    for (const opt_def *o = opts; o && o->name; o++)
        if (!plot || plot_option_applies(k, o))
            fprintf(ctx->out, " [%s=]", o->name);
    fprintf(ctx->out, "\n");
    fprintf(ctx->out, "  %s", k ? k->summary : word);
    if (k && k->meta)
        fprintf(ctx->out, " (%s computes it)", k->computed_by->name);
    static const char *const range_unit[Q_KIND_COUNT] = {[Q_TIME] = "s", [Q_FREQ] = "Hz", [Q_SPEED] = "rpm"};
    if (plot && k->plot_range != Q_NONE)
        fprintf(ctx->out, "; %s= and %s= are in %s", range_option(k->plot_range, 0), range_option(k->plot_range, 1),
                range_unit[k->plot_range]);
    fprintf(ctx->out, "\n");
    if (opts && opts->name) {
        fprintf(ctx->out, "\noptions:\n");
        int w = 0;
        for (const opt_def *o = opts; o->name; o++)
            if ((!plot || plot_option_applies(k, o)) && (int)strlen(o->name) + 1 > w)
                w = (int)strlen(o->name) + 1;
        for (const opt_def *o = opts; o->name; o++) {
            if (plot && !plot_option_applies(k, o))
                continue;
            char name[48], line[512];
            snprintf(name, sizeof name, "%s=", o->name);
            opts_describe(o, line, sizeof line);
            fprintf(ctx->out, "  %-*s  %s\n", w, name, line);
        }
    }
    return GS_OK;
}

static int do_help(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc == 0) {
        fprintf(ctx->out, "commands (help CMD for its usage, help NAME for a parameter):\n");
        int w = 0;
        for (int i = 0; command_table[i]; i++)
            if ((int)strlen(command_table[i]->name) > w)
                w = (int)strlen(command_table[i]->name);
        for (int i = 0; command_table[i]; i++)
            fprintf(ctx->out, "  %-*s  %s\n", w, command_table[i]->name, command_table[i]->summary);
        fprintf(ctx->out, "values take units (50um, 1240rpm, 20kHz, 10s, 20deg, 75%%); "
                          "several commands on a line are separated by ';'\n");
        return GS_OK;
    }
    const char *what = argv[0].text;
    const command_def *c = command_find(what);
    if (argc == 2 && c && c->choice)
        return help_choice(ctx, c, argv[1].text);
    if (argc > 1)
        return cmd_fail(ctx, "help takes one command or parameter name, or a command and one of its "
                        "kinds (help plot spectrum, help export signals)");
    if (c) {
        fprintf(ctx->out, "usage: %s\n  %s\n\n%s\n", c->usage, c->summary, c->details);
        if (c->opts) {
            fprintf(ctx->out, "\noptions:\n");
            print_options(ctx, c->opts);
        }
        const opt_def *opts;
        char names[512];
        for (int i = 0; (i = command_choice_group(c, i, &opts, names, sizeof names)) > 0;)
            if (opts) {
                fprintf(ctx->out, "\noptions of %s %s:\n", c->name, names);
                print_options(ctx, opts);
            }
        return GS_OK;
    }
    int id = param_find(what);
    if (id >= 0) {
        show_param_details(ctx, id);
        return GS_OK;
    }
    const char *near = command_suggest(what);
    if (!near)
        near = param_suggest(what);
    if (near)
        return cmd_fail(ctx, "no command or parameter '%s' (did you mean '%s'?)", what, near);
    return cmd_fail(ctx, "no command or parameter '%s' (help lists the commands, show the parameters)",
                    what);
}

const command_def cmd_help = {
    "help", do_help, "help [CMD [KIND]|NAME]",
    "list the commands, or describe one command or parameter",
    "Without arguments, lists every command with a one-line summary.  With a\n"
    "command name, prints its usage and what it does; with a parameter name,\n"
    "its value, meaning, unit, range, default and source.  help plot KIND and\n"
    "help export WHAT describe one kind of picture or export: its usage, what\n"
    "it shows, and the options that apply to it.",
    COMPLETE_COMMAND,
    0,
    NULL, NULL, NULL,
};

/* status's rows: a label column as wide as the longest label status can
 * print (a view kind's name, such as orderspectrum), then the state. */
static int status_label_width(void)
{
    int w = (int)strlen("stiffness 1");
    for (int i = 0; view_at(i); i++)
        if ((int)strlen(view_at(i)->name) > w)
            w = (int)strlen(view_at(i)->name);
    return w;
}

static void status_row(gs_ctx *ctx, int w, const char *label, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void status_row(gs_ctx *ctx, int w, const char *label, const char *fmt, ...)
{
    fprintf(ctx->out, "%-*s  ", w, label);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(ctx->out, fmt, ap);
    va_end(ap);
    fputc('\n', ctx->out);
}

static int do_status(gs_ctx *ctx, int argc, lex_word *argv)
{
    (void)argc;
    (void)argv;
    const gs_session *s = ctx->session;
    const int w = status_label_width();
    gs_params defaults;
    params_defaults(&defaults);
    if (s->path[0])
        status_row(ctx, w, "session", "%s (%s%s)", s->name, s->path, s->modified ? ", changed since saved" : "");
    else
        status_row(ctx, w, "session", "%s (%s)", s->name, s->modified ? "not saved" : "built-in defaults");
    int n = 0;
    char names[512] = "";
    for (int i = 0; i < P_COUNT; i++)
        if (!param_equal(i, &s->params.v[i], &defaults.v[i])) {
            n++;
            if (strlen(names) + strlen(param_def_of(i)->name) + 2 < sizeof names) {
                strcat(names, " ");
                strcat(names, param_def_of(i)->name);
            }
        }
    if (n)
        status_row(ctx, w, "params", "%d of %d differ from the defaults:%s", n, P_COUNT, names);
    else
        status_row(ctx, w, "params", "all %d at the paper session's defaults", P_COUNT);
    for (int stage = 0; stage < 2; stage++) {
        const char *changed;
        const mesh_table *t = &s->stiffness.table[stage];
        char label[32];
        snprintf(label, sizeof label, "stiffness %d", stage + 1);
        if (gearbox_table_current(&s->stiffness, &s->params, stage, &changed))
            status_row(ctx, w, label, "current (%d points over %s, built in %.3g s)", t->n,
                       t->period > 3.1416 ? "one pinion revolution" : "one mesh cycle",
                       s->stiffness.build_seconds[stage]);
        else if (changed)
            status_row(ctx, w, label, "stale (%s changed; rebuilt when next needed)", changed);
        else
            status_row(ctx, w, label, "not computed");
    }
    const signal_set *sg = session_last_run(s);
    if (!sg)
        status_row(ctx, w, "signals", "none (run makes them)");
    else
        status_row(ctx, w, "signals", "%zu samples at %g Hz over %.6g .. %.6g s, solver %s%s%s", sg->n, sg->fs,
                   sg->v[S_T][0], sg->v[S_T][sg->n - 1], sg->solver, sg->partial ? ", partial (stopped)" : "",
                   params_equal(&s->run_base, &s->params) ? "" : "; the parameters changed since");
    for (int i = 0; i < s->nsets; i++) {
        const gs_sigset *set = s->sets[i];
        if (set->from_run)
            continue;
        status_row(ctx, w, "imported", "set %s: %zu signal%s of %zu samples from %s", set->name, set->ncols,
                   set->ncols == 1 ? "" : "s", set->ncols ? set->col[0].n : 0, set->origin);
    }
    for (int i = 0; view_at(i); i++) {
        const view_kind *k = view_at(i);
        const view_meta *m = k->meta(&s->views);
        if (m->valid)
            status_row(ctx, w, k->name, "%s of %s over %.6g .. %.6g %s%s", m->command, m->signal, m->from, m->to,
                       time_unit(m), view_current(s, m) ? "" : " (of earlier signals: recompute it)");
    }
    return GS_OK;
}

const command_def cmd_status = {
    "status", do_status, "status",
    "say what the session holds, what is computed and what is stale",
    "Prints the session's name and file, whether it changed since it was\n"
    "saved, which parameters differ from the defaults, and the state of each\n"
    "computed result.",
    COMPLETE_NONE,
    1,
    NULL, NULL, NULL,
};

static int do_quit(gs_ctx *ctx, int argc, lex_word *argv)
{
    (void)argc;
    (void)argv;
    if (ctx->interactive && !ctx->src && ctx->session->modified && !ctx->quit_warned) {
        ctx->quit_warned = 1;
        fprintf(ctx->err_out, "warning: session '%s' has unsaved changes (save FILE keeps them); "
                        "quit again to leave\n", ctx->session->name);
        return GS_OK;
    }
    ctx->quit = 1;
    return GS_OK;
}

const command_def cmd_quit = {
    "quit", do_quit, "quit",
    "leave gearscope (Ctrl-D does the same)",
    "Leaves gearscope; in a script, ends it.  At the prompt, a session with\n"
    "unsaved changes is pointed out once, and a second quit leaves.",
    COMPLETE_NONE,
    1,
    NULL, NULL, NULL,
};
