#!/bin/sh
# The analysis module's benchmark: spectrum (Welch), STFT, RPM map and order
# map of one 10 s x 20 kHz run-up, by gearscope (build/bench_analysis, which
# also writes the signal) and, in the same run and on the same samples, by
# scipy (bench/bench_analysis_scipy.py, Debian's python3 with numpy 1.24 and
# scipy 1.10); then a cross-check of the results and the side-by-side table.
# gearscope runs on the threads OMP_NUM_THREADS asks for (unset: one per
# CPU), and once more on one thread; scipy on one (see the table's notes).
#
# Both sides run with the same malloc settings, which keep freed memory in
# the heap: otherwise glibc gives large blocks back to the kernel between
# calls, and the page faults of the next call (about 10 us each on a VM)
# decide the result by the state of the heap, not by the computation.
cd "$(dirname "$0")/.." || exit 1
py=/usr/bin/python3
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM
make -s build/bench_analysis || exit 1
GLIBC_TUNABLES=glibc.malloc.trim_threshold=1073741824:glibc.malloc.mmap_threshold=33554432
export GLIBC_TUNABLES
echo "malloc, both sides: $GLIBC_TUNABLES (no trimming, no mmap below 32 MiB)"
./build/bench_analysis "$tmp" || exit 1
# gearscope once more on one thread, for the table's single-thread column
# and to check that the results do not depend on the number of threads
if [ "$(awk '$1 == "threads" { print $2 }' "$tmp/c.txt")" != 1 ]; then
    mkdir "$tmp/t1" && OMP_NUM_THREADS=1 ./build/bench_analysis "$tmp/t1" >"$tmp/t1/stdout" || exit 1
fi
$py bench/bench_analysis_scipy.py "$tmp"
