#!/usr/bin/env python3
"""numpy/scipy reference for benches/sysid.rs (issue 6): 200 000 samples, 4 inputs,
ARX(na = 20, nb = 20, nk = 1): regressor build + numpy.linalg.lstsq + 4 x scipy.signal.freqz
(1024 frequencies) + 4 x d2c (inverse bilinear by numpy polynomial arithmetic; scipy has no
d2c).

Usage: python3 tools/bench_numpy_arx.py [repeats]
"""
import sys
import time

import numpy as np
import scipy
from scipy import signal

N, FS, NA, NB, NK, M = 200_000, 10_000.0, 20, 20, 1, 4


def data():
    rng = np.random.default_rng(0x5EED)
    u = rng.standard_normal((M, N))
    a = [1.0, -1.6, 1.2, -0.5, 0.1]
    b = [np.array([0.5 - 0.2 * i + 0.1 * j for j in range(3)]) for i in range(M)]
    x = sum(signal.lfilter(np.concatenate([[0.0], b[i]]), [1.0], u[i]) for i in range(M))
    y = signal.lfilter([1.0], a, x + 0.1 * rng.standard_normal(N))
    return u, y


def regressor(u, y):
    t0 = max(NA, NK + NB - 1)
    cols = [-y[t0 - k:N - k] for k in range(1, NA + 1)]
    for i in range(M):
        cols += [u[i][t0 - NK - j:N - NK - j] for j in range(NB)]
    return np.column_stack(cols), y[t0:]


def d2c(num, den, dt):
    """Inverse bilinear: z = (c + s)/(c - s), c = 2/dt; highest power first."""
    c = 2.0 / dt
    n = len(den) - 1

    def sub(p):
        p = np.concatenate([np.zeros(n + 1 - len(p)), p])
        out = np.zeros(n + 1)
        for idx, pk in enumerate(p):
            k = n - idx
            out += pk * np.polymul((np.poly1d([1.0, c]) ** k).coeffs, (np.poly1d([-1.0, c]) ** (n - k)).coeffs)
        return out

    nn, dd = sub(np.asarray(num)), sub(np.asarray(den))
    return nn / dd[0], dd / dd[0]


def run(u, y, freqs):
    phi, rhs = regressor(u, y)
    theta = np.linalg.lstsq(phi, rhs, rcond=None)[0]
    a = np.concatenate([[1.0], theta[:NA]])
    out = []
    for i in range(M):
        b = theta[NA + i * NB:NA + (i + 1) * NB]
        n = max(NA, NK + NB - 1)
        num = np.zeros(n + 1)
        num[NK:NK + NB] = b
        den = np.zeros(n + 1)
        den[:NA + 1] = a
        out.append(signal.freqz(num, den, worN=freqs, fs=FS))
        out.append(d2c(num, den, 1.0 / FS))
    return theta, out


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    u, y = data()
    freqs = np.arange(1024) * FS / 2048.0
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, {repeats} repeats (best / median)")
    for name, fn in [
        ("regressor build", lambda: regressor(u, y)),
        ("regressor + lstsq", lambda: np.linalg.lstsq(*regressor(u, y), rcond=None)),
        ("full: regressor + lstsq + 4 x (freqz 1024 + d2c)", lambda: run(u, y, freqs)),
    ]:
        fn()
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
        print(f"{name}: {min(times) * 1e3:.1f} ms / {np.median(times) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
