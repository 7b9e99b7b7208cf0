"""Batched Vertigo equilibrium: the Fig. 19 system solved for many parameter samples at once.

The scalar solver (:mod:`vtolstudy.vertigo.trim`) stays the reference. Here the 10
equations are reduced to 3 by the explicit relations (eq. 7 w0(T), eq. 8 w(T, V, alpha),
the slipstream V_R, alpha_s, alpha_w = alpha - alpha_s, the lift law and the drag polar),
leaving the force balances along and normal to the thrust line and the pitching moment in
the unknowns (T, alpha, delta_m). Newton's method runs on arrays of shape (n,) (one entry
per parameter sample) with the 3x3 Jacobian from complex-step differentiation (exact to
rounding), so one speed of every sample costs a handful of vectorised evaluations.
Continuation along the speed grid as in :func:`vtolstudy.vertigo.trim.sweep`: each point
starts from the sample's last converged one, linearly extrapolated; a failed point is
retried from the last converged point, then from the hover guess; it is kept and flagged.

Parameters: a :class:`BatchParams` and a :class:`~vtolstudy.vertigo.aero.WingCoefficients`
whose fields are floats or arrays of shape (n,) (broadcast). SI units, angles in rad.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .aero import WingCoefficients, cm_total, drag_coefficient, lift_coefficient
from .dynamics import _induced_ratio_cs
from .trim import NP_LAWS, UNKNOWNS, VertigoParams, elevon_lift_input, normal_force_of

PHYSICAL = ("mass", "g", "rho", "prop_diameter", "ref_length", "x_cg", "x_prop", "k_N", "eta")
#: model options of VertigoParams (one value for all samples)
OPTIONS = ("lift_law", "np_law", "np_hub", "elevon_lift")


@dataclass(frozen=True)
class BatchParams:
    """VertigoParams with every physical field a float or an array of shape (n,)."""

    mass: np.ndarray
    g: np.ndarray
    rho: np.ndarray
    prop_diameter: np.ndarray
    ref_length: np.ndarray
    x_cg: np.ndarray
    x_prop: np.ndarray
    k_N: np.ndarray
    eta: np.ndarray
    lift_law: str = "linear"
    np_law: str = "kN_momentum"
    np_hub: bool = False
    elevon_lift: bool = True

    def __post_init__(self):
        for name in ("mass", "g", "rho", "prop_diameter", "ref_length"):
            v = np.asarray(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(v) & (v > 0)):
                raise ValueError(f"vertigo.params.{name} must be finite and > 0 in every sample")
        if np.any(np.asarray(self.k_N) < 0):
            raise ValueError("vertigo.propulsion.k_N must be >= 0 in every sample")
        eta = np.asarray(self.eta)
        if np.any((eta <= 0) | (eta > 1)):
            raise ValueError("vertigo.propulsion.eta must lie in (0, 1] in every sample")
        if self.lift_law not in ("linear", "polhamus"):
            raise ValueError(f"vertigo.aero.lift_law '{self.lift_law}' is not known; allowed: linear, polhamus")
        if self.np_law not in NP_LAWS:
            raise ValueError(f"vertigo.propulsion.normal_force_law '{self.np_law}' is not known; allowed: {', '.join(NP_LAWS)}")

    @property
    def disk_area(self):
        return np.pi * np.asarray(self.prop_diameter) ** 2 / 4.0

    @classmethod
    def from_scalar(cls, p: VertigoParams, n: int | None = None, **overrides) -> "BatchParams":
        """Broadcast a VertigoParams (optionally to n samples), with per-field array overrides."""
        vals = {}
        for f in PHYSICAL:
            v = np.asarray(overrides.get(f, getattr(p, f)), dtype=float)
            vals[f] = np.broadcast_to(v, (n,)).copy() if n is not None else v
        opts = {k: overrides.get(k, getattr(p, k)) for k in OPTIONS}
        return cls(**vals, **opts)

    def take(self, idx) -> "BatchParams":
        """The samples ``idx`` (scalars broadcast stay scalars)."""
        return BatchParams(**{f: (np.asarray(getattr(self, f))[idx] if np.ndim(getattr(self, f)) else getattr(self, f))
                              for f in PHYSICAL}, **{k: getattr(self, k) for k in OPTIONS})


def take_coefficients(c: WingCoefficients, idx) -> WingCoefficients:
    return WingCoefficients(**{f.name: (np.asarray(getattr(c, f.name))[idx] if np.ndim(getattr(c, f.name))
                                        else getattr(c, f.name)) for f in fields(c)})


def explicit_state(T, alpha, dm, V, p: BatchParams, c: WingCoefficients):
    """The 10 unknowns (rows, in trim.UNKNOWNS order) from (T, alpha, dm) by the explicit relations.

    Complex-safe (for complex-step derivatives). T (N), alpha and dm (rad): arrays (n,).
    Returns an array (10, n).
    """
    A = p.disk_area
    w0 = np.sqrt(T / (2.0 * p.rho * A))
    w = w0 * _induced_ratio_cs(V / w0, alpha)
    ax = V + 2.0 * w * np.cos(alpha)
    az = 2.0 * w * np.sin(alpha)
    VR = np.sqrt(ax**2 + az**2)
    a_s = np.arctan(az / ax)  # ax > 0 for V >= 0 and 0 <= alpha <= 90 deg
    aw = alpha - a_s
    CL = lift_coefficient(aw, elevon_lift_input(dm, p), c, p.lift_law)
    CD = drag_coefficient(CL, c)
    return np.stack(np.broadcast_arrays(T, alpha, CD, CL, w, a_s, w0, VR, dm, aw))


def reduced_residuals(y, V, p: BatchParams, c: WingCoefficients):
    """Residuals 1, 2, 9 of Fig. 19 (N, N, N m) at y = (T, alpha, dm), shape (3, n); complex-safe."""
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = explicit_state(y[0], y[1], y[2], V, p, c)
    A = p.disk_area
    qA = 0.5 * p.rho * VR**2 * A
    wt = p.mass * p.g
    Np = normal_force_of(T, w, V, a, p)
    return np.stack([
        T - qA * CD * np.cos(aw) + qA * CL * np.sin(aw) - wt * np.sin(a),
        wt * np.cos(a) - qA * CD * np.sin(aw) - qA * CL * np.cos(aw) - Np,
        qA * p.ref_length * cm_total(aw, dm, c, p.x_cg, p.ref_length) + p.x_prop * Np,
    ])


def full_residuals(Z, V, p: BatchParams, c: WingCoefficients):
    """The 10 residuals of :func:`vtolstudy.vertigo.trim.residuals`, vectorised: Z (10, n) -> (10, n)."""
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = Z
    A = p.disk_area
    q = 0.5 * p.rho * VR**2
    wt = p.mass * p.g
    Np = normal_force_of(T, w, V, a, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(w0 != 0, w / w0, np.inf)
        v = np.where(w0 != 0, V / w0, np.inf)
        return np.stack([
            T - q * A * CD * np.cos(aw) + q * A * CL * np.sin(aw) - wt * np.sin(a),
            wt * np.cos(a) - q * A * CD * np.sin(aw) - q * A * CL * np.cos(aw) - Np,
            CD - drag_coefficient(CL, c),
            CL - lift_coefficient(aw, elevon_lift_input(dm, p), c, p.lift_law),
            x**4 + 2 * x**3 * v * np.cos(a) + x**2 * v**2 - 1.0,
            a_s - np.arcsin(np.clip(2 * w * np.sin(a) / VR, -1, 1)),
            w0 - np.sqrt(np.maximum(T, 0.0) / (2 * p.rho * A)),
            VR - np.sqrt((V + 2 * w * np.cos(a)) ** 2 + (2 * w * np.sin(a)) ** 2),
            q * p.ref_length * A * cm_total(aw, dm, c, p.x_cg, p.ref_length) + p.x_prop * Np,
            aw - a + a_s,
        ])


def _jacobian(y, V, p, c, h=1e-30):
    """F(y) (3, n) and dF/dy (n, 3, 3) by complex steps along T, alpha, dm."""
    n = y.shape[1]
    J = np.empty((n, 3, 3))
    F = None
    for j in range(3):
        yc = y.astype(complex)
        yc[j] += 1j * h
        Fc = reduced_residuals(yc, V, p, c)
        J[:, :, j] = (Fc.imag / h).T
        if F is None:
            F = Fc.real
    return F, J


def newton(y0, V, p: BatchParams, c: WingCoefficients, max_iter=50, xtol=1e-14):
    """Damped Newton on the reduced system for every sample; y0 (3, n) -> (y (3, n), iterations (n,)).

    A step is cut so that T stays > 0, |d alpha| <= 0.3 rad and alpha stays in [0, pi/2].
    Iterates until the step is below xtol (relative) for every active sample.
    """
    y = np.array(y0, dtype=float)
    n = y.shape[1]
    active = np.all(np.isfinite(y), axis=0) & (y[0] > 0)
    iters = np.zeros(n, dtype=np.int64)
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        ya = y[:, idx]
        pa, ca = p.take(idx), take_coefficients(c, idx)
        with np.errstate(all="ignore"):
            F, J = _jacobian(ya, V, pa, ca)
            ok = np.isfinite(F).all(axis=0) & np.isfinite(J).all(axis=(1, 2))
            ok &= np.abs(np.linalg.det(np.where(ok[:, None, None], J, np.eye(3)))) > 0
            Jg = np.where(ok[:, None, None], J, np.eye(3))
            dy = -np.linalg.solve(Jg, np.where(ok, F, 0.0).T[:, :, None])[:, :, 0].T
        scale = np.minimum(1.0, 0.3 / np.maximum(np.abs(dy[1]), 1e-300))
        scale = np.minimum(scale, np.where(dy[0] < 0, 0.5 * ya[0] / np.maximum(-dy[0], 1e-300), 1.0))
        yn = ya + scale * dy
        yn[1] = np.clip(yn[1], 0.0, np.pi / 2)
        step = np.max(np.abs(yn - ya) / np.maximum(1.0, np.abs(ya)), axis=0)
        y[:, idx] = np.where(ok, yn, ya)
        iters[idx] += 1
        done = ~ok | (step <= xtol)
        active[idx[done]] = False
    return y, iters


def hover_guess_batch(V, p: BatchParams, n: int):
    """(T, alpha, dm) near hover for n samples: thrust = weight, alpha = 89 deg, no elevon."""
    return np.stack([np.broadcast_to(p.mass * p.g, (n,)).astype(float), np.full(n, np.radians(89.0)), np.zeros(n)])


def solve_batch(V, y0, p: BatchParams, c: WingCoefficients, tol=1e-10, max_iter=50):
    """Equilibrium at airspeed V (m s-1) for every sample from guesses y0 (3, n).

    Returns (Z (10, n), residual (n,) 2-norm of the 10 Fig. 19 residuals, converged (n,),
    iterations (n,)). converged means residual <= tol and a physical root (T > 0, w > 0,
    0 <= alpha <= 90 deg), the scalar solver's criterion.
    """
    y, it = newton(y0, V, p, c, max_iter)
    with np.errstate(all="ignore"):
        Z = explicit_state(y[0], y[1], y[2], V, p, c).real
        r = np.linalg.norm(full_residuals(Z, V, p, c), axis=0)
    r = np.where(np.isfinite(r), r, np.inf)
    physical = np.all(np.isfinite(Z), axis=0) & (Z[0] > 0) & (Z[4] > 0) & (Z[1] >= 0) & (Z[1] <= np.pi / 2 + 1e-9)
    return Z, r, (r <= tol) & physical, it


def sweep_batch(V_grid, p: BatchParams, c: WingCoefficients, n: int, tol=1e-10, max_iter=50):
    """Continuation over V_grid (strictly increasing, m s-1) for n samples.

    Returns dict of arrays: Z (n_V, 10, n), residual (n_V, n), converged (n_V, n), iterations (n_V, n).
    """
    V_grid = np.asarray(V_grid, dtype=float)
    if np.any(np.diff(V_grid) <= 0):
        raise ValueError("the speed grid must be strictly increasing")
    nV = V_grid.size
    Z = np.full((nV, 10, n), np.nan)
    R = np.full((nV, n), np.inf)
    C = np.zeros((nV, n), dtype=bool)
    It = np.zeros((nV, n), dtype=np.int64)
    last = np.full((2, 3, n), np.nan)  # the last two converged (T, alpha, dm) of each sample
    lastV = np.full((2, n), np.nan)
    for i, V in enumerate(V_grid):
        have2 = np.isfinite(lastV).all(axis=0)
        have1 = np.isfinite(lastV[1])
        with np.errstate(invalid="ignore", divide="ignore"):
            extrap = last[1] + (last[1] - last[0]) * ((V - lastV[1]) / (lastV[1] - lastV[0]))
        guess = np.where(have2, extrap, np.where(have1, last[1], hover_guess_batch(V, p, n)))
        z, r, ok, it = solve_batch(V, guess, p, c, tol, max_iter)
        for retry in ("last", "hover"):
            bad = np.flatnonzero(~ok & (have1 if retry == "last" else True))
            if bad.size == 0:
                continue
            g = last[1][:, bad] if retry == "last" else hover_guess_batch(V, p, n)[:, bad]
            z2, r2, ok2, it2 = solve_batch(V, g, p.take(bad), take_coefficients(c, bad), tol, max_iter)
            better = ok2 | (r2 < r[bad])
            sel = bad[better]
            z[:, sel], r[sel], ok[sel] = z2[:, better], r2[better], ok2[better]
            it[bad] += it2
        Z[i], R[i], C[i], It[i] = z, r, ok, it
        last[0] = np.where(ok, last[1], last[0])
        lastV[0] = np.where(ok, lastV[1], lastV[0])
        last[1] = np.where(ok, z[[0, 1, 8]], last[1])
        lastV[1] = np.where(ok, V, lastV[1])
    return {"Z": Z, "residual": R, "converged": C, "iterations": It, "unknowns": UNKNOWNS}
