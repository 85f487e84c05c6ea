/* csv.c - see csv.h */
#define _POSIX_C_SOURCE 200809L
#include "csv.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

char *csv_command_text(const char *head, int argc, const lex_word *argv)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        return NULL;
    fputs(head, f);
    for (int i = 0; i < argc; i++) {
        /* quoted, a word takes at most 2 bytes a byte and its two quotes */
        const char *w = argv[i].eq > 0 ? argv[i].text + argv[i].eq + 1 : argv[i].text;
        size_t n = 2 * strlen(w) + 3;
        char *q = malloc(n);
        if (!q) {
            fclose(f);
            free(text);
            return NULL;
        }
        lex_quote(w, q, n);
        if (argv[i].eq > 0)
            fprintf(f, " %.*s=%s", argv[i].eq, argv[i].text, q);
        else
            fprintf(f, " %s", q);
        free(q);
    }
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}

int csv_command_line(char *buf, size_t n, const char *head, int argc, const lex_word *argv, gs_err *e)
{
    char *text = csv_command_text(head, argc, argv);
    if (!text)
        return gs_fail(e, "%s: out of memory", head);
    size_t len = strlen(text);
    if (len >= n) {
        free(text);
        return gs_fail(e, "%s: the command line is %zu bytes, longer than the %zu a view keeps as its "
                       "provenance", head, len, n - 1);
    }
    memcpy(buf, text, len + 1);
    free(text);
    return GS_OK;
}

int csv_begin(csv_doc *d, const gs_session *s, const gs_params *p, const char *command,
              const param_id *ids, int n, gs_err *e)
{
    d->text = NULL;
    d->len = 0;
    d->f = open_memstream(&d->text, &d->len);
    if (!d->f)
        return gs_fail(e, "out of memory");
    fprintf(d->f, CSV_MAGIC "%s export\n", GS_VERSION);
    fprintf(d->f, "# session: %s%s%s\n", s->name, s->path[0] ? " from " : " (built-in defaults)",
            s->path);
    fprintf(d->f, "# command: %s\n", command);
    if (n > 0) {
        fprintf(d->f, "# parameters:");
        for (int i = 0; i < n; i++) {
            char v[PARAM_TEXT_MAX + 16];
            param_format_exact(ids[i], &p->v[ids[i]], v, sizeof v);
            fprintf(d->f, " %s=%s", param_def_of(ids[i])->name, v);
        }
        fprintf(d->f, "\n");
    }
    return GS_OK;
}

void csv_discard(csv_doc *d)
{
    if (d->f)
        fclose(d->f);
    free(d->text);
    d->f = NULL;
    d->text = NULL;
}

int csv_commit(csv_doc *d, const char *path, int overwrite, gs_err *e)
{
    if (fclose(d->f) != 0) {
        d->f = NULL;
        csv_discard(d);
        return gs_fail(e, "out of memory");
    }
    d->f = NULL;
    file_target t;
    int rc;
    if (file_target_open(path, &t, e) != GS_OK)
        rc = GS_ERR;
    else if (!overwrite && file_has_magic(path, CSV_MAGIC, strlen(CSV_MAGIC)) == 0)
        rc = gs_fail(e, "'%s' exists and is not a gearscope export: not replacing it "
                     "(set overwrite on to allow)", path);
    else
        rc = file_write_atomic(path, d->text, d->len, e);
    csv_discard(d);
    return rc;
}
