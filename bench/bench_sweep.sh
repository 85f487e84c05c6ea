#!/bin/sh
# bench_sweep.sh - a 20-case sweep of 1 s runs (ecc 0..190 um) on the local
# engine with 1 job and with 2, side by side: the wall times, the speed-up,
# and whether both gave the same table (they must: docs/sweep.md).
cd "$(dirname "$0")/.." || exit 1
gs=${GS_BIN:-./gearscope}
d=$(mktemp -d "${TMPDIR:-/tmp}/gearscope-bench-sweep.XXXXXX") || exit 1
trap 'rm -rf "$d"' EXIT
cores=$(nproc)
load0=$(cut -d' ' -f1 /proc/loadavg 2>/dev/null)
for j in 1 2; do
    line=$("$gs" -c "set duration 1s; sweep ecc=0:190um:20 do=\"run; spectrum signal=ay1; peaks n=5\" out=$d/j$j jobs=$j; sweep collect $d/j$j" | sed -n 2p) || {
        echo "bench_sweep: the sweep with jobs=$j failed" >&2; exit 1; }
    wall=$(echo "$line" | sed -n 's/.*failed, \([0-9.e+]*\) s wall$/\1/p')
    eval "wall$j=$wall"
done
speedup=$(awk "BEGIN { printf \"%.2f\", $wall1 / $wall2 }")
same=no
cmp -s "$d/j1/results.csv" "$d/j2/results.csv" && same=yes
printf '%-34s %10s %10s %9s\n' "sweep, 20 cases of 1 s (local)" "jobs=1" "jobs=2" "speed-up"
printf '%-34s %9ss %9ss %8sx\n' "wall time ($cores cores)" "$wall1" "$wall2" "$speedup"
echo "the two tables byte for byte equal: $same"
# the speed-up means something only on an otherwise idle machine
echo "load average before: ${load0:-?}, after: $(cut -d' ' -f1 /proc/loadavg 2>/dev/null || echo ?) (on $cores cores)"
[ "$same" = yes ]
