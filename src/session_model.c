/* session_model.c - the session layer's view of the model's parameters:
 * the dynamic model, its modes, the stiffness tables for a list of
 * eccentricities and their curves, the Campbell table (session_ops.h). */
#define _POSIX_C_SOURCE 200809L
#include "session_ops.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int session_model(gs_session *s, gearbox_model *m, gs_err *e)
{
    return gearbox_model_build(&s->stiffness, &s->params, m, e);
}

int session_modes(gs_session *s, gearbox_modes *out, gs_err *e)
{
    gearbox_model m;
    if (session_model(s, &m, e) != GS_OK)
        return GS_ERR;
    return gearbox_compute_modes(&m, out, e);
}

void ecc_tables_free(ecc_tables *t)
{
    for (int i = 0; i < t->n; i++)
        if (t->owned[i]) {
            mesh_table_free(&t->t1[i]);
            t->owned[i] = 0;
        }
}

int session_ecc_tables(gs_session *s, const double *ecc, int n, int want_stage1, ecc_tables *out,
                       gs_err *e)
{
    memset(out, 0, sizeof *out);
    out->n = 1;
    out->ecc[0] = params_num(&s->params, P_ECC);
    if (n > MAX_ECC)
        return gs_fail(e, "at most %d eccentricities at a time", MAX_ECC);
    if (n > 0) {
        out->n = n;
        memcpy(out->ecc, ecc, (size_t)n * sizeof *ecc);
    }
    if (gearbox_tables_update(&s->stiffness, &s->params, e) != GS_OK)
        return GS_ERR;
    out->t2 = &s->stiffness.table[1];
    if (!want_stage1)
        return GS_OK;
    for (int i = 0; i < out->n; i++) {
        if (out->ecc[i] == params_num(&s->params, P_ECC)) {
            out->t1[i] = s->stiffness.table[0];
        } else if (gearbox_stage1_table(&s->params, out->ecc[i], &out->t1[i], e) != GS_OK) {
            ecc_tables_free(out);
            return GS_ERR;
        } else {
            out->owned[i] = 1;
        }
    }
    return GS_OK;
}

int session_stiffness_curves(gs_session *s, const double *ecc, int n, stiffness_curves *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    ecc_tables et;
    if (session_ecc_tables(s, ecc, n, 1, &et, e) != GS_OK)
        return GS_ERR;
    /* one pinion revolution at the table's resolution; stage 2 turns with
     * gear 2, so its pinion angle is beta1 z1/z2 */
    const int z1 = params_int(&s->params, P_Z1), z2 = params_int(&s->params, P_Z2);
    const int rows = z1 * params_int(&s->params, P_TABLE_POINTS);
    out->n = et.n;
    out->rows = rows;
    out->angle_deg = malloc((size_t)rows * sizeof *out->angle_deg);
    out->k2 = malloc((size_t)rows * sizeof *out->k2);
    int ok = out->angle_deg && out->k2;
    for (int i = 0; i < et.n && ok; i++) {
        out->ecc[i] = et.ecc[i];
        out->k1[i] = malloc((size_t)rows * sizeof *out->k1[i]);
        ok = out->k1[i] != NULL;
    }
    if (!ok) {
        ecc_tables_free(&et);
        stiffness_curves_free(out);
        return gs_fail(e, "out of memory");
    }
    for (int r = 0; r < rows; r++) {
        double beta = 2 * PI * r / rows;
        out->angle_deg[r] = 360.0 * r / rows;
        for (int i = 0; i < et.n; i++)
            out->k1[i][r] = mesh_stiffness_at(&et.t1[i], beta);
        out->k2[r] = mesh_stiffness_at(et.t2, beta * z1 / z2);
    }
    ecc_tables_free(&et);
    return GS_OK;
}

void stiffness_curves_free(stiffness_curves *c)
{
    free(c->angle_deg);
    free(c->k2);
    for (int i = 0; i < MAX_ECC; i++)
        free(c->k1[i]);
    memset(c, 0, sizeof *c);
}

/* The modes do not depend on speed here (no gyroscopic or speed-dependent
 * terms), so the table is the modes beside the lines. */
int session_campbell(gs_session *s, const double *rpm_range, campbell_table *out, gs_err *e)
{
    memset(out, 0, sizeof *out);
    double lo = 0, hi = 1.5 * params_num(&s->params, P_SPEED);
    if (!s->params.v[P_RUNUP].off)
        hi = 1.2 * fmax(s->params.v[P_RUNUP].lo, s->params.v[P_RUNUP].hi);
    if (rpm_range) {
        lo = rpm_range[0];
        hi = rpm_range[1];
    }
    gearbox_model m;
    if (session_model(s, &m, e) != GS_OK || gearbox_compute_modes(&m, &out->modes, e) != GS_OK)
        return GS_ERR;
    out->rpm_lo = lo * 60 / (2 * PI);
    out->rpm_hi = hi * 60 / (2 * PI);
    out->z[0] = m.z1;
    out->z[1] = m.z2;
    out->z[2] = m.z3;
    out->z[3] = m.z4;
    return GS_OK;
}

void campbell_lines(const campbell_table *c, double rpm, double out[CAMPBELL_LINES])
{
    double fr1 = rpm / 60, fr2 = fr1 * c->z[0] / c->z[1], fr3 = fr2 * c->z[2] / c->z[3];
    double fm1 = c->z[0] * fr1, fm2 = c->z[2] * fr2;
    double v[CAMPBELL_LINES] = {fr1, fr2, fr3, fm1, 2 * fm1, 3 * fm1, fm2, 2 * fm2, 3 * fm2};
    memcpy(out, v, sizeof v);
}

const char *const campbell_line_names[CAMPBELL_LINES] = {
    "fr1", "fr2", "fr3", "fm1", "2fm1", "3fm1", "fm2", "2fm2", "3fm2",
};
