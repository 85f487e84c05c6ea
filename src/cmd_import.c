/* cmd_import.c - import: measured signals for the analysis commands
 * (read by the session layer, import.c). */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"

#include <stdio.h>

static int do_import(gs_ctx *ctx, int argc, lex_word *argv)
{
    static const char *const keys[] = {"file", "fs", "columns", "rpm", "unit", "prefix", NULL};
    const char *val[6];
    if (cmd_options(ctx, "import", argc, argv, keys, val) != GS_OK)
        return GS_ERR;
    if (!val[0] || !val[0][0])
        return cmd_fail(ctx, "import needs file=PATH (a CSV file or a level 5 MAT-file)");
    import_request rq = {.file = val[0], .columns = val[2], .unit = val[4], .prefix = val[5]};
    gs_err e;
    if (val[1]) {
        if (quantity_parse(val[1], Q_FREQ, "Hz", "fs", &rq.fs, &e) != GS_OK)
            return cmd_fail(ctx, "import: %s", e.msg);
        if (!(rq.fs > 0))
            return cmd_fail(ctx, "import: fs must be positive, got %g Hz", rq.fs);
    }
    if (val[3]) {
        if (quantity_parse(val[3], Q_SPEED, "rpm", "rpm", &rq.rpm, &e) != GS_OK)
            return cmd_fail(ctx, "import: %s", e.msg);
        rq.rpm *= 60 / (2 * 3.14159265358979323846);
        if (!(rq.rpm > 0))
            return cmd_fail(ctx, "import: rpm must be positive, got %g rpm", rq.rpm);
    }
    import_result r;
    if (session_import(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    if (r.fs > 0)
        fprintf(ctx->out, "import: %zu signal%s (%s) of %zu samples at %.9g Hz (%.6g s) from %s\n", r.ncols,
                r.ncols == 1 ? "" : "s", r.names, r.n, r.fs, (double)r.n / r.fs, rq.file);
    else
        fprintf(ctx->out, "import: %zu signal%s (%s) of %zu samples from %s, with no sampling rate: "
                "frequencies are in cycles/sample (give fs= for Hz)\n", r.ncols, r.ncols == 1 ? "" : "s",
                r.names, r.n, rq.file);
    if (r.scalars[0])
        fprintf(ctx->out, "import: scalars in the file, not used: %s\n", r.scalars);
    return GS_OK;
}

const command_def cmd_import = {
    "import", do_import,
    "import file=PATH [fs=] [columns=LIST] [rpm=] [unit=] [prefix=]",
    "read measured signals from a CSV file or a MAT-file for analysis",
    "Reads the columns of a CSV file (comma separated, '#' comment lines, an\n"
    "optional header line of names, 'name [unit]' as gearscope exports\n"
    "them) or the numeric vectors of a level 5 MAT-file (uncompressed, as\n"
    "MATLAB's -v6 and older write), replacing the previous import.  The\n"
    "sampling rate comes from a column t (or time), or from fs=; with\n"
    "neither there is none, and the analyses work in cycles/sample: a rate\n"
    "is never guessed.  columns= keeps the listed columns; unit= gives them\n"
    "a unit; rpm= a constant speed, which lets peaks label the spectrum;\n"
    "prefix= is put before every name (needed where a name is a run\n"
    "signal's, as in re-imported gearscope exports).  The analysis commands\n"
    "then take signal=NAME.",
    COMPLETE_FILE, 0,
    NULL,
};
