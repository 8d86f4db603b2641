"""Reference values of the tyre, travel and seat keys of `evaluate --json` on
iso_c_left_bump.csv, from an independent simulation of the paper's 7-DOF
equations: classical Runge-Kutta (RK4) with 20 sub-steps per 1 ms sample on
the first-order-hold wheel inputs (exact for this input within RK4's error,
about 1e-12 m here), static loads by force balance, not by solving the
model's stiffness matrix. Definitions are CONTRACT.md's "Gravity, static
loads, tyres, travel"; a seat at (x, y) on the body moves x_c − y·θx − x·θy
(its RMS acceleration from the accelerations M⁻¹(f − C q̇ − K q) at each
sample; the Wk-weighted keys are not checked here).

    pip install numpy
    python3 tests/data/tyres_reference.py > tests/data/iso_c_left_bump.tyres.json
"""

import csv
import json
import math
import os

import numpy as np

G = 9.81
M, MW, IX, IY = 1500.0, 40.0, 500.0, 2000.0
A, B, C, D = 1.6, 2.2, 1.0, 1.0
KT, SPEED, DT, DURATION = 200_000.0, 15.0, 1e-3, 15.0
DESIGNS = {
    "baseline": (35000.0, 35000.0, 1500.0, 1500.0),
    "paper_optimized": (27800.0, 32150.0, 3650.0, 4050.0),
    "soft": (22000.0, 25000.0, 1200.0, 1300.0),
    "stiff": (58000.0, 52000.0, 4800.0, 4500.0),
}
SEATS = {"driver": (0.4, 0.35), "rear_right": (-0.6, -0.35)}
# Wheels FL, FR, RR, RL: (lateral arm, longitudinal arm); left is +y.
ARMS = [(C, A), (-D, A), (-D, -B), (C, -B)]


def road():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "iso_c_left_bump.csv")) as f:
        rows = list(csv.reader(f))[1:]
    x = np.array([float(r[0]) for r in rows])
    left = np.array([float(r[1]) for r in rows])
    right = np.array([float(r[2]) for r in rows])
    steps = int(round(DURATION / DT))
    t = np.arange(steps + 1) * DT

    def height(track, p):
        h = np.interp(p, x, track)
        return np.where(p < x[0], 0.0, h)

    front, rear = SPEED * t, SPEED * t - (A + B)
    # FL, FR, RR, RL
    u = np.stack([height(left, front), height(right, front),
                  height(right, rear), height(left, rear)], axis=1)
    return t, u


def matrices(kf, kr, cf, cr):
    k = [kf, kf, kr, kr]
    c = [cf, cf, cr, cr]
    mm = np.diag([M, IX, IY, MW, MW, MW, MW])
    kk = np.zeros((7, 7))
    cc = np.zeros((7, 7))
    for w, (s, l) in enumerate(ARMS):
        g = np.zeros(7)
        g[0], g[1], g[2], g[3 + w] = -1.0, s, l, 1.0
        kk += k[w] * np.outer(g, g)
        cc += c[w] * np.outer(g, g)
        kk[3 + w, 3 + w] += KT
    return mm, cc, kk


def simulate(design, t, u, sub=20):
    mm, cc, kk = matrices(*design)
    minv = np.linalg.inv(mm)

    def rhs(y, uw):
        q, v = y[:7], y[7:]
        f = np.zeros(7)
        f[3:] = KT * uw
        return np.concatenate([v, minv @ (f - cc @ v - kk @ q)])

    y = np.zeros(14)
    out = [y.copy()]
    h = DT / sub
    for k in range(len(t) - 1):
        u0, u1 = u[k], u[k + 1]
        for j in range(sub):
            a, b = j / sub, (j + 0.5) / sub
            ua, ub, uc = u0 + a * (u1 - u0), u0 + b * (u1 - u0), u0 + (j + 1) / sub * (u1 - u0)
            k1 = rhs(y, ua)
            k2 = rhs(y + 0.5 * h * k1, ub)
            k3 = rhs(y + 0.5 * h * k2, ub)
            k4 = rhs(y + h * k3, uc)
            y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y.copy())
    return np.array(out)


def trapezoid_rms(v):
    s = np.sum(v * v) - 0.5 * (v[0] ** 2 + v[-1] ** 2)
    return math.sqrt(s / (len(v) - 1))


def keys(design, t, u):
    kf, kr = design[0], design[1]
    # Force balance: the body's weight splits by its lever arms, each wheel
    # adds its own; each spring carries its corner's share of the body.
    body_front = M * G * B / (A + B) / 2.0
    body_rear = M * G * A / (A + B) / 2.0
    load = [body_front + MW * G] * 2 + [body_rear + MW * G] * 2
    compression = [body_front / kf] * 2 + [body_rear / kr] * 2
    y = simulate(design, t, u)
    q = y[:, :7]
    tire = q[:, 3:] - u
    dlc = [KT * trapezoid_rms(tire[:, w]) / load[w] for w in range(4)]
    static_def = np.array(load) / KT
    lifted = tire > static_def
    delta = np.stack([q[:, 3 + w] - q[:, 0] + s * q[:, 1] + l * q[:, 2]
                      for w, (s, l) in enumerate(ARMS)], axis=1)
    mm, cc, kk = matrices(*design)
    v = y[:, 7:]
    f = np.zeros_like(q)
    f[:, 3:] = KT * u
    acc = (f - v @ cc.T - q @ kk.T) @ np.linalg.inv(mm).T
    seats = {}
    for name, (sx, sy) in SEATS.items():
        a = acc[:, 0] - sy * acc[:, 1] - sx * acc[:, 2]
        seats[name] = {"accel": trapezoid_rms(a)}
    return {
        "seats": seats,
        "static_tyre_load": load,
        "static_compression": compression,
        "dlc": max(dlc),
        "dlc_per_wheel": dlc,
        "lift_off": float(np.mean(lifted.any(axis=1))),
        "lift_off_per_wheel": [float(v) for v in lifted.mean(axis=0)],
        "max_bump_travel": float(delta.max()),
        "max_rebound_travel": float((-delta).max()),
    }


def main():
    t, u = road()
    out = []
    for name, design in DESIGNS.items():
        row = {"road": "iso_c_left_bump", "design": name}
        row.update(keys(design, t, u))
        out.append(row)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
