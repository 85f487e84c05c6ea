/* cmd_plot_dsp.c - the pictures of measured-record diagnosis: the envelope
 * spectrum (a spectrum's picture titled with its band), the kurtogram (a
 * colour map of the levels against frequency, the chosen band framed) and
 * the cepstrum (a line against quefrency).  The job they draw in is
 * cmd_plot.c's (plot_job.h). */
#define _POSIX_C_SOURCE 200809L
#include "plot_job.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The envelope spectrum, or with signals=A,B each signal's, computed as
 * the view was (band=auto: each its own kurtogram's band) */
int plot_kind_envelope(plot_job *j)
{
    const analysis_views *v = &j->ctx->session->views;
    char what[96];
    if (j->rq->signals.given)
        snprintf(what, sizeof what, "envelope spectrum");
    else
        snprintf(what, sizeof what, "envelope spectrum (band %.6g-%.6g %s)", v->env_band[0], v->env_band[1],
                 freq_unit(j->m));
    return plot_spectral_kind(j, SPECTRAL_ENVELOPE, what, "frequency", freq_unit(j->m));
}

/* ---- kurtogram ------------------------------------------------------------------- */

int plot_kind_kurtogram(plot_job *j)
{
    gs_session *s = j->ctx->session;
    const analysis_views *v = &s->views;
    const tf_map *k = &v->kurt;
    const view_meta *m = j->m;
    double fhalf = k->y[k->ny - 1] + k->df / 2;
    double a = isnan(j->from) ? 0 : fmax(0, j->from), b = isnan(j->to) ? fhalf : fmin(fhalf, j->to);
    if (!(b > a))
        return plot_fail(j, "plot kurtogram: f0= and f1= leave nothing of 0 .. %.6g Hz", fhalf);
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    double top = 0;
    for (size_t i = 0; i < k->nx * k->ny; i++)
        top = fmax(top, k->v[i]);
    char head[256], title[600], span[96];
    plot_title_head(s, m, head, sizeof head);
    plot_span(span, sizeof span, m->from, m->to, plot_view_fs(s, m), time_unit(m));
    /* the chosen band's row: the level it came from */
    size_t row = 0;
    for (size_t i = 0; i < k->nx; i++)
        for (size_t c = 0; c < k->ny; c++)
            if (k->v[i * k->ny + c] == v->kurt_best[2] && fabs(k->y[c] - v->kurt_best[0]) <= v->kurt_best[1] / 2) {
                row = i;
                i = k->nx;
                break;
            }
    snprintf(title, sizeof title, "%s | fast kurtogram of %s, %s | highest spectral kurtosis %.3g at level %.2g: "
             "band %.6g-%.6g Hz", head, m->signal, span, v->kurt_best[2], k->x[row],
             v->kurt_best[0] - v->kurt_best[1] / 2, v->kurt_best[0] + v->kurt_best[1] / 2);
    int rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", "frequency [Hz]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", "level (bands of fs/2^(level+1))");
    if (rc == GS_OK)
        rc = plot_set_text(j, "cblabel", "spectral kurtosis");
    if (rc == GS_OK && j->width >= 500)
        rc = plot_gp(j, "set cblabel offset 1.5,0\nset rmargin 15\n");
    /* the rows evenly spaced, as Antoni draws them, each tic its level */
    char tics[1024];
    size_t used = (size_t)snprintf(tics, sizeof tics, "set ytics (");
    for (size_t i = 0; i < k->nx && used < sizeof tics; i++)
        used += (size_t)snprintf(tics + used, sizeof tics - used, "%s\"%.2g\" %zu", i ? ", " : "", k->x[i], i);
    if (rc == GS_OK)
        rc = plot_gp(j, "%s)\n", tics);
    if (rc == GS_OK)
        rc = plot_gp(j, "set palette defined (0 '#000004', 1 '#3b0f70', 2 '#8c2981', 3 '#de4968', 4 '#fe9f6d', "
                     "5 '#fcfdbf')\nset palette maxcolors 48\nunset grid\nset tics out\nset xrange [%.12g:%.12g]\n"
                     "set yrange [%.12g:%.12g] reverse\nset cbrange [0:%.12g]\n", a, b, -0.5, (double)k->nx - 0.5,
                     top > 0 ? top : 1);
    /* the band envelope band=auto takes, framed */
    if (rc == GS_OK)
        rc = plot_gp(j, "set object 1 rect from %.12g,%.12g to %.12g,%.12g front fillstyle empty border lc rgb "
                     "'#00d0ff' lw 2\n", v->kurt_best[0] - v->kurt_best[1] / 2, (double)row - 0.5,
                     v->kurt_best[0] + v->kurt_best[1] / 2, (double)row + 0.5);
    if (rc == GS_OK)
        rc = plot_gp(j, "plot '-' binary array=(%zu,%zu) format='%%float64' origin=(%.12g,0) dx=%.12g dy=1 "
                     "using 1 with image notitle\n", k->ny, k->nx, k->y[0], k->df);
    if (rc == GS_OK)
        rc = plot_send_doubles(j, k->v, k->nx * k->ny);
    return rc;
}

/* ---- cepstrum -------------------------------------------------------------------- */

int plot_kind_cepstrum(plot_job *j)
{
    gs_session *s = j->ctx->session;
    const spectrum *c = &s->views.cep;
    const view_meta *m = j->m;
    /* by default from 1 ms: below it lies the spectrum's overall shape,
     * whose values would flatten every rahmonic */
    double qmax = c->freq[c->nbins - 1];
    double a = isnan(j->from) ? fmin(1e-3, qmax / 2) : fmax(0, j->from), b = isnan(j->to) ? qmax : fmin(qmax, j->to);
    size_t k0 = 0, k1 = c->nbins;
    while (k0 < c->nbins && c->freq[k0] < a)
        k0++;
    while (k1 > k0 && c->freq[k1 - 1] > b)
        k1--;
    if (k1 < k0 + 2)
        return plot_fail(j, "plot cepstrum: t0= and t1= hold fewer than 2 quefrencies of 0 .. %.6g s", qmax);
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    size_t cols = (size_t)j->width, n = k1 - k0, pts = n <= 2 * cols ? n : cols;
    double *buf = malloc(2 * pts * sizeof *buf);
    if (!buf)
        return plot_fail(j, "plot cepstrum: out of memory");
    /* the largest of each pixel column: every rahmonic stays */
    double lo = INFINITY, hi = -INFINITY;
    for (size_t p = 0; p < pts; p++) {
        size_t q0 = k0 + n * p / pts, q1 = k0 + n * (p + 1) / pts, best = q0;
        for (size_t q = q0; q < q1; q++)
            if (c->value[q] > c->value[best])
                best = q;
        buf[2 * p] = c->freq[best];
        buf[2 * p + 1] = c->value[best];
        lo = fmin(lo, c->value[best]);
        hi = fmax(hi, c->value[best]);
    }
    char head[256], title[600], span[96];
    plot_title_head(s, m, head, sizeof head);
    plot_span(span, sizeof span, m->from, m->to, plot_view_fs(s, m), time_unit(m));
    snprintf(title, sizeof title, "%s | real cepstrum of %s, %s, quefrency step %.4g s", head, m->signal, span,
             c->df);
    double pad = hi > lo ? 0.05 * (hi - lo) : 1;
    int rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", "quefrency [s]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", "real cepstrum");
    if (rc == GS_OK)
        rc = plot_gp(j, "set format y '%%.3g'\nset xrange [%.12g:%.12g]\nset yrange [%.12g:%.12g]\n", buf[0],
                     buf[2 * (pts - 1)], lo - pad, hi + pad);
    if (rc == GS_OK)
        rc = plot_gp(j, "plot '-' binary record=(%zu) format='%%float64%%float64' using 1:2 with lines lc rgb "
                     "'#1f4e99' notitle\n", pts);
    if (rc == GS_OK)
        rc = plot_send_doubles(j, buf, 2 * pts);
    free(buf);
    return rc;
}
