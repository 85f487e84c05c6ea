/* tui.c - the dashboard's life: taking and giving back the terminal, the
 * signals, and the main loop (see tui.h); what the keys do is in
 * tui_act.c, the drawing in tui_draw.c.
 *
 * The main loop sleeps in poll() on the keyboard, a self-pipe and the
 * stderr pipe, with no timeout when idle: signal handlers and the run's
 * progress callback write a byte to the self-pipe, so nothing needs to be
 * polled for.  During a run the screen is redrawn on each progress call
 * (every 0.1 s of wall time) and on every key. */
#define _GNU_SOURCE
#define _XOPEN_SOURCE_EXTENDED 1
#include "tui_int.h"
#include "tui_wake.h"
#include "exec.h"
#include "lexer.h"
#include "strutil.h"
#include "tui_keys.h"

#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <math.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <stdlib.h>
#include <string.h>
#include <term.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

/* ---- the terminal ----------------------------------------------------- */

int tui_check_terminal(char *msg, size_t n)
{
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        snprintf(msg, n, "the dashboard needs a terminal: stdin and stdout must both be one");
        return -1;
    }
    const char *term = getenv("TERM");
    if (!term || !*term) {
        snprintf(msg, n, "the dashboard needs TERM to name the terminal (for example TERM=xterm-256color)");
        return -1;
    }
    int err = 0;
    if (setupterm(term, STDOUT_FILENO, &err) != OK) {
        snprintf(msg, n, "TERM=%s is not a terminal type this system knows (no terminfo entry)", term);
        return -1;
    }
    const char *cup = tigetstr("cup");
    int ok = cup && cup != (char *)-1 && strcmp(term, "dumb") != 0;
    del_curterm(cur_term);
    if (!ok) {
        snprintf(msg, n, "TERM=%s cannot move the cursor, which the dashboard needs "
                 "(use the shell, or a terminal such as TERM=xterm-256color)", term);
        return -1;
    }
    return 0;
}

/* What the crash handler needs, set before curses takes the terminal. */
static struct termios saved_tio;
static int saved_tio_ok;
static volatile sig_atomic_t crash_fd2 = -1;

static void on_crash(int sig)
{
    /* only async-signal-safe calls: give the terminal back, then die of sig */
    if (saved_tio_ok)
        tcsetattr(STDIN_FILENO, TCSANOW, &saved_tio);
    static const char reset[] = "\033[0m\033[?25h\033[?1049l\r\n";
    ssize_t w = write(STDOUT_FILENO, reset, sizeof reset - 1);
    (void)w;
    if (crash_fd2 >= 0)
        dup2(crash_fd2, 2);
    signal(sig, SIG_DFL);
    raise(sig);
}

static volatile sig_atomic_t got_sigint, got_term;
volatile sig_atomic_t tui_run_active, tui_worker_done;

static void on_sigint(int sig)
{
    (void)sig;
    got_sigint = 1;
    if (tui_run_active)
        gs_interrupted = 1;
    int e = errno;
    tui_wake();
    errno = e;
}

/* Our own SIGWINCH: curses installs its handler only once per process
 * and only where there is none, which under the shell (readline has one)
 * it is not; the loop asks the terminal its size and tells curses. */
static volatile sig_atomic_t got_winch;

static void on_winch(int sig)
{
    (void)sig;
    got_winch = 1;
    int e = errno;
    tui_wake();
    errno = e;
}

static void on_term(int sig)
{
    got_term = sig;
    int e = errno;
    tui_wake();
    errno = e;
}

static const int crash_signals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGABRT, SIGILL};
#define NCRASH (int)(sizeof crash_signals / sizeof crash_signals[0])
static struct sigaction old_int, old_term, old_hup, old_winch, old_crash[NCRASH];

static void handlers_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_sigint;
    sigaction(SIGINT, &sa, &old_int);
    sa.sa_handler = on_term;
    sigaction(SIGTERM, &sa, &old_term);
    sigaction(SIGHUP, &sa, &old_hup);
    sa.sa_handler = on_winch;
    sigaction(SIGWINCH, &sa, &old_winch);
    sa.sa_handler = on_crash;
    sa.sa_flags = SA_RESETHAND;
    for (int i = 0; i < NCRASH; i++)
        sigaction(crash_signals[i], &sa, &old_crash[i]);
}

static void handlers_restore(void)
{
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    sigaction(SIGHUP, &old_hup, NULL);
    sigaction(SIGWINCH, &old_winch, NULL);
    for (int i = 0; i < NCRASH; i++)
        sigaction(crash_signals[i], &old_crash[i], NULL);
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The Braille cells need UTF-8 and a font that has them: not the Linux
 * console or a VT100. */
static int want_utf8(void)
{
    const char *term = getenv("TERM");
    if (strcmp(nl_langinfo(CODESET), "UTF-8") != 0)
        return 0;
    if (term && (!strncmp(term, "linux", 5) || !strncmp(term, "vt", 2)))
        return 0;
    return 1;
}

static void colours_init(tui_state *t)
{
    t->colours = has_colors();
    if (!t->colours)
        return;
    start_color();
    short bg = COLOR_BLACK;
    if (use_default_colors() == OK)
        bg = -1;
    init_pair(1, COLOR_CYAN, bg);       /* borders, titles */
    init_pair(2, COLOR_RED, bg);        /* errors */
    init_pair(3, COLOR_BLUE, bg);       /* the commands the dashboard ran */
    init_pair(4, COLOR_GREEN, bg);      /* traces */
    init_pair(5, COLOR_YELLOW, bg);     /* peaks */
    init_pair(6, COLOR_YELLOW, bg);     /* their labels */
    init_pair(7, COLOR_MAGENTA, bg);    /* stale */
    init_pair(8, COLOR_BLACK, COLOR_CYAN);  /* the top line */
    init_pair(9, COLOR_CYAN, bg);       /* axes */
    init_pair(10, COLOR_CYAN, bg);      /* notes */
}

/* ---- the loop --------------------------------------------------------- */

/* GEARSCOPE_TUI_BENCH=N: time N full redraws (composed and sent whole,
 * as after a resize) of each view and write the medians to
 * GEARSCOPE_TUI_BENCH_OUT, then leave. */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static void bench(tui_state *t, int n)
{
    const char *setup = getenv("GEARSCOPE_TUI_BENCH_SETUP");
    if (setup && *setup)
        tui_run_line(t, setup);
    const char *path = getenv("GEARSCOPE_TUI_BENCH_OUT");
    FILE *f = path && *path ? fopen(path, "w") : NULL;
    double *ms = malloc(sizeof *ms * (size_t)n);
    if (!ms || !f) {
        free(ms);
        if (f)
            fclose(f);
        return;
    }
    static const char *const names[] = {"time", "spectrum"};
    for (int v = 0; v < 2; v++) {
        t->view = v;
        for (int full = 0; full < 2; full++) {
            for (int i = 0; i < n; i++) {
                double a = wall_now();
                if (full)
                    clearok(curscr, TRUE);
                tui_draw(t);
                refresh();
                ms[i] = 1e3 * (wall_now() - a);
            }
            qsort(ms, (size_t)n, sizeof *ms, cmp_double);
            fprintf(f, "%s %s %dx%d redraws %d median_ms %.3f max_ms %.3f\n", names[v],
                    full ? "full" : "incremental", COLS, LINES, n, ms[n / 2], ms[n - 1]);
        }
    }
    free(ms);
    fclose(f);
}

static void loop(tui_state *t)
{
    const char *b = getenv("GEARSCOPE_TUI_BENCH");
    if (b && atoi(b) > 0) {
        bench(t, atoi(b));
        return;
    }
    unsigned drawn_serial = ~0u;
    int dirty = 1;
    while (!t->quit) {
        if (got_term) {
            tui_run_finish(t, 1);
            return;
        }
        if (got_sigint) {
            got_sigint = 0;
            if (t->running)
                tui_say(t, LOG_INFO, "interrupt: stopping the run at its next step ...");
            else
                tui_say(t, LOG_INFO, "interrupt: no run to stop (q leaves the dashboard)");
            dirty = 1;
        }
        if (got_winch) {
            got_winch = 0;
            struct winsize ws;
            if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0)
                resizeterm(ws.ws_row, ws.ws_col);
            dirty = 1;
        }
        tui_run_poll(t);
        tui_log_drain_stderr(&t->log);
        if (dirty || t->log.serial != drawn_serial || t->running) {
            tui_draw(t);
            refresh();
            drawn_serial = t->log.serial;
            dirty = 0;
        }
        struct pollfd fds[3] = {
            {STDIN_FILENO, POLLIN, 0}, {tui_wake_fd(), POLLIN, 0}, {t->log.pipe_r, POLLIN, 0},
        };
        int r = poll(fds, t->log.pipe_r >= 0 ? 3 : 2, -1);
        if (r < 0) {
            if (errno == EINTR) {
                dirty = 1;      /* a resize among others */
                int c;
                wint_t wk;
                while ((c = get_wch(&wk)) != ERR)
                    tui_on_key(t, c == KEY_CODE_YES, wk);
                continue;
            }
            break;
        }
        if (fds[1].revents & POLLIN)
            tui_wake_drain();
        if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
            int c;
            wint_t wk;
            int any = 0;
            while ((c = get_wch(&wk)) != ERR) {
                tui_on_key(t, c == KEY_CODE_YES, wk);
                any = 1;
                if (t->quit)
                    break;
            }
            if (!any && (fds[0].revents & (POLLHUP | POLLERR))) {
                got_term = SIGHUP;      /* the terminal went away */
            }
            dirty = 1;
        }
    }
}

int tui_run(gs_ctx *ctx, int from_shell)
{
    char msg[256];
    if (tui_check_terminal(msg, sizeof msg) != 0) {
        fprintf(stderr, "gearscope: %s\n", msg);
        return TUI_FAILED;
    }
    static tui_state st;
    tui_state *t = &st;
    memset(t, 0, sizeof *t);
    t->ctx = ctx;
    t->s = ctx->session;
    t->from_shell = from_shell;
    pthread_mutex_init(&t->mu, NULL);
    tui_log_init(&t->log);
    tui_rows_build(t);
    tui_select_param(t, P_ECC);

    if (tui_wake_open() < 0) {
        fprintf(stderr, "gearscope: the dashboard cannot start: %s\n", strerror(errno));
        return TUI_FAILED;
    }
    got_sigint = got_term = got_winch = 0;
    saved_tio_ok = tcgetattr(STDIN_FILENO, &saved_tio) == 0;

    set_escdelay(25);
    SCREEN *scr = newterm(NULL, stdout, stdin);
    if (!scr) {
        tui_wake_close();
        fprintf(stderr, "gearscope: the dashboard cannot start on TERM=%s\n", getenv("TERM"));
        return TUI_FAILED;
    }
    set_term(scr);
    handlers_install();
    raw();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE);
    t->utf8 = want_utf8();
    colours_init(t);

    /* from here on, everything the commands say goes to the log */
    FILE *saved_out = ctx->out, *saved_err = ctx->err_out;
    int saved_interactive = ctx->interactive;
    FILE *lo = tui_log_stream(&t->log, LOG_OUT), *le = tui_log_stream(&t->log, LOG_ERR);
    if (lo && le) {
        ctx->out = lo;
        ctx->err_out = le;
    }
    ctx->interactive = 1;
    ctx->in_tui = 1;
    fflush(stdout);
    if (tui_log_capture_stderr(&t->log) == 0)
        crash_fd2 = t->log.fd2_saved;
    tui_say(t, LOG_INFO, "gearscope %s dashboard, session '%s': ? keys, : command, q %s", GS_VERSION,
        t->s->name, from_shell ? "back to the shell" : "quits");

    loop(t);

    tui_run_finish(t, 1);
    int term = got_term;
    endwin();
    delscreen(scr);
    tui_log_release_stderr(&t->log);
    crash_fd2 = -1;
    handlers_restore();
    tui_wake_close();
    ctx->out = saved_out;
    ctx->err_out = saved_err;
    ctx->interactive = saved_interactive;
    ctx->in_tui = 0;
    if (lo)
        fclose(lo);
    if (le)
        fclose(le);
    tui_log_free(&t->log);
    tui_history_free(&t->hist);
    tp_grid_free(&t->grid);
    free(t->spec_y);
    free(t->live_t);
    free(t->live_y);
    pthread_mutex_destroy(&t->mu);
    if (term) {
        fprintf(stderr, "gearscope: %s: the dashboard stopped%s\n", term == SIGTERM ? "terminated (SIGTERM)"
                : "hung up (SIGHUP)", t->s->modified ? "; unsaved changes to the session are lost" : "");
        return TUI_TERMINATED;
    }
    return TUI_LEFT;
}
