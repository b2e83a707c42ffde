#!/usr/bin/env python3
"""Timing reference for benches/bearing.rs: the same table (xiao2020 bearing, 2 kN, 64 cage
angles per ball pass) with the model of tools/gen_bearing_fixtures.py (per-ball brentq, x by
brentq; 1-D, y = 0). Run: python3 tools/bench_scipy_bearing.py (scipy 1.17.1, numpy 2.4.6)."""
import math
import time

import numpy as np
from scipy.optimize import brentq

from gen_bearing_fixtures import ball_inner_load, contact

d, dm = 12e-3, 60e-3
ki = contact(d, dm, 0, 0.52, True, 2.068e11, 0.3)[3]
ko = contact(d, dm, 0, 0.52, False, 2.068e11, 0.3)[3]
kn = (ki ** (-2 / 3) + ko ** (-2 / 3)) ** -1.5
mass = 7850 * math.pi / 6 * d**3


def table_body_forces(fr=2000.0, n=64):
    wc = 2 * math.pi * (1000 / 60) / 2 * (1 - d / dm)
    out = []
    for i in range(n):
        th = 2 * np.pi * np.arange(9) / 9 + 2 * np.pi / 9 * i / n
        c = np.cos(th)
        fb = mass * dm / 2 * wc**2 + mass * 9.81 * c
        f = lambda x: sum(ball_inner_load(x * ci, b, ki, ko) * ci for ci, b in zip(c, fb)) - fr
        out.append(brentq(f, 0.0, 1e-3, xtol=1e-300, rtol=1e-15))
    return out


def table_static(fr=2000.0, n=64):
    out = []
    for i in range(n):
        th = 2 * np.pi * np.arange(9) / 9 + 2 * np.pi / 9 * i / n
        c = np.cos(th)
        f = lambda x: np.sum(kn * np.clip(x * c, 0, None) ** 1.5 * c) - fr
        x = brentq(f, 0.0, 1e-3, xtol=1e-300, rtol=1e-15)
        out.append(np.sum(1.5 * kn * np.sqrt(np.clip(x * c, 0, None)) * c * c))
    return out


for name, fn, reps in [("speed+gravity", table_body_forces, 3), ("static", table_static, 20)]:
    t = time.perf_counter()
    for _ in range(reps):
        fn()
    print(f"{name}: {(time.perf_counter() - t) / reps * 1e3:.2f} ms per 64-angle table")
