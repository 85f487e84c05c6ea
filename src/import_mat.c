/* import_mat.c - MAT-files v4, v5 (v7 compressed too) and v7.3 (HDF5)
 * through matio (import.h).
 *
 * Every real numeric vector (N x 1 or 1 x N, N >= 2) becomes a column named
 * after its variable, in double whatever its class.  A real 1 x 1 is a
 * scalar: listed, offered as the speed when its name ends in "rpm" (any
 * case) or contains "speed", and taken as the rate of every column when it
 * is called fs (gearscope's own exports write one).  What cannot be a signal
 * (empty, a struct, a cell, text, a matrix, complex, sparse) is named in
 * info->unused with why, and the read fails, naming it, only when there is
 * no vector at all. */
#include "import.h"
#include "strutil.h"

#include <matio.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <strings.h>

static int numeric_class(enum matio_classes c)
{
    return c >= MAT_C_DOUBLE && c <= MAT_C_UINT64;
}

static double element(const matvar_t *v, size_t i)
{
    const void *d = v->data;
    switch (v->class_type) {
    case MAT_C_DOUBLE: return ((const double *)d)[i];
    case MAT_C_SINGLE: return ((const float *)d)[i];
    case MAT_C_INT8: return ((const int8_t *)d)[i];
    case MAT_C_UINT8: return ((const uint8_t *)d)[i];
    case MAT_C_INT16: return ((const int16_t *)d)[i];
    case MAT_C_UINT16: return ((const uint16_t *)d)[i];
    case MAT_C_INT32: return ((const int32_t *)d)[i];
    case MAT_C_UINT32: return ((const uint32_t *)d)[i];
    case MAT_C_INT64: return (double)((const int64_t *)d)[i];
    case MAT_C_UINT64: return (double)((const uint64_t *)d)[i];
    default: return 0;
    }
}

static size_t count_of(const matvar_t *v)
{
    size_t n = 1;
    for (int r = 0; r < v->rank; r++)
        n *= v->dims[r];
    return v->rank > 0 ? n : 0;
}

/* Why v cannot be a signal, or NULL when it is a real vector or scalar. */
static const char *why_not(const matvar_t *v, char *buf, size_t size)
{
    size_t n = count_of(v);
    switch (v->class_type) {
    case MAT_C_STRUCT: return "a struct";
    case MAT_C_CELL: return "a cell array";
    case MAT_C_CHAR: return "text";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_OBJECT: case MAT_C_FUNCTION: case MAT_C_OPAQUE: return "an object";
    default: break;
    }
    if (!numeric_class(v->class_type) || n == 0)
        return "empty, 0 samples";
    if (v->isComplex)
        return "complex";
    if (v->isLogical)
        return "logical";
    int big = 0;
    for (int r = 0; r < v->rank; r++)
        big += v->dims[r] > 1;
    if (big > 1) {
        if (v->rank == 2)
            snprintf(buf, size, "a %zu x %zu matrix", v->dims[0], v->dims[1]);
        else
            snprintf(buf, size, "an array of %d dimensions", v->rank);
        return buf;
    }
    return NULL;
}

static int looks_like_speed(const char *name)
{
    size_t n = strlen(name);
    if (n >= 3 && !strcasecmp(name + n - 3, "rpm"))
        return 1;
    for (const char *p = name; *p; p++)
        if (!strncasecmp(p, "speed", 5))
            return 1;
    return 0;
}

int import_read_mat(const char *path, gs_sigset *set, import_info *info, gs_err *e)
{
    import_matio_quiet();
    if (import_mat_check(path, e) != GS_OK)
        return GS_ERR;
    struct stat st;
    size_t fsize = stat(path, &st) == 0 && st.st_size > 0 ? (size_t)st.st_size : 0;
    mat_t *mat = Mat_Open(path, MAT_ACC_RDONLY);
    if (!mat)
        return gs_fail(e, "'%s' is not a MAT-file that matio can read (v4, v5, v7 or v7.3)", path);
    enum mat_ft ver = Mat_GetVersion(mat);
    const char *format = ver == MAT_FT_MAT73 ? "MAT v7.3" : ver == MAT_FT_MAT4 ? "MAT v4" : "MAT v5";
    /* the names first (the info, without data), then each vector read whole */
    enum { MAX_VARS = 256 };
    char (*names)[64] = calloc(MAX_VARS, sizeof *names);
    if (!names) {
        Mat_Close(mat);
        return gs_fail(e, "out of memory");
    }
    size_t nnames = 0, nvars = 0;
    int rc = GS_OK;
    matvar_t *v;
    /* every name seen: matio reads a variable by its name, the first of
     * that name, so a second one (which MATLAB never writes) would have it
     * read another's data than the one checked here */
    char **seen = NULL;
    size_t nseen = 0;
    while ((v = Mat_VarReadNextInfo(mat)) != NULL) {
        nvars++;
        char why_buf[64];
        const char *why = why_not(v, why_buf, sizeof why_buf);
        const char *name = v->name ? v->name : "";
        int twice = 0;
        for (size_t i = 0; i < nseen && !twice; i++)
            twice = !strcmp(seen[i], name);
        char **grown = twice ? seen : realloc(seen, (nseen + 1) * sizeof *seen);
        if (grown)
            seen = grown;
        if (!twice && (!grown || !(seen[nseen++] = strdup(name)))) {
            rc = gs_fail(e, "out of memory");
            Mat_VarFree(v);
            break;
        }
        if (twice) {
            rc = gs_fail(e, "'%s' is damaged: it has two variables named '%s'", path, name);
            Mat_VarFree(v);
            break;
        }
        if (why)
            import_list_add(info->unused, sizeof info->unused, "%s (%s)", name, why);
        else if (count_of(v) == 1) {
            /* a scalar: read it now */
            matvar_t *s = Mat_VarRead(mat, name);
            if (s && s->data && info->nscalars < IMPORT_SCALARS_MAX) {
                import_scalar *sc = &info->scalar[info->nscalars++];
                str_copy(sc->name, name, sizeof sc->name);
                sc->v = element(s, 0);
                if (!info->speed_scalar[0] && looks_like_speed(name))
                    str_copy(info->speed_scalar, name, sizeof info->speed_scalar);
            }
            Mat_VarFree(s);
        } else if (!sigset_name_ok(name))
            import_list_add(info->unused, sizeof info->unused, "%s (not a signal name: at most %d letters, "
                            "digits or _)", name, SIGSET_NAME_MAX - 1);
        else if (count_of(v) / 1032 > fsize) {
            /* deflate packs at most 1032 bytes into one: more samples than
             * that cannot be in the file, and matio would allocate them */
            rc = gs_fail(e, "'%s' is damaged: variable '%s' claims %zu samples, more than a file of %lld bytes "
                         "can hold", path, name, count_of(v), (long long)fsize);
            Mat_VarFree(v);
            break;
        } else if (nnames < MAX_VARS)
            str_copy(names[nnames++], name, sizeof names[0]);
        Mat_VarFree(v);
    }
    for (size_t i = 0; i < nseen; i++)
        free(seen[i]);
    free(seen);
    double fs = 0;
    for (size_t i = 0; i < info->nscalars; i++)
        if (!strcasecmp(info->scalar[i].name, "fs") && info->scalar[i].v > 0) {
            fs = info->scalar[i].v;
            snprintf(info->note, sizeof info->note, "fs from the variable '%s'", info->scalar[i].name);
        }
    for (size_t i = 0; i < nnames && rc == GS_OK; i++) {
        import_matio_last[0] = 0;
        matvar_t *d = Mat_VarRead(mat, names[i]);
        size_t n = d ? count_of(d) : 0;
        if (!d || !d->data || (d->data_size > 0 && d->nbytes < n * (size_t)d->data_size)) {
            rc = gs_fail(e, "'%s' is damaged or truncated: variable '%s' cannot be read%s%s", path, names[i],
                         import_matio_last[0] ? ": " : "", import_matio_last);
            Mat_VarFree(d);
            break;
        }
        double *x = malloc(n * sizeof *x);
        if (!x) {
            Mat_VarFree(d);
            rc = gs_fail(e, "out of memory for %zu samples", n);
            break;
        }
        for (size_t k = 0; k < n; k++)
            x[k] = element(d, k);
        Mat_VarFree(d);
        char src[160];
        snprintf(src, sizeof src, "variable %s", names[i]);
        if ((rc = sigset_add(set, names[i], "", x, n, fs, 0, DOM_TIME, src, e)) != GS_OK)
            free(x);
    }
    Mat_Close(mat);
    free(names);
    if (rc == GS_OK && nvars == 0)
        rc = gs_fail(e, "'%s' is a %s file with no variables (or is truncated)", path, format);
    if (rc == GS_OK && set->ncols == 0) {
        char has[768] = "";
        for (size_t i = 0; i < info->nscalars; i++)
            import_list_add(has, sizeof has, "%s (a scalar)", info->scalar[i].name);
        if (info->unused[0])
            import_list_add(has, sizeof has, "%s", info->unused);
        rc = gs_fail(e, "'%s' holds no signal (a real vector of 2 samples or more): %s", path, has);
    }
    if (rc == GS_OK)
        snprintf(set->format, sizeof set->format, "%s", format);
    return rc;
}
