/* sweep.c - parameter studies on local cores, GNU Parallel or Slurm (sweep.h). */
#define _GNU_SOURCE
#include "sweep.h"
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
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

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

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void nap(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* A whole file into a malloc'd string (at most max bytes), NULL when it cannot be read. */
static char *slurp(const char *path, size_t max, size_t *len)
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

/* A growing text in memory. */
typedef struct text {
    char *s;
    size_t len, cap;
    int failed;
} text;

static void tprintf(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void tprintf(text *t, const char *fmt, ...)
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

static int text_commit(text *t, const char *path, gs_err *e)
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
static void csv_cell(text *t, const char *v)
{
    if (!strpbrk(v, ",\"\n\r")) {
        tprintf(t, "%s", v);
        return;
    }
    tprintf(t, "\"");
    for (; *v; v++)
        tprintf(t, *v == '"' ? "\"\"" : "%c", *v);
    tprintf(t, "\"");
}

/* Split one CSV line into at most max cells (malloc'd); returns the count, -1 on error. */
static int csv_split(const char *line, char **cells, int max)
{
    int n = 0;
    const char *p = line;
    for (;;) {
        if (n == max)
            return -1;
        text c = {0};
        tprintf(&c, "%s", "");
        if (*p == '"') {
            p++;
            for (;;) {
                if (!*p) {
                    free(c.s);
                    return -1;
                }
                if (*p == '"' && p[1] == '"') {
                    tprintf(&c, "\"");
                    p += 2;
                } else if (*p == '"') {
                    p++;
                    break;
                } else {
                    tprintf(&c, "%c", *p++);
                }
            }
        } else {
            while (*p && *p != ',')
                tprintf(&c, "%c", *p++);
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
static int case_index(const sweep_study *st, long k, int a)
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

static void axis_header(text *t, param_id id)
{
    const param_def *d = param_def_of(id);
    if (d->unit[0])
        tprintf(t, "%s [%s]", d->name, d->unit);
    else
        tprintf(t, "%s", d->name);
}

static void axis_value(text *t, param_id id, double si)
{
    tprintf(t, "%.9g", si / display_factor(id));
}

int sweep_case_params(const sweep_study *st, long k, const gs_params *base, gs_params *out, gs_err *e)
{
    gs_params p = *base;
    for (int a = 0; a < st->naxes; a++) {
        param_id id = st->axis[a].id;
        p.v[id].num = st->axis[a].si[case_index(st, k, a)];
        p.v[id].off = 0;
    }
    gs_err pe;
    if (params_check(&p, &pe) != GS_OK)
        return gs_fail(e, "sweep: case %ld: %s", k, pe.msg);
    *out = p;
    return GS_OK;
}

/* ---- the study file ------------------------------------------------------------ */

static void study_text(const sweep_study *st, text *t)
{
    tprintf(t, "%s\nversion 1\ncases %ld\n", SWEEP_STUDY_MAGIC, st->ncases);
    for (int a = 0; a < st->naxes; a++) {
        tprintf(t, "axis %s %d", param_def_of(st->axis[a].id)->name, st->axis[a].n);
        for (int i = 0; i < st->axis[a].n; i++)
            tprintf(t, " %.17g", st->axis[a].si[i]);
        tprintf(t, "\n");
    }
    tprintf(t, "indicators %s\ndo %s\n# end of study\n", st->indicators, st->do_cmds);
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
    text jobs = {0};
    for (long k = 1; k <= st->ncases; k++)
        tprintf(&jobs, "%s --case %s %ld\n", qexe, qdir, k);
    snprintf(path, sizeof path, "%s/jobs.txt", st->dir);
    return text_commit(&jobs, path, e);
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
        text want = {0};
        char abs[PATH_MAX];
        if (!realpath(st->dir, abs))
            return gs_fail(e, "sweep: '%s': %s", st->dir, strerror(errno));
        str_copy(st->dir, abs, sizeof st->dir);
        snprintf(path, sizeof path, "%s/study", st->dir);
        size_t len;
        char *have = slurp(path, 1 << 24, &len);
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
    text man = {0}, dof = {0};
    tprintf(&man, "%s%s sweep manifest\n# do: %s\ncase", CSV_MAGIC, GS_VERSION, st->do_cmds);
    for (int a = 0; a < st->naxes; a++) {
        tprintf(&man, ",");
        axis_header(&man, st->axis[a].id);
    }
    tprintf(&man, "\n");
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
        tprintf(&man, "%ld", k);
        for (int a = 0; a < st->naxes; a++) {
            tprintf(&man, ",");
            axis_value(&man, st->axis[a].id, st->axis[a].si[case_index(st, k, a)]);
        }
        tprintf(&man, "\n");
    }
    tprintf(&dof, "# gearscope sweep: the commands every case runs (do=)\n%s\n", st->do_cmds);
    snprintf(path, sizeof path, "%s/manifest.csv", st->dir);
    if (text_commit(&man, path, e) != GS_OK)
        goto fail;
    if (sweep_write_jobs(st, exe, e) != GS_OK)
        goto fail;
    snprintf(path, sizeof path, "%s/do.gsc", st->dir);
    if (text_commit(&dof, path, e) != GS_OK)
        goto fail;
    text stt = {0};
    study_text(st, &stt);
    snprintf(path, sizeof path, "%s/study", st->dir);
    return text_commit(&stt, path, e);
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
    char *s = slurp(path, 1 << 24, NULL);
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
    char *s = slurp(path, 1 << 24, &len);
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
    char *s = slurp(path, 1 << 24, NULL);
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
    char *s = slurp(path, 1 << 24, NULL);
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
    text t = {0};
    tprintf(&t, "%s%s", msg, msg[0] && msg[strlen(msg) - 1] == '\n' ? "" : "\n");
    return text_commit(&t, path, e);
}

void sweep_case_error(const sweep_study *st, long k, char *buf, size_t n)
{
    char path[PATH_MAX + 64];
    buf[0] = '\0';
    sweep_case_path(st, k, "error.txt", path, sizeof path);
    char *s = slurp(path, 1 << 20, NULL);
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
    text h = {0}, v = {0};
    /* the swept parameters, as the case's session has them */
    for (int a = 0; a < st->naxes; a++) {
        tprintf(&h, a ? "," : "");
        axis_header(&h, st->axis[a].id);
        tprintf(&v, a ? "," : "");
        axis_value(&v, st->axis[a].id, params_num(&s->params, st->axis[a].id));
    }
    /* the run's summary */
    if (run) {
        tprintf(&h, ",samples,solver,contact1 [%%],contact2 [%%]");
        tprintf(&v, ",%zu,%s,%.9g,%.9g", run->n, run->solver, 100 * run->contact_loss[0],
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
                    tprintf(&h, ",%s %s [%s]", it.name[c], iname, unit);
                else if (!strcmp(iname, "iso_velocity"))
                    tprintf(&h, ",%s %s [mm/s]", it.name[c], iname);
                else
                    tprintf(&h, ",%s %s", it.name[c], iname);
                if (isnan(it.v[c][r]))
                    tprintf(&v, ",");
                else
                    tprintf(&v, ",%.9g", it.v[c][r]);
            }
        }
    }
    /* the labelled peaks of the last peaks view, strongest first */
    const analysis_views *av = &s->views;
    if (av->peaks_m.valid && av->npeaks) {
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
            tprintf(&h, ",peak%zu [%s],peak%zu [%s],peak%zu label", i + 1, xu, i + 1, vu, i + 1);
            tprintf(&v, ",%.9g,%.9g,", pk->freq, pk->value);
            csv_cell(&v, pk->label);
        }
    }
    char path[PATH_MAX + 64];
    text f = {0};
    tprintf(&f, "# gearscope %s sweep case %ld\n%s\n%s\n%s\n", GS_VERSION, k, h.s ? h.s : "", v.s ? v.s : "",
            SWEEP_CASE_END);
    int bad = h.failed || v.failed;
    free(h.s);
    free(v.s);
    if (bad) {
        free(f.s);
        return gs_fail(e, "sweep: out of memory");
    }
    sweep_case_path(st, k, "time", path, sizeof path);
    text tm = {0};
    tprintf(&tm, "%.6f\n", wall);
    if (text_commit(&tm, path, e) != GS_OK) {
        free(f.s);
        return GS_ERR;
    }
    sweep_case_path(st, k, "features.csv", path, sizeof path);
    if (text_commit(&f, path, e) != GS_OK)
        return GS_ERR;
    sweep_case_path(st, k, "error.txt", path, sizeof path);
    unlink(path);
    return GS_OK;
}

/* ---- engines ------------------------------------------------------------------- */

static void tally_files(const sweep_study *st, sweep_tally *t)
{
    t->total = st->ncases;
    t->done = t->failed = t->running = t->interrupted = t->pending = 0;
    for (long k = 1; k <= st->ncases; k++) {
        switch (sweep_case_state(st, k)) {
        case CASE_DONE: t->done++; break;
        case CASE_FAILED: t->failed++; break;
        case CASE_RUNNING: t->running++; break;
        case CASE_INTERRUPTED: t->interrupted++; break;
        default: t->pending++; break;
        }
    }
}

/* Spawn argv with stdin, stdout and stderr on /dev/null, or stdout on
 * out_fd when it is >= 0. */
static int spawn(char *const argv[], int out_fd, pid_t *pid, gs_err *e)
{
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    if (out_fd >= 0)
        posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
    else
        posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    int rc = posix_spawnp(pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return gs_fail(e, "sweep: cannot start '%s': %s", argv[0], strerror(rc));
    return GS_OK;
}

/* Is the program on PATH? */
static int on_path(const char *prog)
{
    const char *path = getenv("PATH");
    if (!path)
        path = "/usr/bin:/bin";
    char buf[PATH_MAX];
    for (const char *p = path; *p;) {
        const char *c = strchr(p, ':');
        size_t len = c ? (size_t)(c - p) : strlen(p);
        snprintf(buf, sizeof buf, "%.*s/%s", (int)len, p, prog);
        if (access(buf, X_OK) == 0)
            return 1;
        p += len + (c ? 1 : 0);
        if (!c)
            break;
    }
    return 0;
}

int sweep_run_local(const sweep_study *st, const char *exe, int jobs, const sweep_hooks *h, sweep_tally *t,
                    gs_err *e)
{
    memset(t, 0, sizeof *t);
    double start = now_s();
    if (jobs < 1)
        jobs = 1;
    pid_t *pids = calloc((size_t)jobs, sizeof *pids);
    long *which = calloc((size_t)jobs, sizeof *which);
    if (!pids || !which) {
        free(pids);
        free(which);
        return gs_fail(e, "sweep: out of memory");
    }
    int rc = GS_OK, running = 0;
    long next = 1;
    double last_progress = 0;
    for (;;) {
        int stop = h && h->interrupt && *h->interrupt;
        /* fill the pool */
        while (!stop && rc == GS_OK && running < jobs && next <= st->ncases) {
            long k = next++;
            sweep_state s = sweep_case_state(st, k);
            if (s == CASE_DONE) {
                t->skipped++;
                continue;
            }
            if (s == CASE_RUNNING)
                continue;       /* another engine has it */
            char num[32];
            snprintf(num, sizeof num, "%ld", k);
            char *argv[] = {(char *)exe, "--case", (char *)st->dir, num, NULL};
            int slot = 0;
            while (pids[slot])
                slot++;
            if (spawn(argv, -1, &pids[slot], e) != GS_OK) {
                rc = GS_ERR;
                break;
            }
            which[slot] = k;
            running++;
            t->ran++;
        }
        if (running == 0)
            break;
        if (stop)
            for (int i = 0; i < jobs; i++)
                if (pids[i])
                    kill(pids[i], SIGTERM);
        /* reap what ended */
        int reaped = 0;
        for (int i = 0; i < jobs; i++) {
            if (!pids[i])
                continue;
            int status;
            pid_t r = waitpid(pids[i], &status, WNOHANG);
            if (r == pids[i] || (r < 0 && errno == ECHILD)) {
                if (r == pids[i] && WIFSIGNALED(status) && !stop) {
                    char msg[128];
                    gs_err fe;
                    snprintf(msg, sizeof msg, "case %ld: killed by signal %d", which[i], WTERMSIG(status));
                    if (sweep_case_state(st, which[i]) != CASE_DONE)
                        sweep_case_fail(st, which[i], msg, &fe);
                }
                pids[i] = 0;
                running--;
                reaped = 1;
            }
        }
        if (h && h->progress && now_s() - last_progress > 0.2) {
            tally_files(st, t);
            t->wall = now_s() - start;
            h->progress(h->arg, t);
            last_progress = now_s();
        }
        if (!reaped)
            nap(20);
    }
    free(pids);
    free(which);
    long ran = t->ran, skipped = t->skipped;
    tally_files(st, t);
    t->ran = ran;
    t->skipped = skipped;
    t->wall = now_s() - start;
    if (rc == GS_OK && h && h->interrupt && *h->interrupt)
        return gs_fail(e, "sweep: interrupted: %ld of %ld cases done; sweep run resumes it", t->done, t->total);
    return rc;
}

int sweep_engine_check(int engine, gs_err *e)
{
    if (engine == 1 && !on_path("parallel"))
        return gs_fail(e, "sweep: engine=parallel needs GNU Parallel ('parallel' is not on PATH)");
    if (engine == 2 && !on_path("sbatch"))
        return gs_fail(e, "sweep: engine=slurm needs Slurm's sbatch ('sbatch' is not on PATH)");
    return GS_OK;
}

int sweep_run_parallel(const sweep_study *st, const char *exe, int jobs, sweep_tally *t, gs_err *e)
{
    memset(t, 0, sizeof *t);
    double start = now_s();
    if (sweep_engine_check(1, e) != GS_OK || sweep_write_jobs(st, exe, e) != GS_OK)
        return GS_ERR;
    long before = 0;
    for (long k = 1; k <= st->ncases; k++)
        before += sweep_case_state(st, k) == CASE_DONE;
    char joblog[PATH_MAX + 32], list[PATH_MAX + 32], j[32];
    snprintf(joblog, sizeof joblog, "%s/parallel.log", st->dir);
    snprintf(list, sizeof list, "%s/jobs.txt", st->dir);
    snprintf(j, sizeof j, "%d", jobs < 1 ? 1 : jobs);
    char *argv[] = {"parallel", "--will-cite", "--joblog", joblog, "--resume-failed", "-j", j, "::::", list, NULL};
    pid_t pid;
    if (spawn(argv, -1, &pid, e) != GS_OK)
        return GS_ERR;
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return gs_fail(e, "sweep: waiting for parallel: %s", strerror(errno));
    tally_files(st, t);
    t->skipped = before;
    t->ran = st->ncases - before;
    t->wall = now_s() - start;
    /* parallel exits with the count of failed jobs (up to 100), 101 and
     * above for its own errors */
    if (WIFSIGNALED(status))
        return gs_fail(e, "sweep: parallel was killed by signal %d", WTERMSIG(status));
    if (WEXITSTATUS(status) > 100)
        return gs_fail(e, "sweep: parallel failed (status %d)", WEXITSTATUS(status));
    return GS_OK;
}

/* Run argv, its standard output into buf; GS_ERR unless it exits 0. */
static int capture(char *const argv[], char *buf, size_t n, gs_err *e)
{
    int fds[2];
    if (pipe(fds) != 0)
        return gs_fail(e, "sweep: pipe: %s", strerror(errno));
    pid_t pid;
    if (spawn(argv, fds[1], &pid, e) != GS_OK) {
        close(fds[0]);
        close(fds[1]);
        return GS_ERR;
    }
    close(fds[1]);
    size_t got = 0;
    for (;;) {
        char tmp[4096];
        ssize_t r = read(fds[0], tmp, sizeof tmp);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            break;
        size_t c = (size_t)r;
        if (got + c >= n)
            c = got < n - 1 ? n - 1 - got : 0;
        memcpy(buf + got, tmp, c);
        got += c;
    }
    buf[got] = '\0';
    close(fds[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return gs_fail(e, "sweep: waiting for %s: %s", argv[0], strerror(errno));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return gs_fail(e, "sweep: %s failed (status %d)", argv[0], WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return GS_OK;
}

int sweep_submit_slurm(const sweep_study *st, const char *exe, int jobs, sweep_tally *t, gs_err *e)
{
    memset(t, 0, sizeof *t);
    if (sweep_engine_check(2, e) != GS_OK)
        return GS_ERR;
    /* the array: the cases not done, as ranges */
    text arr = {0};
    long first = 0, prev = 0, todo = 0;
    for (long k = 1; k <= st->ncases + 1; k++) {
        int want = k <= st->ncases && sweep_case_state(st, k) != CASE_DONE && sweep_case_state(st, k) != CASE_RUNNING;
        if (k <= st->ncases)
            t->skipped += !want;
        if (want) {
            todo++;
            if (!first)
                first = k;
            prev = k;
            continue;
        }
        if (first) {
            tprintf(&arr, "%s%ld", arr.len ? "," : "", first);
            if (prev > first)
                tprintf(&arr, "-%ld", prev);
            first = 0;
        }
    }
    if (!todo) {
        free(arr.s);
        tally_files(st, t);
        return GS_OK;
    }
    tprintf(&arr, "%%%d", jobs < 1 ? 1 : jobs);
    char qexe[2 * PATH_MAX + 8], qdir[2 * PATH_MAX + 8], path[PATH_MAX + 32];
    if (sh_quote(exe, qexe, sizeof qexe) != GS_OK || sh_quote(st->dir, qdir, sizeof qdir) != GS_OK) {
        free(arr.s);
        return gs_fail(e, "sweep: the program's or the study's path is too long");
    }
    text sc = {0};
    tprintf(&sc, "#!/bin/sh\n# gearscope sweep: one array task per case (written by gearscope; every path quoted)\n"
            "exec %s --case %s \"$SLURM_ARRAY_TASK_ID\"\n", qexe, qdir);
    snprintf(path, sizeof path, "%s/sweep.sbatch", st->dir);
    if (text_commit(&sc, path, e) != GS_OK) {
        free(arr.s);
        return GS_ERR;
    }
    char array[8192], chdir_opt[PATH_MAX + 16], cwd[PATH_MAX];
    snprintf(array, sizeof array, "--array=%s", arr.s ? arr.s : "");
    free(arr.s);
    if (!getcwd(cwd, sizeof cwd))
        str_copy(cwd, st->dir, sizeof cwd);
    snprintf(chdir_opt, sizeof chdir_opt, "--chdir=%s", cwd);
    char *argv[] = {"sbatch", "--parsable", "--job-name=gearscope-sweep", "--output=/dev/null", chdir_opt, array,
                    path, NULL};
    char out[256];
    if (capture(argv, out, sizeof out, e) != GS_OK)
        return GS_ERR;
    char *semi = strpbrk(out, ";\n");
    if (semi)
        *semi = '\0';
    if (!out[0] || strspn(out, "0123456789") != strlen(out))
        return gs_fail(e, "sweep: sbatch gave no job id (it said '%s')", out);
    str_copy(t->jobid, out, sizeof t->jobid);
    snprintf(path, sizeof path, "%s/slurm.job", st->dir);
    text jt = {0};
    tprintf(&jt, "%s\n", out);
    if (text_commit(&jt, path, e) != GS_OK)
        return GS_ERR;
    tally_files(st, t);
    t->ran = todo;
    return GS_OK;
}

int sweep_status(const sweep_study *st, sweep_tally *t, gs_err *e)
{
    memset(t, 0, sizeof *t);
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/slurm.job", st->dir);
    char *job = slurp(path, 256, NULL);
    char *queued = NULL;
    size_t qn = 0;
    if (job) {
        job[strcspn(job, "\n")] = '\0';
        str_copy(t->jobid, job, sizeof t->jobid);
        char jopt[128];
        snprintf(jopt, sizeof jopt, "--jobs=%s", job);
        char *argv[] = {"squeue", "--noheader", "--array", jopt, "--format=%K %t", NULL};
        char out[1 << 16];
        if (on_path("squeue") && capture(argv, out, sizeof out, e) == GS_OK) {
            /* "K ST" a line: case K queued (PD) or running (R, CG...) */
            qn = (size_t)st->ncases + 1;
            queued = calloc(qn, 1);
            char *save = NULL;
            for (char *l = strtok_r(out, "\n", &save); queued && l; l = strtok_r(NULL, "\n", &save)) {
                long k;
                char s[8];
                if (sscanf(l, "%ld %7s", &k, s) == 2 && k >= 1 && k <= st->ncases)
                    queued[k] = strcmp(s, "PD") ? 'R' : 'P';
            }
        }
        free(job);
    }
    t->total = st->ncases;
    for (long k = 1; k <= st->ncases; k++) {
        sweep_state s = sweep_case_state(st, k);
        if (queued && queued[k] && s != CASE_DONE && s != CASE_FAILED)
            s = queued[k] == 'R' ? CASE_RUNNING : CASE_PENDING;
        else if (job && s == CASE_RUNNING)
            s = CASE_INTERRUPTED;   /* a task on another host, no longer queued */
        switch (s) {
        case CASE_DONE: t->done++; break;
        case CASE_FAILED: t->failed++; break;
        case CASE_RUNNING: t->running++; break;
        case CASE_INTERRUPTED: t->interrupted++; break;
        default: t->pending++; break;
        }
    }
    free(queued);
    return GS_OK;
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
    if (t->ncols % 64 == 0) {
        char **col = realloc(t->col, (size_t)(t->ncols + 64) * sizeof *col);
        if (!col)
            return -1;
        t->col = col;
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
    t->nrows = st->ncases;
    for (long r = 0; r < t->nrows; r++) {
        t->cell[r] = calloc(TABLE_COLS_MAX, sizeof **t->cell);
        if (!t->cell[r]) {
            sweep_table_free(t);
            return gs_fail(e, "sweep: out of memory");
        }
    }
    char name[256];
    add_col(t, "case");
    for (int a = 0; a < st->naxes; a++) {
        text h = {0};
        axis_header(&h, st->axis[a].id);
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
            text v = {0};
            axis_value(&v, st->axis[a].id, st->axis[a].si[case_index(st, k, a)]);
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
        char *f = slurp(path, 1 << 24, NULL);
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
    tally_files(st, t);
    text out = {0}, tm = {0};
    tprintf(&out, "%s%s sweep collect\n# do: %s\n# %ld cases: %ld done, %ld failed, %ld not run\n", CSV_MAGIC,
            GS_VERSION, st->do_cmds, t->total, t->done, t->failed, t->total - t->done - t->failed);
    for (int c = 0; c < tab.ncols; c++) {
        tprintf(&out, c ? "," : "");
        csv_cell(&out, tab.col[c]);
    }
    tprintf(&out, "\n");
    for (long r = 0; r < tab.nrows; r++) {
        for (int c = 0; c < tab.ncols; c++) {
            tprintf(&out, c ? "," : "");
            csv_cell(&out, tab.cell[r][c]);
        }
        tprintf(&out, "\n");
    }
    sweep_table_free(&tab);
    tprintf(&tm, "%s%s sweep timings\ncase,wall [s],attempts\n", CSV_MAGIC, GS_VERSION);
    for (long k = 1; k <= st->ncases; k++) {
        char path[PATH_MAX + 64];
        sweep_case_path(st, k, "time", path, sizeof path);
        char *s = slurp(path, 256, NULL);
        if (s)
            s[strcspn(s, "\n")] = '\0';
        tprintf(&tm, "%ld,%s,%d\n", k, s && sweep_case_state(st, k) == CASE_DONE ? s : "",
                sweep_case_attempts(st, k));
        free(s);
    }
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/results.csv", st->dir);
    if (text_commit(&out, path, e) != GS_OK) {
        free(tm.s);
        return GS_ERR;
    }
    snprintf(path, sizeof path, "%s/timings.csv", st->dir);
    return text_commit(&tm, path, e);
}
