/* tui_wake.h - the dashboard's self-pipe: the run's worker thread and the
 * signal handlers write a byte to wake the main loop, which sleeps in
 * poll() on the read end and never otherwise (no busy loop when idle).
 * Writing is async-signal-safe. */
#ifndef TUI_WAKE_H
#define TUI_WAKE_H

/* Open the pipe, both ends non-blocking and close-on-exec; -1 with errno. */
int tui_wake_open(void);
/* The end the loop polls, or -1 when closed. */
int tui_wake_fd(void);
/* Wake the loop (signal handlers and threads may call it). */
void tui_wake(void);
/* Read every pending byte. */
void tui_wake_drain(void);
void tui_wake_close(void);

#endif
