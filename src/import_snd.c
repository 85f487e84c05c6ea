/* import_snd.c - WAV, FLAC and the other formats libsndfile reads
 * (import.h).
 *
 * One column per channel (ch1, ch2, ...), fs from the file, the samples as
 * libsndfile's normalised doubles: integer PCM divided by 2^(bits-1), so
 * that full scale is 1; float data as stored.  The unit is "" (a sound file
 * has none) unless the file is a gearscope export, whose comment string
 * ("gearscope full scale = X; names = ...; units = ...") gives the factor
 * the writer divided by and the signals' names and units back. */
#define _POSIX_C_SOURCE 200809L
#include "import.h"
#include "strutil.h"

#include <math.h>
#include <sndfile.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *format_name(int format)
{
    switch (format & SF_FORMAT_TYPEMASK) {
    case SF_FORMAT_WAV: case SF_FORMAT_WAVEX: return "WAV";
    case SF_FORMAT_RF64: return "RF64";
    case SF_FORMAT_W64: return "W64";
    case SF_FORMAT_FLAC: return "FLAC";
    case SF_FORMAT_AIFF: return "AIFF";
    case SF_FORMAT_AU: return "AU";
    case SF_FORMAT_OGG: return "Ogg";
    case SF_FORMAT_CAF: return "CAF";
    default: return "sound file";
    }
}

static uint32_t le32(const unsigned char *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

/* a chunk's FOURCC: four printable ASCII characters (space-padded) */
static int fourcc(const unsigned char *b)
{
    for (int i = 0; i < 4; i++)
        if (b[i] < 0x20 || b[i] > 0x7e)
            return 0;
    return 1;
}

/* The chunks of [p, end) (each an id, a size and that many bytes, padded to
 * even), their sizes within it; a LIST's own chunks within the LIST. */
static uint64_t le64(const unsigned char *b)
{
    return (uint64_t)le32(b) | (uint64_t)le32(b + 4) << 32;
}

/* data_size: an RF64 file's 64-bit data size (its ds64 chunk), for a data
 * chunk whose 32-bit size is 0xffffffff; -1 in a RIFF file */
static int riff_chunks(FILE *f, const char *path, long long p, long long end, int depth, long long data_size,
                       gs_err *e)
{
    unsigned char c[12];
    while (p + 8 <= end) {
        if (fseeko(f, (off_t)p, SEEK_SET) != 0 || fread(c, 1, 8, f) != 8)
            return gs_fail(e, "'%s' is damaged: its chunk at byte %lld cannot be read", path, p);
        if (!fourcc(c))
            return gs_fail(e, "'%s' is damaged: the chunk at byte %lld has no name (four printable characters)",
                           path, p);
        long long size = le32(c + 4), body = p + 8;
        if (size == 0xffffffffLL && data_size >= 0 && !memcmp(c, "data", 4))
            size = data_size;
        if (body + size > end)
            return gs_fail(e, "'%s' is damaged: its '%.4s' chunk at byte %lld claims %lld bytes, %lld are left", path,
                           (const char *)c, p, size, end - body);
        if (!memcmp(c, "LIST", 4) && depth == 0) {
            if (size < 4 || fread(c + 8, 1, 4, f) != 4 || !fourcc(c + 8))
                return gs_fail(e, "'%s' is damaged: the LIST chunk at byte %lld has no type (four printable "
                               "characters)", path, p);
            if (riff_chunks(f, path, body + 4, body + size, 1, -1, e) != GS_OK)
                return GS_ERR;
        }
        p = body + size + (size & 1);
    }
    return GS_OK;
}

/* A RIFF (or RF64) file says how long it is; libsndfile reads what is
 * there of a shorter one, so a cut file is caught here.  Its chunks are walked too:
 * libsndfile 1.2.0 spun for minutes in a 556-byte file whose LIST held a
 * chunk without a name and of 4 GB (found by the fuzzer). */
static int riff_check(const char *path, gs_err *e)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return GS_OK;       /* libsndfile says why */
    unsigned char h[12];
    int rc = GS_OK;
    struct stat st;
    int got = fread(h, 1, 12, f) == 12 && !memcmp(h + 8, "WAVE", 4) && fstat(fileno(f), &st) == 0;
    if (got && !memcmp(h, "RIFF", 4)) {
        long long said = (long long)le32(h + 4) + 8, is = (long long)st.st_size;
        if (said > is)
            rc = gs_fail(e, "'%s' is truncated: its RIFF header says %lld bytes, the file has %lld", path, said, is);
        else
            rc = riff_chunks(f, path, 12, said, 0, -1, e);
    } else if (got && !memcmp(h, "RF64", 4)) {
        /* RF64 (EBU Tech 3306): the sizes over 4 GB in a ds64 chunk that
         * comes first: RIFF size, data size, sample count (8 bytes each) */
        unsigned char ds[8 + 24];
        long long is = (long long)st.st_size;
        if (fread(ds, 1, sizeof ds, f) != sizeof ds || memcmp(ds, "ds64", 4) || le32(ds + 4) < 24)
            rc = gs_fail(e, "'%s' is damaged: an RF64 file starts with its ds64 chunk, this one does not", path);
        else if (le64(ds + 8) > (uint64_t)is || (long long)le64(ds + 8) + 8 > is)
            rc = gs_fail(e, "'%s' is truncated: its ds64 chunk says %llu bytes, the file has %lld", path,
                         (unsigned long long)le64(ds + 8) + 8, is);
        else if (le64(ds + 16) > (uint64_t)is)
            rc = gs_fail(e, "'%s' is damaged: its ds64 chunk gives %llu bytes of data, the file has %lld", path,
                         (unsigned long long)le64(ds + 16), is);
        else
            rc = riff_chunks(f, path, 12, (long long)le64(ds + 8) + 8, 0, (long long)le64(ds + 16), e);
    }
    fclose(f);
    return rc;
}

/* "key = value" inside a "; " separated comment: the value up to ';',
 * malloc'd whole (as long as the comment), or NULL when there is none */
static char *comment_field(const char *comment, const char *key)
{
    const char *p = strstr(comment, key);
    if (!p)
        return NULL;
    p += strlen(key);
    while (*p == ' ' || *p == '=')
        p++;
    return strndup(p, strcspn(p, ";"));
}

/* the i-th comma separated item of list, or "" */
static void list_item(const char *list, size_t i, char *out, size_t size)
{
    out[0] = 0;
    for (size_t k = 0; k < i && list; k++) {
        list = strchr(list, ',');
        if (list)
            list++;
    }
    if (!list)
        return;
    size_t n = strcspn(list, ",");
    if (n >= size)
        return;     /* too long to be a name or a unit: "", never a cut one */
    memcpy(out, list, n);
    out[n] = 0;
}

int import_read_snd(const char *path, gs_sigset *set, import_info *info, gs_err *e)
{
    if (riff_check(path, e) != GS_OK)
        return GS_ERR;
    SF_INFO si;
    memset(&si, 0, sizeof si);
    SNDFILE *f = sf_open(path, SFM_READ, &si);
    if (!f)
        return gs_fail(e, "'%s' is not a sound file libsndfile reads: %s", path, sf_strerror(NULL));
    int rc = GS_OK;
    size_t ch = (size_t)si.channels, n = si.frames > 0 ? (size_t)si.frames : 0;
    if (ch > SIGSET_COLS_MAX)
        rc = gs_fail(e, "'%s' has %zu channels, more than the %d a set holds", path, ch, SIGSET_COLS_MAX);
    else if (n < 2)
        rc = gs_fail(e, "'%s' holds %zu frames; a signal needs at least 2 samples", path, n);
    /* read as the frames come, not into a buffer of the header's count: a
     * header (a FLAC's STREAMINFO) may claim any number of frames, and
     * n * ch * 8 may not even fit a size_t */
    double *inter = NULL;
    size_t cap = 0, got = 0;
    if (rc == GS_OK)
        sf_command(f, SFC_SET_NORM_DOUBLE, NULL, SF_TRUE);
    while (rc == GS_OK && got < n) {
        if (got == cap) {
            size_t want = cap ? 2 * cap : 65536;
            if (want > n)
                want = n;
            double *b = want <= SIZE_MAX / sizeof *inter / ch ? realloc(inter, want * ch * sizeof *inter) : NULL;
            if (!b) {
                rc = gs_fail(e, "out of memory for %zu frames of %zu channels", want, ch);
                break;
            }
            inter = b;
            cap = want;
        }
        sf_count_t k = sf_readf_double(f, inter + got * ch, (sf_count_t)(cap - got));
        if (k <= 0)
            break;
        got += (size_t)k;
    }
    if (rc == GS_OK && got != n)
        rc = gs_fail(e, "'%s' is truncated or damaged: %zu of its %zu frames could be read", path, got, n);
    const char *comment = sf_get_string(f, SF_STR_COMMENT);
    char *fullscale = NULL, *names = NULL, *units = NULL;
    double scale = 1;
    if (comment && !strncmp(comment, "gearscope", 9)) {
        if ((fullscale = comment_field(comment, "full scale")) != NULL)
            scale = strtod(fullscale, NULL);
        if (!(scale > 0) || !isfinite(scale))
            scale = 1;
        names = comment_field(comment, "names");
        units = comment_field(comment, "units");
        if (fullscale && fullscale[0])
            snprintf(info->note, sizeof info->note, "full scale %s from the file's comment", fullscale);
    }
    for (size_t c = 0; rc == GS_OK && c < ch; c++) {
        double *x = malloc(n * sizeof *x);
        if (!x) {
            rc = gs_fail(e, "out of memory for %zu samples", n);
            break;
        }
        for (size_t k = 0; k < n; k++)
            x[k] = inter[k * ch + c] * scale;
        char name[SIGSET_NAME_MAX], unit[24], src[64];
        list_item(names, c, name, sizeof name);
        list_item(units, c, unit, sizeof unit);
        if (!sigset_name_ok(name))
            snprintf(name, sizeof name, "ch%zu", c + 1);
        snprintf(src, sizeof src, "channel %zu", c + 1);
        if ((rc = sigset_add(set, name, unit, x, n, (double)si.samplerate, 0, DOM_TIME, src, e)) != GS_OK)
            free(x);
    }
    free(fullscale);
    free(names);
    free(units);
    free(inter);
    sf_close(f);
    if (rc == GS_OK)
        snprintf(set->format, sizeof set->format, "%s", format_name(si.format));
    return rc;
}
