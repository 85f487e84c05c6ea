/* sigset.c - see sigset.h */
#include "sigset.h"
#include "strutil.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

int sigset_name_ok(const char *name)
{
    if (!name || !isalpha((unsigned char)name[0]) || strlen(name) >= SIGSET_NAME_MAX)
        return 0;
    for (const char *c = name; *c; c++)
        if (!isalnum((unsigned char)*c) && *c != '_')
            return 0;
    return 1;
}

static const sig_column *find(const gs_sigset *s, const char *name)
{
    for (size_t i = 0; i < s->ncols; i++)
        if (!strcmp(s->col[i].name, name))
            return &s->col[i];
    return NULL;
}

sig_column *sigset_find(gs_sigset *s, const char *name)
{
    return (sig_column *)find(s, name);
}

const sig_column *sigset_find_const(const gs_sigset *s, const char *name)
{
    return find(s, name);
}

static void fill(sig_column *c, const char *name, const char *unit, double *x, size_t n, double fs,
                 double t0, sig_domain dom, const char *source)
{
    memset(c, 0, sizeof *c);
    str_copy(c->name, name, sizeof c->name);
    str_copy(c->unit, unit ? unit : "", sizeof c->unit);
    str_copy(c->source, source ? source : "", sizeof c->source);
    c->x = x;
    c->n = n;
    c->fs = fs;
    c->t0 = t0;
    c->domain = dom;
}

static int check(const char *name, size_t n, gs_err *e)
{
    if (!sigset_name_ok(name))
        return gs_fail(e, "'%s' is not a signal name: a letter, then letters, digits or _, at most %d",
                       name ? name : "", SIGSET_NAME_MAX - 1);
    if (n == 0)
        return gs_fail(e, "signal '%s' has no samples", name);
    return GS_OK;
}

int sigset_add(gs_sigset *s, const char *name, const char *unit, double *x, size_t n, double fs,
               double t0, sig_domain dom, const char *source, gs_err *e)
{
    if (check(name, n, e) != GS_OK)
        return GS_ERR;
    if (find(s, name) || (s->run && signal_find(name) >= 0))
        return gs_fail(e, "set '%s' already has a signal '%s'", s->name, name);
    if (s->ncols == SIGSET_COLS_MAX)
        return gs_fail(e, "set '%s' holds %d signals, the most a set can (drop some)", s->name,
                       SIGSET_COLS_MAX);
    fill(&s->col[s->ncols++], name, unit, x, n, fs, t0, dom, source);
    return GS_OK;
}

int sigset_put(gs_sigset *s, const char *name, const char *unit, double *x, size_t n, double fs,
               double t0, sig_domain dom, const char *source, gs_err *e)
{
    sig_column *c = sigset_find(s, name);
    if (!c)
        return sigset_add(s, name, unit, x, n, fs, t0, dom, source, e);
    if (check(name, n, e) != GS_OK)
        return GS_ERR;
    free(c->x);
    fill(c, name, unit, x, n, fs, t0, dom, source);
    return GS_OK;
}

int sigset_remove(gs_sigset *s, const char *name, gs_err *e)
{
    sig_column *c = sigset_find(s, name);
    if (!c)
        return gs_fail(e, "set '%s' has no signal '%s'", s->name, name);
    free(c->x);
    size_t i = (size_t)(c - s->col);
    memmove(&s->col[i], &s->col[i + 1], (s->ncols - i - 1) * sizeof *c);
    s->ncols--;
    return GS_OK;
}

size_t sigset_bytes(const gs_sigset *s)
{
    size_t b = s->run ? signal_set_bytes(s->run->n) : 0;
    for (size_t i = 0; i < s->ncols; i++)
        b += s->col[i].n * sizeof(double);
    return b;
}

void sigset_free(gs_sigset *s)
{
    for (size_t i = 0; i < s->ncols; i++)
        free(s->col[i].x);
    if (s->run) {
        signal_set_free(s->run);
        free(s->run);
    }
    memset(s, 0, sizeof *s);
}
