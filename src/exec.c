/* exec.c - see exec.h */
#define _POSIX_C_SOURCE 200809L
#include "exec.h"
#include "strutil.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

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
 * from a variable; the count is then a lower bound and the line says so).
 * Only a regular file is read ahead (bounded as the run reads it); a pipe
 * or a device is not known. */
static int runs_in_file(gs_ctx *ctx, FILE *f)
{
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode))
        return 0;
    long at = ftell(f);
    if (at < 0)
        return 0;
    lex_reader rd;
    lex_reader_init(&rd, f, LEX_SCRIPT_MAX);
    int n = 0;
    gs_err e;
    while (lex_read_line(&rd, &e) > 0) {
        lex_line l;
        if (lex_split(rd.line, ctx->args.argc ? &ctx->args : NULL, &l, &e) == GS_OK) {
            n += runs_in(&l);
            lex_free(&l);
        }
    }
    lex_reader_free(&rd);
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
        /* Ctrl-C stops the line whatever onerror says: a run keeps its
         * signals, the commands after it do not run.  In a file the file
         * says so (exec_stream); at the prompt only when something is left
         * out; from -c always, and the status is 1. */
        if (gs_interrupted) {
            int left = i + 1 < l.ncmd;
            if (!ctx->src && (!ctx->interactive || left)) {
                cmd_fail(ctx, "interrupted (Ctrl-C): the rest of the line is not run");
                exec_report(ctx);
                ctx->failures++;
                rc = GS_ERR;
            }
            break;
        }
    }
    lex_free(&l);
    fflush(ctx->out);
    return rc;
}

static int exec_reader(gs_ctx *ctx, FILE *f, const char *name, size_t max_total)
{
    const char *saved_src = ctx->src;
    int saved_line = ctx->line;
    int rc = GS_OK, got;
    ctx->src = name;
    if (ctx->depth <= 1 && !ctx->interactive) {
        ctx->runs_total = runs_in_file(ctx, f);
        ctx->runs_done = 0;
    }
    lex_reader rd;
    lex_reader_init(&rd, f, max_total);
    gs_err e;
    while (!ctx->quit && (got = lex_read_line(&rd, &e)) != 0) {
        ctx->line = rd.lineno;
        if (got < 0) {
            /* a read that Ctrl-C interrupted (a pipe waiting) is said below */
            if (!(errno == EINTR && gs_interrupted)) {
                cmd_fail_err(ctx, &e);
                exec_report(ctx);
                ctx->failures++;
                rc = GS_ERR;
                break;
            }
        } else if (exec_line(ctx, rd.line) != GS_OK) {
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
    lex_reader_free(&rd);
    ctx->src = saved_src;
    ctx->line = saved_line;
    return rc;
}

int exec_stream(gs_ctx *ctx, FILE *f, const char *name)
{
    return exec_reader(ctx, f, name, 0);
}

int exec_file(gs_ctx *ctx, const char *path)
{
    if (ctx->depth >= MAX_SOURCE_DEPTH)
        return cmd_fail(ctx, "'%s': command files nest deeper than %d (does it source itself?)",
                        path, MAX_SOURCE_DEPTH);
    FILE *f;
    int refused;
    if (lex_open(path, LEX_SCRIPT_MAX, "command file", &f, &refused, &ctx->err) != GS_OK)
        return GS_ERR;
    ctx->depth++;
    int rc = exec_reader(ctx, f, path, LEX_SCRIPT_MAX);
    ctx->depth--;
    fclose(f);
    return rc;
}

int exec_script(gs_ctx *ctx, const char *path)
{
    FILE *f;
    int refused;
    if (lex_open(path, LEX_SCRIPT_MAX, "command file", &f, &refused, &ctx->err) != GS_OK) {
        exec_report(ctx);
        ctx->failures++;
        return refused ? 1 : 2;
    }
    ctx->depth = 1;
    exec_reader(ctx, f, path, LEX_SCRIPT_MAX);
    ctx->depth = 0;
    fclose(f);
    return 0;
}

int exec_lines(gs_ctx *ctx, int n, char *const *lines)
{
    /* the runs of every line, so that progress says "run 2/3" across them */
    int runs = 0;
    for (int i = 0; i < n; i++) {
        lex_line l;
        gs_err e;
        if (lex_split(lines[i], NULL, &l, &e) == GS_OK) {
            runs += runs_in(&l);
            lex_free(&l);
        }
    }
    ctx->runs_total = runs;
    ctx->runs_done = 0;
    int rc = GS_OK;
    for (int i = 0; i < n && !ctx->quit; i++) {
        if (exec_line(ctx, lines[i]) != GS_OK) {
            rc = GS_ERR;
            if (gs_interrupted || params_int(&ctx->session->params, P_ONERROR) == 0)
                break;
        }
    }
    return rc;
}
