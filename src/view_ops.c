/* view_ops.c - spectrum, peaks, stft, waterfall, rpmmap, ordermap and
 * orderspectrum as session operations (see view_ops.h).  The numbers come
 * from analysis.c; this file picks the signal and span, takes the defaults
 * from the analysis parameters, and keeps the result in the session. */
#define _POSIX_C_SOURCE 200809L
#include "view_ops.h"
#include "strutil.h"
#include "labels.h"
#include "session_ops.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* An analysis's signal, span and spectral options, defaults resolved. */
typedef struct analysis_setup {
    signal_view sv;
    spectrum_opts so;
    int db;
    double ref;
    view_span span;
} analysis_setup;

/* The signal, then the common options with this command's defaults (the
 * span is picked apart: some commands check their own options first). */
static int analysis_open(const gs_session *s, const char *cmd, const analysis_request *a,
                         size_t nfft_default, double overlap_default, analysis_setup *o, gs_err *e)
{
    const gs_params *p = &s->params;
    memset(o, 0, sizeof *o);
    if (view_find_signal(s, cmd, a->signal.given ? a->signal.v : params_text(p, P_SIGNAL), &o->sv, e) != GS_OK)
        return GS_ERR;
    o->so.window = (window_kind)(a->window.given ? a->window.v : params_int(p, P_WINDOW));
    o->so.scale = (spectrum_scale)(a->scale.given ? a->scale.v : params_int(p, P_SCALE));
    o->so.detrend = (a->detrend.given ? a->detrend.v : params_int(p, P_DETREND)) == 0;
    o->so.nfft = a->nfft.given ? (size_t)a->nfft.v
                 : params_int(p, P_NFFT) ? (size_t)params_int(p, P_NFFT) : nfft_default;
    o->so.overlap = a->overlap.given ? a->overlap.v : overlap_default;
    o->db = a->db.given ? (int)a->db.v : params_int(p, P_DB);
    o->ref = 1;
    gs_err pe;
    if (a->ref.given && positive_parse(a->ref.v, "ref", o->sv.unit, &o->ref, &pe) != GS_OK)
        return gs_fail(e, "%s: %s", cmd, pe.msg);
    return GS_OK;
}

static int analysis_span(const char *cmd, const analysis_request *a, analysis_setup *o, gs_err *e)
{
    return view_pick_span(&o->sv, cmd, &a->from, &a->to, &o->span, e);
}

static void meta_fill(const gs_session *s, view_meta *m, const analysis_setup *o, const char *command)
{
    (void)s;
    view_meta_fill(m, &o->sv, &o->span, command);
    m->db = o->db;
    m->ref = o->ref;
}

static void result_fill(analysis_result *r, const analysis_setup *o)
{
    r->samples = o->span.i1 - o->span.i0;
    r->fs = o->sv.fs;
    r->so = o->so;
}

static size_t strongest_bin(const spectrum *sp)
{
    size_t best = 1;
    for (size_t k = 1; k < sp->nbins; k++)
        if (sp->value[k] > sp->value[best])
            best = k;
    return best;
}

/* v rounded to an even count, at least 2; a value too large for llround
 * (or not finite) gives a count larger than any signal, which the length
 * checks refuse. */
#define COUNT_HUGE 4e15
static size_t even_round(double v)
{
    if (!(v < COUNT_HUGE))
        return (size_t)COUNT_HUGE;
    size_t n = (size_t)llround(v / 2) * 2;
    return n < 2 ? 2 : n;
}

/* Refuse what would take more than maxmem, before allocating it: bytes is
 * an estimate in double (no size_t product can wrap), opt the option that
 * sized it and hint what to change. */
static int mem_check(const gs_session *s, const char *cmd, const char *opt, double bytes, const char *hint,
                     gs_err *e)
{
    double cap = params_num(&s->params, P_MAXMEM);     /* bytes */
    if (bytes > cap)
        return gs_fail(e, "%s: %s would take %.4g MiB, more than maxmem %.6g MiB (%s, or raise maxmem)", cmd,
                       opt, bytes / 1048576, cap / 1048576, hint);
    return GS_OK;
}

/* The bytes of a map of nx frames of nfft-sample transforms (the values,
 * both axes, and each worker's frame and transform). */
static double map_bytes(double nx, double nfft)
{
    if (nx < 1)
        return 0;   /* no frame: the length check says why */
    double ny = nfft / 2 + 1;
    return nx * ny * sizeof(double) + (nx + ny) * sizeof(double) + 4 * nfft * 2 * sizeof(double);
}

/* The frames of nfft samples stepping by nfft (1 - overlap) in n (as
 * stft_compute counts them). */
static double frames_of(size_t n, size_t nfft, double overlap)
{
    if (nfft > n)
        return 0;
    double ov = floor(overlap * (double)nfft + 0.5);
    double step = ov < (double)nfft ? (double)nfft - ov : 1;
    return 1 + floor((double)(n - nfft) / step);
}

/* ---- spectrum and peaks ---------------------------------------------------- */

int view_spectrum_make(const gs_session *s, const spectrum_request *rq, spectrum *out, view_meta *m,
                       spectrum_result *r, gs_err *e)
{
    analysis_setup o;
    if (analysis_open(s, "spectrum", &rq->a, 0, params_num(&s->params, P_OVERLAP), &o, e) != GS_OK ||
        analysis_span("spectrum", &rq->a, &o, e) != GS_OK)
        return GS_ERR;
    gs_err ae;
    if (spectrum_compute(o.sv.x + o.span.i0, o.span.i1 - o.span.i0, o.sv.fs, &o.so, out, &ae) != GS_OK)
        return gs_fail(e, "spectrum: %s", ae.msg);
    meta_fill(s, m, &o, rq->a.command);
    view_speed_over(&o.sv, &o.span, m);
    result_fill(&r->a, &o);
    r->strongest = strongest_bin(out);
    return GS_OK;
}

int view_spectrum_compute(gs_session *s, const spectrum_request *rq, spectrum_result *r, gs_err *e)
{
    spectrum sp;
    view_meta m;
    if (view_spectrum_make(s, rq, &sp, &m, r, e) != GS_OK)
        return GS_ERR;
    spectrum_free(&s->views.spec);
    s->views.spec = sp;
    s->views.spec_m = m;
    views_spectral_made(&s->views, SPECTRAL_SPECTRUM);
    return GS_OK;
}

int view_spectral(const analysis_views *v, spectral_kind k, spectral_view *out)
{
    memset(out, 0, sizeof *out);
    out->kind = k;
    switch (k) {
    case SPECTRAL_SPECTRUM:
        *out = (spectral_view){k, "spectrum", &v->spec_m, &v->spec, "freq", "Hz"};
        break;
    case SPECTRAL_ORDERSPECTRUM:
        *out = (spectral_view){k, "orderspectrum", &v->orderspec_m, &v->orderspec, "order", "order"};
        break;
    case SPECTRAL_ENVELOPE:
        *out = (spectral_view){k, "envelope", &v->env_m, &v->env, "freq", "Hz"};
        break;
    case SPECTRAL_CEPSTRUM:
        *out = (spectral_view){k, "cepstrum", &v->cep_m, &v->cep, "quefrency", "s"};
        break;
    default:
        return GS_ERR;
    }
    if (out->m->per_sample)
        out->axis_unit = k == SPECTRAL_CEPSTRUM ? "samples" : k == SPECTRAL_ORDERSPECTRUM ? "order" : "cycles/sample";
    return out->m->valid ? GS_OK : GS_ERR;
}

/* f0= or f1= of peaks in the view's abscissa: Hz (with units) for a
 * spectrum, orders for an order spectrum, s for a cepstrum. */
static int band_edge(const spectral_view *w, const char *name, const char *text, double *out, gs_err *e)
{
    gs_err qe;
    if (w->kind == SPECTRAL_ORDERSPECTRUM || w->m->per_sample) {
        char *end;
        errno = 0;
        double d = strtod(text, &end);
        if (!*text || *end || errno || !isfinite(d) || d < 0)
            return gs_fail(e, "peaks: %s must be a number of %s (the %s's abscissa), got '%s'", name,
                           w->axis_unit, w->name, text);
        *out = d;
        return GS_OK;
    }
    quantity_kind q = w->kind == SPECTRAL_CEPSTRUM ? Q_TIME : Q_FREQ;
    if (quantity_parse(text, q, q == Q_TIME ? "s" : "Hz", name, out, &qe) != GS_OK)
        return gs_fail(e, "peaks: %s", qe.msg);
    return GS_OK;
}

int view_peaks_compute(gs_session *s, const peaks_request *rq, peaks_result *r, gs_err *e)
{
    analysis_views *v = &s->views;
    spectral_view w;
    if (view_spectral(v, (spectral_kind)v->spectral_last, &w) != GS_OK)
        return gs_fail(e, "peaks: no spectrum yet: compute one first (spectrum, envelope, orderspectrum or "
                       "cepstrum)");
    long n = rq->n.given ? rq->n.v : PEAKS_N_DEFAULT;
    double min_value = 0;
    const spectrum *full = w.sp;
    const view_meta *sm = w.m;
    if (rq->min_db.given) {
        const char *t = rq->min_db.v;
        char *end;
        errno = 0;
        double d = strtod(t, &end);
        /* bounded so that the level, 10^(d/20), is a finite number */
        if (!*t || *end || errno || !isfinite(d) || fabs(d) > PEAKS_MIN_DB_MAX)
            return gs_fail(e, "peaks: min_db must be a level in dB re %g %s from %g to %g, got '%s'", sm->ref,
                           sm->unit, -PEAKS_MIN_DB_MAX, PEAKS_MIN_DB_MAX, t);
        min_value = sm->ref * pow(10, d / (scale_is_power(full->opts.scale) ? 10 : 20));
    }
    /* the band: the bins [k0, k1) searched, each peak's neighbours inside */
    double lo = full->freq[0], hi = full->freq[full->nbins - 1];
    if (rq->f0.given && band_edge(&w, "f0", rq->f0.v, &lo, e) != GS_OK)
        return GS_ERR;
    if (rq->f1.given && band_edge(&w, "f1", rq->f1.v, &hi, e) != GS_OK)
        return GS_ERR;
    size_t k0 = 0, k1 = full->nbins;
    while (k0 < full->nbins && full->freq[k0] < lo)
        k0++;
    while (k1 > k0 && full->freq[k1 - 1] > hi)
        k1--;
    if (k1 < k0 + 3)
        return gs_fail(e, "peaks: f0= .. f1= must hold at least 3 bins of the %s (%.6g .. %.6g %s, bins %.6g %s "
                       "apart)", w.name, full->freq[0], full->freq[full->nbins - 1], w.axis_unit, full->df,
                       w.axis_unit);
    spectrum band = *full;
    band.freq = full->freq + k0;
    band.value = full->value + k0;
    band.nbins = k1 - k0;
    spectral_peak *pk = malloc((size_t)n * sizeof *pk);
    if (!pk)
        return gs_fail(e, "peaks: out of memory");
    size_t count = peaks_find(&band, min_value, pk, (size_t)n);
    for (size_t i = 0; i < count; i++)
        pk[i].bin += k0;
    /* labels: from the set's machine, at one speed (steady over the span) */
    int labelled = 0;
    machine mach;
    memset(&mach, 0, sizeof mach);
    kinematics kin;
    memset(&kin, 0, sizeof kin);
    double tol = full->df * (w.kind == SPECTRAL_CEPSTRUM ? 2 : 1), shaft = sm->rpm_mean / 60;
    const gs_sigset *set = session_set_find_const(s, sm->set[0] ? sm->set : "\001");
    label_domain dom = w.kind == SPECTRAL_ORDERSPECTRUM ? LABEL_ORDER
                       : w.kind == SPECTRAL_CEPSTRUM ? LABEL_QUEFRENCY : LABEL_HZ;
    if (set)
        mach = set->mach;
    if (!set) {
        snprintf(r->note, sizeof r->note, "the set '%s' was dropped: the peaks are unlabelled", sm->set);
    } else if (!mach.has_gears && !mach.has_bearing) {
        snprintf(r->note, sizeof r->note, "set '%s' has no machine (no gears, no bearing): the peaks are "
                 "unlabelled (import with bpfi= ... or teeth=, or set the bearing before import)", set->name);
    } else if (sm->per_sample && dom != LABEL_ORDER && set->speed == SPEED_SPR) {
        /* no rate, but the shaft's period in samples: the labels in cycles/sample */
        shaft = 1 / set->spr_const;
        if (mach.has_gears)
            kinematics_at(60 * shaft, mach.z[0], mach.z[1], mach.z[2], mach.z[3], &kin);
        peaks_label_machine(pk, count, &mach, shaft, tol, dom);
        labelled = 1;
    } else if (sm->per_sample && dom != LABEL_ORDER) {
        snprintf(r->note, sizeof r->note, "no sampling rate: the peaks are unlabelled (import spr= gives the "
                 "shaft's period in samples)");
    } else if (dom != LABEL_ORDER && sm->rpm_mean <= 0) {
        snprintf(r->note, sizeof r->note, "'%s' has no speed: the peaks are unlabelled (import rpm= gives one)",
                 sm->signal);
    } else if (dom != LABEL_ORDER && sm->rpm_hi - sm->rpm_lo > 0.01 * sm->rpm_mean) {
        snprintf(r->note, sizeof r->note, "the speed varies over the span (%.6g .. %.6g rpm): the peaks are "
                 "unlabelled (orderspectrum and rpmmap follow a varying speed)", sm->rpm_lo, sm->rpm_hi);
    } else {
        if (mach.has_gears)
            kinematics_at(dom == LABEL_ORDER ? 60 : sm->rpm_mean, mach.z[0], mach.z[1], mach.z[2], mach.z[3], &kin);
        peaks_label_machine(pk, count, &mach, dom == LABEL_ORDER ? 1 : shaft, tol, dom);
        labelled = 1;
    }
    free(v->peaks);
    v->peaks = pk;
    v->npeaks = count;
    v->labelled = labelled;
    v->mach = mach;
    v->kin = kin;
    v->shaft_hz = shaft;
    v->tol = tol;
    v->peaks_m = *sm;
    v->peaks_kind = w.kind;
    v->peaks_of = v->spectral_made[w.kind];
    str_copy(v->peaks_m.command, rq->command ? rq->command : "", sizeof v->peaks_m.command);
    return GS_OK;
}

/* ---- stft and waterfall ---------------------------------------------------- */

int view_stft_compute(gs_session *s, const stft_request *rq, stft_result *r, gs_err *e)
{
    analysis_setup o;
    if (analysis_open(s, "stft", &rq->a, STFT_NFFT_DEFAULT, MAP_OVERLAP_DEFAULT, &o, e) != GS_OK ||
        analysis_span("stft", &rq->a, &o, e) != GS_OK)
        return GS_ERR;
    if (mem_check(s, "stft", "nfft= and overlap=",
                  map_bytes(frames_of(o.span.i1 - o.span.i0, o.so.nfft, o.so.overlap), (double)o.so.nfft),
                  "lower nfft= or overlap=, or shorten t0..t1", e) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err ae;
    if (stft_compute(o.sv.x + o.span.i0, o.span.i1 - o.span.i0, o.sv.fs, o.span.from, &o.so, &m, &ae) != GS_OK)
        return gs_fail(e, "stft: %s", ae.msg);
    tf_map_free(&s->views.stft);
    s->views.stft = m;
    meta_fill(s, &s->views.stft_m, &o, rq->a.command);
    view_speed_over(&o.sv, &o.span, &s->views.stft_m);
    result_fill(&r->a, &o);
    return GS_OK;
}

int view_waterfall_compute(gs_session *s, const waterfall_request *rq, waterfall_result *r, gs_err *e)
{
    analysis_setup o;
    if (analysis_open(s, "waterfall", &rq->a, WATERFALL_NFFT_DEFAULT, 0, &o, e) != GS_OK)
        return GS_ERR;
    long slices = rq->slices.given ? rq->slices.v : WATERFALL_SLICES_DEFAULT;
    int by_rpm = rq->axis.given && rq->axis.v == WATERFALL_RPM;
    if (by_rpm && !o.sv.rpm)
        return gs_fail(e, "waterfall: axis=rpm needs the speed of a run, and '%s' has none", o.sv.name);
    if (analysis_span("waterfall", &rq->a, &o, e) != GS_OK)
        return GS_ERR;
    if (o.so.nfft <= o.span.i1 - o.span.i0 && mem_check(s, "waterfall", "slices= and nfft=", map_bytes((double)slices, (double)o.so.nfft),
                  "lower slices= or nfft=", e) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err ae;
    if (waterfall_compute(o.sv.x + o.span.i0, o.span.i1 - o.span.i0, o.sv.fs, o.span.from,
                          by_rpm ? o.sv.rpm + o.span.i0 : NULL, &o.so, (size_t)slices, &m, &ae) != GS_OK)
        return gs_fail(e, "waterfall: %s", ae.msg);
    tf_map_free(&s->views.wf);
    s->views.wf = m;
    s->views.wf_rpm = by_rpm;
    meta_fill(s, &s->views.wf_m, &o, rq->a.command);
    view_speed_over(&o.sv, &o.span, &s->views.wf_m);
    result_fill(&r->a, &o);
    return GS_OK;
}

/* ---- rpm and order maps ---------------------------------------------------- */

int view_rpmmap_compute(gs_session *s, const rpmmap_request *rq, rpmmap_result *r, gs_err *e)
{
    analysis_setup o;
    if (analysis_open(s, "rpmmap", &rq->a, RPMMAP_NFFT_DEFAULT, MAP_OVERLAP_DEFAULT, &o, e) != GS_OK)
        return GS_ERR;
    const double *rpm;
    if (view_find_speed(s, "rpmmap", &o.sv, rq->rpm.given ? rq->rpm.v : NULL, &rpm, e) != GS_OK)
        return GS_ERR;
    if (rq->res.given) {
        if (rq->a.nfft.given)
            return gs_fail(e, "rpmmap: give res= or nfft=, not both");
        if (!(rq->res.v > 0))
            return gs_fail(e, "rpmmap: res must be positive, got %g Hz", rq->res.v);
        o.so.nfft = even_round(o.sv.fs / rq->res.v);
    }
    rpmmap_mode mode = rq->mode.given ? (rpmmap_mode)rq->mode.v : RPMMAP_TIME;
    if (analysis_span("rpmmap", &rq->a, &o, e) != GS_OK)
        return GS_ERR;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = o.span.i0; i < o.span.i1; i++) {
        lo = rpm[i] < lo ? rpm[i] : lo;
        hi = rpm[i] > hi ? rpm[i] : hi;
    }
    double binwidth = (hi - lo) / 50;
    if (rq->binwidth.given) {
        if (mode != RPMMAP_BINS)
            return gs_fail(e, "rpmmap: binwidth= applies to mode=bins");
        binwidth = rq->binwidth.v * 60 / (2 * 3.14159265358979323846);     /* rad/s to rpm */
        if (!(binwidth > 0))
            return gs_fail(e, "rpmmap: binwidth must be positive, got %g rpm", binwidth);
    }
    double frames = frames_of(o.span.i1 - o.span.i0, o.so.nfft, o.so.overlap);
    if (mem_check(s, "rpmmap", rq->res.given ? "res= and overlap=" : "nfft= and overlap=",
                  map_bytes(frames, (double)o.so.nfft), rq->res.given ? "raise res= or lower overlap="
                  : "lower nfft= or overlap=", e) != GS_OK)
        return GS_ERR;
    if (mode == RPMMAP_BINS &&
        mem_check(s, "rpmmap", "binwidth=", map_bytes(frames + (hi - lo) / binwidth + 2, (double)o.so.nfft),
                  "raise binwidth=", e) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err ae;
    if (rpmmap_compute(o.sv.x + o.span.i0, rpm + o.span.i0, o.span.i1 - o.span.i0, o.sv.fs, &o.so, mode,
                       binwidth, &m, &ae) != GS_OK)
        return gs_fail(e, "rpmmap: %s", ae.msg);
    tf_map_free(&s->views.rpmmap);
    s->views.rpmmap = m;
    s->views.rpmmap_bins = mode == RPMMAP_BINS;
    view_meta *vm = &s->views.rpmmap_m;
    meta_fill(s, vm, &o, rq->a.command);
    vm->rpm_lo = lo;
    vm->rpm_hi = hi;
    r->binwidth = binwidth;
    result_fill(&r->a, &o);
    return GS_OK;
}

/* The angle-domain signal of ordermap and orderspectrum, and the frame
 * length of res= in the setup's nfft. */
static int order_open(const gs_session *s, const char *cmd, const order_request *rq, double res_default,
                      double overlap_default, analysis_setup *o, order_signal *os, order_result *r,
                      gs_err *e)
{
    if (analysis_open(s, cmd, &rq->a, 0, overlap_default, o, e) != GS_OK)
        return GS_ERR;
    if (rq->a.nfft.given)
        return gs_fail(e, "%s: the frame length is set by res= (in orders), not nfft=", cmd);
    if (o->sv.per_sample)
        return gs_fail(e, "%s: order tracking needs a sampling rate, and '%s' has none", cmd, o->sv.name);
    const double *rpm;
    double *steady = NULL;
    if (!rq->rpm.given && !o->sv.rpm && o->sv.rpm_const > 0) {
        /* a record of a constant speed (import rpm=): its orders are its
         * frequencies over the shaft rate, the angle a straight line */
        steady = malloc(o->sv.n * sizeof *steady);
        if (!steady)
            return gs_fail(e, "%s: out of memory", cmd);
        for (size_t i = 0; i < o->sv.n; i++)
            steady[i] = o->sv.rpm_const;
        rpm = steady;
    } else if (view_find_speed(s, cmd, &o->sv, rq->rpm.given ? rq->rpm.v : NULL, &rpm, e) != GS_OK) {
        return GS_ERR;
    }
    double res = rq->res.given ? rq->res.v : res_default;
    if (analysis_span(cmd, &rq->a, o, e) != GS_OK) {
        free(steady);
        return GS_ERR;
    }
    double hi = 0, lo = INFINITY, revs = 0;
    for (size_t i = o->span.i0; i < o->span.i1; i++) {
        hi = fmax(hi, rpm[i]);
        lo = fmin(lo, rpm[i]);
        if (i > o->span.i0)
            revs += (rpm[i - 1] + rpm[i]) / (2 * 60 * o->sv.fs);
    }
    /* by default the orders every speed of the span shows below fs/2 */
    double orders = rq->orders.given ? rq->orders.v : hi > 0 ? floor(0.5 * o->sv.fs / (hi / 60)) : 0;
    if (rq->orders.given && orders < res) {
        free(steady);
        return gs_fail(e, "%s: orders must be at least res= (%g orders), got %g", cmd, res, orders);
    }
    size_t n = o->span.i1 - o->span.i0;
    if (lo > 0 && isfinite(revs)) {
        /* what order_resample and the transform will take, before they do */
        if (revs < 1 / res) {
            free(steady);
            return gs_fail(e, "%s: a resolution of %g orders needs frames of %.3g revolutions, and the "
                           "span covers %.3g (raise res=)", cmd, res, 1 / res, revs);
        }
        double spr = 2 * ceil(0.5 * o->sv.fs / (lo / 60)), m = floor(revs * spr) + 1;
        double bytes = (double)n * sizeof(double) + 2 * m * sizeof(double);
        double D = orders > 0 ? floor(spr / (2.56 * orders)) : 0;
        if (D >= 2) {
            bytes += (24 * D + 1) * sizeof(double) + 2 * (m / D + 1) * sizeof(double);
            m = m / D + 1;
            spr /= D;
        }
        double nfft = 2 * fmax(1, floor(spr / res / 2 + 0.5));
        bytes += map_bytes(nfft < m ? 1 + (m - nfft) / fmax(1, nfft - floor(o->so.overlap * nfft + 0.5)) : 1,
                           nfft);
        char opt[96];
        snprintf(opt, sizeof opt, "orders=%g with res=%g", orders, res);
        if (mem_check(s, cmd, opt, bytes, "raise orders= or res=, or shorten t0..t1", e) != GS_OK) {
            free(steady);
            return GS_ERR;
        }
    }
    gs_err ae;
    int rc = order_resample(o->sv.x + o->span.i0, rpm + o->span.i0, n, o->sv.fs, orders, os, &ae);
    free(steady);
    if (rc != GS_OK)
        return gs_fail(e, "%s: %s", cmd, ae.msg);
    o->so.nfft = even_round(os->spr / res);
    if (o->so.nfft > os->n) {
        double revs = os->revs;
        order_signal_free(os);
        return gs_fail(e, "%s: a resolution of %g orders needs frames of %.3g revolutions, and the "
                       "span covers %.3g (raise res=)", cmd, res, 1 / res, revs);
    }
    result_fill(&r->a, o);
    r->revs = os->revs;
    r->spr = os->spr;
    r->orders = orders;
    return GS_OK;
}

int view_ordermap_compute(gs_session *s, const order_request *rq, order_result *r, gs_err *e)
{
    analysis_setup o;
    order_signal os;
    if (order_open(s, "ordermap", rq, ORDERMAP_RES_DEFAULT, MAP_OVERLAP_DEFAULT, &o, &os, r, e) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err ae;
    int rc = ordermap_compute(&os, &o.so, &m, &ae);
    /* above orders= lies the decimation filter's transition: not shown */
    size_t keep = m.ny;
    while (rc == GS_OK && keep > 2 && m.y[keep - 1] > r->orders * (1 + 1e-9))
        keep--;
    if (rc == GS_OK && keep < m.ny) {
        for (size_t i = 0; i < m.nx; i++)
            memmove(m.v + i * keep, m.v + i * m.ny, keep * sizeof *m.v);
        m.ny = keep;
    }
    order_signal_free(&os);
    if (rc != GS_OK)
        return gs_fail(e, "ordermap: %s", ae.msg);
    tf_map_free(&s->views.ordermap);
    s->views.ordermap = m;
    meta_fill(s, &s->views.ordermap_m, &o, rq->a.command);
    view_speed_over(&o.sv, &o.span, &s->views.ordermap_m);
    return GS_OK;
}

int view_orderspectrum_make(const gs_session *s, const order_request *rq, spectrum *out, view_meta *m,
                            order_result *r, gs_err *e)
{
    analysis_setup o;
    order_signal os;
    if (order_open(s, "orderspectrum", rq, ORDERSPECTRUM_RES_DEFAULT, params_num(&s->params, P_OVERLAP), &o,
                   &os, r, e) != GS_OK)
        return GS_ERR;
    gs_err ae;
    int rc = spectrum_compute(os.x, os.n, os.spr, &o.so, out, &ae);
    while (rc == GS_OK && out->nbins > 3 && out->freq[out->nbins - 1] > r->orders * (1 + 1e-9))
        out->nbins--;   /* above orders= lies the decimation filter's transition */
    order_signal_free(&os);
    if (rc != GS_OK)
        return gs_fail(e, "orderspectrum: %s", ae.msg);
    meta_fill(s, m, &o, rq->a.command);
    view_speed_over(&o.sv, &o.span, m);
    r->strongest = strongest_bin(out);
    return GS_OK;
}

int view_orderspectrum_compute(gs_session *s, const order_request *rq, order_result *r, gs_err *e)
{
    spectrum sp;
    view_meta m;
    if (view_orderspectrum_make(s, rq, &sp, &m, r, e) != GS_OK)
        return GS_ERR;
    spectrum_free(&s->views.orderspec);
    s->views.orderspec = sp;
    s->views.orderspec_m = m;
    views_spectral_made(&s->views, SPECTRAL_ORDERSPECTRUM);
    return GS_OK;
}
