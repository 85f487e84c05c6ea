/* test_import.h - what test_import.c and test_import_bad.c share. */
#ifndef TEST_IMPORT_H
#define TEST_IMPORT_H

extern char import_tmp[256];            /* the scratch directory of the group */
const char *tmp_path(const char *name); /* a file in it (4 rotating buffers) */
void write_text(const char *path, const char *text);
void test_import_bad(void);

#endif
