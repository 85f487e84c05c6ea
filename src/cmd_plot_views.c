/* cmd_plot_views.c - the pictures of the analysis views' colour maps
 * (stft, rpmmap, ordermap) and the waterfall, and the computed stiffness
 * and Campbell diagrams (the spectra are in cmd_plot_spectra.c; see
 * cmd_plot.c for the job they draw in, its labels and its layout report). */
#define _POSIX_C_SOURCE 200809L
#include "plot_job.h"
#include "view_ops.h"
#include "strutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RPMMAP_ORDER_MAX 10000.0    /* as teeth= (10000): a mesh order of the pinion shaft and beyond */

int plot_axis_range(plot_job *j, const double *axis, size_t n, const char *unit, size_t *k0, size_t *k1)
{
    double a = isnan(j->from) ? axis[0] : j->from, b = isnan(j->to) ? axis[n - 1] : j->to;
    *k0 = 0;
    *k1 = n;
    while (*k0 < n && axis[*k0] < a)
        (*k0)++;
    while (*k1 > *k0 && axis[*k1 - 1] > b)
        (*k1)--;
    if (*k1 < *k0 + 2)
        return plot_fail(j, "plot %s: %s= and %s= hold fewer than 2 bins of %.6g .. %.6g %s", j->kind,
                         range_option(j->range, 0), range_option(j->range, 1), axis[0], axis[n - 1], unit);
    return GS_OK;
}

/* ---- colour maps ------------------------------------------------------------------ */

/* A map onto an even grid of at most `cols` columns in x, each the frame
 * nearest in x (none within half a frame spacing: NaN, shown blank), in
 * the display's values, row-major in y for gnuplot's binary array. */
static double *regrid(const tf_map *m, size_t cols, size_t j0, size_t j1, double x0, double x1, int db,
                      double ref, spectrum_scale scale, size_t *nx_out, double *vmax)
{
    size_t nx = m->nx < cols ? m->nx : cols, ny = j1 - j0;
    if (nx < 2)
        nx = 2;
    double *g = malloc(nx * ny * sizeof *g);
    if (!g)
        return NULL;
    /* the widest gap between neighbouring frames decides what is "none" */
    double gap = 0;
    for (size_t i = 1; i < m->nx; i++)
        gap = fmax(gap, fabs(m->x[i] - m->x[i - 1]));
    double spacing = (x1 - x0) / (double)(nx - 1);
    *vmax = -INFINITY;
    size_t best = 0;
    for (size_t c = 0; c < nx; c++) {
        double x = x0 + spacing * (double)c;
        double d = INFINITY;
        for (size_t i = 0; i < m->nx; i++)
            if (fabs(m->x[i] - x) < d) {
                d = fabs(m->x[i] - x);
                best = i;
            }
        int none = d > fmax(0.5 * spacing, 0.75 * gap);
        for (size_t r = 0; r < ny; r++) {
            double v = none ? NAN : display_value(m->v[best * m->ny + j0 + r], scale, db, ref);
            g[r * nx + c] = v;
            if (isfinite(v) && v > *vmax)
                *vmax = v;
        }
    }
    /* no NaN for gnuplot (it warns, and a warning fails the plot): what
     * has no value (no frame near, log of 0) shows as the bottom of the
     * colour range */
    double vmin = INFINITY;
    for (size_t i = 0; i < nx * ny; i++)
        if (isfinite(g[i]) && g[i] < vmin)
            vmin = g[i];
    double floor_v = db ? *vmax - 80 : (isfinite(vmin) ? vmin : 0);
    for (size_t i = 0; i < nx * ny; i++)
        if (!isfinite(g[i]) || (db && g[i] < floor_v))
            g[i] = floor_v;
    if (!isfinite(*vmax))
        *vmax = floor_v + 1;
    *nx_out = nx;
    return g;
}

static int plot_map(plot_job *j, const view_meta *m, const tf_map *map, const char *what, const char *xlabel,
                    const char *ylabel, const char *yunit, const double *lines, int nlines,
                    const char *const *line_names)
{
    gs_session *s = j->ctx->session;
    int db = j->db_given ? j->db : 1;     /* colour maps read best in dB */
    double xlo = INFINITY, xhi = -INFINITY;
    for (size_t i = 0; i < map->nx; i++) {
        xlo = fmin(xlo, map->x[i]);
        xhi = fmax(xhi, map->x[i]);
    }
    if (!isnan(j->from))
        xlo = fmax(xlo, j->from);
    if (!isnan(j->to))
        xhi = fmin(xhi, j->to);
    if (!(xhi > xlo))
        return plot_fail(j, "plot %s: %s= and %s= leave nothing of the map", j->kind, range_option(j->range, 0),
                         range_option(j->range, 1));
    size_t nx, ny = map->ny;
    double vmax;
    double *g = regrid(map, (size_t)j->width, 0, ny, xlo, xhi, db, m->ref, map->opts.scale, &nx, &vmax);
    if (!g)
        return plot_fail(j, "plot %s: out of memory", j->kind);
    char head[256], title[600], unit[96], cb[160];
    plot_title_head(s, m, head, sizeof head);
    value_unit(unit, sizeof unit, m->unit, map->opts.scale, db, m->ref, yunit);
    snprintf(title, sizeof title, "%s | %s of %s, %s window, frames of %zu, bins %.4g %s", head, what,
             m->signal, window_name(map->opts.window), map->nfft, map->df, yunit);
    snprintf(cb, sizeof cb, "%s [%s]", map->opts.scale == SCALE_PEAK ? "amplitude (peak)"
             : map->opts.scale == SCALE_RMS ? "amplitude (rms)" : map->opts.scale == SCALE_POWER ? "power"
             : "psd", unit);
    double dx = (xhi - xlo) / (double)(nx - 1), dy = map->y[1] - map->y[0];
    int rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", xlabel);
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", ylabel);
    if (rc == GS_OK)
        rc = plot_set_text(j, "cblabel", cb);
    /* clear of the colour bar's tic labels (a minus sign and 3 digits), in
     * a margin made for it; a small picture keeps gnuplot's own margin */
    if (rc == GS_OK && j->width >= 500)
        rc = plot_gp(j, "set cblabel offset 1.5,0\nset rmargin 15\n");
    if (rc == GS_OK)
        rc = plot_gp(j, "set palette defined (0 '#000004', 1 '#3b0f70', 2 '#8c2981', 3 '#de4968', 4 '#fe9f6d', "
                "5 '#fcfdbf')\nset palette maxcolors 48\nset xrange [%.12g:%.12g]\nset yrange [%.12g:%.12g]\nunset grid\n"
                "set tics out\n", xlo - 0.5 * dx, xhi + 0.5 * dx, map->y[0], map->y[ny - 1]);
    if (rc == GS_OK)
        rc = db ? plot_gp(j, "set cbrange [%.12g:%.12g]\n", vmax - 80, vmax) : plot_gp(j, "set cbrange [*:*]\n");
    for (int i = 0; i < nlines && rc == GS_OK; i++) {
        /* order lines: frequency = order x rpm / 60 */
        double y0 = lines[i] * xlo / 60, y1 = lines[i] * xhi / 60;
        char q[128];
        if (plot_quote(j, q, sizeof q, line_names[i]) != GS_OK) {
            rc = GS_ERR;
            break;
        }
        double xl = xlo + 0.93 * (xhi - xlo), yl = lines[i] * xl / 60;
        rc = plot_gp(j, "set arrow %d from %.12g,%.12g to %.12g,%.12g nohead front lc rgb '#ffffff' dt 2 lw 1\n"
                "set label %d %s at %.12g,%.12g right front tc rgb '#ffffff' offset 0,0.8 noenhanced\n", i + 1,
                xlo, y0, xhi, y1, i + 1, q, xl, yl);
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "plot '-' binary array=(%zu,%zu) format='%%float64' origin=(%.12g,%.12g) dx=%.12g dy=%.12g "
                "using 1 with image notitle\n", nx, ny, xlo, map->y[0], dx, dy);
    if (rc == GS_OK)
        rc = plot_send_doubles(j, g, nx * ny);
    free(g);
    return rc;
}

/* A tic step of 1, 2 or 5 times a power of ten giving about n tics. */
static double plot_nice_step(double span, int n)
{
    if (!(span > 0))
        return 1;
    double raw = span / n, p = pow(10, floor(log10(raw))), f = raw / p;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

/* ---- waterfall ------------------------------------------------------------------------ */

int plot_kind_waterfall(plot_job *j)
{
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    gs_session *s = j->ctx->session;
    const analysis_views *v = &s->views;
    const view_meta *m = &v->wf_m;
    const tf_map *w = &v->wf;
    int db = j->db_given ? j->db : m->db;
    size_t k0, k1;
    if (plot_axis_range(j, w->y, w->ny, freq_unit(m), &k0, &k1) != GS_OK)
        return GS_ERR;
    /* hidden lines need a grid: every slice on the same columns, each the
     * maximum of its bins (at most 400 per slice) */
    size_t n = k1 - k0, pts = n < 400 ? n : 400;
    double top = -INFINITY;
    for (size_t i = 0; i < w->nx; i++)
        for (size_t k = k0; k < k1; k++) {
            double val = display_value(w->v[i * w->ny + k], w->opts.scale, db, m->ref);
            if (isfinite(val) && val > top)
                top = val;
        }
    double zlo = db ? top - 80 : 0, ztop = isfinite(top) ? top + (db ? 5 : 0.05 * fabs(top)) : 1;
    if (!isfinite(zlo))
        zlo = 0;
    /* each slice a filled fence from the floor up to its spectrum, the
     * maximum of its bins in each of at most 400 columns; pm3d depth
     * ordering draws the far fences first, so that nearer ones hide them */
    int rc = plot_gp(j, "$wf << EOD\n");
    for (size_t i = 0; i < w->nx && rc == GS_OK; i++) {
        for (size_t c = 0; c < pts && rc == GS_OK; c++) {
            size_t lo = k0 + n * c / pts, hi = k0 + n * (c + 1) / pts, best = lo;
            for (size_t k = lo; k < hi; k++)
                if (w->v[i * w->ny + k] > w->v[i * w->ny + best])
                    best = k;
            double val = display_value(w->v[i * w->ny + best], w->opts.scale, db, m->ref);
            rc = plot_gp(j, "%.9g %.9g %.9g\n", w->y[k0 + n * c / pts], w->x[i],
                         isfinite(val) && val > zlo ? val : zlo);
        }
        if (rc == GS_OK)
            rc = plot_gp(j, "\n");
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "EOD\n");
    char head[256], title[600], unit[96], zl[160];
    plot_title_head(s, m, head, sizeof head);
    value_unit(unit, sizeof unit, m->unit, w->opts.scale, db, m->ref, freq_unit(m));
    snprintf(title, sizeof title, "%s | waterfall of %s, %zu slices of %zu, %s window", head, m->signal, w->nx,
             w->nfft, window_name(w->opts.window));
    snprintf(zl, sizeof zl, "%s [%s]", w->opts.scale == SCALE_PEAK ? "amplitude" : "value", unit);
    char xl[64];
    snprintf(xl, sizeof xl, "frequency [%s]", freq_unit(m));
    if (rc == GS_OK)
        rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", xl);
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", v->wf_rpm ? "speed [rpm]" : "time [s]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "zlabel", zl);
    /* about five tics an axis, the labels pushed off the corner where the
     * frequency and the time axes meet */
    double f0 = w->y[k0], f1 = w->y[k1 - 1], y0 = fmin(w->x[0], w->x[w->nx - 1]);
    double y1 = fmax(w->x[0], w->x[w->nx - 1]);
    {
        /* the data went as %.9g: ranges a little wider keep every slice in */
        double py = y1 > y0 ? 0.02 * (y1 - y0) : 1e-6 * fabs(y0) + 1e-9;
        y0 -= py, y1 += py;
        f0 -= 1e-7 * (f1 - f0), f1 += 1e-7 * (f1 - f0);
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "set view 62,28\nset xyplane 0\nset zlabel rotate parallel\nset grid\n"
                     "set xrange [%.12g:%.12g]\nset yrange [%.12g:%.12g]\nset zrange [%.12g:%.12g]\n"
                     "set xtics %.12g offset 0,-0.6\nset ytics %.12g offset 1.5,-0.3\nset ztics %.12g\n"
                     "set xlabel offset 0,-1.2\nset ylabel offset 3,-0.5\nset format z '%%.4g'\n"
                     "set style fill solid 1.0 noborder\n",
                     f0, f1, y0, y1, zlo, ztop, plot_nice_step(f1 - f0, 5), plot_nice_step(y1 - y0, 4),
                     plot_nice_step(ztop - zlo, 5));
    /* painter's order: from the farthest slice (the view looks from low
     * y) to the nearest, each a white fence then its line, so that every
     * nearer fence hides what lies behind it (hidden3d would mesh the
     * slices into one surface, pm3d depth ordering would sort the fills
     * but not the lines) */
    int up = w->x[w->nx - 1] >= w->x[0];    /* slices along ascending y: the last is the farthest */
    for (size_t k = 0; k < w->nx && rc == GS_OK; k++) {
        size_t i = up ? w->nx - 1 - k : k;
        rc = plot_gp(j, "%s$wf every :::%zu::%zu using 1:2:(%.12g):(%.12g):3 with zerrorfill fc rgb '#ffffff' "
                     "lc rgb '#ffffff' notitle, $wf every :::%zu::%zu using 1:2:3 with lines lw 1.2 "
                     "lc rgb '#1f4e99' notitle%s\n", k ? "" : "splot ", i, i, zlo, zlo, i, i,
                     k + 1 < w->nx ? ", \\" : "");
    }
    return rc;
}

/* ---- the views' pictures ------------------------------------------------------------------ */

int plot_kind_stft(plot_job *j)
{
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    const analysis_views *v = &j->ctx->session->views;
    char xl[32], yl[32];
    snprintf(xl, sizeof xl, "time [%s]", time_unit(j->m));
    snprintf(yl, sizeof yl, "frequency [%s]", freq_unit(j->m));
    return plot_map(j, j->m, &v->stft, "STFT", xl, yl, freq_unit(j->m), NULL, 0, NULL);
}

int plot_kind_rpmmap(plot_job *j)
{
    const gs_session *s = j->ctx->session;
    const analysis_views *v = &s->views;
    const view_meta *m = j->m;
    const char *list_text = j->rq->orders.v;
    /* the order lines: the meshes of the run's teeth, or orders=LIST */
    double orders[8];
    const char *order_names[8];
    char order_text[8][24];
    int norders = 0;
    if (!list_text) {
        const gs_params *p = m->from_run ? &s->run_params : &s->params;
        int z1 = params_int(p, P_Z1), z2 = params_int(p, P_Z2), z3 = params_int(p, P_Z3);
        orders[0] = z1;
        order_names[0] = "fm1";
        orders[1] = 2.0 * z1;
        order_names[1] = "2fm1";
        orders[2] = (double)z3 * z1 / z2;
        order_names[2] = "fm2";
        norders = m->from_run ? 3 : 0;
    } else if (strcmp(list_text, "none")) {
        char *list = strdup(list_text);     /* whole: a cut list would read as other numbers */
        if (!list)
            return plot_fail(j, "plot rpmmap: out of memory");
        int bad = 0;
        for (char *save, *tok = strtok_r(list, ",", &save); tok && !bad; tok = strtok_r(NULL, ",", &save)) {
            char *end;
            errno = 0;
            double o = strtod(tok, &end);
            /* finite and in range: 1e999 (inf), nan, 1e-400 (ERANGE) refused */
            bad = *end || errno || !isfinite(o) || !(o > 0) || o > RPMMAP_ORDER_MAX || norders == 8;
            if (!bad) {
                snprintf(order_text[norders], sizeof order_text[0], "order %g", o);
                order_names[norders] = order_text[norders];
                orders[norders++] = o;
            }
        }
        free(list);
        if (bad || norders == 0)
            return plot_fail(j, "plot rpmmap: orders= takes up to 8 numbers above 0 and at most %g (orders of the "
                             "pinion shaft, comma separated) or none, got '%s'", RPMMAP_ORDER_MAX, list_text);
    }
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    return plot_map(j, m, &v->rpmmap, v->rpmmap_bins ? "RPM map (bins)" : "RPM map", "pinion speed [rpm]",
                    "frequency [Hz]", "Hz", orders, norders, order_names);
}

int plot_kind_ordermap(plot_job *j)
{
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    const analysis_views *v = &j->ctx->session->views;
    return plot_map(j, j->m, &v->ordermap, "order map", "pinion speed [rpm]", "order of the pinion shaft",
                    "order", NULL, 0, NULL);
}

/* ---- stiffness and campbell ----------------------------------------------------------------- */

/* The legend's font: 0.8 of the picture's, smaller when `rows` entries of
 * `widest` characters would take more than 40 % of the width or more than
 * the height beside the plot (small pictures). */
static double legend_font(const plot_job *j, size_t widest, int rows)
{
    double pt = 0.8 * j->font, W = j->width - 1;
    double hi = j->height - 1 - ((j->title_lines ? j->title_lines : 2) + 1.2) * PLOT_CHAR_H * j->font;
    pt = fmin(pt, 0.4 * W / (((double)widest + 6.5) * PLOT_CHAR_W));
    pt = fmin(pt, hi / (rows * 1.25 * PLOT_CHAR_H));
    return fmax(pt, 3);
}

/* A legend entry in the right margin: a short line in its style, then
 * its text (recorded, so the layout test sees it outside the data). */
static int legend_entry(plot_job *j, int *row, const char *text, const char *style, double pt)
{
    double lh = 1.25 * PLOT_CHAR_H * pt / (j->height - 1), cw = PLOT_CHAR_W * pt / (j->width - 1);
    double y = j->py1 / (j->height - 1) - 0.5 * lh - (*row)++ * lh;
    double x = j->px1 / (j->width - 1) + 1.5 * cw;
    int rc = GS_OK;
    if (style)
        rc = plot_gp(j, "set arrow %d from screen %.6g,%.6g to screen %.6g,%.6g nohead %s\n", 100 + *row, x, y,
                     x + 3 * cw, y, style);
    return rc == GS_OK ? plot_label_add(j, "legend", text, x + (style ? 4 : 0) * cw, y, 1, 'l', pt, NULL) : rc;
}

int plot_kind_stiffness(plot_job *j)
{
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    gs_session *s = j->ctx->session;
    stiffness_curves c;
    if (stiffness_curves_get(j->ctx, "plot stiffness", j->rq->ecc.v, &c) != GS_OK)
        return plot_fail(j, "%s", j->ctx->err.msg);
    char title[512];
    snprintf(title, sizeof title, "%s: stage 1 mesh stiffness over one pinion revolution (z1 %d, z2 %d, "
             "module %.6g mm)", s->name, params_int(&s->params, P_Z1), params_int(&s->params, P_Z2),
             params_num(&s->params, P_MODULE) * 1e3);
    /* the legend in the right margin, clear of the x label and the data */
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < c.n; i++)
        for (int r = 0; r < c.rows; r++)
            lo = fmin(lo, c.k1[i][r] / 1e8), hi = fmax(hi, c.k1[i][r] / 1e8);
    if (!(hi > lo))
        lo -= 1, hi += 1;
    double pad = 0.06 * (hi - lo), W = j->width - 1, H = j->height - 1;
    double cw = PLOT_CHAR_W * j->font, lh = PLOT_CHAR_H * j->font, lpt;
    char names[MAX_ECC][64];
    size_t widest = 0;
    for (int i = 0; i < c.n; i++) {
        snprintf(names[i], sizeof names[i], "ecc = %.6g um", c.ecc[i] * 1e6);
        widest = strlen(names[i]) > widest ? strlen(names[i]) : widest;
    }
    lpt = legend_font(j, widest, c.n);
    plot_hmargins(j, 9.5 * cw / W, 1 - ((double)widest + 6.5) * PLOT_CHAR_W * lpt / W);
    int rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", "pinion angle [deg]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", "mesh stiffness k1 [1e8 N/m]");
    if (rc == GS_OK)
        rc = plot_frame(j, 9.5 * cw / W, 1 - ((double)widest + 6.5) * PLOT_CHAR_W * lpt / W, 3.6 * lh / H,
                        1 - (j->title_lines + 1.2) * lh / H, 0, 360, lo - pad, hi + pad);
    static const char *const colours[] = {"#1f4e99", "#b2182b", "#1b7837", "#762a83", "#e08214", "#333333"};
    char cmd[3072] = "plot ";
    int row = 0;
    for (int i = 0; i < c.n && rc == GS_OK; i++) {
        char style[64];
        snprintf(style, sizeof style, "lw 1.2 lc rgb '%s'", colours[i % 6]);
        rc = legend_entry(j, &row, names[i], style, lpt);
        size_t used = strlen(cmd);
        snprintf(cmd + used, sizeof cmd - used, "%s'-' binary record=(%d) format='%%float64%%float64' "
                 "using 1:($2/1e8) with lines %s notitle", i ? ", " : "", c.rows, style);
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "set xtics 30\nunset key\n%s\n", cmd);
    double *buf = malloc(2 * (size_t)c.rows * sizeof *buf);
    if (!buf && rc == GS_OK)
        rc = plot_fail(j, "plot stiffness: out of memory");
    for (int i = 0; i < c.n && rc == GS_OK; i++) {
        for (int r = 0; r < c.rows; r++) {
            buf[2 * r] = c.angle_deg[r];
            buf[2 * r + 1] = c.k1[i][r];
        }
        rc = plot_send_doubles(j, buf, 2 * (size_t)c.rows);
    }
    free(buf);
    stiffness_curves_free(&c);
    return rc;
}

int plot_kind_campbell(plot_job *j)
{
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    gs_session *s = j->ctx->session;
    campbell_table c;
    if (campbell_get(j->ctx, "plot campbell", j->rq->rpm.v, &c) != GS_OK)
        return plot_fail(j, "%s", j->ctx->err.msg);
    char title[512];
    snprintf(title, sizeof title, "%s: Campbell diagram, damped natural frequencies and excitation lines "
             "(drive %s)", s->name, params_int(&s->params, P_DRIVE) ? "speed" : "torque");
    double lo = c.rpm_lo, hi = c.rpm_hi, top[CAMPBELL_LINES], f0[CAMPBELL_LINES];
    campbell_lines(&c, hi, top);
    campbell_lines(&c, lo, f0);
    double ftop = 0;
    for (int i = 0; i < c.modes.n_damped; i++)
        ftop = fmax(ftop, c.modes.f_damped[i]);
    ftop = fmax(1.3 * ftop, 1.05 * top[5]);
    /* lines that coincide (fm1 = 3fm2 when z3 = 3 z2 ... ) are drawn once,
     * under a joint name */
    int first_of[CAMPBELL_LINES];
    char names[CAMPBELL_LINES][64];
    for (int i = 0; i < CAMPBELL_LINES; i++) {
        first_of[i] = i;
        for (int k = 0; k < i; k++)
            if (first_of[k] == k && fabs(top[k] - top[i]) <= 1e-9 * fmax(fabs(top[k]), 1e-300)
                && fabs(f0[k] - f0[i]) <= 1e-9 * fmax(fabs(top[k]), 1e-300)) {
                first_of[i] = k;
                break;
            }
        snprintf(names[i], sizeof names[i], "%s", campbell_line_names[i]);
        if (first_of[i] != i) {
            size_t used = strlen(names[first_of[i]]);
            snprintf(names[first_of[i]] + used, sizeof names[0] - used, " = %s", campbell_line_names[i]);
        }
    }
    /* the legend's width decides the right margin */
    double W = j->width - 1, H = j->height - 1;
    int rows = 2;
    char mode_names[DOF][64];
    size_t widest = 0;
    for (int i = 0; i < CAMPBELL_LINES; i++)
        if (first_of[i] == i)
            widest = strlen(names[i]) > widest ? strlen(names[i]) : widest, rows++;
    for (int i = 0; i < c.modes.n_damped; i++) {
        rows++;
        snprintf(mode_names[i], sizeof mode_names[i], "mode %.5g Hz, zeta %.3g", c.modes.f_damped[i],
                 c.modes.zeta[i]);
        widest = strlen(mode_names[i]) > widest ? strlen(mode_names[i]) : widest;
    }
    double cw = PLOT_CHAR_W * j->font, lh = PLOT_CHAR_H * j->font;
    double lpt = legend_font(j, widest, rows), lcw = PLOT_CHAR_W * lpt;
    double fr = 1 - ((double)widest + 6.5) * lcw / W;
    plot_hmargins(j, 9.5 * cw / W, fr);
    int rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", "pinion speed [rpm]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", "frequency [Hz]");
    if (rc == GS_OK)
        rc = plot_frame(j, 9.5 * cw / W, fr, 3.6 * lh / H, 1 - (j->title_lines + 1.2) * lh / H, lo, hi, 0, ftop);
    /* tics a good six cells apart, however narrow the plot */
    if (rc == GS_OK)
        rc = plot_gp(j, "unset key\nset xtics %.12g\n", plot_nice_step(hi - lo, (int)fmax(2, (j->px1 - j->px0) / (7 * cw))));
    static const char *const colour[CAMPBELL_LINES] = {"#333333", "#666666", "#999999", "#1f4e99", "#4393c3",
                                                       "#92c5de", "#b2182b", "#d6604d", "#f4a582"};
    char style[CAMPBELL_LINES + DOF][64];
    int row = 0;
    for (int i = 0; i < CAMPBELL_LINES && rc == GS_OK; i++) {
        /* the shaft lines lie low and flat: thicker and dark */
        snprintf(style[i], sizeof style[i], "dt 1 lw %s lc rgb '%s'", i < 3 ? "2.5" : "1.8",
                 colour[i]);
        if (first_of[i] == i)
            rc = legend_entry(j, &row, names[i], style[i], lpt);
    }
    for (int i = 0; i < c.modes.n_damped && rc == GS_OK; i++) {
        snprintf(style[CAMPBELL_LINES + i], sizeof style[0], "dt 2 lw 2.5 lc rgb '#000000'");
        rc = legend_entry(j, &row, mode_names[i], style[CAMPBELL_LINES + i], lpt);
    }
    /* the crossings of each excitation line with each mode in the range:
     * a point, and its speed beside it, or in the legend when no room */
    char unplaced[8][48];
    int nun = 0, ncross = 0;
    for (int i = 0; i < CAMPBELL_LINES && rc == GS_OK; i++) {
        if (first_of[i] != i || !(top[i] > f0[i]))
            continue;
        for (int m = 0; m < c.modes.n_damped && rc == GS_OK; m++) {
            double f = c.modes.f_damped[m], x = lo + (f - f0[i]) / (top[i] - f0[i]) * (hi - lo);
            if (!(x >= lo && x <= hi && f <= ftop))
                continue;
            char text[48];
            snprintf(text, sizeof text, "%.0f rpm", x);
            rc = plot_gp(j, "set label %d '' at %.12g,%.12g front point pt 7 ps 1 lc rgb '#000000'\n",
                         300 + ncross++, x, f);
            double px = plot_px(j, x), py = plot_py(j, f), lp = 0.9 * lpt;
            static const double dx[4] = {0.8, -0.8, 0.8, -0.8}, dy[4] = {-0.9, 0.9, 0.9, -0.9};
            int placed = 0;
            for (int k = 0; k < 4 && !placed && rc == GS_OK; k++) {
                double ax = px + dx[k] * PLOT_CHAR_W * lp, ay = py + dy[k] * PLOT_CHAR_H * lp;
                char al = dx[k] > 0 ? 'l' : 'r';
                if (!plot_label_free(j, ax, ay, al, strlen(text), lp, 2))
                    continue;
                double lx = j->x0 + (ax - j->px0) / (j->px1 - j->px0) * (j->x1 - j->x0);
                rc = plot_label_add(j, "crossing", text, lx, plot_ydata(j, ay), 0, al, lp, "tc rgb '#000000'");
                placed = 1;
            }
            if (!placed && nun < 8)
                snprintf(unplaced[nun++], sizeof unplaced[0], "%s x mode %d: %.0f rpm", campbell_line_names[i],
                         m + 1, x);
        }
    }
    if (ncross && rc == GS_OK)
        rc = legend_entry(j, &row, "crossing (rpm)", "lw 0 lc rgb '#ffffff'", lpt);
    if (rc == GS_OK && ncross)
        rc = plot_gp(j, "set label 299 '' at screen %.6g,%.6g point pt 7 ps 1 lc rgb '#000000'\n",
                     (j->px1 + 3 * lcw) / W, j->py1 / H - (row - 0.5) * 1.25 * PLOT_CHAR_H * lpt / H);
    for (int k = 0; k < nun && rc == GS_OK; k++)
        rc = legend_entry(j, &row, unplaced[k], NULL, lpt);
    char cmd[3072] = "plot ";
    int nl = CAMPBELL_LINES + c.modes.n_damped, drawn = 0;
    for (int i = 0; i < nl; i++) {
        if (i < CAMPBELL_LINES && first_of[i] != i)
            continue;
        size_t used = strlen(cmd);
        snprintf(cmd + used, sizeof cmd - used, "%s'-' binary record=(2) format='%%float64%%float64' using 1:2 "
                 "with lines %s notitle", drawn++ ? ", " : "", style[i]);
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "%s\n", cmd);
    for (int i = 0; i < nl && rc == GS_OK; i++) {
        if (i < CAMPBELL_LINES && first_of[i] != i)
            continue;
        double seg[4];
        if (i < CAMPBELL_LINES) {
            seg[0] = lo, seg[1] = f0[i], seg[2] = hi, seg[3] = top[i];
        } else {
            double f = c.modes.f_damped[i - CAMPBELL_LINES];
            seg[0] = lo, seg[1] = f, seg[2] = hi, seg[3] = f;
        }
        rc = plot_send_doubles(j, seg, 4);
    }
    return rc;
}
