/* import_util.c - what the readers share (import.h): the printed precision
 * of a number, the rate of a printed grid, a list in a message.  Apart from
 * import_read.c, which calls the readers, so that no two files call each
 * other. */
#include "import.h"

#include <math.h>
#include <matio.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

double import_half_ulp(const char *s)
{
    /* the position of the last digit of the mantissa, against the exponent */
    const char *p = s;
    while (*p == ' ' || *p == '\t' || *p == '+' || *p == '-')
        p++;
    int before = 0, after = 0, dot = 0;
    for (; *p; p++) {
        if (*p >= '0' && *p <= '9')
            dot ? after++ : before++;
        else if (*p == '.' && !dot)
            dot = 1;
        else
            break;
    }
    (void)before;
    int ex = 0;
    if (*p == 'e' || *p == 'E' || *p == 'd' || *p == 'D')
        ex = (int)strtol(p + 1, NULL, 10);
    return 0.5 * pow(10, ex - after);
}

double import_grid_rate(double dt, double u)
{
    if (!(dt > u) || !isfinite(dt))
        return 0;
    double lo = 1 / (dt + u), hi = u > 0 ? 1 / (dt - u) : lo;
    for (int d = 1; d <= 17; d++) {
        double scale = pow(10, floor(log10(hi)) - d + 1);
        double c = ceil(lo / scale) * scale;
        if (c <= hi * (1 + 1e-15) && c >= lo * (1 - 1e-15))
            return c;
    }
    return 1 / dt;
}

void import_list_add(char *buf, size_t size, const char *fmt, ...)
{
    size_t used = strlen(buf);
    if (used + 3 >= size)
        return;
    if (used) {
        strcpy(buf + used, ", ");
        used += 2;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, size - used, fmt, ap);
    va_end(ap);
}


/* matio reports its errors through a log; keep the last one for our message
 * (it must not reach the terminal: this layer never prints). */
char import_matio_last[256];

static void mat_log(int level, char *message)
{
    (void)level;
    snprintf(import_matio_last, sizeof import_matio_last, "%s", message ? message : "");
}

void import_matio_quiet(void)
{
    static int done;
    if (!done) {
        Mat_LogInitFunc("gearscope", mat_log);
        done = 1;
    }
    import_matio_last[0] = 0;
}

