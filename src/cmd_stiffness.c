/* cmd_stiffness.c - stiffness and export: the mesh stiffness at the prompt. */
#include "cmd.h"
#include "csv.h"
#include "strutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* "0,50,100um": a bare item takes the unit of the last item that has one.
 * Read whole (a fixed 511-byte copy cut 0000...050um into 0 um). */
static int parse_ecc_list(gs_ctx *ctx, const char *cmd, const char *text, double *out, int *n)
{
    char *buf = strdup(text);
    if (!buf)
        return cmd_fail(ctx, "%s: out of memory", cmd);
    char *items[MAX_ECC + 1];
    int k = 0, rc = GS_OK;
    for (char *save, *tok = strtok_r(buf, ",", &save); tok && rc == GS_OK; tok = strtok_r(NULL, ",", &save)) {
        if (k == MAX_ECC)
            rc = cmd_fail(ctx, "%s: ecc= takes at most %d values", cmd, MAX_ECC);
        else
            items[k++] = tok;
    }
    if (rc == GS_OK && k == 0)
        rc = cmd_fail(ctx, "%s: ecc= needs a list such as 0,50,100um", cmd);
    const char *unit = "";
    for (int i = k - 1; rc == GS_OK && i >= 0; i--) {
        double x;
        const char *u;
        if (number_split(items[i], &x, &u) == GS_OK && *u)
            unit = u;
        int bare = number_split(items[i], &x, &u) == GS_OK && !*u;
        char *item = malloc(strlen(items[i]) + strlen(unit) + 1);
        if (!item) {
            rc = cmd_fail(ctx, "%s: out of memory", cmd);
            break;
        }
        strcpy(item, items[i]);
        if (bare)
            strcat(item, unit);
        param_value v;
        gs_err e;
        if (param_parse(P_ECC, item, &v, &e) != GS_OK)
            rc = cmd_fail(ctx, "%s: %s", cmd, e.msg);
        else
            out[i] = v.num;
        free(item);
    }
    free(buf);
    if (rc != GS_OK)
        return GS_ERR;
    *n = k;
    return GS_OK;
}

static int parse_stage(gs_ctx *ctx, const char *text, int *stage)
{
    if (!text) {
        *stage = 0;
        return GS_OK;
    }
    if (!strcmp(text, "1") || !strcmp(text, "2")) {
        *stage = text[0] - '0';
        return GS_OK;
    }
    return cmd_fail(ctx, "stiffness: stage takes 1 or 2, got '%s'", text);
}

/* ecc=LIST (NULL: the session's) with the session's tables made current. */
static int ecc_tables_get(gs_ctx *ctx, const char *cmd, const char *list, int want_stage1,
                          ecc_tables *et)
{
    double ecc[MAX_ECC];
    int n = 0;
    if (list && parse_ecc_list(ctx, cmd, list, ecc, &n) != GS_OK)
        return GS_ERR;
    return session_ecc_tables(ctx->session, ecc, n, want_stage1, et, &ctx->err);
}

/* ecc= and stage= keep their own readers (a list, and stage's wording). */
typedef struct stiffness_options { opt_text ecc, stage; } stiffness_options;

static const opt_def stiffness_option_table[] = {
    OPT_TEXT_(stiffness_options, ecc, "ecc", NULL, "the ecc parameter",
              "eccentricities, as a list (0,50,100um)"),
    OPT_TEXT_(stiffness_options, stage, "stage", NULL, "both", "1 or 2"),
    OPT_END,
};

static int do_stiffness(gs_ctx *ctx, int argc, lex_word *argv)
{
    stiffness_options o;
    if (opts_parse("stiffness", stiffness_option_table, argc, argv, &o, &ctx->err) != GS_OK)
        return GS_ERR;
    int stage = 0;
    if (parse_stage(ctx, o.stage.v, &stage) != GS_OK)
        return GS_ERR;
    ecc_tables et;
    if (ecc_tables_get(ctx, "stiffness", o.ecc.v, stage != 2, &et) != GS_OK)
        return GS_ERR;
    const int n = et.n;
    const double *ecc = et.ecc;
    const mesh_table *t2 = et.t2;
    fprintf(ctx->out, "stage ecc_um     eps_min  eps_max  k_mean_N/m    k_min_N/m     k_max_N/m\n");
    for (int st = 1; st <= 2; st++) {
        if (stage && st != stage)
            continue;
        for (int i = 0; i < n; i++) {
            const mesh_table *t = st == 1 ? &et.t1[i] : t2;
            fprintf(ctx->out, "%-5d %-10.6g %-8.5f %-8.5f %-13.7g %-13.7g %.7g\n", st, ecc[i] * 1e6,
                    t->eps_min, t->eps_max, t->k_mean, t->k_min, t->k_max);
        }
    }
    ecc_tables_free(&et);
    return GS_OK;
}

const command_def cmd_stiffness = {
    "stiffness", do_stiffness, "stiffness [ecc=LIST] [stage=1|2]",
    "mesh stiffness of each stage: contact ratio range and mean/min/max",
    "Computes the time-varying mesh stiffness of both stages by the potential\n"
    "energy method (Hertz, bending, shear, axial compression and, with\n"
    "foundation on, the Sainsot fillet foundation), and prints one row per\n"
    "stage and eccentricity with the columns\n"
    "  stage ecc_um eps_min eps_max k_mean_N/m k_min_N/m k_max_N/m\n"
    "eps_min and eps_max are the contact ratio's range over the table (over\n"
    "one pinion revolution when the pinion is eccentric, where the centre\n"
    "distance follows a0 + e cos(theta1 + gamma)).  ecc=0,50,100um computes\n"
    "several eccentricities in one call without changing the session's ecc;\n"
    "stage 2 does not depend on it.  The session's own tables are kept and\n"
    "rebuilt only when a parameter they depend on changes (status says\n"
    "whether they are current).",
    COMPLETE_NONE,
    0,
    NULL, stiffness_option_table, NULL,
};

static const param_id stiffness_params[] = {
    P_Z1, P_Z2, P_Z3, P_Z4, P_MODULE, P_ALPHA0, P_WIDTH, P_E_MOD, P_NU, P_BORE_PINION,
    P_BORE_GEAR, P_FOUNDATION, P_TABLE_POINTS, P_ECC, P_GAMMA,
};

int stiffness_curves_get(gs_ctx *ctx, const char *cmd, const char *list, stiffness_curves *out)
{
    memset(out, 0, sizeof *out);
    double ecc[MAX_ECC];
    int n = 0;
    if (list && parse_ecc_list(ctx, cmd, list, ecc, &n) != GS_OK)
        return GS_ERR;
    return session_stiffness_curves(ctx->session, ecc, n, out, &ctx->err);
}

typedef struct export_stiffness_request { opt_text file, ecc; } export_stiffness_request;

const opt_def export_stiffness_options[] = {
    OPT_TEXT_(export_stiffness_request, file, "file", NULL, NULL, "the CSV file to write (required)"),
    OPT_TEXT_(export_stiffness_request, ecc, "ecc", NULL, "the ecc parameter", "eccentricities, as a list"),
    OPT_END,
};

int export_stiffness(gs_ctx *ctx, int argc, lex_word *argv)
{
    export_stiffness_request rq = {0};
    if (export_parse(ctx, "stiffness", export_stiffness_options, argc, argv, &rq, &rq.file) != GS_OK)
        return GS_ERR;
    gs_session *s = ctx->session;
    stiffness_curves c;
    if (stiffness_curves_get(ctx, "export stiffness", rq.ecc.v, &c) != GS_OK)
        return GS_ERR;
    gs_err e;
    char *command = csv_command_text("export stiffness", argc, argv);  /* whole, however long */
    if (!command) {
        stiffness_curves_free(&c);
        return cmd_fail(ctx, "export stiffness: out of memory");
    }
    csv_doc d;
    int rc = csv_begin(&d, s, &s->params, command, stiffness_params,
                       (int)(sizeof stiffness_params / sizeof stiffness_params[0]), &e);
    free(command);
    if (rc != GS_OK) {
        stiffness_curves_free(&c);
        return cmd_fail_err(ctx, &e);
    }
    fprintf(d.f, "angle [deg]");
    for (int i = 0; i < c.n; i++)
        fprintf(d.f, ",k1 ecc=%gum [N/m]", c.ecc[i] * 1e6);
    fprintf(d.f, ",k2 [N/m]\n");
    for (int r = 0; r < c.rows; r++) {
        fprintf(d.f, "%.9g", c.angle_deg[r]);
        for (int i = 0; i < c.n; i++)
            fprintf(d.f, ",%.9g", c.k1[i][r]);
        fprintf(d.f, ",%.9g\n", c.k2[r]);
    }
    int rows = c.rows, cols = c.n + 1;
    stiffness_curves_free(&c);
    if (csv_commit(&d, rq.file.v, params_int(&s->params, P_OVERWRITE), &e) != GS_OK)
        return cmd_fail_err(ctx, &e);
    fprintf(ctx->out, "exported %d rows of %d stiffness columns to %s\n", rows, cols, rq.file.v);
    return GS_OK;
}

