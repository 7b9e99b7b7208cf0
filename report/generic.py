"""Report section of the generic linear vehicles (config generic_vehicles, listed in `vehicles`).

context(artifacts, config) -> the list the partial template _generic.html.j2 renders: per
vehicle, its linear model (kind, table, states with their units), its modes table (mode
names by physics, vtolstudy.linear.mode_names) with a pole map, and when it has an lqr block
the closed-loop roots with their stability class (stable | neutral | unstable)."""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import xarray as xr

from report import figures

MODE_KEYS = ("mode_name", "label", "dominant_state", "eig_real", "eig_imag", "wn", "zeta", "period",
             "t_double_half")
MODE_HEAD = ("mode", "type", "dominant state", "Re λ [rad/s]", "Im λ [rad/s]", "ω_n [rad/s]", "ζ", "period [s]",
             "t_2 (+) / t_½ (−) [s]")


def _fmt(x) -> str:
    if isinstance(x, str):
        return x
    x = float(x)
    if math.isnan(x):
        return "–"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    return f"{x:.4g}"


def _points(ds: xr.Dataset) -> tuple[str | None, list]:
    dim = ds.attrs.get("sweep_dim") or None
    if dim and dim in ds.dims:
        return dim, [ds.isel({dim: i}) for i in range(ds.sizes[dim])]
    return None, [ds]


def mode_rows(modes: xr.Dataset) -> list[list[str]]:
    dim, pts = _points(modes)
    rows = []
    for p in pts:
        where = f"{dim} = {float(p[dim]):g} {modes[dim].attrs.get('units', '')}".strip() if dim else ""
        for m in range(p.sizes.get("mode", 1)):
            q = p.isel(mode=m)
            if int(q["conjugate_of"]) >= 0 and float(q["eig_imag"]) < 0:
                continue                          # one row per conjugate pair (Im > 0 shown)
            rows.append([where] + [_fmt(str(q[k].values) if q[k].dtype.kind in "OSU" else float(q[k].values))
                                   if k in q else "" for k in MODE_KEYS])
    return rows


def lqr_rows(lqr: xr.Dataset) -> list[dict]:
    dim, pts = _points(lqr)
    out = []
    for p in pts:
        eig = p["cl_eig_real"].values + 1j * p["cl_eig_imag"].values
        out.append({"where": f"{dim} = {float(p[dim]):g}" if dim else "design point",
                    "stability": str(p["cl_stability"].values) if "cl_stability" in p else
                    ("stable" if bool(p["cl_stable"]) else "not stable"),
                    "max_real": _fmt(float(np.nanmax(eig.real))),
                    "zeta_min": _fmt(float(p["cl_min_zeta"])),
                    "roots": ", ".join(f"{_fmt(z.real)}{'+' if z.imag >= 0 else '−'}{_fmt(abs(z.imag))}j"
                                       for z in sorted(eig, key=lambda z: (abs(z), z.imag)))})
    return out


def context(artifacts: Mapping[str, xr.Dataset | None], config: Mapping) -> list[dict]:
    generic = config.get("generic_vehicles") or {}
    out = []
    for v in [v for v in config.get("vehicles", []) if v in generic]:
        lin, modes, lqr = (artifacts.get(f"{v}/{n}") for n in ("linear", "modes", "lqr"))
        entry = generic[v]
        sec = {"vehicle": v, "kind": entry.get("kind", ""), "file": entry.get("file", ""),
               "missing": [f"results/{v}/{n}.nc" for n, d in (("linear", lin), ("modes", modes)) if d is None],
               "states": [], "inputs": [], "unit_system": "", "modes": None, "figure": None, "lqr": None,
               "lqr_note": ""}   # every key set: the report renders with StrictUndefined
        if lin is not None:
            units = [str(u) for u in lin["state_unit"].values] if "state_unit" in lin.coords else []
            sec["states"] = [{"name": str(s), "unit": units[i] if i < len(units) and units[i] else "as given"}
                             for i, s in enumerate(lin["state"].values)]
            sec["inputs"] = [str(s) for s in lin["input"].values] if "input" in lin.coords else []
            sec["unit_system"] = str(lin.attrs.get("unit_system", "as given in the table"))
        if modes is not None:
            sec["modes"] = {"columns": ["point", *MODE_HEAD], "rows": mode_rows(modes)}
            sec["figure"] = _png(figures.pole_map_figure(modes, f"results/{v}/modes.nc", title=f"{v}: open loop"))
        if lqr is not None:
            sec["lqr"] = lqr_rows(lqr)
            sec["lqr_note"] = str(entry.get("lqr", {}).get("note", ""))
        out.append(sec)
    return out


def _png(fig) -> str:
    import base64

    from report import style
    return "data:image/png;base64," + base64.b64encode(style.png_bytes(fig)).decode("ascii")
