/* import_csv.c - delimited text records (import.h).
 *
 * The separator is found on the first line that is not a comment: ';' if it
 * has one, else ',', else a tab, else runs of blanks.  Every ';' ',' or tab
 * separates two fields (so an empty field is an error, not a merged column);
 * one that ends a line is ignored, as some exporters end every row so.  The
 * first line is a header when its first field is not a number.  A column
 * named t or time (unit s or none) is the time axis: it gives the rate when
 * its steps agree with an even grid to the precision its values are printed
 * with, and is not itself a signal.  A "# fs = X Hz" comment (gearscope's
 * exports write one) gives the rate exactly. */
#define _POSIX_C_SOURCE 200809L
#include "import.h"
#include "strutil.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct csv_cols {
    size_t ncols, n, cap;
    char name[SIGSET_COLS_MAX + 1][SIGSET_NAME_MAX];
    char unit[SIGSET_COLS_MAX + 1][24];
    double *x[SIGSET_COLS_MAX + 1];
    double *h;          /* the time column's printed half-ulp per row */
    long *line;         /* the file line of each row */
    int tcol;           /* the time column, or -1 */
    int angle;          /* it is "rev [rev]": the angle axis of a TSA export */
} csv_cols;

static void cols_free(csv_cols *c)
{
    for (size_t i = 0; i < c->ncols; i++)
        free(c->x[i]);
    free(c->h);
    free(c->line);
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

static char detect_sep(const char *l)
{
    if (strchr(l, ';'))
        return ';';
    if (strchr(l, ','))
        return ',';
    if (strchr(l, '\t'))
        return '\t';
    return ' ';
}

/* Split l in place; *nf fields.  GS_ERR when there are too many. */
static int split(char *l, char sep, char **f, size_t max, size_t *nf)
{
    size_t k = 0;
    if (sep == ' ') {
        /* "de [g]": a unit in brackets belongs to the name before it */
        char *w = l;
        for (char *r = l; *r; r++) {
            if (*r == ' ' || *r == '\t') {
                char *q = r;
                while (*q == ' ' || *q == '\t')
                    q++;
                if (*q == '[') {
                    r = q - 1;
                    continue;
                }
            }
            *w++ = *r;
        }
        *w = 0;
        for (char *save, *tok = strtok_r(l, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
            if (k == max)
                return GS_ERR;
            f[k++] = tok;
        }
    } else {
        for (char *tok = l; tok;) {
            if (k == max)
                return GS_ERR;
            f[k++] = tok;
            char *s = strchr(tok, sep);
            if (s)
                *s = 0;
            tok = s ? s + 1 : NULL;
        }
        for (size_t i = 0; i < k; i++)
            f[i] = trim(f[i]);
        if (k > 1 && !*f[k - 1])
            k--;
    }
    *nf = k;
    return GS_OK;
}

static const char *sep_name(char sep)
{
    return sep == ';' ? "';'" : sep == ',' ? "','" : sep == '\t' ? "tab" : "blanks";
}

/* "ay1 [m/s^2]" -> "ay1", "m/s^2"; quotes around the field are dropped */
static void header_field(char *f, char *name, size_t nn, char *unit, size_t nu)
{
    f = trim(f);
    size_t n = strlen(f);
    if (n >= 2 && f[0] == '"' && f[n - 1] == '"') {
        f[n - 1] = 0;
        f = trim(f + 1);
    }
    unit[0] = 0;
    char *br = strchr(f, '[');
    if (br) {
        char *end = strchr(br, ']');
        if (end)
            *end = 0;
        str_copy(unit, trim(br + 1), nu);
        *br = 0;
    }
    snprintf(name, nn, "%s", trim(f));
}

static int is_number_start(const char *s)
{
    return *s == '-' || *s == '+' || *s == '.' || isdigit((unsigned char)*s);
}

static int grow(csv_cols *c, gs_err *e)
{
    size_t cap = c->cap ? 2 * c->cap : 4096;
    for (size_t i = 0; i < c->ncols; i++) {
        double *g = realloc(c->x[i], cap * sizeof *g);
        if (!g)
            return gs_fail(e, "out of memory after %zu rows", c->n);
        c->x[i] = g;
    }
    double *h = realloc(c->h, cap * sizeof *h);
    if (h)
        c->h = h;
    long *ln = realloc(c->line, cap * sizeof *ln);
    if (ln)
        c->line = ln;
    if (!h || !ln)
        return gs_fail(e, "out of memory after %zu rows", c->n);
    c->cap = cap;
    return GS_OK;
}

/* The time column's rate: fs_given (a "# fs" line) or the grid's, checked
 * against every row to its printed precision. */
static int time_rate(const char *path, csv_cols *c, double fs_given, double *fs, gs_err *e)
{
    const double *t = c->x[c->tcol];
    const char *nm = c->name[c->tcol];
    for (size_t k = 1; k < c->n; k++) {
        if (t[k] == t[k - 1])
            return gs_fail(e, "%s:%ld: the time column '%s' does not advance (rows at lines %ld and %ld are "
                           "both at %.9g s)", path, c->line[k], nm, c->line[k - 1], c->line[k], t[k]);
        if (t[k] < t[k - 1])
            return gs_fail(e, "%s:%ld: the time column '%s' goes back from %.9g s to %.9g s", path,
                           c->line[k], nm, t[k - 1], t[k]);
    }
    size_t n = c->n;
    double span = t[n - 1] - t[0];
    double rate = fs_given > 0 ? fs_given
                               : import_grid_rate(span / (double)(n - 1), (c->h[0] + c->h[n - 1]) / (double)(n - 1));
    if (!(rate > 0))
        return gs_fail(e, "'%s': the time column '%s' is too coarsely printed to give a rate", path, nm);
    for (size_t k = 0; k < n; k++) {
        double grid = t[0] + (double)k / rate;
        double tol = c->h[k] + c->h[0] + 4e-16 * fabs(t[k]);
        if (fabs(t[k] - grid) > tol)
            return gs_fail(e, "%s:%ld: the time column '%s' is not evenly sampled: %.9g s is %.3g s from "
                           "the even grid of %.9g Hz, more than its printed precision (%.3g s)", path,
                           c->line[k], nm, t[k], t[k] - grid, rate, tol);
    }
    *fs = rate;
    return GS_OK;
}

int import_read_csv(const char *path, gs_sigset *set, import_info *info, gs_err *e)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return gs_fail(e, "cannot read '%s': %s", path, strerror(errno));
    csv_cols *c = calloc(1, sizeof *c);
    if (!c) {
        fclose(f);
        return gs_fail(e, "out of memory");
    }
    c->tcol = -1;
    char *buf = NULL;
    size_t bufcap = 0;
    long lineno = 0, header_line = 0;
    double fs_given = 0;
    int rc = GS_OK, have_first = 0;
    char sep = ',';
    char *fld[SIGSET_COLS_MAX + 2];
    while (rc == GS_OK && getline(&buf, &bufcap, f) >= 0) {
        lineno++;
        char *l = trim(buf);
        if (!*l)
            continue;
        if (l[0] == '#') {
            double v;
            if (!have_first && sscanf(l, "# fs = %lf", &v) == 1 && v > 0 && isfinite(v))
                fs_given = v;
            if (!have_first && sscanf(l, "# samples per revolution = %lf", &v) == 1 && v > 0 && isfinite(v))
                fs_given = v;
            continue;
        }
        if (!have_first)
            sep = detect_sep(l);
        size_t nf;
        if (split(l, sep, fld, SIGSET_COLS_MAX + 1, &nf) != GS_OK) {
            rc = gs_fail(e, "%s:%ld: more than %d columns", path, lineno, SIGSET_COLS_MAX);
            break;
        }
        if (!have_first) {
            have_first = 1;
            int blank = 1;
            for (size_t i = 0; i < nf; i++)
                if (*fld[i])
                    blank = 0;
            if (blank) {
                rc = gs_fail(e, "%s:%ld: the first line holds only separators (%s): no names and no values",
                             path, lineno, sep_name(sep));
                break;
            }
            c->ncols = nf;
            if (!is_number_start(fld[0]) || !strncasecmp(fld[0], "nan", 3) || !strncasecmp(fld[0], "inf", 3)) {
                char *end;
                strtod(fld[0], &end);
                if (*end || end == fld[0]) {
                    header_line = lineno;
                    for (size_t i = 0; i < nf && rc == GS_OK; i++) {
                        char full[96];
                        header_field(fld[i], full, sizeof full, c->unit[i], sizeof c->unit[i]);
                        if (!sigset_name_ok(full))
                            rc = gs_fail(e, "%s:%ld: column %zu is named '%s': a name is a letter, then letters, "
                                         "digits or _, at most %d", path, lineno, i + 1, full,
                                         SIGSET_NAME_MAX - 1);
                        else
                            str_copy(c->name[i], full, sizeof c->name[i]);
                        for (size_t j = 0; j < i && rc == GS_OK; j++)
                            if (!strcmp(c->name[i], c->name[j]))
                                rc = gs_fail(e, "%s:%ld: columns %zu and %zu are both named '%s'", path, lineno,
                                             j + 1, i + 1, c->name[i]);
                    }
                    continue;
                }
            }
            for (size_t i = 0; i < nf; i++)
                snprintf(c->name[i], sizeof c->name[i], "col%zu", i + 1);
        }
        if (nf != c->ncols) {
            rc = gs_fail(e, "%s:%ld: %zu value%s where the %s has %zu", path, lineno, nf, nf == 1 ? "" : "s",
                         header_line ? "header" : "first row", c->ncols);
            break;
        }
        if (c->n == c->cap && (rc = grow(c, e)) != GS_OK)
            break;
        for (size_t i = 0; i < nf; i++) {
            const char *t = fld[i];
            char *end;
            if (!*t) {
                rc = gs_fail(e, "%s:%ld: value %zu is empty", path, lineno, i + 1);
                break;
            }
            errno = 0;
            double v = strtod(t, &end);
            if (!strncasecmp(t + (*t == '-' || *t == '+'), "nan", 3) ||
                !strncasecmp(t + (*t == '-' || *t == '+'), "inf", 3)) {
                rc = gs_fail(e, "%s:%ld: value %zu is '%s': samples must be finite numbers", path, lineno, i + 1, t);
                break;
            }
            if (*end || end == t || !is_number_start(t) || strchr(t, 'x') || strchr(t, 'X')) {
                rc = gs_fail(e, "%s:%ld: '%s' is not a number", path, lineno, t);
                break;
            }
            if (!isfinite(v)) {
                rc = gs_fail(e, "%s:%ld: value %zu is '%s', beyond the range of a double", path, lineno, i + 1, t);
                break;
            }
            c->x[i][c->n] = v;
            if ((int)i == 0)
                c->h[c->n] = 0;
        }
        if (rc != GS_OK)
            break;
        c->line[c->n] = lineno;
        /* the printed precision of a time column (found once the header is known) */
        if (header_line) {
            if (c->tcol < 0 && c->n == 0)
                for (size_t i = 0; i < c->ncols; i++)
                    if (((!strcmp(c->name[i], "t") || !strcmp(c->name[i], "time")) &&
                         (!c->unit[i][0] || !strcmp(c->unit[i], "s"))) ||
                        (!strcmp(c->name[i], "rev") && !strcmp(c->unit[i], "rev"))) {
                        c->tcol = (int)i;
                        c->angle = !strcmp(c->name[i], "rev");
                        break;
                    }
            /* a printed 0 is exact (%g prints 0 for zero alone), and the
             * first time of most records is 0 */
            if (c->tcol >= 0)
                c->h[c->n] = c->x[c->tcol][c->n] == 0 ? 0 : import_half_ulp(fld[c->tcol]);
        }
        c->n++;
    }
    free(buf);
    fclose(f);
    if (rc == GS_OK && !have_first)
        rc = gs_fail(e, "'%s' is empty (no header and no data, only comments or nothing)", path);
    else if (rc == GS_OK && c->n == 0)
        rc = gs_fail(e, "'%s' holds a header line and no data", path);
    else if (rc == GS_OK && c->n < 2)
        rc = gs_fail(e, "'%s' holds 1 row of data; a signal needs at least 2 samples", path);
    double fs = fs_given;
    if (rc == GS_OK && c->tcol >= 0 && c->ncols == 1)
        rc = gs_fail(e, "'%s' holds no signal besides its time column '%s'", path, c->name[c->tcol]);
    if (rc == GS_OK && c->tcol >= 0 && (rc = time_rate(path, c, fs_given, &fs, e)) == GS_OK)
        info->time_fs = fs;
    double t0 = c->tcol >= 0 ? c->x[c->tcol][0] : 0;
    for (size_t i = 0; rc == GS_OK && i < c->ncols; i++) {
        if ((int)i == c->tcol)
            continue;
        char src[64];
        snprintf(src, sizeof src, "column %zu", i + 1);
        if ((rc = sigset_add(set, c->name[i], c->unit[i], c->x[i], c->n, fs, t0, c->angle ? DOM_ANGLE : DOM_TIME,
                             src, e)) == GS_OK)
            c->x[i] = NULL;
    }
    if (rc == GS_OK) {
        snprintf(set->format, sizeof set->format, "CSV");
        if (sep != ',' && c->ncols > 1)
            snprintf(info->note, sizeof info->note, "separator %s", sep_name(sep));
    }
    cols_free(c);
    free(c);
    return rc;
}
