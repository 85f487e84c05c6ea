#!/usr/bin/python3
"""compare_solver.py A.csv B.csv [skip_s [until_s [loss_until_s]]] - a solver's run (A) against a
reference run (B) of the same model, in the terms of issue 14: the rms of
the difference of ay1 and of dte1 relative to the reference's rms, and the
largest relative amplitude difference among the reference's five
strongest ay1 lines (Hann window, below 6 kHz; each line of A taken in the
same bin), over skip .. until; and the percentage of the samples out of
contact (F = 0) of each mesh in A and in B over skip .. loss_until (the
exports must hold ay1, dte1, F1, F2).  Prints one line:
`ay1 X dte1 Y lines Z loss A1 B1 A2 B2` (relative; the losses in %)."""
import sys
import numpy as np

from compare_peaks import load, peaks   # bench/ is on sys.path


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    skip = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
    until = float(sys.argv[4]) if len(sys.argv) > 4 else float('inf')
    loss_until = float(sys.argv[5]) if len(sys.argv) > 5 else until
    out = []
    for col in ('ay1', 'dte1'):
        ta, a = load(sys.argv[1], col)
        tb, b = load(sys.argv[2], col)
        if len(ta) != len(tb) or np.max(np.abs(ta - tb)) > 1e-9:
            sys.exit("the two runs are not sampled at the same instants")
        k = (tb >= skip) & (tb <= until)
        out.append(np.sqrt(np.mean((a[k] - b[k]) ** 2)) / np.sqrt(np.mean(b[k] ** 2)))
    ta, a = load(sys.argv[1], 'ay1')
    tb, b = load(sys.argv[2], 'ay1')
    ta, a, tb, b = ta[ta <= until], a[ta <= until], tb[tb <= until], b[tb <= until]
    pb, df = peaks(tb, b, skip, 6000, 5)
    pa, _ = peaks(ta, a, skip, 6000, 200)
    worst = 0.0
    for f, amp in pb:
        match = min(pa, key=lambda q: abs(q[0] - f))
        if abs(match[0] - f) > 2 * df:
            worst = float('inf')
        else:
            worst = max(worst, abs(match[1] / amp - 1))
    loss = []
    for col in ('F1', 'F2'):
        for path in sys.argv[1:3]:
            t, f = load(path, col)
            k = (t >= skip) & (t <= loss_until)
            loss.append(100 * np.mean(f[k] == 0))
    print(f"ay1 {out[0]:.3e} dte1 {out[1]:.3e} lines {worst:.3e} loss "
          f"{loss[0]:.2f} {loss[1]:.2f} {loss[2]:.2f} {loss[3]:.2f}")
    return 0


if __name__ == '__main__':
    sys.exit(main())
