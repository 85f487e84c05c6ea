/* cmd_import.c - import: measured signals for the analysis commands
 * (read by the session layer, import.c). */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "view_ops.h"

#include <stdio.h>

typedef struct import_options {
    opt_text file;
    opt_num fs;
    opt_text columns;
    opt_num rpm;
    opt_text unit, prefix, as;
    machine_request mach;       /* the record's machine (view_diag.c) */
} import_options;

static const opt_def import_option_table[] = {
    OPT_TEXT_(import_options, file, "file", NULL, NULL, "a CSV file or a level 5 MAT-file (required)"),
    OPT_QUANTITY_(import_options, fs, "fs", Q_FREQ, "Hz", NULL, "a column t or time, else none",
                  "the sampling rate"),
    OPT_TEXT_(import_options, columns, "columns", NULL, "all", "the columns kept, as a list"),
    OPT_QUANTITY_(import_options, rpm, "rpm", Q_SPEED, "rpm", NULL, "none", "a constant speed (labels peaks)"),
    OPT_TEXT_(import_options, unit, "unit", NULL, "the file's, else none", "the columns' unit"),
    OPT_TEXT_(import_options, prefix, "prefix", NULL, "none", "put before every name"),
    OPT_TEXT_(import_options, as, "as", NULL, "the file's base name", "the signal set it makes"),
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

static int do_import(gs_ctx *ctx, int argc, lex_word *argv)
{
    import_options o;
    if (opts_parse("import", import_option_table, argc, argv, &o, &ctx->err) != GS_OK)
        return GS_ERR;
    if (!o.file.given || !o.file.v[0])
        return cmd_fail(ctx, "import needs file=PATH (a CSV file or a level 5 MAT-file)");
    import_request rq = {.file = o.file.v, .columns = o.columns.v, .unit = o.unit.v, .prefix = o.prefix.v,
                          .as = o.as.v};
    if (o.fs.given) {
        rq.fs = o.fs.v;
        if (!(rq.fs > 0))
            return cmd_fail(ctx, "import: fs must be positive, got %g Hz", rq.fs);
    }
    if (o.rpm.given) {
        rq.rpm = o.rpm.v * 60 / (2 * 3.14159265358979323846);
        if (!(rq.rpm > 0))
            return cmd_fail(ctx, "import: rpm must be positive, got %g rpm", rq.rpm);
    }
    machine mach;
    if (machine_for_import(&ctx->session->params, &o.mach, &mach, &ctx->err) != GS_OK)
        return GS_ERR;
    import_result r;
    if (session_import(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    session_set_find(ctx->session, r.set)->mach = mach;
    if (r.fs > 0)
        fprintf(ctx->out, "import: %zu signal%s (%s) of %zu samples at %.9g Hz (%.6g s) from %s\n", r.ncols,
                r.ncols == 1 ? "" : "s", r.names, r.n, r.fs, (double)r.n / r.fs, rq.file);
    else
        fprintf(ctx->out, "import: %zu signal%s (%s) of %zu samples from %s, with no sampling rate: "
                "frequencies are in cycles/sample (give fs= for Hz)\n", r.ncols, r.ncols == 1 ? "" : "s",
                r.names, r.n, rq.file);
    if (r.scalars[0])
        fprintf(ctx->out, "import: scalars in the file, not used: %s\n", r.scalars);
    if (r.empties[0])
        fprintf(ctx->out, "import: empty variables in the file, not used: %s\n", r.empties);
    return GS_OK;
}

const command_def cmd_import = {
    "import", do_import,
    "import file=PATH [fs=] [columns=LIST] [rpm=] [unit=] [prefix=]",
    "read measured signals from a CSV file or a MAT-file for analysis",
    "Reads the columns of a CSV file (comma separated, every comma between\n"
    "two values, so an empty value is refused and a comma ending a line is\n"
    "ignored; '#' comment lines; an optional header line of names, 'name\n"
    "[unit]' as gearscope exports them) or the numeric vectors of a level 5\n"
    "MAT-file (uncompressed, as MATLAB's -v6 and older write; an empty\n"
    "variable is named and left out), replacing the previous import.  The\n"
    "sampling rate comes from a column t (or time), or from fs=; with\n"
    "neither there is none, and the analyses work in cycles/sample: a rate\n"
    "is never guessed.  columns= keeps the listed columns; unit= gives them\n"
    "a unit; rpm= a constant speed, which lets peaks label the spectrum;\n"
    "prefix= is put before every name (needed where a name is a run\n"
    "signal's, as in re-imported gearscope exports).  The analysis commands\n"
    "then take signal=NAME.",
    COMPLETE_FILE, 0,
    NULL, import_option_table, NULL,
};
