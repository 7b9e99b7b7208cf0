"""Artifact helpers shared by the figures and the report text (numpy/xarray only, no matplotlib).

Every function reads the artifact contracts of docs/architecture.md and raises
``ValueError`` naming the artifact and the variable when something is absent.
"""
from __future__ import annotations

import math
import re

import numpy as np
import xarray as xr


# ----------------------------------------------------------------- helpers
def need(ds: xr.Dataset, name: str, artifact: str, *names: str) -> None:
    missing = [n for n in (name, *names) if n not in ds.variables]
    if missing:
        raise ValueError(f"{artifact}: variable(s) {missing} required for the figure are absent "
                         f"(has {sorted(ds.data_vars)})")


def pretty_units(units: str) -> str:
    """CF units as a figure prints them without a line break inside: 'm s-1' -> 'm/s',
    'rad s-1' -> 'rad/s', 'm s-2' -> 'm/s²'; '1' or '' -> '-'."""
    u = str(units).strip()
    if u in ("1", ""):
        return "-"
    m = re.fullmatch(r"(.+?) s-([12])", u)
    if m:
        return f"{m.group(1)}/s" + ("²" if m.group(2) == "2" else "")
    return u


def units_of(da: xr.DataArray) -> str:
    """The units of ``da`` as an axis shows them: '-' for '1' or none; a placeholder that names a
    coordinate (e.g. "input unit (input_unit)") is replaced by that coordinate's distinct values
    ("N, deg"), or "input units" when ``da`` lacks it."""
    units = str(da.attrs.get("units", ""))
    m = re.search(r"\((\w+)\)\s*$", units)
    if m:
        coord = m.group(1)
        if coord in da.coords:
            vals = list(dict.fromkeys(str(v) for v in np.ravel(da[coord].values)))
            return ", ".join(vals) if vals else "-"
        return units[:m.start()].strip() + "s"
    return pretty_units(units)


def label(da: xr.DataArray, name: str | None = None) -> str:
    """Axis label 'long name [units]' (units '1' shown as '-', see :func:`units_of`)."""
    long = da.attrs.get("long_name") or name or da.name or ""
    return f"{long} [{units_of(da)}]"


def short(da: xr.DataArray, name: str) -> str:
    return f"{name} [{units_of(da)}]"


def sweep_dim(da: xr.DataArray) -> str:
    """The sweep dimension of a (sweep, mode) array: the one that is not ``mode``."""
    dims = [d for d in da.dims if d != "mode"]
    if len(dims) != 1:
        raise ValueError(f"cannot tell the sweep dimension of '{da.name}' from dims {da.dims}")
    return dims[0]


def numeric(da: xr.DataArray) -> bool:
    return np.issubdtype(da.dtype, np.number) or da.dtype == bool


def converged_mask(ds: xr.Dataset, dim: str) -> np.ndarray:
    if "converged" in ds and ds["converged"].dims == (dim,):
        return np.asarray(ds["converged"].values).astype(bool)
    return np.ones(ds.sizes[dim], dtype=bool)


#: |x| below this is rounding noise of a fit (e.g. a standard error of a coefficient held fixed)
ZERO = 1e-12


def _zero(x: float) -> float:
    """``x`` with rounding noise (|x| < :data:`ZERO`) shown as the zero it is."""
    return 0.0 if math.isfinite(x) and abs(x) < ZERO else x


def coefficient_table(aero: xr.Dataset) -> list[dict]:
    """aero.nc coefficient table: rows {coefficient, <set>: 'value ± stderr'} (one per coefficient)."""
    if "value" not in aero or "coefficient" not in aero.dims:
        return []
    sets = [str(s) for s in aero["set"].values] if "set" in aero.dims else [""]
    rows = []
    for c in aero["coefficient"].values:
        row = {"coefficient": str(c)}
        for s in sets:
            sel = {"coefficient": c, **({"set": s} if s else {})}
            v = _zero(float(aero["value"].sel(sel)))
            e = _zero(float(aero["stderr"].sel(sel))) if "stderr" in aero else math.nan
            row[s] = f"{v:.4g} ± {e:.2g}" if math.isfinite(e) else f"{v:.4g}"
        rows.append(row)
    return rows


def mode_table(modes: xr.Dataset, artifact: str = "modes.nc") -> list[dict]:
    """Damping and frequency of every mode at both ends of the sweep.

    Returns rows ``{sweep, mode, label, dominant_state, eig_real, eig_imag, wn,
    zeta, period, t_double_half}`` (SI units as in modes.nc), first end first.
    """
    need(modes, "eig_real", artifact, "eig_imag")
    dim = sweep_dim(modes["eig_real"])
    n = modes.sizes[dim]
    ends = [0] if n == 1 else [0, n - 1]
    rows = []
    for i in ends:
        pt = modes.isel({dim: i})
        for m in range(pt.sizes.get("mode", 1)):
            p = pt.isel(mode=m) if "mode" in pt.dims else pt
            row = {"sweep": f"{dim} = {float(p[dim]):g} {modes[dim].attrs.get('units', '')}".strip(),
                   "mode": str(p["mode"].values) if "mode" in p.coords else str(m)}
            for k in ("label", "dominant_state"):
                row[k] = str(p[k].values) if k in p else ""
            for k in ("eig_real", "eig_imag", "wn", "zeta", "period", "t_double_half"):
                row[k] = float(p[k].values) if k in p else math.nan
            rows.append(row)
    return rows
