/* bench_analysis.c - the cost of the diagnosis views on one signal of
 * 10 s at 20 kHz (200,000 samples): spectrum (Welch), STFT, RPM map and
 * order map (order_resample + ordermap_compute).  The reference is scipy
 * on the same samples (bench/bench_analysis_scipy.py, run after this by
 * bench/bench_analysis.sh), so this program writes, into the directory
 * given as its argument:
 *   signal.f64          x[0..n-1] then rpm[0..n-1], raw float64 little-endian
 *   c.txt               "key value" lines: the settings, the timings, the shapes
 *   c_spectrum.f64      the spectrum's values
 *   c_stft.f64          the STFT, frame-major (v[i * ny + j])
 *   c_rpmmap_x.f64      the RPM map's rpm axis; c_rpmmap.f64 its values
 *   c_ordermap_x.f64    the order map's rpm axis; _y its orders; c_ordermap.f64 its values
 * so that the script can check that both sides computed the same thing.
 *
 * The signal: a run-up from 600 to 3000 rpm, linear over 10 s, whose shaft
 * angle (in revolutions) is theta(t) = 10 t + 2 t^2 exactly; tones at
 * orders 1, 30 and 60 built from that phase (amplitudes 0.3, 1, 0.5) and
 * deterministic pseudo-noise (xorshift64*, uniform in +-0.2).
 *
 * Timing: CLOCK_MONOTONIC; each analysis once first (it makes the FFTW
 * plans and the interpolation kernel; reported on its own), then repeated
 * at least MIN_REPS times and until BUDGET_S seconds are spent, the median
 * reported.  Each timed call includes its allocation and its _free.
 *
 * Threads: the analysis module shares its work among analysis_threads()
 * threads (OMP_NUM_THREADS; unset, one per CPU).  c.txt records that count
 * and how many threads the process had after the timings (/proc/self/task:
 * the main one and the module's workers), and the stdout says so. */
#define _POSIX_C_SOURCE 200809L
#include "analysis.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dirent.h>

#define PI 3.14159265358979323846

enum { N = 200000, MIN_REPS = 9, MAX_REPS = 201 };
static const double FS = 20000, BUDGET_S = 0.6;
/* the order map's anti-aliasing low-pass and decimation (orders 1 .. 60
 * of interest; 100 orders at 3000 rpm is 5 kHz, inside the band) */
static const double MAX_ORDER = 100;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double noise(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    uint64_t r = rng * 0x2545F4914F6CDD1Dull;
    return 0.4 * ((double)(r >> 11) / 9007199254740992.0) - 0.2;
}

/* raw float64, little-endian whatever the host */
static int write_f64(const char *dir, const char *name, const double *v, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) {
        perror(path);
        return -1;
    }
    const uint16_t probe = 1;
    const int little = *(const unsigned char *)&probe == 1;
    for (size_t i = 0; i < n; i++) {
        unsigned char b[8];
        memcpy(b, &v[i], 8);
        if (!little)
            for (int k = 0; k < 4; k++) {
                unsigned char t = b[k];
                b[k] = b[7 - k];
                b[7 - k] = t;
            }
        if (fwrite(b, 1, 8, f) != 8) {
            perror(path);
            fclose(f);
            return -1;
        }
    }
    if (fclose(f) != 0) {
        perror(path);
        return -1;
    }
    return 0;
}

/* the operations timed, one call each (allocation and free included) */
typedef struct bench_data {
    const double *x, *rpm;
    spectrum_opts welch, frames;
} bench_data;

static int op_spectrum(const bench_data *d, gs_err *e)
{
    spectrum s;
    if (spectrum_compute(d->x, N, FS, &d->welch, &s, e) != GS_OK)
        return GS_ERR;
    spectrum_free(&s);
    return GS_OK;
}

static int op_stft(const bench_data *d, gs_err *e)
{
    tf_map m;
    if (stft_compute(d->x, N, FS, 0, &d->frames, &m, e) != GS_OK)
        return GS_ERR;
    tf_map_free(&m);
    return GS_OK;
}

static int op_rpmmap(const bench_data *d, gs_err *e)
{
    tf_map m;
    if (rpmmap_compute(d->x, d->rpm, N, FS, &d->frames, RPMMAP_TIME, 0, &m, e) != GS_OK)
        return GS_ERR;
    tf_map_free(&m);
    return GS_OK;
}

static int op_resample(const bench_data *d, gs_err *e)
{
    order_signal s;
    if (order_resample(d->x, d->rpm, N, FS, MAX_ORDER, &s, e) != GS_OK)
        return GS_ERR;
    order_signal_free(&s);
    return GS_OK;
}

static order_signal kept;   /* the resampled signal, for timing the map alone */

static int op_ordermap_only(const bench_data *d, gs_err *e)
{
    tf_map m;
    if (ordermap_compute(&kept, &d->frames, &m, e) != GS_OK)
        return GS_ERR;
    tf_map_free(&m);
    return GS_OK;
}

static int op_ordermap(const bench_data *d, gs_err *e)
{
    order_signal s;
    if (order_resample(d->x, d->rpm, N, FS, MAX_ORDER, &s, e) != GS_OK)
        return GS_ERR;
    tf_map m;
    int rc = ordermap_compute(&s, &d->frames, &m, e);
    order_signal_free(&s);
    if (rc != GS_OK)
        return GS_ERR;
    tf_map_free(&m);
    return GS_OK;
}

/* the threads this process has now (Linux), -1 when unknown */
static int threads_running(void)
{
    DIR *d = opendir("/proc/self/task");
    if (!d)
        return -1;
    int count = 0;
    const struct dirent *de;
    while ((de = readdir(d)))
        count += de->d_name[0] != '.';
    closedir(d);
    return count;
}

typedef struct timing {
    double first, median;
    int reps;
} timing;

static int time_op(int (*op)(const bench_data *, gs_err *), const bench_data *d, timing *t)
{
    gs_err e;
    static double dt[MAX_REPS];
    double t0 = now();
    if (op(d, &e) != GS_OK) {
        fprintf(stderr, "bench_analysis: %s\n", e.msg);
        return -1;
    }
    t->first = now() - t0;
    int r = 0;
    double spent = 0;
    while (r < MAX_REPS && (r < MIN_REPS || spent < BUDGET_S)) {
        t0 = now();
        op(d, &e);
        dt[r] = now() - t0;
        spent += dt[r++];
    }
    qsort(dt, (size_t)r, sizeof *dt, cmp);
    t->median = dt[r / 2];
    t->reps = r;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: bench_analysis DIR (writes the signal, results and timings there)\n");
        return 2;
    }
    const char *dir = argv[1];
    double *x = malloc(N * sizeof *x), *rpm = malloc(N * sizeof *rpm);
    if (!x || !rpm)
        return 1;
    for (size_t i = 0; i < N; i++) {
        double t = (double)i / FS;
        double theta = 10 * t + 2 * t * t;   /* revolutions: the integral of rpm / 60 */
        rpm[i] = 600 + 240 * t;
        x[i] = 0.3 * sin(2 * PI * theta) + 1.0 * sin(2 * PI * 30 * theta) +
               0.5 * sin(2 * PI * 60 * theta) + noise();
    }
    double *both = malloc(2 * N * sizeof *both);
    if (!both)
        return 1;
    memcpy(both, x, N * sizeof *x);
    memcpy(both + N, rpm, N * sizeof *rpm);
    int wrote = write_f64(dir, "signal.f64", both, 2 * N);
    free(both);
    if (wrote)
        return 1;

    bench_data d = {.x = x, .rpm = rpm};
    d.welch = (spectrum_opts){.window = WIN_HANN, .nfft = 8192, .overlap = 0.5,
                              .scale = SCALE_PEAK, .detrend = 1};
    d.frames = (spectrum_opts){.window = WIN_HANN, .nfft = 1024, .overlap = 0.75,
                               .scale = SCALE_PEAK, .detrend = 1};

    timing t_spec, t_stft, t_rpm, t_res, t_omap, t_om;
    gs_err e;
    if (time_op(op_spectrum, &d, &t_spec) || time_op(op_stft, &d, &t_stft) ||
        time_op(op_rpmmap, &d, &t_rpm) || time_op(op_resample, &d, &t_res))
        return 1;
    if (order_resample(x, rpm, N, FS, MAX_ORDER, &kept, &e) != GS_OK) {
        fprintf(stderr, "bench_analysis: %s\n", e.msg);
        return 1;
    }
    if (time_op(op_ordermap_only, &d, &t_omap) || time_op(op_ordermap, &d, &t_om))
        return 1;

    /* the results, once more, for the cross-check */
    spectrum s;
    tf_map st, rm, om;
    if (spectrum_compute(x, N, FS, &d.welch, &s, &e) != GS_OK ||
        stft_compute(x, N, FS, 0, &d.frames, &st, &e) != GS_OK ||
        rpmmap_compute(x, rpm, N, FS, &d.frames, RPMMAP_TIME, 0, &rm, &e) != GS_OK ||
        ordermap_compute(&kept, &d.frames, &om, &e) != GS_OK) {
        fprintf(stderr, "bench_analysis: %s\n", e.msg);
        return 1;
    }
    if (write_f64(dir, "c_spectrum.f64", s.value, s.nbins) ||
        write_f64(dir, "c_stft.f64", st.v, st.nx * st.ny) ||
        write_f64(dir, "c_rpmmap_x.f64", rm.x, rm.nx) ||
        write_f64(dir, "c_rpmmap.f64", rm.v, rm.nx * rm.ny) ||
        write_f64(dir, "c_ordermap_x.f64", om.x, om.nx) ||
        write_f64(dir, "c_ordermap_y.f64", om.y, om.ny) ||
        write_f64(dir, "c_ordermap.f64", om.v, om.nx * om.ny))
        return 1;

    char path[4096];
    snprintf(path, sizeof path, "%s/c.txt", dir);
    FILE *f = fopen(path, "w");
    if (!f) {
        perror(path);
        return 1;
    }
    const int nthreads = analysis_threads(), nseen = threads_running();
    fprintf(f, "n %d\nfs %.17g\nmax_order %.17g\n", N, FS, MAX_ORDER);
    fprintf(f, "threads %d\nthreads_seen %d\n", nthreads, nseen);
    fprintf(f, "welch_nfft %zu\nwelch_overlap %.17g\nframes_nfft %zu\nframes_overlap %.17g\n",
            d.welch.nfft, d.welch.overlap, d.frames.nfft, d.frames.overlap);
    fprintf(f, "spectrum_segments %zu\nspectrum_nbins %zu\n", s.segments, s.nbins);
    fprintf(f, "stft_nx %zu\nstft_ny %zu\nrpmmap_nx %zu\nrpmmap_ny %zu\n", st.nx, st.ny, rm.nx, rm.ny);
    fprintf(f, "order_n %zu\norder_spr %.17g\nordermap_nx %zu\nordermap_ny %zu\n", kept.n, kept.spr,
            om.nx, om.ny);
    const struct { const char *name; const timing *t; } rows[] = {
        {"spectrum", &t_spec}, {"stft", &t_stft}, {"rpmmap", &t_rpm},
        {"resample", &t_res}, {"ordermap_only", &t_omap}, {"ordermap", &t_om},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++)
        fprintf(f, "%s_first_ms %.6f\n%s_median_ms %.6f\n%s_reps %d\n", rows[i].name,
                rows[i].t->first * 1e3, rows[i].name, rows[i].t->median * 1e3, rows[i].name,
                rows[i].t->reps);
    if (fclose(f) != 0) {
        perror(path);
        return 1;
    }

    printf("signal: run-up 600 -> 3000 rpm over 10 s, %d samples at %g Hz; orders 1, 30, 60 + noise\n",
           N, FS);
    const char *env = getenv("OMP_NUM_THREADS");
    printf("gearscope (C, FFTW_ESTIMATE plans; %d thread%s: OMP_NUM_THREADS%s%s, %d in the process; "
           "median of repeated calls, first call apart):\n", nthreads, nthreads == 1 ? "" : "s",
           env ? "=" : " unset: one per CPU", env ? env : "", nseen);
    printf("  spectrum  Welch hann nfft %zu 50 %%, %zu segments: %8.3f ms (first call %.3f ms, %d reps)\n",
           d.welch.nfft, s.segments, t_spec.median * 1e3, t_spec.first * 1e3, t_spec.reps);
    printf("  stft      hann nfft %zu 75 %%, %zu frames:          %8.3f ms (first call %.3f ms, %d reps)\n",
           d.frames.nfft, st.nx, t_stft.median * 1e3, t_stft.first * 1e3, t_stft.reps);
    printf("  rpmmap    time mode, %zu frames:                    %8.3f ms (first call %.3f ms, %d reps)\n",
           rm.nx, t_rpm.median * 1e3, t_rpm.first * 1e3, t_rpm.reps);
    printf("  ordermap  resample (%zu -> %zu samples, %.4g per rev) + map (%zu frames): "
           "%.3f ms (first call %.3f ms, %d reps)\n",
           (size_t)N, kept.n, kept.spr, om.nx, t_om.median * 1e3, t_om.first * 1e3, t_om.reps);
    printf("            of which order_resample %.3f ms, ordermap_compute %.3f ms\n",
           t_res.median * 1e3, t_omap.median * 1e3);

    spectrum_free(&s);
    tf_map_free(&st);
    tf_map_free(&rm);
    tf_map_free(&om);
    order_signal_free(&kept);
    analysis_cleanup();
    free(x);
    free(rpm);
    return 0;
}
