#!/usr/bin/env python3
"""scipy reference of benches/order.rs: 60 s at 51.2 kHz, shaft speed ramp 10 -> 40 Hz,
once-per-rev tach, 256 samples/rev: pulse detection, anti-aliased cubic resampling to
angle, order spectrum and TSA of the tach shaft — the usual scipy recipe, stage by stage.

  pulses      numpy threshold crossings at the mid level, linear sub-sample interpolation
  angle       scipy.interpolate.PchipInterpolator(theta_k, t_k) -> times of uniform angle
  anti-alias  scipy.signal.sosfiltfilt(butter(8, 0.8 * 128 * f_min, fs=fs, output='sos'), x)
  resample    scipy.interpolate.CubicSpline(t, y)(t_uniform)   (also: numpy.interp, linear)
  spectrum    numpy.fft.rfft(hann * x) over whole revolutions
  tsa         x[:R*256].reshape(R, 256).mean(axis=0)   (whole revolutions, ratio 1)

Usage: python3 tools/bench_scipy_order.py [repeats]
"""
import sys
import time

import numpy as np
import scipy
from scipy import interpolate, signal

FS = 51_200.0
DURATION = 60.0
SPR = 256


def workload():
    n = int(DURATION * FS)
    t = np.arange(n) / FS
    th = 10.0 * t + 0.25 * t * t
    rng = np.random.default_rng(0x5EED)
    vib = (np.sin(2 * np.pi * th) + np.cos(2 * np.pi * 29 * th)
           + 0.4 * np.cos(2 * np.pi * 58 * th) + 0.5 * (rng.uniform(0, 2, n) - 1.0))
    ph = th - 0.3
    tach = ((ph >= 0) & (np.mod(ph, 1.0) < 0.05)).astype(float)
    return vib, tach


def pulses(tach):
    mid = 0.5 * (tach.min() + tach.max())
    i = np.flatnonzero((tach[:-1] < mid) & (tach[1:] >= mid))
    a, b = tach[i], tach[i + 1]
    return (i + (mid - a) / (b - a)) / FS


def times_of_angle(tp):
    k = np.arange(len(tp), dtype=float)
    grid = np.arange(0.0, k[-1], 1.0 / SPR)
    return interpolate.PchipInterpolator(k, tp)(grid), tp


def antialias(vib, tp):
    f_min = 1.0 / np.max(np.diff(tp))
    sos = signal.butter(8, 0.8 * SPR / 2 * f_min, fs=FS, output="sos")
    return signal.sosfiltfilt(sos, vib)


def resample_cubic(y, tu):
    t = np.arange(len(y)) / FS
    return interpolate.CubicSpline(t, y)(tu)


def resample_linear(y, tu):
    t = np.arange(len(y)) / FS
    return np.interp(tu, t, y)


def spectrum(xa):
    n = (len(xa) // SPR) * SPR
    w = signal.get_window("hann", n)
    return 2 * np.abs(np.fft.rfft(w * xa[:n])) / w.sum()


def tsa(xa):
    r = len(xa) // SPR
    return xa[: r * SPR].reshape(r, SPR).mean(axis=0)


def best_of(fn, repeats):
    out = fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times)), out


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    vib, tach = workload()
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, {repeats} repeats (best / median)")
    b, m, tp = best_of(lambda: pulses(tach), repeats)
    print(f"pulses: {b*1e3:.1f} ms / {m*1e3:.1f} ms ({len(tp)} pulses)")
    b2, m2, (tu, _) = best_of(lambda: times_of_angle(tp), repeats)
    print(f"times of uniform angle (PCHIP): {b2*1e3:.1f} ms / {m2*1e3:.1f} ms ({len(tu)} samples)")
    b3, m3, y = best_of(lambda: antialias(vib, tp), repeats)
    print(f"anti-alias sosfiltfilt order 8: {b3*1e3:.1f} ms / {m3*1e3:.1f} ms")
    b4, m4, xa = best_of(lambda: resample_cubic(y, tu), repeats)
    print(f"CubicSpline resample: {b4*1e3:.1f} ms / {m4*1e3:.1f} ms")
    b4l, m4l, _ = best_of(lambda: resample_linear(y, tu), repeats)
    print(f"(linear numpy.interp resample: {b4l*1e3:.1f} ms / {m4l*1e3:.1f} ms)")
    b5, m5, s = best_of(lambda: spectrum(xa), repeats)
    n_rev = len(xa) // SPR
    print(f"order spectrum: {b5*1e3:.1f} ms / {m5*1e3:.1f} ms (order 29 amplitude {s[29 * n_rev]:.4f})")
    b6, m6, _ = best_of(lambda: tsa(xa), repeats)
    print(f"TSA (reshape-mean, {n_rev} revolutions): {b6*1e3:.1f} ms / {m6*1e3:.1f} ms")
    print(f"total (cubic chain): {(b + b2 + b3 + b4 + b5 + b6)*1e3:.1f} ms best / "
          f"{(m + m2 + m3 + m4 + m5 + m6)*1e3:.1f} ms median")


if __name__ == "__main__":
    main()
