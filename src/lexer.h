/* lexer.h - the command language's words.
 *
 * One line holds one or more commands separated by ';'.  Words are split on
 * blanks; "double quotes" keep blanks (\", \\ and \$ escape inside them); '#'
 * at the start of a word begins a comment.  A word key=value keeps its '='
 * position (an '=' inside quotes does not count), so file="my run.png" is
 * an option and "a=b" is a plain word.  $1..$9 expand to a script's
 * arguments and $0 to the script's name. */
#ifndef LEXER_H
#define LEXER_H

#include <stdio.h>

#include "gs.h"

typedef struct lex_word {
    char *text;
    int eq;        /* offset of the unquoted '=', or -1 */
} lex_word;

typedef struct lex_cmd {
    int argc;
    lex_word *argv;
} lex_cmd;

typedef struct lex_line {
    int ncmd;
    lex_cmd *cmd;
} lex_line;

typedef struct lex_args {
    int argc;              /* argv[0] is the script name */
    char *const *argv;
} lex_args;

/* Split `text` into commands.  args may be NULL (no $N expansion).
 * On success the caller frees *out with lex_free. */
int lex_split(const char *text, const lex_args *args, lex_line *out, gs_err *e);
void lex_free(lex_line *l);

/* ---- reading lines of command files and sessions, bounded -------------- */

#define LEX_LINE_MAX 65536              /* bytes of one line, its newline included */
#define LEX_SCRIPT_MAX (16u << 20)      /* bytes of a command file */
#define LEX_SESSION_MAX (1u << 20)      /* bytes of a session file */

/* Open a file of text to read lines from.  Refused (GS_ERR, *refused = 1)
 * when it is a directory or a regular file larger than max_total bytes
 * ("'PATH' is a directory, not a WHAT"); GS_ERR with *refused = 0
 * when it cannot be opened ("cannot open 'PATH': ...").  A FIFO is opened
 * without waiting for a writer: one that has none reads as empty. */
int lex_open(const char *path, size_t max_total, const char *what, FILE **out, int *refused, gs_err *e);

typedef struct lex_reader {
    FILE *f;
    size_t max_line;    /* LEX_LINE_MAX */
    size_t max_total;   /* bytes in all, 0: no bound (a pipe on stdin) */
    size_t total;
    int lineno;         /* of the line last read */
    int complete;       /* it ended with a newline */
    char *line;         /* the line last read, NUL-terminated */
    size_t cap;
} lex_reader;

void lex_reader_init(lex_reader *r, FILE *f, size_t max_total);
void lex_reader_free(lex_reader *r);

/* The next line into r->line: 1, or 0 at the end, or GS_ERR with a message
 * for the line (longer than max_line, a NUL byte in it, past max_total, a
 * read error; errno is EINTR when a signal interrupted the read). */
int lex_read_line(lex_reader *r, gs_err *e);

/* Quote a word so that lex_split reads it back as the same word. */
void lex_quote(const char *word, char *buf, size_t n);

#endif
