/* exec.c - see exec.h */
#define _POSIX_C_SOURCE 200809L
#include "exec.h"
#include "strutil.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SOURCE_DEPTH 16

void exec_report(gs_ctx *ctx)
{
    if (ctx->err.msg[0] == '\0')
        return;
    str_one_line(ctx->err.msg, sizeof ctx->err.msg);     /* a quoted newline or ESC shown, not sent */
    fflush(ctx->out);
    if (ctx->interactive && !ctx->src)
        fprintf(ctx->err_out, "error: %s\n", ctx->err.msg);
    else if (ctx->interactive)
        fprintf(ctx->err_out, "error: %s:%d: %s\n", ctx->src, ctx->line, ctx->err.msg);
    else if (ctx->src)
        fprintf(ctx->err_out, "gearscope: %s:%d: %s\n", ctx->src, ctx->line, ctx->err.msg);
    else
        fprintf(ctx->err_out, "gearscope: %s\n", ctx->err.msg);
    ctx->err.msg[0] = '\0';
}

static int run_command(gs_ctx *ctx, lex_cmd *c)
{
    const char *name = c->argv[0].text;
    const command_def *def = command_find(name);
    if (!def) {
        const char *near = command_suggest(name);
        if (param_find(name) >= 0)
            return cmd_fail(ctx, "unknown command '%s' (to change the parameter, type: set %s VALUE)",
                            name, name);
        if (near)
            return cmd_fail(ctx, "unknown command '%s' (did you mean '%s'?)", name, near);
        return cmd_fail(ctx, "unknown command '%s' (help lists the commands)", name);
    }
    ctx->err.msg[0] = '\0';
    if (def->no_args && c->argc > 1)
        return cmd_fail(ctx, "%s takes no arguments", def->name);
    return def->run(ctx, c->argc - 1, c->argv + 1);
}

static int runs_in(const lex_line *l)
{
    int n = 0;
    for (int i = 0; i < l->ncmd; i++)
        n += l->cmd[i].argc > 0 && !strcmp(l->cmd[i].argv[0].text, "run");
    return n;
}

/* The runs a script holds, so that the progress of each can say which of
 * how many it is (a sourced file's runs are not counted: its name may come
 * from a variable; the count is then a lower bound and the line says so). */
static int runs_in_file(gs_ctx *ctx, FILE *f)
{
    long at = ftell(f);
    if (at < 0)
        return 0;       /* a pipe: not known */
    char *line = NULL;
    size_t cap = 0;
    int n = 0;
    while (getline(&line, &cap, f) >= 0) {
        lex_line l;
        gs_err e;
        if (lex_split(line, ctx->args.argc ? &ctx->args : NULL, &l, &e) == GS_OK) {
            n += runs_in(&l);
            lex_free(&l);
        }
    }
    free(line);
    clearerr(f);
    fseek(f, at, SEEK_SET);
    return n;
}

int exec_line(gs_ctx *ctx, const char *line)
{
    lex_line l;
    gs_err e;
    if (lex_split(line, ctx->args.argc ? &ctx->args : NULL, &l, &e) != GS_OK) {
        cmd_fail_err(ctx, &e);
        exec_report(ctx);
        ctx->failures++;
        return GS_ERR;
    }
    /* a -c line: its runs are all there is */
    if (!ctx->src && !ctx->interactive && ctx->depth == 0 && !ctx->runs_total) {
        ctx->runs_total = runs_in(&l);
        ctx->runs_done = 0;
    }
    int rc = GS_OK;
    for (int i = 0; i < l.ncmd && !ctx->quit; i++) {
        if (run_command(ctx, &l.cmd[i]) != GS_OK) {
            exec_report(ctx);
            ctx->failures++;
            rc = GS_ERR;
            if (params_int(&ctx->session->params, P_ONERROR) == 0)
                break;
        }
    }
    lex_free(&l);
    fflush(ctx->out);
    return rc;
}

int exec_stream(gs_ctx *ctx, FILE *f, const char *name)
{
    const char *saved_src = ctx->src;
    int saved_line = ctx->line;
    char *line = NULL;
    size_t cap = 0;
    int rc = GS_OK, lineno = 0;
    ctx->src = name;
    if (ctx->depth <= 1 && !ctx->interactive) {
        ctx->runs_total = runs_in_file(ctx, f);
        ctx->runs_done = 0;
    }
    while (!ctx->quit && getline(&line, &cap, f) >= 0) {
        ctx->line = ++lineno;
        if (exec_line(ctx, line) != GS_OK) {
            rc = GS_ERR;
            if (params_int(&ctx->session->params, P_ONERROR) == 0)
                break;
        }
        /* Ctrl-C stops a run at its next step and keeps its signals; the
         * rest of the file does not run */
        if (gs_interrupted) {
            cmd_fail(ctx, "interrupted (Ctrl-C): the rest of the file is not run");
            exec_report(ctx);
            ctx->failures++;
            rc = GS_ERR;
            break;
        }
    }
    free(line);
    ctx->src = saved_src;
    ctx->line = saved_line;
    return rc;
}

int exec_file(gs_ctx *ctx, const char *path)
{
    if (ctx->depth >= MAX_SOURCE_DEPTH)
        return cmd_fail(ctx, "'%s': command files nest deeper than %d (does it source itself?)",
                        path, MAX_SOURCE_DEPTH);
    FILE *f = fopen(path, "r");
    if (!f)
        return cmd_fail(ctx, "cannot open '%s': %s", path, strerror(errno));
    ctx->depth++;
    int rc = exec_stream(ctx, f, path);
    ctx->depth--;
    fclose(f);
    return rc;
}
