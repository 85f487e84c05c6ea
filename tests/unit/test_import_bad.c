/* test_import_bad.c - every refusal of a bad record, with its exact
 * one-line message, and the set left empty (import.h). */
#define _POSIX_C_SOURCE 200809L
#include "check.h"
#include "export_fmt.h"
#include "import.h"
#include "test_import.h"

#include <matio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* import path; expect GS_ERR with exactly the message fmt (one %s: the path) */
static void refused(const char *what, const char *path, const char *fmt)
{
    char want[1024], label[300];
    snprintf(want, sizeof want, fmt, path, path);
    gs_sigset s;
    import_info info;
    gs_err e = {""};
    int rc = import_read(path, &s, &info, &e);
    snprintf(label, sizeof label, "refused: %s", what);
    check_int(rc, GS_ERR, label);
    snprintf(label, sizeof label, "message: %s", what);
    check_str(e.msg, want, label);
    snprintf(label, sizeof label, "nothing read: %s", what);
    check_true(s.ncols == 0 && s.run == NULL, label);
    if (rc == GS_OK)
        sigset_free(&s);
}

static void csv_case(const char *name, const char *text, const char *what, const char *fmt)
{
    const char *p = tmp_path(name);
    write_text(p, text);
    refused(what, p, fmt);
}

/* a MAT v5 file holding the variables made by add() */
static void mat_file(const char *path, int kind)
{
    mat_t *m = Mat_CreateVer(path, "test", MAT_FT_MAT5);
    size_t d0[2] = {0, 1}, d1[2] = {1, 1}, d2[2] = {3, 4}, dv[2] = {5, 1};
    double x[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    matvar_t *v = NULL;
    switch (kind) {
    case 0: v = Mat_VarCreate("e", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d0, NULL, 0); break;
    case 1: v = Mat_VarCreate("x1", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d1, x, 0); break;
    case 2: v = Mat_VarCreate("m", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, d2, x, 0); break;
    case 3: {
        const char *fields[1] = {"a"};
        v = Mat_VarCreateStruct("s", 2, d1, fields, 1);
        Mat_VarSetStructFieldByName(v, "a", 0, Mat_VarCreate("a", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dv, x, 0));
        break;
    }
    }
    Mat_VarWrite(m, v, MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    Mat_Close(m);
}

static void truncate_copy(const char *from, const char *to, double fraction)
{
    FILE *f = fopen(from, "rb"), *g = fopen(to, "wb");
    if (f && g) {
        fseek(f, 0, SEEK_END);
        long n = (long)(ftell(f) * fraction);
        fseek(f, 0, SEEK_SET);
        for (long i = 0; i < n; i++)
            fputc(fgetc(f), g);
    }
    if (f)
        fclose(f);
    if (g)
        fclose(g);
}

void test_import_bad(void)
{
    csv_case("commas.csv", ",,,\n1,2,3,4\n", "a CSV whose first line is only commas",
             "%s:1: the first line holds only separators (','): no names and no values");
    csv_case("ragged.csv", "a,b\n1,2\n3\n", "ragged rows", "%s:3: 1 value where the header has 2");
    csv_case("ragged2.csv", "1;2\n3;4;5\n", "ragged rows without a header",
             "%s:2: 3 values where the first row has 2");
    csv_case("text.csv", "a,b\n1,2\n3,x4\n", "text among the numbers", "%s:3: 'x4' is not a number");
    csv_case("hex.csv", "a,b\n1,0x10\n", "a hexadecimal number", "%s:2: '0x10' is not a number");
    csv_case("nan.csv", "a,b\n1,2\n3,nan\n", "a nan value", "%s:3: value 2 is 'nan': samples must be finite numbers");
    csv_case("inf.csv", "a b\n-inf 2\n", "an inf value", "%s:2: value 1 is '-inf': samples must be finite numbers");
    csv_case("big.csv", "a,b\n1,1e999\n", "a value beyond a double",
             "%s:2: value 2 is '1e999', beyond the range of a double");
    csv_case("empty_field.csv", "a,b\n1,,\n", "an empty value", "%s:2: value 2 is empty");
    csv_case("tconst.csv", "t,a\n0,1\n0,2\n0,3\n", "a constant time column",
             "%s:3: the time column 't' does not advance (rows at lines 2 and 3 are both at 0 s)");
    csv_case("tdown.csv", "time [s],a\n0,1\n0.1,2\n0.05,3\n", "a decreasing time column",
             "%s:4: the time column 'time' goes back from 0.1 s to 0.05 s");
    csv_case("tuneven.csv", "t,a\n0,1\n0.1,2\n0.2,3\n0.35,4\n0.4,5\n", "an uneven time column",
             "%s:5: the time column 't' is not evenly sampled: 0.35 s is 0.05 s from the even grid of 10 Hz, "
             "more than its printed precision (0.005 s)");
    csv_case("dup.csv", "a,b,a\n1,2,3\n", "duplicate column names", "%s:1: columns 1 and 3 are both named 'a'");
    csv_case("long.csv", "a,abcdefghijklmnopqrstuvwxyzabcdefgh\n1,2\n", "an overlong column name",
             "%s:1: column 2 is named 'abcdefghijklmnopqrstuvwxyzabcdefgh': a name is a letter, then letters, "
             "digits or _, at most 31");
    csv_case("badname.csv", "a,b-c\n1,2\n", "a column name with '-'",
             "%s:1: column 2 is named 'b-c': a name is a letter, then letters, digits or _, at most 31");
    csv_case("empty.csv", "", "an empty file",
             "'%s' is empty (no header and no data, only comments or nothing)");
    csv_case("comments.csv", "# only\n# comments\n\n", "a file of comments only",
             "'%s' is empty (no header and no data, only comments or nothing)");
    csv_case("header.csv", "a,b\n", "a header-only file", "'%s' holds a header line and no data");
    csv_case("onerow.csv", "a,b\n1,2\n", "a single row", "'%s' holds 1 row of data; a signal needs at least 2 samples");
    csv_case("tonly.csv", "t\n0\n1\n", "a time column alone", "'%s' holds no signal besides its time column 't'");

    const char *p = tmp_path("e.mat");
    mat_file(p, 0);
    refused("a MAT vector of 0 samples", p,
            "'%s' holds no signal (a real vector of 2 samples or more): e (empty, 0 samples)");
    p = tmp_path("x1.mat");
    mat_file(p, 1);
    refused("a MAT vector of 1 sample", p, "'%s' holds no signal (a real vector of 2 samples or more): x1 (a scalar)");
    p = tmp_path("m.mat");
    mat_file(p, 2);
    refused("a MAT matrix", p, "'%s' holds no signal (a real vector of 2 samples or more): m (a 3 x 4 matrix)");
    p = tmp_path("s.mat");
    mat_file(p, 3);
    refused("a MAT struct", p, "'%s' holds no signal (a real vector of 2 samples or more): s (a struct)");
    p = tmp_path("cut.mat");
    truncate_copy("../shared/data/cwru/IR007_0.mat", p, 0.5);
    refused("a truncated MAT-file", p, "'%s' is truncated: the variable at byte 970320 runs to byte 1940512, the file has 1455384");
    p = tmp_path("notmat.mat");
    write_text(p, "this is not a MAT-file at all, just some text of a reasonable length to be sure\n");
    refused("a text file named .mat", p, "'%s' is not a MAT-file that matio can read (v4, v5, v7 or v7.3)");

    /* a truncated WAV: a real export cut in half */
    double x[1000];
    for (int k = 0; k < 1000; k++)
        x[k] = sin(0.01 * k);
    export_col c = {"x", "g", x, 1000, 8000, 0, 0};
    p = tmp_path("full.wav");
    export_spec sp = {EXPORT_WAV, p, 1, &c, 1, NULL};
    gs_err e;
    export_write(&sp, NULL, &e);
    const char *q = tmp_path("cut.wav");
    truncate_copy(p, q, 0.5);
    struct stat st;
    stat(p, &st);
    char fmt[300];
    snprintf(fmt, sizeof fmt, "'%%s' is truncated: its RIFF header says %lld bytes, the file has %lld",
             (long long)st.st_size, (long long)(st.st_size * 0.5));
    refused("a truncated WAV", q, fmt);

    p = tmp_path("adir");
    mkdir(p, 0700);
    refused("a directory", p, "'%s' is a directory: give a file");
    p = tmp_path("fifo");
    mkfifo(p, 0600);
    /* stat before open: a FIFO nobody writes to must not block the read */
    refused("a FIFO", p, "'%s' is not a regular file (a FIFO, a device or a socket): import reads files only");
    refused("a missing file", tmp_path("nothere.csv"), "cannot read '%s': No such file or directory");

    /* export: a target that is not a gearscope export is not replaced */
    p = tmp_path("precious.wav");
    write_text(p, "precious\n");
    export_spec sw = {EXPORT_WAV, p, 0, &c, 1, NULL};
    int rc = export_write(&sw, NULL, &e);
    char want[600];
    snprintf(want, sizeof want, "'%s' exists and is not a gearscope wav export: not replacing it (set overwrite on to "
             "allow)", p);
    check_int(rc, GS_ERR, "export: a foreign file is not replaced");
    check_str(e.msg, want, "export: its message");
    FILE *f = fopen(p, "r");
    char back[32] = "";
    if (f) {
        if (!fgets(back, sizeof back, f))
            back[0] = 0;
        fclose(f);
    }
    check_str(back, "precious\n", "export: the foreign file is as it was");
    export_spec s2 = {EXPORT_MAT, tmp_path("full.wav"), 0, &c, 1, NULL};
    rc = export_write(&s2, NULL, &e);
    check_int(rc, GS_ERR, "export: a gearscope WAV is not replaced by a MAT-file");
    export_spec s3 = {EXPORT_WAV, tmp_path("full.wav"), 0, &c, 1, NULL};
    rc = export_write(&s3, NULL, &e);
    check_int(rc, GS_OK, "export: a gearscope WAV is replaced by a WAV");
    export_col c12 = {"x", "g", x, 1000, 12345.5, 0, 0};
    export_spec s4 = {EXPORT_WAV, tmp_path("frac.wav"), 0, &c12, 1, NULL};
    rc = export_write(&s4, NULL, &e);
    check_str(e.msg, "wav stores a whole number of samples per second; fs = 12345.5 Hz cannot be written (export as "
              "csv, mat or uff)", "export: a fractional rate refused for wav");
}
