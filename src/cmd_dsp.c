/* cmd_dsp.c - filter, envelope, kurtogram, integrate and cepstrum at the
 * prompt.  The session layer computes and keeps (view_dsp.c); this file
 * reads the options into the requests and says in a line or two what was
 * done, with the band and the orders that make it reproducible. */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "csv.h"
#include "dsp.h"
#include "strutil.h"
#include "view_ops.h"
#include "viewtable.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int dsp_options(gs_ctx *ctx, const char *cmd, const opt_def *opts, int argc, lex_word *argv, void *request,
                       const char **command, char *buf, size_t n)
{
    if (opts_parse(cmd, opts, argc, argv, request, &ctx->err) != GS_OK)
        return GS_ERR;
    if (csv_command_line(buf, n, cmd, argc, argv, &ctx->err) != GS_OK)
        return GS_ERR;
    *command = buf;
    return GS_OK;
}

/* "SET.NAME", or NAME when the set has no name */
static void qualified(char *buf, size_t n, const char *set, const char *name)
{
    if (set[0])
        snprintf(buf, n, "%s.%s", set, name);
    else
        snprintf(buf, n, "%s", name);
}

/* "(N samples at FS Hz)", or without a rate "(N samples, no sampling rate)" */
static const char *rate_text(char *buf, size_t n, size_t samples, double fs, int per_sample)
{
    if (per_sample)
        snprintf(buf, n, "%zu samples, no sampling rate: frequencies in cycles/sample", samples);
    else
        snprintf(buf, n, "%zu samples at %.9g Hz", samples, fs);
    return buf;
}

#define ORDER_HELP "the Butterworth design order (the zero-phase filter's is twice it)"

/* ---- filter ------------------------------------------------------------------- */

static const opt_def filter_options[] = {
    OPT_TEXT_(filter_request, signal, "signal", NULL, "the signal parameter", "the signal (SET.NAME or NAME)"),
    OPT_TEXT_(filter_request, band, "band", NULL, "none", "LO:HI in Hz: a band-pass"),
    OPT_QUANTITY_(filter_request, low, "low", Q_FREQ, "Hz", NULL, "none", "the low edge alone: a high-pass above it"),
    OPT_QUANTITY_(filter_request, high, "high", Q_FREQ, "Hz", NULL, "none", "the high edge alone: a low-pass below it"),
    OPT_INT_(filter_request, order, "order", 1, FILTER_ORDER_MAX, GS_STR(FILTER_ORDER_DEFAULT), NULL, ORDER_HELP),
    OPT_TEXT_(filter_request, as, "as", NULL, "NAME_bp, NAME_hp or NAME_lp", "the new signal's name"),
    OPT_END,
};

static int do_filter(gs_ctx *ctx, int argc, lex_word *argv)
{
    filter_request rq;
    char line[512];
    if (dsp_options(ctx, "filter", filter_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    filter_result r;
    if (view_filter_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    char what[96], to[2 * SIGSET_NAME_MAX + 2], rate[96];
    const char *fu = r.per_sample ? "cycles/sample" : "Hz";
    if (r.kind == FILTER_BAND)
        snprintf(what, sizeof what, "band-pass %.6g .. %.6g %s", r.f1, r.f2, fu);
    else if (r.kind == FILTER_HIGH)
        snprintf(what, sizeof what, "high-pass above %.6g %s", r.f1, fu);
    else
        snprintf(what, sizeof what, "low-pass below %.6g %s", r.f2, fu);
    qualified(to, sizeof to, r.set, r.name);
    fprintf(ctx->out, "filter: %s %s, Butterworth of design order %d, zero-phase (forward-backward: "
            "effective order %d, -6 dB at the edges), %zu samples of odd padding at each end\n",
            r.from, what, r.order, 2 * r.order, r.padlen);
    fprintf(ctx->out, "filter: -> %s (%s)\n", to, rate_text(rate, sizeof rate, r.n, r.fs, r.per_sample));
    return GS_OK;
}

const command_def cmd_filter = {
    "filter", do_filter,
    "filter [signal=] band=LO:HI | low=F | high=F [order=4] [as=NAME]",
    "zero-phase Butterworth band-, high- or low-pass of a signal, as a new signal",
    "A Butterworth filter of the design order (default 4), as second-order\n"
    "sections by the bilinear transform with prewarping\n"
    "(scipy.signal.butter(output='sos')), applied forward and backward with\n"
    "odd padding and steady-state initial conditions (scipy's sosfiltfilt):\n"
    "no phase shift, and an effective order of twice the design order\n"
    "(-6 dB at the edges).  band=LO:HI is a band-pass; low=F alone a\n"
    "high-pass above F; high=F alone a low-pass below F (low= and high=\n"
    "together are band=).  Edges in Hz inside (0, fs/2), or in cycles/sample\n"
    "inside (0, 0.5) for a record without a sampling rate.  The result is a\n"
    "new signal of the signal's set, NAME_bp, NAME_hp or NAME_lp unless\n"
    "as= names it; made again, it is replaced.  docs/analysis.md, \"Filters\n"
    "and envelope\", has the design.",
    COMPLETE_NONE, 0,
    NULL,
    filter_options, NULL,
};

/* ---- envelope ----------------------------------------------------------------- */

const opt_def envelope_options[] = {
    OPT_TEXT_(envelope_request, a.signal, "signal", NULL, "the signal parameter", "the signal (SET.NAME or NAME)"),
    OPT_TEXT_(envelope_request, band, "band", "auto", NULL, "LO:HI in Hz, or auto: the kurtogram's band"),
    OPT_INT_(envelope_request, order, "order", 1, FILTER_ORDER_MAX, GS_STR(FILTER_ORDER_DEFAULT), NULL, ORDER_HELP),
    OPT_INT_(envelope_request, level, "level", 1, 20, NULL, "7, or floor(log2 n) - 7 when less",
             "the kurtogram's levels (band=auto)"),
    OPT_PARAM_(envelope_request, a.window, "window", P_WINDOW, NULL, "the window parameter",
               "hann, hamming, blackman, flattop or rect"),
    OPT_INT_(envelope_request, a.nfft, "nfft", 0, 16777216, NULL, "the nfft parameter; 0: the span in one segment",
             "samples per segment of the envelope's spectrum"),
    OPT_PARAM_(envelope_request, a.overlap, "overlap", P_OVERLAP, NULL, "the overlap parameter", "of segments"),
    OPT_PARAM_(envelope_request, a.scale, "scale", P_SCALE, NULL, "the scale parameter", "peak, rms, power or psd"),
    OPT_PARAM_(envelope_request, a.db, "db", P_DB, NULL, "the db parameter", "on: levels in dB re ref"),
    OPT_TEXT_(envelope_request, a.ref, "ref", NULL, "1", "the dB reference, a positive number in the signal's unit"),
    OPT_PARAM_(envelope_request, a.detrend, "detrend", P_DETREND, NULL, "the detrend parameter", "mean or none"),
    OPT_QUANTITY_(envelope_request, a.from, "t0", Q_TIME, "s", NULL, "the start", "the time window's start in s"),
    OPT_QUANTITY_(envelope_request, a.to, "t1", Q_TIME, "s", NULL, "the end", "the time window's end in s"),
    OPT_TEXT_(envelope_request, as, "as", NULL, "none", "also keep the envelope as a signal of this name"),
    OPT_END,
};

static const char *scale_word(spectrum_scale s)
{
    switch (s) {
    case SCALE_PEAK: return "peak scaling: a modulation of amplitude a reads a";
    case SCALE_RMS: return "rms scaling: a modulation of amplitude a reads a/sqrt(2)";
    case SCALE_POWER: return "power scaling";
    case SCALE_PSD: return "psd scaling";
    }
    return "";
}

static int do_envelope(gs_ctx *ctx, int argc, lex_word *argv)
{
    envelope_request rq;
    char line[512];
    if (dsp_options(ctx, "envelope", envelope_options, argc, argv, &rq, &rq.a.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    envelope_result r;
    if (view_envelope_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const analysis_views *v = &ctx->session->views;
    const view_meta *m = &v->env_m;
    const spectrum *sp = &v->env;
    char band[160], filt[160], unit[96], rate[96];
    const char *fu = freq_unit(m);
    if (r.auto_band)
        snprintf(band, sizeof band, "band %.6g .. %.6g %s chosen by the kurtogram (level %.3g of %d, spectral "
                 "kurtosis %.4g)", r.band[0], r.band[1], fu, r.kurt_level, r.nlevel, r.kurtosis);
    else
        snprintf(band, sizeof band, "band %.6g .. %.6g %s", r.band[0], r.band[1], fu);
    if (!r.filtered)
        snprintf(filt, sizeof filt, "the whole band: no filter");
    else
        snprintf(filt, sizeof filt, "%s of design order %d (zero-phase: effective order %d)",
                 r.band[0] <= 0 ? "low-pass" : r.band[1] >= r.fs / 2 ? "high-pass" : "band-pass", r.order,
                 2 * r.order);
    fprintf(ctx->out, "envelope: %s over %.9g .. %.9g %s (%s): %s, %s\n", m->signal, m->from, m->to, time_unit(m),
            rate_text(rate, sizeof rate, r.samples, r.fs, r.per_sample), band, filt);
    value_unit(unit, sizeof unit, m->unit, r.so.scale, m->db, m->ref, fu);
    fprintf(ctx->out, "envelope: |analytic signal|, mean removed; its spectrum: %zu segment%s of %zu, %s window, "
            "%zu bins of %.6g %s; %s, %s\n", sp->segments, sp->segments == 1 ? "" : "s", sp->nfft,
            window_name(r.so.window), sp->nbins, sp->df, fu, scale_word(r.so.scale), unit);
    fprintf(ctx->out, "envelope: strongest %.6g %s at %.6g %s (bin %zu)%s%s\n",
            display_value(sp->value[r.strongest], r.so.scale, m->db, m->ref), unit, sp->freq[r.strongest], fu,
            r.strongest, r.as[0] ? "; envelope kept as " : "", r.as);
    return GS_OK;
}

const command_def cmd_envelope = {
    "envelope", do_envelope,
    "envelope [signal=] [band=auto|LO:HI] [order=4] [level=] [nfft=] [window=] [overlap=] [scale=] [db=] "
    "[ref=] [detrend=] [t0=] [t1=] [as=NAME]",
    "envelope spectrum: band-pass, Hilbert envelope, its spectrum (bearing diagnosis)",
    "The signal over t0..t1 is band-passed (zero-phase Butterworth, as\n"
    "filter), its analytic signal taken through the FFT (scipy.signal.hilbert),\n"
    "and the spectrum of its modulus, the mean removed, computed as spectrum\n"
    "computes (window, nfft, overlap, scale, db, ref): the repetition rates of\n"
    "the impacts that excite a resonance (bearing defect frequencies) are its\n"
    "lines.  band=auto (the default) runs the kurtogram (see kurtogram) and\n"
    "takes the band of highest spectral kurtosis; a band reaching 0 or fs/2\n"
    "is a low- or high-pass, the whole band no filter.  peaks then lists the\n"
    "envelope spectrum's lines, plot envelope draws it; as= keeps the\n"
    "envelope itself as a signal.  docs/analysis.md, \"Filters and envelope\".",
    COMPLETE_NONE, 0,
    NULL,
    envelope_options, NULL,
};

/* ---- kurtogram ---------------------------------------------------------------- */

static const opt_def kurtogram_options[] = {
    OPT_TEXT_(kurtogram_request, signal, "signal", NULL, "the signal parameter", "the signal (SET.NAME or NAME)"),
    OPT_INT_(kurtogram_request, level, "level", 1, 20, NULL, "7, or floor(log2 n) - 7 when less",
             "the deepest level: bands down to fs/2^(level+1)"),
    OPT_QUANTITY_(kurtogram_request, from, "t0", Q_TIME, "s", NULL, "the start", "the time window's start in s"),
    OPT_QUANTITY_(kurtogram_request, to, "t1", Q_TIME, "s", NULL, "the end", "the time window's end in s"),
    OPT_END,
};

static int do_kurtogram(gs_ctx *ctx, int argc, lex_word *argv)
{
    kurtogram_request rq;
    char line[512];
    if (dsp_options(ctx, "kurtogram", kurtogram_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    kurtogram_result r;
    if (view_kurtogram_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const view_meta *m = &ctx->session->views.kurt_m;
    const char *fu = freq_unit(m);
    char rate[96];
    fprintf(ctx->out, "kurtogram: %s over %.9g .. %.9g %s (%s): %d levels, %d rows, bands from %.6g %s down to "
            "%.6g %s\n", m->signal, m->from, m->to, time_unit(m), rate_text(rate, sizeof rate, r.samples, r.fs,
            r.per_sample), r.nlevel, 2 * r.nlevel, r.fs / 2, fu, r.fs / pow(2, r.nlevel + 1), fu);
    fprintf(ctx->out, "kurtogram: highest spectral kurtosis %.4g at level %.3g: band %.6g .. %.6g %s (centre "
            "%.6g %s, width %.6g %s)\n", r.kurtosis, r.best_level, r.fc - r.bw / 2, r.fc + r.bw / 2, fu, r.fc, fu,
            r.bw, fu);
    return GS_OK;
}

const command_def cmd_kurtogram = {
    "kurtogram", do_kurtogram,
    "kurtogram [signal=] [level=] [t0=] [t1=]",
    "Antoni's fast kurtogram: the band where transients stand out most",
    "The spectral kurtosis (of the complex envelope, 0 for Gaussian noise)\n"
    "of every band of Antoni's 1/3-binary filter tree (\"Fast computation\n"
    "of the kurtogram\", MSSP 21, 2007; his Fast_Kurtogram.m): levels 0, 1,\n"
    "1.6, 2, 2.6, ... to level= (default 7, at most floor(log2 n) - 7), a\n"
    "level L holding bands of fs/2^(L+1) Hz.  Prints the band of highest\n"
    "kurtosis, which envelope band=auto uses; plot kurtogram draws the\n"
    "levels against frequency.  docs/analysis.md, \"Kurtogram\".",
    COMPLETE_NONE, 0,
    NULL,
    kurtogram_options, NULL,
};

/* ---- integrate ---------------------------------------------------------------- */

static const char *const integrate_targets[] = {[INTEGRATE_TO_VELOCITY] = "velocity",
                                                [INTEGRATE_TO_DISPLACEMENT] = "displacement", NULL};

static const opt_def integrate_options[] = {
    OPT_TEXT_(integrate_request, signal, "signal", NULL, "the signal parameter",
              "an acceleration in g or m/s^2 (SET.NAME or NAME)"),
    OPT_CHOICE_(integrate_request, to, "to", integrate_targets, "velocity", NULL, "velocity (mm/s) or "
                "displacement (um)"),
    OPT_TEXT_(integrate_request, band, "band", "10:1000", NULL, "LO:HI in Hz: the band kept, zero outside"),
    OPT_TEXT_(integrate_request, as, "as", NULL, "NAME_vel or NAME_disp", "the new signal's name"),
    OPT_END,
};

static int do_integrate(gs_ctx *ctx, int argc, lex_word *argv)
{
    integrate_request rq;
    char line[512];
    if (dsp_options(ctx, "integrate", integrate_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    integrate_result r;
    if (view_integrate_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    char to[2 * SIGSET_NAME_MAX + 2];
    qualified(to, sizeof to, r.set, r.name);
    fprintf(ctx->out, "integrate: %s (%s) -> %s in %s: its DFT divided by %s in %.6g .. %.6g Hz, zero outside; "
            "rms %.6g %s\n", r.from, r.from_unit, to, r.unit, r.times == 1 ? "j 2 pi f" : "(j 2 pi f)^2", r.band[0],
            r.band[1], r.rms, r.unit);
    if (r.iso_ok)
        fprintf(ctx->out, "integrate: ISO 10816/20816 velocity of %s (rms, 10 .. 1000 Hz): %.6g mm/s\n", r.from,
                r.iso_rms);
    else
        fprintf(ctx->out, "integrate: no ISO 10816 velocity: %s\n", r.iso_note);
    return GS_OK;
}

const command_def cmd_integrate = {
    "integrate", do_integrate,
    "integrate [signal=] [to=velocity|displacement] [band=10:1000] [as=NAME]",
    "acceleration to velocity (mm/s) or displacement (um), in the frequency domain",
    "The DFT of the whole acceleration (g or m/s^2, from its unit) is\n"
    "divided by j 2 pi f (velocity) or (j 2 pi f)^2 (displacement) inside\n"
    "band=LO:HI (default 10:1000 Hz) and set to zero outside, then\n"
    "transformed back: a new signal of the set in mm/s or um (NAME_vel,\n"
    "NAME_disp, or as=).  The low edge matters: below it drift and sensor\n"
    "noise would grow as 1/f.  Also prints the ISO 10816/20816 velocity\n"
    "figure: the rms velocity in 10 .. 1000 Hz (needs fs above 2 kHz).\n"
    "docs/analysis.md, \"Integration\".",
    COMPLETE_NONE, 0,
    NULL,
    integrate_options, NULL,
};

/* ---- cepstrum ----------------------------------------------------------------- */

static const opt_def cepstrum_options[] = {
    OPT_TEXT_(cepstrum_request, signal, "signal", NULL, "the signal parameter", "the signal (SET.NAME or NAME)"),
    OPT_QUANTITY_(cepstrum_request, from, "t0", Q_TIME, "s", NULL, "the start", "the time window's start in s"),
    OPT_QUANTITY_(cepstrum_request, to, "t1", Q_TIME, "s", NULL, "the end", "the time window's end in s"),
    OPT_END,
};

static int do_cepstrum(gs_ctx *ctx, int argc, lex_word *argv)
{
    cepstrum_request rq;
    char line[512];
    if (dsp_options(ctx, "cepstrum", cepstrum_options, argc, argv, &rq, &rq.command, line, sizeof line) != GS_OK)
        return GS_ERR;
    cepstrum_result r;
    if (view_cepstrum_compute(ctx->session, &rq, &r, &ctx->err) != GS_OK)
        return GS_ERR;
    const view_meta *m = &ctx->session->views.cep_m;
    const spectrum *c = &ctx->session->views.cep;
    const char *tu = time_unit(m);
    char rate[96];
    fprintf(ctx->out, "cepstrum: %s over %.9g .. %.9g %s (%s): real(IDFT(log |DFT|)), %zu quefrencies 0 .. %.6g %s "
            "in steps of %.6g %s\n", m->signal, m->from, m->to, tu, rate_text(rate, sizeof rate, r.samples, r.fs,
            r.per_sample), c->nbins, c->freq[c->nbins - 1], tu, c->df, tu);
    fprintf(ctx->out, "cepstrum: strongest past %s %.6g at %.6g %s (a period of %.6g %s)\n",
            r.per_sample ? "2 samples" : "1 ms", c->value[r.strongest], c->freq[r.strongest], tu,
            1 / c->freq[r.strongest], freq_unit(m));
    return GS_OK;
}

const command_def cmd_cepstrum = {
    "cepstrum", do_cepstrum,
    "cepstrum [signal=] [t0=] [t1=]",
    "real cepstrum of a signal: families of harmonics and sidebands as rahmonics",
    "c = real(IDFT(log |DFT(x)|)) of the span in one transform, against the\n"
    "quefrency in s (k/fs, up to half the span): a family of lines spaced\n"
    "df (shaft harmonics, sidebands) becomes one peak at 1/df and its\n"
    "rahmonics.  Values of |DFT| below 1e-12 of the largest are raised to\n"
    "that floor before the logarithm (an exact zero would give -inf).  peaks\n"
    "lists its peaks; plot cepstrum draws it.  docs/analysis.md, \"Cepstrum\".",
    COMPLETE_NONE, 0,
    NULL,
    cepstrum_options, NULL,
};
