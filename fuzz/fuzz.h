/* fuzz.h - the fuzz targets' entry points and what they share.
 *
 * Each target is a function fuzz_NAME(data, size) that feeds one input to
 * one surface of gearscope and aborts when an invariant of that surface
 * breaks (a sanitizer report or a crash being the other way to fail).
 * fuzz/entry.c turns one of them into libFuzzer's LLVMFuzzerTestOneInput
 * (make fuzz); tests/unit/test_fuzz_regress.c calls each of them on every
 * input kept in fuzz/regress/NAME/ (make check) and compares what the
 * surface said, fuzz_said, with the input's .said file.
 *
 * Not part of the program: built only into the fuzzers and the unit tests. */
#ifndef FUZZ_H
#define FUZZ_H

#include <stddef.h>
#include <stdint.h>

/* What the last input made the surface say: "ok", or "error: MESSAGE"
 * (the temporary file's path written as INPUT), one line per command for
 * the executor. */
extern char fuzz_said[4096];

int fuzz_lexer(const uint8_t *data, size_t size);
int fuzz_exec(const uint8_t *data, size_t size);
int fuzz_quantity(const uint8_t *data, size_t size);
int fuzz_session(const uint8_t *data, size_t size);
int fuzz_csv(const uint8_t *data, size_t size);
int fuzz_mat(const uint8_t *data, size_t size);
int fuzz_wav(const uint8_t *data, size_t size);
int fuzz_uff(const uint8_t *data, size_t size);

typedef struct fuzz_target {
    const char *name;
    int (*run)(const uint8_t *data, size_t size);
} fuzz_target;

extern const fuzz_target fuzz_targets[];   /* NULL-terminated */

/* --- shared helpers (fuzz/fuzz_util.c) --- */

/* Write the input to a temporary file named in.EXT in a private directory
 * (made once); returns its path. */
const char *fuzz_file(const char *ext, const uint8_t *data, size_t size);

/* Append to fuzz_said: "ok" or "error: " + msg with the temporary path
 * replaced by INPUT. */
void fuzz_say(int rc, const char *msg);

/* Abort with a line on stderr: an invariant broke. */
void fuzz_fail(const char *what, const char *detail) __attribute__((noreturn));

/* The input as a NUL-terminated string (bytes after a NUL are dropped),
 * in a buffer owned by the helpers until the next call. */
const char *fuzz_text(const uint8_t *data, size_t size);

#endif
