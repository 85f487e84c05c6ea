/* cmd_plot_spectra.c - the pictures of the spectrum-like views (spectrum,
 * order spectrum, envelope, cepstrum): line plots of the maximum per pixel
 * column with the labelled peaks placed clear of each other and of the
 * curve, or several signals' spectra overlaid with a key. */
#define _POSIX_C_SOURCE 200809L
#include "plot_job.h"
#include "view_ops.h"
#include "strutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- spectrum -------------------------------------------------------------------- */

/* The maximum of each pixel column of the bins [k0, k1): every peak stays. */
static size_t reduce_columns(const spectrum *sp, const view_meta *m, int db, size_t k0, size_t k1, size_t cols,
                             double *buf, double *top)
{
    size_t n = k1 - k0, pts = n <= 2 * cols ? n : cols;
    for (size_t c = 0; c < pts; c++) {
        size_t lo = k0 + n * c / pts, hi = k0 + n * (c + 1) / pts, best = lo;
        for (size_t k = lo; k < hi; k++)
            if (sp->value[k] > sp->value[best])
                best = k;
        double val = display_value(sp->value[best], sp->opts.scale, db, m->ref);
        buf[2 * c] = sp->freq[best];
        buf[2 * c + 1] = isfinite(val) ? val : NAN;
        if (isfinite(val) && val > *top)
            *top = val;
    }
    return pts;
}

int plot_spectrum_like(plot_job *j, const view_meta *m, const spectrum *sp, const char *what,
                       const char *xname, const char *xunit, int peaks_kind)
{
    return plot_spectra(j, 1, &m, &sp, what, xname, xunit, peaks_kind);
}

int plot_spectra(plot_job *j, int nsp, const view_meta *const *ms, const spectrum *const *sps, const char *what,
                 const char *xname, const char *xunit, int peaks_kind)
{
    gs_session *s = j->ctx->session;
    const analysis_views *v = &s->views;
    const view_meta *m = ms[0];
    const spectrum *sp = sps[0];
    int db = j->db_given ? j->db : m->db;
    size_t k0, k1;
    if (plot_axis_range(j, sp->freq, sp->nbins, xunit, &k0, &k1) != GS_OK)
        return GS_ERR;
    size_t cols = (size_t)j->width, pts;
    size_t npts[PLOT_OVERLAYS_MAX] = {0};
    double *bufs[PLOT_OVERLAYS_MAX] = {NULL};
    double top = -INFINITY;
    for (int i = 0; i < nsp; i++) {
        /* each curve over the first's abscissa range, at its own bins */
        size_t a = 0, b = sps[i]->nbins;
        while (a < b && sps[i]->freq[a] < sp->freq[k0])
            a++;
        while (b > a && sps[i]->freq[b - 1] > sp->freq[k1 - 1])
            b--;
        bufs[i] = malloc(2 * (2 * cols + 2) * sizeof *bufs[i]);
        if (!bufs[i]) {
            for (int q = 0; q < i; q++)
                free(bufs[q]);
            return plot_fail(j, "plot %s: out of memory", j->kind);
        }
        npts[i] = b > a ? reduce_columns(sps[i], ms[i], db, a, b, cols, bufs[i], &top) : 0;
    }
    double *buf = bufs[0];
    pts = npts[0];
    char head[256], title[600], ylab[160], unit[96], span[96], names[200] = "";
    plot_title_head(s, m, head, sizeof head);
    int several = 0;
    for (int i = 1; i < nsp; i++)
        several |= strcmp(ms[i]->set, m->set) != 0;
    if (several) {
        /* each set once, with where it came from */
        size_t u = 0;
        head[0] = 0;
        for (int i = 0; i < nsp && u + 1 < sizeof head; i++) {
            int seen = 0;
            for (int q = 0; q < i; q++)
                seen |= !strcmp(ms[q]->set, ms[i]->set);
            if (seen)
                continue;
            const char *base = strrchr(ms[i]->origin, '/');
            u += (size_t)snprintf(head + u, sizeof head - u, "%s%.31s: %.60s", u ? "; " : "", ms[i]->set,
                                  ms[i]->from_run ? "model" : base ? base + 1 : ms[i]->origin);
        }
    }
    value_unit(unit, sizeof unit, m->unit, sp->opts.scale, db, m->ref, xunit);
    plot_span(span, sizeof span, m->from, m->to, plot_view_fs(s, m), time_unit(m));
    for (int i = 0; i < nsp; i++) {
        char one[80];
        if (nsp > 1)
            snprintf(one, sizeof one, "%s%.31s.%.31s", i ? ", " : "", ms[i]->set, ms[i]->signal);
        else
            snprintf(one, sizeof one, "%.31s", ms[i]->signal);
        if (strlen(names) + strlen(one) + 1 < sizeof names)
            strcat(names, one);
    }
    snprintf(title, sizeof title, "%s | %s of %s, %s, %s, bins %.4g %s%s", head, what, names, span,
             window_name(sp->opts.window), sp->df, xunit, sp->segments > 1 ? ", averaged" : "");
    snprintf(ylab, sizeof ylab, "%s [%s]",
             sp->opts.scale == SCALE_PEAK ? "amplitude (peak)" : sp->opts.scale == SCALE_RMS ? "amplitude (rms)"
             : sp->opts.scale == SCALE_POWER ? "power" : "power spectral density", unit);
    char xl[64];
    if (!strcmp(xunit, "order"))
        snprintf(xl, sizeof xl, "order of the pinion shaft");
    else
        snprintf(xl, sizeof xl, "%s [%s]", xname, xunit);
    double cw = PLOT_CHAR_W * j->font, lh = PLOT_CHAR_H * j->font, lpt = j->width >= 1000 ? 10 : 8;
    double llh = PLOT_CHAR_H * lpt, W = j->width - 1, H = j->height - 1;
    double fl = 9.5 * cw / W, fr = 1 - 3 * cw / W;
    plot_hmargins(j, fl, fr);
    int rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", ylab);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", xl);
    /* a fixed plot area, so that the labels can be placed in pixels: room
     * for the y tics and label, the x tics and label, the title's lines,
     * and above the highest peak three rows of labels */
    double fb = 3.6 * lh / H, ft = 1 - (j->title_lines + 1.2) * lh / H;
    double y0 = db && isfinite(top) ? top - 100 : 0, headroom = 0.5 * llh + 3.2 * llh;
    if (!isfinite(top) || (!db && !(top > 0)))
        top = db ? 0 : 1;
    double hp = (ft - fb) * H, y1 = y0 + (top - y0) * hp / fmax(hp - headroom, 0.3 * hp);
    if (rc == GS_OK)
        rc = plot_frame(j, fl, fr, fb, ft, buf[0], buf[2 * (pts - 1)], y0, y1);
    if (rc == GS_OK)
        rc = plot_gp(j, "set format y '%%.4g'\n");
    /* the labelled peaks of this very spectrum, strongest first: each
     * label goes above its peak, centred or to one side, raised row by row
     * until it is clear of the frame, of every label placed before it and
     * of the curve under it; a label that finds no place is dropped (the
     * peaks table lists them all) */
    /* each placed label: its box, its peak's x, whether a leader joins them */
    double boxes[12][6];
    int nbox = 0;
    if (nsp == 1 && peaks_kind && views_peaks_of(v, (spectral_kind)peaks_kind)) {
        for (size_t i = 0; i < v->npeaks && i < 12 && rc == GS_OK; i++) {
            const spectral_peak *p = &v->peaks[i];
            double val = display_value(p->value, sp->opts.scale, db, m->ref);
            if (p->freq < buf[0] || p->freq > buf[2 * (pts - 1)] || !isfinite(val) || val < y0)
                continue;
            char text[160];
            snprintf(text, sizeof text, "%s%s%.5g %s", p->label, p->label[0] ? " " : "", p->freq, xunit);
            size_t len = strlen(text);
            double px = plot_px(j, p->freq), py = plot_py(j, val), w = len * PLOT_CHAR_W * lpt;
            rc = plot_gp(j, "set label %d '' at %.12g,%.12g front point pt 7 ps 0.6 lc rgb '#b2182b'\n",
                         (int)i + 1, p->freq, val);
            int placed = 0;
            for (double ly = py + 0.4 * llh + 0.5 * llh; !placed && ly + 0.5 * llh <= j->py1; ly += 0.5 * llh) {
                static const char aligns[3] = {'c', 'l', 'r'};
                for (int a = 0; a < 3 && !placed; a++) {
                    double ax = aligns[a] == 'l' ? px - 1.5 * cw : aligns[a] == 'r' ? px + 1.5 * cw : px;
                    if (!plot_label_free(j, ax, ly, aligns[a], len, lpt, 2))
                        continue;
                    /* the curve under the box stays below it */
                    double bx0 = aligns[a] == 'l' ? ax : aligns[a] == 'r' ? ax - w : ax - w / 2, under = -INFINITY;
                    for (size_t c = 0; c < pts; c++) {
                        double cx = plot_px(j, buf[2 * c]);
                        if (cx >= bx0 - 2 && cx <= bx0 + w + 2 && isfinite(buf[2 * c + 1]))
                            under = fmax(under, plot_py(j, buf[2 * c + 1]));
                    }
                    if (under > ly - 0.5 * llh - 2)
                        continue;
                    /* its leader crosses no label, no leader crosses it */
                    int raised = ly - 0.5 * llh > py + 0.9 * llh, clash = 0;
                    for (int b = 0; b < nbox && !clash; b++) {
                        const double *o = boxes[b];
                        clash = (raised && px > o[0] - 2 && px < o[1] + 2 && o[3] > py && o[2] < ly)
                                || (o[5] && o[4] > bx0 - 2 && o[4] < bx0 + w + 2 && ly - 0.5 * llh < o[2]);
                    }
                    if (clash)
                        continue;
                    if (nbox < 12) {
                        double *o = boxes[nbox++];
                        o[0] = bx0, o[1] = bx0 + w, o[2] = ly - 0.5 * llh, o[3] = ly + 0.5 * llh;
                        o[4] = px, o[5] = raised;
                    }
                    double lx = j->x0 + (ax - j->px0) / (j->px1 - j->px0) * (j->x1 - j->x0);
                    rc = plot_label_add(j, "peak", text, lx, plot_ydata(j, ly), 0, aligns[a], lpt,
                                        "tc rgb '#000000'");
                    if (rc == GS_OK && raised)
                        rc = plot_gp(j, "set arrow %d from %.12g,%.12g to %.12g,%.12g nohead front lw 0.6 "
                                     "lc rgb '#b2182b'\n", (int)i + 1, p->freq, val, p->freq,
                                     plot_ydata(j, ly - 0.5 * llh - 1));
                    placed = 1;
                }
            }
        }
    }
    if (rc == GS_OK && nsp == 1) {
        rc = plot_gp(j, "plot '-' binary record=(%zu) format='%%float64%%float64' using 1:2 with lines lc rgb "
                "'#1f4e99' notitle\n", pts);
        if (rc == GS_OK)
            rc = plot_send_doubles(j, buf, 2 * pts);
    } else if (rc == GS_OK) {
        /* the overlays, each named in the key (SET.NAME, quoted for gnuplot) */
        static const char *const colour[PLOT_OVERLAYS_MAX] = {"#1f4e99", "#b2182b", "#1b7837", "#762a83",
                                                              "#e08214", "#35978f", "#8c510a", "#000000"};
        char cmd[4096];
        size_t u = (size_t)snprintf(cmd, sizeof cmd, "set key top right opaque box\nplot ");
        for (int i = 0; i < nsp && rc == GS_OK; i++) {
            char name[80], q[200];
            snprintf(name, sizeof name, "%.31s.%.31s", ms[i]->set, ms[i]->signal);
            rc = plot_quote(j, q, sizeof q, name);
            if (rc == GS_OK && u < sizeof cmd)
                u += (size_t)snprintf(cmd + u, sizeof cmd - u, "%s'-' binary record=(%zu) format='%%float64%%float64' "
                                      "using 1:2 with lines lw 1.2 lc rgb '%s' title %s", i ? ", " : "",
                                      npts[i] ? npts[i] : 1, colour[i], q);
        }
        if (rc == GS_OK)
            rc = plot_gp(j, "%s\n", cmd);
        for (int i = 0; i < nsp && rc == GS_OK; i++) {
            double none[2] = {sp->freq[k0], NAN};
            rc = npts[i] ? plot_send_doubles(j, bufs[i], 2 * npts[i]) : plot_send_doubles(j, none, 2);
        }
    }
    for (int i = 0; i < nsp; i++)
        free(bufs[i]);
    return rc;
}

/* A spectrum-like view, or with plot's signals=A,B the same view of each
 * of those signals overlaid (computed as the view was, not kept). */
int plot_spectral_kind(plot_job *j, spectral_kind k, const char *what, const char *xname, const char *xunit)
{
    const analysis_views *v = &j->ctx->session->views;
    spectral_view w;
    if (view_spectral(v, k, &w) != GS_OK)
        return plot_fail(j, "plot %s: nothing to plot yet (%s first)", j->kind, w.name);
    if (!j->rq->signals.given) {
        j->set = NULL;
        if (plot_open(j) != GS_OK)
            return GS_ERR;
        return plot_spectrum_like(j, w.m, w.sp, what, xname, xunit, k);
    }
    spectrum sp[PLOT_OVERLAYS_MAX];
    view_meta m[PLOT_OVERLAYS_MAX];
    const spectrum *sps[PLOT_OVERLAYS_MAX];
    const view_meta *mps[PLOT_OVERLAYS_MAX];
    int n = 0, rc = GS_OK;
    char *list = strdup(j->rq->signals.v);     /* whole: nothing past a fixed size lost */
    if (!list)
        return plot_fail(j, "plot %s: out of memory", j->kind);
    for (char *save, *tok = strtok_r(list, ",", &save); tok && rc == GS_OK; tok = strtok_r(NULL, ",", &save)) {
        if (n == PLOT_OVERLAYS_MAX) {
            rc = plot_fail(j, "plot %s: at most %d signals in one picture", j->kind, PLOT_OVERLAYS_MAX);
            break;
        }
        if (spectral_overlay(j->ctx, k, tok, &sp[n], &m[n]) != GS_OK) {
            rc = plot_fail(j, "plot %s: %s", j->kind, j->ctx->err.msg);
            break;
        }
        sps[n] = &sp[n];
        mps[n] = &m[n];
        n++;
    }
    free(list);
    if (rc == GS_OK && n == 0)
        rc = plot_fail(j, "plot %s: signals= names none", j->kind);
    for (int i = 1; rc == GS_OK && i < n; i++)
        if (strcmp(m[i].unit, m[0].unit) || m[i].per_sample != m[0].per_sample)
            rc = plot_fail(j, "plot %s: '%s.%s' is in %s and '%s.%s' in %s: one picture holds one unit", j->kind,
                           m[0].set, m[0].signal, m[0].per_sample ? "cycles/sample" : m[0].unit[0] ? m[0].unit : "no unit",
                           m[i].set, m[i].signal, m[i].per_sample ? "cycles/sample" : m[i].unit[0] ? m[i].unit : "no unit");
    if (rc == GS_OK) {
        /* named after the one set they come from, or after all of them */
        j->set = NULL;
        size_t u = 0;
        for (int i = 0; i < n && u + 1 < sizeof j->name_base; i++) {
            int seen = 0;
            for (int q = 0; q < i; q++)
                seen |= !strcmp(m[q].set, m[i].set);
            if (!seen)
                u += (size_t)snprintf(j->name_base + u, sizeof j->name_base - u, "%s%s", u ? "+" : "", m[i].set);
        }
        j->m = &m[0];
        rc = plot_open(j);
    }
    if (rc == GS_OK)
        rc = plot_spectra(j, n, mps, sps, what, xname, xunit, k);
    for (int i = 0; i < n; i++)
        spectrum_free(&sp[i]);
    return rc;
}

int plot_kind_spectrum(plot_job *j)
{
    return plot_spectral_kind(j, SPECTRAL_SPECTRUM, "spectrum", "frequency", freq_unit(j->m));
}

int plot_kind_orderspectrum(plot_job *j)
{
    return plot_spectral_kind(j, SPECTRAL_ORDERSPECTRUM, "order spectrum", "order", "order");
}

