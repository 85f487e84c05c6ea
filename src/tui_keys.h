/* tui_keys.h - the dashboard's key table (tui_keys.def). */
#ifndef TUI_KEYS_H
#define TUI_KEYS_H

typedef enum tui_action {
    A_NONE, A_RUN, A_CANCEL, A_SPECTRUM, A_TIME, A_STFT, A_NEXT_SIGNAL, A_PREV_SIGNAL,
    A_ZOOM_IN, A_ZOOM_OUT, A_ZOOM_RESET, A_PNG, A_SAVE, A_LOAD, A_EDIT, A_INC, A_DEC,
    A_UP, A_DOWN, A_PAN_LEFT, A_PAN_RIGHT, A_PGUP, A_PGDN, A_TAB, A_BTAB, A_COMMAND, A_HELP,
    A_REDRAW, A_QUIT,
} tui_action;

typedef struct tui_key {
    int code;
    const char *name;       /* NULL: another key of the entry before */
    tui_action action;
    const char *help;
} tui_key;

extern const tui_key tui_keys[];    /* ends with code 0 */

/* The action of a key; is_key says code is a curses KEY_ code. */
tui_action tui_key_action(int is_key, int code);

#endif
