"""Ducted-fan tethered hover pitch-pulse response (paper 000).

Pure functions: numbers, small dataclasses and pandas/xarray objects in, numbers or
xarray objects out.  SI units unless stated; angles in rad inside the functions
(the ``*_deg`` arguments and the dataset variables say degree).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import xarray as xr


def exact_trajectory(M: np.ndarray, x0: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Exact solution x(t_k) = expm(M t_k) x0 of dx/dt = M x on a uniform grid ``t`` (s,
    t[0] = 0), shape (t.size, n), by stepping x_{k+1} = expm(M dt) x_k: one matrix exponential
    instead of one per time, exact up to rounding (about k machine epsilons after k steps).
    A grid that is not uniform (to 1e-9 s) gets one exponential per time."""
    from scipy.linalg import expm

    M, x0, t = np.asarray(M, dtype=float), np.asarray(x0, dtype=float), np.asarray(t, dtype=float)
    out = np.empty((t.size, x0.size))
    if t.size == 0:
        return out
    steps = np.diff(t)
    if t[0] != 0.0 or (steps.size and np.ptp(steps) > 1e-9):
        return np.array([expm(M * tk) @ x0 for tk in t])
    out[0] = x0
    if steps.size:
        phi = expm(M * float(np.mean(steps)))
        for k in range(1, t.size):
            out[k] = phi @ out[k - 1]
    return out


def pitch_pulse_response(A: np.ndarray, B: np.ndarray, K: np.ndarray, states: Sequence[str],
                         inputs: Sequence[str], pulse_deg: float, duration: float, dt: float,
                         method: str = "DOP853", rtol: float = 1e-9, atol: float = 1e-12) -> xr.Dataset:
    """Linear response to an initial pitch disturbance (the paper's 2 deg tethered hover test).

    A (n, n), B (n, m) of dx/dt = A x + B c; K (m, n) of c = -K x; states must contain
    'theta' (rad) and, for the tethered case, 'q'.  x(0) has theta = pulse_deg.
    Cases: ``free`` (all states) and ``tethered`` (pitch only: the tether holds every
    other state at 0, so the [q, theta] rows and columns of A, B and K are kept).
    Loops: ``open`` (c = 0) and ``closed`` (c = -K x).  Integrated by
    scipy.integrate.solve_ivp(method, rtol, atol) and checked against the exact
    solution expm(A_cl t) x0 at every output time (``max_error_vs_expm`` attribute, state
    units), obtained cheaply by stepping with one transition matrix expm(A_cl dt) (see
    ``exact_trajectory``).

    Returns Dataset over (time, case, loop): u, w (m s-1), q (degree s-1), theta
    (degree); over (time, case, input): the closed-loop control deviations (input units).
    """
    from scipy.integrate import solve_ivp

    states = [str(s) for s in states]
    if "theta" not in states or "q" not in states:
        raise ValueError(f"the pitch-pulse model needs states 'q' and 'theta'; it has {states}")
    A, B, K = (np.asarray(x, dtype=float) for x in (A, B, K))
    n = len(states)
    if A.shape != (n, n) or B.shape[0] != n or K.shape != (B.shape[1], n):
        raise ValueError(f"shapes do not agree: A {A.shape}, B {B.shape}, K {K.shape} for {n} states")
    if not (duration > 0 and dt > 0 and dt <= duration):
        raise ValueError(f"ducted.sim needs 0 < dt <= duration, got dt={dt}, duration={duration}")
    t = np.round(np.arange(0.0, duration + 0.5 * dt, dt), 12)
    iq, it = states.index("q"), states.index("theta")
    keep = {"free": list(range(n)), "tethered": [iq, it]}
    loops = ("open", "closed")
    X = np.zeros((t.size, 2, 2, n))
    U = np.zeros((t.size, 2, B.shape[1]))
    err = 0.0
    for ci, case in enumerate(keep):
        idx = keep[case]
        Ar, Br, Kr = A[np.ix_(idx, idx)], B[idx, :], K[:, idx]
        x0 = np.zeros(len(idx))
        x0[idx.index(it)] = math.radians(pulse_deg)
        for li, loop in enumerate(loops):
            M = Ar - Br @ Kr if loop == "closed" else Ar
            sol = solve_ivp(lambda _t, x: M @ x, (0.0, t[-1]), x0, method=method, t_eval=t,
                            rtol=rtol, atol=atol)
            if not sol.success:
                raise ValueError(f"solve_ivp failed for the {case} {loop}-loop case: {sol.message}")
            exact = exact_trajectory(M, x0, t)
            err = max(err, float(np.max(np.abs(sol.y.T - exact))))
            X[:, ci, li][:, idx] = sol.y.T
            if loop == "closed":
                U[:, ci, :] = -(Kr @ sol.y).T
    conv = {"u": (1.0, "m s-1", "forward speed deviation"), "w": (1.0, "m s-1", "vertical speed deviation"),
            "q": (180 / math.pi, "degree s-1", "pitch rate deviation"), "theta": (180 / math.pi, "degree", "pitch attitude deviation")}
    data = {}
    for j, s in enumerate(states):
        f, u, ln = conv.get(s, (1.0, "state unit", s))
        data[s] = xr.Variable(("time", "case", "loop"), X[..., j] * f, {"units": u, "long_name": ln})
    data["control"] = xr.Variable(("time", "case", "input"), U,
                                  {"units": "input unit (input_unit)", "long_name": "closed-loop control deviation -K x"})
    coords = {"time": xr.Variable(("time",), t, {"units": "s", "long_name": "time"}),
              "case": xr.Variable(("case",), np.array(list(keep)), {"long_name": "free hover | pitch-only tether"}),
              "loop": xr.Variable(("loop",), np.array(loops), {"long_name": "open loop | LQR closed loop"}),
              "input": xr.Variable(("input",), np.array([str(c) for c in inputs]), {"long_name": "control input"})}
    return xr.Dataset(data, coords=coords, attrs={
        "integrator": f"scipy.integrate.solve_ivp method={method} rtol={rtol:g} atol={atol:g}",
        "max_error_vs_expm": err, "pulse_deg": pulse_deg,
        "disturbance": "initial pitch attitude deviation theta(0) = pulse_deg, all other states 0"})
