/* gear.c - involute geometry and single tooth-pair stiffness (see gear.h).
 *
 * The potential energy method of Yang and Lin as extended by Tian, with
 * the fillet-foundation compliance of Sainsot et al. (2004); the formulas
 * are those of spec model.md section 2, written out in docs/model.md. */
#include "gear.h"

#include <math.h>

#include <gsl/gsl_integration.h>

double involute(double a)
{
    return tan(a) - a;
}

int gear_geom_init(gear_geom *g, int z, double module, double alpha0, double width,
                   double E, double nu, double bore, gs_err *e)
{
    if (z < 3)
        return gs_fail(e, "a gear needs at least 3 teeth, got %d", z);
    if (!(module > 0) || !(width > 0) || !(E > 0) || !(bore > 0))
        return gs_fail(e, "module, face width, Young's modulus and bore radius must be positive");
    if (!(alpha0 > 0 && alpha0 < PI / 2))
        return gs_fail(e, "pressure angle must be between 0 and 90 deg, got %g deg", alpha0 * 180 / PI);
    if (!(nu >= 0 && nu < 0.5))
        return gs_fail(e, "Poisson's ratio must be at least 0 and below 0.5, got %g", nu);
    gear_geom t;
    t.z = z;
    t.module = module;
    t.alpha0 = alpha0;
    t.width = width;
    t.E = E;
    t.nu = nu;
    t.bore = bore;
    t.rp = module * z / 2;
    t.rb = t.rp * cos(alpha0);
    t.ra = t.rp + module;
    t.rf = t.rp - 1.25 * module;
    t.alpha2 = PI / (2 * z) + involute(alpha0);
    t.root_below_base = t.rf <= t.rb;
    if (t.rf <= 0)
        return gs_fail(e, "a %d-tooth gear of module %g mm has no root circle", z, module * 1e3);
    if (t.rf <= bore)
        return gs_fail(e, "bore radius %g mm must be below the root radius %g mm of the %d-tooth gear",
                       bore * 1e3, t.rf * 1e3, z);
    if (t.root_below_base) {
        t.alpha3 = asin(t.rb * sin(t.alpha2) / t.rf);
        t.theta_f = t.alpha3;
    } else {
        t.alpha3 = t.alpha2 - involute(acos(t.rb / t.rf));
        t.theta_f = t.alpha3;
    }
    *g = t;
    return GS_OK;
}

int pair_geom_init(pair_geom *p, const gear_geom *g1, const gear_geom *g2, double a, gs_err *e)
{
    pair_geom t;
    t.g1 = *g1;
    t.g2 = *g2;
    t.a = a;
    double rbs = g1->rb + g2->rb;
    if (!(a > rbs))
        return gs_fail(e, "centre distance %g mm must exceed the sum of the base radii %g mm",
                       a * 1e3, rbs * 1e3);
    t.alpha_w = acos(rbs / a);
    t.L_AB = sqrt(a * a - rbs * rbs);
    t.s0 = t.L_AB - sqrt(g2->ra * g2->ra - g2->rb * g2->rb);
    t.s1 = sqrt(g1->ra * g1->ra - g1->rb * g1->rb);
    t.pb = 2 * PI * g1->rb / g1->z;
    t.eps = (t.s1 - t.s0) / t.pb;
    if (t.s0 < 0)
        return gs_fail(e, "interference: the %d-tooth gear's tip reaches past the %d-tooth pinion's "
                       "base circle (s0 = %.4g mm < 0)", g2->z, g1->z, t.s0 * 1e3);
    if (t.s1 > t.L_AB)
        return gs_fail(e, "interference: the %d-tooth pinion's tip reaches past the %d-tooth gear's "
                       "base circle", g1->z, g2->z);
    if (t.eps < 1)
        return gs_fail(e, "contact ratio %.4f is below 1 at centre distance %.4f mm: the teeth "
                       "would lose contact", t.eps, a * 1e3);
    *p = t;
    return GS_OK;
}

void load_angles(const pair_geom *p, double s, double *alpha1_pinion, double *alpha1_gear)
{
    *alpha1_pinion = s / p->g1.rb - p->g1.alpha2;
    *alpha1_gear = (p->L_AB - s) / p->g2.rb - p->g2.alpha2;
}

double hertz_stiffness(double E, double nu, double width)
{
    return PI * E * width / (4 * (1 - nu * nu));
}

/* A fixed Gauss-Legendre rule on [-1, 1]: the integrands are smooth and
 * bounded on the whole active profile, and QUAD_ORDER points reproduce
 * gsl_integration_qag to better than 1e-12 relative (test_gear.c measures
 * it), so no adaptive quadrature is needed and nothing is allocated per
 * call.  The nodes are filled once from GSL's table. */
#define QUAD_ORDER 24
static double quad_x[QUAD_ORDER], quad_w[QUAD_ORDER];
static int quad_ready;

static void quad_init(void)
{
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(QUAD_ORDER);
    for (int i = 0; i < QUAD_ORDER; i++)
        gsl_integration_glfixed_point(-1, 1, (size_t)i, &quad_x[i], &quad_w[i], t);
    gsl_integration_glfixed_table_free(t);
    quad_ready = 1;
}

/* Sainsot et al. (2004) coefficients: X* = A/theta_f^2 + B hf^2 + C hf/theta_f
 * + D/theta_f + E hf + F, rows L*, M*, P*, Q*. */
static const double sainsot[4][6] = {
    {-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045},
    {60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086},
    {-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236},
    {-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904},
};

static double sainsot_coef(int row, double theta_f, double hf)
{
    const double *c = sainsot[row];
    return c[0] / (theta_f * theta_f) + c[1] * hf * hf + c[2] * hf / theta_f +
           c[3] / theta_f + c[4] * hf + c[5];
}

void tooth_compliance_at(const gear_geom *g, double alpha1, int foundation,
                         tooth_compliance *out)
{
    if (!quad_ready)
        quad_init();
    const double a2 = g->alpha2, EL = g->E * g->width;
    const double ca1 = cos(alpha1), sa1 = sin(alpha1);
    const double top = g->root_below_base ? a2 : a2 - sqrt((g->rf / g->rb) * (g->rf / g->rb) - 1);
    const double lo = -alpha1, half = 0.5 * (top - lo), mid = 0.5 * (top + lo);
    double ib = 0, is = 0, ia = 0;
    for (int i = 0; i < QUAD_ORDER; i++) {
        const double x = mid + half * quad_x[i];
        const double sx = sin(x), cx = cos(x), t = a2 - x;
        const double den = sx + t * cx;            /* h_x / rb */
        const double m = 1 + ca1 * (t * sx - cx);  /* bending moment / (F rb) */
        const double w = quad_w[i] * t * cx;
        ib += w * 3 * m * m / (2 * den * den * den);
        is += w * 1.2 * (1 + g->nu) * ca1 * ca1 / den;
        ia += w * sa1 * sa1 / (2 * den);
    }
    out->bending = ib * half / EL;
    out->shear = is * half / EL;
    out->axial = ia * half / EL;

    if (g->root_below_base) {
        /* straight flank of half thickness rb sin(alpha2) from rf up to rb */
        const double sa2 = sin(a2), ca2 = cos(a2);
        const double d1 = g->rb * ca2 - g->rf * cos(g->alpha3);
        const double u = 1 - (g->rf / g->rb) * ca1 * cos(g->alpha3), v = 1 - ca1 * ca2;
        out->bending += (u * u * u - v * v * v) / (2 * EL * ca1 * sa2 * sa2 * sa2);
        out->shear += 1.2 * (1 + g->nu) * ca1 * ca1 * d1 / (EL * g->rb * sa2);
        out->axial += sa1 * sa1 * d1 / (2 * EL * g->rb * sa2);
    }

    out->foundation = 0;
    if (foundation) {
        const double uf = g->rb / ca1 - g->rf;
        const double Sf = 2 * g->rf * g->theta_f;
        const double hf = g->rf / g->bore, th = g->theta_f;
        const double L = sainsot_coef(0, th, hf), M = sainsot_coef(1, th, hf);
        const double P = sainsot_coef(2, th, hf), Q = sainsot_coef(3, th, hf);
        const double r = uf / Sf, ta1 = sa1 / ca1;
        out->foundation = ca1 * ca1 / EL * (L * r * r + M * r + P * (1 + Q * ta1 * ta1));
    }
}

double pair_stiffness_at(const pair_geom *p, double s, int foundation)
{
    double a1p, a1g;
    load_angles(p, s, &a1p, &a1g);
    tooth_compliance cp, cg;
    tooth_compliance_at(&p->g1, a1p, foundation, &cp);
    tooth_compliance_at(&p->g2, a1g, foundation, &cg);
    double c = 1 / hertz_stiffness(p->g1.E, p->g1.nu, p->g1.width < p->g2.width ? p->g1.width : p->g2.width);
    c += cp.bending + cp.shear + cp.axial + cp.foundation;
    c += cg.bending + cg.shear + cg.axial + cg.foundation;
    return 1 / c;
}
