#!/bin/sh
# Runs every test of gearscope: the C unit tests, then each expect file.
# Each check prints "ok - ..." or "not ok - ..."; the last line of the run
# is "N passed, N failed".  Logs are kept in tests/out/.
# make check-sanitize runs the same suite on an instrumented build:
# GS_BUILD (its objects and unit tests), GS_BIN (read by tests/lib.tcl),
# GS_SLOW (a factor on the time limits) and GS_OUT (where the logs go).
cd "$(dirname "$0")/.." || exit 2
build=${GS_BUILD:-build}
slow=${GS_SLOW:-1}
out=${GS_OUT:-tests/out}
kill_after=$(awk "BEGIN { print int(300 * $slow) }")
rm -rf "$out"
mkdir -p "$out"
pass=0
fail=0

count() { # name log status
    p=$(grep -c '^ok - ' "$2")
    f=$(grep -c '^not ok - ' "$2")
    if [ "$3" -ne 0 ] && [ "$f" -eq 0 ]; then
        # it died before reporting a failure: that is one
        echo "not ok - $1 exited with status $3 ($2)" >> "$2"
        f=1
    fi
    pass=$((pass + p))
    fail=$((fail + f))
    printf '%-24s %4d passed, %d failed\n' "$1" "$p" "$f"
    grep -A3 '^not ok - ' "$2" | sed 's/^/    /'
}

"./$build/unit_tests" > "$out/unit.log" 2>&1
count unit "$out/unit.log" $?

# the architecture, read off the objects (docs/architecture.md)
python3 tests/layers.py "$build" > "$out/layers.log" 2>&1
count layers "$out/layers.log" $?

for t in tests/*.exp; do
    name=$(basename "$t" .exp)
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearscope-test.XXXXXX")
    # a hung test is killed rather than hanging the whole run
    GS_TMP="$tmp" timeout -s KILL "$kill_after" expect -f "$t" < /dev/null > "$out/$name.log" 2>&1
    count "$name" "$out/$name.log" $?
    rm -rf "$tmp"
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
