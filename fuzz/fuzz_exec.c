/* fuzz_exec.c - one line through exec_line on a fresh session.
 *
 * Only the commands that neither touch files, the terminal or gnuplot nor
 * compute for long are run: the parameters (help, set, show, reset,
 * status), the sets (signals, drop, quit) and the analysis commands, which
 * on a session without signals parse their options and then refuse.  load,
 * save, source, import, export, plot, history and tui would read or write
 * files or the terminal, and run, stiffness and modes compute for as long as
 * their parameters ask (their bounds are the "bounds" part's); a line that
 * names any of them, or a file= option, is only lexed.
 *
 * Invariants: a line of one command that fails leaves the parameters as
 * they were; every error is one line on the error stream. */
#define _POSIX_C_SOURCE 200809L
#include "fuzz.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exec.h"

static const char *const safe[] = {
    "help", "set", "show", "reset", "status", "signals", "drop", "quit",
    "spectrum", "peaks", "stft", "waterfall", "rpmmap", "ordermap", "orderspectrum",
    "filter", "envelope", "kurtogram", "integrate", "cepstrum", "tacho", "tsa", "indicators",
    "fit",      /* on a session without signals it refuses before any model run */
    NULL,
};

static int allowed(const lex_line *l)
{
    for (int i = 0; i < l->ncmd; i++) {
        int ok = 0;
        for (int k = 0; safe[k]; k++)
            ok |= !strcmp(l->cmd[i].argv[0].text, safe[k]);
        if (!ok)
            return 0;
        for (int j = 1; j < l->cmd[i].argc; j++)
            if (!strncmp(l->cmd[i].argv[j].text, "file=", 5))
                return 0;
    }
    return 1;
}

int fuzz_exec(const uint8_t *data, size_t size)
{
    static gs_session s;
    static gs_params before;
    static FILE *devnull;
    const char *line = fuzz_text(data, size);
    fuzz_said[0] = '\0';
    lex_line l;
    gs_err e = {""};
    if (lex_split(line, NULL, &l, &e) != GS_OK) {
        fuzz_say(GS_ERR, e.msg);
        return 0;
    }
    int ok = allowed(&l), one = l.ncmd == 1;
    lex_free(&l);
    if (!ok) {
        snprintf(fuzz_said, sizeof fuzz_said, "not run");
        return 0;
    }
    if (!devnull && !(devnull = fopen("/dev/null", "w")))
        fuzz_fail("cannot open /dev/null", NULL);
    char *errs = NULL;
    size_t nerrs = 0;
    FILE *err = open_memstream(&errs, &nerrs);
    if (!err)
        fuzz_fail("open_memstream", NULL);
    session_init(&s);
    before = s.params;
    gs_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.session = &s;
    ctx.out = devnull;
    ctx.err_out = err;
    int rc = exec_line(&ctx, line);
    fclose(err);
    if (one && rc != GS_OK && !params_equal(&before, &s.params))
        fuzz_fail("a failed command changed the parameters", line);
    if (rc != GS_OK && ctx.failures < 1)
        fuzz_fail("exec_line failed without counting a failure", line);
    /* "gearscope: MSG\n" once per failed command */
    int lines = 0;
    for (size_t i = 0; i < nerrs; i++)
        lines += errs[i] == '\n';
    if (lines != ctx.failures || (nerrs && errs[nerrs - 1] != '\n'))
        fuzz_fail("errors are not one line each", errs);
    snprintf(fuzz_said, sizeof fuzz_said, "%s%s", rc == GS_OK ? "ok\n" : "", errs);
    size_t k = strlen(fuzz_said);
    if (k && fuzz_said[k - 1] == '\n')
        fuzz_said[k - 1] = '\0';
    free(errs);
    session_free(&s);
    return 0;
}
