"""Ducted-fan VTOL fixed-wing drone (paper 000): BEMT propulsion, hover balance, audit.

Pure functions: numbers, small dataclasses and pandas/xarray objects in, numbers or
xarray objects out.  SI units unless stated; angles in rad inside the functions
(the ``*_deg`` arguments and the dataset variables say degree).

Propulsion (paper, "Mathematical Modeling of Ducted Propulsion Systems")
------------------------------------------------------------------------
Characteristic-station BEMT: every rotor is represented by one radial station
``r = r_c`` (the paper takes 0.6).  The inflow ratio ``lambda`` (total axial
velocity through the disk over the tip speed, freestream included) solves the
balance of blade-element and momentum thrust on the annulus,

    1/2 sigma Cla (theta r^2 - lambda r) = 4 F lambda (lambda - lambda_inf) r,

whose positive root is the standard form (Leishman, *Principles of Helicopter
Aerodynamics*, 2nd ed., ch. 3, blade element momentum theory)

    lambda = sqrt(c^2 + sigma Cla theta r / (8 F)) - c,   c = sigma Cla / (16 F) - lambda_inf / 2.

The paper prints ``(sigma Cla / 16F) * sqrt(...) - (...) * eta``: the leading
factor makes the inflow of a thrusting hover rotor negative and ``eta`` on the
subtracted term alone makes a zero-pitch rotor produce thrust; both are errata
(data/published/errata_ducted.csv).  Here ``eta`` (the duct-lip correction) is
the ratio of the whole unit's thrust to its rotors' thrust,
``C_T,unit = eta * sum C_T,rotor`` -- in the momentum theory of a ducted fan the
duct (lip) thrust is a fixed fraction of the rotor thrust at a given exit-area
ratio, so a lip correction is a thrust factor.

* F: Prandtl tip loss at the station, ``F = 2/pi arccos(exp(-f))``,
  ``f = (N_b/2) (1 - r) / lambda`` (Leishman ch. 3, with the inflow angle phi = lambda/r),
  solved together with lambda (bracketed root in F).
* lift fan: the upper rotor sees the freestream; the lower rotor sees the upper
  rotor's fully developed wake, i.e. an effective climb inflow ``lambda_u / a``
  with the contraction ("neck") coefficient ``a`` (= 1 in the duct).
* thrust duct: one rotor, no tip loss (the stator produces no thrust here).
* station thrust coefficient ``dC_T/dr = 1/2 sigma Cla (theta r^2 - lambda r)``
  taken as the rotor's C_T (characteristic-section method: the mean-value
  station of the integral over a unit span); ``T = rho A (Omega R)^2 C_T``.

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
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import brentq, least_squares, linear_sum_assignment, root

STATES = ("u", "w", "q", "theta")


# =========================================================================== BEMT
@dataclass(frozen=True)
class Rotor:
    """One rotor at its characteristic station.

    sigma : solidity (1); cla : lift-curve slope (rad-1); pitch : blade pitch at
    the station (rad); n_blades : blade count (for the tip loss); tip_loss :
    apply Prandtl's F."""
    sigma: float
    cla: float
    pitch: float
    n_blades: int
    tip_loss: bool = True


@dataclass(frozen=True)
class LiftFan:
    """Coaxial lift fan: radius (m), upper and lower rotors, wake contraction
    coefficient ``a`` (1 in a duct), characteristic station ``r_c`` (1)."""
    radius: float
    upper: Rotor
    lower: Rotor
    a: float = 1.0
    r_c: float = 0.6

    @property
    def disk_area(self) -> float:
        return math.pi * self.radius ** 2


@dataclass(frozen=True)
class ThrustDuct:
    """Thrust duct: radius (m), its rotor (no tip loss), station ``r_c`` (1)."""
    radius: float
    rotor: Rotor
    r_c: float = 0.6

    @property
    def disk_area(self) -> float:
        return math.pi * self.radius ** 2


def _check_rotor(rotor: Rotor, what: str) -> None:
    for name in ("sigma", "cla", "pitch"):
        v = getattr(rotor, name)
        if not (np.isfinite(v) and v > 0):
            raise ValueError(f"{what}: {name} must be finite and > 0, got {v}")
    if int(rotor.n_blades) < 1:
        raise ValueError(f"{what}: n_blades must be >= 1, got {rotor.n_blades}")


def _check_station(r: float, what: str) -> None:
    if not (0.0 < r < 1.0):
        raise ValueError(f"{what}: characteristic station r/R must be in (0, 1), got {r}")


def bemt_inflow(sigma: float, cla: float, pitch: float, r: float, lam_climb: float, F: float = 1.0) -> float:
    """Standard BEMT inflow ratio at station r (Leishman ch. 3).

    lambda = sqrt(c^2 + sigma cla pitch r / (8F)) - c,  c = sigma cla/(16F) - lam_climb/2.

    Parameters: sigma (1), cla (rad-1), pitch (rad), r (1), lam_climb = axial
    freestream / tip speed (1), F tip-loss factor in (0, 1].  Returns lambda (1).
    """
    c = sigma * cla / (16.0 * F) - lam_climb / 2.0
    return math.sqrt(c * c + sigma * cla * pitch * r / (8.0 * F)) - c


def prandtl_tip_loss(r: float, lam: float, n_blades: int) -> float:
    """Prandtl tip-loss factor F = 2/pi arccos(exp(-f)), f = (N_b/2)(1-r)/lambda.

    Returns 1 for lambda <= 0 (no helical wake to lose)."""
    if lam <= 0.0:
        return 1.0
    f = 0.5 * n_blades * (1.0 - r) / lam
    return (2.0 / math.pi) * math.acos(math.exp(-f))


def station_inflow(rotor: Rotor, r: float, lam_climb: float) -> tuple[float, float]:
    """(lambda, F) of one rotor at station r with the climb inflow lam_climb.

    With tip loss, F and lambda are solved together: G(F) = F - F_prandtl(lambda(F))
    has a single sign change in (0, 1] (lambda falls as F rises), found by brentq."""
    if lam_climb < 0:
        raise ValueError(f"axial freestream ratio must be >= 0 (BEMT is not valid in descent), got {lam_climb}")
    if not rotor.tip_loss:
        return bemt_inflow(rotor.sigma, rotor.cla, rotor.pitch, r, lam_climb, 1.0), 1.0

    def G(F):
        lam = bemt_inflow(rotor.sigma, rotor.cla, rotor.pitch, r, lam_climb, F)
        return F - prandtl_tip_loss(r, lam, rotor.n_blades)

    if G(1.0) <= 0.0:            # lambda <= 0: F = 1 exactly
        return bemt_inflow(rotor.sigma, rotor.cla, rotor.pitch, r, lam_climb, 1.0), 1.0
    lo = 1e-6
    if G(lo) >= 0.0:
        raise ValueError(f"tip-loss iteration has no root in (0, 1] at r={r}, lambda_inf={lam_climb}")
    F = brentq(G, lo, 1.0, xtol=1e-14, rtol=1e-14, maxiter=200)
    return bemt_inflow(rotor.sigma, rotor.cla, rotor.pitch, r, lam_climb, F), F


def station_ct(rotor: Rotor, r: float, lam: float) -> float:
    """Station thrust coefficient dC_T/dr = 1/2 sigma cla (pitch r^2 - lambda r) (1)."""
    return 0.5 * rotor.sigma * rotor.cla * (rotor.pitch * r * r - lam * r)


def fan_coefficients(fan: LiftFan, lam_inf: float, eta: float) -> dict:
    """Lift-fan BEMT at the characteristic station.

    lam_inf : axial freestream / tip speed (1, >= 0); eta : duct-lip factor (1).
    Returns dict of floats: lam_u, F_u, CT_u, lam_l, F_l, CT_l, CT (= eta (CT_u + CT_l))."""
    _check_station(fan.r_c, "lift fan")
    if not (0.0 < fan.a <= 1.0):
        raise ValueError(f"lift fan: wake contraction coefficient a must be in (0, 1], got {fan.a}")
    if fan.r_c > math.sqrt(fan.a) + 1e-12:
        raise ValueError(f"lift fan: the station r/R={fan.r_c} lies outside the upper rotor's contracted "
                         f"wake (r <= sqrt(a) = {math.sqrt(fan.a):.3f}); use a = 1 (ducted) or a station inside it")
    r = fan.r_c
    lam_u, F_u = station_inflow(fan.upper, r, lam_inf)
    ct_u = station_ct(fan.upper, r, lam_u)
    lam_l, F_l = station_inflow(fan.lower, r, lam_u / fan.a)
    ct_l = station_ct(fan.lower, r, lam_l)
    return {"lam_u": lam_u, "F_u": F_u, "CT_u": ct_u, "lam_l": lam_l, "F_l": F_l, "CT_l": ct_l,
            "CT": eta * (ct_u + ct_l)}


def duct_coefficients(duct: ThrustDuct, lam_inf: float, eta: float) -> dict:
    """Thrust-duct BEMT at the characteristic station (no tip loss).

    Returns dict: lam, F (= 1 unless the rotor asks for tip loss), CT_rotor, CT (= eta CT_rotor)."""
    _check_station(duct.r_c, "thrust duct")
    lam, F = station_inflow(duct.rotor, duct.r_c, lam_inf)
    ct = station_ct(duct.rotor, duct.r_c, lam)
    return {"lam": lam, "F": F, "CT_rotor": ct, "CT": eta * ct}


def unit_coefficients(unit, lam_inf: float, eta: float) -> dict:
    """fan_coefficients or duct_coefficients by the type of ``unit``."""
    if isinstance(unit, LiftFan):
        return fan_coefficients(unit, lam_inf, eta)
    if isinstance(unit, ThrustDuct):
        return duct_coefficients(unit, lam_inf, eta)
    raise TypeError(f"unit must be a LiftFan or ThrustDuct, got {type(unit).__name__}")


def unit_thrust(unit, rho: float, omega: float, V_axial: float, eta: float) -> float:
    """Thrust T = rho A (Omega R)^2 C_T (N) at rotor speed omega (rad s-1) and
    axial freestream V_axial (m s-1, >= 0)."""
    if omega <= 0:
        raise ValueError(f"rotor speed must be > 0 rad/s, got {omega}")
    vt = omega * unit.radius
    ct = unit_coefficients(unit, V_axial / vt, eta)["CT"]
    return rho * unit.disk_area * vt * vt * ct


def thrust_slope(unit, rho: float, omega: float, V_axial: float, eta: float, rel_step: float = 1e-5) -> float:
    """dT/dOmega (N s rad-1) by a central difference (eta held at its value at V_axial).
    At hover it equals 2 T / Omega (C_T does not depend on Omega when lambda_inf = 0)."""
    h = rel_step * omega
    return (unit_thrust(unit, rho, omega + h, V_axial, eta)
            - unit_thrust(unit, rho, omega - h, V_axial, eta)) / (2 * h)


def rotor_speed_for_thrust(unit, rho: float, thrust: float, V_axial: float, eta: float,
                           omega_bounds: tuple[float, float], what: str = "unit") -> float:
    """Rotor speed (rad s-1) giving ``thrust`` (N), by brentq in ``omega_bounds``.

    Raises ValueError naming the unit when the thrust is outside what the bounds reach."""
    lo, hi = map(float, omega_bounds)
    if not (0 < lo < hi):
        raise ValueError(f"{what}: rotor speed bounds must satisfy 0 < lo < hi, got {omega_bounds}")
    f = lambda om: unit_thrust(unit, rho, om, V_axial, eta) - thrust
    flo, fhi = f(lo), f(hi)
    if flo > 0 or fhi < 0:
        raise ValueError(f"{what}: thrust {thrust:.4g} N at V_axial={V_axial:g} m/s is outside the range "
                         f"{flo + thrust:.4g}..{fhi + thrust:.4g} N of rotor speeds {lo:.1f}..{hi:.1f} rad/s; "
                         f"widen the rotor speed range in config")
    return brentq(f, lo, hi, xtol=1e-10, rtol=1e-13, maxiter=200)


def eta_schedule(V_points: Sequence[float], eta_points: Sequence[float], what: str = "eta") -> Callable[[float], float]:
    """Piecewise-linear eta(V) (1) through (V_i, eta_i), V in m s-1 strictly increasing from 0.

    Outside [V_0, V_last] it raises ValueError (no silent extrapolation)."""
    V = np.asarray(V_points, dtype=float)
    E = np.asarray(eta_points, dtype=float)
    if V.ndim != 1 or V.size < 1 or V.shape != E.shape:
        raise ValueError(f"{what}: need equally many speeds and values, got {V.size} and {E.size}")
    if V[0] != 0.0:
        raise ValueError(f"{what}: the first breakpoint must be V = 0 (hover), got {V[0]}")
    if np.any(np.diff(V) <= 0):
        raise ValueError(f"{what}: breakpoint speeds must be strictly increasing, got {V.tolist()}")
    if not np.all(np.isfinite(E) & (E > 0)):
        raise ValueError(f"{what}: values must be finite and > 0, got {E.tolist()}")

    def eta(v: float) -> float:
        v = float(v)
        if v < V[0] - 1e-12 or v > V[-1] + 1e-12:
            raise ValueError(f"{what}: V = {v:g} m/s is outside the breakpoints {V[0]:g}..{V[-1]:g} m/s")
        return float(np.interp(v, V, E))

    return eta


def _table1_value(df: pd.DataFrame, comp: str, name: str) -> float:
    rows = df[(df["component"] == comp) & (df["parameter"] == name)]
    if len(rows) == 0:
        raise ValueError(f"Table 1: no row for component '{comp}', parameter '{name}'")
    if len(rows) > 1:
        raise ValueError(f"Table 1: {len(rows)} rows for component '{comp}', parameter '{name}'; need one")
    v = float(rows["value"].iloc[0])
    if not np.isfinite(v):
        raise ValueError(f"Table 1: component '{comp}', parameter '{name}' is not a number")
    return v


def units_from_table1(df: pd.DataFrame, r_c: float = 0.6, a: float = 1.0) -> tuple[LiftFan, ThrustDuct, dict]:
    """Lift fan, thrust duct and hover eta from the Table 1 data frame.

    df columns: component (fan|duct), parameter, value (diameter in mm, pitch in
    degree).  The root pitch is used as the station pitch (untwisted blades).
    Returns (LiftFan, ThrustDuct, {"fan": eta_hover, "duct": eta_hover})."""
    for col in ("component", "parameter", "value"):
        if col not in df.columns:
            raise ValueError(f"Table 1: missing column '{col}' (need component, parameter, value)")
    get = lambda c, n: _table1_value(df, c, n)
    pitch_f = math.radians(get("fan", "pitch_root"))
    fan = LiftFan(
        radius=get("fan", "diameter") / 2000.0,
        upper=Rotor(get("fan", "solidity"), get("fan", "cl_alpha"), pitch_f, int(get("fan", "n_blades_upper")), True),
        lower=Rotor(get("fan", "solidity"), get("fan", "cl_alpha"), pitch_f, int(get("fan", "n_blades_lower")), True),
        a=a, r_c=r_c)
    duct = ThrustDuct(
        radius=get("duct", "diameter") / 2000.0,
        rotor=Rotor(get("duct", "solidity"), get("duct", "cl_alpha"), math.radians(get("duct", "pitch_root")),
                    int(get("duct", "n_blades_rotor")), False),
        r_c=r_c)
    for what, rot in (("lift fan upper", fan.upper), ("lift fan lower", fan.lower), ("thrust duct", duct.rotor)):
        _check_rotor(rot, what)
    for what, unit in (("lift fan", fan), ("thrust duct", duct)):
        if not unit.radius > 0:
            raise ValueError(f"Table 1: {what} diameter must be > 0")
    return fan, duct, {"fan": get("fan", "eta_hover"), "duct": get("duct", "eta_hover")}


def bemt_dataset(fan: LiftFan, duct: ThrustDuct, eta_fan: Callable, eta_duct: Callable, rho: float,
                 rpm_fan: Sequence[float], rpm_duct: Sequence[float], V_axial: Sequence[float]) -> xr.Dataset:
    """Thrust against rotor speed for both units.

    Returns Dataset with coords rpm_fan (rpm), rpm_duct (rpm), V_axial (m s-1) and
    variables over (V_axial, rpm_*): T_fan, T_duct (N), CT_fan, CT_duct (1),
    lam_u, lam_l, F_u, F_l (fan), lam_duct (duct); eta_fan, eta_duct over V_axial."""
    rpm_fan = np.asarray(rpm_fan, dtype=float)
    rpm_duct = np.asarray(rpm_duct, dtype=float)
    V = np.asarray(V_axial, dtype=float)
    if np.any(rpm_fan <= 0) or np.any(rpm_duct <= 0):
        raise ValueError("rotor speed grids must be > 0 rpm")
    if np.any(V < 0):
        raise ValueError(f"axial speeds must be >= 0 m/s, got {V.tolist()}")
    nf, nd, nv = rpm_fan.size, rpm_duct.size, V.size
    out = {k: np.full((nv, nf), np.nan) for k in ("T_fan", "CT_fan", "lam_u", "lam_l", "F_u", "F_l")}
    out.update({k: np.full((nv, nd), np.nan) for k in ("T_duct", "CT_duct", "lam_duct")})
    ef = np.array([eta_fan(v) for v in V])
    ed = np.array([eta_duct(v) for v in V])
    for i, v in enumerate(V):
        for j, rpm in enumerate(rpm_fan):
            om = rpm * 2 * math.pi / 60
            c = fan_coefficients(fan, v / (om * fan.radius), ef[i])
            out["T_fan"][i, j] = rho * fan.disk_area * (om * fan.radius) ** 2 * c["CT"]
            out["CT_fan"][i, j] = c["CT"]
            for k in ("lam_u", "lam_l", "F_u", "F_l"):
                out[k][i, j] = c[k]
        for j, rpm in enumerate(rpm_duct):
            om = rpm * 2 * math.pi / 60
            c = duct_coefficients(duct, v / (om * duct.radius), ed[i])
            out["T_duct"][i, j] = rho * duct.disk_area * (om * duct.radius) ** 2 * c["CT"]
            out["CT_duct"][i, j] = c["CT"]
            out["lam_duct"][i, j] = c["lam"]
    df_, dd_ = ("V_axial", "rpm_fan"), ("V_axial", "rpm_duct")
    meta = {
        "T_fan": (df_, "N", "lift-fan thrust rho A (Omega R)^2 C_T"),
        "CT_fan": (df_, "1", "lift-fan thrust coefficient eta (C_T,u + C_T,l)"),
        "lam_u": (df_, "1", "upper-rotor inflow ratio at the characteristic station"),
        "lam_l": (df_, "1", "lower-rotor inflow ratio at the characteristic station"),
        "F_u": (df_, "1", "upper-rotor Prandtl tip-loss factor"),
        "F_l": (df_, "1", "lower-rotor Prandtl tip-loss factor"),
        "T_duct": (dd_, "N", "thrust-duct thrust rho A (Omega R)^2 C_T"),
        "CT_duct": (dd_, "1", "thrust-duct thrust coefficient eta C_T,rotor"),
        "lam_duct": (dd_, "1", "thrust-duct inflow ratio at the characteristic station"),
    }
    data = {k: xr.Variable(d, out[k], {"units": u, "long_name": ln}) for k, (d, u, ln) in meta.items()}
    data["eta_fan"] = xr.Variable(("V_axial",), ef, {"units": "1", "long_name": "lift-fan duct-lip factor eta(V)"})
    data["eta_duct"] = xr.Variable(("V_axial",), ed, {"units": "1", "long_name": "thrust-duct lip factor eta(V)"})
    coords = {
        "V_axial": xr.Variable(("V_axial",), V, {"units": "m s-1", "long_name": "axial freestream speed"}),
        "rpm_fan": xr.Variable(("rpm_fan",), rpm_fan, {"units": "rpm", "long_name": "lift-fan rotor speed"}),
        "rpm_duct": xr.Variable(("rpm_duct",), rpm_duct, {"units": "rpm", "long_name": "thrust-duct rotor speed"}),
    }
    return xr.Dataset(data, coords=coords)


def hover_rotor_speeds(fan: LiftFan, duct: ThrustDuct, eta_fan: float, eta_duct: float, rho: float,
                       T_fan: Sequence[float], T_duct: Sequence[float],
                       omega_bounds_fan: tuple, omega_bounds_duct: tuple) -> dict:
    """Hover (V_axial = 0) rotor speeds (rad s-1) and thrust slopes dT/dOmega (N s rad-1)
    for each required thrust pair.  Returns dict of arrays: omega_fan, omega_duct,
    dT_fan_domega, dT_duct_domega."""
    T_fan = np.asarray(T_fan, dtype=float)
    T_duct = np.asarray(T_duct, dtype=float)
    out = {k: np.full(T_fan.shape, np.nan) for k in ("omega_fan", "omega_duct", "dT_fan_domega", "dT_duct_domega")}
    for i in np.ndindex(T_fan.shape):
        of = rotor_speed_for_thrust(fan, rho, T_fan[i], 0.0, eta_fan, omega_bounds_fan, "lift fan")
        od = rotor_speed_for_thrust(duct, rho, T_duct[i], 0.0, eta_duct, omega_bounds_duct, "thrust duct")
        out["omega_fan"][i], out["omega_duct"][i] = of, od
        out["dT_fan_domega"][i] = thrust_slope(fan, rho, of, 0.0, eta_fan)
        out["dT_duct_domega"][i] = thrust_slope(duct, rho, od, 0.0, eta_duct)
    return out


# =========================================================================== hover balance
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


# =========================================================================== hover linear model
def hover_control_derivatives(T_duct, theta_duct_deg, dT_fan_domega, dT_duct_domega,
                              l_fan: float, l_duct: float) -> dict:
    """Dimensional control derivatives of the hover forces (body axes) over the sweep.

    Inputs (arrays over the sweep): T_duct (N), theta_duct (degree), thrust slopes
    (N s rad-1); arms l_fan, l_duct (m).  Controls: Omega_fan, Omega_duct (rad s-1),
    theta_duct (rad).  Fan thrust along -z at x = +l_fan; duct thrust
    (cos theta_duct, 0, -sin theta_duct) T_duct at x = -l_duct.

    Returns {input: {"Fx": array, "Fz": array, "My": array}} (N or N m per input unit).
    """
    T_d = np.asarray(T_duct, dtype=float)
    td = np.radians(np.asarray(theta_duct_deg, dtype=float))
    dTf = np.asarray(dT_fan_domega, dtype=float)
    dTd = np.asarray(dT_duct_domega, dtype=float)
    zero = np.zeros_like(T_d)
    return {
        "Omega_fan": {"Fx": zero, "Fz": -dTf, "My": l_fan * dTf},
        "Omega_duct": {"Fx": np.cos(td) * dTd, "Fz": -np.sin(td) * dTd, "My": -l_duct * np.sin(td) * dTd},
        "theta_duct": {"Fx": -T_d * np.sin(td), "Fz": -T_d * np.cos(td), "My": -l_duct * T_d * np.cos(td)},
    }


# =========================================================================== audit
def transition_implied_wing(V, T_fan, T_duct, theta_duct_deg, theta_deg: float, m: float, g: float,
                            rho: float, k: float, wing_areas: Sequence[float], CL_max: float,
                            CD_max: float, LD_min: float) -> xr.Dataset:
    """Wing lift and drag that each transition trim row implies through the paper's
    transition balance (force equations 1-2, with T_duct sin(theta_duct) in eq. 2).

    Lift L is normal to the (horizontal) flight path, drag D along it, pitch
    theta::

        L sin(theta) - D cos(theta) = m g sin(theta) - T_duct cos(theta_duct)  (= P)
        L cos(theta) + D sin(theta) = m g cos(theta) - T_fan - T_duct sin(theta_duct)  (= Q)
        => L = P sin + Q cos,  D = -P cos + Q sin.

    Also: L and D with the equation as printed (T_duct sin(theta)); M_wing/l_duct
    from the moment equation; the coefficient-area products CL S, CD S (m2) at
    q = rho V^2/2; CL, CD at each plausible wing area; the smallest area that
    could carry L at CL_max.  ``plausible`` = L > 0, D > 0, and on the largest
    plausible area CL <= CL_max and CD <= CD_max, and L/D >= LD_min.

    Arrays over ``V`` (m s-1); returns Dataset over (V) and (V, wing_area).
    """
    V = np.asarray(V, dtype=float)
    Tf = np.asarray(T_fan, dtype=float)
    Td = np.asarray(T_duct, dtype=float)
    td = np.radians(np.asarray(theta_duct_deg, dtype=float))
    th = math.radians(theta_deg)
    S = np.asarray(wing_areas, dtype=float)
    if np.any(V <= 0):
        raise ValueError("transition speeds must be > 0 m/s")
    if np.any(S <= 0):
        raise ValueError(f"plausible wing areas must be > 0 m2, got {S.tolist()}")
    s, c = math.sin(th), math.cos(th)
    P = m * g * s - Td * np.cos(td)
    Q = m * g * c - Tf - Td * np.sin(td)
    L = P * s + Q * c
    D = -P * c + Q * s
    Qp = m * g * c - Tf - Td * s                      # eq. 2 as printed (sin theta)
    Lp = P * s + Qp * c
    Dp = -P * c + Qp * s
    qd = 0.5 * rho * V ** 2
    CLS, CDS = L / qd, D / qd
    CL = CLS[:, None] / S[None, :]
    CD = CDS[:, None] / S[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        LD = np.where(D != 0, L / D, np.inf)
    S_min = L / (qd * CL_max)
    plausible = (D > 0) & (L > 0) & (CL[:, -1] <= CL_max) & (CD[:, -1] <= CD_max) & (LD >= LD_min)
    M_over_l = Td * np.sin(td) - k * Tf
    v = lambda a, u, ln: xr.Variable(("V",), a, {"units": u, "long_name": ln})
    w = lambda a, u, ln: xr.Variable(("V", "wing_area"), a, {"units": u, "long_name": ln})
    return xr.Dataset(
        {"L_wing": v(L, "N", "wing lift implied by the transition force balance"),
         "D_wing": v(D, "N", "wing drag implied by the transition force balance (< 0 is a thrust)"),
         "L_wing_printed_eq": v(Lp, "N", "wing lift implied with eq. 2 as printed (T_duct sin(theta))"),
         "D_wing_printed_eq": v(Dp, "N", "wing drag implied with eq. 2 as printed (T_duct sin(theta))"),
         "LD": v(LD, "1", "implied lift-to-drag ratio"),
         "CL_S": v(CLS, "m2", "implied lift coefficient times wing area L/q"),
         "CD_S": v(CDS, "m2", "implied drag coefficient times wing area D/q"),
         "S_min_CLmax": v(S_min, "m2", "smallest wing area carrying L at CL_max"),
         "M_wing_over_l_duct": v(M_over_l, "N", "wing pitch moment / l_duct implied by the moment equation"),
         "plausible": v(plausible, "1", "L > 0, D > 0, CL <= CL_max and CD <= CD_max on the largest area, L/D >= LD_min"),
         "CL": w(CL, "1", "implied lift coefficient on a plausible wing area"),
         "CD": w(CD, "1", "implied drag coefficient on a plausible wing area")},
        coords={"V": xr.Variable(("V",), V, {"units": "m s-1", "long_name": "forward speed (Table 3)"}),
                "wing_area": xr.Variable(("wing_area",), S, {"units": "m2", "long_name": "plausible wing area"})},
        attrs={"theta_deg": theta_deg, "CL_max": CL_max, "CD_max": CD_max, "LD_min": LD_min})


def table4_damping(V, real_root, pair_real, pair_imag) -> xr.Dataset:
    """Derived quantities of the transition eigenvalues (Table 4) over ``V``:
    pair natural frequency wn (rad s-1), damping zeta (1), period (s); time
    constants 1/|Re| (s) of the real root and of the pair, time to double ln2/Re
    (s, where Re > 0); counts of eigenvalues listed and with Re > 0."""
    V = np.asarray(V, dtype=float)
    rr, pr, pi_ = (np.asarray(a, dtype=float) for a in (real_root, pair_real, pair_imag))
    wn = np.hypot(pr, pi_)
    v = lambda a, u, ln: xr.Variable(("V",), a, {"units": u, "long_name": ln})
    with np.errstate(divide="ignore"):
        return xr.Dataset(
            {"pair_wn": v(wn, "rad s-1", "natural frequency of the listed complex pair"),
             "pair_zeta": v(-pr / wn, "1", "damping ratio of the listed complex pair"),
             "pair_period": v(2 * np.pi / np.abs(pi_), "s", "period of the listed complex pair"),
             "real_tau": v(1.0 / np.abs(rr), "s", "time constant 1/|Re| of the listed real root"),
             "pair_tau": v(1.0 / np.abs(pr), "s", "time constant 1/|Re| of the listed complex pair"),
             "real_t_double": v(np.where(rr > 0, math.log(2) / rr, np.nan), "s", "time to double of the real root"),
             "n_listed": v(np.full(V.size, 3), "1", "eigenvalues listed per speed (1 real + 1 pair)"),
             "n_unstable": v((rr > 0).astype(int) + 2 * (pr > 0).astype(int), "1",
                             "listed eigenvalues with positive real part"),
             "n_real_unstable": v((rr > 0).astype(int), "1", "listed real roots with positive real part"),
             "n_pair_unstable": v((pr > 0).astype(int), "1", "listed complex pairs with positive real part")},
            coords={"V": xr.Variable(("V",), V, {"units": "m s-1", "long_name": "forward speed (Table 4)"})})


def gravity_kinematic_rhs(x, m: float, g: float) -> np.ndarray:
    """Non-aerodynamic part of the longitudinal rigid-body equations (zero thrust change).

    x = (u, w, q, theta) in m s-1, m s-1, rad s-1, rad; returns the right-hand
    sides of m du/dt, m dw/dt (N), Iy dq/dt (N m, zero here) and dtheta/dt (rad s-1)::

        m du/dt = X - m g sin(theta) - m q w
        m dw/dt = Z + m g cos(theta) + m q u
    """
    u, w, q, th = x
    return np.array([-m * g * math.sin(th) - m * q * w, m * g * math.cos(th) + m * q * u, 0.0, q])


def gravity_kinematic_jacobian_fd(m: float, g: float, u: float, w: float, theta_deg: float,
                                  step: float = 1e-6) -> np.ndarray:
    """(4, 4) central-difference Jacobian of :func:`gravity_kinematic_rhs` at
    (u, w, q = 0, theta) -- the gravity and kinematic entries of the paper's B."""
    x0 = np.array([u, w, 0.0, math.radians(theta_deg)])
    J = np.zeros((4, 4))
    for j in range(4):
        e = np.zeros(4)
        e[j] = step
        J[:, j] = (gravity_kinematic_rhs(x0 + e, m, g) - gravity_kinematic_rhs(x0 - e, m, g)) / (2 * step)
    return J


def gravity_kinematic_printed(m: float, g: float, u: float, w: float, theta_deg: float) -> np.ndarray:
    """The gravity/kinematic entries of the paper's printed B (aerodynamic derivatives zeroed):
    theta column (-m w* - m g cos, m u* + m g sin, 0, 0), q column (0, 0, 0, 1)."""
    th = math.radians(theta_deg)
    B = np.zeros((4, 4))
    B[0, 3] = -m * w - m * g * math.cos(th)
    B[1, 3] = m * u + m * g * math.sin(th)
    B[3, 2] = 1.0
    return B


def inflow_printed(sigma: float, cla: float, pitch: float, r: float, lam_climb: float, F: float,
                   eta: float) -> float:
    """The paper's printed inflow expression, (sigma Cla/16F) sqrt(sigma Cla theta r/(8F) + c^2) - c eta,
    kept only to quantify the erratum (c = sigma Cla/(16F) - lam_climb/2)."""
    c = sigma * cla / (16.0 * F) - lam_climb / 2.0
    return sigma * cla / (16.0 * F) * math.sqrt(sigma * cla * pitch * r / (8.0 * F) + c * c) - c * eta


def match_eigenvalues(reference, computed) -> np.ndarray:
    """Index into ``computed`` of the eigenvalue assigned to each ``reference`` one
    (minimum total |difference|, scipy linear_sum_assignment; deterministic)."""
    ref = np.asarray(reference, dtype=complex)
    com = np.asarray(computed, dtype=complex)
    cost = np.abs(ref[:, None] - com[None, :])
    rows, cols = linear_sum_assignment(cost)
    out = np.empty(ref.size, dtype=int)
    out[rows] = cols
    return out


def _sorted_eigs(M: np.ndarray) -> np.ndarray:
    e = np.linalg.eigvals(M)
    return e[np.lexsort((e.imag, e.real))]


def hover_matrix_table2(deriv: Mapping, m: float, Iy: float, g: float, theta_deg: float,
                        printed_sign: bool = False) -> np.ndarray:
    """System matrix inv(diag(m, m, Iy, 1)) B at hover (u* = w* = 0), assembled by hand
    from the nine Table 2 derivatives {(force, var): value}.  ``printed_sign``
    uses the paper's +m g sin(theta*) in the Fz row instead of the standard -m g sin(theta*)."""
    th = math.radians(theta_deg)
    d = lambda f, v: float(deriv[(f, v)])
    zs = (1.0 if printed_sign else -1.0) * m * g * math.sin(th)
    B = np.array([[d("Fx", "u"), d("Fx", "w"), d("Fx", "q"), -m * g * math.cos(th)],
                  [d("Fz", "u"), d("Fz", "w"), d("Fz", "q"), zs],
                  [d("My", "u"), d("My", "w"), d("My", "q"), 0.0],
                  [0.0, 0.0, 1.0, 0.0]])
    return B / np.array([m, m, Iy, 1.0])[:, None]


def audit_dataset(table1: pd.DataFrame, table2: pd.DataFrame, table3: pd.DataFrame, table4: pd.DataFrame,
                  m: float, k: float, g: float, rho: float, Iy: float, theta_hover_deg: Sequence[float],
                  theta_transition_deg: float, wing_areas: Sequence[float], CL_max: float, CD_max: float,
                  LD_min: float,
                  bstate: tuple[float, float, float], r_c: float = 0.6, a: float = 1.0) -> xr.Dataset:
    """Computed evidence for the audit claims of paper 000 (see data/published/claims_ducted.csv).

    table1..4 : the paper's tables (data/ducted/*.csv); m (kg), k = l_fan/l_duct (1),
    g (m s-2), rho (kg m-3), Iy (kg m2); theta_hover_deg : hover pitch sweep (degree);
    theta_transition_deg : the fixed transition pitch (degree); wing_areas (m2),
    CL_max, CD_max, LD_min : plausibility bounds of a wing at that pitch; bstate = (u*, w*, theta*) (m s-1, m s-1,
    degree) for the B-matrix check.

    Returns a Dataset with: Table 3 implied wing forces (dims V_table3, wing_area);
    Table 4 derived damping (V_table4); Table 2 implied hover eigenvalues at theta* = 0
    (dim ``k``) and over the hover sweep with the standard and the printed sign
    (theta, k); determinant and rank; the gravity/kinematic part of B by finite
    differences, as printed and standard (state, state_in); inflow by the printed
    and standard forms at the characteristic station (rotor).
    """
    from vtolstudy.linear_vehicle import derivatives_from_table   # local: keeps the import graph one-way

    deriv, _ = derivatives_from_table(table2, "Table 2")
    for col in ("V", "T_fan", "T_duct", "theta_duct"):
        if col not in table3.columns:
            raise ValueError(f"Table 3: missing column '{col}'")
    for col in ("V", "real_root", "pair_real", "pair_imag"):
        if col not in table4.columns:
            raise ValueError(f"Table 4: missing column '{col}'")
    t3 = transition_implied_wing(table3["V"], table3["T_fan"], table3["T_duct"], table3["theta_duct"],
                                 theta_transition_deg, m, g, rho, k, wing_areas, CL_max, CD_max, LD_min)
    t3 = t3.rename({"V": "V_table3"})
    t4 = table4_damping(table4["V"], table4["real_root"], table4["pair_real"], table4["pair_imag"]).rename({"V": "V_table4"})

    A0 = hover_matrix_table2(deriv, m, Iy, g, 0.0)
    e0 = _sorted_eigs(A0)
    th = np.asarray(theta_hover_deg, dtype=float)
    es = np.array([_sorted_eigs(hover_matrix_table2(deriv, m, Iy, g, t)) for t in th])
    ep = np.array([_sorted_eigs(hover_matrix_table2(deriv, m, Iy, g, t, printed_sign=True)) for t in th])

    u_s, w_s, th_s = bstate
    J = gravity_kinematic_jacobian_fd(m, g, u_s, w_s, th_s)
    Bp = gravity_kinematic_printed(m, g, u_s, w_s, th_s)
    ths = math.radians(th_s)
    Bs = np.zeros((4, 4))
    Bs[0, 2], Bs[0, 3] = -m * w_s, -m * g * math.cos(ths)
    Bs[1, 2], Bs[1, 3] = m * u_s, -m * g * math.sin(ths)
    Bs[3, 2] = 1.0

    fan, duct, eta_h = units_from_table1(table1, r_c, a)
    rows = []
    lam_u, F_u = station_inflow(fan.upper, fan.r_c, 0.0)
    lam_l, F_l = station_inflow(fan.lower, fan.r_c, lam_u / fan.a)
    lam_d, F_d = station_inflow(duct.rotor, duct.r_c, 0.0)
    for name, rot, r, lc, lam, F, eta in (("fan_upper", fan.upper, fan.r_c, 0.0, lam_u, F_u, eta_h["fan"]),
                                          ("fan_lower", fan.lower, fan.r_c, lam_u / fan.a, lam_l, F_l, 1.0),
                                          ("duct", duct.rotor, duct.r_c, 0.0, lam_d, F_d, eta_h["duct"])):
        lp = inflow_printed(rot.sigma, rot.cla, rot.pitch, r, lc, F, eta)
        l0 = inflow_printed(rot.sigma, rot.cla, 0.0, r, lc, F, eta)
        ct0 = 0.5 * rot.sigma * rot.cla * (0.0 * r * r - l0 * r)      # station C_T at zero pitch
        rows.append((name, lam, lp, station_ct(rot, r, lam), station_ct(rot, r, lp), l0, ct0, F))
    rn = [x[0] for x in rows]
    col = lambda i: np.array([x[i] for x in rows])
    rv = lambda arr, u, ln: xr.Variable(("rotor",), arr, {"units": u, "long_name": ln})

    sv = lambda arr, dims, u, ln: xr.Variable(dims, arr, {"units": u, "long_name": ln})
    ds = xr.Dataset(
        {"hover_eig_real": sv(e0.real, ("k",), "rad s-1", "eigenvalues Table 2 implies at theta* = 0, real part"),
         "hover_eig_imag": sv(e0.imag, ("k",), "rad s-1", "eigenvalues Table 2 implies at theta* = 0, imaginary part"),
         "hover_det_A": sv(float(np.linalg.det(A0)), (), "s-4", "determinant of the hover system matrix (0 iff a zero eigenvalue)"),
         "hover_rank_A": sv(int(np.linalg.matrix_rank(A0)), (), "1", "rank of the hover system matrix"),
         "n_states": sv(A0.shape[0], (), "1", "states of the longitudinal model X = [du, dw, dq, dtheta]"),
         "sweep_eig_real": sv(es.real, ("theta", "k"), "rad s-1", "Table 2 hover eigenvalues over pitch, standard B, real part"),
         "sweep_eig_imag": sv(es.imag, ("theta", "k"), "rad s-1", "Table 2 hover eigenvalues over pitch, standard B, imaginary part"),
         "sweep_eig_printed_real": sv(ep.real, ("theta", "k"), "rad s-1", "hover eigenvalues over pitch with the printed +m g sin(theta*), real part"),
         "sweep_eig_printed_imag": sv(ep.imag, ("theta", "k"), "rad s-1", "hover eigenvalues over pitch with the printed +m g sin(theta*), imaginary part"),
         "B_gk_fd": sv(J, ("state", "state_in"), "N (or N m) per state unit", "gravity/kinematic part of B by finite differences of the rigid-body equations"),
         "B_gk_printed": sv(Bp, ("state", "state_in"), "N (or N m) per state unit", "gravity/kinematic part of B as printed"),
         "B_gk_standard": sv(Bs, ("state", "state_in"), "N (or N m) per state unit", "gravity/kinematic part of B, standard small-disturbance form"),
         "inflow_standard": rv(col(1), "1", "hover inflow ratio at r_c, standard BEMT"),
         "inflow_printed": rv(col(2), "1", "hover inflow ratio at r_c, the printed expression"),
         "ct_standard": rv(col(3), "1", "station thrust coefficient with the standard inflow"),
         "ct_printed": rv(col(4), "1", "station thrust coefficient with the printed inflow"),
         "inflow_printed_zero_pitch": rv(col(5), "1", "printed inflow at zero blade pitch (standard: 0)"),
         "ct_printed_zero_pitch": rv(col(6), "1", "station thrust coefficient at zero pitch with the printed inflow (standard: 0)"),
         "tip_loss_F": rv(col(7), "1", "Prandtl F at the station (standard inflow)")},
        coords={"k": sv(np.arange(4), ("k",), "1", "eigenvalue index (sorted by real part)"),
                "theta": sv(th, ("theta",), "degree", "hover pitch attitude"),
                "state": sv(np.array(STATES), ("state",), "1", "state (row)"),
                "state_in": sv(np.array(STATES), ("state_in",), "1", "state (column)"),
                "rotor": sv(np.array(rn), ("rotor",), "1", "rotor")})
    ds = xr.merge([ds, t3, t4], combine_attrs="override")    # keeps every variable's units/long_name
    ds.attrs = {}
    ds.attrs.update({"mass": m, "arm_ratio": k, "Iy": Iy, "g": g, "rho": rho,
                     "theta_transition_deg": theta_transition_deg, "CL_max": CL_max, "CD_max": CD_max, "LD_min": LD_min,
                     "bstate_u": u_s, "bstate_w": w_s, "bstate_theta_deg": th_s})
    return ds


# =========================================================================== pitch-pulse simulation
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
    solution expm(A_cl t) x0 (``max_error_vs_expm`` attribute, state units).

    Returns Dataset over (time, case, loop): u, w (m s-1), q (degree s-1), theta
    (degree); over (time, case, input): the closed-loop control deviations (input units).
    """
    from scipy.integrate import solve_ivp
    from scipy.linalg import expm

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
            exact = np.array([expm(M * tk) @ x0 for tk in t])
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
