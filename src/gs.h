/* gs.h - what every gearscope module shares: status codes and the error
 * carrier.  Numerical and library modules never print: they return a status
 * and, on failure, leave a one-line message (lowercase, no trailing period)
 * in a gs_err that the caller owns and the shell or dashboard shows. */
#ifndef GS_H
#define GS_H

#include <signal.h>
#include <stddef.h>

#ifndef GS_VERSION
#define GS_VERSION "0.1.0"
#endif

/* pi, defined once (ISO C has none: M_PI is POSIX's) */
#define PI 3.14159265358979323846

enum { GS_OK = 0, GS_ERR = -1 };

typedef struct gs_err {
    char msg[512];
} gs_err;

/* Fill e->msg (if e is not NULL) and return GS_ERR, so that a failing path
 * reads `return gs_fail(e, "...", ...);`. */
int gs_fail(gs_err *e, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The one interruption flag: set by SIGINT (gs_catch_sigint) or by a view
 * (the dashboard's Esc); long operations are handed a pointer to it in
 * their hooks and stop at their next step, keeping what they have. */
extern volatile sig_atomic_t gs_interrupted;

/* SIGINT sets gs_interrupted; no SA_RESTART, so blocking reads see EINTR. */
void gs_catch_sigint(void);

/* The cleanup slot: the one temporary file being written (a save, export
 * or plot registers it, and clears it once renamed or removed).  SIGTERM
 * and SIGHUP (gs_catch_fatal) unlink it, then take their default action;
 * the handler reads only a static buffer and calls only unlink, signal and
 * raise (async-signal-safe). */
void gs_temp_register(const char *path);
void gs_temp_clear(void);
void gs_catch_fatal(void);

#endif
