#!/usr/bin/python3
"""compare_rms.py A.csv B.csv COLUMN [skip_s] - the rms of the difference
of one column in two CSV files sampled at the same instants, relative to
the rms of B's: a waveform comparison, stricter than peaks.  Prints
`COLUMN: relative rms difference X`."""
import sys
import numpy as np

from compare_peaks import load   # the same CSV reader (bench/ is on sys.path)


def column(path, name, skip):
    t, x = load(path, name)
    return x[t >= skip]


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    skip = float(sys.argv[4]) if len(sys.argv) > 4 else 0.0
    a = column(sys.argv[1], sys.argv[3], skip)
    b = column(sys.argv[2], sys.argv[3], skip)
    if len(a) != len(b):
        sys.exit("compare_rms: %d samples against %d" % (len(a), len(b)))
    rel = np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b ** 2))
    print("%s: relative rms difference %.3e" % (sys.argv[3], rel))


main()
