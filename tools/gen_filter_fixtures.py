#!/usr/bin/env python3
"""Regenerate the scipy filter/envelope fixtures in fixtures/scipy/ for tests/filter.rs and
tests/envelope.rs: Butterworth second-order sections, sosfiltfilt and sosfilt outputs, the
analytic signal (scipy.signal.hilbert), and the FIR prototypes of the fast kurtogram.

Usage (from the repository root):
    python3 tools/gen_filter_fixtures.py            # write the fixtures
    python3 tools/gen_filter_fixtures.py --check    # regenerate in memory, diff, exit 1 on change

Input signal: 400 samples at fs = 1000 Hz, numpy default_rng(20261214) unit white noise plus
sin(2π·37t) and an offset 0.3 (the offset exercises the odd-extension initial conditions).
"""
import io
import sys
from pathlib import Path

import numpy as np
import scipy
from scipy import signal

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "fixtures" / "scipy"
FS = 1000.0
N = 400
HEADER = f"# scipy {scipy.__version__} numpy {np.__version__}; tools/gen_filter_fixtures.py"

# name, order, Wn (Hz), btype, fs
DESIGNS = [
    ("lp4", 4, [100.0], "lowpass", FS),
    ("lp5", 5, [123.0], "lowpass", FS),
    ("hp3", 3, [200.0], "highpass", FS),
    ("hp6", 6, [40.0], "highpass", FS),
    ("bp4", 4, [50.0, 150.0], "bandpass", FS),
    ("bp3", 3, [2000.0, 4000.0], "bandpass", 12000.0),
    ("bs2", 2, [100.0, 200.0], "bandstop", FS),
    ("bs5", 5, [300.0, 420.0], "bandstop", FS),
]


def fmt(v):
    return repr(float(v))


def make_input():
    rng = np.random.default_rng(20261214)
    t = np.arange(N) / FS
    return rng.standard_normal(N) + np.sin(2 * np.pi * 37.0 * t) + 0.3


def files():
    out = {}
    x = make_input()
    buf = io.StringIO()
    buf.write(HEADER + "\n# input: default_rng(20261214) noise + sin(2π·37t) + 0.3, fs 1000\nx\n")
    buf.writelines(fmt(v) + "\n" for v in x)
    out["filter_input.csv"] = buf.getvalue()
    for name, order, wn, btype, fs in DESIGNS:
        sos = signal.butter(order, wn if len(wn) > 1 else wn[0], btype, fs=fs, output="sos")
        buf = io.StringIO()
        buf.write(HEADER + "\n")
        buf.write(f"# params: order={order} Wn={':'.join(map(str, wn))} btype={btype} fs={fs}\n")
        buf.write("b0,b1,b2,a0,a1,a2\n")
        for row in sos:
            buf.write(",".join(fmt(v) for v in row) + "\n")
        out[f"butter_{name}.csv"] = buf.getvalue()
        y = signal.sosfiltfilt(sos, x)
        yc = signal.sosfilt(sos, x)
        buf = io.StringIO()
        buf.write(HEADER + "\n")
        buf.write(f"# params: design={name} sosfiltfilt(padtype='odd', padlen=None) and sosfilt\n")
        buf.write("filtfilt,sosfilt\n")
        buf.writelines(f"{fmt(a)},{fmt(b)}\n" for a, b in zip(y, yc))
        out[f"sosfiltfilt_{name}.csv"] = buf.getvalue()
    # sosfiltfilt with other pad types / lengths, design bp4
    sos = signal.butter(4, [50.0, 150.0], "bandpass", fs=FS, output="sos")
    buf = io.StringIO()
    buf.write(HEADER + "\n# params: design=bp4; even padlen 50; constant padlen 10; none\n")
    buf.write("even50,constant10,none\n")
    ya = signal.sosfiltfilt(sos, x, padtype="even", padlen=50)
    yb = signal.sosfiltfilt(sos, x, padtype="constant", padlen=10)
    yn = signal.sosfiltfilt(sos, x, padtype=None)
    buf.writelines(f"{fmt(a)},{fmt(b)},{fmt(c)}\n" for a, b, c in zip(ya, yb, yn))
    out["sosfiltfilt_pads.csv"] = buf.getvalue()
    # hilbert: even and odd lengths
    for n in (N, N - 1):
        z = signal.hilbert(x[:n])
        buf = io.StringIO()
        buf.write(HEADER + f"\n# params: hilbert(x[:{n}])\nre,im\n")
        buf.writelines(f"{fmt(v.real)},{fmt(v.imag)}\n" for v in z)
        out[f"hilbert_{n}.csv"] = buf.getvalue()
    # kurtogram prototypes: MATLAB fir1(16, 0.4) and fir1(24, 2/3·0.4) = scipy firwin (Hamming)
    buf = io.StringIO()
    buf.write(HEADER + "\n# params: firwin(17, 0.4) and firwin(25, 0.4*2/3) (Hamming, scaled)\n")
    buf.write("h,h1\n")
    h = signal.firwin(17, 0.4)
    h1 = signal.firwin(25, 0.4 * 2 / 3)
    for i in range(25):
        buf.write(f"{fmt(h[i]) if i < 17 else ''},{fmt(h1[i])}\n")
    out["kurtogram_fir.csv"] = buf.getvalue()
    return out


def main():
    check = "--check" in sys.argv[1:]
    OUT.mkdir(parents=True, exist_ok=True)
    bad = 0
    for name, text in files().items():
        path = OUT / name
        if check:
            if not path.exists() or path.read_text() != text:
                print(f"differs: {path}")
                bad += 1
        else:
            path.write_text(text)
    if check:
        print("all fixtures match" if bad == 0 else f"{bad} fixture(s) differ")
        sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
