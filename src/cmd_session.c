/* cmd_session.c - load, save, source: sessions and command files. */
#include "cmd.h"
#include "exec.h"
#include "session_ops.h"
#include "strutil.h"

#include <string.h>

static int do_load(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc != 1)
        return cmd_fail(ctx, "load takes one FILE (a session saved by save)");
    if (session_load_file(ctx->session, argv[0].text, &ctx->err) != GS_OK)
        return GS_ERR;
    fprintf(ctx->out, "loaded session '%s' from %s\n", ctx->session->name, ctx->session->path);
    return GS_OK;
}

const command_def cmd_load = {
    "load", do_load, "load FILE",
    "replace the session's parameters with those of a session file",
    "Reads a session file written by save (or by hand): its first line the\n"
    "header '# gearscope session', its last '# end of session' (a file\n"
    "without it is cut short and refused), comments and set lines between.\n"
    "At most 1 MiB, 64 KiB a line, no NUL byte; a directory is refused.\n"
    "Parameters the file does not name take their defaults, so\n"
    "a session loads the same whatever came before.  The whole file is\n"
    "checked first; on any error the message names FILE:LINE and the\n"
    "session is left exactly as it was.  The session takes the file's base\n"
    "name, which names its plots.",
    COMPLETE_FILE,
    0,
    NULL, NULL, NULL,
};

static int do_save(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc > 1)
        return cmd_fail(ctx, "save takes at most one FILE");
    int replaced = 0;
    if (session_save_file(ctx->session, argc ? argv[0].text : NULL, &replaced, &ctx->err) != GS_OK)
        return GS_ERR;
    /* (the path written: a device or FIFO does not become the session's file) */
    fprintf(ctx->out, "saved session '%s' to %s%s\n", ctx->session->name, argc ? argv[0].text : ctx->session->path,
            replaced ? " (replacing the previous version)" : "");
    return GS_OK;
}

const command_def cmd_save = {
    "save", do_save, "save [FILE]",
    "write the session's parameters to a session file",
    "Writes a commented header and one set line per parameter, with values\n"
    "that read back exactly.  The file is written to a temporary name and\n"
    "renamed, so a crash never leaves half a session.  Without FILE, saves to\n"
    "the file the session was loaded from or last saved to.  An existing\n"
    "file that is not a gearscope session is never replaced (unless\n"
    "overwrite is on).  The session takes the file's base name.",
    COMPLETE_FILE,
    0,
    NULL, NULL, NULL,
};

static int do_source(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc < 1)
        return cmd_fail(ctx, "source takes FILE [ARGS...]");
    char *args[10];
    int n = argc < 10 ? argc : 10;
    for (int i = 0; i < n; i++)
        args[i] = argv[i].text;
    lex_args saved = ctx->args;
    ctx->args.argc = n;
    ctx->args.argv = args;
    int rc = exec_file(ctx, argv[0].text);
    ctx->args = saved;
    return rc;
}

const command_def cmd_source = {
    "source", do_source, "source FILE [ARGS...]",
    "run a command file",
    "Runs the commands of FILE (a .gsc script) as if typed, with $1..$9\n"
    "standing for ARGS and $0 for FILE.  An error reports FILE:LINE and stops\n"
    "the file, unless onerror is continue; Ctrl-C stops it.  A command file\n"
    "holds at most 16 MiB, 64 KiB a line, and no NUL byte; a directory is\n"
    "refused; a FIFO with no writer reads as empty (never waited on).",
    COMPLETE_FILE,
    0,
    NULL, NULL, NULL,
};
