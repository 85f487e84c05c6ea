/* test_beam_reference.c - an independent reference for the tooth compliance
 * terms (bending, shear, axial compression) of tooth_compliance_at, and for
 * hertz_stiffness.
 *
 * Independent: nothing here uses the alpha-parametrised integrals of
 * model.md section 2.  The tooth is built in Cartesian coordinates, y along
 * the tooth centreline (from the gear centre), h perpendicular to it:
 *
 *   involute (r >= rb): half tooth angle at radius r
 *       beta(r) = pi/(2z) + inv(alpha0) - inv(acos(rb/r))
 *       y = r cos beta(r),  h = r sin beta(r)
 *   straight flank (rf <= rb only): constant half thickness
 *       h = rb sin beta(rb) from the root circle (y = sqrt(rf^2 - h^2)) up
 *       to the base circle (y = rb cos beta(rb)).
 *
 * The tooth is a cantilever clamped at the root-circle section y_root; the
 * beam coordinate is x = y - y_root.  At a section x the half thickness
 * h_x = h(y) is found by inverting y(r) (bisection), and the energies are
 * integrated directly in x with GSL's adaptive qags:
 *
 *   1/kb = Int (cos a1 (d - x) - sin a1 h)^2 / (E I_x) dx,  I_x = (2 h_x)^3 L / 12
 *   1/ks = Int 1.2 cos^2 a1 / (G A_x) dx,   G = E / (2 (1 + nu)),  A_x = 2 h_x L
 *   1/ka = Int sin^2 a1 / (E A_x) dx
 *
 * with d = y_P - y_root and h = h(y_P) at the load point P.
 *
 * Load angle -> contact point.  On the involute at radius r the pressure
 * angle is phi = acos(rb/r); the load line is the involute normal, which is
 * tangent to the base circle at the point of polar angle beta - phi from the
 * centreline (unwinding the generating line: |PT| = rb tan phi and the angle
 * between OP and OT is phi).  The load line is perpendicular to OT, so its
 * angle to the perpendicular of the centreline is phi - beta:
 *
 *   a1 = phi - beta(r) = phi - alpha2 + tan(phi) - phi = tan(acos(rb/r)) - alpha2,
 *   hence  r = rb sqrt(1 + (a1 + alpha2)^2).
 *
 * This mapping is cross-checked below from the Cartesian curve alone (the
 * normal of (y(r), h(r)) by central differences, its angle to the h axis and
 * its distance from the centre, which must be rb), at the tip circle and at
 * every load point, and against load_angles() at the ends of contact. */
#include "check.h"
#include "gear.h"

#include <gsl/gsl_integration.h>


/* Material and face width of every case (the paper's steel, 20 mm). */
static const double E_MOD = 206.8e9, NU = 0.3, WIDTH = 0.020, BORE = 0.010;
static const double MODULE = 0.002;

/* Tolerance of the comparison with tooth_compliance_at: see the report
 * at the end of test_beam_reference. */
static const double TOL_TERM = 1e-7;

typedef struct ref_tooth {
    int z;
    double alpha0, rb, ra, rf;
    double beta_b;      /* half tooth angle on the base circle */
    int below;          /* rf <= rb */
    double h_flank;     /* below: half thickness of the straight flank */
    double y_root;      /* centreline coordinate of the root section */
    double y_base;      /* centreline coordinate of the involute start */
    double r_lo;        /* lowest radius of the involute part of the beam */
} ref_tooth;

static double inv_fn(double a) { return tan(a) - a; }

static double half_angle(const ref_tooth *t, double r)
{
    return PI / (2.0 * t->z) + inv_fn(t->alpha0) - inv_fn(acos(t->rb / r));
}

static void ref_tooth_make(ref_tooth *t, int z, double alpha0)
{
    double rp = MODULE * z / 2.0;
    t->z = z;
    t->alpha0 = alpha0;
    t->rb = rp * cos(alpha0);
    t->ra = rp + MODULE;
    t->rf = rp - 1.25 * MODULE;
    t->beta_b = half_angle(t, t->rb);
    t->below = t->rf <= t->rb;
    t->h_flank = t->rb * sin(t->beta_b);
    t->y_base = t->rb * cos(t->beta_b);
    if (t->below) {
        t->y_root = sqrt(t->rf * t->rf - t->h_flank * t->h_flank);
        t->r_lo = t->rb;
    } else {
        t->y_root = t->rf * cos(half_angle(t, t->rf));
        t->r_lo = t->rf;
    }
}

static double inv_y(const ref_tooth *t, double r) { return r * cos(half_angle(t, r)); }
static double inv_h(const ref_tooth *t, double r) { return r * sin(half_angle(t, r)); }

/* Half thickness of the section at centreline coordinate y. */
static double half_thickness(const ref_tooth *t, double y)
{
    if (t->below && y <= t->y_base)
        return t->h_flank;
    /* y(r) = r cos beta(r) is increasing in r: bisect on [r_lo, 1.1 ra] */
    double lo = t->r_lo, hi = 1.1 * t->ra;
    for (int i = 0; i < 200 && hi - lo > 1e-17; i++) {
        double mid = 0.5 * (lo + hi);
        if (inv_y(t, mid) < y)
            lo = mid;
        else
            hi = mid;
    }
    return inv_h(t, 0.5 * (lo + hi));
}

/* Load angle of the involute normal at r, from the Cartesian curve only;
 * *dist = distance of the load line from the gear centre. */
static double geometric_load_angle(const ref_tooth *t, double r, double *dist)
{
    double dr = 1e-6 * r;
    double dy = (inv_y(t, r + dr) - inv_y(t, r - dr)) / (2 * dr);
    double dh = (inv_h(t, r + dr) - inv_h(t, r - dr)) / (2 * dr);
    /* inward normal (toward the centreline): (dh, -dy) in (y, h) */
    double ny = dh, nh = -dy, n = hypot(ny, nh);
    ny /= n;
    nh /= n;
    double py = inv_y(t, r), ph = inv_h(t, r);
    *dist = fabs(py * nh - ph * ny);
    /* a1 > 0 when the force pushes toward the root (compression) */
    return atan2(-ny, -nh);
}

typedef struct beam_load {
    const ref_tooth *t;
    double a1, d, hP;   /* load angle, lever along the centreline, half thickness at P */
    int term;           /* 0 bending, 1 shear, 2 axial */
} beam_load;

static double beam_integrand(double x, void *p)
{
    const beam_load *b = p;
    double hx = half_thickness(b->t, b->t->y_root + x);
    double A = 2 * hx * WIDTH;
    switch (b->term) {
    case 0: {
        double I = pow(2 * hx, 3) * WIDTH / 12.0;
        double M = cos(b->a1) * (b->d - x) - sin(b->a1) * b->hP;
        return M * M / (E_MOD * I);
    }
    case 1: {
        double G = E_MOD / (2 * (1 + NU));
        return 1.2 * cos(b->a1) * cos(b->a1) / (G * A);
    }
    default:
        return sin(b->a1) * sin(b->a1) / (E_MOD * A);
    }
}

static double max_err[3];
static double max_quad_err;

static double integrate(beam_load *b, double x0, double x1, gsl_integration_workspace *w)
{
    gsl_function f = {beam_integrand, b};
    double v = 0, err = 0;
    if (x1 <= x0)
        return 0;
    int rc = gsl_integration_qags(&f, x0, x1, 0, 1e-12, 1000, w, &v, &err);
    if (rc != 0)
        check_true(0, "reference quadrature converged");
    if (v != 0 && err / fabs(v) > max_quad_err)
        max_quad_err = err / fabs(v);
    return v;
}

/* The three reference compliances at load angle a1. */
static void reference_compliance(const ref_tooth *t, double a1, double out[3],
                                 gsl_integration_workspace *w)
{
    double r = t->rb * sqrt(1 + (a1 + t->beta_b) * (a1 + t->beta_b));
    beam_load b = {t, a1, inv_y(t, r) - t->y_root, inv_h(t, r), 0};
    double x_base = t->below ? t->y_base - t->y_root : 0;
    for (int k = 0; k < 3; k++) {
        b.term = k;
        /* split at the flank/involute junction (a kink in h_x) */
        out[k] = integrate(&b, 0, x_base, w) + integrate(&b, x_base, b.d, w);
    }
}

static void check_tooth(const ref_tooth *t, const gear_geom *g, const double *a1,
                        int n, gsl_integration_workspace *w)
{
    static const char *names[3] = {"bending", "shear", "axial"};
    char what[160];
    for (int i = 0; i < n; i++) {
        double ref[3];
        tooth_compliance tc = {NAN, NAN, NAN, NAN};
        reference_compliance(t, a1[i], ref, w);
        tooth_compliance_at(g, a1[i], 0, &tc);
        double obs[3] = {tc.bending, tc.shear, tc.axial};

        /* the contact point of a1 lies on the involute and its normal there
         * is the load line at angle a1, tangent to the base circle */
        double r = t->rb * sqrt(1 + (a1[i] + t->beta_b) * (a1[i] + t->beta_b));
        double dist, ag = geometric_load_angle(t, r, &dist);
        snprintf(what, sizeof what, "z=%d a1=%.5f: involute normal at r=%.4f mm has angle a1",
                 t->z, a1[i], r * 1e3);
        check_abs(ag, a1[i], 1e-8, what);
        snprintf(what, sizeof what, "z=%d a1=%.5f: load line tangent to the base circle", t->z,
                 a1[i]);
        check_rel(dist, t->rb, 1e-8, what);

        for (int k = 0; k < 3; k++) {
            snprintf(what, sizeof what, "z=%d (%s) a1=%.5f: %s compliance vs Cartesian beam",
                     t->z, t->below ? "rf<=rb" : "rf>rb", a1[i], names[k]);
            check_rel(obs[k], ref[k], TOL_TERM, what);
            double err = fabs(obs[k] - ref[k]) / fabs(ref[k]);
            if (!(err <= max_err[k]))
                max_err[k] = isfinite(err) ? err : INFINITY;
        }
        if (i == 0) {
            snprintf(what, sizeof what, "z=%d: foundation term is 0 when off", t->z);
            check_abs(tc.foundation, 0, 0, what);
        }
    }
}

/* n load angles evenly spaced in roll (tan phi) between radii r0 and r1. */
static void spread(const ref_tooth *t, double r0, double r1, double *a1, int n)
{
    double t0 = sqrt(r0 * r0 / (t->rb * t->rb) - 1), t1 = sqrt(r1 * r1 / (t->rb * t->rb) - 1);
    for (int i = 0; i < n; i++)
        a1[i] = t0 + (t1 - t0) * i / (n - 1) - t->beta_b;
}

static int make_gear(gear_geom *g, const ref_tooth *t)
{
    gs_err e = {""};
    int rc = gear_geom_init(g, t->z, MODULE, t->alpha0, WIDTH, E_MOD, NU, BORE, &e);
    char what[128];
    snprintf(what, sizeof what, "gear_geom_init z=%d (%s)", t->z, rc == GS_OK ? "ok" : e.msg);
    check_true(rc == GS_OK, what);
    if (rc != GS_OK)
        return 0;
    snprintf(what, sizeof what, "z=%d: base radius", t->z);
    check_rel(g->rb, t->rb, 1e-14, what);
    snprintf(what, sizeof what, "z=%d: root radius", t->z);
    check_rel(g->rf, t->rf, 1e-14, what);
    snprintf(what, sizeof what, "z=%d: alpha2 = half tooth angle on the base circle", t->z);
    check_rel(g->alpha2, t->beta_b, 1e-14, what);
    snprintf(what, sizeof what, "z=%d: root_below_base", t->z);
    check_int(g->root_below_base, t->below, what);
    return 1;
}

void test_beam_reference(void)
{
    const double alpha0 = 20 * PI / 180;
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    ref_tooth t30, t60, t41, t42;
    ref_tooth_make(&t30, 30, alpha0);
    ref_tooth_make(&t60, 60, alpha0);
    ref_tooth_make(&t41, 41, alpha0);
    ref_tooth_make(&t42, 42, alpha0);
    check_true(t30.below && !t60.below && t41.below && !t42.below,
               "cases: z=30, 41 have rf <= rb; z=60, 42 have rf > rb");

    /* tip load angle from the Cartesian normal = tan(acos(rb/ra)) - alpha2 */
    const ref_tooth *all[4] = {&t30, &t60, &t41, &t42};
    for (int i = 0; i < 4; i++) {
        double dist, ag = geometric_load_angle(all[i], all[i]->ra, &dist);
        char what[128];
        snprintf(what, sizeof what, "z=%d: tip load angle from the involute normal",
                 all[i]->z);
        check_abs(ag, tan(acos(all[i]->rb / all[i]->ra)) - all[i]->beta_b, 1e-8, what);
    }

    /* Active profiles of the pair z1 = 30 (pinion), z2 = 60 at a0 = rp1 + rp2:
     * contact at s on the line of action has r1 = sqrt(rb1^2 + s^2) and
     * r2 = sqrt(rb2^2 + (L_AB - s)^2); contact runs from the gear's tip
     * circle (r2 = ra2) to the pinion's (r1 = ra1). */
    double a = MODULE * (30 + 60) / 2.0;
    double L_AB = sqrt(a * a - (t30.rb + t60.rb) * (t30.rb + t60.rb));
    double s0 = L_AB - sqrt(t60.ra * t60.ra - t60.rb * t60.rb);
    double s1 = sqrt(t30.ra * t30.ra - t30.rb * t30.rb);
    double r30_lo = sqrt(t30.rb * t30.rb + s0 * s0);
    double r60_lo = sqrt(t60.rb * t60.rb + (L_AB - s1) * (L_AB - s1));

    enum { N = 5 };
    double a30[N], a60[N], a41[N], a42[N];
    spread(&t30, r30_lo, t30.ra, a30, N);
    spread(&t60, r60_lo, t60.ra, a60, N);
    /* boundary cases: from just above the involute start to the tip */
    spread(&t41, t41.rb + 0.05 * MODULE, t41.ra, a41, N);
    spread(&t42, t42.rf + 0.05 * MODULE, t42.ra, a42, N);

    gear_geom g30, g60, g41, g42;
    int ok30 = make_gear(&g30, &t30), ok60 = make_gear(&g60, &t60);
    if (ok30)
        check_tooth(&t30, &g30, a30, N, w);
    if (ok60)
        check_tooth(&t60, &g60, a60, N, w);
    if (make_gear(&g41, &t41))
        check_tooth(&t41, &g41, a41, N, w);
    if (make_gear(&g42, &t42))
        check_tooth(&t42, &g42, a42, N, w);

    /* the production load angles at the ends of contact are the tip angles */
    if (ok30 && ok60) {
        pair_geom p;
        gs_err e = {""};
        int rc = pair_geom_init(&p, &g30, &g60, a, &e);
        check_true(rc == GS_OK, "pair_geom_init 30/60 at the nominal centre distance");
        if (rc == GS_OK) {
            double ap, ag;
            load_angles(&p, p.s1, &ap, &ag);
            check_abs(ap, a30[N - 1], 1e-12, "load_angles at s1: pinion tip load angle");
            check_abs(ag, a60[0], 1e-12, "load_angles at s1: gear's lowest load angle");
            load_angles(&p, p.s0, &ap, &ag);
            check_abs(ap, a30[0], 1e-12, "load_angles at s0: pinion's lowest load angle");
            check_abs(ag, a60[N - 1], 1e-12, "load_angles at s0: gear tip load angle");
        }
    }

    /* Tolerance: the production integrals and these are the same beam model
     * (the alpha form is this x form after the substitution y(alpha)), so
     * they differ only by quadrature error.  The reference's own error is
     * bounded by the qags estimate (checked below, <= 1e-10) and the
     * bisection (~1e-16 in r).  1e-7 leaves room for the production's fixed
     * Gauss-Legendre rule while any modelling difference (integration
     * limits, flank length, root section, a factor of (1 + nu), the sign of
     * the axial moment) shows at 1e-4 or more. */
    check_true(max_quad_err <= 1e-10, "reference quadrature error estimates <= 1e-10 relative");
    printf("# beam reference: max rel. diff bending %.3g, shear %.3g, axial %.3g;"
           " reference quadrature estimate %.3g\n",
           max_err[0], max_err[1], max_err[2], max_quad_err);

    /* Hertz contact stiffness by hand: pi E L / (4 (1 - nu^2)) */
    double kh = PI * 206.8e9 * 0.020 / (4 * (1 - 0.3 * 0.3));
    check_rel(hertz_stiffness(206.8e9, 0.3, 0.020), kh, 1e-14, "hertz_stiffness steel 20 mm");
    check_rel(hertz_stiffness(70e9, 0.33, 0.015), PI * 70e9 * 0.015 / (4 * (1 - 0.33 * 0.33)),
              1e-14, "hertz_stiffness aluminium 15 mm");
    /* by hand: 206.8e9 * 0.02 = 4.136e9; * pi / 4 = 3.24840680e9; / 0.91 */
    check_rel(hertz_stiffness(206.8e9, 0.3, 0.020), 3.5696778e9, 1e-7,
              "hertz_stiffness steel 20 mm, hand value 3.5696778e9 N/m");

    gsl_integration_workspace_free(w);
}
