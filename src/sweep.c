/* sweep.c - parameter studies (sweep.h): the axes and the study
 * directory (its manifest, sessions and job list).  One case's start,
 * result and error are in sweep_case.c, the engines in sweep_engine.c, the
 * table in sweep_table.c. */
#define _GNU_SOURCE
#include "sweep.h"
#include "sweep_int.h"
#include "session_ops.h"
#include "strutil.h"
#include "view_ops.h"
#include "csv.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

const char *const sweep_state_names[] = {"pending", "done", "failed", "running", "interrupted"};

/* ---- small helpers ------------------------------------------------------------ */

int sh_quote(const char *s, char *out, size_t n)
{
    size_t j = 0;
#define PUT(c) do { if (j + 1 >= n) return GS_ERR; out[j++] = (c); } while (0)
    PUT('\'');
    for (; *s; s++) {
        if (*s == '\'') {
            PUT('\''); PUT('\\'); PUT('\''); PUT('\'');
        } else {
            PUT(*s);
        }
    }
    PUT('\'');
#undef PUT
    out[j] = '\0';
    return GS_OK;
}

double sweep_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* A whole file into a malloc'd string (at most max bytes), NULL when it cannot be read. */
char *sweep_slurp(const char *path, size_t max, size_t *len)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0)
        return NULL;
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || (size_t)st.st_size > max) {
        close(fd);
        return NULL;
    }
    char *buf = malloc((size_t)st.st_size + 1);
    size_t got = 0;
    while (buf && got < (size_t)st.st_size) {
        ssize_t r = read(fd, buf + got, (size_t)st.st_size - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        got += (size_t)r;
    }
    close(fd);
    if (!buf)
        return NULL;
    buf[got] = '\0';
    if (len)
        *len = got;
    return buf;
}

void sweep_printf(sweep_text *t, const char *fmt, ...)
{
    if (t->failed)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = t->cap - t->len;
        int n = vsnprintf(t->s ? t->s + t->len : NULL, t->s ? room : 0, fmt, ap);
        va_end(ap);
        if (n < 0) {
            t->failed = 1;
            return;
        }
        if (t->s && (size_t)n < room) {
            t->len += (size_t)n;
            return;
        }
        size_t cap = t->cap ? t->cap * 2 : 1024;
        while (cap < t->len + (size_t)n + 1)
            cap *= 2;
        char *s = realloc(t->s, cap);
        if (!s) {
            t->failed = 1;
            return;
        }
        t->s = s;
        t->cap = cap;
    }
}

int sweep_text_commit(sweep_text *t, const char *path, gs_err *e)
{
    if (t->failed) {
        free(t->s);
        return gs_fail(e, "sweep: out of memory writing '%s'", path);
    }
    int rc = file_write_atomic(path, t->s ? t->s : "", t->len, e);
    free(t->s);
    t->s = NULL;
    return rc;
}

/* A CSV cell: as is, or in double quotes when it holds a comma, a quote or a line end. */
void sweep_csv_cell(sweep_text *t, const char *v)
{
    if (!strpbrk(v, ",\"\n\r")) {
        sweep_printf(t, "%s", v);
        return;
    }
    sweep_printf(t, "\"");
    for (; *v; v++)
        sweep_printf(t, *v == '"' ? "\"\"" : "%c", *v);
    sweep_printf(t, "\"");
}

/* ---- axes ------------------------------------------------------------------------ */

static int numeric_param(param_id id)
{
    param_type ty = param_def_of(id)->type;
    return ty == T_DBL || ty == T_INT || ty == T_AUTO;
}

/* The unit written after a value's number ("" when bare); GS_ERR when it is no number. */
static int value_unit_of(const char *v, const char **unit)
{
    double x;
    return number_split(v, &x, unit);
}

static int parse_value(param_id id, const char *v, const char *unit, double *si, gs_err *e)
{
    char buf[128];
    const char *u;
    if (value_unit_of(v, &u) == GS_OK && !*u && unit && *unit)
        snprintf(buf, sizeof buf, "%s%s", v, unit);
    else
        snprintf(buf, sizeof buf, "%s", v);
    param_value pv;
    gs_err pe;
    if (param_parse(id, buf, &pv, &pe) != GS_OK)
        return gs_fail(e, "sweep: %s", pe.msg);
    if (pv.off)
        return gs_fail(e, "sweep: %s= takes numbers, got '%s'", param_def_of(id)->name, v);
    *si = pv.num;
    return GS_OK;
}

int sweep_axis_parse(param_id id, const char *txt, sweep_axis *out, gs_err *e)
{
    const char *name = param_def_of(id)->name;
    memset(out, 0, sizeof *out);
    out->id = id;
    if (!numeric_param(id))
        return gs_fail(e, "sweep: '%s' is not a numeric parameter: a sweep varies numbers (LO:HI:N or A,B,C)",
                       name);
    if (!txt[0])
        return gs_fail(e, "sweep: %s= needs LO:HI:N or A,B,C, got ''", name);
    char buf[1024];
    if (strlen(txt) >= sizeof buf)
        return gs_fail(e, "sweep: %s= is too long (at most %zu characters)", name, sizeof buf - 1);
    str_copy(buf, txt, sizeof buf);
    char *c1 = strchr(buf, ':');
    if (c1) {
        char *c2 = strchr(c1 + 1, ':');
        if (!c2 || strchr(c2 + 1, ':') || strchr(buf, ','))
            return gs_fail(e, "sweep: %s= takes LO:HI:N (N values from LO to HI) or A,B,C, got '%s'", name, txt);
        *c1 = *c2 = '\0';
        const char *lo = buf, *hi = c1 + 1, *ns = c2 + 1;
        char *end;
        errno = 0;
        long n = strtol(ns, &end, 10);
        if (!*ns || *end || errno || n < 2 || n > SWEEP_VALUES_MAX)
            return gs_fail(e, "sweep: %s=LO:HI:N takes N a whole number from 2 to %d, got '%s'", name,
                           SWEEP_VALUES_MAX, ns);
        const char *ulo, *uhi;
        if (value_unit_of(lo, &ulo) != GS_OK || value_unit_of(hi, &uhi) != GS_OK)
            return gs_fail(e, "sweep: %s= takes LO:HI:N with numbers, got '%s'", name, txt);
        const char *unit = *uhi ? uhi : ulo;
        double a, b;
        if (parse_value(id, lo, unit, &a, e) != GS_OK || parse_value(id, hi, unit, &b, e) != GS_OK)
            return GS_ERR;
        out->si = malloc((size_t)n * sizeof *out->si);
        if (!out->si)
            return gs_fail(e, "sweep: out of memory");
        for (long i = 0; i < n; i++)
            out->si[i] = i == n - 1 ? b : a + (b - a) * (double)i / (double)(n - 1);
        out->n = (int)n;
        if (param_def_of(id)->type == T_INT)
            for (long i = 0; i < n; i++)
                if (out->si[i] != floor(out->si[i])) {
                    double bad = out->si[i];
                    free(out->si);
                    out->si = NULL;
                    return gs_fail(e, "sweep: %s is a whole number, and %s=%s gives %.9g", name, name, txt, bad);
                }
        return GS_OK;
    }
    /* A,B,C: the unit of the last value that has one applies to the bare ones */
    const char *unit = "";
    int n = 1;
    for (char *p = buf; *p; p++)
        n += *p == ',';
    if (n > SWEEP_VALUES_MAX)
        return gs_fail(e, "sweep: %s= takes at most %d values", name, SWEEP_VALUES_MAX);
    char *item[SWEEP_VALUES_MAX > 512 ? 512 : SWEEP_VALUES_MAX];
    if (n > (int)(sizeof item / sizeof item[0]))
        return gs_fail(e, "sweep: %s= lists at most %zu values (LO:HI:N for more)", name,
                       sizeof item / sizeof item[0]);
    int k = 0;
    for (char *p = buf;;) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        item[k++] = p;
        const char *u;
        if (!*p || value_unit_of(p, &u) != GS_OK)
            return gs_fail(e, "sweep: %s= takes LO:HI:N or A,B,C with numbers, got '%s'", name, txt);
        if (*u)
            unit = u;
        if (!comma)
            break;
        p = comma + 1;
    }
    out->si = malloc((size_t)n * sizeof *out->si);
    if (!out->si)
        return gs_fail(e, "sweep: out of memory");
    for (int i = 0; i < n; i++)
        if (parse_value(id, item[i], unit, &out->si[i], e) != GS_OK) {
            free(out->si);
            out->si = NULL;
            return GS_ERR;
        }
    out->n = n;
    return GS_OK;
}

void sweep_study_free(sweep_study *st)
{
    for (int i = 0; i < st->naxes; i++) {
        free(st->axis[i].si);
        st->axis[i].si = NULL;
    }
    st->naxes = 0;
}

/* The value index of axis a in case k (1-based; the first axis varies slowest). */
int sweep_case_index(const sweep_study *st, long k, int a)
{
    long r = k - 1;
    for (int i = st->naxes - 1; i > a; i--)
        r /= st->axis[i].n;
    return (int)(r % st->axis[a].n);
}

/* The display unit's factor to SI of a parameter (1 when it has none). */
static double display_factor(param_id id)
{
    const param_def *d = param_def_of(id);
    double f = 1;
    if (d->unit[0] && unit_factor(d->kind, d->unit, &f) != GS_OK)
        f = 1;
    return f;
}

void sweep_axis_header(sweep_text *t, param_id id)
{
    const param_def *d = param_def_of(id);
    if (d->unit[0])
        sweep_printf(t, "%s [%s]", d->name, d->unit);
    else
        sweep_printf(t, "%s", d->name);
}

void sweep_axis_value(sweep_text *t, param_id id, double si)
{
    sweep_printf(t, "%.9g", si / display_factor(id));
}

int sweep_case_params(const sweep_study *st, long k, const gs_params *base, gs_params *out, gs_err *e)
{
    gs_params p = *base;
    for (int a = 0; a < st->naxes; a++) {
        param_id id = st->axis[a].id;
        p.v[id].num = st->axis[a].si[sweep_case_index(st, k, a)];
        p.v[id].off = 0;
    }
    gs_err pe;
    if (params_check(&p, &pe) != GS_OK)
        return gs_fail(e, "sweep: case %ld: %s", k, pe.msg);
    *out = p;
    return GS_OK;
}

/* ---- the study file ------------------------------------------------------------ */

static void study_text(const sweep_study *st, sweep_text *t)
{
    sweep_printf(t, "%s\nversion 1\ncases %ld\n", SWEEP_STUDY_MAGIC, st->ncases);
    for (int a = 0; a < st->naxes; a++) {
        sweep_printf(t, "axis %s %d", param_def_of(st->axis[a].id)->name, st->axis[a].n);
        for (int i = 0; i < st->axis[a].n; i++)
            sweep_printf(t, " %.17g", st->axis[a].si[i]);
        sweep_printf(t, "\n");
    }
    sweep_printf(t, "indicators %s\nsignals %s\ndo %s\n# end of study\n", st->indicators,
                 st->signals[0] ? st->signals : "none", st->do_cmds);
}

void sweep_case_path(const sweep_study *st, long k, const char *file, char *buf, size_t n)
{
    if (k > 0)
        snprintf(buf, n, "%s/cases/%ld%s%s", st->dir, k, file ? "/" : "", file ? file : "");
    else
        snprintf(buf, n, "%s/%s", st->dir, file);
}

static int make_dir(const char *path, gs_err *e)
{
    if (mkdir(path, 0777) != 0 && errno != EEXIST)
        return gs_fail(e, "sweep: cannot create '%s': %s", path, strerror(errno));
    struct stat sb;
    if (stat(path, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return gs_fail(e, "sweep: '%s' is not a directory", path);
    return GS_OK;
}

static int dir_is_empty(const char *path)
{
    DIR *d = opendir(path);
    if (!d)
        return 0;
    struct dirent *de;
    int empty = 1;
    while ((de = readdir(d)))
        if (strcmp(de->d_name, ".") && strcmp(de->d_name, ".."))
            empty = 0;
    closedir(d);
    return empty;
}

int sweep_write_jobs(const sweep_study *st, const char *exe, gs_err *e)
{
    char qexe[2 * PATH_MAX + 8], qdir[2 * PATH_MAX + 8], path[PATH_MAX + 32];
    if (sh_quote(exe, qexe, sizeof qexe) != GS_OK || sh_quote(st->dir, qdir, sizeof qdir) != GS_OK)
        return gs_fail(e, "sweep: the program's or the study's path is too long");
    sweep_text jobs = {0};
    for (long k = 1; k <= st->ncases; k++)
        sweep_printf(&jobs, "%s --case %s %ld\n", qexe, qdir, k);
    snprintf(path, sizeof path, "%s/jobs.txt", st->dir);
    return sweep_text_commit(&jobs, path, e);
}

int sweep_study_write(const gs_params *base, sweep_study *st, const char *exe, int jobs, int *existing,
                      gs_err *e)
{
    *existing = 0;
    if (strchr(st->do_cmds, '\n') || strchr(st->do_cmds, '\r'))
        return gs_fail(e, "sweep: do= is one line of commands separated by ';'");
    /* the job list is read a line per case */
    if (strpbrk(st->dir, "\n\r") || strpbrk(exe, "\n\r"))
        return gs_fail(e, "sweep: the study's path and the program's must not hold a line break (the job list "
                       "is a line per case)");
    st->ncases = 1;
    for (int a = 0; a < st->naxes; a++) {
        st->ncases *= st->axis[a].n;
        if (st->ncases > SWEEP_CASES_MAX)
            return gs_fail(e, "sweep: more than %d cases: split the study", SWEEP_CASES_MAX);
    }
    /* every case's parameters, and the most samples one run holds */
    double most = 0;
    for (long k = 1; k <= st->ncases; k++) {
        gs_params p;
        if (sweep_case_params(st, k, base, &p, e) != GS_OK)
            return GS_ERR;
        double n = ceil(params_num(&p, P_DURATION) * params_num(&p, P_FS)) + 1;
        if (n > most)
            most = n;
    }
    double run_bytes = most * (double)signal_set_bytes(1);
    double maxmem = params_num(base, P_MAXMEM);
    long at_once = jobs < st->ncases ? jobs : st->ncases;
    if (run_bytes * (double)at_once > maxmem)
        return gs_fail(e, "sweep: %ld case%s at once would hold %.2f MiB of signals (%.2f MiB each), more than "
                       "maxmem %.2f MiB: lower jobs= or the runs' duration or fs, or raise maxmem", at_once,
                       at_once == 1 ? "" : "s", run_bytes * (double)at_once / 1048576, run_bytes / 1048576,
                       maxmem / 1048576);

    struct stat sb;
    char path[PATH_MAX + 64];
    if (stat(st->dir, &sb) == 0) {
        if (!S_ISDIR(sb.st_mode))
            return gs_fail(e, "sweep: '%s' exists and is not a directory", st->dir);
        snprintf(path, sizeof path, "%s/study", st->dir);
        sweep_text want = {0};
        char abs[PATH_MAX];
        if (!realpath(st->dir, abs))
            return gs_fail(e, "sweep: '%s': %s", st->dir, strerror(errno));
        str_copy(st->dir, abs, sizeof st->dir);
        snprintf(path, sizeof path, "%s/study", st->dir);
        size_t len;
        char *have = sweep_slurp(path, 1 << 24, &len);
        if (have) {
            study_text(st, &want);
            int same = !want.failed && len == want.len && !memcmp(have, want.s, len);
            free(have);
            free(want.s);
            if (!same)
                return gs_fail(e, "sweep: '%s' holds another study (its parameters or do= differ): "
                               "give another out=, or resume it with sweep run", st->dir);
            *existing = 1;
            return GS_OK;
        }
        if (!dir_is_empty(st->dir))
            return gs_fail(e, "sweep: '%s' exists and holds no study: give a new or empty directory", st->dir);
    } else if (make_dir(st->dir, e) != GS_OK) {
        return GS_ERR;
    } else {
        char abs[PATH_MAX];
        if (!realpath(st->dir, abs))
            return gs_fail(e, "sweep: '%s': %s", st->dir, strerror(errno));
        str_copy(st->dir, abs, sizeof st->dir);
    }

    /* disk: each case's session file, result and log, against the free space */
    struct statvfs vfs;
    double need = (double)st->ncases * 16384;
    if (statvfs(st->dir, &vfs) == 0 && need > (double)vfs.f_bavail * (double)vfs.f_frsize)
        return gs_fail(e, "sweep: %ld cases need about %.1f MiB on disk, and '%s' has %.1f MiB free", st->ncases,
                       need / 1048576, st->dir, (double)vfs.f_bavail * (double)vfs.f_frsize / 1048576);

    snprintf(path, sizeof path, "%s/cases", st->dir);
    if (make_dir(path, e) != GS_OK)
        return GS_ERR;
    sweep_text man = {0}, dof = {0};
    sweep_printf(&man, "%s%s sweep manifest\n# do: %s\ncase", CSV_MAGIC, GS_VERSION, st->do_cmds);
    for (int a = 0; a < st->naxes; a++) {
        sweep_printf(&man, ",");
        sweep_axis_header(&man, st->axis[a].id);
    }
    sweep_printf(&man, "\n");
    for (long k = 1; k <= st->ncases; k++) {
        gs_params p;
        if (sweep_case_params(st, k, base, &p, e) != GS_OK)
            goto fail;
        sweep_case_path(st, k, NULL, path, sizeof path);
        if (make_dir(path, e) != GS_OK)
            goto fail;
        sweep_case_path(st, k, "session.gss", path, sizeof path);
        if (session_save(&p, path, 0, e) != GS_OK)
            goto fail;
        sweep_printf(&man, "%ld", k);
        for (int a = 0; a < st->naxes; a++) {
            sweep_printf(&man, ",");
            sweep_axis_value(&man, st->axis[a].id, st->axis[a].si[sweep_case_index(st, k, a)]);
        }
        sweep_printf(&man, "\n");
    }
    sweep_printf(&dof, "# gearscope sweep: the commands every case runs (do=)\n%s\n", st->do_cmds);
    snprintf(path, sizeof path, "%s/manifest.csv", st->dir);
    if (sweep_text_commit(&man, path, e) != GS_OK)
        goto fail;
    if (sweep_write_jobs(st, exe, e) != GS_OK)
        goto fail;
    snprintf(path, sizeof path, "%s/do.gsc", st->dir);
    if (sweep_text_commit(&dof, path, e) != GS_OK)
        goto fail;
    sweep_text stt = {0};
    study_text(st, &stt);
    snprintf(path, sizeof path, "%s/study", st->dir);
    return sweep_text_commit(&stt, path, e);
fail:
    free(man.s);
    free(dof.s);
    return GS_ERR;
}

int sweep_study_open(const char *dir, sweep_study *st, gs_err *e)
{
    memset(st, 0, sizeof *st);
    char abs[PATH_MAX], path[PATH_MAX + 16];
    if (!realpath(dir, abs))
        return gs_fail(e, "sweep: '%s': %s", dir, strerror(errno));
    str_copy(st->dir, abs, sizeof st->dir);
    snprintf(path, sizeof path, "%s/study", st->dir);
    char *s = sweep_slurp(path, 1 << 24, NULL);
    if (!s)
        return gs_fail(e, "sweep: '%s' holds no study (no readable study file)", dir);
    int ok = 0;
    char *save = NULL;
    long line = 0;
    for (char *l = strtok_r(s, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
        line++;
        if (line == 1) {
            if (strcmp(l, SWEEP_STUDY_MAGIC))
                break;
        } else if (!strcmp(l, "# end of study")) {
            ok = 1;
            break;
        } else if (!strncmp(l, "version ", 8)) {
            if (strcmp(l + 8, "1"))
                break;
        } else if (!strncmp(l, "cases ", 6)) {
            st->ncases = atol(l + 6);
        } else if (!strncmp(l, "axis ", 5)) {
            if (st->naxes == SWEEP_AXES_MAX)
                break;
            char *p = l + 5, *sp = strchr(p, ' ');
            if (!sp)
                break;
            *sp = '\0';
            int id = param_find(p);
            char *end;
            long n = strtol(sp + 1, &end, 10);
            if (id < 0 || n < 1 || n > SWEEP_VALUES_MAX)
                break;
            sweep_axis *ax = &st->axis[st->naxes++];
            ax->id = (param_id)id;
            ax->si = malloc((size_t)n * sizeof *ax->si);
            if (!ax->si)
                break;
            for (ax->n = 0; ax->n < n; ax->n++) {
                char *next;
                ax->si[ax->n] = strtod(end, &next);
                if (next == end)
                    break;
                end = next;
            }
            if (ax->n != n)
                break;
        } else if (!strncmp(l, "indicators ", 11) || !strcmp(l, "indicators")) {
            str_copy(st->indicators, l[10] ? l + 11 : "", sizeof st->indicators);
        } else if (!strncmp(l, "signals ", 8)) {
            str_copy(st->signals, strcmp(l + 8, "none") ? l + 8 : "", sizeof st->signals);
        } else if (!strncmp(l, "do ", 3)) {
            str_copy(st->do_cmds, l + 3, sizeof st->do_cmds);
        } else {
            break;
        }
    }
    free(s);
    long n = 1;
    for (int a = 0; a < st->naxes; a++)
        n *= st->axis[a].n;
    if (!ok || st->naxes == 0 || n != st->ncases) {
        sweep_study_free(st);
        return gs_fail(e, "sweep: '%s/study' is not a gearscope study file (or is cut short)", dir);
    }
    return GS_OK;
}
