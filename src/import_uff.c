/* import_uff.c - universal file format (UFF/UNV) dataset 58, "function at
 * nodal DOF", ASCII and binary 58b (import.h).
 *
 * The definition (SDRC, as published by the University of Cincinnati's
 * SDRL and followed by pyuff): a dataset is framed by lines "    -1"; its
 * first line is "    58" (or "    58b" followed by byte order, floating
 * point format, the number of ASCII lines and the number of data bytes);
 * then five ID lines, record 6 (function type I5 ..., response node and
 * direction), record 7 (3I10,3E13.5: ordinate data type, number of points,
 * abscissa spacing, abscissa minimum, increment, z value), records 8-11
 * (I10,3I5,2(1X,20A1): abscissa, ordinate, denominator and z axes, each
 * with an axis label and a units label), then the values (ASCII: 6E13.5
 * single, 4E20.12 double; binary: the bytes).  A time response (function
 * type 1) with even abscissa and real data becomes a column; fs is the
 * rate whose period agrees with the printed increment to its precision
 * (import_grid_rate), the unit is the ordinate's units label.  Other
 * datasets are skipped; other 58 records are named in info->unused. */
#define _POSIX_C_SOURCE 200809L
#include "import.h"
#include "strutil.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct text {
    const char *p;
    size_t len, pos;
} text;

/* The next line (without its end) into out; 0 at the end of the text. */
static int next_line(text *t, char *out, size_t size)
{
    if (t->pos >= t->len)
        return 0;
    size_t start = t->pos;
    while (t->pos < t->len && t->p[t->pos] != '\n')
        t->pos++;
    size_t n = t->pos - start;
    if (t->pos < t->len)
        t->pos++;
    if (n && t->p[start + n - 1] == '\r')
        n--;
    if (n >= size)
        n = size - 1;
    memcpy(out, t->p + start, n);
    out[n] = 0;
    return 1;
}

static int is_delimiter(const char *l)
{
    while (*l == ' ')
        l++;
    return l[0] == '-' && l[1] == '1' && (l[2] == 0 || isspace((unsigned char)l[2]));
}

/* columns [start, start + width) of a fixed-format line, trimmed */
static void field(const char *l, size_t start, size_t width, char *out, size_t size)
{
    size_t n = strlen(l);
    out[0] = 0;
    if (start >= n)
        return;
    if (start + width > n)
        width = n - start;
    while (width && l[start] == ' ')
        start++, width--;
    while (width && isspace((unsigned char)l[start + width - 1]))
        width--;
    if (width >= size)
        width = size - 1;
    memcpy(out, l + start, width);
    out[width] = 0;
}

static long field_long(const char *l, size_t start, size_t width)
{
    char f[32];
    field(l, start, width, f, sizeof f);
    return strtol(f, NULL, 10);
}

static double get_double(const unsigned char *b, int big)
{
    uint64_t w = 0;
    for (int i = 0; i < 8; i++)
        w |= (uint64_t)b[big ? 7 - i : i] << (8 * i);
    double v;
    memcpy(&v, &w, 8);
    return v;
}

static float get_float(const unsigned char *b, int big)
{
    uint32_t w = 0;
    for (int i = 0; i < 4; i++)
        w |= (uint32_t)b[big ? 3 - i : i] << (8 * i);
    float v;
    memcpy(&v, &w, 4);
    return v;
}

static int read_all(const char *path, char **buf, size_t *len, gs_err *e)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return gs_fail(e, "cannot read '%s': %s", path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    while (b) {
        size_t got = fread(b + n, 1, cap - n, f);
        n += got;
        if (n < cap)
            break;
        char *g = realloc(b, cap *= 2);
        if (!g)
            free(b);
        b = g;
    }
    fclose(f);
    if (!b)
        return gs_fail(e, "out of memory reading '%s'", path);
    *buf = b;
    *len = n;
    return GS_OK;
}

/* One dataset 58 whose id line is `idl`: parsed into a new column of set, or
 * named in info->unused.  t is left after its closing "-1". */
static int read58(const char *path, text *t, const char *idl, int record, gs_sigset *set, import_info *info,
                  gs_err *e)
{
    char rec[11][128];
    for (int i = 0; i < 11; i++)
        if (!next_line(t, rec[i], sizeof rec[i]))
            return gs_fail(e, "'%s': record %d (dataset 58) ends within its header", path, record);
    int binary = strlen(idl) > 6 && (idl[6] == 'b' || idl[6] == 'B');
    long order = binary ? field_long(idl, 7, 6) : 0, nbytes = binary ? field_long(idl, 31, 12) : 0;
    long ftype = field_long(rec[5], 0, 5), node = field_long(rec[5], 41, 10), dir = field_long(rec[5], 51, 4);
    long otype = field_long(rec[6], 0, 10), npts = field_long(rec[6], 10, 10), even = field_long(rec[6], 20, 10);
    char fmin[32], finc[32], unit[32], id1[96];
    field(rec[6], 30, 13, fmin, sizeof fmin);
    field(rec[6], 43, 13, finc, sizeof finc);
    field(rec[8], 47, 20, unit, sizeof unit);
    field(rec[0], 0, 80, id1, sizeof id1);
    if (!strcasecmp(unit, "NONE"))
        unit[0] = 0;
    double x0 = strtod(fmin, NULL), inc = strtod(finc, NULL);
    size_t width = otype == 2 || otype == 5 ? 4 : 8;
    size_t values = otype >= 5 ? 2 * (size_t)npts : (size_t)npts;
    if (!even)
        values *= 2;
    double *x = NULL;
    int rc = GS_OK;
    const char *why = ftype != 1                ? "not a time response"
                      : otype < 2 || otype > 6 || otype == 3 ? "an unknown ordinate data type"
                      : otype >= 5              ? "complex data"
                      : even != 1               ? "an uneven abscissa"
                      : npts < 2                ? "fewer than 2 points"
                      : !(inc > 0)              ? "no positive abscissa increment"
                                                : NULL;
    if (!why && !(x = malloc((size_t)npts * sizeof *x)))
        return gs_fail(e, "out of memory for %ld points", npts);
    if (binary) {
        if (nbytes < 0 || t->pos + (size_t)nbytes > t->len)
            rc = gs_fail(e, "'%s' is truncated: record %d (dataset 58b) says %ld bytes of data, %zu are left",
                         path, record, nbytes, t->len - t->pos);
        else if (!why && (size_t)nbytes != values * width)
            rc = gs_fail(e, "'%s': record %d (dataset 58b) holds %ld bytes of data; %ld points need %zu", path,
                         record, nbytes, npts, values * width);
        else if (!why) {
            const unsigned char *b = (const unsigned char *)t->p + t->pos;
            for (long k = 0; k < npts; k++)
                x[k] = width == 8 ? get_double(b + 8 * k, order == 2) : get_float(b + 4 * k, order == 2);
        }
        if (rc == GS_OK)
            t->pos += (size_t)nbytes;
        char l[128];
        int closed = 0;
        while (rc == GS_OK && next_line(t, l, sizeof l))
            if (is_delimiter(l)) {
                closed = 1;
                break;
            }
        if (rc == GS_OK && !closed)
            rc = gs_fail(e, "'%s' is truncated: record %d (dataset 58b) has no closing -1 line", path, record);
    } else {
        size_t got = 0;
        char l[512];
        int closed = 0;
        while (rc == GS_OK && next_line(t, l, sizeof l)) {
            if (is_delimiter(l)) {
                closed = 1;
                break;
            }
            if (why)
                continue;
            for (char *p = l;;) {
                while (isspace((unsigned char)*p))
                    p++;
                if (!*p)
                    break;
                char *end;
                double v = strtod(p, &end);
                if (end == p || !isfinite(v)) {
                    rc = gs_fail(e, "'%s': record %d (dataset 58) has '%.20s' among its values", path, record, p);
                    break;
                }
                if (got < (size_t)npts)
                    x[got] = v;
                got++;
                p = end;
            }
        }
        if (rc == GS_OK && !closed)
            rc = gs_fail(e, "'%s' is truncated: record %d (dataset 58) has no closing -1 line", path, record);
        if (rc == GS_OK && !why && got != (size_t)npts)
            rc = gs_fail(e, "'%s': record %d (dataset 58) holds %zu values; its header says %ld", path, record,
                         got, npts);
    }
    if (rc != GS_OK || why) {
        free(x);
        if (rc == GS_OK)
            import_list_add(info->unused, sizeof info->unused, "record %d (%s)", record, why);
        return rc;
    }
    char name[SIGSET_NAME_MAX];
    if (strlen(id1) < sizeof name && sigset_name_ok(id1) && strcasecmp(id1, "NONE") &&
        !sigset_find(set, id1))
        str_copy(name, id1, sizeof name);
    else
        snprintf(name, sizeof name, "rec%d", record);
    double fs = import_grid_rate(inc, import_half_ulp(finc));
    char src[160];
    snprintf(src, sizeof src, "record %d (node %ld dir %ld)", record, node, dir);
    if ((rc = sigset_add(set, name, unit, x, (size_t)npts, fs, x0, DOM_TIME, src, e)) != GS_OK)
        free(x);
    return rc;
}

int import_read_uff(const char *path, gs_sigset *set, import_info *info, gs_err *e)
{
    char *buf = NULL;
    size_t len = 0;
    if (read_all(path, &buf, &len, e) != GS_OK)
        return GS_ERR;
    text t = {buf, len, 0};
    char l[512];
    int rc = GS_OK, record = 0, datasets = 0, binary = 0;
    while (rc == GS_OK && next_line(&t, l, sizeof l)) {
        if (!is_delimiter(l)) {
            char *p = l;
            while (isspace((unsigned char)*p))
                p++;
            if (*p && !datasets)
                rc = gs_fail(e, "'%s' is not a universal file: it does not begin with a -1 line", path);
            continue;
        }
        char idl[128];
        if (!next_line(&t, idl, sizeof idl))
            break;
        datasets++;
        if (field_long(idl, 0, 6) == 58) {
            record++;
            binary |= strlen(idl) > 6 && (idl[6] == 'b' || idl[6] == 'B');
            rc = read58(path, &t, idl, record, set, info, e);
        } else {
            /* another dataset: skipped to its closing -1 (ASCII datasets only) */
            while (next_line(&t, l, sizeof l) && !is_delimiter(l))
                ;
        }
    }
    free(buf);
    if (rc == GS_OK && set->ncols == 0)
        rc = record ? gs_fail(e, "'%s' holds no time response in dataset 58 (%s)", path, info->unused)
                    : gs_fail(e, "'%s' holds no dataset 58 (a function at a nodal DOF)", path);
    if (rc == GS_OK)
        snprintf(set->format, sizeof set->format, binary ? "UFF 58b" : "UFF 58");
    return rc;
}
