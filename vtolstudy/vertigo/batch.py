"""Batched Vertigo equilibrium: the Fig. 19 system solved for many parameter samples at once.

The scalar solver (:mod:`vtolstudy.vertigo.trim`) stays the reference. Here the 10
equations are reduced to 3 by the explicit relations (eq. 7 w0(T), eq. 8 w(T, V, alpha),
the slipstream V_R, alpha_s, alpha_w = alpha - alpha_s, the lift law and the drag polar),
leaving the force balances along and normal to the thrust line and the pitching moment in
the unknowns (T, alpha, delta_m). Newton's method runs on arrays of shape (n,) (one entry
per parameter sample) with the 3x3 Jacobian from complex-step differentiation (exact to
rounding), so one speed of every sample costs a handful of vectorised evaluations.
The residual is the scalar trim's own (:func:`vtolstudy.vertigo.trim.residuals`, written on
arrays; its balances :func:`~vtolstudy.vertigo.trim.balance_residuals` are the reduced system),
and the continuation along the speed grid is the scalar sweeps' loop
(:func:`vtolstudy.vertigo.continuation.speed_continuation`): each point starts from the sample's
last converged one, linearly extrapolated; a failed point is retried from the last converged
point, then from the hover guess; it is kept and flagged.

Parameters: a :class:`BatchParams` and a :class:`~vtolstudy.vertigo.aero.WingCoefficients`
whose fields are floats or arrays of shape (n,) (broadcast). SI units, angles in rad.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from .aero import WingCoefficients, drag_coefficient, lift_coefficient
from .continuation import speed_continuation
from .trim import (NP_LAWS, UNKNOWNS, VertigoParams, balance_residuals, elevon_lift_input, inflow, normal_force_of,
                   residuals)

PHYSICAL = ("mass", "g", "rho", "prop_diameter", "ref_length", "x_cg", "x_prop", "k_N", "eta")
#: model options of VertigoParams (one value for all samples); the propeller model (issue 29): power_model
#: "actuator_disk" | "blade_element" with its BladeElementPropeller (shared by the samples) and DCMotor
#: (its kv, resistance, no_load_current scalars or arrays of the samples: the K_v re-solve, issue 29)
OPTIONS = ("lift_law", "np_law", "np_hub", "elevon_lift", "power_model", "propeller", "motor")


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
    power_model: str = "actuator_disk"
    propeller: object = None
    motor: object = None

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
        if self.power_model not in ("actuator_disk", "blade_element"):
            raise ValueError(f"vertigo.propulsion.propeller_model '{self.power_model}' is not known; allowed: actuator_disk, blade_element")
        if self.power_model == "blade_element" and (self.propeller is None or self.motor is None):
            raise ValueError("propeller_model blade_element needs the propeller and the motor in the batched parameters")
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
        from .bladeelement import motor_take
        return BatchParams(**{f: (np.asarray(getattr(self, f))[idx] if np.ndim(getattr(self, f)) else getattr(self, f))
                              for f in PHYSICAL}, **{k: getattr(self, k) for k in OPTIONS if k != "motor"},
                           motor=motor_take(self.motor, idx))


def take_coefficients(c: WingCoefficients, idx) -> WingCoefficients:
    return WingCoefficients(**{f.name: (np.asarray(getattr(c, f.name))[idx] if np.ndim(getattr(c, f.name))
                                        else getattr(c, f.name)) for f in fields(c)})


def explicit_state(T, alpha, dm, V, p: BatchParams, c: WingCoefficients):
    """The 10 unknowns (rows, in trim.UNKNOWNS order) from (T, alpha, dm) by the explicit relations.

    Complex-safe (for complex-step derivatives). T (N), alpha and dm (rad): arrays (n,).
    The inflow is the propulsion interface's :func:`vtolstudy.vertigo.trim.inflow`.
    Returns an array (10, n).
    """
    w0, w = inflow(T, V, alpha, p)
    ax = V + 2.0 * w * np.cos(alpha)
    az = 2.0 * w * np.sin(alpha)
    VR = np.sqrt(ax**2 + az**2)
    a_s = np.arctan(az / ax)  # ax > 0 for V >= 0 and 0 <= alpha <= 90 deg
    aw = alpha - a_s
    CL = lift_coefficient(aw, elevon_lift_input(dm, p), c, p.lift_law)
    CD = drag_coefficient(CL, c)
    return np.stack(np.broadcast_arrays(T, alpha, CD, CL, w, a_s, w0, VR, dm, aw))


def reduced_residuals(y, V, p: BatchParams, c: WingCoefficients):
    """Residuals 1, 2, 9 of Fig. 19 (N, N, N m) at y = (T, alpha, dm), shape (3, n); complex-safe.
    The other seven hold by construction (:func:`explicit_state`); the three are the shared
    :func:`vtolstudy.vertigo.trim.balance_residuals`."""
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = explicit_state(y[0], y[1], y[2], V, p, c)
    return np.stack(balance_residuals(T, a, CD, CL, VR, dm, aw, normal_force_of(T, w, V, a, p), V, p, c))


def full_residuals(Z, V, p: BatchParams, c: WingCoefficients):
    """The 10 residuals of Fig. 19 for Z (10, n) -> (10, n): :func:`vtolstudy.vertigo.trim.residuals`
    itself (written on arrays)."""
    return residuals(Z, V, p, c)


def _jacobian(y, V, p, c, h=1e-30, k=3):
    """F(y) (k, n) and dF/dy (n, k, k) by complex steps along T, alpha[, dm]: k = 3 the trim (residuals
    1, 2, 9 in T, alpha, dm), k = 2 the wind-tunnel condition (residuals 1, 2 in T, alpha; dm fixed)."""
    n = y.shape[1]
    J = np.empty((n, k, k))
    F = None
    for j in range(k):
        yc = y.astype(complex)
        yc[j] += 1j * h
        Fc = reduced_residuals(yc, V, p, c)[:k]
        J[:, :, j] = (Fc.imag / h).T
        if F is None:
            F = Fc.real
    return F, J


def newton(y0, V, p: BatchParams, c: WingCoefficients, max_iter=50, xtol=1e-14, k=3):
    """Damped Newton on the reduced system for every sample; y0 (3, n) -> (y (3, n), iterations (n,)).
    k = 2: the wind-tunnel condition, Newton in (T, alpha) on residuals 1, 2 with dm = y0[2] fixed.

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
            F, J = _jacobian(ya, V, pa, ca, k=k)
            ok = np.isfinite(F).all(axis=0) & np.isfinite(J).all(axis=(1, 2))
            ok &= np.abs(np.linalg.det(np.where(ok[:, None, None], J, np.eye(k)))) > 0
            Jg = np.where(ok[:, None, None], J, np.eye(k))
            dy = -np.linalg.solve(Jg, np.where(ok, F, 0.0).T[:, :, None])[:, :, 0].T
            if k < 3:
                dy = np.concatenate([dy, np.zeros((3 - k, dy.shape[1]))])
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


def solve_batch(V, y0, p: BatchParams, c: WingCoefficients, tol=1e-10, max_iter=50, tunnel: bool = False):
    """Equilibrium at airspeed V (m s-1) for every sample from guesses y0 (3, n). ``tunnel``: the
    wind-tunnel condition (vtolstudy.vertigo.tunnel: dm = y0[2] fixed, the moment equation not imposed,
    the residual the 2-norm of the other nine).

    Returns (Z (10, n), residual (n,) 2-norm of the 10 Fig. 19 residuals, converged (n,),
    iterations (n,)). converged means residual <= tol and a physical root (T > 0, w > 0,
    0 <= alpha <= 90 deg), the scalar solver's criterion.
    """
    y, it = newton(y0, V, p, c, max_iter, k=2 if tunnel else 3)
    with np.errstate(all="ignore"):
        Z = explicit_state(y[0], y[1], y[2], V, p, c).real
        R = full_residuals(Z, V, p, c)
        r = np.linalg.norm(np.delete(R, 8, axis=0) if tunnel else R, axis=0)
    r = np.where(np.isfinite(r), r, np.inf)
    physical = np.all(np.isfinite(Z), axis=0) & (Z[0] > 0) & (Z[4] > 0) & (Z[1] >= 0) & (Z[1] <= np.pi / 2 + 1e-9)
    return Z, r, (r <= tol) & physical, it


def sweep_batch(V_grid, p: BatchParams, c: WingCoefficients, n: int, tol=1e-10, max_iter=50, delta_m=None):
    """Continuation over V_grid (strictly increasing, m s-1) for n samples: the loop of
    :func:`vtolstudy.vertigo.continuation.speed_continuation` (the scalar sweeps' loop), iterating
    in (T, alpha, dm); the iterations of the retries of a point are added to its count. ``delta_m``
    (rad): the wind-tunnel condition instead (elevon fixed, moment not imposed; vtolstudy.vertigo.tunnel).

    Returns dict of arrays: Z (n_V, 10, n), residual (n_V, n), converged (n_V, n), iterations (n_V, n).
    """
    tunnel = delta_m is not None   # the wind-tunnel condition with the elevon fixed at delta_m (rad)

    def solve(V, guess, idx):
        pp, cc = (p, c) if idx is None else (p.take(idx), take_coefficients(c, idx))
        if tunnel:
            guess = np.array(guess, dtype=float)
            guess[2] = delta_m
        z, r, ok, it = solve_batch(V, guess, pp, cc, tol, max_iter, tunnel)
        return {"y": z[[0, 1, 8]], "Z": z, "residual": r, "converged": ok, "iterations": it}

    def hover(V):
        g = hover_guess_batch(V, p, n)
        if tunnel:
            g[2] = delta_m
        return g

    out = speed_continuation(V_grid, solve, hover, n, summed=("iterations",))
    return {"Z": np.array([o["Z"] for o in out]).reshape(len(out), 10, n),
            "residual": np.array([o["residual"] for o in out]).reshape(len(out), n),
            "converged": np.array([o["converged"] for o in out], dtype=bool).reshape(len(out), n),
            "iterations": np.array([o["iterations"] for o in out], dtype=np.int64).reshape(len(out), n),
            "unknowns": UNKNOWNS}
