/* import.c - the session layer's import: measured signals from a CSV
 * file or a MATLAB level-5 MAT-file (session_ops.h).
 *
 * A sampling rate is never invented: it comes from a time column, from
 * fs=, or there is none and the analyses work per sample (frequencies in
 * cycles/sample).  The imported set replaces the previous one only when
 * the whole file was read; the file itself is only read. */
#define _POSIX_C_SOURCE 200809L
#include "session_ops.h"
#include "strutil.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct import_buf {
    size_t ncols, n, cap;
    char names[SIGSET_COLS_MAX][32];
    char units[SIGSET_COLS_MAX][24];
    double *col[SIGSET_COLS_MAX];
} import_buf;

static void buf_free(import_buf *b)
{
    for (size_t i = 0; i < b->ncols; i++)
        free(b->col[i]);
    memset(b, 0, sizeof *b);
}

static int buf_push(import_buf *b, const double *row, gs_err *e)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 4096;
        for (size_t i = 0; i < b->ncols; i++) {
            double *g = realloc(b->col[i], cap * sizeof *g);
            if (!g)
                return gs_fail(e, "out of memory after %zu rows", b->n);
            b->col[i] = g;
        }
        b->cap = cap;
    }
    for (size_t i = 0; i < b->ncols; i++)
        b->col[i][b->n] = row[i];
    b->n++;
    return GS_OK;
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = 0;
    return s;
}

/* "ay1 [m/s^2]" -> name "ay1", unit "m/s^2" */
static void split_header(char *field, char *name, size_t nn, char *unit, size_t nu)
{
    field = trim(field);
    if (field[0] == '"') {
        field++;
        size_t n = strlen(field);
        if (n && field[n - 1] == '"')
            field[n - 1] = 0;
    }
    char *br = strchr(field, '[');
    unit[0] = 0;
    if (br) {
        char *end = strchr(br, ']');
        if (end)
            *end = 0;
        str_copy(unit, trim(br + 1), nu);
        *br = 0;
    }
    str_copy(name, trim(field), nn);
}

static int valid_name(const char *s)
{
    if (!*s || strlen(s) > 31)
        return 0;
    for (; *s; s++)
        if (!isalnum((unsigned char)*s) && *s != '_' && *s != '.' && *s != '-')
            return 0;
    return 1;
}

static int read_csv(const char *path, import_buf *b, gs_err *e)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return gs_fail(e, "cannot open '%s': %s", path, strerror(errno));
    char *line = NULL;
    size_t cap = 0;
    long lineno = 0;
    int have_header = 0, rc = GS_OK;
    double row[SIGSET_COLS_MAX];
    while (getline(&line, &cap, f) >= 0) {
        lineno++;
        char *l = trim(line);
        if (!*l || l[0] == '#')
            continue;
        /* every comma separates two fields, empty ones too: "1,,2" has a
         * missing value, not two columns (strtok would merge the commas,
         * and a line of commas alone would have no field at all) */
        char *fields[SIGSET_COLS_MAX + 1] = {NULL};
        size_t nf = 0;
        for (char *tok = l; tok; nf++) {
            if (nf == SIGSET_COLS_MAX) {
                rc = gs_fail(e, "%s:%ld: more than %d columns", path, lineno, SIGSET_COLS_MAX);
                break;
            }
            fields[nf] = tok;
            char *comma = strchr(tok, ',');
            if (comma)
                *comma = '\0';
            tok = comma ? comma + 1 : NULL;
        }
        if (rc != GS_OK)
            break;
        /* a comma that ends the line ends its last field (as some exporters
         * write every row), it does not begin an empty one */
        if (nf > 1 && !*trim(fields[nf - 1]))
            nf--;
        if (!have_header) {
            have_header = 1;
            b->ncols = nf;
            char *end;
            double v = strtod(trim(fields[0]), &end);
            (void)v;
            if (*end || end == fields[0]) {         /* a header line */
                for (size_t i = 0; i < nf; i++) {
                    split_header(fields[i], b->names[i], sizeof b->names[i], b->units[i], sizeof b->units[i]);
                    if (!valid_name(b->names[i])) {
                        rc = gs_fail(e, "%s:%ld: column %zu is named '%s'; names are letters, digits, "
                                     "'_', '.' and '-', at most 31", path, lineno, i + 1, b->names[i]);
                        break;
                    }
                }
                if (rc != GS_OK)
                    break;
                continue;
            }
            for (size_t i = 0; i < nf; i++)
                snprintf(b->names[i], sizeof b->names[i], "col%zu", i + 1);
        }
        if (nf != b->ncols) {
            rc = gs_fail(e, "%s:%ld: %zu values where the first row has %zu", path, lineno, nf, b->ncols);
            break;
        }
        for (size_t i = 0; i < nf; i++) {
            char *t = trim(fields[i]), *end;
            errno = 0;
            row[i] = strtod(t, &end);
            if (!*t) {
                rc = gs_fail(e, "%s:%ld: value %zu is empty", path, lineno, i + 1);
                break;
            }
            if (*end || errno == ERANGE) {
                rc = gs_fail(e, "%s:%ld: '%s' is not a number", path, lineno, t);
                break;
            }
        }
        if (rc != GS_OK || (rc = buf_push(b, row, e)) != GS_OK)
            break;
    }
    free(line);
    fclose(f);
    if (rc == GS_OK && b->n < 2)
        rc = gs_fail(e, "'%s' holds %zu rows of data; at least 2 are needed", path, b->n);
    return rc;
}

/* ---- MAT-file level 5 (uncompressed) ------------------------------------ */

enum { MI_INT8 = 1, MI_UINT8, MI_INT16, MI_UINT16, MI_INT32, MI_UINT32, MI_SINGLE, MI_DOUBLE = 9,
       MI_INT64 = 12, MI_UINT64, MI_MATRIX, MI_COMPRESSED };

static uint32_t rd32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* A data element at p (within end): its type, data and size; *next is the
 * element after it. */
static int mat_element(const unsigned char *p, const unsigned char *end, uint32_t *type,
                       const unsigned char **data, uint32_t *size, const unsigned char **next)
{
    if (end - p < 8)
        return 0;
    uint32_t w = rd32(p);
    if (w >> 16) {          /* small element: type and size in one word */
        *type = w & 0xffff;
        *size = w >> 16;
        *data = p + 4;
        *next = p + 8;
        return *size <= 4;
    }
    *type = w;
    *size = rd32(p + 4);
    *data = p + 8;
    if ((uint64_t)(end - *data) < *size)
        return 0;
    size_t padded = (*size + 7u) & ~(size_t)7;
    *next = *data + ((uint64_t)(end - *data) < padded ? *size : padded);
    return 1;
}

static int mat_number(uint32_t type, const unsigned char *d, size_t i, double *out)
{
    switch (type) {
    case MI_INT8: *out = (int8_t)d[i]; return 1;
    case MI_UINT8: *out = d[i]; return 1;
    case MI_INT16: *out = (int16_t)(d[2 * i] | d[2 * i + 1] << 8); return 1;
    case MI_UINT16: *out = (uint16_t)(d[2 * i] | d[2 * i + 1] << 8); return 1;
    case MI_INT32: *out = (int32_t)rd32(d + 4 * i); return 1;
    case MI_UINT32: *out = rd32(d + 4 * i); return 1;
    case MI_SINGLE: {
        uint32_t w = rd32(d + 4 * i);
        float f;
        memcpy(&f, &w, 4);
        *out = f;
        return 1;
    }
    case MI_DOUBLE: {
        uint64_t w = (uint64_t)rd32(d + 8 * i) | (uint64_t)rd32(d + 8 * i + 4) << 32;
        memcpy(out, &w, 8);
        return 1;
    }
    default: return 0;
    }
}

static size_t mat_width(uint32_t type)
{
    switch (type) {
    case MI_INT8: case MI_UINT8: return 1;
    case MI_INT16: case MI_UINT16: return 2;
    case MI_INT32: case MI_UINT32: case MI_SINGLE: return 4;
    case MI_DOUBLE: return 8;
    default: return 0;
    }
}

/* scalars and empties: the variables that are not signals, listed for the
 * user (a scalar with its value). */
static int read_mat(const char *path, import_buf *b, char *scalars, size_t ns, char *empties, size_t ne,
                    gs_err *e)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return gs_fail(e, "cannot open '%s': %s", path, strerror(errno));
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = len > 128 ? malloc((size_t)len) : NULL;
    if (!buf || fread(buf, 1, (size_t)len, f) != (size_t)len) {
        fclose(f);
        free(buf);
        return gs_fail(e, "cannot read '%s' as a MAT-file", path);
    }
    fclose(f);
    int rc = GS_OK;
    if (buf[126] != 'I' || buf[127] != 'M') {
        rc = gs_fail(e, "'%s' is not a little-endian level 5 MAT-file", path);
        goto done;
    }
    scalars[0] = 0;
    const unsigned char *p = buf + 128, *end = buf + len;
    while (p < end && rc == GS_OK) {
        uint32_t type, size;
        const unsigned char *data, *next;
        if (!mat_element(p, end, &type, &data, &size, &next)) {
            rc = gs_fail(e, "'%s' is damaged at byte %ld", path, (long)(p - buf));
            break;
        }
        if (type == MI_COMPRESSED) {
            rc = gs_fail(e, "'%s' is compressed (MAT-file v7); save it with -v6 or as CSV", path);
            break;
        }
        if (type == MI_MATRIX) {
            const unsigned char *q = data, *qend = data + size, *d[4];
            uint32_t t[4], s[4];
            int ok = 1;
            for (int k = 0; k < 4 && ok; k++) {
                ok = mat_element(q, qend, &t[k], &d[k], &s[k], &q);
            }
            /* flags (class), dimensions, name, real part */
            int cls = ok && s[0] >= 4 ? (int)(rd32(d[0]) & 0xff) : 0;
            int complex = ok && s[0] >= 4 ? (rd32(d[0]) & 0x800) != 0 : 0;
            size_t rows = ok && s[1] >= 8 ? rd32(d[1]) : 0, cols = ok && s[1] >= 8 ? rd32(d[1] + 4) : 0;
            char name[64] = "";
            if (ok)
                snprintf(name, sizeof name, "%.*s", (int)(s[2] < 63 ? s[2] : 63), (const char *)d[2]);
            size_t count = rows * cols, w = ok ? mat_width(t[3]) : 0;
            if (ok && cls >= 6 && cls <= 15 && !complex && w && s[3] >= count * w && s[1] == 8) {
                if (count == 0) {
                    /* an empty variable holds no signal: say so, take nothing */
                    size_t used = strlen(empties);
                    snprintf(empties + used, ne - used, "%s%s", used ? ", " : "", name);
                } else if (count == 1) {
                    double v;
                    mat_number(t[3], d[3], 0, &v);
                    size_t used = strlen(scalars);
                    snprintf(scalars + used, ns - used, "%s%s = %.9g", used ? ", " : "", name, v);
                } else if (rows == 1 || cols == 1) {
                    if (b->ncols == SIGSET_COLS_MAX) {
                        rc = gs_fail(e, "'%s' holds more than %d vectors", path, SIGSET_COLS_MAX);
                        break;
                    }
                    if (b->ncols && count != b->n) {
                        rc = gs_fail(e, "'%s': %s has %zu samples and %s %zu; import needs equal lengths",
                                     path, name, count, b->names[0], b->n);
                        break;
                    }
                    if (!valid_name(name)) {
                        rc = gs_fail(e, "'%s': variable '%s' cannot be a signal name", path, name);
                        break;
                    }
                    double *col = malloc(count * sizeof *col);
                    if (!col) {
                        rc = gs_fail(e, "out of memory for %zu samples", count);
                        break;
                    }
                    for (size_t i = 0; i < count; i++)
                        mat_number(t[3], d[3], i, &col[i]);
                    str_copy(b->names[b->ncols], name, sizeof b->names[0]);
                    b->units[b->ncols][0] = 0;
                    b->col[b->ncols++] = col;
                    b->n = b->cap = count;
                }
            }
        }
        p = next;
    }
    if (rc == GS_OK && b->ncols == 0)
        rc = gs_fail(e, "'%s' holds no numeric vector", path);
    if (rc == GS_OK && b->n < 2)
        rc = gs_fail(e, "'%s' holds vectors of %zu sample; at least 2 are needed", path, b->n);
done:
    free(buf);
    return rc;
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcasecmp(s + n - m, tail);
}

/* as=, or the file's base name without its extension, made a set name. */
static void import_set_name(const import_request *rq, char *out, size_t n)
{
    if (rq->as && rq->as[0]) {
        str_copy(out, rq->as, n);
        return;
    }
    const char *base = strrchr(rq->file, '/');
    base = base ? base + 1 : rq->file;
    size_t k = 0;
    if (!isalpha((unsigned char)base[0]) && k + 1 < n)
        out[k++] = 's';
    for (const char *c = base; *c && *c != '.' && k + 1 < n; c++)
        out[k++] = isalnum((unsigned char)*c) ? *c : '_';
    out[k] = 0;
}

int session_import(gs_session *s, const import_request *rq, import_result *r, gs_err *e)
{
    memset(r, 0, sizeof *r);
    const char *prefix = rq->prefix ? rq->prefix : "";
    if (strlen(prefix) > 15 || (prefix[0] && !valid_name(prefix)))
        return gs_fail(e, "import: prefix must be at most 15 letters, digits, '_', '.' or '-', got '%s'",
                       prefix);
    double fs = rq->fs;
    import_buf b;
    memset(&b, 0, sizeof b);
    int mat = ends_with(rq->file, ".mat");
    gs_err re;
    if ((mat ? read_mat(rq->file, &b, r->scalars, sizeof r->scalars, r->empties, sizeof r->empties, &re) : read_csv(rq->file, &b, &re)) != GS_OK) {
        buf_free(&b);
        return gs_fail(e, "import: %s", re.msg);
    }
    /* a time column gives the rate (and is not itself a signal) */
    for (size_t i = 0; i < b.ncols; i++) {
        if (strcmp(b.names[i], "t") && strcmp(b.names[i], "time"))
            continue;
        const double *t = b.col[i];
        double dt = (t[b.n - 1] - t[0]) / (double)(b.n - 1);
        for (size_t k = 1; k < b.n; k++)
            if (!(fabs(t[k] - t[k - 1] - dt) <= 1e-6 * fabs(dt) + 1e-12 * fabs(t[k]))) {
                char name[32];
                double step = t[k] - t[k - 1];
                str_copy(name, b.names[i], sizeof name);
                buf_free(&b);
                return gs_fail(e, "import: the time column '%s' is not evenly sampled (rows %zu and %zu "
                                "are %.9g s apart, the mean step is %.9g s)", name, k, k + 1, step, dt);
            }
        double tfs = 1 / dt;
        if (rq->fs > 0 && fabs(tfs - rq->fs) > 1e-6 * rq->fs) {
            buf_free(&b);
            return gs_fail(e, "import: fs=%g Hz contradicts the file's time column (%.9g Hz)", rq->fs, tfs);
        }
        fs = tfs;
        free(b.col[i]);
        for (size_t j = i + 1; j < b.ncols; j++) {
            b.col[j - 1] = b.col[j];
            memcpy(b.names[j - 1], b.names[j], sizeof b.names[0]);
            memcpy(b.units[j - 1], b.units[j], sizeof b.units[0]);
        }
        b.ncols--;
        break;
    }
    /* columns=LIST keeps those, in that order */
    if (rq->columns) {
        import_buf k;
        memset(&k, 0, sizeof k);
        char list[512];
        str_copy(list, rq->columns, sizeof list);
        int rc = GS_OK;
        for (char *save, *tok = strtok_r(list, ",", &save); tok && rc == GS_OK; tok = strtok_r(NULL, ",", &save)) {
            size_t i;
            for (i = 0; i < b.ncols && strcmp(b.names[i], tok); i++)
                ;
            if (i == b.ncols || !b.col[i]) {
                char names[256] = "";
                for (size_t j = 0; j < b.ncols; j++)
                    if (strlen(names) + strlen(b.names[j]) + 2 < sizeof names)
                        strcat(strcat(names, j ? " " : ""), b.names[j]);
                rc = gs_fail(e, "import: '%s' has no column '%s' (it has: %s)", rq->file, tok, names);
                break;
            }
            memcpy(k.names[k.ncols], b.names[i], sizeof k.names[0]);
            memcpy(k.units[k.ncols], b.units[i], sizeof k.units[0]);
            k.col[k.ncols++] = b.col[i];
            b.col[i] = NULL;
        }
        k.n = b.n;
        buf_free(&b);
        if (rc != GS_OK) {
            buf_free(&k);
            return GS_ERR;
        }
        b = k;
    }
    if (b.ncols == 0) {
        buf_free(&b);
        return gs_fail(e, "import: '%s' holds no signal besides its time column", rq->file);
    }
    for (size_t i = 0; i < b.ncols; i++) {
        char name[48];
        snprintf(name, sizeof name, "%s%s", prefix, b.names[i]);
        if (strlen(name) > 31 || signal_find(name) >= 0) {
            buf_free(&b);
            if (signal_find(name) >= 0)
                return gs_fail(e, "import: column '%s' has the name of a run signal; give prefix= "
                                "(prefix=m_ makes it m_%s)", name, name);
            return gs_fail(e, "import: the name '%s' is longer than 31 characters", name);
        }
        str_copy(b.names[i], name, sizeof b.names[i]);
        if (rq->unit)
            str_copy(b.units[i], rq->unit, sizeof b.units[i]);
    }
    gs_sigset set;
    memset(&set, 0, sizeof set);
    import_set_name(rq, set.name, sizeof set.name);
    str_copy(set.origin, rq->file, sizeof set.origin);
    str_copy(set.format, mat ? "MAT v5" : "CSV", sizeof set.format);
    if (rq->rpm > 0) {
        set.speed = SPEED_CONST;
        set.rpm_const = rq->rpm;
        snprintf(set.speed_source, sizeof set.speed_source, "rpm=%.6g given at import", rq->rpm);
    }
    int rc = GS_OK;
    for (size_t i = 0; i < b.ncols && rc == GS_OK; i++) {
        char src[64];
        snprintf(src, sizeof src, "%s %.40s", mat ? "variable" : "column", b.names[i]);
        for (char *c = b.names[i]; *c; c++)
            if (!isalnum((unsigned char)*c) && *c != '_')
                *c = '_';
        rc = sigset_add(&set, b.names[i], b.units[i], b.col[i], b.n, fs, 0, DOM_TIME, src, e);
        if (rc == GS_OK)
            b.col[i] = NULL;
    }
    if (rc != GS_OK || session_set_insert(s, &set, e) != GS_OK) {
        char m[sizeof e->msg];
        str_copy(m, e->msg, sizeof m);
        sigset_free(&set);
        buf_free(&b);
        return gs_fail(e, "import: %s", m);
    }
    str_copy(r->set, s->sets[s->current]->name, sizeof r->set);
    r->ncols = b.ncols;
    r->n = b.n;
    r->fs = fs;
    for (size_t i = 0; i < b.ncols; i++)
        if (strlen(r->names) + strlen(b.names[i]) + 2 < sizeof r->names)
            strcat(strcat(r->names, i ? " " : ""), b.names[i]);
    return GS_OK;
}
