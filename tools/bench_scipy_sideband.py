#!/usr/bin/env python3
"""Time the sideband-family search in numpy/scipy, for comparison with
`cargo bench --bench sideband`.

Workload (the same as benches/sideband.rs): 3 000 000 samples at fs = 51.2 kHz of
(1 + 0.3 cos 2π fc t + 0.1 cos 2π f_sf t)·cos 2π fm t + 0.5 cos 2π 2fm t + pseudo-noise, with the
`xiao2020` kinematics at 1000 r/min (sun input, ring fixed, Zs 28, Zp 20, Zr 71, 3 planets):
fc = f_sun·Zs/(Zs+Zr), fm = Zr·fc, families carrier fc, planet-pass 3fc, sun-shaft f_sun,
sun-fault 3fm/Zs, planet-fault fm/Zp (the ring-fault 3fm/Zr = 3fc and the shaft rates repeat
these and are left out, as in `families_for_stage`).

Work timed: Hann-windowed one-sided peak-amplitude spectrum (numpy rfft, 2/Σw), then for mesh
harmonics l = 1..3 the strongest bin within l·fm·(1 ± 0.005) and, for every family and
n = ±1..±6, the strongest bin within ±max(|n|·f·0.005, 1 bin) of the refined line; for each
line the median of the 100 bins each side (np.median), Hann peak interpolation, the χ²₂ p-value
(Šidák over the bins searched), and per family the Fisher score (scipy.stats.chi2.sf).

Also timed apart: the amplitude spectrum alone, and the search alone on a precomputed spectrum
(the acceptance's "sideband search on a 3 M-sample spectrum").

Usage: python3 tools/bench_scipy_sideband.py [--repeat 7]
"""
import argparse
import time

import numpy as np
import scipy
from scipy import signal, stats

N = 3_000_000
FS = 51_200.0
F_SUN = 1000.0 / 60.0
ZS, ZP, ZR, NP = 28, 20, 71, 3
FC = F_SUN * ZS / (ZS + ZR)
FM = ZR * FC
FAMILIES = [FC, NP * FC, F_SUN, NP * FM / ZS, FM / ZP]


def signal_(rng):
    t = np.arange(N) / FS
    fsf = NP * FM / ZS
    return ((1 + 0.3 * np.cos(2 * np.pi * FC * t) + 0.1 * np.cos(2 * np.pi * fsf * t))
            * np.cos(2 * np.pi * FM * t) + 0.5 * np.cos(2 * np.pi * 2 * FM * t)
            + rng.uniform(-0.5, 0.5, N))


def measure(a, res, f, tol, floor_bins=100):
    lo = int(np.ceil((f - tol) / res))
    hi = int(np.floor((f + tol) / res)) + 1
    if hi <= lo:
        lo = int(round(f / res))
        hi = lo + 1
    lo = max(lo, 1)
    if hi > len(a) - 1:
        return None
    w = a[lo:hi]
    k = lo + int(np.argmax(w))
    floor = np.concatenate((a[max(lo - floor_bins, 1):lo], a[hi:hi + floor_bins]))
    m = np.median(floor)
    # Hann closed-form interpolation: δ = (2α − 1)/(α + 1) towards the larger neighbour.
    left, right = a[k - 1], a[k + 1]
    side, nb = (1.0, right) if right >= left else (-1.0, left)
    al = nb / a[k]
    d = side * (2 * al - 1) / (al + 1)
    amp = a[k] * np.pi * d * (1 - d * d) / np.sin(np.pi * d) if d != 0 else a[k]
    ratio = a[k] / m
    p1 = 2.0 ** (-ratio * ratio)
    p = -np.expm1(len(w) * np.log1p(-p1))
    return (k + d) * res, amp, m, p


def pipeline(x, w):
    a = np.abs(np.fft.rfft(x * w)) * (2.0 / w.sum())
    return search(a, FS / len(x))


def search(a, res):
    """The family search alone, on a precomputed amplitude spectrum `a` (bin width `res`)."""
    out = []
    for l in (1, 2, 3):
        nom = l * FM
        r = measure(a, res, nom, max(nom * 0.005, res))
        fm = r[0] if r is not None and r[3] < 0.01 else nom
        sc = fm / nom
        for fam in FAMILIES:
            sp = fam * sc
            ps = []
            for n in (-6, -5, -4, -3, -2, -1, 1, 2, 3, 4, 5, 6):
                q = measure(a, res, fm + n * sp, max(abs(n) * sp * 0.005, res))
                if q is not None:
                    ps.append(q)
            x2 = -2 * np.sum(np.log(np.maximum([q[3] for q in ps], 1e-300)))
            out.append((l, fam, ps, stats.chi2.sf(x2, 2 * len(ps))))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    x = signal_(np.random.default_rng(0x5EED))
    w = signal.get_window("hann", N)
    r = pipeline(x, w)  # warm-up
    times = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        pipeline(x, w)
        times.append(time.perf_counter() - t0)
    times.sort()
    print(f"scipy {scipy.__version__} numpy {np.__version__}: sideband families, n = {N}")
    print(f"best {times[0]*1e3:.1f} ms, median {times[len(times)//2]*1e3:.1f} ms over {a.repeat} runs")
    spec = np.abs(np.fft.rfft(x * w)) * (2.0 / w.sum())
    ts = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        np.abs(np.fft.rfft(x * w)) * (2.0 / w.sum())
        ts.append(time.perf_counter() - t0)
    ts.sort()
    print(f"amplitude spectrum alone: best {ts[0]*1e3:.1f} ms, median {ts[len(ts)//2]*1e3:.1f} ms")
    search(spec, FS / N)  # warm-up
    tq = []
    for _ in range(max(a.repeat, 20)):
        t0 = time.perf_counter()
        search(spec, FS / N)
        tq.append(time.perf_counter() - t0)
    tq.sort()
    print(f"search only (precomputed spectrum): best {tq[0]*1e3:.2f} ms, "
          f"median {tq[len(tq)//2]*1e3:.2f} ms over {len(tq)} runs")
    l1 = [f for f in r if f[0] == 1 and abs(f[1] - FC) < 1e-9][0]
    print("check: l=1 carrier n=+1 amplitude %.4f (0.15 expected)" % [q for q in l1[2]][6][1])


if __name__ == "__main__":
    main()
