/* test_opts.c - the typed option parser: each type, each message, the
 * given flags and the defaults. */
#include "check.h"
#include "opts.h"

#include <string.h>

typedef struct test_request {
    opt_text name;
    opt_int count;
    opt_num window;
    opt_num span;
    opt_num ref;
    opt_int axis;
    opt_int mode;
    opt_text label;
} test_request;

static const char *const axes[] = {"time", "rpm", NULL};
static const char *const modes[] = {"a", "b", "c", NULL};

static const opt_def test_options[] = {
    OPT_TEXT_(test_request, name, "name", NULL, "the signal parameter", "a text"),
    OPT_INT_(test_request, count, "count", 2, 1000, "20", NULL, "a whole number"),
    OPT_PARAM_(test_request, window, "window", P_WINDOW, NULL, "the window parameter", NULL),
    OPT_QUANTITY_(test_request, span, "span", Q_TIME, "s", NULL, "all", "a time"),
    OPT_POSITIVE_(test_request, ref, "ref", "orders", NULL, "1", "a positive number"),
    OPT_CHOICE_(test_request, axis, "axis", axes, "time", NULL, "two choices"),
    OPT_CHOICE_(test_request, mode, "mode", modes, NULL, "a", "three choices"),
    OPT_TEXT_(test_request, label, "label", "none", NULL, "a text with a default"),
    OPT_END,
};

/* Parse the words of `line` (split at spaces) into *rq; the message or "". */
static int parse(const char *line, test_request *rq, char *msg, size_t n)
{
    static char buf[512];
    static lex_word words[16];
    strncpy(buf, line, sizeof buf - 1);
    int argc = 0;
    for (char *w = strtok(buf, " "); w && argc < 16; w = strtok(NULL, " ")) {
        char *eq = strchr(w, '=');
        words[argc].text = w;
        words[argc].eq = eq ? (int)(eq - w) : -1;
        argc++;
    }
    gs_err e;
    e.msg[0] = '\0';
    memset(rq, 0x5a, sizeof *rq);      /* what was there before must not show */
    int rc = opts_parse("cmd", test_options, argc, words, rq, &e);
    snprintf(msg, n, "%s", rc == GS_OK ? "" : e.msg);
    return rc;
}

static void check_error(const char *line, const char *want)
{
    test_request rq;
    char msg[512];
    int rc = parse(line, &rq, msg, sizeof msg);
    check_int(rc, GS_ERR, line);
    check_str(msg, want, line);
}

void test_opts(void)
{
    test_request rq;
    char msg[512];

    /* nothing given: the literal defaults, every given flag 0 */
    check_int(parse("", &rq, msg, sizeof msg), GS_OK, "no words parse");
    check_int(rq.name.given + rq.count.given + rq.window.given + rq.span.given + rq.ref.given + rq.axis.given +
              rq.mode.given + rq.label.given, 0, "nothing given");
    check_int(rq.count.v, 20, "count's default");
    check_int(rq.axis.v, 0, "axis's default is its first choice");
    check_str(rq.label.v, "none", "a text default");
    CHECK_REPORT(rq.name.v == NULL, "a text without a default is NULL");
    check_abs(rq.span.v, 0, 0, "a quantity without a default is 0");

    /* each type */
    check_int(parse("name=ay1 count=7 window=flattop span=20ms ref=2.5 axis=rpm mode=c label=x", &rq, msg,
                    sizeof msg), GS_OK, "every type parses");
    check_str(msg, "", "no message");
    check_int(rq.name.given && rq.count.given && rq.window.given && rq.span.given && rq.ref.given &&
              rq.axis.given && rq.mode.given && rq.label.given, 1, "every given flag set");
    check_str(rq.name.v, "ay1", "text");
    check_int(rq.count.v, 7, "whole number");
    check_int((long)rq.window.v, 3, "a parameter's value (flattop)");
    check_rel(rq.span.v, 0.02, 1e-15, "a quantity in SI (20 ms)");
    check_rel(rq.ref.v, 2.5, 0, "a positive number");
    check_int(rq.axis.v, 1, "a choice's index");
    check_int(rq.mode.v, 2, "a choice of three");
    check_str(rq.label.v, "x", "a given text replaces the default");
    check_int(parse("span=3", &rq, msg, sizeof msg), GS_OK, "a bare quantity");
    check_rel(rq.span.v, 3, 0, "a bare quantity is in the display unit");
    check_int(parse("count=2", &rq, msg, sizeof msg), GS_OK, "the lowest whole number");
    check_int(parse("count=1000", &rq, msg, sizeof msg), GS_OK, "the highest whole number");

    /* the structural messages */
    check_error("name=a plain", "cmd: 'plain' is not an option (options are key=value: name= count= window= "
                "span= ref= axis= mode= label=)");
    check_error("=x", "cmd: '=x' is not an option (options are key=value: name= count= window= span= ref= "
                "axis= mode= label=)");
    check_error("colour=red", "cmd: unknown option 'colour' (takes name= count= window= span= ref= axis= mode= "
                "label=)");
    check_error("count=3 count=4", "cmd: count= is given twice");
    /* the values' messages */
    check_error("count=1", "cmd: count must be a whole number from 2 to 1000, got '1'");
    check_error("count=1001", "cmd: count must be a whole number from 2 to 1000, got '1001'");
    check_error("count=2.5", "cmd: count must be a whole number from 2 to 1000, got '2.5'");
    check_error("count=", "cmd: count must be a whole number from 2 to 1000, got ''");
    check_error("window=bogus", "cmd: window takes hann, hamming, blackman, flattop or rect, got 'bogus'");
    check_error("span=3kg", "cmd: span takes s or ms, got 'kg'");
    check_error("span=soon", "cmd: span takes a number in s or ms, got 'soon'");
    check_error("ref=0", "cmd: ref must be a positive number in orders, got '0'");
    check_error("ref=-1", "cmd: ref must be a positive number in orders, got '-1'");
    check_error("ref=inf", "cmd: ref must be a positive number in orders, got 'inf'");
    check_error("axis=freq", "cmd: axis must be time or rpm, got 'freq'");
    check_error("mode=d", "cmd: mode must be a, b or c, got 'd'");

    /* what help and the man page read */
    char names[256], line[256];
    opts_names(test_options, names, sizeof names);
    check_str(names, "name= count= window= span= ref= axis= mode= label=", "opts_names");
    check_str(opts_default_text(opts_find(test_options, "count")), "20", "a literal default is shown");
    check_str(opts_default_text(opts_find(test_options, "name")), "the signal parameter", "a default's note");
    CHECK_REPORT(opts_default_text(opts_find(test_options, "ref")) != NULL, "a note is a default");
    CHECK_REPORT(opts_find(test_options, "nope") == NULL, "opts_find of an unknown name is NULL");
    opts_describe(opts_find(test_options, "span"), line, sizeof line);
    check_str(line, "a time (default all)", "opts_describe");
    opts_describe(opts_find(test_options, "window"), line, sizeof line);
    check_str(line, "default window of spectra and time-frequency views (default the window parameter)",
              "opts_describe of a parameter without its own help");
}
