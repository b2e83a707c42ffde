#!/usr/bin/env python3
"""Times scipy.signal.welch on the input of benches/spectral.rs (3 072 000 samples, fs 51 200,
nperseg 65 536, Hann, 50 % overlap) and numpy real FFTs of 2^20 and 1 000 000 points.

Usage: python3 tools/bench_scipy_welch.py [repeats]
"""
import sys
import time

import numpy as np
import scipy
from scipy import signal


def best_of(fn, repeats):
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    x = np.random.default_rng(0x5EED).uniform(-1, 1, 3_072_000)
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, {repeats} repeats (best / median)")
    b, m = best_of(lambda: signal.welch(x, fs=51_200.0, window="hann", nperseg=65_536), repeats)
    print(f"scipy.signal.welch 3072000 nperseg 65536 hann 50%: {b*1e3:.1f} ms / {m*1e3:.1f} ms")
    for n in (1 << 20, 1_000_000):
        y = x[:n].copy()
        b, m = best_of(lambda: np.fft.rfft(y), repeats)
        print(f"numpy.fft.rfft {n}: {b*1e3:.2f} ms / {m*1e3:.2f} ms")


if __name__ == "__main__":
    main()
