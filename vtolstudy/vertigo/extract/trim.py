"""Vertigo extractors of the equilibrium sweep (trim.nc).
"""
from __future__ import annotations


import numpy as np
import xarray as xr

from vtolstudy.claims.extract import Unavailable, extractor, need, variables
from vtolstudy.vertigo.extract.base import PAPER_NUMBERS, TRIM, _attr, _nearest, _refine_extremum

# ----------------------------------------------------------------------------- trim

_TRIM_VARS = ("alpha", "alpha_w", "thrust", "delta_m", "N_p", "power", "V_R", "converged")


def _trim(artifacts, *names, art=TRIM) -> xr.Dataset:
    """Converged points of the trim sweep (or of the sweep ``art``, e.g. the tunnel), sorted by V."""
    ds = need(artifacts, art)
    variables(ds, art, "converged", *names)
    conv = np.asarray(ds["converged"].values).astype(bool)
    if not conv.any():
        raise Unavailable(f"artifact {art} has no converged point")
    return ds.isel(V=np.flatnonzero(conv)).sortby("V")


#: largest gap (m s-1) between the two converged points a trim quantity is interpolated between
V_INTERP_GAP = 0.5


def _trim_at(artifacts, V, var, art=TRIM):
    """Trim `var` at airspeed V: the sweep point itself, else linear interpolation between
    the converged points bracketing V (gap <= V_INTERP_GAP), else the end point within
    V_MATCH_TOL (e.g. 12.9 for 13 m s-1). Returns (value, description of the point used)."""
    ds = _trim(artifacts, var, art=art)
    Vs = ds["V"].values.astype(float)
    y = ds[var].values.astype(float)
    j = int(np.argmin(np.abs(Vs - V)))
    if abs(Vs[j] - V) <= 1e-9:
        return float(y[j]), f"V = {Vs[j]:g} m s-1"
    if Vs[0] < V < Vs[-1]:
        k = int(np.searchsorted(Vs, V))
        if Vs[k] - Vs[k - 1] <= V_INTERP_GAP:
            return float(np.interp(V, Vs[k - 1:k + 1], y[k - 1:k + 1])), (
                f"V = {V:g} m s-1 (interpolated between {Vs[k - 1]:g} and {Vs[k]:g})")
    i = _nearest(Vs, V, art + " (converged)")
    return float(y[i]), f"V = {Vs[i]:g} m s-1 (nearest converged point to {V:g})"


def _argext(artifacts, var, kind, art=TRIM):
    """(V*, value*, alpha*, ds) at the min or max over V of `var`, parabolic refinement."""
    ds = _trim(artifacts, var, "alpha", art=art)
    V = ds["V"].values.astype(float)
    y = ds[var].values.astype(float)
    i = int(np.argmin(y) if kind == "min" else np.argmax(y))
    Vs, ys = _refine_extremum(V, y, i)
    a = float(np.interp(Vs, V, ds["alpha"].values.astype(float)))
    return Vs, ys, a, ds


@extractor
def power_hover(artifacts):
    v, where = _trim_at(artifacts, 0.1, "power")
    return v, f"trim power at {where} (the tunnel's hover is 0 m s-1)"


def _prop_forces(artifacts, art=TRIM):
    """(ds, F_vertical, F_horizontal) of the propellers (N) over the converged sweep."""
    ds = _trim(artifacts, "thrust", "N_p", "alpha", art=art)
    a = np.radians(ds["alpha"].values.astype(float))
    T = ds["thrust"].values.astype(float)
    N = ds["N_p"].values.astype(float)
    return ds, T * np.sin(a) + N * np.cos(a), T * np.cos(a) - N * np.sin(a)


def _weight(ds, art=TRIM):
    return float(_attr(ds, art, "mass")) * float(_attr(ds, art, "g"))


@extractor
def trim_converged(artifacts):
    ds = need(artifacts, TRIM)
    (conv,) = variables(ds, TRIM, "converged")
    c = np.asarray(conv.values).astype(bool)
    V = ds["V"].values
    return float(c.mean()), f"{int(c.sum())} of {c.size} sweep points converged, V from {V.min():g} to {V.max():g} m s-1"


@extractor
def trim_relerr(artifacts):
    ds = need(artifacts, TRIM)
    conv, res = variables(ds, TRIM, "converged", "residual")
    c = np.asarray(conv.values).astype(bool)
    r = float(np.nanmax(np.asarray(res.values, dtype=float)))
    ok = bool(c.all() and r < 1e-6)
    return float(ok), f"max residual 2-norm {r:.2g} (absolute, mixed SI units) over {c.size} points, all converged: {bool(c.all())}"


@extractor
def aw_max(artifacts):
    V, y, a, _ = _argext(artifacts, "alpha_w", "max")
    return y, f"max trim alpha_w {y:.4g} deg at V = {V:.3g} m s-1, alpha = {a:.3g} deg"


@extractor
def aw_max_alpha(artifacts):
    V, y, a, _ = _argext(artifacts, "alpha_w", "max")
    return a, f"trim alpha at the max of alpha_w ({y:.3g} deg, V = {V:.3g} m s-1)"


@extractor
def aw_nostall(artifacts):
    ds = _trim(artifacts, "alpha_w")
    m = float(ds["alpha_w"].max())
    return float(m < PAPER_NUMBERS["stall_alpha"][0]), f"max trim alpha_w {m:.4g} deg vs stall angle 23 deg"


@extractor
def dm_max(artifacts):
    V, y, a, ds = _argext(artifacts, "delta_m", "max")
    return y, f"max trim delta_m {y:.4g} deg at V = {V:.3g} m s-1 (min {float(ds['delta_m'].min()):.3g} deg)"


@extractor
def dm_within_30(artifacts):
    ds = _trim(artifacts, "delta_m")
    m = float(np.abs(ds["delta_m"].values).max())
    return float(m <= 30.0), f"max |delta_m| {m:.4g} deg over the converged sweep"


@extractor
def dm_slope_inversion(artifacts):
    ds = _trim(artifacts, "delta_m")
    y = ds["delta_m"].values
    i = int(np.argmax(y))
    return float(0 < i < y.size - 1), f"argmax of trim delta_m at V = {float(ds['V'].values[i]):g} m s-1 (index {i} of {y.size})"


@extractor
def vr_min_V(artifacts):
    V, y, a, _ = _argext(artifacts, "V_R", "min")
    return V, f"argmin over V of trim V_R ({y:.4g} m s-1) at V = {V:.3g} m s-1"


@extractor
def vr_min_alpha(artifacts):
    V, y, a, _ = _argext(artifacts, "V_R", "min")
    return a, f"trim alpha at the argmin of V_R (V = {V:.3g} m s-1): {a:.3g} deg"


@extractor
def propx_max_alpha(artifacts):
    ds, _, Fx = _prop_forces(artifacts)
    V = ds["V"].values.astype(float)
    i = int(np.argmax(Fx))
    Vs, F = _refine_extremum(V, Fx, i)
    a = float(np.interp(Vs, V, ds["alpha"].values.astype(float)))
    return a, f"max of T cos alpha - N_p sin alpha ({F:.4g} N) at V = {Vs:.3g} m s-1, alpha = {a:.3g} deg"


@extractor
def propz_increasing(artifacts):
    ds, Fz, _ = _prop_forces(artifacts)
    a = ds["alpha"].values.astype(float)
    order = np.argsort(a)
    d = np.diff(Fz[order])
    tol = 1e-9 * max(1.0, float(np.abs(Fz).max()))
    n_bad = int(np.sum(d < -tol))
    return float(n_bad == 0), f"propeller vertical force decreases with alpha at {n_bad} of {d.size} steps"




# issue 18: the start of the transition (sec. 9.0 / Fig. 31) is the trimmed equilibrium at 13 m/s, so
# its pitch and alpha_w are trim quantities, judged on trim.nc (level flight: theta = alpha)
@extractor
def trim_theta_13(artifacts):
    v, where = _trim_at(artifacts, 13.0, "alpha")
    return v, f"trim pitch at {where} (level flight: theta = alpha; the transition starts from this equilibrium)"


@extractor
def trim_aw_minus_theta_13(artifacts):
    aw, where = _trim_at(artifacts, 13.0, "alpha_w")
    a, _ = _trim_at(artifacts, 13.0, "alpha")
    return aw - a, f"trim alpha_w - theta at {where} = {aw:.4g} - {a:.4g} deg (theta = alpha in level flight)"


#: sec. 5.0 / Fig. 20 'good agreement' (issue 28): the wind-tunnel points the text prints (sec. 3.1, Fig. 11:
#: alpha 13 deg at 13 m/s, 20 deg at 9 m/s, 50 deg at 4 m/s), and the A rule's +-2 deg for an approximate
#: agreement of angles ("good agreement" is a hedge, data/published/README.md rule A)
FIG20_POINTS = ((13.0, 13.0), (9.0, 20.0), (4.0, 50.0))
FIG20_MARGIN = 2.0


@extractor
def fig20_agreement(artifacts):
    """'The computational results are in good agreement with the wind-tunnel measurements (Fig. 11 and
    discrete points in Fig. 20)' (sec. 5.0): the computed equilibrium (the Fig. 19 system, our trim.nc)
    against the tunnel points the text prints. 1 when the trimmed alpha is within FIG20_MARGIN of every
    point of FIG20_POINTS, else 0; the note gives each difference."""
    parts, ok = [], True
    for V, a_pub in FIG20_POINTS:
        a, where = _trim_at(artifacts, V, "alpha")
        d = a - a_pub
        ok &= abs(d) <= FIG20_MARGIN
        parts.append(f"{a:.3g} deg at {where} vs {a_pub:g} ({d:+.3g})")
    return float(ok), "trimmed alpha " + "; ".join(parts) + f" (agreement: every |difference| <= {FIG20_MARGIN:g} deg)"
