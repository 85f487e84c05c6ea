/* views.c - the lifetimes of the session's views and imported signals, and
 * the signal and span an analysis reads (see views.h, view_ops.h). */
#include "view_ops.h"
#include "strutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void views_free(analysis_views *v)
{
    spectrum_free(&v->spec);
    free(v->peaks);
    tf_map_free(&v->stft);
    tf_map_free(&v->wf);
    tf_map_free(&v->rpmmap);
    tf_map_free(&v->ordermap);
    spectrum_free(&v->orderspec);
    spectrum_free(&v->env);
    spectrum_free(&v->cep);
    tf_map_free(&v->kurt);
    memset(v, 0, sizeof *v);
}

void imported_free(imported_set *s)
{
    for (size_t i = 0; i < s->ncols; i++)
        free(s->col[i]);
    memset(s, 0, sizeof *s);
}

int view_find_signal(const gs_session *s, const char *cmd, const char *name, signal_view *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    str_copy(out->name, name, sizeof out->name);
    const imported_set *im = &s->imported;
    for (size_t i = 0; i < im->ncols; i++)
        if (!strcmp(im->names[i], name)) {
            out->x = im->col[i];
            out->n = im->n;
            out->per_sample = im->fs <= 0;
            out->fs = im->fs > 0 ? im->fs : 1;
            out->rpm_const = im->rpm;
            str_copy(out->unit, im->units[i], sizeof out->unit);
            return GS_OK;
        }
    int id = signal_find(name);
    if (id >= 0 && s->signals.n > 0) {
        out->x = s->signals.v[id];
        out->n = s->signals.n;
        out->fs = s->signals.fs;
        out->t0 = s->signals.v[S_T][0];
        out->rpm = s->signals.v[S_RPM1];
        out->from_run = 1;
        str_copy(out->unit, signal_unit(id), sizeof out->unit);
        return GS_OK;
    }
    if (s->signals.n == 0 && im->ncols == 0)
        return gs_fail(e, "%s: no signals yet: run the model (run) or import a file (import)", cmd);
    if (id >= 0)
        return gs_fail(e, "%s: signal '%s' comes from a run, and there is none yet (run)", cmd, name);
    return gs_fail(e, "%s: unknown signal '%s' (signals lists them)", cmd, name);
}

int view_find_speed(const gs_session *s, const char *cmd, const signal_view *sv, const char *name,
                    const double **rpm, gs_err *e)
{
    if (!name) {
        if (!sv->rpm)
            return gs_fail(e, "%s: '%s' has no speed signal (a run's rpm1, or rpm=NAME)", cmd, sv->name);
        *rpm = sv->rpm;
        return GS_OK;
    }
    signal_view r;
    if (view_find_signal(s, cmd, name, &r, e) != GS_OK)
        return GS_ERR;
    if (r.n != sv->n)
        return gs_fail(e, "%s: speed signal '%s' has %zu samples, '%s' %zu", cmd, name, r.n, sv->name,
                       sv->n);
    *rpm = r.x;
    return GS_OK;
}

int view_pick_span(const signal_view *sv, const char *cmd, const opt_num *from, const opt_num *to,
                   view_span *out, gs_err *e)
{
    double t_end = sv->t0 + (double)(sv->n - 1) / sv->fs;
    if ((from->given || to->given) && sv->per_sample)
        return gs_fail(e, "%s: from= and to= need a sampling rate, and '%s' has none "
                       "(import it with fs=)", cmd, sv->name);
    double a = from->given ? from->v : sv->t0, b = to->given ? to->v : t_end;
    if (a < sv->t0 - 1e-12 || b > t_end + 0.5 / sv->fs || a >= b)
        return gs_fail(e, "%s: from= and to= must lie in the signal, %.9g .. %.9g s, with from "
                       "before to", cmd, sv->t0, t_end);
    double first = ceil((a - sv->t0) * sv->fs - 1e-9), last = floor((b - sv->t0) * sv->fs + 1e-9) + 1;
    out->i0 = first < 0 ? 0 : (size_t)first;
    out->i1 = last > (double)sv->n ? sv->n : (size_t)last;
    if (out->i1 < out->i0 + 2)
        return gs_fail(e, "%s: %.9g .. %.9g s holds fewer than 2 samples", cmd, a, b);
    out->from = sv->t0 + (double)out->i0 / sv->fs;
    out->to = sv->t0 + (double)(out->i1 - 1) / sv->fs;
    return GS_OK;
}

void view_speed_over(const signal_view *sv, const view_span *sp, view_meta *m)
{
    if (sv->rpm) {
        double sum = 0;
        for (size_t i = sp->i0; i < sp->i1; i++)
            sum += sv->rpm[i];
        speed_trend_range(sv->rpm + sp->i0, sp->i1 - sp->i0, &m->rpm_lo, &m->rpm_hi);
        m->rpm_mean = sum / (double)(sp->i1 - sp->i0);
    } else if (sv->rpm_const > 0) {
        m->rpm_lo = m->rpm_hi = m->rpm_mean = sv->rpm_const;
    }
}
