/* test_sweep.c - the sweep's pieces that need no process: sh quoting
 * (checked by /bin/sh itself reading the words back), the axes' values
 * and their refusals (docs/sweep.md). */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "sweep.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* What sh makes of `printf %s QUOTED`: the word as it was. */
static void quote_round_trip(const char *word)
{
    char q[512], cmd[700], got[512] = "";
    int rc = sh_quote(word, q, sizeof q);
    snprintf(cmd, sizeof cmd, "printf '%%s' %s", q);
    FILE *p = popen(cmd, "r");
    size_t n = p ? fread(got, 1, sizeof got - 1, p) : 0;
    got[n] = '\0';
    if (p)
        pclose(p);
    char what[600];
    snprintf(what, sizeof what, "sh_quote: sh reads [%s] back as typed (quoted %s)", word, q);
    check_true(rc == GS_OK && !strcmp(got, word), what);
}

void test_sweep(void)
{
    char q[64];
    sh_quote("a b'c$d", q, sizeof q);
    check_str(q, "'a b'\\''c$d'", "sh_quote: ' becomes '\\'' inside single quotes");
    check_int(sh_quote("abcdef", q, 8), GS_ERR, "sh_quote: a buffer too small is refused, not cut");
    quote_round_trip("/tmp/q d'x$y/`id`;\"$(ls)\" \\ *");
    quote_round_trip("''");
    quote_round_trip("");

    sweep_axis a;
    gs_err e;
    check_int(sweep_axis_parse(P_ECC, "0:200um:5", &a, &e), GS_OK, "ecc=0:200um:5 is read");
    check_int(a.n, 5, "LO:HI:N gives N values");
    check_rel(a.si[1], 50e-6, 1e-15, "the unit on HI applies to LO and the steps (50 um)");
    sweep_axis hi;
    sweep_axis_parse(P_ECC, "200um", &hi, &e);
    check_true(a.si[4] == hi.si[0], "the last value is HI exactly, as set reads it");
    free(a.si);
    free(hi.si);
    check_int(sweep_axis_parse(P_SPEED, "600,1240,1800rpm", &a, &e), GS_OK, "speed=600,1240,1800rpm is read");
    check_rel(a.si[0], 600 * 2 * PI / 60, 1e-15, "the unit on the last value applies to the bare ones");
    free(a.si);
    check_int(sweep_axis_parse(P_ECC, "0,900um", &a, &e), GS_ERR, "a value out of the parameter's range is refused");
    check_str(e.msg, "sweep: ecc must be between 0 and 500 um, got 900 um", "its message is set's");
    sweep_axis_parse(P_ECC, "0:1:1", &a, &e);
    check_str(e.msg, "sweep: ecc=LO:HI:N takes N a whole number from 2 to 100000, got '1'", "N below 2 refused");
    sweep_axis_parse(P_SIGNAL, "ay1,ay2", &a, &e);
    check_str(e.msg, "sweep: 'signal' is not a numeric parameter: a sweep varies numbers (LO:HI:N or A,B,C)",
              "a text parameter refused");
    /* a path with a line break would be two lines of the job list */
    sweep_study st;
    memset(&st, 0, sizeof st);
    snprintf(st.dir, sizeof st.dir, "/tmp/two\nlines");
    snprintf(st.do_cmds, sizeof st.do_cmds, "run");
    st.naxes = 1;
    sweep_axis_parse(P_ECC, "0,1um", &st.axis[0], &e);
    gs_params p;
    params_defaults(&p);
    int existing;
    check_int(sweep_study_write(&p, &st, "/usr/bin/gearscope", 1, &existing, &e), GS_ERR,
              "a study path with a line break is refused");
    check_str(e.msg, "sweep: the study's path and the program's must not hold a line break (the job list is a line "
              "per case)", "its message");
    sweep_study_free(&st);
    sweep_axis_parse(P_Z1, "20:21:3", &a, &e);
    check_str(e.msg, "sweep: z1 is a whole number, and z1=20:21:3 gives 20.5", "a whole-number parameter's steps");
}
