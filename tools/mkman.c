/* mkman.c - writes man/gearscope.1 from man/gearscope.1.in, filling in the
 * COMMANDS and PARAMETERS sections from the command table and the parameter
 * registry, and the DASHBOARD keys from the dashboard's key table, so the
 * manual cannot fall out of step with the program.
 * Usage: mkman VERSION < gearscope.1.in > gearscope.1 */
#include "cmd.h"
#include "tui_keys.h"

#include <stdio.h>
#include <string.h>

/* Escape text for roff: backslashes, and a leading '.' or '\'' that roff
 * would take as a request. */
static void roff(const char *s)
{
    int bol = 1;
    for (; *s; s++) {
        if (bol && (*s == '.' || *s == '\''))
            fputs("\\&", stdout);
        if (*s == '\\')
            fputs("\\e", stdout);
        else if (*s == '-')
            fputs("\\-", stdout);
        else
            putchar(*s);
        bol = *s == '\n';
    }
}

/* An indented list of options, under a heading when one is given. */
static void options(const char *head, const opt_def *opts)
{
    if (!opts)
        return;
    printf(".RS\n.sp\n");
    if (head) {
        roff(head);
        printf("\n");
    }
    printf(".PD 0\n");
    for (const opt_def *o = opts; o->name; o++) {
        char line[512];
        opts_describe(o, line, sizeof line);
        printf(".TP 12\n.BI %s= \"\"\n", o->name);
        roff(line);
        printf("\n");
    }
    printf(".PD\n.RE\n");
}

/* A command's details: running text, except lines that start with blanks
 * (a summary's layout, a table's columns), which keep their lines and
 * spacing in a no-fill block of their own. */
static void details(const char *s)
{
    int verbatim = 0;
    while (*s) {
        const char *end = strchr(s, '\n');
        size_t len = end ? (size_t)(end - s) : strlen(s);
        int indented = s[0] == ' ';
        if (indented != verbatim) {
            printf(indented ? ".nf\n" : ".fi\n");
            verbatim = indented;
        }
        char line[1024];
        snprintf(line, sizeof line, "%.*s\n", (int)len, s);
        roff(line);
        s += len + (end != NULL);
    }
    if (verbatim)
        printf(".fi\n");
}

static void commands(void)
{
    for (int i = 0; command_table[i]; i++) {
        const command_def *c = command_table[i];
        printf(".TP\n.B ");
        roff(c->usage);
        printf("\n");
        roff(c->summary);
        printf(".\n");
        details(c->details);
        options(NULL, c->opts);
        const opt_def *opts;
        char names[512], head[600];
        for (int k = 0; (k = command_choice_group(c, k, &opts, names, sizeof names)) > 0;) {
            snprintf(head, sizeof head, "after %s %s:", c->name, names);
            options(head, opts);
        }
    }
}

static void parameters(void)
{
    const char *const *g = param_groups();
    for (; *g; g++) {
        printf(".SS %s\n", *g);
        for (int i = 0; i < P_COUNT; i++) {
            const param_def *d = param_def_of(i);
            if (strcmp(d->group, *g) != 0)
                continue;
            char range[128], def[PARAM_TEXT_MAX + 16];
            param_value v;
            param_default(i, &v);
            param_format(i, &v, def, sizeof def);
            param_format_range(i, range, sizeof range);
            printf(".TP\n.BR %s \" (default %s; %s", d->name, def, range);
            printf(")\"\n");
            roff(d->help);
            printf(".  Source: ");
            roff(d->source);
            printf(".\n");
        }
    }
}

static void dashboard_keys(void)
{
    for (int i = 0; tui_keys[i].code; i++) {
        if (!tui_keys[i].name)
            continue;       /* another key of the entry above, named with it */
        printf(".TP\n.B ");
        roff(tui_keys[i].name);
        printf("\n");
        roff(tui_keys[i].help);
        printf(".\n");
    }
}

int main(int argc, char **argv)
{
    const char *version = argc > 1 ? argv[1] : GS_VERSION;
    char line[4096];
    while (fgets(line, sizeof line, stdin)) {
        if (!strcmp(line, "@COMMANDS@\n"))
            commands();
        else if (!strcmp(line, "@PARAMETERS@\n"))
            parameters();
        else if (!strcmp(line, "@DASHBOARD@\n"))
            dashboard_keys();
        else {
            char *at = strstr(line, "@VERSION@");
            if (at) {
                *at = '\0';
                printf("%s%s%s", line, version, at + 9);
            } else {
                fputs(line, stdout);
            }
        }
    }
    return 0;
}
