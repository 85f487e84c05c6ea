/* gs.c - the shared error carrier and the interruption flag. */
#define _POSIX_C_SOURCE 200809L
#include "gs.h"

#include <string.h>

#include <stdarg.h>
#include <stdio.h>

int gs_fail(gs_err *e, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
    }
    return GS_ERR;
}

volatile sig_atomic_t gs_interrupted;

static void on_sigint(int sig)
{
    (void)sig;
    gs_interrupted = 1;
}

void gs_catch_sigint(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
}
