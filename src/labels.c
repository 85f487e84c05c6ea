/* labels.c - see labels.h.
 *
 * One candidate list per peak, from every source the machine has; the
 * simplest candidate (lowest harmonic number plus sideband order) wins,
 * and every other candidate at exactly its frequency is joined to it by
 * '=' -- the gear rule of issue 5 (its first form is kept as the reference in
 * tests/unit/test_diag.c), extended to a bearing and to quefrencies. */
#include "labels.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CANDS_MAX 48
#define HARM_MAX 5          /* shaft, mesh and defect harmonics, rahmonics */
#define SIDE_MAX 3          /* shaft-rate sidebands */

typedef struct cand {
    double at;              /* the source's exact abscissa */
    int complexity;
    int order;              /* generation order breaks ties */
    char name[32];
} cand;

typedef struct cands {
    cand c[CANDS_MAX];
    int n;
} cands;

static void add(cands *cs, double at, int complexity, const char *name)
{
    if (cs->n >= CANDS_MAX)
        return;
    cand *c = &cs->c[cs->n];
    c->at = at;
    c->complexity = complexity;
    c->order = cs->n;
    snprintf(c->name, sizeof c->name, "%s", name);
    cs->n++;
}

static int cmp(const void *a, const void *b)
{
    const cand *p = a, *q = b;
    if (p->complexity != q->complexity)
        return p->complexity - q->complexity;
    return p->order - q->order;
}

static void multiple(char *buf, size_t n, int k, const char *what)
{
    if (k == 1)
        snprintf(buf, n, "%s", what);
    else
        snprintf(buf, n, "%d%s", k, what);
}

/* The machine's lines in Hz (or orders, with fr = 1): shafts, meshes, and
 * the bearing's defect lines on the reference shaft. */
typedef struct lines {
    int nshaft;
    double fr[3];
    const char *fr_name[3];
    int nmesh;
    double fm[2];
    int bearing;
    double defect[4];
} lines;

static const char *const defect_name[4] = {"BPFO", "BPFI", "BSF", "FTF"};

static void lines_of(const machine *m, double fr, lines *l)
{
    memset(l, 0, sizeof *l);
    if (m->has_gears) {
        kinematics k;
        kinematics_at(fr * 60, m->z[0], m->z[1], m->z[2], m->z[3], &k);
        l->nshaft = 3;
        for (int j = 0; j < 3; j++)
            l->fr[j] = k.fr[j];
        l->fr_name[0] = "fr1", l->fr_name[1] = "fr2", l->fr_name[2] = "fr3";
        l->nmesh = 2;
        l->fm[0] = k.fm[0], l->fm[1] = k.fm[1];
    } else {
        /* a bearing alone turns with one shaft, "fr" */
        l->nshaft = 1;
        l->fr[0] = fr;
        l->fr_name[0] = "fr";
    }
    if (m->has_bearing) {
        l->bearing = 1;
        double f[4] = {m->bpfo, m->bpfi, m->bsf, m->ftf};
        for (int j = 0; j < 4; j++)
            l->defect[j] = f[j] > 0 ? f[j] * fr : 0;
    }
}

/* Candidates for a peak at f in Hz (or orders). */
static void cands_hz(const lines *l, double f, double tol, cands *cs)
{
    static const int mesh_shafts[2][2] = {{0, 1}, {1, 2}};
    char name[32], base[16], side[16];
    for (int j = 0; j < l->nshaft; j++)
        for (int h = 1; h <= HARM_MAX; h++)
            if (fabs(f - h * l->fr[j]) <= tol) {
                multiple(name, sizeof name, h, l->fr_name[j]);
                add(cs, h * l->fr[j], h, name);
            }
    /* meshes: every harmonic up to the peak (and one past: its lower sidebands) */
    for (int m = 0; m < l->nmesh; m++) {
        int hmax = (int)floor((f + SIDE_MAX * l->fr[mesh_shafts[m][0]] + tol) / l->fm[m]);
        for (int h = 1; h <= hmax + 1; h++) {
            double fh = h * l->fm[m];
            multiple(base, sizeof base, h, m ? "fm2" : "fm1");
            if (fabs(f - fh) <= tol)
                add(cs, fh, h, base);
            for (int s = 0; s < 2; s++) {
                int j = mesh_shafts[m][s];
                for (int q = 1; q <= SIDE_MAX; q++)
                    for (int sign = -1; sign <= 1; sign += 2)
                        if (fabs(f - (fh + sign * q * l->fr[j])) <= tol) {
                            multiple(side, sizeof side, q, l->fr_name[j]);
                            snprintf(name, sizeof name, "%s%c%s", base, sign > 0 ? '+' : '-', side);
                            add(cs, fh + sign * q * l->fr[j], h + q + 1, name);
                        }
            }
        }
    }
    if (!l->bearing)
        return;
    /* the bearing turns with the reference shaft: its sidebands are at
     * multiples of fr (fr1 when there is a gear train) */
    for (int d = 0; d < 4; d++) {
        if (l->defect[d] <= 0)
            continue;
        for (int h = 1; h <= HARM_MAX; h++) {
            double fh = h * l->defect[d], bt = fmax(tol, LABEL_BEARING_SLIP * fh);
            multiple(base, sizeof base, h, defect_name[d]);
            if (fabs(f - fh) <= bt)
                add(cs, fh, h, base);
            /* the cage and the ball spin are not modulated by the shaft
             * (a spall on a ball or cage is carried round by the cage,
             * FTF); only the race lines get shaft-rate sidebands */
            if (d > 1)
                continue;
            for (int q = 1; q <= SIDE_MAX; q++)
                for (int sign = -1; sign <= 1; sign += 2)
                    if (fabs(f - (fh + sign * q * l->fr[0])) <= bt) {
                        multiple(side, sizeof side, q, l->fr_name[0]);
                        snprintf(name, sizeof name, "%s%c%s", base, sign > 0 ? '+' : '-', side);
                        add(cs, fh + sign * q * l->fr[0], h + q + 1, name);
                    }
        }
    }
}

/* Candidates for a peak at quefrency q (s): rahmonics k/f of the shafts'
 * and the defects' frequencies, "kT(fr1)", "kT(BPFI)". */
static void cands_quefrency(const lines *l, double q, double tol, cands *cs)
{
    char name[32], what[16];
    for (int j = 0; j < l->nshaft; j++)
        for (int k = 1; k <= HARM_MAX; k++)
            if (fabs(q - k / l->fr[j]) <= tol) {
                snprintf(what, sizeof what, "T(%s)", l->fr_name[j]);
                multiple(name, sizeof name, k, what);
                add(cs, k / l->fr[j], k, name);
            }
    if (!l->bearing)
        return;
    for (int d = 0; d < 4; d++) {
        if (l->defect[d] <= 0)
            continue;
        for (int k = 1; k <= HARM_MAX; k++)
            if (fabs(q - k / l->defect[d]) <= fmax(tol, LABEL_BEARING_SLIP * k / l->defect[d])) {
                snprintf(what, sizeof what, "T(%s)", defect_name[d]);
                multiple(name, sizeof name, k, what);
                add(cs, k / l->defect[d], k, name);
            }
    }
}

static void write_label(spectral_peak *p, cands *cs)
{
    qsort(cs->c, (size_t)cs->n, sizeof cs->c[0], cmp);
    p->label[0] = 0;
    size_t used = 0;
    for (int j = 0, named = 0; j < cs->n && named < 4; j++) {
        if (fabs(cs->c[j].at - cs->c[0].at) > 1e-9 * fabs(cs->c[0].at))
            continue;
        int w = snprintf(p->label + used, sizeof p->label - used, "%s%s", named++ ? "=" : "",
                         cs->c[j].name);
        if (w < 0 || (size_t)w >= sizeof p->label - used)
            break;
        used += (size_t)w;
    }
}

size_t peaks_label_machine(spectral_peak *p, size_t n, const machine *m, double shaft_hz, double tol,
                           label_domain d)
{
    for (size_t i = 0; i < n; i++)
        p[i].label[0] = 0;
    if (!m || (!m->has_gears && !m->has_bearing))
        return 0;
    /* in orders the reference shaft turns once per unit of the abscissa */
    double fr = d == LABEL_ORDER ? 1 : shaft_hz;
    if (!(fr > 0))
        return 0;
    lines l;
    lines_of(m, fr, &l);
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        cands cs = {.n = 0};
        if (d == LABEL_QUEFRENCY)
            cands_quefrency(&l, p[i].freq, tol, &cs);
        else
            cands_hz(&l, p[i].freq, tol, &cs);
        if (cs.n == 0)
            continue;
        write_label(&p[i], &cs);
        k += p[i].label[0] != 0;
    }
    return k;
}
