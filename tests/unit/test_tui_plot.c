/* test_tui_plot.c - the dashboard's renderer: where data, ticks and labels land. */
#include "check.h"
#include "gs.h"
#include "tui_plot.h"

#include <stdlib.h>


/* Does row r of the plot area hold any trace dot? */
static int row_has_trace(const tp_grid *g, const tp_plot *p, int r)
{
    for (int c = p->px; c < p->px + p->pw; c++) {
        int cls = g->cell[r * g->w + c].cls;
        if (cls == TP_TRACE || cls == TP_PEAK)
            return 1;
    }
    return 0;
}

static int col_has_trace(const tp_grid *g, const tp_plot *p, int c)
{
    for (int r = p->py; r < p->py + p->ph; r++) {
        int cls = g->cell[r * g->w + c].cls;
        if (cls == TP_TRACE || cls == TP_PEAK)
            return 1;
    }
    return 0;
}

static void sine_case(int w, int h, int utf8)
{
    size_t n = 20000;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; i++) {
        x[i] = i / 20000.0;
        y[i] = 3 * sin(2 * PI * 10 * x[i]);
    }
    tp_grid g;
    tp_grid_init(&g, w, h);
    tp_plot p = {.x = x, .y = y, .n = n, .x0 = 0, .x1 = 1, .y0 = NAN, .y1 = NAN,
                 .xunit = "s", .yunit = "m/s^2", .utf8 = utf8};
    tp_render(&g, &p);
    char what[128];
    snprintf(what, sizeof what, "sine %dx%d%s: the top row of the plot area holds the maxima", w, h,
             utf8 ? "" : " ascii");
    check_true(row_has_trace(&g, &p, p.py), what);
    snprintf(what, sizeof what, "sine %dx%d%s: the bottom row holds the minima", w, h, utf8 ? "" : " ascii");
    check_true(row_has_trace(&g, &p, p.py + p.ph - 1), what);
    snprintf(what, sizeof what, "sine %dx%d%s: y span is the data's, -3 .. 3", w, h, utf8 ? "" : " ascii");
    check_abs(p.yhi - p.ylo, 6, 1e-6, what);
    /* the maximum of the first period, at t = 0.025 s, is on the top row */
    int c = tp_col_of(&p, 0.025);
    int top = 0;
    for (int r = p.py; r < p.py + p.ph; r++)
        if (g.cell[r * g.w + c].cls == TP_TRACE) {
            top = r;
            break;
        }
    snprintf(what, sizeof what, "sine %dx%d%s: the first crest's column reaches the top row", w, h,
             utf8 ? "" : " ascii");
    check_int(top, p.py, what);
    /* every column of the plot area has trace (no gaps in the line) */
    int gaps = 0;
    for (int k = p.px; k < p.px + p.pw; k++)
        gaps += !col_has_trace(&g, &p, k);
    snprintf(what, sizeof what, "sine %dx%d%s: no column of the line is empty", w, h, utf8 ? "" : " ascii");
    check_int(gaps, 0, what);
    /* every glyph is a Braille cell in UTF-8, ASCII otherwise */
    int bad = 0;
    for (int i = 0; i < g.w * g.h; i++) {
        uint32_t ch = g.cell[i].ch;
        if (!utf8 && ch > 127)
            bad++;
        if (utf8 && g.cell[i].cls == TP_TRACE && (ch < 0x2800 || ch > 0x28ff))
            bad++;
    }
    snprintf(what, sizeof what, "sine %dx%d%s: glyphs are %s", w, h, utf8 ? "" : " ascii",
             utf8 ? "Braille for the trace" : "ASCII only");
    check_int(bad, 0, what);
    tp_grid_free(&g);
    free(x);
    free(y);
}

/* A spectrum of zeros with one spike: the spike's column only. */
static void spike_case(int utf8)
{
    size_t n = 4001;
    double *x = malloc(n * sizeof *x), *y = calloc(n, sizeof *y);
    for (size_t i = 0; i < n; i++)
        x[i] = 2.5 * i;
    y[992] = 0.4;       /* 2480 Hz */
    tp_grid g;
    tp_grid_init(&g, 100, 20);
    tp_plot p = {.x = x, .y = y, .n = n, .x0 = 0, .x1 = 10000, .y0 = NAN, .y1 = NAN, .stems = 1,
                 .xunit = "Hz", .yunit = "m/s^2", .utf8 = utf8};
    tp_render(&g, &p);
    /* the expected column, worked out from the layout: 2480 / 10000 of the dots */
    int dw = p.pw * p.dots_x;
    int expect = p.px + (int)(2480.0 / 10000 * dw) / p.dots_x;
    int above_base = -1, others = 0;
    for (int c = p.px; c < p.px + p.pw; c++) {
        /* a column with trace above the bottom row is a stem */
        int stem = 0;
        for (int r = p.py; r < p.py + p.ph - 1; r++)
            stem |= g.cell[r * g.w + c].cls == TP_TRACE || g.cell[r * g.w + c].cls == TP_PEAK;
        if (stem && above_base < 0)
            above_base = c;
        else if (stem)
            others++;
    }
    check_int(above_base, expect, utf8 ? "spike: its stem is in the column of 2480 Hz"
                                       : "spike ascii: its stem is in the column of 2480 Hz");
    check_int(others, 0, utf8 ? "spike: no other column rises" : "spike ascii: no other column rises");
    check_int(tp_row_of(&p, 0.4) <= p.py + 1, 1,
              utf8 ? "spike: it reaches the top of the area" : "spike ascii: it reaches the top");
    tp_grid_free(&g);
    free(x);
    free(y);
}

/* Tick labels inside the pane, in order, never touching. */
static void ticks_case(int w, int h)
{
    size_t n = 1000;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    for (size_t i = 0; i < n; i++) {
        x[i] = 0.1 + 0.4 * i / (n - 1);
        y[i] = 1e-6 * cos(40 * x[i]);
    }
    tp_grid g;
    tp_grid_init(&g, w, h);
    tp_plot p = {.x = x, .y = y, .n = n, .x0 = 0.1, .x1 = 0.5, .y0 = NAN, .y1 = NAN,
                 .xunit = "s", .yunit = "m", .utf8 = 1};
    tp_render(&g, &p);
    int row = p.py + p.ph + 1, labels = 0, touching = 0, in_order = 1;
    double prev = -1;
    for (int c = 0; c < g.w; c++) {
        const tp_cell *cl = &g.cell[row * g.w + c];
        if (cl->cls == TP_TICK && (c == 0 || g.cell[row * g.w + c - 1].cls != TP_TICK)) {
            char buf[32];
            int k = 0;
            while (c + k < g.w && g.cell[row * g.w + c + k].cls == TP_TICK && k < 31) {
                buf[k] = (char)g.cell[row * g.w + c + k].ch;
                k++;
            }
            buf[k] = '\0';
            double v = atof(buf);
            if (v <= prev)
                in_order = 0;
            prev = v;
            labels++;
            if (c + k < g.w && g.cell[row * g.w + c + k].cls != TP_BLANK &&
                g.cell[row * g.w + c + k].ch != ' ')
                touching++;
        }
    }
    char what[128];
    snprintf(what, sizeof what, "ticks %dx%d: at least 3 x labels", w, h);
    check_true(labels >= 3, what);
    snprintf(what, sizeof what, "ticks %dx%d: x labels ascend", w, h);
    check_true(in_order, what);
    snprintf(what, sizeof what, "ticks %dx%d: no x label touches the next", w, h);
    check_int(touching, 0, what);
    /* y labels: each left of the axis, inside the grid, distinct rows */
    int ylabels = 0;
    for (int r = p.py; r < p.py + p.ph; r++)
        if (g.cell[r * g.w + p.px - 1].ch == 0x2524)
            ylabels++;
    snprintf(what, sizeof what, "ticks %dx%d: at least 2 y ticks on the axis", w, h);
    check_true(ylabels >= 2, what);
    tp_grid_free(&g);
    free(x);
    free(y);
}

/* Peaks close together: every placed label has its own cells. */
static void labels_case(void)
{
    size_t n = 2001;
    double *x = malloc(n * sizeof *x), *y = calloc(n, sizeof *y);
    for (size_t i = 0; i < n; i++)
        x[i] = 2.5 * i;
    tp_mark m[6];
    const char *names[6] = {"4fm1=12fm2", "13fm2", "14fm2", "4fm2", "3fm1=9fm2", "11fm2"};
    size_t at[6] = {992, 1074, 1157, 330, 744, 909};
    double v[6] = {0.39, 0.22, 0.16, 0.13, 0.127, 0.123};
    for (int i = 0; i < 6; i++) {
        y[at[i]] = v[i];
        m[i] = (tp_mark){x[at[i]], v[i], names[i]};
    }
    tp_grid g;
    tp_grid_init(&g, 60, 14);
    tp_plot p = {.x = x, .y = y, .n = n, .x0 = 0, .x1 = 5000, .y0 = NAN, .y1 = NAN, .stems = 1,
                 .xunit = "Hz", .yunit = "m/s^2", .marks = m, .nmarks = 6, .utf8 = 1};
    tp_render(&g, &p);
    /* count the label cells written: a placed label is whole, so their
     * total equals the lengths of the names placed (none overwrote another) */
    int cells = 0;
    for (int i = 0; i < g.w * g.h; i++)
        cells += g.cell[i].cls == TP_LABEL;
    int found = 0, total = 0;
    for (int i = 0; i < 6; i++) {
        int len = (int)strlen(names[i]);
        for (int r = 0; r < g.h; r++)
            for (int c = 0; c + len <= g.w; c++) {
                int k = 0;
                while (k < len && g.cell[r * g.w + c + k].cls == TP_LABEL &&
                       g.cell[r * g.w + c + k].ch == (unsigned char)names[i][k])
                    k++;
                if (k == len && (c + len == g.w || g.cell[r * g.w + c + len].cls != TP_LABEL) &&
                    (c == 0 || g.cell[r * g.w + c - 1].cls != TP_LABEL)) {
                    found++;
                    total += len;
                }
            }
    }
    check_true(p.labels_placed >= 4, "labels: at least 4 of 6 close peaks are labelled at 60x14");
    check_int(found, p.labels_placed, "labels: each placed label reads whole on the screen");
    check_int(cells, total, "labels: no label cell is shared or overwritten");
    /* the strongest one sits beside its stem, on its row */
    int r0 = tp_row_of(&p, 0.39), c0 = tp_col_of(&p, x[992]);
    check_int(g.cell[r0 * g.w + c0 + 1].ch, '4', "labels: the strongest is right of its stem, on its row");
    tp_grid_free(&g);
    free(x);
    free(y);
}

static void tick_format_case(void)
{
    char b[32];
    tp_tick_format(0.25, 0.05, 0.4, b, sizeof b);
    check_str(b, "0.25", "tick format: 0.25 with a step of 0.05");
    tp_tick_format(2000, 1000, 10000, b, sizeof b);
    check_str(b, "2000", "tick format: 2000 with a step of 1000");
    tp_tick_format(2.5e-6, 5e-7, 3e-6, b, sizeof b);
    check_str(b, "2.5e-06", "tick format: micro values in exponent form");
    double t[16], st;
    int n = tp_ticks(0, 10000, 5, t, &st);
    check_int(n, 6, "ticks: 0 .. 10000 in at most 5 steps gives 6 ticks");
    check_abs(st, 2000, 0, "ticks: their step is 2000");
}

void test_tui_plot(void)
{
    sine_case(200, 40, 1);
    sine_case(60, 12, 1);
    sine_case(80, 14, 0);
    spike_case(1);
    spike_case(0);
    ticks_case(80, 12);
    ticks_case(200, 40);
    labels_case();
    tick_format_case();
}
