#!/usr/bin/python3
"""make_dsp_refs.py - the scipy/numpy references of tests/unit/test_dsp.c.

Run from the repository's top with the system Python (it has scipy):
    /usr/bin/python3 tests/ref/make_dsp_refs.py
Written with scipy 1.10.1 and numpy 1.24.2.  Every input is regenerated
here and in the C test from the same 64-bit LCG (Knuth's MMIX constants,
as test_analysis.c), so only the outputs are stored:

  filters.csv     n = 600 rows, one column per case, the input
                  x = noise + 0.5 + 1e-3 i (an offset and a ramp, which the
                  odd padding must carry), fs = 10 kHz:
                  sosfiltfilt(butter(N, Wn, btype, fs=fs, output='sos'), x)
                  for (4, 1000, low) (3, 500, high) (4, 1000:3000, band)
                  (5, 200:400, band) (1, 2500, low) (2, 4000, high)
  hilbert600.csv, hilbert601.csv
                  imag(scipy.signal.hilbert(noise)) for an even and an odd n
  cepstrum.csv    n = 600: real(ifft(log|fft(noise)|)), the first 301
  kurtogram.csv   a direct numpy translation of Antoni's K_wpQ (12-2014):
                  fir1 as firwin (Hamming, unit DC gain), filter as
                  lfilter, the mean removed first (Fast_kurtogram.m), on the impulse train of kurt_signal() (n = 4096,
                  fs = 1, nlevel = 4): the 8 x 48 matrix, negatives zeroed
"""
import numpy as np
import scipy.signal as sig

OUT = "tests/ref/dsp/"
M64 = (1 << 64) - 1


def lcg_noise(n, seed):
    s, out = seed, np.empty(n)
    for i in range(n):
        s = (s * 6364136223846793005 + 1442695040888963407) & M64
        out[i] = (s >> 11) / 4503599627370496.0 - 1.0
    return out


def save(name, cols, header):
    """rows of comma-separated values; a vector is written as one column"""
    cols = np.asarray(cols)
    if cols.ndim == 1:
        cols = cols[:, None]
    with open(OUT + name, "w") as f:
        f.write("# " + header + "\n")
        for row in cols:
            f.write(",".join("%.17g" % v for v in np.atleast_1d(row)) + "\n")


def kurt2(x):
    if np.all(x == 0):
        return 0.0
    x = x - np.mean(x)
    e = np.mean(np.abs(x) ** 2)
    if e == 0:
        return 0.0
    k = np.mean(np.abs(x) ** 4) / e ** 2
    return k - 3 if np.isrealobj(x) else k - 2


def kwpq(x, nlevel):
    """Antoni's K_wpQ, structure kept (rows 0,1,1.6,..,nlevel; 3 2^nlevel columns)."""
    N = 16
    h = sig.firwin(N + 1, 0.4, window="hamming") * np.exp(2j * np.pi * np.arange(N + 1) * 0.125)
    n = np.arange(2, N + 2)
    g = h[np.mod(1 - n, N)] * (-1.0) ** (1 - n)
    N3 = 24
    h1 = sig.firwin(N3 + 1, 0.4 * 2 / 3, window="hamming") * np.exp(2j * np.pi * np.arange(N3 + 1) * 0.25 / 3)
    h2 = h1 * np.exp(2j * np.pi * np.arange(N3 + 1) / 6)
    h3 = h1 * np.exp(2j * np.pi * np.arange(N3 + 1) / 3)
    Lh, Lg = len(h), len(g)

    def dbfb(x):
        a = sig.lfilter(h, 1, x)[1::2]
        d = sig.lfilter(g, 1, x)[1::2]
        return a, d

    def tbfb(x):
        return [sig.lfilter(hh, 1, x)[2::3] for hh in (h1, h2, h3)]

    def local(x, level):
        a, d = dbfb(x)
        d = d * (-1.0) ** np.arange(1, len(a) + 1)
        K1, K2 = kurt2(a[Lh - 1:]), kurt2(d[Lg - 1:])
        if level > 2:
            A, D = tbfb(a), tbfb(d)
            KQ1 = [kurt2(v[Lh - 1:]) for v in A] + [kurt2(v[Lh - 1:]) for v in D]
        else:
            KQ1 = [0.0] * 6
        if level == 1:
            K = np.array([[K1] * 3 + [K2] * 3])
            KQ = np.array([KQ1])
        if level > 1:
            Ka, KaQ = local(a, level - 1)
            Kd, KdQ = local(d, level - 1)
            K = np.vstack([np.hstack([np.full(Ka.shape[1], K1), np.full(Kd.shape[1], K2)]),
                           np.hstack([Ka, Kd])])
            Long = KaQ.shape[1] * 2 // 6
            row = np.concatenate([np.full(Long, v) for v in KQ1])
            KQ = np.vstack([row, np.hstack([KaQ, KdQ])])
        if level == nlevel:
            K = np.vstack([np.full(K.shape[1], kurt2(x)), K])
            T = tbfb(x)
            Long = KQ.shape[1] // 3
            row = np.concatenate([np.full(Long, kurt2(v[Lh - 1:])) for v in T])
            KQ = np.vstack([row, KQ[:-2, :]])
        return K, KQ

    x = x - np.mean(x)          # Fast_kurtogram.m removes the mean first
    KD, KQ = local(x, nlevel)
    K = np.zeros((2 * nlevel, 3 * 2 ** nlevel))
    K[0] = KD[0]
    for i in range(1, nlevel):
        K[2 * i - 1] = KD[i]
        K[2 * i] = KQ[i - 1]
    K[2 * nlevel - 1] = KD[nlevel]
    return K * (K > 0)


def kurt_signal():
    """An impulse train in noise, as test_dsp.c's kurt_signal(): a decaying
    resonance at 0.3 (cycles/sample) every 256 samples, plus 0.5 noise."""
    n = 4096
    x = 0.5 * lcg_noise(n, 7)
    for start in range(100, n, 256):
        t = np.arange(0, min(200, n - start))
        x[start:start + len(t)] += np.exp(-t / 12.0) * np.sin(2 * np.pi * 0.3 * t)
    return x


def main():
    fs, n = 10000.0, 600
    x = lcg_noise(n, 1) + 0.5 + 1e-3 * np.arange(n)
    cases = [(4, 1000, "low"), (3, 500, "high"), (4, [1000, 3000], "bandpass"),
             (5, [200, 400], "bandpass"), (1, 2500, "low"), (2, 4000, "high")]
    cols = [sig.sosfiltfilt(sig.butter(N, w, btype=b, fs=fs, output="sos"), x) for N, w, b in cases]
    save("filters.csv", np.array(cols).T, "sosfiltfilt outputs, one column per case (see make_dsp_refs.py)")
    for m in (600, 601):
        save("hilbert%d.csv" % m, np.imag(sig.hilbert(lcg_noise(m, 2))), "imag(hilbert(noise)), n = %d" % m)
    y = lcg_noise(600, 3)
    c = np.real(np.fft.ifft(np.log(np.abs(np.fft.fft(y)))))
    save("cepstrum.csv", c[:301], "real cepstrum of noise, n = 600, first 301")
    save("kurtogram.csv", kwpq(kurt_signal(), 4), "Antoni's K_wpQ, 8 x 48, nlevel 4")


if __name__ == "__main__":
    main()
