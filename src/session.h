/* session.h - one live model session and its files.
 *
 * The session is the model that the shell and the dashboard both view: the
 * parameter values, its name (which names its plots), the file it came from,
 * and whether it changed since it was last loaded or saved.  Results that
 * later modules compute (stiffness tables, signals) hang off it too.
 *
 * Session files are text: a header whose first line marks the file as a
 * gearscope session, then one `set NAME VALUE` line per parameter.  Writing
 * is atomic (temporary file in the same directory, then rename), and a
 * file that exists but is not a session is never replaced unless the caller
 * allows it. */
#ifndef SESSION_H
#define SESSION_H

#include <limits.h>

#include "gearbox.h"
#include "params.h"
#include "signals.h"
#include "sigset.h"
#include "views.h"

#define SESSION_MAGIC "# gearscope session"
#define SESSION_END "# end of session"     /* save's last line: without it a file is cut short */
#define SESSION_SETS_MAX 16

typedef struct gs_session {
    gs_params params;
    char name[128];     /* "paper": plots are <outdir>/<name>-<kind>.png */
    char path[PATH_MAX];    /* file it was loaded from or saved to, or "" */
    int modified;       /* parameters changed since load/save */
    stiffness_cache stiffness;  /* TVMS tables of both stages */
    /* the signal sets, side by side (session_ops.h): each run's and import's */
    gs_sigset *sets[SESSION_SETS_MAX];
    gs_params *set_params[SESSION_SETS_MAX];    /* a run set's parameters, NULL for imports */
    int nsets;
    int current;                /* the set a bare signal name means, -1: none */
    unsigned serial;            /* the last serial given to a set or a signal */
    char last_run[SIGSET_NAME_MAX]; /* the set of the last run, "" when none */
    gs_params run_params;       /* the parameters the last run used (with its options) */
    gs_params run_base;         /* the session's parameters when it ran */
    analysis_views views;       /* the last spectrum, peaks, maps */
    void *fit;                  /* fit's cache and last fit (session_fit.c), freed by fit_free */
    void (*fit_free)(void *fit);
} gs_session;

void session_init(gs_session *s);
void session_free(gs_session *s);

/* Apply `set` words (NAME VALUE ... or NAME=VALUE ...) to *p.  On error
 * *p may be partly changed: callers work on a copy. */
int params_apply_words(gs_params *p, int argc, char *const *words, gs_err *e);

/* Write the session file.  `overwrite` allows replacing a file that is not
 * a gearscope session. */
int session_save(const gs_params *p, const char *path, int overwrite, gs_err *e);

/* Read a session file into *out: defaults, then each `set` line, then the
 * cross-parameter checks.  The first line must be the header (SESSION_MAGIC)
 * and the last SESSION_END (a file without it is cut short); only `set`
 * lines, blank lines and comments between them; reads are bounded
 * (LEX_SESSION_MAX bytes, LEX_LINE_MAX a line, no NUL).  On error the message starts with "FILE:LINE: " and *out is
 * untouched. */
int session_load(const char *path, gs_params *out, gs_err *e);

/* Is a view computed from a signal the session still holds as it was? */
int view_current(const gs_session *s, const view_meta *m);

/* The last run's signals, or NULL when there was none (or its set was dropped). */
const signal_set *session_last_run(const gs_session *s);

/* The session name a file gives: its base name without ".gss". */
void session_name_from_path(const char *path, char *name, size_t n);

/* Is the file at path (if any) of the kind whose first bytes are `magic`?
 * Returns 1 yes (and for a stream, a character device or FIFO: written
 * through, never opened here, nothing in it to lose), 0 no, -1 when it does
 * not exist.  Opens regular files only, so it never waits on a FIFO. */
int file_has_magic(const char *path, const char *magic, size_t len);

/* Where a write to a path goes (docs/reliability.md, "Bounds and file
 * targets").  A path is never cut: longer than PATH_MAX, or a component
 * longer than NAME_MAX (each with room for a temporary's suffix), it is
 * refused.  A directory, socket, block device or dangling symbolic link is
 * refused; a character device or FIFO is a stream, written through and
 * never renamed over; a symbolic link to a file leads to that file (path
 * holds it), which is replaced and the link kept. */
#define FILE_TEMP_SUFFIX 24     /* the most a temporary adds to a name */
typedef enum { TARGET_NEW, TARGET_FILE, TARGET_STREAM } file_target_kind;
typedef struct file_target {
    file_target_kind kind;
    int link;                   /* path reached through a symbolic link */
    char path[PATH_MAX];        /* the file written (a link's target) */
} file_target;
int file_target_open(const char *path, file_target *t, gs_err *e);

/* A temporary for t (beside a file; in $TMPDIR or /tmp for a stream),
 * made, registered in the cleanup slot (gs.h) and opened: returns its fd, -1 with
 * e.  file_temp_commit renames it over the file (or copies it into the
 * stream) when rc is GS_OK, else removes it, and clears the slot. */
int file_temp_name(const file_target *t, char *tmp, size_t size, gs_err *e);
int file_temp_commit(const file_target *t, const char *tmp, int rc, gs_err *e);

/* Write `data` to the target of path: a file atomically (temporary file +
 * fsync + rename; the temporary removed on failure and on a signal), a
 * stream written through with every write error reported. */
int file_write_atomic(const char *path, const char *data, size_t len, gs_err *e);

#endif
