"""McCormick's actuator disk at incidence (paper 001, sec. 4.1, eqs. 4-8).

Notation: T thrust (N), V freestream speed (m s-1), alpha angle between the
freestream and the thrust line (rad, 0..pi/2), rho (kg m-3), A disk area (m2).
"""
from __future__ import annotations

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


def induced_ratio(v, alpha, iters: int = 60):
    """Positive root x = w/w0 of eq. (8) for v = V/w0 >= 0 and alpha in [0, pi/2].

    f(x) = x^2 (x^2 + 2 v cos a x + v^2) - 1 is strictly increasing on x > 0
    when cos a >= 0, with f(0) = -1 and f(1) >= 0, so the positive root is
    unique and lies in (0, 1]; it is also <= the alpha=90 root and >= the
    alpha=0 root... (both closed forms bracket it). Newton's method from
    x0 = 1 (f convex increasing on the bracket's right, so the iterates stay
    above the root and converge monotonically) is guarded by bisection.
    Vectorised: v, alpha broadcast; returns an array of the broadcast shape.
    """
    v, alpha = np.broadcast_arrays(np.asarray(v, dtype=float), np.asarray(alpha, dtype=float))
    if np.any(v < 0) or np.any(~np.isfinite(v)):
        raise ValueError("V/w0 must be finite and >= 0")
    c = np.cos(alpha)
    if np.any(c < -1e-12):
        raise ValueError("alpha must lie in [0, 90] deg for the actuator-disk model")
    c = np.clip(c, 0.0, 1.0)
    lo = 2.0 / (np.sqrt(v**2 + 4.0) + v) * 0.0  # 0 is a valid lower bound
    hi = np.ones_like(v)
    x = hi.copy()
    for _ in range(iters):
        f = x**4 + 2 * v * c * x**3 + v**2 * x**2 - 1.0
        lo = np.where(f < 0, np.maximum(lo, x), lo)
        hi = np.where(f >= 0, np.minimum(hi, x), hi)
        df = 4 * x**3 + 6 * v * c * x**2 + 2 * v**2 * x
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = x - f / df
        bad = ~np.isfinite(xn) | (xn <= lo) | (xn >= hi)
        xn = np.where(bad, 0.5 * (lo + hi), xn)
        if np.all(np.abs(xn - x) <= 1e-15 * np.maximum(1.0, x)):
            x = xn
            break
        x = xn
    return x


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
