"""Reference metrics of the nonlinear elements (CONTRACT.md's "Nonlinear
elements") on iso_c_left_bump.csv, from an independent solution of the
7-DOF equations with the nonlinear forces written out: classical
Runge-Kutta (RK4) with 50 sub-steps per 1 ms sample (h = 20 µs) on the
first-order-hold wheel inputs, static loads by force balance.

The forces, per wheel w with compression δ_w = x_w − x_c + s_w θx + l_w θy
(from the design position) and its rate δ̇_w:
- damper: c_bump·δ̇ when δ̇ > 0 (bump), c_rebound·δ̇ otherwise, with
  c_bump = 2c/(1+r), c_rebound = 2rc/(1+r) (c the design's damping);
- digressive damper (where the case gives a knee): below the knee velocity
  v_k of its direction the force is c_dir·δ̇, above it the slope falls to
  h_dir·c_dir: c_dir·sign(δ̇)·(v_k + h_dir·(|δ̇| − v_k));
- bump stop: k_stop·max(0, δ − clearance), resisting compression;
- rebound stop: k_stop·max(0, −δ − clearance), resisting extension;
- tyre: kt·(u − x_w) about the static load L_w, one-sided: never below −L_w.
Metrics as CONTRACT.md defines them (J2 and the lift-off from the geometric
tyre deflection x_w − u; the DLC from the tyre force the wheel feels).

    pip install numpy
    python3 tests/data/nonlinear_reference.py > tests/data/iso_c_left_bump.nonlinear.json

(or name cases to run only those: `python3 tests/data/nonlinear_reference.py seat_mass`).
"""

import json
import math
import sys

import numpy as np

from tyres_reference import ARMS, A, B, C, D, G, IX, IY, KT, M, MW, road, trapezoid_rms

DESIGNS = {
    "baseline": (35000.0, 35000.0, 1500.0, 1500.0),
    "paper_optimized": (27800.0, 32150.0, 3650.0, 4050.0),
}
CASES = {
    "rebound_ratio": {"rebound_ratio": 3.0},
    "bump_stops": {"stops": (0.02, 250000.0)},
    "one_sided": {"one_sided": True},
    "all": {"rebound_ratio": 2.5, "stops": (0.03, 250000.0), "one_sided": True,
            "bars": (20000.0, 8000.0), "seat": (0.4, 0.35)},
    # The same with the driver on a cushion: a seat mass of 70 kg, 45 kN/m,
    # 900 Ns/m at (0.4, 0.35), coupled to its point on the body.
    "seat_mass": {"rebound_ratio": 2.5, "stops": (0.03, 250000.0), "one_sided": True,
                  "bars": (20000.0, 8000.0), "seat": (0.4, 0.35),
                  "cushion": (70.0, 45000.0, 900.0)},
    # Digressive dampers (knee 0.10 m/s in bump, 0.15 m/s in rebound; slopes
    # above it 0.35 and 0.5 of the low-speed ones), bump and rebound stops.
    "digressive": {"rebound_ratio": 2.5, "knee": (0.10, 0.15), "high_speed": (0.35, 0.5),
                   "stops": (0.03, 250000.0), "rebound_stops": (0.012, 150000.0),
                   "one_sided": True},
}


def rows():
    g = np.zeros((4, 7))
    for w, (s, l) in enumerate(ARMS):
        g[w, 0], g[w, 1], g[w, 2], g[w, 3 + w] = -1.0, s, l, 1.0
    return g


def loads(case=None, design=None):
    """Each tyre's static load: by force balance for the car alone; with a
    seat mass (its weight at its point, statically indeterminate over four
    wheels) from the springs' and tyres' equilibrium, solved here."""
    body_front = M * G * B / (A + B) / 2.0
    body_rear = M * G * A / (A + B) / 2.0
    alone = np.array([body_front + MW * G] * 2 + [body_rear + MW * G] * 2)
    if case is None or "cushion" not in case:
        return alone
    kf, kr, _, _ = design
    k = np.array([kf, kf, kr, kr])
    g = rows()
    kk = sum(k[w] * np.outer(g[w], g[w]) for w in range(4))
    kk[3:, 3:] += KT * np.eye(4)
    for kb, left, right in ((case["bars"][0], 0, 1), (case["bars"][1], 3, 2)):
        gb = g[left] - g[right]
        kk += kb * np.outer(gb, gb)
    sx, sy = case["seat"]
    f = np.zeros(7)
    f[0] = -M * G
    f[3:] = -MW * G
    f += -case["cushion"][0] * G * np.array([1.0, -sy, -sx, 0, 0, 0, 0])
    q = np.linalg.solve(kk, f)
    return -KT * q[3:]


def simulate(design, case, t, u, sub=50):
    kf, kr, cf, cr = design
    k = np.array([kf, kf, kr, kr])
    c = np.array([cf, cf, cr, cr])
    r = case.get("rebound_ratio", 1.0)
    cb, cre = 2.0 * c / (1.0 + r), 2.0 * r * c / (1.0 + r)
    stops = case.get("stops")
    rebound_stops = case.get("rebound_stops")
    knee = case.get("knee")
    high = case.get("high_speed")
    one_sided = case.get("one_sided", False)
    bars = case.get("bars", (0.0, 0.0))
    g = rows()
    load = loads(case, design)
    cushion = case.get("cushion")
    n = 8 if cushion else 7
    masses = [M, IX, IY, MW, MW, MW, MW] + ([cushion[0]] if cushion else [])
    minv = 1.0 / np.array(masses)
    if cushion:
        sx, sy = case["seat"]
        point = np.array([1.0, -sy, -sx, 0, 0, 0, 0])

    def forces(y8, v8, uw):
        q, v = y8[:7], v8[:7]
        out = np.zeros(n)
        delta = g @ q
        rate = g @ v
        coef = np.where(rate > 0.0, cb, cre)
        if knee is None:
            damper = coef * rate
        else:
            vk = np.where(rate > 0.0, knee[0], knee[1])
            h = np.where(rate > 0.0, high[0], high[1])
            a = np.abs(rate)
            damper = coef * np.sign(rate) * np.where(a <= vk, a, vk + h * (a - vk))
        along = k * delta + damper
        if stops is not None:
            along = along + stops[1] * np.maximum(0.0, delta - stops[0])
        if rebound_stops is not None:
            along = along - rebound_stops[1] * np.maximum(0.0, -delta - rebound_stops[0])
        # Bars: ½ k (δ_left − δ_right)², front FL−FR, rear RL−RR.
        f = -(g.T @ along)
        for kb, left, right in ((bars[0], 0, 1), (bars[1], 3, 2)):
            if kb:
                gb = g[left] - g[right]
                f -= kb * (gb @ q) * gb
        tyre = KT * (uw - q[3:])
        if one_sided:
            tyre = np.maximum(tyre, -load)
        f[3:] += tyre
        out[:7] = f
        if cushion:
            # The cushion between the seat mass z and its point p on the body.
            push = cushion[1] * (y8[7] - point @ q) + cushion[2] * (v8[7] - point @ v)
            out[:7] += push * point
            out[7] = -push
        return out, tyre

    def rhs(y, uw):
        q, v = y[:n], y[n:]
        f, _ = forces(q, v, uw)
        return np.concatenate([v, minv * f])

    y = np.zeros(2 * n)
    out = [y.copy()]
    h = (t[1] - t[0]) / sub
    for i in range(len(t) - 1):
        u0, u1 = u[i], u[i + 1]
        for j in range(sub):
            ua = u0 + j / sub * (u1 - u0)
            ub = u0 + (j + 0.5) / sub * (u1 - u0)
            uc = u0 + (j + 1) / sub * (u1 - u0)
            k1 = rhs(y, ua)
            k2 = rhs(y + 0.5 * h * k1, ub)
            k3 = rhs(y + 0.5 * h * k2, ub)
            k4 = rhs(y + h * k3, uc)
            y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y.copy())
    y = np.array(out)
    acc = np.zeros((len(t), n))
    tyres = np.zeros((len(t), 4))
    for i in range(len(t)):
        f, tyre = forces(y[i, :n], y[i, n:], u[i])
        acc[i] = minv * f
        tyres[i] = tyre
    return y, acc, tyres


def summed(signals):
    v = np.sum(signals * signals, axis=1)
    s = np.sum(v) - 0.5 * (v[0] + v[-1])
    return math.sqrt(s / (len(v) - 1))


def metrics(design, case, t, u):
    y, acc, tyres = simulate(design, case, t, u)
    q = y[:, :7]
    tire = q[:, 3:] - u
    delta = q @ rows().T
    load = loads(case, design)
    out = {
        "J1": trapezoid_rms(acc[:, 0]),
        "J2": summed(tire),
        "J3": summed(q[:, 1:3]),
        "rms_suspension_travel": summed(delta),
        "max_suspension_travel": float(np.abs(delta).max()),
        "max_roll": float(np.abs(q[:, 1]).max()),
        "max_pitch": float(np.abs(q[:, 2]).max()),
        "dlc": max(trapezoid_rms(tyres[:, w]) / load[w] for w in range(4)),
        "lift_off": float(np.mean((tire > load / KT).any(axis=1))),
        "max_bump_travel": float(delta.max()),
        "max_rebound_travel": float((-delta).max()),
    }
    if "cushion" in case:
        out["seat_accel"] = trapezoid_rms(acc[:, 7])
    elif "seat" in case:
        sx, sy = case["seat"]
        out["seat_accel"] = trapezoid_rms(acc[:, 0] - sy * acc[:, 1] - sx * acc[:, 2])
    return out


def main():
    t, u = road()
    rows_out = []
    only = sys.argv[1:]
    for cname, case in CASES.items():
        if only and cname not in only:
            continue
        for dname, design in DESIGNS.items():
            row = {"case": cname, "design": dname}
            row.update(metrics(design, case, t, u))
            rows_out.append(row)
    print(json.dumps(rows_out, indent=1))


if __name__ == "__main__":
    main()
