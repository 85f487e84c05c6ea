/* cmd_sweep.c - sweep: parameter studies on local cores, GNU Parallel or
 * Slurm (docs/sweep.md); and the case runner, gearscope --case DIR N. */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "exec.h"
#include "export_fmt.h"
#include "sweep.h"
#include "strutil.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char *const engine_choices[] = {"local", "parallel", "slurm", NULL};
enum { ENGINE_LOCAL, ENGINE_PARALLEL, ENGINE_SLURM };

typedef struct sweep_options {
    opt_text do_cmds, out;
    opt_int engine, jobs;
    opt_text indicators, signals;
} sweep_options;

#define SWEEP_ENGINE_OPTS                                                                                   \
    OPT_CHOICE_(sweep_options, engine, "engine", engine_choices, "local", NULL,                             \
                "local: a pool of gearscope processes; parallel: GNU Parallel; slurm: a job array"),      \
    OPT_INT_(sweep_options, jobs, "jobs", 1, 4096, NULL, "the cores",                                      \
             "cases at once (slurm: the array's %K)")

static const opt_def sweep_option_table[] = {
    OPT_TEXT_(sweep_options, do_cmds, "do", NULL, NULL, "the commands each case runs, as one line (required)"),
    OPT_TEXT_(sweep_options, out, "out", NULL, NULL, "the study directory (required)"),
    SWEEP_ENGINE_OPTS,
    OPT_TEXT_(sweep_options, indicators, "indicators", "ay1", NULL,
              "signals whose indicators are features, a LIST, or none"),
    OPT_TEXT_(sweep_options, signals, "signals", "none", NULL,
              "also export each case's signals: csv, wav, wavf, flac, mat, mat73, uff, or none"),
    OPT_END,
};

static const opt_def sweep_run_table[] = {
    SWEEP_ENGINE_OPTS,
    OPT_END,
};

static const char *sweep_choice(int i)
{
    static const char *const sub[] = {"run", "status", "collect"};
    return i >= 0 && i < 3 ? sub[i] : NULL;
}

static int self_exe(gs_ctx *ctx, char *buf, size_t n)
{
    ssize_t r = readlink("/proc/self/exe", buf, n - 1);
    if (r <= 0 || (size_t)r >= n - 1)
        return cmd_fail(ctx, "sweep: cannot find the gearscope program (/proc/self/exe): %s", strerror(errno));
    buf[r] = '\0';
    return GS_OK;
}

static long cores(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? n : 1;
}

/* The progress bar of the local engine, on a terminal only. */
typedef struct bar_state {
    FILE *to;
    int shown;
} bar_state;

static void show_bar(void *arg, const sweep_tally *t)
{
    bar_state *b = arg;
    long end = t->done + t->failed;
    long fresh = end - t->skipped;
    char bar[21];
    int w = t->total ? (int)(20 * end / t->total) : 0;
    for (int i = 0; i < 20; i++)
        bar[i] = i < w ? '#' : '.';
    bar[20] = '\0';
    char eta[48] = "";
    if (fresh > 0 && t->wall > 0)
        snprintf(eta, sizeof eta, ", ETA %.0f s", t->wall / (double)fresh * (double)(t->total - end));
    char line[160];
    int n = snprintf(line, sizeof line, "sweep: [%s] %ld/%ld done, %ld failed, %ld running%s", bar, t->done, t->total,
                     t->failed, t->running, eta);
    fprintf(b->to, "\r%s%*s", line, b->shown > n ? b->shown - n : 0, "");
    fflush(b->to);
    if (n > b->shown)
        b->shown = n;
}

static void print_failed(gs_ctx *ctx, const sweep_study *st, long max)
{
    long shown = 0, failed = 0;
    for (long k = 1; k <= st->ncases; k++) {
        if (sweep_case_state(st, k) != CASE_FAILED)
            continue;
        failed++;
        if (shown < max) {
            char msg[600];
            sweep_case_error(st, k, msg, sizeof msg);
            fprintf(ctx->out, "sweep: case %ld failed: %s\n", k, msg);
            shown++;
        }
    }
    if (failed > shown)
        fprintf(ctx->out, "sweep: and %ld more failed cases (sweep status %s lists them)\n", failed - shown, st->dir);
}

/* Run the study on its engine and say how it went. */
static int run_study(gs_ctx *ctx, const sweep_study *st, const sweep_options *o)
{
    char exe[PATH_MAX];
    if (self_exe(ctx, exe, sizeof exe) != GS_OK)
        return GS_ERR;
    int jobs = o->jobs.given ? (int)o->jobs.v : (int)cores();
    sweep_tally t;
    int rc;
    switch (o->engine.v) {
    case ENGINE_SLURM:
        if (sweep_submit_slurm(st, exe, jobs, &t, &ctx->err) != GS_OK)
            return GS_ERR;
        if (!t.jobid[0])
            fprintf(ctx->out, "sweep: nothing to submit: %ld of %ld cases done\n", t.done, t.total);
        else
            fprintf(ctx->out, "sweep: %ld case%s submitted to Slurm as job %s (%d at once, %ld done before); "
                    "sweep status %s follows them\n", t.ran, t.ran == 1 ? "" : "s", t.jobid, jobs, t.skipped,
                    st->dir);
        return GS_OK;
    case ENGINE_PARALLEL:
        rc = sweep_run_parallel(st, exe, jobs, &t, &ctx->err);
        break;
    default: {
        bar_state b = {ctx->err_out, 0};
        sweep_hooks h = {&gs_interrupted, isatty(fileno(ctx->err_out)) ? show_bar : NULL, &b};
        gs_interrupted = 0;
        rc = sweep_run_local(st, exe, jobs, &h, &t, &ctx->err);
        if (b.shown)
            fprintf(ctx->err_out, "\r%*s\r", b.shown, "");
        break;
    }
    }
    if (rc != GS_OK)
        return GS_ERR;
    fprintf(ctx->out, "sweep: %s engine, %d job%s: %ld of %ld cases done (%ld run now, %ld done before), "
            "%ld failed, %.3g s wall\n", engine_choices[o->engine.v], jobs, jobs == 1 ? "" : "s", t.done, t.total,
            t.ran, t.skipped, t.failed, t.wall);
    print_failed(ctx, st, 10);
    if (t.failed || t.done < t.total)
        return cmd_fail(ctx, "sweep: %ld of %ld cases not done: sweep run %s redoes them", t.total - t.done, t.total,
                        st->dir);
    return GS_OK;
}

static int do_sweep_run(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc < 1 || argv[0].eq >= 0)
        return cmd_fail(ctx, "sweep run needs the study's DIR, as in sweep run DIR [engine=] [jobs=]");
    sweep_options o;
    if (opts_parse("sweep run", sweep_run_table, argc - 1, argv + 1, &o, &ctx->err) != GS_OK)
        return GS_ERR;
    sweep_study st;
    if (sweep_study_open(argv[0].text, &st, &ctx->err) != GS_OK)
        return GS_ERR;
    int rc = run_study(ctx, &st, &o);
    sweep_study_free(&st);
    return rc;
}

static int do_sweep_status(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc != 1 || argv[0].eq >= 0)
        return cmd_fail(ctx, "sweep status takes the study's DIR only, as in sweep status DIR");
    sweep_study st;
    if (sweep_study_open(argv[0].text, &st, &ctx->err) != GS_OK)
        return GS_ERR;
    sweep_tally t;
    int rc = sweep_status(&st, &t, &ctx->err);
    if (rc == GS_OK) {
        fprintf(ctx->out, "sweep status: %ld cases: %ld done, %ld failed, %ld running, %ld interrupted, %ld pending%s%s\n",
                t.total, t.done, t.failed, t.running, t.interrupted, t.pending, t.jobid[0] ? "; Slurm job " : "",
                t.jobid);
        print_failed(ctx, &st, 20);
    }
    sweep_study_free(&st);
    return rc;
}

static int do_sweep_collect(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc != 1 || argv[0].eq >= 0)
        return cmd_fail(ctx, "sweep collect takes the study's DIR only, as in sweep collect DIR");
    sweep_study st;
    if (sweep_study_open(argv[0].text, &st, &ctx->err) != GS_OK)
        return GS_ERR;
    sweep_tally t;
    int rc = sweep_collect(&st, &t, &ctx->err);
    if (rc == GS_OK)
        fprintf(ctx->out, "sweep collect: %ld rows (%ld done, %ld failed, %ld not run) to %s/results.csv; "
                "wall times in %s/timings.csv\n", t.total, t.done, t.failed, t.total - t.done - t.failed, st.dir,
                st.dir);
    sweep_study_free(&st);
    return rc;
}

static int do_sweep(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc >= 1 && argv[0].eq < 0) {
        const char *sub = argv[0].text;
        if (!strcmp(sub, "run"))
            return do_sweep_run(ctx, argc - 1, argv + 1);
        if (!strcmp(sub, "status"))
            return do_sweep_status(ctx, argc - 1, argv + 1);
        if (!strcmp(sub, "collect"))
            return do_sweep_collect(ctx, argc - 1, argv + 1);
        return cmd_fail(ctx, "sweep: unknown word '%s' (PARAM=VALUES ... do= out=, or sweep run|status|collect DIR)",
                        sub);
    }
    /* the parameters swept, then the options */
    sweep_study st;
    memset(&st, 0, sizeof st);
    lex_word *rest = calloc((size_t)argc + 1, sizeof *rest);
    if (!rest)
        return cmd_fail(ctx, "sweep: out of memory");
    int nrest = 0, rc = GS_ERR;
    for (int i = 0; i < argc; i++) {
        if (argv[i].eq <= 0) {
            rc = cmd_fail(ctx, "sweep: '%s' is not PARAM=VALUES or an option (do= out= engine= jobs= indicators=)",
                          argv[i].text);
            goto out;
        }
        char key[64];
        snprintf(key, sizeof key, "%.*s", argv[i].eq, argv[i].text);
        int id = param_find(key);
        if (id < 0 || opts_find(sweep_option_table, key)) {
            rest[nrest++] = argv[i];
            continue;
        }
        for (int a = 0; a < st.naxes; a++)
            if (st.axis[a].id == (param_id)id) {
                rc = cmd_fail(ctx, "sweep: %s= given twice", key);
                goto out;
            }
        if (st.naxes == SWEEP_AXES_MAX) {
            rc = cmd_fail(ctx, "sweep: at most %d parameters at once", SWEEP_AXES_MAX);
            goto out;
        }
        if (sweep_axis_parse((param_id)id, argv[i].text + argv[i].eq + 1, &st.axis[st.naxes], &ctx->err) != GS_OK)
            goto out;
        st.naxes++;
    }
    sweep_options o;
    if (opts_parse("sweep", sweep_option_table, nrest, rest, &o, &ctx->err) != GS_OK)
        goto out;
    if (st.naxes == 0) {
        rc = cmd_fail(ctx, "sweep: no parameter to sweep: give PARAM=LO:HI:N or PARAM=A,B,C (ecc=0:200um:5)");
        goto out;
    }
    if (!o.do_cmds.given || !o.do_cmds.v[0]) {
        rc = cmd_fail(ctx, "sweep: do= is required: the commands each case runs, as in do=\"run; peaks n=10\"");
        goto out;
    }
    if (!o.out.given || !o.out.v[0]) {
        rc = cmd_fail(ctx, "sweep: out= is required: the study's directory");
        goto out;
    }
    if (strlen(o.do_cmds.v) >= sizeof st.do_cmds || strlen(o.out.v) >= sizeof st.dir - 64) {
        rc = cmd_fail(ctx, "sweep: do= or out= is too long");
        goto out;
    }
    str_copy(st.do_cmds, o.do_cmds.v, sizeof st.do_cmds);
    str_copy(st.dir, o.out.v, sizeof st.dir);
    str_copy(st.indicators, strcmp(o.indicators.v, "none") ? o.indicators.v : "", sizeof st.indicators);
    if (strcmp(o.signals.v, "none")) {
        export_format f;
        gs_err fe;
        if (export_format_pick(o.signals.v, "", &f, &fe) != GS_OK) {
            rc = cmd_fail(ctx, "sweep: signals= must be csv, wav, wavf, flac, mat, mat73, uff or none, got '%s'",
                          o.signals.v);
            goto out;
        }
        str_copy(st.signals, o.signals.v, sizeof st.signals);
    }
    if (strchr(st.indicators, ' ')) {
        rc = cmd_fail(ctx, "sweep: indicators= takes NAME,NAME,... or none, got '%s'", o.indicators.v);
        goto out;
    }
    char exe[PATH_MAX];
    if (self_exe(ctx, exe, sizeof exe) != GS_OK || sweep_engine_check((int)o.engine.v, &ctx->err) != GS_OK)
        goto out;
    int existing;
    int jobs = o.jobs.given ? (int)o.jobs.v : (int)cores();
    if (sweep_study_write(&ctx->session->params, &st, exe, o.engine.v == ENGINE_SLURM ? 1 : jobs, &existing,
                          &ctx->err) != GS_OK)
        goto out;
    fprintf(ctx->out, "sweep: %ld cases (", st.ncases);
    for (int a = 0; a < st.naxes; a++)
        fprintf(ctx->out, "%s%s %d value%s", a ? " x " : "", param_def_of(st.axis[a].id)->name, st.axis[a].n,
                st.axis[a].n == 1 ? "" : "s");
    fprintf(ctx->out, ") %s %s\n", existing ? "already in" : "written to", st.dir);
    rc = run_study(ctx, &st, &o);
out:
    free(rest);
    sweep_study_free(&st);
    return rc;
}

/* signals= of the study: the current set's signals to cases/N/signals.EXT,
 * as export signals writes them (import reads them back). */
static int export_case_signals(gs_ctx *ctx, const sweep_study *st, long k)
{
    const char *f = st->signals;
    const char *ext = !strcmp(f, "wav") || !strcmp(f, "wavf") ? "wav"
                      : !strcmp(f, "mat73")                   ? "mat"
                                                              : f;
    char name[32], path[PATH_MAX + 64], q[2 * PATH_MAX + 160], line[2 * PATH_MAX + 256];
    snprintf(name, sizeof name, "signals.%s", ext);
    sweep_case_path(st, k, name, path, sizeof path);
    lex_quote(path, q, sizeof q);
    snprintf(line, sizeof line, "export signals file=%s format=%s", q, f);
    return exec_line(ctx, line);
}

/* gearscope --case DIR N: one case, in this process. */
int sweep_case_main(gs_ctx *ctx, const char *dir, const char *num)
{
    sweep_study st;
    gs_err e;
    char *end;
    errno = 0;
    long k = strtol(num, &end, 10);
    if (!*num || *end || errno) {
        fprintf(stderr, "gearscope: --case DIR N takes a case number, got '%s'\n", num);
        return 2;
    }
    if (sweep_study_open(dir, &st, &e) != GS_OK) {
        fprintf(stderr, "gearscope: %s\n", e.msg);
        return 1;
    }
    if (k >= 1 && k <= st.ncases && sweep_case_state(&st, k) == CASE_DONE) {
        sweep_study_free(&st);
        return 0;
    }
    if (sweep_case_begin(&st, k, &e) != GS_OK) {
        fprintf(stderr, "gearscope: %s\n", e.msg);
        sweep_study_free(&st);
        return 1;
    }
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    char path[PATH_MAX + 64];
    sweep_case_path(&st, k, "log", path, sizeof path);
    FILE *log = fopen(path, "w");
    char *errtext = NULL;
    size_t errlen = 0;
    FILE *errs = open_memstream(&errtext, &errlen);
    int rc = GS_ERR;
    if (!log || !errs) {
        gs_fail(&e, "sweep: case %ld: cannot write its log '%s': %s", k, path, strerror(errno));
    } else {
        ctx->out = log;
        ctx->err_out = errs;
        sweep_case_path(&st, k, "session.gss", path, sizeof path);
        if (session_load_file(ctx->session, path, &e) == GS_OK) {
            ctx->failures = 0;
            int r = exec_line(ctx, st.do_cmds);
            if (r == GS_OK && ctx->failures == 0 && !gs_interrupted && st.signals[0])
                r = export_case_signals(ctx, &st, k);
            fflush(errs);
            clock_gettime(CLOCK_MONOTONIC, &t1);
            if (r == GS_OK && ctx->failures == 0 && !gs_interrupted)
                rc = sweep_case_finish(ctx->session, &st, k,
                                       (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec), &e);
            else if (gs_interrupted)
                snprintf(e.msg, sizeof e.msg, "case %ld: interrupted", k);
            else
                snprintf(e.msg, sizeof e.msg, "%s", errtext && errtext[0] ? errtext : "a command of do= failed");
        }
    }
    if (errs) {
        fflush(errs);
        if (log && errtext && errtext[0])
            fputs(errtext, log);
    }
    if (rc != GS_OK) {
        /* the one-line messages, without the program's name */
        char *m = e.msg;
        if (!strncmp(m, "gearscope: ", 11))
            m += 11;
        m[strcspn(m, "\n")] = '\0';
        gs_err fe;
        sweep_case_fail(&st, k, m, &fe);
    }
    if (log)
        fclose(log);
    if (errs)
        fclose(errs);
    free(errtext);
    sweep_study_free(&st);
    ctx->out = stdout;
    ctx->err_out = stderr;
    return rc == GS_OK ? 0 : 1;
}

const command_def cmd_sweep = {
    "sweep", do_sweep,
    "sweep PARAM=LO:HI:N|A,B,C ... do=\"CMDS\" out=DIR [engine=local|parallel|slurm] [jobs=] [indicators=] [signals=] "
    "| sweep run|status|collect DIR",
    "parameter studies: many runs on local cores, GNU Parallel or a Slurm job array, one table of features",
    "Each PARAM=VALUES (a numeric parameter: LO:HI:N for N values evenly\n"
    "from LO to HI, or A,B,C; a unit written once applies to every value)\n"
    "is an axis; the cases are every combination, the first axis slowest,\n"
    "each the current session with its values.  out=DIR gets the study: a\n"
    "manifest, one session file per case, the do= commands and a job list;\n"
    "each case runs do= in its own gearscope process (gearscope --case DIR\n"
    "N) and writes its features atomically.  engine=local runs a pool of\n"
    "jobs= processes (default the cores) with a progress line; parallel\n"
    "runs GNU Parallel on the job list (--joblog, --resume-failed); slurm\n"
    "submits a job array (sbatch --array=LIST%jobs) and returns.  A rerun\n"
    "(the same sweep again, or sweep run DIR) skips done cases and redoes\n"
    "failed and interrupted ones.  sweep status DIR counts done, failed,\n"
    "running (squeue for Slurm), interrupted and pending cases; sweep\n"
    "collect DIR writes DIR/results.csv, a row per case: case, the swept\n"
    "parameters, status, the features (run summary, indicators of\n"
    "indicators=, the last peaks with their labels), error.  signals=FORMAT\n"
    "also exports each case's signals to DIR/cases/N/signals.EXT.\n"
    "docs/sweep.md.",
    COMPLETE_NONE, 0, sweep_choice, sweep_option_table, NULL,
};
