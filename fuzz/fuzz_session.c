/* fuzz_session.c - session_load on a file holding the input.
 *
 * Invariants: a file refused has a message and leaves *out as it was; a
 * file accepted gives parameters that pass the cross-parameter checks and
 * that, saved and loaded again, are the same. */
#define _POSIX_C_SOURCE 200809L
#include "fuzz.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "gearbox.h"
#include "session.h"

int fuzz_session(const uint8_t *data, size_t size)
{
    static gs_params p, q, sentinel;
    static int init;
    if (!init) {
        params_defaults(&sentinel);
        sentinel.v[0].num = -12345.5;  /* no file gives this: out untouched shows */
        init = 1;
    }
    fuzz_said[0] = '\0';
    const char *path = fuzz_file("gss", data, size);
    p = sentinel;
    gs_err e = {""};
    int rc = session_load(path, &p, &e);
    fuzz_say(rc, e.msg);
    if (rc != GS_OK) {
        if (!e.msg[0])
            fuzz_fail("session_load failed without a message", NULL);
        if (memcmp(&p, &sentinel, sizeof p))
            fuzz_fail("a refused session file changed *out", e.msg);
        return 0;
    }
    gs_err e2 = {""};
    if (params_check(&p, &e2) != GS_OK)
        fuzz_fail("a loaded session fails the checks", e2.msg);
    /* saved and loaded again: the same parameters */
    char again[700];
    snprintf(again, sizeof again, "%s.again.gss", path);
    unlink(again);
    if (session_save(&p, again, 1, &e2) != GS_OK)
        fuzz_fail("a loaded session cannot be saved", e2.msg);
    q = sentinel;
    if (session_load(again, &q, &e2) != GS_OK)
        fuzz_fail("a saved session cannot be loaded", e2.msg);
    if (!params_equal(&p, &q))
        fuzz_fail("a session saved and loaded again differs", NULL);
    unlink(again);
    return 0;
}
