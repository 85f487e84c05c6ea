/* fuzz_lexer.c - the command language's words (lexer.h).
 *
 * Any text is split into commands or refused with a message; each word of
 * a split line quoted by lex_quote reads back as exactly that one word (the
 * contract completion and history rely on); a word's '=' offset points at
 * an '='.  Three script arguments are given so that $0..$3 expand. */
#include "fuzz.h"

#include <stdlib.h>
#include <string.h>

#include "lexer.h"

int fuzz_lexer(const uint8_t *data, size_t size)
{
    static char *const argv[] = {"script.gsc", "a b", "$1\"", ""};
    const lex_args args = {4, argv};
    const char *text = fuzz_text(data, size);
    lex_line l;
    gs_err e = {""};
    fuzz_said[0] = '\0';
    int rc = lex_split(text, &args, &l, &e);
    fuzz_say(rc, e.msg);
    if (rc != GS_OK) {
        if (!e.msg[0])
            fuzz_fail("lex_split failed without a message", text);
        return 0;
    }
    for (int i = 0; i < l.ncmd; i++) {
        if (l.cmd[i].argc < 1)
            fuzz_fail("an empty command", text);
        for (int j = 0; j < l.cmd[i].argc; j++) {
            const lex_word *w = &l.cmd[i].argv[j];
            size_t n = strlen(w->text);
            if (w->eq >= 0 && ((size_t)w->eq >= n || w->text[w->eq] != '='))
                fuzz_fail("'=' offset not at an '='", w->text);
            size_t cap = 2 * n + 3;
            char *q = malloc(cap);
            if (!q)
                fuzz_fail("out of memory", NULL);
            lex_quote(w->text, q, cap);
            lex_line back;
            gs_err e2 = {""};
            if (lex_split(q, NULL, &back, &e2) != GS_OK)
                fuzz_fail("a quoted word is refused", e2.msg);
            if (back.ncmd != 1 || back.cmd[0].argc != 1 || strcmp(back.cmd[0].argv[0].text, w->text))
                fuzz_fail("a quoted word does not read back as itself", q);
            lex_free(&back);
            free(q);
        }
    }
    lex_free(&l);
    return 0;
}
