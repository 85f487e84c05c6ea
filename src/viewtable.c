/* viewtable.c - the table of views and data kinds (see viewtable.h). */
#include "viewtable.h"

#include <string.h>

static const view_meta *spectrum_meta(const analysis_views *v) { return &v->spec_m; }
static const view_meta *peaks_meta(const analysis_views *v) { return &v->peaks_m; }
static const view_meta *stft_meta(const analysis_views *v) { return &v->stft_m; }
static const view_meta *waterfall_meta(const analysis_views *v) { return &v->wf_m; }
static const view_meta *rpmmap_meta(const analysis_views *v) { return &v->rpmmap_m; }
static const view_meta *ordermap_meta(const analysis_views *v) { return &v->ordermap_m; }
static const view_meta *orderspectrum_meta(const analysis_views *v) { return &v->orderspec_m; }

/* Plot lists its kinds in this order; export lists the model's data first. */
static const view_kind kinds[] = {
    {"time", NULL, NULL, NULL, NULL, plot_kind_time, Q_TIME, "signals"},
    {"spectrum", spectrum_meta, &cmd_spectrum, export_spectrum, export_file_options, plot_kind_spectrum,
     Q_FREQ, NULL},
    {"peaks", peaks_meta, &cmd_peaks, export_peaks, export_file_options, NULL, Q_NONE, NULL},
    {"stft", stft_meta, &cmd_stft, export_stft, export_file_options, plot_kind_stft, Q_TIME, NULL},
    {"waterfall", waterfall_meta, &cmd_waterfall, export_waterfall, export_file_options, plot_kind_waterfall,
     Q_FREQ, NULL},
    {"rpmmap", rpmmap_meta, &cmd_rpmmap, export_rpmmap, export_file_options, plot_kind_rpmmap, Q_SPEED,
     "orders"},
    {"ordermap", ordermap_meta, &cmd_ordermap, export_ordermap, export_file_options, plot_kind_ordermap,
     Q_SPEED, NULL},
    {"orderspectrum", orderspectrum_meta, &cmd_orderspectrum, export_orderspectrum, export_file_options,
     plot_kind_orderspectrum, Q_NONE, NULL},
    {"stiffness", NULL, NULL, export_stiffness, NULL, plot_kind_stiffness, Q_NONE, "ecc"},
    {"signals", NULL, NULL, export_signals, NULL, NULL, Q_NONE, NULL},
    {"campbell", NULL, NULL, export_campbell, NULL, plot_kind_campbell, Q_NONE, "rpm"},
};
enum { NKINDS = sizeof kinds / sizeof kinds[0] };

const view_kind *view_kind_find(const char *name)
{
    for (int i = 0; i < NKINDS; i++)
        if (!strcmp(kinds[i].name, name))
            return &kinds[i];
    return NULL;
}

/* The i-th kind that passes `keep`. */
static const view_kind *nth(int i, int (*keep)(const view_kind *))
{
    for (int k = 0; k < NKINDS; k++)
        if (keep(&kinds[k]) && i-- == 0)
            return &kinds[k];
    return NULL;
}

static int is_exported_data(const view_kind *k) { return k->export && !k->meta; }
static int is_exported_view(const view_kind *k) { return k->export && k->meta; }
static int is_plotted(const view_kind *k) { return k->plot != NULL; }
static int is_view(const view_kind *k) { return k->meta != NULL; }

const view_kind *export_kind_at(int i)
{
    int ndata = 0;
    while (nth(ndata, is_exported_data))
        ndata++;
    return i < ndata ? nth(i, is_exported_data) : nth(i - ndata, is_exported_view);
}

const view_kind *plot_kind_at(int i)
{
    return nth(i, is_plotted);
}

const view_kind *view_at(int i)
{
    return nth(i, is_view);
}

void view_kinds_list(const view_kind *(*at)(int), const char *last_sep, char *buf, size_t n)
{
    size_t used = 0;
    buf[0] = '\0';
    for (int i = 0; at(i) && used < n; i++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s", i == 0 ? "" : at(i + 1) ? ", " : last_sep,
                                 at(i)->name);
}

void view_describe(const gs_session *s, const view_kind *k, char *buf, size_t n)
{
    const view_meta *m = k->meta ? k->meta(&s->views) : NULL;
    buf[0] = '\0';
    if (m && m->valid)
        snprintf(buf, n, "%-9s %s of %s over %.6g .. %.6g%s", k->name, m->command, m->signal, m->from, m->to,
                 view_current(s, m) ? "" : " (of earlier signals: recompute it)");
}
