# paper.gsc - the paper's study in one script, on the default session
# (sessions/paper.gss): the mesh stiffness at 0, 50 and 100 um of
# eccentricity (Fig. 19); the modes and the Campbell diagram; then, for each
# eccentricity, a 10 s run at 1240 rpm with its time response, spectrum and
# labelled peaks, STFT and waterfall, and a 10 s run-up from 300 to 3000 rpm
# with its RPM-frequency map and order map.  Pictures and peak tables go to
# plots/.  Run it with: gearscope commands/paper.gsc  (make demo does)
set outdir plots
stiffness ecc=0,50,100um
# (the first picture has the default name, <outdir>/<session>-<kind>.png,
# which makes plots/; the others are named for their eccentricity)
plot stiffness ecc=0,50,100um
export stiffness ecc=0,50,100um file=plots/paper-stiffness.csv
modes
plot campbell rpm=0:3000rpm file=plots/paper-campbell.png

# --- eccentricity 0 um ------------------------------------------------------
set ecc 0um
run settle=0.5s
plot time signals=ay1,dte1 t0=1s t1=1.1s file=plots/paper-ecc0-time.png
spectrum
peaks n=12
export peaks file=plots/paper-ecc0-peaks.csv
plot spectrum f1=6kHz file=plots/paper-ecc0-spectrum.png
plot spectrum f1=6kHz db=on file=plots/paper-ecc0-spectrum-db.png
stft
plot stft file=plots/paper-ecc0-stft.png
waterfall slices=20
plot waterfall f1=6kHz file=plots/paper-ecc0-waterfall.png
run runup=300:3000rpm
rpmmap
plot rpmmap file=plots/paper-ecc0-rpmmap.png
ordermap orders=100
plot ordermap file=plots/paper-ecc0-ordermap.png

# --- eccentricity 50 um ------------------------------------------------------
set ecc 50um
run settle=0.5s
plot time signals=ay1,dte1 t0=1s t1=1.1s file=plots/paper-ecc50-time.png
spectrum
peaks n=12
export peaks file=plots/paper-ecc50-peaks.csv
plot spectrum f1=6kHz file=plots/paper-ecc50-spectrum.png
plot spectrum f1=6kHz db=on file=plots/paper-ecc50-spectrum-db.png
stft
plot stft file=plots/paper-ecc50-stft.png
waterfall slices=20
plot waterfall f1=6kHz file=plots/paper-ecc50-waterfall.png
run runup=300:3000rpm
rpmmap
plot rpmmap file=plots/paper-ecc50-rpmmap.png
ordermap orders=100
plot ordermap file=plots/paper-ecc50-ordermap.png

# --- eccentricity 100 um ------------------------------------------------------
set ecc 100um
run settle=0.5s
plot time signals=ay1,dte1 t0=1s t1=1.1s file=plots/paper-ecc100-time.png
spectrum
peaks n=12
export peaks file=plots/paper-ecc100-peaks.csv
plot spectrum f1=6kHz file=plots/paper-ecc100-spectrum.png
plot spectrum f1=6kHz db=on file=plots/paper-ecc100-spectrum-db.png
stft
plot stft file=plots/paper-ecc100-stft.png
waterfall slices=20
plot waterfall f1=6kHz file=plots/paper-ecc100-waterfall.png
run runup=300:3000rpm
rpmmap
plot rpmmap file=plots/paper-ecc100-rpmmap.png
ordermap orders=100
plot ordermap file=plots/paper-ecc100-ordermap.png

set ecc 0um
status
