#!/usr/bin/env python3
"""numpy reference for benches/sim.rs: a fixed-step RK4 of an 18-DOF translational-torsional
planetary model (Lin & Parker 1999 deflection vectors, oracles.md A1, N = 3) with time-varying
mesh stiffness read from a table (np.interp), dt = 1/204800 s, 1 s of physical time — the same
DOF count, step, duration and per-step work (dense linear part + 6 mesh forces) as the Rust
simulator at `step_1_204800`.

Usage: python3 tools/bench_numpy_rk4.py [repeats]
"""
import sys, time
import numpy as np

def build(n=3):
    dof = 3 * (n + 3)
    m = np.zeros(dof)
    body = [(0.4 * 2.7 / 2.7, 0), ]
    masses = {"c": (2.7, 2.0), "r": (10.12, 12.0), "s": (0.8, 0.45)}
    off = {"c": 0, "r": 3, "s": 6}
    for k, (mm, ii) in masses.items():
        o = off[k]; m[o:o + 2] = mm; m[o + 2] = ii
    for p in range(n):
        o = 9 + 3 * p; m[o:o + 2] = 0.45; m[o + 2] = 0.25
    kb = np.zeros((dof, dof))
    for k in "crs":
        o = off[k]; kb[o, o] = kb[o + 1, o + 1] = 3.47e8
    kb[5, 5] += 1e9; kb[2, 2] += 1e8
    a_s = a_r = np.deg2rad(20.0)
    vs, vr = [], []
    for p in range(n):
        psi = 2 * np.pi * p / n
        o = 9 + 3 * p
        v = np.zeros(dof); s, c = np.sin(psi - a_s), np.cos(psi - a_s)
        v[[6, 7, 8, o, o + 1, o + 2]] = [-s, c, 1, -np.sin(a_s), -np.cos(a_s), 1]; vs.append(v)
        v = np.zeros(dof); s, c = np.sin(psi + a_r), np.cos(psi + a_r)
        v[[3, 4, 5, o, o + 1, o + 2]] = [-s, c, 1, np.sin(a_r), -np.cos(a_r), -1]; vr.append(v)
        cp, sp = np.cos(psi), np.sin(psi)
        rad = np.zeros(dof); rad[[0, 1, o]] = [cp, sp, -1]
        tan = np.zeros(dof); tan[[0, 1, 2, o + 1]] = [-sp, cp, 1, -1]
        kb += 3.47e8 * (np.outer(rad, rad) + np.outer(tan, tan))
    V = np.array(vs + vr)
    return m, kb, 1e-5 * kb, V

def main():
    reps = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    m, kb, cb, V = build()
    dof = m.size
    fm = 334.68
    table = 4e8 + 1e8 * np.sign(np.sin(2 * np.pi * np.arange(64) / 64))
    phase = np.array([0.0, -28 / 3, -56 / 3, 0.0, 71 / 3, 142 / 3])
    F = np.zeros(dof); F[8] = 30.0 / 0.0296
    inv_m = 1.0 / m
    def rhs(t, y):
        q, qd = y[:dof], y[dof:]
        ph = (phase + fm * t) % 1.0
        k = np.interp(ph * 64, np.arange(65), np.append(table, table[0]))
        d = V @ q; dd = V @ qd
        f = np.where(d > 0, k * d + 1e3 * dd, 0.0)
        acc = (F - kb @ q - cb @ qd - V.T @ f) * inv_m
        return np.concatenate([qd, acc])
    h = 1 / 204800
    steps = 204800
    best = 1e9
    for _ in range(reps):
        y = np.zeros(2 * dof)
        t0 = time.perf_counter()
        t = 0.0
        for i in range(steps):
            k1 = rhs(t, y); k2 = rhs(t + h / 2, y + h / 2 * k1)
            k3 = rhs(t + h / 2, y + h / 2 * k2); k4 = rhs(t + h, y + h * k3)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4); t += h
        best = min(best, time.perf_counter() - t0)
    print(f"numpy {np.__version__}: 18-DOF RK4, dt = 1/204800 s, 1 s physical: best of {reps} = {best:.3f} s")

if __name__ == "__main__":
    main()
