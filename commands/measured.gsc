# measured.gsc - the measured records of ../shared/data diagnosed inside
# gearscope (README, "Measured data"): run it from the repository's root,
# beside which CI and the checkout keep shared/ (gearscope commands/measured.gsc).
# The pictures go to plots/, named after their sets (ir-envelope.png,
# ir+normal-envelope.png, healthy+broken-spectrum.png); the indicators to
# plots/measured-indicators.csv.
#
# CWRU bearing rig, no gears: the drive-end SKF 6205's factors (x shaft speed)
import file=../shared/data/cwru/IR007_0.mat fs=12kHz rpm=X105RPM unit=g bpfi=5.4152 bpfo=3.5848 bsf=4.7135 ftf=0.39828 as=ir
import file=../shared/data/cwru/normal_0.mat fs=48kHz rpm=X097RPM unit=g bpfi=5.4152 bpfo=3.5848 bsf=4.7135 ftf=0.39828 as=normal
# the inner-race record's envelope, band from the kurtogram; BPFI and its harmonics
envelope signal=ir.X105_DE_time
peaks n=6
plot envelope f1=1000Hz
# the healthy record beside it (each envelope computed as the first was), in dB
plot envelope signals=ir.X105_DE_time,normal.X097_DE_time f1=600Hz db=on
# SpectraQuest gearbox, healthy and broken tooth at 0 % load: no sampling
# rate, so the speed is the shaft period in samples (docs/analysis.md)
import file=../shared/data/spectraquest_gfd/h30hz0.csv spr=430.19 teeth=32,80,25,50 as=healthy
import file=../shared/data/spectraquest_gfd/b30hz0.csv spr=430.154 teeth=32,80,25,50 as=broken
spectrum signal=healthy.a3 nfft=8192
plot spectrum signals=healthy.a3,broken.a3 f1=0.35
# the condition indicators side by side (docs/analysis.md says which separate them)
indicators signal=healthy.a3,broken.a3,healthy.a4,broken.a4 file=plots/measured-indicators.csv
