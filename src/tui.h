/* tui.h - the full-screen dashboard (gearscope --tui, or tui at the prompt).
 *
 * A second view of the session the shell holds: the same commands through
 * exec_line, the same session layer, results and errors in the shell's
 * words in its log.  It owns the terminal between tui_run's start and its
 * return, and gives it back restored on every way out. */
#ifndef TUI_H
#define TUI_H

#include <stddef.h>

#include "cmd.h"

enum { TUI_LEFT = 0, TUI_FAILED = 1, TUI_TERMINATED = 2 };

/* Can the dashboard run here (stdin and stdout terminals, a TERM that can
 * address the cursor)?  0 yes; -1 no, with the reason in msg (one line,
 * without a prefix). */
int tui_check_terminal(char *msg, size_t n);

/* Run the dashboard on ctx's session until the user leaves.  from_shell:
 * q returns to the prompt (nothing is lost, so no warning); otherwise q is
 * the shell's quit.  Returns TUI_LEFT, TUI_FAILED (could not start: the
 * reason was printed to stderr) or TUI_TERMINATED (SIGTERM or SIGHUP: the
 * screen is restored and the reason printed). */
int tui_run(gs_ctx *ctx, int from_shell);

#endif
