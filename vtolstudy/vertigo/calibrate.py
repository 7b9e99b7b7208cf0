"""Calibration of the Vertigo aerodynamic coefficients (paper 001, sec. 2).

Two coefficient sets, both referred to the propeller disk area:
- ``paper``: the printed coefficients (Kp, Kv, CD0, Ki, xp, xe, CL_dm, Cm_dm),
  with the standard error of a printed value taken as half a unit of its last
  digit, and the Lamar chord identified by least squares from the stated fact
  that C_m(CG) vanishes near 15 deg (a calibration claim);
- ``external``: Kp, Kv, CD0, Ki fitted by least squares to the digitized
  inverse-Zimmerman wind-tunnel curves (data/external/low_ar_wings), converted
  from wing-area to disk-area reference; the moment and elevon coefficients,
  which those data do not contain, are the paper's, and the chord is refitted
  with the external Kp, Kv.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from .aero import WingCoefficients, cm_cg, drag_coefficient, lift_to_drag, polhamus_cl

COEFFICIENTS = ("Kp", "Kv", "CD0", "Ki", "xp", "xe", "chord", "CL_dm", "Cm_dm")


def wing_to_disk_area_ratio(wing_area: float, prop_diameter: float) -> float:
    """S_wing / A_disk with A_disk = pi D^2 / 4: converts wing-area coefficients to the disk reference."""
    if not (wing_area > 0 and prop_diameter > 0):
        raise ValueError(f"wing_area and prop_diameter must be > 0, got {wing_area}, {prop_diameter}")
    return float(wing_area / (np.pi * prop_diameter**2 / 4.0))


def printed_precision(value: float) -> float:
    """Half a unit of the last printed digit of ``value`` (as written in config)."""
    text = repr(float(value)).rstrip("0")
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** (-decimals)


def cm_zero_alpha(coef: WingCoefficients, x_cg: float, ref_length: float, lo_deg=1.0, hi_deg=60.0) -> float:
    """Angle (deg) in (lo, hi) where C_m(CG) changes sign from + to -, or NaN if none."""
    f = lambda a: float(cm_cg(np.radians(a), coef, x_cg, ref_length))
    grid = np.arange(lo_deg, hi_deg + 1e-9, 0.5)
    vals = np.array([f(a) for a in grid])
    idx = np.nonzero((vals[:-1] > 0) & (vals[1:] <= 0))[0]
    if idx.size == 0:
        return float("nan")
    from scipy.optimize import brentq   # here: importers of the coefficient table skip scipy.optimize
    return float(brentq(f, grid[idx[0]], grid[idx[0] + 1], xtol=1e-12))


def chord_for_cm_zero(alpha_zero_deg, coef: WingCoefficients, x_cg):
    """Chord c (m) for which C_m(CG) of eq. (3) vanishes at alpha_zero_deg.

    C_m(CG) l = -[Kp s c (xp c - x_cg) + Kv s|s| (xe c - x_cg)] is linear in c,
    so the zero is c = x_cg (Kp s c + Kv s|s|) / (xp Kp s c + xe Kv s|s|),
    with s, c = sin, cos of the angle (the chord 'c' in the formula is cos).
    """
    a = np.radians(alpha_zero_deg)
    pot = coef.Kp * np.sin(a) * np.cos(a)
    vort = coef.Kv * np.sin(a) * abs(np.sin(a))
    return float(x_cg * (pot + vort) / (coef.xp * pot + coef.xe * vort))


def fit_chord(coef: WingCoefficients, x_cg, ref_length, alpha_zero_deg, sigma_deg, bounds):
    """Chord c (m) such that C_m(CG) vanishes at alpha_zero_deg (a calibration claim).

    One equation, one unknown, linear in c: the least-squares solution is the
    exact zero (:func:`chord_for_cm_zero`, residual 0). Its standard error
    propagates the claim's uncertainty: stderr = |dc/dalpha_0| sigma_deg.
    Returns dict(value, stderr, residual_deg, cost, success, stable_slope).
    """
    lo, hi = bounds
    if not 0 < lo < hi:
        raise ValueError(f"vertigo.aero.chord.bounds must satisfy 0 < lo < hi, got {bounds}")
    c = chord_for_cm_zero(alpha_zero_deg, coef, x_cg)
    h = 1e-3
    slope = (chord_for_cm_zero(alpha_zero_deg + h, coef, x_cg) - chord_for_cm_zero(alpha_zero_deg - h, coef, x_cg)) / (2 * h)
    fitted = _replace(coef, chord=c)
    a0 = cm_zero_alpha(fitted, x_cg, ref_length)
    dcm = float(cm_cg(np.radians(alpha_zero_deg + 0.01), fitted, x_cg, ref_length) - cm_cg(np.radians(alpha_zero_deg - 0.01), fitted, x_cg, ref_length))
    return {
        "value": c,
        "stderr": float(abs(slope) * sigma_deg),
        "residual_deg": float(a0 - alpha_zero_deg),
        "cost": 0.5 * float((a0 - alpha_zero_deg) / sigma_deg) ** 2,
        "success": bool(lo <= c <= hi and np.isfinite(a0)),
        "stable_slope": bool(dcm < 0),
    }


def _replace(coef: WingCoefficients, **kw) -> WingCoefficients:
    d = dict(coef.__dict__)
    d.update(kw)
    return WingCoefficients(**d)


def fit_polhamus(alpha_deg, CL, Kp0=2.0, Kv0=1.0, with_cov=False):
    """Least-squares (Kp, Kv) of eq. (1) to CL(alpha) points; returns values, stderrs, residuals
    (and the 2x2 covariance if with_cov)."""
    a = np.radians(np.asarray(alpha_deg, dtype=float))
    y = np.asarray(CL, dtype=float)
    if a.size < 3:
        raise ValueError("at least 3 lift points are needed to fit Kp, Kv")
    from scipy.optimize import least_squares   # here: importers of the coefficient table skip scipy.optimize
    sol = least_squares(lambda p: polhamus_cl(a, p[0], p[1]) - y, [Kp0, Kv0], xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return (sol.x, _stderr(sol, a.size), sol.fun) + ((_covariance(sol, a.size),) if with_cov else ())


def fit_polar(CL, CD, with_cov=False):
    """Least-squares (CD0, Ki) of eq. (2) to (CL, CD) pairs (and the 2x2 covariance if with_cov)."""
    CL = np.asarray(CL, dtype=float)
    y = np.asarray(CD, dtype=float)
    from scipy.optimize import least_squares   # here: importers of the coefficient table skip scipy.optimize
    sol = least_squares(lambda p: p[0] + p[1] * CL**2 - y, [0.05, 0.3], xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return (sol.x, _stderr(sol, CL.size), sol.fun) + ((_covariance(sol, CL.size),) if with_cov else ())


def _covariance(sol, n):
    """Covariance of the fitted parameters from the Jacobian at the optimum: s^2 (J^T J)^-1."""
    J = sol.jac
    dof = max(n - J.shape[1], 1)
    s2 = 2 * sol.cost / dof
    return np.linalg.pinv(J.T @ J) * s2


def _stderr(sol, n):
    """Standard errors from the Jacobian at the optimum: sqrt(diag(s^2 (J^T J)^-1))."""
    return np.sqrt(np.diag(_covariance(sol, n)))


def external_fit(table, aspect_ratio, alpha_min_deg, alpha_max_deg, area_ratio):
    """Fit Kp, Kv, CD0, Ki to the digitized curves of one aspect ratio.

    table : pandas DataFrame with columns aspect_ratio, coefficient (CL|CD),
    alpha_deg, value (wing-area reference). area_ratio = S_wing / A_disk
    converts to the disk reference: force coefficients scale by area_ratio,
    Ki by 1/area_ratio. Returns dict of values/stderrs (disk reference) and the
    data points used with their residuals (wing reference).
    """
    sub = table[np.isclose(table["aspect_ratio"], aspect_ratio)]
    if sub.empty:
        raise ValueError(f"vertigo.aero.external.aspect_ratio = {aspect_ratio}: no such curve in the data; "
                         f"allowed: {sorted(set(table['aspect_ratio']))}")
    cl = sub[sub["coefficient"] == "CL"].sort_values("alpha_deg")
    cd = sub[sub["coefficient"] == "CD"].sort_values("alpha_deg")
    in_range = lambda d: d[(d["alpha_deg"] >= alpha_min_deg) & (d["alpha_deg"] <= alpha_max_deg)]
    clf, cdf = in_range(cl), in_range(cd)
    (Kp, Kv), (sKp, sKv), rCL, cCL = fit_polhamus(clf["alpha_deg"], clf["value"], with_cov=True)
    CL_at_cd = np.interp(cdf["alpha_deg"], cl["alpha_deg"], cl["value"])
    (CD0, Ki), (sCD0, sKi), rCD, cCD = fit_polar(CL_at_cd, cdf["value"], with_cov=True)
    r = area_ratio
    sCL, sCD = np.array([r, r]), np.array([r, 1.0 / r])
    return {
        # joint covariance blocks of the two fits (disk reference): (names, matrix)
        "covariance": [(("Kp", "Kv"), cCL * np.outer(sCL, sCL)), (("CD0", "Ki"), cCD * np.outer(sCD, sCD))],
        "values": {"Kp": Kp * r, "Kv": Kv * r, "CD0": CD0 * r, "Ki": Ki / r},
        "stderr": {"Kp": sKp * r, "Kv": sKv * r, "CD0": sCD0 * r, "Ki": sKi / r},
        "wing_values": {"Kp": Kp, "Kv": Kv, "CD0": CD0, "Ki": Ki},
        "cl_points": (cl["alpha_deg"].to_numpy(), cl["value"].to_numpy()),
        "cd_points": (cd["alpha_deg"].to_numpy(), cd["value"].to_numpy()),
        "cl_fit_alpha": clf["alpha_deg"].to_numpy(), "cl_residual": rCL,
        "cd_fit_alpha": cdf["alpha_deg"].to_numpy(), "cd_residual": rCD,
    }


def aero_dataset(sets: dict, stderrs: dict, x_cg, ref_length, external: dict, area_ratio, selected: str,
                 covariances: dict | None = None):
    """Assemble aero.nc: coefficient table, model curves over alpha, digitized data.

    sets/stderrs: {set_name: {coefficient: value}}. covariances: {set_name: [(names, matrix)]},
    the joint covariance blocks of the fitted coefficients of each set (stored as
    ``covariance`` (set, coefficient, coefficient_in), zero outside the blocks, with the
    flag ``fitted`` (set, coefficient); a printed coefficient is not fitted). Curves: CL (Polhamus,
    eq. 1, the sec. 2 model), CL_linear (Fig. 19 law, slope Kp), CD (eq. 2 with
    Polhamus CL), LD and Cm_cg (Lamar, eq. 3 moved to the CG), alpha from -10
    to 90 deg by 0.5 deg, dm = 0.
    """
    names = list(sets)
    alpha = np.round(np.arange(-10.0, 90.0 + 1e-9, 0.5), 6)
    a = np.radians(alpha)
    val = np.array([[sets[s][c] for c in COEFFICIENTS] for s in names])
    err = np.array([[stderrs[s][c] for c in COEFFICIENTS] for s in names])
    curves = {k: [] for k in ("CL", "CL_linear", "CD", "LD", "Cm_cg")}
    for s in names:
        co = WingCoefficients(**sets[s])
        CL = polhamus_cl(a, co.Kp, co.Kv)
        curves["CL"].append(CL)
        curves["CL_linear"].append(co.Kp * a)
        curves["CD"].append(drag_coefficient(CL, co))
        curves["LD"].append(lift_to_drag(a, co, "polhamus"))
        curves["Cm_cg"].append(cm_cg(a, co, x_cg, ref_length))
    sa = ("set", "alpha")
    ds = xr.Dataset(
        {
            "value": (("set", "coefficient"), val, {"units": "1", "long_name": "coefficient value (disk-area reference; chord in m; Kp, Kv, CL_dm, Cm_dm per rad)"}),
            "stderr": (("set", "coefficient"), err, {"units": "1", "long_name": "standard error (fit) or half the last printed digit (printed value)"}),
            "CL": (sa, np.array(curves["CL"]), {"units": "1", "long_name": "lift coefficient, Polhamus eq. 1 (disk-area reference)"}),
            "CL_linear": (sa, np.array(curves["CL_linear"]), {"units": "1", "long_name": "lift coefficient, linear law of Fig. 19 (slope Kp)"}),
            "CD": (sa, np.array(curves["CD"]), {"units": "1", "long_name": "drag coefficient, eq. 2 with Polhamus lift"}),
            "LD": (sa, np.array(curves["LD"]), {"units": "1", "long_name": "lift-to-drag ratio, eqs. 1-2"}),
            "Cm_cg": (sa, np.array(curves["Cm_cg"]), {"units": "1", "long_name": "pitching moment coefficient at the CG, Lamar eq. 3 (reference length l)"}),
        },
        coords={
            "set": ("set", names, {"long_name": "coefficient set"}),
            "coefficient": ("coefficient", list(COEFFICIENTS), {"long_name": "coefficient name"}),
            "alpha": ("alpha", alpha, {"units": "degree", "long_name": "angle of attack"}),
        },
    )
    cov = np.zeros((len(names), len(COEFFICIENTS), len(COEFFICIENTS)))
    fitted = np.zeros((len(names), len(COEFFICIENTS)), dtype=bool)
    for i, s in enumerate(names):
        for block, M in (covariances or {}).get(s, []):
            idx = [COEFFICIENTS.index(b) for b in block]
            cov[i][np.ix_(idx, idx)] = np.asarray(M, dtype=float)
            fitted[i, idx] = True
    ds["covariance"] = (("set", "coefficient", "coefficient_in"), cov, {
        "units": "1", "long_name": "covariance of the fitted coefficients (joint blocks of each fit; zero outside them)"})
    ds["fitted"] = (("set", "coefficient"), fitted, {"units": "1", "long_name": "coefficient fitted (True) or printed/config (False)"})
    ds = ds.assign_coords(coefficient_in=("coefficient_in", list(COEFFICIENTS), {"long_name": "coefficient name (column)"}))
    cla, clv = external["cl_points"]
    cda, cdv = external["cd_points"]
    ds["ext_alpha_CL"] = ("ext_cl_point", cla, {"units": "degree", "long_name": "digitized angle of attack (lift curve)"})
    ds["ext_CL"] = ("ext_cl_point", clv * area_ratio, {"units": "1", "long_name": "digitized lift coefficient converted to disk-area reference"})
    ds["ext_alpha_CD"] = ("ext_cd_point", cda, {"units": "degree", "long_name": "digitized angle of attack (drag curve)"})
    ds["ext_CD"] = ("ext_cd_point", cdv * area_ratio, {"units": "1", "long_name": "digitized drag coefficient converted to disk-area reference"})
    ds["ext_CL_residual"] = ("ext_cl_fit_point", external["cl_residual"], {"units": "1", "long_name": "lift fit residual (wing-area reference)"})
    ds["ext_CL_residual_alpha"] = ("ext_cl_fit_point", external["cl_fit_alpha"], {"units": "degree", "long_name": "alpha of the lift fit points"})
    ds["ext_CD_residual"] = ("ext_cd_fit_point", external["cd_residual"], {"units": "1", "long_name": "drag fit residual (wing-area reference)"})
    ds["ext_CD_residual_alpha"] = ("ext_cd_fit_point", external["cd_fit_alpha"], {"units": "degree", "long_name": "alpha of the drag fit points"})
    ds.attrs.update({"selected_set": selected, "area_ratio_wing_to_disk": float(area_ratio),
                     "x_cg": float(x_cg), "reference_length": float(ref_length)})
    return ds
