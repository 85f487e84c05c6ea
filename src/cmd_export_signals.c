/* cmd_export_signals.c - export signals: any set's signals to CSV, WAV,
 * FLAC, MAT or UFF (the writers are the session layer's, export_fmt.c). */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "csv.h"
#include "export_fmt.h"
#include "strutil.h"
#include "view_ops.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the parameters a run's export names in its provenance */
static const param_id run_params_shown[] = {
    P_ECC, P_GAMMA, P_DRIVE, P_SPEED, P_RUNUP, P_TIN, P_TOUT, P_DURATION, P_FS, P_SETTLE,
    P_SOLVER, P_RTOL, P_ATOL, P_AA_ORDER, P_AA_CUTOFF, P_TABLE_POINTS, P_FOUNDATION,
    P_CONTACT, P_BACKLASH, P_STE1, P_STE2, P_ZETA_M,
};

typedef struct export_signals_request {
    opt_text file, format, set, signals;
    opt_num from, to;
} export_signals_request;

const opt_def export_signals_options[] = {
    OPT_TEXT_(export_signals_request, file, "file", NULL, NULL, "the file to write (required)"),
    OPT_TEXT_(export_signals_request, format, "format", NULL, "by the extension, else csv",
              "csv, wav, wavf, flac, mat, mat73 or uff"),
    OPT_TEXT_(export_signals_request, set, "set", NULL, "the current set", "every signal of this set"),
    OPT_TEXT_(export_signals_request, signals, "signals", NULL, "all", "the signals, as a list (SET.NAME)"),
    OPT_QUANTITY_(export_signals_request, from, "t0", Q_TIME, "s", NULL, "the signals' start",
                  "the span's start in s"),
    OPT_QUANTITY_(export_signals_request, to, "t1", Q_TIME, "s", NULL, "the signals' end", "the span's end in s"),
    OPT_END,
};

#define EXPORT_MAX (SIGSET_COLS_MAX + S_COUNT)

/* the references of every signal of a set: a run's (but t) and its columns */
static size_t set_refs(const gs_sigset *set, char refs[][2 * SIGSET_NAME_MAX + 2], size_t max)
{
    size_t n = 0;
    if (set->run)
        for (int i = 0; i < S_COUNT && n < max; i++)
            if (i != S_T)
                snprintf(refs[n++], sizeof refs[0], "%s.%s", set->name, signal_name(i));
    for (size_t i = 0; i < set->ncols && n < max; i++)
        snprintf(refs[n++], sizeof refs[0], "%s.%s", set->name, set->col[i].name);
    return n;
}

int export_signals(gs_ctx *ctx, int argc, lex_word *argv)
{
    export_signals_request rq = {0};
    if (export_parse(ctx, "signals", export_signals_options, argc, argv, &rq, &rq.file) != GS_OK)
        return GS_ERR;
    gs_session *s = ctx->session;
    const char *cmd = "export signals";
    if (s->nsets == 0)
        return cmd_fail(ctx, "export signals: no signals yet: run the model (run) or import a file (import)");
    export_format fmt;
    gs_err e;
    if (export_format_pick(rq.format.given ? rq.format.v : NULL, rq.file.v, &fmt, &e) != GS_OK)
        return cmd_fail(ctx, "export signals: %s", e.msg);
    if (rq.set.given && rq.signals.given)
        return cmd_fail(ctx, "export signals: give set= or signals=, not both");
    static char refs[EXPORT_MAX][2 * SIGSET_NAME_MAX + 2];
    size_t nref = 0;
    if (rq.signals.given) {
        /* whole: 88 SET.NAME references do not fit a fixed list; a
         * reference too long to be one is refused, never cut into another */
        char *buf = strdup(rq.signals.v);
        if (!buf)
            return cmd_fail(ctx, "export signals: out of memory");
        for (char *save, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            const char *dot = strchr(tok, '.');
            if (!strcmp(dot ? dot + 1 : tok, "t"))
                continue;   /* the time axis is written with the signals */
            if (strlen(tok) >= sizeof refs[0]) {
                int rc = cmd_fail(ctx, "export signals: '%s' is not a signal (NAME or SET.NAME, each at most %d)",
                                  tok, SIGSET_NAME_MAX - 1);
                free(buf);
                return rc;
            }
            if (nref < EXPORT_MAX)
                str_copy(refs[nref++], tok, sizeof refs[0]);
        }
        free(buf);
        if (nref == 0)
            return cmd_fail(ctx, "export signals: signals= names none besides t (for example signals=ay1,dte1)");
    } else {
        const gs_sigset *set = session_set_find_const(s, rq.set.given ? rq.set.v : NULL);
        if (!set)
            return cmd_fail(ctx, "export signals: no signal set '%s' (signals lists them)", rq.set.v);
        nref = set_refs(set, refs, EXPORT_MAX);
    }
    static signal_view sv[EXPORT_MAX];
    export_col col[EXPORT_MAX];
    const gs_sigset *first = NULL;
    for (size_t i = 0; i < nref; i++) {
        if (view_find_signal(s, cmd, refs[i], &sv[i], &ctx->err) != GS_OK)
            return GS_ERR;
        view_span sp;
        if (view_pick_span(&sv[i], cmd, &rq.from, &rq.to, &sp, &ctx->err) != GS_OK)
            return GS_ERR;
        double fs = sv[i].per_sample ? 0 : sv[i].fs;
        col[i] = (export_col){sv[i].name, sv[i].unit, sv[i].x + sp.i0, sp.i1 - sp.i0, fs,
                              fs > 0 ? sp.from : 0, sv[i].domain == DOM_ANGLE};
        if (!first)
            first = sv[i].set;
    }
    /* names must differ within one file: two sets' signals of one name are
     * written as SET_NAME */
    static char unique[EXPORT_MAX][SIGSET_NAME_MAX * 2 + 2];
    for (size_t i = 0; i < nref; i++)
        for (size_t j = 0; j < nref; j++)
            if (i != j && !strcmp(sv[i].name, sv[j].name)) {
                snprintf(unique[i], sizeof unique[i], "%s_%s", sv[i].set->name, sv[i].name);
                col[i].name = unique[i];
                break;
            }
    char *command = csv_command_text(cmd, argc, argv);     /* whole, however long */
    if (!command)
        return cmd_fail(ctx, "%s: out of memory", cmd);
    const gs_params *runp = session_params_of_set(s, first);
    csv_doc d;
    int rc = csv_begin(&d, s, runp ? runp : &s->params, command, run_params_shown,
                       runp ? (int)(sizeof run_params_shown / sizeof run_params_shown[0]) : 0, &e);
    free(command);
    if (rc != GS_OK)
        return cmd_fail_err(ctx, &e);
    if (!first->from_run)
        fprintf(d.f, "# set: %s, %s from %s\n", first->name, first->format, first->origin);
    else if (first->run && first->run->partial)
        fprintf(d.f, "# partial: the run was stopped at t = %.9g s\n", first->run->v[S_T][first->run->n - 1]);
    if (fclose(d.f) != 0) {
        d.f = NULL;
        csv_discard(&d);
        return cmd_fail(ctx, "export signals: out of memory");
    }
    d.f = NULL;
    export_spec spec = {fmt, rq.file.v, params_int(&s->params, P_OVERWRITE), col, nref, d.text};
    double fullscale = 1;
    rc = export_write(&spec, &fullscale, &e);
    csv_discard(&d);
    if (rc != GS_OK)
        return cmd_fail(ctx, "export signals: %s", e.msg);
    if (fmt == EXPORT_CSV)
        fprintf(ctx->out, "exported %zu rows of %zu signals to %s\n", col[0].n, nref + (col[0].fs > 0),
                rq.file.v);
    else if (fmt == EXPORT_WAV || fmt == EXPORT_FLAC)
        fprintf(ctx->out, "exported %zu samples of %zu signal%s to %s (%s, 24-bit, full scale %.9g%s%s)\n",
                col[0].n, nref, nref == 1 ? "" : "s", rq.file.v, export_format_name(fmt), fullscale,
                col[0].unit[0] ? " " : "", col[0].unit);
    else
        fprintf(ctx->out, "exported %zu signal%s of %zu samples to %s (%s)\n", nref, nref == 1 ? "" : "s",
                col[0].n, rq.file.v, export_format_name(fmt));
    return GS_OK;
}
