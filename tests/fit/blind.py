#!/usr/bin/env python3
"""blind.py IN.csv OUT.csv GAIN SNR_DB SEED - a blind record for tests/fit.exp.

Reads a CSV that `export signals signals=ay1` wrote (comment lines, a
header, then t and ay1), adds white Gaussian noise whose rms is the
signal's rms over 10^(SNR/20) (random.Random(SEED).gauss: the same
record on every run), scales signal and noise by GAIN (the sensor's unknown
gain), and writes it in the same form.  Nothing of the eccentricity it
was made at is written."""
import math
import random
import sys


def main():
    src, dst, gain, snr, seed = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
    comments, header, rows = [], None, []
    with open(src) as f:
        for line in f:
            if line.startswith("#"):
                if line.startswith("# fs") or line.startswith("# gearscope"):
                    comments.append(line)
            elif header is None:
                header = line
            elif line.strip():
                rows.append([float(v) for v in line.split(",")])
    rms = math.sqrt(sum(r[1] * r[1] for r in rows) / len(rows))
    sd = rms / 10 ** (snr / 20)
    rng = random.Random(seed)
    for r in rows:
        r[1] = gain * (r[1] + sd * rng.gauss(0, 1))
    with open(dst, "w") as f:
        f.writelines(comments)
        f.write(header)
        for t, v in rows:
            f.write("%.9g,%.9g\n" % (t, v))


if __name__ == "__main__":
    main()
