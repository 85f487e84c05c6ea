/* test_gear.c - geometry against closed forms, the TVMS tables' properties,
 * the refusals, and the stiffness cache of a session. */
#include "check.h"
#include "gearbox.h"
#include "session.h"

#include <gsl/gsl_integration.h>
#include <stdlib.h>

#define DEG (M_PI / 180)

static gear_geom gear(int z, double m, double bore)
{
    gear_geom g;
    gs_err e;
    if (gear_geom_init(&g, z, m, 20 * DEG, 20e-3, 206.8e9, 0.3, bore, &e) != GS_OK)
        printf("# gear_geom_init: %s\n", e.msg);
    return g;
}

/* Contact ratio of a standard full-depth pair written the textbook way
 * (Shigley/Maitra): [sqrt(ra1^2-rb1^2) + sqrt(ra2^2-rb2^2) - a sin(aw)] / (pi m cos a0),
 * with a cos(aw) = a0 cos(a0) for the operating pressure angle. */
static double eps_closed(int z1, int z2, double m, double a)
{
    double rp1 = m * z1 / 2, rp2 = m * z2 / 2, a0 = rp1 + rp2;
    double rb1 = rp1 * cos(20 * DEG), rb2 = rp2 * cos(20 * DEG);
    double ra1 = rp1 + m, ra2 = rp2 + m;
    double aw = acos(a0 * cos(20 * DEG) / a);
    return (sqrt(ra1 * ra1 - rb1 * rb1) + sqrt(ra2 * ra2 - rb2 * rb2) - a * sin(aw)) /
           (M_PI * m * cos(20 * DEG));
}

static void geometry_closed_forms(void)
{
    struct { int z1, z2; double m, da; } cases[] = {
        {30, 90, 2e-3, 0}, {30, 90, 2e-3, 100e-6}, {30, 90, 2e-3, -50e-6},
        {19, 48, 3.2e-3, 0}, {19, 48, 3.2e-3, 0.3e-3}, {25, 25, 1e-3, 20e-6},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        gear_geom g1 = gear(cases[i].z1, cases[i].m, 5e-3), g2 = gear(cases[i].z2, cases[i].m, 5e-3);
        double a0 = g1.rp + g2.rp, a = a0 + cases[i].da;
        pair_geom p;
        gs_err e;
        char what[128];
        snprintf(what, sizeof what, "%d/%d m=%gmm da=%gum: pair builds", cases[i].z1, cases[i].z2,
                 cases[i].m * 1e3, cases[i].da * 1e6);
        check_int(pair_geom_init(&p, &g1, &g2, a, &e), GS_OK, what);
        double aw = acos(a0 * cos(20 * DEG) / a);
        snprintf(what, sizeof what, "%d/%d da=%gum: operating pressure angle", cases[i].z1,
                 cases[i].z2, cases[i].da * 1e6);
        check_rel(p.alpha_w, aw, 1e-12, what);
        snprintf(what, sizeof what, "%d/%d da=%gum: line of action a sin(aw)", cases[i].z1,
                 cases[i].z2, cases[i].da * 1e6);
        check_rel(p.L_AB, a * sin(aw), 1e-12, what);
        snprintf(what, sizeof what, "%d/%d da=%gum: contact ratio", cases[i].z1, cases[i].z2,
                 cases[i].da * 1e6);
        check_rel(p.eps, eps_closed(cases[i].z1, cases[i].z2, cases[i].m, a), 1e-12, what);
    }
    /* the textbook value of a 20 deg full-depth 30/90 pair (about 1.747) */
    gear_geom g1 = gear(30, 2e-3, 12.5e-3), g2 = gear(90, 2e-3, 25e-3);
    pair_geom p;
    gs_err e;
    pair_geom_init(&p, &g1, &g2, g1.rp + g2.rp, &e);
    check_abs(p.eps, 1.747, 5e-4, "30/90 contact ratio near the textbook 1.747");
    check_true(g1.root_below_base && !g2.root_below_base,
               "pinion z=30 has its root below the base circle, gear z=90 above");
    check_rel(g1.alpha2, M_PI / 60 + tan(20 * DEG) - 20 * DEG, 1e-15, "alpha2 = pi/(2z) + inv(alpha0)");
}

static void refusals(void)
{
    gear_geom g;
    pair_geom p;
    gs_err e;
    check_int(gear_geom_init(&g, 30, 2e-3, 20 * DEG, 20e-3, 206.8e9, 0.3, 27.5e-3, &e), GS_ERR,
              "bore equal to the root radius refused");
    check_str(e.msg, "bore radius 27.5 mm must be below the root radius 27.5 mm of the 30-tooth gear",
              "bore message");
    check_int(gear_geom_init(&g, 30, 0, 20 * DEG, 20e-3, 206.8e9, 0.3, 5e-3, &e), GS_ERR, "zero module refused");
    check_str(e.msg, "module, face width, Young's modulus and bore radius must be positive", "size message");
    check_int(gear_geom_init(&g, 30, 2e-3, 20 * DEG, -1e-3, 206.8e9, 0.3, 5e-3, &e), GS_ERR,
              "negative width refused");
    check_int(gear_geom_init(&g, 30, 2e-3, 20 * DEG, 20e-3, 206.8e9, 0.3, -5e-3, &e), GS_ERR,
              "negative bore refused");
    gear_geom g1 = gear(12, 2e-3, 2e-3), g2 = gear(90, 2e-3, 25e-3);
    check_int(pair_geom_init(&p, &g1, &g2, g1.rp + g2.rp, &e), GS_ERR, "12/90 at 20 deg interferes");
    check_str(e.msg, "interference: the 90-tooth gear's tip reaches past the 12-tooth pinion's base "
              "circle (s0 = -1.329 mm < 0)", "interference message");
    g1 = gear(30, 2e-3, 12.5e-3);
    check_int(pair_geom_init(&p, &g1, &g2, g1.rp + g2.rp + 3e-3, &e), GS_ERR,
              "centres 3 mm apart: contact ratio below 1");
    check_str(e.msg, "contact ratio 0.3776 is below 1 at centre distance 123.0000 mm: the teeth would "
              "lose contact", "contact ratio message");
    check_int(pair_geom_init(&p, &g1, &g2, g1.rb + g2.rb, &e), GS_ERR, "a = rb1 + rb2 refused");

    /* through the registry: refused by set, nothing changed */
    gs_params q;
    params_defaults(&q);
    q.v[P_BORE_PINION].num = 30e-3;
    check_int(gearbox_check(&q, &e), GS_ERR, "gearbox_check refuses a bore past the root");
    check_str(e.msg, "stage 1: bore radius 30 mm must be below the root radius 27.5 mm of the 30-tooth gear",
              "registry bore message names the stage");
}

/* A Gauss-Legendre rule of 24 points against adaptive quadrature of the
 * same bending integrand: the error of the production rule, measured. */
static double bending_integrand(double x, void *par)
{
    const double *q = par; /* alpha1, alpha2 */
    double a1 = q[0], a2 = q[1], t = a2 - x, sx = sin(x), cx = cos(x);
    double m = 1 + cos(a1) * (t * sx - cx), den = sx + t * cx;
    return 3 * m * m * t * cx / (2 * den * den * den);
}

static void quadrature_error(void)
{
    gear_geom g = gear(30, 2e-3, 12.5e-3), h = gear(90, 2e-3, 25e-3);
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(200);
    double worst = 0;
    const gear_geom *gs[2] = {&g, &h};
    for (int k = 0; k < 2; k++)
        for (double a1 = 0.02; a1 < 0.45; a1 += 0.04) {
            const gear_geom *t = gs[k];
            double top = t->root_below_base ? t->alpha2 : t->alpha2 - sqrt(pow(t->rf / t->rb, 2) - 1);
            if (-a1 >= top - 0.01)
                continue; /* below the root: outside this tooth's profile */
            double par[2] = {a1, t->alpha2}, ref, err;
            gsl_function f = {bending_integrand, par};
            int st = gsl_integration_qag(&f, -a1, top, 0, 1e-13, 200, GSL_INTEG_GAUSS61, w, &ref, &err);
            if (st)
                printf("# qag status %d at a1 %g: %g +- %g\n", st, a1, ref, err);
            ref /= t->E * t->width;
            tooth_compliance c;
            tooth_compliance_at(t, a1, 0, &c);
            double flank = 0;
            if (t->root_below_base) {
                double u = 1 - (t->rf / t->rb) * cos(a1) * cos(t->alpha3), v = 1 - cos(a1) * cos(t->alpha2);
                flank = (u * u * u - v * v * v) / (2 * t->E * t->width * cos(a1) * pow(sin(t->alpha2), 3));
            }
            double rel = fabs(c.bending - flank - ref) / ref;
            if (rel > worst)
                worst = rel;
        }
    gsl_integration_workspace_free(w);
    printf("# 24-point Gauss-Legendre vs adaptive qag on the bending integral: worst rel. error %.2e\n", worst);
    check_true(worst < 1e-12, "24-point Gauss-Legendre bending integral within 1e-12 of adaptive quadrature");
}

static void tables(void)
{
    gear_geom g1 = gear(30, 2e-3, 12.5e-3), g2 = gear(90, 2e-3, 25e-3);
    pair_geom p;
    gs_err e;
    pair_geom_init(&p, &g1, &g2, g1.rp + g2.rp, &e);
    mesh_table h, ecc, tiny;
    check_int(mesh_table_build(&h, &p, 0, 0, 256, 1, &e), GS_OK, "healthy table builds");
    check_int(h.n, 256, "healthy table: one mesh cycle of 256 points");
    check_rel(h.period, 2 * M_PI / 30, 1e-15, "healthy table period 2 pi / z1");

    /* the healthy table against the direct sum over pairs, over a whole
     * revolution (periodicity), at table points and between them */
    double worst = 0, worst_mid = 0;
    int pairs_seen[4] = {0};
    for (int i = 0; i < 30 * 256; i++) {
        double beta = 2 * M_PI * i / (30 * 256);
        int np;
        double k = mesh_stiffness_direct(&p, &p, beta, 1, &np);
        if (np >= 0 && np < 4)
            pairs_seen[np]++;
        double r = fabs(mesh_stiffness_at(&h, beta) - k) / k;
        if (r > worst)
            worst = r;
        double bm = beta + M_PI / (30 * 256);
        double km = mesh_stiffness_direct(&p, &p, bm, 1, NULL);
        double rm = fabs(mesh_stiffness_at(&h, bm) - km) / km;
        if (rm > worst_mid && fabs(mesh_stiffness_at(&h, bm + 1e-4) - mesh_stiffness_at(&h, bm - 1e-4)) < 0.01 * km)
            worst_mid = rm;
    }
    check_true(worst < 1e-12, "table equals the direct computation at every table point of a revolution");
    printf("# linear interpolation between points (away from the jumps): worst rel. error %.2e\n", worst_mid);
    check_true(worst_mid < 2e-3, "interpolated values within 0.2% of the direct computation away from the jumps");
    check_true(pairs_seen[1] > 0 && pairs_seen[2] > 0 && pairs_seen[0] == 0 && pairs_seen[3] == 0,
               "eps 1.75: one or two pairs in contact, never zero or three");
    double share2 = (double)pairs_seen[2] / (30 * 256);
    check_abs(share2, p.eps - 1, 2.0 / 256, "double-contact share of the cycle equals eps - 1");
    check_true(h.k_min < h.k_mean && h.k_mean < h.k_max, "k_min < k_mean < k_max");
    check_rel(mesh_stiffness_at(&h, 0.123 + 2 * M_PI * 7), mesh_stiffness_at(&h, 0.123), 1e-12,
              "look-up is periodic");
    check_rel(mesh_stiffness_at(&h, -0.123), mesh_stiffness_at(&h, 2 * M_PI - 0.123), 1e-9,
              "look-up wraps negative angles");

    /* e = 0 through the eccentric path: the same numbers */
    check_int(mesh_table_build(&tiny, &p, 1e-15, 0, 256, 1, &e), GS_OK, "eccentric path at e = 1e-15 m");
    /* At the instants where a pair enters (beta a multiple of the mesh
     * period, table index 0 of each cycle) the stiffness jumps, and an
     * offset of 1e-15 m may land on either side: there the value must be
     * one of the two one-sided limits; everywhere else, the same number. */
    double d = 0, kin = mesh_stiffness_direct(&p, &p, -1e-9, 1, NULL);
    int sided = 1;
    for (int i = 0; i < tiny.n; i++) {
        if (i % 256 == 0) {
            sided &= fabs(tiny.k[i] - h.k[0]) < 1e-6 * h.k[0] || fabs(tiny.k[i] - kin) < 1e-6 * kin;
            continue;
        }
        d = fmax(d, fabs(tiny.k[i] - h.k[i % 256]) / h.k[i % 256]);
    }
    check_true(d < 1e-9, "e -> 0: the eccentric table repeats the healthy one");
    check_true(sided, "at the entry instants it takes one of the two one-sided values");
    check_int(tiny.n, 30 * 256, "eccentric table spans a revolution");

    /* e > 0: the contact ratio range is eps(a0 + e) .. eps(a0 - e) */
    double es[] = {50e-6, 100e-6, 300e-6};
    for (int i = 0; i < 3; i++) {
        char what[96];
        check_int(mesh_table_build(&ecc, &p, es[i], 0, 256, 1, &e), GS_OK, "eccentric table builds");
        snprintf(what, sizeof what, "e = %g um: eps_min = eps(a0 + e)", es[i] * 1e6);
        check_rel(ecc.eps_min, eps_closed(30, 90, 2e-3, p.a + es[i]), 1e-12, what);
        snprintf(what, sizeof what, "e = %g um: eps_max = eps(a0 - e)", es[i] * 1e6);
        check_rel(ecc.eps_max, eps_closed(30, 90, 2e-3, p.a - es[i]), 1e-12, what);
        snprintf(what, sizeof what, "e = %g um: the revolution mean barely moves (< 0.5%%)", es[i] * 1e6);
        check_rel(ecc.k_mean, h.k_mean, 5e-3, what);
        mesh_table_free(&ecc);
    }
    mesh_table off;
    mesh_table_build(&off, &p, 0, 0, 256, 0, &e);
    check_true(off.k_mean > 2 * h.k_mean, "without the fillet foundation the mesh is much stiffer");
    mesh_table_free(&off);
    mesh_table_free(&tiny);
    mesh_table_free(&h);
}

static void session_cache(void)
{
    gs_session s;
    session_init(&s);
    gs_err e;
    const char *changed;
    check_true(!gearbox_table_current(&s.stiffness, &s.params, 0, &changed) && changed == NULL, "no tables at first");
    check_int(gearbox_tables_update(&s.stiffness, &s.params, &e), GS_OK, "tables build for the default session");
    check_true(gearbox_table_current(&s.stiffness, &s.params, 0, NULL) && gearbox_table_current(&s.stiffness, &s.params, 1, NULL), "both current");
    double k2 = s.stiffness.table[1].k_mean, k1 = s.stiffness.table[0].k_mean;
    s.params.v[P_ECC].num = 100e-6;
    check_true(!gearbox_table_current(&s.stiffness, &s.params, 0, &changed), "ecc makes stage 1 stale");
    check_str(changed, "ecc", "and names ecc");
    check_true(gearbox_table_current(&s.stiffness, &s.params, 1, NULL), "stage 2 stays current when ecc changes");
    mesh_table *t2 = &s.stiffness.table[1];
    double *k2_array = t2->k;
    check_int(gearbox_tables_update(&s.stiffness, &s.params, &e), GS_OK, "rebuild");
    check_true(s.stiffness.table[1].k == k2_array, "stage 2 was not rebuilt");
    check_rel(s.stiffness.table[1].k_mean, k2, 0, "stage 2 does not change with e");
    check_int(s.stiffness.table[0].n, 30 * 256, "stage 1 now spans a revolution");
    check_rel(s.stiffness.table[0].k_mean, k1, 5e-3, "its mean is within 0.5% of the healthy one");
    session_free(&s);
}

void test_gear(void)
{
    geometry_closed_forms();
    refusals();
    quadrature_error();
    tables();
    session_cache();
}
