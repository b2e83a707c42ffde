#!/usr/bin/env python3
"""Generate the demo recordings in fixtures/demo/ (deterministic: fixed seed).

xiao2020_healthy.wav -- a fixed-sensor signal of the xiao2020 planetary stage
(sun 28, ring 71, N = 3 equally spaced planets, ring fixed) at 1000 r/min sun speed,
built from the McFadden & Smith (1985) signal model of oracles.md B3/B4: each planet n
contributes a function of its own carrier angle theta_n = 2*pi*fc*t + psi_n,

    g(theta_n) = w(theta_n) * [cos(Zr*theta_n) + 0.4*cos(2*Zr*theta_n + 0.3)],
    w(theta)   = ((1 + cos theta)/2)^2    (transfer-path window, peaks as the planet
                                           passes the sensor at theta = 0)

so the sum contains only harmonics of the planet-pass frequency N*fc (oracles.md B3):
lines (l*Zr + k)*fc exist only where N | (l*Zr + k). With Zr = 71, N = 3 the mesh
frequency fm = 71 fc = 334.680 Hz is absent; the largest line near fm is 72 fc = 339.394 Hz,
then 69 fc = 325.253 Hz (oracles.md G1). Channel 1 is a once-per-revolution tach on the sun
(input) shaft: 1 V pulses of 1 ms. White Gaussian noise at SNR 20 dB on channel 0.
fs = 8192 Hz, 4 s, float32, two channels.
"""
import numpy as np
from scipy.io import wavfile
import os, sys

OUT = os.path.join(os.path.dirname(__file__), "..", "fixtures", "demo")


def xiao2020_healthy(path):
    fs, dur = 8192, 4.0
    zs, zr, n_pl = 28, 71, 3
    f_sun = 1000.0 / 60.0
    fc = f_sun * zs / (zs + zr)
    t = np.arange(int(fs * dur)) / fs
    x = np.zeros_like(t)
    for n in range(n_pl):
        th = 2 * np.pi * fc * t + 2 * np.pi * n / n_pl
        w = ((1 + np.cos(th)) / 2) ** 2
        x += w * (np.cos(zr * th) + 0.4 * np.cos(2 * zr * th + 0.3))
    rng = np.random.default_rng(20261213)
    p_sig = np.mean(x ** 2)
    x = x + rng.normal(0.0, np.sqrt(p_sig / 10 ** (20 / 10)), x.size)
    tach = ((t * f_sun) % 1.0 < 1e-3 * f_sun).astype(float)
    data = np.stack([x, tach], axis=1).astype(np.float32)
    wavfile.write(path, fs, data)
    return fc


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    fc = xiao2020_healthy(os.path.join(OUT, "xiao2020_healthy.wav"))
    print(f"xiao2020_healthy.wav: fc = {fc:.6f} Hz, 72 fc = {72*fc:.3f} Hz, 69 fc = {69*fc:.3f} Hz", file=sys.stderr)
