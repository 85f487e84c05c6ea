#!/bin/sh
# bench_tui.sh - the dashboard at 200x60 in tmux: (1) how long a redraw of
# the whole screen takes, with a run's signal and its spectrum loaded
# (median of 200, measured inside the program: GEARSCOPE_TUI_BENCH); the
# target is under 10 ms, so that a run's 10 Hz refresh costs little; (2)
# its CPU use while idle for 5 s (utime + stime from /proc/PID/stat); the
# target is under 1 % of a core, i.e. no busy loop.
cd "$(dirname "$0")/.." || exit 1
command -v tmux >/dev/null 2>&1 || { echo "bench_tui: tmux is missing (tools/deps.sh installs it)"; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearscope-bench.XXXXXX")
srv=gsbench$$
tm() { env LC_ALL=C.UTF-8 tmux -u -L "$srv" -f /dev/null "$@"; }
trap 'tm kill-server 2>/dev/null; rm -rf "$tmp"' EXIT
gs=$PWD/gearscope
envs="GEARSCOPE_HISTORY= LC_ALL=C.UTF-8 TERM=xterm-256color"

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"

# (1) redraws
tm new-session -d -s redraw -x 200 -y 60 \
    "cd $tmp && env $envs GEARSCOPE_TUI_BENCH=200 GEARSCOPE_TUI_BENCH_OUT=$tmp/redraw.txt \
     GEARSCOPE_TUI_BENCH_SETUP='set duration 1s settle 0.1s; run; spectrum; peaks n=10' $gs --tui; \
     touch $tmp/done; sleep 60"
i=0
while [ ! -f "$tmp/done" ] && [ $i -lt 1200 ]; do sleep 0.1; i=$((i + 1)); done
if [ ! -s "$tmp/redraw.txt" ]; then
    echo "bench_tui: the dashboard wrote no redraw figures"
    exit 1
fi
echo "redraw of the whole 200x60 screen (composed, then sent: 'full' repaints every cell as after a"
echo "resize, 'incremental' sends what changed), milliseconds; target < 10 ms:"
sed 's/^/  /' "$tmp/redraw.txt"

# (2) idle CPU
echo "echo \$\$ > $tmp/pid; exec $gs --tui" > "$tmp/withpid.sh"
tm new-session -d -s idle -x 200 -y 60 "cd $tmp && env $envs sh $tmp/withpid.sh; sleep 60"
i=0
while [ ! -s "$tmp/pid" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
sleep 1
pid=$(cat "$tmp/pid")
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
# schedstat's first field counts the ns on a CPU, finer than the ticks
ns() { cut -d' ' -f1 "/proc/$1/schedstat"; }
a=$(ticks "$pid")
na=$(ns "$pid")
sleep 5
b=$(ticks "$pid")
nb=$(ns "$pid")
hz=$(getconf CLK_TCK)
echo "idle for 5 s at 200x60: $((b - a)) clock ticks of CPU (utime+stime, 1/$hz s each) =" \
     "$(echo "scale=3; 100 * ($b - $a) / $hz / 5" | bc) % of one core; target < 1 %"
echo "  (schedstat: $((nb - na)) ns on a CPU in those 5 s)"
tm send-keys -t idle q
