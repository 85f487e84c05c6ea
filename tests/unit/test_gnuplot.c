/* test_gnuplot.c - the gnuplot driver against the real gnuplot (PNG files,
 * gnuplot's own errors, the quoting rules of gnuplot 5.4) and against
 * substitutes: a missing program, one that never answers (cat), one that
 * never reads (sleep), one killed mid-session.  Needs gnuplot (tools/deps.sh
 * installs gnuplot-nox) and python3 for tests/pngcheck.py; run from the
 * repository root, as tests/run.sh does. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "gnuplot.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static char tmp[256];

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void path_in(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", tmp, name);
}

static int exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

/* The PNG signature and IHDR's size: 1 when both read. */
static int png_size(const char *path, long *w, long *h)
{
    unsigned char b[24];
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    size_t got = fread(b, 1, sizeof b, f);
    fclose(f);
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (got != sizeof b || memcmp(b, sig, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0)
        return 0;
    *w = ((long)b[16] << 24) | ((long)b[17] << 16) | ((long)b[18] << 8) | b[19];
    *h = ((long)b[20] << 24) | ((long)b[21] << 16) | ((long)b[22] << 8) | b[23];
    return 1;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *s = malloc(cap);
    size_t r;
    while (s && (r = fread(s + n, 1, cap - n - 1, f)) > 0) {
        n += r;
        if (n + 1 == cap) {
            char *t = realloc(s, cap *= 2);
            if (!t) {
                free(s);
                s = NULL;
            }
            s = t;
        }
    }
    fclose(f);
    if (s)
        s[n] = '\0';
    if (len)
        *len = n;
    return s;
}

/* tests/pngcheck.py FILE [W H], started (two run at once: python's start-up
 * is most of their time), then waited for: its exit status and its line. */
typedef struct pngcheck_run {
    pid_t pid;
    int fd;
} pngcheck_run;

static pngcheck_run pngcheck_start(const char *path, int w, int h)
{
    pngcheck_run r = {-1, -1};
    int p[2];
    if (pipe(p) < 0)
        return r;
    r.pid = fork();
    if (r.pid == 0) {
        dup2(p[1], 1);
        close(p[0]);
        close(p[1]);
        char ws[16], hs[16];
        snprintf(ws, sizeof ws, "%d", w);
        snprintf(hs, sizeof hs, "%d", h);
        if (w > 0)
            execlp("python3", "python3", "tests/pngcheck.py", path, ws, hs, (char *)NULL);
        else
            execlp("python3", "python3", "tests/pngcheck.py", path, (char *)NULL);
        _exit(127);
    }
    close(p[1]);
    r.fd = p[0];
    return r;
}

static int pngcheck_wait(pngcheck_run r, char *line, size_t n)
{
    line[0] = '\0';
    if (r.pid < 0)
        return -1;
    size_t o = 0;
    ssize_t k;
    while (o + 1 < n && (k = read(r.fd, line + o, n - 1 - o)) > 0)
        o += (size_t)k;
    line[o] = '\0';
    if (o && line[o - 1] == '\n')
        line[o - 1] = '\0';
    close(r.fd);
    int st;
    waitpid(r.pid, &st, 0);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int starts(const char *s, const char *prefix)
{
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

static void check_msg(const char *msg, const char *part, const char *what)
{
    CHECK_REPORT(strstr(msg, part) != NULL && !strchr(msg, '\n'),
                 "%s: message '%s' contains '%s', on one line", what, msg, part);
}

/* No child of this process is left (running or zombie). */
static void check_no_children(const char *what)
{
    errno = 0;
    pid_t r = waitpid(-1, NULL, WNOHANG);
    CHECK_REPORT(r == -1 && errno == ECHILD, "%s: no child process left (waitpid: %ld, %s)",
                 what, (long)r, strerror(errno));
}

static void check_gone(pid_t pid, const char *what)
{
    errno = 0;
    int k = kill(pid, 0);
    int ke = errno;
    errno = 0;
    pid_t r = waitpid(pid, NULL, WNOHANG);
    CHECK_REPORT(pid > 0 && k == -1 && ke == ESRCH && r == -1 && errno == ECHILD,
                 "%s: pid %ld is gone and reaped (kill: %s)", what, (long)pid, strerror(ke));
}

static void check_sigpipe_untouched(const char *what)
{
    struct sigaction sa;
    sigset_t mask, pending;
    sigaction(SIGPIPE, NULL, &sa);
    sigprocmask(SIG_BLOCK, NULL, &mask);
    sigpending(&pending);
    CHECK_REPORT(sa.sa_handler == SIG_DFL && !sigismember(&mask, SIGPIPE) &&
                 !sigismember(&pending, SIGPIPE),
                 "%s: SIGPIPE still at its default, not blocked, not pending", what);
}

static void sine(double *d, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        d[2 * i] = i * 0.05;
        d[2 * i + 1] = sin(i * 0.05);
    }
}

/* set output to `file` (in tmp), plot the sine datablock, sync */
static int plot_sine(gp_proc *g, const char *file, int w, int h, gs_err *e)
{
    char path[512], q[1100];
    path_in(path, sizeof path, file);
    if (gp_quote_path(q, sizeof q, path, e) != GS_OK ||
        gp_cmd(g, e, "set terminal pngcairo size %d,%d", w, h) != GS_OK ||
        gp_cmd(g, e, "set output %s", q) != GS_OK ||
        gp_cmd(g, e, "plot $sine using 1:2 with lines title 'sine'") != GS_OK)
        return GS_ERR;
    return gp_sync(g, e);
}

/* 1, 2: a plot, a blank image, gnuplot's errors, the same gp_proc after */
static void test_render(void)
{
    gp_proc *g;
    gs_err e = {""};
    if (gp_open(&g, NULL, 0, &e) != GS_OK) {
        check_str(e.msg, "(gnuplot starts)", "gnuplot starts");
        return;
    }
    double d[400];
    sine(d, 200);
    check_int(gp_datablock(g, "sine", d, 200, 2, 0, &e), GS_OK, "a datablock of a sine is sent");
    int rc = plot_sine(g, "sine.png", 640, 480, &e);
    check_int(rc, GS_OK, "the sine plot syncs");
    if (rc != GS_OK)
        check_str(e.msg, "", "sine plot error");
    char path[512], line[256];
    path_in(path, sizeof path, "sine.png");
    long w = 0, h = 0;
    check_true(png_size(path, &w, &h), "sine.png exists when gp_sync returns, with the PNG "
               "signature and an IHDR");
    check_int(w, 640, "sine.png: IHDR width");
    check_int(h, 480, "sine.png: IHDR height");
    pngcheck_run sine_run = pngcheck_start(path, 640, 480);

    /* a blank image: nothing drawn */
    path_in(path, sizeof path, "blank.png");
    char q[1100];
    gp_quote_path(q, sizeof q, path, &e);
    gp_cmd(g, &e, "set terminal pngcairo size 200,100\nset output %s\nunset border\n"
           "unset tics\nunset key\nset xrange [0:1]\nset yrange [0:1]\nplot 2", q);
    check_int(gp_sync(g, &e), GS_OK, "a blank plot syncs");
    pngcheck_run blank_run = pngcheck_start(path, 200, 100);
    check_int(pngcheck_wait(sine_run, line, sizeof line), 0, "pngcheck.py accepts sine.png");
    CHECK_REPORT(starts(line, "png 640x480 colours ") && atoi(line + 20) >= 4,
                 "pngcheck.py says '%s'", line);
    check_int(pngcheck_wait(blank_run, line, sizeof line), 1, "pngcheck.py refuses a blank PNG");
    check_msg(line, "blank image (1 colour)", "pngcheck.py's blank message");
    gp_cmd(g, &e, "reset");

    /* gnuplot's own errors, then the same process again */
    path_in(path, sizeof path, "err.png");
    gp_quote_path(q, sizeof q, path, &e);
    gp_cmd(g, &e, "set terminal pngcairo size 320,240\nset output %s\nplot $nosuch", q);
    check_int(gp_sync(g, &e), GS_ERR, "plot $nosuch fails at the sync");
    CHECK_REPORT(starts(e.msg, "gnuplot said: ") && strstr(e.msg, "no datablock named $nosuch"),
                 "plot $nosuch: '%s' quotes gnuplot", e.msg);
    check_msg(e.msg, "gnuplot said: ", "plot $nosuch");
    gp_cmd(g, &e, "set terminal nosuchterm");
    check_int(gp_sync(g, &e), GS_ERR, "set terminal nosuchterm fails at the sync");
    check_str(e.msg, "gnuplot said: unknown or ambiguous terminal type; type just 'set "
              "terminal' for a list", "set terminal nosuchterm: the message");
    gp_cmd(g, &e, "set xrange [1:0:2]\nset nosuchoption");
    check_int(gp_sync(g, &e), GS_ERR, "two bad commands fail at the sync");
    CHECK_REPORT(starts(e.msg, "gnuplot said: ") && strstr(e.msg, "; "),
                 "two errors joined on one line: '%s'", e.msg);
    /* more text than the driver keeps (64 KiB): its start, and the marker */
    gp_cmd(g, &e, "do for [i=1:8000] { print sprintf('noise line %%d', i) }");
    double t0 = now_s();
    check_int(gp_sync(g, &e), GS_ERR, "130 kB of gnuplot's text fail the sync");
    double dt = now_s() - t0;
    check_str(e.msg, "gnuplot said: noise line 1; noise line 2; noise line 3 ...",
              "130 kB of text: its first lines quoted");
    CHECK_REPORT(dt < 2.0, "130 kB of text: the marker found after it, in %.3f s", dt);
    rc = plot_sine(g, "after.png", 640, 480, &e);
    check_int(rc, GS_OK, "after gnuplot's errors the same gp_proc plots again");
    path_in(path, sizeof path, "after.png");
    CHECK_REPORT(png_size(path, &w, &h) && w == 640 && h == 480, "after.png is a 640 x 480 PNG");

    /* data: NaN and inf go as NaN (missing), blank lines between blocks */
    double v[] = {1, 2, 2, NAN, 3, INFINITY, 4, -INFINITY, 5, 6, 6, 7};
    gp_datablock(g, "v", v, 6, 2, 2, &e);
    char stats[512], sq[1100];
    path_in(stats, sizeof stats, "stats.txt");
    gp_quote_path(sq, sizeof sq, stats, &e);
    gp_cmd(g, &e, "stats $v using 2 nooutput\nset print %s\n"
           "print STATS_records, STATS_invalid, STATS_blank, STATS_max\nunset print", sq);
    check_int(gp_sync(g, &e), GS_OK, "stats of a datablock with NaN and inf sync");
    char *s = slurp(stats, NULL);
    if (s && strchr(s, '\n'))
        *strchr(s, '\n') = '\0';
    check_str(s, "3 3 2 7.0", "stats: 3 valid rows, NaN, inf, -inf invalid, 2 blank lines");
    free(s);
    gp_close(g);
}

/* the matrix layout, and the time of a 800 x 513 matrix */
static void test_matrix(void)
{
    gp_proc *g;
    gs_err e = {""};
    if (gp_open(&g, NULL, 0, &e) != GS_OK) {
        check_str(e.msg, "(gnuplot starts)", "gnuplot starts");
        return;
    }
    double x[3] = {1, 2, 3}, y[2] = {10, 20}, z[6] = {0, 1, 2, 100, 101, 102};
    check_int(gp_datablock_matrix(g, "m", x, 3, y, 2, z, &e), GS_OK, "a small matrix is sent");
    char tab[512], q[1100];
    path_in(tab, sizeof tab, "table.txt");
    gp_quote_path(q, sizeof q, tab, &e);
    gp_cmd(g, &e, "set table %s\nsplot $m nonuniform matrix using 1:2:3 with points\n"
           "unset table", q);
    check_int(gp_sync(g, &e), GS_OK, "the matrix is tabulated");
    char *s = slurp(tab, NULL);
    int found = 0;
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 3; i++) {
            char want[64];
            snprintf(want, sizeof want, " %g  %g  %g i", x[i], y[j], z[j * 3 + i]);
            found += s && strstr(s, want) != NULL;
        }
    check_int(found, 6, "gnuplot reads z[iy*nx+ix] at (x[ix], y[iy]) from the matrix");
    free(s);

    /* text datablocks cost gnuplot about 1.3 us a byte: it reads its
     * stdin one byte per read(2); a 60 x 60 matrix (~45 kB) */
    size_t nx = 60, ny = 60;
    double *bx = malloc(800 * sizeof *bx), *by = malloc(513 * sizeof *by);
    double *bz = malloc(800 * 513 * sizeof *bz);
    for (size_t i = 0; i < 800; i++)
        bx[i] = 0.0125 * i;
    for (size_t j = 0; j < 513; j++)
        by[j] = 19.5 * j;
    for (size_t j = 0; j < 513; j++)
        for (size_t i = 0; i < 800; i++)
            bz[j * 800 + i] = -60 + 40 * sin(0.01 * i) * cos(0.02 * j) + 1e-3 * (double)i;
    double t0 = now_s();
    int rc = gp_datablock_matrix(g, "small", bx, nx, by, ny, bz, &e);
    rc = rc == GS_OK ? gp_sync(g, &e) : rc;
    double t1 = now_s();
    CHECK_REPORT(rc == GS_OK && t1 - t0 < 1.0,
                 "a 60 x 60 matrix datablock (text) read by gnuplot in %.3f s (limit 1 s)%s%s",
                 t1 - t0, rc ? ": " : "", rc ? e.msg : "");

    /* binary inline data: the layout */
    double rec[6] = {1, 10, 2, 20.5, 3, -7};
    path_in(tab, sizeof tab, "binary.txt");
    gp_quote_path(q, sizeof q, tab, &e);
    gp_cmd(g, &e, "set table %s", q);
    gp_cmd(g, &e, "plot '-' binary record=(3) format='%%float64%%float64' using 1:2 with points");
    check_int(gp_write(g, rec, sizeof rec, &e), GS_OK, "binary data is written");
    gp_cmd(g, &e, "unset table");
    check_int(gp_sync(g, &e), GS_OK, "the binary records are tabulated");
    s = slurp(tab, NULL);
    CHECK_REPORT(s && strstr(s, " 1  10  i\n 2  20.5  i\n 3 -7  i\n"),
                 "gnuplot reads the binary records as written");
    free(s);

    /* 800 x 513 binary, plotted with image at 1200 x 800 */
    nx = 800;
    ny = 513;
    char png[512];
    path_in(png, sizeof png, "map.png");
    gp_quote_path(q, sizeof q, png, &e);
    t0 = now_s();
    gp_cmd(g, &e, "set terminal pngcairo size 1200,800\nset output %s\nplot '-' binary "
           "array=(%zu,%zu) format='%%float64' origin=(0,0) dx=0.0125 dy=19.5 with image", q, nx, ny);
    rc = gp_write(g, bz, nx * ny * sizeof *bz, &e);
    t1 = now_s();
    rc = rc == GS_OK ? gp_sync(g, &e) : rc;
    double t2 = now_s();
    long w = 0, h = 0;
    CHECK_REPORT(rc == GS_OK && png_size(png, &w, &h) && w == 1200 && h == 800 && t2 - t0 < 1.0,
                 "a 800 x 513 matrix sent binary (%.3f s) and plotted with image at 1200 x 800: "
                 "%.3f s in all (limit 1 s)%s%s", t1 - t0, t2 - t0, rc ? ": " : "", rc ? e.msg : "");
    struct stat st;
    CHECK_REPORT(stat(png, &st) == 0 && st.st_size > 50000, "the map is a picture: %ld bytes "
                 "(a blank 1200 x 800 PNG has about 5000)", (long)st.st_size);
    free(bx);
    free(by);
    free(bz);
    gp_close(g);
}

/* 3, 4, 5: missing, hanging, not reading, dying */
static void test_failures(void)
{
    gp_proc *g = (gp_proc *)&g;
    gs_err e = {""};
    check_int(gp_open(&g, "gearscope-no-such-gnuplot", 0, &e), GS_ERR, "a missing program fails");
    check_true(g == NULL, "a missing program gives no gp_proc");
    check_str(e.msg, "could not start gnuplot (program 'gearscope-no-such-gnuplot': No such "
              "file or directory)", "a missing program: the message");
    check_no_children("after a missing program");

    /* a program that is not gnuplot and exits at once, saying why */
    check_int(gp_open(&g, "cat", 0, &e), GS_OK, "cat starts (as a fake gnuplot)");
    check_int(gp_sync(g, &e), GS_ERR, "cat --default-settings dies before the sync");
    CHECK_REPORT(starts(e.msg, "gnuplot died (exit status 1); it said: cat: ") &&
                 strstr(e.msg, "--default-settings"), "a dead fake: the message '%s' has its "
                 "status and its words", e.msg);
    gp_close(g);
    check_no_children("after cat died");

    /* a child that reads everything and never answers */
    char *cat[] = {"cat", NULL};
    check_int(gp_open_argv(&g, cat, 0.5, &e), GS_OK, "cat starts");
    pid_t pid = gp_pid(g);
    check_int(gp_cmd(g, &e, "set terminal pngcairo"), GS_OK, "cat takes a command");
    double t0 = now_s();
    check_int(gp_sync(g, &e), GS_ERR, "cat never answers the sync");
    double dt = now_s() - t0;
    check_str(e.msg, "gnuplot did not answer within 0.5 s", "a hang: the message");
    CHECK_REPORT(dt >= 0.45 && dt < 1.5, "the time-out took %.3f s (0.5 s asked)", dt);
    check_int(gp_cmd(g, &e, "plot x"), GS_ERR, "after a time-out the gp_proc is broken");
    check_str(e.msg, "gnuplot did not answer within 0.5 s", "the broken gp_proc says why");
    t0 = now_s();
    gp_close(g);
    dt = now_s() - t0;
    check_gone(pid, "gp_close after a hang");
    CHECK_REPORT(dt < 0.5, "gp_close of a hung child took %.3f s", dt);

    /* a child that never reads: the write stalls */
    char *slp[] = {"sleep", "30", NULL};
    check_int(gp_open_argv(&g, slp, 0.3, &e), GS_OK, "sleep starts");
    pid = gp_pid(g);
    size_t rows = 100000;
    double *d = calloc(rows * 2, sizeof *d);
    t0 = now_s();
    check_int(gp_datablock(g, "big", d, rows, 2, 0, &e), GS_ERR, "a child that never reads: "
              "the datablock fails");
    dt = now_s() - t0;
    free(d);
    check_str(e.msg, "gnuplot did not read its input within 0.3 s", "a stalled write: the message");
    CHECK_REPORT(dt >= 0.28 && dt < 1.3, "the stalled write gave up after %.3f s (0.3 s asked)", dt);
    gp_close(g);
    check_gone(pid, "gp_close of a child that never read (killed)");

    /* the real gnuplot killed mid-session */
    check_int(gp_open(&g, NULL, 2, &e), GS_OK, "gnuplot starts");
    pid = gp_pid(g);
    check_int(gp_sync(g, &e), GS_OK, "gnuplot answers");
    kill(pid, SIGKILL);
    double buf[2000];
    sine(buf, 1000);
    int rc = GS_OK;
    for (int i = 0; i < 50 && rc == GS_OK; i++)
        rc = gp_datablock(g, "sine", buf, 1000, 2, 0, &e);
    check_int(rc, GS_ERR, "writing to a killed gnuplot fails (EPIPE), the test lives on");
    check_str(e.msg, "gnuplot died (killed by signal 9)", "a killed gnuplot: the message");
    check_int(gp_sync(g, &e), GS_ERR, "a sync after the death fails");
    check_str(e.msg, "gnuplot died (killed by signal 9)", "the sync says the same");
    check_sigpipe_untouched("after EPIPE");
    gp_close(g);
    check_gone(pid, "gp_close after a kill");

    /* killed while we wait for the marker */
    check_int(gp_open(&g, NULL, 2, &e), GS_OK, "gnuplot starts again");
    pid = gp_pid(g);
    gp_cmd(g, &e, "pause 5");
    pid_t killer = fork();
    if (killer == 0) {
        struct timespec t = {0, 100000000L};
        nanosleep(&t, NULL);
        kill(pid, SIGKILL);
        _exit(0);
    }
    t0 = now_s();
    check_int(gp_sync(g, &e), GS_ERR, "gnuplot killed during the sync: the sync fails");
    dt = now_s() - t0;
    check_str(e.msg, "gnuplot died (killed by signal 9)", "killed during the sync: the message");
    CHECK_REPORT(dt < 1.0, "the death was seen after %.3f s, not at the time-out", dt);
    waitpid(killer, NULL, 0);
    gp_close(g);
    check_gone(pid, "gp_close after a kill during the sync");
    check_sigpipe_untouched("after the deaths");

    /* the session survives: a new gnuplot plots */
    check_int(gp_open(&g, NULL, 0, &e), GS_OK, "a new gnuplot opens after the failures");
    double s[400];
    sine(s, 200);
    gp_datablock(g, "sine", s, 200, 2, 0, &e);
    check_int(plot_sine(g, "again.png", 320, 240, &e), GS_OK, "the new gnuplot plots");
    pid = gp_pid(g);
    gp_close(g);
    check_gone(pid, "gp_close of a healthy gnuplot");
    check_no_children("at the end of the failure tests");
}

static void expect_quote(const char *s, const char *want, const char *what)
{
    char buf[256];
    gs_err e = {""};
    int rc = gp_quote(buf, sizeof buf, s, &e);
    check_str(rc == GS_OK ? buf : e.msg, want, what);
}

static void expect_refused(const char *s, const char *part, const char *what)
{
    char buf[256];
    gs_err e = {""};
    int rc = gp_quote_path(buf, sizeof buf, s, &e);
    CHECK_REPORT(rc == GS_ERR && strstr(e.msg, part), "%s: refused with '%s'", what, e.msg);
}

/* 6: quoting, unit level, then through the real gnuplot */
static void test_quoting(void)
{
    expect_quote("abc", "'abc'", "quote: plain");
    expect_quote("", "''", "quote: empty");
    expect_quote("it's", "'it''s'", "quote: one quote doubled");
    expect_quote("a'", "'a'''", "quote: a last quote doubled");
    expect_quote("'a", "(\"\\047\".'a')", "quote: a first quote as \\047");
    expect_quote("a''b", "('a'.\"\\047\\047\".'b')", "quote: two quotes in a row");
    expect_quote("'", "(\"\\047\")", "quote: only a quote");
    expect_quote("`x` \"y\" $z @m \\n", "'`x` \"y\" $z @m \\n'", "quote: specials kept as is");
    expect_refused("x\nsystem(\"id\")", "may not contain control characters (byte 0x0a at "
                   "offset 1)", "newline");
    expect_refused("a\rb", "byte 0x0d", "carriage return");
    expect_refused("a\tb", "byte 0x09", "tab");
    expect_refused("a\x7f", "byte 0x7f", "DEL");
    expect_refused("\x1b[31m", "byte 0x1b", "escape");
    expect_refused("", "may not be empty", "empty file name");
    char small[8];
    gs_err e = {""};
    check_int(gp_quote(small, sizeof small, "abcdefgh", &e), GS_ERR, "quote: too small a buffer");
    char buf[256];
    gp_quote_path(buf, sizeof buf, "|touch X", &e);
    check_str(buf, "'./|touch X'", "quote path: a leading | becomes ./|");
    gp_quote_path(buf, sizeof buf, "~/x.png", &e);
    check_str(buf, "'./~/x.png'", "quote path: a leading ~ becomes ./~");
    gp_quote_path(buf, sizeof buf, "<x", &e);
    check_str(buf, "'./<x'", "quote path: a leading < becomes ./<");
    gp_quote_path(buf, sizeof buf, "/a/|b", &e);
    check_str(buf, "'/a/|b'", "quote path: an absolute path as is");
    gp_enhanced_escape(buf, sizeof buf, "a_b^c@d&e~f{g}h\\", &e);
    check_str(buf, "a\\_b\\^c\\@d\\&e\\~f\\{g\\}h\\\\", "enhanced escape: specials and \\");
    gp_enhanced_escape(buf, sizeof buf, "C:\\x\\101", &e);
    check_str(buf, "C:\\x\\101", "enhanced escape: no specials, copied as is");

    gp_proc *g;
    if (gp_open(&g, NULL, 0, &e) != GS_OK) {
        check_str(e.msg, "(gnuplot starts)", "gnuplot starts");
        return;
    }
    char dir[512], q[2048];
    path_in(dir, sizeof dir, "inj");
    mkdir(dir, 0700);
    gp_quote_path(q, sizeof q, dir, &e);
    gp_cmd(g, &e, "cd %s\nm = \"PWNED_m\"\nset terminal pngcairo size 320,240", q);
    check_int(gp_sync(g, &e), GS_OK, "gnuplot works in the injection directory");
    double s[400];
    sine(s, 200);
    gp_datablock(g, "sine", s, 200, 2, 0, &e);

    /* strings that come back as written: print them to a file */
    static const char *const texts[] = {
        "a'; system(\"touch PWNED_1\"); print '", "b\"; system(\"touch PWNED_2\"); print \"",
        "c`touch PWNED_3`", "'@m'", "''@m'''", "x'@m", "@m \"@m\" '@m' \\047",
        "`touch PWNED_4`'", "# ; , $1 $m %s \\", "caf\xc3\xa9 ''' z",
    };
    size_t ntexts = sizeof texts / sizeof texts[0];
    gp_cmd(g, &e, "set print 'texts.txt'");
    for (size_t i = 0; i < ntexts; i++) {
        gp_quote(q, sizeof q, texts[i], &e);
        gp_cmd(g, &e, "print %s", q);
    }
    gp_cmd(g, &e, "unset print");
    check_int(gp_sync(g, &e), GS_OK, "the tricky strings print");
    char tpath[600];
    snprintf(tpath, sizeof tpath, "%s/texts.txt", dir);
    char *got = slurp(tpath, NULL);
    char *line = got;
    size_t same = 0;
    for (size_t i = 0; i < ntexts && line; i++) {
        char *nl = strchr(line, '\n');
        if (!nl)
            break;
        *nl = '\0';
        if (strcmp(line, texts[i]) == 0)
            same++;
        else
            check_str(line, texts[i], "printed back");
        line = nl + 1;
    }
    CHECK_REPORT(same == ntexts, "gnuplot prints %zu of the %zu quoted strings back exactly", same,
                 ntexts);
    free(got);
    unlink(tpath);

    /* file names: each gives exactly its file (titles set to the same text) */
    static const char *const names[] = {
        "a'; system(\"touch /tmp/PWNED\"); print '",
        "b'; system(\"touch PWNED_b\"); print '",
        "c\"; system(\"touch PWNED_c\"); print \"",
        "d`touch PWNED_d`.png",
        "e$(touch PWNED_e) $HOME.png",
        "f@m g.png",
        "'@m'.png",
        "''h'''.png",
        "|touch PWNED_i",
        "~/j.png",
        "<k.png",
        "l system(1) # ; m.png",
        "n\\o\\047\\\\.png",
        "\xc3\xbc p.png",
        "q\"@m\"'.png",
        "r'''s '@m.png",
    };
    size_t nnames = sizeof names / sizeof names[0];
    char sub[600];
    snprintf(sub, sizeof sub, "%s/a'; system(\"touch ", dir);
    mkdir(sub, 0700);
    snprintf(sub, sizeof sub, "%s/a'; system(\"touch /tmp", dir);
    mkdir(sub, 0700);
    snprintf(sub, sizeof sub, "%s/~", dir);
    mkdir(sub, 0700);
    int tmp_pwned_before = exists("/tmp/PWNED");
    size_t made = 0;
    for (size_t i = 0; i < nnames; i++) {
        char qt[1024];
        int rc = gp_quote_path(q, sizeof q, names[i], &e);
        rc = rc == GS_OK ? gp_quote(qt, sizeof qt, names[i], &e) : rc;
        rc = rc == GS_OK ? gp_cmd(g, &e, "set output %s\nset title %s noenhanced\n"
                                  "plot $sine using 1:2 with lines title %s noenhanced",
                                  q, qt, qt) : rc;
        rc = rc == GS_OK ? gp_sync(g, &e) : rc;
        char path[700];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        long w = 0, h = 0;
        if (rc == GS_OK && png_size(path, &w, &h) && w == 320 && h == 240)
            made++;
        else
            CHECK_REPORT(0, "tricky name '%s': %s", names[i], rc ? e.msg : "no such PNG");
    }
    CHECK_REPORT(made == nnames, "%zu of %zu tricky names give exactly their PNG file", made,
                 nnames);
    static const char *const refused[] = {
        "x\nsystem(\"touch PWNED_x\")", "y\rprint system(\"touch PWNED_y\")", "t\tu.png", "v\x7f",
    };
    size_t nref = 0;
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++)
        nref += gp_quote_path(q, sizeof q, refused[i], &e) == GS_ERR &&
                strstr(e.msg, "control characters");
    check_int((long)nref, 4, "names with control characters are refused");
    check_int(gp_sync(g, &e), GS_OK, "gnuplot is still fine");
    gp_close(g);

    /* the listing: the expected entries and nothing else, no PWNED anywhere */
    size_t entries = 0, expected = 0;
    DIR *dd = opendir(dir);
    struct dirent *de;
    while (dd && (de = readdir(dd))) {
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
            continue;
        entries++;
        for (size_t i = 0; i < nnames; i++)
            if (!strchr(names[i], '/') && !strcmp(de->d_name, names[i]))
                expected++;
    }
    if (dd)
        closedir(dd);
    /* the top level: every name without a '/', and the two directories */
    size_t top = 0;
    for (size_t i = 0; i < nnames; i++)
        top += !strchr(names[i], '/');
    CHECK_REPORT(expected == top && entries == top + 2,
                 "the directory holds exactly the %zu expected files and 2 directories "
                 "(%zu entries, %zu expected found)", top, entries, expected);
    char mark[700];
    int markers = 0;
    static const char *const marks[] = {"PWNED_1", "PWNED_2", "PWNED_3", "PWNED_4", "PWNED_b",
                                        "PWNED_c", "PWNED_d", "PWNED_e", "PWNED_i", "PWNED_m",
                                        "PWNED_x", "PWNED_y", "fPWNED_m g.png"};
    for (size_t i = 0; i < sizeof marks / sizeof marks[0]; i++) {
        snprintf(mark, sizeof mark, "%s/%s", dir, marks[i]);
        markers += exists(mark);
    }
    check_int(markers, 0, "no injected command ran, no macro was expanded (no marker file)");
    CHECK_REPORT(tmp_pwned_before || !exists("/tmp/PWNED"), "/tmp/PWNED was not created");
}

/* enhanced text: escaped text renders as the same text noenhanced */
static void test_enhanced(void)
{
    gp_proc *g;
    gs_err e = {""};
    if (gp_open(&g, NULL, 0, &e) != GS_OK) {
        check_str(e.msg, "(gnuplot starts)", "gnuplot starts");
        return;
    }
    static const char *const texts[] = {"a_b^c@d&e~f{g}h", "x\\_y\\ {z}", "C:\\x\\101 y",
                                        "m/s^2 {/Symbol w}"};
    int same = 0;
    size_t nt = sizeof texts / sizeof texts[0];
    for (size_t i = 0; i < nt; i++) {
        char esc[256], q1[600], q2[600], p1[512], p2[512], pq1[1100], pq2[1100];
        gp_enhanced_escape(esc, sizeof esc, texts[i], &e);
        gp_quote(q1, sizeof q1, esc, &e);
        gp_quote(q2, sizeof q2, texts[i], &e);
        path_in(p1, sizeof p1, "enh.png");
        path_in(p2, sizeof p2, "plain.png");
        gp_quote_path(pq1, sizeof pq1, p1, &e);
        gp_quote_path(pq2, sizeof pq2, p2, &e);
        gp_cmd(g, &e, "set terminal pngcairo size 300,80\nunset border\nunset tics\nunset key\n"
               "set xrange [0:1]\nset yrange [0:1]");
        gp_cmd(g, &e, "set output %s\nset label 1 %s at 0.05,0.5 enhanced\nplot 2", pq1, q1);
        gp_cmd(g, &e, "unset output\nset output %s\nset label 1 %s at 0.05,0.5 noenhanced\n"
               "plot 2", pq2, q2);
        int rc = gp_sync(g, &e);
        size_t n1 = 0, n2 = 0;
        char *a = slurp(p1, &n1), *b = slurp(p2, &n2);
        if (rc == GS_OK && a && b && n1 == n2 && n1 > 0 && memcmp(a, b, n1) == 0)
            same++;
        else
            CHECK_REPORT(0, "enhanced '%s' as '%s': %s", texts[i], esc,
                         rc ? e.msg : "the images differ");
        free(a);
        free(b);
    }
    CHECK_REPORT(same == (int)nt, "%d of %zu escaped texts render in enhanced mode exactly as "
                 "the text noenhanced", same, nt);
    gp_close(g);
}

static int open_fds(void)
{
    int n = 0;
    DIR *d = opendir("/proc/self/fd");
    struct dirent *de;
    while (d && (de = readdir(d)))
        n += de->d_name[0] != '.';
    if (d)
        closedir(d);
    return n;
}

static void rm_tree(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        struct dirent *de;
        while (d && (de = readdir(d))) {
            if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
                continue;
            char sub[1024];
            snprintf(sub, sizeof sub, "%s/%s", path, de->d_name);
            rm_tree(sub);
        }
        if (d)
            closedir(d);
        rmdir(path);
    } else {
        unlink(path);
    }
}

void test_gnuplot(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(tmp, sizeof tmp, "%s/gs-gnuplot-XXXXXX", base && *base ? base : "/tmp");
    if (!mkdtemp(tmp)) {
        check_true(0, "a temporary directory for the gnuplot tests");
        return;
    }
    double t0 = now_s();
    int fds = open_fds();
    static const struct {
        void (*fn)(void);
        const char *name;
    } parts[] = {{test_render, "render"}, {test_matrix, "matrix"}, {test_failures, "failures"},
                 {test_quoting, "quoting"}, {test_enhanced, "enhanced"}};
    for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++) {
        double t = now_s();
        parts[i].fn();
        printf("# gnuplot tests, %s: %.2f s\n", parts[i].name, now_s() - t);
    }
    check_int(open_fds(), fds, "no file descriptor left open by the gnuplot tests");
    check_no_children("after the gnuplot tests");
    printf("# gnuplot tests: %.2f s\n", now_s() - t0);
    rm_tree(tmp);
}
