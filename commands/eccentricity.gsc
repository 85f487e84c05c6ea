# eccentricity.gsc - the spectrum of ay1 and its labelled peaks at one
# eccentricity: gearscope commands/eccentricity.gsc 50um
# ($1 is the eccentricity, with its unit; the run is the default session's
# 10 s at 1240 rpm, the first 0.5 s left out as the start transient)
set ecc $1
run settle=0.5s
spectrum
peaks n=10
