"""The power limit as a result (issue 19): the highest airspeed with a powered steady state.

Sec. 3.0: "no steady state could be reached at 14 m s-1 and beyond, because of power limitation".
With the blade-element propeller and DC motors at constant voltage (:mod:`vtolstudy.vertigo.bladeelement`)
a tunnel (or trim) state exists as an equilibrium of forces at any speed, but it is powered only
while the throttle it needs, U_m / U_bat, is at most 1. This module continues a sweep beyond its
grid until the throttle crosses 1 and locates the crossing (brentq on the throttle of the solved
state). The actuator disk has no limit (its power is an output, unbounded): the functions say so.
"""
from __future__ import annotations

import math

import numpy as np


def _throttle(z, V, p):
    from .bladeelement import electrical_power_be

    T, a, w = z[0], z[1], z[4]
    return float(np.real(electrical_power_be(p.propeller, p.motor, T, V, a, w, p.rho)["throttle"]))


def continue_to_limit(solve, V0: float, z0, p, step: float, V_max: float):
    """Continue a sweep from the converged state ``z0`` at ``V0`` (m s-1) in steps of ``step`` up to
    ``V_max`` until the throttle needed exceeds 1.

    ``solve(V, guess) -> TrimPoint`` solves one point (trim or tunnel). Returns dict: ``V`` (the
    continuation speeds), ``throttle``, ``power`` (W), ``alpha`` (degree), ``converged`` (arrays), and
    ``V_limit`` (m s-1: the speed where the throttle reaches 1, by brentq between the last two
    points; nan when none up to V_max or when the continuation fails first), ``reason`` (text)."""
    from scipy.optimize import brentq

    from .bladeelement import electrical_power_be

    if p.power_model != "blade_element":
        raise ValueError("the power limit needs vertigo.propulsion.propeller_model: blade_element")
    Vs, thr, pw, al, conv = [], [], [], [], []
    prev = (V0, np.asarray(z0, dtype=float), _throttle(z0, V0, p))
    if prev[2] > 1:
        return {"V": np.array([]), "throttle": np.array([]), "power": np.array([]), "alpha": np.array([]),
                "converged": np.array([], dtype=bool), "V_limit": math.nan,
                "reason": f"the throttle already exceeds 1 at the start speed {V0:g} m/s"}
    good = [prev[:2]]
    V = V0
    V_limit, reason = math.nan, f"the throttle stays below 1 up to {V_max:g} m/s"
    while V + step <= V_max + 1e-9:
        V = round(V + step, 10)
        if len(good) >= 2:
            (V1, z1), (V2, z2) = good[-2], good[-1]
            guess = z2 + (z2 - z1) * (V - V2) / (V2 - V1)
        else:
            guess = good[-1][1]
        pt = solve(V, guess)
        if not pt.converged:
            pt2 = solve(V, good[-1][1])
            pt = pt2 if pt2.converged else pt
        Vs.append(V)
        conv.append(bool(pt.converged))
        if not pt.converged:
            thr.append(math.nan), pw.append(math.nan), al.append(math.nan)
            reason = f"the continuation did not converge at {V:g} m/s before the throttle reached 1"
            break
        st = electrical_power_be(p.propeller, p.motor, pt.z[0], V, pt.z[1], pt.z[4], p.rho)
        t = float(np.real(st["throttle"]))
        thr.append(t), pw.append(float(np.real(st["P_el"]))), al.append(math.degrees(pt.z[1]))
        if t > 1:
            Va, za, ta = good[-1][0], good[-1][1], None

            def g(v):
                q = solve(v, za + (pt.z - za) * (v - Va) / (V - Va))
                return (_throttle(q.z, v, p) if q.converged else math.nan) - 1.0

            try:
                V_limit = float(brentq(g, Va, V, xtol=1e-6))
                reason = f"the throttle reaches 1 at {V_limit:.3f} m/s"
            except ValueError:   # a NaN end: fall back to linear interpolation of the throttle
                ta = thr[-2] if len(thr) >= 2 else _throttle(za, Va, p)
                V_limit = float(Va + (1.0 - ta) * (V - Va) / (t - ta))
                reason = f"the throttle reaches 1 near {V_limit:.3f} m/s (interpolated)"
            break
        good.append((V, pt.z))
    return {"V": np.array(Vs), "throttle": np.array(thr), "power": np.array(pw), "alpha": np.array(al),
            "converged": np.array(conv, dtype=bool), "V_limit": V_limit, "reason": reason}


def limit_variables(result: dict, grid_step: float) -> dict:
    """xarray-ready variables of :func:`continue_to_limit`: over dim ``V_continued`` and the scalars
    ``V_power_limit`` (m s-1) and ``V_max_powered`` (m s-1: the highest speed on the sec. 3.0 1 m/s
    interval with a powered steady state, floor(V_limit)). Returns {name: (dims, values, attrs)}."""
    Vl = result["V_limit"]
    d = ("V_continued",)
    return {
        "throttle_continued": (d, result["throttle"], {"units": "1", "long_name": "throttle needed beyond the sweep's grid (continuation)"}),
        "power_continued": (d, result["power"], {"units": "W", "long_name": "electrical power beyond the sweep's grid (continuation)"}),
        "alpha_continued": (d, result["alpha"], {"units": "degree", "long_name": "alpha beyond the sweep's grid (continuation)"}),
        "converged_continued": (d, result["converged"], {"units": "1", "long_name": "continuation point converged"}),
        "V_power_limit": ((), Vl, {"units": "m s-1", "long_name": "airspeed where the throttle needed reaches 1 (the motors' voltage limit)",
                                   "reason": result["reason"], "continuation_step": grid_step}),
        "V_max_powered": ((), math.floor(Vl + 1e-9) if math.isfinite(Vl) else math.nan,
                          {"units": "m s-1", "long_name": "highest whole airspeed (sec. 3.0: 1 m s-1 interval) with a powered steady state"}),
    }
