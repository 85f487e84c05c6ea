/* tui_log.c - see tui_log.h */
#define _GNU_SOURCE
#include "tui_log.h"

#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void tui_log_init(tui_log *l)
{
    memset(l, 0, sizeof *l);
    l->line = calloc(TUI_LOG_MAX, sizeof *l->line);
    l->fd2_saved = -1;
    l->pipe_r = -1;
}

void tui_log_free(tui_log *l)
{
    tui_log_release_stderr(l);
    if (l->line)
        for (int i = 0; i < l->n; i++)
            free(l->line[(l->first + i) % TUI_LOG_MAX].text);
    free(l->line);
    l->line = NULL;
    l->n = 0;
}

/* Keep printable text: a tab becomes spaces, other control bytes go (the
 * shell's "\r" progress line is not written to these streams: they are not
 * terminals). */
static void add_one(tui_log *l, int cls, const char *s, size_t len)
{
    if (!l->line)
        return;
    char *t = malloc(len * 4 + 1);
    if (!t)
        return;
    size_t k = 0;
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '\t') {
            do
                t[k++] = ' ';
            while (k % 4);
        } else if (c >= 32 && c != 127) {
            t[k++] = (char)c;
        }
    }
    t[k] = '\0';
    int slot;
    if (l->n < TUI_LOG_MAX) {
        slot = (l->first + l->n) % TUI_LOG_MAX;
        l->n++;
    } else {
        slot = l->first;
        free(l->line[slot].text);
        l->first = (l->first + 1) % TUI_LOG_MAX;
    }
    l->line[slot] = (tui_log_line){t, cls};
    l->serial++;
}

void tui_log_add(tui_log *l, int cls, const char *text)
{
    const char *s = text;
    for (;;) {
        const char *nl = strchr(s, '\n');
        if (!nl) {
            if (*s)
                add_one(l, cls, s, strlen(s));
            return;
        }
        add_one(l, cls, s, (size_t)(nl - s));
        s = nl + 1;
    }
}

void tui_log_vaddf(tui_log *l, int cls, const char *fmt, va_list ap)
{
    /* sized from the text: a log line is never cut (the screen wraps it) */
    va_list again;
    va_copy(again, ap);
    int n = vsnprintf(NULL, 0, fmt, ap);
    char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (buf) {
        vsnprintf(buf, (size_t)n + 1, fmt, again);
        tui_log_add(l, cls, buf);
        free(buf);
    } else {
        tui_log_add(l, LOG_ERR, "(out of memory for a log line)");
    }
    va_end(again);
}

void tui_log_addf(tui_log *l, int cls, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tui_log_vaddf(l, cls, fmt, ap);
    va_end(ap);
}

const tui_log_line *tui_log_get(const tui_log *l, int i)
{
    if (i < 0 || i >= l->n)
        return NULL;
    return &l->line[(l->first + i) % TUI_LOG_MAX];
}

/* ---- streams ---------------------------------------------------------- */

typedef struct cookie {
    tui_log *log;
    int which;          /* 0 out, 1 err */
} cookie;

static void append(tui_log *l, int which, const char *buf, size_t size)
{
    int cls = which ? LOG_ERR : LOG_OUT;
    for (size_t i = 0; i < size; i++) {
        char c = buf[i];
        if (c == '\n') {
            add_one(l, cls, l->partial[which], l->plen[which]);
            l->plen[which] = 0;
        } else if (c == '\r') {
            l->plen[which] = 0;     /* a line rewritten in place: keep the last version */
        } else if (l->plen[which] < sizeof l->partial[which] - 1) {
            l->partial[which][l->plen[which]++] = c;
        }
    }
}

static ssize_t cookie_write(void *c, const char *buf, size_t size)
{
    cookie *k = c;
    append(k->log, k->which, buf, size);
    return (ssize_t)size;
}

static int cookie_close(void *c)
{
    free(c);
    return 0;
}

FILE *tui_log_stream(tui_log *l, int cls)
{
    cookie *k = malloc(sizeof *k);
    if (!k)
        return NULL;
    k->log = l;
    k->which = cls == LOG_ERR;
    cookie_io_functions_t io = {.write = cookie_write, .close = cookie_close};
    FILE *f = fopencookie(k, "w", io);
    if (!f) {
        free(k);
        return NULL;
    }
    setvbuf(f, NULL, _IOLBF, 0);
    return f;
}

void tui_log_flush_partial(tui_log *l)
{
    for (int w = 0; w < 2; w++)
        if (l->plen[w]) {
            add_one(l, w ? LOG_ERR : LOG_OUT, l->partial[w], l->plen[w]);
            l->plen[w] = 0;
        }
}

/* ---- fd 2 ------------------------------------------------------------- */

int tui_log_capture_stderr(tui_log *l)
{
    int p[2];
    if (pipe(p) < 0)
        return -1;
    for (int i = 0; i < 2; i++) {
        fcntl(p[i], F_SETFL, fcntl(p[i], F_GETFL) | O_NONBLOCK);
        fcntl(p[i], F_SETFD, FD_CLOEXEC);
    }
    fflush(stderr);
    l->fd2_saved = fcntl(2, F_DUPFD_CLOEXEC, 3);
    if (l->fd2_saved < 0 || dup2(p[1], 2) < 0) {
        close(p[0]);
        close(p[1]);
        if (l->fd2_saved >= 0)
            close(l->fd2_saved);
        l->fd2_saved = -1;
        return -1;
    }
    close(p[1]);
    l->pipe_r = p[0];
    return 0;
}

void tui_log_drain_stderr(tui_log *l)
{
    if (l->pipe_r < 0)
        return;
    char buf[4096];
    ssize_t r;
    while ((r = read(l->pipe_r, buf, sizeof buf)) > 0)
        append(l, 1, buf, (size_t)r);
}

void tui_log_release_stderr(tui_log *l)
{
    if (l->fd2_saved < 0)
        return;
    fflush(stderr);
    tui_log_drain_stderr(l);
    dup2(l->fd2_saved, 2);
    close(l->fd2_saved);
    l->fd2_saved = -1;
    close(l->pipe_r);
    l->pipe_r = -1;
}
