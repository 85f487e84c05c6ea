#!/usr/bin/python3
"""make_analysis_refs.py - reference arrays from scipy for tests/unit/test_analysis.c.

Regenerate (from the top of the repository; Debian's python, which has
numpy 1.24 and scipy 1.10, not a python3 that may come first on PATH):

    /usr/bin/python3 tests/ref/make_analysis_refs.py

It rewrites the files of tests/ref/analysis/ (each starts with '#' comment
lines saying what it holds; numbers are separated by commas):

  signal.csv   the test signal: N = 2048 samples at FS = 2000 Hz, one
               integer k per line, the sample being exactly k / 2^14 (a
               16-bit ADC word, so the C test reads the very same doubles
               without any decimal rounding).  Before quantisation it is a
               DC offset, four sines (123.4, 317, 640.7 and 999 Hz, the
               last one near Nyquist) and Gaussian pseudo-noise from
               numpy's legacy RandomState(20240611) (a fixed generator).
  windows.csv  scipy.signal.get_window(name, 16) (periodic, fftbins=True)
               for hann, hamming, blackman, flattop, boxcar: one row per
               sample index, one column per window.
  welch.csv    scipy.signal.welch(x, fs=FS, window=W, nperseg=256,
               noverlap=128, detrend='constant', scaling=S) with
               return_onesided and average='mean' (the defaults): columns
               freq, hann/spectrum, hann/density, flattop/spectrum,
               flattop/density; 129 rows.
  welch_odd.csv  the same with nperseg=255, noverlap=127, window hann
               (an odd segment: no Nyquist bin): freq, spectrum, density.
  stft.csv     scipy.signal.stft(x, fs=FS, window='hann', nperseg=256,
               noverlap=192, detrend=False, boundary=None, padded=False)
               (scaling 'spectrum', the default: Zxx = FFT(x w) / sum w):
               one row per frame, first the frame time t, then |Zxx| for the
               129 frequencies 0, FS/256, ... FS/2.

What the C side compares (and the relations it uses) is written in
tests/unit/test_analysis.c: power = welch 'spectrum', psd = welch 'density',
STFT peak value = 2 |Zxx| (|Zxx| at DC and Nyquist).
"""
import os
import sys

import numpy as np
import scipy
import scipy.signal as ss

FS = 2000.0
N = 2048
Q = 2.0 ** 14           # quantisation: sample = k / Q exactly
HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "analysis")


def header(f, lines):
    f.write("# written by tests/ref/make_analysis_refs.py (numpy %s, scipy %s)\n"
            % (np.__version__, scipy.__version__))
    for line in lines:
        f.write("# " + line + "\n")


def row(f, values, fmt="%.15e"):
    f.write(",".join(fmt % v for v in values) + "\n")


def main():
    os.makedirs(HERE, exist_ok=True)
    t = np.arange(N) / FS
    rng = np.random.RandomState(20240611)
    s = (0.3 + 1.0 * np.sin(2 * np.pi * 123.4 * t + 0.3)
         + 0.25 * np.sin(2 * np.pi * 317.0 * t)
         + 0.05 * np.cos(2 * np.pi * 640.7 * t)
         + 0.01 * np.sin(2 * np.pi * 999.0 * t + 1.0)
         + 0.05 * rng.standard_normal(N))
    k = np.round(s * Q).astype(np.int64)
    x = k / Q               # exact: |k| < 2^53
    with open(os.path.join(HERE, "signal.csv"), "w") as f:
        header(f, ["test signal: %d samples at %g Hz; sample i is k_i / %d exactly" % (N, FS, int(Q)),
                   "one k_i per line"])
        for v in k:
            f.write("%d\n" % v)

    names = ["hann", "hamming", "blackman", "flattop", "boxcar"]
    with open(os.path.join(HERE, "windows.csv"), "w") as f:
        header(f, ["scipy.signal.get_window(name, 16), periodic; columns: " + ", ".join(names)])
        ws = [ss.get_window(nm, 16) for nm in names]
        for i in range(16):
            row(f, [w[i] for w in ws], "%.17g")

    cols, names_w = [], []
    for win in ["hann", "flattop"]:
        for scaling in ["spectrum", "density"]:
            fr, p = ss.welch(x, fs=FS, window=win, nperseg=256, noverlap=128,
                             detrend="constant", scaling=scaling)
            cols.append(p)
            names_w.append(win + "/" + scaling)
    with open(os.path.join(HERE, "welch.csv"), "w") as f:
        header(f, ["scipy.signal.welch(x, fs=%g, window=W, nperseg=256, noverlap=128, "
                   "detrend='constant', scaling=S)" % FS,
                   "columns: freq, " + ", ".join(names_w)])
        for i in range(len(fr)):
            row(f, [fr[i]] + [c[i] for c in cols])

    cols = []
    for scaling in ["spectrum", "density"]:
        fr, p = ss.welch(x, fs=FS, window="hann", nperseg=255, noverlap=127,
                         detrend="constant", scaling=scaling)
        cols.append(p)
    with open(os.path.join(HERE, "welch_odd.csv"), "w") as f:
        header(f, ["scipy.signal.welch(x, fs=%g, window='hann', nperseg=255, noverlap=127, "
                   "detrend='constant', scaling=S)" % FS,
                   "columns: freq, hann/spectrum, hann/density"])
        for i in range(len(fr)):
            row(f, [fr[i]] + [c[i] for c in cols])

    fr, tt, Z = ss.stft(x, fs=FS, window="hann", nperseg=256, noverlap=192,
                        detrend=False, boundary=None, padded=False)
    with open(os.path.join(HERE, "stft.csv"), "w") as f:
        header(f, ["scipy.signal.stft(x, fs=%g, window='hann', nperseg=256, noverlap=192, "
                   "detrend=False, boundary=None, padded=False)" % FS,
                   "%d frames x %d frequencies (0 .. fs/2 step fs/256); "
                   "each row: t, |Zxx[0, frame]|, ..., |Zxx[128, frame]|" % (len(tt), len(fr))])
        A = np.abs(Z)
        for j in range(len(tt)):
            row(f, [tt[j]] + list(A[:, j]), "%.13e")
    return 0


if __name__ == "__main__":
    sys.exit(main())
