#!/usr/bin/env python3
"""Time the envelope pipeline in scipy, for comparison with `cargo bench --bench envelope`.

Pipeline (the same as benches/envelope.rs): 2^22 samples at fs = 48 kHz of deterministic
pseudo-noise, 4th-order Butterworth band-pass 2–6 kHz as second-order sections
(`butter(4, [2000, 6000], 'bandpass', fs=fs, output='sos')`, designed outside the timing),
zero-phase `sosfiltfilt` (padtype 'odd', default padlen), `hilbert`, |analytic| − mean,
Hann-windowed one-sided amplitude spectrum (rfft, scaled by 2/Σw).

Usage: python3 tools/bench_scipy_envelope.py [--repeat 7]
Prints the best and median wall time over the repeats (after one warm-up run).
"""
import argparse
import time

import numpy as np
import scipy
import scipy.fft
from scipy import signal

N = 1 << 22
FS = 48_000.0


def pipeline(x, sos, w):
    y = signal.sosfiltfilt(sos, x)
    env = np.abs(signal.hilbert(y))
    env -= env.mean()
    spec = np.abs(np.fft.rfft(env * w)) * (2.0 / w.sum())
    return spec


def pipeline_to(x, sos, fmax, lo=2000.0, hi=6000.0):
    """The baseband variant of benches/envelope.rs (`envelope_spectrum_to`), in numpy:
    rfft of the filtered signal, analytic bins lo−fmax … hi+fmax shifted to 0, one short
    inverse FFT (length a 5-smooth M ≥ width + fmax/Δf, here scipy.fft.next_fast_len), envelope,
    Hann amplitude spectrum up to fmax."""
    y = signal.sosfiltfilt(sos, x)
    n = len(y)
    df = FS / n
    Y = np.fft.rfft(y)
    ka = max(int(np.floor((lo - fmax) / df)), 0)
    kb = min(int(np.ceil((hi + fmax) / df)), n // 2)
    m = scipy.fft.next_fast_len(kb - ka + 1 + int(np.ceil(fmax / df)))
    zd = np.zeros(m, complex)
    zd[: kb - ka + 1] = 2.0 * Y[ka : kb + 1]
    env = np.abs(np.fft.ifft(zd)) * (m / n)
    env -= env.mean()
    w = signal.get_window("hann", m)
    spec = np.abs(np.fft.rfft(env * w)) * (2.0 / w.sum())
    return spec[: int(fmax / df) + 1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=7)
    a = ap.parse_args()
    rng = np.random.default_rng(12345)
    x = rng.standard_normal(N)
    sos = signal.butter(4, [2000.0, 6000.0], "bandpass", fs=FS, output="sos")
    w = signal.get_window("hann", N)
    pipeline(x, sos, w)  # warm-up
    times = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        pipeline(x, sos, w)
        times.append(time.perf_counter() - t0)
    times.sort()
    print(f"scipy {scipy.__version__} numpy {np.__version__}: envelope pipeline, n = 2^22")
    print(f"best {times[0]*1e3:.1f} ms, median {times[len(times)//2]*1e3:.1f} ms over {a.repeat} runs")
    pipeline_to(x, sos, 1000.0)
    tb = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        pipeline_to(x, sos, 1000.0)
        tb.append(time.perf_counter() - t0)
    tb.sort()
    print(f"baseband variant to 1 kHz: best {tb[0]*1e3:.1f} ms, median {tb[len(tb)//2]*1e3:.1f} ms")
    # stage split (one run each) for the report
    t0 = time.perf_counter(); y = signal.sosfiltfilt(sos, x); t1 = time.perf_counter()
    z = signal.hilbert(y); t2 = time.perf_counter()
    env = np.abs(z); env -= env.mean(); np.abs(np.fft.rfft(env * w)); t3 = time.perf_counter()
    print(f"stages: sosfiltfilt {(t1-t0)*1e3:.1f} ms, hilbert {(t2-t1)*1e3:.1f} ms, "
          f"envelope spectrum {(t3-t2)*1e3:.1f} ms")


if __name__ == "__main__":
    main()
