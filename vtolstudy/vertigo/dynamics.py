"""Nonlinear longitudinal rigid-body model of Vertigo and its linearization.

State x = [u, w, q, theta, z] (body-axis velocities m s-1, pitch rate rad s-1,
pitch rad, altitude coordinate z m positive DOWN, as the paper's Delta z);
input c = [delta_x, delta_m] with delta_m the elevon (rad) and delta_x the
thrust command, in one of two forms (``DynamicParams.thrust_input``):
``thrust`` (default): delta_x is the thrust itself (N); ``power``: delta_x is
the electrical power (W) and the thrust follows from P = T (V cos a + w)/eta,
so that it falls with the axial inflow as a fixed-throttle propeller's does.
A motor lag is a simulation option.
The paper orders its states [du, dw, dtheta, q, dz]; linear.nc uses the
order u, w, q, theta, z and names every row and column.

Forces are those of the equilibrium model (Fig. 19): propeller thrust along
the body x axis, the wing in the slipstream V_R at the effective angle
alpha_w, the normal force N_p (at the propeller hub when ``VertigoParams.np_hub``: the
in-plane velocity there is w - x_prop q, so N_p also damps pitch), gravity; plus a pitch-damping moment
M_q = 1/4 rho A l^2 V_R Cm_q q (the paper gives none: Cm_q and the pitch
inertia I_y are identified from the 13 m/s eigenvalues). Every trim point of
the Fig. 19 system is an equilibrium of this model (tested).

All functions are complex-safe so that A, B come from complex-step
differentiation (exact to rounding), checked against central differences.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from .aero import WingCoefficients, cm_total, drag_coefficient, lift_coefficient
from .propeller import induced_ratio, induced_ratio_cs as _induced_ratio_cs  # noqa: F401 (used below)
from .trim import VertigoParams, elevon_lift_input, normal_force_of

STATES = ("u", "w", "q", "theta", "z")
INPUTS = ("delta_x", "delta_m")
STATE_UNITS = {"u": "m s-1", "w": "m s-1", "q": "rad s-1", "theta": "rad", "z": "m"}
INPUT_UNITS = {"delta_x": "N", "delta_m": "rad"}


@dataclass(frozen=True)
class DynamicParams:
    """Parameters the equilibrium does not need. Iy: pitch inertia (kg m2, > 0); Cm_q: pitch damping
    (per rad, <= 0); thrust_input: "thrust" (delta_x in N) or "power" (delta_x in W)."""

    Iy: float
    Cm_q: float
    thrust_input: str = "thrust"

    def __post_init__(self):
        if self.thrust_input not in ("thrust", "power"):
            raise ValueError(f"vertigo.dynamics.thrust_input '{self.thrust_input}' is not known; allowed: thrust, power")
        if not (np.isfinite(self.Iy) and self.Iy > 0):
            raise ValueError(f"pitch inertia Iy must be > 0 kg m2, got {self.Iy}")
        if not (np.isfinite(self.Cm_q) and self.Cm_q <= 0):
            raise ValueError(f"pitch damping Cm_q must be <= 0 (a damping), got {self.Cm_q}")


def _power_residual(T, u, V, alpha, P, p: VertigoParams):
    """T (u + w_i(T)) - eta P, with u = V cos(alpha) the axial inflow (complex-safe in V, alpha, P)."""
    w0 = np.sqrt(T / (2 * p.rho * p.disk_area))
    return T * (u + w0 * _induced_ratio_cs(V / w0, alpha)) - p.eta * P


def thrust_of(x, c_in, p: VertigoParams, dyn: DynamicParams | None = None):
    """Thrust (N) for the state x and input c_in: delta_x itself, or solved from the power.

    With thrust_input = "power" the thrust solves T (u + w_i(T)) = eta P by
    Newton's method in real arithmetic, then one Newton step with the complex
    arguments carries complex-step derivatives exactly (implicit function).
    """
    if dyn is None or dyn.thrust_input == "thrust":
        return c_in[0]
    u, w = x[0], x[1]
    V = np.sqrt(u**2 + w**2)
    alpha = _atan2_cs(w, u) if np.iscomplexobj(V) else np.arctan2(w, u)
    P = c_in[0]
    ur, Vr, ar, Pr = (float(np.real(t)) for t in (u, V, alpha, P))
    if not Pr > 0:
        raise ValueError(f"power command must be > 0 W, got {Pr}")
    # start from the momentum-theory thrust at the static induced velocity, then the secant method
    # (one residual per step; the residual is smooth and monotone in T near the root)
    T0 = max((p.eta * Pr) ** (2.0 / 3.0) * (2 * p.rho * p.disk_area) ** (1.0 / 3.0), 1e-6)
    f0 = _power_residual(T0, ur, Vr, ar, Pr, p)
    T = T0 * (1.0 - 1e-3)
    f = _power_residual(T, ur, Vr, ar, Pr, p)
    for _ in range(60):
        if f == f0:
            break
        Tn = max(T - f * (T - T0) / (f - f0), 0.5 * T)
        if abs(Tn - T) <= 1e-14 * T:
            T = Tn
            break
        T0, f0 = T, f
        T = Tn
        f = _power_residual(T, ur, Vr, ar, Pr, p)
    if not np.iscomplexobj(V) and not np.iscomplexobj(P):
        return T
    h = 1e-7 * T
    df = (_power_residual(T + h, ur, Vr, ar, Pr, p) - _power_residual(T - h, ur, Vr, ar, Pr, p)) / (2 * h)
    return T - _power_residual(T, u, V, alpha, P, p) / df


def input_of_trim(V, alpha, T, delta_m, p: VertigoParams, dyn: DynamicParams | None = None):
    """Input vector [delta_x, delta_m] of a trim point in the model's input form."""
    if dyn is None or dyn.thrust_input == "thrust":
        return np.array([T, delta_m])
    from .propeller import induced_velocity
    w = float(induced_velocity(T, V, alpha, p.rho, p.disk_area))
    return np.array([T * (V * np.cos(alpha) + w) / p.eta, delta_m])


def forces(x, c_in, p: VertigoParams, coef: WingCoefficients, dyn: DynamicParams | None = None):
    """Body-axis forces X, Z (N) and pitching moment M (N m) about the CG, and the flow quantities.

    Returns dict with X, Z, M, T, V, alpha, w_i, V_R, alpha_s, alpha_w, N_p, CL, CD (rad, SI).
    """
    u, w, q, theta, _z = x
    T = thrust_of(x, c_in, p, dyn)
    dm = c_in[1]
    A = p.disk_area
    V = np.sqrt(u**2 + w**2)
    alpha = np.arctan2(np.real(w), np.real(u)) + 0 * u if not np.iscomplexobj(V) else _atan2_cs(w, u)
    w0 = np.sqrt(T / (2 * p.rho * A))
    xi = _induced_ratio_cs(V / w0, alpha)
    wi = w0 * xi
    ax = V * np.cos(alpha) + 2 * wi  # = u + 2 w_i
    az = V * np.sin(alpha)  # = w
    VR = np.sqrt(ax**2 + az**2)
    alpha_w = np.arctan(az / ax)  # angle of V_R to the thrust line (= alpha - alpha_s)
    alpha_s = alpha - alpha_w
    CL = lift_coefficient(alpha_w, elevon_lift_input(dm, p), coef, p.lift_law)
    CD = drag_coefficient(CL, coef)
    qd = 0.5 * p.rho * VR**2
    L, D = qd * A * CL, qd * A * CD
    # in-plane velocity at the hub: w - x_prop q (the z component of omega x r, r = (x_prop, 0, 0))
    v_plane = az - p.x_prop * q if p.np_hub else az
    Np = normal_force_of(T, wi, V, alpha, p, v_plane)
    X = T - D * np.cos(alpha_w) + L * np.sin(alpha_w)
    Z = -D * np.sin(alpha_w) - L * np.cos(alpha_w) - Np
    M = qd * p.ref_length * A * cm_total(alpha_w, dm, coef, p.x_cg, p.ref_length) + p.x_prop * Np
    if dyn is not None:
        M = M + 0.25 * p.rho * A * p.ref_length**2 * VR * dyn.Cm_q * q
    return {"X": X, "Z": Z, "M": M, "T": T, "V": V, "alpha": alpha, "w_i": wi, "V_R": VR, "alpha_s": alpha_s,
            "alpha_w": alpha_w, "N_p": Np, "CL": CL, "CD": CD}


def _atan2_cs(y, x):
    """atan2 for complex-step arguments (real parts give the quadrant)."""
    base = np.arctan2(np.real(y), np.real(x))
    # derivative part: d atan2 = (x dy - y dx)/(x^2 + y^2)
    xr, yr = np.real(x), np.real(y)
    return base + 1j * (xr * np.imag(y) - yr * np.imag(x)) / (xr**2 + yr**2)


def state_derivative(x, c_in, p: VertigoParams, coef: WingCoefficients, dyn: DynamicParams):
    """dx/dt of the 5-state longitudinal model (array of 5, same dtype as x)."""
    u, w, q, theta, _z = x
    F = forces(x, c_in, p, coef, dyn)
    g = p.g
    return np.array([
        F["X"] / p.mass - g * np.sin(theta) - q * w,
        F["Z"] / p.mass + g * np.cos(theta) + q * u,
        F["M"] / dyn.Iy,
        q,
        -u * np.sin(theta) + w * np.cos(theta),
    ])


def trim_state(V, alpha, T, delta_m, p: VertigoParams | None = None, dyn: DynamicParams | None = None):
    """(x_trim, u_trim) of a level-flight trim point: u = V cos a, w = V sin a, theta = a;
    u_trim in the input form of ``dyn`` (thrust in N by default, power in W)."""
    x = np.array([V * np.cos(alpha), V * np.sin(alpha), 0.0, alpha, 0.0])
    if dyn is None or dyn.thrust_input == "thrust":
        return x, np.array([T, delta_m])
    return x, input_of_trim(V, alpha, T, delta_m, p, dyn)


def linearize(x0, u0, p, coef, dyn, h=1e-30):
    """A (5x5), B (5x2) by complex-step differentiation at (x0, u0)."""
    x0 = np.asarray(x0, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    A = np.empty((5, 5))
    B = np.empty((5, 2))
    for j in range(5):
        dx = np.zeros(5, dtype=complex)
        dx[j] = 1j * h
        A[:, j] = np.imag(state_derivative(x0 + dx, u0.astype(complex), p, coef, dyn)) / h
    for j in range(2):
        du = np.zeros(2, dtype=complex)
        du[j] = 1j * h
        B[:, j] = np.imag(state_derivative(x0.astype(complex), u0 + du, p, coef, dyn)) / h
    return A, B


def linearize_fd(x0, u0, p, coef, dyn, rel=1e-6):
    """A, B by central finite differences (the check of :func:`linearize`)."""
    x0 = np.asarray(x0, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    f = lambda x, u: state_derivative(x, u, p, coef, dyn)
    A = np.empty((5, 5))
    B = np.empty((5, 2))
    for j in range(5):
        h = rel * max(1.0, abs(x0[j]))
        e = np.zeros(5)
        e[j] = h
        A[:, j] = (f(x0 + e, u0) - f(x0 - e, u0)) / (2 * h)
    for j in range(2):
        h = rel * max(1.0, abs(u0[j]))
        e = np.zeros(2)
        e[j] = h
        B[:, j] = (f(x0, u0 + e) - f(x0, u0 - e)) / (2 * h)
    return A, B


def linear_dataset(trim: xr.Dataset, p, coef, dyn) -> xr.Dataset:
    """A, B at every converged trim point of trim.nc; unconverged points are NaN and valid=False."""
    V = trim["V"].values
    n = V.size
    A = np.full((n, 5, 5), np.nan)
    B = np.full((n, 5, 2), np.nan)
    xt = np.full((n, 5), np.nan)
    ut = np.full((n, 2), np.nan)
    valid = trim["converged"].values.astype(bool)
    for i in range(n):
        if not valid[i]:
            continue
        x0, u0 = trim_state(V[i], np.radians(float(trim["alpha"][i])), float(trim["thrust"][i]),
                            np.radians(float(trim["delta_m"][i])), p, dyn)
        A[i], B[i] = linearize(x0, u0, p, coef, dyn)
        xt[i], ut[i] = x0, u0
    ds = xr.Dataset(
        {
            "A": (("V", "state", "state_in"), A, {"units": "SI (row unit / column unit) s-1", "long_name": "state matrix dx/dt = A x + B c"}),
            "B": (("V", "state", "input"), B, {"units": "SI (row unit / column unit) s-1", "long_name": "input matrix"}),
            "x_trim": (("V", "state"), xt, {"units": "SI (see state_units)", "long_name": "trim state"}),
            "u_trim": (("V", "input"), ut, {"units": "SI (see input_units)", "long_name": "trim input"}),
            "valid": ("V", valid, {"units": "1", "long_name": "trim point converged and linearised"}),
        },
        coords={
            "V": ("V", V, {"units": "m s-1", "long_name": "airspeed"}),
            "state": ("state", list(STATES), {"long_name": "state (row)"}),
            "state_in": ("state_in", list(STATES), {"long_name": "state (column)"}),
            "input": ("input", list(INPUTS), {"long_name": "input"}),
        },
    )
    ds.attrs["state_units"] = str(STATE_UNITS)
    ds.attrs["input_units"] = str({**INPUT_UNITS, "delta_x": "W" if dyn.thrust_input == "power" else "N"})
    ds.attrs["thrust_input"] = dyn.thrust_input
    ds.attrs["method"] = "complex-step differentiation, h = 1e-30"
    ds.attrs["skipped_points"] = ",".join(f"{v:g}" for v, ok in zip(V, valid) if not ok)
    return ds
