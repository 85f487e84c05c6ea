/* stiffness.c - TVMS tables (see stiffness.h). */
#include "stiffness.h"

#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_spline.h>

double mesh_stiffness_direct(const pair_geom *nominal, const pair_geom *p, double beta,
                             int foundation, int *pairs_in_contact)
{
    const double rb1 = p->g1.rb, pb = p->pb;
    /* moving the centres turns the line of action and with it the pinion's
     * tangency point: every contact shifts by -rb1 (alpha_w(a) - alpha_w(a0)) */
    double roll = rb1 * (beta - (p->alpha_w - nominal->alpha_w));
    double off = roll - pb * floor(roll / pb);
    /* a pair enters at s0 exactly when roll is a multiple of pb: keep that
     * instant on the entering side whatever the rounding of roll / pb */
    if (off > pb * (1 - 1e-12) || off < 0)
        off = 0;
    double base = nominal->s0 + off;
    double k = 0;
    int n = 0;
    int jmax = (int)ceil((p->s1 - p->s0) / pb) + 2;
    for (int j = -jmax; j <= jmax; j++) {
        double s = base + j * pb;
        if (s < p->s0 || s > p->s1)
            continue;
        k += pair_stiffness_at(p, s, foundation);
        n++;
    }
    if (pairs_in_contact)
        *pairs_in_contact = n;
    return k;
}

int mesh_table_build(mesh_table *t, const pair_geom *nominal, double ecc, double gamma,
                     int points_per_cycle, int foundation, gs_err *e)
{
    if (points_per_cycle < 2)
        return gs_fail(e, "a stiffness table needs at least 2 points per mesh cycle");
    if (ecc < 0)
        return gs_fail(e, "eccentricity must not be negative");
    const int z1 = nominal->g1.z;
    const int cycles = ecc > 0 ? z1 : 1;
    const int n = cycles * points_per_cycle;
    pair_geom near, far;
    if (ecc > 0) {
        /* the whole range of centre distances must be a valid mesh */
        if (pair_geom_init(&far, &nominal->g1, &nominal->g2, nominal->a + ecc, e) != GS_OK ||
            pair_geom_init(&near, &nominal->g1, &nominal->g2, nominal->a - ecc, e) != GS_OK)
            return GS_ERR;
    }
    double *k = malloc((size_t)(n + 1) * sizeof *k);
    if (!k)
        return gs_fail(e, "out of memory for a %d-point stiffness table", n);

    mesh_table r;
    r.n = n;
    r.period = 2 * PI * cycles / z1;
    r.scale = n / r.period;
    r.k = k;
    r.ecc = ecc;
    r.gamma = gamma;
    r.eps_min = r.eps_max = nominal->eps;
    double sum = 0;
    r.k_min = INFINITY;
    r.k_max = -INFINITY;
    for (int i = 0; i < n; i++) {
        double beta = r.period * i / n;
        pair_geom p = *nominal;
        if (ecc > 0 &&
            pair_geom_init(&p, &nominal->g1, &nominal->g2,
                           nominal->a + ecc * cos(beta + gamma), e) != GS_OK) {
            free(k);
            return GS_ERR;
        }
        if (p.eps < r.eps_min)
            r.eps_min = p.eps;
        if (p.eps > r.eps_max)
            r.eps_max = p.eps;
        k[i] = mesh_stiffness_direct(nominal, &p, beta, foundation, NULL);
        sum += k[i];
        if (k[i] < r.k_min)
            r.k_min = k[i];
        if (k[i] > r.k_max)
            r.k_max = k[i];
    }
    k[n] = k[0];
    r.k_mean = sum / n;
    *t = r;
    return GS_OK;
}

void mesh_table_free(mesh_table *t)
{
    free(t->k);
    t->k = NULL;
    t->n = 0;
}

/* ---- mesh_eval ------------------------------------------------------- */

int mesh_eval_build(mesh_eval *m, const pair_geom *nominal, double ecc, double gamma,
                    int points_per_cycle, int foundation, gs_err *e)
{
    memset(m, 0, sizeof *m);
    m->nominal = *nominal;
    m->ecc = ecc;
    m->gamma = gamma;
    m->rbs = nominal->g1.rb + nominal->g2.rb;
    m->tip2 = sqrt(nominal->g2.ra * nominal->g2.ra - nominal->g2.rb * nominal->g2.rb);
    m->nodes = ecc > 0 ? 3 : 1;
    pair_geom at[3];
    double as[3] = {nominal->a - ecc, nominal->a, nominal->a + ecc};
    for (int i = 0; i < 3; i++)
        if (pair_geom_init(&at[i], &nominal->g1, &nominal->g2, m->nodes == 3 ? as[i] : nominal->a, e) != GS_OK)
            return GS_ERR;
    /* the span of contact positions over every centre distance: s0 is
     * lowest at a0 - e (shortest line of action), s1 does not move */
    m->s_lo = at[0].s0 - 1e-3 * nominal->pb;
    m->s_hi = nominal->s1 + 1e-3 * nominal->pb;
    int n = (int)ceil(points_per_cycle * (m->s_hi - m->s_lo) / nominal->pb) + 1;
    if (n < 8)
        n = 8;
    double *x = malloc(2 * (size_t)n * sizeof *x);
    if (!x)
        return gs_fail(e, "out of memory");
    double *y = x + n;
    for (int k = 0; k < m->nodes; k++) {
        const pair_geom *p = m->nodes == 3 ? &at[k] : nominal;
        for (int i = 0; i < n; i++) {
            x[i] = m->s_lo + (m->s_hi - m->s_lo) * i / (n - 1);
            y[i] = pair_stiffness_at(p, x[i], foundation);
        }
        gsl_spline *sp = gsl_spline_alloc(gsl_interp_cspline, (size_t)n);
        double *c = malloc(4 * (size_t)(n - 1) * sizeof *c);
        if (!sp || !c || gsl_spline_init(sp, x, y, (size_t)n) != 0) {
            gsl_spline_free(sp);
            free(c);
            free(x);
            mesh_eval_free(m);
            return gs_fail(e, "cannot build the pair stiffness spline");
        }
        /* the spline's second derivative is linear on each interval: its
         * values at the knots give the interval's cubic exactly */
        for (int i = 0; i + 1 < n; i++) {
            double h = x[i + 1] - x[i], y2a = gsl_spline_eval_deriv2(sp, x[i], NULL);
            double y2b = i + 2 < n ? gsl_spline_eval_deriv2(sp, x[i + 1], NULL) : 0;  /* natural end */
            c[4 * i] = y[i];
            c[4 * i + 2] = 0.5 * y2a;
            c[4 * i + 3] = (y2b - y2a) / (6 * h);
            c[4 * i + 1] = (y[i + 1] - y[i]) / h - h * (2 * y2a + y2b) / 6;
        }
        gsl_spline_free(sp);
        m->cubic[k] = c;
    }
    m->nknots = n;
    m->dx = (m->s_hi - m->s_lo) / (n - 1);
    free(x);
    /* the mean, over one revolution (or one cycle when healthy) */
    int cycles = m->nodes == 3 ? nominal->g1.z : 1, samples = cycles * points_per_cycle * 4;
    double period = 2 * PI * cycles / nominal->g1.z, sum = 0;
    for (int i = 0; i < samples; i++)
        sum += mesh_eval_at(m, period * (i + 0.5) / samples, NULL);
    m->k_mean = sum / samples;
    return GS_OK;
}

void mesh_eval_free(mesh_eval *m)
{
    for (int k = 0; k < 3; k++) {
        free(m->cubic[k]);
        m->cubic[k] = NULL;
    }
}

/* the interval of s on the knots and the offset t into it (s within
 * [s_lo, s_hi], as every contact position is: pair_k's callers keep s in
 * [s0, s1]) */
static inline const double *interval_of(const mesh_eval *m, const double *cubic, double s, double *t)
{
    int i = (int)((s - m->s_lo) / m->dx);
    i = i < 0 ? 0 : i > m->nknots - 2 ? m->nknots - 2 : i;
    *t = s - (m->s_lo + i * m->dx);
    return cubic + 4 * i;
}

static inline double cubic_at(const double *c, double t)
{
    return c[0] + t * (c[1] + t * (c[2] + t * c[3]));
}

/* k_pair(s) at centre distance offset da = a - a0 (|da| <= e).  The three
 * splines share their knots: one interval lookup serves all three. */
static double pair_k(const mesh_eval *m, double s, double da)
{
    double t;
    const double *c0 = interval_of(m, m->cubic[0], s, &t);
    if (m->nodes == 1)
        return cubic_at(c0, t);
    double u = da / m->ecc;   /* -1 .. 1: Lagrange weights on -1, 0, 1 */
    size_t off = (size_t)(c0 - m->cubic[0]);
    double k0 = cubic_at(c0, t), k1 = cubic_at(m->cubic[1] + off, t), k2 = cubic_at(m->cubic[2] + off, t);
    return k0 * 0.5 * u * (u - 1) + k1 * (1 - u * u) + k2 * 0.5 * u * (u + 1);
}

/* Contact positions at beta: the start of the segment, the base position
 * and the centre distance offset. */
static void contact_frame(const mesh_eval *m, double beta, double *s0, double *base, double *da)
{
    const pair_geom *n = &m->nominal;
    double d = m->nodes == 3 ? m->ecc * cos(beta + m->gamma) : 0, a = n->a + d;
    double alpha_w = m->nodes == 3 ? acos(m->rbs / a) : n->alpha_w;
    *s0 = m->nodes == 3 ? sqrt(a * a - m->rbs * m->rbs) - m->tip2 : n->s0;
    double roll = n->g1.rb * (beta - (alpha_w - n->alpha_w));
    double off = roll - n->pb * floor(roll / n->pb);
    if (off > n->pb * (1 - 1e-12) || off < 0)
        off = 0;
    *base = n->s0 + off;
    *da = d;
}

double mesh_eval_at(const mesh_eval *m, double beta, int *pairs)
{
    double s0, base, da;
    contact_frame(m, beta, &s0, &base, &da);
    const double pb = m->nominal.pb, s1 = m->nominal.s1;
    double k = 0;
    int np = 0;
    for (int j = -2; j <= 3; j++) {
        double s = base + j * pb;
        if (s < s0 || s > s1)
            continue;
        k += pair_k(m, s, da);
        np++;
    }
    if (pairs)
        *pairs = np;
    return k;
}

double mesh_next_jump(const mesh_eval *m, double beta)
{
    double s0, base, da;
    contact_frame(m, beta, &s0, &base, &da);
    const double pb = m->nominal.pb, s1 = m->nominal.s1;
    /* contacts advance along the line of action at rb1 per radian */
    double ds = INFINITY;
    for (int j = -3; j <= 3; j++) {
        double s = base + j * pb;
        if (s < s0 && s0 - s < ds)
            ds = s0 - s;      /* this pair will enter */
        if (s <= s1 && s1 - s < ds && s1 - s > 0)
            ds = s1 - s;      /* this pair will leave */
    }
    return ds / m->nominal.g1.rb;
}
