/* session_ops.c - the session layer (see session_ops.h). */
#define _POSIX_C_SOURCE 200809L
#include "session_ops.h"
#include "strutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- parameters and session files ------------------------------------- */

/* The analyses' default signal must be one there can be: a run's, or one
 * the session imported (else it would fail only at the next spectrum). */
static int signal_param_check(const gs_session *s, const gs_params *p, gs_err *e)
{
    const char *name = params_text(p, P_SIGNAL);
    const char *dot = strchr(name, '.');
    const char *bare = dot ? dot + 1 : name;
    if (signal_find(bare) >= 0)
        return GS_OK;
    const char *best = NULL;
    int bestd = 1000;
    for (int k = 0; k < s->nsets; k++) {
        const gs_sigset *set = s->sets[k];
        for (size_t i = 0; i < set->ncols; i++) {
            const char *c = set->col[i].name;
            if (!strcmp(c, bare))
                return GS_OK;
            int d = edit_distance(bare, c);
            if (better_suggestion(bare, c, d, best, bestd)) {
                best = c;
                bestd = d;
            }
        }
    }
    for (int i = 0; i < S_COUNT; i++) {
        int d = edit_distance(bare, signal_name(i));
        if (better_suggestion(bare, signal_name(i), d, best, bestd)) {
            best = signal_name(i);
            bestd = d;
        }
    }
    if (best && close_enough(bare, bestd))
        return gs_fail(e, "signal must name a run signal or an imported one, got '%s' (did you mean "
                       "'%s'?)", name, best);
    return gs_fail(e, "signal must name a run signal or an imported one, got '%s' (signals lists "
                   "them after a run or an import)", name);
}

/* Everything a session's parameters must satisfy. */
static int session_params_check(const gs_session *s, const gs_params *p, gs_err *e)
{
    if (gearbox_check(p, e) != GS_OK)
        return GS_ERR;
    return signal_param_check(s, p, e);
}

int session_set_params(gs_session *s, const gs_params *next, gs_err *e)
{
    if (session_params_check(s, next, e) != GS_OK)
        return GS_ERR;
    if (!params_equal(next, &s->params))
        s->modified = 1;
    s->params = *next;
    return GS_OK;
}

int session_set_words(gs_session *s, int argc, char *const *words, gs_err *e)
{
    gs_params next = s->params;
    if (params_apply_words(&next, argc, words, e) != GS_OK)
        return GS_ERR;
    return session_set_params(s, &next, e);
}

int session_load_file(gs_session *s, const char *path, gs_err *e)
{
    gs_params p;
    if (session_load(path, &p, e) != GS_OK)
        return GS_ERR;
    gs_err why;
    if (signal_param_check(s, &p, &why) != GS_OK)
        return gs_fail(e, "%s: %s", path, why.msg);
    s->params = p;
    str_copy(s->path, path, sizeof s->path);
    session_name_from_path(path, s->name, sizeof s->name);
    s->modified = 0;
    return GS_OK;
}

int session_save_file(gs_session *s, const char *path, int *replaced, gs_err *e)
{
    if (!path || !path[0])
        path = s->path;
    if (!path[0])
        return gs_fail(e, "save needs a FILE: this session has not been saved yet "
                       "(for example: save mysession.gss)");
    file_target t;     /* refuses a path too long for target: never cut */
    if (file_target_open(path, &t, e) != GS_OK)
        return GS_ERR;
    char target[sizeof s->path];
    str_copy(target, path, sizeof target);
    int existed = t.kind == TARGET_FILE;
    if (session_save(&s->params, target, params_int(&s->params, P_OVERWRITE), e) != GS_OK)
        return GS_ERR;
    if (replaced)
        *replaced = existed;
    if (t.kind == TARGET_STREAM)
        return GS_OK;   /* a device or FIFO is no file to load it from: still unsaved */
    str_copy(s->path, target, sizeof s->path);
    session_name_from_path(target, s->name, sizeof s->name);
    s->modified = 0;
    return GS_OK;
}

/* ---- the dynamic model ------------------------------------------------- */

int session_run_params(const gs_session *s, const run_request *rq, gs_params *out, gs_err *e)
{
    const char *val[] = {rq->duration, rq->fs, rq->speed, rq->runup, rq->settle, rq->solver};
    static const param_id ids[] = {P_DURATION, P_FS, P_SPEED, P_RUNUP, P_SETTLE, P_SOLVER};
    gs_params p = s->params;
    gs_err pe;
    for (int i = 0; i < 6; i++) {
        if (!val[i])
            continue;
        param_value v;
        if (param_parse(ids[i], val[i], &v, &pe) != GS_OK)
            return gs_fail(e, "run: %s", pe.msg);
        p.v[ids[i]] = v;
    }
    /* a run-up is a speed profile: it needs the motor to follow it */
    if (rq->runup && !p.v[P_RUNUP].off)
        p.v[P_DRIVE].num = 1;
    if (!p.v[P_RUNUP].off && params_int(&p, P_DRIVE) == 0)
        return gs_fail(e, "run: runup is set but drive is torque, which keeps the speed constant "
                       "(set drive speed, or give runup= to run)");
    if (gearbox_check(&p, &pe) != GS_OK)
        return gs_fail(e, "run: %s", pe.msg);
    *out = p;
    return GS_OK;
}

int session_run(gs_session *s, const gs_params *p, const char *as, const gs_hooks *h, run_result *r,
                gs_err *e)
{
    static const gs_hooks none;
    if (!h)
        h = &none;
    memset(r, 0, sizeof *r);
    if (!as || !as[0])
        as = "run";
    if (!sigset_name_ok(as))
        return gs_fail(e, "run: as must be a set name (a letter, then letters, digits or _, at most %d), "
                       "got '%s'", SIGSET_NAME_MAX - 1, as);
    if (session_set_find(s, as) && !session_set_find(s, as)->from_run)
        return gs_fail(e, "run: '%s' is an imported set; drop it first or run as=ANOTHER", as);
    {
        /* the samples kept: from settle to the end */
        double dur = params_num(p, P_DURATION) - params_num(p, P_SETTLE), fs = params_num(p, P_FS);
        size_t n = (size_t)(fmax(dur, 0) * fs) + 1;
        if (session_sets_bytes(s, as) > 0 &&
            session_memory_check(s, "run", as, signal_set_bytes(n), e) != GS_OK)
            return GS_ERR;
    }
    /* the model is built from a session whose parameters are the run's */
    gs_params saved = s->params;
    s->params = *p;
    gearbox_model m;
    int rc = gearbox_model_build(&s->stiffness, &s->params, &m, e);
    s->params = saved;
    if (rc != GS_OK)
        return GS_ERR;

    run_config c = {
        .solver = (solver_kind)params_int(p, P_SOLVER),
        .rtol = params_num(p, P_RTOL),
        .atol = params_num(p, P_ATOL),
        .duration = params_num(p, P_DURATION),
        .fs = params_num(p, P_FS),
        .settle = params_num(p, P_SETTLE),
        .maxmem = params_num(p, P_MAXMEM),
        .interrupt = h->interrupt,
        .progress = h->progress,
        .progress_arg = h->arg,
        .progress_every = h->progress_every,
    };
    signal_set sig;
    if (gearbox_run(&m, &c, &sig, &r->report, e) != GS_OK)
        return GS_ERR;
    gs_sigset set;
    memset(&set, 0, sizeof set);
    str_copy(set.name, as, sizeof set.name);
    set.from_run = 1;
    str_copy(set.format, "model", sizeof set.format);
    snprintf(set.origin, sizeof set.origin, "the model (session %s)", s->name);
    set.run = malloc(sizeof *set.run);
    if (!set.run) {
        signal_set_free(&sig);
        return gs_fail(e, "run: out of memory");
    }
    *set.run = sig;
    set.speed = SPEED_SIGNAL;
    str_copy(set.speed_col, "rpm1", sizeof set.speed_col);
    str_copy(set.speed_source, "the run's rpm1", sizeof set.speed_source);
    set.mach.has_gears = 1;
    set.mach.z[0] = params_int(p, P_Z1);
    set.mach.z[1] = params_int(p, P_Z2);
    set.mach.z[2] = params_int(p, P_Z3);
    set.mach.z[3] = params_int(p, P_Z4);
    if (session_set_insert_params(s, &set, p, e) != GS_OK) {
        sigset_free(&set);
        return GS_ERR;
    }
    str_copy(s->last_run, as, sizeof s->last_run);
    s->run_params = *p;
    s->run_base = s->params;
    r->samples = sig.n;
    r->fs = c.fs;
    r->contact_loss[0] = sig.contact_loss[0];
    r->contact_loss[1] = sig.contact_loss[1];
    return GS_OK;
}
