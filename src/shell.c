/* shell.c - see shell.h */
#define _POSIX_C_SOURCE 200809L
#include "shell.h"
#include "exec.h"
#include "strutil.h"
#include "tui.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

#define PROMPT "gearscope> "
#define HISTORY_LINES 1000

/* ---- completion ------------------------------------------------------ */

#define MAX_CANDIDATES 512
static const char *candidates[MAX_CANDIDATES];
static int ncandidates;
static char choice_store[64][64];

static void add_candidate(const char *s)
{
    if (ncandidates < MAX_CANDIDATES)
        candidates[ncandidates++] = s;
}

/* The options' "name=" that start with text; how many. */
static int add_options(const opt_def *opts, const char *text)
{
    static char names[64][40];
    int n = 0;
    for (const opt_def *o = opts; o->name && n < 64; o++) {
        snprintf(names[n], sizeof names[n], "%s=", o->name);
        if (strncmp(names[n], text, strlen(text)) == 0)
            add_candidate(names[n++]);
    }
    return n;
}

static char *candidate_generator(const char *text, int state)
{
    static int next;
    static size_t len;
    if (state == 0) {
        next = 0;
        len = strlen(text);
    }
    while (next < ncandidates) {
        const char *c = candidates[next++];
        if (strncmp(c, text, len) == 0)
            return strdup(c);
    }
    return NULL;
}

static void add_commands(void)
{
    for (int i = 0; command_table[i]; i++)
        add_candidate(command_table[i]->name);
}

static void add_params(void)
{
    for (int i = 0; i < P_COUNT; i++)
        add_candidate(param_def_of(i)->name);
}

static gs_ctx *shell_ctx;

/* The signals there are: a run's (all of them, so that a name can be
 * completed before the run) and the imported ones. */
static void add_signal_names(void)
{
    for (int i = 0; i < S_COUNT; i++)
        add_candidate(signal_name(i));
    const gs_session *se = shell_ctx ? shell_ctx->session : NULL;
    static char refs[SESSION_SETS_MAX * 8][2 * SIGSET_NAME_MAX];
    int r = 0;
    for (int k = 0; se && k < se->nsets; k++) {
        const gs_sigset *set = se->sets[k];
        for (size_t i = 0; i < set->ncols; i++) {
            add_candidate(set->col[i].name);
            /* SET.NAME for the first few of each set: enough to complete the set's name */
            if (i < 8 && r < (int)(sizeof refs / sizeof refs[0])) {
                snprintf(refs[r], sizeof refs[r], "%s.%s", set->name, set->col[i].name);
                add_candidate(refs[r++]);
            }
        }
    }
}

/* Values of a parameter: its choices.  Returns 0 when its values are file
 * names (outdir), so that readline completes those. */
static int add_values(int id)
{
    const param_def *d = param_def_of(id);
    if (id == P_OUTDIR)
        return 0;
    if (id == P_SIGNAL) {
        add_signal_names();
        return 1;
    }
    int n = param_choice_count(id);
    for (int i = 0; i < n && i < 64; i++)
        add_candidate(param_choice(id, i, choice_store[i], sizeof choice_store[i]));
    if (d->type == T_AUTO)
        add_candidate("auto");
    if (d->type == T_RANGE)
        add_candidate("off");
    return 1;
}

static char **complete_words(const char *text, int start, int seg, char **words, int nw);

static char **complete(const char *text, int start, int end)
{
    (void)end;
    ncandidates = 0;
    rl_attempted_completion_over = 1;

    /* The words of the current command before the one being completed,
     * whole however long the line (a fixed 1024 bytes cut them) */
    int seg = start;
    while (seg > 0 && rl_line_buffer[seg - 1] != ';')
        seg--;
    char *head = strndup(rl_line_buffer + seg, (size_t)(start - seg));
    if (!head)
        return NULL;
    /* every word (at most one a two bytes): a set line's last parameter
     * may be its 300th word */
    char **words = malloc((strlen(head) / 2 + 2) * sizeof *words);
    if (!words) {
        free(head);
        return NULL;
    }
    int nw = 0;
    for (char *tok = strtok(head, " \t"); tok; tok = strtok(NULL, " \t"))
        words[nw++] = tok;
    char **matches = complete_words(text, start, seg, words, nw);
    free(words);
    free(head);
    return matches;
}

static char **complete_words(const char *text, int start, int seg, char **words, int nw)
{
    /* "file=" options complete file names whatever the command */
    if (start > 0 && rl_line_buffer[start - 1] == '=') {
        int k = start - 1;
        while (k > seg && rl_line_buffer[k - 1] != ' ')
            k--;
        if (strncmp(rl_line_buffer + k, "file=", 5) == 0) {
            rl_attempted_completion_over = 0;
            return NULL;
        }
    }

    if (nw == 0) {
        add_commands();
        return rl_completion_matches(text, candidate_generator);
    }
    const command_def *c = command_find(words[0]);
    if (!c)
        return NULL;
    if (nw == 1 && c->choice) {
        for (int i = 0; c->choice(i); i++)
            add_candidate(c->choice(i));
        return rl_completion_matches(text, candidate_generator);
    }
    /* a key= option name, from the command's table (after a choice, that
     * choice's); nothing fits: what the command completes otherwise */
    const opt_def *opts = c->choice_opts && nw >= 2 ? c->choice_opts(words[1]) : c->opts;
    int after_eq = start > 0 && rl_line_buffer[start - 1] == '=';
    if (opts && !after_eq && add_options(opts, text)) {
        rl_completion_append_character = '\0';     /* the value follows the '=' */
        return rl_completion_matches(text, candidate_generator);
    }
    /* after key=, the values of a choice or of the parameter it is read as */
    if (opts && after_eq && nw >= 2) {
        char key[64];
        snprintf(key, sizeof key, "%.*s", (int)strcspn(words[nw - 1], "="), words[nw - 1]);
        const opt_def *o = opts_find(opts, key);
        /* options that name a signal: signal=, signals= (its first item),
         * rpm= of the maps (a speed signal) */
        if (o && o->type == OPT_TEXT && (!strcmp(key, "signal") || !strcmp(key, "signals") ||
                                         (!strcmp(key, "rpm") && strcmp(c->name, "import") &&
                                          strcmp(c->name, "plot"))))
            add_signal_names();
        else if (o && o->type == OPT_CHOICE)
            for (const char *const *w = o->choices; *w; w++)
                add_candidate(*w);
        else if (o && o->type == OPT_PARAM)
            add_values(o->param);
        return ncandidates ? rl_completion_matches(text, candidate_generator) : NULL;
    }
    switch (c->complete) {
    case COMPLETE_COMMAND:
        if (nw == 1) {
            add_commands();
            add_params();
        }
        break;
    case COMPLETE_SHOW:
        add_params();
        for (const char *const *g = param_groups(); *g; g++)
            add_candidate(*g);
        break;
    case COMPLETE_SET: {
        /* after NAME a value is due, after NAME VALUE or NAME=VALUE a name */
        int want_name = 1, last = -1;
        for (int i = 1; i < nw; i++) {
            if (strchr(words[i], '=')) {
                want_name = 1;
            } else if (want_name) {
                last = param_find(words[i]);
                want_name = 0;
            } else {
                want_name = 1;
            }
        }
        if (want_name) {
            add_params();
        } else if (last >= 0 && !add_values(last)) {
            rl_attempted_completion_over = 0;
            return NULL;
        }
        break;
    }
    case COMPLETE_FILE:
        rl_attempted_completion_over = 0;
        return NULL;
    case COMPLETE_NONE:
        break;
    }
    return ncandidates ? rl_completion_matches(text, candidate_generator) : NULL;
}

/* ---- history --------------------------------------------------------- */

static char history_path[4096];

static void history_open(void)
{
    if (!history_file(history_path, sizeof history_path))
        return;
    stifle_history(HISTORY_LINES);
    read_history(history_path);
}

static void history_remember(const char *line)
{
    if (!*line)
        return;
    HIST_ENTRY *prev = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
    if (prev && strcmp(prev->line, line) == 0)
        return;
    add_history(line);
    if (!history_path[0])
        return;
    /* append_history needs the file to exist */
    int fd = open(history_path, O_WRONLY | O_CREAT | O_APPEND, 0600);
    if (fd >= 0)
        close(fd);
    append_history(1, history_path);
}

static void history_close(void)
{
    if (history_path[0])
        history_truncate_file(history_path, HISTORY_LINES);
}

/* ---- the loop -------------------------------------------------------- */

static sigset_t unblocked_mask;   /* the mask while commands run */

static void on_line(char *line)
{
    rl_callback_handler_remove();
    /* commands see Ctrl-C (a run stops at its next step) */
    sigprocmask(SIG_SETMASK, &unblocked_mask, NULL);
    if (!line) {
        /* Ctrl-D: the same as quit */
        putchar('\n');
        exec_line(shell_ctx, "quit");
    } else {
        history_remember(line);
        gs_interrupted = 0;
        exec_line(shell_ctx, line);
        free(line);
    }
    if (shell_ctx->want_tui && !shell_ctx->quit) {
        /* the dashboard owns the terminal until it returns; readline's
         * handler is out (removed above), the prompt comes back after */
        shell_ctx->want_tui = 0;
        int r = tui_run(shell_ctx, 1);
        rl_reset_screen_size();     /* the window may have changed meanwhile */
        if (r == TUI_FAILED)
            shell_ctx->failures++;
        if (r == TUI_TERMINATED) {
            shell_ctx->terminated = 1;
            shell_ctx->quit = 1;
        }
    }
    shell_ctx->want_tui = 0;
    gs_interrupted = 0;
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigprocmask(SIG_BLOCK, &block, NULL);
    if (!shell_ctx->quit)
        rl_callback_handler_install(PROMPT, on_line);
}

int shell_run(gs_ctx *ctx, int quiet)
{
    shell_ctx = ctx;
    ctx->interactive = 1;
    rl_readline_name = "gearscope";
    rl_attempted_completion_function = complete;
    rl_completer_word_break_characters = " \t\n;=";
    rl_catch_signals = 0;
    history_open();
    if (!quiet)
        printf("gearscope %s: two-stage gearbox dynamics workbench; session '%s'\n"
               "type help for the commands, quit or Ctrl-D to leave\n",
               GS_VERSION, ctx->session->name);
    /* SIGINT stays blocked except inside pselect (and while a command
     * runs), so a Ctrl-C that lands while readline handles a key is seen
     * by the next pselect instead of being lost between a check and a
     * wait. */
    sigset_t block;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigprocmask(SIG_BLOCK, &block, &unblocked_mask);
    rl_callback_handler_install(PROMPT, on_line);
    while (!ctx->quit) {
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(STDIN_FILENO, &fds);
        int r = pselect(STDIN_FILENO + 1, &fds, NULL, NULL, NULL, &unblocked_mask);
        if (r < 0 && errno == EINTR) {
            if (gs_interrupted) {
                /* Ctrl-C: drop the line being typed, show a fresh prompt */
                gs_interrupted = 0;
                rl_free_line_state();
                rl_callback_sigcleanup();
                rl_replace_line("", 0);
                rl_crlf();
                rl_on_new_line();
                rl_redisplay();
            }
            continue;
        }
        if (r < 0)
            break;
        rl_callback_read_char();
    }
    rl_callback_handler_remove();
    sigprocmask(SIG_SETMASK, &unblocked_mask, NULL);
    history_close();
    return 0;
}
