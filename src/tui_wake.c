/* tui_wake.c - see tui_wake.h */
#define _POSIX_C_SOURCE 200809L
#include "tui_wake.h"

#include <fcntl.h>
#include <unistd.h>

static int wake_fd[2] = {-1, -1};

int tui_wake_open(void)
{
    if (pipe(wake_fd) < 0)
        return -1;
    for (int i = 0; i < 2; i++) {
        fcntl(wake_fd[i], F_SETFL, fcntl(wake_fd[i], F_GETFL) | O_NONBLOCK);
        fcntl(wake_fd[i], F_SETFD, FD_CLOEXEC);
    }
    return 0;
}

int tui_wake_fd(void)
{
    return wake_fd[0];
}

void tui_wake(void)
{
    if (wake_fd[1] >= 0) {
        ssize_t w = write(wake_fd[1], "x", 1);
        (void)w;
    }
}

void tui_wake_drain(void)
{
    char buf[256];
    while (wake_fd[0] >= 0 && read(wake_fd[0], buf, sizeof buf) > 0)
        ;
}

void tui_wake_close(void)
{
    for (int i = 0; i < 2; i++)
        if (wake_fd[i] >= 0)
            close(wake_fd[i]);
    wake_fd[0] = wake_fd[1] = -1;
}
