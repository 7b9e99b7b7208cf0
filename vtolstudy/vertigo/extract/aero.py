"""Vertigo extractors of the wind-tunnel coefficient curves (aero.nc).
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from vtolstudy.claims.extract import Unavailable, extractor, need, variables
from vtolstudy.vertigo.extract.base import AERO, Artifacts, _attr, _refine_extremum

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


