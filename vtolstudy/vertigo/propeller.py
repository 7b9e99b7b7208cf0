"""McCormick's actuator disk at incidence (paper 001, sec. 4.1, eqs. 4-8).

Notation: T thrust (N), V freestream speed (m s-1), alpha angle between the
freestream and the thrust line (rad, 0..pi/2), rho (kg m-3), A disk area (m2).
"""
from __future__ import annotations

import math

import numpy as np


def hover_induced_velocity(T, rho, A):
    """w0 = sqrt(T / (2 rho A)), eq. (7) (m s-1)."""
    T = np.asarray(T, dtype=float)
    return np.sqrt(T / (2.0 * rho * A))


def quartic_residual(x, v, alpha):
    """Residual of eq. (8) in x = w/w0 and v = V/w0: x^4 + 2 v cos(a) x^3 + v^2 x^2 - 1."""
    c = np.cos(alpha)
    return x**4 + 2.0 * v * c * x**3 + v**2 * x**2 - 1.0


def induced_ratio_closed_form(v, alpha_deg: float):
    """The 'obvious' roots of eq. (8) at 0 and 90 deg.

    alpha = 0 : x (x + v) = 1  ->  x = (sqrt(v^2 + 4) - v) / 2
    alpha = 90: x^2 (x^2 + v^2) = 1 -> x^2 = (sqrt(v^4 + 4) - v^2) / 2
    """
    v = np.asarray(v, dtype=float)
    if alpha_deg == 0:
        return 2.0 / (np.sqrt(v**2 + 4.0) + v)  # same as (sqrt(v^2+4)-v)/2, no cancellation
    if alpha_deg == 90:
        return np.sqrt(2.0 / (np.sqrt(v**4 + 4.0) + v**2))
    raise ValueError("closed forms exist only for alpha = 0 or 90 deg")


def _root_scalar(v: float, c: float, iters: int) -> float:
    """Newton from the 90-deg root (an upper bound) for one (v, cos alpha): monotone convergence."""
    x = math.sqrt(2.0 / (math.sqrt(v**4 + 4.0) + v**2))
    lo = 2.0 / (math.sqrt(v * v + 4.0) + v)  # the 0-deg root: a lower bound
    for _ in range(iters):
        f = x**4 + 2 * v * c * x**3 + v * v * x * x - 1.0
        df = 4 * x**3 + 6 * v * c * x * x + 2 * v * v * x
        xn = x - f / df
        if xn < lo:  # cannot happen in exact arithmetic; guard against rounding
            xn = 0.5 * (lo + x)
        if abs(xn - x) <= 2e-16 * x:
            return xn
        x = xn
    return x


def induced_ratio(v, alpha, iters: int = 60):
    """Positive root x = w/w0 of eq. (8) for v = V/w0 >= 0 and cos(alpha) >= 0.

    f(x) = x^2 (x^2 + 2 v cos(a) x + v^2) - 1 is strictly increasing and
    convex on x > 0 when cos a >= 0, with f(0) = -1, so the positive root is
    unique. It lies between the alpha = 0 root (lower bound) and the
    alpha = 90 deg root (upper bound, since f grows with cos a), both closed
    forms (:func:`induced_ratio_closed_form`). Newton's method started at the
    upper bound decreases monotonically to the root (convex increasing f)
    and is guarded by the lower bound. Scalars take a pure-float path;
    arrays are solved element by element with the same iteration, vectorised.
    Returns a float for scalar input, else an array of the broadcast shape.
    """
    if np.ndim(v) == 0 and np.ndim(alpha) == 0:
        v, a = float(v), float(alpha)
        if not (math.isfinite(v) and v >= 0):
            raise ValueError("V/w0 must be finite and >= 0")
        c = math.cos(a)
        if c < -1e-12:
            raise ValueError("alpha must lie in [-90, 90] deg for the actuator-disk model")
        return _root_scalar(v, max(c, 0.0), iters)
    v, alpha = np.broadcast_arrays(np.asarray(v, dtype=float), np.asarray(alpha, dtype=float))
    if np.any(v < 0) or np.any(~np.isfinite(v)):
        raise ValueError("V/w0 must be finite and >= 0")
    c = np.cos(alpha)
    if np.any(c < -1e-12):
        raise ValueError("alpha must lie in [-90, 90] deg for the actuator-disk model")
    c = np.clip(c, 0.0, 1.0)
    lo = induced_ratio_closed_form(v, 0)
    x = induced_ratio_closed_form(v, 90).astype(float)
    active = np.ones(x.shape, dtype=bool)
    for _ in range(iters):
        f = x**4 + 2 * v * c * x**3 + v**2 * x**2 - 1.0
        df = 4 * x**3 + 6 * v * c * x**2 + 2 * v**2 * x
        xn = x - f / df
        xn = np.where(xn < lo, 0.5 * (lo + x), xn)
        # an element stops at its own convergence (as the scalar path does), so its root does
        # not depend on which other elements share the array
        conv = np.abs(xn - x) <= 2e-16 * x
        x = np.where(active, xn, x)
        active &= ~conv
        if not active.any():
            break
    return x


def induced_ratio_cs(v, alpha):
    """Positive root of eq. (8), complex-safe: real root, then one complex Newton step.

    For complex-step inputs v + i h dv, alpha + i h da the step adds i h dx
    exactly to first order (implicit-function theorem), because the real
    root satisfies f = 0.
    """
    if not (np.iscomplexobj(v) or np.iscomplexobj(alpha)):
        if np.ndim(v) == 0 and np.ndim(alpha) == 0:  # the simulation's path: plain floats
            return induced_ratio(float(v), min(max(float(alpha), -np.pi / 2), np.pi / 2))
        return induced_ratio(v, np.clip(alpha, -np.pi / 2, np.pi / 2))
    vr, ar = np.real(v), np.real(alpha)
    x0 = induced_ratio(vr, np.clip(ar, -np.pi / 2, np.pi / 2))
    c = np.cos(alpha)
    f = x0**4 + 2 * v * c * x0**3 + v**2 * x0**2 - 1.0
    df = 4 * x0**3 + 6 * v * c * x0**2 + 2 * v**2 * x0
    return x0 - f / df


def induced_velocity(T, V, alpha, rho, A):
    """Induced velocity w at the disk (m s-1) from eq. (8); T > 0 required."""
    T = np.asarray(T, dtype=float)
    if np.any(T <= 0):
        raise ValueError("thrust must be > 0 for the induced-velocity model")
    w0 = hover_induced_velocity(T, rho, A)
    return w0 * induced_ratio(np.asarray(V) / w0, alpha)


def slipstream(V, w, alpha):
    """Fully developed slipstream (Fig. 16): returns (V_R, alpha_s).

    V_R = sqrt((V + 2w cos a)^2 + (2w sin a)^2)    (m s-1)
    alpha_s = arcsin(2 w sin a / V_R)              (rad), the angle between
    V_R and the freestream; the wing sees alpha_w = alpha - alpha_s.
    """
    V, w, alpha = (np.asarray(t, dtype=float) for t in (V, w, alpha))
    VR = np.sqrt((V + 2 * w * np.cos(alpha)) ** 2 + (2 * w * np.sin(alpha)) ** 2)
    alpha_s = np.arctan2(2 * w * np.sin(alpha), V + 2 * w * np.cos(alpha))
    return VR, alpha_s
