/* csv.h - CSV exports in the workbench's convention (spec workbench.md):
 * comma separated, C locale, leading '#' provenance lines (the first names
 * gearscope and its version), one header line of `name [unit]` columns,
 * then rows with %.9g or more digits.
 *
 * A document is built in memory and written atomically.  An existing file
 * is replaced only if it is itself a gearscope export (its first line
 * starts with CSV_MAGIC), unless the caller allows overwriting. */
#ifndef CSV_H
#define CSV_H

#include <stdio.h>

#include "lexer.h"
#include "session.h"

#define CSV_MAGIC "# gearscope "

typedef struct csv_doc {
    FILE *f;        /* write rows here (fprintf) */
    char *text;
    size_t len;
} csv_doc;

/* Start a document: the provenance lines for `command`, with the values in
 * `p` of the parameters `ids` (n of them). */
int csv_begin(csv_doc *d, const gs_session *s, const gs_params *p, const char *command,
              const param_id *ids, int n, gs_err *e);

/* The command line of an export, rebuilt from its words so that it runs
 * again (values quoted where needed), whole: malloc'd (the caller frees
 * it), NULL when out of memory. */
char *csv_command_text(const char *head, int argc, const lex_word *argv);
/* The same into buf (a view's fixed provenance), never cut: GS_ERR ("HEAD:
 * the command line is N bytes, longer than the M a view keeps as its
 * provenance") when it does not fit in n - 1 bytes. */
int csv_command_line(char *buf, size_t n, const char *head, int argc, const lex_word *argv, gs_err *e);

/* Check the target, write atomically, free the document (also on error). */
int csv_commit(csv_doc *d, const char *path, int overwrite, gs_err *e);
void csv_discard(csv_doc *d);

#endif
