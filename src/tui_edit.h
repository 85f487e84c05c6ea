/* tui_edit.h - the dashboard's one-line editor: the ':' command line, the
 * in-place value editor and the file-name questions.
 *
 * Readline-style keys on wide characters (left/right, Home/End, Ctrl-A/E,
 * Backspace/Delete, Ctrl-U/K/W, up/down through this session's history);
 * Enter accepts, Esc or Ctrl-C cancels.  Keys arrive as curses delivers
 * them (a character, or a KEY_ code when is_key).  No drawing here: the
 * dashboard shows buf with the cursor at cur. */
#ifndef TUI_EDIT_H
#define TUI_EDIT_H

#include <stddef.h>
#include <wchar.h>

#define TUI_EDIT_MAX 1024
#define TUI_HIST_MAX 200

typedef struct tui_history {
    wchar_t *item[TUI_HIST_MAX];
    int n;
} tui_history;

typedef struct tui_edit {
    wchar_t buf[TUI_EDIT_MAX];
    int len, cur;
    tui_history *hist;          /* NULL: no history (file names, values) */
    int hpos;                   /* hist->n: the line being typed */
    wchar_t typed[TUI_EDIT_MAX];
} tui_edit;

enum { EDIT_GOING, EDIT_ACCEPT, EDIT_CANCEL };

void tui_edit_start(tui_edit *e, const char *text, tui_history *h);
int tui_edit_key(tui_edit *e, int is_key, unsigned key);
/* The line as a multibyte string. */
void tui_edit_text(const tui_edit *e, char *out, size_t n);

void tui_history_add(tui_history *h, const char *line);
void tui_history_free(tui_history *h);

#endif
