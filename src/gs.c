/* gs.c - the shared error carrier and the interruption flag. */
#define _POSIX_C_SOURCE 200809L
#include "gs.h"

#include <limits.h>
#include <string.h>
#include <unistd.h>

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

static char temp_slot[PATH_MAX];
static volatile sig_atomic_t temp_armed;

void gs_temp_register(const char *path)
{
    temp_armed = 0;
    size_t n = strlen(path);
    if (n >= sizeof temp_slot)
        return;     /* (the writers refuse such names before) */
    memcpy(temp_slot, path, n + 1);
    temp_armed = 1;
}

void gs_temp_clear(void)
{
    temp_armed = 0;
}

static void on_fatal(int sig)
{
    if (temp_armed)
        unlink(temp_slot);
    temp_armed = 0;
    signal(sig, SIG_DFL);
    raise(sig);
}

void gs_catch_fatal(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}
