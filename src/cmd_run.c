/* cmd_run.c - run, signals, modes: the dynamic model at the prompt. */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "csv.h"
#include "gearbox.h"
#include "integrate.h"
#include "session_ops.h"
#include "strutil.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>


/* Progress on the context's error stream when it is a terminal, wherever
 * the run comes from (the prompt, a script, -c), once a run has taken a
 * second; "\r" rewrites one line.  In a script of several runs the line
 * says which run of how many, and how far the script is by its runs. */
typedef struct progress_state {
    double start;
    int shown;              /* the longest line shown, 0: none */
    FILE *to;
    int run, runs;          /* this is run `run` of `runs` (runs < 2: say nothing of it) */
    double delay;           /* s of wall time before the first line */
} progress_state;

/* A run that ends within a second needs no progress line;
 * GEARSCOPE_PROGRESS_DELAY sets another wait (the tests' 0). */
static double progress_delay(void)
{
    const char *env = getenv("GEARSCOPE_PROGRESS_DELAY");
    char *end;
    double d = env && *env ? strtod(env, &end) : 1;
    return env && *env && !*end && d >= 0 ? d : 1;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void show_progress(void *arg, double t, double duration, const signal_set *so_far)
{
    (void)so_far;
    progress_state *p = arg;
    double w = wall_now() - p->start;
    if (w < p->delay || t <= 0)
        return;
    double eta = w * (duration - t) / t;
    char line[160];
    if (p->runs < 2)
        snprintf(line, sizeof line, "run: %3.0f%%  t = %.3g s of %.3g s  ETA %.0f s", 100 * t / duration, t,
                 duration, eta);
    else if (p->run <= p->runs)
        snprintf(line, sizeof line, "run %d/%d: %3.0f%%  t = %.3g s of %.3g s  %.2gx real time  ETA %.0f s  "
                 "script %.0f%%", p->run, p->runs, 100 * t / duration, t, duration, t / w, eta,
                 100 * (p->run - 1 + t / duration) / p->runs);
    else    /* more runs than the script shows: some come from a sourced file */
        snprintf(line, sizeof line, "run %d: %3.0f%%  t = %.3g s of %.3g s  %.2gx real time  ETA %.0f s",
                 p->run, 100 * t / duration, t, duration, t / w, eta);
    /* pad over a longer line before it, so that nothing of it is left */
    int n = (int)strlen(line);
    fprintf(p->to, "\r%s%*s", line, p->shown > n ? p->shown - n : 0, "");
    fflush(p->to);
    if (n > p->shown)
        p->shown = n;
}

void run_print_summary(FILE *out, const run_result *res)
{
    const run_report *r = &res->report;
    if (r->why[0])
        fprintf(out, "solver: %s chosen by auto, %s\n", r->solver, r->why);
    if (r->partial)
        fprintf(out, "run: stopped by Ctrl-C at t = %.6g s; the %zu samples so far are kept, "
                "marked partial\n", r->t_reached, res->samples);
    double sim = r->t_reached;
    fprintf(out, "run: %.6g s simulated, %zu samples at %g Hz, %.3g s wall, %.3g x real time, "
            "solver %s, %ld steps\n", sim, res->samples, res->fs, r->wall, r->wall > 0 ? sim / r->wall : 0,
            r->solver, r->steps);
    fprintf(out, "contact: stage 1 out of contact %.2f %% of the samples, stage 2 %.2f %%\n",
            100 * res->contact_loss[0], 100 * res->contact_loss[1]);
}

/* run's options, as typed: session_run_params reads each as the parameter
 * of its name (with what a run-up implies). */
typedef struct run_options {
    opt_text duration, fs, speed, runup, settle, solver, as;
} run_options;

static const opt_def run_option_table[] = {
    OPT_TEXT_(run_options, duration, "duration", NULL, "the duration parameter", "the time simulated"),
    OPT_TEXT_(run_options, fs, "fs", NULL, "the fs parameter", "the sampling rate of the signals"),
    OPT_TEXT_(run_options, speed, "speed", NULL, "the speed parameter", "the pinion speed"),
    OPT_TEXT_(run_options, runup, "runup", NULL, "the runup parameter",
              "RPM0:RPM1: a speed profile (drive speed)"),
    OPT_TEXT_(run_options, settle, "settle", NULL, "the settle parameter", "the span left out at the start"),
    OPT_TEXT_(run_options, solver, "solver", NULL, "the solver parameter", "the stepper, or auto"),
    OPT_TEXT_(run_options, as, "as", NULL, "run", "the signal set it makes (replacing one of that name)"),
    OPT_END,
};

int run_options_parse(gs_ctx *ctx, int argc, lex_word *argv, run_request *rq)
{
    run_options o;
    if (opts_parse("run", run_option_table, argc, argv, &o, &ctx->err) != GS_OK)
        return GS_ERR;
    *rq = (run_request){o.duration.v, o.fs.v, o.speed.v, o.runup.v, o.settle.v, o.solver.v, o.as.v, NULL};
    return GS_OK;
}

static int do_run(gs_ctx *ctx, int argc, lex_word *argv)
{
    run_request rq;
    if (run_options_parse(ctx, argc, argv, &rq) != GS_OK)
        return GS_ERR;
    gs_params p;
    if (session_run_params(ctx->session, &rq, &p, &ctx->err) != GS_OK)
        return GS_ERR;
    progress_state ps = {wall_now(), 0, ctx->err_out, ++ctx->runs_done, ctx->runs_total, progress_delay()};
    gs_hooks h = {
        .interrupt = &gs_interrupted,
        .progress = isatty(fileno(ctx->err_out)) ? show_progress : NULL,
        .arg = &ps,
    };
    run_result r;
    gs_interrupted = 0;
    int rc = session_run(ctx->session, &p, rq.as, &h, &r, &ctx->err);
    if (ps.shown)
        fprintf(ctx->err_out, "\r%*s\r", ps.shown, "");
    if (rc != GS_OK)
        return GS_ERR;
    run_print_summary(ctx->out, &r);
    return GS_OK;
}

const command_def cmd_run = {
    "run", do_run, "run [duration=] [fs=] [speed=] [runup=RPM0:RPM1] [settle=] [solver=]",
    "integrate the nine-DOF model; prints a one-line summary",
    "Integrates the lateral-torsional model of both stages (spec model.md\n"
    "section 5) from the loaded static equilibrium, with the session's mesh\n"
    "stiffness tables, eccentricity, static transmission error, mesh damping\n"
    "and contact loss with backlash, and samples its signals at fs after the\n"
    "settle span (signals lists them).  The options apply to this run only;\n"
    "runup=RPM0:RPM1 runs the speed drive along that profile.  With solver\n"
    "auto the fastest eigenvalue of the model decides between an explicit and\n"
    "an implicit stepper, and run says which and why.  The summary reads\n"
    "  run: <sim> s simulated, <n> samples at <fs> Hz, <wall> s wall,\n"
    "       <x> x real time, solver <name>, <steps> steps\n"
    "When stderr is a terminal a run longer than a second shows its progress\n"
    "there, from the prompt, a script or -c; in a script of several runs the\n"
    "line says which run of how many (run 2/6) and how far the script is;\n"
    "Ctrl-C stops it at the next step and keeps the signals so far, marked\n"
    "partial.  A run whose signals would exceed maxmem is refused.",
    COMPLETE_NONE,
    0,
    NULL, run_option_table, NULL,
};


static int do_modes(gs_ctx *ctx, int argc, lex_word *argv)
{
    (void)argc;
    (void)argv;
    gearbox_modes md;
    if (session_modes(ctx->session, &md, &ctx->err) != GS_OK)
        return GS_ERR;
    /* a header line per block, as peaks has: the columns and their units */
    fprintf(ctx->out, "mode i freq_Hz dominant_dof\n");
    for (int i = 0; i < md.n_undamped; i++) {
        if (md.f_undamped[i] == 0)
            fprintf(ctx->out, "mode %d 0 rigid-body\n", i + 1);
        else
            fprintf(ctx->out, "mode %d %.6g %s\n", i + 1, md.f_undamped[i],
                    gearbox_dof_name(md.dominant[i]));
    }
    fprintf(ctx->out, "damped i freq_Hz zeta\n");
    for (int i = 0; i < md.n_damped; i++)
        fprintf(ctx->out, "damped %d %.6g %.4g\n", i + 1, md.f_damped[i], md.zeta[i]);
    fprintf(ctx->out, "overdamped %d\n", md.n_overdamped);
    return GS_OK;
}

const command_def cmd_modes = {
    "modes", do_modes, "modes",
    "natural frequencies of the linearised model and its damped modes",
    "Undamped natural frequencies and mode shapes of M q'' + K q = 0 with the\n"
    "mean mesh stiffnesses: a header 'mode i freq_Hz dominant_dof', then one\n"
    "line 'mode <i> <f_Hz> <dof>' each (the DOF with the largest share of the\n"
    "mode's kinetic energy; the rigid-body mode of the torque drive as such).\n"
    "Then the damped modes from the eigenvalues of the first-order state\n"
    "matrix: a header 'damped i freq_Hz zeta', one line 'damped <i> <f_Hz>\n"
    "<zeta>' per oscillatory pair, and 'overdamped <n>', the count of real\n"
    "eigenvalues.  In drive speed the motor's angle is held, which removes\n"
    "the rigid-body mode.",
    COMPLETE_NONE,
    1,
    NULL, NULL, NULL,
};


int campbell_get(gs_ctx *ctx, const char *cmd, const char *rpm_range, campbell_table *out)
{
    memset(out, 0, sizeof *out);
    double range[2];
    if (rpm_range) {
        /* LO:HI with the unit on either or both ("0:3000rpm", "0rpm:50Hz") */
        const char *colon = strchr(rpm_range, ':');
        const char *unit = rpm_range + strlen(rpm_range);
        while (unit > rpm_range && (isalpha((unsigned char)unit[-1]) || unit[-1] == '/'))
            unit--;
        gs_err e;
        int ok = colon != NULL;
        if (ok) {
            /* each end whole, with HI's unit given to a bare LO (ends of a
             * fixed 63 bytes were refused as if they were no numbers) */
            size_t la = (size_t)(colon - rpm_range);
            char *a = malloc(la + strlen(unit) + 1);
            if (!a)
                return cmd_fail(ctx, "%s: out of memory", cmd);
            memcpy(a, rpm_range, la);
            a[la] = '\0';
            if (!strpbrk(a, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ") && *unit)
                strcat(a, unit);
            ok = quantity_parse(a, Q_SPEED, "rpm", "rpm", &range[0], &e) == GS_OK &&
                 quantity_parse(colon + 1, Q_SPEED, "rpm", "rpm", &range[1], &e) == GS_OK && range[0] >= 0 &&
                 range[1] > range[0];
            free(a);
        }
        if (!ok)
            return cmd_fail(ctx, "%s: rpm= takes LO:HI with 0 <= LO < HI, such as 0:3000rpm, got '%s'", cmd,
                            rpm_range);
    }
    return session_campbell(ctx->session, rpm_range ? range : NULL, out, &ctx->err);
}

typedef struct export_campbell_request { opt_text file, rpm; } export_campbell_request;

const opt_def export_campbell_options[] = {
    OPT_TEXT_(export_campbell_request, file, "file", NULL, NULL, "the CSV file to write (required)"),
    OPT_TEXT_(export_campbell_request, rpm, "rpm", NULL, "0 to 1.5 x speed", "the pinion speeds LO:HI"),
    OPT_END,
};

int export_campbell(gs_ctx *ctx, int argc, lex_word *argv)
{
    export_campbell_request rq = {0};
    if (export_parse(ctx, "campbell", export_campbell_options, argc, argv, &rq, &rq.file) != GS_OK)
        return GS_ERR;
    gs_session *s = ctx->session;
    campbell_table c;
    if (campbell_get(ctx, "export campbell", rq.rpm.v, &c) != GS_OK)
        return GS_ERR;
    gs_err e;
    char *command = csv_command_text("export campbell", argc, argv);   /* whole, however long */
    if (!command)
        return cmd_fail(ctx, "export campbell: out of memory");
    static const param_id shown[] = {P_Z1, P_Z2, P_Z3, P_Z4, P_DRIVE, P_ZETA_M, P_KP, P_KS, P_KG};
    csv_doc d;
    int rc = csv_begin(&d, s, &s->params, command, shown, (int)(sizeof shown / sizeof shown[0]), &e);
    free(command);
    if (rc != GS_OK)
        return cmd_fail_err(ctx, &e);
    fprintf(d.f, "rpm [rpm]");
    for (int i = 0; i < CAMPBELL_LINES; i++)
        fprintf(d.f, ",%s [Hz]", campbell_line_names[i]);
    for (int i = 0; i < c.modes.n_damped; i++)
        fprintf(d.f, ",damped mode %d [Hz]", i + 1);
    fprintf(d.f, "\n");
    const int rows = 101;
    for (int r = 0; r < rows; r++) {
        double rpm = c.rpm_lo + (c.rpm_hi - c.rpm_lo) * r / (rows - 1), f[CAMPBELL_LINES];
        campbell_lines(&c, rpm, f);
        fprintf(d.f, "%.9g", rpm);
        for (int i = 0; i < CAMPBELL_LINES; i++)
            fprintf(d.f, ",%.9g", f[i]);
        for (int i = 0; i < c.modes.n_damped; i++)
            fprintf(d.f, ",%.9g", c.modes.f_damped[i]);
        fprintf(d.f, "\n");
    }
    if (csv_commit(&d, rq.file.v, params_int(&s->params, P_OVERWRITE), &e) != GS_OK)
        return cmd_fail_err(ctx, &e);
    fprintf(ctx->out, "exported %d rows of the Campbell table (%d damped modes) to %s\n", rows,
            c.modes.n_damped, rq.file.v);
    return GS_OK;
}
