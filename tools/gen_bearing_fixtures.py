#!/usr/bin/env python3
"""Independent reference values for src/sim/bearing (tests/bearing.rs).

Hertz point contact of a ball on its inner and outer raceway (Harris & Kotzalas 2007 ch. 6;
Hamrock & Dowson 1981), the ellipticity solved exactly with scipy's complete elliptic
integrals and brentq, and static load distributions solved with brentq on a plain loop.

Run:  python3 tools/gen_bearing_fixtures.py   (scipy 1.17.1, numpy 2.4.6)
Writes fixtures/bearing/hertz.csv and fixtures/bearing/load.csv.
"""
import csv
import math
import os

import numpy as np
import scipy
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

OUT = os.path.join(os.path.dirname(__file__), "..", "fixtures", "bearing")


def contact(d, dm, alpha, f, inner, e, nu):
    """(kappa, K(m), E(m), K_contact N/m^1.5) for one ball-raceway contact (SI units)."""
    g = d * math.cos(alpha) / dm
    rho_ring_roll = (2 / d) * g / (1 - g) if inner else -(2 / d) * g / (1 + g)
    inv_rx = 2 / d + rho_ring_roll
    inv_ry = 2 / d - 1 / (f * d)
    sum_rho = inv_rx + inv_ry
    f_rho = (inv_rx - inv_ry) / sum_rho

    def resid(lk):
        k = math.exp(lk)
        m = 1 - 1 / k**2
        return 1 - 2 / (k**2 - 1) * (ellipk(m) / ellipe(m) - 1) - f_rho

    kappa = math.exp(brentq(resid, 1e-9, math.log(1e4), xtol=1e-15, rtol=1e-15))
    m = 1 - 1 / kappa**2
    kk, ee = ellipk(m), ellipe(m)
    e_eff = e / (1 - nu**2)
    r = 1 / sum_rho
    k_c = math.pi * math.sqrt(2 / 9) * kappa * e_eff * math.sqrt(ee * r / kk**3)
    return kappa, kk, ee, k_c, sum_rho, f_rho


CASES = [
    # name, D mm, dm mm, alpha deg, f_i, f_o, E Pa, nu
    ("d3_oracle", 11.1, 43.5, 0.0, 0.52, 0.53, 206e9, 0.3),
    ("xiao2020_052", 12.0, 60.0, 0.0, 0.52, 0.52, 2.068e11, 0.3),
    ("xiao2020_0515_0525", 12.0, 60.0, 0.0, 0.515, 0.525, 2.068e11, 0.3),
    ("angular_25deg", 7.94, 39.04, 25.0, 0.51, 0.54, 2.0e11, 0.29),
]


def hertz_rows():
    rows = []
    for name, d, dm, a, fi, fo, e, nu in CASES:
        d, dm, a = d * 1e-3, dm * 1e-3, math.radians(a)
        ci = contact(d, dm, a, fi, True, e, nu)
        co = contact(d, dm, a, fo, False, e, nu)
        kn = (ci[3] ** (-2 / 3) + co[3] ** (-2 / 3)) ** (-1.5)
        rows.append([name, *ci[:4], *co[:4], kn])
    return rows


def ball_inner_load(u, fb, ki, ko):
    """Inner contact load for total approach u and net outward body force fb (N)."""
    q0 = max(0.0, -fb)
    u0 = (max(0.0, -fb) / ki) ** (2 / 3) + (max(0.0, fb) / ko) ** (2 / 3)
    if u <= u0:
        return q0
    h = lambda q: (q / ki) ** (2 / 3) + ((q + fb) / ko) ** (2 / 3) - u
    hi = q0 + 1.0
    while h(hi) < 0:
        hi *= 2
    return brentq(h, q0, hi, xtol=1e-300, rtol=1e-15)


def load_case(z, ki, ko, fr, pd, mass, rp, wc, grav):
    """Static radial load distribution, one ball on the load line (gravity along it)."""
    th = 2 * np.pi * np.arange(z) / z
    fb = mass * rp * wc**2 + mass * grav * np.cos(th)

    def resid(x):
        return sum(ball_inner_load(x * c - pd / 2, b, ki, ko) * c for c, b in zip(np.cos(th), fb)) - fr

    hi = 1e-9
    while resid(hi) < 0:
        hi *= 2
    x = brentq(resid, 0.0 if resid(0.0) < 0 else -pd, hi, xtol=1e-300, rtol=1e-15)
    q = [ball_inner_load(x * c - pd / 2, b, ki, ko) for c, b in zip(np.cos(th), fb)]
    h = 1e-6 * x
    kr = (resid(x + h) - resid(x - h)) / (2 * h)
    return x, max(q), kr


def main():
    os.makedirs(OUT, exist_ok=True)
    hr = hertz_rows()
    with open(os.path.join(OUT, "hertz.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "kappa_i", "ellipk_i", "ellipe_i", "k_i", "kappa_o", "ellipk_o",
                    "ellipe_o", "k_o", "k_n"])
        for r in hr:
            w.writerow([r[0]] + [f"{v:.15e}" for v in r[1:]])
    xiao = next(r for r in hr if r[0] == "xiao2020_052")
    ki, ko = xiao[4], xiao[8]
    d, dm = 12e-3, 60e-3
    mass = 7850 * math.pi / 6 * d**3
    rows = []
    # name, Fr N, clearance m, shaft Hz, gravity m/s^2
    for name, fr, pd, fs, g in [
        ("static_2kN", 2000.0, 0.0, 0.0, 0.0),
        ("clearance_2kN_20um", 2000.0, 20e-6, 0.0, 0.0),
        ("sun_weight_gravity_1000rpm", 0.8 * 9.81, 0.0, 1000 / 60, 9.81),
        ("fast_200N_20000rpm", 200.0, 0.0, 20000 / 60, 9.81),
    ]:
        wc = 2 * math.pi * fs / 2 * (1 - d / dm)
        x, qmax, kr = load_case(9, ki, ko, fr, pd, mass, dm / 2, wc, g)
        rows.append([name, fr, pd, fs, g, x, qmax, kr])
    with open(os.path.join(OUT, "load.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "radial_load_n", "clearance_m", "shaft_hz", "gravity_m_s2",
                    "delta_r_m", "q_max_n", "k_r_n_per_m"])
        for r in rows:
            w.writerow([r[0]] + [f"{v:.15e}" for v in r[1:]])
    print("scipy", scipy.__version__, "numpy", np.__version__)
    for r in hr:
        print(r[0], "K_n = %.5e N/m^1.5 = %.5e N/mm^1.5" % (r[-1], r[-1] / 1e3**1.5))
    for r in rows:
        print(r[0], "delta %.4e m  Qmax %.4f N  k_r %.5e N/m" % (r[5], r[6], r[7]))


if __name__ == "__main__":
    main()
