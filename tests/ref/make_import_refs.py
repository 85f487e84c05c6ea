#!/usr/bin/python3
"""make_import_refs.py - reference values for tests/unit/test_import.c,
read by scipy (independent of matio, which gearscope uses).

For each CWRU record in ../shared/data/cwru: every variable's name, class,
shape and, for vectors, the first 16 and last 4 samples at full precision
(repr), and the scalars' values.  Run from the repository root:
    /usr/bin/python3 tests/ref/make_import_refs.py"""
import os
import scipy.io

DATA = os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data", "cwru")
OUT = os.path.join(os.path.dirname(__file__), "import")

for rec in ("IR007_0", "normal_0"):
    m = scipy.io.loadmat(os.path.join(DATA, rec + ".mat"))
    with open(os.path.join(OUT, rec + ".txt"), "w") as f:
        f.write("# scipy %s scipy.io.loadmat of cwru/%s.mat: name n first16 last4 (or name scalar value)\n"
                % (scipy.__version__, rec))
        for name in sorted(k for k in m if not k.startswith("__")):
            v = m[name].ravel()
            if v.size == 1:
                f.write("%s scalar %r\n" % (name, float(v[0])))
            else:
                f.write("%s %d %s %s\n" % (name, v.size, " ".join(repr(float(x)) for x in v[:16]),
                                           " ".join(repr(float(x)) for x in v[-4:])))
