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

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .aero import WingCoefficients, cm_total, drag_coefficient, lift_coefficient
from .propeller import _root_scalar, induced_ratio, induced_ratio_cs as _induced_ratio_cs  # noqa: F401
from .trim import VertigoParams, elevon_lift_input, normal_force_of

STATES = ("u", "w", "q", "theta", "z")
INPUTS = ("delta_x", "delta_m")
STATE_UNITS = {"u": "m s-1", "w": "m s-1", "q": "rad s-1", "theta": "rad", "z": "m"}
INPUT_UNITS = {"delta_x": "N", "delta_m": "rad"}


#: forms of the command delta_x: the thrust (N), the electrical power (W, actuator disk), the
#: throttle (1, blade-element propeller and DC motor at constant voltage, issue 19)
THRUST_INPUTS = ("thrust", "power", "throttle")


@dataclass(frozen=True)
class DynamicParams:
    """Parameters the equilibrium does not need. Iy: pitch inertia (kg m2, > 0); Cm_q: pitch damping
    (per rad, <= 0); thrust_input: "thrust" (delta_x in N) or "power" (delta_x in W)."""

    Iy: float
    Cm_q: float
    thrust_input: str = "thrust"

    def __post_init__(self):
        if self.thrust_input not in THRUST_INPUTS:
            raise ValueError(f"vertigo.dynamics.thrust_input '{self.thrust_input}' is not known; allowed: "
                             f"{', '.join(THRUST_INPUTS)}")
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
    if dyn.thrust_input == "throttle":
        return _thrust_of_throttle(x, c_in, p)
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


def _thrust_of_throttle(x, c_in, p: VertigoParams):
    """Thrust (N) of the blade-element propeller and DC motors at the throttle c_in[0] (complex-safe)."""
    from .bladeelement import thrust_of_throttle

    if p.propeller is None or p.motor is None:
        raise ValueError("thrust_input throttle needs vertigo.propulsion.propeller_model: blade_element")
    u, w = x[0], x[1]
    V = np.sqrt(u**2 + w**2)
    alpha = _atan2_cs(w, u) if np.iscomplexobj(V) else np.arctan2(w, u)

    def induced(T):
        w0 = np.sqrt(T / (2 * p.rho * p.disk_area))
        return w0 * _induced_ratio_cs(V / w0, alpha)

    return thrust_of_throttle(p.propeller, p.motor, c_in[0], u, w, p.rho, induced)[0]


def input_of_trim(V, alpha, T, delta_m, p: VertigoParams, dyn: DynamicParams | None = None):
    """Input vector [delta_x, delta_m] of a trim point in the model's input form."""
    if dyn is None or dyn.thrust_input == "thrust":
        return np.array([T, delta_m])
    from .propeller import induced_velocity
    w = float(induced_velocity(T, V, alpha, p.rho, p.disk_area))
    if dyn.thrust_input == "throttle":
        from .bladeelement import electrical_power_be

        return np.array([float(np.real(electrical_power_be(p.propeller, p.motor, T, V, alpha, w, p.rho)["throttle"])),
                         delta_m])
    return np.array([T * (V * np.cos(alpha) + w) / p.eta, delta_m])


def forces(x, c_in, p: VertigoParams, coef: WingCoefficients, dyn: DynamicParams | None = None):
    """Body-axis forces X, Z (N) and pitching moment M (N m) about the CG, and the flow quantities.

    Returns dict with X, Z, M, T, V, alpha, w_i, V_R, alpha_s, alpha_w, N_p, CL, CD (rad, SI).
    One real point (x (5,), c_in (2,) real) takes the float path :func:`_forces_real` (the
    simulation's); complex (complex-step) or array arguments the array code :func:`_forces_array`.
    """
    if (np.ndim(x) == 1 and not (np.iscomplexobj(x) or np.iscomplexobj(c_in)) and p.np_law in _FLOAT_NP_LAWS
            and (dyn is None or dyn.thrust_input in _FLOAT_INPUTS)):
        return _forces_real(x, c_in, p, coef, dyn)
    return _forces_array(x, c_in, p, coef, dyn)


#: what the float path writes out; the blade-element propeller (throttle input, N_p law blade_element,
#: issue 19) takes the array code
_FLOAT_NP_LAWS = ("kN_momentum", "glauert")
_FLOAT_INPUTS = ("thrust", "power")


def _forces_array(x, c_in, p: VertigoParams, coef: WingCoefficients, dyn: DynamicParams | None = None):
    """:func:`forces` in array code, complex-safe (the reference of the float path)."""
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


def _power_inflow(u, V, cos_a, P, p: VertigoParams) -> tuple[float, float]:
    """Thrust T (N) and induced velocity w_i (m s-1) of the power input in float arithmetic (the
    simulation's path): the solution of :func:`thrust_of`'s T (u + w_i(T)) = eta P with eq. (8)
    (``cos_a`` = max(cos alpha, 0), as :func:`~vtolstudy.vertigo.propeller.induced_ratio` clips it).

    With w0^2 = T / (2 rho A) and T = eta P / (u + w_i), eq. (8) times w0^4 is one equation in
    W = w_i: g(W) = W^2 (W^2 + 2 V cos_a W + V^2) (u + W)^2 - K^2 = 0, K = eta P / (2 rho A).
    On W > max(0, -u) g is a product of positive, increasing, convex factors minus a constant:
    increasing and convex, negative at the left end, so the root is unique and Newton's method
    from the upper bound W = max(0, -u) + K^(1/3) (where g >= 0) decreases monotonically to it.
    One scalar Newton loop instead of a secant loop around eq. (8)'s own Newton loop: the same
    root to rounding (tested against :func:`thrust_of`)."""
    if not P > 0:
        raise ValueError(f"power command must be > 0 W, got {P}")
    K = p.eta * P / (2 * p.rho * p.disk_area)
    lo = max(0.0, -u)
    W = lo + K ** (1.0 / 3.0)
    b = 2 * V * cos_a
    V2 = V * V
    K2 = K * K
    for _ in range(100):
        h = W * W * (W * W + b * W + V2)
        dh = 4 * W**3 + 3 * b * W * W + 2 * V2 * W
        s = u + W
        g = h * s * s - K2
        dg = dh * s * s + 2 * h * s
        Wn = W - g / dg
        if Wn <= lo:                 # cannot happen in exact arithmetic (monotone from above)
            Wn = 0.5 * (lo + W)
        if abs(Wn - W) <= 4e-16 * W:
            W = Wn
            break
        W = Wn
    return p.eta * P / (u + W), W


def _forces_real(x, c_in, p: VertigoParams, coef: WingCoefficients, dyn: DynamicParams | None) -> dict:
    """:func:`forces` for one real point in float arithmetic (``math``): the equations of
    :func:`_forces_array` and of the aero, propeller and N_p laws written out for one point, some
    20 times faster than the array code on scalars (the simulation calls it ~15 000 times per run).
    Equal to the array code to rounding (tests/vertigo/test_dynamics.py)."""
    u, w, q = float(x[0]), float(x[1]), float(x[2])
    dx, dm = float(c_in[0]), float(c_in[1])
    A = p.disk_area
    V = math.sqrt(u * u + w * w)
    alpha = math.atan2(w, u)
    cos_a = max(math.cos(min(max(alpha, -math.pi / 2), math.pi / 2)), 0.0)
    if dyn is not None and dyn.thrust_input == "power":
        T, wi = _power_inflow(u, V, cos_a, dx, p)
    else:
        T = dx
        w0 = math.sqrt(T / (2 * p.rho * A))
        wi = w0 * _root_scalar(V / w0, cos_a, 60)
    ax = V * math.cos(alpha) + 2 * wi
    az = V * math.sin(alpha)
    VR = math.sqrt(ax * ax + az * az)
    aw = math.atan(az / ax)
    sw, cw = math.sin(aw), math.cos(aw)
    dml = dm if p.elevon_lift else 0.0
    if p.lift_law == "linear":
        CL = coef.Kp * aw + coef.CL_dm * dml
    else:
        CL = coef.Kp * sw * (cw * cw) + coef.Kv * cw * sw * abs(sw) + coef.CL_dm * dml
    CD = coef.CD0 + coef.Ki * (CL * CL)
    qd = 0.5 * p.rho * (VR * VR)
    L, D = qd * A * CL, qd * A * CD
    v_plane = az - p.x_prop * q if p.np_hub else az
    if p.np_law == "kN_momentum":
        Np = p.k_N * T / (2.0 * wi) * v_plane
    else:
        g0 = math.sqrt(T / (2.0 * p.rho * A))
        vv = V / g0
        Np = p.k_N * T * (v_plane / g0) * ((V * math.cos(alpha) + wi) / g0) * (1.0 - vv / (2.0 * math.sqrt(vv * vv + 4.0)))
    l = p.ref_length
    cm_le = -(coef.chord / l) * (coef.xp * coef.Kp * sw * cw + coef.xe * coef.Kv * sw * abs(sw))
    cn = coef.Kp * sw * cw + coef.Kv * sw * abs(sw)
    Cm = cm_le + cn * p.x_cg / l + coef.Cm_dm * dm
    M = qd * l * A * Cm + p.x_prop * Np
    if dyn is not None:
        M = M + 0.25 * p.rho * A * (l * l) * VR * dyn.Cm_q * q
    return {"X": T - D * cw + L * sw, "Z": -D * sw - L * cw - Np, "M": M, "T": T, "V": V, "alpha": alpha,
            "w_i": wi, "V_R": VR, "alpha_s": alpha - aw, "alpha_w": aw, "N_p": Np, "CL": CL, "CD": CD}


def state_derivative(x, c_in, p: VertigoParams, coef: WingCoefficients, dyn: DynamicParams):
    """dx/dt of the 5-state longitudinal model (array of 5, same dtype as x).

    Real x and c_in of one point take the float path of :func:`forces` (the simulation's
    right-hand side); complex ones (complex-step derivatives) the array code."""
    u, w, q, theta, _z = x
    F = forces(x, c_in, p, coef, dyn)
    if isinstance(F["X"], float):     # the float path: one real point
        u, w, q, theta = float(u), float(w), float(q), float(theta)
        st, ct = math.sin(theta), math.cos(theta)
        g = p.g
        return np.array([F["X"] / p.mass - g * st - q * w, F["Z"] / p.mass + g * ct + q * u, F["M"] / dyn.Iy,
                         q, -u * st + w * ct])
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


def pitch_row_matrix(A0, A1, Iy, Cm_q):
    """A (..., 5, 5) at (Iy, Cm_q) (scalars or arrays of the leading shape) from A0 = A(1, 0) and
    A1 = A(1, -1) (..., 5, 5): the pitch row is (A0 - Cm_q (A1 - A0))_q / Iy, every other row A0's.
    One formula for the identification (:func:`linearization_family`) and the batched re-solve
    (vtolstudy.vertigo.recalibrate.state_matrix)."""
    iq = STATES.index("q")
    A = np.array(A0, dtype=float, copy=True)
    Iy, Cm_q = np.asarray(Iy, dtype=float)[..., None], np.asarray(Cm_q, dtype=float)[..., None]
    A[..., iq, :] = (A0[..., iq, :] - Cm_q * (A1[..., iq, :] - A0[..., iq, :])) / Iy
    return A


def linearization_family(x0, u0, p, coef, thrust_input: str = "thrust", check: bool = True):
    """A callable (Iy, Cm_q) -> A (5x5) equal to ``linearize(x0, u0, p, coef, DynamicParams(Iy, Cm_q, thrust_input))[0]``,
    from two complex-step linearisations instead of one per call.

    The trim state does not depend on (Iy, Cm_q), and the pair enters :func:`state_derivative` only in the
    pitch row: q' = (M_0(x, u) + Cm_q M_q(x)) / Iy with M_q = 1/4 rho A l^2 V_R q. So the Jacobian is
    A(Iy, Cm_q) = A_1 with its q row replaced by (r_0 + Cm_q (r_0 - r_1)) / Iy, where r_0 and r_1 are the
    q rows at (Iy, Cm_q) = (1, 0) and (1, -1). Exact up to rounding; with ``check`` the family is compared
    once with a direct linearisation at (Iy, Cm_q) = (0.37, -0.61) and a ValueError is raised past 1e-9
    (relative to the row's scale), so a model change that breaks the structure cannot pass silently.
    Used by the identification's fits and grids (issue 27: 625+ linearisations of the blade-element
    propeller per variant were the stage's cost)."""
    A0 = linearize(x0, u0, p, coef, DynamicParams(1.0, 0.0, thrust_input))[0]
    A1 = linearize(x0, u0, p, coef, DynamicParams(1.0, -1.0, thrust_input))[0]

    def system_of(Iy, Cm_q):
        return pitch_row_matrix(A0, A1, Iy, Cm_q)

    if check:
        Iy_c, Cm_c = 0.37, -0.61
        direct = linearize(x0, u0, p, coef, DynamicParams(Iy_c, Cm_c, thrust_input))[0]
        err = np.max(np.abs(system_of(Iy_c, Cm_c) - direct))
        scale = max(1.0, float(np.max(np.abs(direct))))
        if not err <= 1e-9 * scale:
            raise ValueError(f"linearization_family: the pitch row is not affine in Cm_q / Iy (max difference {err:.3g}); "
                             "use linearize() per parameter value")
    return system_of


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
    ds.attrs["input_units"] = str({**INPUT_UNITS, "delta_x": {"power": "W", "throttle": "1"}.get(dyn.thrust_input, "N")})
    ds.attrs["thrust_input"] = dyn.thrust_input
    ds.attrs["method"] = "complex-step differentiation, h = 1e-30"
    ds.attrs["skipped_points"] = ",".join(f"{v:g}" for v, ok in zip(V, valid) if not ok)
    return ds
