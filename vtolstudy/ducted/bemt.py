"""Ducted-fan BEMT propulsion (paper 000): lift fan and thrust duct at a characteristic station.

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
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import pandas as pd
import xarray as xr
from scipy.optimize import brentq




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


