#!/bin/sh
# make gallery: run the paper's study (commands/paper.gsc) in a scratch
# directory, its pictures at 900x600 to keep the repository small, and copy
# the README's curated figures into docs/img/.
cd "$(dirname "$0")/.." || exit 1
root=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed 's/^plot .*/& size=900x600/' commands/paper.gsc > "$tmp/gallery.gsc"
( cd "$tmp" && "$root/gearscope" gallery.gsc > study.log 2>&1 ) || {
    tail -5 "$tmp/study.log"; exit 1; }
mkdir -p docs/img
for f in stiffness campbell ecc0-spectrum ecc100-spectrum ecc100-time ecc100-stft ecc100-waterfall \
         ecc100-rpmmap ecc100-ordermap; do
    cp "$tmp/plots/paper-$f.png" "docs/img/$f.png" || exit 1
done
# the measured records (commands/measured.gsc), from a checkout-like
# scratch directory: the records at ../shared/data
shared="$(dirname "$root")/shared"
if [ -d "$shared/data" ]; then
    mkdir -p "$tmp/m/work/commands"
    ln -s "$shared" "$tmp/m/shared"
    sed 's/^plot .*/& size=900x600/' commands/measured.gsc > "$tmp/m/work/commands/measured.gsc"
    ( cd "$tmp/m/work" && "$root/gearscope" commands/measured.gsc > measured.log 2>&1 ) || {
        tail -5 "$tmp/m/work/measured.log"; exit 1; }
    cp "$tmp/m/work/plots/ir-envelope.png" docs/img/cwru-envelope.png &&
    cp "$tmp/m/work/plots/ir+normal-envelope.png" docs/img/cwru-envelopes.png &&
    cp "$tmp/m/work/plots/healthy+broken-spectrum.png" docs/img/spectraquest-spectra.png || exit 1
else
    echo "gallery: no $shared/data: the measured records' figures are left as they are" >&2
fi
echo "gallery: $(ls docs/img/*.png | wc -l) figures in docs/img/ ($(du -sh docs/img | cut -f1))"
