/* cmd_history.c - history: the lines typed at the prompt, from the history
 * file the shell appends each one to (so they are there after a crash, and
 * from a script the previous sessions' lines can be read too). */
#define _POSIX_C_SOURCE 200809L
#include "cmd.h"
#include "strutil.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

int history_file(char *buf, size_t n)
{
    const char *env = getenv("GEARSCOPE_HISTORY");
    /* a path that does not fit is no history file, never a cut one (that
     * would name another file) */
    buf[0] = '\0';
    if (env) {
        if (strlen(env) >= n)
            return 0;
        str_copy(buf, env, n);
        return buf[0] != '\0';
    }
    const char *home = getenv("HOME");
    if (!home || !*home)
        return 0;
    int len = snprintf(buf, n, "%s/.gearscope_history", home);
    if (len < 0 || (size_t)len >= n) {
        buf[0] = '\0';
        return 0;
    }
    return 1;
}

static int do_history(gs_ctx *ctx, int argc, lex_word *argv)
{
    long last = 20;
    if (argc > 1)
        return cmd_fail(ctx, "history takes at most one N (the last N lines)");
    if (argc == 1) {
        char *end;
        errno = 0;
        last = strtol(argv[0].text, &end, 10);
        if (!argv[0].text[0] || *end || errno || last < 1 || last > 100000)
            return cmd_fail(ctx, "history: N must be a whole number from 1 to 100000, got '%s'",
                            argv[0].text);
    }
    char path[4096];
    if (!history_file(path, sizeof path))
        return cmd_fail(ctx, "history: there is no history file (GEARSCOPE_HISTORY is empty, HOME is "
                        "not set, or the path is longer than %zu bytes)", sizeof path - 1);
    FILE *f = fopen(path, "r");
    if (!f) {
        if (errno == ENOENT)
            return GS_OK;   /* nothing typed yet */
        return cmd_fail(ctx, "history: cannot open '%s': %s", path, strerror(errno));
    }
    /* a ring of the last N lines, numbered as readline numbers them */
    char **ring = calloc((size_t)last, sizeof *ring);
    if (!ring) {
        fclose(f);
        return cmd_fail(ctx, "history: out of memory");
    }
    char *line = NULL;
    size_t cap = 0;
    long count = 0;
    ssize_t len;
    while ((len = getline(&line, &cap, f)) >= 0) {
        if (len > 0 && line[len - 1] == '\n')
            line[len - 1] = '\0';
        free(ring[count % last]);
        ring[count % last] = line;
        line = NULL;
        cap = 0;
        count++;
    }
    free(line);
    fclose(f);
    for (long i = count > last ? count - last : 0; i < count; i++)
        fprintf(ctx->out, "%5ld  %s\n", i + 1, ring[i % last]);
    for (long i = 0; i < last; i++)
        free(ring[i]);
    free(ring);
    return GS_OK;
}

const command_def cmd_history = {
    "history", do_history, "history [N]",
    "the last N lines typed at the prompt (default 20)",
    "Lists the last N lines of the prompt's history (default 20), numbered\n"
    "from the oldest line kept.  The shell appends every line to the history\n"
    "file as it is typed (~/.gearscope_history, or GEARSCOPE_HISTORY; empty\n"
    "turns history off) and keeps the last 1000, so the list spans earlier\n"
    "sessions too.  Up and Down at the prompt recall them; Ctrl-R searches.",
    COMPLETE_NONE,
    0,
    NULL, NULL, NULL,
};
