#!/usr/bin/env python3
"""Times the TSA stage of benches/tsa.rs with numpy/scipy: an angle signal of 384 000 samples
(1500 revolutions at 256 samples/rev).

* ratio 1: reshape to (1500, 256) and mean over revolutions (the MATLAB/numpy idiom);
* ratio 28/99 and 2.5: scipy.interpolate.make_interp_spline(k=3) through the samples, evaluated
  at the exact angles of every target revolution at max(256, input density) points, mean over
  revolutions (then scipy.signal.resample to 256 when denser), i.e. the same algorithm as
  gearscope's.

Usage: python3 tools/bench_scipy_tsa.py [repeats]
"""
import math
import sys
import time

import numpy as np
import scipy
from scipy import interpolate, signal


def best_of(fn, repeats):
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def tsa(x, spr, ratio, m):
    n = len(x)
    revs = int(math.floor(ratio * (n - 1) / spr + 1e-9))
    density = spr / ratio
    mi = m * max(1, math.ceil(density / m - 1e-9))
    spl = interpolate.make_interp_spline(np.arange(n), x, k=3)
    phi = (np.arange(revs)[:, None] + np.arange(mi)[None, :] / mi) / ratio * spr
    avg = spl(phi.ravel()).reshape(revs, mi).mean(axis=0)
    return avg if mi == m else signal.resample(avg, m)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    spr, revs = 256, 1500
    rng = np.random.default_rng(0x75A)
    th = np.arange(spr * revs) / spr
    x = np.cos(2 * np.pi * 28 * th) + 0.3 * np.sin(2 * np.pi * th) + 0.5 * rng.standard_normal(th.size)
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, {repeats} repeats (best / median)")
    b, md = best_of(lambda: x.reshape(revs, spr).mean(axis=0), repeats)
    print(f"reshape-mean 1500 x 256 (ratio 1): {b*1e3:.2f} ms / {md*1e3:.2f} ms")
    for ratio in (28 / 99, 2.5):
        b, md = best_of(lambda: tsa(x, spr, ratio, 256), repeats)
        print(f"cubic-spline TSA ratio {ratio:.4f}: {b*1e3:.1f} ms / {md*1e3:.1f} ms")


if __name__ == "__main__":
    main()
