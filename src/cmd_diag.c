/* cmd_diag.c - tacho, tsa and indicators at the prompt: read the options
 * into the session layer's requests (view_ops.h, view_diag.c) and say in a
 * line or a table what was computed. */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "csv.h"
#include "view_ops.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

/* The options every TSA takes, tsa's and indicators'. */
#define TSA_OPTS(T)                                                                                   \
    OPT_INT_(T, t.revs, "revs", 1, 100000000, NULL, "every whole revolution", "revolutions averaged"), \
    OPT_INT_(T, t.shaft, "shaft", 1, 3, "1", NULL, "the shaft of the gear train averaged on"),         \
    OPT_INT_(T, t.teeth, "teeth", 2, 10000, NULL, "the machine's gear on the shaft (z1, z3, z4)",      \
             "the mesh order: teeth of the gear on that shaft"),                                     \
    OPT_POSITIVE_(T, t.spr, "spr", "", NULL, "from the speed", "samples per revolution of the shaft "   \
                  "(a record with no sampling rate)"),                                              \
    OPT_QUANTITY_(T, t.rpm, "rpm", Q_SPEED, "rpm", NULL, "the set's speed", "a constant speed of the shaft")

static int options(gs_ctx *ctx, const char *cmd, const opt_def *opts, int argc, lex_word *argv, void *rq,
                   const char **command, char *buf, size_t n)
{
    if (opts_parse(cmd, opts, argc, argv, rq, &ctx->err) != GS_OK)
        return GS_ERR;
    if (csv_command_line(buf, n, cmd, argc, argv, &ctx->err) != GS_OK)
        return GS_ERR;
    *command = buf;
    return GS_OK;
}

/* ---- tacho ------------------------------------------------------------------ */

static const opt_def tacho_options[] = {
    OPT_TEXT_(tacho_request, signal, "signal", NULL, NULL, "the pulse train (required)"),
    OPT_INT_(tacho_request, ppr, "ppr", 1, 10000, "1", NULL, "pulses per revolution"),
    OPT_TEXT_(tacho_request, level, "level", NULL, "midway between the extremes",
              "the trigger level, in the signal's unit (rising crossings)"),
    OPT_TEXT_(tacho_request, hyst, "hyst", NULL, "a tenth of the extremes' span",
              "re-arm only below level - hyst"),
    OPT_TEXT_(tacho_request, as, "as", "rpm", NULL, "the name of the speed signal"),
    OPT_END,
};

static int do_tacho(gs_ctx *ctx, int argc, lex_word *argv)
{
    tacho_request rq;
    char line[512];
    if (options(ctx, "tacho", tacho_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    tacho_op_result r;
    if (view_tacho_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    fprintf(ctx->out, "tacho: %zu pulses rising through level=%.6g (hysteresis %.3g), %zu periods; "
            "speed %.6g .. %.6g rpm, interpolated (PCHIP) onto every sample\n",
            r.pulses, r.level, r.hyst, r.pulses - 1, r.rpm_min, r.rpm_max);
    fprintf(ctx->out, "tacho: %s%s%s is the set's speed now\n", r.set, r.set[0] ? "." : "", r.name);
    return GS_OK;
}

const command_def cmd_tacho = {
    "tacho", do_tacho,
    "tacho signal=NAME [ppr=1] [level=] [hyst=] [as=rpm]",
    "a tachometer's pulse train turned into the set's rpm signal",
    "Counts the rising crossings of level= (default midway between the\n"
    "signal's extremes), re-armed only once the signal has fallen below\n"
    "level - hyst (default a tenth of the span), with each crossing's time\n"
    "interpolated between samples.  Each period between pulses gives\n"
    "60/(ppr T) rpm at its mid-time; PCHIP interpolates those onto every\n"
    "sample.  The rpm signal (as=, default rpm) joins the pulse train's set\n"
    "and becomes its speed (orders, maps, tsa).  Needs a sampling rate and\n"
    "at least 3 pulses.  docs/analysis.md, Tacho.",
    COMPLETE_NONE, 0, NULL, tacho_options, NULL,
};

/* ---- tsa -------------------------------------------------------------------- */

static const opt_def tsa_options[] = {
    OPT_TEXT_(tsa_request, signal, "signal", NULL, NULL, "the signal (required)"),
    TSA_OPTS(tsa_request),
    OPT_END,
};

static int do_tsa(gs_ctx *ctx, int argc, lex_word *argv)
{
    tsa_request rq;
    char line[512];
    if (options(ctx, "tsa", tsa_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    tsa_op_result r;
    if (view_tsa_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    fprintf(ctx->out, "tsa: %zu of %zu revolutions averaged at %zu points per revolution "
            "(%.6g samples per revolution at the lowest speed; speed from %s)\n",
            r.revs, r.revs_avail, r.npr, r.spr_max, r.speed);
    if (r.mesh_order > 0)
        fprintf(ctx->out, "tsa: mesh order %d: %s %s %s %s added to set %s (angle domain, %zu per revolution)\n",
                r.mesh_order, r.names[0], r.names[1], r.names[2], r.names[3], r.set, r.npr);
    else
        fprintf(ctx->out, "tsa: %s added to set %s (angle domain); no mesh order (teeth=), so no regular, "
                "residual or difference signal\n", r.names[0], r.set);
    return GS_OK;
}

const command_def cmd_tsa = {
    "tsa", do_tsa,
    "tsa signal=NAME [revs=] [shaft=1|2|3] [teeth=] [spr=|rpm=]",
    "time-synchronous average on a shaft, with its regular, residual and difference signals",
    "Resamples the signal on the shaft's angle (the integral of the set's\n"
    "speed, of rpm=, or spr= samples per revolution for a record with no\n"
    "sampling rate) at N points per revolution, N the power of two at or\n"
    "above the samples per revolution, by a cubic spline, and averages the\n"
    "first revs= whole revolutions (default all).  With the mesh order\n"
    "(teeth=, default the machine's gear on the shaft) it also splits the\n"
    "average into regular (shaft orders 1, 2 and the mesh harmonics),\n"
    "residual (the rest, less the mean) and difference (the residual less\n"
    "the mesh harmonics' first sidebands) signals.  They join the set as\n"
    "NAME_tsa, NAME_reg, NAME_res, NAME_dif, in the angle domain.\n"
    "docs/analysis.md, TSA.",
    COMPLETE_NONE, 0, NULL, tsa_options, NULL,
};

/* ---- indicators --------------------------------------------------------------- */

const opt_def indicators_options[] = {
    OPT_TEXT_(indicators_request, signal, "signal", NULL, NULL, "the signals, a comma-separated LIST (required)"),
    TSA_OPTS(indicators_request),
    OPT_TEXT_(indicators_request, file, "file", NULL, "none", "also write the table as CSV"),
    OPT_END,
};

static void write_table(FILE *f, const indicators_table *t, const char *sep, int pad)
{
    int w0 = 13, w[INDICATOR_SIGNALS_MAX];   /* "iso_velocity" and a space */
    for (int i = 0; i < t->ncols; i++) {
        w[i] = (int)strlen(t->name[i]);
        if (w[i] < 12)
            w[i] = 12;
    }
    fprintf(f, "%-*s", pad ? w0 : 0, "indicator");
    for (int i = 0; i < t->ncols; i++)
        fprintf(f, "%s%*s", sep, pad ? w[i] : 0, t->name[i]);
    fprintf(f, "\n");
    for (int k = 0; k < INDICATOR_ROWS; k++) {
        fprintf(f, "%-*s", pad ? w0 : 0, indicator_names[k]);
        for (int i = 0; i < t->ncols; i++) {
            char v[32];
            if (isnan(t->v[i][k]))
                snprintf(v, sizeof v, "%s", pad ? "-" : "");
            else
                snprintf(v, sizeof v, pad ? "%.6g" : "%.9g", t->v[i][k]);
            fprintf(f, "%s%*s", sep, pad ? w[i] : 0, v);
        }
        fprintf(f, "\n");
    }
}

/* The table as CSV, after the provenance lines and a note per signal. */
static int write_csv(gs_ctx *ctx, const indicators_table *t, const char *command, const char *path)
{
    csv_doc d;
    gs_err e;
    if (csv_begin(&d, ctx->session, &ctx->session->params, command, NULL, 0, &e) != GS_OK)
        return cmd_fail(ctx, "indicators: %s", e.msg);
    for (int i = 0; i < t->ncols; i++)
        fprintf(d.f, "# note: %s\n", t->note[i]);
    write_table(d.f, t, ",", 0);
    if (csv_commit(&d, path, params_int(&ctx->session->params, P_OVERWRITE), &e) != GS_OK)
        return cmd_fail(ctx, "indicators: %s", e.msg);
    return GS_OK;
}

static int do_indicators(gs_ctx *ctx, int argc, lex_word *argv)
{
    indicators_request rq;
    char line[512];
    if (options(ctx, "indicators", indicators_options, argc, argv, &rq, &rq.command, line, sizeof line) !=
        GS_OK)
        return GS_ERR;
    indicators_table t;
    if (view_indicators_compute(ctx->session, &rq, &t, &ctx->err) != GS_OK)
        return GS_ERR;
    if (rq.file.given && write_csv(ctx, &t, line, rq.file.v) != GS_OK)
        return GS_ERR;
    write_table(ctx->out, &t, "  ", 1);
    fprintf(ctx->out, "note: kurtosis is not the excess (a normal signal reads 3)\n");
    for (int i = 0; i < t.ncols; i++)
        fprintf(ctx->out, "note: %s\n", t.note[i]);
    if (rq.file.given)
        fprintf(ctx->out, "indicators: wrote %s\n", rq.file.v);
    return GS_OK;
}

/* export indicators: the same table computed from the same options, file=
 * required (the indicators are not kept between commands: they are cheap
 * to make again, and then always of the signals as they are now) */
int export_indicators(gs_ctx *ctx, int argc, lex_word *argv)
{
    indicators_request rq = {0};
    if (export_parse(ctx, "indicators", indicators_options, argc, argv, &rq, &rq.file) != GS_OK)
        return GS_ERR;
    char *line = csv_command_text("export indicators", argc, argv);    /* whole, however long */
    if (!line)
        return cmd_fail(ctx, "export indicators: out of memory");
    rq.command = line;
    indicators_table t;
    int rc = view_indicators_compute(ctx->session, &rq, &t, &ctx->err);
    if (rc == GS_OK)
        rc = write_csv(ctx, &t, line, rq.file.v);
    free(line);
    if (rc != GS_OK)
        return GS_ERR;
    fprintf(ctx->out, "export: %d signal%s x %d indicators to %s\n", t.ncols, t.ncols == 1 ? "" : "s",
            INDICATOR_ROWS, rq.file.v);
    return GS_OK;
}

const command_def cmd_indicators = {
    "indicators", do_indicators,
    "indicators signal=LIST [revs=] [shaft=1|2|3] [teeth=] [spr=|rpm=] [file=]",
    "condition indicators of signals side by side: rms .. kurtosis, and the gear metrics FM0 .. SER",
    "One column per signal (SET.NAME when they come from different sets),\n"
    "one row per indicator: rms, peak, crest, kurtosis (not the excess:\n"
    "normal reads 3), skewness of the signal as recorded; fm0, fm4, m6a,\n"
    "m8a, na4, nb4, er, ser of its time-synchronous average (computed as\n"
    "tsa does, with the same options; a note line per signal says how, or\n"
    "why not: they need a mesh order and a speed).  file= also writes the\n"
    "table as CSV with the provenance header.  docs/analysis.md, Condition\n"
    "indicators, states each formula and its source.",
    COMPLETE_NONE, 0, NULL, indicators_options, NULL,
};
