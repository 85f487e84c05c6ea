/* test_literature.c - our single- and double-pair mesh stiffness against an
 * independent open implementation of the potential energy method, for a gear
 * pair from the literature.
 *
 * Pair: Tian (2004) / Wu, Zuo & Parey (2008): z1 = 19, z2 = 48, m = 3.2 mm,
 * alpha0 = 20 deg, L = 16 mm, E = 206.8 GPa, nu = 0.3, standard centre
 * distance.  Those papers have no fillet foundation and give no bore; the
 * foundation runs use the reference author's own example bore radius,
 * 17.5 mm, for both gears (as his code does).
 *
 * Reference: L. van Eyk's solver, repo LukevanEyk/Gearbox-Simulator, path
 * lumped_gearbox_models/stiffness_solver.py, commit
 * ea914e2bce974086238a6e6c035fdef7c6ca6123 (same stiffness functions in
 * LukevanEyk/GenSM LukeStiffSolve.py, commit ee101f72...): Tian's method in
 * Tian's angular variables with Sainsot's fillet foundation.  Ported to
 * tests/ref/literature_tvms.py; every constant below is printed by
 *     /usr/bin/python3 tests/ref/literature_tvms.py
 * (numpy 1.24.2, scipy 1.10.1).
 *
 * What the comparison shows.  The reference as published differs from us
 * for four reasons.  The script switches each one on its own and measures
 * what it does (k at the pitch point, foundation off / on):
 *   rule   its integrals are np.sum(f * da) over linspace(.., 100), a
 *          rectangle rule that makes the compliances about 0.7 % too big
 *          (k -0.7 % / -0.2 %).  A numerical error, not a model choice:
 *          the script integrates the same integrands with scipy quad ("conv").
 *   flank  straight flank below the base circle (19-tooth pinion): its shear
 *          and axial terms are d1 / (E L sin a2), which are not compliances
 *          (units 1/Pa).  The half thickness there is rb sin a2, so both are
 *          missing a factor 1/rb (~35x too small); k -16 % / -6 % once fixed.
 *          A bug in the reference; spec model.md section 2 has the 1/rb.
 *   a5     root above the base circle (48-tooth gear): the integration stop
 *          solves the involute's radius with a sign slip
 *          ((a2-a)cos a - sin a instead of + sin a), giving -0.0337 rad
 *          instead of the exact a2 - sqrt((rf/rb)^2 - 1) = -0.0850 rad; the
 *          gear tooth comes out 36 % too compliant in bending; k +6 % / +2 %.
 *          A bug in the reference.
 *   thf,uf foundation only, model choices: the reference takes Sainsot's
 *          cutter-based theta_f, (pi/2 + 2 tan a0 (1 - 0.2) + 0.4/cos a0)/z
 *          (0.1357 rad on the pinion, we use alpha3 = 0.1056), and
 *          uf = rb/cos a1 - rf cos a3 (we use rb/cos a1 - rf): -8.5 % / +3 %.
 * With all four aligned to our spec ("aligned" below) the reference is the
 * same model, so we ask for agreement to quadrature level: 1e-8 on single
 * compliances (printed to 10 digits; our 24-point Gauss-Legendre rule against
 * QUADPACK at epsrel 1e-13), 1e-7 on pair and mesh stiffnesses (printed to
 * 9 digits, sampled on the same grid, T = tp i / 400).  Any model or
 * kinematics slip of ours would show far above that.  The numbers of the
 * reference as published are kept below for the record and are NOT asserted:
 * the differences to them (-11.6 % and -9.0 % at the pitch point) are fully
 * accounted for by the four items above (the script prints each step).
 *
 *                       k_pitch    k_dbl_mid  k_min      k_max      k_mean
 * off, as published    5.70254e8  8.90477e8  5.47768e8  8.90832e8  7.66116e8
 * off, aligned         5.03836e8  8.16117e8  4.89837e8  8.16440e8  6.95254e8
 * on,  as published    1.89610e8  3.31648e8  1.84435e8  3.31648e8  2.77932e8
 * on,  aligned         1.72560e8  3.01366e8  1.69666e8  3.01525e8  2.52905e8
 */
#include "check.h"
#include "gear.h"


/* one pair at the pitch point, two pairs in the middle of the double zone
 * (pinion rotation Td/2 and Td/2 + tp from the start of contact), and min,
 * max, mean over T = tp i / n, i = 0..n-1, of the sum over pairs in contact */
typedef struct mesh_ref {
    double k_pitch, k_dbl_mid, k_min, k_max, k_mean;
} mesh_ref;

static void mesh_measure(const pair_geom *p, int foundation, mesh_ref *out)
{
    const double rb1 = p->g1.rb, tp = 2 * PI / p->g1.z;
    const double Td = (p->s1 - p->s0) / rb1 - tp;   /* double-contact span, rad */
    out->k_pitch = pair_stiffness_at(p, rb1 * tan(p->alpha_w), foundation);
    out->k_dbl_mid = pair_stiffness_at(p, p->s0 + rb1 * Td / 2, foundation) +
                     pair_stiffness_at(p, p->s0 + rb1 * (Td / 2 + tp), foundation);
    const int n = 400;
    double kmin = INFINITY, kmax = 0, sum = 0;
    for (int i = 0; i < n; i++) {
        const double T = tp * i / n;
        double k = 0;
        for (int j = -3; j <= 3; j++) {
            const double s = p->s0 + rb1 * (T + j * tp);
            if (s >= p->s0 && s <= p->s1)
                k += pair_stiffness_at(p, s, foundation);
        }
        kmin = k < kmin ? k : kmin;
        kmax = k > kmax ? k : kmax;
        sum += k;
    }
    out->k_min = kmin;
    out->k_max = kmax;
    out->k_mean = sum / n;
}

static void check_mesh(const mesh_ref *obs, const mesh_ref *ref, double tol, const char *tag)
{
    char what[160];
    snprintf(what, sizeof what, "literature %s: one pair at the pitch point (single contact)", tag);
    check_rel(obs->k_pitch, ref->k_pitch, tol, what);
    snprintf(what, sizeof what, "literature %s: two pairs, middle of the double-contact zone", tag);
    check_rel(obs->k_dbl_mid, ref->k_dbl_mid, tol, what);
    snprintf(what, sizeof what, "literature %s: mesh stiffness minimum over a cycle", tag);
    check_rel(obs->k_min, ref->k_min, tol, what);
    snprintf(what, sizeof what, "literature %s: mesh stiffness maximum over a cycle", tag);
    check_rel(obs->k_max, ref->k_max, tol, what);
    snprintf(what, sizeof what, "literature %s: mesh stiffness mean over a cycle", tag);
    check_rel(obs->k_mean, ref->k_mean, tol, what);
}

void test_literature(void)
{
    const double a0 = 20 * PI / 180, m = 3.2e-3, L = 16e-3, E = 2.068e11, nu = 0.3;
    const double bore = 17.5e-3;
    gear_geom g1, g2;
    pair_geom p;
    gs_err e;
    int ok = gear_geom_init(&g1, 19, m, a0, L, E, nu, bore, &e) == GS_OK &&
             gear_geom_init(&g2, 48, m, a0, L, E, nu, bore, &e) == GS_OK &&
             pair_geom_init(&p, &g1, &g2, g1.rp + g2.rp, &e) == GS_OK;
    check_true(ok, "literature: Tian's 19/48 pair builds");
    if (!ok)
        return;

    /* kinematics: the reference's contact ratio (DoubleMeshPeriod + one
     * pitch) and Tian's load angles at the pitch point (its A1(), which
     * finds the start of contact by the law of cosines, not as we do) */
    check_rel(p.eps, 1.645626, 1e-6, "literature: contact ratio of the 19/48 pair");
    double a1p, a1g;
    load_angles(&p, g1.rb * tan(a0), &a1p, &a1g);
    check_rel(a1p, 0.266392360, 1e-8, "literature: pinion load angle at the pitch point");
    check_rel(a1g, 0.316340927, 1e-8, "literature: gear load angle at the pitch point");

    /* single-tooth compliances at the pitch point (m/N), "aligned" rows;
     * the pinion's bending term needs no alignment at all (the reference's
     * own formula, converged: 2.498858666e-10) */
    const double tol_c = 1e-8;
    tooth_compliance c;
    tooth_compliance_at(&g1, a1p, 1, &c);
    check_rel(c.bending, 2.498858666e-10, tol_c, "literature: pinion bending compliance, pitch point");
    check_rel(c.shear, 6.476227880e-10, tol_c, "literature: pinion shear compliance, pitch point");
    check_rel(c.axial, 1.545626854e-11, tol_c, "literature: pinion axial compliance, pitch point");
    check_rel(c.foundation, 1.469294155e-09, tol_c, "literature: pinion foundation compliance, pitch point");
    tooth_compliance_at(&g2, a1g, 1, &c);
    check_rel(c.bending, 1.317801767e-10, tol_c, "literature: gear bending compliance, pitch point");
    check_rel(c.shear, 5.702718462e-10, tol_c, "literature: gear shear compliance, pitch point");
    check_rel(c.axial, 1.958429633e-11, tol_c, "literature: gear axial compliance, pitch point");
    check_rel(c.foundation, 2.341017119e-09, tol_c, "literature: gear foundation compliance, pitch point");
    check_rel(1 / hertz_stiffness(E, nu, L), 3.501716591e-10, tol_c, "literature: Hertz compliance");

    /* pair and mesh stiffness (N/m): foundation off is Tian's model,
     * foundation on adds Sainsot's fillet foundation */
    const double tol_k = 1e-7;
    const mesh_ref off = {5.03835980e+08, 8.16117060e+08, 4.89836643e+08, 8.16439616e+08,
                          6.95254099e+08};
    const mesh_ref on = {1.72560047e+08, 3.01366413e+08, 1.69666257e+08, 3.01525295e+08,
                         2.52905263e+08};
    mesh_ref obs;
    mesh_measure(&p, 0, &obs);
    check_mesh(&obs, &off, tol_k, "foundation off");
    mesh_measure(&p, 1, &obs);
    check_mesh(&obs, &on, tol_k, "foundation on");
}
