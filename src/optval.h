/* optval.h - an option's value and whether it was given.
 *
 * The requests of the session layer's operations carry these: the command
 * layer fills them from typed words (opts.h), the dashboard from its
 * forms, and an operation takes its default from the session's parameters
 * where `given` is 0.  `given` comes first in each (opts.c relies on it). */
#ifndef OPTVAL_H
#define OPTVAL_H

typedef struct opt_text { int given; const char *v; } opt_text;
typedef struct opt_int { int given; long v; } opt_int;
typedef struct opt_num { int given; double v; } opt_num;

#endif
