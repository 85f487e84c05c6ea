/* gearbox.c - see gearbox.h */
#include "gearbox.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The parameters each stage's table depends on. */
static const param_id stage1_deps[] = {P_Z1, P_Z2, P_MODULE, P_ALPHA0, P_WIDTH, P_E_MOD, P_NU,
                                       P_BORE_PINION, P_BORE_GEAR, P_FOUNDATION,
                                       P_TABLE_POINTS, P_ECC, P_GAMMA};
static const param_id stage2_deps[] = {P_Z3, P_Z4, P_MODULE, P_ALPHA0, P_WIDTH, P_E_MOD, P_NU,
                                       P_BORE_PINION, P_BORE_GEAR, P_FOUNDATION,
                                       P_TABLE_POINTS};

static int stage_pair(const gs_params *p, int stage, gear_geom *pinion, gear_geom *gear,
                      pair_geom *pair, gs_err *e)
{
    int zp = params_int(p, stage ? P_Z3 : P_Z1), zg = params_int(p, stage ? P_Z4 : P_Z2);
    double m = params_num(p, P_MODULE), a0 = params_num(p, P_ALPHA0);
    double L = params_num(p, P_WIDTH), E = params_num(p, P_E_MOD), nu = params_num(p, P_NU);
    gs_err inner;
    if (gear_geom_init(pinion, zp, m, a0, L, E, nu, params_num(p, P_BORE_PINION), &inner) != GS_OK ||
        gear_geom_init(gear, zg, m, a0, L, E, nu, params_num(p, P_BORE_GEAR), &inner) != GS_OK ||
        pair_geom_init(pair, pinion, gear, pinion->rp + gear->rp, &inner) != GS_OK)
        return gs_fail(e, "stage %d: %s", stage + 1, inner.msg);
    return GS_OK;
}

int gearbox_geom_from_params(const gs_params *p, gearbox_geom *out, gs_err *e)
{
    gearbox_geom g;
    if (stage_pair(p, 0, &g.gear[0], &g.gear[1], &g.stage[0], e) != GS_OK ||
        stage_pair(p, 1, &g.gear[2], &g.gear[3], &g.stage[1], e) != GS_OK)
        return GS_ERR;
    double ecc = params_num(p, P_ECC);
    if (ecc > 0) {
        pair_geom t;
        gs_err inner;
        double a0 = g.stage[0].a;
        if (pair_geom_init(&t, &g.gear[0], &g.gear[1], a0 + ecc, &inner) != GS_OK ||
            pair_geom_init(&t, &g.gear[0], &g.gear[1], a0 - ecc, &inner) != GS_OK)
            return gs_fail(e, "stage 1 with ecc %g um: %s", ecc * 1e6, inner.msg);
    }
    *out = g;
    return GS_OK;
}

int gearbox_check(const gs_params *p, gs_err *e)
{
    if (params_check(p, e) != GS_OK)
        return GS_ERR;
    gearbox_geom g;
    return gearbox_geom_from_params(p, &g, e);
}

void stiffness_cache_init(stiffness_cache *c)
{
    memset(c, 0, sizeof *c);
}

void stiffness_cache_free(stiffness_cache *c)
{
    for (int i = 0; i < 2; i++)
        if (c->built[i]) {
            mesh_table_free(&c->table[i]);
            mesh_eval_free(&c->eval[i]);
        }
    free(c->from);
    memset(c, 0, sizeof *c);
}

static const param_id *deps_of(int stage, size_t *n)
{
    *n = stage ? sizeof stage2_deps / sizeof stage2_deps[0] : sizeof stage1_deps / sizeof stage1_deps[0];
    return stage ? stage2_deps : stage1_deps;
}

int gearbox_table_current(const stiffness_cache *c, const gs_params *p, int stage, const char **changed)
{
    if (changed)
        *changed = NULL;
    if (!c->built[stage])
        return 0;
    size_t n;
    const param_id *deps = deps_of(stage, &n);
    for (size_t i = 0; i < n; i++)
        if (!param_equal(deps[i], &p->v[deps[i]], &c->from[stage].v[deps[i]])) {
            if (changed)
                *changed = param_def_of(deps[i])->name;
            return 0;
        }
    return 1;
}

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int gearbox_tables_update(stiffness_cache *c, const gs_params *p, gs_err *e)
{
    if (!c->from) {
        c->from = calloc(2, sizeof *c->from);
        if (!c->from)
            return gs_fail(e, "out of memory");
    }
    gearbox_geom g;
    if (gearbox_geom_from_params(p, &g, e) != GS_OK)
        return GS_ERR;
    for (int stage = 0; stage < 2; stage++) {
        if (gearbox_table_current(c, p, stage, NULL))
            continue;
        double t0 = now();
        mesh_table t;
        mesh_eval ev;
        double ecc = stage ? 0 : params_num(p, P_ECC);
        double gamma = stage ? 0 : params_num(p, P_GAMMA);
        int points = params_int(p, P_TABLE_POINTS), fnd = params_int(p, P_FOUNDATION);
        if (mesh_table_build(&t, &g.stage[stage], ecc, gamma, points, fnd, e) != GS_OK)
            return GS_ERR;
        if (mesh_eval_build(&ev, &g.stage[stage], ecc, gamma, points, fnd, e) != GS_OK) {
            mesh_table_free(&t);
            return GS_ERR;
        }
        if (c->built[stage]) {
            mesh_table_free(&c->table[stage]);
            mesh_eval_free(&c->eval[stage]);
        }
        c->table[stage] = t;
        c->eval[stage] = ev;
        c->built[stage] = 1;
        c->from[stage] = *p;
        c->build_seconds[stage] = now() - t0;
    }
    return GS_OK;
}

int gearbox_stage1_table(const gs_params *p, double ecc, mesh_table *t, gs_err *e)
{
    gs_params q = *p;
    q.v[P_ECC].num = ecc;
    gearbox_geom g;
    if (gearbox_geom_from_params(&q, &g, e) != GS_OK)
        return GS_ERR;
    return mesh_table_build(t, &g.stage[0], ecc, params_num(p, P_GAMMA),
                            params_int(p, P_TABLE_POINTS), params_int(p, P_FOUNDATION), e);
}

int gearbox_model_build(stiffness_cache *c, const gs_params *p, gearbox_model *m, gs_err *e)
{
    if (gearbox_tables_update(c, p, e) != GS_OK)
        return GS_ERR;
    gearbox_geom g;
    if (gearbox_geom_from_params(p, &g, e) != GS_OK)
        return GS_ERR;
    memset(m, 0, sizeof *m);
    double mass[DOF] = {params_num(p, P_M1), params_num(p, P_M2) + params_num(p, P_M3),
                        params_num(p, P_M4), params_num(p, P_JM), params_num(p, P_J1),
                        params_num(p, P_J2), params_num(p, P_J3), params_num(p, P_J4),
                        params_num(p, P_JL)};
    memcpy(m->mass, mass, sizeof mass);
    m->M1 = params_num(p, P_M1);
    const param_id ky[3] = {P_KY1, P_KY2, P_KY3}, cy[3] = {P_CY1, P_CY2, P_CY3};
    for (int i = 0; i < 3; i++) {
        m->ky[i] = params_num(p, ky[i]);
        m->cy[i] = params_num(p, cy[i]);
    }
    m->kp = params_num(p, P_KP);
    m->cp = params_num(p, P_CP);
    m->ks = params_num(p, P_KS);
    m->cs = params_num(p, P_CS);
    m->kg = params_num(p, P_KG);
    m->cg = params_num(p, P_CG);
    m->R1 = g.gear[0].rb;
    m->R2 = g.gear[1].rb;
    m->R3 = g.gear[2].rb;
    m->R4 = g.gear[3].rb;
    m->phi1 = g.stage[0].alpha_w;
    m->phi2 = g.stage[1].alpha_w;
    m->cos_phi1 = cos(m->phi1);
    m->sin_phi1 = sin(m->phi1);
    m->cos_phi2 = cos(m->phi2);
    m->k1 = &c->eval[0];
    m->k2 = &c->eval[1];
    m->k1_mean = m->k1->k_mean;
    m->k2_mean = m->k2->k_mean;
    /* mesh damping from the ratio and the equivalent torsional mass of each
     * pair, m_e = J1 J2 / (J1 R2^2 + J2 R1^2) */
    double zeta = params_num(p, P_ZETA_M);
    double me1 = mass[T1] * mass[T2] / (mass[T1] * m->R2 * m->R2 + mass[T2] * m->R1 * m->R1);
    double me2 = mass[T3] * mass[T4] / (mass[T3] * m->R4 * m->R4 + mass[T4] * m->R3 * m->R3);
    m->cm1 = 2 * zeta * sqrt(m->k1_mean * me1);
    m->cm2 = 2 * zeta * sqrt(m->k2_mean * me2);
    m->ste1 = params_num(p, P_STE1);
    m->ste2 = params_num(p, P_STE2);
    m->backlash = params_num(p, P_BACKLASH);
    m->contact_linear = params_int(p, P_CONTACT) == 1;
    m->ecc = params_num(p, P_ECC);
    m->gamma = params_num(p, P_GAMMA);
    m->z1 = params_int(p, P_Z1);
    m->z2 = params_int(p, P_Z2);
    m->z3 = params_int(p, P_Z3);
    m->z4 = params_int(p, P_Z4);
    m->drive_speed = params_int(p, P_DRIVE) == 1;
    m->Tin = params_num(p, P_TIN);
    m->Tout = params_effective_tout(p);
    m->duration = params_num(p, P_DURATION);
    m->omega0 = m->omega1 = params_num(p, P_SPEED);
    if (m->drive_speed && !p->v[P_RUNUP].off) {
        m->omega0 = p->v[P_RUNUP].lo;
        m->omega1 = p->v[P_RUNUP].hi;
    }
    m->aa_order = params_int(p, P_AA_ORDER);
    m->aa_wc = 2 * 3.14159265358979323846 * params_num(p, P_AA_CUTOFF) * params_num(p, P_FS);
    return GS_OK;
}
