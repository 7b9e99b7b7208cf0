"""Vertigo longitudinal equilibrium: the 10-equation system of Fig. 19 (paper 001).

Unknowns z (in this order, SI units, angles in rad):
    T, alpha, CD, CL, w, alpha_s, w0, V_R, delta_m, alpha_w
given the airspeed V. The propeller normal force N_p is one of the closed forms of
:func:`propeller_normal_force` (``VertigoParams.np_law``): the momentum form
``kN_momentum`` (the paper's own empirical formula is not printed) or the
paper's Glauert law of sec. 4.2 reduced with the data the paper gives
(``glauert``). ``elevon_lift`` switches the C_Ldm dm term of the lift law
(Fig. 19, 4th equation) on or off (off is a diagnostic).
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .aero import WingCoefficients, cm_total, drag_coefficient, lift_coefficient
from .propeller import hover_induced_velocity, induced_ratio_cs, induced_velocity, slipstream

UNKNOWNS = ("T", "alpha", "CD", "CL", "w", "alpha_s", "w0", "V_R", "delta_m", "alpha_w")


@dataclass(frozen=True)
class VertigoParams:
    """Physical parameters of Vertigo (SI). disk_area = pi D^2/4 is the aerodynamic reference area S."""

    mass: float
    g: float
    rho: float
    prop_diameter: float
    ref_length: float
    x_cg: float
    x_prop: float
    k_N: float
    eta: float = 1.0
    lift_law: str = "linear"
    np_law: str = "kN_momentum"
    np_hub: bool = False
    elevon_lift: bool = True
    #: power model: actuator_disk (P = T (V cos a + w) / eta) | blade_element (propeller + motor, issue 19)
    power_model: str = "actuator_disk"
    propeller: object = None   # vtolstudy.vertigo.bladeelement.BladeElementPropeller
    motor: object = None       # vtolstudy.vertigo.bladeelement.DCMotor

    def __post_init__(self):
        for name in ("mass", "g", "rho", "prop_diameter", "ref_length"):
            if not (np.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise ValueError(f"vertigo.params.{name} must be a finite number > 0, got {getattr(self, name)}")
        if self.k_N < 0:
            raise ValueError(f"vertigo.propulsion.k_N must be >= 0, got {self.k_N}")
        if not 0 < self.eta <= 1:
            raise ValueError(f"vertigo.propulsion.eta must lie in (0, 1], got {self.eta}")
        if self.lift_law not in ("linear", "polhamus"):
            raise ValueError(f"vertigo.aero.lift_law '{self.lift_law}' is not known; allowed: linear, polhamus")
        if self.np_law not in NP_LAWS:
            raise ValueError(f"vertigo.propulsion.normal_force_law '{self.np_law}' is not known; allowed: {', '.join(NP_LAWS)}")
        if self.power_model not in ("actuator_disk", "blade_element"):
            raise ValueError(f"vertigo.propulsion.propeller_model '{self.power_model}' is not known; "
                             "allowed: actuator_disk, blade_element")
        if (self.power_model == "blade_element" or self.np_law == "blade_element") and self.propeller is None:
            raise ValueError("the blade-element propeller model needs vertigo.propulsion.propeller")
        if self.power_model == "blade_element" and self.motor is None:
            raise ValueError("the blade-element propeller model needs vertigo.propulsion.motor")

    @property
    def disk_area(self) -> float:
        return np.pi * self.prop_diameter**2 / 4.0


def normal_force(T, w, V, alpha, k_N):
    """Propeller normal ('side') force N_p (N), positive along the lift direction.

    N_p = k_N * (T / 2w) * V sin(alpha): T/(2w) = rho A V' is the mass flow
    through the disk (eq. 4) and V sin(alpha) the freestream component in the
    disk plane; the blades remove a fraction k_N of that in-plane momentum.
    This is the momentum ('ram drag') form of the in-plane force of a
    propeller at incidence, valid from 0 to 90 deg, zero at hover and along
    the axis, growing with the mass flow as Glauert's small-angle result
    N_p ~ alpha T does. k_N is identified (see identify_propulsion).
    """
    return k_N * T / (2.0 * w) * V * np.sin(alpha)


#: normal-force laws of :func:`propeller_normal_force`
NP_LAWS = ("kN_momentum", "glauert", "blade_element")


def glauert_bracket(v):
    """1 - (J / 2 C_P) dC_P/dJ of Glauert's law (sec. 4.2) on the axial momentum curve, v = V/w0 >= 0.

    With C_T constant (fixed pitch, small J) J = sqrt(2 C_T/pi) v, and with the actuator-disk
    shaft power C_P is proportional to v + x, x = (sqrt(v^2+4) - v)/2 at alpha = 0, so
    d ln C_P / d ln J = v / sqrt(v^2 + 4). Runs from 1 at hover to 1/2 as v grows.
    """
    return 1.0 - v / (2.0 * np.sqrt(v**2 + 4.0))


def propeller_normal_force(T, w, V, alpha, k, law="kN_momentum", rho=1.225, A=1.0, v_plane=None, prop=None):
    """Propeller normal ('side') force N_p (N), positive along the lift direction (complex-safe).

    T thrust (N), w induced velocity at the disk (m s-1), V airspeed (m s-1), alpha (rad) between
    the airspeed and the thrust line; ``v_plane`` the velocity component in the disk plane at the
    hub (m s-1, default V sin alpha; the dynamics add -x_prop q there); k the law's coefficient.

    ``kN_momentum``: N_p = k (T / 2w) v_plane, the in-plane momentum of the mass flow
    rho A V' = T/2w that the blades remove (see :func:`normal_force`).
    ``glauert``: Glauert's N_p = 0.365 J C_P (1 - J/(2 C_P) dC_P/dJ) alpha T (sec. 4.2) with a
    constant C_T and the actuator-disk shaft power T (V cos a + w)/eta_p (the paper gives no rpm
    and no C_P(J)): J C_P = (2/pi)(C_T^2/eta_p) v (v cos a + x), hence
    N_p = k T (v_plane / w0) ((V cos a + w) / w0) B(V / w0), k = 0.365 (2/pi) C_T^2/eta_p the
    one free coefficient, w0 = sqrt(T / 2 rho A), B = :func:`glauert_bracket`. The printed form
    holds for small alpha ("only valid for small angles-of-attack"); alpha v is continued by
    v sin alpha, the in-plane component the force opposes ("opposed to the tangential speed").
    ``blade_element``: N_p = k H, H the in-plane force of the fixed-pitch blade elements at the
    thrust T and inflow w (``prop``: :class:`vtolstudy.vertigo.bladeelement.BladeElementPropeller`;
    :func:`vtolstudy.vertigo.bladeelement.h_force`); k = 1 is the elements' own force.
    """
    if v_plane is None:
        v_plane = V * np.sin(alpha)
    if law == "kN_momentum":
        return k * T / (2.0 * w) * v_plane
    if law == "glauert":
        w0 = np.sqrt(T / (2.0 * rho * A))
        return k * T * (v_plane / w0) * ((V * np.cos(alpha) + w) / w0) * glauert_bracket(V / w0)
    if law == "blade_element":
        from .bladeelement import h_force

        return k * h_force(prop, T, V * np.cos(alpha), v_plane, w, rho)
    raise ValueError(f"vertigo.propulsion.normal_force_law '{law}' is not known; allowed: {', '.join(NP_LAWS)}")


def normal_force_of(T, w, V, alpha, p: "VertigoParams", v_plane=None):
    """N_p (N) with the law and coefficient of ``p`` (see :func:`propeller_normal_force`)."""
    return propeller_normal_force(T, w, V, alpha, p.k_N, p.np_law, p.rho, p.disk_area, v_plane,
                                  getattr(p, "propeller", None))   # BatchParams (uncertainty stage) has none


def elevon_lift_input(delta_m, p: "VertigoParams"):
    """The elevon deflection the lift law sees: delta_m, or 0 with ``elevon_lift`` off (diagnostic)."""
    return delta_m if p.elevon_lift else 0.0 * delta_m


def electrical_power(T, w, V, alpha, eta):
    """Electrical input power (W): ideal actuator-disk power T (V cos a + w) over one efficiency eta."""
    return T * (V * np.cos(alpha) + w) / eta


# ---- the propulsion terms of Fig. 19: the seam a propeller model plugs into ----
# The residual below touches the propeller only through these three functions (and the thrust T,
# one of the unknowns): the inflow relations (eqs. 7-8), their explicit solution, and N_p
# (:func:`normal_force_of`). A propeller model with another inflow or in-plane force law replaces
# them; everything else (force and moment balances, slipstream, wing) stays.
def inflow_residuals(T, w, w0, V, alpha, p):
    """Residuals of McCormick's eq. (8) (in x = w/w0, v = V/w0; -) and eq. (7) (w0 - sqrt(T/2 rho A);
    m s-1) for thrust T (N), induced velocity w and static induced velocity w0 (m s-1), airspeed V
    (m s-1), incidence alpha (rad). Arrays of any common shape (or floats); ``p`` a VertigoParams
    or a BatchParams."""
    x, v = _ratio(w, w0), _ratio(V, w0)
    return (x**4 + 2 * x**3 * v * np.cos(alpha) + x**2 * v**2 - 1.0,
            w0 - np.sqrt((max(T, 0.0) if np.ndim(T) == 0 else np.maximum(T, 0.0)) / (2 * p.rho * p.disk_area)))


_NO_CONTEXT = contextlib.nullcontext()   # one point: numpy's warnings as before (no errstate cost)


def _ratio(a, b):
    """a / b, and inf where b = 0 (the solver's iterates may reach w0 = 0); floats or arrays."""
    if np.ndim(b) == 0 and np.ndim(a) == 0:      # one point (the scalar solver's many calls): no array set-up
        return a / b if b != 0 else np.inf
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(b != 0, a / b, np.inf)


def inflow(T, V, alpha, p):
    """(w0, w) (m s-1) solving :func:`inflow_residuals` explicitly for thrust T > 0 (N): eq. (7)
    and the positive root of eq. (8). Complex-safe (complex-step derivatives); arrays or floats."""
    w0 = np.sqrt(T / (2.0 * p.rho * p.disk_area))
    return w0, w0 * induced_ratio_cs(V / w0, alpha)


def balance_residuals(T, a, CD, CL, VR, dm, aw, Np, V, p, c: WingCoefficients):
    """Fig. 19's force balances along and normal to the thrust line (N, N) and the pitching moment
    about the CG (N m): residuals 1, 2 and 9. Arrays of a common shape (or floats), complex-safe;
    ``Np`` the propeller normal force (N) of :func:`normal_force_of`."""
    A = p.disk_area
    q = 0.5 * p.rho * VR**2
    wt = p.mass * p.g
    return (T - q * A * CD * np.cos(aw) + q * A * CL * np.sin(aw) - wt * np.sin(a),
            wt * np.cos(a) - q * A * CD * np.sin(aw) - q * A * CL * np.cos(aw) - Np,
            q * p.ref_length * A * cm_total(aw, dm, c, p.x_cg, p.ref_length) + p.x_prop * Np)


def residuals(z, V, p, c: WingCoefficients):
    """The 10 residuals of Fig. 19 (N, N, -, -, -, rad, m s-1, m s-1, N m, rad) at the unknowns z.

    z: shape (10,) or (10, n) (one column per sample) in :data:`UNKNOWNS` order; ``p`` a
    VertigoParams, or a :class:`~vtolstudy.vertigo.batch.BatchParams` and ``c`` with fields of shape
    (n,) (the batched trim uses this same function). Returns an array of z's shape.
    """
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = z
    Np = normal_force_of(T, w, V, a, p)
    r_force, r_normal, r_moment = balance_residuals(T, a, CD, CL, VR, dm, aw, Np, V, p, c)
    r_inflow, r_w0 = inflow_residuals(T, w, w0, V, a, p)
    one = np.ndim(T) == 0
    with (_NO_CONTEXT if one else np.errstate(divide="ignore", invalid="ignore")):
        rows = (
            r_force,
            r_normal,
            CD - drag_coefficient(CL, c),
            CL - lift_coefficient(aw, elevon_lift_input(dm, p), c, p.lift_law),
            r_inflow,
            a_s - np.arcsin(np.clip(2 * w * np.sin(a) / VR, -1, 1)),
            r_w0,
            VR - np.sqrt((V + 2 * w * np.cos(a)) ** 2 + (2 * w * np.sin(a)) ** 2),
            r_moment,
            aw - a + a_s,
        )
    return np.array(rows) if one else np.stack(np.broadcast_arrays(*rows))


def complete_state(T, alpha, delta_m, V, p: VertigoParams, c: WingCoefficients):
    """All 10 unknowns from (T, alpha, dm) by the explicit relations (for initial guesses)."""
    A = p.disk_area
    w0 = float(hover_induced_velocity(T, p.rho, A))
    w = float(induced_velocity(T, V, alpha, p.rho, A))
    VR, a_s = (float(t) for t in slipstream(V, w, alpha))
    aw = alpha - a_s
    CL = float(lift_coefficient(aw, elevon_lift_input(delta_m, p), c, p.lift_law))
    CD = float(drag_coefficient(CL, c))
    return np.array([T, alpha, CD, CL, w, a_s, w0, VR, delta_m, aw])


def hover_guess(V, p: VertigoParams, c: WingCoefficients):
    """Initial guess near hover: alpha close to 90 deg, thrust = weight, no elevon."""
    return complete_state(p.mass * p.g, np.radians(89.0), 0.0, V, p, c)


@dataclass
class TrimPoint:
    V: float
    z: np.ndarray
    residual: float
    converged: bool
    message: str = ""
    nfev: int = 0


def solve_point(V, guess, p: VertigoParams, c: WingCoefficients, tol=1e-10, max_iter=200) -> TrimPoint:
    """Solve Fig. 19 at airspeed V (m s-1) from ``guess`` (10 unknowns).

    scipy's MINPACK hybrid Powell method, then Newton steps on the same
    residual (finite-difference Jacobian) until ||F||_2 <= tol (:func:`solve_root`).
    """
    z, r, nfev, message = solve_root(residuals, guess, (V, p, c), tol, max_iter)
    return point_of(V, z, r, tol, nfev, message)


def solve_root(fun, guess, args, tol=1e-10, max_iter=200):
    """MINPACK hybrid Powell (scipy.optimize.root, method 'hybr') on ``fun(z, *args)``, then up to
    5 Newton steps with a central finite-difference Jacobian until ||F||_2 <= tol. The point solver
    of the trim and the tunnel sweeps. Returns (z, ||F||_2, residual evaluations, MINPACK message)."""
    from scipy.optimize import root   # here, not at import: jobs that only read a trim table skip scipy.optimize

    sol = root(fun, guess, args=args, method="hybr", options={"xtol": 1e-14, "maxfev": max_iter * 20})
    z = sol.x
    r = float(np.linalg.norm(fun(z, *args)))
    nfev = int(sol.nfev)
    for _ in range(5):  # Newton polish
        if r <= tol or not np.all(np.isfinite(z)):
            break
        try:
            z = z + np.linalg.solve(_jac(fun, z, args), -fun(z, *args))
        except np.linalg.LinAlgError:
            break
        r = float(np.linalg.norm(fun(z, *args)))
        nfev += z.size + 1
    return z, r, nfev, sol.message


def point_of(V, z, r, tol, nfev, message, z_full=None) -> TrimPoint:
    """The TrimPoint of a solve: converged when ||F||_2 <= tol and the root is physical (T > 0, w > 0,
    0 <= alpha <= 90 deg, read from z's first and fifth entries); ``z_full`` the stored 10-vector
    (default z)."""
    physical = bool(np.all(np.isfinite(z)) and z[0] > 0 and z[4] > 0 and 0 <= z[1] <= np.pi / 2 + 1e-9)
    ok = bool(r <= tol and physical)
    msg = "" if ok else (message if r > tol else "non-physical root (T<=0, w<=0 or alpha outside 0-90 deg)")
    return TrimPoint(float(V), z if z_full is None else z_full, r, ok, msg, nfev)


def _jac(fun, z, args, h=1e-7):
    """Central finite-difference Jacobian of fun(z, *args) (square)."""
    J = np.empty((z.size, z.size))
    for j in range(z.size):
        dz = np.zeros(z.size)
        dz[j] = h * max(1.0, abs(z[j]))
        J[:, j] = (fun(z + dz, *args) - fun(z - dz, *args)) / (2 * dz[j])
    return J


def speed_grid(V_start: float, V_stop: float, V_step: float) -> np.ndarray:
    """Airspeeds V_start, V_start+V_step, ..., and V_stop itself (m s-1)."""
    if not V_step > 0:
        raise ValueError(f"vertigo.trim.V_step must be > 0 m s-1, got {V_step}")
    if not 0 < V_start <= V_stop:
        raise ValueError(f"vertigo.trim needs 0 < V_start <= V_stop, got V_start={V_start}, V_stop={V_stop}")
    n = int(np.floor((V_stop - V_start) / V_step + 1e-9)) + 1
    grid = np.round(V_start + V_step * np.arange(n), 10)
    if V_stop - grid[-1] > 1e-9:  # the end of the range is always a point (the paper reports 13 m/s)
        grid = np.append(grid, V_stop)
    return grid


def sweep(V_grid, p: VertigoParams, c: WingCoefficients, tol=1e-10, max_iter=200, progress=None):
    """Equilibrium sweep by continuation from the lowest speed upward.

    The loop of :func:`vtolstudy.vertigo.continuation.speed_continuation`: each point starts
    from the previous converged one, linearly extrapolated from the last two. A point that fails
    is retried from the last converged point, then from the hover guess; if it still fails it is
    kept, flagged converged=False with its residual, and continuation goes on from the last
    converged point.
    ``progress`` is an optional callable(i, n, point) for logging.
    Returns a list of TrimPoint, one per speed, in grid order.
    """
    return point_continuation(V_grid, lambda V, guess: solve_point(V, guess, p, c, tol, max_iter),
                              lambda V: hover_guess(V, p, c), lambda pt: pt.z, progress)


def point_continuation(V_grid, solve, hover, guess_of, progress=None):
    """:func:`vtolstudy.vertigo.continuation.speed_continuation` for one sample whose solver returns
    a TrimPoint: ``solve(V, guess)``, ``hover(V)`` the hover guess, ``guess_of(point)`` the guess
    vector of a converged point. Returns the list of TrimPoint in grid order."""
    from .continuation import speed_continuation

    def solve1(V, guess, idx):
        pt = solve(V, guess[:, 0])
        return {"y": np.asarray(guess_of(pt), dtype=float)[:, None], "residual": np.array([pt.residual]),
                "converged": np.array([pt.converged]), "point": np.array([pt], dtype=object)}

    tell = None if progress is None else (lambda i, n, res: progress(i, n, res["point"][0]))
    out = speed_continuation(V_grid, solve1, lambda V: np.asarray(hover(V), dtype=float)[:, None], 1,
                             progress=tell)
    return [res["point"][0] for res in out]


def sweep_dataset(points, p: VertigoParams, c: WingCoefficients) -> xr.Dataset:
    """Trim sweep as an xarray Dataset over V (see docs/architecture.md)."""
    V = np.array([pt.V for pt in points])
    Z = np.array([pt.z for pt in points])
    T, a, CD, CL, w, a_s, w0, VR, dm, aw = Z.T
    Np = normal_force_of(T, w, V, a, p)
    from .bladeelement import power_outputs

    P, extra = power_outputs(T, w, V, a, p)
    deg = np.degrees

    def var(x, units, long):
        return ("V", np.asarray(x, dtype=float), {"units": units, "long_name": long})

    ds = xr.Dataset(
        {
            "alpha": var(deg(a), "degree", "angle of attack of the thrust line (= pitch in level flight)"),
            "alpha_w": var(deg(aw), "degree", "effective wing angle of attack alpha - alpha_s"),
            "alpha_s": var(deg(a_s), "degree", "slipstream angle between V_R and the freestream"),
            "thrust": var(T, "N", "total propeller thrust"),
            "w_induced": var(w, "m s-1", "induced velocity at the disk (McCormick eq. 8)"),
            "w0": var(w0, "m s-1", "static induced velocity for the same thrust (eq. 7)"),
            "V_R": var(VR, "m s-1", "slipstream velocity seen by the wing"),
            "delta_m": var(deg(dm), "degree", "elevon deflection (positive trailing edge down, nose-down moment)"),
            "CL": var(CL, "1", "wing lift coefficient (disk-area reference)"),
            "CD": var(CD, "1", "wing drag coefficient (disk-area reference)"),
            "N_p": var(Np, "N", "propeller normal force"),
            "power": var(P, "W", "electrical input power"),
            "residual": var([pt.residual for pt in points], "1", "2-norm of the Fig. 19 residual vector (mixed SI units)"),
            "converged": ("V", np.array([pt.converged for pt in points]), {"long_name": "point converged with residual <= tol", "units": "1"}),
            "nfev": ("V", np.array([pt.nfev for pt in points], dtype=np.int64), {"long_name": "residual evaluations", "units": "1"}),
        },
        coords={"V": ("V", V, {"units": "m s-1", "long_name": "airspeed"})},
    )
    for name, (values, units, long) in extra.items():
        ds[name] = var(values, units, long) if values.dtype != bool else ("V", values, {"units": "1", "long_name": long})
    ds.attrs.update({
        "rho": p.rho, "mass": p.mass, "g": p.g, "disk_area": p.disk_area, "reference_area": p.disk_area,
        "reference_length": p.ref_length, "x_cg": p.x_cg, "x_prop": p.x_prop, "k_N": p.k_N, "eta": p.eta,
        "lift_law": p.lift_law, "normal_force_law": p.np_law, "elevon_lift": int(p.elevon_lift),
        "propeller_model": p.power_model,
        "unconverged_V": ",".join(f"{pt.V:g}" for pt in points if not pt.converged),
        "solver": "scipy.optimize.root(method='hybr') + Newton polish, continuation in V",
    })
    return ds


def power_of_forces(fl: dict, p, key: str = "P_el"):
    """Electrical power (W) of the forces ``fl`` of :func:`vtolstudy.vertigo.dynamics.forces`: the
    actuator disk's T (V cos a + w)/eta, or the blade-element propeller and DC motors of ``p``
    (issue 29; ``key`` "throttle" gives their throttle). Complex-safe."""
    if p.power_model != "blade_element":
        if key != "P_el":
            raise ValueError("the throttle needs vertigo.propulsion.propeller_model: blade_element")
        return electrical_power(fl["T"], fl["w_i"], fl["V"], fl["alpha"], p.eta)
    from .bladeelement import electrical_power_be
    return electrical_power_be(p.propeller, p.motor, fl["T"], fl["V"], fl["alpha"], fl["w_i"], p.rho)[key]
