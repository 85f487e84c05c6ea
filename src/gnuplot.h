/* gnuplot.h - the gnuplot driver: gnuplot as a child process, fed inline
 * data, with every plot confirmed before the call returns (spec
 * workbench.md, "Rendering").
 *
 * A library module: it never prints, never exits, never touches the
 * terminal.  Every function returns GS_OK or GS_ERR and fills the caller's
 * gs_err with one line (lowercase, no trailing period); the command layer
 * prefixes "plot: ".
 *
 * The child.  gp_open forks and execvp's the program (no shell is ever
 * involved) with its stdin and its stderr on pipes, stdout on /dev/null,
 * in a process group of its own (a Ctrl-C at the terminal does not reach
 * it) and with SIGPIPE back at its default.  gnuplot itself is run as
 * `gnuplot --default-settings`, so that no ~/.gnuplot or gnuplotrc changes
 * the plots.  A program that cannot be started (not found, not
 * executable) is reported by gp_open itself: the child sends execvp's
 * errno back through a close-on-exec pipe.
 *
 * The protocol.  gp_cmd and gp_datablock only write; gnuplot's complaints
 * are collected from its stderr as they come.  gp_sync ends a plot: it
 * sends `unset output`, `set print` (print back to stderr) and
 * `print "GS_SYNC_<n>"`, then waits (poll, at most the time-out) for that
 * line on stderr.  Any other text gnuplot wrote since the previous sync
 * (an error, a warning, the output of a `show`) makes gp_sync fail with
 * "gnuplot said: <its first meaningful lines, joined on one line>"; the
 * gp_proc stays usable for the next plot.  So when gp_sync returns GS_OK,
 * every command before it has run cleanly and the output file is complete
 * and closed.  When it fails, an output file named in the failed batch may
 * exist, empty or partial: the caller removes it.
 *
 * Failures of the child.  A child that died (exited, killed: EOF on its
 * stderr, EPIPE on its stdin) gives "gnuplot died (killed by signal 9)" or
 * "gnuplot died (exit status 1); it said: <its words>"; one that does not answer
 * gives "gnuplot did not answer within 0.5 s" (or "did not read its input
 * within ..." when a write stalls).  After such an error the gp_proc is
 * broken: every later call fails at once with the same reason, and the
 * caller closes it and opens a new one; the caller's process is never
 * harmed.  SIGPIPE is blocked only around each write (and a SIGPIPE that
 * write raised is consumed); the caller's signal dispositions and mask are
 * left as they were.  (sigprocmask: the process is single-threaded.)
 *
 * Data.  gp_datablock sends `$name << EOD`, the rows (%.9g, blank
 * separated), `EOD`.  Non-finite values go as NaN: gnuplot skips NaN as a
 * missing point but reads "inf" as a number, which would wreck autoscaling
 * and stats.  A matrix goes as a `nonuniform matrix` datablock (plot it
 * with `plot $m nonuniform matrix using 1:2:3 with image`).  Text costs
 * gnuplot about 1.3 us a byte, because gnuplot 5.4 reads its stdin with
 * one read(2) per byte (strace: 4.9 MB, 4.9 million reads, 6.5 s, against
 * 0.06 s for the same file given as a script): fine for line plots (a few
 * thousand points), too slow for an 800 x 513 matrix (4.9 MB, 6.5 s).
 * Large data goes binary instead, which gnuplot fread()s: `plot '-' binary
 * array=(800,513) format='%float64' ... with image` then gp_write of the
 * doubles: 0.02 s to send, 0.35 s with the 1200 x 800 picture (unit test).
 *
 * Warnings.  gnuplot writes its warnings to stderr too ("warning: empty y
 * range", "matrix contains missing or undefined values"); like errors,
 * they make gp_sync fail: give constant data an explicit range, and a
 * matrix no NaN.
 *
 * Quoting.  gnuplot 5.4 rules, checked against the real program (see the
 * unit tests): inside single quotes there is no backslash processing, no
 * backquote command substitution and no @macro expansion; a quote is
 * written as two ('') but 5.4's scanner reads that wrongly when the
 * doubled quote comes first in the string or next to another one (''' and
 * '''' split the literal into several tokens).  Double quotes process
 * backslashes and DO run `backquotes`.  The @macro expander counts single
 * quotes even inside double quotes, so "'" must not be used for a quote.
 * `set output '|cmd'` runs cmd through a shell, and `set output '~/x'`
 * expands the tilde.  gp_quote therefore writes 'text' with each isolated
 * quote doubled, and, for the awkward cases (a leading quote, two or more
 * quotes in a row), the string expression ('a'."\047\047".'b'), which
 * gnuplot accepts wherever it takes a string.  Control characters (bytes
 * below 0x20 and DEL) are refused: a newline would end the command. */
#ifndef GNUPLOT_H
#define GNUPLOT_H

#include <stddef.h>
#include <sys/types.h>

#include "gs.h"

typedef struct gp_proc gp_proc;

#define GP_TIMEOUT_DEFAULT 5.0   /* seconds, when timeout_s <= 0 */

/* Start `program` (NULL or "" means "gnuplot") as `program
 * --default-settings`.  On success *out is the driver; on failure *out is
 * NULL, no child is left and e says why: "could not start gnuplot
 * (program 'X': No such file or directory)".  timeout_s bounds every wait
 * of this driver (a sync, a stalled write); <= 0 gives GP_TIMEOUT_DEFAULT.
 * gp_open does not wait for gnuplot: a program that starts but is not
 * gnuplot shows at the first gp_sync. */
int gp_open(gp_proc **out, const char *program, double timeout_s, gs_err *e);

/* The same with the child's whole argv (argv[0] is the program, looked up
 * in PATH; NULL-terminated): for substitutes that must not get
 * --default-settings (tests use `cat`, which never answers). */
int gp_open_argv(gp_proc **out, char *const argv[], double timeout_s, gs_err *e);

/* Send trusted command text (a newline is added when missing).  Any user
 * text in it must come through gp_quote / gp_quote_path.  Fails only when
 * the child is gone or stalls; gnuplot's errors show at gp_sync. */
int gp_cmd(gp_proc *g, gs_err *e, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Send raw bytes: the inline data of the `plot '-' binary ...` command
 * sent just before (gnuplot reads binary as the host's doubles with
 * format='%float64').  Caution: if gnuplot refused that command, it reads
 * these bytes as command lines (the refusal shows at gp_sync); datablocks
 * never have that risk, so binary is for data of the program's own
 * making after commands of its own making. */
int gp_write(gp_proc *g, const void *data, size_t n, gs_err *e);

/* Send the datablock $name (name: a letter or '_', then letters, digits,
 * '_'; without the '$') of `rows` rows of `cols` columns, row-major.
 * block_rows > 0 writes an empty line after every block_rows rows (the
 * scans of a grid for splot/pm3d); 0 writes none. */
int gp_datablock(gp_proc *g, const char *name, const double *data, size_t rows, size_t cols,
                 size_t block_rows, gs_err *e);

/* Send the datablock $name as a nonuniform matrix: z has ny rows of nx
 * values (z[iy * nx + ix] at x[ix], y[iy]). */
int gp_datablock_matrix(gp_proc *g, const char *name, const double *x, size_t nx,
                        const double *y, size_t ny, const double *z, gs_err *e);

/* End a batch: unset output, sync marker, wait for it, report what gnuplot
 * said (see above). */
int gp_sync(gp_proc *g, gs_err *e);

/* Write into buf (size n) a gnuplot string expression that evaluates to
 * exactly s (see "Quoting").  GS_ERR for control characters ("a gnuplot
 * string may not contain control characters (byte 0x0a at offset 3)") or
 * when buf is too small. */
int gp_quote(char *buf, size_t n, const char *s, gs_err *e);

/* gp_quote for a file name given to gnuplot (`set output`, `cd`, `load`,
 * a data file): refuses the empty name; a relative name that starts with
 * '|', '<' or '~' (which gnuplot would run as a command or expand) is
 * written as "./name", the same file. */
int gp_quote_path(char *buf, size_t n, const char *path, gs_err *e);

/* For text shown in enhanced mode (titles, labels): escape gnuplot's
 * enhanced-text specials so that the text shows as written.  A text with
 * none of ^ _ @ & ~ { } is copied as is (gnuplot does not parse it);
 * otherwise each of ^ _ @ & ~ { } and backslash gets a backslash in front.
 * The result is then quoted with gp_quote.  (The other way: set the text
 * `noenhanced`.)  GS_ERR when buf is too small. */
int gp_enhanced_escape(char *buf, size_t n, const char *s, gs_err *e);

/* The child's pid (for tests), or -1 once it has been reaped. */
pid_t gp_pid(const gp_proc *g);

/* End the child: "quit", close its stdin, wait up to a second, then
 * SIGKILL; reap it, close the pipes, free g.  NULL is allowed. */
void gp_close(gp_proc *g);

#endif
