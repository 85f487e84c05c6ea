/* cmd_import.c - import: a measured record as a signal set (read by the
 * session layer, import*.c). */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "strutil.h"
#include "view_ops.h"

#include <stdio.h>
#include <string.h>

typedef struct import_options {
    opt_text file, as;
    opt_num fs;
    opt_text columns, rpm, unit, sensitivity;
    opt_num spr;
    machine_request mach;       /* the record's machine (view_diag.c) */
} import_options;

static const opt_def import_option_table[] = {
    OPT_TEXT_(import_options, file, "file", NULL, NULL,
              "CSV, MAT (v4-v7.3), WAV/FLAC, UFF 58 (required)"),
    OPT_TEXT_(import_options, as, "as", NULL, "the file's base name", "the set's name"),
    OPT_QUANTITY_(import_options, fs, "fs", Q_FREQ, "Hz", NULL, "the file's, else none",
                  "the sampling rate"),
    OPT_TEXT_(import_options, columns, "columns", NULL, "all", "the columns kept, as a list"),
    OPT_TEXT_(import_options, rpm, "rpm", NULL, "none", "a constant speed, or a scalar's name"),
    OPT_POSITIVE_(import_options, spr, "spr", "", NULL, "none",
                  "samples per revolution of the shaft: the speed of a record without a sampling rate"),
    OPT_TEXT_(import_options, unit, "unit", NULL, "the file's, else none", "declare, or convert to"),
    OPT_TEXT_(import_options, sensitivity, "sensitivity", NULL, "none", "V per unit: 100mV/g"),
    /* the machine its peaks are labelled from: a bearing, gears, both or none */
    OPT_PARAM_(import_options, mach.bpfi, "bpfi", P_BPFI, NULL, "the bpfi parameter", NULL),
    OPT_PARAM_(import_options, mach.bpfo, "bpfo", P_BPFO, NULL, "the bpfo parameter", NULL),
    OPT_PARAM_(import_options, mach.bsf, "bsf", P_BSF, NULL, "the bsf parameter", NULL),
    OPT_PARAM_(import_options, mach.ftf, "ftf", P_FTF, NULL, "the ftf parameter", NULL),
    OPT_PARAM_(import_options, mach.nballs, "nballs", P_NBALLS, NULL, "the nballs parameter", NULL),
    OPT_PARAM_(import_options, mach.dball, "dball", P_DBALL, NULL, "the dball parameter", NULL),
    OPT_PARAM_(import_options, mach.dpitch, "dpitch", P_DPITCH, NULL, "the dpitch parameter", NULL),
    OPT_PARAM_(import_options, mach.ball_contact, "ball_contact", P_BALL_CONTACT, NULL, "the ball_contact parameter", NULL),
    OPT_TEXT_(import_options, mach.teeth, "teeth", NULL, "none", "the gears' teeth z1,z2,z3,z4"),
    OPT_END,
};

/* "a b c" of the set's columns, and whether they share n, fs and unit */
static void describe(const gs_sigset *set, char *names, size_t nsize, int *same_grid, int *same_unit)
{
    names[0] = 0;
    *same_grid = *same_unit = 1;
    for (size_t i = 0; i < set->ncols; i++) {
        const sig_column *c = &set->col[i];
        if (strlen(names) + strlen(c->name) + 2 < nsize)
            strcat(strcat(names, i ? " " : ""), c->name);
        if (c->n != set->col[0].n || c->fs != set->col[0].fs)
            *same_grid = 0;
        if (strcmp(c->unit, set->col[0].unit))
            *same_unit = 0;
    }
}

static int do_import(gs_ctx *ctx, int argc, lex_word *argv)
{
    import_options o;
    if (opts_parse("import", import_option_table, argc, argv, &o, &ctx->err) != GS_OK)
        return GS_ERR;
    if (!o.file.given || !o.file.v[0])
        return cmd_fail(ctx, "import needs file=PATH (CSV, MAT, WAV, FLAC or UFF 58)");
    if (o.fs.given && !(o.fs.v > 0))
        return cmd_fail(ctx, "import: fs must be positive, got %g Hz", o.fs.v);
    import_request rq = {.file = o.file.v};
    rq.opt.fs = o.fs.given ? o.fs.v : 0;
    rq.opt.columns = o.columns.given ? o.columns.v : NULL;
    rq.opt.rpm = o.rpm.given ? o.rpm.v : NULL;
    rq.opt.spr = o.spr.given ? o.spr.v : 0;
    rq.opt.unit = o.unit.given ? o.unit.v : NULL;
    rq.opt.sensitivity = o.sensitivity.given ? o.sensitivity.v : NULL;
    rq.opt.as = o.as.given ? o.as.v : NULL;
    machine mach;
    if (machine_for_import(&ctx->session->params, &o.mach, &mach, &ctx->err) != GS_OK)
        return GS_ERR;
    import_result r;
    if (session_import(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    session_set_find(ctx->session, r.set)->mach = mach;
    const gs_sigset *set = session_set_find_const(ctx->session, r.set);
    if (!set)
        return cmd_fail(ctx, "import: internal: set '%s' not found after import", r.set);
    char names[512];
    int same_grid, same_unit;
    describe(set, names, sizeof names, &same_grid, &same_unit);
    const sig_column *c0 = &set->col[0];
    char grid[200], unit[64], speed[160];
    if (!same_grid)
        snprintf(grid, sizeof grid, "of several lengths and rates (signals %s lists them) from %s (%s)", set->name,
                 rq.file, set->format);
    else if (c0->fs > 0)
        snprintf(grid, sizeof grid, "of %zu samples at %.9g %s (%.6g %s) from %s (%s)", c0->n, c0->fs,
                 c0->domain == DOM_ANGLE ? "per rev" : "Hz", (double)c0->n / c0->fs,
                 c0->domain == DOM_ANGLE ? "rev" : "s", rq.file, set->format);
    else
        snprintf(grid, sizeof grid, "of %zu samples from %s (%s), with no sampling rate: frequencies are in "
                 "cycles/sample (give fs= for Hz)", c0->n, rq.file, set->format);
    if (!same_unit)
        snprintf(unit, sizeof unit, "units differ");
    else if (c0->unit[0])
        snprintf(unit, sizeof unit, "unit %s", c0->unit);
    else
        snprintf(unit, sizeof unit, "no unit");
    if (set->speed == SPEED_CONST || set->speed == SPEED_SPR)
        snprintf(speed, sizeof speed, "speed %s", set->speed_source);
    else
        snprintf(speed, sizeof speed, "no speed");
    fprintf(ctx->out, "import: set %s%s: %zu signal%s (%s) %s; %s; %s\n", set->name,
            r.replaced ? " (replaced)" : "", set->ncols, set->ncols == 1 ? "" : "s", names, grid, unit, speed);
    if (r.info.note[0])
        fprintf(ctx->out, "import: %s\n", r.info.note);
    if (r.info.nscalars) {
        char list[600] = "";
        for (size_t i = 0; i < r.info.nscalars; i++)
            import_list_add(list, sizeof list, "%s = %.9g", r.info.scalar[i].name, r.info.scalar[i].v);
        fprintf(ctx->out, "import: scalars in the file: %s\n", list);
    }
    if (r.info.speed_scalar[0] && set->speed != SPEED_CONST)
        fprintf(ctx->out, "import: %s looks like a speed: rpm=%s would use it\n", r.info.speed_scalar,
                r.info.speed_scalar);
    if (r.info.unused[0])
        fprintf(ctx->out, "import: not used: %s\n", r.info.unused);
    return GS_OK;
}

const command_def cmd_import = {
    "import", do_import,
    "import file=PATH [as=NAME] [fs=] [columns=LIST] [rpm=] [unit=] [sensitivity=] [bpfi=...] [teeth=]",
    "read a measured record (CSV, MAT, WAV, FLAC, UFF 58) as a signal set",
    "Reads a file into a new signal set, named by as= (default: the file's\n"
    "base name), beside the others; analyses name its signals SET.NAME (or\n"
    "NAME in the current set, which it becomes).  CSV: ',' ';' tab or blanks\n"
    "(found on the first line), '#' comments, an optional header of 'name\n"
    "[unit]', a time column t or time that must lie on an even grid to the\n"
    "precision it is printed with.  MAT v4, v5, v7 and v7.3 (matio): every\n"
    "real vector is a signal; scalars are listed, and one whose name ends in\n"
    "rpm is offered for rpm=.  WAV, FLAC (libsndfile): one signal per\n"
    "channel, full scale 1.  UFF dataset 58, ASCII or binary: every time\n"
    "response.  fs= gives or replaces the rate; without one the analyses\n"
    "work in cycles/sample: a rate is never guessed.  unit= declares the\n"
    "unit where the file has none and converts where it has one (g, m/s^2,\n"
    "mm/s^2, m/s, mm/s, in/s, m, mm, um, mil, V, mV); sensitivity=100mV/g\n"
    "turns volts into the sensor's unit; rpm= is a constant speed (1797,\n"
    "30Hz) or a scalar's name (rpm=X105RPM).  bpfi= bpfo= bsf= ftf= (or\n"
    "nballs= dball= dpitch= ball_contact=) and teeth= give the record's\n"
    "machine, which its peaks are labelled from.  A failed import changes\n"
    "nothing.  docs/analysis.md, \"Measured records: formats\", has the rules.",
    COMPLETE_FILE, 0,
    NULL, import_option_table, NULL,
};
