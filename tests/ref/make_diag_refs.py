#!/usr/bin/python3
"""make_diag_refs.py - reference values for tests/unit/test_diag.c, by scipy.

Writes tests/ref/diag/pchip.csv: scipy.interpolate.PchipInterpolator (the
shape-preserving piecewise cubic of Fritsch & Carlson with scipy's
three-point end slopes) through six uneven points with a change of
monotonicity, evaluated inside; rows are "x,y" knots after a "# knots" line
and "at,value" after "# values".  tacho.c's pchip_eval must agree to
1e-14 (the same arithmetic in another order).

Run from the repository's top:  /usr/bin/python3 tests/ref/make_diag_refs.py
"""
import numpy as np
import scipy
from scipy.interpolate import PchipInterpolator

xs = [0, 1, 2, 3, 4.5, 5]
ys = [0, 1, 0.5, 2, 2.2, 2.0]
at = np.array([0.25, 0.5, 1.5, 2.2, 2.9, 3.7, 4.6, 4.99])
v = PchipInterpolator(xs, ys)(at)
with open("tests/ref/diag/pchip.csv", "w") as f:
    f.write("# scipy %s PchipInterpolator\n# knots\n" % scipy.__version__)
    for x, y in zip(xs, ys):
        f.write("%.17g,%.17g\n" % (x, y))
    f.write("# values\n")
    for a, y in zip(at, v):
        f.write("%.17g,%.17g\n" % (a, y))
