/* cmd_plot.c - plot KIND: the session's results as PNG pictures through
 * gnuplot (gnuplot.c drives the child process).
 *
 * Each plot renders into a temporary file beside its target and is renamed
 * over it only when gnuplot has confirmed the picture (the driver's sync
 * marker), so a failed plot leaves the old picture, and a file that is not
 * a PNG is never replaced unless overwrite is on.  Every string that comes
 * from the user or a file (paths, session and signal names, units) reaches
 * gnuplot through gp_quote, and titles and labels are set noenhanced.
 * Large data goes inline in binary; line plots are reduced to what the
 * picture can show (min/max per pixel column for signals, the maximum per
 * column for spectra), which keeps every peak and every extreme. */
#define _POSIX_C_SOURCE 200809L
#include "plot_job.h"
#include "view_ops.h"
#include "gnuplot.h"
#include "strutil.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#define PLOT_TIMEOUT 20.0       /* s: the longest a picture may take gnuplot
                                   (GEARSCOPE_PLOT_TIMEOUT overrides) */

static const opt_def plot_options[] = {
    OPT_TEXT_(plot_request, file, "file", NULL, "<outdir>/<session>-<kind>.png", "the PNG to write"),
    OPT_TEXT_(plot_request, t0, "t0", NULL, "the whole axis", "a time axis from (s)"),
    OPT_TEXT_(plot_request, t1, "t1", NULL, "the whole axis", "a time axis to (s)"),
    OPT_TEXT_(plot_request, f0, "f0", NULL, "the whole axis", "a frequency axis from (Hz)"),
    OPT_TEXT_(plot_request, f1, "f1", NULL, "the whole axis", "a frequency axis to (Hz)"),
    OPT_TEXT_(plot_request, rpm0, "rpm0", NULL, "the whole axis", "a speed axis from (rpm)"),
    OPT_TEXT_(plot_request, rpm1, "rpm1", NULL, "the whole axis", "a speed axis to (rpm)"),
    OPT_PARAM_(plot_request, db, "db", P_DB, NULL, "the view's; colour maps on", "levels in dB"),
    OPT_TEXT_(plot_request, size, "size", "1200x800", NULL, "WxH in pixels"),
    OPT_TEXT_(plot_request, signals, "signals", NULL, "the signal parameter",
              "the signals (SET.NAME): stacked by plot time, overlaid by the spectra"),
    OPT_TEXT_(plot_request, orders, "orders", NULL, "fm1, 2fm1 and fm2", "plot rpmmap: order lines, or none"),
    OPT_TEXT_(plot_request, ecc, "ecc", "0,50,100um", NULL, "plot stiffness: the eccentricities"),
    OPT_TEXT_(plot_request, rpm, "rpm", NULL, "0 to 1.5 x speed", "plot campbell: the speeds LO:HI"),
    OPT_TEXT_(plot_request, study, "study", NULL, NULL, "plot sweep: the study's directory (required)"),
    OPT_TEXT_(plot_request, x, "x", NULL, "the first parameter swept", "plot sweep: the parameter across"),
    OPT_TEXT_(plot_request, y, "y", NULL, NULL, "plot sweep: the feature up, a column of results.csv (required)"),
    OPT_END,
};

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int plot_fail(plot_job *j, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(j->e.msg, sizeof j->e.msg, fmt, ap);
    va_end(ap);
    j->own = 1;
    return GS_ERR;
}

/* ---- set-up and finish ---------------------------------------------------- */

static int parse_size(plot_job *j, const char *text)
{
    /* digits only, each checked for range before it becomes an int
     * (sscanf's %d overflowing is undefined): 200x150 .. 8000x8000 */
    long wh[2] = {0, 0};
    const char *c = text;
    int ok = 1;
    for (int i = 0; i < 2 && ok; i++) {
        char *end;
        errno = 0;
        ok = *c >= '0' && *c <= '9';
        wh[i] = ok ? strtol(c, &end, 10) : 0;
        ok = ok && !errno && *end == (i == 0 ? 'x' : '\0');
        c = ok ? end + 1 : c;
    }
    long w = wh[0], h = wh[1];
    if (!ok || w < 200 || h < 150 || w > 8000 || h > 8000)
        return cmd_fail(j->ctx, "plot %s: size takes WxH in pixels, from 200x150 to 8000x8000, got '%s'",
                        j->kind, text);
    j->width = (int)w;
    j->height = (int)h;
    return GS_OK;
}

static int png_signature(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return file_has_magic(path, (const char *)sig, sizeof sig);
}

/* gnuplot's cairo terminal says nothing when its writes fail (a full disk,
 * a file-size limit): the picture it leaves is cut short or empty.  A PNG
 * ends with its IEND chunk; without it the picture is not moved into place,
 * and the reason is said when it can be told (no space left, the limit). */
static int png_whole(const char *tmp, const char *path, gs_err *e)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    int fd = open(tmp, O_RDONLY);
    if (fd < 0)
        return gs_fail(e, "cannot read back the picture for '%s': %s", path, strerror(errno));
    struct stat st = {0};
    unsigned char head[8], tail[12];
    int whole = fstat(fd, &st) == 0 && st.st_size >= 20 && pread(fd, head, 8, 0) == 8 &&
                pread(fd, tail, 12, st.st_size - 12) == 12 && !memcmp(head, sig, 8) && !memcmp(tail, iend, 12);
    struct statvfs vfs;
    int full = fstatvfs(fd, &vfs) == 0 && vfs.f_bavail == 0;
    close(fd);
    if (whole)
        return GS_OK;
    long long size = st.st_size;
    struct rlimit rl;
    if (!full && getrlimit(RLIMIT_FSIZE, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY && (rlim_t)size >= rl.rlim_cur)
        return gs_fail(e, "cannot write '%s': %s (gnuplot's picture stops at %lld bytes, before its end)", path,
                       strerror(EFBIG), size);
    if (full)
        return gs_fail(e, "cannot write '%s': %s (gnuplot's picture stops at %lld bytes, before its end)", path,
                       strerror(ENOSPC), size);
    return gs_fail(e, "cannot write '%s': gnuplot's picture stops at %lld bytes, before its end", path, size);
}

int plot_open(plot_job *j)
{
    gs_ctx *ctx = j->ctx;
    const plot_request *rq = j->rq;
    const char *kind = j->kind;
    quantity_kind range_kind = j->range;
    gs_session *s = ctx->session;
    if (parse_size(j, rq->size.v) != GS_OK)
        return GS_ERR;
    j->db = (int)rq->db.v;
    j->db_given = rq->db.given;
    /* the range options are named by what the axis is: t0/t1 for time,
     * f0/f1 for frequency, rpm0/rpm1 for speed (the same names the
     * analysis commands use) */
    static const char *const range_names[Q_KIND_COUNT][2] = {
        [Q_TIME] = {"t0", "t1"}, [Q_FREQ] = {"f0", "f1"}, [Q_SPEED] = {"rpm0", "rpm1"}};
    const opt_text *pairs[][2] = {{&rq->t0, &rq->t1}, {&rq->f0, &rq->f1}, {&rq->rpm0, &rq->rpm1}};
    static const quantity_kind pair_kind[] = {Q_TIME, Q_FREQ, Q_SPEED};
    const char *from = NULL, *to = NULL, *file = rq->file.v;
    for (int i = 0; i < 3; i++) {
        int given = pairs[i][0]->given || pairs[i][1]->given;
        if (given && pair_kind[i] != range_kind) {
            const char *const *nm = range_names[pair_kind[i]];
            if (range_kind == Q_NONE)
                return cmd_fail(ctx, "plot %s: takes no range (%s= %s= are for a %s axis)", kind, nm[0], nm[1],
                                pair_kind[i] == Q_TIME ? "time" : pair_kind[i] == Q_FREQ ? "frequency" : "speed");
            return cmd_fail(ctx, "plot %s: its x axis is %s: give %s= and %s=, not %s=", kind,
                            range_kind == Q_TIME ? "time" : range_kind == Q_FREQ ? "frequency" : "speed",
                            range_names[range_kind][0], range_names[range_kind][1],
                            pairs[i][0]->given ? nm[0] : nm[1]);
        }
        if (given) {
            from = pairs[i][0]->v;
            to = pairs[i][1]->v;
        }
    }
    static const char *const unit_of[Q_KIND_COUNT] = {[Q_TIME] = "s", [Q_FREQ] = "Hz", [Q_SPEED] = "rpm"};
    if (from && quantity_parse(from, range_kind, unit_of[range_kind], range_names[range_kind][0], &j->from,
                               &j->e) != GS_OK)
        return cmd_fail(ctx, "plot %s: %s", kind, j->e.msg);
    if (to && quantity_parse(to, range_kind, unit_of[range_kind], range_names[range_kind][1], &j->to, &j->e) != GS_OK)
        return cmd_fail(ctx, "plot %s: %s", kind, j->e.msg);
    if (range_kind == Q_SPEED) {
        j->from *= 60 / (2 * PI);
        j->to *= 60 / (2 * PI);
    }
    if (!isnan(j->from) && !isnan(j->to) && !(j->from < j->to))
        return cmd_fail(ctx, "plot %s: %s= must be below %s=", kind, range_names[range_kind][0],
                        range_names[range_kind][1]);
    if (file) {
        if (!file[0])
            return cmd_fail(ctx, "plot %s: file= needs a path", kind);
        /* the picture is PNG data: a name that says otherwise would lie */
        size_t fl = strlen(file);
        if (fl < 4 || strcasecmp(file + fl - 4, ".png") != 0)
            return cmd_fail(ctx, "plot %s: file= must end in .png (the pictures are PNG), got '%s'", kind, file);
        str_copy(j->path, file, sizeof j->path);
    } else {
        /* the output directory is made when missing (its parent must
         * exist), and the user is told: a directory appearing unasked, at
         * the root of the filesystem perhaps, is a surprise */
        const char *dir = params_text(&s->params, P_OUTDIR);
        if (mkdir(dir, 0777) == 0)
            fprintf(ctx->out, "plot: made the directory '%s' for the pictures (outdir)\n", dir);
        else if (errno != EEXIST)
            return cmd_fail(ctx, "plot %s: cannot make the directory '%s': %s", kind, dir, strerror(errno));
        /* a picture of an imported set is named after the set; of a run set
         * other than "run", after the session and the set */
        const gs_sigset *set = j->set;
        if (!set && j->m && j->m->set[0])
            set = session_set_find_const(s, j->m->set);
        /* outdir whole (it was cut at 800 bytes: the picture went to
         * another directory); the names are as long as their buffers */
        int n;
        if (j->name_base[0])
            n = snprintf(j->path, sizeof j->path, "%s/%s-%s.png", dir, j->name_base, kind);
        else if (set && !set->from_run)
            n = snprintf(j->path, sizeof j->path, "%s/%s-%s.png", dir, set->name, kind);
        else if (set && strcmp(set->name, "run"))
            n = snprintf(j->path, sizeof j->path, "%s/%s-%s-%s.png", dir, s->name, set->name, kind);
        else
            n = snprintf(j->path, sizeof j->path, "%s/%s-%s.png", dir, s->name, kind);
        if (n < 0 || (size_t)n >= sizeof j->path)
            return cmd_fail(ctx, "plot %s: the picture's path in outdir '%.32s...' would be %d bytes, longer than "
                            "the %zu the system allows (PATH_MAX)", kind, dir, n, sizeof j->path - 1);
    }
    /* a quoted path, or the refusal that names what is not allowed */
    char q[2 * PATH_MAX + 8];
    if (gp_quote_path(q, sizeof q, j->path, &j->e) != GS_OK)
        return cmd_fail(ctx, "plot %s: file name refused: %s", kind, j->e.msg);
    {
        /* a directory that is not there: say so before gnuplot does */
        const char *slash = strrchr(j->path, '/');
        char parent[PATH_MAX];
        snprintf(parent, sizeof parent, "%.*s", slash ? (int)(slash - j->path) : 1, slash ? j->path : ".");
        struct stat st;
        if (slash && slash != j->path && (stat(parent, &st) != 0 || !S_ISDIR(st.st_mode)))
            return cmd_fail(ctx, "plot %s: cannot write '%s': there is no directory '%s'", kind, j->path, parent);
    }
    if (file_target_open(j->path, &j->target, &j->e) != GS_OK)
        return cmd_fail(ctx, "plot %s: %s", kind, j->e.msg);
    if (png_signature(j->path) == 0 && !params_int(&s->params, P_OVERWRITE))
        return cmd_fail(ctx, "plot %s: '%s' exists and is not a PNG; choose another file= or set overwrite on",
                        kind, j->path);
    /* rendered beside the file (a link's target), or in $TMPDIR for a
     * stream; registered for the signal handlers to remove */
    int fd = file_temp_name(&j->target, j->tmp, sizeof j->tmp, &j->e);
    if (fd < 0)
        return cmd_fail(ctx, "plot %s: %s", kind, j->e.msg);
    close(fd);
    gs_err ce;
    if (gp_quote_path(q, sizeof q, j->tmp, &j->e) != GS_OK) {
        file_temp_commit(&j->target, j->tmp, GS_ERR, &ce);
        return cmd_fail(ctx, "plot %s: file name refused: %s", kind, j->e.msg);
    }
    const char *program = getenv("GEARSCOPE_GNUPLOT"), *limit = getenv("GEARSCOPE_PLOT_TIMEOUT");
    double timeout = limit && atof(limit) > 0 ? atof(limit) : PLOT_TIMEOUT;
    j->started = wall_clock();
    if (gp_open(&j->gp, program && *program ? program : "gnuplot", timeout, &j->e) != GS_OK) {
        file_temp_commit(&j->target, j->tmp, GS_ERR, &ce);
        return cmd_fail(ctx, "plot: %s", j->e.msg);
    }
    if (gp_cmd(j->gp, &j->e, "set terminal pngcairo size %d,%d enhanced font 'sans,%d' linewidth 1.5\n"
               "set output %s\nset grid\nset key noenhanced\n", j->width, j->height,
               j->width >= 1000 ? 13 : 10, q) != GS_OK) {
        gp_close(j->gp);
        file_temp_commit(&j->target, j->tmp, GS_ERR, &ce);
        return cmd_fail(ctx, "plot: %s", j->e.msg);
    }
    j->opened = 1;
    j->font = j->width >= 1000 ? 13 : 10;
    return GS_OK;
}

int plot_gp(plot_job *j, const char *fmt, ...)
{
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof buf)
        return gs_fail(&j->e, "a gnuplot command of %d bytes is too long", n);
    return gp_cmd(j->gp, &j->e, "%s", buf);
}

/* s must have passed through gp_quote's rules (text from the user or a
 * file) or be our own. */
int plot_quote(plot_job *j, char *buf, size_t n, const char *s)
{
    return gp_quote(buf, n, s, &j->e);
}

int plot_set_text(plot_job *j, const char *what, const char *text)
{
    char q[1200];
    if (strcmp(what, "title"))      /* for the layout report: no box, just what it says */
        plot_label_record(j, "axis", text, 0, 0, 1, 'c', j->font, 0);
    if (plot_quote(j, q, sizeof q, text) != GS_OK)
        return GS_ERR;
    return plot_gp(j, "set %s %s noenhanced\n", what, q);
}

/* ---- layout: the plot area, labels, titles --------------------------------- */

void plot_hmargins(plot_job *j, double l, double r)
{
    /* the right margin holds a legend (at most 40 %): the left one gives way */
    if (r - l < 0.34)
        l = fmax(0.02, r - 0.34);
    j->hknown = 1;
    j->px0 = l * (j->width - 1), j->px1 = r * (j->width - 1);
}

int plot_frame(plot_job *j, double l, double r, double b, double t, double x0, double x1, double y0,
               double y1)
{
    /* a small picture keeps a third of itself for the plot: the margins
     * shrink in proportion (gnuplot refuses a canvas with no plot area) */
    plot_hmargins(j, l, r);
    l = j->px0 / (j->width - 1), r = j->px1 / (j->width - 1);
    if (t - b < 0.34) {
        double k = 0.66 / (b + 1 - t);
        b *= k, t = 1 - (1 - t) * k;
    }
    /* gnuplot's pixel of screen fraction f is f * (size - 1) */
    j->framed = 1;
    j->py0 = b * (j->height - 1), j->py1 = t * (j->height - 1);
    j->x0 = x0, j->x1 = x1, j->y0 = y0, j->y1 = y1;
    return plot_gp(j, "set lmargin at screen %.6g\nset rmargin at screen %.6g\nset bmargin at screen %.6g\n"
                   "set tmargin at screen %.6g\nset xrange [%.12g:%.12g]\nset yrange [%.12g:%.12g]\n", l, r, b, t,
                   x0, x1, y0, y1);
}

double plot_px(const plot_job *j, double x)
{
    return j->px0 + (x - j->x0) / (j->x1 - j->x0) * (j->px1 - j->px0);
}

double plot_py(const plot_job *j, double y)
{
    return j->py0 + (y - j->y0) / (j->y1 - j->y0) * (j->py1 - j->py0);
}

double plot_ydata(const plot_job *j, double py)
{
    return j->y0 + (py - j->py0) / (j->py1 - j->py0) * (j->y1 - j->y0);
}

static void text_box(double px, double py, char al, size_t n, double pt, double b[4])
{
    double w = (double)n * PLOT_CHAR_W * pt, h = PLOT_CHAR_H * pt;
    b[0] = al == 'l' ? px : al == 'r' ? px - w : px - w / 2;
    b[1] = b[0] + w;
    b[2] = py - h / 2;
    b[3] = py + h / 2;
}

int plot_label_free(const plot_job *j, double px, double py, char al, size_t n, double pt, double pad)
{
    double b[4];
    text_box(px, py, al, n, pt, b);
    if (b[0] < j->px0 + pad || b[1] > j->px1 - pad || b[2] < j->py0 + pad || b[3] > j->py1 - pad)
        return 0;
    for (int i = 0; i < j->nlabels; i++) {
        const plot_label *o = &j->labels[i];
        if (o->screen || !strcmp(o->role, "title"))
            continue;
        double c[4];
        text_box(plot_px(j, o->x), plot_py(j, o->y), o->align, strlen(o->text), o->font, c);
        if (b[0] < c[1] + pad && c[0] < b[1] + pad && b[2] < c[3] + pad && c[2] < b[3] + pad)
            return 0;
    }
    return 1;
}

void plot_label_record(plot_job *j, const char *role, const char *text, double x, double y, int screen,
                         char al, double pt, double rot)
{
    if (j->nlabels == PLOT_MAX_LABELS)
        return;
    plot_label *l = &j->labels[j->nlabels++];
    str_copy(l->text, text, sizeof l->text);
    l->x = x, l->y = y, l->screen = screen, l->align = al, l->font = pt, l->rot = rot, l->role = role;
}

int plot_label_add(plot_job *j, const char *role, const char *text, double x, double y, int screen, char al,
                   double pt, const char *extra)
{
    char q[400];
    if (plot_quote(j, q, sizeof q, text) != GS_OK)
        return GS_ERR;
    plot_label_record(j, role, text, x, y, screen, al, pt, 0);
    return plot_gp(j, "set label %d %s at %s%.12g,%s%.12g %s front font ',%.3g' noenhanced %s\n", j->nlabels + 200,
                   q, screen ? "screen " : "", x, screen ? "screen " : "", y,
                   al == 'l' ? "left" : al == 'r' ? "right" : "center", pt, extra ? extra : "");
}

int plot_title(plot_job *j, const char *text)
{
    /* the title is centred over the plot area: what fits is twice the
     * distance from that centre to the nearer edge (automatic margins:
     * about 10 cells a side) */
    double cw = PLOT_CHAR_W * j->font;
    double half = j->hknown ? fmin(0.5 * (j->px0 + j->px1), j->width - 1 - 0.5 * (j->px0 + j->px1))
                            : 0.5 * j->width - fmin(10 * cw, 0.2 * j->width);
    size_t fit = (size_t)fmax(12, 2 * half / cw - 2);
    char expr[1600] = "", line[600] = "", q[700], widest[128] = "";
    size_t longest = 0;
    const char *p = text;
    while (*p) {
        /* the longest head of p, cut after a ", " or " | ", that fits */
        size_t n = strlen(p), cut = n;
        if (n > fit) {
            /* the last " | " (between the session and the view) when it
             * leaves a fair line, else the last ", " */
            size_t bar = 0;
            cut = 0;
            for (size_t k = 1; k < n && k <= fit; k++) {
                if ((p[k] == ',' && p[k + 1] == ' ') || (p[k] == ' ' && p[k + 1] == '|'))
                    cut = k + 1;
                if (p[k] == ' ' && p[k + 1] == '|')
                    bar = k + 1;
            }
            if (bar > fit / 3)
                cut = bar;
            /* no such break: the last space that fits, else the first */
            for (size_t k = fit; !cut && k > 0; k--)
                if (p[k] == ' ')
                    cut = k;
            if (!cut)
                for (cut = fit; cut < n && p[cut] != ' '; cut++)
                    ;
        }
        size_t keep = cut;
        while (keep && p[keep - 1] == ' ')
            keep--;
        snprintf(line, sizeof line, "%.*s", (int)(keep < 590 ? keep : 590), p);
        if (plot_quote(j, q, sizeof q, line) != GS_OK)
            return GS_ERR;
        size_t used = strlen(expr);
        snprintf(expr + used, sizeof expr - used, "%s%s", used ? ".\"\\n\"." : "", q);
        if (strlen(line) > longest) {
            longest = strlen(line);
            str_copy(widest, line, sizeof widest);
        }
        p += cut;
        while (*p == ' ' || *p == '|')
            p++;
        j->title_lines++;
    }
    plot_label_record(j, "title", widest, 0, 0, 1, 'c', j->font, 0);
    plot_label_record(j, "heading", text, 0, 0, 1, 'c', j->font, 0);
    return plot_gp(j, "set title %s noenhanced\n", expr);
}

void plot_span(char *buf, size_t n, double a, double b, double fs, const char *unit)
{
    /* the span of samples a .. b stands for a .. b + 1/fs: an end is
     * shown rounded only when the rounded value is within a sample of it */
    double v[2] = {a, b};
    char t[2][32];
    for (int i = 0; i < 2; i++) {
        double r = v[i];
        char g[32];
        for (int d = 1; d <= 12; d++) {
            snprintf(g, sizeof g, "%.*g", d, v[i]);
            r = atof(g);
            if (!(fs > 0) || fabs(r - v[i]) < 0.5 / fs || (i == 1 && r > v[i] && r - v[i] < 1.0001 / fs))
                break;
        }
        snprintf(t[i], sizeof t[i], "%.12g", r);  /* 10, not %.1g's 1e+01 */
    }
    snprintf(buf, n, "%s .. %s %s", t[0], t[1], unit);
}

/* GEARSCOPE_PLOT_LAYOUT=FILE: gnuplot itself appends to FILE its plot
 * area, character cell and ranges (GPVAL_*), then every label as placed,
 * for tests/layout.exp to check the layout against gnuplot's geometry. */
static int layout_report(plot_job *j)
{
    const char *file = getenv("GEARSCOPE_PLOT_LAYOUT");
    if (!file || !*file)
        return GS_OK;
    char q[2 * PATH_MAX + 8];
    if (gp_quote_path(q, sizeof q, file, &j->e) != GS_OK)
        return GS_ERR;
    int rc = plot_gp(j, "set print %s append\nprint 'kind %s %d %d %.3g'\n"
                     "print sprintf('term %%.6g %%.6g %%.6g %%.6g %%.6g %%.6g %%.6g %%.6g', "
                     "GPVAL_TERM_XSIZE*1.0/GPVAL_TERM_SCALE, GPVAL_TERM_YSIZE*1.0/GPVAL_TERM_SCALE, "
                     "GPVAL_TERM_HCHAR*1.0/GPVAL_TERM_SCALE, GPVAL_TERM_VCHAR*1.0/GPVAL_TERM_SCALE, "
                     "GPVAL_TERM_XMIN, GPVAL_TERM_XMAX, GPVAL_TERM_YMIN, GPVAL_TERM_YMAX)\n"
                     "print sprintf('range %%.12g %%.12g %%.12g %%.12g', GPVAL_X_MIN, GPVAL_X_MAX, "
                     "GPVAL_Y_MIN, GPVAL_Y_MAX)\n", q, j->kind, j->width, j->height, j->font);
    for (int i = 0; i < j->nlabels && rc == GS_OK; i++) {
        const plot_label *l = &j->labels[i];
        char t[400];
        if (plot_quote(j, t, sizeof t, l->text) != GS_OK)
            return GS_ERR;
        rc = plot_gp(j, "print 'label %s %s %.12g %.12g %c %.3g %.3g %zu '.%s\n", l->role,
                     l->screen ? "screen" : "first", l->x, l->y, l->align, l->font, l->rot, strlen(l->text), t);
    }
    return rc == GS_OK ? plot_gp(j, "set print\n") : rc;
}

/* Wait for gnuplot's confirmation, move the picture into place. */
static int plot_end(plot_job *j, int rc)
{
    gs_ctx *ctx = j->ctx;
    if (rc == GS_OK)
        rc = layout_report(j);
    if (rc == GS_OK)
        rc = gp_sync(j->gp, &j->e);
    gp_close(j->gp);
    j->gp = NULL;
    if (rc == GS_OK)
        rc = png_whole(j->tmp, j->path, &j->e);
    gs_err ce;
    if (file_temp_commit(&j->target, j->tmp, rc, &ce) != GS_OK && rc == GS_OK) {
        j->e = ce;
        rc = GS_ERR;
    }
    if (rc != GS_OK) {
        return j->own ? cmd_fail(ctx, "%s", j->e.msg) : cmd_fail(ctx, "plot: %s", j->e.msg);
    }
    fprintf(ctx->out, "plot: %s written to %s (%dx%d, %.2f s)\n", j->kind, j->path, j->width, j->height,
            wall_clock() - j->started);
    return GS_OK;
}

int plot_send_doubles(plot_job *j, const double *v, size_t n)
{
    return gp_write(j->gp, v, n * sizeof *v, &j->e);
}

/* ---- titles -------------------------------------------------------------- */

double plot_view_fs(const gs_session *s, const view_meta *m)
{
    (void)s;
    return m->per_sample || !(m->fs > 0) ? 1 : m->fs;
}

void plot_title_head(const gs_session *s, const view_meta *m, char *buf, size_t n)
{
    const gs_sigset *set = m && m->set[0] ? session_set_find_const(s, m->set) : NULL;
    if (m && !m->from_run) {
        const char *base = strrchr(m->origin, '/');
        snprintf(buf, n, "%.60s: imported %.120s", set ? set->name : s->name, base ? base + 1 : m->origin);
        return;
    }
    const gs_params *p = set && session_params_of_set(s, set) ? session_params_of_set(s, set)
                         : session_last_run(s) ? &s->run_params : &s->params;
    char speed[64];
    if (!p->v[P_RUNUP].off)
        snprintf(speed, sizeof speed, "run-up %.0f-%.0f rpm", p->v[P_RUNUP].lo * 60 / (2 * PI),
                 p->v[P_RUNUP].hi * 60 / (2 * PI));
    else
        snprintf(speed, sizeof speed, "%.6g rpm", params_num(p, P_SPEED) * 60 / (2 * PI));
    char who[160];
    if (set && strcmp(set->name, "run"))
        snprintf(who, sizeof who, "%.100s %.40s", s->name, set->name);
    else
        snprintf(who, sizeof who, "%.100s", s->name);
    snprintf(buf, n, "%s: ecc %.6g um, %s, Tin %.6g N m", who, params_num(p, P_ECC) * 1e6, speed,
             params_num(p, P_TIN));
}

/* ---- line data, reduced to the picture ------------------------------------- */

/* min and max of each of `cols` columns over [i0, i1): the envelope a line
 * plot of many more points than pixels shows anyway. */
static size_t envelope(const double *t, const double *x, size_t i0, size_t i1, size_t cols, double *out)
{
    size_t n = i1 - i0, k = 0;
    if (n <= 2 * cols) {
        for (size_t i = i0; i < i1; i++) {
            out[2 * k] = t[i];
            out[2 * k + 1] = x[i];
            k++;
        }
        return k;
    }
    for (size_t c = 0; c < cols; c++) {
        size_t a = i0 + n * c / cols, b = i0 + n * (c + 1) / cols;
        size_t lo = a, hi = a;
        for (size_t i = a; i < b; i++) {
            if (x[i] < x[lo])
                lo = i;
            if (x[i] > x[hi])
                hi = i;
        }
        size_t first = lo < hi ? lo : hi, second = lo < hi ? hi : lo;
        out[2 * k] = t[first];
        out[2 * k + 1] = x[first];
        k++;
        out[2 * k] = t[second];
        out[2 * k + 1] = x[second];
        k++;
    }
    return k;
}

/* An explicit y range over the finite y of k (x, y) pairs, padded: gnuplot
 * warns about the empty range of a constant signal, and a warning fails
 * the plot. */
static int set_yrange_of(plot_job *j, const double *xy, size_t k)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < k; i++)
        if (isfinite(xy[2 * i + 1])) {
            lo = fmin(lo, xy[2 * i + 1]);
            hi = fmax(hi, xy[2 * i + 1]);
        }
    if (!isfinite(lo))
        lo = -1, hi = 1;
    double pad = hi > lo ? 0.05 * (hi - lo) : (lo != 0 ? 0.1 * fabs(lo) : 1);
    return plot_gp(j, "set yrange [%.12g:%.12g]\n", lo - pad, hi + pad);
}

/* ---- time -------------------------------------------------------------------- */

/* The display scale of an SI unit for values up to maxabs: an engineering
 * prefix that shows them as 0.1 .. 100 ("m" at 2e-5 is "um", 20); units
 * with no SI base in front (rpm, deg, 1) stay as they are.  Only the
 * picture is scaled: exports keep SI. */
static double unit_prefix(const char *unit, double maxabs, char *out, size_t n)
{
    static const char *const bases[] = {"m", "N", "rad", "Pa", "W", "A", "V", "J", NULL};
    size_t blen = strcspn(unit, "/ ^*");
    int si = 0;
    for (int i = 0; bases[i]; i++)
        si |= strlen(bases[i]) == blen && !strncmp(unit, bases[i], blen);
    snprintf(out, n, "%s", unit[0] ? unit : "1");
    if (!si || !(maxabs > 0) || !isfinite(maxabs))
        return 1;
    int e3 = (int)floor((log10(maxabs) + 1) / 3);
    e3 = e3 < -3 ? -3 : e3 > 1 ? 1 : e3;
    static const char *const prefix[] = {"n", "u", "m", "", "k"};
    snprintf(out, n, "%s%s", prefix[e3 + 3], unit);
    return pow(10, 3 * e3);
}

int plot_kind_time(plot_job *j)
{
    gs_session *s = j->ctx->session;
    const char *signals = j->rq->signals.v;
    if (s->nsets == 0)
        return plot_fail(j, "plot time: no signals yet: run the model (run) or import a file (import)");
    /* whole: a list cut at a fixed size would lose what is past it */
    char *list = strdup(signals ? signals : params_text(&s->params, P_SIGNAL));
    if (!list)
        return plot_fail(j, "plot time: out of memory");
    signal_view sv[8];
    int nc = 0;
    for (char *save, *tok = strtok_r(list, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (nc == 8) {
            free(list);
            return plot_fail(j, "plot time: at most 8 signals in one picture");
        }
        gs_err fe;
        if (view_find_signal(s, "plot time", tok, &sv[nc], &fe) != GS_OK) {
            free(list);
            return plot_fail(j, "%s", fe.msg);
        }
        if (nc && (sv[nc].per_sample != sv[0].per_sample || sv[nc].domain != sv[0].domain)) {
            free(list);
            return plot_fail(j, "plot time: '%s' and '%s' have different abscissas (%s and %s); plot them apart",
                             sv[0].ref, sv[nc].ref,
                             sv[0].per_sample ? "samples" : sv[0].domain == DOM_ANGLE ? "revolutions" : "time",
                             sv[nc].per_sample ? "samples" : sv[nc].domain == DOM_ANGLE ? "revolutions" : "time");
        }
        nc++;
    }
    free(list);
    if (nc == 0)
        return plot_fail(j, "plot time: signals= names none");
    /* a picture of one set is named after it */
    j->set = sv[0].set;
    for (int c = 1; c < nc; c++)
        if (sv[c].set != sv[0].set)
            j->set = NULL;
    if (plot_open(j) != GS_OK)
        return GS_ERR;
    int per_sample = sv[0].per_sample, angle = sv[0].domain == DOM_ANGLE;
    const char *xunit = per_sample ? "samples" : angle ? "rev" : "s";
    /* the x range: what was asked, else what the signals span together */
    double lo = INFINITY, hi = -INFINITY;
    for (int c = 0; c < nc; c++) {
        lo = fmin(lo, sv[c].t0);
        hi = fmax(hi, sv[c].t0 + (double)(sv[c].n - 1) / sv[c].fs);
    }
    double a = isnan(j->from) ? lo : j->from, b = isnan(j->to) ? hi : j->to;
    size_t i0[8], i1[8];
    for (int c = 0; c < nc; c++) {
        double f0 = ceil((a - sv[c].t0) * sv[c].fs - 1e-9), f1 = floor((b - sv[c].t0) * sv[c].fs + 1e-9) + 1;
        i0[c] = f0 < 0 ? 0 : f0 > (double)sv[c].n ? sv[c].n : (size_t)f0;
        i1[c] = f1 > (double)sv[c].n ? sv[c].n : f1 < 0 ? 0 : (size_t)f1;
        if (i1[c] < i0[c] + 2)
            return plot_fail(j, "plot time: t0= and t1= hold fewer than 2 samples of '%s' (%.6g .. %.6g %s)",
                             sv[c].ref, sv[c].t0, sv[c].t0 + (double)(sv[c].n - 1) / sv[c].fs, xunit);
    }
    size_t cols_px = (size_t)j->width;
    double *buf = malloc(4 * cols_px * sizeof *buf + 4 * sizeof *buf);
    double *t = NULL;
    size_t tn = 0;
    for (int c = 0; c < nc; c++)
        tn = sv[c].n > tn ? sv[c].n : tn;
    t = malloc(tn * sizeof *t);
    if (!buf || !t) {
        free(buf);
        free(t);
        return plot_fail(j, "plot time: out of memory");
    }
    char head[256], title[512];
    view_meta vm;
    memset(&vm, 0, sizeof vm);
    vm.from_run = sv[0].from_run;
    str_copy(vm.set, j->set ? j->set->name : "", sizeof vm.set);
    if (j->set && !j->set->from_run)
        str_copy(vm.origin, j->set->origin, sizeof vm.origin);
    plot_title_head(s, &vm, head, sizeof head);
    char span[96];
    plot_span(span, sizeof span, fmax(a, lo), fmin(b, hi), per_sample ? 1 : sv[0].fs, xunit);
    snprintf(title, sizeof title, "%s | %s, %s", head, angle ? "angle domain" : "time response", span);
    int rc = plot_gp(j, "set multiplot layout %d,1 margins 0.1,0.97,0.1,0.9 spacing 0,0.04\n", nc);
    for (int c = 0; c < nc && rc == GS_OK; c++) {
        char label[160], unit[64];
        const double *x = sv[c].x;
        for (size_t i = 0; i < sv[c].n; i++)
            t[i] = sv[c].t0 + (double)i / sv[c].fs;
        double maxabs = 0;
        for (size_t i = i0[c]; i < i1[c]; i++)
            if (isfinite(x[i]))
                maxabs = fmax(maxabs, fabs(x[i]));
        double scale = unit_prefix(sv[c].unit, maxabs, unit, sizeof unit);
        snprintf(label, sizeof label, "%s [%s]", j->set ? sv[c].name : sv[c].ref, unit);
        rc = plot_set_text(j, "ylabel", label);
        if (rc == GS_OK && c == 0)
            rc = plot_title(j, title);
        if (rc == GS_OK && c == nc - 1)
            rc = plot_set_text(j, "xlabel", per_sample ? "sample" : angle ? "shaft angle [rev]" : "time [s]");
        if (rc == GS_OK)
            rc = plot_gp(j, "%s\nset format y '%%.4g'\nset xrange [%.12g:%.12g]\n",
                    c < nc - 1 ? "set format x ''" : "set format x '%g'", fmax(a, lo), fmin(b, hi));
        size_t k = envelope(t, x, i0[c], i1[c], cols_px, buf);
        for (size_t i = 0; i < k; i++)
            buf[2 * i + 1] /= scale;
        if (rc == GS_OK)
            rc = set_yrange_of(j, buf, k);
        if (rc == GS_OK)
            rc = plot_gp(j, "plot '-' binary record=(%zu) format='%%float64%%float64' using 1:2 with lines lc rgb "
                    "'#1f4e99' notitle\n", k);
        if (rc == GS_OK)
            rc = plot_send_doubles(j, buf, 2 * k);
        if (rc == GS_OK)
            rc = plot_gp(j, "unset title\n");
    }
    if (rc == GS_OK)
        rc = plot_gp(j, "unset multiplot\n");
    free(buf);
    free(t);
    return rc;
}
/* ---- the command ------------------------------------------------------------------------------ */

static int do_plot(gs_ctx *ctx, int argc, lex_word *argv)
{
    char kinds[256];
    view_kinds_list(plot_kind_at, " or ", kinds, sizeof kinds);
    if (argc < 1 || argv[0].eq > 0)
        return cmd_fail(ctx, "plot needs KIND (%s)", kinds);
    const char *name = argv[0].text;
    const view_kind *k = view_kind_find(name);
    if (!k || !k->plot)
        return cmd_fail(ctx, "plot: unknown kind '%s' (%s)", name, kinds);
    plot_request rq;
    char cmdname[32];
    snprintf(cmdname, sizeof cmdname, "plot %s", k->name);
    if (opts_parse(cmdname, plot_options, argc - 1, argv + 1, &rq, &ctx->err) != GS_OK)
        return GS_ERR;
    /* options that belong to other kinds */
    for (const opt_def *o = plot_options; o->name; o++) {
        if (view_kind_takes(k, o->name) || !opts_given(o, &rq))
            continue;
        char owners[128] = "";
        const view_kind *owner;
        for (int i = 0; (owner = plot_kind_at(i)); i++)
            if (view_kind_lists(owner, o->name) && strlen(owners) + strlen(owner->name) + 8 < sizeof owners)
                snprintf(owners + strlen(owners), sizeof owners - strlen(owners), "%splot %s",
                         owners[0] ? ", " : "", owner->name);
        return cmd_fail(ctx, "plot %s: %s= applies to %s", k->name, o->name, owners);
    }
    const view_meta *m = k->meta ? k->meta(&ctx->session->views) : NULL;
    const char *needs = k->computed_by ? k->computed_by->name : k->name;
    if (m && !m->valid)
        return cmd_fail(ctx, "plot %s: nothing to plot yet (%s first)", k->name, needs);
    /* its title would name the present run's parameters: refuse */
    if (m && !view_current(ctx->session, m))
        return cmd_fail(ctx, "plot %s: the %s is of earlier signals than the present ones; compute it again "
                        "(%s)", k->name, needs, needs);
    plot_job j;
    memset(&j, 0, sizeof j);
    j.ctx = ctx;
    j.kind = k->name;
    j.rq = &rq;
    j.m = m;
    j.range = k->plot_range;
    j.from = j.to = NAN;
    int rc = k->plot(&j);
    if (!j.opened)      /* refused before gnuplot started: the message is made */
        return j.own ? cmd_fail(ctx, "%s", j.e.msg) : GS_ERR;
    return plot_end(&j, rc);
}

static const char *plot_choice(int i)
{
    const view_kind *k = plot_kind_at(i);
    return k ? k->name : NULL;
}

const command_def cmd_plot = {
    "plot", do_plot,
    "plot KIND [file=PATH] [t0= t1= | f0= f1= | rpm0= rpm1=] [db=on|off] [size=WxH] [signals=LIST] [orders=LIST|none] "
    "[ecc=LIST] [rpm=LO:HI] [study=DIR x=PARAM y=FEATURE]",
    "render a result to PNG through gnuplot",
    "KIND is time (signals=LIST, default the signal parameter, stacked, from..to\n"
    "in s), spectrum (the last spectrum, linear or dB, its labelled peaks\n"
    "annotated; from..to in Hz), stft (colour map time x frequency), waterfall\n"
    "(the stacked spectra in 3D with hidden lines; from..to in Hz), rpmmap\n"
    "(colour map rpm x frequency with the order lines of fm1, 2fm1 and fm2, or\n"
    "orders=LIST, or none; from..to in rpm), ordermap (rpm x order),\n"
    "orderspectrum, stiffness (stage 1 mesh stiffness over a pinion revolution,\n"
    "one curve per eccentricity of ecc=LIST, default 0,50,100um: the paper's\n"
    "Fig. 19) or campbell (damped natural frequencies and the excitation lines\n"
    "against rpm, rpm=LO:HI).  envelope (the last envelope spectrum, titled\n"
    "with its band, its peaks marked; f0..f1 in Hz; signals=LIST overlays),\n"
    "kurtogram (levels x frequency, colour the spectral kurtosis, linear, the\n"
    "band of highest kurtosis framed) and cepstrum (against quefrency, t0..t1\n"
    "in s, from 1 ms by default), and sweep (study=DIR's feature y= against its\n"
    "parameter x=, a line per value of the others).  Colour maps are in dB (the colour bar says re\n"
    "what, 80 dB deep) unless db=off; line plots follow the view's db.  The\n"
    "picture is pngcairo, size=1200x800 by default, titled with the session's\n"
    "key parameters, axes with units.  It goes to file=PATH, or to\n"
    "<outdir>/<session>-<kind>.png; an older picture there is replaced, a file\n"
    "that is not a PNG is not (unless overwrite is on).  gnuplot is run as a\n"
    "child process (GEARSCOPE_GNUPLOT names another program); its errors come\n"
    "back as 'plot: gnuplot said: ...'.",
    COMPLETE_FILE, 0, plot_choice, plot_options, NULL,
};
