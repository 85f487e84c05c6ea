/* cmd_analysis.c - spectrum, peaks, stft, waterfall, rpmmap, ordermap,
 * orderspectrum at the prompt, and their exports.  The views are computed
 * and kept by the session layer (view_ops.c); this file reads the options
 * into its requests and says in one line what was computed and how it is
 * scaled. */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "labels.h"
#include "csv.h"
#include "strutil.h"
#include "view_ops.h"
#include "viewtable.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- how values read ----------------------------------------------------------- */

static const char *const scale_names[] = {"peak", "rms", "power", "psd"};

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
    return scale_is_power(s) ? 10 * log10(v / ref) : 20 * log10(v / ref);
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

/* ---- options ------------------------------------------------------------------------ */

/* Every analysis takes these, in this order, before its own. */
#define ANALYSIS_OPTS(T, NFFT_LO, NFFT_NOTE, OVERLAP_NOTE)                                               \
    OPT_TEXT_(T, a.signal, "signal", NULL, "the signal parameter", "the signal (signals lists them)"),   \
    OPT_PARAM_(T, a.window, "window", P_WINDOW, NULL, "the window parameter",                          \
               "hann, hamming, blackman, flattop or rect"),                                        \
    OPT_INT_(T, a.nfft, "nfft", NFFT_LO, 16777216, NULL, NFFT_NOTE, "samples per segment"),             \
    OPT_PARAM_(T, a.overlap, "overlap", P_OVERLAP, NULL, OVERLAP_NOTE, "of segments and frames"),       \
    OPT_PARAM_(T, a.scale, "scale", P_SCALE, NULL, "the scale parameter", "peak, rms, power or psd"),   \
    OPT_PARAM_(T, a.db, "db", P_DB, NULL, "the db parameter", "on: levels in dB re ref"),               \
    OPT_TEXT_(T, a.ref, "ref", NULL, "1", "the dB reference, a positive number in the signal's unit"),  \
    OPT_PARAM_(T, a.detrend, "detrend", P_DETREND, NULL, "the detrend parameter", "mean or none"),      \
    OPT_QUANTITY_(T, a.from, "t0", Q_TIME, "s", NULL, "the start", "the time window's start in s"),    \
    OPT_QUANTITY_(T, a.to, "t1", Q_TIME, "s", NULL, "the end", "the time window's end in s")

#define NFFT_PARAM_OR(N) "the nfft parameter, or " GS_STR(N) " when it is 0"

static const opt_def spectrum_options[] = {
    ANALYSIS_OPTS(spectrum_request, 0, "the nfft parameter; 0: the span in one segment",
                  "the overlap parameter"),
    OPT_END,
};

static const opt_def peaks_options[] = {
    OPT_INT_(peaks_request, n, "n", 1, 1000, GS_STR(PEAKS_N_DEFAULT), NULL, "how many peaks, strongest first"),
    OPT_TEXT_(peaks_request, min_db, "min_db", NULL, "none", "drop peaks below this level in dB re the "
              "spectrum's ref"),
    OPT_TEXT_(peaks_request, f0, "f0", NULL, "the first bin", "the band's start (Hz; orders after "
              "orderspectrum, s after cepstrum)"),
    OPT_TEXT_(peaks_request, f1, "f1", NULL, "the last bin", "the band's end"),
    OPT_END,
};

static const opt_def stft_options[] = {
    ANALYSIS_OPTS(stft_request, 2, NFFT_PARAM_OR(STFT_NFFT_DEFAULT), GS_STR(MAP_OVERLAP_DEFAULT)),
    OPT_END,
};

static const char *const waterfall_axes[] = {[WATERFALL_TIME] = "time", [WATERFALL_RPM] = "rpm", NULL};

static const opt_def waterfall_options[] = {
    ANALYSIS_OPTS(waterfall_request, 2, NFFT_PARAM_OR(WATERFALL_NFFT_DEFAULT), "0"),
    OPT_INT_(waterfall_request, slices, "slices", 2, 1000, GS_STR(WATERFALL_SLICES_DEFAULT), NULL,
             "how many spectra"),
    OPT_CHOICE_(waterfall_request, axis, "axis", waterfall_axes, "time", NULL,
                "slices at evenly spaced times, or speeds of a run-up"),
    OPT_END,
};

static const char *const rpmmap_modes[] = {[RPMMAP_TIME] = "time", [RPMMAP_BINS] = "bins", NULL};

static const opt_def rpmmap_options[] = {
    ANALYSIS_OPTS(rpmmap_request, 2, NFFT_PARAM_OR(RPMMAP_NFFT_DEFAULT), GS_STR(MAP_OVERLAP_DEFAULT)),
    OPT_TEXT_(rpmmap_request, rpm, "rpm", NULL, "rpm1", "the speed signal"),
    OPT_QUANTITY_(rpmmap_request, res, "res", Q_FREQ, "Hz", NULL, "from nfft", "the bin spacing (Hz) instead "
                  "of nfft="),
    OPT_CHOICE_(rpmmap_request, mode, "mode", rpmmap_modes, "time", NULL,
                "frames at the speed of their centre, or averaged in speed bins"),
    OPT_QUANTITY_(rpmmap_request, binwidth, "binwidth", Q_SPEED, "rpm", NULL, "a fiftieth of the speed range",
                  "the speed bins' width (mode=bins)"),
    OPT_END,
};

#define ORDER_OPTS(RES_DEFAULT, OVERLAP_NOTE)                                                              \
    ANALYSIS_OPTS(order_request, 0, "none: res= sets it", OVERLAP_NOTE),                                  \
    OPT_TEXT_(order_request, rpm, "rpm", NULL, "rpm1", "the speed signal"),                               \
    OPT_POSITIVE_(order_request, res, "res", "orders", GS_STR(RES_DEFAULT), NULL,                         \
                  "the resolution in orders: frames of 1/res revolutions"),                              \
    OPT_POSITIVE_(order_request, orders, "orders", "", NULL, "all that every speed shows below fs/2",     \
                  "the highest order kept")

static const opt_def ordermap_options[] = {
    ORDER_OPTS(ORDERMAP_RES_DEFAULT, GS_STR(MAP_OVERLAP_DEFAULT)),
    OPT_END,
};

static const opt_def orderspectrum_options[] = {
    ORDER_OPTS(ORDERSPECTRUM_RES_DEFAULT, "the overlap parameter"),
    OPT_END,
};

/* The request's options from the words, and the command line its view keeps. */
static int analysis_options(gs_ctx *ctx, const char *cmd, const opt_def *opts, int argc, lex_word *argv,
                            void *request, const char **command, char *buf, size_t n)
{
    if (opts_parse(cmd, opts, argc, argv, request, &ctx->err) != GS_OK)
        return GS_ERR;
    if (csv_command_line(buf, n, cmd, argc, argv, &ctx->err) != GS_OK)
        return GS_ERR;
    *command = buf;
    return GS_OK;
}

/* ---- spectrum ------------------------------------------------------------------- */

static int do_spectrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    spectrum_request rq;
    char line[512];
    if (analysis_options(ctx, "spectrum", spectrum_options, argc, argv, &rq, &rq.a.command, line,
                         sizeof line) != GS_OK)
        return GS_ERR;
    spectrum_result r;
    if (view_spectrum_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const view_meta *m = &ctx->session->views.spec_m;
    const spectrum *sp = &ctx->session->views.spec;
    const spectrum_opts *so = &r.a.so;
    char unit[96], rate[48] = "";
    value_unit(unit, sizeof unit, m->unit, so->scale, m->db, m->ref, freq_unit(m));
    if (!m->per_sample)
        snprintf(rate, sizeof rate, " at %.9g Hz", r.a.fs);
    fprintf(ctx->out, "spectrum: %s over %.9g .. %.9g %s (%zu samples%s): %zu segment%s of %zu, "
            "%s window, %zu bins of %.6g %s (ENBW %.3g bins); %s, %s\n",
            m->signal, m->from, m->to, time_unit(m), r.a.samples, rate, sp->segments,
            sp->segments == 1 ? "" : "s", sp->nfft, window_name(so->window), sp->nbins, sp->df, freq_unit(m),
            sp->enbw, scale_phrase(so->scale), unit);
    fprintf(ctx->out, "spectrum: strongest %.6g %s at %.6g %s (bin %zu)\n",
            display_value(sp->value[r.strongest], so->scale, m->db, m->ref), unit, sp->freq[r.strongest],
            freq_unit(m), r.strongest);
    return GS_OK;
}

const command_def cmd_spectrum = {
    "spectrum", do_spectrum,
    "spectrum [signal=ay1] [window=hann|hamming|blackman|flattop|rect] [nfft=] [overlap=] [t0=] "
    "[t1=] [scale=peak|rms|power|psd] [db=on|off] [ref=] [detrend=mean|none]",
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
    spectrum_options, NULL,
};

/* ---- peaks ---------------------------------------------------------------------- */

static int do_peaks(gs_ctx *ctx, int argc, lex_word *argv)
{
    peaks_request rq;
    char line[512];
    if (analysis_options(ctx, "peaks", peaks_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    peaks_result r;
    if (view_peaks_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const analysis_views *v = &ctx->session->views;
    spectral_view w;
    view_spectral(v, (spectral_kind)v->peaks_kind, &w);
    const view_meta *sm = w.m;
    const spectrum *sp = w.sp;
    char unit[96];
    value_unit(unit, sizeof unit, sm->unit, sp->opts.scale, sm->db, sm->ref,
               w.kind == SPECTRAL_ORDERSPECTRUM ? "order" : freq_unit(sm));
    for (char *c = unit; *c; c++)
        if (*c == ' ')
            *c = '_';   /* one word per column */
    if (w.kind == SPECTRAL_ORDERSPECTRUM)
        fprintf(ctx->out, "order amplitude unit label\n");
    else
        fprintf(ctx->out, "%s_%s amplitude unit label\n", w.axis, w.axis_unit);
    for (size_t i = 0; i < v->npeaks; i++)
        fprintf(ctx->out, "%-12.6f %-12.6g %s %s\n", v->peaks[i].freq,
                display_value(v->peaks[i].value, sp->opts.scale, sm->db, sm->ref), unit,
                v->peaks[i].label[0] ? v->peaks[i].label : "-");
    if (!v->labelled) {
        fprintf(ctx->out, "note: %s\n", r.note);
        return GS_OK;
    }
    const char *tu = w.kind == SPECTRAL_ORDERSPECTRUM ? "orders" : w.axis_unit;
    if (w.kind == SPECTRAL_ORDERSPECTRUM)
        fprintf(ctx->out, "labels in orders of the reference shaft");
    else if (sm->per_sample)
        fprintf(ctx->out, "labels at %.9g samples per revolution", 1 / v->shaft_hz);
    else
        fprintf(ctx->out, "labels at %.6g rpm", sm->rpm_mean);
    if (v->mach.has_gears)
        fprintf(ctx->out, ": fr1 %.6g, fr2 %.6g, fr3 %.6g, fm1 %.6g, fm2 %.6g %s", v->kin.fr[0], v->kin.fr[1],
                v->kin.fr[2], v->kin.fm[0], v->kin.fm[1], w.kind == SPECTRAL_ORDERSPECTRUM ? "orders" : tu);
    if (v->mach.has_bearing) {
        double f = w.kind == SPECTRAL_ORDERSPECTRUM ? 1 : v->shaft_hz;
        fprintf(ctx->out, "%s fr %.6g, BPFI %.6g, BPFO %.6g, BSF %.6g, FTF %.6g %s", v->mach.has_gears ? ";" : ":",
                f, v->mach.bpfi * f, v->mach.bpfo * f, v->mach.bsf * f, v->mach.ftf * f,
                w.kind == SPECTRAL_ORDERSPECTRUM ? "orders" : tu);
    }
    if (v->mach.has_bearing)
        fprintf(ctx->out, ", within %.3g %s (defect lines within %g %% for the elements' slip)\n", v->tol, tu,
                100 * LABEL_BEARING_SLIP);
    else
        fprintf(ctx->out, ", within %.3g %s\n", v->tol, tu);
    return GS_OK;
}

const command_def cmd_peaks = {
    "peaks", do_peaks,
    "peaks [n=10] [min_db=] [f0=] [f1=]",
    "the strongest peaks of the last spectrum-like view, labelled from the set's machine",
    "The n strongest local maxima of the spectrum-like view computed last\n"
    "(spectrum, envelope, orderspectrum or cepstrum; default 10; min_db=\n"
    "drops those below that level in dB re the view's ref; f0= and f1=\n"
    "bound the band searched, in the view's abscissa), strongest\n"
    "first.  Each frequency and value is refined between bins by the\n"
    "parabola through the logarithms of the three bins around the maximum.\n"
    "Labels come from the machine of the signal's set (signals shows it): a\n"
    "run's is the gear train, an imported record's the bearing or teeth given\n"
    "at import, or none.  A gear train, at the mean speed over the span, gives\n"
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
    peaks_options, NULL,
};

/* ---- stft and waterfall --------------------------------------------------------------- */

static int do_stft(gs_ctx *ctx, int argc, lex_word *argv)
{
    stft_request rq;
    char line[512];
    if (analysis_options(ctx, "stft", stft_options, argc, argv, &rq, &rq.a.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    stft_result r;
    if (view_stft_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const view_meta *vm = &ctx->session->views.stft_m;
    const tf_map *m = &ctx->session->views.stft;
    const spectrum_opts *so = &r.a.so;
    size_t ix, iy;
    map_max(m, &ix, &iy);
    char unit[96];
    value_unit(unit, sizeof unit, vm->unit, so->scale, vm->db, vm->ref, freq_unit(vm));
    size_t step = m->nx > 1 ? (size_t)llround((m->x[1] - m->x[0]) * r.a.fs) : m->nfft;
    fprintf(ctx->out, "stft: %s over %.9g .. %.9g %s: %zu frames of %zu samples every %zu (%.3g %% overlap), "
            "centred at %.6g .. %.6g %s; %zu bins of %.6g %s; %s window, %s, %s\n",
            vm->signal, vm->from, vm->to, time_unit(vm), m->nx, m->nfft, step,
            100.0 * (double)(m->nfft - step) / (double)m->nfft, m->x[0], m->x[m->nx - 1], time_unit(vm), m->ny,
            m->df, freq_unit(vm), window_name(so->window), scale_phrase(so->scale), unit);
    fprintf(ctx->out, "stft: strongest %.6g %s at %.6g %s, %.6g %s\n",
            display_value(m->v[ix * m->ny + iy], so->scale, vm->db, vm->ref), unit, m->x[ix], time_unit(vm),
            m->y[iy], freq_unit(vm));
    return GS_OK;
}

const command_def cmd_stft = {
    "stft", do_stft,
    "stft [signal=] [nfft=1024] [overlap=75%] [window=] [scale=] [db=] [ref=] [detrend=] [t0=] [t1=]",
    "short-time Fourier transform (spectrogram) of a signal",
    "Frames of nfft samples (default 1024, or the nfft parameter when it is\n"
    "not 0) stepping by nfft (1 - overlap) (default overlap 75 %), each\n"
    "windowed and transformed with the spectrum's scaling; each frame is\n"
    "stamped with the time of its centre (no padding at the ends: MATLAB's\n"
    "spectrogram, scipy.signal.stft with boundary=None, padded=False).  The\n"
    "matrix is kept for plot stft and export stft.",
    COMPLETE_NONE, 0,
    NULL,
    stft_options, NULL,
};

static int do_waterfall(gs_ctx *ctx, int argc, lex_word *argv)
{
    waterfall_request rq;
    char line[512];
    if (analysis_options(ctx, "waterfall", waterfall_options, argc, argv, &rq, &rq.a.command, line,
                         sizeof line) != GS_OK)
        return GS_ERR;
    waterfall_result r;
    if (view_waterfall_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const analysis_views *v = &ctx->session->views;
    const view_meta *vm = &v->wf_m;
    const tf_map *m = &v->wf;
    const spectrum_opts *so = &r.a.so;
    char unit[96];
    value_unit(unit, sizeof unit, vm->unit, so->scale, vm->db, vm->ref, freq_unit(vm));
    fprintf(ctx->out, "waterfall: %s, %zu slices of %zu samples at %s %.6g .. %.6g %s; %zu bins of %.6g %s; "
            "%s window, %s, %s\n", vm->signal, m->nx, m->nfft, v->wf_rpm ? "speeds" : "times", m->x[0],
            m->x[m->nx - 1], v->wf_rpm ? "rpm" : time_unit(vm), m->ny, m->df, freq_unit(vm),
            window_name(so->window), scale_phrase(so->scale), unit);
    return GS_OK;
}

const command_def cmd_waterfall = {
    "waterfall", do_waterfall,
    "waterfall [signal=] [slices=20] [axis=time|rpm] [nfft=4096] [window=] [scale=] [db=] [ref=] "
    "[detrend=] [t0=] [t1=]",
    "stacked spectra at evenly spaced times or speeds (3D waterfall data)",
    "slices spectra (default 20) of nfft samples each (default 4096, or the\n"
    "nfft parameter), centred at evenly spaced times over the span\n"
    "(axis=time), or, in a run-up, at the first instants the speed reaches\n"
    "evenly spaced values between its extremes (axis=rpm).  The data of a\n"
    "3D waterfall FFT: plot waterfall draws it, export waterfall writes it.",
    COMPLETE_NONE, 0,
    NULL,
    waterfall_options, NULL,
};

/* ---- rpm and order maps ---------------------------------------------------------------- */

static int do_rpmmap(gs_ctx *ctx, int argc, lex_word *argv)
{
    rpmmap_request rq;
    char line[512];
    if (analysis_options(ctx, "rpmmap", rpmmap_options, argc, argv, &rq, &rq.a.command, line,
                         sizeof line) != GS_OK)
        return GS_ERR;
    rpmmap_result r;
    if (view_rpmmap_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const analysis_views *v = &ctx->session->views;
    const view_meta *vm = &v->rpmmap_m;
    const tf_map *m = &v->rpmmap;
    const spectrum_opts *so = &r.a.so;
    const char *speed = rq.rpm.given ? rq.rpm.v : "rpm1";
    char unit[96];
    value_unit(unit, sizeof unit, vm->unit, so->scale, vm->db, vm->ref, freq_unit(vm));
    if (!v->rpmmap_bins)
        fprintf(ctx->out, "rpmmap: %s against %s, %.6g .. %.6g rpm: %zu frames of %zu samples (%.3g %% "
                "overlap), each at the speed of its centre; %zu bins of %.6g Hz; %s window, %s, %s\n",
                vm->signal, speed, vm->rpm_lo, vm->rpm_hi, m->nx, m->nfft, 100 * so->overlap, m->ny, m->df,
                window_name(so->window), scale_phrase(so->scale), unit);
    else
        fprintf(ctx->out, "rpmmap: %s against %s, %.6g .. %.6g rpm: frames of %zu samples (%.3g %% overlap) "
                "averaged in %zu bins of %.6g rpm; %zu bins of %.6g Hz; %s window, %s, %s\n",
                vm->signal, speed, vm->rpm_lo, vm->rpm_hi, m->nfft, 100 * so->overlap, m->nx, r.binwidth,
                m->ny, m->df, window_name(so->window), scale_phrase(so->scale), unit);
    return GS_OK;
}

const command_def cmd_rpmmap = {
    "rpmmap", do_rpmmap,
    "rpmmap [signal=] [rpm=rpm1] [res=HZ] [mode=time|bins] [binwidth=RPM] [nfft=1024] [overlap=75%] "
    "[window=] [scale=] [db=] [ref=] [detrend=] [t0=] [t1=]",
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
    rpmmap_options, NULL,
};

static int do_ordermap(gs_ctx *ctx, int argc, lex_word *argv)
{
    order_request rq;
    char line[512];
    if (analysis_options(ctx, "ordermap", ordermap_options, argc, argv, &rq, &rq.a.command, line,
                         sizeof line) != GS_OK)
        return GS_ERR;
    order_result r;
    if (view_ordermap_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const view_meta *vm = &ctx->session->views.ordermap_m;
    const tf_map *m = &ctx->session->views.ordermap;
    const spectrum_opts *so = &r.a.so;
    char unit[96];
    value_unit(unit, sizeof unit, vm->unit, so->scale, vm->db, vm->ref, "order");
    fprintf(ctx->out, "ordermap: %s over %.9g .. %.9g s, %.6g revolutions resampled at %.6g samples per "
            "revolution (orders up to %.6g): %zu frames of %.3g revolutions (%.3g %% overlap), each at the "
            "speed of its centre; %zu bins of %.6g orders; %s window, %s, %s\n",
            vm->signal, vm->from, vm->to, r.revs, r.spr, fmin(r.orders, r.spr / 2), m->nx,
            (double)m->nfft / r.spr, 100 * so->overlap, m->ny, m->df, window_name(so->window),
            scale_phrase(so->scale), unit);
    return GS_OK;
}

const command_def cmd_ordermap = {
    "ordermap", do_ordermap,
    "ordermap [signal=] [rpm=rpm1] [res=0.5] [orders=] [overlap=75%] [window=] [scale=] [db=] [ref=] "
    "[detrend=] [t0=] [t1=]",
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
    ordermap_options, NULL,
};

static int do_orderspectrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    order_request rq;
    char line[512];
    if (analysis_options(ctx, "orderspectrum", orderspectrum_options, argc, argv, &rq, &rq.a.command, line,
                         sizeof line) != GS_OK)
        return GS_ERR;
    order_result r;
    if (view_orderspectrum_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const view_meta *vm = &ctx->session->views.orderspec_m;
    const spectrum *sp = &ctx->session->views.orderspec;
    const spectrum_opts *so = &r.a.so;
    char unit[96];
    value_unit(unit, sizeof unit, vm->unit, so->scale, vm->db, vm->ref, "order");
    fprintf(ctx->out, "orderspectrum: %s over %.9g .. %.9g s, %.6g revolutions at %.6g samples per "
            "revolution (orders up to %.6g): %zu segments of %.3g revolutions, %s window, %zu bins of %.6g "
            "orders; %s, %s\n", vm->signal, vm->from, vm->to, r.revs, r.spr, fmin(r.orders, r.spr / 2),
            sp->segments, (double)sp->nfft / r.spr, window_name(so->window), sp->nbins, sp->df,
            scale_phrase(so->scale), unit);
    fprintf(ctx->out, "orderspectrum: strongest %.6g %s at order %.6g\n",
            display_value(sp->value[r.strongest], so->scale, vm->db, vm->ref), unit, sp->freq[r.strongest]);
    return GS_OK;
}

const command_def cmd_orderspectrum = {
    "orderspectrum", do_orderspectrum,
    "orderspectrum [signal=] [rpm=rpm1] [res=0.1] [orders=] [overlap=] [window=] [scale=] [db=] "
    "[ref=] [detrend=] [t0=] [t1=]",
    "spectrum in orders of the pinion shaft, by computed order tracking",
    "The signal resampled at constant pinion angle increments as for\n"
    "ordermap, then its averaged spectrum (Welch, segments of 1/res\n"
    "revolutions, default res 0.1 order, overlapping by the overlap\n"
    "parameter) against orders of the pinion shaft: order 30 is fm1 with\n"
    "z1 = 30, whatever the speed did.",
    COMPLETE_NONE, 0,
    NULL,
    orderspectrum_options, NULL,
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

const opt_def export_file_options[] = {
    OPT_TEXT_(export_file_request, file, "file", NULL, NULL, "the CSV file to write (required)"),
    OPT_END,
};

/* The start of every view export: file= (nothing else), the view there,
 * the provenance lines; *path is the file to commit to. */
static int view_begin(gs_ctx *ctx, const char *what, const view_meta *m, int argc, lex_word *argv,
                      csv_doc *d, const char **path)
{
    export_file_request rq = {0};
    if (export_parse(ctx, what, export_file_options, argc, argv, &rq, &rq.file) != GS_OK)
        return GS_ERR;
    gs_session *s = ctx->session;
    if (!m->valid)
        return cmd_fail(ctx, "export %s: nothing to export yet (%s first)", what, what);
    /* its provenance would name the present run's parameters: refuse */
    if (!view_current(s, m))
        return cmd_fail(ctx, "export %s: the %s is of earlier signals than the present ones; compute it "
                        "again (%s)", what, what, what);
    *path = rq.file.v;
    char head[64];
    snprintf(head, sizeof head, "export %s", what);
    char *command = csv_command_text(head, argc, argv);    /* whole, however long */
    if (!command)
        return cmd_fail(ctx, "%s: out of memory", head);
    gs_err e;
    /* a run's signal: the parameters of that run; an imported one: its file */
    int rc = csv_begin(d, s, &s->run_params, command, view_params_shown,
                       m->from_run ? (int)(sizeof view_params_shown / sizeof view_params_shown[0]) : 0, &e);
    free(command);
    if (rc != GS_OK)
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
    spectral_view w;
    view_spectral(v, (spectral_kind)v->peaks_kind, &w);
    spectrum_scale sc = w.sp->opts.scale;
    const char *xu = w.kind == SPECTRAL_ORDERSPECTRUM ? "order" : w.axis_unit;
    fprintf(d.f, "# peaks of the %s\n", w.name);
    if (v->labelled)
        fprintf(d.f, "# labels at %.9g rpm, within %.6g %s\n", m->rpm_mean, v->tol, xu);
    char unit[96];
    value_unit(unit, sizeof unit, m->unit, sc, m->db, m->ref, xu);
    fprintf(d.f, "%s [%s],%s [%s],label\n", w.axis, xu, value_name(sc, m->db), unit);
    for (size_t i = 0; i < v->npeaks; i++)
        fprintf(d.f, "%.12g,%.9g,%s\n", v->peaks[i].freq, display_value(v->peaks[i].value, sc, m->db, m->ref),
                v->peaks[i].label);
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

/* ---- the views of measured-record diagnosis (cmd_dsp.c computes them) ----------- */

int export_envelope(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_spectrum_like(ctx, argc, argv, "envelope", &v->env_m, &v->env, "freq", "Hz");
}

int export_cepstrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    return export_spectrum_like(ctx, argc, argv, "cepstrum", &v->cep_m, &v->cep, "quefrency", "s");
}

/* one row per band cell: the level, the cell's centre, the band's kurtosis */
int export_kurtogram(gs_ctx *ctx, int argc, lex_word *argv)
{
    const analysis_views *v = &ctx->session->views;
    const tf_map *k = &v->kurt;
    csv_doc d;
    const char *path;
    if (view_begin(ctx, "kurtogram", &v->kurt_m, argc, argv, &d, &path) != GS_OK)
        return GS_ERR;
    fprintf(d.f, "# highest: kurtosis %.9g, band centre %.9g Hz, width %.9g Hz\n", v->kurt_best[2], v->kurt_best[0],
            v->kurt_best[1]);
    fprintf(d.f, "level,freq [Hz],kurtosis\n");
    for (size_t i = 0; i < k->nx; i++)
        for (size_t j = 0; j < k->ny; j++)
            fprintf(d.f, "%.6g,%.12g,%.9g\n", k->x[i], k->y[j], k->v[i * k->ny + j]);
    return view_commit(ctx, &d, path, k->nx * k->ny, "kurtogram");
}

/* ---- overlays -------------------------------------------------------------------- */

int spectral_overlay(gs_ctx *ctx, spectral_kind k, const char *signal, spectrum *out, view_meta *m)
{
    const analysis_views *v = &ctx->session->views;
    spectral_view w;
    if (view_spectral(v, k, &w) != GS_OK)
        return cmd_fail(ctx, "plot: no %s to overlay yet", k == SPECTRAL_NONE ? "view" : w.name);
    /* the view's own command line, with signal= the one asked for: the
     * overlay is computed exactly as the view was */
    lex_line line;
    gs_err le;
    if (lex_split(w.m->command, NULL, &line, &le) != GS_OK || line.ncmd != 1 || line.cmd[0].argc < 1)
        return cmd_fail(ctx, "plot: cannot read back the %s's command line '%s'", w.name, w.m->command);
    lex_cmd *c = &line.cmd[0];
    lex_word words[64];
    int n = 0;
    for (int i = 1; i < c->argc && n < 63; i++)
        if (!(c->argv[i].eq == 6 && !strncmp(c->argv[i].text, "signal", 6)))
            words[n++] = c->argv[i];
    char sigword[2 * SIGSET_NAME_MAX + 8];
    snprintf(sigword, sizeof sigword, "signal=%s", signal);
    words[n++] = (lex_word){sigword, 6};
    int rc = GS_ERR;
    char cmdline[512];
    if (k == SPECTRAL_SPECTRUM) {
        spectrum_request rq;
        spectrum_result r;
        if (analysis_options(ctx, "spectrum", spectrum_options, n, words, &rq, &rq.a.command, cmdline,
                             sizeof cmdline) == GS_OK)
            rc = view_spectrum_make(ctx->session, &rq, out, m, &r, &ctx->err);
    } else if (k == SPECTRAL_ORDERSPECTRUM) {
        order_request rq;
        order_result r;
        if (analysis_options(ctx, "orderspectrum", orderspectrum_options, n, words, &rq, &rq.a.command, cmdline,
                             sizeof cmdline) == GS_OK)
            rc = view_orderspectrum_make(ctx->session, &rq, out, m, &r, &ctx->err);
    } else if (k == SPECTRAL_ENVELOPE) {
        envelope_request rq;
        envelope_result r;
        if (analysis_options(ctx, "envelope", envelope_options, n, words, &rq, &rq.a.command, cmdline,
                             sizeof cmdline) == GS_OK)
            rc = view_envelope_make(ctx->session, &rq, out, m, &r, &ctx->err);
    } else {
        cmd_fail(ctx, "plot: overlays of the %s are not made yet", w.name);
    }
    lex_free(&line);
    return rc;
}
