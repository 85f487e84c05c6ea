#!/usr/bin/python3
"""bench_analysis_scipy.py DIR - the scipy side of bench/bench_analysis.sh.

Reads the signal that build/bench_analysis wrote into DIR (signal.f64: x
then rpm, raw float64 little-endian; c.txt: the settings and gearscope's
timings), computes the same four analyses with numpy/scipy, vectorised, as
a scipy user would write them, times them (time.perf_counter; the first
call apart, then the median of repeated calls), checks them against
gearscope's results (c_*.f64) and prints the side-by-side table.

Exit status 1 when a cross-check fails: a benchmark that computed something
else must not report a speed.  Missed speed targets are reported, not
failed (as bench_run.sh does).

Threads: gearscope runs on the threads c.txt records ("threads":
OMP_NUM_THREADS, else one per CPU) and, when that is more than one, once
more on one thread (DIR/t1, written by bench_analysis.sh): the table shows
both, and the one-thread results must equal the others bit for bit (the
module splits no sum between threads).
scipy runs on one thread: scipy.fft's workers default to 1 and nothing here
asks for more; the table prints the workers and the threads this process
has at the end (/proc/self/task), so that the comparison says what it is.

The same work on both sides:
  spectrum  scipy.signal.welch, hann, nperseg 8192, noverlap 4096,
            detrend 'constant', scaling 'spectrum', then gearscope's peak
            scale sqrt(2 P) (sqrt(P) at DC and Nyquist)
  stft      scipy.signal.stft, hann, nperseg 1024, noverlap 768, detrend
            'constant', boundary=None, padded=False, then the peak scale
            2 |Z| (|Z| at DC and Nyquist)
  rpmmap    the same STFT, and the rpm at each frame's centre sample
  ordermap  the shaft angle by scipy.integrate.cumulative_trapezoid of
            rpm/60; gearscope's angle rate (2 ceil(fs/2 / (min rpm/60))
            samples per revolution); the instants of constant angle
            increments by np.interp (angle -> time); x there by
            scipy.interpolate.CubicSpline (gearscope: a 20-tap Kaiser sinc),
            the rpm by np.interp; gearscope's low-pass (firwin with the
            design of src/analysis.c: FIR_HALF D taps each side, Kaiser beta
            FIR_BETA, cut at the new Nyquist) and decimation by D in one
            scipy.signal.upfirdn; the STFT as above, the rpm at each frame's
            centre.  When analysis.c's filter changes, change FIR_* here:
            the cross-check of the order-30 ridge values fails otherwise.
"""
import os
import statistics
import sys
import time

import numpy as np
import scipy
from scipy import integrate, interpolate, signal

MIN_REPS, MAX_REPS, BUDGET_S = 7, 101, 1.0
# order_resample's decimation filter, as src/analysis.c designs it
FIR_HALF, FIR_BETA = 12, 8.0


def read_c(d):
    c = {}
    with open(os.path.join(d, "c.txt")) as f:
        for line in f:
            k, v = line.split()
            c[k] = float(v)
    return c


def f64(d, name):
    return np.fromfile(os.path.join(d, name), dtype="<f8")


def peak_scale_power(p):
    """Welch's one-sided power (already doubled inside) to gearscope's peak."""
    v = np.sqrt(2 * p)
    v[0] = np.sqrt(p[0])
    v[-1] = np.sqrt(p[-1])       # nperseg even: the last bin is Nyquist
    return v


def peak_scale_stft(z):
    """scipy's stft (X / sum w) to gearscope's peak, frames along axis 0."""
    v = 2 * np.abs(z.T)
    v[:, 0] *= 0.5
    v[:, -1] *= 0.5
    return v


def spectrum(x, fs, nfft, ov):
    _, p = signal.welch(x, fs, window="hann", nperseg=nfft, noverlap=ov, detrend="constant",
                        scaling="spectrum", average="mean")
    return peak_scale_power(p)


def stft(x, fs, nfft, ov):
    _, t, z = signal.stft(x, fs, window="hann", nperseg=nfft, noverlap=ov, detrend="constant",
                          boundary=None, padded=False)
    return t, peak_scale_stft(z)


def rpmmap(x, rpm, fs, nfft, ov):
    _, v = stft(x, fs, nfft, ov)
    centres = np.arange(v.shape[0]) * (nfft - ov) + nfft // 2
    return rpm[centres], v


def order_resample(x, rpm, fs, max_order, interp="cubic"):
    n = x.size
    t = np.arange(n) / fs
    rev = integrate.cumulative_trapezoid(rpm / 60, dx=1 / fs, initial=0)
    spr = 2 * np.ceil(0.5 * fs / (rpm.min() / 60))
    m = int(np.floor(rev[-1] * spr)) + 1
    ta = np.interp(np.arange(m) / spr, rev, t)
    if interp == "cubic":
        xa = interpolate.CubicSpline(t, x)(ta)
    else:
        xa = np.interp(ta, t, x)
    ra = np.interp(ta, t, rpm)
    D = int(np.floor(spr / (2.56 * max_order)))
    if D >= 2:
        half = FIR_HALF * D
        h = signal.firwin(2 * half + 1, 1 / D, window=("kaiser", FIR_BETA))
        md = (m - 1) // D + 1
        # upfirdn's output i is centred on padded sample i D - half, which
        # is xa[i D - 2 half]: output j on xa[j D] is i = j + 2 half / D
        xa = signal.upfirdn(h, np.pad(xa, half, mode="edge"), down=D)[2 * FIR_HALF:2 * FIR_HALF + md]
        ra = ra[::D]
        spr /= D
    return xa, ra, spr


def ordermap(x, rpm, fs, max_order, nfft, ov, interp="cubic"):
    xa, ra, spr = order_resample(x, rpm, fs, max_order, interp)
    _, v = stft(xa, spr, nfft, ov)
    centres = np.arange(v.shape[0]) * (nfft - ov) + nfft // 2
    return ra[centres], np.arange(nfft // 2 + 1) * spr / nfft, v, xa.size, spr


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    first = time.perf_counter() - t0
    dts = []
    while len(dts) < MAX_REPS and (len(dts) < MIN_REPS or sum(dts) < BUDGET_S):
        t0 = time.perf_counter()
        fn()
        dts.append(time.perf_counter() - t0)
    return out, first * 1e3, statistics.median(dts) * 1e3, len(dts)


def ridge(v, y, lo, hi):
    """Per frame, the order of the strongest bin within lo..hi orders,
    refined by the parabola through the log values around it."""
    j0 = np.searchsorted(y, lo)
    j1 = np.searchsorted(y, hi)
    k = np.argmax(v[:, j0:j1], axis=1) + j0
    r = np.arange(v.shape[0])
    a, b, c = (np.log(v[r, k - 1]), np.log(v[r, k]), np.log(v[r, k + 1]))
    den = a - 2 * b + c
    d = np.where(den < 0, 0.5 * (a - c) / np.where(den < 0, den, -1), 0)
    return (k + d) * (y[1] - y[0])


def main():
    d = sys.argv[1]
    c = read_c(d)
    n, fs = int(c["n"]), c["fs"]
    both = f64(d, "signal.f64")
    assert both.size == 2 * n, "signal.f64 holds %d values, expected %d" % (both.size, 2 * n)
    x, rpm = both[:n], both[n:]
    wn = int(c["welch_nfft"])
    wov = int(round(c["welch_overlap"] * wn))
    fnfft = int(c["frames_nfft"])
    fov = int(round(c["frames_overlap"] * fnfft))
    mo = c["max_order"]

    sp, sp_first, sp_med, sp_reps = timed(lambda: spectrum(x, fs, wn, wov))
    (_, st), st_first, st_med, st_reps = timed(lambda: stft(x, fs, fnfft, fov))
    (rx, rv), rm_first, rm_med, rm_reps = timed(lambda: rpmmap(x, rpm, fs, fnfft, fov))
    om, om_first, om_med, om_reps = timed(lambda: ordermap(x, rpm, fs, mo, fnfft, fov))
    _, _, res_med, _ = timed(lambda: order_resample(x, rpm, fs, mo))
    _, _, lin_med, _ = timed(lambda: ordermap(x, rpm, fs, mo, fnfft, fov, "linear"))
    ox, oy, ov, on, ospr = om

    print("scipy %s, numpy %s (%s; median of repeated calls, first call apart):"
          % (scipy.__version__, np.__version__, sys.executable))
    for name, first, med, reps in (("spectrum", sp_first, sp_med, sp_reps),
                                   ("stft", st_first, st_med, st_reps),
                                   ("rpmmap", rm_first, rm_med, rm_reps),
                                   ("ordermap", om_first, om_med, om_reps)):
        print("  %-9s %8.3f ms (first call %.3f ms, %d reps)" % (name, med, first, reps))
    print("            of which the resampling (angle, CubicSpline, firwin + upfirdn) %.3f ms"
          % res_med)

    # ---- cross-checks: the same thing computed on both sides -------------
    ok = True

    def check(what, good, detail):
        nonlocal ok
        ok = ok and good
        print("  %-4s %-9s %s" % ("ok" if good else "FAIL", what, detail))

    print("cross-check (gearscope vs scipy):")
    csp = f64(d, "c_spectrum.f64")
    if csp.size != sp.size:
        check("spectrum", False, "bins %d vs %d" % (csp.size, sp.size))
    else:
        rel = np.max(np.abs(csp - sp)) / np.max(sp)
        check("spectrum", rel < 1e-9 and np.argmax(csp) == np.argmax(sp),
              "max %.6g at bin %d vs %.6g at bin %d; max |diff| / max %.1e"
              % (csp.max(), np.argmax(csp), sp.max(), np.argmax(sp), rel))
    for what, cfile, nx, ref in (("stft", "c_stft.f64", "stft_nx", st),
                                 ("rpmmap", "c_rpmmap.f64", "rpmmap_nx", rv)):
        cv = f64(d, cfile)
        if cv.size != ref.size or int(c[nx]) != ref.shape[0]:
            check(what, False, "%d values (%d frames) vs %d (%d frames)"
                  % (cv.size, int(c[nx]), ref.size, ref.shape[0]))
            continue
        cv = cv.reshape(ref.shape)
        ci, si = np.unravel_index(np.argmax(cv), cv.shape), np.unravel_index(np.argmax(ref), ref.shape)
        rel = np.max(np.abs(cv - ref)) / np.max(ref)
        extra = ""
        good = rel < 1e-9 and ci == si
        if what == "rpmmap":
            cx = f64(d, "c_rpmmap_x.f64")
            dx = np.max(np.abs(cx - rx))
            good = good and dx < 1e-9
            extra = "; rpm axis %.2f .. %.2f, max |diff| %.1e rpm" % (cx[0], cx[-1], dx)
        check(what, good, "max %.6g at frame %d bin %d vs %.6g at frame %d bin %d; "
              "max |diff| / max %.1e%s" % (cv[ci], ci[0], ci[1], ref[si], si[0], si[1], rel, extra))
    cx, cy = f64(d, "c_ordermap_x.f64"), f64(d, "c_ordermap_y.f64")
    cv = f64(d, "c_ordermap.f64").reshape(cx.size, cy.size)
    nx = min(cx.size, ox.size)
    good = (abs(cx.size - ox.size) <= 1 and cy.size == oy.size and abs(c["order_spr"] - ospr) < 1e-9
            and np.max(np.abs(cy - oy)) < 1e-9)
    print("       ordermap  %d x %d (C) vs %d x %d (scipy); %d vs %d angle samples, %.6g per rev"
          % (cx.size, cy.size, ox.size, oy.size, int(c["order_n"]), on, ospr))
    if good:
        drpm = np.max(np.abs(cx[:nx] - ox[:nx]))
        # the three ridges, each located per frame; interpolation differs
        # (Kaiser sinc vs cubic spline), so locations, not values
        parts = []
        for order in (1, 30, 60):
            rc = ridge(cv[:nx], cy, order - 0.7, order + 0.7)
            rs = ridge(ov[:nx], oy, order - 0.7, order + 0.7)
            dev = np.max(np.abs(rc - rs))
            good = good and dev < 0.02 and abs(np.median(rc) - order) < 0.05
            parts.append("order %d at %.4f vs %.4f (max |diff| %.1e)"
                         % (order, np.median(rc), np.median(rs), dev))
        k30 = np.argmin(np.abs(cy - 30))
        amp = np.median(np.abs(cv[:nx, k30] / ov[:nx, k30] - 1))
        # the two interpolations agree to ~1e-3 well inside the band; a
        # different decimation filter shows here first
        good = good and drpm < 0.5 and amp < 3e-3
        check("ordermap", good, "ridges per frame (median over %d frames): %s; rpm axis "
              "%.1f .. %.1f, max |diff| %.2g rpm; order-30 bin values differ by %.1e (median, "
              "relative)" % (nx, "; ".join(parts), cx[0], cx[nx - 1], drpm, amp))
    else:
        check("ordermap", False, "the axes differ")

    # the same results on one thread, bit for bit
    d1 = os.path.join(d, "t1")
    c1 = read_c(d1) if os.path.isdir(d1) else None
    nthr = int(c.get("threads", 1))
    if c1 is not None:
        names = ("c_spectrum.f64", "c_stft.f64", "c_rpmmap_x.f64", "c_rpmmap.f64",
                 "c_ordermap_x.f64", "c_ordermap_y.f64", "c_ordermap.f64")
        same = [np.array_equal(f64(d, k), f64(d1, k)) for k in names]
        check("threads", all(same), "gearscope on %d threads and on 1: %d of %d result arrays identical "
              "bit for bit%s" % (nthr, sum(same), len(same),
                                 "" if all(same) else " (differ: %s)"
                                 % ", ".join(k for k, o in zip(names, same) if not o)))

    # ---- the table --------------------------------------------------------
    try:
        sthr = len(os.listdir("/proc/self/task"))
    except OSError:
        sthr = -1
    workers = scipy.fft.get_workers()
    keys = ("spectrum", "stft", "rpmmap", "ordermap")
    rows = (("spectrum (Welch, nfft %d, 50 %%)" % wn, "spectrum", sp_med),
            ("STFT (nfft %d, 75 %%)" % fnfft, "stft", st_med),
            ("RPM map (time, nfft %d, 75 %%)" % fnfft, "rpmmap", rm_med),
            ("order map (resample + map)", "ordermap", om_med))
    one = c1 if c1 is not None else (c if nthr == 1 else None)
    print("median ms per call (first call excluded; gearscope %s reps%s, scipy as above):"
          % ("/".join(str(int(c[k + "_reps"])) for k in keys),
             "" if c1 is None else ", on 1 thread " + "/".join(str(int(c1[k + "_reps"])) for k in keys)))
    print("  threads: gearscope %d (OMP_NUM_THREADS, else one per CPU; %d in its process); scipy 1, single-threaded "
          "(scipy.fft workers %d; %d in its process)" % (nthr, int(c.get("threads_seen", -1)), workers, sthr))
    print("  %-34s %12s %10s %10s %8s %9s  %s" % ("analysis", "gs %d thr" % nthr, "gs 1 thr", "scipy",
                                                "ratio", "1-thr", "target >= 3x"))
    verdicts = []
    for name, key, pm in rows:
        cm = c[key + "_median_ms"]
        r = pm / cm
        c1m = one[key + "_median_ms"] if one is not None else float("nan")
        verdicts.append((name.split(" (")[0], r >= 3))
        print("  %-34s %12.3f %10.3f %10.3f %7.1fx %8.1fx  %s"
              % (name, cm, c1m, pm, r, pm / c1m, "met" if r >= 3 else "MISSED"))
    print("  %-34s %12.3f %10s %10.3f %7.1fx %9s  (reference only: scipy with linear np.interp)"
          % ("order map, scipy linear interp", c["ordermap_median_ms"], "", lin_med,
             lin_med / c["ordermap_median_ms"], ""))
    r1 = one["resample_median_ms"] if one is not None else float("nan")
    print("  %-34s %12.3f %10.3f %10.3f %7.1fx %8.1fx  (part of the order map)"
          % ("  of which the resampling", c["resample_median_ms"], r1, res_med,
             res_med / c["resample_median_ms"], res_med / r1))
    met = all(v for _, v in verdicts)
    s_ok = c["stft_median_ms"] < 20
    print("target (gearscope on %d thread%s vs scipy on 1): %s; every analysis >= 3x faster than scipy: %s; "
          "STFT under 20 ms: %s (%.3f ms)"
          % (nthr, "" if nthr == 1 else "s", ", ".join("%s %s" % (n, "met" if v else "MISSED") for n, v in verdicts),
             "met" if met else "MISSED", "met" if s_ok else "MISSED", c["stft_median_ms"]))
    if not ok:
        print("cross-check FAILED: the timings above do not compare the same computation")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
