#!/bin/sh
# The study's benchmark: commands/paper.gsc end to end (target: under 2
# minutes) and the wall time of each plot kind as plot reports it (target:
# any single plot under 2 s), beside, in the same run, the floor of any
# picture: gnuplot itself starting and writing an empty 1200x800 PNG.
cd "$(dirname "$0")/.." || exit 1
root=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
t0=$(date +%s.%N)
( cd "$tmp" && "$root/gearscope" "$root/commands/paper.gsc" > study.log 2>&1 ) || { tail -5 "$tmp/study.log"; exit 1; }
t1=$(date +%s.%N)
g0=$(date +%s.%N)
gnuplot -e "set terminal pngcairo size 1200,800; set output '$tmp/empty.png'; plot x"
g1=$(date +%s.%N)
floor=$(printf '%.3f' "$(echo "$g1 - $g0" | bc -l)")
total=$(echo "$t1 - $t0" | bc -l)
runs=$(grep '^run: ' "$tmp/study.log" | sed 's/.* Hz, \([0-9.e+-]*\) s wall.*/\1/' | paste -sd+ | bc -l)
plots=$(grep -c '^plot: ' "$tmp/study.log")
echo "paper.gsc: $(printf '%.1f' "$total") s wall in all (target < 120 s), of which $(printf '%.1f' "$runs") s in its 6 runs and $plots plots"
echo "reference: gnuplot alone, an empty 1200x800 PNG: $floor s"
echo "per plot kind (slowest of its pictures; target < 2 s each):"
grep '^plot: ' "$tmp/study.log" | sed 's/^plot: \([a-z]*\) written .*, \([0-9.]*\) s)$/\1 \2/' |
    awk -v floor="$floor" '{ if ($2 > max[$1]) max[$1] = $2; n[$1]++ }
        END { for (k in max) printf "  %-14s %5.2f s  (%d pictures; %.1fx the gnuplot floor)%s\n", k, max[k], n[k],
              max[k] / floor, max[k] < 2 ? "" : "  MISSED" }' | sort
