/* export_fmt.c - the writers of `export signals` (export_fmt.h). */
#define _POSIX_C_SOURCE 200809L
#include "export_fmt.h"
#include "import.h"
#include "session.h"
#include "strutil.h"

#include <errno.h>
#include <math.h>
#include <matio.h>
#include <sndfile.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define EXPORT_MAGIC "gearscope"

static const char *const format_names[EXPORT_FORMATS] = {"csv", "wav", "wavf", "flac", "mat", "mat73", "uff"};
const char *const export_format_choices = "csv, wav, wavf, flac, mat, mat73 or uff";

const char *export_format_name(export_format f)
{
    return f >= 0 && f < EXPORT_FORMATS ? format_names[f] : "";
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcasecmp(s + n - m, tail);
}

int export_format_pick(const char *name, const char *path, export_format *f, gs_err *e)
{
    if (name && name[0]) {
        for (int i = 0; i < EXPORT_FORMATS; i++)
            if (!strcmp(name, format_names[i])) {
                *f = (export_format)i;
                return GS_OK;
            }
        return gs_fail(e, "format must be one of %s, got '%s'", export_format_choices, name);
    }
    *f = ends_with(path, ".wav")                           ? EXPORT_WAV
         : ends_with(path, ".flac")                        ? EXPORT_FLAC
         : ends_with(path, ".mat")                         ? EXPORT_MAT
         : ends_with(path, ".uff") || ends_with(path, ".unv") ? EXPORT_UFF
                                                           : EXPORT_CSV;
    return GS_OK;
}

/* ---- what is at the target ---------------------------------------------- */

/* 1: a gearscope export of format f; 0: something else; -1: nothing there. */
static int target_is_ours(const char *path, export_format f)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return -1;
    if (!S_ISREG(st.st_mode))
        return 0;
    switch (f) {
    case EXPORT_CSV: return file_has_magic(path, "# " EXPORT_MAGIC " ", strlen("# " EXPORT_MAGIC " ")) == 1;
    case EXPORT_WAV: case EXPORT_WAVF: case EXPORT_FLAC: {
        SF_INFO si = {0};
        SNDFILE *s = sf_open(path, SFM_READ, &si);
        if (!s)
            return 0;
        const char *c = sf_get_string(s, SF_STR_COMMENT);
        int ours = c && !strncmp(c, EXPORT_MAGIC, strlen(EXPORT_MAGIC));
        sf_close(s);
        return ours;
    }
    case EXPORT_MAT: case EXPORT_MAT73: {
        if (!file_has_magic(path, "MATLAB", 6) && !file_has_magic(path, EXPORT_MAGIC, strlen(EXPORT_MAGIC)))
            return 0;
        mat_t *m = Mat_Open(path, MAT_ACC_RDONLY);
        if (!m)
            return 0;
        const char *h = Mat_GetHeader(m);
        int ours = h && strstr(h, EXPORT_MAGIC " ") != NULL && strstr(h, " export") != NULL;
        Mat_Close(m);
        return ours;
    }
    case EXPORT_UFF: {
        FILE *u = fopen(path, "r");
        if (!u)
            return 0;
        char l[4][128] = {{0}};
        for (int i = 0; i < 4 && fgets(l[i], sizeof l[i], u); i++)
            ;
        fclose(u);
        return !strncmp(l[3], EXPORT_MAGIC, strlen(EXPORT_MAGIC));
    }
    default: return 0;
    }
}

static int check_target(const export_spec *sp, gs_err *e)
{
    file_target t;
    if (file_target_open(sp->path, &t, e) != GS_OK)
        return GS_ERR;
    if (t.kind != TARGET_STREAM && !sp->overwrite && target_is_ours(sp->path, sp->format) == 0)
        return gs_fail(e, "'%s' exists and is not a gearscope %s export: not replacing it (set overwrite on "
                       "to allow)", sp->path, format_names[sp->format]);
    return GS_OK;
}

/* A fresh name for a library to write (beside the file; in $TMPDIR for a
 * stream), renamed over or copied in at the end (session.h, file targets). */
static int temp_beside(const char *path, file_target *t, char *tmp, size_t size, gs_err *e)
{
    if (file_target_open(path, t, e) != GS_OK)
        return GS_ERR;
    int fd = file_temp_name(t, tmp, size, e);
    if (fd < 0)
        return GS_ERR;
    close(fd);
    return GS_OK;
}

static int finish(const file_target *t, const char *tmp, int rc, gs_err *e)
{
    return file_temp_commit(t, tmp, rc, e);
}

/* Every column of one length and rate (the frame formats). */
static int same_grid(const export_spec *sp, gs_err *e)
{
    for (size_t i = 1; i < sp->ncols; i++)
        if (sp->col[i].n != sp->col[0].n || sp->col[i].fs != sp->col[0].fs || sp->col[i].angle != sp->col[0].angle)
            return gs_fail(e, "%s holds signals of one length and rate: '%s' has %zu samples at %g Hz, '%s' %zu "
                           "at %g Hz (export them apart, or as uff)", format_names[sp->format], sp->col[0].name,
                           sp->col[0].n, sp->col[0].fs, sp->col[i].name, sp->col[i].n, sp->col[i].fs);
    return GS_OK;
}

/* The first provenance line without its '# ' (the comment of a sound file,
 * the header of a MAT-file). */
static void first_line(const char *prov, char *out, size_t size)
{
    const char *p = prov ? prov : "";
    while (*p == '#' || *p == ' ')
        p++;
    size_t n = strcspn(p, "\n");
    if (!*p) {
        p = EXPORT_MAGIC " " GS_VERSION " export";
        n = strlen(p);
    }
    if (n >= size)
        n = size - 1;
    memcpy(out, p, n);
    out[n] = 0;
}

/* ---- CSV ------------------------------------------------------------------ */

static int write_csv(const export_spec *sp, gs_err *e)
{
    if (same_grid(sp, e) != GS_OK)
        return GS_ERR;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return gs_fail(e, "out of memory");
    const export_col *c0 = &sp->col[0];
    fputs(sp->provenance ? sp->provenance : "# " EXPORT_MAGIC " " GS_VERSION " export\n", f);
    /* the rate exactly: the time column is printed to 9 digits only */
    if (c0->fs > 0 && c0->angle)
        fprintf(f, "# samples per revolution = %.17g\n", c0->fs);
    else if (c0->fs > 0)
        fprintf(f, "# fs = %.17g Hz\n", c0->fs);
    int tcol = c0->fs > 0;
    if (tcol)
        fprintf(f, c0->angle ? "rev [rev]" : "t [s]");
    for (size_t i = 0; i < sp->ncols; i++)
        fprintf(f, "%s%s [%s]", i || tcol ? "," : "", sp->col[i].name, sp->col[i].unit ? sp->col[i].unit : "");
    fprintf(f, "\n");
    for (size_t k = 0; k < c0->n; k++) {
        if (tcol)
            fprintf(f, "%.9g", c0->t0 + (double)k / c0->fs);
        for (size_t i = 0; i < sp->ncols; i++)
            fprintf(f, "%s%.9g", i || tcol ? "," : "", sp->col[i].x[k]);
        fprintf(f, "\n");
    }
    if (fclose(f) != 0) {
        free(text);
        return gs_fail(e, "out of memory");
    }
    int rc = file_write_atomic(sp->path, text, len, e);
    free(text);
    return rc;
}

/* ---- WAV, FLAC -------------------------------------------------------------- */

static int write_snd(const export_spec *sp, double *fullscale, gs_err *e)
{
    if (same_grid(sp, e) != GS_OK)
        return GS_ERR;
    const export_col *c0 = &sp->col[0];
    const char *fmt = format_names[sp->format];
    if (!(c0->fs >= 1) || c0->fs != floor(c0->fs) || c0->fs > 2147483647.0)
        return gs_fail(e, "%s stores a whole number of samples per second; fs = %.9g Hz cannot be written "
                       "(export as csv, mat or uff)", fmt, c0->fs);
    if (sp->format == EXPORT_FLAC && (c0->fs > 655350 || sp->ncols > 8))
        return gs_fail(e, "flac holds at most 8 channels at up to 655350 Hz; this is %zu at %.9g Hz", sp->ncols,
                       c0->fs);
    int pcm = sp->format != EXPORT_WAVF;
    /* 24-bit PCM holds |x| <= 1: the samples are divided by a full scale,
     * the largest |x| (times 2^23/(2^23-1), so that it maps to the largest
     * code and reads back, divided by 2^23 as libsndfile normalises, as
     * itself), written in the file's comment */
    double peak = 0;
    for (size_t i = 0; i < sp->ncols; i++)
        for (size_t k = 0; k < c0->n; k++) {
            if (!isfinite(sp->col[i].x[k]))
                return gs_fail(e, "%s cannot hold '%s' sample %zu, %g", fmt, sp->col[i].name, k + 1,
                               sp->col[i].x[k]);
            if (fabs(sp->col[i].x[k]) > peak)
                peak = fabs(sp->col[i].x[k]);
        }
    double fsc = pcm ? (peak > 0 ? peak : 1) * (8388608.0 / 8388607.0) : 1;
    /* the first provenance line is "gearscope VERSION export", short and
     * fixed; the names and units are as many as the signals: sized from them */
    char line[256];
    first_line(sp->provenance, line, sizeof line);
    char *comment = NULL;
    size_t clen = 0;
    FILE *cf = open_memstream(&comment, &clen);
    if (!cf)
        return gs_fail(e, "out of memory");
    fprintf(cf, "%s; full scale = %.17g; names = ", line, fsc);
    for (size_t i = 0; i < sp->ncols; i++)
        fprintf(cf, "%s%s", i ? "," : "", sp->col[i].name);
    fprintf(cf, "; units = ");
    for (size_t i = 0; i < sp->ncols; i++)
        fprintf(cf, "%s%s", i ? "," : "", sp->col[i].unit ? sp->col[i].unit : "");
    if (fclose(cf) != 0) {
        free(comment);
        return gs_fail(e, "out of memory");
    }
    char tmp[PATH_MAX + 32];
    file_target t;
    if (temp_beside(sp->path, &t, tmp, sizeof tmp, e) != GS_OK) {
        free(comment);
        return GS_ERR;
    }
    SF_INFO si = {0};
    si.samplerate = (int)c0->fs;
    si.channels = (int)sp->ncols;
    si.format = sp->format == EXPORT_FLAC ? SF_FORMAT_FLAC | SF_FORMAT_PCM_24
                : pcm ? SF_FORMAT_WAV | SF_FORMAT_PCM_24 : SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    SNDFILE *s = sf_open(tmp, SFM_WRITE, &si);
    if (!s) {
        free(comment);
        return finish(&t, tmp, gs_fail(e, "cannot write '%s' as %s: %s", sp->path, fmt, sf_strerror(NULL)), e);
    }
    int rc = GS_OK;
    if (sf_set_string(s, SF_STR_COMMENT, comment) != 0 || sf_set_string(s, SF_STR_SOFTWARE, line) != 0)
        rc = gs_fail(e, "cannot write '%s' as %s: its comment is refused (%s)", sp->path, fmt, sf_strerror(s));
    free(comment);      /* sf_set_string keeps its own copy */
    size_t ch = sp->ncols, block = 4096;
    int *qi = pcm ? malloc(block * ch * sizeof *qi) : NULL;
    double *qd = pcm ? NULL : malloc(block * ch * sizeof *qd);
    if (rc == GS_OK && !qi && !qd)
        rc = gs_fail(e, "out of memory");
    for (size_t k0 = 0; rc == GS_OK && k0 < c0->n; k0 += block) {
        size_t m = c0->n - k0 < block ? c0->n - k0 : block;
        for (size_t k = 0; k < m; k++)
            for (size_t i = 0; i < ch; i++) {
                double x = sp->col[i].x[k0 + k];
                if (pcm) {
                    double q = nearbyint(x / fsc * 8388608.0);
                    q = q > 8388607 ? 8388607 : q < -8388608 ? -8388608 : q;
                    /* sf_write_int takes 32-bit full scale: the 24-bit code in the top bits */
                    qi[k * ch + i] = (int)q * 256;
                } else
                    qd[k * ch + i] = x;
            }
        sf_count_t w = pcm ? sf_writef_int(s, qi, (sf_count_t)m) : sf_writef_double(s, qd, (sf_count_t)m);
        if (w != (sf_count_t)m)
            rc = gs_fail(e, "cannot write '%s': %s", sp->path, sf_strerror(s));
    }
    free(qi);
    free(qd);
    if (sf_close(s) != 0 && rc == GS_OK)
        rc = gs_fail(e, "cannot write '%s': %s", sp->path, sf_strerror(NULL));
    if (fullscale)
        *fullscale = fsc;
    return finish(&t, tmp, rc, e);
}

/* ---- MAT v5, v7.3 ----------------------------------------------------------- */

static int write_mat(const export_spec *sp, gs_err *e)
{
    for (size_t i = 1; i < sp->ncols; i++)
        if (sp->col[i].fs != sp->col[0].fs)
            return gs_fail(e, "mat holds one fs for all its signals: '%s' is at %g Hz, '%s' at %g Hz (export them "
                           "apart, or as uff)", sp->col[0].name, sp->col[0].fs, sp->col[i].name, sp->col[i].fs);
    for (size_t i = 0; i < sp->ncols; i++)
        if (!strcmp(sp->col[i].name, "fs"))
            return gs_fail(e, "mat: a signal named 'fs' would clash with the rate's variable fs");
    char tmp[PATH_MAX + 32], header[128];
    file_target t;
    if (temp_beside(sp->path, &t, tmp, sizeof tmp, e) != GS_OK)
        return GS_ERR;
    first_line(sp->provenance, header, 116);
    unlink(tmp);    /* matio creates the file itself (HDF5 would refuse an existing one) */
    mat_t *m = Mat_CreateVer(tmp, header, sp->format == EXPORT_MAT73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
    if (!m)
        return finish(&t, tmp, gs_fail(e, "cannot write '%s' as %s", sp->path, format_names[sp->format]), e);
    int rc = GS_OK;
    for (size_t i = 0; i < sp->ncols && rc == GS_OK; i++) {
        size_t dims[2] = {sp->col[i].n, 1};
        matvar_t *v = Mat_VarCreate(sp->col[i].name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, (void *)sp->col[i].x,
                                    MAT_F_DONT_COPY_DATA);
        if (!v || Mat_VarWrite(m, v, MAT_COMPRESSION_NONE) != 0)
            rc = gs_fail(e, "cannot write '%s' as %s: variable '%s' is refused", sp->path,
                         format_names[sp->format], sp->col[i].name);
        Mat_VarFree(v);
    }
    if (rc == GS_OK && sp->col[0].fs > 0) {
        size_t dims[2] = {1, 1};
        double fs = sp->col[0].fs;
        matvar_t *v = Mat_VarCreate("fs", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &fs, MAT_F_DONT_COPY_DATA);
        if (!v || Mat_VarWrite(m, v, MAT_COMPRESSION_NONE) != 0)
            rc = gs_fail(e, "cannot write '%s' as %s: variable 'fs' is refused", sp->path, format_names[sp->format]);
        Mat_VarFree(v);
    }
    if (Mat_Close(m) != 0 && rc == GS_OK)
        rc = gs_fail(e, "cannot write '%s' as %s", sp->path, format_names[sp->format]);
    return finish(&t, tmp, rc, e);
}

/* ---- UFF 58 ASCII ------------------------------------------------------------- */

static int write_uff(const export_spec *sp, gs_err *e)
{
    char *text = NULL, line[256];
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return gs_fail(e, "out of memory");
    first_line(sp->provenance, line, 81);
    int rc = GS_OK;
    for (size_t i = 0; i < sp->ncols && rc == GS_OK; i++) {
        const export_col *c = &sp->col[i];
        if (!(c->fs > 0)) {
            rc = gs_fail(e, "uff needs a sampling rate: '%s' has none (give one with fs= at import)", c->name);
            break;
        }
        const char *unit = c->unit && c->unit[0] ? c->unit : "NONE";
        fprintf(f, "%6d\n%6d%74s\n", -1, 58, "");
        fprintf(f, "%-80.80s\n%-80.80s\n%-80s\n%-80s\n%-80s\n", c->name, line, "NONE", "NONE", "NONE");
        /* record 6: time response, response node i+1, direction 0 (scalar) */
        fprintf(f, "%5d%10d%5d%10d %-10s%10zu%4d %-10s%10d%4d\n", 1, 0, 0, 0, "NONE", i + 1, 0, "NONE", 0, 0);
        /* record 7: real double, n points, even, t0, dt (7 digits fit the
         * E13 field: the reader finds the rate from them), z 0 */
        fprintf(f, "%10d%10zu%10d%13.5e%13.6e%13.5e\n", 4, c->n, 1, c->t0, 1 / c->fs, 0.0);
        fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 17, 0, 0, 0, "Time", "s");
        fprintf(f, "%10d%5d%5d%5d %-20.20s %-20.20s\n", 0, 0, 0, 0, c->name, unit);
        fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 0, 0, 0, 0, "NONE", "NONE");
        fprintf(f, "%10d%5d%5d%5d %-20s %-20s\n", 0, 0, 0, 0, "NONE", "NONE");
        for (size_t k = 0; k < c->n; k++) {
            if (!isfinite(c->x[k])) {
                rc = gs_fail(e, "uff cannot hold '%s' sample %zu, %g", c->name, k + 1, c->x[k]);
                break;
            }
            fprintf(f, "%20.12E%s", c->x[k], k % 4 == 3 || k + 1 == c->n ? "\n" : "");
        }
        fprintf(f, "%6d\n", -1);
    }
    if (fclose(f) != 0 && rc == GS_OK)
        rc = gs_fail(e, "out of memory");
    if (rc == GS_OK)
        rc = file_write_atomic(sp->path, text, len, e);
    free(text);
    return rc;
}

int export_write(const export_spec *sp, double *fullscale, gs_err *e)
{
    if (fullscale)
        *fullscale = 1;
    if (sp->ncols == 0)
        return gs_fail(e, "no signals to write");
    for (size_t i = 0; i < sp->ncols; i++)
        if (sp->col[i].n == 0)
            return gs_fail(e, "signal '%s' has no samples", sp->col[i].name);
    import_matio_quiet();
    for (size_t i = 0; i < sp->ncols; i++)
        if (sp->col[i].angle && sp->format != EXPORT_CSV)
            return gs_fail(e, "'%s' is sampled in angle (samples per revolution): only csv holds it",
                           sp->col[i].name);
    if (check_target(sp, e) != GS_OK)
        return GS_ERR;
    switch (sp->format) {
    case EXPORT_CSV: return write_csv(sp, e);
    case EXPORT_WAV: case EXPORT_WAVF: case EXPORT_FLAC: return write_snd(sp, fullscale, e);
    case EXPORT_MAT: case EXPORT_MAT73: return write_mat(sp, e);
    case EXPORT_UFF: return write_uff(sp, e);
    default: return gs_fail(e, "format must be one of %s", export_format_choices);
    }
}
