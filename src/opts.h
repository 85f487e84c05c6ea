/* opts.h - typed key=value options, declared once per command.
 *
 * A command lists its options in a table of opt_def (git's parse-options
 * is the model): the name, how the value is read, the default, one line
 * of help, and where in the command's request struct the value goes.
 * opts_parse reads the words into the struct; help, completion and the
 * man page read the same table, so what a command takes is said once.
 *
 * Each option's field is an opt_text, opt_int or opt_num: the value and
 * whether it was given.  An option with a literal default (def) gets that
 * value when not given (given stays 0); one whose default depends on the
 * session or the signal says so in def_note, and its command looks at
 * `given`.
 *
 * Messages name the command ("spectrum: nfft must be a whole number from
 * 0 to 16777216, got 'x'"); the structural ones are those of every
 * key=value command. */
#ifndef OPTS_H
#define OPTS_H

#include <stddef.h>

#include "lexer.h"
#include "optval.h"
#include "params.h"
#include "units.h"


typedef enum opt_type {
    OPT_TEXT,       /* opt_text: the word as typed, checked by the command */
    OPT_INT,        /* opt_int: a whole number in [lo, hi] */
    OPT_PARAM,      /* opt_num: read as parameter `param` is (its units, range, messages) */
    OPT_QUANTITY,   /* opt_num: a quantity of `kind`, bare numbers in `unit`; SI */
    OPT_POSITIVE,   /* opt_num: a plain number above 0 (`unit` only names it) */
    OPT_CHOICE,     /* opt_int: the index of the word in `choices` */
} opt_type;

typedef struct opt_def {
    const char *name;
    opt_type type;
    size_t offset;              /* of its opt_text/opt_int/opt_num in the request */
    const char *def;            /* the value when not given, as typed; NULL: none */
    const char *def_note;       /* when the default is not a literal: where it comes from */
    const char *help;
    long lo, hi;                /* OPT_INT */
    param_id param;             /* OPT_PARAM */
    quantity_kind kind;         /* OPT_QUANTITY */
    const char *unit;           /* OPT_QUANTITY, OPT_POSITIVE */
    const char *const *choices; /* OPT_CHOICE, NULL-terminated */
} opt_def;

/* Table rows, so that each reads as what it declares.  T is the request
 * struct, F its field. */
#define OPT_TEXT_(T, F, NAME, DEF, NOTE, HELP) \
    {NAME, OPT_TEXT, offsetof(T, F), DEF, NOTE, HELP, 0, 0, 0, Q_NONE, NULL, NULL}
#define OPT_INT_(T, F, NAME, LO, HI, DEF, NOTE, HELP) \
    {NAME, OPT_INT, offsetof(T, F), DEF, NOTE, HELP, LO, HI, 0, Q_NONE, NULL, NULL}
#define OPT_PARAM_(T, F, NAME, PARAM, DEF, NOTE, HELP) \
    {NAME, OPT_PARAM, offsetof(T, F), DEF, NOTE, HELP, 0, 0, PARAM, Q_NONE, NULL, NULL}
#define OPT_QUANTITY_(T, F, NAME, KIND, UNIT, DEF, NOTE, HELP) \
    {NAME, OPT_QUANTITY, offsetof(T, F), DEF, NOTE, HELP, 0, 0, 0, KIND, UNIT, NULL}
#define OPT_POSITIVE_(T, F, NAME, UNIT, DEF, NOTE, HELP) \
    {NAME, OPT_POSITIVE, offsetof(T, F), DEF, NOTE, HELP, 0, 0, 0, Q_NONE, UNIT, NULL}
#define OPT_CHOICE_(T, F, NAME, CHOICES, DEF, NOTE, HELP) \
    {NAME, OPT_CHOICE, offsetof(T, F), DEF, NOTE, HELP, 0, 0, 0, Q_NONE, NULL, CHOICES}
#define OPT_END {NULL, OPT_TEXT, 0, NULL, NULL, NULL, 0, 0, 0, Q_NONE, NULL, NULL}

/* Read every word as one of the NULL-terminated table's options into
 * *request (each option's field reset, then its literal default).  Fails on a plain
 * word, an unknown key, a key given twice or a value its type refuses;
 * the message starts with "CMD: ". */
int opts_parse(const char *cmd, const opt_def *opts, int argc, lex_word *argv, void *request,
               gs_err *e);

/* Was option o given in the request opts_parse filled? */
int opts_given(const opt_def *o, const void *request);

/* The option called `name`, or NULL. */
const opt_def *opts_find(const opt_def *opts, const char *name);

/* "key1= key2= ...": what the structural messages offer. */
void opts_names(const opt_def *opts, char *buf, size_t n);

/* The default as help shows it: def, else def_note (NULL: none, as for
 * a required option). */
const char *opts_default_text(const opt_def *o);

/* One line of help about o: what it is (a parameter's own help when the
 * table gives none) and its default, as help CMD and the man page say it. */
void opts_describe(const opt_def *o, char *buf, size_t n);

#endif
