/* tui_edit.c - see tui_edit.h */
#include "tui_edit.h"

#include <curses.h>
#include <stdlib.h>
#include <string.h>
#include <wctype.h>

static void set_line(tui_edit *e, const wchar_t *w)
{
    wcsncpy(e->buf, w, TUI_EDIT_MAX - 1);
    e->buf[TUI_EDIT_MAX - 1] = 0;
    e->len = e->cur = (int)wcslen(e->buf);
}

void tui_edit_start(tui_edit *e, const char *text, tui_history *h)
{
    memset(e, 0, sizeof *e);
    size_t n = mbstowcs(e->buf, text ? text : "", TUI_EDIT_MAX - 1);
    if (n == (size_t)-1)
        n = 0;
    e->buf[n] = 0;
    e->len = e->cur = (int)n;
    e->hist = h;
    e->hpos = h ? h->n : 0;
}

static void delete_span(tui_edit *e, int from, int to)
{
    if (from < 0)
        from = 0;
    if (to > e->len)
        to = e->len;
    if (from >= to)
        return;
    wmemmove(e->buf + from, e->buf + to, (size_t)(e->len - to + 1));
    e->len -= to - from;
    if (e->cur > to)
        e->cur -= to - from;
    else if (e->cur > from)
        e->cur = from;
}

static void history_step(tui_edit *e, int d)
{
    if (!e->hist || e->hist->n == 0)
        return;
    int next = e->hpos + d;
    if (next < 0 || next > e->hist->n)
        return;
    if (e->hpos == e->hist->n)
        wcscpy(e->typed, e->buf);
    e->hpos = next;
    set_line(e, next == e->hist->n ? e->typed : e->hist->item[next]);
}

int tui_edit_key(tui_edit *e, int is_key, unsigned key)
{
    if (is_key) {
        switch (key) {
        case KEY_LEFT: if (e->cur > 0) e->cur--; break;
        case KEY_RIGHT: if (e->cur < e->len) e->cur++; break;
        case KEY_HOME: e->cur = 0; break;
        case KEY_END: e->cur = e->len; break;
        case KEY_BACKSPACE: delete_span(e, e->cur - 1, e->cur); break;
        case KEY_DC: delete_span(e, e->cur, e->cur + 1); break;
        case KEY_UP: history_step(e, -1); break;
        case KEY_DOWN: history_step(e, +1); break;
        case KEY_ENTER: return EDIT_ACCEPT;
        default: break;
        }
        return EDIT_GOING;
    }
    switch (key) {
    case '\r': case '\n': return EDIT_ACCEPT;
    case 27: case 3: case 7: return EDIT_CANCEL;     /* Esc, Ctrl-C, Ctrl-G */
    case 1: e->cur = 0; break;                         /* Ctrl-A */
    case 5: e->cur = e->len; break;                    /* Ctrl-E */
    case 2: if (e->cur > 0) e->cur--; break;           /* Ctrl-B */
    case 6: if (e->cur < e->len) e->cur++; break;      /* Ctrl-F */
    case 8: case 127: delete_span(e, e->cur - 1, e->cur); break;
    case 4: delete_span(e, e->cur, e->cur + 1); break; /* Ctrl-D */
    case 21: delete_span(e, 0, e->cur); break;         /* Ctrl-U */
    case 11: delete_span(e, e->cur, e->len); break;    /* Ctrl-K */
    case 23: {                                         /* Ctrl-W: the word before */
        int k = e->cur;
        while (k > 0 && iswspace((wint_t)e->buf[k - 1]))
            k--;
        while (k > 0 && !iswspace((wint_t)e->buf[k - 1]))
            k--;
        delete_span(e, k, e->cur);
        break;
    }
    case 16: history_step(e, -1); break;               /* Ctrl-P */
    case 14: history_step(e, +1); break;               /* Ctrl-N */
    default:
        if (key >= 32 && key != 127 && e->len < TUI_EDIT_MAX - 1) {
            wmemmove(e->buf + e->cur + 1, e->buf + e->cur, (size_t)(e->len - e->cur + 1));
            e->buf[e->cur++] = (wchar_t)key;
            e->len++;
        }
    }
    return EDIT_GOING;
}

void tui_edit_text(const tui_edit *e, char *out, size_t n)
{
    size_t r = wcstombs(out, e->buf, n - 1);
    if (r == (size_t)-1)
        r = 0;
    out[r < n ? r : n - 1] = '\0';
}

void tui_history_add(tui_history *h, const char *line)
{
    if (!*line)
        return;
    wchar_t w[TUI_EDIT_MAX];
    size_t n = mbstowcs(w, line, TUI_EDIT_MAX - 1);
    if (n == (size_t)-1)
        return;
    w[n] = 0;
    if (h->n && wcscmp(h->item[h->n - 1], w) == 0)
        return;
    if (h->n == TUI_HIST_MAX) {
        free(h->item[0]);
        memmove(h->item, h->item + 1, sizeof h->item[0] * (TUI_HIST_MAX - 1));
        h->n--;
    }
    h->item[h->n] = malloc((n + 1) * sizeof(wchar_t));
    if (h->item[h->n])
        wcscpy(h->item[h->n++], w);
}

void tui_history_free(tui_history *h)
{
    for (int i = 0; i < h->n; i++)
        free(h->item[i]);
    h->n = 0;
}
