#!/bin/sh
# sanitize.sh BUILD_DIR - the whole suite (tests/run.sh, not a copy of it)
# against the instrumented program and unit tests in BUILD_DIR (make
# check-sanitize builds them).  Every sanitizer report is written to a file
# of its own in tests/out-asan/reports/ (the logs in tests/out-asan/logs/) (log_path), so that a report from a
# process whose stderr a test discards or checks (the dashboard in tmux, a
# refusal's exact message) is seen too; the run fails if the suite fails or
# if any report was written.  Only gearscope is instrumented: gnuplot, tmux,
# python and expect read these variables and ignore them.
cd "$(dirname "$0")/.." || exit 2
b=${1:-build-asan}
out=tests/out-asan
rep=$(pwd)/$out/reports
export GS_BUILD="$b" GS_BIN="$b/gearscope" GS_OUT="$out/logs" GS_SLOW="${GS_SLOW:-4}"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:log_path=$rep/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$rep/ubsan"
export LSAN_OPTIONS="log_path=$rep/lsan"
rm -rf "$out"
mkdir -p "$rep"
sh tests/run.sh
rc=$?
n=$(find "$rep" -type f 2>/dev/null | wc -l)
if [ "$n" -ne 0 ]; then
    echo "not ok - $n sanitizer report(s) in $out/reports:"
    for f in "$rep"/*; do
        echo "== $f"
        head -40 "$f"
    done
    exit 1
fi
echo "ok - no sanitizer report"
exit $rc
