#!/bin/sh
# make demo: a short tour of the workbench, then the paper's study
# (commands/paper.gsc) with a summary of what it found and where its
# pictures are.
cd "$(dirname "$0")/.." || exit 1
echo "== gearscope $(./gearscope --version | cut -d' ' -f2): commands/tour.gsc"
./gearscope commands/tour.gsc || exit 1
echo "== a value outside its range is refused, and nothing changes:"
echo "\$ ./gearscope -c 'set ecc 0.7mm'"
./gearscope -c 'set ecc 0.7mm'
[ $? -eq 1 ] || exit 1
echo "== the paper's study: gearscope commands/paper.gsc (about a minute and a half)"
log=plots/paper-study.log
mkdir -p plots
start=$(date +%s)
./gearscope commands/paper.gsc > "$log" 2>&1 || { tail -5 "$log"; exit 1; }
end=$(date +%s)
echo "-- mesh stiffness of stage 1 (the paper's Fig. 19):"
grep -A4 '^stage ecc_um' "$log" | head -5
echo "-- the five strongest lines of ay1 at 1240 rpm, per eccentricity:"
for e in 0 50 100; do
    echo "   ecc ${e} um:"
    grep -v "^#" "plots/paper-ecc${e}-peaks.csv" | sed -n 2,6p | awk -F, '{ printf "     %10.2f Hz  %.4g m/s^2  %s\n", $1, $2, $3 }'
done
echo "-- $(grep -c '^plot: ' "$log") pictures in plots/ ($((end - start)) s):"
ls plots/paper-*.png | sed 's/^/   /'
echo "== done. The whole log is in $log; try it yourself: ./gearscope (help lists the commands)"
