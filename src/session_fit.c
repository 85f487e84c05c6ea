/* session_fit.c - `fit`: the record's features, the model run at its
 * operating point for each eccentricity the search asks for, and the cache
 * of those runs' spectra (session_fit.h). */
#define _POSIX_C_SOURCE 200809L
#include "session_fit.h"

#include "strutil.h"
#include "view_ops.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct fit_entry {
    gs_params p;                /* the run's parameters, eccentricity among them */
    size_t seglen;
    spectrum spec;              /* its model signal's power spectrum */
    double contact_loss[2];
    char model_signal[SIGSET_NAME_MAX];
    char solver[16];            /* the stepper that ran it (auto's choice named) */
} fit_entry;

typedef struct fit_state {
    stiffness_cache stiff;      /* the model runs' own: the session's stays as it is */
    int n;
    fit_entry *e[FIT_CACHE_MAX];
    fit_view last;
} fit_state;

static void view_clear(fit_view *v)
{
    fit_record_free(&v->rec);
    spectrum_free(&v->model_spec);
    memset(v, 0, sizeof *v);
}

static void state_free(void *arg)
{
    fit_state *st = arg;
    if (!st)
        return;
    for (int i = 0; i < st->n; i++) {
        spectrum_free(&st->e[i]->spec);
        free(st->e[i]);
    }
    stiffness_cache_free(&st->stiff);
    view_clear(&st->last);
    free(st);
}

static fit_state *state_of(gs_session *s, gs_err *e)
{
    if (!s->fit) {
        fit_state *st = calloc(1, sizeof *st);
        if (!st) {
            gs_fail(e, "fit: out of memory");
            return NULL;
        }
        stiffness_cache_init(&st->stiff);
        s->fit = st;
        s->fit_free = state_free;
    }
    return s->fit;
}

const fit_view *session_fit_last(const gs_session *s)
{
    const fit_state *st = s->fit;
    return st && st->last.valid ? &st->last : NULL;
}

int session_fit_cached(const gs_session *s)
{
    const fit_state *st = s->fit;
    return st ? st->n : 0;
}

static int spectrum_copy(const spectrum *a, spectrum *b, gs_err *e)
{
    *b = *a;
    b->freq = malloc(a->nbins * sizeof *b->freq);
    b->value = malloc(a->nbins * sizeof *b->value);
    if (!b->freq || !b->value) {
        free(b->freq);
        free(b->value);
        memset(b, 0, sizeof *b);
        return gs_fail(e, "fit: out of memory");
    }
    memcpy(b->freq, a->freq, a->nbins * sizeof *b->freq);
    memcpy(b->value, a->value, a->nbins * sizeof *b->value);
    return GS_OK;
}

/* What one evaluation of the objective needs. */
typedef struct fit_eval {
    fit_state *st;
    gs_params base;             /* the model's parameters but the eccentricity */
    size_t seglen;              /* the model's segments */
    int signal;                 /* its signal_id */
    const fit_lines *lines;
    const fit_record *rec;
    const gs_hooks *h;
    int runs, hits;
} fit_eval;

/* The model's spectrum at eccentricity ecc: from the cache or a run. */
static int model_at(fit_eval *v, double ecc, const fit_entry **out, gs_err *e)
{
    fit_state *st = v->st;
    gs_params p = v->base;
    p.v[P_ECC].num = ecc;
    for (int i = 0; i < st->n; i++)
        if (st->e[i]->seglen == v->seglen && !strcmp(st->e[i]->model_signal, signal_name(v->signal)) &&
            params_equal(&st->e[i]->p, &p)) {
            v->hits++;
            *out = st->e[i];
            return GS_OK;
        }
    gearbox_model m;
    if (gearbox_model_build(&st->stiff, &p, &m, e) != GS_OK)
        return gs_fail(e, "fit: the model at ecc = %.4g um: %s", ecc * 1e6, e->msg);
    run_config c = {
        .solver = (solver_kind)params_int(&p, P_SOLVER),
        .rtol = params_num(&p, P_RTOL),
        .atol = params_num(&p, P_ATOL),
        .duration = params_num(&p, P_DURATION),
        .fs = params_num(&p, P_FS),
        .settle = params_num(&p, P_SETTLE),
        .maxmem = params_num(&p, P_MAXMEM),
        .interrupt = v->h->interrupt,
    };
    signal_set sig;
    run_report rr;
    if (gearbox_run(&m, &c, &sig, &rr, e) != GS_OK)
        return gs_fail(e, "fit: the model run at ecc = %.4g um: %s", ecc * 1e6, e->msg);
    if (rr.partial || sig.partial) {
        signal_set_free(&sig);
        return gs_fail(e, "fit: interrupted (the model runs made so far are kept for the next fit)");
    }
    v->runs++;
    fit_entry *en = calloc(1, sizeof *en);
    if (!en) {
        signal_set_free(&sig);
        return gs_fail(e, "fit: out of memory");
    }
    int rc = fit_power_spectrum(sig.v[v->signal], sig.n, sig.fs, v->seglen, FIT_MODEL_SEGS, &en->spec, e);
    str_copy(en->solver, rr.solver, sizeof en->solver);
    en->contact_loss[0] = sig.contact_loss[0];
    en->contact_loss[1] = sig.contact_loss[1];
    signal_set_free(&sig);
    if (rc != GS_OK) {
        free(en);
        return GS_ERR;
    }
    en->p = p;
    en->seglen = v->seglen;
    str_copy(en->model_signal, signal_name(v->signal), sizeof en->model_signal);
    if (st->n == FIT_CACHE_MAX) {   /* the oldest goes: a cache, not results */
        spectrum_free(&st->e[0]->spec);
        free(st->e[0]);
        memmove(st->e, st->e + 1, (FIT_CACHE_MAX - 1) * sizeof st->e[0]);
        st->n--;
    }
    st->e[st->n++] = en;
    *out = en;
    return GS_OK;
}

static int objective_at(void *arg, double ecc, double *J, gs_err *e)
{
    fit_eval *v = arg;
    const fit_entry *en;
    if (model_at(v, ecc, &en, e) != GS_OK)
        return GS_ERR;
    double f[FIT_FEAT_MAX];
    fit_model_features(&en->spec, v->lines, v->rec, f);
    *J = fit_objective(v->rec, f);
    return GS_OK;
}

/* The nharm harmonics of fm1 (1 .. 2 nharm + 2) with the strongest
 * carriers in the record's spectrum whose sidebands and floors lie in its band. */
static int pick_harmonics(const double *x, size_t n, double fs, size_t seglen, fit_lines *L, int nharm, gs_err *e)
{
    spectrum sp;
    if (fit_power_spectrum(x, n, fs, seglen, 0, &sp, e) != GS_OK)
        return GS_ERR;
    int cand[FIT_HARM_MAX * 2 + 2], nc = 0;
    double pw[FIT_HARM_MAX * 2 + 2];
    for (int h = 1; h <= 2 * nharm + 2 && h <= FIT_HARM_MAX * 2 + 2; h++) {
        double top = h * L->fm1 + (L->kmax + 1) * L->fr1 + (FIT_FLOOR_HALF + 1) * sp.df;
        if (top >= fs / 2 * 0.98)
            break;
        cand[nc] = h;
        pw[nc++] = fit_line_power(&sp, h * L->fm1);
    }
    spectrum_free(&sp);
    if (nc < nharm)
        return gs_fail(e, "fit: the record's band (%.6g Hz) holds %d mesh harmonic(s) of fm1 = %.6g Hz with "
                       "their sidebands, and %d are asked (harmonics=)", fs / 2, nc, L->fm1, nharm);
    int used[FIT_HARM_MAX * 2 + 2] = {0};
    L->nharm = nharm;
    for (int j = 0; j < nharm; j++) {
        int best = -1;
        for (int i = 0; i < nc; i++)
            if (!used[i] && (best < 0 || pw[i] > pw[best]))
                best = i;
        used[best] = 1;
    }
    int j = 0;
    for (int i = 0; i < nc; i++)
        if (used[i])
            L->harm[j++] = cand[i];
    return GS_OK;
}

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int session_fit(gs_session *s, const fit_request *rq, const gs_hooks *h, const fit_view **out, gs_err *e)
{
    static const gs_hooks none;
    if (!h)
        h = &none;
    double t_start = now();
    fit_state *st = state_of(s, e);
    if (!st)
        return GS_ERR;
    signal_view sv;
    if (view_find_signal(s, "fit", rq->signal ? rq->signal : params_text(&s->params, P_SIGNAL), &sv, e) != GS_OK)
        return GS_ERR;
    if (sv.per_sample || sv.domain != DOM_TIME)
        return gs_fail(e, "fit: '%s' has no sampling rate in time (a record in seconds is needed)", sv.ref);

    fit_view v;
    memset(&v, 0, sizeof v);
    str_copy(v.signal, sv.ref, sizeof v.signal);
    if (rq->command)
        str_copy(v.command, rq->command, sizeof v.command);
    /* the operating point */
    const gs_params *own = session_params_of_set(s, sv.set);
    if (rq->rpm > 0) {
        v.rpm = rq->rpm;
        snprintf(v.rpm_source, sizeof v.rpm_source, "rpm=");
    } else if (sv.rpm) {
        double sum = 0;
        for (size_t i = 0; i < sv.n; i++)
            sum += sv.rpm[i];
        v.rpm = sum / (double)sv.n;
        snprintf(v.rpm_source, sizeof v.rpm_source, "the mean of %s", sv.set->speed_source);
    } else if (sv.rpm_const > 0) {
        v.rpm = sv.rpm_const;
        snprintf(v.rpm_source, sizeof v.rpm_source, "the set's %s", sv.set->speed_source);
    } else {
        return gs_fail(e, "fit: the set '%s' has no speed: give the pinion's as rpm=", sv.set->name);
    }
    if (rq->tin_given) {
        v.tin = rq->tin;
        str_copy(v.tin_source, "tin=", sizeof v.tin_source);
    } else if (own) {
        v.tin = params_num(own, P_TIN);
        str_copy(v.tin_source, "the run's", sizeof v.tin_source);
    } else {
        v.tin = params_num(&s->params, P_TIN);
        str_copy(v.tin_source, "the session's", sizeof v.tin_source);
    }
    /* the lines, the segments */
    fit_lines L = {0};
    L.fr1 = v.rpm / 60;
    L.fm1 = params_int(&s->params, P_Z1) * L.fr1;
    L.kmax = rq->kmax > 0 ? rq->kmax : 2;
    int nharm = rq->nharm > 0 ? rq->nharm : 3;
    if (nharm > FIT_HARM_MAX || L.kmax > FIT_K_MAX)
        return gs_fail(e, "fit: harmonics must be from 1 to %d and orders from 1 to %d, got %d and %d",
                       FIT_HARM_MAX, FIT_K_MAX, nharm, L.kmax);
    v.seg_seconds = FIT_SEG_FR1_BINS / L.fr1;
    size_t seglen = (size_t)lround(v.seg_seconds * sv.fs);
    if (seglen < 16)
        return gs_fail(e, "fit: '%s' at %.6g Hz holds %zu samples in 5 / fr1 = %.4g s; its spectra need at "
                       "least 16", sv.ref, sv.fs, seglen, v.seg_seconds);
    if (sv.n / seglen < 3)
        return gs_fail(e, "fit: '%s' lasts %.4g s; its variance needs at least 3 segments of 5 / fr1 = %.4g s "
                       "(%.4g s)", sv.ref, (double)sv.n / sv.fs, v.seg_seconds, 3 * v.seg_seconds);
    if (pick_harmonics(sv.x, sv.n, sv.fs, seglen, &L, nharm, e) != GS_OK)
        return GS_ERR;
    v.lines = L;
    if (fit_record_make(sv.x, sv.n, sv.fs, seglen, &L, &v.rec, e) != GS_OK)
        return GS_ERR;

    /* the model at the operating point */
    const char *msig = rq->model ? rq->model : (signal_find(sv.name) >= 0 ? sv.name : "ay1");
    int sid = signal_find(msig);
    if (sid < 0 || sid == S_T) {
        fit_record_free(&v.rec);
        return gs_fail(e, "fit: model must be a signal of a run (signals lists them), got '%s'", msig);
    }
    str_copy(v.model_signal, msig, sizeof v.model_signal);
    fit_eval ev = {.st = st, .base = s->params, .signal = sid, .lines = &L, .rec = &v.rec, .h = h};
    gs_params *b = &ev.base;
    double fs_mod = params_num(b, P_FS);
    ev.seglen = (size_t)lround(v.seg_seconds * fs_mod);
    v.settle = fmax(params_num(b, P_SETTLE), FIT_SETTLE);
    v.model_duration = v.settle + (double)(FIT_MODEL_SEGS * ev.seglen + 1) / fs_mod;
    b->v[P_SPEED].num = v.rpm * 2 * PI / 60;
    b->v[P_TIN].num = v.tin;
    b->v[P_RUNUP].off = 1;
    b->v[P_DURATION].num = v.model_duration;
    b->v[P_SETTLE].num = v.settle;
    gs_err pe;
    if (gearbox_check(b, &pe) != GS_OK) {
        fit_record_free(&v.rec);
        return gs_fail(e, "fit: the model at the record's operating point: %s", pe.msg);
    }
    v.threshold = fit_threshold(v.rec.nf);
    v.explained = 1;
    for (int j = 0; j < L.nharm; j++)
        if (v.rec.carrier_snr[j] < FIT_SNR_MIN) {
            v.explained = 0;
            snprintf(v.why, sizeof v.why, "its line at %dfm1 = %.6g Hz stands %.3g dB above its noise floor, "
                     "less than %d dB: the record shows no mesh of this gear train there", L.harm[j],
                     L.harm[j] * L.fm1, v.rec.carrier_snr[j], FIT_SNR_MIN);
            break;
        }
    if (!v.explained) {         /* no model run can explain a mesh the record does not show */
        v.wall = now() - t_start;
        v.valid = 1;
        v.search.npts = 0;
        view_clear(&st->last);
        st->last = v;
        *out = &st->last;
        return GS_OK;
    }
    v.search.lo = rq->range_given ? rq->lo : 0;
    v.search.hi = rq->range_given ? rq->hi : 500e-6;
    v.search.ngrid = rq->grid > 0 ? rq->grid : 9;
    v.search.tol = 1e-6;
    v.search.dJ = fit_interval_level(v.rec.nseg);
    v.search.explain_max = v.threshold;
    if (fit_search_run(&v.search, objective_at, &ev, e) != GS_OK) {
        fit_record_free(&v.rec);
        return GS_ERR;
    }
    const fit_entry *best;
    if (model_at(&ev, v.search.best, &best, e) != GS_OK) {
        fit_record_free(&v.rec);
        return GS_ERR;
    }
    ev.hits--;  /* that one was the search's */
    fit_model_features(&best->spec, &L, &v.rec, v.fmod);
    str_copy(v.solver, best->solver, sizeof v.solver);
    v.contact_loss[0] = best->contact_loss[0];
    v.contact_loss[1] = best->contact_loss[1];
    if (spectrum_copy(&best->spec, &v.model_spec, e) != GS_OK) {
        fit_record_free(&v.rec);
        return GS_ERR;
    }
    int strongest = 0;
    for (int j = 1; j < L.nharm; j++)
        if (v.rec.carrier[j] > v.rec.carrier[strongest])
            strongest = j;
    double pc = fit_line_power(&best->spec, L.harm[strongest] * L.fm1);
    v.model_gain = pc > 0 ? v.rec.carrier[strongest] / pc : 1;
    if (v.explained && v.search.Jmin > v.threshold) {
        v.explained = 0;
        snprintf(v.why, sizeof v.why, "objective %.4g at its best (ecc = %.4g um) is above %.4g, the chi-square "
                 "99.9 %% quantile for %d features", v.search.Jmin, v.search.best * 1e6, v.threshold, v.rec.nf);
    }
    v.minima = fit_search_minima(&v.search, v.threshold);
    v.runs = ev.runs;
    v.hits = ev.hits;
    v.wall = now() - t_start;
    v.valid = 1;
    view_clear(&st->last);
    st->last = v;
    *out = &st->last;
    return GS_OK;
}
