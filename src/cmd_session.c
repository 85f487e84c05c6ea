/* cmd_session.c - load, save, source: sessions and command files. */
#include "cmd.h"
#include "exec.h"
#include "strutil.h"

#include <string.h>

static int do_load(gs_ctx *ctx, int argc, lex_word *argv)
{
    if (argc != 1)
        return cmd_fail(ctx, "load takes one FILE (a session saved by save)");
    gs_params p;
    gs_err e;
    if (session_load(argv[0].text, &p, &e) != GS_OK)
        return cmd_fail_err(ctx, &e);
    gs_session *s = ctx->session;
    s->params = p;
    str_copy(s->path, argv[0].text, sizeof s->path);
    session_name_from_path(argv[0].text, s->name, sizeof s->name);
    s->modified = 0;
    fprintf(ctx->out, "loaded session '%s' from %s\n", s->name, s->path);
    return GS_OK;
}

const command_def cmd_load = {
    "load", do_load, "load FILE",
    "replace the session's parameters with those of a session file",
    "Reads a session file written by save (or by hand): comments and set\n"
    "lines only.  Parameters the file does not name take their defaults, so\n"
    "a session loads the same whatever came before.  The whole file is\n"
    "checked first; on any error the message names FILE:LINE and the\n"
    "session is left exactly as it was.  The session takes the file's base\n"
    "name, which names its plots.",
    COMPLETE_FILE,
    0,
    NULL,
};

static int do_save(gs_ctx *ctx, int argc, lex_word *argv)
{
    gs_session *s = ctx->session;
    if (argc > 1)
        return cmd_fail(ctx, "save takes at most one FILE");
    const char *path = argc ? argv[0].text : s->path;
    if (!path[0])
        return cmd_fail(ctx, "save needs a FILE: this session has not been saved yet "
                        "(for example: save mysession.gss)");
    char target[sizeof s->path];
    str_copy(target, path, sizeof target);
    gs_err e;
    int existed = file_has_magic(target, SESSION_MAGIC, strlen(SESSION_MAGIC)) >= 0;
    if (session_save(&s->params, target, params_int(&s->params, P_OVERWRITE), &e) != GS_OK)
        return cmd_fail_err(ctx, &e);
    str_copy(s->path, target, sizeof s->path);
    session_name_from_path(target, s->name, sizeof s->name);
    s->modified = 0;
    fprintf(ctx->out, "saved session '%s' to %s%s\n", s->name, s->path,
            existed ? " (replacing the previous version)" : "");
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
    NULL,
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
    "the file, unless onerror is continue.",
    COMPLETE_FILE,
    0,
    NULL,
};
