#!/bin/sh
# make demo: a short tour of the workbench (commands/tour.gsc), then the
# paper's study (commands/paper.gsc) with a summary of what it found and
# where its pictures are.
cd "$(dirname "$0")/.." || exit 1
cat <<'TEXT'
make demo runs two things:
  1. commands/tour.gsc: parameters, units, two refusals, a session file (a second);
  2. commands/paper.gsc, the paper's whole study: six 10 s simulations (three
     at 1240 rpm, three run-ups) and 23 pictures.  Each simulation is the
     default run ('run' with the default session), so the study takes about
     seven to ten times as long as one default run on this machine; the
     progress line below says how fast this machine is.
TEXT
mkdir -p plots
echo "== gearscope $(./gearscope --version | cut -d' ' -f2): commands/tour.gsc"
# the tour shows two refusals, so it ends with status 1: anything else is a failure
./gearscope commands/tour.gsc > plots/tour.log 2>&1
status=$?
cat plots/tour.log
if [ $status -ne 1 ] || [ "$(grep -c '^gearscope: commands/tour.gsc:[0-9]*: ' plots/tour.log)" -ne 2 ]; then
    echo "tools/demo.sh: the tour failed otherwise than by its two refusals" >&2
    exit 1
fi
echo "== the paper's study: gearscope commands/paper.gsc"
log=plots/paper-study.log
start=$(date +%s)
# results to the log; the progress (on a terminal) and any error stay in view
./gearscope commands/paper.gsc > "$log" || { tail -5 "$log"; exit 1; }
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
