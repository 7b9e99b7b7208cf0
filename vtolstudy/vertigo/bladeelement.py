"""Fixed-pitch blade-element propeller and a DC motor at constant voltage (paper 001, issue 19).

The paper's propeller: "Two-bladed contra-rotating propellers" of "500 mm" (sec. 1.0), "the
propeller small fixed pitch that was set to improve hover flight performance" (sec. 3.1), each
"powered by its own electric motor" with "the same throttle to both motors" (sec. 1.0); "Voltage
was held constant at 11.1 V for both motors" (sec. 3.2); "no steady state could be reached at
14 m s-1 and beyond, because of power limitation" (sec. 3.0).

Propeller (uniform-inflow blade-element theory). The contra-rotating pair is one disk of
``n_blades`` blades (2 x 2) of constant chord and helical geometric pitch
``beta(r) = atan(P / (2 pi r))`` (P = pitch_ratio D), turning at Omega (rad s-1). The axial
velocity through the disk is ``U_P = V cos(alpha) + w`` with ``w`` the uniform induced velocity
of the momentum disk at incidence -- McCormick's eq. (8), the same ``w`` as the trim's
(:func:`vtolstudy.vertigo.propeller.induced_velocity`), so the propeller and the slipstream
share one inflow. A blade element at radius r and azimuth psi (psi = 90 deg on the advancing
side) sees ``U_T = Omega r + V sin(alpha) sin(psi)``; its inflow angle ``phi = atan(U_P / U_T)``,
section angle ``beta - phi``, polar ``c_l = c_l0 + a (beta - phi)``, ``c_d = c_d0 + c_d2 c_l^2``.
Per unit span and blade:

    dT  = 1/2 rho c U (c_l U_T - c_d U_P)          (along the thrust line)
    dF  = 1/2 rho c U (c_l U_P + c_d U_T)          (in the disk plane, against the blade's motion)
    dQ  = r dF,   dH = dF sin(psi)                  (torque; in-plane H-force along the in-plane flow)

integrated over r (Gauss-Legendre, ``n_radial`` points from the root cut-out to the tip) and
averaged over psi (``n_azimuth`` equally spaced points: exact for the harmonics a trim needs), times
the blade count. The H-force is the drag "located inside the plane of the propeller and ... opposed
to the tangential speed component ... due to the difference in drag between the advancing blade and
the retiring blade" (sec. 4.2); it adds for the two rotors of a contra-rotating pair (their
p-factors cancel). Every function is complex-safe in (V, alpha, w, Omega) for the complex-step
derivatives of the dynamics; the Newton solves run a fixed number of steps.

Motor (per motor, the pair shares the torque equally): ``Omega = K_v (U_m - I R)``,
``Q_m = (I - I_0) / K_v`` (K_v in rad s-1 V-1, so K_t = 1/K_v), ``U_m = delta_t U_bat`` with the
throttle delta_t in [0, 1] (an ideal ESC), electrical power ``U_m I`` per motor. The power limit
is physical: delta_t = 1, U_m = U_bat = 11.1 V.

Written by hand (no library models a fixed-pitch propeller at incidence with this inflow); the
ducted fan's BEMT (vtolstudy/ducted/bemt.py) is an annulus balance of a single characteristic
station in axial flow and shares no function with an azimuth-resolved element at incidence.
"""
from __future__ import annotations

import contextlib
import contextvars
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .propeller import induced_velocity

RPM = 2.0 * math.pi / 60.0   # rad s-1 per rpm


@dataclass(frozen=True)
class BladeElementPropeller:
    """Fixed-pitch propeller geometry and section polar (SI; angles in rad).

    diameter (m); n_blades (blades on the disk, 2 x 2 for the contra-rotating pair); chord_ratio
    c/R (1, constant chord); pitch_ratio P/D (1, helical geometric pitch); root_cutout r/R (1);
    cl0 (1), cl_alpha (rad-1), cd0 (1), cd2 (1): c_l = cl0 + cl_alpha alpha_b, c_d = cd0 + cd2 c_l^2;
    n_radial, n_azimuth: quadrature points."""

    diameter: float
    n_blades: int
    chord_ratio: float
    pitch_ratio: float
    cl0: float
    cl_alpha: float
    cd0: float
    cd2: float = 0.0
    root_cutout: float = 0.15
    n_radial: int = 10
    n_azimuth: int = 8

    def __post_init__(self):
        for name in ("diameter", "chord_ratio", "pitch_ratio", "cl_alpha"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"vertigo.propulsion.propeller.{name} must be a finite number > 0, got {v}")
        for name in ("cd0", "cd2"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"vertigo.propulsion.propeller.{name} must be >= 0, got {getattr(self, name)}")
        if not 0 <= self.root_cutout < 1:
            raise ValueError(f"vertigo.propulsion.propeller.root_cutout must lie in [0, 1), got {self.root_cutout}")
        if int(self.n_blades) < 1 or int(self.n_radial) < 2 or int(self.n_azimuth) < 4:
            raise ValueError("vertigo.propulsion.propeller: n_blades >= 1, n_radial >= 2 and n_azimuth >= 4 required")

    @property
    def radius(self) -> float:
        return self.diameter / 2.0

    @property
    def disk_area(self) -> float:
        return math.pi * self.radius**2

    @property
    def solidity(self) -> float:
        """sigma = B c / (pi R) (1)."""
        return self.n_blades * self.chord_ratio / math.pi

    @property
    def theta75(self) -> float:
        """Geometric blade angle at 0.75 R (rad)."""
        return math.atan(self.pitch_ratio / (0.75 * math.pi))

    def _stations(self):
        """(r, dr, psi, beta): radii (m), quadrature weights (m), azimuths (rad), blade angles (rad)."""
        return _stations(self.radius, self.root_cutout, int(self.n_radial), int(self.n_azimuth), self.pitch_ratio)


@lru_cache(maxsize=64)
def _stations(radius, root_cutout, n_radial, n_azimuth, pitch_ratio):
    x, wq = np.polynomial.legendre.leggauss(n_radial)
    a, b = root_cutout, 1.0
    r = radius * (0.5 * (b - a) * x + 0.5 * (b + a))
    dr = radius * 0.5 * (b - a) * wq
    psi = 2.0 * np.pi * np.arange(n_azimuth) / n_azimuth
    beta = np.arctan(pitch_ratio * 2.0 * radius / (2.0 * np.pi * r))
    for arr in (r, dr, psi, beta):
        arr.flags.writeable = False
    return r, dr, psi, beta


def element_loads(prop: BladeElementPropeller, omega, u_axial, v_plane, w, rho):
    """(T, Q, H) of the whole disk (N, N m, N) at rotor speed omega (rad s-1), freestream components
    along the thrust line u_axial = V cos(alpha) and in the disk plane v_plane = V sin(alpha) (m s-1),
    uniform induced velocity w (m s-1) and density rho (kg m-3). Broadcasts over the input shapes;
    complex-safe.

    T along the thrust line, Q the total shaft torque of all blades, H the in-plane force along the
    in-plane component of the flow (positive: opposes the vehicle's in-plane velocity)."""
    r, dr, psi, beta = prop._stations()
    omega, u_axial, v_plane, w = (np.asarray(t)[..., None, None] for t in (omega, u_axial, v_plane, w))
    rho = np.asarray(rho)[..., None, None] if np.ndim(rho) else rho   # per-sample densities (batched trim)
    s = np.sin(psi)[:, None]
    UT = omega * r + v_plane * s
    UP = u_axial + w + 0.0 * UT
    U = np.sqrt(UT * UT + UP * UP)
    phi = np.arctan(UP / UT)
    cl = prop.cl0 + prop.cl_alpha * (beta - phi)
    cd = prop.cd0 + prop.cd2 * cl * cl
    k = 0.5 * rho * prop.chord_ratio * prop.radius * U
    dT = k * (cl * UT - cd * UP)
    dF = k * (cl * UP + cd * UT)
    k_mean = int(prop.n_blades) / psi.size     # blades x the azimuth mean
    mean = lambda f: k_mean * (f @ dr).sum(axis=-1)
    return mean(dT), mean(dF * r), mean(dF * s)


def _thrust_residual(prop, omega, T, ua, vp, w, rho):
    return element_loads(prop, omega, ua, vp, w, rho)[0] - T


def static_speed_guess(prop: BladeElementPropeller, T, rho):
    """Rotor speed (rad s-1) of thrust T at hover from the small-angle element thrust with uniform
    inflow, C_T = sigma a / 2 (theta75 / 3 - lambda / 2) (no cut-out), lambda = sqrt(C_T / 2): a start."""
    T = np.real(np.asarray(T, dtype=complex)).astype(float)
    a, sig, th = prop.cl_alpha, prop.solidity, prop.theta75 + prop.cl0 / prop.cl_alpha
    # C_T = k1 - k2 sqrt(C_T) -> sqrt(C_T) = (-k2 + sqrt(k2^2 + 4 k1)) / 2
    k1, k2 = sig * a * th / 6.0, sig * a / (4.0 * math.sqrt(2.0))
    ct = ((-k2 + math.sqrt(k2 * k2 + 4 * k1)) / 2.0) ** 2
    return np.sqrt(np.maximum(T, 1e-9) / (rho * prop.disk_area * ct)) / prop.radius


def rotor_speed(prop: BladeElementPropeller, T, u_axial, v_plane, w, rho, iters: int = 40):
    """Rotor speed Omega (rad s-1) at which the elements give thrust T (N) with the freestream
    components u_axial, v_plane and the inflow w (m s-1): the trim knows T and w, the propeller gives
    the speed. Newton on Omega (slope by one complex step for real inputs, by central differences for
    complex ones), started above the speed at which the
    helical blade meets the axial flow at zero angle (thrust rises with Omega from there);
    complex-safe (complex inputs give the complex Omega of the same root)."""
    T, ua, vp, w = np.broadcast_arrays(*(np.asarray(t) for t in (T, u_axial, v_plane, w)))
    om = static_speed_guess(prop, T, rho) + np.maximum(np.real(ua + w), 0.0) * 2.0 * np.pi / (
        prop.pitch_ratio * prop.diameter) + 0.0 * T
    real = not any(np.iscomplexobj(t) for t in (T, ua, vp, w))
    hint = _WARM.get() if real and T.ndim == 0 else None     # warm_started(): the last speed of this propeller
    if hint is not None and ("omega", prop) in hint:
        om = np.asarray(hint[("omega", prop)])
    if real and om.ndim and om.size > 1:   # arrays of points: Newton on the points not yet converged only
        om = np.array(om, dtype=float)
        rho_a = np.broadcast_to(np.asarray(rho, dtype=float), om.shape) if np.ndim(rho) else rho
        active = np.ones(om.shape, dtype=bool)
        for _ in range(iters):
            idx = np.nonzero(active)
            if not idx[0].size:
                break
            oa = om[idx]
            h = 1e-30 * oa
            fc = _thrust_residual(prop, oa + 1j * h, T[idx], ua[idx], vp[idx], w[idx],
                                  rho_a[idx] if np.ndim(rho_a) else rho_a)
            step = fc.real / (fc.imag / h)
            big = np.abs(step) > 0.5 * np.abs(oa)
            on = oa - np.where(big, 0.5 * np.abs(oa) * np.sign(step), step)
            om[idx] = on
            # a point stops at its own convergence, as the scalar path does, so its root does not depend
            # on which other points share the array
            done = ~(np.abs(step) > 1e-13 * np.abs(on))
            active[tuple(i[done] for i in idx)] = False
        return om
    for _ in range(iters):
        if real:   # one complex-step evaluation gives the residual and its exact slope
            h = 1e-30 * om
            fc = _thrust_residual(prop, om + 1j * h, T, ua, vp, w, rho)
            f, df = fc.real, fc.imag / h
        else:
            h = 1e-6 * np.real(om)
            f = _thrust_residual(prop, om, T, ua, vp, w, rho)
            df = (_thrust_residual(prop, om + h, T, ua, vp, w, rho) - _thrust_residual(prop, om - h, T, ua, vp, w, rho)) / (2 * h)
        step = f / df
        big = np.abs(step) > 0.5 * np.abs(om)
        om = om - np.where(big, 0.5 * np.abs(om) * np.sign(np.real(step)), step)
        if np.all(np.abs(step) <= 1e-13 * np.abs(om)):
            break
    if hint is not None:
        hint[("omega", prop)] = float(om)
    return om


def loads_at_thrust(prop: BladeElementPropeller, T, u_axial, v_plane, w, rho):
    """dict omega (rad s-1), torque Q (N m), shaft power P_shaft = Q omega (W), H (N) at thrust T."""
    om = rotor_speed(prop, T, u_axial, v_plane, w, rho)
    _, Q, H = element_loads(prop, om, u_axial, v_plane, w, rho)
    return {"omega": om, "Q": Q, "P_shaft": Q * om, "H": H}


def operating_point(prop: BladeElementPropeller, omega, V, alpha, rho):
    """Self-consistent thrust at a given rotor speed: T with w = McCormick's induced velocity of T.
    Returns dict T, w, Q, H, P_shaft (floats); T = nan when the blades give no positive thrust
    (windmilling: the momentum inflow of eq. 8 needs T > 0). Real inputs (scipy brentq)."""
    from scipy.optimize import brentq

    A = prop.disk_area
    ua, vp = V * math.cos(alpha), V * math.sin(alpha)
    T_free = float(element_loads(prop, omega, ua, vp, 0.0, rho)[0])
    if not T_free > 0:
        return {"T": math.nan, "w": math.nan, "Q": math.nan, "H": math.nan, "P_shaft": math.nan}
    g = lambda T: float(element_loads(prop, omega, ua, vp, induced_velocity(T, V, alpha, rho, A), rho)[0]) - T
    T = brentq(g, 1e-9 * T_free, T_free, xtol=1e-12, rtol=1e-13)
    w = float(induced_velocity(T, V, alpha, rho, A))
    _, Q, H = (float(t) for t in element_loads(prop, omega, ua, vp, w, rho))
    return {"T": T, "w": w, "Q": Q, "H": H, "P_shaft": Q * omega}


def figure_of_merit(T, P_shaft, rho, A):
    """FM = T^1.5 / sqrt(2 rho A) / P_shaft (1): ideal (momentum) over actual static power."""
    return T**1.5 / math.sqrt(2.0 * rho * A) / P_shaft


@dataclass(frozen=True)
class DCMotor:
    """Brushed-equivalent DC motor model of each of the ``n_motors`` motors at constant battery voltage.

    kv (rad s-1 V-1, speed constant; K_t = 1/kv N m A-1), resistance (ohm, winding + ESC),
    no_load_current (A), voltage (V, the battery: 11.1 V, sec. 3.2), n_motors (2: one per
    propeller, the same throttle to both, sec. 1.0)."""

    kv: float
    resistance: float
    no_load_current: float
    voltage: float
    n_motors: int = 2

    def __post_init__(self):
        # kv, resistance and no_load_current may be arrays (n,) of samples (the uncertainty propagation)
        for name in ("kv", "voltage"):
            v = np.asarray(getattr(self, name), dtype=float)
            if not np.all(np.isfinite(v) & (v > 0)):
                raise ValueError(f"vertigo.propulsion.motor.{name} must be a finite number > 0, got {getattr(self, name)}")
        for name in ("resistance", "no_load_current"):
            if not np.all(np.asarray(getattr(self, name), dtype=float) >= 0):
                raise ValueError(f"vertigo.propulsion.motor.{name} must be >= 0, got {getattr(self, name)}")
        if int(self.n_motors) < 1:
            raise ValueError(f"vertigo.propulsion.motor.n_motors must be >= 1, got {self.n_motors}")


#: the motor constants that may be per-sample arrays
MOTOR_ARRAYS = ("kv", "resistance", "no_load_current")


def motor_take(motor: DCMotor | None, idx) -> DCMotor | None:
    """The motor of the samples ``idx`` (array constants indexed, scalars kept)."""
    if motor is None or not any(np.ndim(getattr(motor, k)) for k in MOTOR_ARRAYS):
        return motor
    from dataclasses import replace
    return replace(motor, **{k: np.asarray(getattr(motor, k))[idx] for k in MOTOR_ARRAYS if np.ndim(getattr(motor, k))})


def motor_tile(motor: DCMotor | None, reps: int) -> DCMotor | None:
    """The motor of ``reps`` repetitions of the samples (np.tile of each array constant)."""
    if motor is None or not any(np.ndim(getattr(motor, k)) for k in MOTOR_ARRAYS):
        return motor
    from dataclasses import replace
    return replace(motor, **{k: np.tile(np.asarray(getattr(motor, k)), reps) for k in MOTOR_ARRAYS if np.ndim(getattr(motor, k))})


def motor_state(motor: DCMotor, omega, Q):
    """Motor operating point for the total propeller torque Q (N m) at rotor speed omega (rad s-1):
    dict current I (A, per motor), voltage U_m (V), throttle = U_m / U_bat (1; > 1 means beyond the
    power limit), P_el (W, all motors), efficiency Q omega / P_el. Complex-safe."""
    Qm = Q / motor.n_motors
    I = Qm * motor.kv + motor.no_load_current
    Um = omega / motor.kv + I * motor.resistance
    P = motor.n_motors * Um * I
    return {"I": I, "U_m": Um, "throttle": Um / motor.voltage, "P_el": P, "efficiency": Q * omega / P}


def electrical_power_be(prop: BladeElementPropeller, motor: DCMotor, T, V, alpha, w, rho):
    """Electrical power (W), throttle (1), rotor speed (rad s-1), torque (N m), H (N), shaft power
    (W) and current (A) of the trimmed thrust T (N) at airspeed V (m s-1), alpha (rad), with the
    trim's inflow w (m s-1): propeller -> rotor speed and torque -> motor. Complex-safe."""
    ld = loads_at_thrust(prop, T, V * np.cos(alpha), V * np.sin(alpha), w, rho)
    ms = motor_state(motor, ld["omega"], ld["Q"])
    return {"P_el": ms["P_el"], "throttle": ms["throttle"], "omega": ld["omega"], "Q": ld["Q"], "H": ld["H"],
            "P_shaft": ld["P_shaft"], "I": ms["I"]}


def throttle_operating_point(prop: BladeElementPropeller, motor: DCMotor, throttle, V, alpha, rho):
    """Steady rotor speed at a throttle (1, 0..1) and airspeed: the motor torque equals the
    propeller's. Returns dict omega, T, w, Q, H, P_el (floats; T = nan when no positive thrust).
    Real inputs (brentq on omega in (0, kv throttle U_bat))."""
    from scipy.optimize import brentq

    if not 0 < throttle:
        raise ValueError(f"throttle must be > 0, got {throttle}")
    Um = throttle * motor.voltage

    def g(om):
        I = (Um - om / motor.kv) / motor.resistance if motor.resistance > 0 else math.inf
        Qm = (I - motor.no_load_current) / motor.kv
        op = operating_point(prop, om, V, alpha, rho)
        Qp = 0.0 if not math.isfinite(op["Q"]) else op["Q"] / motor.n_motors
        return Qm - Qp

    hi = motor.kv * Um * (1 - 1e-12)
    om = brentq(g, 1e-6 * hi, hi, xtol=1e-10, rtol=1e-13)
    op = operating_point(prop, om, V, alpha, rho)
    I = (Um - om / motor.kv) / motor.resistance
    return {"omega": om, **op, "P_el": motor.n_motors * Um * I, "I": I}


def h_force(prop: BladeElementPropeller, T, u_axial, v_plane, w, rho):
    """In-plane H-force (N) of the blade elements at thrust T (N), freestream components u_axial,
    v_plane and inflow w (m s-1): the blade-element N_p law (complex-safe)."""
    return loads_at_thrust(prop, T, u_axial, v_plane, w, rho)["H"]


def power_outputs(T, w, V, alpha, p):
    """Electrical power (W) of trim states and the propeller/motor variables of the power model of
    ``p`` (a VertigoParams): ``(P, extra)``, extra = {name: (array, units, long_name)} over the
    points (empty for the actuator disk, whose power is T (V cos a + w) / eta). Arrays over V."""
    T, w, V, alpha = (np.asarray(t, dtype=float) for t in np.broadcast_arrays(T, w, V, alpha))
    if p.power_model == "actuator_disk":
        return T * (V * np.cos(alpha) + w) / p.eta, {}
    ok = np.isfinite(T) & np.isfinite(w) & (T > 0) & (w > 0)
    Ts, ws = np.where(ok, T, p.mass * p.g), np.where(ok, w, 1.0)
    r = electrical_power_be(p.propeller, p.motor, Ts, V, alpha, ws, p.rho)
    nan = lambda x: np.where(ok, np.real(x), np.nan)
    thr = nan(r["throttle"])
    extra = {
        "throttle": (thr, "1", "motor throttle U_m / U_bat at constant battery voltage (> 1: beyond the power limit)"),
        "rpm": (nan(r["omega"]) / RPM, "rpm", "rotor speed of the blade-element propeller at the trim thrust"),
        "torque": (nan(r["Q"]), "N m", "total shaft torque of the propellers"),
        "shaft_power": (nan(r["P_shaft"]), "W", "propeller shaft power Q Omega"),
        "motor_current": (nan(r["I"]), "A", "current of each motor"),
        "H_blade": (nan(r["H"]), "N", "in-plane H-force of the blade elements (compare N_p)"),
        "power_limited": (np.where(ok, thr > 1.0, False), "1",
                          "no powered steady state: the trim needs a throttle above 1 (the motors' voltage limit)"),
    }
    return nan(r["P_el"]), extra


def _throttle_residual(prop, motor, T, om, throttle, u_axial, v_plane, V, alpha, rho, induced, w=None):
    w = induced(T) if w is None else w
    Tb, Q, _ = element_loads(prop, om, u_axial, v_plane, w, rho)
    I = (throttle * motor.voltage - om / motor.kv) / motor.resistance
    return np.array([Tb - T, Q / motor.n_motors - (I - motor.no_load_current) / motor.kv])


#: the warm start of :func:`thrust_of_throttle` inside :func:`warm_started` (None outside: every solve cold)
_WARM: contextvars.ContextVar = contextvars.ContextVar("vtolstudy_throttle_warm_start", default=None)


@contextlib.contextmanager
def warm_started():
    """Within the block, each :func:`thrust_of_throttle` without an explicit ``start`` begins from the
    previous solve's (T, Omega) of the same propeller and motor (issue 27: a simulation's right-hand
    side solves at nearby states, 2-3 Newton steps instead of 5 from the cold guess). The solve still
    iterates to its 1e-12 relative step, so only rounding depends on the start; the hint is local to
    the block (a context variable), so a solve outside it, or in another block, never sees it.
    :func:`rotor_speed` of one real point starts from the last rotor speed of the propeller too."""
    token = _WARM.set({})
    try:
        yield
    finally:
        _WARM.reset(token)


def thrust_of_throttle(prop: BladeElementPropeller, motor: DCMotor, throttle, u_axial, v_plane, rho, induced,
                       start=None, iters: int = 40, induced_complex_safe: bool = True):
    """(T, Omega): thrust (N) and rotor speed (rad s-1) of the steady motor-propeller pair at a
    throttle (1) with the freestream components u_axial, v_plane (m s-1); ``induced(T)`` gives the
    induced velocity (m s-1) of thrust T (the dynamics pass McCormick's, complex-safe).

    Solves thrust = element thrust and motor torque = propeller torque by Newton's method on
    (T, Omega) in real arithmetic (finite-difference Jacobian), then one Newton step with the complex
    arguments, which carries complex-step derivatives exactly (implicit function theorem).
    ``start``: optional (T, Omega) to begin from. With ``induced_complex_safe`` (``induced`` accepts a
    complex T) the real Jacobian columns come from one complex step each (exact), else from central
    differences. Needs resistance > 0."""
    if not motor.resistance > 0:
        raise ValueError("the throttle input needs vertigo.propulsion.motor.resistance > 0")
    re = lambda t: float(np.real(t))
    thr, ua, vp = re(throttle), re(u_axial), re(v_plane)
    ind_r = lambda T: re(induced(T))
    hint = _WARM.get()
    if start is None and hint is not None and (prop, motor) in hint:
        start = hint[(prop, motor)]
    if start is None:
        om = 0.8 * motor.kv * thr * motor.voltage
        T = max(re(element_loads(prop, om, ua, vp, ind_r(1.0), rho)[0]), 0.5)
    else:
        T, om = (float(s) for s in start)
    F = lambda T, om: _throttle_residual(prop, motor, T, om, thr, ua, vp, None, None, rho, ind_r)
    x = np.array([T, om])
    Fc = lambda T, om: _throttle_residual(prop, motor, T, om, thr, ua, vp, None, None, rho, induced)
    complex_args = any(np.iscomplexobj(t) for t in (throttle, u_axial, v_plane)) or np.iscomplexobj(induced(x[0]))
    use_cs = induced_complex_safe and not complex_args   # complex arguments: their own step comes last
    for _ in range(iters):
        if use_cs:   # both complex steps in one evaluation of the elements (arrays of 2)
            hT, hO = 1e-30 * max(x[0], 1e-3), 1e-30 * x[1]
            wT = induced(x[0] + 1j * hT)          # one scalar induced solve carries dw/dT for both steps
            Tc = np.array([x[0] + 1j * hT, x[0]])
            c = _throttle_residual(prop, motor, Tc, np.array([x[1], x[1] + 1j * hO]), thr, ua, vp, None, None, rho,
                                   induced, w=np.array([wT, wT.real]))
            f = c[:, 0].real
            J = np.column_stack([c[:, 0].imag / hT, c[:, 1].imag / hO])
        else:
            f = F(*x)
            hT, hO = 1e-6 * max(x[0], 1e-3), 1e-6 * x[1]
            J = np.column_stack([(F(x[0] + hT, x[1]) - F(x[0] - hT, x[1])) / (2 * hT),
                                 (F(x[0], x[1] + hO) - F(x[0], x[1] - hO)) / (2 * hO)])
        dx = np.linalg.solve(J, -f)
        scale = min(1.0, 0.5 * x[0] / abs(dx[0]) if dx[0] < -0.5 * x[0] else 1.0,
                    0.3 * x[1] / abs(dx[1]) if abs(dx[1]) > 0.3 * x[1] else 1.0)
        x = x + scale * dx
        if abs(dx[0]) <= 1e-12 * abs(x[0]) and abs(dx[1]) <= 1e-12 * x[1]:
            break
    if hint is not None:
        hint[(prop, motor)] = (float(x[0]), float(x[1]))
        hint[("omega", prop)] = float(x[1])
    if not complex_args:
        return x[0], x[1]
    f = _throttle_residual(prop, motor, x[0], x[1], throttle, u_axial, v_plane, None, None, rho, induced)
    dx = np.linalg.solve(J, -f)
    return x[0] + dx[0], x[1] + dx[1]


def thrust_at_power(prop: BladeElementPropeller, motor: DCMotor, P_el: float, V: float, alpha: float, rho: float,
                    T_bracket=(0.05, 60.0)) -> dict:
    """The thrust (N) that an electrical power P_el (W) buys at airspeed V (m s-1) and incidence alpha
    (rad) with this propeller and these motors (issue 29, item 4): the root of
    P_el(T) = electrical_power_be(T, V, alpha, w(T)) with w McCormick's induced velocity of T (eq. 8),
    by brentq on ``T_bracket``. A diagnostic that inverts the model at a given power (e.g. a printed
    one), never a fit. Returns dict T (N), w (m s-1), throttle (1), omega (rad s-1); ValueError when
    the bracket does not hold the power."""
    from scipy.optimize import brentq

    def P_of(T):
        w = float(induced_velocity(T, V, alpha, rho, prop.disk_area))
        return float(np.real(electrical_power_be(prop, motor, T, V, alpha, w, rho)["P_el"]))

    lo, hi = T_bracket
    f_lo, f_hi = P_of(lo) - P_el, P_of(hi) - P_el
    if not f_lo * f_hi < 0:
        raise ValueError(f"the power {P_el:g} W is not reached between {lo:g} and {hi:g} N of thrust at {V:g} m/s")
    T = float(brentq(lambda T: P_of(T) - P_el, lo, hi, xtol=1e-10))
    w = float(induced_velocity(T, V, alpha, rho, prop.disk_area))
    st = electrical_power_be(prop, motor, T, V, alpha, w, rho)
    return {"T": T, "w": w, "throttle": float(np.real(st["throttle"])), "omega": float(np.real(st["omega"]))}
