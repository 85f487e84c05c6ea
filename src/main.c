/* main.c - gearscope's invocation modes (see gearscope(1)).
 *
 *   gearscope                  interactive shell when stdin is a terminal
 *   gearscope FILE.gsc [ARGS]  run a command file, then exit
 *   gearscope -c 'CMD; CMD'    run commands, then exit
 *   gearscope -i FILE.gsc [ARGS]  run a file, then stay interactive
 *   ... | gearscope            commands from a pipe: no prompt, no history
 *
 * Exit status: 0 success, 1 a command failed, 2 usage error. */
#define _POSIX_C_SOURCE 200809L
#include "exec.h"
#include "analysis.h"
#include "shell.h"
#include "tui.h"

#include <errno.h>
#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

static const char usage_text[] =
    "usage: gearscope [-q] [FILE.gsc [ARGS...] | -c 'CMD; CMD' | -i FILE.gsc [ARGS...] | --tui]\n"
    "       gearscope --case DIR N | --help | --version\n";

static const char help_text[] =
    "gearscope: an interactive workbench for the dynamics and vibration diagnosis\n"
    "of a two-stage spur gearbox with an eccentric pinion.\n"
    "\n"
    "  gearscope                 interactive shell (commands from a pipe when stdin\n"
    "                            is not a terminal: no prompt, no history)\n"
    "  gearscope FILE.gsc [ARGS] run a command file ($1..$9 are ARGS), then exit\n"
    "  gearscope -c 'CMD; CMD'   run commands, then exit; -c may be repeated: the\n"
    "                            lines run in order, as a script's lines (an error\n"
    "                            stops the rest unless onerror is continue)\n"
    "  gearscope -i FILE.gsc [ARGS]  run a command file, then stay interactive\n"
    "  gearscope --tui           the full-screen dashboard\n"
    "  gearscope --case DIR N    case N of the sweep study in DIR (what sweep's\n"
    "                            engines run; docs/sweep.md)\n"
    "  -q                        no greeting at the prompt\n"
    "  --help, --version         this text; the version\n"
    "\n"
    "Exit status: 0 success, 1 a command failed, 2 usage error.\n"
    "Ctrl-C in a script or -c stops the run and the rest of the commands (status 1).\n"
    "Inside, 'help' lists the commands.  The whole manual: 'man gearscope' once\n"
    "installed (make install), 'man -l man/gearscope.1' in the source tree.\n";

static int usage_error(const char *fmt, const char *arg)
{
    fprintf(stderr, "gearscope: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\n%s", usage_text);
    return 2;
}

static char **commands;     /* each -c, in order (static: reachable on every way out) */

int main(int argc, char **argv)
{
    int quiet = 0, tui = 0;
    const char *then_interactive = NULL, *script = NULL, *case_dir = NULL, *case_num = NULL;
    commands = calloc((size_t)argc, sizeof *commands);
    int ncommands = 0;
    if (!commands) {
        fprintf(stderr, "gearscope: out of memory\n");
        return 1;
    }
    int first_arg = argc;

    setlocale(LC_CTYPE, "");      /* readline's multibyte input; numbers stay C */
    gsl_set_error_handler_off();  /* GSL reports through status codes, never aborts */

    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-q")) {
            quiet = 1;
        } else if (!strcmp(a, "-c") || !strcmp(a, "-i")) {
            if (i + 1 >= argc)
                return usage_error(!strcmp(a, "-c") ? "-c needs commands, as in -c 'show ecc'"
                                                    : "-i needs a command FILE", "");
            if (!strcmp(a, "-c")) {
                commands[ncommands++] = argv[++i];
            } else {
                /* the words after the file are its arguments, as for a script */
                then_interactive = argv[++i];
                first_arg = i;
                break;
            }
        } else if (!strcmp(a, "--case")) {
            /* one case of a sweep's study (docs/sweep.md): the engines' command */
            if (i + 2 >= argc || i + 3 != argc)
                return usage_error("--case takes a study DIR and a case number N, and nothing after%s", "");
            case_dir = argv[i + 1];
            case_num = argv[i + 2];
            break;
        } else if (!strcmp(a, "--tui")) {
            tui = 1;
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(help_text, stdout);
            return 0;
        } else if (!strcmp(a, "--version") || !strcmp(a, "-V")) {
            printf("gearscope %s\n", GS_VERSION);
            return 0;
        } else if (!strcmp(a, "--")) {
            if (i + 1 < argc) {
                script = argv[i + 1];
                first_arg = i + 1;
            }
            break;
        } else if (a[0] == '-' && a[1] != '\0') {
            return usage_error("unknown option '%s'", a);
        } else {
            script = a;
            first_arg = i;
            break;
        }
    }
    if ((ncommands > 0) + (then_interactive != NULL) + (script != NULL) + tui > 1)
        return usage_error("-c, -i, --tui and a script FILE%s exclude each other", "");
    if (tui) {
        char why[256];
        if (tui_check_terminal(why, sizeof why) != 0) {
            fprintf(stderr, "gearscope: %s\n", why);
            return 1;
        }
    }

    gs_session session;
    session_init(&session);
    gs_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.session = &session;
    ctx.out = stdout;
    ctx.err_out = stderr;
    gs_catch_sigint();
    gs_catch_fatal();

    int rc = 0;
    if (case_dir) {
        rc = sweep_case_main(&ctx, case_dir, case_num);
        free(commands);
        session_free(&session);
        analysis_cleanup();
        return rc;
    }
    if (tui) {
        ctx.interactive = 1;
        int r = tui_run(&ctx, 0);
        session_free(&session);
        analysis_cleanup();
        free(commands);
        return r == TUI_LEFT ? 0 : 1;
    }
    if (script || then_interactive) {
        const char *path = script ? script : then_interactive;
        ctx.args.argc = argc - first_arg;
        ctx.args.argv = argv + first_arg;
        /* 2: it cannot be opened; 1: refused (a directory, too large) */
        rc = exec_script(&ctx, path);
        ctx.args.argc = 0;
        if (rc || script || ctx.quit)
            goto done;
    } else if (ncommands) {
        exec_lines(&ctx, ncommands, commands);
        goto done;
    }

    if (isatty(STDIN_FILENO)) {
        ctx.failures = 0;
        shell_run(&ctx, quiet);
        session_free(&session);
        analysis_cleanup();
        free(commands);
        return ctx.terminated ? 1 : 0;
    }
    exec_stream(&ctx, stdin, "<stdin>");
done:
    if (rc == 0)
        rc = ctx.failures ? 1 : 0;
    free(commands);
    session_free(&session);
    analysis_cleanup();
    return rc;
}
