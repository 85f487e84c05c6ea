/* test_params.c - the registry: declarations, parsing, ranges, exact
 * formatting, suggestions and the session file round trip. */
#include "check.h"
#include "session.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void expect_refusal(const char *name, const char *text, const char *message)
{
    param_value v;
    gs_err e = {""};
    char what[160];
    snprintf(what, sizeof what, "set %s %s refused", name, text);
    check_int(param_parse(param_find(name), text, &v, &e), GS_ERR, what);
    check_str(e.msg, message, what);
}

void test_params(void)
{
    /* every declaration is consistent: a display unit of its kind, a default
     * inside its range, a name that finds itself, a known group */
    int bad = 0;
    for (int i = 0; i < P_COUNT; i++) {
        const param_def *d = param_def_of(i);
        double f;
        if (d->unit[0] && unit_factor(d->kind, d->unit, &f) != GS_OK)
            bad++, printf("# %s: unit '%s' is not of its kind\n", d->name, d->unit);
        if ((d->type == T_DBL || d->type == T_INT) && (d->def < d->min || d->def > d->max))
            bad++, printf("# %s: default outside its range\n", d->name);
        if (param_find(d->name) != i)
            bad++, printf("# %s: duplicate name\n", d->name);
        if (!param_is_group(d->group))
            bad++, printf("# %s: unknown group %s\n", d->name, d->group);
        if (!d->help[0] || !d->source[0])
            bad++, printf("# %s: no help or source\n", d->name);
        /* a source that names a document names one a user has: a file of
         * this repository, not the project's private spec */
        for (const char *m = strstr(d->source, ".md"); m; m = strstr(m + 1, ".md")) {
            const char *start = m;
            while (start > d->source && start[-1] != ' ' && start[-1] != '(')
                start--;
            char path[128];
            snprintf(path, sizeof path, "%.*s.md", (int)(m - start), start);
            if (access(path, R_OK) != 0)
                bad++, printf("# %s: its source names %s, which is not in the repository\n", d->name, path);
        }
    }
    check_int(bad, 0, "every parameter declaration is consistent");

    gs_params p;
    params_defaults(&p);
    check_rel(params_num(&p, P_E_MOD), 206.8e9, 1e-15, "E default in Pa");
    check_rel(params_num(&p, P_SPEED), 1240 * 2 * M_PI / 60, 1e-15, "speed default in rad/s");
    check_rel(params_effective_tout(&p), 50 * 9, 1e-15, "Tout auto = Tin z2 z4 / (z1 z3)");

    expect_refusal("ecc", "-3um", "ecc must be between 0 and 500 um, got -3 um");
    expect_refusal("ecc", "0.6mm", "ecc must be between 0 and 500 um, got 600 um");
    expect_refusal("speed", "3mm", "speed takes rpm, Hz or rad/s, got 'mm'");
    expect_refusal("z1", "30.5", "z1 takes a whole number, got '30.5'");
    expect_refusal("z1", "5", "z1 must be between 12 and 400, got 5");
    expect_refusal("foundation", "maybe", "foundation takes on or off, got 'maybe'");
    expect_refusal("solver", "euler",
                   "solver takes auto, rkf45, rk8pd, msbdf, rk4imp, bsimp or radau, got 'euler'");
    expect_refusal("runup", "300", "runup takes LO:HI such as 300:3000rpm, or off, got '300'");
    expect_refusal("runup", "300:300rpm",
                   "runup needs two different speeds (a constant speed is the speed parameter)");
    expect_refusal("overlap", "100%", "overlap must be between 0 and 95 %, got 100 %");

    param_value v;
    gs_err e;
    check_int(param_parse(P_ECC, "500um", &v, &e), GS_OK, "ecc 500um, the upper bound, is accepted");
    check_int(param_parse(P_RUNUP, "300:3000rpm", &v, &e), GS_OK, "runup 300:3000rpm");
    check_rel(v.lo, 300 * 2 * M_PI / 60, 1e-15, "runup low end takes the high end's unit");
    check_int(param_parse(P_RUNUP, "5Hz:3000rpm", &v, &e), GS_OK, "runup mixed units");
    check_rel(v.lo, 5 * 2 * M_PI, 1e-15, "runup 5Hz");

    check_str(param_suggest("eccc"), "ecc", "suggestion for eccc");
    check_str(param_suggest("duraton"), "duration", "suggestion for duraton");
    check_true(param_suggest("zzzzzzzz") == NULL, "no suggestion for nonsense");

    /* "set" words: all or nothing is the caller's copy; here the parser */
    char *w1[] = {"ecc", "50", "um", "speed=20Hz"};
    check_int(params_apply_words(&p, 4, w1, &e), GS_OK, "set ecc 50 um speed=20Hz");
    check_rel(params_num(&p, P_ECC), 50e-6, 1e-15, "ecc 50 um with a separate unit word");
    check_rel(params_num(&p, P_SPEED), 20 * 2 * M_PI, 1e-15, "speed=20Hz");
    char *w2[] = {"ecc"};
    check_int(params_apply_words(&p, 1, w2, &e), GS_ERR, "set ecc without a value");
    check_str(e.msg, "ecc needs a value (for example: set ecc 1)", "missing value message");

    /* every value formats exactly and reads back bit for bit */
    gs_params q;
    params_defaults(&q);
    char *w3[] = {"J1", "4.3210987654321e-4", "gamma", "0.1rad", "runup", "301:2999rpm",
                  "Tout", "123.456", "outdir", "my plots", "E", "0.2068e12Pa"};
    check_int(params_apply_words(&q, 12, w3, &e), GS_OK, "awkward values set");
    char tmpl[] = "/tmp/gs-unit-XXXXXX";
    int fd = mkstemp(tmpl);
    close(fd);
    unlink(tmpl);
    check_int(session_save(&q, tmpl, 0, &e), GS_OK, "session saves");
    gs_params r;
    check_int(session_load(tmpl, &r, &e), GS_OK, "session loads back");
    check_true(params_equal(&q, &r), "loaded parameters equal the saved ones exactly");
    check_int(session_save(&q, tmpl, 0, &e), GS_OK, "a session file may be replaced by a session");
    unlink(tmpl);
}
