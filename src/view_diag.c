/* view_diag.c - the session layer's machines, tacho, TSA and indicators
 * (view_ops.h): each finds its signal, works out the speed and the mesh
 * order from the options and the signal's set, calls the numerics
 * (bearing.h, tacho.h, tsa.h, indicators.h) and puts what it derives into
 * the set.  Never prints. */
#include "dsp.h"
#include "view_ops.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bearing.h"
#include "indicators.h"
#include "session_ops.h"
#include "strutil.h"
#include "tacho.h"
#include "tsa.h"

/* ---- machines ------------------------------------------------------------ */

int machine_from_params(const gs_params *p, const char *teeth, machine *out, gs_err *e)
{
    machine m = {0};
    double f[4] = {params_num(p, P_BPFI), params_num(p, P_BPFO), params_num(p, P_BSF), params_num(p, P_FTF)};
    int nballs = (int)params_num(p, P_NBALLS);
    if (f[0] > 0 || f[1] > 0 || f[2] > 0 || f[3] > 0) {
        m.has_bearing = 1;
        m.bpfi = f[0], m.bpfo = f[1], m.bsf = f[2], m.ftf = f[3];
    } else if (nballs > 0) {
        if (!(params_num(p, P_DBALL) < params_num(p, P_DPITCH)))
            return gs_fail(e, "dball must be above 0 and below dpitch, got %g mm and %g mm",
                           params_num(p, P_DBALL) * 1e3, params_num(p, P_DPITCH) * 1e3);
        bearing_factors b;
        gs_err be;
        if (bearing_factors_compute(nballs, params_num(p, P_DBALL), params_num(p, P_DPITCH),
                                    params_num(p, P_BALL_CONTACT), &b, &be) != GS_OK)
            return gs_fail(e, "the bearing parameters: %s", be.msg);
        m.has_bearing = 1;
        m.bpfi = b.bpfi, m.bpfo = b.bpfo, m.bsf = b.bsf, m.ftf = b.ftf;
    }
    if (teeth && teeth[0]) {
        /* two stages, as the model's train: a one-stage machine would label
         * a second mesh it does not have */
        int z[4] = {0}, k = 0;
        const char *c = teeth;
        char *end = NULL;
        for (; k < 4; k++) {
            long v = strtol(c, &end, 10);
            if (end == c || v < 1 || v > 10000 || (*end && *end != ','))
                break;
            z[k] = (int)v;
            if (!*end) {
                k++;
                break;
            }
            c = end + 1;
        }
        if (k != 4 || !end || *end)
            return gs_fail(e, "teeth takes z1,z2,z3,z4 (whole numbers from 1 to 10000), got '%s'", teeth);
        m.has_gears = 1;
        memcpy(m.z, z, sizeof z);
    }
    *out = m;
    return GS_OK;
}

int machine_for_import(const gs_params *p, const machine_request *rq, machine *out, gs_err *e)
{
    gs_params q = *p;
    const opt_num *given[] = {&rq->bpfi, &rq->bpfo, &rq->bsf, &rq->ftf, &rq->nballs, &rq->dball, &rq->dpitch,
                              &rq->ball_contact};
    const param_id ids[] = {P_BPFI, P_BPFO, P_BSF, P_FTF, P_NBALLS, P_DBALL, P_DPITCH, P_BALL_CONTACT};
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++)
        if (given[i]->given)
            q.v[ids[i]].num = given[i]->v;
    gs_err me;
    if (machine_from_params(&q, rq->teeth.given ? rq->teeth.v : NULL, out, &me) != GS_OK)
        return gs_fail(e, "import: %s", me.msg);
    return GS_OK;
}

/* ---- tacho ----------------------------------------------------------------- */

static int number_of(const char *cmd, const char *key, const opt_text *t, double *v, gs_err *e)
{
    if (!t->given) {
        *v = NAN;
        return GS_OK;
    }
    char *end;
    *v = strtod(t->v, &end);
    if (end == t->v || *end || !isfinite(*v))
        return gs_fail(e, "%s: %s takes a number in the signal's unit, got '%s'", cmd, key, t->v);
    return GS_OK;
}

int view_tacho_compute(gs_session *s, const tacho_request *rq, tacho_op_result *r, gs_err *e)
{
    if (!rq->signal.given)
        return gs_fail(e, "tacho: signal= is required (the pulse train)");
    signal_view sv;
    if (view_find_signal(s, "tacho", rq->signal.v, &sv, e) != GS_OK)
        return GS_ERR;
    if (sv.per_sample)
        return gs_fail(e, "tacho: '%s' has no sampling rate (import it with fs=)", sv.ref[0] ? sv.ref : sv.name);
    if (sv.domain != DOM_TIME)
        return gs_fail(e, "tacho: '%s' is in the angle domain, not a pulse train in time", sv.name);
    double level, hyst;
    if (number_of("tacho", "level", &rq->level, &level, e) != GS_OK ||
        number_of("tacho", "hyst", &rq->hyst, &hyst, e) != GS_OK)
        return GS_ERR;
    const char *as = rq->as.given ? rq->as.v : "rpm";
    if (!sigset_name_ok(as))
        return gs_fail(e, "tacho: as= takes a name (a letter, then letters, digits, '_'), got '%s'", as);
    if (!strcmp(as, sv.name))
        return gs_fail(e, "tacho: as=%s would replace the pulse train itself: give another name", as);
    int ppr = rq->ppr.given ? (int)rq->ppr.v : 1;
    tacho_result t;
    gs_err te;
    if (tacho_compute(sv.x, sv.n, sv.fs, level, hyst, ppr, &t, &te) != GS_OK)
        return gs_fail(e, "tacho: %s", te.msg);
    char source[160];
    snprintf(source, sizeof source, "tacho of %s ppr=%d level=%g", sv.name, ppr, t.level);
    const char *set = sv.set ? sv.set->name : NULL;
    if (session_signal_put(s, set, as, "rpm", t.rpm, t.n, sv.fs, sv.t0, DOM_TIME, source, e) != GS_OK) {
        tacho_free(&t);
        return GS_ERR;
    }
    /* the set takes it as its speed: orders, maps, TSA and labels use it */
    gs_sigset *st = session_set_find(s, set);
    if (st) {
        st->speed = SPEED_SIGNAL;
        str_copy(st->speed_col, as, sizeof st->speed_col);
        snprintf(st->speed_source, sizeof st->speed_source, "tacho of %s ppr=%d", sv.name, ppr);
        str_copy(r->set, st->name, sizeof r->set);
    } else {
        r->set[0] = 0;
    }
    str_copy(r->name, as, sizeof r->name);
    r->pulses = t.pulses;
    r->rpm_min = t.rpm_min, r->rpm_max = t.rpm_max;
    r->level = t.level, r->hyst = t.hyst;
    return GS_OK;
}

/* ---- TSA ------------------------------------------------------------------- */

/* The shaft's speed relative to the reference shaft, and its mesh order,
 * from the machine: shaft 1 carries z1, shaft 2 z3 (its pinion, fm2), shaft
 * 3 z4. */
static int shaft_of(const char *cmd, const signal_view *sv, const tsa_opts *o, double *ratio, int *mesh,
                    gs_err *e)
{
    int shaft = o->shaft.given ? (int)o->shaft.v : 1;
    const machine *m = sv->set ? &sv->set->mach : NULL;
    int gears = m && m->has_gears;
    *ratio = 1;
    *mesh = 0;
    if (shaft != 1 && !gears)
        return gs_fail(e, "%s: shaft=%d needs a gear train, and '%s' has none (teeth= at import)", cmd, shaft,
                       sv->name);
    if (gears) {
        const int *z = m->z;
        if (shaft == 2)
            *ratio = (double)z[0] / z[1];
        else if (shaft == 3)
            *ratio = (double)z[0] / z[1] * z[2] / z[3];
        *mesh = shaft == 1 ? z[0] : shaft == 2 ? z[2] : z[3];
    }
    if (o->teeth.given)
        *mesh = (int)o->teeth.v;
    return GS_OK;
}

/* The speed in revolutions of the shaft per sample: spr=, rpm=, the set's
 * speed signal, its constant speed, in that order. */
static int speed_of(const char *cmd, const signal_view *sv, const tsa_opts *o, double ratio, double **sp,
                    double *sc, char *what, size_t n, gs_err *e)
{
    *sp = NULL;
    *sc = 0;
    if (o->spr.given) {
        *sc = 1 / o->spr.v;
        snprintf(what, n, "spr=%.9g samples per revolution", o->spr.v);
        return GS_OK;
    }
    if (sv->spr_const > 0) {
        *sc = ratio / sv->spr_const;
        snprintf(what, n, "the set's %s", sv->set ? sv->set->speed_source : "spr");
        return GS_OK;
    }
    if (sv->per_sample)
        return gs_fail(e, "%s: '%s' has no sampling rate: give spr= (samples per revolution of the shaft)",
                       cmd, sv->name);
    if (o->rpm.given) {
        *sc = o->rpm.v / (2 * PI) / sv->fs;
        snprintf(what, n, "rpm=%.9g", o->rpm.v * 60 / (2 * PI));
        return GS_OK;
    }
    if (sv->rpm) {
        double *v = malloc(sv->n * sizeof *v);
        if (!v)
            return gs_fail(e, "%s: out of memory for the speed", cmd);
        for (size_t i = 0; i < sv->n; i++)
            v[i] = sv->rpm[i] * ratio / 60 / sv->fs;
        *sp = v;
        snprintf(what, n, "the speed signal%s%s", sv->set && sv->set->speed_source[0] ? " " : "",
                 sv->set ? sv->set->speed_source : "");
        return GS_OK;
    }
    if (sv->rpm_const > 0) {
        *sc = sv->rpm_const * ratio / 60 / sv->fs;
        snprintf(what, n, "the constant %.9g rpm", sv->rpm_const);
        return GS_OK;
    }
    return gs_fail(e, "%s: '%s' has no speed: give rpm= (a constant speed), spr= (samples per "
                   "revolution), or make one with tacho", cmd, sv->name);
}

/* The TSA of sv as the options say; *mesh the mesh order (0: none). */
static int tsa_of(const char *cmd, const signal_view *sv, const tsa_opts *o, tsa_result *t, int *mesh,
                  char *what, size_t n, gs_err *e)
{
    double ratio, sc;
    double *sp;
    if (sv->domain != DOM_TIME)
        return gs_fail(e, "%s: '%s' is already in the angle domain", cmd, sv->name);
    if (shaft_of(cmd, sv, o, &ratio, mesh, e) != GS_OK ||
        speed_of(cmd, sv, o, ratio, &sp, &sc, what, n, e) != GS_OK)
        return GS_ERR;
    /* fewer than 2 samples per revolution: no order 1 below the Nyquist,
     * and revolutions without end to average (spr=1e-9 never returned) */
    double fastest = sc;
    for (size_t i = 0; sp && i < sv->n; i++)
        fastest = fmax(fastest, sp[i]);
    if (fastest > 0.5) {
        free(sp);
        return gs_fail(e, "%s: %s gives %.3g samples per revolution; a TSA needs at least 2", cmd, what,
                       1 / fastest);
    }
    gs_err te;
    int rc = tsa_compute(sv->x, sv->n, sp, sc, o->revs.given ? (size_t)o->revs.v : 0, t, &te);
    free(sp);
    if (rc != GS_OK)
        return gs_fail(e, "%s: %s", cmd, te.msg);
    return GS_OK;
}

int view_tsa_compute(gs_session *s, const tsa_request *rq, tsa_op_result *r, gs_err *e)
{
    memset(r, 0, sizeof *r);
    if (!rq->signal.given)
        return gs_fail(e, "tsa: signal= is required");
    signal_view sv;
    if (view_find_signal(s, "tsa", rq->signal.v, &sv, e) != GS_OK)
        return GS_ERR;
    if (strlen(sv.name) + 4 >= SIGSET_NAME_MAX)
        return gs_fail(e, "tsa: '%s' is too long a name to add _tsa to (at most %d characters)", sv.name,
                       SIGSET_NAME_MAX - 5);
    tsa_result t;
    int Z;
    if (tsa_of("tsa", &sv, &rq->t, &t, &Z, r->speed, sizeof r->speed, e) != GS_OK)
        return GS_ERR;
    tsa_parts p = {0};
    gs_err pe;
    if (Z > 0 && tsa_parts_compute(t.tsa, t.npr, Z, TSA_SHAFT_ORDERS, &p, &pe) != GS_OK) {
        tsa_free(&t);
        return gs_fail(e, "tsa: %s", pe.msg);
    }
    /* all four, or none: copies first, then the puts (each takes its copy) */
    static const char *const suffix[4] = {"_tsa", "_reg", "_res", "_dif"};
    static const char *const what[4] = {"tsa", "regular signal of the tsa", "residual signal of the tsa",
                                        "difference signal of the tsa"};
    double *src[4] = {t.tsa, p.reg, p.res, p.dif};
    const char *set = sv.set ? sv.set->name : NULL;
    int made = Z > 0 ? 4 : 1;
    for (int k = 0; k < made; k++) {
        double *x = malloc(t.npr * sizeof *x);
        if (!x) {
            tsa_free(&t), tsa_parts_free(&p);
            return gs_fail(e, "tsa: out of memory for the signals");
        }
        memcpy(x, src[k], t.npr * sizeof *x);
        char name[SIGSET_NAME_MAX], source[160];
        snprintf(name, sizeof name, "%s%s", sv.name, suffix[k]);
        snprintf(source, sizeof source, "%s of %s over %zu revolutions, mesh order %d", what[k], sv.name,
                 t.revs, Z);
        if (session_signal_put(s, set, name, sv.unit, x, t.npr, (double)t.npr, 0, DOM_ANGLE, source, e) !=
            GS_OK) {
            free(x);
            tsa_free(&t), tsa_parts_free(&p);
            return GS_ERR;
        }
        str_copy(r->names[k], name, sizeof r->names[k]);
    }
    if (set)
        str_copy(r->set, set, sizeof r->set);
    r->npr = t.npr, r->revs = t.revs, r->revs_avail = t.revs_avail, r->spr_max = t.spr_max;
    r->mesh_order = Z;
    tsa_free(&t), tsa_parts_free(&p);
    return GS_OK;
}

/* ---- indicators ------------------------------------------------------------ */

const char *const indicator_names[INDICATOR_ROWS] = {
    "rms", "peak", "crest", "kurtosis", "skewness", "fm0", "fm4", "m6a", "m8a", "na4", "nb4", "er", "ser",
    "iso_velocity",
};

int view_indicators_compute(const gs_session *s, const indicators_request *rq, indicators_table *out,
                            gs_err *e)
{
    memset(out, 0, sizeof *out);
    if (!rq->signal.given || !rq->signal.v[0])
        return gs_fail(e, "indicators: signal= is required (a LIST, comma separated)");
    const char *c = rq->signal.v;
    signal_view sv[INDICATOR_SIGNALS_MAX];
    int n = 0;
    while (*c) {
        const char *comma = strchr(c, ',');
        size_t len = comma ? (size_t)(comma - c) : strlen(c);
        char name[2 * SIGSET_NAME_MAX + 2];
        if (len == 0 || len >= sizeof name)
            return gs_fail(e, "indicators: signal= takes NAME,NAME,... , got '%s'", rq->signal.v);
        if (n == INDICATOR_SIGNALS_MAX)
            return gs_fail(e, "indicators: at most %d signals at once", INDICATOR_SIGNALS_MAX);
        memcpy(name, c, len);
        name[len] = 0;
        if (view_find_signal(s, "indicators", name, &sv[n], e) != GS_OK)
            return GS_ERR;
        n++;
        c = comma ? comma + 1 : c + len;
        if (comma && !*c)
            return gs_fail(e, "indicators: signal= takes NAME,NAME,... , got '%s'", rq->signal.v);
    }
    /* names as the table's header shows them: SET.NAME when from different sets */
    int mixed = 0;
    for (int i = 1; i < n; i++)
        mixed |= sv[i].set != sv[0].set;
    for (int i = 0; i < n; i++) {
        const signal_view *v = &sv[i];
        str_copy(out->name[i], mixed && v->ref[0] ? v->ref : v->name, sizeof out->name[i]);
        for (int k = 0; k < INDICATOR_ROWS; k++)
            out->v[i][k] = NAN;
        stat_indicators st;
        gs_err se;
        if (stat_indicators_compute(v->x, v->n, &st, &se) != GS_OK)
            return gs_fail(e, "indicators: '%s': %s", v->name, se.msg);
        double row[5] = {st.rms, st.peak, st.crest, st.kurtosis, st.skewness};
        memcpy(out->v[i], row, sizeof row);
        /* ISO 10816/20816: the rms velocity in 10-1000 Hz, mm/s, of an
         * acceleration sampled in time above 2 kHz (dsp.h); else none */
        double acc = view_accel_factor(v->unit), iso;
        gs_err ie;
        if (acc > 0 && v->domain == DOM_TIME && !v->per_sample &&
            iso_velocity_rms(v->x, v->n, v->fs, acc, &iso, &ie) == GS_OK)
            out->v[i][INDICATOR_ROWS - 1] = iso;
        /* the gear metrics need a TSA: an angle-domain signal of one
         * revolution is one; otherwise one is made, when a speed and a mesh
         * order are known */
        double ratio;
        int Z;
        gs_err ge;
        if (shaft_of("indicators", v, &rq->t, &ratio, &Z, &ge) != GS_OK)
            return gs_fail(e, "%s", ge.msg);
        if (Z <= 0) {
            snprintf(out->note[i], sizeof out->note[i], "%s: no gear metrics: no mesh order (teeth=)", out->name[i]);
            continue;
        }
        tsa_result t = {0};
        const double *tsa;
        size_t npr;
        char what[160];
        const sig_column *col = v->set ? sigset_find_const(v->set, v->name) : NULL;
        int is_tsa = col && !strncmp(col->source, "tsa of ", 7);
        if (v->domain == DOM_ANGLE && !is_tsa) {
            /* a regular, residual or difference signal: its moments are the
             * rows above; the gear metrics are of the whole average */
            snprintf(out->note[i], sizeof out->note[i], "%s: no gear metrics: it is not a tsa (they are "
                     "computed on the tsa itself)", out->name[i]);
            continue;
        }
        if (is_tsa && v->fs == (double)v->n) {
            tsa = v->x, npr = v->n;
            snprintf(out->note[i], sizeof out->note[i], "%s: gear metrics of the signal itself, an average of "
                     "one revolution at %zu points, mesh order %d", out->name[i], npr, Z);
        } else {
            if (tsa_of("indicators", v, &rq->t, &t, &Z, what, sizeof what, &ge) != GS_OK) {
                snprintf(out->note[i], sizeof out->note[i], "%s: no gear metrics: %.160s", out->name[i], ge.msg);
                continue;
            }
            tsa = t.tsa, npr = t.npr;
            snprintf(out->note[i], sizeof out->note[i], "%s: gear metrics from a tsa of %zu revolutions at %zu "
                     "points per revolution (%.100s), mesh order %d", out->name[i], t.revs, npr, what, Z);
        }
        gear_indicators g;
        if (gear_indicators_compute(tsa, npr, Z, &g, &ge) != GS_OK) {
            tsa_free(&t);
            return gs_fail(e, "indicators: '%s': %s", v->name, ge.msg);
        }
        tsa_free(&t);
        double gr[8] = {g.fm0, g.fm4, g.m6a, g.m8a, g.na4, g.nb4, g.er, g.ser};
        memcpy(out->v[i] + 5, gr, sizeof gr);
    }
    out->ncols = n;
    return GS_OK;
}
