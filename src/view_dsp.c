/* view_dsp.c - filter, envelope, kurtogram, integrate and cepstrum as
 * session operations (view_ops.h, "measured-record diagnosis").  The
 * numbers come from the dsp modules (dsp.h); this file picks the signal
 * and span, resolves the defaults, and keeps the views and the derived
 * signals in the session.  Nothing changes on failure. */
#define _POSIX_C_SOURCE 200809L
#include "dsp.h"
#include "strutil.h"
#include "session_ops.h"
#include "view_ops.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- shared steps -------------------------------------------------------------- */

/* A signal these analyses read: sampled in time, at a known rate when
 * need_rate (integration needs physical units); without one frequencies
 * are in cycles/sample (fs 1), as in every analysis. */
static int dsp_signal(const gs_session *s, const char *cmd, const opt_text *name, int need_rate, signal_view *sv,
                      gs_err *e)
{
    const char *n = name->given ? name->v : params_text(&s->params, P_SIGNAL);
    if (view_find_signal(s, cmd, n, sv, e) != GS_OK)
        return GS_ERR;
    if (sv->per_sample && need_rate)
        return gs_fail(e, "%s: '%s' has no sampling rate, and frequencies in Hz need one (import it with fs=)",
                       cmd, sv->ref[0] ? sv->ref : sv->name);
    if (sv->domain != DOM_TIME)
        return gs_fail(e, "%s: '%s' is sampled in shaft angle, not time; %s works on time signals", cmd,
                       sv->ref[0] ? sv->ref : sv->name, cmd);
    return GS_OK;
}

/* One frequency of a band, "2000", "2kHz" or "2000Hz", into Hz; a plain
 * number in cycles/sample when per_sample. */
static int band_edge(const char *text, int per_sample, double *hz)
{
    if (per_sample) {
        char *end;
        errno = 0;
        *hz = strtod(text, &end);     /* ERANGE: 1e-400 is not a frequency of 0 */
        return *text && !*end && !errno && isfinite(*hz) ? GS_OK : GS_ERR;
    }
    gs_err pe;
    return quantity_parse(text, Q_FREQ, "Hz", "band", hz, &pe);
}

int view_band_parse(const char *cmd, const char *text, int per_sample, double band[2], gs_err *e)
{
    char *buf = strdup(text);  /* whole: a cut band would read as other numbers */
    if (!buf)
        return gs_fail(e, "%s: out of memory", cmd);
    char *colon = strchr(buf, ':');
    if (colon)
        *colon = '\0';
    int bad = !colon || band_edge(buf, per_sample, &band[0]) != GS_OK ||
              band_edge(colon + 1, per_sample, &band[1]) != GS_OK;
    free(buf);
    if (bad)
        return per_sample ? gs_fail(e, "%s: band must be LO:HI in cycles/sample (0.1:0.2; no sampling rate), got "
                                    "'%s'", cmd, text)
                          : gs_fail(e, "%s: band must be LO:HI in Hz (2000:4000 or 2kHz:4kHz), got '%s'", cmd, text);
    return GS_OK;
}

/* Without a sampling rate the numerics' checks (in Hz) are made here in
 * cycles/sample, with the unit said: lo (0: none) and hi (0.5: none). */
static int per_sample_band(const char *cmd, const signal_view *sv, int kind, const double band[2], gs_err *e)
{
    if (!sv->per_sample)
        return GS_OK;
    if (kind == FILTER_BAND && !(band[0] > 0 && band[0] < band[1] && band[1] < 0.5))
        return gs_fail(e, "%s: band '%g:%g' cycles/sample is not allowed: it needs 0 < lo < hi < 0.5 (no sampling "
                       "rate: frequencies in cycles/sample)", cmd, band[0], band[1]);
    double f = kind == FILTER_HIGH ? band[0] : band[1];
    if (kind != FILTER_BAND && !(f > 0 && f < 0.5))
        return gs_fail(e, "%s: cutoff '%g' cycles/sample is not allowed: it needs 0 < f < 0.5 (no sampling rate: "
                       "frequencies in cycles/sample)", cmd, f);
    return GS_OK;
}

static void meta_of(const gs_session *s, view_meta *m, const signal_view *sv, const view_span *sp,
                    const char *command)
{
    (void)s;
    view_meta_fill(m, sv, sp, command);
    view_speed_over(sv, sp, m);
}

/* A derived signal's name: as= (refused when it is not a name: one too
 * long is never cut into another), or the signal's with a suffix (the
 * base shortened to make room for it; the name made is said). */
static int derived_name(const char *cmd, char *out, size_t n, const opt_text *as, const char *base,
                        const char *suffix, gs_err *e)
{
    if (as->given) {
        if (strlen(as->v) >= n)     /* as the set refuses any other bad name */
            return gs_fail(e, "%s: '%s' is not a signal name: a letter, then letters, digits or _, at most %d",
                           cmd, as->v, (int)n - 1);
        str_copy(out, as->v, n);
    } else
        snprintf(out, n, "%.*s%s", (int)(n - strlen(suffix) - 1), base, suffix);
    return GS_OK;
}

/* ---- filter -------------------------------------------------------------------- */

int view_filter_compute(gs_session *s, const filter_request *rq, filter_result *r, gs_err *e)
{
    static const char cmd[] = "filter";
    signal_view sv;
    if (dsp_signal(s, cmd, &rq->signal, 0, &sv, e) != GS_OK)
        return GS_ERR;
    double band[2] = {0, 0};
    if (rq->band.given && (rq->low.given || rq->high.given))
        return gs_fail(e, "%s: give band=LO:HI, or low= and/or high=, not both", cmd);
    if (rq->band.given) {
        if (view_band_parse(cmd, rq->band.v, sv.per_sample, band, e) != GS_OK)
            return GS_ERR;
    } else if (rq->low.given || rq->high.given) {
        band[0] = rq->low.given ? rq->low.v : 0;
        band[1] = rq->high.given ? rq->high.v : 0;
    } else {
        return gs_fail(e, "%s: which band? band=LO:HI (band-pass), low=F (high-pass above F) or high=F "
                       "(low-pass below F)", cmd);
    }
    filter_kind kind = rq->band.given || (rq->low.given && rq->high.given) ? FILTER_BAND
                       : rq->low.given ? FILTER_HIGH : FILTER_LOW;
    int order = rq->order.given ? (int)rq->order.v : FILTER_ORDER_DEFAULT;
    if (per_sample_band(cmd, &sv, kind, band, e) != GS_OK)
        return GS_ERR;
    sos_filter f;
    gs_err de;
    if (butter_design(kind, order, kind == FILTER_LOW ? band[1] : band[0], band[1], sv.fs, &f, &de) != GS_OK)
        return gs_fail(e, "%s: %s", cmd, de.msg);
    double *y = malloc(sv.n * sizeof *y);
    if (!y) {
        sos_filter_free(&f);
        return gs_fail(e, "%s: out of memory for %zu samples", cmd, sv.n);
    }
    int rc = sos_filtfilt(&f, sv.x, sv.n, y, &de);
    size_t padlen = sos_padlen(&f);
    sos_filter_free(&f);
    if (rc != GS_OK) {
        free(y);
        return gs_fail(e, "%s: %s", cmd, de.msg);
    }
    static const char *const suffix[] = {[FILTER_LOW] = "_lp", [FILTER_HIGH] = "_hp", [FILTER_BAND] = "_bp"};
    char name[SIGSET_NAME_MAX], source[160], bandtext[64];
    if (derived_name(cmd, name, sizeof name, &rq->as, sv.name, suffix[kind], e) != GS_OK) {
        free(y);
        return GS_ERR;
    }
    if (kind == FILTER_BAND)
        snprintf(bandtext, sizeof bandtext, "band=%.6g:%.6g", band[0], band[1]);
    else
        snprintf(bandtext, sizeof bandtext, "%s=%.6g", kind == FILTER_HIGH ? "low" : "high",
                 kind == FILTER_HIGH ? band[0] : band[1]);
    snprintf(source, sizeof source, "filter of %.40s %s order=%d (zero-phase, order %d)", sv.name, bandtext, order,
             2 * order);
    const char *set = sv.set ? sv.set->name : NULL;
    if (session_signal_put(s, set, name, sv.unit, y, sv.n, sv.fs, sv.t0, sv.domain, source, e) != GS_OK) {
        free(y);
        return GS_ERR;
    }
    memset(r, 0, sizeof *r);
    r->kind = kind;
    r->f1 = kind == FILTER_LOW ? 0 : band[0];
    r->f2 = kind == FILTER_HIGH ? 0 : band[1];
    r->order = order;
    r->padlen = padlen;
    r->n = sv.n;
    r->fs = sv.fs;
    r->per_sample = sv.per_sample;
    str_copy(r->name, name, sizeof r->name);
    str_copy(r->set, set ? set : "", sizeof r->set);
    str_copy(r->from, sv.name, sizeof r->from);
    return GS_OK;
}

/* ---- kurtogram ----------------------------------------------------------------- */

/* The kurtogram of the span at level= (default: kurtogram_default_level). */
static int kurtogram_of(const char *cmd, const signal_view *sv, const view_span *sp,
                        const opt_int *level, kurtogram *k, gs_err *e)
{
    size_t n = sp->i1 - sp->i0;
    int lmax = kurtogram_max_level(n);
    int L = level->given ? (int)level->v : kurtogram_default_level(n);
    if (lmax < 1)
        return gs_fail(e, "%s: the span has %zu samples; a kurtogram needs at least 256", cmd, n);
    gs_err de;
    if (kurtogram_compute(sv->x + sp->i0, n, sv->fs, L, k, &de) != GS_OK)
        return gs_fail(e, "%s: %s", cmd, de.msg);
    return GS_OK;
}

/* The kurtogram as the session's view: x the level, y the cells' centres. */
static void kurtogram_keep(gs_session *s, kurtogram *k, const signal_view *sv, const view_span *sp,
                           const char *command)
{
    analysis_views *v = &s->views;
    tf_map_free(&v->kurt);
    tf_map m;
    memset(&m, 0, sizeof m);
    m.nx = k->nrows;
    m.ny = k->ncols;
    m.x = k->level;
    m.y = k->freq;
    m.v = k->k;
    m.df = k->fs / 2 / (double)k->ncols;
    v->kurt = m;
    v->kurt_best[0] = k->best_fc;
    v->kurt_best[1] = k->best_bw;
    v->kurt_best[2] = k->best_k;
    meta_of(s, &v->kurt_m, sv, sp, command);
    k->level = k->freq = k->k = NULL;   /* the view owns them now */
}

int view_kurtogram_compute(gs_session *s, const kurtogram_request *rq, kurtogram_result *r, gs_err *e)
{
    static const char cmd[] = "kurtogram";
    signal_view sv;
    view_span sp;
    if (dsp_signal(s, cmd, &rq->signal, 0, &sv, e) != GS_OK ||
        view_pick_span(&sv, cmd, &rq->from, &rq->to, &sp, e) != GS_OK)
        return GS_ERR;
    kurtogram k;
    if (kurtogram_of(cmd, &sv, &sp, &rq->level, &k, e) != GS_OK)
        return GS_ERR;
    memset(r, 0, sizeof *r);
    r->samples = sp.i1 - sp.i0;
    r->fs = sv.fs;
    r->per_sample = sv.per_sample;
    r->nlevel = k.nlevel;
    r->best_level = k.best_level;
    r->fc = k.best_fc;
    r->bw = k.best_bw;
    r->kurtosis = k.best_k;
    kurtogram_keep(s, &k, &sv, &sp, rq->command);
    kurtogram_free(&k);
    return GS_OK;
}

/* ---- envelope ------------------------------------------------------------------ */

/* The envelope spectrum of a request into *out and *m, nothing kept: the
 * kurtogram into *k when band=auto and k is not NULL (*have_k says), the
 * envelope into a new *env when as= is given and env is not NULL; the
 * signal and span into *svo, *spo. */
static int envelope_run(const gs_session *s, const envelope_request *rq, spectrum *out, view_meta *m,
                        envelope_result *r, kurtogram *k, int *have_k, double **env, signal_view *svo,
                        view_span *spo, gs_err *e)
{
    static const char cmd[] = "envelope";
    const gs_params *p = &s->params;
    const analysis_request *a = &rq->a;
    signal_view sv;
    view_span sp;
    if (have_k)
        *have_k = 0;
    if (env)
        *env = NULL;
    if (dsp_signal(s, cmd, &a->signal, 0, &sv, e) != GS_OK)
        return GS_ERR;
    spectrum_opts so;
    so.window = (window_kind)(a->window.given ? a->window.v : params_int(p, P_WINDOW));
    so.scale = (spectrum_scale)(a->scale.given ? a->scale.v : params_int(p, P_SCALE));
    so.detrend = (a->detrend.given ? a->detrend.v : params_int(p, P_DETREND)) == 0;
    so.nfft = a->nfft.given ? (size_t)a->nfft.v : (size_t)params_int(p, P_NFFT);
    so.overlap = a->overlap.given ? a->overlap.v : params_num(p, P_OVERLAP);
    int db = a->db.given ? (int)a->db.v : params_int(p, P_DB);
    double ref = 1;
    gs_err pe;
    if (a->ref.given && positive_parse(a->ref.v, "ref", sv.unit, &ref, &pe) != GS_OK)
        return gs_fail(e, "%s: %s", cmd, pe.msg);
    if (view_pick_span(&sv, cmd, &a->from, &a->to, &sp, e) != GS_OK)
        return GS_ERR;
    size_t n = sp.i1 - sp.i0;
    memset(r, 0, sizeof *r);
    double band[2];
    kurtogram kk;
    int own_k = 0;
    if (!rq->band.given || !strcmp(rq->band.v, "auto")) {
        if (kurtogram_of(cmd, &sv, &sp, &rq->level, &kk, e) != GS_OK)
            return GS_ERR;
        own_k = 1;
        /* a band at either end of 0 .. fs/2 reaches it exactly: no edge there */
        band[0] = kk.best_fc - kk.best_bw / 2;
        band[1] = kk.best_fc + kk.best_bw / 2;
        if (band[0] < 1e-9 * sv.fs)
            band[0] = 0;
        if (band[1] > sv.fs / 2 * (1 - 1e-12))
            band[1] = sv.fs / 2;
        r->auto_band = 1;
        r->kurt_level = kk.best_level;
        r->kurtosis = kk.best_k;
        r->nlevel = kk.nlevel;
    } else if (rq->level.given) {
        return gs_fail(e, "%s: level= is the kurtogram's, for band=auto; a band was given", cmd);
    } else if (view_band_parse(cmd, rq->band.v, sv.per_sample, band, e) != GS_OK) {
        return GS_ERR;
    } else if (sv.per_sample && !(band[0] >= 0 && band[0] < band[1] && band[1] <= 0.5)) {
        return gs_fail(e, "%s: band '%g:%g' cycles/sample is not allowed: it needs 0 <= lo < hi <= 0.5 (no sampling "
                       "rate: frequencies in cycles/sample)", cmd, band[0], band[1]);
    }
    int order = rq->order.given ? (int)rq->order.v : FILTER_ORDER_DEFAULT;
    double *ev = env && rq->as.given ? malloc(n * sizeof *ev) : NULL;
    gs_err de;
    int rc = env && rq->as.given && !ev ? gs_fail(&de, "out of memory for %zu samples", n)
             : envelope_spectrum(sv.x + sp.i0, n, sv.fs, band, order, &so, out, ev, &de);
    if (rc != GS_OK) {
        free(ev);
        if (own_k)
            kurtogram_free(&kk);
        return gs_fail(e, "%s: %s", cmd, de.msg);
    }
    if (own_k && k) {
        *k = kk;
        *have_k = 1;
    } else if (own_k) {
        kurtogram_free(&kk);
    }
    if (env)
        *env = ev;
    meta_of(s, m, &sv, &sp, a->command);
    m->db = db;
    m->ref = ref;
    r->band[0] = band[0] > 0 ? band[0] : 0;
    r->band[1] = band[1] < sv.fs / 2 ? band[1] : sv.fs / 2;
    r->filtered = band[0] > 0 || band[1] < sv.fs / 2;
    r->order = order;
    r->samples = n;
    r->fs = sv.fs;
    r->per_sample = sv.per_sample;
    r->so = so;
    r->so.nfft = out->nfft;
    size_t best = 1;
    for (size_t i = 1; i < out->nbins; i++)
        if (out->value[i] > out->value[best])
            best = i;
    r->strongest = best;
    *svo = sv;
    *spo = sp;
    return GS_OK;
}

int view_envelope_make(const gs_session *s, const envelope_request *rq, spectrum *out, view_meta *m,
                       envelope_result *r, gs_err *e)
{
    signal_view sv;
    view_span sp;
    return envelope_run(s, rq, out, m, r, NULL, NULL, NULL, &sv, &sp, e);
}

int view_envelope_compute(gs_session *s, const envelope_request *rq, envelope_result *r, gs_err *e)
{
    spectrum out;
    view_meta m;
    kurtogram k;
    int have_k;
    double *env;
    signal_view sv;
    view_span sp;
    if (envelope_run(s, rq, &out, &m, r, &k, &have_k, &env, &sv, &sp, e) != GS_OK)
        return GS_ERR;
    if (env) {
        char source[160];
        snprintf(source, sizeof source, "envelope of %.40s band=%.6g:%.6g order=%d", sv.name, r->band[0],
                 r->band[1], r->order);
        const char *set = sv.set ? sv.set->name : NULL;
        if (session_signal_put(s, set, rq->as.v, sv.unit, env, r->samples, sv.fs, sp.from, DOM_TIME, source, e) !=
            GS_OK) {
            free(env);
            spectrum_free(&out);
            if (have_k)
                kurtogram_free(&k);
            return GS_ERR;
        }
        str_copy(r->as, rq->as.v, sizeof r->as);
    }
    analysis_views *v = &s->views;
    spectrum_free(&v->env);
    v->env = out;
    v->env_band[0] = r->band[0];
    v->env_band[1] = r->band[1];
    v->env_m = m;
    views_spectral_made(v, SPECTRAL_ENVELOPE);
    if (have_k) {
        kurtogram_keep(s, &k, &sv, &sp, rq->a.command);
        kurtogram_free(&k);
    }
    return GS_OK;
}

/* ---- integrate ------------------------------------------------------------------ */

double view_accel_factor(const char *unit)
{
    if (!strcmp(unit, "g"))
        return STANDARD_GRAVITY;
    if (!strcmp(unit, "m/s^2") || !strcmp(unit, "m/s2"))
        return 1;
    if (!strcmp(unit, "mm/s^2") || !strcmp(unit, "mm/s2"))
        return 1e-3;
    return 0;
}

int view_integrate_compute(gs_session *s, const integrate_request *rq, integrate_result *r, gs_err *e)
{
    static const char cmd[] = "integrate";
    signal_view sv;
    if (dsp_signal(s, cmd, &rq->signal, 1, &sv, e) != GS_OK)
        return GS_ERR;
    double k = view_accel_factor(sv.unit);
    if (k == 0)
        return gs_fail(e, "%s: '%s' is in '%s', not an acceleration: it needs g or m/s^2 (import unit= says "
                       "what a record is in)", cmd, sv.name, sv.unit[0] ? sv.unit : "no unit");
    double band[2] = {ISO_VELOCITY_LO, ISO_VELOCITY_HI};
    if (rq->band.given && view_band_parse(cmd, rq->band.v, 0, band, e) != GS_OK)
        return GS_ERR;
    int times = rq->to.given && rq->to.v == INTEGRATE_TO_DISPLACEMENT ? 2 : 1;
    double *y = malloc(sv.n * sizeof *y);
    if (!y)
        return gs_fail(e, "%s: out of memory for %zu samples", cmd, sv.n);
    gs_err de;
    if (freq_integrate(sv.x, sv.n, sv.fs, k, times, band[0], band[1], y, &de) != GS_OK) {
        free(y);
        return gs_fail(e, "%s: %s", cmd, de.msg);
    }
    double ss = 0;
    for (size_t i = 0; i < sv.n; i++)
        ss += y[i] * y[i];
    memset(r, 0, sizeof *r);
    r->rms = sqrt(ss / (double)sv.n);
    r->iso_ok = iso_velocity_rms(sv.x, sv.n, sv.fs, k, &r->iso_rms, &de) == GS_OK;
    if (!r->iso_ok)
        str_copy(r->iso_note, de.msg, sizeof r->iso_note);
    char name[SIGSET_NAME_MAX], source[160];
    const char *unit = times == 1 ? "mm/s" : "um";
    if (derived_name("integrate", name, sizeof name, &rq->as, sv.name, times == 1 ? "_vel" : "_disp", e) !=
        GS_OK) {
        free(y);
        return GS_ERR;
    }
    snprintf(source, sizeof source, "integrate of %.40s to=%s band=%.6g:%.6g (frequency domain)", sv.name,
             times == 1 ? "velocity" : "displacement", band[0], band[1]);
    const char *set = sv.set ? sv.set->name : NULL;
    if (session_signal_put(s, set, name, unit, y, sv.n, sv.fs, sv.t0, DOM_TIME, source, e) != GS_OK) {
        free(y);
        return GS_ERR;
    }
    r->times = times;
    r->band[0] = band[0];
    r->band[1] = band[1];
    r->n = sv.n;
    r->fs = sv.fs;
    r->to_mps2 = k;
    str_copy(r->name, name, sizeof r->name);
    str_copy(r->unit, unit, sizeof r->unit);
    str_copy(r->from, sv.name, sizeof r->from);
    str_copy(r->from_unit, sv.unit, sizeof r->from_unit);
    str_copy(r->set, set ? set : "", sizeof r->set);
    return GS_OK;
}

/* ---- cepstrum ------------------------------------------------------------------- */

int view_cepstrum_compute(gs_session *s, const cepstrum_request *rq, cepstrum_result *r, gs_err *e)
{
    static const char cmd[] = "cepstrum";
    signal_view sv;
    view_span sp;
    if (dsp_signal(s, cmd, &rq->signal, 0, &sv, e) != GS_OK ||
        view_pick_span(&sv, cmd, &rq->from, &rq->to, &sp, e) != GS_OK)
        return GS_ERR;
    spectrum c;
    gs_err de;
    if (cepstrum_compute(sv.x + sp.i0, sp.i1 - sp.i0, sv.fs, &c, &de) != GS_OK)
        return gs_fail(e, "%s: %s", cmd, de.msg);
    analysis_views *v = &s->views;
    spectrum_free(&v->cep);
    v->cep = c;
    meta_of(s, &v->cep_m, &sv, &sp, rq->command);
    v->cep_m.unit[0] = '\0';           /* a logarithm's: no unit */
    views_spectral_made(v, SPECTRAL_CEPSTRUM);
    memset(r, 0, sizeof *r);
    r->samples = sp.i1 - sp.i0;
    r->fs = sv.fs;
    r->per_sample = sv.per_sample;
    /* the strongest rahmonic past the first millisecond, where the
     * cepstrum of the spectrum's overall shape (its low quefrencies) lies */
    size_t k0 = (size_t)ceil(1e-3 * sv.fs), best = k0;
    if (k0 < 2)
        k0 = best = 2;
    for (size_t k = k0; k < c.nbins; k++)
        if (c.value[k] > c.value[best])
            best = k;
    r->strongest = best < c.nbins ? best : c.nbins - 1;
    return GS_OK;
}
