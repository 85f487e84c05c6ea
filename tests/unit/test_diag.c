/* test_diag.c - machines and labels, tacho, TSA and condition indicators
 * (src/bearing.c, labels.c, tacho.c, tsa.c, indicators.c):
 *   - a record's machine from the session's parameters (view_diag.c);
 *   - bearing factors of the SKF 6205 against CWRU's published table;
 *   - labels of synthetic peak lists placed exactly on a machine's lines
 *     (bearing only, gears only -- equal to a reference of the gear rule --, both, neither;
 *     Hz, orders, quefrency), and a sweep proving a bearing-only machine
 *     never yields a gear label;
 *   - tacho on the pulse train of a linear run-up (rpm within 0.1 %), the
 *     pulse count, hysteresis, PCHIP against scipy (tests/ref/diag/,
 *     written by /usr/bin/python3 tests/ref/make_diag_refs.py);
 *   - TSA: noise reduced by sqrt(R) within a statistical tolerance, a
 *     periodic signal on a varying speed recovered, the parts against sums
 *     of the components built in the test;
 *   - indicators against their definitions computed here, and the closed
 *     forms of a sine;
 *   - bad input refused with its exact message. */
#include "bearing.h"
#include "check.h"
#include "indicators.h"
#include "labels.h"
#include "tacho.h"
#include "tsa.h"
#include "view_ops.h"

#include <complex.h>
#include <stdlib.h>


static double lcg(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;   /* [0, 1), 2^53 */
}

/* a standard normal deviate (Box-Muller) */
static double gauss(unsigned long long *s)
{
    double u = lcg(s), v = lcg(s);
    return sqrt(-2 * log(1 - u)) * cos(2 * PI * v);
}

static void check_err(int rc, const gs_err *e, const char *msg, const char *what)
{
    check_int(rc, GS_ERR, what);
    check_str(e->msg, msg, what);
}

/* ---- bearing ------------------------------------------------------------ */

static void test_bearing(void)
{
    bearing_factors b;
    gs_err e = {""};
    /* SKF 6205-2RS JEM, the CWRU drive-end bearing (inches) */
    check_int(bearing_factors_compute(9, 0.3126, 1.537, 0, &b, &e), GS_OK, "6205 factors");
    check_abs(b.bpfi, 5.4152, 1e-4, "6205 BPFI against CWRU's 5.4152");
    check_abs(b.bpfo, 3.5848, 1e-4, "6205 BPFO against CWRU's 3.5848");
    check_abs(2 * b.bsf, 4.7135, 1e-4, "6205 2BSF against CWRU's 'BSF' 4.7135 (both races)");
    check_abs(b.ftf, 0.39828, 1e-4, "6205 FTF against CWRU's 0.39828");
    /* the identities the formulas imply */
    check_rel(b.bpfi + b.bpfo, 9, 1e-15, "BPFI + BPFO = n");
    check_rel(b.bpfo, 9 * b.ftf, 1e-15, "BPFO = n FTF");
    check_err(bearing_factors_compute(0, 1, 2, 0, &b, &e), &e,
              "a bearing needs at least 1 rolling element, got 0", "no balls refused");
    check_err(bearing_factors_compute(9, 2, 1, 0, &b, &e), &e,
              "a bearing needs 0 < ball diameter < pitch diameter, got 2 and 1", "d > D refused");
    check_err(bearing_factors_compute(9, 1, 2, PI / 2, &b, &e), &e,
              "the contact angle must be between 0 and 90 deg (excluded), got 90 deg",
              "contact angle 90 deg refused");
}

/* ---- labels ------------------------------------------------------------- */

/* The gear-only labelling rule written out on its own, the way it was
 * first specified (peaks_label of issue 5, since replaced by labels.c's
 * peaks_label_machine, which generalises it to bearings and quefrencies):
 * shaft harmonics n fr_j (n <= 5), mesh harmonics n fm_i and their
 * sidebands n fm_i +- m fr_j (m <= 3, fr_j a shaft of that mesh); the
 * simplest source that fits (lowest n + m) first, every other at exactly
 * its frequency joined by '='.  A second derivation for test_labels'
 * sweep: a gears-only machine must label every frequency the same. */
typedef struct label_cand {
    double freq;            /* the source's kinematic frequency */
    int complexity;
    int order;              /* generation order, for equal complexity */
    char name[32];
} label_cand;

static int cand_cmp(const void *a, const void *b)
{
    const label_cand *p = a, *q = b;
    if (p->complexity != q->complexity)
        return p->complexity - q->complexity;
    return p->order - q->order;
}

static void ref_multiple(char *buf, size_t n, int k, const char *what)
{
    if (k == 1)
        snprintf(buf, n, "%s", what);
    else
        snprintf(buf, n, "%d%s", k, what);
}

#define REF_CANDS_MAX 16

static void add_cand(label_cand *c, int *nc, double freq, int complexity, const char *name)
{
    if (*nc >= REF_CANDS_MAX)
        return;
    c[*nc].freq = freq;
    c[*nc].complexity = complexity;
    c[*nc].order = *nc;
    snprintf(c[*nc].name, sizeof c[*nc].name, "%s", name);
    (*nc)++;
}

static void gear_labels_reference(spectral_peak *p, size_t n, const kinematics *k, double tol)
{
    static const char *const fr_names[3] = {"fr1", "fr2", "fr3"};
    static const char *const fm_names[2] = {"fm1", "fm2"};
    /* the shafts each mesh turns with: stage 1 fr1 fr2, stage 2 fr2 fr3 */
    static const int mesh_shafts[2][2] = {{0, 1}, {1, 2}};
    for (size_t i = 0; i < n; i++) {
        label_cand c[REF_CANDS_MAX];
        int nc = 0;
        const double f = p[i].freq;
        char name[32], base[16], side[16];
        for (int j = 0; j < 3; j++)
            for (int h = 1; h <= 5; h++)
                if (fabs(f - h * k->fr[j]) <= tol) {
                    ref_multiple(name, sizeof name, h, fr_names[j]);
                    add_cand(c, &nc, h * k->fr[j], h, name);
                }
        for (int m = 0; m < 2; m++) {
            int hmax = (int)floor((f + 3 * k->fr[mesh_shafts[m][0]] + tol) / k->fm[m]);
            for (int h = 1; h <= hmax + 1; h++) {
                double fh = h * k->fm[m];
                ref_multiple(base, sizeof base, h, fm_names[m]);
                if (fabs(f - fh) <= tol)
                    add_cand(c, &nc, fh, h, base);
                for (int s = 0; s < 2; s++) {
                    int j = mesh_shafts[m][s];
                    for (int q = 1; q <= 3; q++)
                        for (int sign = -1; sign <= 1; sign += 2)
                            if (fabs(f - (fh + sign * q * k->fr[j])) <= tol) {
                                ref_multiple(side, sizeof side, q, fr_names[j]);
                                snprintf(name, sizeof name, "%s%c%s", base, sign > 0 ? '+' : '-', side);
                                add_cand(c, &nc, fh + sign * q * k->fr[j], h + q + 1, name);
                            }
                }
            }
        }
        qsort(c, (size_t)nc, sizeof *c, cand_cmp);
        p[i].label[0] = 0;
        size_t used = 0;
        /* the simplest source that fits, and those at exactly its
         * frequency (coincidences of the train, fm1 = 3 fm2); others that
         * only fall within the tolerance are not told apart by this
         * resolution, and the simplest stands for them */
        for (int j = 0, named = 0; j < nc && named < 4; j++) {
            if (fabs(c[j].freq - c[0].freq) > 1e-9 * c[0].freq)
                continue;
            int w = snprintf(p[i].label + used, sizeof p[i].label - used, "%s%s", named++ ? "=" : "",
                             c[j].name);
            if (w < 0 || (size_t)w >= sizeof p[i].label - used)
                break;
            used += (size_t)w;
        }
    }
}

static const char *label_at(const machine *m, double fr, double at, double tol, label_domain d)
{
    static spectral_peak p;
    p.freq = at;
    p.value = 1;
    peaks_label_machine(&p, 1, m, fr, tol, d);
    return p.label;
}

static void test_labels(void)
{
    const double fr = 1797 / 60.0;
    machine brg = {0};
    brg.has_bearing = 1;
    brg.bpfi = 5.4152, brg.bpfo = 3.5848, brg.bsf = 4.7135 / 2, brg.ftf = 0.39828;
    struct { double at; const char *label; } want[] = {
        {fr, "fr"}, {2 * fr, "2fr"}, {5.4152 * fr, "BPFI"}, {2 * 5.4152 * fr, "2BPFI"},
        {5 * 5.4152 * fr, "5BPFI"}, {5.4152 * fr + fr, "BPFI+fr"}, {5.4152 * fr - 2 * fr, "BPFI-2fr"},
        {2 * 5.4152 * fr + 3 * fr, "2BPFI+3fr"}, {3.5848 * fr, "BPFO"}, {3.5848 * fr - fr, "BPFO-fr"},
        {4.7135 / 2 * fr, "BSF"}, {4.7135 * fr, "2BSF"}, {0.39828 * fr, "FTF"},
        {7.6 * fr, ""}, {6 * fr, ""},
        /* a defect line is matched within 1 % (the elements' slip, labels.h): CWRU's 161.7 Hz line,
         * 0.3 % below BPFI at the nominal 1797 rpm, is BPFI; one 1.5 % off is nothing */
        {0.997 * 5.4152 * fr, "BPFI"}, {1.015 * 5.4152 * fr, ""},
    };
    char what[128];
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        snprintf(what, sizeof what, "bearing-only machine: a peak at %.4f Hz", want[i].at);
        check_str(label_at(&brg, fr, want[i].at, 0.05, LABEL_HZ), want[i].label, what);
    }
    /* the bug of issue 12: a bearing-only rig never gets a gear label; a
     * sweep of every 0.25 Hz to 3 kHz with a generous tolerance */
    int gear_labels = 0, labelled = 0;
    for (double f = 0.25; f < 3000; f += 0.25) {
        const char *l = label_at(&brg, fr, f, 0.5, LABEL_HZ);
        labelled += l[0] != 0;
        gear_labels += strstr(l, "fm") || strstr(l, "fr1") || strstr(l, "fr2") || strstr(l, "fr3");
    }
    check_int(gear_labels, 0, "bearing-only machine, sweep to 3 kHz: no gear label");
    check_true(labelled > 50, "bearing-only machine, sweep: its own lines are labelled");
    /* exact coincidences are joined, the simplest first */
    machine three = brg;
    three.bpfo = 3;
    check_str(label_at(&three, fr, 3 * fr, 0.05, LABEL_HZ), "BPFO=3fr=2BPFO-3fr",
              "BPFO at 3fr: every exact coincidence joined, simplest first");

    /* gears only: exactly the reference rule, for every peak of a sweep */
    machine gears = {0};
    gears.has_gears = 1;
    gears.z[0] = 30, gears.z[1] = 90, gears.z[2] = 30, gears.z[3] = 90;
    kinematics k;
    kinematics_at(1797, 30, 90, 30, 90, &k);
    int differ = 0, gl = 0;
    for (double f = 0.1; f < 3000; f += 0.1) {
        spectral_peak a = {.freq = f}, b = {.freq = f};
        gear_labels_reference(&a, 1, &k, 0.05);
        peaks_label_machine(&b, 1, &gears, fr, 0.05, LABEL_HZ);
        differ += strcmp(a.label, b.label) != 0;
        gl += a.label[0] != 0;
    }
    check_int(differ, 0, "gears-only machine: the labels of the reference rule, sweep to 3 kHz");
    check_true(gl > 100, "gears-only machine, sweep: many labelled");
    check_str(label_at(&gears, fr, 5.4152 * fr, 0.05, LABEL_HZ), "", "gears-only: BPFI's frequency unlabelled");

    /* a train without coincidences (30/90/30/90 has fm1 = 3 fm2) */
    machine both = {0};
    both.has_gears = 1;
    both.z[0] = 23, both.z[1] = 61, both.z[2] = 19, both.z[3] = 47;
    both.has_bearing = 1;
    both.bpfi = 5.4152, both.bpfo = 3.5848, both.bsf = 4.7135 / 2, both.ftf = 0.39828;
    check_str(label_at(&both, fr, 5.4152 * fr, 0.05, LABEL_HZ), "BPFI", "both: BPFI");
    check_str(label_at(&both, fr, 5.4152 * fr + fr, 0.05, LABEL_HZ), "BPFI+fr1", "both: BPFI+fr1");
    check_str(label_at(&both, fr, 23 * fr, 0.05, LABEL_HZ), "fm1", "both: fm1");
    check_str(label_at(&both, fr, 23 * fr + fr * 23 / 61, 0.05, LABEL_HZ), "fm1+fr2", "both: fm1+fr2");
    check_str(label_at(&both, fr, 2 * fr, 0.05, LABEL_HZ), "2fr1", "both: 2fr1");

    machine none = {0};
    spectral_peak ps[3] = {{.freq = fr}, {.freq = 30 * fr}, {.freq = 5.4152 * fr}};
    strcpy(ps[0].label, "stale");
    check_int((long)peaks_label_machine(ps, 3, &none, fr, 1, LABEL_HZ), 0, "neither: nothing labelled");
    check_str(ps[0].label, "", "neither: old labels cleared");

    /* orders of the reference shaft */
    check_str(label_at(&brg, fr, 5.4152, 0.01, LABEL_ORDER), "BPFI", "order 5.4152 is BPFI");
    check_str(label_at(&brg, fr, 6.4152, 0.01, LABEL_ORDER), "BPFI+fr", "order 6.4152 is BPFI+fr");
    check_str(label_at(&gears, fr, 30, 0.01, LABEL_ORDER), "fm1=3fm2", "order 30 is fm1 (z1 = 30) = 3fm2");
    check_str(label_at(&both, fr, 23, 0.01, LABEL_ORDER), "fm1", "order 23 is fm1 (z1 = 23)");
    check_str(label_at(&both, fr, 23.0 / 61, 0.001, LABEL_ORDER), "fr2", "order 23/61 is fr2");
    check_str(label_at(&both, fr, 5.4152 - 1, 0.001, LABEL_ORDER), "BPFI-fr1", "both: order 4.4152 is BPFI-fr1");

    /* quefrency: rahmonics of the periods */
    check_str(label_at(&brg, fr, 1 / fr, 1e-5, LABEL_QUEFRENCY), "T(fr)", "quefrency 1/fr");
    check_str(label_at(&brg, fr, 2 / fr, 1e-5, LABEL_QUEFRENCY), "2T(fr)", "quefrency 2/fr");
    check_str(label_at(&brg, fr, 1 / (5.4152 * fr), 1e-5, LABEL_QUEFRENCY), "T(BPFI)", "quefrency 1/BPFI");
    check_str(label_at(&brg, fr, 3 / (3.5848 * fr), 1e-5, LABEL_QUEFRENCY), "3T(BPFO)", "quefrency 3/BPFO");
    check_str(label_at(&gears, fr, 1 / fr, 1e-5, LABEL_QUEFRENCY), "T(fr1)", "gears: quefrency 1/fr1");
    check_str(label_at(&gears, fr, 3 / fr, 1e-5, LABEL_QUEFRENCY), "T(fr2)=3T(fr1)",
              "gears: quefrency 3/fr1 = 1/fr2, joined");
    check_str(label_at(&gears, fr, 1.5 / fr, 1e-5, LABEL_QUEFRENCY), "", "gears: quefrency 1.5/fr1 unlabelled");
}

/* ---- tacho -------------------------------------------------------------- */

/* the pulse of a phase fraction u in [0, 1): a ramp up over [0, w], high to
 * 1/2, a ramp down over [1/2, 1/2 + w], low after: the level 1/2 is
 * crossed rising at u = w/2 */
static double pulse(double u, double w)
{
    if (u < w)
        return u / w;
    if (u < 0.5)
        return 1;
    if (u < 0.5 + w)
        return 1 - (u - 0.5) / w;
    return 0;
}

static void test_tacho(void)
{
    gs_err e = {""};
    /* PCHIP against scipy */
    FILE *f = fopen("tests/ref/diag/pchip.csv", "r");
    check_true(f != NULL, "tests/ref/diag/pchip.csv opens (run from the repository's top)");
    if (f) {
        double xs[16], ys[16], at[16], v[16], out[16];
        size_t nk = 0, nv = 0;
        int part = 0;
        char line[256];
        while (fgets(line, sizeof line, f)) {
            if (line[0] == '#') {
                part += strstr(line, "knots") != NULL || strstr(line, "values") != NULL;
                continue;
            }
            double a, b;
            if (sscanf(line, "%lf,%lf", &a, &b) != 2)
                continue;
            if (part == 1 && nk < 16)
                xs[nk] = a, ys[nk++] = b;
            else if (part == 2 && nv < 16)
                at[nv] = a, v[nv++] = b;
        }
        fclose(f);
        pchip_eval(xs, ys, nk, at, nv, out);
        double worst = 0;
        for (size_t i = 0; i < nv; i++)
            worst = fmax(worst, fabs(out[i] - v[i]));
        check_true(nk == 6 && nv == 8 && worst <= 1e-14, "PCHIP against scipy's PchipInterpolator");
        printf("# pchip: %zu knots, %zu values, largest difference %.3g (tolerance 1e-14)\n", nk, nv, worst);
    }

    /* a linear run-up 600 -> 3000 rpm in 4 s at 20 kHz */
    const double fs = 20000, T = 4, r0 = 600, r1 = 3000, w = 0.02;
    const size_t n = (size_t)(fs * T);
    double *x = malloc(n * sizeof *x), *truth = malloc(n * sizeof *truth);
    for (int ppr = 1; ppr <= 4; ppr *= 4) {
        size_t pulses = 0;
        double prev = -1;
        for (size_t i = 0; i < n; i++) {
            double t = i / fs;
            double rev = (r0 * t + (r1 - r0) / T * t * t / 2) / 60;
            truth[i] = r0 + (r1 - r0) * t / T;
            double ph = rev * ppr;
            x[i] = pulse(ph - floor(ph), w);
            /* crossings of u = w/2 after the first sample */
            double c = floor(ph - w / 2);
            if (i > 0 && c > prev)
                pulses++;
            prev = c;
        }
        tacho_result tr;
        check_int(tacho_compute(x, n, fs, 0.5, NAN, ppr, &tr, &e), GS_OK, "tacho of a run-up");
        double worst = 0;
        for (size_t i = 0; i < n; i++)
            worst = fmax(worst, fabs(tr.rpm[i] / truth[i] - 1));
        char what[160];
        snprintf(what, sizeof what, "tacho ppr=%d: largest relative rpm error %.3g over every sample, "
                 "tolerance 1e-3", ppr, worst);
        check_true(worst <= 1e-3, what);
        snprintf(what, sizeof what, "tacho ppr=%d: pulses counted", ppr);
        check_int((long)tr.pulses, (long)pulses, what);
        check_true(tr.rpm_min > r0 && tr.rpm_max < r1 && tr.rpm_min < r0 * 1.05 && tr.rpm_max > r1 * 0.97,
                   "tacho: the rpm range reported lies inside the run-up, near its ends");
        tacho_free(&tr);
    }
    /* a slow noisy edge: without hysteresis it counts twice */
    const size_t m = 4000;
    double *y = malloc(m * sizeof *y);
    unsigned long long s = 7;
    for (size_t i = 0; i < m; i++)
        y[i] = pulse(fmod(i / 400.0, 1.0), 0.3) + 0.03 * (2 * lcg(&s) - 1);
    tacho_result a, b;
    check_int(tacho_compute(y, m, 1000, 0.5, 0, 1, &a, &e), GS_OK, "noisy edges, hyst=0");
    check_int(tacho_compute(y, m, 1000, 0.5, NAN, 1, &b, &e), GS_OK, "noisy edges, default hyst");
    printf("# noisy edges: %zu pulses with hyst=0, %zu with hyst=%g\n", a.pulses, b.pulses, b.hyst);
    check_true(a.pulses > 10, "hyst=0: noise on a slow edge counts more than once");
    check_int((long)b.pulses, 10, "default hysteresis: one pulse per edge (10 edges)");
    /* the noise (0.03) on an edge of slope 1/120 per sample moves a
     * crossing by up to 3.6 samples of the 400 of a period */
    check_rel(b.rpm[2000], 60 * 1000 / 400.0, 1e-2, "noisy edges: 150 rpm within the edges' jitter");
    tacho_free(&a);
    tacho_free(&b);
    /* 600 rpm, one pulse per revolution, for 0.15 s: pulses at 0.001 s
     * and 0.101 s */
    for (size_t i = 0; i < 5000; i++) {
        double ph = 10 * i / fs;
        x[i] = pulse(ph - floor(ph), w);
    }
    check_err(tacho_compute(x, 3000, fs, 0.5, NAN, 1, &a, &e), &e,
              "tacho found 2 pulses rising through level=0.5, needs at least 3", "2 pulses refused");
    check_int(tacho_compute(x, 5000, fs, 0.5, NAN, 1, &a, &e), GS_OK, "3 pulses (0.25 s) accepted");
    check_int((long)a.pulses, 3, "0.25 s at 600 rpm: 3 pulses");
    check_rel(a.rpm[4000], 600, 1e-6, "3 pulses: 600 rpm");
    tacho_free(&a);
    check_err(tacho_compute(x, n, 0, 0.5, NAN, 1, &a, &e), &e,
              "tacho needs a sampling rate: the pulse signal has none", "no fs refused");
    free(x), free(truth), free(y);
}

/* ---- TSA ---------------------------------------------------------------- */

static void test_tsa(void)
{
    gs_err e = {""};
    /* noise: N = 1024 samples per revolution exactly (the resampling
     * points fall on samples), R = 64 revolutions, sigma = 1 */
    const size_t N = 1024, R = 64, n = N * R + 1;
    double *x = malloc(n * sizeof *x), *clean = malloc(N * sizeof *clean);
    unsigned long long s = 12345;
    for (size_t j = 0; j < N; j++)
        clean[j] = cos(2 * PI * 3 * j / N) + 0.5 * sin(2 * PI * 17 * j / N);
    for (size_t i = 0; i < n; i++)
        x[i] = clean[i % N] + gauss(&s);
    tsa_result t;
    check_int(tsa_compute(x, n, NULL, 1.0 / N, 0, &t, &e), GS_OK, "tsa of a periodic signal in noise");
    check_int((long)t.npr, (long)N, "tsa: 1024 samples per revolution give 1024 points");
    check_int((long)t.revs, (long)R, "tsa: every whole revolution averaged");
    double ss = 0;
    for (size_t j = 0; j < N; j++)
        ss += (t.tsa[j] - clean[j]) * (t.tsa[j] - clean[j]);
    double rms = sqrt(ss / N), tol = 4 / sqrt(2.0 * N);
    check_rel(rms, 1 / sqrt((double)R), tol,
              "tsa: noise rms reduced to sigma/sqrt(R) (4 standard errors of an rms of N points)");
    tsa_free(&t);
    check_int(tsa_compute(x, n, NULL, 1.0 / N, 16, &t, &e), GS_OK, "tsa over 16 revolutions");
    ss = 0;
    for (size_t j = 0; j < N; j++)
        ss += (t.tsa[j] - clean[j]) * (t.tsa[j] - clean[j]);
    check_rel(sqrt(ss / N), 1 / sqrt(16.0), tol, "tsa revs=16: noise rms sigma/4");
    tsa_free(&t);
    check_err(tsa_compute(x, n, NULL, 1.0 / N, 65, &t, &e), &e,
              "revs=65 but the signal holds 64 whole revolutions", "revs beyond the signal refused");

    /* a varying speed: 1/300 -> 1/200 rev/sample, order 5 on the angle */
    const size_t m = 20000;
    double *sp = malloc(m * sizeof *sp), *y = malloc(m * sizeof *y), th = 0;
    for (size_t i = 0; i < m; i++) {
        sp[i] = 1 / 300.0 + (1 / 200.0 - 1 / 300.0) * i / (m - 1);
        if (i)
            th += (sp[i - 1] + sp[i]) / 2;
        y[i] = cos(2 * PI * 5 * th) + 0.3 * cos(2 * PI * 11 * th + 1);
    }
    check_int(tsa_compute(y, m, sp, 0, 0, &t, &e), GS_OK, "tsa on a varying speed");
    check_int((long)t.npr, 512, "tsa: 300 samples per revolution at the lowest speed give 512 points");
    double worst = 0;
    for (size_t j = 0; j < t.npr; j++) {
        double a = (double)j / t.npr;
        worst = fmax(worst, fabs(t.tsa[j] - cos(2 * PI * 5 * a) - 0.3 * cos(2 * PI * 11 * a + 1)));
    }
    printf("# tsa on a varying speed: %zu revolutions, largest error %.3g\n", t.revs, worst);
    check_true(worst <= 1e-4, "tsa on a varying speed: orders 5 and 11 recovered within 1e-4");
    tsa_free(&t);
    sp[10] = 0;
    check_err(tsa_compute(y, m, sp, 0, 0, &t, &e), &e,
              "tsa needs a speed above 0 throughout, got 0 at sample 10", "a zero speed refused");

    /* the parts against the sums of the components they are made of */
    const size_t P = 256;
    const int Z = 19;
    struct { int k; double a, ph; int kind; } c[] = {
        /* kind: 0 shaft, 1 mesh, 2 sideband, 3 other */
        {1, 0.8, 0.1, 0}, {2, 0.3, 1.2, 0}, {19, 1.0, 0.4, 1}, {38, 0.45, 2.0, 1}, {57, 0.2, 0.7, 1},
        {18, 0.25, 0.3, 2}, {20, 0.2, 2.5, 2}, {37, 0.1, 1.1, 2}, {39, 0.12, 0.2, 2},
        {5, 0.15, 0.9, 3}, {22, 0.07, 1.7, 3}, {100, 0.05, 0.6, 3},
    };
    const int nc = sizeof c / sizeof c[0];
    double *tsa = malloc(P * sizeof *tsa), *want[3];
    for (int p = 0; p < 3; p++)
        want[p] = calloc(P, sizeof(double));
    for (size_t j = 0; j < P; j++) {
        tsa[j] = 0.7;   /* a mean, which no part keeps */
        for (int i = 0; i < nc; i++) {
            double v = c[i].a * cos(2 * PI * c[i].k * j / P + c[i].ph);
            tsa[j] += v;
            if (c[i].kind <= 1)
                want[0][j] += v;
            if (c[i].kind >= 2)
                want[1][j] += v;
            if (c[i].kind == 3)
                want[2][j] += v;
        }
    }
    tsa_parts pt;
    check_int(tsa_parts_compute(tsa, P, Z, 2, &pt, &e), GS_OK, "tsa parts");
    const char *names[3] = {"regular", "residual", "difference"};
    double *got[3] = {pt.reg, pt.res, pt.dif};
    for (int p = 0; p < 3; p++) {
        double d = 0;
        for (size_t j = 0; j < P; j++)
            d = fmax(d, fabs(got[p][j] - want[p][j]));
        char what[128];
        snprintf(what, sizeof what, "tsa %s signal: the sum of its components, largest difference %.3g "
                 "(tolerance 1e-12)", names[p], d);
        check_true(d <= 1e-12, what);
    }
    tsa_parts_free(&pt);
    check_err(tsa_parts_compute(tsa, P, 200, 2, &pt, &e), &e,
              "the mesh order must be between 2 and 127 (below half the 256 points per revolution), got 200",
              "a mesh order above Nyquist refused");
    free(x), free(clean), free(sp), free(y), free(tsa);
    for (int p = 0; p < 3; p++)
        free(want[p]);
}

/* ---- indicators --------------------------------------------------------- */

/* sum (x - mean)^k over n */
static double central(const double *x, size_t n, int k)
{
    double m = 0, s = 0;
    for (size_t i = 0; i < n; i++)
        m += x[i];
    m /= (double)n;
    for (size_t i = 0; i < n; i++) {
        double p = 1;
        for (int j = 0; j < k; j++)
            p *= x[i] - m;
        s += p;
    }
    return s;
}

static void test_indicators(void)
{
    gs_err e = {""};
    stat_indicators st;
    /* a sine over whole periods, sampled at its crest */
    const size_t n = 1000;
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = 2.5 * cos(2 * PI * 10 * i / n);
    check_int(stat_indicators_compute(x, n, &st, &e), GS_OK, "indicators of a sine");
    check_rel(st.crest, sqrt(2), 1e-12, "sine: crest factor sqrt 2");
    check_rel(st.kurtosis, 1.5, 1e-12, "sine: kurtosis 1.5 (not excess)");
    check_abs(st.skewness, 0, 1e-12, "sine: skewness 0");
    check_rel(st.rms, 2.5 / sqrt(2), 1e-12, "sine: rms A/sqrt 2");

    /* a small skewed record: the definitions written out here */
    double y[37];
    unsigned long long s = 99;
    for (int i = 0; i < 37; i++)
        y[i] = 0.3 + pow(lcg(&s), 3) - 0.2 * lcg(&s);
    check_int(stat_indicators_compute(y, 37, &st, &e), GS_OK, "indicators of a small record");
    double sq = 0, pk = 0;
    for (int i = 0; i < 37; i++)
        sq += y[i] * y[i], pk = fmax(pk, fabs(y[i]));
    double m2 = central(y, 37, 2) / 37, m3 = central(y, 37, 3) / 37, m4 = central(y, 37, 4) / 37;
    check_rel(st.rms, sqrt(sq / 37), 1e-12, "rms by definition");
    check_rel(st.peak, pk, 1e-12, "peak by definition");
    check_rel(st.crest, pk / sqrt(sq / 37), 1e-12, "crest by definition");
    check_rel(st.kurtosis, m4 / (m2 * m2), 1e-12, "kurtosis by definition");
    check_rel(st.skewness, m3 / (m2 * sqrt(m2)), 1e-12, "skewness by definition");
    check_err(stat_indicators_compute(y, 1, &st, &e), &e, "indicators need at least 2 samples, got 1",
              "one sample refused");
    double k3[3] = {2, 2, 2};
    check_err(stat_indicators_compute(k3, 3, &st, &e), &e,
              "indicators of a constant signal: it has no variance", "a constant refused");

    /* gear metrics of a TSA built from known orders */
    const size_t P = 512;
    const int Z = 23;
    struct { int k; double a, ph; int kind; } c[] = {
        /* kind: 0 shaft (1, 2), 1 mesh, 2 first sidebands, 3 other */
        {1, 0.6, 0.2, 0}, {2, 0.25, 1.0, 0}, {23, 1.0, 0.3, 1}, {46, 0.4, 1.9, 1}, {69, 0.15, 0.5, 1},
        {22, 0.3, 0.8, 2}, {24, 0.22, 2.2, 2}, {45, 0.1, 0.4, 2}, {47, 0.09, 1.3, 2},
        {20, 0.05, 0.1, 3}, {21, 0.08, 2.9, 3}, {25, 0.06, 0.6, 3}, {28, 0.04, 1.4, 3},
        {9, 0.11, 0.7, 3}, {31, 0.03, 2.4, 3}, {150, 0.02, 1.8, 3},
    };
    const int nc = sizeof c / sizeof c[0];
    double *tsa = malloc(P * sizeof *tsa), *reg = calloc(P, sizeof *reg), *res = calloc(P, sizeof *res);
    double *dif = calloc(P, sizeof *dif), *env = malloc(P * sizeof *env);
    double lo = INFINITY, hi = -INFINITY;
    const int B = Z / 2 - 1;
    for (size_t j = 0; j < P; j++) {
        tsa[j] = -0.4;
        double complex z = 0;
        for (int i = 0; i < nc; i++) {
            double arg = 2 * PI * c[i].k * j / P + c[i].ph;
            double v = c[i].a * cos(arg);
            tsa[j] += v;
            if (c[i].kind <= 1)
                reg[j] += v;
            else
                res[j] += v;
            if (c[i].kind == 3)
                dif[j] += v;
            if (abs(c[i].k - Z) <= B)
                z += c[i].a * cexp(I * arg);
        }
        env[j] = cabs(z);
        lo = fmin(lo, tsa[j]), hi = fmax(hi, tsa[j]);
    }
    gear_indicators g;
    check_int(gear_indicators_compute(tsa, P, Z, &g, &e), GS_OK, "gear metrics");
    double Pd = (double)P;
    double d2 = central(dif, P, 2), r2 = central(res, P, 2), e2 = central(env, P, 2);
    double rd = 0, rr = 0;
    for (size_t j = 0; j < P; j++)
        rd += dif[j] * dif[j], rr += reg[j] * reg[j];
    double side = 0;
    for (int i = 0; i < nc; i++)
        if (c[i].k != Z && abs(c[i].k - Z) <= SER_SIDEBANDS)
            side += c[i].a;
    check_rel(g.fm0, (hi - lo) / (1.0 + 0.4 + 0.15), 1e-12, "fm0: peak-to-peak / sum of mesh amplitudes");
    check_rel(g.fm4, Pd * central(dif, P, 4) / (d2 * d2), 1e-12, "fm4 by definition");
    check_rel(g.m6a, Pd * Pd * central(dif, P, 6) / (d2 * d2 * d2), 1e-12, "m6a by definition");
    check_rel(g.m8a, Pd * Pd * Pd * central(dif, P, 8) / (d2 * d2 * d2 * d2), 1e-12, "m8a by definition");
    check_rel(g.na4, Pd * central(res, P, 4) / (r2 * r2), 1e-12, "na4 by definition");
    check_rel(g.nb4, Pd * central(env, P, 4) / (e2 * e2), 1e-12, "nb4 by definition (envelope of orders 13..33)");
    check_rel(g.er, sqrt(rd / rr), 1e-12, "er = rms(difference) / rms(regular)");
    check_rel(g.ser, side / 1.0, 1e-12, "ser: six sidebands each side over the mesh amplitude");
    /* closed form: a difference signal that is one sine has fm4 1.5 */
    for (size_t j = 0; j < P; j++)
        tsa[j] = cos(2 * PI * Z * j / P) + 0.5 * cos(2 * PI * 9 * j / P);
    check_int(gear_indicators_compute(tsa, P, Z, &g, &e), GS_OK, "gear metrics of mesh + order 9");
    check_rel(g.fm4, 1.5, 1e-12, "fm4 of a sine difference signal: 1.5");
    check_rel(g.m6a, 2.5, 1e-12, "m6a of a sine: 2.5 (= mean cos^6 / mean^3 cos^2 = (5/16)/(1/8))");
    check_err(gear_indicators_compute(tsa, P, 5, &g, &e), &e,
              "the gear metrics need a mesh order between 8 and 249 at 512 points per revolution, got 5",
              "a mesh order too low for SER refused");
    free(x), free(tsa), free(reg), free(res), free(dif), free(env);
}

/* ---- a record's machine from the parameters (view_diag.c) ---------------- */

static void test_machine(void)
{
    gs_params p;
    params_defaults(&p);
    machine m;
    gs_err e = {""};
    check_int(machine_from_params(&p, NULL, &m, &e), GS_OK, "machine of the default parameters");
    check_true(!m.has_bearing && !m.has_gears, "the defaults give a record no machine");
    /* the 6205's geometry in mm: the factors of bearing_factors_compute */
    char *w[] = {"nballs", "9", "dball", "7.94004mm", "dpitch", "39.0398mm"};
    check_int(params_apply_words(&p, 6, w, &e), GS_OK, "set the 6205's geometry in mm");
    check_int(machine_from_params(&p, "32,80,40,60", &m, &e), GS_OK, "machine from the geometry and teeth");
    bearing_factors b;
    bearing_factors_compute(9, 7.94004, 39.0398, 0, &b, &e);
    check_rel(m.bpfi, b.bpfi, 1e-14, "geometry parameters: BPFI");
    check_rel(m.ftf, b.ftf, 1e-14, "geometry parameters: FTF");
    check_true(m.has_gears && m.z[0] == 32 && m.z[1] == 80 && m.z[2] == 40 && m.z[3] == 60, "teeth=32,80,40,60");
    /* a factor given wins over the geometry */
    char *w2[] = {"bpfi", "5.4152"};
    check_int(params_apply_words(&p, 2, w2, &e), GS_OK, "set bpfi");
    check_int(machine_from_params(&p, NULL, &m, &e), GS_OK, "machine from a factor");
    check_true(m.has_bearing && m.bpfi == 5.4152 && m.bpfo == 0, "a factor set: the factors as given, the geometry unused");
    check_err(machine_from_params(&p, "32,80", &m, &e), &e,
              "teeth takes z1,z2,z3,z4 (whole numbers from 1 to 10000), got '32,80'", "one stage refused");
    check_err(machine_from_params(&p, "32,80,40,0", &m, &e), &e,
              "teeth takes z1,z2,z3,z4 (whole numbers from 1 to 10000), got '32,80,40,0'", "0 teeth refused");
}

void test_diag(void)
{
    test_machine();
    test_bearing();
    test_labels();
    test_tacho();
    test_tsa();
    test_indicators();
}
