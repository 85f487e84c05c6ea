/* viewtable.c - the table of views and data kinds (see viewtable.h).
 * Data only: its readers are inline in the header, so that the commands
 * that read the table and the ones it names do not call each other. */
#include "viewtable.h"

static const view_meta *spectrum_meta(const analysis_views *v) { return &v->spec_m; }
static const view_meta *peaks_meta(const analysis_views *v) { return &v->peaks_m; }
static const view_meta *stft_meta(const analysis_views *v) { return &v->stft_m; }
static const view_meta *waterfall_meta(const analysis_views *v) { return &v->wf_m; }
static const view_meta *rpmmap_meta(const analysis_views *v) { return &v->rpmmap_m; }
static const view_meta *ordermap_meta(const analysis_views *v) { return &v->ordermap_m; }
static const view_meta *orderspectrum_meta(const analysis_views *v) { return &v->orderspec_m; }
static const view_meta *envelope_meta(const analysis_views *v) { return &v->env_m; }
static const view_meta *kurtogram_meta(const analysis_views *v) { return &v->kurt_m; }
static const view_meta *cepstrum_meta(const analysis_views *v) { return &v->cep_m; }

/* Plot lists its kinds in this order; export lists the model's data first. */
const view_kind view_kinds[] = {
    {"time", NULL, NULL, NULL, NULL, plot_kind_time, Q_TIME, "signals",
     "signals against time, stacked (of any sets: signals=SET.NAME,...)"},
    {"spectrum", spectrum_meta, &cmd_spectrum, export_spectrum, export_file_options, plot_kind_spectrum,
     Q_FREQ, "signals", "the last spectrum, its labelled peaks marked, or several signals' overlaid"},
    {"peaks", peaks_meta, &cmd_peaks, export_peaks, export_file_options, NULL, Q_NONE, NULL,
     "the peaks of the last spectrum with their labels"},
    {"stft", stft_meta, &cmd_stft, export_stft, export_file_options, plot_kind_stft, Q_TIME, NULL,
     "the last STFT as a colour map, time x frequency"},
    {"waterfall", waterfall_meta, &cmd_waterfall, export_waterfall, export_file_options, plot_kind_waterfall,
     Q_FREQ, NULL, "the last waterfall: its stacked spectra in 3D"},
    {"rpmmap", rpmmap_meta, &cmd_rpmmap, export_rpmmap, export_file_options, plot_kind_rpmmap, Q_SPEED,
     "orders", "the last RPM map, speed x frequency, with order lines"},
    {"ordermap", ordermap_meta, &cmd_ordermap, export_ordermap, export_file_options, plot_kind_ordermap,
     Q_SPEED, NULL, "the last order map, speed x order"},
    {"orderspectrum", orderspectrum_meta, &cmd_orderspectrum, export_orderspectrum, export_file_options,
     plot_kind_orderspectrum, Q_NONE, "signals", "the last order spectrum, against orders of the pinion shaft, or several "
     "signals' overlaid"},
    {"envelope", envelope_meta, &cmd_envelope, export_envelope, export_file_options, plot_kind_envelope, Q_FREQ,
     "signals", "the last envelope spectrum, titled with its band, or several signals' overlaid"},
    {"kurtogram", kurtogram_meta, &cmd_kurtogram, export_kurtogram, export_file_options, plot_kind_kurtogram,
     Q_FREQ, NULL, "the last kurtogram: level x frequency, colour the spectral kurtosis, the chosen band marked"},
    {"cepstrum", cepstrum_meta, &cmd_cepstrum, export_cepstrum, export_file_options, plot_kind_cepstrum, Q_TIME,
     NULL, "the last real cepstrum against the quefrency (s)"},
    {"fit", NULL, NULL, NULL, NULL, plot_kind_fit, Q_NONE, NULL,
     "the last fit: the objective's profile over ecc with the 95 % interval, the record's and model's spectra"},
    {"stiffness", NULL, NULL, export_stiffness, export_stiffness_options, plot_kind_stiffness, Q_NONE, "ecc",
     "the mesh stiffness of both stages over one pinion revolution, per eccentricity (the paper's Fig. 19)"},
    {"signals", NULL, NULL, export_signals, export_signals_options, NULL, Q_NONE, NULL,
     "a set's signals over a span: csv, wav, flac, mat or uff"},
    {"campbell", NULL, NULL, export_campbell, export_campbell_options, plot_kind_campbell, Q_NONE, "rpm",
     "the Campbell table: the damped modes beside the excitation lines against the pinion speed"},
    {"sweep", NULL, NULL, NULL, NULL, plot_kind_sweep, Q_NONE, "study x y",
     "a sweep's feature against one of its parameters, a line per value of the others (study= x= y=)"},
    {"indicators", NULL, NULL, export_indicators, indicators_options, NULL, Q_NONE, NULL,
     "condition indicators of signals side by side, as the indicators command prints them"},
    {NULL, NULL, NULL, NULL, NULL, NULL, Q_NONE, NULL, NULL},
};
