#!/bin/sh
# The dynamic model's benchmark: the default 10 s run at ecc 0 and 100 um
# and a 4 s run-up 600 -> 2400 rpm, each with msbdf and radau side by side
# (their real-time factors in the run: lines, and the ratio); in the same
# run the Python twin (bench/twin_gearbox.py, scipy's solve_ivp with Radau)
# over the span it can afford, per simulated second;
# then the twin as an independent check of the C model's spectrum.
cd "$(dirname "$0")/.." || exit 1
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# side by side in the same run (the machine is shared and noisy: the ratio
# is what counts): msbdf at its default settings against radau, the solver
# made for this model (issue 14: at least 4x at ecc 0, 3x at 100 um and on
# the run-up)
wall() { echo "$1" | sed 's/.* samples at [0-9.e+]* Hz, \([0-9.e+-]*\) s wall.*/\1/'; }
ratio() { # name target msbdf-wall radau-wall
    ratio_x=$(echo "$3 / $4" | bc -l)
    ratio_ok=$(echo "$ratio_x >= $2" | bc -l)
    printf '%s: radau %.2fx faster than msbdf (target %sx)%s\n' "$1" "$ratio_x" "$2" \
        "$([ "$ratio_ok" -eq 1 ] && echo '' || echo ', BELOW TARGET')"
}
for c in "ecc0:set ecc 0um; run:4" "ecc100:set ecc 100um; run:3" \
            "runup:set ecc 0um; run duration=4s runup=600:2400rpm:3"; do
    name=${c%%:*}; rest=${c#*:}; cmd=${rest%:*}; target=${rest##*:}
    m=$(./gearscope -c "$cmd solver=msbdf" | grep '^run:')
    r=$(./gearscope -c "$cmd solver=radau" | grep '^run:')
    echo "gearscope $name, msbdf: $m"
    echo "gearscope $name, radau: $r"
    wall "$r" > "$tmp/wall_$name"
    ratio "$name" "$target" "$(wall "$m")" "$(wall "$r")"
done
cp "$tmp/wall_ecc0" "$tmp/wall0"
cp "$tmp/wall_ecc100" "$tmp/wall100"
span=0.2
# ay1_raw amplifies velocity errors by c_y/M = 2e7 1/s: resolve them (docs/model.md)
./gearscope -c "set atol 1e-16; run duration=${span}s solver=msbdf; export signals file=$tmp/c.csv signals=ay1_raw,dte1" > /dev/null
t0=$(date +%s.%N)
$py bench/twin_gearbox.py duration=${span}s momentum=zero --out "$tmp/py.csv" > "$tmp/py.log" || exit 1
t1=$(date +%s.%N)
twin=$(echo "$t1 - $t0" | bc -l)
c=$(cat "$tmp/wall0")
echo "python twin, ecc 0 um: ${span} s simulated in $(printf '%.1f' "$twin") s wall"
echo "per simulated second: gearscope $(echo "$c / 10" | bc -l | xargs printf '%.2f') s, twin $(echo "$twin / $span" | bc -l | xargs printf '%.1f') s; gearscope is $(echo "($twin / $span) / ($c / 10)" | bc -l | xargs printf '%.0f')x faster (target 50x)"
echo "target: the 10 s run in at most 10 s wall: $(printf '%.1f' "$c") s at ecc 0, $(printf '%.1f' "$(cat "$tmp/wall100")") s at 100 um"
echo "== independent check: the twin's spectra against gearscope's (0.05 s settle skipped)"
$py bench/compare_peaks.py "$tmp/c.csv" "$tmp/py.csv" dte1 0.05
echo "(ay1_raw for information: it is aliased, so its sampled peaks depend on where each solver lands"
echo " on the 50 ns spikes of the mesh-force jumps; dte1 above is the check, as in tests/twin.exp)"
$py bench/compare_peaks.py "$tmp/c.csv" "$tmp/py.csv" ay1_raw 0.05
exit 0
