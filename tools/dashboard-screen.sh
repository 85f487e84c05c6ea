#!/bin/sh
# dashboard-screen.sh - writes docs/dashboard-screen.txt: the dashboard at
# 100x30 after a 0.5 s run and s (spectrum + peaks), as tmux's capture-pane
# sees it; README.md shows the same text.  Needs tmux (tools/deps.sh).
cd "$(dirname "$0")/.." || exit 1
out=${1:-docs/dashboard-screen.txt}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearscope-screen.XXXXXX")
srv=gsscreen$$
tm() { env LC_ALL=C.UTF-8 tmux -u -L "$srv" -f /dev/null "$@"; }
trap 'tm kill-server 2>/dev/null; rm -rf "$tmp"' EXIT
tm new-session -d -s s -x 100 -y 30 \
    "cd $tmp && env GEARSCOPE_HISTORY= LC_ALL=C.UTF-8 TERM=xterm-256color $PWD/gearscope --tui; sleep 60"
wait_for() {
    i=0
    while ! tm capture-pane -p -t s | grep -qF -- "$1"; do
        i=$((i + 1))
        [ $i -gt 600 ] && { echo "dashboard-screen: no '$1' on the screen" >&2; exit 1; }
        sleep 0.1
    done
}
wait_for "dashboard, session"
for i in 1 2 3 4 5; do tm send-keys -t s +; done
wait_for "> set ecc 50"
tm send-keys -t s : "run duration=0.5s settle=0.1s" Enter
wait_for "run: 0.5 s simulated"
tm send-keys -t s s
wait_for "labels at"
sleep 0.3
tm capture-pane -p -t s > "$out"
tm send-keys -t s q q
echo "dashboard-screen: wrote $out"
