#!/bin/sh
# valgrind.sh - make check-valgrind: commands/paper.gsc, shortened (0.3 s
# runs and run-ups instead of 10 s, the time window moved into them, every
# file in a scratch directory), under valgrind's memcheck on the normal
# build.  Fails on any memory error or any definitely lost block; the
# summary lines are printed (docs/reliability.md records them).
cd "$(dirname "$0")/.." || exit 2
root=$(pwd)
command -v valgrind > /dev/null || { echo "not ok - valgrind is not installed (apt-get install valgrind)"; exit 1; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gearscope-valgrind.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
sed -e 's/^set outdir plots$/&\nset duration 0.3s/' \
    -e 's/t0=1s t1=1.1s/t0=0.2s t1=0.25s/' \
    -e 's/settle=0.5s/settle=0.05s/' \
    commands/paper.gsc > "$tmp/paper-short.gsc"
grep -q '^set duration 0.3s$' "$tmp/paper-short.gsc" || { echo "not ok - commands/paper.gsc has no 'set outdir plots' line to shorten after"; exit 1; }
cd "$tmp" || exit 2
valgrind --tool=memcheck --error-exitcode=1 --leak-check=full \
    --errors-for-leak-kinds=definite --show-leak-kinds=definite \
    --log-file="$tmp/memcheck.log" \
    "$root/gearscope" paper-short.gsc > out.txt 2> err.txt
rc=$?
grep -E 'ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|still reachable|total heap usage|All heap blocks' memcheck.log | sed 's/^==[0-9]*== *//'
if [ "$rc" -ne 0 ]; then
    echo "not ok - valgrind memcheck on the shortened paper.gsc: status $rc"
    sed 's/^/    /' err.txt | head -20
    sed -n '/ERROR SUMMARY/q;p' memcheck.log | grep -v '^==[0-9]*== *$' | head -120
    exit 1
fi
echo "ok - valgrind memcheck on the shortened paper.gsc: 0 errors, no definite leak ($(ls plots | wc -l) files in plots/)"
