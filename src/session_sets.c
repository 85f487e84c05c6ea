/* session_sets.c - the session's signal sets: find, insert, drop, and the
 * derived signals the analyses add (see session_ops.h). */
#define _POSIX_C_SOURCE 200809L
#include "session_ops.h"
#include "strutil.h"

#include <stdlib.h>
#include <string.h>

static int set_index(const gs_session *s, const char *name)
{
    if (!name || !name[0])
        return s->current;
    for (int i = 0; i < s->nsets; i++)
        if (!strcmp(s->sets[i]->name, name))
            return i;
    return -1;
}

gs_sigset *session_set_find(gs_session *s, const char *name)
{
    int i = set_index(s, name);
    return i < 0 ? NULL : s->sets[i];
}

const gs_sigset *session_set_find_const(const gs_session *s, const char *name)
{
    int i = set_index(s, name);
    return i < 0 ? NULL : s->sets[i];
}

const signal_set *session_last_run(const gs_session *s)
{
    const gs_sigset *set = s->last_run[0] ? session_set_find_const(s, s->last_run) : NULL;
    return set && set->run && set->run->n ? set->run : NULL;
}

size_t session_sets_bytes(const gs_session *s, const char *except)
{
    size_t b = 0;
    for (int i = 0; i < s->nsets; i++)
        if (!except || strcmp(s->sets[i]->name, except))
            b += sigset_bytes(s->sets[i]);
    return b;
}

static double maxmem_of(const gs_session *s)
{
    return params_num(&s->params, P_MAXMEM);
}

int session_memory_check(const gs_session *s, const char *cmd, const char *replacing, size_t need, gs_err *e)
{
    size_t others = session_sets_bytes(s, replacing);
    double cap = maxmem_of(s);
    if ((double)(others + need) > cap)
        return gs_fail(e, "%s: the signals would take %.2f MiB, and with the %.2f MiB the other sets hold "
                       "that is more than maxmem %.2f MiB (drop a set, or raise maxmem)", cmd,
                       (double)need / 1048576, (double)others / 1048576, cap / 1048576);
    return GS_OK;
}

void session_set_stamp(gs_session *s, gs_sigset *set)
{
    set->serial = ++s->serial;
    for (size_t i = 0; i < set->ncols; i++)
        set->col[i].serial = set->serial;
}

int session_set_insert_params(gs_session *s, gs_sigset *set, const gs_params *run_params, gs_err *e)
{
    if (!sigset_name_ok(set->name))
        return gs_fail(e, "'%s' is not a set name: a letter, then letters, digits or _, at most %d",
                       set->name, SIGSET_NAME_MAX - 1);
    int at = set_index(s, set->name);
    if (at < 0 && s->nsets == SESSION_SETS_MAX)
        return gs_fail(e, "the session holds %d signal sets, the most it can (drop one: signals lists them)",
                       SESSION_SETS_MAX);
    if (session_memory_check(s, set->from_run ? "run" : "import", set->name, sigset_bytes(set), e) != GS_OK)
        return GS_ERR;
    gs_sigset *heap = malloc(sizeof *heap);
    gs_params *pp = run_params ? malloc(sizeof *pp) : NULL;
    if (!heap || (run_params && !pp)) {
        free(heap);
        free(pp);
        return gs_fail(e, "out of memory");
    }
    *heap = *set;
    if (pp)
        *pp = *run_params;
    session_set_stamp(s, heap);
    if (at >= 0) {
        sigset_free(s->sets[at]);
        free(s->sets[at]);
        free(s->set_params[at]);
    } else {
        at = s->nsets++;
    }
    s->sets[at] = heap;
    s->set_params[at] = pp;
    s->current = at;
    memset(set, 0, sizeof *set);
    return GS_OK;
}

int session_set_insert(gs_session *s, gs_sigset *set, gs_err *e)
{
    return session_set_insert_params(s, set, NULL, e);
}

const gs_params *session_params_of_set(const gs_session *s, const gs_sigset *set)
{
    for (int i = 0; i < s->nsets; i++)
        if (s->sets[i] == set)
            return s->set_params[i];
    return NULL;
}

int session_drop(gs_session *s, const char *what, gs_err *e)
{
    char setname[SIGSET_NAME_MAX * 2];
    str_copy(setname, what ? what : "", sizeof setname);
    char *dot = strchr(setname, '.');
    if (dot)
        *dot = 0;
    int i = set_index(s, setname[0] ? setname : "\001");
    if (i < 0)
        return gs_fail(e, "drop: no signal set '%s' (signals lists them)", setname);
    if (dot) {
        gs_sigset *set = s->sets[i];
        if (set->run && signal_find(dot + 1) >= 0)
            return gs_fail(e, "drop: '%s' is one of the run's own signals; drop the set '%s' instead",
                           dot + 1, set->name);
        gs_err se;
        if (sigset_remove(set, dot + 1, &se) != GS_OK)
            return gs_fail(e, "drop: %s", se.msg);
        return GS_OK;
    }
    if (!strcmp(s->sets[i]->name, s->last_run))
        s->last_run[0] = 0;
    sigset_free(s->sets[i]);
    free(s->sets[i]);
    free(s->set_params[i]);
    memmove(&s->sets[i], &s->sets[i + 1], (size_t)(s->nsets - i - 1) * sizeof s->sets[0]);
    memmove(&s->set_params[i], &s->set_params[i + 1], (size_t)(s->nsets - i - 1) * sizeof s->set_params[0]);
    s->nsets--;
    if (s->current == i)
        s->current = s->nsets - 1;
    else if (s->current > i)
        s->current--;
    return GS_OK;
}

int session_signal_put(gs_session *s, const char *setname, const char *name, const char *unit, double *x,
                       size_t n, double fs, double t0, sig_domain dom, const char *source, gs_err *e)
{
    gs_sigset *set = session_set_find(s, setname);
    if (!set)
        return gs_fail(e, "no signal set '%s' (signals lists them)", setname ? setname : "");
    if (set->run && signal_find(name) >= 0)
        return gs_fail(e, "'%s' is one of the run's own signals: name the new one otherwise (as=NAME)", name);
    const sig_column *old = sigset_find_const(set, name);
    size_t need = n * sizeof(double), freed = old ? old->n * sizeof(double) : 0;
    size_t others = session_sets_bytes(s, set->name) + sigset_bytes(set) - freed;
    double cap = maxmem_of(s);
    if ((double)(others + need) > cap)
        return gs_fail(e, "'%s' would take %.2f MiB, and with the %.2f MiB the sets hold that is more than "
                       "maxmem %.2f MiB (drop a set or a signal, or raise maxmem)", name,
                       (double)need / 1048576, (double)others / 1048576, cap / 1048576);
    if (sigset_put(set, name, unit, x, n, fs, t0, dom, source, e) != GS_OK)
        return GS_ERR;
    sigset_find(set, name)->serial = ++s->serial;
    return GS_OK;
}

void session_sets_free(gs_session *s)
{
    for (int i = 0; i < s->nsets; i++) {
        sigset_free(s->sets[i]);
        free(s->sets[i]);
        free(s->set_params[i]);
    }
    s->nsets = 0;
    s->current = -1;
    s->last_run[0] = 0;
}

int view_current(const gs_session *s, const view_meta *m)
{
    const gs_sigset *set = session_set_find_const(s, m->set[0] ? m->set : "\001");
    if (!set)
        return 0;
    if (set->run && signal_find(m->signal) >= 0)
        return set->serial == m->serial;
    const sig_column *c = sigset_find_const(set, m->signal);
    return c && c->serial == m->serial;
}
