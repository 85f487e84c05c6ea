/* strutil.c - see strutil.h */
#include "strutil.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 64 || lb > 64)
        return 99;
    int d[65][65];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v)
                v = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < v)
                v = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 &&
                tolower((unsigned char)a[i - 1]) == tolower((unsigned char)b[j - 2]) &&
                tolower((unsigned char)a[i - 2]) == tolower((unsigned char)b[j - 1]) &&
                d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[la][lb];
}

int close_enough(const char *name, int d)
{
    int len = (int)strlen(name);
    int limit = len <= 3 ? 1 : len <= 6 ? 2 : 3;
    /* a suggestion keeps something of what was typed: '*' is one
     * substitution away from 'E', and nothing like it */
    return d <= limit && d < len;
}

static size_t common_start(const char *a, const char *b)
{
    size_t n = 0;
    while (a[n] && tolower((unsigned char)a[n]) == tolower((unsigned char)b[n]))
        n++;
    return n;
}

int better_suggestion(const char *name, const char *cand, int d, const char *best, int bestd)
{
    if (!best || d < bestd)
        return 1;
    return d == bestd && common_start(name, cand) > common_start(name, best);
}

void str_copy(char *dst, const char *src, size_t n)
{
    if (n == 0)
        return;
    size_t l = strlen(src);
    if (l >= n)
        l = n - 1;
    memcpy(dst, src, l);
    dst[l] = '\0';
}

void format_exact_scaled(char *buf, size_t n, double si, double factor)
{
    /* a value is read as number x factor: find the shortest number that
     * reads back as si (si / factor itself may not: 3000 rpm in rad/s
     * divided back gives 3000.0000000000005) */
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, si / factor);
        if (strtod(buf, NULL) * factor == si)
            return;
    }
    format_exact(buf, n, si / factor);
}

void format_exact(char *buf, size_t n, double v)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

void str_one_line(char *s, size_t n)
{
    char out[1024];
    size_t k = 0;
    for (const unsigned char *c = (const unsigned char *)s; *c && k + 5 < sizeof out; c++) {
        if (*c >= 0x20 && *c != 0x7f)
            out[k++] = (char)*c;
        else if (*c == '\n' || *c == '\r' || *c == '\t')
            k += (size_t)snprintf(out + k, sizeof out - k, "\\%c", *c == '\n' ? 'n' : *c == '\r' ? 'r' : 't');
        else
            k += (size_t)snprintf(out + k, sizeof out - k, "\\x%02x", *c);
    }
    out[k] = '\0';
    str_copy(s, out, n);
}
