"""Claim-to-artifact extractors for the Vertigo paper (seed 001).

``EXTRACTORS[claim_id](artifacts) -> (reproduced_value, note)`` for every row
of data/published/claims_vertigo.csv. ``artifacts`` is a ``dict[str,
xarray.Dataset]`` keyed by artifact name (``"vertigo/aero"``,
``"vertigo/trim"``, ``"vertigo/modes"``, ``"vertigo/lqr"``,
``"vertigo/sim_transition"``; contents in docs/architecture.md).

Return values
-------------
- a float: the quantity computed by the pipeline, in the claim's unit
  (angles in degree, eigenvalues in rad s-1, power in W, ...);
- ``float('nan')``: the pipeline was evaluated but has no value of the claimed
  kind (no complex eigenvalue, no zero crossing, hover never reached): a
  failed reproduction, which compares as a failure;
- ``None``: the claim cannot be computed from these artifacts: the artifact or
  one of its variables is missing, or the claim is not reproducible at all
  (``NOT_REPRODUCIBLE`` gives the reason).
The note always says what was computed (e.g. which eigenvalue was matched and
at which sweep speed).

Audit claims are computed from the paper's own printed numbers
(``PAPER_NUMBERS``), never from config, and need no artifact.

Pure functions: no file access, no printing.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np
import xarray as xr

from vtolstudy.extract_common import Unavailable, extractor, need, not_reproducible, variables
from scipy.optimize import linear_sum_assignment

Artifacts = dict
Result = tuple  # (float | None, str)

AERO, TRIM, MODES, LQR, SIM = (
    "vertigo/aero", "vertigo/trim", "vertigo/modes", "vertigo/lqr", "vertigo/sim_transition")

#: largest distance (m s-1) between a claim's speed and the sweep point used for it
#: (half the paper's 0.2 m s-1 step, plus float slack): no search across the sweep.
V_MATCH_TOL = 0.101
#: an eigenvalue is real when |imag| <= REAL_TOL * max(1, |lambda|)
REAL_TOL = 1e-9
#: a real part above this (rad s-1) counts as unstable (excludes the structural zero)
UNSTABLE_TOL = 1e-6
#: smooth pole evolution: largest matched pole displacement per 0.2 m s-1 step,
#: as a fraction of the largest pole modulus over the sweep (claim V001-POLES-SMOOTH)
SMOOTH_FRACTION = 0.10
#: "hover reached": airspeed below this (m s-1) for the rest of the simulation
HOVER_SPEED = 0.5
#: "pitch rises smoothly": theta never drops more than this (degree) below its running max
THETA_DROP_TOL = 0.5
STANDARD_GRAVITY = 9.80665  # m s-2, for audits (the paper gives no g)

#: the paper's printed inputs used by the audit extractors: name -> (value, unit, location)
PAPER_NUMBERS = {
    "wing_area": (0.24, "m2", "sec. 2.0"),
    "prop_diameter": (0.5, "m", "sec. 1.0 / 2.0 (500 mm)"),
    "Kv": (1.25, "1", "sec. 2.1.1"),
    "mass": (1.6, "kg", "sec. 1.0"),
    "stall_alpha": (23.0, "degree", "sec. 2.1.1 / 2.1.3"),
    "cm_zero_alpha": (15.0, "degree", "sec. 2.1.3"),
    # sec. 6.1: [u,v,w], [p,q,r], [x,y,z], [LQ0,Q1,Q2,Q3,Q4] as printed
    "control_state_groups": ((3, 3, 3, 5), "1", "sec. 6.1"),
}

_NR_TUNNEL = "wind-tunnel measurement of Vertigo; the pipeline has no Vertigo wind-tunnel data"
_NR_STALL = ("the lift/drag model (eqs. 1-2 or the linear law) is fitted below 15-20 deg and has no "
             "stall or post-stall behaviour; " + _NR_TUNNEL)

#: claims that no artifact can reproduce, with the reason
NOT_REPRODUCIBLE = {
    "V001-CLMAX": _NR_STALL,
    "V001-CLMAX-ALPHA": _NR_STALL,
    "V001-SEP-ONSET": "the model is attached-flow (no separation); " + _NR_TUNNEL,
    "V001-CL-GT08-55": "beyond the model's range (fitted up to 15-20 deg); " + _NR_TUNNEL,
    "V001-CL-90": "beyond the model's range (fitted up to 15-20 deg); " + _NR_TUNNEL,
    "V001-POLHAMUS-RANGE": "agreement of eq. 1 with Vertigo lift data; " + _NR_TUNNEL,
    "V001-CDMAX": "post-stall drag is beyond the parabolic polar fitted until separation; " + _NR_TUNNEL,
    "V001-LD-ERR": "error of eqs. 1-2 against the Vertigo L/D measurements; " + _NR_TUNNEL,
    "V001-XP": "the pipeline has no pitching-moment data (the external data have none); x_p is a config input",
    "V001-XE": "fitted to Vertigo moment data the pipeline does not have; x_e is a config input",
    "V001-CMDM": "elevon moment effectiveness is a config input; " + _NR_TUNNEL,
    "V001-CLDM": "elevon lift effectiveness is a config input; " + _NR_TUNNEL,
    "V001-ELEVON-EFF-DROP": "the elevon effectiveness is a constant in the model; " + _NR_TUNNEL,
    "V001-MODEL-VALID": "range of agreement of the model with Vertigo data; " + _NR_TUNNEL,
    "V001-TUNNEL-VMAX": "the model has no motor power limit; " + _NR_TUNNEL,
    "V001-FX-OSC": "balance measurement scatter; the trim enforces zero horizontal force by construction",
}




def _attr(ds: xr.Dataset, name: str, key: str):
    if key not in ds.attrs:
        raise Unavailable(f"artifact {name} lacks attribute '{key}'")
    return ds.attrs[key]


def _nearest(values: np.ndarray, target: float, name: str, what: str = "V") -> int:
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        raise Unavailable(f"artifact {name} has no {what} point")
    i = int(np.argmin(np.abs(values - target)))
    if abs(values[i] - target) > V_MATCH_TOL:
        raise Unavailable(
            f"artifact {name} has no {what} point within {V_MATCH_TOL} m s-1 of {target:g} (nearest {values[i]:g})")
    return i


def _refine_extremum(x: np.ndarray, y: np.ndarray, i: int) -> tuple:
    """Vertex of the parabola through the 3 points around index i (the discrete extremum).

    Returns (x*, y*); falls back to (x[i], y[i]) at an end point or when the
    vertex leaves [x[i-1], x[i+1]].
    """
    if 0 < i < len(x) - 1:
        xs, ys = x[i - 1:i + 2], y[i - 1:i + 2]
        a, b, c = np.polyfit(xs - x[i], ys, 2)
        if a != 0:
            xv = -b / (2 * a)
            if xs[0] - x[i] <= xv <= xs[2] - x[i]:
                return x[i] + xv, c - b * b / (4 * a)
    return x[i], y[i]


# ----------------------------------------------------------------------------- aero curves

def _curve(artifacts: Artifacts, var: str) -> tuple:
    """(alpha in degree ascending, values, set name) of curve `var` of the selected set."""
    ds = need(artifacts, AERO)
    (da,) = variables(ds, AERO, var)
    sel = _attr(ds, AERO, "selected_set")
    if "set" not in da.dims or sel not in list(np.asarray(ds["set"].values).astype(str)):
        raise Unavailable(f"artifact {AERO}: set '{sel}' not found in variable {var}")
    da = da.sel(set=sel)
    a = np.asarray(da["alpha"].values, dtype=float)
    y = np.asarray(da.values, dtype=float)
    ok = np.isfinite(a) & np.isfinite(y)
    order = np.argsort(a[ok])
    a, y = a[ok][order], y[ok][order]
    if a.size < 3:
        raise Unavailable(f"artifact {AERO}: curve {var} of set '{sel}' has fewer than 3 finite points")
    return a, y, sel


def _in_range(a: np.ndarray, lo: float, hi: float, what: str):
    if a[0] > lo or a[-1] < hi:
        raise Unavailable(f"artifact {AERO}: {what} needs alpha over [{lo:g}, {hi:g}] deg, curve spans [{a[0]:g}, {a[-1]:g}]")


@extractor
def cl_zero(artifacts):
    a, cl, s = _curve(artifacts, "CL")
    _in_range(a, 0.0, 0.0, "C_L(0)")
    return float(np.interp(0.0, a, cl)), f"C_L at alpha = 0 of the model curve, set '{s}'"


@extractor
def cd_min_alpha(artifacts):
    a, cd, s = _curve(artifacts, "CD")
    x, y = _refine_extremum(a, cd, int(np.argmin(cd)))
    return x, f"argmin of model C_D(alpha), set '{s}': C_D = {y:.4g} at {x:.3g} deg"


def _ld_max(artifacts):
    a, ld, s = _curve(artifacts, "LD")
    _in_range(a, 0.0, 20.0, "L/D max")
    m = (a >= 0.0) & (a <= 20.0)
    a, ld = a[m], ld[m]
    x, y = _refine_extremum(a, ld, int(np.argmax(ld)))
    return x, y, s


@extractor
def ld_max(artifacts):
    x, y, s = _ld_max(artifacts)
    return y, f"max of model L/D over 0-20 deg, set '{s}': {y:.4g} at {x:.3g} deg"


@extractor
def ld_max_alpha(artifacts):
    x, y, s = _ld_max(artifacts)
    return x, f"argmax of model L/D over 0-20 deg, set '{s}': {y:.4g} at {x:.3g} deg"


@extractor
def cm_ac_ahead(artifacts):
    a, cm, s = _curve(artifacts, "Cm_cg")
    _in_range(a, -5.0, 5.0, "small-alpha Cm slope")
    m = (a >= -5.0) & (a <= 5.0)
    slope = np.polyfit(a[m], cm[m], 1)[0]
    return float(slope > 0), f"slope of a line fit of model Cm_cg over -5..5 deg, set '{s}': {slope:.4g} per deg"


def _positive_alpha(artifacts):
    a, cm, s = _curve(artifacts, "Cm_cg")
    m = a > 0.0
    return a[m], cm[m], s


@extractor
def cm_slope_negative(artifacts):
    a, cm, s = _positive_alpha(artifacts)
    d = np.diff(cm)
    idx = np.flatnonzero((d[:-1] > 0) & (d[1:] <= 0))
    if idx.size == 0:
        return math.nan, f"model Cm_cg of set '{s}' has no local maximum for alpha > 0 (slope never turns negative)"
    x, y = _refine_extremum(a, cm, int(idx[0] + 1))
    return x, f"first local maximum of model Cm_cg for alpha > 0, set '{s}': Cm = {y:.4g} at {x:.3g} deg"


def _zero_crossings(a, y):
    """Indices i with a sign change between y[i] and y[i+1] (y[i] != 0)."""
    return np.flatnonzero((y[:-1] != 0) & (np.sign(y[:-1]) != np.sign(y[1:])))


def _interp_zero(a, y, i):
    return a[i] - y[i] * (a[i + 1] - a[i]) / (y[i + 1] - y[i])


@extractor
def cm_zero(artifacts):
    a, cm, s = _positive_alpha(artifacts)
    idx = [i for i in _zero_crossings(a, cm) if cm[i] > 0]
    if not idx:
        return math.nan, f"model Cm_cg of set '{s}' has no downward zero crossing for alpha > 0"
    x = _interp_zero(a, cm, idx[0])
    return x, f"first downward zero crossing of model Cm_cg for alpha > 0, set '{s}', at {x:.4g} deg"


@extractor
def cm_zero_stable(artifacts):
    a, cm, s = _positive_alpha(artifacts)
    idx = _zero_crossings(a, cm)
    if idx.size == 0:
        return math.nan, f"model Cm_cg of set '{s}' has no zero for alpha > 0"
    i = int(idx[0])
    stable = cm[i + 1] < cm[i]
    return float(stable), (f"first zero of model Cm_cg for alpha > 0, set '{s}', at {_interp_zero(a, cm, i):.4g} deg, "
                           f"slope {'negative (stable)' if stable else 'positive (unstable)'}")


def _external_coefficient(name: str) -> Callable:
    @extractor
    def fn(artifacts):
        ds = need(artifacts, AERO)
        (val,) = variables(ds, AERO, "value")
        sets = list(np.asarray(ds["set"].values).astype(str))
        coefs = list(np.asarray(ds["coefficient"].values).astype(str))
        if "external" not in sets or name not in coefs:
            raise Unavailable(f"artifact {AERO} has no coefficient {name} of set 'external'")
        v = float(val.sel(set="external", coefficient=name))
        if not np.isfinite(v):
            raise Unavailable(f"artifact {AERO}: coefficient {name} was not fitted in set 'external'")
        err = ""
        if "stderr" in ds.variables:
            e = float(ds["stderr"].sel(set="external", coefficient=name))
            err = f" +- {e:.2g} (1 s.e.)" if np.isfinite(e) else ""
        return v, (f"{name} fitted to the external inverse-Zimmerman data (set 'external'): {v:.4g}{err}; "
                   "a similar wing without fuselage, coefficients on the disk area")
    fn.__name__ = f"external_{name}"
    return fn


# ----------------------------------------------------------------------------- trim

_TRIM_VARS = ("alpha", "alpha_w", "thrust", "delta_m", "N_p", "power", "V_R", "converged")


def _trim(artifacts, *names) -> xr.Dataset:
    """Converged points of the trim sweep, sorted by V."""
    ds = need(artifacts, TRIM)
    variables(ds, TRIM, "converged", *names)
    conv = np.asarray(ds["converged"].values).astype(bool)
    if not conv.any():
        raise Unavailable(f"artifact {TRIM} has no converged point")
    return ds.isel(V=np.flatnonzero(conv)).sortby("V")


#: largest gap (m s-1) between the two converged points a trim quantity is interpolated between
V_INTERP_GAP = 0.5


def _trim_at(artifacts, V, var):
    """Trim `var` at airspeed V: the sweep point itself, else linear interpolation between
    the converged points bracketing V (gap <= V_INTERP_GAP), else the end point within
    V_MATCH_TOL (e.g. 12.9 for 13 m s-1). Returns (value, description of the point used)."""
    ds = _trim(artifacts, var)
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
    i = _nearest(Vs, V, TRIM + " (converged)")
    return float(y[i]), f"V = {Vs[i]:g} m s-1 (nearest converged point to {V:g})"


def _alpha_at(V_claim: float) -> Callable:
    @extractor
    def fn(artifacts):
        v, where = _trim_at(artifacts, V_claim, "alpha")
        return v, f"trim alpha at {where}"
    fn.__name__ = f"alpha_at_{V_claim:g}"
    return fn


def _argext(artifacts, var, kind):
    """(V*, value*, alpha*, ds) at the min or max over V of `var`, parabolic refinement."""
    ds = _trim(artifacts, var, "alpha")
    V = ds["V"].values.astype(float)
    y = ds[var].values.astype(float)
    i = int(np.argmin(y) if kind == "min" else np.argmax(y))
    Vs, ys = _refine_extremum(V, y, i)
    a = float(np.interp(Vs, V, ds["alpha"].values.astype(float)))
    return Vs, ys, a, ds


@extractor
def power_min(artifacts):
    V, P, a, _ = _argext(artifacts, "power", "min")
    return P, f"min trim power {P:.4g} W at V = {V:.3g} m s-1, alpha = {a:.3g} deg"


@extractor
def power_min_V(artifacts):
    V, P, a, _ = _argext(artifacts, "power", "min")
    return V, f"argmin over V of trim power ({P:.4g} W) at V = {V:.3g} m s-1"


@extractor
def power_min_alpha(artifacts):
    V, P, a, _ = _argext(artifacts, "power", "min")
    return a, f"trim alpha at the argmin of power (V = {V:.3g} m s-1): {a:.3g} deg"


@extractor
def power_hover(artifacts):
    v, where = _trim_at(artifacts, 0.1, "power")
    return v, f"trim power at {where} (the tunnel's hover is 0 m s-1)"


@extractor
def power_max_at_hover(artifacts):
    ds = _trim(artifacts, "power")
    i = int(np.argmax(ds["power"].values))
    V = ds["V"].values
    return float(i == 0), f"argmax of trim power at V = {V[i]:g} m s-1; lowest converged speed {V[0]:g} m s-1"


@extractor
def power_13(artifacts):
    v, where = _trim_at(artifacts, 13.0, "power")
    return v, f"trim power at {where}"


def _prop_forces(artifacts):
    """(ds, F_vertical, F_horizontal) of the propellers (N) over the converged sweep."""
    ds = _trim(artifacts, "thrust", "N_p", "alpha")
    a = np.radians(ds["alpha"].values.astype(float))
    T = ds["thrust"].values.astype(float)
    N = ds["N_p"].values.astype(float)
    return ds, T * np.sin(a) + N * np.cos(a), T * np.cos(a) - N * np.sin(a)


def _weight(ds):
    return float(_attr(ds, TRIM, "mass")) * float(_attr(ds, TRIM, "g"))


@extractor
def prop_half_40(artifacts):
    ds, Fz, _ = _prop_forces(artifacts)
    a = ds["alpha"].values.astype(float)
    order = np.argsort(a)
    if not (a.min() <= 40.0 <= a.max()):
        raise Unavailable(f"artifact {TRIM}: converged alpha spans [{a.min():.3g}, {a.max():.3g}] deg, not 40 deg")
    mono = bool(np.all(np.diff(a) < 0) or np.all(np.diff(a) > 0))
    frac = float(np.interp(40.0, a[order], (Fz / _weight(ds))[order]))
    return frac, ("(T sin alpha + N_p cos alpha)/(m g) interpolated at alpha = 40 deg"
                  + ("" if mono else "; alpha is not monotonic in V over the sweep"))


@extractor
def prop_hover_gt_weight(artifacts):
    ds = _trim(artifacts, "thrust")
    T0, W = float(ds["thrust"].values[0]), _weight(ds)
    return float(T0 > W), f"trim thrust {T0:.4g} N at V = {float(ds['V'].values[0]):g} m s-1 vs weight {W:.4g} N"


@extractor
def dm_positive(artifacts):
    ds = _trim(artifacts, "delta_m", "alpha")
    m = ds["alpha"].values <= 50.0
    if not m.any():
        raise Unavailable(f"artifact {TRIM} has no converged point with alpha <= 50 deg")
    dm = ds["delta_m"].values[m]
    n_bad = int(np.sum(dm <= 0))
    return float(n_bad == 0), f"{n_bad} of {dm.size} converged points with alpha <= 50 deg have delta_m <= 0 (min {dm.min():.3g} deg)"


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


# ----------------------------------------------------------------------------- modes

def _eigs_at(artifacts, name, V, re_var, im_var):
    ds = need(artifacts, name)
    re, im = variables(ds, name, re_var, im_var)
    i = _nearest(ds["V"].values, V, name)
    lam = np.asarray(re.isel(V=i).values, dtype=float) + 1j * np.asarray(im.isel(V=i).values, dtype=float)
    lam = lam[np.isfinite(lam)]
    return lam, float(ds["V"].values[i])


def _is_real(lam):
    return np.abs(lam.imag) <= REAL_TOL * np.maximum(1.0, np.abs(lam))


def _fmt(lam):
    return ", ".join(f"{z.real:.4g}{z.imag:+.4g}i" if abs(z.imag) > 0 else f"{z.real:.4g}" for z in lam)


def _eig_real(V: float, target: float) -> Callable:
    """Nearest real eigenvalue of the open-loop model at the sweep point nearest V."""

    @extractor
    def fn(artifacts):
        lam, Vm = _eigs_at(artifacts, MODES, V, "eig_real", "eig_imag")
        real = lam[_is_real(lam)].real
        if real.size == 0:
            return math.nan, f"no real eigenvalue at V = {Vm:g} m s-1 (eigenvalues {_fmt(lam)})"
        x = real[np.argmin(np.abs(real - target))]
        return x, f"matched real eigenvalue {x:.4g} (nearest to {target:g}) at V = {Vm:g} m s-1; all: {_fmt(lam)}"

    fn.__name__ = f"eig_real_{V:g}_{target:g}"
    return fn


def _eig_complex(V: float, target: complex, part: str) -> Callable:
    """Real or imaginary part of the complex eigenvalue (imag > 0) nearest `target` at V."""

    @extractor
    def fn(artifacts):
        lam, Vm = _eigs_at(artifacts, MODES, V, "eig_real", "eig_imag")
        cand = lam[(~_is_real(lam)) & (lam.imag > 0)]
        if cand.size == 0:
            return math.nan, f"no complex eigenvalue at V = {Vm:g} m s-1 (eigenvalues {_fmt(lam)})"
        z = cand[np.argmin(np.abs(cand - target))]
        return (z.real if part == "real" else z.imag), (
            f"matched complex eigenvalue {z.real:.4g}{z.imag:+.4g}i (nearest to {target.real:g}{target.imag:+g}i) "
            f"at V = {Vm:g} m s-1; all: {_fmt(lam)}")

    fn.__name__ = f"eig_{part}_{V:g}"
    return fn


def _all_eigs(artifacts, name, re_var, im_var):
    ds = need(artifacts, name)
    re, im = variables(ds, name, re_var, im_var)
    ds = ds.sortby("V")
    lam = np.asarray(ds[re_var].transpose("V", ...).values, dtype=float) + 1j * np.asarray(
        ds[im_var].transpose("V", ...).values, dtype=float)
    if lam.ndim != 2 or lam.shape[0] == 0:
        raise Unavailable(f"artifact {name}: {re_var} is not a non-empty (V, mode) array")
    return ds["V"].values.astype(float), lam


@extractor
def eig_count(artifacts):
    V, lam = _all_eigs(artifacts, MODES, "eig_real", "eig_imag")
    n = np.isfinite(lam).sum(axis=1)
    if n.min() != n.max():
        return math.nan, f"the number of eigenvalues varies over the sweep ({n.min()} to {n.max()})"
    return float(n[0]), f"{n[0]} finite eigenvalues at each of {V.size} speeds"


@extractor
def ol_unstable_all(artifacts):
    V, lam = _all_eigs(artifacts, MODES, "eig_real", "eig_imag")
    unstable = np.array([np.any(row[np.isfinite(row)].real > UNSTABLE_TOL) for row in lam])
    stable_V = V[~unstable]
    return float(unstable.mean()), (f"{int(unstable.sum())} of {V.size} speeds have an eigenvalue with real part > "
                                    f"{UNSTABLE_TOL:g} rad s-1" + (f"; stable at V = {stable_V[:5].tolist()}" if stable_V.size else ""))


@extractor
def poles_smooth(artifacts):
    V, lam = _all_eigs(artifacts, MODES, "eig_real", "eig_imag")
    if V.size < 2:
        raise Unavailable(f"artifact {MODES} has fewer than 2 speeds")
    scale = float(np.nanmax(np.abs(lam)))
    worst, at = 0.0, V[0]
    for k in range(V.size - 1):
        a, b = lam[k][np.isfinite(lam[k])], lam[k + 1][np.isfinite(lam[k + 1])]
        if a.size != b.size:
            return 0.0, f"the number of eigenvalues changes between V = {V[k]:g} and {V[k + 1]:g} m s-1"
        cost = np.abs(a[:, None] - b[None, :])
        r, c = linear_sum_assignment(cost)
        step = float(cost[r, c].max()) / max((V[k + 1] - V[k]) / 0.2, 1e-12)
        if step > worst:
            worst, at = step, V[k]
    ok = worst <= SMOOTH_FRACTION * scale
    return float(ok), (f"largest matched pole displacement {worst:.3g} rad s-1 per 0.2 m s-1 (from V = {at:g} m s-1), "
                       f"limit {SMOOTH_FRACTION:g} x max |lambda| = {SMOOTH_FRACTION * scale:.3g} rad s-1")


@extractor
def cl_stable_all(artifacts):
    V, lam = _all_eigs(artifacts, LQR, "cl_eig_real", "cl_eig_imag")
    stable = np.array([np.all(row[np.isfinite(row)].real < 0) and np.isfinite(row).any() for row in lam])
    worst = float(np.nanmax(lam.real))
    return float(stable.mean()), f"{int(stable.sum())} of {V.size} speeds closed-loop stable; largest closed-loop real part {worst:.3g} rad s-1"


# ----------------------------------------------------------------------------- simulation

def _sim(artifacts, *names):
    ds = need(artifacts, SIM)
    variables(ds, SIM, *names)
    t = np.asarray(ds["time"].values, dtype=float)
    if t.size < 2:
        raise Unavailable(f"artifact {SIM} has fewer than 2 time samples")
    return ds, t


def _switch_time(ds, t):
    if "switch_time" in ds.attrs:
        return float(ds.attrs["switch_time"])
    if "controller_mode" in ds.variables:
        m = np.asarray(ds["controller_mode"].values)
        idx = np.flatnonzero(m == 1)
        if idx.size:
            return float(t[idx[0]])
    raise Unavailable(f"artifact {SIM} lacks attribute 'switch_time' and no controller switch is recorded")


def _sim_first(var, label):
    @extractor
    def fn(artifacts):
        ds, t = _sim(artifacts, var)
        return float(ds[var].values[0]), f"{label} at t = {t[0]:g} s"
    fn.__name__ = f"sim_first_{var}"
    return fn


def _sim_at_switch(var, label):
    @extractor
    def fn(artifacts):
        ds, t = _sim(artifacts, var)
        ts = _switch_time(ds, t)
        return float(np.interp(ts, t, ds[var].values.astype(float))), f"{label} at the switch, t = {ts:.4g} s"
    fn.__name__ = f"sim_switch_{var}"
    return fn


@extractor
def sim_modes(artifacts):
    ds, t = _sim(artifacts, "controller_mode")
    ts = _switch_time(ds, t)
    m = np.asarray(ds["controller_mode"].values)
    ok = bool(np.all(m[t < ts] == 0) and np.all(m[t >= ts] == 1))
    return float(ok), f"controller_mode 0 before and 1 from t = {ts:.4g} s: {ok}"


@extractor
def sim_theta_smooth(artifacts):
    ds, t = _sim(artifacts, "theta")
    ts = _switch_time(ds, t)
    th = ds["theta"].values.astype(float)[t < ts]
    if th.size == 0:
        raise Unavailable(f"artifact {SIM} has no sample before the switch")
    drop = float(np.max(np.maximum.accumulate(th) - th))
    return float(drop <= THETA_DROP_TOL), f"largest drop of theta below its running max before the switch: {drop:.3g} deg (limit {THETA_DROP_TOL:g})"


@extractor
def sim_aw_max_lt20(artifacts):
    ds, t = _sim(artifacts, "alpha_w")
    m = float(np.nanmax(ds["alpha_w"].values))
    return float(m < 20.0), f"max alpha_w over the simulation {m:.4g} deg"


@extractor
def sim_aw0_minus_theta0(artifacts):
    ds, t = _sim(artifacts, "alpha_w", "theta")
    d = float(ds["alpha_w"].values[0] - ds["theta"].values[0])
    return d, f"alpha_w(0) - theta(0) = {float(ds['alpha_w'].values[0]):.4g} - {float(ds['theta'].values[0]):.4g} deg"


@extractor
def sim_aw_end(artifacts):
    ds, t = _sim(artifacts, "alpha_w")
    return float(ds["alpha_w"].values[-1]), f"alpha_w at the last sample, t = {t[-1]:g} s"


@extractor
def sim_t_hover(artifacts):
    ds, t = _sim(artifacts, "airspeed")
    v = np.abs(ds["airspeed"].values.astype(float))
    above = np.flatnonzero(v >= HOVER_SPEED)
    if above.size == 0:
        return float(t[0]), f"airspeed below {HOVER_SPEED} m s-1 from the start"
    if above[-1] == v.size - 1:
        return math.nan, f"airspeed still >= {HOVER_SPEED} m s-1 at the end of the simulation (t = {t[-1]:g} s): hover not reached"
    return float(t[above[-1] + 1]), f"first time after which the airspeed stays below {HOVER_SPEED} m s-1"


@extractor
def sim_t_switch(artifacts):
    ds, t = _sim(artifacts)
    ts = _switch_time(ds, t)
    return ts, f"switch to the hover controller at t = {ts:.4g} s"


@extractor
def sim_osc_damped(artifacts):
    ds, t = _sim(artifacts, "theta")
    ts = _switch_time(ds, t)
    m = t >= ts
    th, tt = ds["theta"].values.astype(float)[m], t[m]
    if th.size < 8:
        raise Unavailable(f"artifact {SIM} has fewer than 8 samples after the switch")
    e = np.abs(th - th[-1])
    q = (tt - tt[0]) / (tt[-1] - tt[0])
    first, last = float(e[q <= 0.25].max()), float(e[q >= 0.75].max())
    ok = last <= 0.5 * first or first == 0.0
    return float(ok), f"max |theta - theta_end| after the switch: {first:.3g} deg in the first quarter, {last:.3g} deg in the last"


@extractor
def sim_alt_var(artifacts):
    ds, t = _sim(artifacts, "altitude")
    z = ds["altitude"].values.astype(float)
    return float(np.nanmax(z) - np.nanmin(z)), f"max - min altitude over {t[0]:g}-{t[-1]:g} s"


# ----------------------------------------------------------------------------- audits

def _disk_area():
    return math.pi * PAPER_NUMBERS["prop_diameter"][0] ** 2 / 4.0


@extractor
def audit_refarea(artifacts):
    r = PAPER_NUMBERS["wing_area"][0] / _disk_area()
    return r, f"audit: 0.24 m2 / (pi 0.25^2 m2) = {r:.4f}"


@extractor
def audit_kv_gt_pi(artifacts):
    kv = PAPER_NUMBERS["Kv"][0]
    return float(kv > math.pi), f"audit: printed K_v = {kv:g} vs pi = {math.pi:.4f}"


@extractor
def audit_kv_wingref(artifacts):
    kv = PAPER_NUMBERS["Kv"][0] * _disk_area() / PAPER_NUMBERS["wing_area"][0]
    return kv, f"audit: K_v on the wing area = 1.25 * {_disk_area():.5f} / 0.24 = {kv:.4f}"


@extractor
def audit_stall_gap(artifacts):
    g = PAPER_NUMBERS["stall_alpha"][0] - PAPER_NUMBERS["cm_zero_alpha"][0]
    return g, "audit: stall angle 23 deg - Cm zero 15 deg"


@extractor
def audit_weight(artifacts):
    w = PAPER_NUMBERS["mass"][0] * STANDARD_GRAVITY / 10.0
    return w, f"audit: m g = 1.6 kg * {STANDARD_GRAVITY} m s-2 = {w:.4g} daN"


@extractor
def audit_nstates(artifacts):
    groups = PAPER_NUMBERS["control_state_groups"][0]
    return float(sum(groups)), f"audit: printed lists count {'+'.join(map(str, groups))} = {sum(groups)} (erratum E001-QUAT-5)"


# ----------------------------------------------------------------------------- registry

EXTRACTORS: dict = {
    # audits
    "V001-REFAREA-RATIO": audit_refarea,
    "V001-KV-GT-PI": audit_kv_gt_pi,
    "V001-KV-WINGREF": audit_kv_wingref,
    "V001-CM-STALL-GAP": audit_stall_gap,
    "V001-FZ-WEIGHT": audit_weight,
    "V001-NSTATES-13": audit_nstates,
    # aerodynamics
    "V001-CL-ZERO": cl_zero,
    "V001-KP": _external_coefficient("Kp"),
    "V001-KV": _external_coefficient("Kv"),
    "V001-CD0": _external_coefficient("CD0"),
    "V001-KI": _external_coefficient("Ki"),
    "V001-CDMIN-ALPHA": cd_min_alpha,
    "V001-LDMAX": ld_max,
    "V001-LDMAX-ALPHA": ld_max_alpha,
    "V001-CM-AC-AHEAD": cm_ac_ahead,
    "V001-CM-SLOPE-NEG": cm_slope_negative,
    "V001-CM-ZERO": cm_zero,
    "V001-CM-ZERO-STABLE": cm_zero_stable,
    # powered equilibrium (trim)
    "V001-REG-ALPHA13": _alpha_at(13.0),
    "V001-REG-ALPHA9": _alpha_at(9.0),
    "V001-REG-ALPHA4": _alpha_at(4.0),
    "V001-P-MIN": power_min,
    "V001-P-MIN-V": power_min_V,
    "V001-P-MIN-ALPHA": power_min_alpha,
    "V001-P-HOVER": power_hover,
    "V001-P-MAX-AT-HOVER": power_max_at_hover,
    "V001-P-13": power_13,
    "V001-PROP-HALF40": prop_half_40,
    "V001-PROP-HOVER-GT-W": prop_hover_gt_weight,
    "V001-DM-POSITIVE": dm_positive,
    "V001-TRIM-CONVERGED": trim_converged,
    "V001-TRIM-RELERR": trim_relerr,
    "V001-AW-MAX": aw_max,
    "V001-AW-MAX-ALPHA": aw_max_alpha,
    "V001-AW-NOSTALL": aw_nostall,
    "V001-DM-MAX": dm_max,
    "V001-DM-WITHIN-30": dm_within_30,
    "V001-DM-SLOPE-INVERSION": dm_slope_inversion,
    "V001-VR-MIN-V": vr_min_V,
    "V001-VR-MIN-ALPHA": vr_min_alpha,
    "V001-PROPX-MAX-ALPHA": propx_max_alpha,
    "V001-PROPZ-INCREASING": propz_increasing,
    # open-loop modes
    "V001-EIG01-1": _eig_real(0.1, -5.38),
    "V001-EIG01-2RE": _eig_complex(0.1, 1.2 + 2.03j, "real"),
    "V001-EIG01-2IM": _eig_complex(0.1, 1.2 + 2.03j, "imag"),
    "V001-EIG01-3": _eig_real(0.1, -1.46),
    "V001-EIG01-ZERO": _eig_real(0.1, 0.0),
    "V001-EIG13-1": _eig_real(13.0, -9.9),
    "V001-EIG13-2": _eig_real(13.0, 5.98),
    "V001-EIG13-3RE": _eig_complex(13.0, -0.46 + 1.13j, "real"),
    "V001-EIG13-3IM": _eig_complex(13.0, -0.46 + 1.13j, "imag"),
    "V001-EIG13-ZERO": _eig_real(13.0, 0.0),
    "V001-EIG-COUNT": eig_count,
    "V001-OL-UNSTABLE-ALL": ol_unstable_all,
    "V001-POLES-SMOOTH": poles_smooth,
    # closed loop
    "V001-CL-STABLE-ALL": cl_stable_all,
    # simulation
    "V001-SIM-V0": _sim_first("airspeed", "airspeed"),
    "V001-SIM-VSWITCH": _sim_at_switch("airspeed", "airspeed"),
    "V001-SIM-MODES": sim_modes,
    "V001-SIM-THETA0": _sim_first("theta", "pitch"),
    "V001-SIM-THETA-SWITCH": _sim_at_switch("theta", "pitch"),
    "V001-SIM-THETA-SMOOTH": sim_theta_smooth,
    "V001-SIM-AW-MAX-LT20": sim_aw_max_lt20,
    "V001-SIM-AW0-EQ-THETA0": sim_aw0_minus_theta0,
    "V001-SIM-AW-END": sim_aw_end,
    "V001-SIM-T-HOVER": sim_t_hover,
    "V001-SIM-T-SWITCH": sim_t_switch,
    "V001-SIM-OSC-DAMPED": sim_osc_damped,
    "V001-SIM-ALT-VAR": sim_alt_var,
}
EXTRACTORS.update({cid: not_reproducible(reason) for cid, reason in NOT_REPRODUCIBLE.items()})
EXTRACTORS = dict(sorted(EXTRACTORS.items()))


# ----------------------------------------------------------------------------- analysed causes of misses
_LOW_ALPHA = ("the equilibrium pitch is lower than the paper's at every speed: the elevon deflection that "
              "trims the pitch-up moment of N_p also adds lift C_Ldm*dm (C_Ldm = 1.1 per rad), so less "
              "alpha is needed; the N_p law is ours (the paper's empirical formula is not printed) and its "
              "coefficient k_N is fitted to the 14 deg elevon maximum (see the trim_alt comparison and "
              "vertigo.propulsion.k_N)")
_POWER = ("one constant efficiency eta (fitted at hover) times the ideal actuator-disk power; the paper's "
          "fixed small-pitch propeller loses efficiency at high advance ratio (sec. 3.1: 'power increases "
          "sharply toward fast flight'), which the model does not have")
_HOVER_EIG = ("the two dynamic parameters (Iy, Cm_q) are fitted to the 13 m/s eigenvalues only (2 parameters "
              "for 4 numbers: cost and reduced chi-square in identified.nc) and nothing else of the hover "
              "dynamics is given by the paper; the unstable oscillatory pair at hover is reproduced "
              "qualitatively")
CAUSES = {
    "V001-KP": "the compared value is the external inverse-Zimmerman wing fitted on the disk reference: a flat plate "
               "without fuselage at Re ~1e5, not Vertigo itself",
    "V001-KV": "the external wing's vortex lift (K_v = 2.75 on its own area, close to pi) is far above the printed "
               "1.25 (see erratum E001-KV-PI)",
    "V001-CD0": "the external wing has no fuselage: the paper attributes its high CD0 to the base and nose drag of "
                "the cylindrical fuselage",
    "V001-KI": "different wing and Reynolds number (external data), see V001-KP",
    "V001-LDMAX-ALPHA": "the polar CD0 + Ki CL^2 with the printed coefficients peaks where CL^2 = CD0/Ki (CL = 0.43, "
                        "alpha = 9.1 deg); the printed 8 deg is read off the measured curve",
    "V001-CM-SLOPE-NEG": "with the printed x_p, x_e and any chord, Lamar's eq. 3 moved to the CG peaks near 7.5 deg; "
                         "the measured slope change at 15 deg is separation, which eq. 3 does not model",
    "V001-REG-ALPHA13": _LOW_ALPHA,
    "V001-REG-ALPHA9": _LOW_ALPHA,
    "V001-REG-ALPHA4": _LOW_ALPHA,
    "V001-AW-MAX": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-AW-MAX-ALPHA": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-VR-MIN-V": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-VR-MIN-ALPHA": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-PROPX-MAX-ALPHA": "follows the lower equilibrium pitch: " + _LOW_ALPHA,
    "V001-P-13": _POWER,
    "V001-P-MIN-V": _POWER,
    "V001-P-MIN-ALPHA": _POWER + "; and the lower equilibrium pitch (see V001-REG-ALPHA13)",
    "V001-EIG01-1": _HOVER_EIG,
    "V001-EIG01-2RE": _HOVER_EIG,
    "V001-EIG01-2IM": _HOVER_EIG,
    "V001-EIG01-3": _HOVER_EIG + "; this real root is the heave mode (vertical speed, i.e. body u at hover, and altitude): it is near zero because the "
                    "input delta_x is the thrust itself, so thrust does not fall with climb speed as a "
                    "fixed-throttle propeller's does (that dependence is what damps heave; the option vertigo.dynamics.thrust_input: power models it)",
    "V001-SIM-THETA-SWITCH": "the pitch at the switch is our equilibrium pitch near 3 m/s (about 45 deg), lower than "
                             "the paper's: " + _LOW_ALPHA,
    "V001-SIM-AW-MAX-LT20": "the maximum is the transient at the controller switch (the hover LQR takes the step from "
                            "about 3 m/s to the hover reference); before the switch alpha_w stays below 18 deg. The "
                            "paper's axis-by-axis hover loops and switching method are not published",
    "V001-SIM-T-HOVER": "our hover LQR settles within about a second of the switch; the paper's hover controller is "
                        "not published",
    "V001-SIM-ALT-VAR": "the gain-scheduled LQR regulates w and theta to their trim values, which keeps the path "
                        "nearly level although altitude has only a weak weight; the paper's Q, R and controller "
                        "are not published",
}
