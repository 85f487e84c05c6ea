/* tui_draw.c - the dashboard's layout and drawing: the whole screen is
 * composed from the state each time, and curses sends only what changed.
 *
 *   top line     session at a glance; a run's progress bar
 *   parameters   the registry by group, selection, '*' for stale values
 *   plot         the current signal against time, or its spectrum
 *   log          the shell's words, newest at the bottom
 *   status       what is computed and what is stale
 *   bottom       the keys, or the line being edited */
#define _XOPEN_SOURCE_EXTENDED 1
#include "tui_int.h"
#include "tui_keys.h"
#include "strutil.h"

#include <curses.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <wchar.h>

enum { C_BORDER = 1, C_ERR, C_ECHO, C_TRACE, C_PEAK, C_LABEL, C_STALE, C_TOP, C_AXIS, C_INFO };

/* where the cursor goes after drawing: the editor's insertion point */
static int cursor_y = -1, cursor_x;

typedef struct rect {
    int y, x, h, w;
} rect;

typedef struct layout {
    int ok;
    rect top, params, plot, log, status, bottom;
} layout;

static void layout_of(int W, int H, layout *L)
{
    memset(L, 0, sizeof *L);
    if (W < TUI_MIN_W || H < TUI_MIN_H)
        return;
    L->ok = 1;
    L->top = (rect){0, 0, 1, W};
    L->status = (rect){H - 2, 0, 1, W};
    L->bottom = (rect){H - 1, 0, 1, W};
    int body = H - 3, lh = body / 3 < 6 ? 6 : body / 3;
    int uh = body - lh;
    int pw = (int)(W * 0.28);
    pw = pw < 24 ? 24 : pw > 34 ? 34 : pw;
    L->params = (rect){1, 0, uh, pw};
    L->plot = (rect){1, pw, uh, W - pw};
    L->log = (rect){1 + uh, 0, lh, W};
}

int tui_params_rows(const tui_state *t)
{
    (void)t;
    layout L;
    layout_of(COLS, LINES, &L);
    return L.ok ? L.params.h - 2 : 1;
}

int tui_log_rows(const tui_state *t)
{
    (void)t;
    layout L;
    layout_of(COLS, LINES, &L);
    return L.ok ? L.log.h - 2 : 1;
}

const gs_params *tui_params(const tui_state *t)
{
    return t->running ? &t->shown : &t->s->params;
}

int tui_param_stale(const tui_state *t, int id)
{
    const gs_session *s = t->s;
    if (t->running || !session_last_run(s))
        return 0;
    return !param_equal(id, &s->params.v[id], &s->run_base.v[id]);
}

/* ---- text ------------------------------------------------------------- */

static attr_t colour(const tui_state *t, int pair)
{
    return t->colours ? COLOR_PAIR(pair) : A_NORMAL;
}

/* Write s at (y, x), at most w columns; returns the columns used. */
static int put(int y, int x, int w, const char *s, attr_t a)
{
    if (w <= 0)
        return 0;
    /* converted whole, then cut to the w columns of the field: a screen
     * line shows what fits, on purpose (the log wraps instead) */
    size_t bytes = strlen(s);
    wchar_t *ws = malloc((bytes + 1) * sizeof *ws);
    if (!ws)
        return 0;
    size_t n = mbstowcs(ws, s, bytes + 1);
    if (n == (size_t)-1) {
        /* not valid in this locale: show the bytes that are ASCII */
        n = 0;
        for (; *s; s++)
            ws[n++] = (unsigned char)*s < 128 ? (wchar_t)*s : L'?';
    }
    ws[n] = 0;
    int used = 0;
    size_t k = 0;
    for (; k < n; k++) {
        int cw = wcwidth(ws[k]);
        if (cw < 0)
            cw = 1;
        if (used + cw > w)
            break;
        used += cw;
    }
    attrset(a);
    mvaddnwstr(y, x, ws, (int)k);
    attrset(A_NORMAL);
    free(ws);
    return used;
}

static void put_wch(int y, int x, wchar_t ch, attr_t a)
{
    cchar_t cc;
    wchar_t w[2] = {ch, 0};
    setcchar(&cc, w, a & ~A_COLOR, (short)PAIR_NUMBER(a), NULL);
    mvadd_wch(y, x, &cc);
}

static void fill(int y, int x, int w, attr_t a)
{
    for (int i = 0; i < w; i++)
        put_wch(y, x + i, L' ', a);
}

/* Line drawing: Unicode box characters in UTF-8 (what tmux and every
 * UTF-8 terminal show alike), the terminal's alternate character set
 * otherwise (a VT100, the Linux console). */
enum { B_UL, B_UR, B_LL, B_LR, B_H, B_V, B_LT, B_RT };

static void bline(const tui_state *t, int y, int x, int which, int n, attr_t a)
{
    static const wchar_t uni[] = {0x250c, 0x2510, 0x2514, 0x2518, 0x2500, 0x2502, 0x251c, 0x2524};
    for (int i = 0; i < n; i++) {
        int yy = which == B_V ? y + i : y, xx = which == B_V ? x : x + i;
        if (t->utf8) {
            cchar_t cc;
            wchar_t w[2] = {uni[which], 0};
            setcchar(&cc, w, a & ~A_COLOR, (short)PAIR_NUMBER(a), NULL);
            mvadd_wch(yy, xx, &cc);
        } else {
            chtype acs[] = {ACS_ULCORNER, ACS_URCORNER, ACS_LLCORNER, ACS_LRCORNER,
                            ACS_HLINE, ACS_VLINE, ACS_LTEE, ACS_RTEE};
            mvaddch(yy, xx, acs[which] | a);
        }
    }
}

/* A box with its title in the top border; the focused pane's is bold. */
static void frame(const tui_state *t, rect r, const char *title, int focused)
{
    attr_t a = colour(t, C_BORDER) | (focused ? A_BOLD : 0);
    bline(t, r.y, r.x, B_UL, 1, a);
    bline(t, r.y, r.x + 1, B_H, r.w - 2, a);
    bline(t, r.y, r.x + r.w - 1, B_UR, 1, a);
    bline(t, r.y + 1, r.x, B_V, r.h - 2, a);
    bline(t, r.y + 1, r.x + r.w - 1, B_V, r.h - 2, a);
    bline(t, r.y + r.h - 1, r.x, B_LL, 1, a);
    bline(t, r.y + r.h - 1, r.x + 1, B_H, r.w - 2, a);
    bline(t, r.y + r.h - 1, r.x + r.w - 1, B_LR, 1, a);
    if (title && r.w > 6) {
        char buf[512];
        snprintf(buf, sizeof buf, " %s ", title);
        put(r.y, r.x + 1, r.w - 3, buf, a);
    }
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- top line --------------------------------------------------------- */

static void draw_top(tui_state *t, rect r)
{
    const gs_params *p = tui_params(t);
    attr_t a = colour(t, C_TOP) | (t->colours ? 0 : A_REVERSE);
    fill(r.y, r.x, r.w, a);
    char ecc[64], speed[64], tin[64];
    param_format(P_ECC, &p->v[P_ECC], ecc, sizeof ecc);
    param_format(P_SPEED, &p->v[P_SPEED], speed, sizeof speed);
    param_format(P_TIN, &p->v[P_TIN], tin, sizeof tin);
    char left[512];
    snprintf(left, sizeof left, " gearscope  %s  ecc %s  %s  Tin %s", t->running ? t->shown_name : t->s->name,
             ecc, speed, tin);
    int used = put(r.y, r.x, r.w, left, a | A_BOLD);
    if (!t->running)
        return;
    pthread_mutex_lock(&t->mu);
    double tt = t->prog_t, dur = t->prog_duration;
    pthread_mutex_unlock(&t->mu);
    double wall = wall_now() - t->run_started;
    double frac = dur > 0 ? tt / dur : 0, rate = wall > 0 ? tt / wall : 0;
    frac = frac < 0 ? 0 : frac > 1 ? 1 : frac;
    char tail[256];
    if (rate > 0 && tt > 0)
        snprintf(tail, sizeof tail, " %3.0f %%  %.3g/%.3g s  %.2gx  ETA %.1f s ", 100 * frac, tt, dur, rate,
                 (dur - tt) / rate);
    else
        snprintf(tail, sizeof tail, " %3.0f %%  %.3g/%.3g s  starting ", 100 * frac, tt, dur);
    int tl = (int)strlen(tail);
    int barw = r.w - used - tl - 8;
    if (barw > 30)
        barw = 30;
    int x = used + 2;
    if (barw < 5)
        x += put(r.y, x, r.w - x, "run", a);
    if (barw >= 5) {
        x += put(r.y, x, 4, "run ", a);
        put_wch(r.y, x++, t->utf8 ? 0x2595 : '[', a);
        double cells = frac * barw;
        for (int i = 0; i < barw; i++) {
            double f = cells - i;
            wchar_t ch = L' ';
            if (f >= 1)
                ch = t->utf8 ? 0x2588 : '#';
            else if (f > 0 && t->utf8 && (int)(f * 8) >= 1)
                ch = (wchar_t)(0x2590 - (int)(f * 8));     /* U+258F one eighth .. U+2589 seven */
            put_wch(r.y, x++, ch, a);
        }
        put_wch(r.y, x++, t->utf8 ? 0x258f : ']', a);
    }
    put(r.y, x, r.w - x, tail, a);
}

/* ---- parameters ------------------------------------------------------- */

static void value_text(const gs_params *p, int id, char *buf, size_t n)
{
    param_format(id, &p->v[id], buf, n);
}

static void draw_params(tui_state *t, rect r)
{
    frame(t, r, "parameters", t->focus == FOCUS_PARAMS);
    int rows = r.h - 2, inner = r.w - 2;
    if (t->sel < t->ptop)
        t->ptop = t->sel;
    if (t->sel >= t->ptop + rows)
        t->ptop = t->sel - rows + 1;
    /* a group's title stays in view with its first parameter */
    if (t->ptop > 0 && t->ptop == t->sel && t->rows[t->sel - 1].param < 0)
        t->ptop--;
    const gs_params *p = tui_params(t);
    const char *const *groups = param_groups();
    int namew = inner >= 32 ? 12 : 9;
    for (int i = 0; i < rows && t->ptop + i < t->nrows; i++) {
        const tui_row *row = &t->rows[t->ptop + i];
        int y = r.y + 1 + i, x = r.x + 1;
        if (row->param < 0) {
            put(y, x, inner, groups[row->group], colour(t, C_BORDER) | A_BOLD);
            continue;
        }
        int selected = t->ptop + i == t->sel;
        attr_t a = selected ? (A_REVERSE | (t->focus == FOCUS_PARAMS ? A_BOLD : 0)) : A_NORMAL;
        if (selected)
            fill(y, x, inner, a);
        const param_def *d = param_def_of(row->param);
        char line[1200];
        if (selected && t->ask == ASK_VALUE) {
            /* the editor in place of the value */
            snprintf(line, sizeof line, "%s %-*s ", t->utf8 ? "\xe2\x96\xb8" : ">", namew, d->name);
            int used = put(y, x, inner, line, a);
            int room = inner - used;
            int start = t->edit.cur >= room ? t->edit.cur - room + 1 : 0;
            attr_t ea = A_UNDERLINE;
            fill(y, x + used, room, ea);
            attrset(ea);
            mvaddnwstr(y, x + used, t->edit.buf + start, room);
            attrset(A_NORMAL);
            cursor_y = y;
            cursor_x = x + used + t->edit.cur - start;
            continue;
        }
        char v[PARAM_TEXT_MAX + 32];
        value_text(p, row->param, v, sizeof v);
        snprintf(line, sizeof line, "%s %-*s %s", selected ? (t->utf8 ? "\xe2\x96\xb8" : ">") : " ",
                 namew, d->name, v);
        put(y, x, inner - 2, line, a);
        if (tui_param_stale(t, row->param))
            put(y, x + inner - 1, 1, "*", (selected ? a : colour(t, C_STALE)) | A_BOLD);
    }
    if (t->ptop > 0)
        put(r.y, r.x + r.w - 4, 1, t->utf8 ? "\xe2\x96\xb2" : "^", colour(t, C_BORDER));
    if (t->ptop + rows < t->nrows)
        put(r.y + r.h - 1, r.x + r.w - 4, 1, t->utf8 ? "\xe2\x96\xbc" : "v", colour(t, C_BORDER));
}

/* ---- plot ------------------------------------------------------------- */

/* The spectrum as shown: display_value of each bin, made again when the
 * spectrum or its display changes. */
static int spectrum_values(tui_state *t)
{
    const analysis_views *v = &t->s->views;
    if (!v->spec_m.valid || v->spec.nbins == 0)
        return 0;
    if (t->spec_of == v->spec.value && t->spec_n == v->spec.nbins && t->spec_scale == (int)v->spec.opts.scale &&
        t->spec_db == v->spec_m.db && t->spec_ref == v->spec_m.ref)
        return 1;
    double *y = realloc(t->spec_y, v->spec.nbins * sizeof *y);
    if (!y)
        return 0;
    for (size_t i = 0; i < v->spec.nbins; i++)
        y[i] = display_value(v->spec.value[i], v->spec.opts.scale, v->spec_m.db, v->spec_m.ref);
    t->spec_y = y;
    t->spec_n = v->spec.nbins;
    t->spec_of = v->spec.value;
    t->spec_scale = (int)v->spec.opts.scale;
    t->spec_db = v->spec_m.db;
    t->spec_ref = v->spec_m.ref;
    return 1;
}

int tui_view_span(tui_state *t, int view, double *lo, double *hi)
{
    if (view == VIEW_SPECTRUM) {
        if (!spectrum_values(t))
            return 0;
        *lo = t->s->views.spec.freq[0];
        *hi = t->s->views.spec.freq[t->s->views.spec.nbins - 1];
        return *hi > *lo;
    }
    if (t->running) {
        *lo = params_num(&t->run_p, P_SETTLE);
        *hi = params_num(&t->run_p, P_DURATION);
        return *hi > *lo;
    }
    const signal_set *sg = session_last_run(t->s);
    if (!sg || sg->n < 2)
        return 0;
    *lo = sg->v[S_T][0];
    *hi = sg->v[S_T][sg->n - 1];
    return *hi > *lo;
}

static void centred(const tui_state *t, rect r, const char *msg)
{
    (void)t;
    int len = (int)strlen(msg);
    int x = r.x + (r.w - len) / 2;
    put(r.y + r.h / 2, x < r.x + 1 ? r.x + 1 : x, r.w - 2, msg, A_NORMAL);
}

static attr_t cell_attr(const tui_state *t, int cls)
{
    switch (cls) {
    case TP_AXIS: return colour(t, C_AXIS);
    case TP_TRACE: return colour(t, C_TRACE);
    case TP_PEAK: return colour(t, C_PEAK) | A_BOLD;
    case TP_LABEL: return colour(t, C_LABEL) | A_BOLD;
    case TP_UNIT: return A_BOLD;
    default: return A_NORMAL;
    }
}

static void ensure_grid(tui_state *t, int w, int h)
{
    if (t->grid.w != w || t->grid.h != h) {
        tp_grid_free(&t->grid);
        tp_grid_init(&t->grid, w, h);
    }
}

static void copy_grid(tui_state *t, int y, int x)
{
    for (int r = 0; r < t->grid.h; r++)
        for (int c = 0; c < t->grid.w; c++) {
            const tp_cell *cl = &t->grid.cell[r * t->grid.w + c];
            if (cl->ch == ' ' && cl->cls == TP_BLANK)
                continue;
            put_wch(y + r, x + c, (wchar_t)cl->ch, cell_attr(t, cl->cls));
        }
}

static void draw_time(tui_state *t, rect r, rect in)
{
    const gs_params *p = tui_params(t);
    const char *name = params_text(p, P_SIGNAL);
    int id = signal_find(name);
    const double *x = NULL, *y = NULL;
    size_t n = 0;
    int partial = 0;
    int locked = 0;
    if (t->running) {
        /* held while drawing: the worker may grow the copy meanwhile */
        pthread_mutex_lock(&t->mu);
        locked = 1;
        if (id == t->live_id) {
            x = t->live_t;
            y = t->live_y;
            n = t->live_n;
        }
    } else if (session_last_run(t->s) && id >= 0) {
        const signal_set *sg = session_last_run(t->s);
        x = sg->v[S_T];
        y = sg->v[id];
        n = sg->n;
        partial = sg->partial;
    }
    double lo, hi;
    char title[1200];
    if (id < 0 || id == S_T) {
        snprintf(title, sizeof title, "%s against time", name);
        frame(t, r, title, t->focus == FOCUS_PLOT);
        centred(t, in, "the signal parameter names none of the run's signals: n picks one");
        if (locked)
            pthread_mutex_unlock(&t->mu);
        return;
    }
    if (!tui_view_span(t, VIEW_TIME, &lo, &hi)) {
        snprintf(title, sizeof title, "%s against time", name);
        frame(t, r, title, t->focus == FOCUS_PLOT);
        centred(t, in, "no signals yet: r runs the model");
        if (locked)
            pthread_mutex_unlock(&t->mu);
        return;
    }
    if (t->zoom[VIEW_TIME][1] > t->zoom[VIEW_TIME][0]) {
        lo = t->zoom[VIEW_TIME][0];
        hi = t->zoom[VIEW_TIME][1];
    }
    snprintf(title, sizeof title, "%s against time, %s, %.4g .. %.4g s%s%s", name, signal_unit(id), lo, hi,
             t->running ? ", growing" : "", partial ? ", partial" : "");
    frame(t, r, title, t->focus == FOCUS_PLOT);
    ensure_grid(t, in.w, in.h);
    tp_plot pl = {.x = x, .y = y, .n = n, .x0 = lo, .x1 = hi, .y0 = NAN, .y1 = NAN, .xunit = "s",
                  .yunit = signal_unit(id), .utf8 = t->utf8};
    tp_render(&t->grid, &pl);
    if (locked)
        pthread_mutex_unlock(&t->mu);
    copy_grid(t, in.y, in.x);
}

static void draw_spectrum(tui_state *t, rect r, rect in)
{
    const analysis_views *v = &t->s->views;
    double lo, hi;
    if (!tui_view_span(t, VIEW_SPECTRUM, &lo, &hi)) {
        frame(t, r, "spectrum", t->focus == FOCUS_PLOT);
        centred(t, in, session_last_run(t->s) ? "no spectrum yet: s computes it" : "no spectrum yet: r runs the model, then s");
        return;
    }
    if (t->zoom[VIEW_SPECTRUM][1] > t->zoom[VIEW_SPECTRUM][0]) {
        lo = t->zoom[VIEW_SPECTRUM][0];
        hi = t->zoom[VIEW_SPECTRUM][1];
    }
    const char *fu = freq_unit(&v->spec_m);
    char unit[64], title[512];
    value_unit(unit, sizeof unit, v->spec_m.unit, v->spec.opts.scale, v->spec_m.db, v->spec_m.ref, fu);
    static const char *const scales[] = {"peak", "rms", "power", "psd"};
    int sc = (int)v->spec.opts.scale;
    double df = v->spec.nbins > 1 ? v->spec.freq[1] - v->spec.freq[0] : 0;
    snprintf(title, sizeof title, "%s spectrum %.6g .. %.6g %s, %s%s, %.4g .. %.4g %s, bins %.3g %s%s",
             v->spec_m.signal, lo, hi, fu, sc >= 0 && sc < 4 ? scales[sc] : "", v->spec_m.db ? " in dB" : "",
             v->spec_m.from, v->spec_m.to, time_unit(&v->spec_m), df, fu,
             t->running || view_current(t->s, &v->spec_m) ? "" : ", of earlier signals");
    frame(t, r, title, t->focus == FOCUS_PLOT);

    /* the peaks' line(s) under the plot when there is room */
    int table_rows = 0;
    if (v->npeaks && in.h >= 14)
        table_rows = in.h >= 24 ? 3 : 2;
    rect pr = in;
    pr.h -= table_rows ? table_rows + 1 : 0;
    tp_mark marks[64];
    int nm = 0;
    /* a long chain of names ("4fm1+fr1=4fm1+3fr2=...") is cut to its first
     * name on the plot; the peaks line below has it whole */
    char short_label[64][16];
    for (size_t i = 0; i < v->npeaks && nm < 64; i++) {
        const char *lab = v->peaks[i].label;
        if (strlen(lab) > 14) {
            snprintf(short_label[nm], sizeof short_label[nm], "%.*s", (int)strcspn(lab, "="), lab);
            if (strlen(lab) != strcspn(lab, "=") && strcspn(lab, "=") < 15)
                lab = short_label[nm];
        }
        marks[nm++] = (tp_mark){v->peaks[i].freq,
                                display_value(v->peaks[i].value, v->spec.opts.scale, v->spec_m.db, v->spec_m.ref),
                                lab};
    }
    ensure_grid(t, pr.w, pr.h);
    tp_plot pl = {.x = v->spec.freq, .y = t->spec_y, .n = t->spec_n, .x0 = lo, .x1 = hi, .y0 = NAN, .y1 = NAN,
                  .stems = !v->spec_m.db, .xunit = fu, .yunit = unit, .marks = marks, .nmarks = nm, .utf8 = t->utf8};
    tp_render(&t->grid, &pl);
    copy_grid(t, pr.y, pr.x);
    if (!table_rows)
        return;
    int ty = pr.y + pr.h;
    bline(t, ty, r.x, B_LT, 1, colour(t, C_BORDER));
    bline(t, ty, r.x + 1, B_H, r.w - 2, colour(t, C_BORDER));
    bline(t, ty, r.x + r.w - 1, B_RT, 1, colour(t, C_BORDER));
    put(ty, r.x + 2, r.w - 4, " peaks ", colour(t, C_BORDER));
    size_t k = 0;
    for (int row = 0; row < table_rows && k < v->npeaks; row++) {
        int x = in.x + 1;
        while (k < v->npeaks) {
            char item[160];
            snprintf(item, sizeof item, "%.1f %s %.3g %s", v->peaks[k].freq, fu,
                     display_value(v->peaks[k].value, v->spec.opts.scale, v->spec_m.db, v->spec_m.ref),
                     v->peaks[k].label[0] ? v->peaks[k].label : "-");
            int len = (int)strlen(item);
            if (x + len > in.x + in.w - 1 && x > in.x + 1)
                break;
            put(ty + 1 + row, x, in.x + in.w - x, item, A_NORMAL);
            x += len + 3;
            k++;
        }
    }
}

static void draw_plot(tui_state *t, rect r)
{
    rect in = {r.y + 1, r.x + 1, r.h - 2, r.w - 2};
    if (t->view == VIEW_SPECTRUM)
        draw_spectrum(t, r, in);
    else
        draw_time(t, r, in);
}

/* ---- log -------------------------------------------------------------- */

/* The screen rows a log line takes at width w. */
static int wrapped_rows(const char *s, int w)
{
    size_t n = mbstowcs(NULL, s, 0);    /* counted whole: a long line wraps, never cut */
    if (n == (size_t)-1)
        n = strlen(s);
    return n == 0 ? 1 : (int)((n + (size_t)w - 1) / (size_t)w);
}

static void draw_log(tui_state *t, rect r)
{
    int rows = r.h - 2, w = r.w - 2;
    char title[64];
    snprintf(title, sizeof title, t->log.scroll ? "log (scrolled back: PgDn)" : "log");
    frame(t, r, title, t->focus == FOCUS_LOG);
    /* from the newest line upwards, skipping the rows scrolled back */
    int skip = t->log.scroll, y = r.y + rows;
    if (skip > 0) {
        /* no further back than the oldest line (counted only when scrolled) */
        int total = 0;
        for (int i = t->log.n - 1; i >= 0; i--)
            total += wrapped_rows(tui_log_get(&t->log, i)->text, w);
        if (skip > total - rows)
            skip = t->log.scroll = total - rows > 0 ? total - rows : 0;
    }
    for (int i = t->log.n - 1; i >= 0 && y > r.y; i--) {
        const tui_log_line *ln = tui_log_get(&t->log, i);
        int nr = wrapped_rows(ln->text, w);
        /* the whole line (as wrapped_rows counted it): at most a wide
         * character a byte */
        size_t bytes = strlen(ln->text);
        wchar_t *ws = malloc((bytes + 1) * sizeof *ws);
        if (!ws)
            break;
        size_t n = mbstowcs(ws, ln->text, bytes + 1);
        if (n == (size_t)-1) {
            n = 0;
            for (const char *c = ln->text; *c; c++)
                ws[n++] = (unsigned char)*c < 128 ? (wchar_t)*c : L'?';
        }
        attr_t a = ln->cls == LOG_ERR ? colour(t, C_ERR) | A_BOLD
                 : ln->cls == LOG_ECHO ? colour(t, C_ECHO)
                 : ln->cls == LOG_INFO ? colour(t, C_INFO) : A_NORMAL;
        for (int k = nr - 1; k >= 0 && y > r.y; k--) {
            if (skip > 0) {
                skip--;
                continue;
            }
            size_t from = (size_t)k * (size_t)w;
            int len = from < n ? (int)(n - from < (size_t)w ? n - from : (size_t)w) : 0;
            attrset(a);
            mvaddnwstr(y, r.x + 1, ws + from, len);
            attrset(A_NORMAL);
            y--;
        }
        free(ws);
    }
}

/* ---- status and bottom ------------------------------------------------ */

static void draw_status(tui_state *t, rect r)
{
    fill(r.y, r.x, r.w, A_REVERSE);
    char buf[1024];
    const gs_session *s = t->s;
    if (t->running) {
        pthread_mutex_lock(&t->mu);
        double tt = t->prog_t, dur = t->prog_duration;
        size_t n = t->prog_n;
        pthread_mutex_unlock(&t->mu);
        snprintf(buf, sizeof buf, " running: %.3g of %.3g s simulated, %zu samples so far; Esc stops it (keeps them)",
                 tt, dur, n);
        put(r.y, r.x, r.w, buf, A_REVERSE | A_BOLD);
        return;
    }
    char run[256], spec[256], stale[512] = "";
    const signal_set *sg = session_last_run(s);
    if (!sg) {
        snprintf(run, sizeof run, "run: none");
    } else {
        int nst = 0;
        for (int i = 0; i < P_COUNT; i++)
            if (tui_param_stale(t, i)) {
                if (nst++ < 4) {
                    strncat(stale, " ", sizeof stale - strlen(stale) - 1);
                    strncat(stale, param_def_of(i)->name, sizeof stale - strlen(stale) - 1);
                }
            }
        if (nst > 4)
            strncat(stale, " ...", sizeof stale - strlen(stale) - 1);
        snprintf(run, sizeof run, "run: %s%s, %zu samples, %.4g .. %.4g s", nst ? "stale" : "current",
                 sg->partial ? " (partial)" : "", sg->n, sg->v[S_T][0], sg->v[S_T][sg->n - 1]);
        if (nst) {
            char tmp[600];
            snprintf(tmp, sizeof tmp, "  * changed since:%s", stale);
            str_copy(stale, tmp, sizeof stale);
        }
    }
    const view_meta *m = &s->views.spec_m;
    if (!m->valid)
        snprintf(spec, sizeof spec, "spectrum: none");
    else
        snprintf(spec, sizeof spec, "spectrum: %s, %s, %zu peaks", view_current(s, m) ? "current" : "of earlier signals",
                 m->signal, s->views.npeaks);
    snprintf(buf, sizeof buf, " %s | %s%s", run, spec, stale);
    put(r.y, r.x, r.w, buf, A_REVERSE);
}

static void draw_bottom(tui_state *t, rect r)
{
    if (t->ask == ASK_COMMAND || t->ask == ASK_SAVE || t->ask == ASK_LOAD) {
        const char *prompt = t->ask == ASK_COMMAND ? ":" : t->ask == ASK_SAVE ? "save to file: " : "load file: ";
        int pl = put(r.y, r.x, r.w, prompt, A_BOLD);
        int room = r.w - pl - 1;
        int start = t->edit.cur >= room ? t->edit.cur - room + 1 : 0;
        mvaddnwstr(r.y, r.x + pl, t->edit.buf + start, room);
        cursor_y = r.y;
        cursor_x = r.x + pl + t->edit.cur - start;
        return;
    }
    const char *hint = t->ask == ASK_VALUE ? " Enter applies the value (with set), Esc cancels"
                       : " r run  Esc stop  s spectrum  t time  : command  ? help  q quit  n signal  [ ] zoom"
                         "  f stft  p png  w save  l load  * = stale";
    put(r.y, r.x, r.w, hint, A_NORMAL);
}

static void draw_help(tui_state *t)
{
    int n = 0, namew = 4, helpw = 10;
    for (int i = 0; tui_keys[i].code; i++)
        if (tui_keys[i].name) {
            n++;
            int l = (int)strlen(tui_keys[i].name), h = (int)strlen(tui_keys[i].help);
            namew = l > namew ? l : namew;
            helpw = h > helpw ? h : helpw;
        }
    int w = namew + helpw + 5, h = n + 2;
    if (w > COLS)
        w = COLS;
    if (h > LINES)
        h = LINES;
    rect r = {(LINES - h) / 2, (COLS - w) / 2, h, w};
    for (int y = 0; y < h; y++)
        fill(r.y + y, r.x, w, A_NORMAL);
    frame(t, r, "keys (any key closes)", 1);
    int y = r.y + 1;
    for (int i = 0; tui_keys[i].code && y < r.y + h - 1; i++) {
        if (!tui_keys[i].name)
            continue;
        put(y, r.x + 2, namew, tui_keys[i].name, A_BOLD);
        put(y, r.x + 3 + namew, w - namew - 4, tui_keys[i].help, A_NORMAL);
        y++;
    }
}

void tui_draw(tui_state *t)
{
    erase();
    cursor_y = -1;
    layout L;
    layout_of(COLS, LINES, &L);
    if (!L.ok) {
        char msg[64];
        snprintf(msg, sizeof msg, "terminal too small (need %dx%d)", TUI_MIN_W, TUI_MIN_H);
        int len = (int)strlen(msg);
        put(LINES / 2, (COLS - len) / 2 > 0 ? (COLS - len) / 2 : 0, COLS, msg, A_BOLD);
        return;
    }
    draw_top(t, L.top);
    draw_plot(t, L.plot);
    draw_log(t, L.log);
    draw_status(t, L.status);
    draw_bottom(t, L.bottom);
    /* last, so that the value editor's cursor is where it types */
    draw_params(t, L.params);
    if (t->help)
        draw_help(t);
    if (t->ask != ASK_NONE && !t->help && cursor_y >= 0) {
        move(cursor_y, cursor_x);
        curs_set(1);
    } else {
        curs_set(0);
    }
}
