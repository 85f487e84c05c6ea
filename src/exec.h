/* exec.h - running commands: one line, a file, or a stream.
 *
 * Every way in (the prompt, -c, a script, a pipe, source, the dashboard)
 * goes through exec_line, so a command behaves the same from each.  Errors
 * are printed to stderr with their location: "gearscope: FILE:LINE: msg"
 * from files and pipes, "gearscope: msg" from -c, "error: msg" at the
 * prompt.  Lines and files stop at the first failing command unless
 * onerror is continue. */
#ifndef EXEC_H
#define EXEC_H

#include "cmd.h"

/* Run the commands of one line.  Returns GS_OK or GS_ERR (a command
 * failed; its message has been printed). */
int exec_line(gs_ctx *ctx, const char *line);

/* Run a command file.  `name` is what errors call it ("<stdin>" for a
 * pipe).  Returns GS_ERR if any command failed. */
int exec_stream(gs_ctx *ctx, FILE *f, const char *name);
int exec_file(gs_ctx *ctx, const char *path);

/* Reads are bounded (lexer.h): a line of LEX_LINE_MAX bytes, a command file
 * of LEX_SCRIPT_MAX (checked before anything runs when it is a regular
 * file), no NUL byte; a directory is refused; a pipe on stdin is bounded by
 * the line only (it may feed commands for as long as it likes). */

/* A script given on the command line (gearscope FILE, -i FILE): 0 when it
 * was read (ctx->failures counts what failed), 2 when it cannot be opened,
 * 1 when it is refused (a directory, too large); the message is printed. */
int exec_script(gs_ctx *ctx, const char *path);

/* The lines of repeated -c, in order, as a script's lines: a failing line
 * stops the rest unless onerror is continue; Ctrl-C stops the rest. */
int exec_lines(gs_ctx *ctx, int n, char *const *lines);

/* Print ctx->err with the current location (and clear it). */
void exec_report(gs_ctx *ctx);

#endif
