/* test_import.c - the readers and writers of measured records (import.h,
 * export_fmt.h) and the units of measured signals (units.h).
 *
 * What each check compares, and why its tolerance, is in docs/testing.md,
 * "Measured records: formats".  In short:
 *   - round trips export -> import of a deterministic signal at 12, 48, 20,
 *     44.1 kHz and 1 Hz: CSV within %.9g's rounding (5e-9 relative), WAV
 *     and FLAC 24-bit within half a code (full scale x 2^-24), float WAV
 *     exactly the float of each sample, MAT v5 and v7.3 exactly, UFF within
 *     E20.12's rounding (5e-13 relative); fs exactly, also from a CSV time
 *     column alone (no "# fs" line) and from UFF's 7-digit increment;
 *   - the CWRU records read by matio against scipy.io.loadmat
 *     (tests/ref/import/, made by tests/ref/make_import_refs.py);
 *   - UFF 58 files written here from the format's definition (ASCII single
 *     and double, binary little- and big-endian), values exact decimals;
 *   - unit factors against their definitions (g = 9.80665 m/s^2, in =
 *     25.4 mm).
 * The refusals of bad input are in test_import_bad.c. */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "export_fmt.h"
#include "import.h"
#include "test_import.h"
#include "units.h"

#include <matio.h>
#include <sndfile.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define CWRU "../shared/data/cwru/"
#define REF "tests/ref/import/"

char import_tmp[256];

const char *tmp_path(const char *name)
{
    static char buf[4][512];
    static int k;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", import_tmp, name);
    return buf[k];
}

void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* a deterministic record: two tones, a decay and a pseudo-random part
 * (an LCG), of amplitude about 3 and of every sign */
static void make_signal(double *x, size_t n, double fs, int seed)
{
    uint32_t r = 12345u + (uint32_t)seed;
    for (size_t k = 0; k < n; k++) {
        r = r * 1664525u + 1013904223u;
        double t = (double)k / (fs > 0 ? fs : 1);
        x[k] = 2.0 * sin(2 * M_PI * 157.0 * t + seed) + 0.5 * cos(2 * M_PI * 0.37 * t) * exp(-0.1 * t) +
               ((double)(r >> 8) / 16777216.0 - 0.5);
    }
}

static double max_abs_diff(const double *a, const double *b, size_t n, int relative)
{
    double m = 0;
    for (size_t k = 0; k < n; k++) {
        double d = fabs(a[k] - b[k]);
        if (relative)
            d /= fabs(b[k]) > 1e-300 ? fabs(b[k]) : 1;
        if (!(d <= m))
            m = isnan(d) ? INFINITY : d;
    }
    return m;
}

/* drop the "# fs = ..." line of a CSV export: what an older gearscope (or
 * another program) writes, so that the rate comes from the time column */
static void drop_fs_line(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return;
    char *all = NULL, *line = NULL;
    size_t len = 0, cap = 0;
    FILE *m = open_memstream(&all, &len);
    while (getline(&line, &cap, f) >= 0)
        if (strncmp(line, "# fs =", 6))
            fputs(line, m);
    fclose(m);
    fclose(f);
    free(line);
    write_text(path, all);
    free(all);
}

static void round_trip(double fs, size_t n)
{
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    make_signal(a, n, fs, 1);
    make_signal(b, n, fs, 2);
    for (size_t k = 0; k < n; k++)
        b[k] *= 0.01;       /* a second channel of another size: one full scale for both */
    export_col cols[2] = {{"ay1", "m/s^2", a, n, fs, 0, 0}, {"dte1", "um", b, n, fs, 0, 0}};
    static const struct {
        export_format f;
        const char *ext;
    } kinds[] = {{EXPORT_CSV, "csv"}, {EXPORT_WAV, "wav"}, {EXPORT_WAVF, "wav"}, {EXPORT_FLAC, "flac"},
                 {EXPORT_MAT, "mat"}, {EXPORT_MAT73, "mat"}, {EXPORT_UFF, "uff"}};
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        export_format f = kinds[i].f;
        if (f == EXPORT_FLAC && fs < 10)
            continue;       /* FLAC's rates start at 1 Hz in the format, libsndfile's encoder at more */
        char name[64], what[160];
        snprintf(name, sizeof name, "rt_%g.%s.%s", fs, export_format_name(f), kinds[i].ext);
        const char *path = tmp_path(name);
        export_spec sp = {f, path, 1, cols, 2, "# gearscope test export\n# command: round trip\n"};
        gs_err e = {""};
        double fsc = 0;
        int rc = export_write(&sp, &fsc, &e);
        snprintf(what, sizeof what, "%s at %g Hz: written (%s)", export_format_name(f), fs, e.msg);
        check_int(rc, GS_OK, what);
        for (int pass = 0; pass < (f == EXPORT_CSV ? 2 : 1); pass++) {
            if (pass == 1)
                drop_fs_line(path);
            gs_sigset s;
            import_info info;
            rc = import_read(path, &s, &info, &e);
            const char *how = pass ? " (time column only)" : "";
            snprintf(what, sizeof what, "%s at %g Hz%s: read back (%s)", export_format_name(f), fs, how, e.msg);
            check_int(rc, GS_OK, what);
            if (rc != GS_OK)
                continue;
            const sig_column *ca = sigset_find_const(&s, "ay1"), *cb = sigset_find_const(&s, "dte1");
            snprintf(what, sizeof what, "%s at %g Hz%s: 2 columns named back", export_format_name(f), fs, how);
            check_true(s.ncols == 2 && ca && cb && ca->n == n && cb->n == n, what);
            if (!(ca && cb && ca->n == n && cb->n == n)) {
                sigset_free(&s);
                continue;
            }
            snprintf(what, sizeof what, "%s at %g Hz%s: fs", export_format_name(f), fs, how);
            check_rel(ca->fs, fs, 0, what);
            double tol_a, tol_b, ea, eb;
            int rel = 0;
            switch (f) {
            case EXPORT_CSV: rel = 1; tol_a = tol_b = 5e-9 * (1 + 1e-9); break;
            case EXPORT_UFF: rel = 1; tol_a = tol_b = 5e-13 * (1 + 1e-6); break;
            case EXPORT_WAV: case EXPORT_FLAC: tol_a = tol_b = fsc * ldexp(1, -24) * (1 + 1e-12); break;
            default: tol_a = tol_b = 0; break;
            }
            if (f == EXPORT_WAVF) {
                double *fa = malloc(n * sizeof *fa), *fb = malloc(n * sizeof *fb);
                for (size_t k = 0; k < n; k++) {
                    fa[k] = (float)a[k];
                    fb[k] = (float)b[k];
                }
                ea = max_abs_diff(ca->x, fa, n, 0);
                eb = max_abs_diff(cb->x, fb, n, 0);
                free(fa);
                free(fb);
            } else {
                ea = max_abs_diff(ca->x, a, n, rel);
                eb = max_abs_diff(cb->x, b, n, rel);
            }
            snprintf(what, sizeof what, "%s at %g Hz%s: ay1 samples, max %s error", export_format_name(f), fs,
                     how, rel ? "relative" : "absolute");
            check_abs(ea, 0, tol_a, what);
            snprintf(what, sizeof what, "%s at %g Hz%s: dte1 samples, max %s error", export_format_name(f), fs,
                     how, rel ? "relative" : "absolute");
            check_abs(eb, 0, tol_b, what);
            if (f != EXPORT_MAT && f != EXPORT_MAT73) {
                snprintf(what, sizeof what, "%s at %g Hz%s: units back", export_format_name(f), fs, how);
                check_true(!strcmp(ca->unit, "m/s^2") && !strcmp(cb->unit, "um"), what);
            }
            sigset_free(&s);
        }
    }
    free(a);
    free(b);
}

/* the reference file's line for name: n and the first 16, last 4 samples */
static int ref_line(const char *file, const char *name, size_t *n, double first[16], double last[4], double *scalar)
{
    FILE *f = fopen(file, "r");
    if (!f)
        return 0;
    char line[4096];
    int found = 0;
    while (!found && fgets(line, sizeof line, f)) {
        char nm[64];
        int used;
        if (line[0] == '#' || sscanf(line, "%63s %n", nm, &used) != 1 || strcmp(nm, name))
            continue;
        char *p = line + used, *end;
        if (!strncmp(p, "scalar", 6)) {
            *scalar = strtod(p + 6, NULL);
            *n = 1;
            found = 1;
            break;
        }
        *n = strtoul(p, &end, 10);
        p = end;
        for (int i = 0; i < 16; i++, p = end)
            first[i] = strtod(p, &end);
        for (int i = 0; i < 4; i++, p = end)
            last[i] = strtod(p, &end);
        found = 1;
    }
    fclose(f);
    return found;
}

static void cwru(const char *rec, const char *const *vecs, int nvec, const char *rpm_name)
{
    char path[256], ref[256], what[200];
    snprintf(path, sizeof path, CWRU "%s.mat", rec);
    snprintf(ref, sizeof ref, REF "%s.txt", rec);
    gs_sigset s;
    import_info info;
    gs_err e = {""};
    int rc = import_read(path, &s, &info, &e);
    snprintf(what, sizeof what, "%s: read by matio (%s)", rec, e.msg);
    check_int(rc, GS_OK, what);
    if (rc != GS_OK)
        return;
    check_str(s.format, "MAT v5", "cwru: the format named");
    snprintf(what, sizeof what, "%s: %d vectors become columns", rec, nvec);
    check_int((long)s.ncols, nvec, what);
    for (int i = 0; i < nvec; i++) {
        size_t n = 0;
        double first[16], last[4], sc;
        const sig_column *c = sigset_find_const(&s, vecs[i]);
        snprintf(what, sizeof what, "%s: %s in scipy's reference", rec, vecs[i]);
        check_true(ref_line(ref, vecs[i], &n, first, last, &sc) && c, what);
        if (!c || !n)
            continue;
        snprintf(what, sizeof what, "%s: %s samples (scipy.io.loadmat)", rec, vecs[i]);
        check_int((long)c->n, (long)n, what);
        double err = 0;
        for (int k = 0; k < 16; k++)
            err = fmax(err, fabs(c->x[k] - first[k]));
        for (int k = 0; k < 4 && c->n >= 4; k++)
            err = fmax(err, fabs(c->x[c->n - 4 + k] - last[k]));
        snprintf(what, sizeof what, "%s: %s first 16 and last 4 samples equal scipy's", rec, vecs[i]);
        check_abs(err, 0, 0, what);
        snprintf(what, sizeof what, "%s: %s has no rate (the file states none)", rec, vecs[i]);
        check_abs(c->fs, 0, 0, what);
    }
    size_t n;
    double first[16], last[4], rpm = NAN;
    ref_line(ref, rpm_name, &n, first, last, &rpm);
    snprintf(what, sizeof what, "%s: %s is the offered speed scalar", rec, rpm_name);
    check_str(info.speed_scalar, rpm_name, what);
    double got = NAN;
    for (size_t i = 0; i < info.nscalars; i++)
        if (!strcmp(info.scalar[i].name, rpm_name))
            got = info.scalar[i].v;
    snprintf(what, sizeof what, "%s: %s's value (scipy.io.loadmat)", rec, rpm_name);
    check_abs(got, rpm, 0, what);
    sigset_free(&s);
}

/* ---- UFF 58 written here from the definition ------------------------------ */

/* the header of one dataset 58: ID lines, records 6 to 11 */
static void uff_head(FILE *f, const char *idline, int binary, int order, long nbytes, const char *id1, int ftype,
                     int otype, long npts, const char *inc, const char *unit)
{
    fprintf(f, "%6d\n", -1);
    if (binary)
        fprintf(f, "%6d%c%6d%6d%12d%12ld%6d%6d%12d%12d\n", 58, 'b', order, 2, 11, nbytes, 0, 0, 0, 0);
    else
        fprintf(f, "%6d%74s\n", 58, "");
    fprintf(f, "%-80s\n%-80s\n%-80s\n%-80s\n%-80s\n", id1, idline, "16-Dec-26 12:00:00", "NONE", "NONE");
    fprintf(f, "%5d%10d%5d%10d %-10s%10d%4d %-10s%10d%4d\n", ftype, 1, 1, 0, "NONE", 7, 3, "NONE", 0, 0);
    fprintf(f, "%10d%10ld%10d%13.5E%13s%13.5E\n", otype, npts, 1, 0.0, inc, 0.0);
    fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 17, 0, 0, 0, "Time", "s");
    fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 12, 1, 0, 0, "Acceleration", unit);
    fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 0, 0, 0, 0, "NONE", "NONE");
    fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 0, 0, 0, 0, "NONE", "NONE");
}

static double uff_value(int k)
{
    return (k - 7) * 0.125;     /* exact in binary and in E13.5 */
}

static void put_bytes(FILE *f, const void *p, size_t n, int big)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        fputc(b[big ? n - 1 - i : i], f);
}

static void uff_fixtures(void)
{
    enum { N = 23 };
    const char *path = tmp_path("def.uff");
    FILE *f = fopen(path, "wb");
    /* a dataset 151 (header) first, which the reader skips */
    fprintf(f, "%6d\n%6d\n%-80s\n%-80s\n%-80s\n%6d\n", -1, 151, "model", "db", "prog", -1);
    /* record 1: ASCII single precision, 6E13.5, 12 kHz */
    uff_head(f, "ascii single", 0, 0, 0, "acc1", 1, 2, N, "8.33333E-05", "g");
    for (int k = 0; k < N; k++)
        fprintf(f, "%13.5E%s", uff_value(k), k % 6 == 5 || k == N - 1 ? "\n" : "");
    fprintf(f, "%6d\n", -1);
    /* record 2: ASCII double, 4E20.12, 2048 Hz */
    uff_head(f, "ascii double", 0, 0, 0, "acc2", 1, 4, N, "4.88281E-04", "m/s^2");
    for (int k = 0; k < N; k++)
        fprintf(f, "%20.12E%s", 2 * uff_value(k), k % 4 == 3 || k == N - 1 ? "\n" : "");
    fprintf(f, "%6d\n", -1);
    /* record 3: a frequency response function, not a time response: named, not read */
    uff_head(f, "frf", 0, 0, 0, "frf", 4, 4, 2, "1.00000E+00", "g");
    fprintf(f, "%20.12E%20.12E\n%6d\n", 1.0, 2.0, -1);
    /* record 4: binary 58b, doubles little-endian, 48 kHz */
    uff_head(f, "binary double le", 1, 1, 8 * N, "NONE", 1, 4, N, "2.08333E-05", "g");
    for (int k = 0; k < N; k++) {
        double v = 3 * uff_value(k);
        put_bytes(f, &v, 8, 0);
    }
    fprintf(f, "%6d\n", -1);
    /* record 5: binary 58b, single precision big-endian, 20 kHz */
    uff_head(f, "binary single be", 1, 2, 4 * N, "NONE", 1, 2, N, "5.00000E-05", "V");
    for (int k = 0; k < N; k++) {
        float v = (float)(4 * uff_value(k));
        put_bytes(f, &v, 4, 1);
    }
    fprintf(f, "%6d\n", -1);
    fclose(f);

    gs_sigset s;
    import_info info;
    gs_err e = {""};
    int rc = import_read(path, &s, &info, &e);
    char what[200];
    snprintf(what, sizeof what, "uff written from the definition: read (%s)", e.msg);
    check_int(rc, GS_OK, what);
    if (rc != GS_OK)
        return;
    check_str(s.format, "UFF 58b", "uff: the format (binary records present)");
    check_int((long)s.ncols, 4, "uff: 4 time responses become columns");
    check_str(info.unused, "record 3 (not a time response)", "uff: the FRF record is named, not read");
    static const struct {
        const char *name, *unit;
        double scale, fs;
    } want[] = {{"acc1", "g", 1, 12000}, {"acc2", "m/s^2", 2, 2048}, {"rec4", "g", 3, 48000}, {"rec5", "V", 4, 20000}};
    for (int i = 0; i < 4; i++) {
        const sig_column *c = i < (int)s.ncols ? &s.col[i] : NULL;
        snprintf(what, sizeof what, "uff record %d: name", i + 1);
        check_str(c ? c->name : "", want[i].name, what);
        if (!c)
            continue;
        snprintf(what, sizeof what, "uff %s: unit from the ordinate's units label", want[i].name);
        check_str(c->unit, want[i].unit, what);
        snprintf(what, sizeof what, "uff %s: fs from the printed increment", want[i].name);
        check_rel(c->fs, want[i].fs, 0, what);
        snprintf(what, sizeof what, "uff %s: %d points", want[i].name, N);
        check_int((long)c->n, N, what);
        double err = 0;
        for (int k = 0; k < N && k < (int)c->n; k++)
            err = fmax(err, fabs(c->x[k] - want[i].scale * uff_value(k)));
        snprintf(what, sizeof what, "uff %s: every value exactly", want[i].name);
        check_abs(err, 0, 0, what);
    }
    sigset_free(&s);
}


/* ---- MAT v4 and v7 (compressed), written by matio, read back; a gearscope
 * MAT-file replaced by another export without overwrite ------------------ */

static void mat_versions(void)
{
    double x[50];
    for (int k = 0; k < 50; k++)
        x[k] = (k - 25) * 0.375;
    static const struct {
        enum mat_ft ver;
        int compress;
        const char *format, *what;
    } kinds[] = {{MAT_FT_MAT4, 0, "MAT v4", "v4"}, {MAT_FT_MAT5, 1, "MAT v5", "v7 (compressed)"}};
    for (int i = 0; i < 2; i++) {
        const char *p = tmp_path(i ? "v7.mat" : "v4.mat");
        mat_t *m = Mat_CreateVer(p, NULL, kinds[i].ver);
        size_t dims[2] = {1, 50}, d1[2] = {1, 1};
        double rpm = 1500;
        matvar_t *v = Mat_VarCreate("acc", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, x, 0);
        matvar_t *r = Mat_VarCreate("Speed_RPM", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d1, &rpm, 0);
        Mat_VarWrite(m, v, kinds[i].compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE);
        Mat_VarWrite(m, r, MAT_COMPRESSION_NONE);
        Mat_VarFree(v);
        Mat_VarFree(r);
        Mat_Close(m);
        gs_sigset s;
        import_info info;
        gs_err e = {""};
        char what[160];
        int rc = import_read(p, &s, &info, &e);
        snprintf(what, sizeof what, "mat %s: read (%s)", kinds[i].what, e.msg);
        check_int(rc, GS_OK, what);
        if (rc != GS_OK)
            continue;
        snprintf(what, sizeof what, "mat %s: format named", kinds[i].what);
        check_str(s.format, kinds[i].format, what);
        const sig_column *c = sigset_find_const(&s, "acc");
        double err = INFINITY;
        if (c && c->n == 50) {
            err = 0;
            for (int k = 0; k < 50; k++)
                err = fmax(err, fabs(c->x[k] - x[k]));
        }
        snprintf(what, sizeof what, "mat %s: the 1 x 50 vector exactly", kinds[i].what);
        check_abs(err, 0, 0, what);
        snprintf(what, sizeof what, "mat %s: Speed_RPM offered as the speed", kinds[i].what);
        check_str(info.speed_scalar, "Speed_RPM", what);
        sigset_free(&s);
    }
    double y[4] = {1, 2, 3, 4};
    export_col col = {"y", "", y, 4, 10, 0, 0};
    for (int f = EXPORT_MAT; f <= EXPORT_MAT73; f++) {
        export_spec sp = {(export_format)f, tmp_path("again.mat"), 0, &col, 1, "# gearscope test export\n"};
        gs_err e = {""};
        int a = export_write(&sp, NULL, &e), b = export_write(&sp, NULL, &e);
        char what[160];
        snprintf(what, sizeof what, "%s: a gearscope MAT-file is replaced by the next export (%s)",
                 export_format_name((export_format)f), e.msg);
        check_true(a == GS_OK && b == GS_OK, what);
        unlink(sp.path);
    }
}


/* ---- import's options: names, columns, units, calibration, speed ---------- */

static int read_csv_text(const char *name, const char *text, gs_sigset *s, import_info *info)
{
    const char *p = tmp_path(name);
    write_text(p, text);
    gs_err e;
    return import_read(p, s, info, &e);
}

static void apply_checks(void)
{
    char nm[SIGSET_NAME_MAX];
    import_set_name("../shared/data/cwru/IR007_0.mat", nm, sizeof nm);
    check_str(nm, "IR007_0", "set name from IR007_0.mat");
    import_set_name("/x/12k-run.v2.csv", nm, sizeof nm);
    check_str(nm, "s12k_run_v2", "set name from 12k-run.v2.csv");

    const char *text = "# fs = 1000 Hz\na1 [g],v [mV],raw\n1.5,250,3\n-2,-100,4\n0.25,12.5,5\n";
    gs_sigset s;
    import_info info;
    gs_err e = {""};
    check_int(read_csv_text("units.csv", text, &s, &info), GS_OK, "units.csv read");
    import_opts o = {.unit = "m/s^2"};
    int rc = import_apply(&s, &info, &o, &e);
    check_int(rc, GS_ERR, "unit=m/s^2 on a set holding volts is refused");
    check_str(e.msg, "'v' is in 'mV': cannot convert 'mV' (a voltage) to 'm/s^2' (an acceleration)",
              "unit: the refusal's message");
    check_true(s.ncols == 3 && s.col[0].x[0] == 1.5 && !strcmp(s.col[0].unit, "g"),
               "unit: a refused conversion changes nothing");
    o = (import_opts){.columns = "a1", .unit = "m/s^2", .as = "acc"};
    rc = import_apply(&s, &info, &o, &e);
    check_int(rc, GS_OK, "columns=a1 unit=m/s^2");
    check_true(s.ncols == 1 && !strcmp(s.name, "acc") && !strcmp(s.col[0].unit, "m/s^2"), "columns=a1: one column, in m/s^2");
    check_rel(s.col[0].x[1], -2 * 9.80665, 1e-16, "g to m/s^2 on the samples: -2 g");
    check_rel(s.col[0].fs, 1000, 0, "the rate of the '# fs' line kept");
    sigset_free(&s);

    read_csv_text("units.csv", text, &s, &info);
    o = (import_opts){.columns = "v", .sensitivity = "100mV/g"};
    rc = import_apply(&s, &info, &o, &e);
    check_int(rc, GS_OK, "sensitivity=100mV/g on a mV column");
    check_rel(s.col[0].x[0], 2.5, 1e-15, "250 mV at 100 mV/g is 2.5 g");
    check_str(s.col[0].unit, "g", "sensitivity: the column is in g");
    sigset_free(&s);
    read_csv_text("units.csv", text, &s, &info);
    o = (import_opts){.columns = "raw,v", .sensitivity = "100mV/g", .unit = "m/s^2", .fs = 2000};
    rc = import_apply(&s, &info, &o, &e);
    check_int(rc, GS_OK, "sensitivity=100mV/g unit=m/s^2 on raw (no unit: volts) and v");
    check_true(s.ncols == 2 && !strcmp(s.col[0].name, "raw"), "columns=raw,v in that order");
    check_rel(s.col[0].x[0], 3 / 0.1 * 9.80665, 1e-15, "3 V at 100 mV/g in m/s^2");
    check_rel(s.col[1].x[2], 12.5e-3 / 0.1 * 9.80665, 1e-15, "12.5 mV at 100 mV/g in m/s^2");
    check_rel(s.col[1].fs, 2000, 0, "fs= replaces the file's rate");
    sigset_free(&s);
    read_csv_text("units.csv", text, &s, &info);
    o = (import_opts){.sensitivity = "100mV/g"};
    rc = import_apply(&s, &info, &o, &e);
    check_str(e.msg, "sensitivity= divides a voltage, but 'a1' is in 'g'", "sensitivity on a column in g: refused");
    o = (import_opts){.columns = "a1,nope"};
    rc = import_apply(&s, &info, &o, &e);
    char want[600];
    snprintf(want, sizeof want, "'%s' has no column 'nope' (it has: a1, v, raw)", tmp_path("units.csv"));
    check_str(e.msg, want, "columns= naming a missing column: refused");
    o = (import_opts){.as = "1bad"};
    rc = import_apply(&s, &info, &o, &e);
    check_str(e.msg, "as= takes a set name (a letter, then letters, digits or _, at most 31), got '1bad'",
              "as= with a bad name: refused");
    check_true(s.ncols == 3 && s.col[1].x[0] == 250, "refused options change nothing");
    sigset_free(&s);

    rc = import_read("../shared/data/cwru/IR007_0.mat", &s, &info, &e);
    o = (import_opts){.rpm = "X105RPM", .unit = "g", .columns = "X105_DE_time"};
    rc = rc == GS_OK ? import_apply(&s, &info, &o, &e) : rc;
    check_int(rc, GS_OK, "IR007_0 rpm=X105RPM unit=g");
    check_true(s.speed == SPEED_CONST, "rpm=X105RPM: a constant speed");
    check_rel(s.rpm_const, 1797, 0, "rpm=X105RPM: 1797 rpm");
    check_str(s.speed_source, "rpm=1797 (X105RPM)", "rpm=X105RPM: the speed's source");
    check_str(s.name, "IR007_0", "the set named after the file");
    check_str(s.col[0].unit, "g", "unit=g declares the unit MAT-files do not carry");
    check_str(s.col[0].source, "variable X105_DE_time", "a MAT column's source");
    o = (import_opts){.rpm = "speed"};
    rc = import_apply(&s, &info, &o, &e);
    check_str(e.msg, "rpm= takes a speed (1797, 30Hz) or the name of a scalar in the file (it has: X105RPM), got 'speed'",
              "rpm= naming no scalar: refused");
    o = (import_opts){.rpm = "30Hz"};
    rc = import_apply(&s, &info, &o, &e);
    check_rel(s.rpm_const, 1800, 1e-15, "rpm=30Hz: 1800 rpm");
    sigset_free(&s);
}


/* ---- separators, headers ----------------------------------------------------- */

static void separators(void)
{
    static const struct {
        const char *name, *text, *note;
    } files[] = {
        {"comma.csv", "# fs = 100 Hz\nt [s],a [g],b\n0,1.5,-2\n0.01,2.5,-3\n0.02,3.5,-4\n", ""},
        {"semi.csv", "t [s];a [g];b\n0;1.5;-2\n0.01;2.5;-3\n0.02;3.5;-4;\n", "separator ';'"},
        {"tab.csv", "t [s]\ta [g]\tb\n0\t1.5\t-2\n0.01\t2.5\t-3\n0.02\t3.5\t-4\n", "separator tab"},
        {"blank.txt", "  t [s]   a [g]  b\n0   1.5 -2\n 0.01 2.5   -3\n0.02 3.5 -4\n", "separator blanks"},
    };
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        gs_sigset s;
        import_info info;
        char what[160];
        int rc = read_csv_text(files[i].name, files[i].text, &s, &info);
        snprintf(what, sizeof what, "%s: read", files[i].name);
        check_int(rc, GS_OK, what);
        if (rc != GS_OK)
            continue;
        snprintf(what, sizeof what, "%s: columns a [g] and b, 3 samples at 100 Hz, values exact", files[i].name);
        check_true(s.ncols == 2 && !strcmp(s.col[0].name, "a") && !strcmp(s.col[0].unit, "g") &&
                   !strcmp(s.col[1].name, "b") && !s.col[1].unit[0] && s.col[0].n == 3 && s.col[0].fs == 100 &&
                   s.col[0].x[2] == 3.5 && s.col[1].x[1] == -3, what);
        snprintf(what, sizeof what, "%s: the separator reported", files[i].name);
        check_str(info.note, files[i].note, what);
        sigset_free(&s);
    }
    gs_sigset s;
    import_info info;
    gs_err e = {""};
    int rc = import_read("examples/cwru-ir007-de.csv", &s, &info, &e);
    check_true(rc == GS_OK && s.ncols == 1 && !strcmp(s.col[0].name, "de") && !strcmp(s.col[0].unit, "g") &&
               s.col[0].n == 12000 && s.col[0].fs == 0, "the shipped example: 'de [g]', 12000 samples, no rate");
    if (rc == GS_OK)
        sigset_free(&s);
}


/* ---- a sound file from elsewhere: libsndfile's normalised doubles ----------- */

static void foreign_wav(void)
{
    /* 16-bit PCM, 2 channels at 8 kHz, codes k*256 and -k*128 written as
     * shorts: read back as code / 2^15, full scale 1, channels ch1 ch2 */
    const char *p = tmp_path("foreign.wav");
    SF_INFO si = {0};
    si.samplerate = 8000;
    si.channels = 2;
    si.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SNDFILE *f = sf_open(p, SFM_WRITE, &si);
    short frames[2 * 100];
    for (int k = 0; k < 100; k++) {
        frames[2 * k] = (short)((k - 50) * 256);
        frames[2 * k + 1] = (short)(-(k - 50) * 128);
    }
    sf_writef_short(f, frames, 100);
    sf_close(f);
    gs_sigset s;
    import_info info;
    gs_err e = {""};
    int rc = import_read(p, &s, &info, &e);
    check_int(rc, GS_OK, "a foreign 16-bit WAV: read");
    if (rc != GS_OK)
        return;
    check_true(s.ncols == 2 && !strcmp(s.col[0].name, "ch1") && !strcmp(s.col[1].name, "ch2") && !s.col[0].unit[0] &&
               s.col[0].fs == 8000 && s.col[0].n == 100, "a foreign WAV: ch1 ch2, no unit, 8000 Hz, 100 frames");
    double err = 0;
    for (int k = 0; k < 100; k++) {
        err = fmax(err, fabs(s.col[0].x[k] - (k - 50) * 256 / 32768.0));
        err = fmax(err, fabs(s.col[1].x[k] + (k - 50) * 128 / 32768.0));
    }
    check_abs(err, 0, 0, "a foreign WAV: samples are code / 2^15 exactly (full scale 1)");
    check_str(s.format, "WAV", "a foreign WAV: the format");
    sigset_free(&s);
}

/* ---- units ------------------------------------------------------------- */

static void units_checks(void)
{
    gs_err e = {""};
    double f = NAN;
    /* exact: the tolerance is the rounding of one division */
    vib_convert_factor("g", "m/s^2", &f, &e);
    check_rel(f, 9.80665, 1e-16, "unit: g to m/s^2 is standard gravity, 9.80665");
    vib_convert_factor("g", "mm/s^2", &f, &e);
    check_rel(f, 9806.65, 2e-16, "unit: g to mm/s^2");
    vib_convert_factor("in/s", "mm/s", &f, &e);
    check_rel(f, 25.4, 2e-16, "unit: in/s to mm/s is 25.4");
    vib_convert_factor("mil", "um", &f, &e);
    check_rel(f, 25.4, 2e-16, "unit: mil to um is 25.4");
    vib_convert_factor("mV", "V", &f, &e);
    check_rel(f, 1e-3, 2e-16, "unit: mV to V");
    vib_convert_factor("mm", "m", &f, &e);
    check_rel(f, 1e-3, 2e-16, "unit: mm to m");
    int rc = vib_convert_factor("g", "mm/s", &f, &e);
    check_int(rc, GS_ERR, "unit: g to mm/s is refused");
    check_str(e.msg, "cannot convert 'g' (an acceleration) to 'mm/s' (a velocity)", "unit: its message");
    rc = vib_convert_factor("furlong", "m", &f, &e);
    check_str(e.msg, "unit 'furlong' is not one gearscope converts (it knows g, m/s^2, mm/s^2, m/s, mm/s, in/s, m, "
              "mm, um, mil, V, mV)", "unit: an unknown unit's message");
    double v = NAN;
    char u[24] = "";
    rc = vib_sensitivity_parse("100mV/g", &v, u, sizeof u, &e);
    check_int(rc, GS_OK, "sensitivity: 100mV/g parsed");
    check_rel(v, 0.1, 1e-16, "sensitivity: 100mV/g is 0.1 V per g");
    check_str(u, "g", "sensitivity: 100mV/g is per g");
    rc = vib_sensitivity_parse("10mV/mm/s", &v, u, sizeof u, &e);
    check_rel(v, 0.01, 1e-16, "sensitivity: 10mV/mm/s is 0.01 V per mm/s");
    check_str(u, "mm/s", "sensitivity: 10mV/mm/s is per mm/s");
    rc = vib_sensitivity_parse("100mV", &v, u, sizeof u, &e);
    check_str(e.msg, "sensitivity takes a positive voltage per unit of the sensor (100mV/g, 10mV/mm/s), got '100mV'",
              "sensitivity: without a sensor unit, refused");
}

/* ---- the shared helpers -------------------------------------------------- */

static void helpers(void)
{
    check_rel(import_half_ulp("10.0000833"), 5e-8, 1e-12, "half ulp of 10.0000833");
    check_rel(import_half_ulp("8.33333E-05"), 5e-11, 1e-12, "half ulp of 8.33333E-05");
    check_rel(import_half_ulp("12"), 0.5, 0, "half ulp of 12");
    check_rel(import_half_ulp("-1.5e3"), 50, 1e-15, "half ulp of -1.5e3");
    /* 1/12000 printed to 6 digits: the simplest rate in its interval is 12000 */
    check_rel(import_grid_rate(8.33333e-05, 5e-11), 12000, 0, "grid rate of 8.33333e-05 +- 5e-11");
    check_rel(import_grid_rate(1 / 44100.0, 0), 44100, 1e-15, "grid rate of an exact 1/44100");
    check_rel(import_grid_rate(2.26757e-05, 5e-11), 44100, 0, "grid rate of 2.26757e-05 +- 5e-11");
}

void test_import(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(import_tmp, sizeof import_tmp, "%s/gs-import-XXXXXX", base && *base ? base : "/tmp");
    if (!mkdtemp(import_tmp)) {
        check_true(0, "import: a scratch directory");
        return;
    }
    units_checks();
    helpers();
    /* 10 s at 12 kHz: the time column's last values (10.0000833) carry 9
     * digits, the case that failed before; the others as long in samples */
    static const double rates[] = {12000, 48000, 20000, 44100, 1};
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++)
        round_trip(rates[i], 121265);
    static const char *const ir[] = {"X105_DE_time", "X105_FE_time", "X105_BA_time"};
    cwru("IR007_0", ir, 3, "X105RPM");
    static const char *const nr[] = {"X097_DE_time", "X097_FE_time"};
    cwru("normal_0", nr, 2, "X097RPM");
    uff_fixtures();
    mat_versions();
    apply_checks();
    separators();
    foreign_wav();
    test_import_bad();
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", import_tmp);
    if (system(cmd) != 0)
        check_true(0, "import: scratch directory removed");
}
