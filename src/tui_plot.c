/* tui_plot.c - see tui_plot.h */
#include "tui_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int tp_grid_init(tp_grid *g, int w, int h)
{
    g->w = w > 0 ? w : 0;
    g->h = h > 0 ? h : 0;
    g->cell = calloc((size_t)g->w * (size_t)g->h + 1, sizeof *g->cell);
    return g->cell ? 0 : -1;
}

void tp_grid_free(tp_grid *g)
{
    free(g->cell);
    g->cell = NULL;
    g->w = g->h = 0;
}

static void put(tp_grid *g, int row, int col, uint32_t ch, int cls)
{
    if (row < 0 || col < 0 || row >= g->h || col >= g->w)
        return;
    g->cell[row * g->w + col] = (tp_cell){ch, (unsigned char)cls};
}

static void put_text(tp_grid *g, int row, int col, const char *s, int cls)
{
    for (; *s; s++, col++)
        put(g, row, col, (unsigned char)*s, cls);
}

/* ---- ticks ----------------------------------------------------------- */

int tp_ticks(double lo, double hi, int max, double *out, double *step)
{
    if (max < 1 || !(hi > lo) || !isfinite(lo) || !isfinite(hi)) {
        *step = 1;
        return 0;
    }
    double raw = (hi - lo) / max, p = pow(10, floor(log10(raw))), st = 10 * p;
    static const double mult[] = {1, 2, 2.5, 5, 10};
    for (int i = 0; i < 5; i++)
        if (mult[i] * p >= raw) {
            st = mult[i] * p;
            break;
        }
    int n = 0;
    for (double v = ceil(lo / st - 1e-9) * st; v <= hi + st * 1e-9 && n < max + 1; v += st) {
        out[n++] = fabs(v) < st * 1e-9 ? 0 : v;
    }
    *step = st;
    return n;
}

void tp_tick_format(double v, double step, double mag, char *buf, size_t n)
{
    if (mag >= 1e5 || (mag > 0 && mag < 1e-3)) {
        /* many digits either way: mantissa and exponent, as few as the step needs */
        int digits = (int)ceil(log10(mag / step)) + 1;
        if (digits < 1)
            digits = 1;
        if (digits > 6)
            digits = 6;
        snprintf(buf, n, "%.*g", digits, v);
        return;
    }
    int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
    if (fabs(step * pow(10, dec) - round(step * pow(10, dec))) > 1e-6)
        dec++;      /* 2.5 steps need one more */
    snprintf(buf, n, "%.*f", dec, v);
}

/* ---- mapping --------------------------------------------------------- */

static int dot_col(const tp_plot *p, double x)
{
    int dw = p->pw * p->dots_x;
    int c = (int)floor((x - p->x0) / (p->x1 - p->x0) * dw);
    return c < 0 ? 0 : c >= dw ? dw - 1 : c;
}

/* dots counted from the bottom */
static int dot_row(const tp_plot *p, double y)
{
    int dh = p->ph * p->dots_y;
    if (!(p->yhi > p->ylo))
        return 0;
    int r = (int)lround((y - p->ylo) / (p->yhi - p->ylo) * (dh - 1));
    return r < 0 ? 0 : r >= dh ? dh - 1 : r;
}

int tp_col_of(const tp_plot *p, double x)
{
    return p->px + dot_col(p, x) / p->dots_x;
}

int tp_row_of(const tp_plot *p, double y)
{
    return p->py + p->ph - 1 - dot_row(p, y) / p->dots_y;
}

/* ---- the picture ----------------------------------------------------- */

static size_t first_at_or_after(const double *x, size_t n, double v)
{
    size_t lo = 0, hi = n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (x[mid] < v)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

static void y_span(tp_plot *p, size_t i0, size_t i1)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = i0; i < i1; i++)
        if (isfinite(p->y[i])) {
            lo = fmin(lo, p->y[i]);
            hi = fmax(hi, p->y[i]);
        }
    if (!isfinite(lo)) {
        lo = 0;
        hi = 1;
    }
    if (p->stems && lo > 0)
        lo = 0;
    if (p->stems)
        hi += 0.05 * (hi - lo);     /* room above the strongest peak for its label */
    if (!isnan(p->y0))
        lo = p->y0;
    if (!isnan(p->y1))
        hi = p->y1;
    if (!(hi > lo)) {
        double d = fabs(lo) > 0 ? 0.1 * fabs(lo) : 1;
        lo -= d;
        hi += d;
    }
    p->ylo = lo;
    p->yhi = hi;
}

/* Set the dots of column c between dot rows a and b (from the bottom). */
static void dots_segment(unsigned char *bits, int dw, int dh, int c, int a, int b)
{
    if (a > b) {
        int t = a;
        a = b;
        b = t;
    }
    for (int r = a; r <= b; r++)
        if (r >= 0 && r < dh)
            bits[(size_t)(dh - 1 - r) * dw + c] = 1;
}

static uint32_t cell_glyph(const unsigned char *bits, int dw, int row, int col, const tp_plot *p)
{
    if (p->utf8) {
        static const unsigned char bit[2][4] = {{0x01, 0x02, 0x04, 0x40}, {0x08, 0x10, 0x20, 0x80}};
        unsigned v = 0;
        for (int dx = 0; dx < 2; dx++)
            for (int dy = 0; dy < 4; dy++)
                if (bits[(size_t)(row * 4 + dy) * dw + col * 2 + dx])
                    v |= bit[dx][dy];
        return v ? 0x2800 + v : ' ';
    }
    int top = bits[(size_t)(row * 2) * dw + col], bottom = bits[(size_t)(row * 2 + 1) * dw + col];
    return top && bottom ? '|' : top ? '\'' : bottom ? '.' : ' ';
}

/* Free cells for a label: inside the plot area, no other label within one
 * cell on its row, and (when strict) no trace either. */
static int label_fits(const tp_grid *g, const tp_plot *p, int row, int col, int len, int strict)
{
    if (row < p->py || row >= p->py + p->ph || col < p->px || col + len > p->px + p->pw)
        return 0;
    for (int c = col - 1; c <= col + len; c++) {
        if (c < 0 || c >= g->w)
            continue;
        const tp_cell *cl = &g->cell[row * g->w + c];
        if (cl->cls == TP_LABEL)
            return 0;
        if (cl->cls == TP_PEAK && c >= col && c < col + len)
            return 0;
        if (strict && c >= col && c < col + len && cl->ch != ' ' && cl->ch != 0)
            return 0;
    }
    return 1;
}

static void place_label(tp_grid *g, tp_plot *p, int row, int col, const char *label)
{
    char text[96];
    snprintf(text, sizeof text, "%s", label);
    for (int attempt = 0; attempt < 2; attempt++) {
        if (attempt == 1) {
            /* "4fm1=12fm2=..." may not fit whole: its first name does */
            char *eq = strchr(text, '=');
            if (!eq)
                return;
            *eq = '\0';
        }
        int len = (int)strlen(text);
        for (int strict = 1; strict >= 0; strict--)
            for (int d = 0; d <= p->ph; d++) {
                int rows[2] = {row - d, row + d};
                for (int k = 0; k < (d ? 2 : 1); k++) {
                    int r = rows[k];
                    int cols[2] = {col + 1, col - len};
                    for (int j = 0; j < 2; j++)
                        if (label_fits(g, p, r, cols[j], len, strict)) {
                            put_text(g, r, cols[j], text, TP_LABEL);
                            p->labels_placed++;
                            return;
                        }
                }
            }
    }
}

void tp_render(tp_grid *g, tp_plot *p)
{
    for (int i = 0; i < g->w * g->h; i++)
        g->cell[i] = (tp_cell){' ', TP_BLANK};
    p->labels_placed = 0;
    p->dots_x = p->utf8 ? 2 : 1;
    p->dots_y = p->utf8 ? 4 : 2;
    if (g->w < 12 || g->h < 5 || !(p->x1 > p->x0))
        return;

    size_t i0 = p->n ? first_at_or_after(p->x, p->n, p->x0) : 0;
    size_t i1 = p->n ? first_at_or_after(p->x, p->n, nextafter(p->x1, INFINITY)) : 0;
    y_span(p, i0, i1);

    /* the y ticks decide the left margin */
    p->ph = g->h - 3;
    p->py = 1;
    double yt[32], ystep;
    int maxyt = p->ph / 2 + 1;
    if (maxyt > 30)
        maxyt = 30;
    int nyt = tp_ticks(p->ylo, p->yhi, maxyt, yt, &ystep);
    double ymag = fmax(fabs(p->ylo), fabs(p->yhi));
    char ylab[32][24];
    int lw = 1;
    for (int i = 0; i < nyt; i++) {
        tp_tick_format(yt[i], ystep, ymag, ylab[i], sizeof ylab[i]);
        int l = (int)strlen(ylab[i]);
        if (l > lw)
            lw = l;
    }
    if (lw > g->w / 3)
        lw = g->w / 3;
    int ax = lw + 1;
    p->px = ax + 1;
    p->pw = g->w - p->px - 1;
    if (p->pw < 4)
        return;

    uint32_t vline = p->utf8 ? 0x2502 : '|', hline = p->utf8 ? 0x2500 : '-';
    uint32_t ytick = p->utf8 ? 0x2524 : '+', xtick = p->utf8 ? 0x252c : '+';
    uint32_t corner = p->utf8 ? 0x2514 : '+';
    int axis_row = p->py + p->ph;
    for (int r = p->py; r < axis_row; r++)
        put(g, r, ax, vline, TP_AXIS);
    put(g, axis_row, ax, corner, TP_AXIS);
    for (int c = ax + 1; c < g->w; c++)
        put(g, axis_row, c, hline, TP_AXIS);
    int last_row = -1;
    for (int i = 0; i < nyt; i++) {
        int r = tp_row_of(p, yt[i]);
        if (r == last_row)
            continue;
        last_row = r;
        put(g, r, ax, ytick, TP_AXIS);
        int l = (int)strlen(ylab[i]);
        put_text(g, r, lw - (l < lw ? l : lw), l <= lw ? ylab[i] : ylab[i] + (l - lw), TP_TICK);
    }
    if (p->yunit && *p->yunit)
        put_text(g, 0, 0, p->yunit, TP_UNIT);

    /* x ticks: as many as their labels leave room for */
    const char *xu = p->xunit ? p->xunit : "";
    int ulen = (int)strlen(xu);
    double xt[64], xstep;
    double xmag = fmax(fabs(p->x0), fabs(p->x1));
    char probe[32];
    double dummy;
    int nprobe = tp_ticks(p->x0, p->x1, 8, xt, &dummy);
    int maxw = 1;
    for (int i = 0; i < nprobe; i++) {
        tp_tick_format(xt[i], dummy, xmag, probe, sizeof probe);
        if ((int)strlen(probe) > maxw)
            maxw = (int)strlen(probe);
    }
    int maxxt = p->pw / (maxw + 3);
    if (maxxt > 60)
        maxxt = 60;
    int nxt = tp_ticks(p->x0, p->x1, maxxt < 1 ? 1 : maxxt, xt, &xstep);
    int label_row = axis_row + 1, free_from = 0, unit_at = g->w - ulen;
    for (int i = 0; i < nxt; i++) {
        char lab[32];
        tp_tick_format(xt[i], xstep, xmag, lab, sizeof lab);
        int c = tp_col_of(p, xt[i]), l = (int)strlen(lab);
        int start = c - l / 2;
        if (start < 0)
            start = 0;
        if (start + l > g->w)
            start = g->w - l;
        if (start < free_from || start + l >= unit_at - 1)
            continue;
        put(g, axis_row, c, xtick, TP_AXIS);
        put_text(g, label_row, start, lab, TP_TICK);
        free_from = start + l + 1;
    }
    if (ulen && ulen < g->w)
        put_text(g, label_row, unit_at, xu, TP_UNIT);

    /* the trace: min and max per dot column, joined to the neighbours */
    int dw = p->pw * p->dots_x, dh = p->ph * p->dots_y;
    unsigned char *bits = calloc((size_t)dw * dh, 1);
    int *lo = malloc(sizeof *lo * dw), *hi = malloc(sizeof *hi * dw), *last = malloc(sizeof *last * dw);
    if (!bits || !lo || !hi || !last) {
        free(bits);
        free(lo);
        free(hi);
        free(last);
        return;
    }
    for (int c = 0; c < dw; c++)
        lo[c] = -1;
    int prev_c = -1, prev_r = 0;
    for (size_t i = i0; i < i1; i++) {
        if (!isfinite(p->y[i]))
            continue;
        int c = dot_col(p, p->x[i]), r = dot_row(p, p->y[i]);
        if (lo[c] < 0) {
            lo[c] = hi[c] = r;
        } else {
            if (r < lo[c])
                lo[c] = r;
            if (r > hi[c])
                hi[c] = r;
        }
        last[c] = r;
        /* columns between two samples far apart (zoomed in) take the line between them */
        if (!p->stems && prev_c >= 0 && c > prev_c + 1)
            for (int k = prev_c + 1; k < c; k++) {
                int rk = prev_r + (int)lround((double)(r - prev_r) * (k - prev_c) / (c - prev_c));
                lo[k] = hi[k] = last[k] = rk;
            }
        prev_c = c;
        prev_r = r;
    }
    int base = dot_row(p, p->ylo);
    int prev = -1;
    for (int c = 0; c < dw; c++) {
        if (lo[c] < 0) {
            prev = -1;
            continue;
        }
        if (p->stems) {
            dots_segment(bits, dw, dh, c, base, hi[c]);
        } else {
            /* from where the previous column ended, so the line has no gaps */
            int a = lo[c], b = hi[c];
            if (prev >= 0 && last[prev] < a)
                a = last[prev];
            if (prev >= 0 && last[prev] > b)
                b = last[prev];
            dots_segment(bits, dw, dh, c, a, b);
        }
        prev = c;
    }
    for (int r = 0; r < p->ph; r++)
        for (int c = 0; c < p->pw; c++) {
            uint32_t ch = cell_glyph(bits, dw, r, c, p);
            if (ch != ' ')
                put(g, p->py + r, p->px + c, ch, TP_TRACE);
        }
    free(bits);
    free(lo);
    free(hi);
    free(last);

    /* peaks: their cells marked, their labels beside them, strongest first */
    for (int m = 0; m < p->nmarks; m++) {
        const tp_mark *mk = &p->marks[m];
        if (mk->x < p->x0 || mk->x > p->x1)
            continue;
        int c = tp_col_of(p, mk->x), r = tp_row_of(p, mk->y);
        tp_cell *cl = &g->cell[r * g->w + c];
        if (cl->cls == TP_TRACE)
            cl->cls = TP_PEAK;
    }
    for (int m = 0; m < p->nmarks; m++) {
        const tp_mark *mk = &p->marks[m];
        if (mk->x < p->x0 || mk->x > p->x1 || !mk->label || !mk->label[0])
            continue;
        place_label(g, p, tp_row_of(p, mk->y), tp_col_of(p, mk->x), mk->label);
    }
}
