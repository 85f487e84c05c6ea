/* sweep.c - parameter studies (sweep.h): the axes, the study directory, one
 * case's start, result and error.  The engines are in sweep_engine.c, the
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

/* A /proc file (its size reads 0: read until the end), NUL-terminated twice. */
static char *slurp_proc(const char *path)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0)
        return NULL;
    size_t cap = 4096, got = 0;
    char *buf = malloc(cap + 2);
    while (buf) {
        ssize_t r = read(fd, buf + got, cap - got);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        got += (size_t)r;
        if (got == cap)
            break;      /* enough for a stat line or a command line's start */
    }
    close(fd);
    if (buf)
        buf[got] = buf[got + 1] = '\0';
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

/* ---- one case ------------------------------------------------------------------ */

static int case_done(const sweep_study *st, long k)
{
    char path[PATH_MAX + 64];
    sweep_case_path(st, k, "features.csv", path, sizeof path);
    size_t len;
    char *s = sweep_slurp(path, 1 << 24, &len);
    if (!s)
        return 0;
    size_t m = strlen(SWEEP_CASE_END "\n");
    int done = len >= m && !memcmp(s + len - m, SWEEP_CASE_END "\n", m);
    free(s);
    return done;
}

static int file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

int sweep_case_attempts(const sweep_study *st, long k)
{
    char path[PATH_MAX + 64];
    sweep_case_path(st, k, "attempts", path, sizeof path);
    char *s = sweep_slurp(path, 1 << 24, NULL);
    if (!s)
        return 0;
    int n = 0;
    for (char *p = s; *p; p++)
        n += *p == '\n';
    free(s);
    return n;
}

/* The pid and host of the case's last start (0 when none). */
static long last_start(const sweep_study *st, long k, char *host, size_t n)
{
    char path[PATH_MAX + 64];
    sweep_case_path(st, k, "attempts", path, sizeof path);
    char *s = sweep_slurp(path, 1 << 24, NULL);
    if (!s)
        return 0;
    long pid = 0;
    host[0] = '\0';
    char *save = NULL;
    for (char *l = strtok_r(s, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
        char h[256];
        long p;
        if (sscanf(l, "start pid %ld host %255s", &p, h) == 2) {
            pid = p;
            str_copy(host, h, n);
        }
    }
    free(s);
    return pid;
}

/* Is pid a live gearscope case (not a zombie, not another program that
 * took the number)?  Without /proc: whether the pid exists. */
static int case_process_alive(long pid)
{
    if (kill((pid_t)pid, 0) != 0 && errno != EPERM)
        return 0;
    char path[64];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    char *stat = slurp_proc(path);
    if (!stat)
        return access("/proc/self", F_OK) != 0;
    const char *rp = strrchr(stat, ')');
    int zombie = rp && rp[1] == ' ' && (rp[2] == 'Z' || rp[2] == 'X');
    free(stat);
    snprintf(path, sizeof path, "/proc/%ld/cmdline", pid);
    char *cmd = slurp_proc(path);
    int is_case = 0;
    if (cmd) {
        /* NUL-separated words: one of them is --case */
        for (char *p = cmd; *p || p[1]; p += strlen(p) + 1)
            if (!strcmp(p, "--case"))
                is_case = 1;
        free(cmd);
    }
    return !zombie && is_case;
}

sweep_state sweep_case_state(const sweep_study *st, long k)
{
    if (case_done(st, k))
        return CASE_DONE;
    char path[PATH_MAX + 64], host[256], me[256] = "";
    sweep_case_path(st, k, "error.txt", path, sizeof path);
    if (file_exists(path))
        return CASE_FAILED;
    long pid = last_start(st, k, host, sizeof host);
    if (!pid)
        return CASE_PENDING;
    gethostname(me, sizeof me - 1);
    if (!strcmp(host, me) && case_process_alive(pid))
        return CASE_RUNNING;
    return CASE_INTERRUPTED;
}

/* Remove what a failed or interrupted attempt left: its error, features
 * cut short, temporaries of atomic writes. */
static void case_clear(const sweep_study *st, long k)
{
    char dir[PATH_MAX + 64], path[PATH_MAX + 400];
    sweep_case_path(st, k, NULL, dir, sizeof dir);
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *de;
    while ((de = readdir(d))) {
        if (strstr(de->d_name, ".tmp") || !strcmp(de->d_name, "error.txt") || !strcmp(de->d_name, "features.csv")) {
            snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
            unlink(path);
        }
    }
    closedir(d);
}

int sweep_case_begin(const sweep_study *st, long k, gs_err *e)
{
    if (k < 1 || k > st->ncases)
        return gs_fail(e, "sweep: no case %ld: the study has cases 1 to %ld", k, st->ncases);
    if (case_done(st, k))
        return gs_fail(e, "sweep: case %ld is done", k);
    case_clear(st, k);
    char path[PATH_MAX + 64], host[256] = "";
    gethostname(host, sizeof host - 1);
    for (char *p = host; *p; p++)
        if (*p == ' ' || *p == '\n')
            *p = '_';
    sweep_case_path(st, k, "attempts", path, sizeof path);
    int fd = open(path, O_WRONLY | O_CREAT | O_APPEND, 0666);
    if (fd < 0)
        return gs_fail(e, "sweep: cannot write '%s': %s", path, strerror(errno));
    char line[512];
    int n = snprintf(line, sizeof line, "start pid %ld host %s time %ld\n", (long)getpid(), host[0] ? host : "-",
                     (long)time(NULL));
    int rc = write(fd, line, (size_t)n) == n ? GS_OK : gs_fail(e, "sweep: cannot write '%s'", path);
    close(fd);
    return rc;
}

int sweep_case_fail(const sweep_study *st, long k, const char *msg, gs_err *e)
{
    char path[PATH_MAX + 64];
    sweep_case_path(st, k, "error.txt", path, sizeof path);
    sweep_text t = {0};
    sweep_printf(&t, "%s%s", msg, msg[0] && msg[strlen(msg) - 1] == '\n' ? "" : "\n");
    return sweep_text_commit(&t, path, e);
}

void sweep_case_error(const sweep_study *st, long k, char *buf, size_t n)
{
    char path[PATH_MAX + 64];
    buf[0] = '\0';
    sweep_case_path(st, k, "error.txt", path, sizeof path);
    char *s = sweep_slurp(path, 1 << 20, NULL);
    if (!s)
        return;
    char *nl = strchr(s, '\n');
    if (nl)
        *nl = '\0';
    str_copy(buf, s, n);
    free(s);
}

/* The unit of a spectrum's values in its scale. */
static void peak_unit(char *buf, size_t n, const char *unit, spectrum_scale sc, int db)
{
    if (db)
        snprintf(buf, n, "dB");
    else if (sc == SCALE_POWER)
        snprintf(buf, n, "(%s)^2", unit);
    else if (sc == SCALE_PSD)
        snprintf(buf, n, "(%s)^2/Hz", unit);
    else
        snprintf(buf, n, "%s", unit);
}

int sweep_case_finish(gs_session *s, const sweep_study *st, long k, double wall, gs_err *e)
{
    const signal_set *run = session_last_run(s);
    if (run && run->partial)
        return gs_fail(e, "sweep: case %ld: the run was interrupted (partial): not done", k);
    sweep_text h = {0}, v = {0};
    /* the swept parameters, as the case's session has them */
    for (int a = 0; a < st->naxes; a++) {
        sweep_printf(&h, a ? "," : "");
        sweep_axis_header(&h, st->axis[a].id);
        sweep_printf(&v, a ? "," : "");
        sweep_axis_value(&v, st->axis[a].id, params_num(&s->params, st->axis[a].id));
    }
    /* the run's summary */
    if (run) {
        sweep_printf(&h, ",samples,solver,contact1 [%%],contact2 [%%]");
        sweep_printf(&v, ",%zu,%s,%.9g,%.9g", run->n, run->solver, 100 * run->contact_loss[0],
                100 * run->contact_loss[1]);
    }
    /* the indicators of the signals asked */
    if (st->indicators[0] && (run || strcmp(st->indicators, "ay1"))) {
        indicators_request rq;
        memset(&rq, 0, sizeof rq);
        rq.signal.given = 1;
        rq.signal.v = st->indicators;
        rq.t.shaft.v = 1;
        rq.command = "sweep";
        indicators_table it;
        if (view_indicators_compute(s, &rq, &it, e) != GS_OK) {
            free(h.s);
            free(v.s);
            return GS_ERR;
        }
        for (int c = 0; c < it.ncols; c++) {
            signal_view sv;
            gs_err se;
            const char *unit = "";
            if (view_find_signal(s, "sweep", it.name[c], &sv, &se) == GS_OK)
                unit = sv.unit;
            for (int r = 0; r < INDICATOR_ROWS; r++) {
                const char *iname = indicator_names[r];
                if (!strcmp(iname, "rms") || !strcmp(iname, "peak"))
                    sweep_printf(&h, ",%s %s [%s]", it.name[c], iname, unit);
                else if (!strcmp(iname, "iso_velocity"))
                    sweep_printf(&h, ",%s %s [mm/s]", it.name[c], iname);
                else
                    sweep_printf(&h, ",%s %s", it.name[c], iname);
                if (isnan(it.v[c][r]))
                    sweep_printf(&v, ",");
                else
                    sweep_printf(&v, ",%.9g", it.v[c][r]);
            }
        }
    }
    /* the labelled peaks of the last peaks view, strongest first (when it
     * is of the signals as they are: not of an earlier run) */
    const analysis_views *av = &s->views;
    if (av->peaks_m.valid && av->npeaks && view_current(s, &av->peaks_m)) {
        const spectrum *sp = av->peaks_kind == SPECTRAL_ORDERSPECTRUM ? &av->orderspec
                             : av->peaks_kind == SPECTRAL_ENVELOPE    ? &av->env
                             : av->peaks_kind == SPECTRAL_CEPSTRUM    ? &av->cep
                                                                      : &av->spec;
        const char *xu = av->peaks_kind == SPECTRAL_ORDERSPECTRUM ? "order"
                         : av->peaks_kind == SPECTRAL_CEPSTRUM    ? "s"
                         : av->peaks_m.per_sample                 ? "cycles/sample"
                                                                  : "Hz";
        char vu[64];
        peak_unit(vu, sizeof vu, av->peaks_m.unit, sp->opts.scale, av->peaks_m.db);
        for (size_t i = 0; i < av->npeaks; i++) {
            const spectral_peak *pk = &av->peaks[i];
            sweep_printf(&h, ",peak%zu [%s],peak%zu [%s],peak%zu label", i + 1, xu, i + 1, vu, i + 1);
            sweep_printf(&v, ",%.9g,%.9g,", pk->freq, pk->value);
            sweep_csv_cell(&v, pk->label);
        }
    }
    char path[PATH_MAX + 64];
    sweep_text f = {0};
    sweep_printf(&f, "# gearscope %s sweep case %ld\n%s\n%s\n%s\n", GS_VERSION, k, h.s ? h.s : "", v.s ? v.s : "",
            SWEEP_CASE_END);
    int bad = h.failed || v.failed;
    free(h.s);
    free(v.s);
    if (bad) {
        free(f.s);
        return gs_fail(e, "sweep: out of memory");
    }
    sweep_case_path(st, k, "time", path, sizeof path);
    sweep_text tm = {0};
    sweep_printf(&tm, "%.6f\n", wall);
    if (sweep_text_commit(&tm, path, e) != GS_OK) {
        free(f.s);
        return GS_ERR;
    }
    sweep_case_path(st, k, "features.csv", path, sizeof path);
    if (sweep_text_commit(&f, path, e) != GS_OK)
        return GS_ERR;
    sweep_case_path(st, k, "error.txt", path, sizeof path);
    unlink(path);
    return GS_OK;
}

