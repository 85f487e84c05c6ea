/* tui_plot.h - the dashboard's plot renderer: data and a size in, a grid
 * of character cells out, with axes, ticks, units and peak labels.
 *
 * It knows nothing of curses (the dashboard copies the grid to the screen,
 * the unit tests read it directly) and nothing of signals or spectra: it
 * draws y against ascending x.  Each cell is a Braille pattern (U+2800
 * block, 2 x 4 dots) when the terminal takes UTF-8, or one of ". ' |"
 * (1 x 2 dots) when it does not.  Every dot column holds the minimum and
 * the maximum of the samples that fall in it, so no peak is lost however
 * many samples share a column. */
#ifndef TUI_PLOT_H
#define TUI_PLOT_H

#include <stddef.h>
#include <stdint.h>

/* What a cell shows, for the colours. */
enum tp_class { TP_BLANK, TP_AXIS, TP_TICK, TP_TRACE, TP_PEAK, TP_LABEL, TP_UNIT };

typedef struct tp_cell {
    uint32_t ch;            /* a Unicode code point (ASCII only when !utf8) */
    unsigned char cls;      /* enum tp_class */
} tp_cell;

typedef struct tp_grid {
    int w, h;
    tp_cell *cell;          /* h rows of w */
} tp_grid;

typedef struct tp_mark {
    double x, y;
    const char *label;      /* "" or NULL: a marker without a label */
} tp_mark;

typedef struct tp_plot {
    /* what to draw */
    const double *x, *y;    /* n samples, x ascending */
    size_t n;
    double x0, x1;          /* the x span shown, x0 < x1 */
    double y0, y1;          /* the y span; NAN: the visible data's */
    int stems;              /* draw each column from the bottom of the y span
                               up to its maximum (a spectrum), not a line */
    const char *xunit, *yunit;
    const tp_mark *marks;   /* strongest first: they get the best places */
    int nmarks;
    int utf8;
    /* where it went (filled by tp_render) */
    int px, py, pw, ph;     /* the plot area, in cells */
    int dots_x, dots_y;     /* dots per cell */
    double ylo, yhi;        /* the y span drawn */
    int labels_placed;
} tp_plot;

int tp_grid_init(tp_grid *g, int w, int h);
void tp_grid_free(tp_grid *g);

/* Draw p into g (cleared first).  A grid smaller than 12 x 5 stays blank. */
void tp_render(tp_grid *g, tp_plot *p);

/* Round tick values in [lo, hi], at most max of them, 1-2-5 spaced.
 * Returns their count and the step in *step. */
int tp_ticks(double lo, double hi, int max, double *out, double *step);
/* A tick value as text, with the decimals its step needs. */
void tp_tick_format(double v, double step, double mag, char *buf, size_t n);

/* The cell column of x and the cell row of y in the plot area (after
 * tp_render), as the renderer places them. */
int tp_col_of(const tp_plot *p, double x);
int tp_row_of(const tp_plot *p, double y);

#endif
