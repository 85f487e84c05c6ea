/* strutil.h - small string helpers shared by the command language. */
#ifndef STRUTIL_H
#define STRUTIL_H

#include <stddef.h>

/* Optimal-string-alignment distance (Levenshtein plus transpositions),
 * case-insensitive: the "did you mean" measure. */
int edit_distance(const char *a, const char *b);

/* Is `d` close enough to `name` to be offered as a suggestion? */
int close_enough(const char *name, int d);
/* Is cand (d edits from name) a better suggestion than best (bestd, or
 * NULL)?  Fewer edits, or as few and a longer common start ('ec' gives
 * 'ecc' rather than 'E'). */
int better_suggestion(const char *name, const char *cand, int d, const char *best, int bestd);

/* Copy with truncation, always terminated. */
void str_copy(char *dst, const char *src, size_t n);

/* Shortest decimal form of v that reads back as exactly v. */
void format_exact(char *buf, size_t n, double v);
/* Shortest decimal x with x * factor == si exactly (a value in a display
 * unit that reads back as the SI value si). */
void format_exact_scaled(char *buf, size_t n, double si, double factor);

/* Make a message one line in place: control characters (a newline, a tab,
 * ESC ...) that it quotes from what a user typed become \n, \t, \r or
 * \xNN, cut to n - 1 bytes. */
void str_one_line(char *s, size_t n);

#endif
