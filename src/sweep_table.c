/* sweep_table.c - a study's features side by side (sweep.h): the cases'
 * results read into one table, and sweep collect's files. */
#define _GNU_SOURCE
#include "sweep.h"
#include "sweep_int.h"
#include "strutil.h"
#include "csv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- CSV cells --------------------------------------------------------------- */

/* Split one CSV line into at most max cells (malloc'd); returns the count, -1 on error. */
static int csv_split(const char *line, char **cells, int max)
{
    int n = 0;
    const char *p = line;
    for (;;) {
        if (n == max)
            return -1;
        sweep_text c = {0};
        sweep_printf(&c, "%s", "");
        if (*p == '"') {
            p++;
            for (;;) {
                if (!*p) {
                    free(c.s);
                    return -1;
                }
                if (*p == '"' && p[1] == '"') {
                    sweep_printf(&c, "\"");
                    p += 2;
                } else if (*p == '"') {
                    p++;
                    break;
                } else {
                    sweep_printf(&c, "%c", *p++);
                }
            }
        } else {
            while (*p && *p != ',')
                sweep_printf(&c, "%c", *p++);
        }
        if (c.failed) {
            free(c.s);
            return -1;
        }
        cells[n++] = c.s;
        if (*p == ',') {
            p++;
            continue;
        }
        if (*p) {
            return -1;
        }
        return n;
    }
}

/* ---- the table ------------------------------------------------------------------- */

void sweep_table_free(sweep_table *t)
{
    for (long r = 0; r < t->nrows; r++) {
        for (int c = 0; c < t->ncols; c++)
            free(t->cell[r] ? t->cell[r][c] : NULL);
        free(t->cell[r]);
    }
    for (int c = 0; c < t->ncols; c++)
        free(t->col[c]);
    free(t->cell);
    free(t->col);
    memset(t, 0, sizeof *t);
}

double sweep_table_number(const sweep_table *t, long row, int col)
{
    if (row < 0 || row >= t->nrows || col < 0 || col >= t->ncols)
        return NAN;
    const char *s = t->cell[row][col];
    char *end;
    double v = s[0] ? strtod(s, &end) : NAN;
    return s[0] && !*end ? v : NAN;
}

int sweep_table_column(const sweep_table *t, const char *name)
{
    for (int c = 0; c < t->ncols; c++)
        if (!strcmp(t->col[c], name))
            return c;
    return -1;
}

#define TABLE_COLS_MAX 4096

static int add_col(sweep_table *t, const char *name)
{
    int c = sweep_table_column(t, name);
    if (c >= 0)
        return c;
    if (t->ncols == TABLE_COLS_MAX)
        return -1;
    if (t->ncols == t->colcap) {
        /* room for more columns: the names and every row */
        int cap = t->colcap ? 2 * t->colcap : 64;
        char **col = realloc(t->col, (size_t)cap * sizeof *col);
        if (!col)
            return -1;
        t->col = col;
        for (long r = 0; r < t->nrows; r++) {
            char **row = realloc(t->cell[r], (size_t)cap * sizeof *row);
            if (!row)
                return -1;
            memset(row + t->colcap, 0, (size_t)(cap - t->colcap) * sizeof *row);
            t->cell[r] = row;
        }
        t->colcap = cap;
    }
    t->col[t->ncols] = strdup(name);
    return t->col[t->ncols] ? t->ncols++ : -1;
}

static int set_cell(sweep_table *t, long r, int c, const char *v)
{
    char **row = t->cell[r];
    free(row[c]);
    row[c] = strdup(v);
    return row[c] ? GS_OK : GS_ERR;
}

int sweep_table_read(const sweep_study *st, sweep_table *t, gs_err *e)
{
    memset(t, 0, sizeof *t);
    t->cell = calloc((size_t)st->ncases, sizeof *t->cell);
    if (!t->cell)
        return gs_fail(e, "sweep: out of memory");
    t->nrows = st->ncases;      /* rows get room as columns come (add_col) */
    char name[256];
    add_col(t, "case");
    for (int a = 0; a < st->naxes; a++) {
        sweep_text h = {0};
        sweep_axis_header(&h, st->axis[a].id);
        add_col(t, h.s ? h.s : "?");
        free(h.s);
    }
    add_col(t, "status");
    char *cells[TABLE_COLS_MAX], *head[TABLE_COLS_MAX];
    for (long k = 1; k <= st->ncases; k++) {
        long r = k - 1;
        snprintf(name, sizeof name, "%ld", k);
        set_cell(t, r, 0, name);
        for (int a = 0; a < st->naxes; a++) {
            sweep_text v = {0};
            sweep_axis_value(&v, st->axis[a].id, st->axis[a].si[sweep_case_index(st, k, a)]);
            set_cell(t, r, 1 + a, v.s ? v.s : "");
            free(v.s);
        }
        sweep_state s = sweep_case_state(st, k);
        set_cell(t, r, 1 + st->naxes, sweep_state_names[s]);
        if (s == CASE_FAILED) {
            char msg[1024];
            sweep_case_error(st, k, msg, sizeof msg);
            int c = add_col(t, "error");
            if (c < 0 || set_cell(t, r, c, msg) != GS_OK)
                goto oom;
        }
        if (s != CASE_DONE)
            continue;
        char path[PATH_MAX + 64];
        sweep_case_path(st, k, "features.csv", path, sizeof path);
        char *f = sweep_slurp(path, 1 << 24, NULL);
        if (!f)
            continue;
        /* lines: provenance, header, values, end marker */
        char *save = NULL, *hl = NULL, *vl = NULL;
        for (char *l = strtok_r(f, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
            if (l[0] == '#')
                continue;
            if (!hl)
                hl = l;
            else if (!vl)
                vl = l;
        }
        int nh = hl ? csv_split(hl, head, TABLE_COLS_MAX) : -1;
        int nv = vl ? csv_split(vl, cells, TABLE_COLS_MAX) : (hl && !hl[0] ? 0 : -1);
        if (nh < 0 || nv != nh) {
            for (int i = 0; i < nh; i++)
                free(head[i]);
            for (int i = 0; i < nv; i++)
                free(cells[i]);
            free(f);
            sweep_table_free(t);
            return gs_fail(e, "sweep: '%s' is not a case's result (its header and values differ)", path);
        }
        for (int i = st->naxes; i < nh; i++) {      /* the parameters are the manifest's */
            int c = add_col(t, head[i]);
            if (c < 0 || set_cell(t, r, c, cells[i]) != GS_OK) {
                for (int j = 0; j < nh; j++) {
                    free(head[j]);
                    free(cells[j]);
                }
                free(f);
                goto oom;
            }
        }
        for (int i = 0; i < nh; i++) {
            free(head[i]);
            free(cells[i]);
        }
        free(f);
    }
    /* error last */
    int ec = sweep_table_column(t, "error");
    if (ec >= 0 && ec != t->ncols - 1) {
        char *nm = t->col[ec];
        memmove(&t->col[ec], &t->col[ec + 1], (size_t)(t->ncols - 1 - ec) * sizeof *t->col);
        t->col[t->ncols - 1] = nm;
        for (long r = 0; r < t->nrows; r++) {
            char *v = t->cell[r][ec];
            memmove(&t->cell[r][ec], &t->cell[r][ec + 1], (size_t)(t->ncols - 1 - ec) * sizeof **t->cell);
            t->cell[r][t->ncols - 1] = v;
        }
    }
    for (long r = 0; r < t->nrows; r++)
        for (int c = 0; c < t->ncols; c++)
            if (!t->cell[r][c] && set_cell(t, r, c, "") != GS_OK)
                goto oom;
    return GS_OK;
oom:
    sweep_table_free(t);
    return gs_fail(e, "sweep: out of memory (or more than %d columns)", TABLE_COLS_MAX);
}

int sweep_collect(const sweep_study *st, sweep_tally *t, gs_err *e)
{
    sweep_table tab;
    if (sweep_table_read(st, &tab, e) != GS_OK)
        return GS_ERR;
    memset(t, 0, sizeof *t);
    sweep_tally_files(st, t);
    sweep_text out = {0}, tm = {0};
    sweep_printf(&out, "%s%s sweep collect\n# do: %s\n# %ld cases: %ld done, %ld failed, %ld not run\n", CSV_MAGIC,
            GS_VERSION, st->do_cmds, t->total, t->done, t->failed, t->total - t->done - t->failed);
    for (int c = 0; c < tab.ncols; c++) {
        sweep_printf(&out, c ? "," : "");
        sweep_csv_cell(&out, tab.col[c]);
    }
    sweep_printf(&out, "\n");
    for (long r = 0; r < tab.nrows; r++) {
        for (int c = 0; c < tab.ncols; c++) {
            sweep_printf(&out, c ? "," : "");
            sweep_csv_cell(&out, tab.cell[r][c]);
        }
        sweep_printf(&out, "\n");
    }
    sweep_table_free(&tab);
    sweep_printf(&tm, "%s%s sweep timings\ncase,wall [s],attempts\n", CSV_MAGIC, GS_VERSION);
    for (long k = 1; k <= st->ncases; k++) {
        char path[PATH_MAX + 64];
        sweep_case_path(st, k, "time", path, sizeof path);
        char *s = sweep_slurp(path, 256, NULL);
        if (s)
            s[strcspn(s, "\n")] = '\0';
        sweep_printf(&tm, "%ld,%s,%d\n", k, s && sweep_case_state(st, k) == CASE_DONE ? s : "",
                sweep_case_attempts(st, k));
        free(s);
    }
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/results.csv", st->dir);
    if (sweep_text_commit(&out, path, e) != GS_OK) {
        free(tm.s);
        return GS_ERR;
    }
    snprintf(path, sizeof path, "%s/timings.csv", st->dir);
    return sweep_text_commit(&tm, path, e);
}
