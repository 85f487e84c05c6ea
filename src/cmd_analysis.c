/* cmd_analysis.c - spectrum, peaks, stft, waterfall, rpmmap, ordermap,
 * orderspectrum at the prompt, and their exports.  The numbers come from
 * analysis.c; this file picks the signal and span, reads the options
 * (defaults from the analysis parameters), keeps the result in the
 * session's views and says in one line what was computed and how it is
 * scaled. */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "csv.h"
#include "strutil.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- the views' lifetime ------------------------------------------------- */

void views_free(analysis_views *v)
{
    spectrum_free(&v->spec);
    free(v->peaks);
    tf_map_free(&v->stft);
    tf_map_free(&v->wf);
    tf_map_free(&v->rpmmap);
    tf_map_free(&v->ordermap);
    spectrum_free(&v->orderspec);
    memset(v, 0, sizeof *v);
}

void imported_free(imported_set *s)
{
    for (size_t i = 0; i < s->ncols; i++)
        free(s->col[i]);
    memset(s, 0, sizeof *s);
}

/* ---- signals and spans ---------------------------------------------------- */

typedef struct signal_view {
    const double *x, *rpm;      /* rpm: the run's rpm1, or NULL */
    size_t n;
    double fs;                  /* 1 when per_sample */
    int per_sample;
    double t0;
    double rpm_const;           /* an imported signal's given speed, or 0 */
    int from_run;
    char name[32], unit[24];
} signal_view;

static int find_signal(gs_ctx *ctx, const char *cmd, const char *name, signal_view *out)
{
    const gs_session *s = ctx->session;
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
        return cmd_fail(ctx, "%s: no signals yet: run the model (run) or import a file (import)", cmd);
    if (id >= 0)
        return cmd_fail(ctx, "%s: signal '%s' comes from a run, and there is none yet (run)", cmd, name);
    return cmd_fail(ctx, "%s: unknown signal '%s' (signals lists them)", cmd, name);
}

/* The samples [*i0, *i1) of from..to (default: all). */
static int pick_span(gs_ctx *ctx, const char *cmd, const signal_view *sv, const char *from_text,
                     const char *to_text, size_t *i0, size_t *i1, double *from, double *to)
{
    double t_end = sv->t0 + (double)(sv->n - 1) / sv->fs;
    *from = sv->t0;
    *to = t_end;
    if ((from_text || to_text) && sv->per_sample)
        return cmd_fail(ctx, "%s: from= and to= need a sampling rate, and '%s' has none "
                        "(import it with fs=)", cmd, sv->name);
    gs_err e;
    if ((from_text && quantity_parse(from_text, Q_TIME, "s", "from", from, &e) != GS_OK) ||
        (to_text && quantity_parse(to_text, Q_TIME, "s", "to", to, &e) != GS_OK))
        return cmd_fail(ctx, "%s: %s", cmd, e.msg);
    if (*from < sv->t0 - 1e-12 || *to > t_end + 0.5 / sv->fs || *from >= *to)
        return cmd_fail(ctx, "%s: from= and to= must lie in the signal, %.9g .. %.9g s, with from "
                        "before to", cmd, sv->t0, t_end);
    double a = ceil((*from - sv->t0) * sv->fs - 1e-9), b = floor((*to - sv->t0) * sv->fs + 1e-9) + 1;
    *i0 = a < 0 ? 0 : (size_t)a;
    *i1 = b > (double)sv->n ? sv->n : (size_t)b;
    if (*i1 < *i0 + 2)
        return cmd_fail(ctx, "%s: %.9g .. %.9g s holds fewer than 2 samples", cmd, *from, *to);
    *from = sv->t0 + (double)*i0 / sv->fs;
    *to = sv->t0 + (double)(*i1 - 1) / sv->fs;
    return GS_OK;
}

/* ---- options --------------------------------------------------------------- */

/* What every analysis reads besides its own options. */
typedef struct common_opts {
    spectrum_opts so;
    int nfft_given, overlap_given;
    int db;
    double ref;
} common_opts;

static int parse_count(gs_ctx *ctx, const char *cmd, const char *key, const char *text, long lo,
                       long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (!*text || *end || errno || v < lo || v > hi)
        return cmd_fail(ctx, "%s: %s must be a whole number from %ld to %ld, got '%s'", cmd, key, lo,
                        hi, text);
    *out = v;
    return GS_OK;
}

static int parse_param_as(gs_ctx *ctx, const char *cmd, param_id id, const char *text, double *out)
{
    param_value v;
    gs_err e;
    if (param_parse(id, text, &v, &e) != GS_OK)
        return cmd_fail(ctx, "%s: %s", cmd, e.msg);
    *out = v.num;
    return GS_OK;
}

static int parse_positive(gs_ctx *ctx, const char *cmd, const char *key, const char *text,
                          const char *unit, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(text, &end);
    if (!*text || *end || errno || !(v > 0) || !isfinite(v))
        return cmd_fail(ctx, "%s: %s must be a positive number%s%s, got '%s'", cmd, key,
                        unit[0] ? " in " : "", unit, text);
    *out = v;
    return GS_OK;
}

/* window nfft overlap scale db ref detrend, each NULL when not given */
typedef struct common_text {
    const char *window, *nfft, *overlap, *scale, *db, *ref, *detrend;
} common_text;

static int parse_common(gs_ctx *ctx, const char *cmd, const common_text *t, size_t nfft_default,
                        double overlap_default, const char *unit, common_opts *o)
{
    const gs_params *p = &ctx->session->params;
    memset(o, 0, sizeof *o);
    o->so.window = (window_kind)params_int(p, P_WINDOW);
    o->so.scale = (spectrum_scale)params_int(p, P_SCALE);
    o->so.detrend = params_int(p, P_DETREND) == 0;
    o->so.nfft = params_int(p, P_NFFT) ? (size_t)params_int(p, P_NFFT) : nfft_default;
    o->so.overlap = overlap_default;
    o->db = params_int(p, P_DB);
    o->ref = 1;
    double v;
    if (t->window) {
        if (parse_param_as(ctx, cmd, P_WINDOW, t->window, &v) != GS_OK)
            return GS_ERR;
        o->so.window = (window_kind)v;
    }
    if (t->scale) {
        if (parse_param_as(ctx, cmd, P_SCALE, t->scale, &v) != GS_OK)
            return GS_ERR;
        o->so.scale = (spectrum_scale)v;
    }
    if (t->detrend) {
        if (parse_param_as(ctx, cmd, P_DETREND, t->detrend, &v) != GS_OK)
            return GS_ERR;
        o->so.detrend = v == 0;
    }
    if (t->db) {
        if (parse_param_as(ctx, cmd, P_DB, t->db, &v) != GS_OK)
            return GS_ERR;
        o->db = (int)v;
    }
    if (t->overlap) {
        if (parse_param_as(ctx, cmd, P_OVERLAP, t->overlap, &v) != GS_OK)
            return GS_ERR;
        o->so.overlap = v;
        o->overlap_given = 1;
    }
    if (t->nfft) {
        long n;
        if (parse_count(ctx, cmd, "nfft", t->nfft, nfft_default ? 2 : 0, 16777216, &n) != GS_OK)
            return GS_ERR;
        o->so.nfft = (size_t)n;
        o->nfft_given = 1;
    }
    if (t->ref && parse_positive(ctx, cmd, "ref", t->ref, unit, &o->ref) != GS_OK)
        return GS_ERR;
    return GS_OK;
}

/* ---- how values read ----------------------------------------------------------- */

static const char *const scale_names[] = {"peak", "rms", "power", "psd"};

static int is_power(spectrum_scale s)
{
    return s == SCALE_POWER || s == SCALE_PSD;
}

/* The unit of a value: "m/s^2", "(m/s^2)^2/Hz", or "dB re 1 m/s^2". */
void value_unit(char *buf, size_t n, const char *unit, spectrum_scale s, int db, double ref,
                       const char *xunit)
{
    const char *u = unit[0] ? unit : "1";
    int compound = strchr(u, '/') || strchr(u, '^') || strchr(u, ' ');
    char sq[64];
    snprintf(sq, sizeof sq, compound ? "(%s)^2" : "%s^2", u);
    char lin[96];
    switch (s) {
    case SCALE_PEAK:
    case SCALE_RMS: snprintf(lin, sizeof lin, "%s", u); break;
    case SCALE_POWER: snprintf(lin, sizeof lin, "%s", sq); break;
    case SCALE_PSD: snprintf(lin, sizeof lin, "%s/%s", sq, xunit); break;
    }
    if (db)
        snprintf(buf, n, "dB re %g %.70s", ref, lin);
    else
        snprintf(buf, n, "%s", lin);
}

double display_value(double v, spectrum_scale s, int db, double ref)
{
    if (!db)
        return v;
    return is_power(s) ? 10 * log10(v / ref) : 20 * log10(v / ref);
}

static const char *scale_phrase(spectrum_scale s)
{
    switch (s) {
    case SCALE_PEAK: return "peak scaling: a sine of amplitude A reads A";
    case SCALE_RMS: return "rms scaling: a sine of amplitude A reads A/sqrt(2)";
    case SCALE_POWER: return "power scaling: a sine of amplitude A reads A^2/2";
    case SCALE_PSD: return "psd scaling: the sum over bins times the bin width is the mean square";
    }
    return "";
}

static void meta_fill(gs_ctx *ctx, view_meta *m, const signal_view *sv, double from, double to,
                      const common_opts *o, const char *cmd, int argc, lex_word *argv)
{
    memset(m, 0, sizeof *m);
    m->valid = 1;
    str_copy(m->signal, sv->name, sizeof m->signal);
    str_copy(m->unit, sv->unit, sizeof m->unit);
    m->per_sample = sv->per_sample;
    m->from_run = sv->from_run;
    m->from = from;
    m->to = to;
    m->db = o->db;
    m->ref = o->ref;
    m->serial = sv->from_run ? ctx->session->run_serial : ctx->session->import_serial;
    if (!sv->from_run)
        str_copy(m->origin, ctx->session->imported.path, sizeof m->origin);
    csv_command_line(m->command, sizeof m->command, cmd, argc, argv);
}

static void speed_over(const signal_view *sv, size_t i0, size_t i1, view_meta *m)
{
    if (sv->rpm) {
        double sum = 0;
        for (size_t i = i0; i < i1; i++)
            sum += sv->rpm[i];
        speed_trend_range(sv->rpm + i0, i1 - i0, &m->rpm_lo, &m->rpm_hi);
        m->rpm_mean = sum / (double)(i1 - i0);
    } else if (sv->rpm_const > 0) {
        m->rpm_lo = m->rpm_hi = m->rpm_mean = sv->rpm_const;
    }
}

const char *freq_unit(const view_meta *m)
{
    return m->per_sample ? "cycles/sample" : "Hz";
}

const char *time_unit(const view_meta *m)
{
    return m->per_sample ? "samples" : "s";
}

/* The strongest cell of a map. */
static void map_max(const tf_map *m, size_t *ix, size_t *iy)
{
    *ix = *iy = 0;
    double best = -INFINITY;
    for (size_t i = 0; i < m->nx; i++)
        for (size_t j = 0; j < m->ny; j++)
            if (m->v[i * m->ny + j] > best) {
                best = m->v[i * m->ny + j];
                *ix = i;
                *iy = j;
            }
}

/* ---- spectrum ------------------------------------------------------------------- */

#define COMMON_KEYS "window", "nfft", "overlap", "scale", "db", "ref", "detrend", "from", "to"
#define COMMON_TEXT(v, k) {v[k], v[k + 1], v[k + 2], v[k + 3], v[k + 4], v[k + 5], v[k + 6]}

/* The opening every analysis shares: its options (keys[0] is "signal",
 * then COMMON_KEYS, then its own), the signal, and the common options
 * with this command's defaults. */
static int analysis_open(gs_ctx *ctx, const char *cmd, int argc, lex_word *argv, const char *const *keys,
                         const char **val, size_t nfft_default, double overlap_default, signal_view *sv,
                         common_opts *o)
{
    if (cmd_options(ctx, cmd, argc, argv, keys, val) != GS_OK)
        return GS_ERR;
    const gs_session *s = ctx->session;
    if (find_signal(ctx, cmd, val[0] ? val[0] : params_text(&s->params, P_SIGNAL), sv) != GS_OK)
        return GS_ERR;
    common_text ct = COMMON_TEXT(val, 1);
    return parse_common(ctx, cmd, &ct, nfft_default, overlap_default, sv->unit, o);
}

static int do_spectrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    static const char *const keys[] = {"signal", COMMON_KEYS, NULL};
    const char *val[11];
    gs_session *s = ctx->session;
    signal_view sv;
    common_opts o;
    if (analysis_open(ctx, "spectrum", argc, argv, keys, val, 0, params_num(&s->params, P_OVERLAP), &sv, &o) != GS_OK)
        return GS_ERR;
    size_t i0, i1;
    double from, to;
    if (pick_span(ctx, "spectrum", &sv, val[8], val[9], &i0, &i1, &from, &to) != GS_OK)
        return GS_ERR;
    spectrum sp;
    gs_err e;
    if (spectrum_compute(sv.x + i0, i1 - i0, sv.fs, &o.so, &sp, &e) != GS_OK)
        return cmd_fail(ctx, "spectrum: %s", e.msg);
    spectrum_free(&s->views.spec);
    s->views.spec = sp;
    s->views.spec_count++;
    view_meta *m = &s->views.spec_m;
    meta_fill(ctx, m, &sv, from, to, &o, "spectrum", argc, argv);
    speed_over(&sv, i0, i1, m);
    size_t best = 1;
    for (size_t k = 1; k < sp.nbins; k++)
        if (sp.value[k] > sp.value[best])
            best = k;
    char unit[96], rate[48] = "";
    value_unit(unit, sizeof unit, sv.unit, o.so.scale, o.db, o.ref, freq_unit(m));
    if (!sv.per_sample)
        snprintf(rate, sizeof rate, " at %.9g Hz", sv.fs);
    fprintf(ctx->out, "spectrum: %s over %.9g .. %.9g %s (%zu samples%s): %zu segment%s of %zu, "
            "%s window, %zu bins of %.6g %s (ENBW %.3g bins); %s, %s\n",
            sv.name, from, to, time_unit(m), i1 - i0, rate, sp.segments, sp.segments == 1 ? "" : "s", sp.nfft,
            window_name(o.so.window), sp.nbins, sp.df, freq_unit(m), sp.enbw, scale_phrase(o.so.scale),
            unit);
    fprintf(ctx->out, "spectrum: strongest %.6g %s at %.6g %s (bin %zu)\n",
            display_value(sp.value[best], o.so.scale, o.db, o.ref), unit, sp.freq[best], freq_unit(m), best);
    return GS_OK;
}

const command_def cmd_spectrum = {
    "spectrum", do_spectrum,
    "spectrum [signal=ay1] [window=hann|hamming|blackman|flattop|rect] [nfft=] [overlap=] [from=] "
    "[to=] [scale=peak|rms|power|psd] [db=on|off] [ref=] [detrend=mean|none]",
    "calibrated single-sided amplitude spectrum of a signal",
    "The single-sided spectrum of one signal (default the signal parameter,\n"
    "ay1) over from..to (default the whole run after settle).  nfft=0, the\n"
    "default, transforms the span in one segment; a shorter nfft averages\n"
    "the powers of segments overlapping by overlap= (Welch).  Each segment\n"
    "loses its mean (detrend=mean) and is weighted by the periodic window.\n"
    "Scales: peak (a sine of amplitude A at a bin centre reads A), rms (it\n"
    "reads A/sqrt(2)), power (A^2/2, per bin) and psd (power per Hz: the sum\n"
    "of the bins times the bin width is the mean square; Parseval).  DC and\n"
    "Nyquist are not doubled.  db=on shows 20 log10(v/ref) for amplitudes,\n"
    "10 log10(v/ref) for powers, ref= in the signal's unit (default 1).  The\n"
    "first output line states the span, segments, window, bin width, ENBW\n"
    "and scaling; the second the strongest bin.  peaks, export spectrum and\n"
    "plot spectrum use the result.  docs/analysis.md has the formulas.",
    COMPLETE_NONE, 0,
    NULL,
};

/* ---- peaks ---------------------------------------------------------------------- */

static int do_peaks(gs_ctx *ctx, int argc, lex_word *argv)
{
    static const char *const keys[] = {"n", "min_db", NULL};
    const char *val[2];
    if (cmd_options(ctx, "peaks", argc, argv, keys, val) != GS_OK)
        return GS_ERR;
    gs_session *s = ctx->session;
    analysis_views *v = &s->views;
    if (!v->spec_m.valid)
        return cmd_fail(ctx, "peaks: no spectrum yet: compute one first (spectrum)");
    long n = 10;
    if (val[0] && parse_count(ctx, "peaks", "n", val[0], 1, 1000, &n) != GS_OK)
        return GS_ERR;
    double min_value = 0;
    const spectrum *sp = &v->spec;
    const view_meta *sm = &v->spec_m;
    if (val[1]) {
        char *end;
        errno = 0;
        double d = strtod(val[1], &end);
        if (!*val[1] || *end || errno || !isfinite(d))
            return cmd_fail(ctx, "peaks: min_db must be a level in dB re %g %s, got '%s'", sm->ref,
                            sm->unit, val[1]);
        min_value = sm->ref * pow(10, d / (is_power(sp->opts.scale) ? 10 : 20));
    }
    spectral_peak *pk = malloc((size_t)n * sizeof *pk);
    if (!pk)
        return cmd_fail(ctx, "peaks: out of memory");
    size_t count = peaks_find(sp, min_value, pk, (size_t)n);
    /* labels need one speed: the run's, steady over the span */
    char note[256] = "";
    int labelled = 0;
    kinematics kin;
    memset(&kin, 0, sizeof kin);
    double tol = sp->df;
    if (sm->per_sample) {
        snprintf(note, sizeof note, "no sampling rate: the peaks are unlabelled");
    } else if (sm->rpm_mean <= 0) {
        snprintf(note, sizeof note, "'%s' has no speed: the peaks are unlabelled (import rpm= gives one)",
                 sm->signal);
    } else if (sm->rpm_hi - sm->rpm_lo > 0.01 * sm->rpm_mean) {
        snprintf(note, sizeof note, "the speed varies over the span (%.6g .. %.6g rpm): the peaks are "
                 "unlabelled (orderspectrum and rpmmap follow a varying speed)", sm->rpm_lo, sm->rpm_hi);
    } else {
        /* the teeth the run had, or the session's for an imported signal */
        const gs_params *p = sm->from_run ? &s->run_params : &s->params;
        kinematics_at(sm->rpm_mean, params_int(p, P_Z1), params_int(p, P_Z2), params_int(p, P_Z3),
                      params_int(p, P_Z4), &kin);
        peaks_label(pk, count, &kin, tol);
        labelled = 1;
    }
    free(v->peaks);
    v->peaks = pk;
    v->npeaks = count;
    v->labelled = labelled;
    v->kin = kin;
    v->tol = tol;
    v->peaks_m = *sm;
    v->peaks_of = v->spec_count;
    csv_command_line(v->peaks_m.command, sizeof v->peaks_m.command, "peaks", argc, argv);
    char unit[96];
    value_unit(unit, sizeof unit, sm->unit, sp->opts.scale, sm->db, sm->ref, freq_unit(sm));
    for (char *c = unit; *c; c++)
        if (*c == ' ')
            *c = '_';   /* one word per column */
    fprintf(ctx->out, "freq_%s amplitude unit label\n", freq_unit(sm));
    for (size_t i = 0; i < count; i++)
        fprintf(ctx->out, "%-12.6f %-12.6g %s %s\n", pk[i].freq,
                display_value(pk[i].value, sp->opts.scale, sm->db, sm->ref), unit,
                pk[i].label[0] ? pk[i].label : "-");
    if (labelled)
        fprintf(ctx->out, "labels at %.6g rpm: fr1 %.6g, fr2 %.6g, fr3 %.6g, fm1 %.6g, fm2 %.6g Hz, "
                "within %.3g Hz\n", sm->rpm_mean, kin.fr[0], kin.fr[1], kin.fr[2], kin.fm[0], kin.fm[1], tol);
    else
        fprintf(ctx->out, "note: %s\n", note);
    return GS_OK;
}

const command_def cmd_peaks = {
    "peaks", do_peaks,
    "peaks [n=10] [min_db=]",
    "the strongest peaks of the last spectrum, labelled from the kinematics",
    "The n strongest local maxima of the last spectrum (default 10; min_db=\n"
    "drops those below that level in dB re the spectrum's ref), strongest\n"
    "first.  Each frequency and value is refined between bins by the\n"
    "parabola through the logarithms of the three bins around the maximum.\n"
    "Labels come from the gear train at the run's mean speed over the span:\n"
    "fr1 fr2 fr3 (shafts, up to 5 fr), fm1 fm2 (meshes) and their harmonics,\n"
    "and sidebands n fm +- m fr (m up to 3, fr a shaft of that mesh), within\n"
    "one bin: the simplest source that fits, then every source at exactly\n"
    "its frequency, joined by '=' (with this train fm1 = 3 fm2: 'fm1=3fm2');\n"
    "sources merely within the bin are not told apart.  Output: one header line,\n"
    "then freq amplitude unit label per peak ('-' when none fits), then the\n"
    "speed and tolerance the labels used.  A signal without a speed, or one\n"
    "whose speed varies by more than 1 % over the span, is listed unlabelled\n"
    "with a note that says why.",
    COMPLETE_NONE, 0,
    NULL,
};

/* ---- stft and waterfall --------------------------------------------------------------- */

static int do_stft(gs_ctx *ctx, int argc, lex_word *argv)
{
    static const char *const keys[] = {"signal", COMMON_KEYS, NULL};
    const char *val[11];
    gs_session *s = ctx->session;
    signal_view sv;
    common_opts o;
    if (analysis_open(ctx, "stft", argc, argv, keys, val, 1024, 0.75, &sv, &o) != GS_OK)
        return GS_ERR;
    size_t i0, i1;
    double from, to;
    if (pick_span(ctx, "stft", &sv, val[8], val[9], &i0, &i1, &from, &to) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err e;
    if (stft_compute(sv.x + i0, i1 - i0, sv.fs, from, &o.so, &m, &e) != GS_OK)
        return cmd_fail(ctx, "stft: %s", e.msg);
    tf_map_free(&s->views.stft);
    s->views.stft = m;
    view_meta *vm = &s->views.stft_m;
    meta_fill(ctx, vm, &sv, from, to, &o, "stft", argc, argv);
    speed_over(&sv, i0, i1, vm);
    size_t ix, iy;
    map_max(&m, &ix, &iy);
    char unit[96];
    value_unit(unit, sizeof unit, sv.unit, o.so.scale, o.db, o.ref, freq_unit(vm));
    size_t step = m.nx > 1 ? (size_t)llround((m.x[1] - m.x[0]) * sv.fs) : m.nfft;
    fprintf(ctx->out, "stft: %s over %.9g .. %.9g %s: %zu frames of %zu samples every %zu (%.3g %% overlap), "
            "centred at %.6g .. %.6g %s; %zu bins of %.6g %s; %s window, %s, %s\n",
            sv.name, from, to, time_unit(vm), m.nx, m.nfft, step, 100.0 * (double)(m.nfft - step) / (double)m.nfft,
            m.x[0], m.x[m.nx - 1], time_unit(vm), m.ny, m.df, freq_unit(vm), window_name(o.so.window),
            scale_phrase(o.so.scale), unit);
    fprintf(ctx->out, "stft: strongest %.6g %s at %.6g %s, %.6g %s\n",
            display_value(m.v[ix * m.ny + iy], o.so.scale, o.db, o.ref), unit, m.x[ix], time_unit(vm),
            m.y[iy], freq_unit(vm));
    return GS_OK;
}

const command_def cmd_stft = {
    "stft", do_stft,
    "stft [signal=] [nfft=1024] [overlap=75%] [window=] [scale=] [db=] [ref=] [detrend=] [from=] [to=]",
    "short-time Fourier transform (spectrogram) of a signal",
    "Frames of nfft samples (default 1024, or the nfft parameter when it is\n"
    "not 0) stepping by nfft (1 - overlap) (default overlap 75 %), each\n"
    "windowed and transformed with the spectrum's scaling; each frame is\n"
    "stamped with the time of its centre (no padding at the ends: MATLAB's\n"
    "spectrogram, scipy.signal.stft with boundary=None, padded=False).  The\n"
    "matrix is kept for plot stft and export stft.",
    COMPLETE_NONE, 0,
    NULL,
};

static int do_waterfall(gs_ctx *ctx, int argc, lex_word *argv)
{
    static const char *const keys[] = {"signal", COMMON_KEYS, "slices", "axis", NULL};
    const char *val[13];
    gs_session *s = ctx->session;
    signal_view sv;
    common_opts o;
    if (analysis_open(ctx, "waterfall", argc, argv, keys, val, 4096, 0, &sv, &o) != GS_OK)
        return GS_ERR;
    long slices = 20;
    if (val[10] && parse_count(ctx, "waterfall", "slices", val[10], 2, 1000, &slices) != GS_OK)
        return GS_ERR;
    int by_rpm = 0;
    if (val[11]) {
        if (!strcmp(val[11], "rpm"))
            by_rpm = 1;
        else if (strcmp(val[11], "time"))
            return cmd_fail(ctx, "waterfall: axis must be time or rpm, got '%s'", val[11]);
    }
    if (by_rpm && !sv.rpm)
        return cmd_fail(ctx, "waterfall: axis=rpm needs the speed of a run, and '%s' has none", sv.name);
    size_t i0, i1;
    double from, to;
    if (pick_span(ctx, "waterfall", &sv, val[8], val[9], &i0, &i1, &from, &to) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err e;
    if (waterfall_compute(sv.x + i0, i1 - i0, sv.fs, from, by_rpm ? sv.rpm + i0 : NULL, &o.so,
                          (size_t)slices, &m, &e) != GS_OK)
        return cmd_fail(ctx, "waterfall: %s", e.msg);
    tf_map_free(&s->views.wf);
    s->views.wf = m;
    s->views.wf_rpm = by_rpm;
    view_meta *vm = &s->views.wf_m;
    meta_fill(ctx, vm, &sv, from, to, &o, "waterfall", argc, argv);
    speed_over(&sv, i0, i1, vm);
    char unit[96];
    value_unit(unit, sizeof unit, sv.unit, o.so.scale, o.db, o.ref, freq_unit(vm));
    fprintf(ctx->out, "waterfall: %s, %zu slices of %zu samples at %s %.6g .. %.6g %s; %zu bins of %.6g %s; "
            "%s window, %s, %s\n", sv.name, m.nx, m.nfft, by_rpm ? "speeds" : "times", m.x[0],
            m.x[m.nx - 1], by_rpm ? "rpm" : time_unit(vm), m.ny, m.df, freq_unit(vm),
            window_name(o.so.window), scale_phrase(o.so.scale), unit);
    return GS_OK;
}

const command_def cmd_waterfall = {
    "waterfall", do_waterfall,
    "waterfall [signal=] [slices=20] [axis=time|rpm] [nfft=4096] [window=] [scale=] [db=] [ref=] "
    "[detrend=] [from=] [to=]",
    "stacked spectra at evenly spaced times or speeds (3D waterfall data)",
    "slices spectra (default 20) of nfft samples each (default 4096, or the\n"
    "nfft parameter), centred at evenly spaced times over the span\n"
    "(axis=time), or, in a run-up, at the first instants the speed reaches\n"
    "evenly spaced values between its extremes (axis=rpm).  The data of a\n"
    "3D waterfall FFT: plot waterfall draws it, export waterfall writes it.",
    COMPLETE_NONE, 0,
    NULL,
};

/* ---- rpm and order maps ---------------------------------------------------------------- */

/* The speed signal of a map: rpm=NAME (default rpm1), as long as the signal. */
static int find_speed(gs_ctx *ctx, const char *cmd, const signal_view *sv, const char *name,
                      const double **rpm)
{
    signal_view r;
    if (!name) {
        if (!sv->rpm)
            return cmd_fail(ctx, "%s: '%s' has no speed signal (a run's rpm1, or rpm=NAME)", cmd, sv->name);
        *rpm = sv->rpm;
        return GS_OK;
    }
    if (find_signal(ctx, cmd, name, &r) != GS_OK)
        return GS_ERR;
    if (r.n != sv->n)
        return cmd_fail(ctx, "%s: speed signal '%s' has %zu samples, '%s' %zu", cmd, name, r.n,
                        sv->name, sv->n);
    *rpm = r.x;
    return GS_OK;
}

static size_t even_round(double v)
{
    size_t n = (size_t)llround(v / 2) * 2;
    return n < 2 ? 2 : n;
}

static int do_rpmmap(gs_ctx *ctx, int argc, lex_word *argv)
{
    static const char *const keys[] = {"signal", COMMON_KEYS, "rpm", "res", "mode", "binwidth", NULL};
    const char *val[15];
    gs_session *s = ctx->session;
    signal_view sv;
    common_opts o;
    if (analysis_open(ctx, "rpmmap", argc, argv, keys, val, 1024, 0.75, &sv, &o) != GS_OK)
        return GS_ERR;
    const double *rpm;
    if (find_speed(ctx, "rpmmap", &sv, val[10], &rpm) != GS_OK)
        return GS_ERR;
    if (val[11]) {
        if (o.nfft_given)
            return cmd_fail(ctx, "rpmmap: give res= or nfft=, not both");
        double res;
        gs_err e;
        if (quantity_parse(val[11], Q_FREQ, "Hz", "res", &res, &e) != GS_OK)
            return cmd_fail(ctx, "rpmmap: %s", e.msg);
        if (!(res > 0))
            return cmd_fail(ctx, "rpmmap: res must be positive, got %g Hz", res);
        o.so.nfft = even_round(sv.fs / res);
    }
    rpmmap_mode mode = RPMMAP_TIME;
    if (val[12]) {
        if (!strcmp(val[12], "bins"))
            mode = RPMMAP_BINS;
        else if (strcmp(val[12], "time"))
            return cmd_fail(ctx, "rpmmap: mode must be time or bins, got '%s'", val[12]);
    }
    size_t i0, i1;
    double from, to;
    if (pick_span(ctx, "rpmmap", &sv, val[8], val[9], &i0, &i1, &from, &to) != GS_OK)
        return GS_ERR;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = i0; i < i1; i++) {
        lo = rpm[i] < lo ? rpm[i] : lo;
        hi = rpm[i] > hi ? rpm[i] : hi;
    }
    double binwidth = (hi - lo) / 50;
    if (val[13]) {
        gs_err e;
        if (mode != RPMMAP_BINS)
            return cmd_fail(ctx, "rpmmap: binwidth= applies to mode=bins");
        if (quantity_parse(val[13], Q_SPEED, "rpm", "binwidth", &binwidth, &e) != GS_OK)
            return cmd_fail(ctx, "rpmmap: %s", e.msg);
        binwidth *= 60 / (2 * 3.14159265358979323846);     /* rad/s to rpm */
        if (!(binwidth > 0))
            return cmd_fail(ctx, "rpmmap: binwidth must be positive, got %g rpm", binwidth);
    }
    tf_map m;
    gs_err e;
    if (rpmmap_compute(sv.x + i0, rpm + i0, i1 - i0, sv.fs, &o.so, mode, binwidth, &m, &e) != GS_OK)
        return cmd_fail(ctx, "rpmmap: %s", e.msg);
    tf_map_free(&s->views.rpmmap);
    s->views.rpmmap = m;
    s->views.rpmmap_bins = mode == RPMMAP_BINS;
    view_meta *vm = &s->views.rpmmap_m;
    meta_fill(ctx, vm, &sv, from, to, &o, "rpmmap", argc, argv);
    vm->rpm_lo = lo;
    vm->rpm_hi = hi;
    char unit[96];
    value_unit(unit, sizeof unit, sv.unit, o.so.scale, o.db, o.ref, freq_unit(vm));
    if (mode == RPMMAP_TIME)
        fprintf(ctx->out, "rpmmap: %s against %s, %.6g .. %.6g rpm: %zu frames of %zu samples (%.3g %% "
                "overlap), each at the speed of its centre; %zu bins of %.6g Hz; %s window, %s, %s\n",
                sv.name, val[10] ? val[10] : "rpm1", lo, hi, m.nx, m.nfft, 100 * o.so.overlap, m.ny, m.df,
                window_name(o.so.window), scale_phrase(o.so.scale), unit);
    else
        fprintf(ctx->out, "rpmmap: %s against %s, %.6g .. %.6g rpm: frames of %zu samples (%.3g %% overlap) "
                "averaged in %zu bins of %.6g rpm; %zu bins of %.6g Hz; %s window, %s, %s\n",
                sv.name, val[10] ? val[10] : "rpm1", lo, hi, m.nfft, 100 * o.so.overlap, m.nx, binwidth,
                m.ny, m.df, window_name(o.so.window), scale_phrase(o.so.scale), unit);
    return GS_OK;
}

const command_def cmd_rpmmap = {
    "rpmmap", do_rpmmap,
    "rpmmap [signal=] [rpm=rpm1] [res=HZ] [mode=time|bins] [binwidth=RPM] [nfft=1024] [overlap=75%] "
    "[window=] [scale=] [db=] [ref=] [detrend=] [from=] [to=]",
    "RPM-frequency map of a run-up or coast-down",
    "Amplitude against speed and frequency.  mode=time (default) follows\n"
    "MATLAB's rpmfreqmap: STFT frames stepped in time, each placed at the\n"
    "speed at its centre.  mode=bins averages the powers of all frames whose\n"
    "centre speed falls in each bin of binwidth rpm (default a fiftieth of\n"
    "the speed range; ABRAVIBE's rpmmap); empty bins are left out.  res=\n"
    "sets the bin spacing in Hz (nfft = fs/res, rounded to even) instead of\n"
    "nfft=.  rpm= names the speed signal (default rpm1).  A signal whose\n"
    "speed varies by less than 2 % is refused: the map needs a run-up.",
    COMPLETE_NONE, 0,
    NULL,
};

/* The angle-domain signal of ordermap and orderspectrum. */
static int order_common(gs_ctx *ctx, const char *cmd, int argc, lex_word *argv, signal_view *sv,
                        common_opts *o, order_signal *os, double res_default, double *res,
                        double *orders, size_t *i0, size_t *i1, double *from, double *to,
                        double overlap_default)
{
    static const char *const keys[] = {"signal", COMMON_KEYS, "rpm", "res", "orders", NULL};
    const char *val[14];
    if (analysis_open(ctx, cmd, argc, argv, keys, val, 0, overlap_default, sv, o) != GS_OK)
        return GS_ERR;
    if (o->nfft_given)
        return cmd_fail(ctx, "%s: the frame length is set by res= (in orders), not nfft=", cmd);
    if (sv->per_sample)
        return cmd_fail(ctx, "%s: order tracking needs a sampling rate, and '%s' has none", cmd, sv->name);
    const double *rpm;
    if (find_speed(ctx, cmd, sv, val[10], &rpm) != GS_OK)
        return GS_ERR;
    *res = res_default;
    if (val[11] && parse_positive(ctx, cmd, "res", val[11], "orders", res) != GS_OK)
        return GS_ERR;
    if (pick_span(ctx, cmd, sv, val[8], val[9], i0, i1, from, to) != GS_OK)
        return GS_ERR;
    double hi = 0;
    for (size_t i = *i0; i < *i1; i++)
        hi = fmax(hi, rpm[i]);
    /* by default the orders every speed of the span shows below fs/2 */
    *orders = hi > 0 ? floor(0.5 * sv->fs / (hi / 60)) : 0;
    if (val[12] && parse_positive(ctx, cmd, "orders", val[12], "", orders) != GS_OK)
        return GS_ERR;
    gs_err e;
    if (order_resample(sv->x + *i0, rpm + *i0, *i1 - *i0, sv->fs, *orders, os, &e) != GS_OK)
        return cmd_fail(ctx, "%s: %s", cmd, e.msg);
    o->so.nfft = even_round(os->spr / *res);
    if (o->so.nfft > os->n) {
        double revs = os->revs;
        order_signal_free(os);
        return cmd_fail(ctx, "%s: a resolution of %g orders needs frames of %.3g revolutions, and the "
                        "span covers %.3g (raise res=)", cmd, *res, 1 / *res, revs);
    }
    return GS_OK;
}

static int do_ordermap(gs_ctx *ctx, int argc, lex_word *argv)
{
    signal_view sv;
    common_opts o;
    order_signal os;
    double res, orders, from, to;
    size_t i0, i1;
    if (order_common(ctx, "ordermap", argc, argv, &sv, &o, &os, 0.5, &res, &orders, &i0, &i1, &from, &to,
                     0.75) != GS_OK)
        return GS_ERR;
    tf_map m;
    gs_err e;
    int rc = ordermap_compute(&os, &o.so, &m, &e);
    /* above orders= lies the decimation filter's transition: not shown */
    size_t keep = m.ny;
    while (rc == GS_OK && keep > 2 && m.y[keep - 1] > orders * (1 + 1e-9))
        keep--;
    if (rc == GS_OK && keep < m.ny) {
        for (size_t i = 0; i < m.nx; i++)
            memmove(m.v + i * keep, m.v + i * m.ny, keep * sizeof *m.v);
        m.ny = keep;
    }
    double spr = os.spr, revs = os.revs;
    order_signal_free(&os);
    if (rc != GS_OK)
        return cmd_fail(ctx, "ordermap: %s", e.msg);
    gs_session *s = ctx->session;
    tf_map_free(&s->views.ordermap);
    s->views.ordermap = m;
    view_meta *vm = &s->views.ordermap_m;
    meta_fill(ctx, vm, &sv, from, to, &o, "ordermap", argc, argv);
    speed_over(&sv, i0, i1, vm);
    char unit[96];
    value_unit(unit, sizeof unit, sv.unit, o.so.scale, o.db, o.ref, "order");
    fprintf(ctx->out, "ordermap: %s over %.9g .. %.9g s, %.6g revolutions resampled at %.6g samples per "
            "revolution (orders up to %.6g): %zu frames of %.3g revolutions (%.3g %% overlap), each at the "
            "speed of its centre; %zu bins of %.6g orders; %s window, %s, %s\n",
            sv.name, from, to, revs, spr, fmin(orders, spr / 2), m.nx, (double)m.nfft / spr,
            100 * o.so.overlap, m.ny, m.df, window_name(o.so.window), scale_phrase(o.so.scale), unit);
    return GS_OK;
}

const command_def cmd_ordermap = {
    "ordermap", do_ordermap,
    "ordermap [signal=] [rpm=rpm1] [res=0.5] [orders=] [overlap=75%] [window=] [scale=] [db=] [ref=] "
    "[detrend=] [from=] [to=]",
    "order map of a run-up by computed order tracking",
    "Computed order tracking: the signal is resampled at constant increments\n"
    "of the pinion angle, the integral of rpm/60 over time, at an angle rate\n"
    "whose Nyquist order reaches fs/2 at the lowest speed (nothing the signal\n"
    "holds folds over), by a 20-tap Kaiser-windowed sinc; then low-passed by\n"
    "a zero-phase FIR flat to orders= and decimated to about 2.56 samples per\n"
    "order.\n"
    "orders= defaults to the highest order every speed of the span shows\n"
    "below fs/2.  Frames of 1/res revolutions (res= in orders, default 0.5)\n"
    "are transformed as by stft and placed at the speed at their centre.",
    COMPLETE_NONE, 0,
    NULL,
};

static int do_orderspectrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    signal_view sv;
    common_opts o;
    order_signal os;
    double res, orders, from, to;
    size_t i0, i1;
    gs_session *s = ctx->session;
    if (order_common(ctx, "orderspectrum", argc, argv, &sv, &o, &os, 0.1, &res, &orders, &i0, &i1, &from, &to,
                     params_num(&s->params, P_OVERLAP)) != GS_OK)
        return GS_ERR;
    spectrum sp;
    gs_err e;
    int rc = spectrum_compute(os.x, os.n, os.spr, &o.so, &sp, &e);
    while (rc == GS_OK && sp.nbins > 3 && sp.freq[sp.nbins - 1] > orders * (1 + 1e-9))
        sp.nbins--;     /* above orders= lies the decimation filter's transition */
    double spr = os.spr, revs = os.revs;
    order_signal_free(&os);
    if (rc != GS_OK)
        return cmd_fail(ctx, "orderspectrum: %s", e.msg);
    spectrum_free(&s->views.orderspec);
    s->views.orderspec = sp;
    view_meta *vm = &s->views.orderspec_m;
    meta_fill(ctx, vm, &sv, from, to, &o, "orderspectrum", argc, argv);
    speed_over(&sv, i0, i1, vm);
    size_t best = 1;
    for (size_t k = 1; k < sp.nbins; k++)
        if (sp.value[k] > sp.value[best])
            best = k;
    char unit[96];
    value_unit(unit, sizeof unit, sv.unit, o.so.scale, o.db, o.ref, "order");
    fprintf(ctx->out, "orderspectrum: %s over %.9g .. %.9g s, %.6g revolutions at %.6g samples per "
            "revolution (orders up to %.6g): %zu segments of %.3g revolutions, %s window, %zu bins of %.6g "
            "orders; %s, %s\n", sv.name, from, to, revs, spr, fmin(orders, spr / 2), sp.segments,
            (double)sp.nfft / spr, window_name(o.so.window), sp.nbins, sp.df, scale_phrase(o.so.scale), unit);
    fprintf(ctx->out, "orderspectrum: strongest %.6g %s at order %.6g\n",
            display_value(sp.value[best], o.so.scale, o.db, o.ref), unit, sp.freq[best]);
    return GS_OK;
}

const command_def cmd_orderspectrum = {
    "orderspectrum", do_orderspectrum,
    "orderspectrum [signal=] [rpm=rpm1] [res=0.1] [orders=] [overlap=] [window=] [scale=] [db=] "
    "[ref=] [detrend=] [from=] [to=]",
    "spectrum in orders of the pinion shaft, by computed order tracking",
    "The signal resampled at constant pinion angle increments as for\n"
    "ordermap, then its averaged spectrum (Welch, segments of 1/res\n"
    "revolutions, default res 0.1 order, overlapping by the overlap\n"
    "parameter) against orders of the pinion shaft: order 30 is fm1 with\n"
    "z1 = 30, whatever the speed did.",
    COMPLETE_NONE, 0,
    NULL,
};

/* ---- exports ----------------------------------------------------------------------------- */

static const param_id view_params_shown[] = {
    P_ECC, P_GAMMA, P_DRIVE, P_SPEED, P_RUNUP, P_TIN, P_DURATION, P_FS, P_SETTLE, P_AA_ORDER,
    P_AA_CUTOFF,
};

static const char *value_name(spectrum_scale s, int db)
{
    return db ? "level" : s == SCALE_PEAK ? "amplitude" : scale_names[s];
}

/* The start of every view export: file= (nothing else), the view there,
 * the provenance lines; *path is the file to commit to. */
static int view_begin(gs_ctx *ctx, const char *what, const view_meta *m, int argc, lex_word *argv,
                      csv_doc *d, const char **path)
{
    static const char *const keys[] = {"file", NULL};
    const char *val[1];
    if (export_options(ctx, what, argc, argv, keys, val) != GS_OK)
        return GS_ERR;
    gs_session *s = ctx->session;
    if (!m->valid)
        return cmd_fail(ctx, "export %s: nothing to export yet (%s first)", what, what);
    /* its provenance would name the present run's parameters: refuse */
    if (!view_current(s, m))
        return cmd_fail(ctx, "export %s: the %s is of earlier signals than the present ones; compute it "
                        "again (%s)", what, what, what);
    *path = val[0];
    char command[1024], head[64];
    snprintf(head, sizeof head, "export %s", what);
    csv_command_line(command, sizeof command, head, argc, argv);
    gs_err e;
    /* a run's signal: the parameters of that run; an imported one: its file */
    if (csv_begin(d, s, &s->run_params, command, view_params_shown,
                  m->from_run ? (int)(sizeof view_params_shown / sizeof view_params_shown[0]) : 0,
                  &e) != GS_OK)
        return cmd_fail_err(ctx, &e);
    if (!m->from_run)
        fprintf(d->f, "# imported: %s\n", m->origin);
    fprintf(d->f, "# view: %s\n", m->command);
    fprintf(d->f, "# signal: %s over %.9g .. %.9g %s\n", m->signal, m->from, m->to, time_unit(m));
    return GS_OK;
}

static int view_commit(gs_ctx *ctx, csv_doc *d, const char *path, size_t rows, const char *what)
{
    gs_err e;
    if (csv_commit(d, path, params_int(&ctx->session->params, P_OVERWRITE), &e) != GS_OK)
        return cmd_fail_err(ctx, &e);
    fprintf(ctx->out, "exported %zu rows of the %s to %s\n", rows, what, path);
    return GS_OK;
}

static int export_spectrum_like(gs_ctx *ctx, int argc, lex_word *argv, const char *what,
                                const view_meta *m, const spectrum *sp, const char *xname,
                                const char *xunit)
{
    csv_doc d;
    const char *path;
    if (view_begin(ctx, what, m, argc, argv, &d, &path) != GS_OK)
        return GS_ERR;
    char unit[96];
    value_unit(unit, sizeof unit, m->unit, sp->opts.scale, m->db, m->ref, xunit);
    fprintf(d.f, "%s [%s],%s [%s]\n", xname, xunit, value_name(sp->opts.scale, m->db), unit);
    for (size_t k = 0; k < sp->nbins; k++)
        fprintf(d.f, "%.12g,%.9g\n", sp->freq[k], display_value(sp->value[k], sp->opts.scale, m->db, m->ref));
    return view_commit(ctx, &d, path, sp->nbins, what);
}

int export_spectrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_spectrum_like(ctx, argc, argv, "spectrum", &v->spec_m, &v->spec, "freq",
                                freq_unit(&v->spec_m));
}

int export_orderspectrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_spectrum_like(ctx, argc, argv, "orderspectrum", &v->orderspec_m, &v->orderspec,
                                "order", "order");
}

int export_peaks(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    const view_meta *m = &v->peaks_m;
    csv_doc d;
    const char *path;
    if (view_begin(ctx, "peaks", m, argc, argv, &d, &path) != GS_OK)
        return GS_ERR;
    if (v->labelled)
        fprintf(d.f, "# labels at %.9g rpm, within %.6g Hz\n", m->rpm_mean, v->tol);
    char unit[96];
    value_unit(unit, sizeof unit, m->unit, v->spec.opts.scale, m->db, m->ref, freq_unit(m));
    fprintf(d.f, "freq [%s],%s [%s],label\n", freq_unit(m), value_name(v->spec.opts.scale, m->db), unit);
    for (size_t i = 0; i < v->npeaks; i++)
        fprintf(d.f, "%.12g,%.9g,%s\n", v->peaks[i].freq,
                display_value(v->peaks[i].value, v->spec.opts.scale, m->db, m->ref), v->peaks[i].label);
    return view_commit(ctx, &d, path, v->npeaks, "peaks");
}

static int export_map(gs_ctx *ctx, int argc, lex_word *argv, const char *what, const view_meta *m,
                      const tf_map *map, const char *xname, const char *xunit, const char *yname,
                      const char *yunit)
{
    csv_doc d;
    const char *path;
    if (view_begin(ctx, what, m, argc, argv, &d, &path) != GS_OK)
        return GS_ERR;
    char unit[96];
    value_unit(unit, sizeof unit, m->unit, map->opts.scale, m->db, m->ref, yunit);
    fprintf(d.f, "%s [%s],%s [%s],%s [%s]\n", xname, xunit, yname, yunit, value_name(map->opts.scale, m->db),
            unit);
    for (size_t i = 0; i < map->nx; i++)
        for (size_t j = 0; j < map->ny; j++)
            fprintf(d.f, "%.12g,%.12g,%.9g\n", map->x[i], map->y[j],
                    display_value(map->v[i * map->ny + j], map->opts.scale, m->db, m->ref));
    return view_commit(ctx, &d, path, map->nx * map->ny, what);
}

int export_stft(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_map(ctx, argc, argv, "stft", &v->stft_m, &v->stft, "time", time_unit(&v->stft_m),
                      "freq", freq_unit(&v->stft_m));
}

int export_waterfall(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_map(ctx, argc, argv, "waterfall", &v->wf_m, &v->wf, v->wf_rpm ? "rpm" : "time",
                      v->wf_rpm ? "rpm" : time_unit(&v->wf_m), "freq", freq_unit(&v->wf_m));
}

int export_rpmmap(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_map(ctx, argc, argv, "rpmmap", &v->rpmmap_m, &v->rpmmap, "rpm", "rpm", "freq", "Hz");
}

int export_ordermap(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_map(ctx, argc, argv, "ordermap", &v->ordermap_m, &v->ordermap, "rpm", "rpm", "order",
                      "order");
}
