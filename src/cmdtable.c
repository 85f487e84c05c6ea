/* cmdtable.c - the one table of commands (see cmd.h). */
#include "cmd.h"
#include "strutil.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const command_def *const command_table[] = {
    &cmd_help, &cmd_set, &cmd_show, &cmd_reset, &cmd_load, &cmd_save,
    &cmd_source, &cmd_status, &cmd_stiffness, &cmd_modes, &cmd_run,
    /* signal sets, then the analyses, the diagnosis of measured records,
     * the outputs: help lists them in this order */
    &cmd_signals, &cmd_drop, &cmd_import, &cmd_spectrum, &cmd_peaks, &cmd_stft, &cmd_waterfall,
    &cmd_rpmmap, &cmd_ordermap, &cmd_orderspectrum,
    &cmd_filter, &cmd_envelope, &cmd_kurtogram, &cmd_integrate, &cmd_cepstrum,
    &cmd_tacho, &cmd_tsa, &cmd_indicators, &cmd_fit, &cmd_sweep,
    &cmd_plot, &cmd_export, &cmd_history, &cmd_tui,
    &cmd_quit, NULL,
};

const command_def *command_find(const char *name)
{
    for (int i = 0; command_table[i]; i++)
        if (strcmp(command_table[i]->name, name) == 0)
            return command_table[i];
    return NULL;
}

const char *command_suggest(const char *name)
{
    const char *best = NULL;
    int bestd = 1000;
    for (int i = 0; command_table[i]; i++) {
        int d = edit_distance(name, command_table[i]->name);
        if (better_suggestion(name, command_table[i]->name, d, best, bestd)) {
            bestd = d;
            best = command_table[i]->name;
        }
    }
    return best && close_enough(name, bestd) ? best : NULL;
}

int command_choice_group(const command_def *c, int i, const opt_def **opts, char *names, size_t n)
{
    if (!c->choice_opts || !c->choice(i))
        return 0;
    *opts = c->choice_opts(c->choice(i));
    size_t used = 0;
    names[0] = '\0';
    for (int first = i; c->choice(i) && c->choice_opts(c->choice(i)) == *opts; i++)
        used += (size_t)snprintf(names + used, used < n ? n - used : 0, "%s%s", i > first ? ", " : "",
                                 c->choice(i));
    return i;
}

int cmd_fail(gs_ctx *ctx, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->err.msg, sizeof ctx->err.msg, fmt, ap);
    va_end(ap);
    return GS_ERR;
}

int cmd_fail_err(gs_ctx *ctx, const gs_err *e)
{
    if (e != &ctx->err)
        str_copy(ctx->err.msg, e->msg, sizeof ctx->err.msg);
    return GS_ERR;
}
