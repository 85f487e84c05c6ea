/* session.c - sessions and session files (see session.h). */
#define _POSIX_C_SOURCE 200809L
#include "session.h"
#include "session_ops.h"
#include "gearbox.h"
#include "lexer.h"
#include "strutil.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void session_init(gs_session *s)
{
    memset(s, 0, sizeof *s);
    params_defaults(&s->params);
    str_copy(s->name, "paper", sizeof s->name);
    stiffness_cache_init(&s->stiffness);
    s->current = -1;
}

void session_free(gs_session *s)
{
    stiffness_cache_free(&s->stiffness);
    session_sets_free(s);
    views_free(&s->views);
}

static int unknown_param(const char *name, gs_err *e)
{
    const char *near = param_suggest(name);
    if (near)
        return gs_fail(e, "unknown parameter '%s' (did you mean '%s'?)", name, near);
    return gs_fail(e, "unknown parameter '%s' (show lists them all)", name);
}

int params_apply_words(gs_params *p, int argc, char *const *words, gs_err *e)
{
    if (argc == 0)
        return gs_fail(e, "set needs NAME VALUE (for example: set ecc 50um)");
    for (int i = 0; i < argc;) {
        const char *w = words[i];
        char name[128];
        const char *value;
        const char *eq = strchr(w, '=');
        if (eq) {
            size_t l = (size_t)(eq - w);
            if (l == 0 || l >= sizeof name)
                return gs_fail(e, "'%s' is not NAME=VALUE", w);
            memcpy(name, w, l);
            name[l] = '\0';
            value = eq + 1;
            i++;
        } else {
            str_copy(name, w, sizeof name);
            if (i + 1 >= argc) {
                if (param_find(name) < 0)
                    return unknown_param(name, e);
                return gs_fail(e, "%s needs a value (for example: set %s %s)", name, name,
                               param_def_of(param_find(name))->unit[0] ? "1" : "VALUE");
            }
            value = words[i + 1];
            i += 2;
        }
        int id = param_find(name);
        if (id < 0)
            return unknown_param(name, e);
        /* "set ecc 50 um": a unit as its own word joins its number */
        char joined[256];
        double x, f;
        const char *unit;
        const param_def *d = param_def_of(id);
        if (!eq && i < argc && d->kind != Q_NONE &&
            number_split(value, &x, &unit) == GS_OK && *unit == '\0' &&
            unit_factor(d->kind, words[i], &f) == GS_OK) {
            snprintf(joined, sizeof joined, "%s%s", value, words[i]);
            value = joined;
            i++;
        }
        param_value v;
        if (param_parse(id, value, &v, e) != GS_OK)
            return GS_ERR;
        p->v[id] = v;
    }
    return GS_OK;
}

void session_name_from_path(const char *path, char *name, size_t n)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    str_copy(name, base, n);
    size_t l = strlen(name);
    if (l > 4 && strcmp(name + l - 4, ".gss") == 0)
        name[l - 4] = '\0';
}

int file_has_magic(const char *path, const char *magic, size_t len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return errno == ENOENT ? -1 : 0;
    char head[64];
    if (len > sizeof head)
        len = sizeof head;
    size_t got = fread(head, 1, len, f);
    fclose(f);
    return got == len && memcmp(head, magic, len) == 0;
}

int file_write_atomic(const char *path, const char *data, size_t len, gs_err *e)
{
    char tmp[1100];
    if (snprintf(tmp, sizeof tmp, "%s.tmpXXXXXX", path) >= (int)sizeof tmp)
        return gs_fail(e, "file name '%s' is too long", path);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return gs_fail(e, "cannot write '%s': %s", path, strerror(errno));
    /* mkstemp makes the file 0600; a session is an ordinary document */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    size_t done = 0;
    while (done < len) {
        ssize_t w = write(fd, data + done, len - done);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            int err = errno;
            close(fd);
            unlink(tmp);
            return gs_fail(e, "cannot write '%s': %s", path, strerror(err));
        }
        done += (size_t)w;
    }
    if (fsync(fd) != 0 || close(fd) != 0) {
        int err = errno;
        unlink(tmp);
        return gs_fail(e, "cannot write '%s': %s", path, strerror(err));
    }
    if (rename(tmp, path) != 0) {
        int err = errno;
        unlink(tmp);
        return gs_fail(e, "cannot write '%s': %s", path, strerror(err));
    }
    return GS_OK;
}

int session_save(const gs_params *p, const char *path, int overwrite, gs_err *e)
{
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return gs_fail(e, "'%s' is a directory: give a file name", path);
    if (!overwrite && file_has_magic(path, SESSION_MAGIC, strlen(SESSION_MAGIC)) == 0)
        return gs_fail(e, "'%s' exists and is not a gearscope session: not replacing it "
                       "(set overwrite on to allow)", path);

    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    if (!m)
        return gs_fail(e, "out of memory");
    fprintf(m, SESSION_MAGIC " (gearscope %s)\n", GS_VERSION);
    fprintf(m, "# One set line per parameter, each value with its unit; read it back with\n"
               "# 'load FILE'.  Only set lines and comments are allowed here.\n");
    const char *group = "";
    for (int i = 0; i < P_COUNT; i++) {
        const param_def *d = param_def_of(i);
        if (strcmp(d->group, group) != 0) {
            group = d->group;
            fprintf(m, "\n# %s\n", group);
        }
        char value[PARAM_TEXT_MAX + 8], quoted[2 * PARAM_TEXT_MAX + 8];
        param_format_exact(i, &p->v[i], value, sizeof value);
        lex_quote(value, quoted, sizeof quoted);
        char line[3 * PARAM_TEXT_MAX];
        snprintf(line, sizeof line, "set %s %s", d->name, quoted);
        fprintf(m, "%-32s # %s\n", line, d->help);
    }
    fprintf(m, "\n" SESSION_END "\n");
    if (fclose(m) != 0) {
        free(text);
        return gs_fail(e, "out of memory");
    }
    int rc = file_write_atomic(path, text, len, e);
    free(text);
    return rc;
}

/* The end marker save writes last: a file without it is cut short. */
static int is_end_marker(const char *line)
{
    size_t l = strlen(SESSION_END);
    if (strncmp(line, SESSION_END, l) != 0)
        return 0;
    for (line += l; *line; line++)
        if (*line != ' ' && *line != '\t' && *line != '\r' && *line != '\n')
            return 0;
    return 1;
}

static int blank_line(const char *line)
{
    for (; *line; line++)
        if (*line != ' ' && *line != '\t' && *line != '\r' && *line != '\n')
            return 0;
    return 1;
}

int session_load(const char *path, gs_params *out, gs_err *e)
{
    FILE *f;
    int refused;
    if (lex_open(path, LEX_SESSION_MAX, "session file", &f, &refused, e) != GS_OK)
        return GS_ERR;
    gs_params p;
    params_defaults(&p);
    lex_reader rd;
    lex_reader_init(&rd, f, LEX_SESSION_MAX);
    int rc = GS_OK, got, ended = 0;
    gs_err le;
    while (rc == GS_OK && (got = lex_read_line(&rd, &le)) != 0) {
        int lineno = rd.lineno;
        if (got < 0) {
            rc = gs_fail(e, "%s:%d: %s", path, lineno, le.msg);
            break;
        }
        const char *line = rd.line;
        if (lineno == 1 && strncmp(line, SESSION_MAGIC, strlen(SESSION_MAGIC)) != 0) {
            rc = gs_fail(e, "%s:1: not a gearscope session: the first line must be '" SESSION_MAGIC
                         " ...', as save writes it", path);
            break;
        }
        if (ended) {
            if (!blank_line(line))
                rc = gs_fail(e, "%s:%d: a line after '" SESSION_END "', which ends a session file", path,
                             lineno);
            continue;
        }
        if (is_end_marker(line)) {
            ended = 1;
            continue;
        }
        lex_line l;
        if (lex_split(line, NULL, &l, &le) != GS_OK) {
            rc = gs_fail(e, "%s:%d: %s", path, lineno, le.msg);
            break;
        }
        for (int c = 0; c < l.ncmd && rc == GS_OK; c++) {
            lex_cmd *cmd = &l.cmd[c];
            if (strcmp(cmd->argv[0].text, "set") != 0) {
                rc = gs_fail(e, "%s:%d: a session file holds only set lines and comments, "
                             "got '%s' (run command files with source)",
                             path, lineno, cmd->argv[0].text);
                break;
            }
            char *words[256];
            int n = cmd->argc - 1 < 256 ? cmd->argc - 1 : 256;
            for (int k = 0; k < n; k++)
                words[k] = cmd->argv[k + 1].text;
            if (params_apply_words(&p, n, words, &le) != GS_OK)
                rc = gs_fail(e, "%s:%d: %s", path, lineno, le.msg);
        }
        lex_free(&l);
    }
    int lines = rd.lineno;
    lex_reader_free(&rd);
    fclose(f);
    if (rc == GS_OK && lines == 0)
        rc = gs_fail(e, "%s: empty, not a gearscope session (save writes '" SESSION_MAGIC
                     " ...' first and '" SESSION_END "' last)", path);
    else if (rc == GS_OK && !ended)
        rc = gs_fail(e, "%s: cut short: it ends at line %d without '" SESSION_END "', the last line save "
                     "writes (nothing loaded)", path, lines);
    if (rc == GS_OK && gearbox_check(&p, &le) != GS_OK)
        rc = gs_fail(e, "%s: %s", path, le.msg);
    if (rc == GS_OK)
        *out = p;
    return rc;
}
