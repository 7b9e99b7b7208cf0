"""The power limit as a result (issue 19): the highest airspeed with a powered steady state.

Sec. 3.0: "no steady state could be reached at 14 m s-1 and beyond, because of power limitation".
With the blade-element propeller and DC motors at constant voltage (:mod:`vtolstudy.vertigo.bladeelement`)
a tunnel (or trim) state exists as an equilibrium of forces at any speed, but it is powered only
while the throttle it needs, U_m / U_bat, is at most 1. :func:`find_power_limit` looks for the
first throttle-1 crossing anywhere on the sweep (issue 29: the search before looked only beyond the
last grid point, so a limit inside the grid was reported as none) and, when the whole grid is
powered, continues the sweep beyond it (:func:`continue_to_limit`); the crossing is located by
brentq on the throttle of the solved state. The actuator disk has no limit (its power is an output,
unbounded): the functions say so.
"""
from __future__ import annotations

import math

import numpy as np

#: m s-1, how far the power-limit search continues a sweep beyond its grid (tunnel stage, propagation)
V_MAX_SEARCH = 40.0


def _throttle(z, V, p):
    from .bladeelement import electrical_power_be

    T, a, w = z[0], z[1], z[4]
    return float(np.real(electrical_power_be(p.propeller, p.motor, T, V, a, w, p.rho)["throttle"]))


def _locate(solve, throttle_of, Va, za, ta, Vb, zb, tb):
    """The throttle-1 speed between a powered state (Va, za, throttle ta <= 1) and an unpowered one
    (Vb, zb, tb >= 1): brentq on the throttle of the state solved from the interpolated guess; a
    failed solve inside the bracket falls back to linear interpolation of the throttle (said so)."""
    from scipy.optimize import brentq

    if ta == 1.0:
        return float(Va), f"the throttle reaches 1 at {Va:.3f} m/s"
    if tb == 1.0:
        return float(Vb), f"the throttle reaches 1 at {Vb:.3f} m/s"

    def g(v):
        q = solve(v, za + (zb - za) * (v - Va) / (Vb - Va))
        return (throttle_of(q.z, v) if q.converged else math.nan) - 1.0

    try:
        Vl = float(brentq(g, Va, Vb, xtol=1e-6))
        return Vl, f"the throttle reaches 1 at {Vl:.3f} m/s"
    except ValueError:   # a NaN inside the bracket: linear interpolation of the throttle
        Vl = float(Va + (1.0 - ta) * (Vb - Va) / (tb - ta))
        return Vl, f"the throttle reaches 1 near {Vl:.3f} m/s (interpolated)"


def _empty(V_limit, reason, **extra):
    out = {"V": np.array([]), "throttle": np.array([]), "power": np.array([]), "alpha": np.array([]),
           "converged": np.array([], dtype=bool), "V_limit": V_limit, "reason": reason}
    out.update(extra)
    return out


def find_power_limit(points, solve, p, step: float, V_max: float, throttle_of=None, continue_fn=None):
    """The first throttle-1 crossing of a sweep, wherever it lies (issue 29).

    ``points``: the sweep's TrimPoints in increasing V (unconverged ones are skipped, not bridged
    silently: the bracket is between consecutive *converged* points); ``solve(V, guess) -> TrimPoint``
    solves one point; ``throttle_of(z, V) -> float`` (default: the blade-element motor throttle of
    ``p``). Cases: the first converged point already needs a throttle above 1 (no powered state on
    the sweep: V_limit nan, said so); a crossing between two grid points or at a grid point (brentq
    between them; ``where`` = "grid"); the whole grid powered: :func:`continue_to_limit` beyond the
    last converged point (``where`` = "continuation", or "none" when the throttle stays below 1 up
    to V_max). Returns the dict of :func:`continue_to_limit` plus ``where`` and ``bracket`` (m s-1,
    the two speeds the crossing lies between; nan, nan when none)."""
    if throttle_of is None:
        if p.power_model != "blade_element":
            raise ValueError("the power limit needs vertigo.propulsion.propeller_model: blade_element")
        throttle_of = lambda z, V: _throttle(z, V, p)
    ok = [pt for pt in points if pt.converged]
    if not ok:
        raise ValueError("the power-limit search needs at least one converged point of the sweep")
    nan2 = (math.nan, math.nan)
    thr = [throttle_of(pt.z, pt.V) for pt in ok]
    if thr[0] > 1.0:
        return _empty(math.nan, f"the throttle already exceeds 1 at the first converged point {ok[0].V:g} m/s "
                                f"(no powered steady state on the sweep)", where="start", bracket=nan2)
    for i in range(1, len(ok)):
        if thr[i] >= 1.0:
            a, b = ok[i - 1], ok[i]
            Vl, reason = _locate(solve, throttle_of, a.V, np.asarray(a.z, float), thr[i - 1],
                                 b.V, np.asarray(b.z, float), thr[i])
            return _empty(Vl, reason + f" (inside the sweep's grid, between {a.V:g} and {b.V:g} m/s)",
                          where="grid", bracket=(float(a.V), float(b.V)))
    if thr[0] == 1.0:
        return _empty(float(ok[0].V), f"the throttle reaches 1 at {ok[0].V:.3f} m/s", where="grid",
                      bracket=(float(ok[0].V), float(ok[0].V)))
    res = (continue_fn or continue_to_limit)(solve, ok[-1].V, ok[-1].z, p, step, V_max, throttle_of=throttle_of)
    res["where"] = "continuation" if math.isfinite(res["V_limit"]) else "none"
    if "bracket" not in res:
        res["bracket"] = nan2
    return res


def continue_to_limit(solve, V0: float, z0, p, step: float, V_max: float, throttle_of=None):
    """Continue a sweep from the converged state ``z0`` at ``V0`` (m s-1) in steps of ``step`` up to
    ``V_max`` until the throttle needed exceeds 1.

    ``solve(V, guess) -> TrimPoint`` solves one point (trim or tunnel). Returns dict: ``V`` (the
    continuation speeds), ``throttle``, ``power`` (W), ``alpha`` (degree), ``converged`` (arrays), and
    ``V_limit`` (m s-1: the speed where the throttle reaches 1, by brentq between the last two
    points; nan when none up to V_max or when the continuation fails first), ``reason`` (text),
    ``bracket`` (the two speeds of the crossing). ``throttle_of(z, V)``: default the blade-element
    motor throttle of ``p``; ``power`` is then the electrical power (nan with a custom throttle)."""
    from .bladeelement import electrical_power_be

    if throttle_of is None:
        if p.power_model != "blade_element":
            raise ValueError("the power limit needs vertigo.propulsion.propeller_model: blade_element")
        throttle_of = lambda z, V: _throttle(z, V, p)
        power_of = lambda z, V: float(np.real(electrical_power_be(p.propeller, p.motor, z[0], V, z[1], z[4], p.rho)["P_el"]))
    else:
        power_of = lambda z, V: math.nan
    Vs, thr, pw, al, conv = [], [], [], [], []
    prev = (V0, np.asarray(z0, dtype=float), throttle_of(z0, V0))
    if prev[2] > 1:
        return {"V": np.array([]), "throttle": np.array([]), "power": np.array([]), "alpha": np.array([]),
                "converged": np.array([], dtype=bool), "V_limit": math.nan,
                "reason": f"the throttle already exceeds 1 at the start speed {V0:g} m/s", "bracket": (math.nan, math.nan)}
    good = [prev[:2]]
    V = V0
    bracket = (math.nan, math.nan)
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
        t = throttle_of(pt.z, V)
        thr.append(t), pw.append(power_of(pt.z, V)), al.append(math.degrees(pt.z[1]))
        if t >= 1:
            Va, za = good[-1]
            ta = thr[-2] if len(thr) >= 2 else throttle_of(za, Va)
            V_limit, reason = _locate(solve, throttle_of, Va, za, ta, V, np.asarray(pt.z, float), t)
            bracket = (float(Va), float(V))
            break
        good.append((V, pt.z))
    return {"V": np.array(Vs), "throttle": np.array(thr), "power": np.array(pw), "alpha": np.array(al),
            "converged": np.array(conv, dtype=bool), "V_limit": V_limit, "reason": reason, "bracket": bracket}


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
                                   "reason": result["reason"], "continuation_step": grid_step,
                                   "found_on": result.get("where", "continuation"),
                                   "bracket": [float(b) for b in result.get("bracket", (math.nan, math.nan))]}),
        "V_max_powered": ((), math.floor(Vl + 1e-9) if math.isfinite(Vl) else math.nan,
                          {"units": "m s-1", "long_name": "highest whole airspeed (sec. 3.0: 1 m s-1 interval) with a powered steady state"}),
    }
