/* test_fuzz_regress.c - every input the fuzzers found a fault with, kept in
 * fuzz/regress/TARGET/, run again through that target's entry point
 * (fuzz/fuzz.h): the target's invariants hold (a broken one aborts the
 * test program, which run.sh counts as a failure) and what the surface
 * said equals the input's .said file exactly.  Each input runs with at most
 * 8 GB of address space (not under ASan, which reserves more), so one that
 * makes the allocator ask for more than that fails here as it did in the
 * fuzzer (there: -rss_limit_mb=2048).  GS_FUZZ_SAID=write writes
 * the .said files instead (after a deliberate change of a message). */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "../../fuzz/fuzz.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = NULL;
    size_t cap = 0, len = 0;
    for (;;) {
        if (len + 4096 > cap) {
            char *b = realloc(buf, cap = 2 * cap + 4096);
            if (!b)
                break;
            buf = b;
        }
        size_t k = fread(buf + len, 1, cap - len - 1, f);
        len += k;
        if (k == 0)
            break;
    }
    fclose(f);
    if (buf)
        buf[len] = '\0';
    *n = len;
    return buf;
}

static int ends_with(const char *s, const char *tail)
{
    size_t n = strlen(s), m = strlen(tail);
    return n >= m && !strcmp(s + n - m, tail);
}

void test_fuzz_regress(void)
{
    int write = getenv("GS_FUZZ_SAID") && !strcmp(getenv("GS_FUZZ_SAID"), "write");
    int total = 0;
    for (const fuzz_target *t = fuzz_targets; t->name; t++) {
        char dir[256];
        snprintf(dir, sizeof dir, "fuzz/regress/%s", t->name);
        DIR *d = opendir(dir);
        if (!d)
            continue;
        struct dirent *ent;
        while ((ent = readdir(d))) {
            if (ent->d_name[0] == '.' || ends_with(ent->d_name, ".said"))
                continue;
            char path[600], said_path[620], label[700];
            snprintf(path, sizeof path, "%s/%s", dir, ent->d_name);
            snprintf(said_path, sizeof said_path, "%s.said", path);
            size_t n = 0, m = 0;
            char *input = slurp(path, &n);
            if (!input) {
                snprintf(label, sizeof label, "fuzz regress %s: readable", path);
                check_true(0, label);
                continue;
            }
#ifndef __SANITIZE_ADDRESS__
            struct rlimit old, lim;
            int limited = getrlimit(RLIMIT_AS, &old) == 0;
            lim = old;
            lim.rlim_cur = (rlim_t)8 << 30;
            if (limited && (old.rlim_max == RLIM_INFINITY || old.rlim_max > lim.rlim_cur))
                limited = setrlimit(RLIMIT_AS, &lim) == 0;
#endif
            t->run((const uint8_t *)input, n);
#ifndef __SANITIZE_ADDRESS__
            if (limited)
                setrlimit(RLIMIT_AS, &old);
#endif
            free(input);
            total++;
            if (write) {
                FILE *f = fopen(said_path, "w");
                if (f) {
                    fprintf(f, "%s\n", fuzz_said);
                    fclose(f);
                }
            }
            char *want = slurp(said_path, &m);
            if (want && m && want[m - 1] == '\n')
                want[m - 1] = '\0';
            snprintf(label, sizeof label, "fuzz regress %s (%s): what it said", path, t->name);
            check_str(fuzz_said, want ? want : "(no .said file)", label);
            free(want);
        }
        closedir(d);
    }
    check_true(total >= 2, "fuzz regress: the kept inputs were found and run (fuzz/regress/)");
}
