/* cmd_plot_sweep.c - plot sweep: a feature of a study's cases against one
 * of its parameters, a line per value of the others (docs/sweep.md). */
#define _POSIX_C_SOURCE 200809L
#include "plot_job.h"
#include "sweep.h"
#include "strutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SWEEP_LINES_MAX 12

/* The column a name means: the header as written ("ay1 rms [m/s^2]"), or
 * without its unit ("ay1 rms"). */
static int column_of(const sweep_table *t, const char *name)
{
    int c = sweep_table_column(t, name);
    if (c >= 0)
        return c;
    size_t n = strlen(name);
    for (int i = 0; i < t->ncols; i++)
        if (!strncmp(t->col[i], name, n) && !strncmp(t->col[i] + n, " [", 2))
            return i;
    return -1;
}

typedef struct point {
    double x, y;
} point;

static int by_x(const void *a, const void *b)
{
    double d = ((const point *)a)->x - ((const point *)b)->x;
    return d < 0 ? -1 : d > 0;
}

int plot_kind_sweep(plot_job *j)
{
    gs_ctx *ctx = j->ctx;
    const plot_request *rq = j->rq;
    if (!rq->study.given || !rq->study.v[0])
        return cmd_fail(ctx, "plot sweep: study= is required: the study's directory (sweep out=)");
    if (!rq->y.given || !rq->y.v[0])
        return cmd_fail(ctx, "plot sweep: y= is required: a column of the study's table (sweep collect), "
                        "as in y=\"ay1 rms\"");
    sweep_study st;
    if (sweep_study_open(rq->study.v, &st, &ctx->err) != GS_OK)
        return GS_ERR;
    sweep_table t;
    if (sweep_table_read(&st, &t, &ctx->err) != GS_OK) {
        sweep_study_free(&st);
        return GS_ERR;
    }
    int rc = GS_ERR;
    point *pts = NULL;
    /* x: a swept parameter (default the first); the lines: the others' values */
    int xa = 0;
    if (rq->x.given) {
        xa = -1;
        for (int a = 0; a < st.naxes; a++)
            if (!strcmp(param_def_of(st.axis[a].id)->name, rq->x.v))
                xa = a;
        if (xa < 0) {
            char names[256] = "";
            for (int a = 0; a < st.naxes; a++)
                snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", a ? ", " : "",
                         param_def_of(st.axis[a].id)->name);
            cmd_fail(ctx, "plot sweep: x= must be a parameter the study sweeps (%s), got '%s'", names, rq->x.v);
            goto out;
        }
    }
    int yc = column_of(&t, rq->y.v);
    if (yc < 0 || yc <= st.naxes + 1) {
        cmd_fail(ctx, "plot sweep: y= must be a feature of the study's table (its header, with or without "
                 "the unit: sweep collect writes it), got '%s'", rq->y.v);
        goto out;
    }
    long groups = t.nrows / st.axis[xa].n;
    if (groups > SWEEP_LINES_MAX) {
        cmd_fail(ctx, "plot sweep: %ld lines (one per value of the other parameters) are too many to tell apart; "
                 "at most %d", groups, SWEEP_LINES_MAX);
        goto out;
    }
    pts = malloc((size_t)t.nrows * sizeof *pts);
    if (!pts) {
        cmd_fail(ctx, "plot sweep: out of memory");
        goto out;
    }
    /* each line: the cases whose other parameters equal those of its first case */
    long line_of[SWEEP_LINES_MAX], npts[SWEEP_LINES_MAX], nlines = 0, plotted = 0;
    char names[SWEEP_LINES_MAX][160];
    int *line = malloc((size_t)t.nrows * sizeof *line);
    if (!line) {
        cmd_fail(ctx, "plot sweep: out of memory");
        goto out;
    }
    for (long r = 0; r < t.nrows; r++) {
        int l = -1;
        for (long g = 0; g < nlines && l < 0; g++) {
            int same = 1;
            for (int a = 0; a < st.naxes; a++)
                if (a != xa && strcmp(t.cell[r][1 + a], t.cell[line_of[g]][1 + a]))
                    same = 0;
            if (same)
                l = (int)g;
        }
        if (l < 0) {
            l = (int)nlines++;
            line_of[l] = r;
            names[l][0] = '\0';
            for (int a = 0; a < st.naxes; a++)
                if (a != xa)
                    snprintf(names[l] + strlen(names[l]), sizeof names[l] - strlen(names[l]), "%s%s = %s%s%s",
                             names[l][0] ? ", " : "", param_def_of(st.axis[a].id)->name, t.cell[r][1 + a],
                             param_def_of(st.axis[a].id)->unit[0] ? " " : "", param_def_of(st.axis[a].id)->unit);
        }
        line[r] = l;
    }
    for (long g = 0; g < nlines; g++)
        npts[g] = 0;
    for (long r = 0; r < t.nrows; r++)
        if (isfinite(sweep_table_number(&t, r, yc)))
            npts[line[r]]++, plotted++;
    if (plotted == 0) {
        free(line);
        cmd_fail(ctx, "plot sweep: no case has a value of '%s' yet (%ld cases; sweep status %s)", t.col[yc], t.nrows,
                 st.dir);
        goto out;
    }
    const char *slash = strrchr(st.dir, '/');
    snprintf(j->name_base, sizeof j->name_base, "%.90s", slash ? slash + 1 : st.dir);
    if (plot_open(j) != GS_OK) {
        free(line);
        goto out;
    }
    char xlabel[128];
    snprintf(xlabel, sizeof xlabel, "%s", t.col[1 + xa]);
    char title[768];
    snprintf(title, sizeof title, "sweep %s: %s against %s, %ld of %ld cases (do: %.300s)", j->name_base, t.col[yc],
             param_def_of(st.axis[xa].id)->name, plotted, t.nrows, st.do_cmds);
    rc = plot_title(j, title);
    if (rc == GS_OK)
        rc = plot_set_text(j, "xlabel", xlabel);
    if (rc == GS_OK)
        rc = plot_set_text(j, "ylabel", t.col[yc]);
    static const char *const colours[] = {"#1f4e99", "#b2182b", "#1b7837", "#762a83", "#e08214", "#333333"};
    char cmd[8192] = "plot ";
    for (long g = 0; g < nlines && rc == GS_OK; g++) {
        char q[400];
        if (!npts[g])
            continue;
        if (plot_quote(j, q, sizeof q, names[g][0] ? names[g] : t.col[yc]) != GS_OK) {
            rc = GS_ERR;
            break;
        }
        size_t used = strlen(cmd);
        snprintf(cmd + used, sizeof cmd - used, "%s'-' binary record=(%ld) format='%%float64%%float64' using 1:2 "
                 "with linespoints lw 1.5 pt 7 ps 1.2 lc rgb '%s' title %s noenhanced", used > 5 ? ", " : "", npts[g],
                 colours[g % 6], q);
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "set key %s top left\nset grid\nset autoscale fix\nset offsets graph 0.04, graph 0.04, graph 0.08, graph 0.08\n%s\n",
                     nlines > 1 ? "inside" : "off", cmd);
    for (long g = 0; g < nlines && rc == GS_OK; g++) {
        long n = 0;
        for (long r = 0; r < t.nrows; r++)
            if (line[r] == g && isfinite(sweep_table_number(&t, r, yc)))
                pts[n++] = (point){sweep_table_number(&t, r, 1 + xa), sweep_table_number(&t, r, yc)};
        if (!n)
            continue;
        qsort(pts, (size_t)n, sizeof *pts, by_x);
        rc = plot_send_doubles(j, &pts[0].x, 2 * (size_t)n);
    }
    free(line);
out:
    free(pts);
    sweep_table_free(&t);
    sweep_study_free(&st);
    return rc;
}
