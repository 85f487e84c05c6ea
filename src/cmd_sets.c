/* cmd_sets.c - signals and drop: the session's signal sets, listed with
 * their provenance, and removed (session_ops.h). */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"

#include <stdio.h>
#include <string.h>

static void stats_line(gs_ctx *ctx, const char *name, const char *unit, const double *x, size_t n,
                       const char *meaning)
{
    signal_stats st;
    signal_stats_of(x, n, &st);
    fprintf(ctx->out, "%-8s %-6s %14.6g %14.6g %14.6g %14.6g  %s\n", name, unit[0] ? unit : "-", st.mean,
            st.rms, st.min, st.max, meaning);
}

static void header(gs_ctx *ctx)
{
    fprintf(ctx->out, "%-8s %-6s %14s %14s %14s %14s  %s\n", "signal", "unit", "mean", "rms", "min", "max",
            "meaning");
}

/* "gears 17:32, 25:46", "bearing BPFI 5.4152 BPFO 3.5848 BSF 4.7135 FTF 0.39828", "none" */
static void machine_text(const machine *m, char *buf, size_t n)
{
    size_t u = 0;
    buf[0] = 0;
    if (m->has_gears)
        u += (size_t)snprintf(buf + u, n - u, "gears %d:%d, %d:%d", m->z[0], m->z[1], m->z[2], m->z[3]);
    if (m->has_bearing && u < n)
        u += (size_t)snprintf(buf + u, n - u, "%sbearing BPFI %.6g BPFO %.6g BSF %.6g FTF %.6g x shaft",
                              u ? "; " : "", m->bpfi, m->bpfo, m->bsf, m->ftf);
    if (!u)
        snprintf(buf, n, "none (peaks unlabelled)");
}

static void column_line(gs_ctx *ctx, const sig_column *c)
{
    char meaning[256];
    if (c->fs > 0)
        snprintf(meaning, sizeof meaning, "%zu samples at %.9g %s, %s", c->n, c->fs,
                 c->domain == DOM_ANGLE ? "per rev" : "Hz", c->source);
    else
        snprintf(meaning, sizeof meaning, "%zu samples, no sampling rate, %s", c->n, c->source);
    stats_line(ctx, c->name, c->unit, c->x, c->n, meaning);
}

static void list_set(gs_ctx *ctx, const gs_sigset *set, int current)
{
    char mach[160];
    machine_text(&set->mach, mach, sizeof mach);
    fprintf(ctx->out, "set %s%s: %s (%s); speed: %s; machine: %s\n", set->name, current ? " (current)" : "",
            set->origin, set->format, set->speed == SPEED_NONE ? "none" : set->speed_source, mach);
    const signal_set *sg = set->run;
    if (sg && sg->n) {
        fprintf(ctx->out, "%zu samples at %g Hz from t = %.6g s%s; solver %s\n", sg->n, sg->fs, sg->v[S_T][0],
                sg->partial ? " (partial: the run was stopped)" : "", sg->solver);
        header(ctx);
        for (int i = 0; i < S_COUNT; i++)
            stats_line(ctx, signal_name(i), signal_unit(i), sg->v[i], sg->n, signal_help(i));
    } else {
        header(ctx);
    }
    for (size_t i = 0; i < set->ncols; i++)
        column_line(ctx, &set->col[i]);
}

static int do_signals(gs_ctx *ctx, int argc, lex_word *argv)
{
    const gs_session *s = ctx->session;
    if (s->nsets == 0)
        return cmd_fail(ctx, "no signals yet: run the model (run) or import a file (import)");
    if (argc > 1)
        return cmd_fail(ctx, "signals takes at most one set name, got %d words", argc);
    if (argc == 1) {
        const gs_sigset *set = session_set_find_const(s, argv[0].text);
        if (!set)
            return cmd_fail(ctx, "signals: no signal set '%s' (signals lists them)", argv[0].text);
        list_set(ctx, set, set == s->sets[s->current]);
        return GS_OK;
    }
    size_t bytes = session_sets_bytes(s, NULL);
    fprintf(ctx->out, "%d signal set%s, %.2f MiB of maxmem %.6g MiB\n", s->nsets, s->nsets == 1 ? "" : "s",
            (double)bytes / 1048576, params_num(&s->params, P_MAXMEM) / 1048576);
    for (int i = 0; i < s->nsets; i++)
        list_set(ctx, s->sets[i], i == s->current);
    return GS_OK;
}

const command_def cmd_signals = {
    "signals", do_signals, "signals [SET]",
    "list the signal sets (runs and imports) with provenance, units and statistics",
    "Lists every signal set of the session, or the one named: where it came\n"
    "from (the model, or a file and its format), its speed source and its\n"
    "machine (what peaks are labelled from), then each signal with its unit,\n"
    "mean, rms, minimum, maximum and meaning.  A run's set lists its model\n"
    "signals: ay1 ay2 ay3 are the lateral accelerations through the\n"
    "anti-aliasing filter (aa_order, aa_cutoff); ay1_raw etc. are the\n"
    "model's values at the sample instants, aliased.  Imported and derived\n"
    "signals say their length, rate (or none: cycles/sample) and source.\n"
    "The analyses name a signal as SET.NAME, or NAME in the current set\n"
    "(the last one made), or in the only set that has it.",
    COMPLETE_NONE,
    0,
    NULL, NULL, NULL,
};

static int do_drop(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc != 1 || argv[0].eq > 0)
        return cmd_fail(ctx, "drop takes one set name, or SET.NAME for one signal (signals lists them)");
    if (session_drop(ctx->session, argv[0].text, &ctx->err) != GS_OK)
        return GS_ERR;
    fprintf(ctx->out, "drop: %s removed\n", argv[0].text);
    return GS_OK;
}

const command_def cmd_drop = {
    "drop", do_drop, "drop SET | SET.NAME",
    "remove a signal set, or one derived or imported signal of it",
    "Frees the samples of a set (a run's or an import's) or of one signal\n"
    "in it, so that maxmem has room for others.  Views computed from what\n"
    "was dropped are reported stale by status.  A run's own signals (ay1,\n"
    "rpm1, ...) go with their set only.",
    COMPLETE_NONE,
    0,
    NULL, NULL, NULL,
};
