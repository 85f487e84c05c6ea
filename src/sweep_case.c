/* sweep_case.c - one case of a study (sweep.h): whether it is done,
 * running or failed, from its files; its start (the attempts file), its
 * error, and its result (features.csv, written atomically, ending with the
 * completion marker). */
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

