/* lexer.c - see lexer.h */
#define _POSIX_C_SOURCE 200809L
#include "lexer.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct buf {
    char *s;
    size_t len, cap;
} buf;

static int buf_put(buf *b, char c)
{
    if (b->len + 2 > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 32;
        char *s = realloc(b->s, cap);
        if (!s)
            return GS_ERR;
        b->s = s;
        b->cap = cap;
    }
    b->s[b->len++] = c;
    b->s[b->len] = '\0';
    return GS_OK;
}

static int buf_puts(buf *b, const char *s)
{
    for (; *s; s++)
        if (buf_put(b, *s) != GS_OK)
            return GS_ERR;
    return GS_OK;
}

static int push_word(lex_cmd *c, buf *w, int eq)
{
    lex_word *a = realloc(c->argv, (size_t)(c->argc + 1) * sizeof *a);
    if (!a)
        return GS_ERR;
    c->argv = a;
    a[c->argc].text = w->s ? w->s : strdup("");
    a[c->argc].eq = eq;
    if (!a[c->argc].text)
        return GS_ERR;
    c->argc++;
    w->s = NULL;
    w->len = w->cap = 0;
    return GS_OK;
}

static int push_cmd(lex_line *l, lex_cmd *c)
{
    if (c->argc == 0)
        return GS_OK;
    lex_cmd *a = realloc(l->cmd, (size_t)(l->ncmd + 1) * sizeof *a);
    if (!a)
        return GS_ERR;
    l->cmd = a;
    a[l->ncmd++] = *c;
    c->argc = 0;
    c->argv = NULL;
    return GS_OK;
}

static void free_cmd(lex_cmd *c)
{
    for (int i = 0; i < c->argc; i++)
        free(c->argv[i].text);
    free(c->argv);
    c->argc = 0;
    c->argv = NULL;
}

void lex_free(lex_line *l)
{
    for (int i = 0; i < l->ncmd; i++)
        free_cmd(&l->cmd[i]);
    free(l->cmd);
    l->cmd = NULL;
    l->ncmd = 0;
}

int lex_split(const char *text, const lex_args *args, lex_line *out, gs_err *e)
{
    lex_line l = {0, NULL};
    lex_cmd c = {0, NULL};
    buf w = {NULL, 0, 0};
    int in_word = 0, eq = -1, quoted = 0;
    const char *p = text;

#define OOM() do { gs_fail(e, "out of memory"); goto fail; } while (0)
    for (;; p++) {
        char ch = *p;
        if (quoted) {
            if (ch == '\0') {
                gs_fail(e, "unterminated quote: a \" is missing");
                goto fail;
            }
            if (ch == '"') {
                quoted = 0;
                continue;
            }
            if (ch == '\\' && (p[1] == '"' || p[1] == '\\' || p[1] == '$')) {
                if (buf_put(&w, *++p) != GS_OK)
                    OOM();
                continue;
            }
        } else if (ch == '\0' || ch == ' ' || ch == '\t' || ch == '\r' ||
                   ch == '\n' || ch == ';' || (ch == '#' && !in_word)) {
            if (in_word && push_word(&c, &w, eq) != GS_OK)
                OOM();
            in_word = 0;
            eq = -1;
            if (ch == ';' || ch == '\n' || ch == '\0' || ch == '#')
                if (push_cmd(&l, &c) != GS_OK)
                    OOM();
            if (ch == '\0' || ch == '#')
                break;
            continue;
        } else if (ch == '"') {
            quoted = 1;
            if (!in_word) {
                in_word = 1;
                if (buf_puts(&w, "") != GS_OK)
                    OOM();
            }
            continue;
        } else if (ch == '=' && eq < 0 && in_word) {
            eq = (int)w.len;
        }
        if (ch == '$' && p[1] >= '0' && p[1] <= '9') {
            int k = p[1] - '0';
            if (!args || k >= args->argc) {
                gs_fail(e, "script argument $%d is not given (%d given)", k,
                        args ? args->argc - 1 : 0);
                goto fail;
            }
            in_word = 1;
            if (buf_puts(&w, args->argv[k]) != GS_OK)
                OOM();
            p++;
            continue;
        }
        in_word = 1;
        if (buf_put(&w, ch) != GS_OK)
            OOM();
    }
#undef OOM
    *out = l;
    return GS_OK;
fail:
    free(w.s);
    free_cmd(&c);
    lex_free(&l);
    return GS_ERR;
}

void lex_quote(const char *word, char *out, size_t n)
{
    int plain = word[0] != '\0';
    for (const char *c = word; *c; c++)
        if (strchr(" \t\r\n\"\\;#=$", *c))   /* \r, \n end a word too */
            plain = 0;
    size_t k = 0;
    if (plain) {
        for (; *word && k + 1 < n; word++)
            out[k++] = *word;
    } else {
        if (k + 1 < n)
            out[k++] = '"';
        for (; *word && k + 3 < n; word++) {
            if (*word == '"' || *word == '\\' || *word == '$')
                out[k++] = '\\';
            out[k++] = *word;
        }
        if (k + 1 < n)
            out[k++] = '"';
    }
    out[k] = '\0';
}

/* ---- bounded reading ---------------------------------------------------- */

int lex_open(const char *path, size_t max_total, const char *what, FILE **out, int *refused, gs_err *e)
{
    *out = NULL;
    *refused = 0;
    /* O_NONBLOCK: a FIFO's open does not wait for a writer */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0)
        return gs_fail(e, "cannot open '%s': %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int er = errno;
        close(fd);
        return gs_fail(e, "cannot open '%s': %s", path, strerror(er));
    }
    *refused = 1;
    if (S_ISDIR(st.st_mode)) {
        close(fd);
        return gs_fail(e, "'%s' is a directory, not a %s", path, what);
    }
    if (S_ISREG(st.st_mode) && max_total && (unsigned long long)st.st_size > max_total) {
        close(fd);
        return gs_fail(e, "'%s' is %lld bytes, more than the %zu a %s may hold", path, (long long)st.st_size,
                       max_total, what);
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0)
        fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    FILE *f = fdopen(fd, "r");
    if (!f) {
        int er = errno;
        close(fd);
        *refused = 0;
        return gs_fail(e, "cannot open '%s': %s", path, strerror(er));
    }
    *refused = 0;
    *out = f;
    return GS_OK;
}

void lex_reader_init(lex_reader *r, FILE *f, size_t max_total)
{
    memset(r, 0, sizeof *r);
    r->f = f;
    r->max_line = LEX_LINE_MAX;
    r->max_total = max_total;
}

void lex_reader_free(lex_reader *r)
{
    free(r->line);
    r->line = NULL;
    r->cap = 0;
}

int lex_read_line(lex_reader *r, gs_err *e)
{
    size_t n = 0;
    int c;
    r->complete = 0;
    if (!r->line) {
        r->cap = 256;
        r->line = malloc(r->cap);
        if (!r->line)
            return gs_fail(e, "out of memory");
    }
    r->line[0] = '\0';
    errno = 0;
    while ((c = getc(r->f)) != EOF) {
        if (n == 0)
            r->lineno++;
        if (n + 1 >= r->max_line) {
            r->line[n] = '\0';
            return gs_fail(e, "this line is longer than %zu bytes, the most a line may hold", r->max_line - 1);
        }
        if (r->max_total && ++r->total > r->max_total)
            return gs_fail(e, "the input goes on past %zu bytes, the most it may hold", r->max_total);
        if (c == '\0') {
            r->line[n] = '\0';
            return gs_fail(e, "a NUL byte at column %zu: command files and sessions are text "
                           "(nothing after it would be read)", n + 1);
        }
        if (n + 2 > r->cap) {
            size_t cap = 2 * r->cap;
            char *l = realloc(r->line, cap);
            if (!l)
                return gs_fail(e, "out of memory");
            r->line = l;
            r->cap = cap;
        }
        r->line[n++] = (char)c;
        if (c == '\n') {
            r->complete = 1;
            break;
        }
    }
    r->line[n] = '\0';
    if (c == EOF && ferror(r->f)) {
        int er = errno;
        clearerr(r->f);
        errno = er;
        return gs_fail(e, "cannot read: %s", strerror(er ? er : EIO));
    }
    return n > 0;
}
