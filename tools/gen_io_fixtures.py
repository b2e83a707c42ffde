#!/usr/bin/env python3
"""Writes the small io fixtures into fixtures/io/ (see fixtures/README.md, "io fixtures").

Usage:  python3 tools/gen_io_fixtures.py [--check]

Deterministic: no randomness, no timestamps (the MAT-file header text is fixed), so
re-running reproduces the committed bytes; --check compares instead of writing and exits 1
on any difference. Needs numpy and scipy (scipy.io.savemat for small.mat only).
"""
import io
import math
import sys
import wave
from pathlib import Path

import numpy as np
import scipy.io

OUT = Path(__file__).resolve().parent.parent / "fixtures" / "io"


def wav16(channels, fs):
    """16-bit PCM WAV bytes from lists of integer counts, one list per channel."""
    frames = np.array(channels, dtype="<i2").T.copy()
    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(len(channels))
        w.setsampwidth(2)
        w.setframerate(fs)
        w.writeframes(frames.tobytes())
    return buf.getvalue()


def fixtures():
    out = {}
    # stereo16.wav: fs 8000 Hz, 64 frames. ch0 = round(16384 sin(2 pi k/8)) counts (a 1000 Hz
    # sine of amplitude 0.5 full scale), ch1 = -8192 for even k, +8192 for odd k (4000 Hz, 0.25).
    k = np.arange(64)
    ch0 = np.round(16384 * np.sin(2 * np.pi * k / 8)).astype(int).tolist()
    ch1 = [(-8192 if i % 2 == 0 else 8192) for i in k]
    out["stereo16.wav"] = wav16([ch0, ch1], 8000)

    # time_column.csv: header t,x,y; 100 rows; t = k/1000 s (fs = 1000 Hz);
    # x = sin(2 pi 50 t) (repr, 17 significant digits); y = k.
    lines = ["t,x,y"]
    for i in range(100):
        t = i / 1000
        lines.append(f"{t!r},{math.sin(2 * math.pi * 50 * t)!r},{i}")
    out["time_column.csv"] = ("\n".join(lines) + "\n").encode()

    # no_header.tsv: tab-separated, no header, 50 rows x 3 columns: k, k/10, -k^2.
    rows = [f"{i}\t{i / 10!r}\t{-i * i}" for i in range(50)]
    out["no_header.tsv"] = ("\n".join(rows) + "\n").encode()

    # small.mat (MATLAB v5, uncompressed): sig 1x100 double = sin(2 pi k/20);
    # cols 10x3 int16 with cols[r, c] = 10 r + c; rpm 1x1 uint16 = 1797;
    # z 1x4 complex128 = [1+2j, 3-4j, 0, -1j].
    sig = np.sin(2 * np.pi * np.arange(100) / 20).reshape(1, 100)
    cols = (10 * np.arange(10)[:, None] + np.arange(3)[None, :]).astype(np.int16)
    buf = io.BytesIO()
    scipy.io.savemat(buf, {"sig": sig, "cols": cols, "rpm": np.array([[1797]], dtype=np.uint16),
                          "z": np.array([[1 + 2j, 3 - 4j, 0, -1j]])},
                     format="5", do_compression=False, oned_as="row")
    b = bytearray(buf.getvalue())
    text = b"MATLAB 5.0 MAT-file, written by tools/gen_io_fixtures.py (scipy.io.savemat)"
    b[0:116] = text.ljust(116, b" ")  # replace the header text, which holds a timestamp
    out["small.mat"] = bytes(b)

    # Deliberately bad files.
    out["empty.csv"] = b""
    out["header_only.csv"] = b"a1,a2,a3\n"
    # ragged.csv: line 4 (third data row) has 2 fields instead of 3.
    out["ragged.csv"] = b"a,b,c\n1,2,3\n4,5,6\n7,8\n10,11,12\n"
    # nan_cell.csv: column b, data row index 2 (line 4) is NaN.
    out["nan_cell.csv"] = b"a,b\n1,0.5\n2,0.25\n3,NaN\n4,0.125\n"
    # truncated.wav: mono 16-bit at 1000 Hz whose data chunk declares 100 frames (200 bytes)
    # but the file ends after 40 of them (80 data bytes).
    full = wav16([list(range(100))], 1000)
    out["truncated.wav"] = full[: 44 + 80]
    return out


def main():
    check = "--check" in sys.argv[1:]
    OUT.mkdir(parents=True, exist_ok=True)
    bad = 0
    for name, data in fixtures().items():
        path = OUT / name
        if check:
            if not path.exists() or path.read_bytes() != data:
                print(f"differs: {path}")
                bad = 1
        else:
            path.write_bytes(data)
            print(f"wrote {path} ({len(data)} bytes)")
    sys.exit(bad)


if __name__ == "__main__":
    main()
