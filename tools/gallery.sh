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
echo "gallery: $(ls docs/img/*.png | wc -l) figures in docs/img/ ($(du -sh docs/img | cut -f1))"
