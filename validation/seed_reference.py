#!/usr/bin/env python3
"""Independent reference for the seed ascent: the seed paper's MATLAB appendix code rewritten
with SciPy's DOP853 (rtol = atol = 1e-12) and exact event location.

It shares no code with `ascent`: frame, guidance and events are written from the paper alone, in
the seed's own frame (launch at (0, R, 0), Mars rotating clockwise about z). `ascent`'s test
`crates/ascent/tests/it/seed_reference.rs` holds the numbers this script printed.

    pip install numpy scipy && python3 validation/seed_reference.py
"""
import json
import sys

import numpy as np
from scipy.integrate import solve_ivp

R = 3396.19e3
MU = 4.28283e13
OMEGA = 2 * np.pi / 88560.0
V_ROT = 2 * np.pi * R / 88560.0
VE = 9.806 * 465.5
F1, F2 = 6 * 110100.0, 2 * 110100.0
M01, M02 = 99958.0, 42982.0
TB1, TB2 = 332.7, 316.0
G_SURF = MU / R**2
TOL = dict(rtol=1e-12, atol=1e-12, method="DOP853")


def gravity(r):
    return -MU * r / np.linalg.norm(r) ** 3


def v_ground(y):
    th = np.arctan2(y[0], y[1])
    return y[3:6] - V_ROT * np.array([np.cos(th), -np.sin(th), 0.0])


def v_air(y):
    # The air co-rotates with Mars at the vehicle's own position: v - w x r, w = (0, 0, -OMEGA)
    # in this frame (the pad (0, R, 0) moves at (V_ROT, 0, 0)).
    return y[3:6] - OMEGA * np.array([y[1], -y[0], 0.0])


def gamma_ground(y):
    rh = y[:3] / np.linalg.norm(y[:3])
    vg = v_ground(y)
    return np.arctan2(np.linalg.norm(np.cross(rh, vg)), rh @ vg)


def density(h):
    t = -31 - 0.000998 * h if h < 7000 else -23.4 - 0.00222 * h
    t = max(t, -273.1)
    p = 0.699 * np.exp(-0.00009 * h)
    return 0.0 if h >= 100e3 else p / (0.1921 * (t + 273.1))


def fly(pitch_deg, target_km):
    pitch = np.radians(pitch_deg)
    alt_des = target_km * 1e3
    r_des = R + alt_des
    v_des = np.sqrt(MU / r_des)

    def stage1(direction):
        def f(t, y):
            that = direction(y)
            return np.r_[y[3:6], gravity(y[:3]) + F1 / y[6] * that, -F1 / VE]
        return f

    vertical = stage1(lambda y: np.array([0.0, 1.0, 0.0]))
    pitchover = stage1(lambda y: np.array([np.sin(pitch), np.cos(pitch), 0.0]))
    turn = stage1(lambda y: v_ground(y) / np.linalg.norm(v_ground(y)))

    def rise(t, y):
        return np.linalg.norm(y[:3]) - R - 100.0
    rise.terminal, rise.direction = True, 1

    def tilt(t, y):
        return gamma_ground(y) - pitch
    tilt.terminal, tilt.direction = True, 1

    y0 = np.array([0.0, R, 0.0, V_ROT, 0.0, 0.0, M01])
    a = solve_ivp(vertical, (0, TB1), y0, events=rise, dense_output=True, **TOL)
    t_po, y_po = a.t_events[0][0], a.y_events[0][0]
    b = solve_ivp(pitchover, (t_po, TB1), y_po, events=tilt, dense_output=True, **TOL)
    t_gt, y_gt = b.t_events[0][0], b.y_events[0][0]
    c = solve_ivp(turn, (t_gt, TB1), y_gt, dense_output=True, **TOL)
    y_meco = c.y[:, -1]

    # Max Q of stage 1 with the seed atmosphere and the air-relative speed |v - w x r| (the
    # seed's own q, against the surface point below, is 1.1 Pa higher).
    best = (0.0, 0.0, 0.0)
    for seg in (a, b, c):
        ts = np.linspace(seg.t[0], seg.t[-1], max(2, int((seg.t[-1] - seg.t[0]) / 0.001)))
        ys = seg.sol(ts)
        for i, t in enumerate(ts):
            y = ys[:, i]
            h = np.linalg.norm(y[:3]) - R
            q = 0.5 * density(h) * np.linalg.norm(v_air(y)) ** 2
            if q > best[0]:
                best = (q, h, t)

    def stage2(c_on):
        def f(t, y):
            r, v = y[:3], y[3:6]
            rn = np.linalg.norm(r)
            rh = r / rn
            th = np.arctan2(r[0], r[1])
            gam = np.arccos(np.clip(rh @ v / np.linalg.norm(v), -1, 1))
            u, w = np.linalg.norm(v) * np.sin(gam), np.linalg.norm(v) * np.cos(gam)
            tau = VE / (F2 / M02)
            q = (v_des - u) / VE
            p = 1 - np.exp(-q)
            dt = p * (tau - t)
            cc = (q - p) / (q - p - 0.5 * q * p) if c_on else 0.0
            p1 = VE * dt / (tau - t)
            p2 = -w + G_SURF * dt + cc * ((alt_des - (rn - R)) / dt - w / 2)
            chi = np.arctan2(p2, p1)
            that = np.array([np.cos(th - chi), -np.sin(th - chi), 0.0])
            return np.r_[v, gravity(r) + F2 / y[6] * that, -F2 / VE]
        return f

    def energy(t, y):
        return y[3:6] @ y[3:6] / 2 - MU / np.linalg.norm(y[:3]) + MU / (2 * r_des)
    energy.terminal, energy.direction = True, 1

    def freeze(t, y):
        r, v = y[:3], y[3:6]
        rh = r / np.linalg.norm(r)
        u = np.linalg.norm(v - (rh @ v) * rh)
        q = (v_des - u) / VE
        return (1 - np.exp(-q)) * (VE / (F2 / M02) - t) - 30.0
    freeze.terminal, freeze.direction = True, -1

    y20 = y_meco.copy()
    y20[6] = M02
    d = solve_ivp(stage2(True), (0, TB2), y20, events=[energy, freeze], **TOL)
    out = {"pitch_deg": pitch_deg, "target_altitude_km": target_km,
           "pitchover_time_s": t_po, "gravity_turn_time_s": t_gt,
           "meco_altitude_km": (np.linalg.norm(y_meco[:3]) - R) / 1e3,
           "meco_speed_m_s": np.linalg.norm(y_meco[3:6]),
           "max_q_pa": best[0], "max_q_altitude_km": best[1] / 1e3, "max_q_time_s": best[2]}
    if len(d.t_events[0]):
        t_s, y_s = d.t_events[0][0], d.y_events[0][0]
    elif len(d.t_events[1]):
        e = solve_ivp(stage2(False), (d.t_events[1][0], TB2), d.y_events[1][0],
                      events=[energy], **TOL)
        if len(e.t_events[0]):
            t_s, y_s = e.t_events[0][0], e.y_events[0][0]
        else:
            t_s, y_s = e.t[-1], e.y[:, -1]
            out["propellant_exhausted"] = True
    else:
        t_s, y_s = d.t[-1], d.y[:, -1]
        out["propellant_exhausted"] = True
    r, v = y_s[:3], y_s[3:6]
    en = v @ v / 2 - MU / np.linalg.norm(r)
    sma = -MU / (2 * en)
    h = np.linalg.norm(np.cross(r, v))
    ecc = np.sqrt(max(0.0, 1 + 2 * h * h * en / MU**2))
    out.update({"seco_time_s": t_s + TB1, "seco_mass_kg": y_s[6],
                "seco_altitude_km": (np.linalg.norm(r) - R) / 1e3,
                "seco_speed_m_s": np.linalg.norm(v),
                "periapsis_altitude_km": (sma * (1 - ecc) - R) / 1e3,
                "apoapsis_altitude_km": (sma * (1 + ecc) - R) / 1e3,
                "eccentricity": ecc,
                "delta_v_m_s": VE * np.log(M01 / y_meco[6]) + VE * np.log(M02 / y_s[6])})
    return out


if __name__ == "__main__":
    cases = [(4.35, 200.0), (4.0, 200.0), (5.0, 250.0), (4.6, 150.0), (3.5, 200.0), (6.0, 200.0)]
    json.dump([fly(p, h) for p, h in cases], sys.stdout, indent=1)
    print()
