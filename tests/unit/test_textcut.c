/* test_textcut.c - text is never cut (issue 13): the command line an export
 * keeps, the refusal of one too long for a view, a log line of the
 * dashboard; a quantity past the largest double refused. */
#include "check.h"
#include "csv.h"
#include "tui_log.h"
#include "units.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static char *repeat(char c, size_t n)
{
    char *s = malloc(n + 1);
    memset(s, c, n);
    s[n] = '\0';
    return s;
}

void test_textcut(void)
{
    /* a 5000-byte word, a quoted one and a key=value: all there, whole */
    char *big = repeat('7', 5000);
    lex_word w[3] = {{big, -1}, {"a b", -1}, {"file=my \"run\".csv", 4}};
    char *text = csv_command_text("export signals", 3, w);
    char *want = malloc(6000);
    snprintf(want, 6000, "export signals %s \"a b\" file=\"my \\\"run\\\".csv\"", big);
    /* (compared, not printed: 5 KB) */
    check_true(text && !strcmp(text, want), "csv_command_text: a 5000-byte word and the quoted ones, whole");
    check_int(text ? (long)strlen(text) : -1, 5043, "csv_command_text: 5043 bytes");
    check_str(text ? text + 5015 : NULL, " \"a b\" file=\"my \\\"run\\\".csv\"", "csv_command_text: its quoted tail");
    free(text);

    /* into a view's fixed 512 bytes: refused with the limit, buf untouched */
    char buf[512] = "before";
    gs_err e = {""};
    check_int(csv_command_line(buf, sizeof buf, "spectrum", 1, w, &e), GS_ERR, "csv_command_line: too long fails");
    check_str(e.msg, "spectrum: the command line is 5009 bytes, longer than the 511 a view keeps as its provenance",
              "csv_command_line: the message names the length and the limit");
    check_str(buf, "before", "csv_command_line: a refusal writes nothing");
    lex_word shortw[1] = {{"nfft=256", 4}};
    check_int(csv_command_line(buf, sizeof buf, "spectrum", 1, shortw, &e), GS_OK, "csv_command_line: one that fits");
    check_str(buf, "spectrum nfft=256", "csv_command_line: its text");

    /* a log line of 3000 bytes is kept whole (vaddf cut it at 2047) */
    tui_log l;
    tui_log_init(&l);
    char *line = repeat('x', 3000);
    line[2999] = 'E';
    tui_log_addf(&l, LOG_OUT, "%s", line);
    const tui_log_line *got = tui_log_get(&l, 0);
    check_int(got ? (long)strlen(got->text) : -1, 3000, "tui_log_addf: a 3000-byte line kept whole");
    check_true(got && got->text[2999] == 'E', "tui_log_addf: to its last byte");
    tui_log_free(&l);
    free(line);

    /* 1e308km: each part a double, the SI value past the largest */
    double si = 0;
    check_int(quantity_parse("1e308km", Q_LENGTH, "um", "ecc", &si, &e), GS_ERR, "quantity_parse: 1e308km fails");
    check_str(e.msg, "ecc is past the largest number (about 1.8e308 in SI units), got '1e308km'",
              "quantity_parse: 1e308km said as typed");
    check_true(si == HUGE_VAL, "quantity_parse: *si is HUGE_VAL for a caller's range message");
    check_int(quantity_parse("1e300km", Q_LENGTH, "um", "ecc", &si, &e), GS_OK, "quantity_parse: 1e300km is finite");

    free(want);
    free(big);
}
