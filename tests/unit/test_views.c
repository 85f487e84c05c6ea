/* test_views.c - the view operations of the session layer on an imported
 * signal: what they keep, what a failure leaves, their messages. */
#include "check.h"
#include "view_ops.h"
#include "session_ops.h"

#include <stdlib.h>
#include <string.h>

/* An imported sine of amplitude 2 at 50 Hz, 1000 samples at 1 kHz. */
static void import_sine(gs_session *s, double rpm)
{
    gs_sigset set;
    memset(&set, 0, sizeof set);
    strcpy(set.name, "sine");
    strcpy(set.origin, "sine.csv");
    if (rpm > 0) {
        set.speed = SPEED_CONST;
        set.rpm_const = rpm;
    }
    size_t n = 1000;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = 2 * sin(2 * 3.14159265358979323846 * 50 * (double)i / 1000);
    gs_err e;
    if (sigset_add(&set, "acc", "m/s^2", x, n, 1000, 0, DOM_TIME, "column acc", &e) != GS_OK ||
        session_set_insert(s, &set, &e) != GS_OK)
        abort();
}

static void spectrum_of(spectrum_request *rq, const char *signal)
{
    memset(rq, 0, sizeof *rq);
    rq->a.signal.given = signal != NULL;
    rq->a.signal.v = signal;
    rq->a.command = "spectrum signal=acc";
}

void test_views(void)
{
    gs_session s;
    session_init(&s);
    spectrum_request rq;
    spectrum_result r;
    gs_err e;

    spectrum_of(&rq, "acc");
    check_int(view_spectrum_compute(&s, &rq, &r, &e), GS_ERR, "spectrum without signals fails");
    check_str(e.msg, "spectrum: no signals yet: run the model (run) or import a file (import)",
              "spectrum without signals: the message");
    check_int(s.views.spec_m.valid, 0, "a failed spectrum keeps no view");

    import_sine(&s, 0);
    spectrum_of(&rq, "nope");
    check_int(view_spectrum_compute(&s, &rq, &r, &e), GS_ERR, "an unknown signal fails");
    check_str(e.msg, "spectrum: unknown signal 'nope' (signals lists them)", "unknown signal: the message");
    spectrum_of(&rq, "ay1");
    view_spectrum_compute(&s, &rq, &r, &e);
    check_str(e.msg, "spectrum: signal 'ay1' comes from a run, and there is none yet (run)",
              "a run's signal without a run: the message");

    spectrum_of(&rq, "acc");
    rq.a.window.given = 1;
    rq.a.window.v = WIN_FLATTOP;
    check_int(view_spectrum_compute(&s, &rq, &r, &e), GS_OK, "spectrum of the imported sine");
    const analysis_views *v = &s.views;
    check_int(v->spec_m.valid, 1, "the spectrum is kept");
    check_str(v->spec_m.signal, "acc", "its meta names the signal");
    check_str(v->spec_m.unit, "m/s^2", "and its unit");
    check_str(v->spec_m.command, "spectrum signal=acc", "and the command line");
    check_str(v->spec_m.origin, "sine.csv", "and the file");
    check_int(r.a.samples, 1000, "the result: samples in the span");
    check_int((long)r.a.so.window, WIN_FLATTOP, "the result: the window given");
    check_int((long)r.a.so.scale, params_int(&s.params, P_SCALE), "the result: the scale parameter's");
    check_rel(v->spec.freq[r.strongest], 50, 1e-9, "the strongest bin is the sine's");
    check_rel(v->spec.value[r.strongest], 2, 2e-3, "read at peak scaling as its amplitude (flattop)");
    const double *kept = v->spec.value;
    unsigned count = v->spectral_made[SPECTRAL_SPECTRUM];

    /* a failure leaves the last view in place */
    rq.a.nfft.given = 1;
    rq.a.nfft.v = 5000;
    check_int(view_spectrum_compute(&s, &rq, &r, &e), GS_ERR, "nfft above the span fails");
    CHECK_REPORT(v->spec.value == kept && v->spectral_made[SPECTRAL_SPECTRUM] == count && v->spec_m.valid,
                 "a failed spectrum leaves the last one in place");
    rq.a.nfft.given = 0;
    rq.a.from.given = rq.a.to.given = 1;
    rq.a.from.v = 0.5;
    rq.a.to.v = 0.2;
    check_int(view_spectrum_compute(&s, &rq, &r, &e), GS_ERR, "from after to fails");
    check_str(e.msg, "spectrum: t0= and t1= must lie in the signal, 0 .. 0.999 s, with t0 before t1",
              "from after to: the message");
    rq.a.from.given = rq.a.to.given = 0;
    rq.a.ref.given = 1;
    rq.a.ref.v = "-1";
    view_spectrum_compute(&s, &rq, &r, &e);
    check_str(e.msg, "spectrum: ref must be a positive number in m/s^2, got '-1'",
              "ref= is checked in the signal's unit");

    /* peaks of it: no speed, so unlabelled, and the note says why */
    peaks_request pq = {.n = {1, 3}, .command = "peaks n=3"};
    peaks_result pr;
    check_int(view_peaks_compute(&s, &pq, &pr, &e), GS_OK, "peaks of the spectrum");
    check_int((long)v->npeaks, 3, "the peaks asked for");
    check_rel(v->peaks[0].freq, 50, 1e-6, "the strongest at the sine's frequency");
    const spectral_peak *kept_peaks = v->peaks;
    check_int(v->labelled, 0, "unlabelled without a speed");
    check_str(pr.note, "set 'sine' has no machine (no gears, no bearing): the peaks are unlabelled (import with bpfi= ... or teeth=, or set the bearing before import)", "the note");
    check_str(v->peaks_m.command, "peaks n=3", "the peaks keep their command line");
    pq.min_db = (opt_text){1, "loud"};
    check_int(view_peaks_compute(&s, &pq, &pr, &e), GS_ERR, "min_db not a level fails");
    check_str(e.msg, "peaks: min_db must be a level in dB re 1 m/s^2 from -1000 to 1000, got 'loud'", "min_db: the message");
    CHECK_REPORT(v->peaks == kept_peaks && v->npeaks == 3, "and leaves the last peaks");

    /* order tracking needs a speed signal */
    order_request oq;
    memset(&oq, 0, sizeof oq);
    oq.a.signal = (opt_text){1, "acc"};
    order_result orr;
    check_int(view_ordermap_compute(&s, &oq, &orr, &e), GS_ERR, "ordermap without a speed fails");
    check_str(e.msg, "ordermap: 'acc' has no speed signal (a run's rpm1, a tacho's, or rpm=NAME)", "its message");
    check_int(s.views.ordermap_m.valid, 0, "and keeps no order map");

    session_free(&s);
}
