/* cmd_fit.c - fit at the prompt: read the options into a fit_request,
 * call session_fit (session_fit.h), print the answer in one line that
 * scripts read, then how it was made and the features side by side. */
#include "cmd.h"
#include "csv.h"
#include "session_fit.h"
#include "strutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct fit_options {
    opt_text signal, model, range;
    opt_num rpm, tin;
    opt_int harmonics, orders, grid;
} fit_options;

static const opt_def fit_option_table[] = {
    OPT_TEXT_(fit_options, signal, "signal", NULL, "the signal parameter", "the record, SET.NAME or NAME"),
    OPT_TEXT_(fit_options, model, "model", NULL, "the record's name when a run has it, else ay1",
              "the model's signal compared with it"),
    OPT_TEXT_(fit_options, range, "range", "0:500um", NULL, "LO:HI, the eccentricities searched"),
    OPT_QUANTITY_(fit_options, rpm, "rpm", Q_SPEED, "rpm", NULL, "the set's speed",
                  "the record's pinion speed"),
    OPT_PARAM_(fit_options, tin, "tin", P_TIN, NULL, "a run set's Tin, else the session's",
               "the record's input torque"),
    OPT_INT_(fit_options, harmonics, "harmonics", 1, FIT_HARM_MAX, "3", NULL,
             "how many mesh harmonics of fm1 (the record's strongest)"),
    OPT_INT_(fit_options, orders, "orders", 1, FIT_K_MAX, "2", NULL, "sidebands +-1 .. +-N fr1 of each"),
    OPT_INT_(fit_options, grid, "grid", 3, FIT_GRID_MAX, "9", NULL,
             "points of the coarse grid before Brent (denser at small ecc)"),
    OPT_END,
};

/* "0:500um": a bare LO takes HI's unit. */
static int parse_range(gs_ctx *ctx, const char *text, double *lo, double *hi)
{
    const char *colon = strchr(text, ':');
    if (!colon || colon == text || !colon[1])
        return cmd_fail(ctx, "fit: range must be LO:HI such as 0:500um, got '%s'", text);
    char a[64], b[64];
    size_t k = (size_t)(colon - text);
    if (k >= sizeof a || strlen(colon + 1) >= sizeof b)
        return cmd_fail(ctx, "fit: range must be LO:HI such as 0:500um, got '%s'", text);
    memcpy(a, text, k);
    a[k] = 0;
    str_copy(b, colon + 1, sizeof b);
    double x;
    const char *ua, *ub;
    if (number_split(b, &x, &ub) == GS_OK && number_split(a, &x, &ua) == GS_OK && !*ua && *ub) {
        char t[80];
        snprintf(t, sizeof t, "%s%s", a, ub);
        str_copy(a, t, sizeof a);
    }
    param_value v;
    gs_err e;
    if (param_parse(P_ECC, a, &v, &e) != GS_OK)
        return cmd_fail(ctx, "fit: range: %s", e.msg);
    *lo = v.num;
    if (param_parse(P_ECC, b, &v, &e) != GS_OK)
        return cmd_fail(ctx, "fit: range: %s", e.msg);
    *hi = v.num;
    if (!(*hi > *lo))
        return cmd_fail(ctx, "fit: range must be LO:HI with LO below HI, got '%s'", text);
    return GS_OK;
}

static void print_fit(FILE *o, const fit_view *v, const gs_params *p)
{
    char solver[48];
    param_choice(P_SOLVER, params_int(p, P_SOLVER), solver, sizeof solver);
    if (!strcmp(solver, "auto") && v->solver[0])
        snprintf(solver, sizeof solver, "%s (auto)", v->solver);
    const fit_search *s = &v->search;
    const fit_lines *L = &v->lines;
    if (v->explained)
        fprintf(o, "fit: ecc = %.1f um, 95 %% interval %.1f .. %.1f um, objective %.3g\n", s->best * 1e6,
                s->ci_lo * 1e6, s->ci_hi * 1e6, s->Jmin);
    else
        fprintf(o, "fit: ecc not estimated: the model does not explain %s: %s\n", v->signal, v->why);
    char harm[64] = "";
    for (int j = 0; j < L->nharm; j++) {
        size_t k = strlen(harm);
        snprintf(harm + k, sizeof harm - k, "%s%d", j ? "," : "", L->harm[j]);
    }
    fprintf(o, "fit: record %s: %zu segments of %.4g s (5 / fr1); %.6g rpm (%s), Tin %.4g Nm (%s); "
            "harmonics %s of fm1 = %.6g Hz with sidebands up to +-%d fr1: %d features\n",
            v->signal, v->rec.nseg, v->seg_seconds, v->rpm, v->rpm_source, v->tin, v->tin_source, harm,
            L->fm1, L->kmax, v->rec.nf);
    fprintf(o, "fit: model %s, runs of %.4g s (settle %.3g s, then %d segments), solver %s; %d model run%s, "
            "%d from the cache, %.3g s\n", v->model_signal, v->model_duration, v->settle, FIT_MODEL_SEGS,
            solver, v->runs, v->runs == 1 ? "" : "s", v->hits, v->wall);
    if (s->npts && !v->explained)
        fprintf(o, "fit: profile over %.4g .. %.4g um at %d points: %d local minim%s below the threshold %.3g "
                "(chi-square 99.9 %%, %d features), %d on the grid of %d; no interval (not explained)\n",
                s->lo * 1e6, s->hi * 1e6, s->npts, v->minima, v->minima == 1 ? "um" : "a", v->threshold,
                v->rec.nf, s->grid_minima, s->ngrid);
    else if (s->npts)
        fprintf(o, "fit: profile over %.4g .. %.4g um at %d points: %d local minim%s below the threshold %.3g "
                "(chi-square 99.9 %%, %d features), %d on the grid of %d; interval J - Jmin <= %.3g "
                "(t(0.975, %zu)^2)%s%s\n",
                s->lo * 1e6, s->hi * 1e6, s->npts, v->minima, v->minima == 1 ? "um" : "a", v->threshold,
                v->rec.nf, s->grid_minima, s->ngrid, s->dJ, v->rec.nseg - 1,
                s->lo_open ? "; the interval reaches the range's low end" : "",
                s->hi_open ? "; the interval reaches the range's high end" : "");
    fprintf(o, "feature   freq_Hz      record_dB  sd_dB   model_dB\n");
    for (int i = 0; i < v->rec.nf; i++) {
        char name[32];
        int h, k;
        fit_feature_name(L, i, name, sizeof name);
        fit_feature_line(L, i, &h, &k);
        char mod[32] = "-";     /* no model run: the record shows no mesh */
        if (v->search.npts)
            snprintf(mod, sizeof mod, "%.2f", v->fmod[i]);
        fprintf(o, "%-9s %-12.6g %-10.2f %-7.2f %s\n", name, h * L->fm1 + k * L->fr1, v->rec.f[i],
                sqrt(v->rec.var[i]), mod);
    }
}

static int do_fit(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc < 1 || strcmp(argv[0].text, "ecc") != 0) {
        if (argc >= 1 && !strcmp(argv[0].text, "gamma"))
            return cmd_fail(ctx, "fit: gamma is not fitted (only ecc is, at the session's gamma): fit ecc ...");
        return cmd_fail(ctx, "fit: what is fitted comes first: fit ecc [signal=SET.NAME] ..., got '%s'",
                        argc >= 1 ? argv[0].text : "");
    }
    fit_options o;
    if (opts_parse("fit", fit_option_table, argc - 1, argv + 1, &o, &ctx->err) != GS_OK)
        return GS_ERR;
    char command[512];
    if (csv_command_line(command, sizeof command, "fit", argc, argv, &ctx->err) != GS_OK)
        return GS_ERR;
    fit_request rq = {
        .signal = o.signal.given ? o.signal.v : NULL,
        .model = o.model.given ? o.model.v : NULL,
        .rpm = o.rpm.given ? o.rpm.v * 60 / (2 * PI) : 0,
        .tin_given = o.tin.given,
        .tin = o.tin.v,
        .nharm = (int)o.harmonics.v,
        .kmax = (int)o.orders.v,
        .grid = (int)o.grid.v,
        .command = command,
    };
    rq.range_given = 1;
    if (parse_range(ctx, o.range.v, &rq.lo, &rq.hi) != GS_OK)
        return GS_ERR;
    gs_hooks h = {.interrupt = &gs_interrupted};
    gs_interrupted = 0;
    const fit_view *v;
    if (session_fit(ctx->session, &rq, &h, &v, &ctx->err) != GS_OK)
        return GS_ERR;
    print_fit(ctx->out, v, &ctx->session->params);
    return GS_OK;
}

const command_def cmd_fit = {
    "fit", do_fit,
    "fit ecc [signal=SET.NAME] [range=0:500um] [rpm=] [tin=] [model=ay1] [harmonics=3] [orders=2] [grid=9]",
    "the model's eccentricity that best explains a record, with its 95 % interval",
    "Estimates the eccentricity of pinion 1 that makes the model explain a\n"
    "record best (docs/diagnosis.md).  The features are the record's\n"
    "sideband-to-carrier ratios in dB, n fm1 +- k fr1 for its strongest\n"
    "mesh harmonics (harmonics=, orders=), from Hann spectra of segments of\n"
    "5 / fr1: they do not depend on the sensor's gain or the path's level.\n"
    "The segments' spread gives each feature's variance; the objective is\n"
    "J = sum (record - model)^2 / variance.  The model runs at the record's\n"
    "operating point (its set's speed or rpm=, Tin from tin=, a run set's,\n"
    "or the session's) with the session's other parameters; its runs are\n"
    "cached, so a re-fit costs none.  A grid over range= brackets the\n"
    "minimum, GSL's Brent refines it, and the 95 % interval is where\n"
    "J - Jmin <= 3.84.  The first line is\n"
    "  fit: ecc = E um, 95 % interval LO .. HI um, objective J\n"
    "or, when the record's mesh lines do not stand 10 dB above its floor or\n"
    "J at the optimum is above the chi-square 99.9 % quantile for the\n"
    "feature count, \"fit: ecc not estimated: the model does not explain\n"
    "...\".  Then the record, the model runs, the profile, and the features\n"
    "of record and best model side by side.  plot fit draws the profile and\n"
    "the two spectra.",
    COMPLETE_NONE, 0, NULL, fit_option_table, NULL,
};
