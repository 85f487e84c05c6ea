/* shell.h - the interactive shell: GNU Readline, completion, history.
 *
 * The prompt is one view of the session (the dashboard is the other).  It
 * completes command names, parameter names after set/show/reset, the
 * choices of a parameter's value, and file names; keeps history in
 * ~/.gearscope_history (GEARSCOPE_HISTORY overrides, empty disables), and
 * treats Ctrl-C at the prompt as "clear the line", never as "leave". */
#ifndef SHELL_H
#define SHELL_H

#include <signal.h>

#include "cmd.h"

/* Run the prompt until quit or end of input.  Returns 0. */
int shell_run(gs_ctx *ctx, int quiet);

#endif
