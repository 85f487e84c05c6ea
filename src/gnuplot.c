/* gnuplot.c - the gnuplot driver (see gnuplot.h). */
#define _POSIX_C_SOURCE 200809L
#include "gnuplot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define TEXT_MAX  65536        /* stderr text kept between two syncs ... */
#define TEXT_HEAD 4096         /* ... of which, when more came, its start */
#define SAID_MAX  360          /* what "gnuplot said: " quotes */
#define SAID_LINES 3

struct gp_proc {
    pid_t pid;
    int reaped, status;
    int in_fd, err_fd;
    int err_eof;
    double timeout;
    unsigned long serial;
    int broken;                /* no further use: why says why */
    char why[sizeof(((gs_err *)0)->msg)];
    char *text;                /* stderr since the last sync */
    size_t tlen, tcap;
    int dropped;               /* text was cut (its middle dropped) */
    unsigned long cuts;        /* how often: a sync then scans again */
    char prog[128];
};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int ms_left(double deadline)
{
    double left = deadline - now_s();
    if (left <= 0)
        return 0;
    return left > 1e6 ? 1000000000 : (int)(left * 1000) + 1;
}

static void nap_ms(int ms)
{
    struct timespec t = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&t, &t) < 0 && errno == EINTR) {
    }
}

static int set_flag(int fd, int getcmd, int setcmd, int flag)
{
    int f = fcntl(fd, getcmd);
    return f < 0 ? -1 : fcntl(fd, setcmd, f | flag);
}

static int cloexec_pipe(int p[2])
{
    if (pipe(p) < 0)
        return -1;
    if (set_flag(p[0], F_GETFD, F_SETFD, FD_CLOEXEC) < 0 ||
        set_flag(p[1], F_GETFD, F_SETFD, FD_CLOEXEC) < 0) {
        close(p[0]);
        close(p[1]);
        return -1;
    }
    return 0;
}

/* ---- the child's state ---------------------------------------------- */

/* Reap the child if it has ended, waiting up to wait_s.  1 when reaped. */
static int reap(gp_proc *g, double wait_s)
{
    if (g->reaped)
        return 1;
    double deadline = now_s() + wait_s;
    for (;;) {
        int st;
        pid_t r = waitpid(g->pid, &st, WNOHANG);
        if (r == g->pid || (r < 0 && errno == ECHILD)) {
            g->reaped = 1;
            g->status = r == g->pid ? st : 0;
            return 1;
        }
        if (r < 0 && errno != EINTR)
            return 0;
        if (now_s() >= deadline)
            return 0;
        nap_ms(2);
    }
}

static void describe_status(const gp_proc *g, char *buf, size_t n)
{
    if (!g->reaped)
        snprintf(buf, n, "it closed its pipes");
    else if (WIFSIGNALED(g->status))
        snprintf(buf, n, "killed by signal %d", WTERMSIG(g->status));
    else if (WIFEXITED(g->status))
        snprintf(buf, n, "exit status %d", WEXITSTATUS(g->status));
    else
        snprintf(buf, n, "wait status %d", g->status);
}

/* Too much text: keep its first TEXT_HEAD bytes (what gnuplot said first)
 * and its last complete lines (where the marker will be). */
static void cut_text(gp_proc *g)
{
    size_t tail = TEXT_MAX / 2;
    if (g->tlen <= TEXT_HEAD + tail)
        return;
    size_t from = g->tlen - tail;
    char *nl = memchr(g->text + from, '\n', g->tlen - from);
    from = nl ? (size_t)(nl - g->text) : from;   /* keep the '\n': a line starts after it */
    memmove(g->text + TEXT_HEAD, g->text + from, g->tlen - from);
    g->tlen = TEXT_HEAD + (g->tlen - from);
    g->text[g->tlen] = '\0';
    g->dropped = 1;
    g->cuts++;
}

/* Read what stderr has now (non-blocking fd).  Sets err_eof at EOF. */
static void read_err(gp_proc *g)
{
    char chunk[8192];
    while (!g->err_eof) {
        ssize_t r = read(g->err_fd, chunk, sizeof chunk);
        if (r > 0) {
            size_t keep = (size_t)r;
            if (g->tlen + keep > TEXT_MAX)
                cut_text(g);
            if (g->tlen + keep + 1 > g->tcap) {
                size_t cap = g->tcap ? g->tcap : 4096;
                while (cap < g->tlen + keep + 1)
                    cap *= 2;
                char *t = realloc(g->text, cap);
                if (!t) {
                    g->dropped = 1;
                    continue;
                }
                g->text = t;
                g->tcap = cap;
            }
            memcpy(g->text + g->tlen, chunk, keep);
            g->tlen += keep;
            g->text[g->tlen] = '\0';
        } else if (r == 0) {
            g->err_eof = 1;
        } else if (errno == EINTR) {
            continue;
        } else {
            if (errno != EAGAIN && errno != EWOULDBLOCK)
                g->err_eof = 1;
            return;
        }
    }
}

/* Is [s, s+n) one of our markers?  Its serial goes to *serial. */
static int is_marker(const char *s, size_t n, unsigned long *serial)
{
    static const char pre[] = "GS_SYNC_";
    size_t k = sizeof pre - 1;
    if (n <= k || memcmp(s, pre, k) != 0)
        return 0;
    unsigned long v = 0;
    for (size_t i = k; i < n; i++) {
        if (s[i] < '0' || s[i] > '9')
            return 0;
        v = v * 10 + (unsigned long)(s[i] - '0');
    }
    if (serial)
        *serial = v;
    return 1;
}

/* The meaningful lines of gnuplot's text, joined on one line: no blank
 * lines, no echo of the command ("gnuplot> ..."), no caret lines, no
 * stale markers, "line 0: " taken off. */
static void summarize(const char *text, size_t len, int dropped, char *out, size_t n)
{
    size_t o = 0;
    int lines = 0, more = 0;
    out[0] = '\0';
    const char *p = text, *end = text + len;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        const char *q = nl ? nl : end;
        const char *a = p, *b = q;
        p = nl ? nl + 1 : end;
        while (a < b && (*a == ' ' || *a == '\t' || *a == '\r'))
            a++;
        while (b > a && (b[-1] == ' ' || b[-1] == '\t' || b[-1] == '\r'))
            b--;
        if (a == b || is_marker(a, (size_t)(b - a), NULL))
            continue;
        if ((size_t)(b - a) >= 8 && memcmp(a, "gnuplot>", 8) == 0)
            continue;
        const char *c = a;
        while (c < b && (*c == '^' || *c == ' '))
            c++;
        if (c == b)
            continue;
        if ((size_t)(b - a) > 5 && memcmp(a, "line ", 5) == 0) {
            c = a + 5;
            while (c < b && *c >= '0' && *c <= '9')
                c++;
            if (c > a + 5 && c + 1 < b && c[0] == ':' && c[1] == ' ')
                a = c + 2;
            while (a < b && (*a == ' ' || *a == '\t'))
                a++;
        }
        if (lines == SAID_LINES) {
            more = 1;
            break;
        }
        /* copy, with any control character made a blank */
        if (lines && o + 2 < n) {
            out[o++] = ';';
            out[o++] = ' ';
        }
        for (const char *s = a; s < b && o + 1 < n; s++)
            out[o++] = ((unsigned char)*s < 0x20 || *s == 0x7f) ? ' ' : *s;
        out[o] = '\0';
        lines++;
    }
    if ((more || dropped) && o + 5 < n)
        snprintf(out + o, n - o, " ...");
    if (o + 1 >= n && n > 4)
        memcpy(out + n - 4, "...", 4);
}

static void clear_text(gp_proc *g)
{
    g->tlen = 0;
    g->dropped = 0;
    if (g->text)
        g->text[0] = '\0';
}

static int broken(gp_proc *g, gs_err *e, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int broken(gp_proc *g, gs_err *e, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(g->why, sizeof g->why, fmt, ap);
    va_end(ap);
    g->broken = 1;
    return gs_fail(e, "%s", g->why);
}

/* The child is gone (EOF on stderr or EPIPE on stdin): collect its last
 * words and its status. */
static int died(gp_proc *g, gs_err *e)
{
    double deadline = now_s() + (g->timeout < 1 ? g->timeout : 1);
    while (!g->err_eof) {
        struct pollfd pf = {g->err_fd, POLLIN, 0};
        int left = ms_left(deadline);
        if (left == 0 || poll(&pf, 1, left) == 0)
            break;
        read_err(g);
    }
    reap(g, g->timeout < 1 ? g->timeout : 1);
    char how[64], said[SAID_MAX];
    describe_status(g, how, sizeof how);
    summarize(g->text ? g->text : "", g->tlen, g->dropped, said, sizeof said);
    clear_text(g);
    if (said[0])
        return broken(g, e, "gnuplot died (%s); it said: %s", how, said);
    return broken(g, e, "gnuplot died (%s)", how);
}

/* ---- writing ------------------------------------------------------ */

/* Write all of buf to the child's stdin, reading its stderr meanwhile (so
 * that neither side can block the other).  SIGPIPE is blocked for the
 * time of the write; one it raised is consumed. */
static int write_all(gp_proc *g, const char *buf, size_t len, gs_err *e)
{
    if (g->broken)
        return gs_fail(e, "%s", g->why);
    sigset_t pipeset, old, pending;
    sigemptyset(&pipeset);
    sigaddset(&pipeset, SIGPIPE);
    sigprocmask(SIG_BLOCK, &pipeset, &old);
    sigpending(&pending);
    int was_pending = sigismember(&pending, SIGPIPE);

    int rc = GS_OK, epipe = 0;
    double deadline = now_s() + g->timeout;
    while (len > 0) {
        struct pollfd pf[2] = {{g->in_fd, POLLOUT, 0}, {g->err_fd, POLLIN, 0}};
        int nf = g->err_eof ? 1 : 2;
        int left = ms_left(deadline);
        int r = left ? poll(pf, (nfds_t)nf, left) : 0;
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            rc = broken(g, e, "gnuplot: poll failed (%s)", strerror(errno));
            break;
        }
        if (r == 0) {
            rc = broken(g, e, "gnuplot did not read its input within %g s", g->timeout);
            break;
        }
        if (nf == 2 && pf[1].revents)
            read_err(g);
        if (pf[0].revents) {
            ssize_t w = write(g->in_fd, buf, len);
            if (w > 0) {
                buf += w;
                len -= (size_t)w;
                deadline = now_s() + g->timeout;
            } else if (w < 0 && errno == EPIPE) {
                epipe = 1;
                break;
            } else if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
                rc = broken(g, e, "gnuplot: cannot write to it (%s)", strerror(errno));
                break;
            }
        }
    }
    if (epipe && !was_pending) {
        struct timespec zero = {0, 0};
        while (sigtimedwait(&pipeset, NULL, &zero) < 0 && errno == EINTR) {
        }
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    if (epipe)
        return died(g, e);
    return rc;
}

/* A buffered writer for datablocks. */
typedef struct wbuf {
    gp_proc *g;
    gs_err *e;
    int rc;
    size_t len;
    char buf[1 << 16];
} wbuf;

static void wb_flush(wbuf *w)
{
    if (w->rc == GS_OK && w->len)
        w->rc = write_all(w->g, w->buf, w->len, w->e);
    w->len = 0;
}

static void wb_put(wbuf *w, const char *s, size_t n)
{
    if (w->len + n > sizeof w->buf)
        wb_flush(w);
    memcpy(w->buf + w->len, s, n);
    w->len += n;
}

static void wb_num(wbuf *w, double v, char sep)
{
    if (w->len + 40 > sizeof w->buf)
        wb_flush(w);
    int k;
    if (isfinite(v))
        k = snprintf(w->buf + w->len, 40, "%.9g", v);
    else {
        memcpy(w->buf + w->len, "NaN", 3);
        k = 3;
    }
    w->len += (size_t)k;
    w->buf[w->len++] = sep;
}

static int valid_name(const char *name)
{
    if (!name || !(name[0] == '_' || (name[0] >= 'a' && name[0] <= 'z') ||
                   (name[0] >= 'A' && name[0] <= 'Z')))
        return 0;
    for (const char *s = name; *s; s++)
        if (!(*s == '_' || (*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') ||
              (*s >= '0' && *s <= '9')))
            return 0;
    return strlen(name) < 64;
}

/* ---- the API ------------------------------------------------------ */

int gp_open(gp_proc **out, const char *program, double timeout_s, gs_err *e)
{
    char *argv[3];
    argv[0] = (char *)(program && *program ? program : "gnuplot");
    argv[1] = (char *)"--default-settings";
    argv[2] = NULL;
    return gp_open_argv(out, argv, timeout_s, e);
}

static void child(char *const argv[], int in_rd, int err_wr, int ex_wr)
{
    setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    struct sigaction dfl;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    int sigs[] = {SIGPIPE, SIGINT, SIGQUIT, SIGTERM, SIGHUP, SIGCHLD};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        sigaction(sigs[i], &dfl, NULL);

    int devnull = open("/dev/null", O_WRONLY | O_CLOEXEC);
    int fds[3] = {in_rd, devnull, err_wr};
    for (int t = 0; t < 3; t++) {
        if (fds[t] < 0)
            continue;
        if (fds[t] == t) {
            int f = fcntl(t, F_GETFD);
            if (f >= 0)
                fcntl(t, F_SETFD, f & ~FD_CLOEXEC);
        } else if (dup2(fds[t], t) < 0) {
            int er = errno;
            (void)!write(ex_wr, &er, sizeof er);
            _exit(127);
        }
    }
    execvp(argv[0], argv);
    int er = errno;
    (void)!write(ex_wr, &er, sizeof er);
    _exit(127);
}

int gp_open_argv(gp_proc **out, char *const argv[], double timeout_s, gs_err *e)
{
    *out = NULL;
    if (!argv || !argv[0] || !argv[0][0])
        return gs_fail(e, "could not start gnuplot (no program given)");
    const char *prog = argv[0];
    int in[2] = {-1, -1}, err[2] = {-1, -1}, ex[2] = {-1, -1};
    if (cloexec_pipe(in) < 0 || cloexec_pipe(err) < 0 || cloexec_pipe(ex) < 0) {
        int er = errno;
        for (int i = 0; i < 2; i++) {
            if (in[i] >= 0)
                close(in[i]);
            if (err[i] >= 0)
                close(err[i]);
            if (ex[i] >= 0)
                close(ex[i]);
        }
        return gs_fail(e, "could not start gnuplot (program '%s': pipe: %s)", prog, strerror(er));
    }
    gp_proc *g = calloc(1, sizeof *g);
    if (!g) {
        for (int i = 0; i < 2; i++) {
            close(in[i]);
            close(err[i]);
            close(ex[i]);
        }
        return gs_fail(e, "could not start gnuplot (out of memory)");
    }
    pid_t pid = fork();
    if (pid < 0) {
        int er = errno;
        for (int i = 0; i < 2; i++) {
            close(in[i]);
            close(err[i]);
            close(ex[i]);
        }
        free(g);
        return gs_fail(e, "could not start gnuplot (program '%s': fork: %s)", prog, strerror(er));
    }
    if (pid == 0)
        child(argv, in[0], err[1], ex[1]);
    setpgid(pid, pid);         /* also done by the child; either may fail harmlessly */
    close(in[0]);
    close(err[1]);
    close(ex[1]);

    /* EOF: execvp succeeded (the pipe was close-on-exec); an int: its errno */
    int er = 0;
    size_t got = 0;
    while (got < sizeof er) {
        ssize_t r = read(ex[0], (char *)&er + got, sizeof er - got);
        if (r > 0)
            got += (size_t)r;
        else if (r == 0 || errno != EINTR)
            break;
    }
    close(ex[0]);

    g->pid = pid;
    g->in_fd = in[1];
    g->err_fd = err[0];
    g->timeout = timeout_s > 0 ? timeout_s : GP_TIMEOUT_DEFAULT;
    snprintf(g->prog, sizeof g->prog, "%s", prog);
    if (got == sizeof er) {
        int st;
        while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
        }
        close(in[1]);
        close(err[0]);
        free(g);
        return gs_fail(e, "could not start gnuplot (program '%s': %s)", prog, strerror(er));
    }
    set_flag(g->in_fd, F_GETFL, F_SETFL, O_NONBLOCK);
    set_flag(g->err_fd, F_GETFL, F_SETFL, O_NONBLOCK);
    *out = g;
    return GS_OK;
}

int gp_cmd(gp_proc *g, gs_err *e, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char small[1024];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return gs_fail(e, "gnuplot: bad command format");
    char *text = small;
    if ((size_t)n + 2 > sizeof small) {
        text = malloc((size_t)n + 2);
        if (!text)
            return gs_fail(e, "gnuplot: out of memory");
        va_start(ap, fmt);
        vsnprintf(text, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    if (n == 0 || text[n - 1] != '\n') {
        text[n++] = '\n';
        text[n] = '\0';
    }
    int rc = write_all(g, text, (size_t)n, e);
    if (text != small)
        free(text);
    return rc;
}

int gp_write(gp_proc *g, const void *data, size_t n, gs_err *e)
{
    if (n && !data)
        return gs_fail(e, "gnuplot: no data to write");
    return write_all(g, data, n, e);
}

/* A write buffer with "$name << EOD" in it, or NULL with e set (the
 * process broken, no memory). */
static wbuf *datablock_open(gp_proc *g, const char *name, gs_err *e)
{
    if (g->broken) {
        gs_fail(e, "%s", g->why);
        return NULL;
    }
    wbuf *w = malloc(sizeof *w);
    if (!w) {
        gs_fail(e, "gnuplot: out of memory");
        return NULL;
    }
    w->g = g;
    w->e = e;
    w->rc = GS_OK;
    w->len = 0;
    char head[96];
    int k = snprintf(head, sizeof head, "$%s << EOD\n", name);
    wb_put(w, head, (size_t)k);
    return w;
}

int gp_datablock(gp_proc *g, const char *name, const double *data, size_t rows, size_t cols,
                 size_t block_rows, gs_err *e)
{
    if (!valid_name(name))
        return gs_fail(e, "gnuplot: '%s' is not a datablock name (a letter or '_', then "
                       "letters, digits or '_')", name ? name : "");
    if (rows && (!data || cols == 0))
        return gs_fail(e, "gnuplot: datablock $%s has no columns", name);
    wbuf *w = datablock_open(g, name, e);
    if (!w)
        return GS_ERR;
    for (size_t r = 0; r < rows && w->rc == GS_OK; r++) {
        for (size_t c = 0; c < cols; c++)
            wb_num(w, data[r * cols + c], c + 1 < cols ? ' ' : '\n');
        if (block_rows && (r + 1) % block_rows == 0 && r + 1 < rows)
            wb_put(w, "\n", 1);
    }
    wb_put(w, "EOD\n", 4);
    wb_flush(w);
    int rc = w->rc;
    free(w);
    return rc;
}

int gp_datablock_matrix(gp_proc *g, const char *name, const double *x, size_t nx,
                        const double *y, size_t ny, const double *z, gs_err *e)
{
    if (!valid_name(name))
        return gs_fail(e, "gnuplot: '%s' is not a datablock name (a letter or '_', then "
                       "letters, digits or '_')", name ? name : "");
    if (nx == 0 || ny == 0 || !x || !y || !z)
        return gs_fail(e, "gnuplot: matrix $%s is empty", name);
    wbuf *w = datablock_open(g, name, e);
    if (!w)
        return GS_ERR;
    wb_num(w, (double)nx, ' ');
    for (size_t i = 0; i < nx; i++)
        wb_num(w, x[i], i + 1 < nx ? ' ' : '\n');
    for (size_t j = 0; j < ny && w->rc == GS_OK; j++) {
        wb_num(w, y[j], ' ');
        for (size_t i = 0; i < nx; i++)
            wb_num(w, z[j * nx + i], i + 1 < nx ? ' ' : '\n');
    }
    wb_put(w, "EOD\n", 4);
    wb_flush(w);
    int rc = w->rc;
    free(w);
    return rc;
}

int gp_sync(gp_proc *g, gs_err *e)
{
    if (g->broken)
        return gs_fail(e, "%s", g->why);
    unsigned long serial = ++g->serial;
    if (gp_cmd(g, e, "unset output\nset print\nprint \"GS_SYNC_%lu\"", serial) != GS_OK)
        return GS_ERR;
    double deadline = now_s() + g->timeout;
    size_t scanned = 0;        /* text before this offset holds no marker */
    unsigned long cuts = g->cuts;
    for (;;) {
        if (cuts != g->cuts) { /* the text moved */
            cuts = g->cuts;
            scanned = 0;
        }
        /* look for our marker among the complete lines */
        size_t start = scanned;
        while (g->text && start < g->tlen) {
            char *nl = memchr(g->text + start, '\n', g->tlen - start);
            if (!nl)
                break;
            size_t end = (size_t)(nl - g->text);
            size_t len = end - start;
            if (len && g->text[end - 1] == '\r')
                len--;
            unsigned long got;
            if (is_marker(g->text + start, len, &got) && got == serial) {
                char said[SAID_MAX];
                summarize(g->text, start, g->dropped, said, sizeof said);
                size_t rest = g->tlen - (end + 1);
                memmove(g->text, g->text + end + 1, rest);
                g->tlen = rest;
                g->text[rest] = '\0';
                g->dropped = 0;
                if (said[0])
                    return gs_fail(e, "gnuplot said: %s", said);
                return GS_OK;
            }
            start = end + 1;
            scanned = start;
        }
        if (g->err_eof)
            return died(g, e);
        int left = ms_left(deadline);
        if (left == 0) {
            char said[SAID_MAX];
            summarize(g->text ? g->text : "", g->tlen, g->dropped, said, sizeof said);
            clear_text(g);
            if (said[0])
                return broken(g, e, "gnuplot did not answer within %g s; it said: %s",
                              g->timeout, said);
            return broken(g, e, "gnuplot did not answer within %g s", g->timeout);
        }
        struct pollfd pf = {g->err_fd, POLLIN, 0};
        int r = poll(&pf, 1, left);
        if (r < 0 && errno != EINTR)
            return broken(g, e, "gnuplot: poll failed (%s)", strerror(errno));
        if (r > 0)
            read_err(g);
    }
}

pid_t gp_pid(const gp_proc *g)
{
    return g && !g->reaped ? g->pid : -1;
}

void gp_close(gp_proc *g)
{
    if (!g)
        return;
    if (g->in_fd >= 0) {
        if (!g->broken && !g->reaped) {
            sigset_t pipeset, old, pending;
            sigemptyset(&pipeset);
            sigaddset(&pipeset, SIGPIPE);
            sigprocmask(SIG_BLOCK, &pipeset, &old);
            sigpending(&pending);
            int was_pending = sigismember(&pending, SIGPIPE);
            ssize_t w = write(g->in_fd, "quit\n", 5);
            if (w < 0 && errno == EPIPE && !was_pending) {
                struct timespec zero = {0, 0};
                while (sigtimedwait(&pipeset, NULL, &zero) < 0 && errno == EINTR) {
                }
            }
            sigprocmask(SIG_SETMASK, &old, NULL);
        }
        close(g->in_fd);
        g->in_fd = -1;
    }
    if (!g->reaped) {
        /* a healthy gnuplot quits in milliseconds; a broken one gets less */
        double deadline = now_s() + (g->broken ? 0.1 : 1.0);
        while (!g->reaped) {
            if (reap(g, 0))
                break;
            int left = ms_left(deadline);
            if (left == 0)
                break;
            if (!g->err_eof) {
                struct pollfd pf = {g->err_fd, POLLIN, 0};
                if (poll(&pf, 1, left < 20 ? left : 20) > 0) {
                    read_err(g);
                    clear_text(g);
                }
            } else {
                nap_ms(2);
            }
        }
        if (!g->reaped) {
            kill(-g->pid, SIGKILL);   /* its process group: gnuplot and any helper */
            kill(g->pid, SIGKILL);
            int st;
            while (waitpid(g->pid, &st, 0) < 0 && errno == EINTR) {
            }
            g->reaped = 1;
        }
    }
    if (g->err_fd >= 0)
        close(g->err_fd);
    free(g->text);
    free(g);
}

/* ---- quoting ------------------------------------------------------ */

static int check_controls(const char *s, const char *what, gs_err *e)
{
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p < 0x20 || *p == 0x7f)
            return gs_fail(e, "%s may not contain control characters (byte 0x%02x at offset %zu)",
                           what, *p, (size_t)(p - (const unsigned char *)s));
    return GS_OK;
}

/* Append to buf; 0 when it does not fit. */
static int put(char *buf, size_t n, size_t *o, const char *s, size_t k)
{
    if (*o + k + 1 > n)
        return 0;
    memcpy(buf + *o, s, k);
    *o += k;
    buf[*o] = '\0';
    return 1;
}

static int quote(char *buf, size_t n, const char *s, const char *what, gs_err *e)
{
    if (!s)
        s = "";
    if (check_controls(s, what, e) != GS_OK)
        return GS_ERR;
    if (!buf || n == 0)
        return gs_fail(e, "%s is too long to quote", what);
    /* can every quote be doubled?  not first, no neighbour quote */
    int simple = 1;
    for (size_t i = 0; s[i]; i++)
        if (s[i] == '\'' && (i == 0 || s[i - 1] == '\'' || s[i + 1] == '\''))
            simple = 0;
    size_t o = 0;
    int ok = 1;
    buf[0] = '\0';
    if (simple) {
        ok = put(buf, n, &o, "'", 1);
        for (size_t i = 0; s[i] && ok; i++)
            ok = s[i] == '\'' ? put(buf, n, &o, "''", 2) : put(buf, n, &o, s + i, 1);
        ok = ok && put(buf, n, &o, "'", 1);
    } else {
        /* ('a'."\047\047".'b'): runs of quotes as octal escapes in double
         * quotes (no raw ' there, which would confuse the @macro scan) */
        ok = put(buf, n, &o, "(", 1);
        int first = 1;
        for (size_t i = 0; s[i] && ok;) {
            size_t j = i;
            if (!first)
                ok = put(buf, n, &o, ".", 1);
            first = 0;
            if (s[i] == '\'') {
                ok = ok && put(buf, n, &o, "\"", 1);
                while (ok && s[j] == '\'') {
                    ok = put(buf, n, &o, "\\047", 4);
                    j++;
                }
                ok = ok && put(buf, n, &o, "\"", 1);
            } else {
                while (s[j] && s[j] != '\'')
                    j++;
                ok = ok && put(buf, n, &o, "'", 1) && put(buf, n, &o, s + i, j - i) &&
                     put(buf, n, &o, "'", 1);
            }
            i = j;
        }
        ok = ok && put(buf, n, &o, ")", 1);
    }
    if (!ok) {
        buf[0] = '\0';
        return gs_fail(e, "%s is too long to quote (%zu bytes)", what, strlen(s));
    }
    return GS_OK;
}

int gp_quote(char *buf, size_t n, const char *s, gs_err *e)
{
    return quote(buf, n, s, "a gnuplot string", e);
}

int gp_quote_path(char *buf, size_t n, const char *path, gs_err *e)
{
    if (!path || !path[0])
        return gs_fail(e, "a file name for gnuplot may not be empty");
    if (path[0] == '|' || path[0] == '<' || path[0] == '~') {
        size_t k = strlen(path);
        char *p = malloc(k + 3);
        if (!p)
            return gs_fail(e, "gnuplot: out of memory");
        memcpy(p, "./", 2);
        memcpy(p + 2, path, k + 1);
        int rc = quote(buf, n, p, "a file name for gnuplot", e);
        free(p);
        return rc;
    }
    return quote(buf, n, path, "a file name for gnuplot", e);
}

int gp_enhanced_escape(char *buf, size_t n, const char *s, gs_err *e)
{
    static const char specials[] = "^_@&~{}";
    if (!s)
        s = "";
    int any = strpbrk(s, specials) != NULL;
    size_t o = 0;
    if (n)
        buf[0] = '\0';
    for (size_t i = 0; s[i]; i++) {
        int esc = any && (strchr(specials, s[i]) || s[i] == '\\');
        if ((esc && !put(buf, n, &o, "\\", 1)) || !put(buf, n, &o, s + i, 1)) {
            if (n)
                buf[0] = '\0';
            return gs_fail(e, "text is too long to escape for gnuplot (%zu bytes)", strlen(s));
        }
    }
    return GS_OK;
}
