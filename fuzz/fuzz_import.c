/* fuzz_import.c - import_read on a file holding the input, one target per
 * format: the file is named in.csv, in.mat, in.wav or in.uff, so the
 * extension picks the reader when the first bytes do not (import_read).
 *
 * Invariants: a refused file has a message and leaves the set empty; a
 * file read gives at least one column, each with samples, a name, a
 * finite rate >= 0 and a finite start, and a format. */
#include "fuzz.h"

#include <math.h>
#include <string.h>

#include "import.h"

static int import_one(const char *ext, const uint8_t *data, size_t size)
{
    static gs_sigset set;
    static import_info info;
    fuzz_said[0] = '\0';
    const char *path = fuzz_file(ext, data, size);
    gs_err e = {""};
    int rc = import_read(path, &set, &info, &e);
    fuzz_say(rc, e.msg);
    if (rc != GS_OK) {
        if (!e.msg[0])
            fuzz_fail("import_read failed without a message", NULL);
        if (strchr(e.msg, '\n'))
            fuzz_fail("a message of more than one line", e.msg);
        if (set.ncols || set.run)
            fuzz_fail("a refused file left columns in the set", e.msg);
        return 0;
    }
    if (set.ncols < 1 || set.ncols > SIGSET_COLS_MAX)
        fuzz_fail("a file read without columns", NULL);
    if (!set.format[0])
        fuzz_fail("a file read without a format", NULL);
    for (size_t i = 0; i < set.ncols; i++) {
        const sig_column *c = &set.col[i];
        if (!c->x || c->n < 1 || !c->name[0])
            fuzz_fail("a column without samples or a name", c->name);
        if (!isfinite(c->fs) || c->fs < 0 || !isfinite(c->t0))
            fuzz_fail("a column's rate or start is not a finite number", c->name);
        volatile double sum = 0;    /* every sample readable (ASan checks the length) */
        for (size_t k = 0; k < c->n; k++)
            sum += c->x[k];
        (void)sum;
    }
    sigset_free(&set);
    return 0;
}

int fuzz_csv(const uint8_t *d, size_t n) { return import_one("csv", d, n); }
int fuzz_mat(const uint8_t *d, size_t n) { return import_one("mat", d, n); }
int fuzz_wav(const uint8_t *d, size_t n) { return import_one("wav", d, n); }
int fuzz_uff(const uint8_t *d, size_t n) { return import_one("uff", d, n); }
