/* cmd_plot_fit.c - plot fit: the last fit's picture in two panels, the
 * objective's profile over the eccentricity (log scale) with the estimate,
 * the 95 % interval shaded and the interval's level, and the record's and
 * the best model's spectra overlaid in dB over the mesh harmonics the
 * features read (the model's scaled to the record's strongest carrier). */
#include "plot_job.h"
#include "session_fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static size_t bins_in(const spectrum *s, double f0, double f1)
{
    size_t n = 0;
    for (size_t k = 0; k < s->nbins; k++)
        n += s->freq[k] >= f0 && s->freq[k] <= f1;
    return n;
}

/* The spectrum's bins within [f0, f1] as (f, dB) pairs: 10 log10 of the
 * power times gain. */
static int send_bins(plot_job *j, const spectrum *s, double gain, double f0, double f1)
{
    size_t n = bins_in(s, f0, f1), i = 0;
    double *buf = malloc(2 * (n ? n : 1) * sizeof *buf);
    if (!buf)
        return plot_fail(j, "plot fit: out of memory");
    for (size_t k = 0; k < s->nbins; k++)
        if (s->freq[k] >= f0 && s->freq[k] <= f1) {
            buf[2 * i] = s->freq[k];
            buf[2 * i + 1] = 10 * log10(fmax(s->value[k] * gain, 1e-30));
            i++;
        }
    int rc = plot_send_doubles(j, buf, 2 * n);
    free(buf);
    return rc;
}

int plot_kind_fit(plot_job *j)
{
    gs_session *s = j->ctx->session;
    const fit_view *v = session_fit_last(s);
    if (!v)
        return plot_fail(j, "plot fit: nothing to plot yet (fit first)");
    const fit_search *fs = &v->search;
    if (fs->npts < 2)
        return plot_fail(j, "plot fit: the last fit (of %s) made no model run: its record shows no mesh, "
                         "there is no profile to draw", v->signal);
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    const fit_lines *L = &v->lines;
    char title[512], q[1200];
    if (v->explained)
        snprintf(title, sizeof title, "%s: fit of %s, ecc = %.1f um, 95 %% interval %.1f .. %.1f um, objective %.3g",
                 s->name, v->signal, fs->best * 1e6, fs->ci_lo * 1e6, fs->ci_hi * 1e6, fs->Jmin);
    else
        snprintf(title, sizeof title, "%s: fit of %s, not explained by the model (objective %.3g at %.1f um "
                 "above %.3g)", s->name, v->signal, fs->Jmin, fs->best * 1e6, v->threshold);
    int rc = plot_quote(j, q, sizeof q, title);
    if (rc == GS_OK)
        rc = plot_gp(j, "set multiplot layout 2,1 title %s noenhanced\n", q);
    /* the profile */
    double jlo = INFINITY, jhi = 0;
    for (int i = 0; i < fs->npts; i++)
        jlo = fmin(jlo, fs->J[i]), jhi = fmax(jhi, fs->J[i]);
    jlo = fmax(jlo / 3, 1e-3);
    jhi = fmax(jhi * 3, jlo * 10);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", "eccentricity [um]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", "objective J");
    if (rc == GS_OK && !v->explained)   /* no interval: the estimate's line only */
        rc = plot_gp(j, "set logscale y\nset xrange [%.12g:%.12g]\nset yrange [%.12g:%.12g]\nset grid\n"
                     "set key top right noenhanced\n"
                     "set arrow 1 from %.12g,%.12g to %.12g,%.12g nohead lc rgb '#b2182b' lw 1.5\n",
                     fs->lo * 1e6, fs->hi * 1e6, jlo, jhi, fs->best * 1e6, jlo, fs->best * 1e6, jhi);
    else if (rc == GS_OK)
        rc = plot_gp(j, "set logscale y\nset xrange [%.12g:%.12g]\nset yrange [%.12g:%.12g]\nset grid\n"
                     "set key top right noenhanced\n"
                     "set object 1 rect from %.12g,%.12g to %.12g,%.12g behind fc rgb '#d6e4f5' fs solid 1 noborder\n"
                     "set arrow 1 from %.12g,%.12g to %.12g,%.12g nohead lc rgb '#b2182b' lw 1.5\n",
                     fs->lo * 1e6, fs->hi * 1e6, jlo, jhi, fs->ci_lo * 1e6, jlo, fs->ci_hi * 1e6, jhi,
                     fs->best * 1e6, jlo, fs->best * 1e6, jhi);
    char key[3][160];
    snprintf(key[0], sizeof key[0], "J(ecc) at the %d model runs", fs->npts);
    snprintf(key[1], sizeof key[1], v->explained ? "Jmin + %.3g (the 95 %% interval, shaded)" : "Jmin + %.3g",
             fs->dJ);
    snprintf(key[2], sizeof key[2], "threshold %.3g (not explained above)", v->threshold);
    char k0[400], k1[400], k2[400];
    if (rc == GS_OK)
        rc = plot_quote(j, k0, sizeof k0, key[0]);
    if (rc == GS_OK)
        rc = plot_quote(j, k1, sizeof k1, key[1]);
    if (rc == GS_OK)
        rc = plot_quote(j, k2, sizeof k2, key[2]);
    if (rc == GS_OK)
        rc = plot_gp(j, "plot '-' binary record=(%d) format='%%float64%%float64' using ($1*1e6):2 with linespoints "
                     "pt 7 ps 0.8 lw 1.5 lc rgb '#1f4e99' title %s, %.12g with lines dt 2 lc rgb '#1b7837' title %s, "
                     "%.12g with lines dt 3 lc rgb '#762a83' title %s\n",
                     fs->npts, k0, fs->Jmin + fs->dJ, k1, v->threshold, k2);
    double *buf = malloc(2 * (size_t)fs->npts * sizeof *buf);
    if (!buf && rc == GS_OK)
        rc = plot_fail(j, "plot fit: out of memory");
    for (int i = 0; i < fs->npts && rc == GS_OK; i++) {
        buf[2 * i] = fs->x[i];
        buf[2 * i + 1] = fs->J[i];
    }
    if (rc == GS_OK)
        rc = plot_send_doubles(j, buf, 2 * (size_t)fs->npts);
    free(buf);
    /* the spectra, over the harmonics the features read */
    int hlo = L->harm[0], hhi = L->harm[L->nharm - 1];
    double f0 = (hlo - 0.5) * L->fm1, f1 = (hhi + 0.5) * L->fm1;
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", "frequency [Hz]");
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", "power [dB]");
    char r[200], m[200], rq[450], mq[450];
    snprintf(r, sizeof r, "record %s (%zu segments averaged)", v->signal, v->rec.nseg);
    snprintf(m, sizeof m, "model %s at %.1f um, scaled to the record's carrier", v->model_signal, fs->best * 1e6);
    if (rc == GS_OK)
        rc = plot_quote(j, rq, sizeof rq, r);
    if (rc == GS_OK)
        rc = plot_quote(j, mq, sizeof mq, m);
    size_t nr = bins_in(&v->rec.avg, f0, f1), nm = bins_in(&v->model_spec, f0, f1);
    if (rc == GS_OK && (nr < 2 || nm < 2))
        rc = plot_fail(j, "plot fit: the spectra hold fewer than 2 bins over %.6g .. %.6g Hz", f0, f1);
    if (rc == GS_OK && v->explained)
        rc = plot_gp(j, "unset object 1\n");
    if (rc == GS_OK)
        rc = plot_gp(j, "unset arrow 1\nunset logscale y\nset xrange [%.12g:%.12g]\n"
                     "set autoscale y\nset key top right\n"
                     "plot '-' binary record=(%zu) format='%%float64%%float64' using 1:2 with lines lw 1.5 "
                     "lc rgb '#e08214' title %s, '-' binary record=(%zu) format='%%float64%%float64' using 1:2 "
                     "with lines lw 1 lc rgb '#1f4e99' title %s\n", f0, f1, nm, mq, nr, rq);
    if (rc == GS_OK)
        rc = send_bins(j, &v->model_spec, v->model_gain, f0, f1);
    if (rc == GS_OK)
        rc = send_bins(j, &v->rec.avg, 1, f0, f1);
    if (rc == GS_OK)
        rc = plot_gp(j, "unset multiplot\n");
    return rc;
}
