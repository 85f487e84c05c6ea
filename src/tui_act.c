/* tui_act.c - what the dashboard's keys do: commands through exec_line,
 * runs in a worker thread, parameter steps and edits, zoom (see tui.c for
 * the loop that calls these). */
#define _GNU_SOURCE
#define _XOPEN_SOURCE_EXTENDED 1
#include "tui_int.h"
#include "tui_wake.h"
#include "exec.h"
#include "lexer.h"
#include "strutil.h"
#include "tui_keys.h"

#include <curses.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- commands --------------------------------------------------------- */

void tui_say(tui_state *t, int cls, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tui_log_vaddf(&t->log, cls, fmt, ap);
    va_end(ap);
}

/* Run a command line as the shell would, its words in the log. */
int tui_run_line(tui_state *t, const char *line)
{
    tui_say(t, LOG_ECHO, "> %s", line);
    int rc = exec_line(t->ctx, line);
    fflush(t->ctx->out);
    fflush(t->ctx->err_out);
    tui_log_flush_partial(&t->log);
    return rc;
}

static int refuse_while_running(tui_state *t)
{
    if (!t->running)
        return 0;
    tui_say(t, LOG_ERR, "error: a run is in progress (Esc stops it; the keys that change the session wait for it)");
    return 1;
}

/* ---- runs in the background ------------------------------------------- */

static void on_progress(void *arg, double tt, double duration, const signal_set *so_far)
{
    tui_state *t = arg;
    pthread_mutex_lock(&t->mu);
    t->prog_t = tt;
    t->prog_duration = duration;
    size_t n = so_far ? so_far->n : 0;
    if (n > t->live_n && t->live_id > 0) {
        if (n > t->live_cap) {
            size_t cap = so_far->cap > n ? so_far->cap : 2 * n;
            double *a = realloc(t->live_t, cap * sizeof *a), *b = a ? realloc(t->live_y, cap * sizeof *b) : NULL;
            if (a)
                t->live_t = a;
            if (b) {
                t->live_y = b;
                t->live_cap = cap;
            }
        }
        if (n <= t->live_cap) {
            memcpy(t->live_t + t->live_n, so_far->v[S_T] + t->live_n, (n - t->live_n) * sizeof(double));
            memcpy(t->live_y + t->live_n, so_far->v[t->live_id] + t->live_n, (n - t->live_n) * sizeof(double));
            t->live_n = n;
        }
    }
    t->prog_n = n;
    pthread_mutex_unlock(&t->mu);
    tui_wake();
}

static void *worker(void *arg)
{
    tui_state *t = arg;
    gs_hooks h = {.interrupt = &gs_interrupted, .progress = on_progress, .arg = t, .progress_every = 0.1};
    t->run_rc = session_run(t->s, &t->run_p, t->run_as, &h, &t->res, &t->run_err);
    tui_worker_done = 1;
    tui_wake();
    return NULL;
}

static void run_start(tui_state *t, const run_request *rq)
{
    gs_params p;
    gs_err e;
    if (session_run_params(t->s, rq, &p, &e) != GS_OK) {
        tui_say(t, LOG_ERR, "error: %s", e.msg);
        return;
    }
    t->run_p = p;
    str_copy(t->run_as, rq->as ? rq->as : "", sizeof t->run_as);
    t->shown = t->s->params;
    str_copy(t->shown_name, t->s->name, sizeof t->shown_name);
    t->prog_t = 0;
    t->prog_duration = params_num(&p, P_DURATION);
    t->prog_n = 0;
    t->live_n = 0;
    t->live_id = signal_find(params_text(&p, P_SIGNAL));
    t->run_started = wall_now();
    gs_interrupted = 0;
    tui_worker_done = 0;
    /* the worker takes no signals: they wake the main loop's poll */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    int rc = pthread_create(&t->worker, NULL, worker, t);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (rc != 0) {
        tui_say(t, LOG_ERR, "error: run: cannot start a thread: %s", strerror(rc));
        return;
    }
    t->running = 1;
    tui_run_active = 1;
    t->view = VIEW_TIME;
    t->zoom[VIEW_TIME][0] = t->zoom[VIEW_TIME][1] = 0;
}

/* Join a finished (or, with cancel, a stopped) run and log its summary. */
void tui_run_finish(tui_state *t, int cancel)
{
    if (!t->running)
        return;
    if (cancel)
        gs_interrupted = 1;
    pthread_join(t->worker, NULL);
    t->running = 0;
    tui_run_active = 0;
    gs_interrupted = 0;
    if (t->run_rc == GS_OK)
        run_print_summary(t->ctx->out, &t->res);
    else
        fprintf(t->ctx->err_out, "error: %s\n", t->run_err.msg);
    fflush(t->ctx->out);
    fflush(t->ctx->err_out);
}

/* The worker says it is done just before it ends: joining is then quick. */
void tui_run_poll(tui_state *t)
{
    if (t->running && tui_worker_done)
        tui_run_finish(t, 0);
}

/* :run OPTIONS in the background; other lines through exec_line. */
static void command_line(tui_state *t, const char *line)
{
    lex_line l;
    gs_err e;
    if (lex_split(line, NULL, &l, &e) != GS_OK) {
        tui_run_line(t, line);      /* the shell's own message */
        return;
    }
    int has_run = 0, only = l.ncmd == 1 && l.cmd[0].argc > 0;
    for (int i = 0; i < l.ncmd; i++)
        if (l.cmd[i].argc > 0 && !strcmp(l.cmd[i].argv[0].text, "run"))
            has_run = 1;
    if (only && has_run) {
        tui_say(t, LOG_ECHO, "> %s", line);
        run_request rq;
        if (run_options_parse(t->ctx, l.cmd[0].argc - 1, l.cmd[0].argv + 1, &rq) != GS_OK)
            exec_report(t->ctx);
        else
            run_start(t, &rq);
    } else if (has_run) {
        tui_say(t, LOG_ECHO, "> %s", line);
        tui_say(t, LOG_ERR, "error: tui: run goes in the background only on a line of its own "
            "(for example :run duration=0.5s)");
    } else if (only && !strcmp(l.cmd[0].argv[0].text, "quit") && t->from_shell) {
        tui_say(t, LOG_ECHO, "> %s", line);
        t->quit = 1;
    } else {
        tui_run_line(t, line);
        if (t->ctx->quit)
            t->quit = 1;
    }
    lex_free(&l);
}

/* ---- parameters ------------------------------------------------------- */

void tui_rows_build(tui_state *t)
{
    t->nrows = 0;
    const char *const *g = param_groups();
    for (int gi = 0; g[gi]; gi++) {
        t->rows[t->nrows++] = (tui_row){gi, -1};
        for (int i = 0; i < P_COUNT; i++)
            if (!strcmp(param_def_of(i)->group, g[gi]))
                t->rows[t->nrows++] = (tui_row){gi, i};
    }
    t->sel = 1;
}

void tui_select_param(tui_state *t, int id)
{
    for (int i = 0; i < t->nrows; i++)
        if (t->rows[i].param == id) {
            t->sel = i;
            t->ptop = t->rows[i - 1].param < 0 ? i - 1 : i;     /* its group's title on top */
        }
}

static void move_sel(tui_state *t, int d)
{
    int i = t->sel;
    for (int steps = d < 0 ? -d : d; steps > 0; steps--) {
        int k = i + (d < 0 ? -1 : 1);
        while (k >= 0 && k < t->nrows && t->rows[k].param < 0)
            k += d < 0 ? -1 : 1;
        if (k < 0 || k >= t->nrows)
            break;
        i = k;
    }
    t->sel = i;
}

/* Steps of + and -, in the display unit: additive, or a factor when mul. */
typedef struct step_rule {
    int id;
    double step;
    int mul;
    double from_zero;       /* a factor's first step up from 0 */
} step_rule;

static const step_rule step_rules[] = {
    {P_ECC, 10, 0, 0}, {P_GAMMA, 10, 0, 0}, {P_SPEED, 60, 0, 0}, {P_TIN, 10, 0, 0}, {P_TOUT, 10, 0, 0},
    {P_DURATION, 0.5, 0, 0}, {P_FS, 1000, 0, 0}, {P_SETTLE, 0.1, 0, 0}, {P_BACKLASH, 10, 0, 0},
    {P_STE1, 0.5, 0, 0}, {P_STE2, 0.5, 0, 0}, {P_ZETA_M, 0.01, 0, 0}, {P_MODULE, 0.5, 0, 0},
    {P_ALPHA0, 1, 0, 0}, {P_WIDTH, 1, 0, 0}, {P_E_MOD, 10, 0, 0}, {P_NU, 0.01, 0, 0},
    {P_BORE_PINION, 0.5, 0, 0}, {P_BORE_GEAR, 0.5, 0, 0}, {P_RTOL, 10, 1, 0}, {P_ATOL, 10, 1, 0},
    {P_AA_CUTOFF, 0.05, 0, 0}, {P_OVERLAP, 5, 0, 0}, {P_MAXMEM, 256, 0, 0}, {P_TABLE_POINTS, 2, 1, 0},
    {P_NFFT, 2, 1, 1024},
};

/* A 1-2-5 step near a tenth of v's size. */
static double nice_step(double v, double span)
{
    double a = fabs(v) > 0 ? fabs(v) / 10 : span / 100;
    if (!(a > 0))
        return 1;
    double p = pow(10, floor(log10(a)));
    double m = a / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

static void step_param(tui_state *t, int dir)
{
    if (t->rows[t->sel].param < 0)
        return;
    int id = t->rows[t->sel].param;
    const param_def *d = param_def_of(id);
    const param_value *cur = &t->s->params.v[id];
    char word[PARAM_TEXT_MAX + 32], qv[PARAM_TEXT_MAX + 64], line[PARAM_TEXT_MAX + 128];
    if (d->type == T_BOOL || d->type == T_ENUM) {
        int n = param_choice_count(id), k = ((int)cur->num + dir + n) % n;
        param_choice(id, k, word, sizeof word);
    } else if (d->type == T_INT || d->type == T_DBL || (d->type == T_AUTO && !cur->off)) {
        double f = 1;
        if (d->unit[0] && unit_factor(d->kind, d->unit, &f) != GS_OK)
            f = 1;
        double v = cur->num / f, next;
        const step_rule *rule = NULL;
        for (size_t i = 0; i < sizeof step_rules / sizeof step_rules[0]; i++)
            if (step_rules[i].id == id)
                rule = &step_rules[i];
        if (rule && rule->mul)
            next = dir > 0 ? (v > 0 ? v * rule->step : rule->from_zero) : v / rule->step;
        else if (d->type == T_INT)
            next = v + dir;
        else {
            double st = rule ? rule->step : nice_step(v, d->max - d->min);
            next = v + dir * st;
            /* a step lands on a multiple of itself, and 0.1 + 0.2 reads 0.3 */
            next = round(next / st) * st;
            next = strtod((snprintf(word, sizeof word, "%.10g", next), word), NULL);
        }
        if (d->type == T_INT)
            next = round(next);
        next = next < d->min ? d->min : next > d->max ? d->max : next;
        if (next == v) {
            tui_say(t, LOG_INFO, "%s is at the %s of its range", d->name, dir > 0 ? "top" : "bottom");
            return;
        }
        snprintf(word, sizeof word, "%.10g", next);
    } else {
        tui_say(t, LOG_INFO, "%s: + and - step numbers and choices; Enter edits this one", d->name);
        return;
    }
    lex_quote(word, qv, sizeof qv);
    snprintf(line, sizeof line, "set %s %s", d->name, qv);
    tui_run_line(t, line);
}

static void edit_param_start(tui_state *t)
{
    int id = t->rows[t->sel].param;
    if (id < 0)
        return;
    char v[PARAM_TEXT_MAX + 32];
    param_format(id, &t->s->params.v[id], v, sizeof v);
    tui_edit_start(&t->edit, v, NULL);
    t->ask = ASK_VALUE;
    t->ask_param = id;
}

/* The run's signals, for n and N: every one but t. */
static void cycle_signal(tui_state *t, int dir)
{
    int id = signal_find(params_text(&t->s->params, P_SIGNAL));
    if (id < 0)
        id = S_AY1;
    int next = id + dir;
    if (next <= S_T)
        next = S_COUNT - 1;
    if (next >= S_COUNT)
        next = S_T + 1;
    char line[128];
    snprintf(line, sizeof line, "set signal %s", signal_name(next));
    tui_run_line(t, line);
    t->zoom[VIEW_TIME][0] = t->zoom[VIEW_TIME][1] = 0;
}

/* ---- zoom ------------------------------------------------------------- */

static void zoom(tui_state *t, int how)
{
    double lo, hi;
    if (!tui_view_span(t, t->view, &lo, &hi)) {
        tui_say(t, LOG_INFO, "nothing to zoom yet");
        return;
    }
    double *z = t->zoom[t->view];
    double a = z[1] > z[0] ? z[0] : lo, b = z[1] > z[0] ? z[1] : hi, span = b - a;
    if (how == 0) {
        z[0] = z[1] = 0;
        return;
    }
    if (how == 1) {
        b = a + span / 2;               /* in: keep the left edge, where the low orders are */
    } else if (how == -1) {
        b = a + span * 2;
        if (b > hi) {
            a -= b - hi;
            b = hi;
        }
        if (a < lo)
            a = lo;
    } else {
        double d = span / 4 * (how == 2 ? 1 : -1);
        if (b + d > hi)
            d = hi - b;
        if (a + d < lo)
            d = lo - a;
        a += d;
        b += d;
    }
    if (b - a >= hi - lo)
        z[0] = z[1] = 0;
    else {
        z[0] = a;
        z[1] = b;
    }
}

/* ---- keys ------------------------------------------------------------- */

static void ask_done(tui_state *t, int accept)
{
    char text[TUI_EDIT_MAX * 4], q[TUI_EDIT_MAX * 4 + 8], line[TUI_EDIT_MAX * 4 + 128];
    tui_edit_text(&t->edit, text, sizeof text);
    int ask = t->ask;
    t->ask = ASK_NONE;
    if (!accept)
        return;
    switch (ask) {
    case ASK_COMMAND: {
        const char *s = text;
        while (*s == ' ')
            s++;
        if (!*s)
            return;
        tui_history_add(&t->hist, text);
        if (t->running) {
            tui_say(t, LOG_ECHO, "> %s", text);
            refuse_while_running(t);
            return;
        }
        command_line(t, text);
        return;
    }
    case ASK_VALUE:
        lex_quote(text, q, sizeof q);
        snprintf(line, sizeof line, "set %s %s", param_def_of(t->ask_param)->name, q);
        tui_run_line(t, line);
        return;
    case ASK_SAVE:
    case ASK_LOAD:
        if (!text[0])
            return;
        lex_quote(text, q, sizeof q);
        snprintf(line, sizeof line, "%s %s", ask == ASK_SAVE ? "save" : "load", q);
        tui_run_line(t, line);
        return;
    }
}

static void act(tui_state *t, tui_action a)
{
    /* what only reads, or only moves the view, works during a run too */
    switch (a) {
    case A_RUN: case A_SPECTRUM: case A_STFT: case A_PNG: case A_SAVE: case A_LOAD:
    case A_EDIT: case A_INC: case A_DEC: case A_NEXT_SIGNAL: case A_PREV_SIGNAL: case A_COMMAND:
        if (t->focus != FOCUS_PARAMS && (a == A_EDIT || a == A_INC || a == A_DEC))
            break;
        if (refuse_while_running(t))
            return;
        break;
    case A_QUIT:
        if (t->running) {
            tui_say(t, LOG_ERR, "error: a run is in progress: Esc stops it, then q leaves");
            return;
        }
        break;
    default:
        break;
    }
    switch (a) {
    case A_RUN: {
        run_request rq = {0};
        tui_say(t, LOG_ECHO, "> run");
        run_start(t, &rq);
        break;
    }
    case A_CANCEL:
        if (t->running) {
            gs_interrupted = 1;
            tui_say(t, LOG_INFO, "stopping the run at its next step ...");
        } else {
            tui_say(t, LOG_INFO, "no run to stop (q leaves the dashboard)");
        }
        break;
    case A_SPECTRUM:
        if (tui_run_line(t, "spectrum") == GS_OK)
            tui_run_line(t, "peaks n=10");
        t->view = VIEW_SPECTRUM;
        break;
    case A_TIME:
        t->view = VIEW_TIME;
        break;
    case A_STFT:
        tui_run_line(t, "stft");
        break;
    case A_PNG: {
        /* the picture shows what the pane shows: its zoom becomes f0= f1= or t0= t1=
         * (in s or Hz: a signal without a sampling rate is never zoomed in
         * units the plot would read otherwise) */
        char line[160];
        const double *z = t->zoom[t->view];
        int spec = t->view == VIEW_SPECTRUM;
        if (z[1] > z[0] && !(spec && t->s->views.spec_m.per_sample))
            snprintf(line, sizeof line, "plot %s %s=%.9g%s %s=%.9g%s", spec ? "spectrum" : "time",
                     spec ? "f0" : "t0", z[0], spec ? "Hz" : "s", spec ? "f1" : "t1", z[1], spec ? "Hz" : "s");
        else
            snprintf(line, sizeof line, "plot %s", spec ? "spectrum" : "time");
        tui_run_line(t, line);
        break;
    }
    case A_SAVE:
        if (t->s->path[0]) {
            tui_run_line(t, "save");
        } else {
            char def[256];
            snprintf(def, sizeof def, "%s.gss", t->s->name);
            tui_edit_start(&t->edit, def, NULL);
            t->ask = ASK_SAVE;
        }
        break;
    case A_LOAD:
        tui_edit_start(&t->edit, "", NULL);
        t->ask = ASK_LOAD;
        break;
    case A_EDIT:
        if (t->focus == FOCUS_PARAMS)
            edit_param_start(t);
        break;
    case A_INC:
    case A_DEC:
        if (t->focus == FOCUS_PARAMS)
            step_param(t, a == A_INC ? 1 : -1);
        break;
    case A_NEXT_SIGNAL:
    case A_PREV_SIGNAL:
        cycle_signal(t, a == A_NEXT_SIGNAL ? 1 : -1);
        break;
    case A_ZOOM_IN: zoom(t, 1); break;
    case A_ZOOM_OUT: zoom(t, -1); break;
    case A_ZOOM_RESET: zoom(t, 0); break;
    case A_PAN_LEFT: zoom(t, -2); break;
    case A_PAN_RIGHT: zoom(t, 2); break;
    case A_UP:
    case A_DOWN: {
        int d = a == A_UP ? -1 : 1;
        if (t->focus == FOCUS_PARAMS)
            move_sel(t, d);
        else if (t->focus == FOCUS_LOG)
            t->log.scroll = t->log.scroll - d < 0 ? 0 : t->log.scroll - d;
        else
            zoom(t, d < 0 ? 1 : -1);
        break;
    }
    case A_PGUP:
    case A_PGDN: {
        int page = tui_log_rows(t) - 1;
        if (page < 1)
            page = 1;
        t->log.scroll += a == A_PGUP ? page : -page;
        if (t->log.scroll < 0)
            t->log.scroll = 0;
        break;
    }
    case A_TAB: t->focus = (t->focus + 1) % FOCUS_COUNT; break;
    case A_BTAB: t->focus = (t->focus + FOCUS_COUNT - 1) % FOCUS_COUNT; break;
    case A_COMMAND:
        tui_edit_start(&t->edit, "", &t->hist);
        t->ask = ASK_COMMAND;
        break;
    case A_HELP: t->help = 1; break;
    case A_REDRAW: clearok(curscr, TRUE); break;
    case A_QUIT:
        if (t->from_shell) {
            t->quit = 1;
        } else {
            tui_run_line(t, "quit");
            if (t->ctx->quit)
                t->quit = 1;
        }
        break;
    case A_NONE:
        break;
    }
}

void tui_on_key(tui_state *t, int is_key, wint_t k)
{
    if (k == KEY_RESIZE && is_key)
        return;     /* the next draw reads the new size */
    if (t->help) {
        t->help = 0;
        return;
    }
    if (t->ask != ASK_NONE) {
        /* Ctrl-C stops a run even while a line is being typed */
        if (!is_key && k == 3 && t->running) {
            act(t, A_CANCEL);
            return;
        }
        int r = tui_edit_key(&t->edit, is_key, (unsigned)k);
        if (r != EDIT_GOING)
            ask_done(t, r == EDIT_ACCEPT);
        return;
    }
    tui_action a = tui_key_action(is_key, (int)k);
    if (a == A_NONE) {
        if (!is_key && k >= 32 && k < 127)
            tui_say(t, LOG_INFO, "key '%c' does nothing here (? lists the keys)", (int)k);
        return;
    }
    act(t, a);
}

