/* views.c - the lifetimes of the session's views and imported signals, and
 * the signal and span an analysis reads (see views.h, view_ops.h). */
#include "view_ops.h"
#include "strutil.h"
#include "session_ops.h"

#include <stdio.h>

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

/* name in one set: a run's own signal, or one of its columns */
static int find_in_set(const gs_sigset *set, const char *name, signal_view *out)
{
    memset(out, 0, sizeof *out);
    str_copy(out->name, name, sizeof out->name);
    snprintf(out->ref, sizeof out->ref, "%s.%s", set->name, name);
    out->set = set;
    int id = signal_find(name);
    const double *speed = NULL;
    if (set->speed == SPEED_SIGNAL) {
        if (set->run && signal_find(set->speed_col) >= 0)
            speed = set->run->v[signal_find(set->speed_col)];
        else if (sigset_find_const(set, set->speed_col))
            speed = sigset_find_const(set, set->speed_col)->x;
    }
    if (set->run && id >= 0 && set->run->n > 0) {
        out->x = set->run->v[id];
        out->n = set->run->n;
        out->fs = set->run->fs;
        out->t0 = set->run->v[S_T][0];
        out->rpm = speed;
        out->from_run = 1;
        out->serial = set->serial;
        str_copy(out->unit, signal_unit(id), sizeof out->unit);
        return 1;
    }
    const sig_column *c = sigset_find_const(set, name);
    if (!c)
        return 0;
    out->x = c->x;
    out->n = c->n;
    out->per_sample = c->fs <= 0;
    out->fs = c->fs > 0 ? c->fs : 1;
    out->t0 = c->t0;
    out->domain = c->domain;
    out->from_run = set->from_run;
    out->serial = c->serial;
    if (set->speed == SPEED_CONST)
        out->rpm_const = set->rpm_const;
    if (set->speed == SPEED_SPR)
        out->spr_const = set->spr_const;
    /* a speed signal serves the signals of its own length and sampling */
    if (speed && c->domain == DOM_TIME) {
        const sig_column *sc = sigset_find_const(set, set->speed_col);
        size_t sn = sc ? sc->n : set->run ? set->run->n : 0;
        if (sn == c->n)
            out->rpm = speed;
    }
    str_copy(out->unit, c->unit, sizeof out->unit);
    return 1;
}

int view_find_signal(const gs_session *s, const char *cmd, const char *name, signal_view *out, gs_err *e)
{
    if (s->nsets == 0)
        return gs_fail(e, "%s: no signals yet: run the model (run) or import a file (import)", cmd);
    const char *dot = strchr(name, '.');
    if (dot) {
        char setname[SIGSET_NAME_MAX];
        size_t k = (size_t)(dot - name);
        if (k >= sizeof setname)
            k = sizeof setname - 1;
        memcpy(setname, name, k);
        setname[k] = 0;
        const gs_sigset *set = session_set_find_const(s, setname[0] ? setname : "\001");
        if (!set)
            return gs_fail(e, "%s: no signal set '%s' (signals lists them)", cmd, setname);
        if (find_in_set(set, dot + 1, out))
            return GS_OK;
        return gs_fail(e, "%s: set '%s' has no signal '%s' (signals %s lists them)", cmd, setname, dot + 1,
                       setname);
    }
    const gs_sigset *cur = s->current >= 0 ? s->sets[s->current] : NULL;
    if (cur && find_in_set(cur, name, out))
        return GS_OK;
    /* not in the current set: the only other set that has it */
    int found = -1, count = 0;
    signal_view tmp;
    for (int i = 0; i < s->nsets; i++)
        if (s->sets[i] != cur && find_in_set(s->sets[i], name, &tmp)) {
            if (!count++)
                found = i;
        }
    if (count == 1) {
        find_in_set(s->sets[found], name, out);
        return GS_OK;
    }
    if (count > 1)
        return gs_fail(e, "%s: '%s' is in %d sets and not in the current one '%s': name it as SET.%s", cmd,
                       name, count, cur ? cur->name : "", name);
    if (signal_find(name) >= 0 && !session_last_run(s))
        return gs_fail(e, "%s: signal '%s' comes from a run, and there is none yet (run)", cmd, name);
    return gs_fail(e, "%s: unknown signal '%s' (signals lists them)", cmd, name);
}

int view_find_speed(const gs_session *s, const char *cmd, const signal_view *sv, const char *name,
                    const double **rpm, gs_err *e)
{
    if (!name) {
        if (!sv->rpm)
            return gs_fail(e, "%s: '%s' has no speed signal (a run's rpm1, a tacho's, or rpm=NAME)", cmd, sv->name);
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
        return gs_fail(e, "%s: t0= and t1= need a sampling rate, and '%s' has none "
                       "(import it with fs=)", cmd, sv->name);
    double a = from->given ? from->v : sv->t0, b = to->given ? to->v : t_end;
    if (a < sv->t0 - 1e-12 || b > t_end + 0.5 / sv->fs || a >= b)
        return gs_fail(e, "%s: t0= and t1= must lie in the signal, %.9g .. %.9g s, with t0 "
                       "before t1", cmd, sv->t0, t_end);
    double first = ceil((a - sv->t0) * sv->fs - 1e-9), last = floor((b - sv->t0) * sv->fs + 1e-9) + 1;
    out->i0 = first < 0 ? 0 : (size_t)first;
    out->i1 = last > (double)sv->n ? sv->n : (size_t)last;
    if (out->i1 < out->i0 + 2)
        return gs_fail(e, "%s: %.9g .. %.9g s holds fewer than 2 samples", cmd, a, b);
    out->from = sv->t0 + (double)out->i0 / sv->fs;
    out->to = sv->t0 + (double)(out->i1 - 1) / sv->fs;
    return GS_OK;
}

void view_meta_fill(view_meta *m, const signal_view *sv, const view_span *sp, const char *command)
{
    memset(m, 0, sizeof *m);
    m->valid = 1;
    str_copy(m->signal, sv->name, sizeof m->signal);
    str_copy(m->unit, sv->unit, sizeof m->unit);
    m->per_sample = sv->per_sample;
    m->fs = sv->fs;
    m->from_run = sv->from_run;
    m->from = sp->from;
    m->to = sp->to;
    m->ref = 1;
    m->serial = sv->serial;
    if (sv->set) {
        str_copy(m->set, sv->set->name, sizeof m->set);
        if (!sv->from_run)
            str_copy(m->origin, sv->set->origin, sizeof m->origin);
    }
    str_copy(m->command, command ? command : "", sizeof m->command);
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
