/* import.c - the session layer's import: a measured record read into a new
 * signal set (session_ops.h).
 *
 * The readers (import_read.c and one file per format) fill a fresh set;
 * import_apply.c applies the options (name, columns, rate, units,
 * calibration, speed); session_set_insert makes it the session's, within
 * maxmem.  Each step either succeeds or leaves the session as it was: the
 * set is built aside and handed over whole.  The file is only read. */
#include "session_ops.h"
#include "strutil.h"

#include <stdlib.h>
#include <string.h>

int session_import(gs_session *s, const import_request *rq, import_result *r, gs_err *e)
{
    memset(r, 0, sizeof *r);
    if (!rq->file || !rq->file[0])
        return gs_fail(e, "import needs file=PATH (CSV, MAT, WAV, FLAC or UFF 58)");
    /* a set is large (SIGSET_COLS_MAX columns): not on the stack */
    gs_sigset *set = malloc(sizeof *set);
    if (!set)
        return gs_fail(e, "import: out of memory");
    gs_err re;
    int rc = import_read(rq->file, set, &r->info, &re);
    if (rc == GS_OK && (rc = import_apply(set, &r->info, &rq->opt, &re)) != GS_OK)
        sigset_free(set);
    if (rc == GS_OK) {
        r->replaced = session_set_find(s, set->name) != NULL;
        str_copy(r->set, set->name, sizeof r->set);
        if ((rc = session_set_insert(s, set, &re)) != GS_OK)
            sigset_free(set);
    }
    free(set);
    if (rc != GS_OK) {
        memset(r, 0, sizeof *r);
        return gs_fail(e, "import: %s", re.msg);
    }
    return GS_OK;
}
