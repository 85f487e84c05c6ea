/* fuzz_quantity.c - numbers with units (units.h) and parameter values
 * (params.h).
 *
 * The first byte picks the parameter (param_parse) and the quantity kind
 * (quantity_parse, in that parameter's display unit when it is of the kind);
 * the rest is the text.  Invariants: a value accepted is finite; a
 * parameter value accepted, written as a session file writes it
 * (param_format_exact), reads back equal; every refusal has a message. */
#include "fuzz.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "params.h"

static void said(int rc, const gs_err *e)
{
    if (rc != GS_OK && !e->msg[0])
        fuzz_fail("refused without a message", NULL);
    fuzz_say(rc, e->msg);
}

int fuzz_quantity(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    fuzz_said[0] = '\0';
    param_id id = (param_id)(data[0] % P_COUNT);
    quantity_kind kind = (quantity_kind)(data[0] % Q_KIND_COUNT);
    const char *text = fuzz_text(data + 1, size - 1);
    const param_def *d = param_def_of(id);

    param_value v, back;
    gs_err e = {""};
    int rc = param_parse(id, text, &v, &e);
    said(rc, &e);
    if (rc == GS_OK) {
        if (!isfinite(v.num) || !isfinite(v.lo) || !isfinite(v.hi))
            fuzz_fail("a parameter value is not finite", text);
        char buf[PARAM_TEXT_MAX + 64];
        param_format_exact(id, &v, buf, sizeof buf);
        gs_err e2 = {""};
        if (param_parse(id, buf, &back, &e2) != GS_OK)
            fuzz_fail("a value as a session file writes it is refused", e2.msg);
        if (!param_equal(id, &v, &back))
            fuzz_fail("a value as a session file writes it reads back different", buf);
        param_format(id, &v, buf, sizeof buf);
    }

    double si = 0;
    gs_err e3 = {""};
    rc = quantity_parse(text, kind, d->kind == kind ? d->unit : "", "x", &si, &e3);
    said(rc, &e3);
    if (rc == GS_OK && !isfinite(si))
        fuzz_fail("a quantity is not finite", text);

    double pos = 0;
    gs_err e4 = {""};
    rc = positive_parse(text, "x", "Hz", &pos, &e4);
    said(rc, &e4);
    if (rc == GS_OK && !(pos > 0 && isfinite(pos)))
        fuzz_fail("positive_parse accepted a value that is not a positive number", text);

    double vpu = 0;
    char unit[32];
    gs_err e5 = {""};
    rc = vib_sensitivity_parse(text, &vpu, unit, sizeof unit, &e5);
    said(rc, &e5);
    if (rc == GS_OK && !(vpu > 0 && isfinite(vpu)))
        fuzz_fail("a sensitivity that is not a positive number", text);

    double f = 0;
    gs_err e6 = {""};
    rc = vib_convert_factor(text, "g", &f, &e6);
    said(rc, &e6);
    if (rc == GS_OK && !(f > 0 && isfinite(f)))
        fuzz_fail("a conversion factor that is not a positive number", text);
    return 0;
}
