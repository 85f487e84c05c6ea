/* sweep_engine.c - the engines of a study (sweep.h): a local pool of
 * gearscope processes, GNU Parallel, a Slurm job array, and the status. */
#define _GNU_SOURCE
#include "sweep.h"
#include "sweep_int.h"
#include "strutil.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

static void nap(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
}

/* ---- engines ------------------------------------------------------------------- */

void sweep_tally_files(const sweep_study *st, sweep_tally *t)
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
    double start = sweep_now();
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
        if (h && h->progress && sweep_now() - last_progress > 0.2) {
            sweep_tally_files(st, t);
            t->wall = sweep_now() - start;
            h->progress(h->arg, t);
            last_progress = sweep_now();
        }
        if (!reaped)
            nap(20);
    }
    free(pids);
    free(which);
    long ran = t->ran, skipped = t->skipped;
    sweep_tally_files(st, t);
    t->ran = ran;
    t->skipped = skipped;
    t->wall = sweep_now() - start;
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
    double start = sweep_now();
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
    sweep_tally_files(st, t);
    t->skipped = before;
    t->ran = st->ncases - before;
    t->wall = sweep_now() - start;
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
    sweep_text arr = {0};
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
            sweep_printf(&arr, "%s%ld", arr.len ? "," : "", first);
            if (prev > first)
                sweep_printf(&arr, "-%ld", prev);
            first = 0;
        }
    }
    if (!todo) {
        free(arr.s);
        sweep_tally_files(st, t);
        return GS_OK;
    }
    sweep_printf(&arr, "%%%d", jobs < 1 ? 1 : jobs);
    char qexe[2 * PATH_MAX + 8], qdir[2 * PATH_MAX + 8], path[PATH_MAX + 32];
    if (sh_quote(exe, qexe, sizeof qexe) != GS_OK || sh_quote(st->dir, qdir, sizeof qdir) != GS_OK) {
        free(arr.s);
        return gs_fail(e, "sweep: the program's or the study's path is too long");
    }
    sweep_text sc = {0};
    sweep_printf(&sc, "#!/bin/sh\n# gearscope sweep: one array task per case (written by gearscope; every path quoted)\n"
            "exec %s --case %s \"$SLURM_ARRAY_TASK_ID\"\n", qexe, qdir);
    snprintf(path, sizeof path, "%s/sweep.sbatch", st->dir);
    if (sweep_text_commit(&sc, path, e) != GS_OK) {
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
    sweep_text jt = {0};
    sweep_printf(&jt, "%s\n", out);
    if (sweep_text_commit(&jt, path, e) != GS_OK)
        return GS_ERR;
    sweep_tally_files(st, t);
    t->ran = todo;
    return GS_OK;
}

int sweep_status(const sweep_study *st, sweep_tally *t, gs_err *e)
{
    memset(t, 0, sizeof *t);
    char path[PATH_MAX + 32];
    snprintf(path, sizeof path, "%s/slurm.job", st->dir);
    char *job = sweep_slurp(path, 256, NULL);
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
        /* a queued task: running or pending as squeue says (a started
         * case on another host reads interrupted from the files alone) */
        if (queued && queued[k] && s != CASE_DONE && s != CASE_FAILED)
            s = queued[k] == 'R' ? CASE_RUNNING : CASE_PENDING;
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

