/* fuzz_util.c - see fuzz.h */
#define _POSIX_C_SOURCE 200809L
#include "fuzz.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

char fuzz_said[4096];

const fuzz_target fuzz_targets[] = {
    {"lexer", fuzz_lexer},     {"exec", fuzz_exec}, {"quantity", fuzz_quantity},
    {"session", fuzz_session}, {"csv", fuzz_csv},   {"mat", fuzz_mat},
    {"wav", fuzz_wav},         {"uff", fuzz_uff},   {NULL, NULL},
};

static char dir[512], path[600];

void fuzz_fail(const char *what, const char *detail)
{
    fprintf(stderr, "fuzz: invariant broken: %s: %s\n", what, detail ? detail : "");
    abort();
}

const char *fuzz_file(const char *ext, const uint8_t *data, size_t size)
{
    if (!dir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/gearscope-fuzz.XXXXXX",
                 t && *t ? t : (access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp"));
        if (!mkdtemp(dir))
            fuzz_fail("mkdtemp", dir);
    }
    snprintf(path, sizeof path, "%s/in.%s", dir, ext);
    FILE *f = fopen(path, "wb");
    if (!f || (size && fwrite(data, 1, size, f) != size) || fclose(f) != 0)
        fuzz_fail("cannot write the input file", path);
    return path;
}

void fuzz_say(int rc, const char *msg)
{
    size_t used = strlen(fuzz_said);
    char *out = fuzz_said + used;
    size_t room = sizeof fuzz_said - used;
    if (rc == 0) {
        snprintf(out, room, "%sok", used ? "\n" : "");
        return;
    }
    char buf[2048];
    size_t k = 0, plen = path[0] ? strlen(path) : 0;
    for (const char *p = msg; *p && k + 8 < sizeof buf;) {
        if (plen && !strncmp(p, path, plen)) {
            memcpy(buf + k, "INPUT", 5);
            k += 5;
            p += plen;
        } else {
            buf[k++] = *p++;
        }
    }
    buf[k] = '\0';
    snprintf(out, room, "%serror: %s", used ? "\n" : "", buf);
}

const char *fuzz_text(const uint8_t *data, size_t size)
{
    static char *buf;
    static size_t cap;
    if (size + 1 > cap) {
        free(buf);
        cap = size + 1;
        buf = malloc(cap);
        if (!buf)
            fuzz_fail("out of memory", NULL);
    }
    memcpy(buf, data, size);
    buf[size] = '\0';
    return buf;
}
