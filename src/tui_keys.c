/* tui_keys.c - the key table (see tui_keys.def). */
#include "tui_keys.h"

#include <curses.h>

const tui_key tui_keys[] = {
#define K(code, name, action, help) {code, name, action, help},
#include "tui_keys.def"
#undef K
    {0, NULL, A_NONE, NULL},
};

tui_action tui_key_action(int is_key, int code)
{
    for (int i = 0; tui_keys[i].code; i++) {
        int k = tui_keys[i].code;
        /* KEY_ codes are above 255, characters below */
        if ((k >= KEY_MIN) == (is_key != 0) && k == code)
            return tui_keys[i].action;
    }
    return A_NONE;
}
