/* tui_log.h - the dashboard's log: every result and error in the shell's
 * words, kept as lines, and the streams that feed it.
 *
 * While the dashboard owns the screen, the commands' ctx->out and
 * ctx->err_out are streams whose writes become log lines (a command prints
 * exactly what it prints at the prompt), and fd 2 is a pipe drained into
 * the log, so that nothing written to stderr by anyone can scribble over
 * the screen.  No curses here: the dashboard draws the lines. */
#ifndef TUI_LOG_H
#define TUI_LOG_H

#include <stdarg.h>

#include <stdio.h>

enum tui_log_class { LOG_OUT, LOG_ERR, LOG_ECHO, LOG_INFO };

typedef struct tui_log_line {
    char *text;
    int cls;
} tui_log_line;

#define TUI_LOG_MAX 4000

typedef struct tui_log {
    tui_log_line *line;         /* a ring of TUI_LOG_MAX */
    int first, n;
    char partial[2][2048];      /* a line being written to out, err */
    size_t plen[2];
    int scroll;                 /* screen rows scrolled back from the end */
    unsigned serial;            /* counts changes, for redraws */
    int fd2_saved, pipe_r;      /* fd 2 while captured, and the pipe's end */
} tui_log;

void tui_log_init(tui_log *l);
void tui_log_free(tui_log *l);

/* One or more lines (split at '\n'). */
void tui_log_add(tui_log *l, int cls, const char *text);
void tui_log_addf(tui_log *l, int cls, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void tui_log_vaddf(tui_log *l, int cls, const char *fmt, va_list ap) __attribute__((format(printf, 3, 0)));

/* The i-th line, 0 the oldest kept. */
const tui_log_line *tui_log_get(const tui_log *l, int i);

/* A stream whose writes append to the log as class LOG_OUT or LOG_ERR. */
FILE *tui_log_stream(tui_log *l, int cls);
/* Flush a line left without its '\n'. */
void tui_log_flush_partial(tui_log *l);

/* fd 2 into a pipe the log drains (non-blocking: a writer that fills it
 * loses text rather than hanging); restored by tui_log_release_stderr,
 * which is safe to call twice. */
int tui_log_capture_stderr(tui_log *l);
void tui_log_drain_stderr(tui_log *l);
void tui_log_release_stderr(tui_log *l);

#endif
