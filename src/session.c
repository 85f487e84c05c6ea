/* session.c - sessions and session files (see session.h). */
#define _POSIX_C_SOURCE 200809L
#include "session.h"
#include "session_ops.h"
#include "gearbox.h"
#include "lexer.h"
#include "strutil.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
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
    if (s->fit_free)
        s->fit_free(s->fit);
    s->fit = NULL;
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
        char *joined = NULL;    /* whole: a fixed 255 bytes cut 000...050 um into 0 um */
        double x, f;
        const char *unit;
        const param_def *d = param_def_of(id);
        if (!eq && i < argc && d->kind != Q_NONE &&
            number_split(value, &x, &unit) == GS_OK && *unit == '\0' &&
            unit_factor(d->kind, words[i], &f) == GS_OK) {
            joined = malloc(strlen(value) + strlen(words[i]) + 1);
            if (!joined)
                return gs_fail(e, "out of memory");
            strcpy(joined, value);
            strcat(joined, words[i]);
            value = joined;
            i++;
        }
        param_value v;
        int rc = param_parse(id, value, &v, e);
        free(joined);
        if (rc != GS_OK)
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

/* ---- file targets ------------------------------------------------------- */

int file_target_open(const char *path, file_target *t, gs_err *e)
{
    memset(t, 0, sizeof *t);
    size_t len = strlen(path);
    if (len == 0)
        return gs_fail(e, "the file name is empty");
    /* never cut: a name the system cannot hold (with the temporary's
     * suffix beside it) is refused */
    if (len + FILE_TEMP_SUFFIX >= PATH_MAX)
        return gs_fail(e, "file name '%.32s...' is %zu bytes, longer than the %d the system allows (PATH_MAX, "
                       "with room for a temporary beside it)", path, len, PATH_MAX - 1 - FILE_TEMP_SUFFIX);
    for (const char *p = path; *p;) {
        const char *slash = strchr(p, '/');
        size_t n = slash ? (size_t)(slash - p) : strlen(p);
        size_t room = slash ? NAME_MAX : NAME_MAX - FILE_TEMP_SUFFIX;
        if (n > room)
            return gs_fail(e, "file name '%.32s...' has a component of %zu bytes, longer than the %zu the "
                           "system allows (NAME_MAX%s)", p, n, room, slash ? "" : ", with room for a temporary");
        p += n + (slash != NULL);
    }
    str_copy(t->path, path, sizeof t->path);
    struct stat st, lst;
    if (lstat(path, &lst) != 0) {
        t->kind = TARGET_NEW;  /* or a missing directory: the write says so */
        return GS_OK;
    }
    if (stat(path, &st) != 0)
        return gs_fail(e, "'%s' is a symbolic link to nothing (%s): not replaced (give the file itself)", path,
                       strerror(errno));
    if (S_ISDIR(st.st_mode))
        return gs_fail(e, "'%s' is a directory: give a file name", path);
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
        t->kind = TARGET_STREAM;    /* written through, where it leads */
        return GS_OK;
    }
    if (!S_ISREG(st.st_mode))
        return gs_fail(e, "'%s' is a %s, not a regular file: not written", path,
                       S_ISSOCK(st.st_mode) ? "socket" : S_ISBLK(st.st_mode) ? "block device" : "special file");
    t->kind = TARGET_FILE;
    if (S_ISLNK(lst.st_mode) && (!strncmp(path, "/dev/", 5) || !strncmp(path, "/proc/", 6)))
        /* /dev/stdout into a file: renaming over that file would take it
         * from under the descriptor, writing in would clash with it */
        return gs_fail(e, "'%s' leads to a regular file through an open descriptor: not written (name the "
                       "file itself, or a pipe)", path);
    if (S_ISLNK(lst.st_mode)) {
        /* a link to a file: the file is replaced, the link stays */
        char real[PATH_MAX];
        if (!realpath(path, real))
            return gs_fail(e, "cannot follow the symbolic link '%s': %s", path, strerror(errno));
        if (strlen(real) + FILE_TEMP_SUFFIX >= PATH_MAX)
            return gs_fail(e, "'%s' leads to a path longer than the system allows", path);
        str_copy(t->path, real, sizeof t->path);
        t->link = 1;
    }
    return GS_OK;
}

/* Open a stream target for writing: a FIFO without a reader is refused
 * rather than waited on; then writes block as a pipe's do. */
static int stream_open(const char *path, gs_err *e)
{
    int fd = open(path, O_WRONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        if (errno == ENXIO)
            return gs_fail(e, "cannot write '%s': it is a FIFO that nothing reads", path), -1;
        return gs_fail(e, "cannot write '%s': %s", path, strerror(errno)), -1;
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl >= 0)
        fcntl(fd, F_SETFL, fl & ~O_NONBLOCK);
    return fd;
}

static int write_all(int fd, const char *data, size_t len)
{
    size_t done = 0;
    while (done < len) {
        ssize_t w = write(fd, data + done, len - done);
        if (w < 0) {
            if (errno == EINTR && !gs_interrupted)
                continue;   /* Ctrl-C stops a write a FIFO's reader holds up */
            return -1;
        }
        done += (size_t)w;
    }
    return 0;
}

static int stream_write(const char *path, const char *data, size_t len, gs_err *e)
{
    int fd = stream_open(path, e);
    if (fd < 0)
        return GS_ERR;
    if (write_all(fd, data, len) != 0) {
        int err = errno;
        close(fd);
        return gs_fail(e, "cannot write '%s': %s", path, strerror(err));
    }
    if (close(fd) != 0)
        return gs_fail(e, "cannot write '%s': %s", path, strerror(errno));
    return GS_OK;
}

int file_temp_name(const file_target *t, char *tmp, size_t size, gs_err *e)
{
    if (t->kind == TARGET_STREAM) {
        /* a device's directory is not ours to write in */
        const char *dir = getenv("TMPDIR");
        if (!dir || !*dir || strlen(dir) + 32 >= size)
            dir = "/tmp";
        snprintf(tmp, size, "%s/gearscope.tmpXXXXXX", dir);
    } else if (snprintf(tmp, size, "%s.tmpXXXXXX", t->path) >= (int)size) {
        return gs_fail(e, "file name '%.32s...' is too long", t->path);
    }
    /* the signals that remove a registered temporary wait until it is
     * registered: one arriving between mkstemp and the registration would
     * leave it behind (the sanitized suite's slower runs hit that window) */
    sigset_t fatal, was;
    sigemptyset(&fatal);
    sigaddset(&fatal, SIGTERM);
    sigaddset(&fatal, SIGHUP);
    sigaddset(&fatal, SIGINT);
    sigprocmask(SIG_BLOCK, &fatal, &was);
    int fd = mkstemp(tmp);
    int err = errno;
    if (fd >= 0)
        gs_temp_register(tmp);
    sigprocmask(SIG_SETMASK, &was, NULL);
    if (fd < 0)
        return gs_fail(e, "cannot write '%s': %s", t->path, strerror(err)), -1;
    /* mkstemp makes the file 0600; an output is an ordinary document */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, 0666 & ~mask);
    return fd;
}

int file_temp_commit(const file_target *t, const char *tmp, int rc, gs_err *e)
{
    if (rc == GS_OK && t->kind == TARGET_STREAM) {
        /* a stream is written through: the temporary's bytes copied in */
        int in = open(tmp, O_RDONLY);
        int out = in < 0 ? -1 : stream_open(t->path, e);
        if (in < 0)
            rc = gs_fail(e, "cannot read back '%s': %s", tmp, strerror(errno));
        else if (out < 0)
            rc = GS_ERR;
        char buf[65536];
        ssize_t got = 0;
        while (rc == GS_OK && (got = read(in, buf, sizeof buf)) != 0) {
            if (got < 0 && errno == EINTR && !gs_interrupted)
                continue;
            if (got < 0 || write_all(out, buf, (size_t)got) != 0)
                rc = gs_fail(e, "cannot write '%s': %s", t->path, strerror(errno));
        }
        if (out >= 0 && close(out) != 0 && rc == GS_OK)
            rc = gs_fail(e, "cannot write '%s': %s", t->path, strerror(errno));
        if (in >= 0)
            close(in);
        unlink(tmp);
    } else if (rc == GS_OK && rename(tmp, t->path) != 0) {
        rc = gs_fail(e, "cannot write '%s': %s", t->path, strerror(errno));
        unlink(tmp);
    } else if (rc != GS_OK) {
        unlink(tmp);
    }
    gs_temp_clear();
    return rc;
}

int file_has_magic(const char *path, const char *magic, size_t len)
{
    /* never opened unless a regular file: a FIFO's open would wait for a
     * writer, a device's read is no file's content */
    struct stat st;
    if (stat(path, &st) != 0)
        return errno == ENOENT ? -1 : 0;
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))
        return 1;   /* a stream: written through, nothing in it to lose */
    if (!S_ISREG(st.st_mode))
        return 0;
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
    file_target t;
    if (file_target_open(path, &t, e) != GS_OK)
        return GS_ERR;
    if (t.kind == TARGET_STREAM)
        return stream_write(t.path, data, len, e);
    char tmp[PATH_MAX + 32];
    int fd = file_temp_name(&t, tmp, sizeof tmp, e);
    if (fd < 0)
        return GS_ERR;
    int rc = GS_OK;
    if (write_all(fd, data, len) != 0) {
        rc = gs_fail(e, "cannot write '%s': %s", path, strerror(errno));
        close(fd);
    } else if (fsync(fd) != 0 || close(fd) != 0) {
        rc = gs_fail(e, "cannot write '%s': %s", path, strerror(errno));
    }
    return file_temp_commit(&t, tmp, rc, e);
}

int session_save(const gs_params *p, const char *path, int overwrite, gs_err *e)
{
    file_target t;
    if (file_target_open(path, &t, e) != GS_OK)
        return GS_ERR;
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
            int n = cmd->argc - 1;
            if (n > 256) {      /* as set at the prompt: refused, never the first 256 of them */
                rc = gs_fail(e, "%s:%d: a set line takes at most 256 words, got %d", path, lineno, n);
                break;
            }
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
