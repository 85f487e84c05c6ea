/* import_read.c - which reader a file goes to, and what the readers share
 * (import.h). */
#define _POSIX_C_SOURCE 200809L
#include "import.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcasecmp(s + n - m, tail);
}

int import_read(const char *path, gs_sigset *set, import_info *info, gs_err *e)
{
    memset(set, 0, sizeof *set);
    memset(info, 0, sizeof *info);
    struct stat st;
    if (stat(path, &st) != 0)
        return gs_fail(e, "cannot read '%s': %s", path, strerror(errno));
    if (S_ISDIR(st.st_mode))
        return gs_fail(e, "'%s' is a directory: give a file", path);
    if (!S_ISREG(st.st_mode))
        return gs_fail(e, "'%s' is not a regular file (a FIFO, a device or a socket): import reads files only",
                       path);
    FILE *f = fopen(path, "rb");
    if (!f)
        return gs_fail(e, "cannot read '%s': %s", path, strerror(errno));
    unsigned char head[528] = {0};
    size_t got = fread(head, 1, sizeof head, f);
    fclose(f);
    static const unsigned char hdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    int rc;
    if ((got >= 128 && !memcmp(head, "MATLAB 5.0", 10)) || (got >= 520 && !memcmp(head + 512, hdf5, 8)) ||
        ends_with(path, ".mat"))
        rc = import_read_mat(path, set, info, e);
    else if ((got >= 4 && (!memcmp(head, "RIFF", 4) || !memcmp(head, "RF64", 4) || !memcmp(head, "fLaC", 4) ||
                           !memcmp(head, "OggS", 4) || !memcmp(head, "FORM", 4) || !memcmp(head, ".snd", 4))) ||
             ends_with(path, ".wav") || ends_with(path, ".flac") || ends_with(path, ".aiff") ||
             ends_with(path, ".ogg"))
        rc = import_read_snd(path, set, info, e);
    else if (ends_with(path, ".uff") || ends_with(path, ".unv") ||
             (got >= 7 && !memcmp(head, "    -1", 6) && (head[6] == '\n' || head[6] == '\r')))
        rc = import_read_uff(path, set, info, e);
    else
        rc = import_read_csv(path, set, info, e);
    /* a path open() took is shorter than PATH_MAX, the origin's size:
     * refused, never cut, should that ever not hold */
    if (rc == GS_OK && strlen(path) >= sizeof set->origin)
        rc = gs_fail(e, "file name '%.32s...' is %zu bytes, longer than the %zu a set's origin keeps", path,
                     strlen(path), sizeof set->origin - 1);
    if (rc != GS_OK)
        sigset_free(set);
    else
        memcpy(set->origin, path, strlen(path) + 1);
    return rc;
}
