"""Ducted-fan hover balance and identification of the mass and arm ratio (paper 000).

Pure functions: numbers, small dataclasses and pandas/xarray objects in, numbers or
xarray objects out.  SI units unless stated; angles in rad inside the functions
(the ``*_deg`` arguments and the dataset variables say degree).

Hover balance (paper, "Hover Equilibrium")
------------------------------------------
Body axes, pitch theta (nose up > 0), duct deflection theta_duct from the body x
axis (90 deg = thrust straight up along -z), fan thrust along -z at arm l_fan
ahead of the CG, duct at arm l_duct behind it::

    T_duct cos(theta_duct)             = m g sin(theta)
    T_fan + T_duct sin(theta_duct)     = m g cos(theta)
    T_fan l_fan                        = T_duct l_duct sin(theta_duct)

Only the ratio ``k = l_fan / l_duct`` enters.  Closed form:
``T_fan = m g cos(theta) / (1 + k)``, ``T_duct sin(theta_duct) = k T_fan``,
``T_duct cos(theta_duct) = m g sin(theta)``.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import xarray as xr
from scipy.optimize import least_squares, root


def hover_residuals(x, theta: float, m: float, k: float, g: float) -> np.ndarray:
    """Residuals (N) of the three hover equations (the moment one divided by l_duct).

    x = (T_fan N, T_duct N, theta_duct rad); theta (rad); m (kg); k = l_fan/l_duct (1); g (m s-2)."""
    T_f, T_d, th_d = x
    return np.array([
        T_d * math.cos(th_d) - m * g * math.sin(theta),
        T_f + T_d * math.sin(th_d) - m * g * math.cos(theta),
        T_f * k - T_d * math.sin(th_d),
    ])


def hover_balance_closed_form(theta_deg, m: float, k: float, g: float) -> dict:
    """Closed-form hover solution over pitch (degree, any shape).

    Returns dict of arrays: T_fan (N), T_duct (N), theta_duct (degree, atan2 branch in (0, 180))."""
    th = np.radians(np.asarray(theta_deg, dtype=float))
    T_f = m * g * np.cos(th) / (1.0 + k)
    s = k * T_f                   # T_duct sin(theta_duct)
    c = m * g * np.sin(th)        # T_duct cos(theta_duct)
    return {"T_fan": T_f, "T_duct": np.hypot(s, c), "theta_duct": np.degrees(np.arctan2(s, c))}


def _check_mass_ratio(m: float, k: float) -> None:
    if not (np.isfinite(m) and m > 0):
        raise ValueError(f"mass must be finite and > 0 kg, got {m}")
    if not (np.isfinite(k) and k > 0):
        raise ValueError(f"arm ratio l_fan/l_duct must be finite and > 0, got {k}")


def pitch_grid(start: float, stop: float, step: float) -> np.ndarray:
    """Pitch sweep start..stop (degree, inclusive) by step, rounded to 1e-9 deg."""
    if not step > 0:
        raise ValueError(f"ducted.hover.theta_step must be > 0 degree, got {step}")
    if not stop >= start:
        raise ValueError(f"ducted.hover.theta_stop ({stop}) must be >= theta_start ({start})")
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    return np.round(start + step * np.arange(n), 9)


def solve_hover_sweep(theta_deg: Sequence[float], m: float, k: float, g: float,
                      theta_duct_limits_deg: tuple[float, float] = (0.0, 90.0),
                      tol: float = 1e-10) -> xr.Dataset:
    """Hover balance over pitch by continuation (scipy.optimize.root, hybr).

    The first point starts from the zero-pitch solution (T_fan = mg/(1+k),
    T_duct = k mg/(1+k), theta_duct = 90 deg); each next one from the previous.

    Returns Dataset over ``theta`` (degree): T_fan, T_duct (N), theta_duct
    (degree), residual (N, 2-norm), converged (bool).
    Raises ValueError naming the pitch when a converged theta_duct leaves the
    allowed deflection range or a thrust is negative."""
    _check_mass_ratio(m, k)
    lo, hi = map(float, theta_duct_limits_deg)
    if not lo < hi:
        raise ValueError(f"theta_duct limits must satisfy min < max, got {theta_duct_limits_deg}")
    th = np.asarray(theta_deg, dtype=float)
    if th.ndim != 1 or th.size == 0:
        raise ValueError("the pitch sweep must be a non-empty 1-D list of angles")
    if np.any(np.abs(th) >= 90):
        raise ValueError(f"hover pitch must be within (-90, 90) degree, got {th.min()}..{th.max()}")
    x = np.array([m * g / (1 + k), k * m * g / (1 + k), math.pi / 2])
    res = {k_: np.full(th.size, np.nan) for k_ in ("T_fan", "T_duct", "theta_duct", "residual")}
    conv = np.zeros(th.size, dtype=bool)
    for i, t in enumerate(th):
        sol = root(hover_residuals, x, args=(math.radians(t), m, k, g), method="hybr", tol=1e-14)
        r = float(np.linalg.norm(hover_residuals(sol.x, math.radians(t), m, k, g)))
        T_f, T_d, th_d = sol.x
        if T_d < 0:          # the same force with the opposite sign convention
            T_d, th_d = -T_d, th_d + math.pi
        th_d_deg = (math.degrees(th_d) + 180.0) % 360.0 - 180.0
        ok = bool(np.all(np.isfinite(sol.x)) and r <= tol)   # hybr may flag 'no progress' at an exact start
        if ok:
            if T_f < 0:
                raise ValueError(f"hover balance at theta={t:g} deg needs a negative fan thrust ({T_f:.3g} N)")
            if not (lo - 1e-9 <= th_d_deg <= hi + 1e-9):
                raise ValueError(f"hover balance at theta={t:g} deg needs theta_duct={th_d_deg:.2f} deg, outside "
                                 f"the allowed deflection {lo:g}..{hi:g} deg (ducted.hover.theta_duct_min/max); "
                                 f"narrow the pitch range (theta_start/theta_stop) or widen the limits")
            x = np.array([T_f, T_d, math.radians(th_d_deg)])
        res["T_fan"][i], res["T_duct"][i], res["theta_duct"][i], res["residual"][i] = T_f, T_d, th_d_deg, r
        conv[i] = ok
    v = lambda a, u, ln: xr.Variable(("theta",), a, {"units": u, "long_name": ln})
    return xr.Dataset(
        {"T_fan": v(res["T_fan"], "N", "lift-fan thrust at hover balance"),
         "T_duct": v(res["T_duct"], "N", "thrust-duct thrust at hover balance"),
         "theta_duct": v(res["theta_duct"], "degree", "thrust-duct deflection from the body x axis"),
         "residual": v(res["residual"], "N", "2-norm of the three hover-balance residuals"),
         "converged": v(conv, "1", "root found with residual 2-norm <= tolerance")},
        coords={"theta": xr.Variable(("theta",), th, {"units": "degree", "long_name": "pitch attitude"})},
        attrs={"solver": "scipy.optimize.root (hybr) with continuation in theta", "residual_tolerance": tol})


def identify_mass_ratio(T_fan: tuple[float, float], T_duct: tuple[float, float],
                        theta_duct_deg: tuple[float, float], g: float, theta_deg: float = 0.0,
                        x0: tuple[float, float] = (9.0, 0.3),
                        bounds: tuple[tuple[float, float], tuple[float, float]] = ((0.1, 1000.0), (1e-3, 100.0))) -> dict:
    """Mass m and arm ratio k = l_fan/l_duct from a published hover state.

    Each target is (value, half-width of its printed precision); the standard
    uncertainty of a rounded number is half-width/sqrt(3) (rectangular, GUM).
    The three hover-balance residuals r(m, k; data) are whitened by their
    covariance J_d S_d J_d^T propagated from the data uncertainties (generalised
    least squares, scipy.optimize.least_squares, two passes so the weights use
    the fitted k).  At theta = 0 the first equation is 0 = 0 in (m, k): it adds
    nothing and the fit is exact (cost ~ 0).

    Returns dict: mass (kg), ratio (1), mass_stderr, ratio_stderr, corr, cost (1,
    0.5 sum of whitened residuals^2), residuals (N), whitened (1), jac_rank,
    n_equations, n_params, success, message.
    """
    Tf, sTf = map(float, T_fan)
    Td, sTd = map(float, T_duct)
    thd, sthd = math.radians(theta_duct_deg[0]), math.radians(theta_duct_deg[1])
    th = math.radians(theta_deg)
    for name, val, s in (("T_fan", Tf, sTf), ("T_duct", Td, sTd), ("theta_duct", thd, sthd)):
        if not (np.isfinite(val) and np.isfinite(s) and s > 0):
            raise ValueError(f"identification target {name} needs a finite value and a tolerance > 0, got {val}, {s}")
    sd = np.array([sTf, sTd, sthd]) / math.sqrt(3.0)

    def resid(p):
        m, k = p
        return hover_residuals((Tf, Td, thd), th, m, k, g)

    def whitener(k):
        Jd = np.array([[0.0, math.cos(thd), -Td * math.sin(thd)],
                       [1.0, math.sin(thd), Td * math.cos(thd)],
                       [k, -math.sin(thd), -Td * math.cos(thd)]])
        S = Jd @ np.diag(sd ** 2) @ Jd.T
        L = np.linalg.cholesky(S)
        return np.linalg.inv(L)

    p = np.array(x0, dtype=float)
    lb, ub = zip(*bounds)
    for _ in range(2):
        W = whitener(p[1])
        sol = least_squares(lambda q: W @ resid(q), p, bounds=(lb, ub), method="trf",
                            x_scale="jac", xtol=1e-15, ftol=1e-15, gtol=1e-15)
        p = sol.x
    J = sol.jac
    rank = int(np.linalg.matrix_rank(J))
    cov = np.linalg.pinv(J.T @ J)
    se = np.sqrt(np.diag(cov))
    corr = float(cov[0, 1] / (se[0] * se[1])) if np.all(se > 0) else float("nan")
    return {"mass": float(p[0]), "ratio": float(p[1]), "mass_stderr": float(se[0]), "ratio_stderr": float(se[1]),
            "corr": corr, "cost": float(sol.cost), "residuals": resid(p), "whitened": W @ resid(p),
            "jac_rank": rank, "n_equations": 3, "n_params": 2, "success": bool(sol.success),
            "message": str(sol.message)}


