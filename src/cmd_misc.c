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
    if (argc > 1)
        return cmd_fail(ctx, "help takes one command or parameter name");
    const char *what = argv[0].text;
    const command_def *c = command_find(what);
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
    "help", do_help, "help [CMD|NAME]",
    "list the commands, or describe one command or parameter",
    "Without arguments, lists every command with a one-line summary.  With a\n"
    "command name, prints its usage and what it does; with a parameter name,\n"
    "its value, meaning, unit, range, default and source.",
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
    const signal_set *sg = &s->signals;
    if (sg->n == 0)
        status_row(ctx, w, "signals", "none (run makes them)");
    else
        status_row(ctx, w, "signals", "%zu samples at %g Hz over %.6g .. %.6g s, solver %s%s%s", sg->n, sg->fs,
                   sg->v[S_T][0], sg->v[S_T][sg->n - 1], sg->solver, sg->partial ? ", partial (stopped)" : "",
                   params_equal(&s->run_base, &s->params) ? "" : "; the parameters changed since");
    if (s->imported.ncols)
        status_row(ctx, w, "imported", "%zu signals of %zu samples from %s", s->imported.ncols, s->imported.n,
                   s->imported.path);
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
