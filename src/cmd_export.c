/* cmd_export.c - export: one command, a family of CSV writers. */
#include "viewtable.h"

#include <stdio.h>
#include <string.h>

int export_parse(gs_ctx *ctx, const char *what, const opt_def *opts, int argc, lex_word *argv,
                 void *request, const opt_text *file)
{
    char cmd[64];
    snprintf(cmd, sizeof cmd, "export %s", what);
    if (opts_parse(cmd, opts, argc, argv, request, &ctx->err) != GS_OK)
        return GS_ERR;
    if (!file->given || !file->v[0])
        return cmd_fail(ctx, "%s needs file=PATH", cmd);
    return GS_OK;
}

static int do_export(gs_ctx *ctx, int argc, lex_word *argv)
{
    const view_kind *k = argc >= 1 ? view_kind_find(argv[0].text) : NULL;
    if (k && k->export)
        return k->export(ctx, argc - 1, argv + 1);
    char list[256];
    view_kinds_list(export_kind_at, ", ", list, sizeof list);
    if (argc < 1)
        return cmd_fail(ctx, "export needs WHAT (can export: %s)", list);
    return cmd_fail(ctx, "export: cannot export '%s' (can export: %s)", argv[0].text, list);
}

static const char *export_choice(int i)
{
    const view_kind *k = export_kind_at(i);
    return k ? k->name : NULL;
}

static const opt_def *export_choice_opts(const char *what)
{
    const view_kind *k = view_kind_find(what);
    return k && k->export ? k->export_opts : NULL;
}

const command_def cmd_export = {
    "export", do_export,
    "export stiffness|signals|campbell|spectrum|peaks|stft|waterfall|rpmmap|ordermap|orderspectrum|"
    "envelope|kurtogram|cepstrum file=PATH [format=] [set=] [ecc=LIST] [signals=LIST] [t0=] [t1=] [rpm=]",
    "write computed data to a CSV file (signals also to WAV, FLAC, MAT, UFF)",
    "Writes CSV in the workbench's convention: '#' provenance lines (gearscope\n"
    "and its version, the session, the command, the parameters used), one\n"
    "header line of 'name [unit]' columns, rows with 9 significant digits.\n"
    "export stiffness file=PATH [ecc=LIST]: the pinion angle over one\n"
    "revolution, then one column k1 per eccentricity (ecc=LIST as for\n"
    "stiffness, default the session's), then k2 against the same pinion\n"
    "angle: the data of the paper's Fig. 19.\n"
    "export signals file=PATH [format=] [set=NAME] [signals=LIST] [t0=] [t1=]:\n"
    "the signals of a set (default the current one; signals=SET.NAME,... picks\n"
    "them) over the span t0..t1, as CSV with time and a '# fs' line, or by\n"
    "format= or the extension as WAV (24-bit, scaled by a full scale written\n"
    "in its comment), wavf (32-bit float), FLAC, MAT v5, mat73 (v7.3) or UFF\n"
    "58; gearscope's import reads each back.\n"
    "export campbell file=PATH [rpm=LO:HI]: the Campbell table, the damped\n"
    "natural frequencies (modes) beside fr1 fr2 fr3, fm1 2fm1 3fm1, fm2 2fm2\n"
    "3fm2 against the pinion speed (default 0 to 1.5 x speed).\n"
    "export spectrum|peaks|orderspectrum file=PATH: the last view of that\n"
    "name, freq (or order) and value in its scale, peaks with their labels.\n"
    "export stft|waterfall|rpmmap|ordermap file=PATH: the matrix in long\n"
    "format, one row per cell (time or rpm, freq or order, value), with the\n"
    "command that made the view and its signal and span in the header.\n"
    "export envelope|cepstrum file=PATH: freq (or quefrency, s) and value;\n"
    "export kurtogram file=PATH: level, freq, kurtosis per cell of the finest\n"
    "grid, the band of highest kurtosis in the header.\n"
    "An existing file is replaced only if it is a gearscope export (unless\n"
    "overwrite is on).",
    COMPLETE_FILE,
    0,
    export_choice, NULL, export_choice_opts,
};
