/* gearbox.h - the two-stage gearbox of a session: its geometry from the
 * parameters, and the session's cached mesh stiffness tables.
 *
 * This is the adapter between the parameter registry and the numerical
 * modules (gear.c, stiffness.c), which know nothing of parameters.  It never
 * prints: failures come back as GS_ERR with a message. */
#ifndef GEARBOX_H
#define GEARBOX_H

#include "dynamics.h"
#include "stiffness.h"

#include "params.h"

typedef struct gearbox_geom {
    gear_geom gear[4];      /* pinion 1, gear 2, pinion 3, gear 4 */
    pair_geom stage[2];     /* at the nominal centre distances */
} gearbox_geom;

/* Geometry of both stages, with every refusal of model.md section 1, and
 * for stage 1 also at a0 +- ecc (the eccentric pinion must mesh at every
 * angle). */
int gearbox_geom_from_params(const gs_params *p, gearbox_geom *out, gs_err *e);

/* Everything that must hold for a gearbox to be built from p: the
 * registry's cross-parameter checks (params_check), then the geometry. */
int gearbox_check(const gs_params *p, gs_err *e);

/* Cached TVMS tables of a session: built on demand, rebuilt only when a
 * parameter they depend on changed. */
typedef struct stiffness_cache {
    int built[2];
    mesh_table table[2];        /* over the pinion angle: stiffness, export */
    mesh_eval eval[2];          /* the same stiffness for the equations of motion */
    double build_seconds[2];
    gs_params *from;            /* the parameters each was built from */
} stiffness_cache;

void stiffness_cache_init(stiffness_cache *c);
void stiffness_cache_free(stiffness_cache *c);

/* Make both tables current for the parameters p. */
int gearbox_tables_update(stiffness_cache *c, const gs_params *p, gs_err *e);

/* Is the table of stage (0 or 1) current for p?  When it is not and was
 * built, *changed names the first parameter that changed since. */
int gearbox_table_current(const stiffness_cache *c, const gs_params *p, int stage, const char **changed);

/* Build a stage-1 table for another eccentricity without touching the
 * session's cache (the stiffness command's ecc=LIST). */
int gearbox_stage1_table(const gs_params *p, double ecc, mesh_table *t, gs_err *e);

/* The dynamic model of parameters p (the cache's tables made current
 * first).  The model points at the cache's tables: it is valid until they
 * are rebuilt. */
int gearbox_model_build(stiffness_cache *c, const gs_params *p, gearbox_model *m, gs_err *e);

#endif
