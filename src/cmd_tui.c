/* cmd_tui.c - tui: the dashboard from the prompt.
 *
 * The command only asks for it: the shell's loop opens the dashboard once
 * the line has run (with readline's handler out of the way), and resumes
 * the prompt when the user leaves, so the command layer never touches the
 * terminal. */
#include "cmd.h"

#include <unistd.h>

static int do_tui(gs_ctx *ctx, int argc, lex_word *argv)
{
    (void)argc;
    (void)argv;
    if (ctx->in_tui) {
        fprintf(ctx->out, "tui: already in the dashboard (q leaves it)\n");
        return GS_OK;
    }
    if (!ctx->interactive || ctx->src || !isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO))
        return cmd_fail(ctx, "tui: the dashboard needs a terminal (type tui at the prompt, or run "
                        "gearscope --tui)");
    ctx->want_tui = 1;
    return GS_OK;
}

const command_def cmd_tui = {
    "tui", do_tui, "tui",
    "open the full-screen dashboard on this session (q comes back)",
    "Opens the dashboard on the session the shell holds: parameters, the\n"
    "current signal or its spectrum, a log of every result in the shell's\n"
    "words, and every action one key away (DASHBOARD below lists the keys).\n"
    "Leaving it with q returns to the prompt with every change kept.  From a\n"
    "script, -c or a pipe there is no terminal to draw on, and tui fails.",
    COMPLETE_NONE,
    1,
    NULL, NULL, NULL,
};
