"""Build the report (HTML, and PDF with WeasyPrint) from artifacts and the validation table.

Entry point :func:`build_report`; everything it needs comes in as arguments, so
tests call it with synthetic datasets.  Both files are written to temporary
names and renamed only once both are complete: a failed build leaves no
half-written report.
"""
from __future__ import annotations

import base64
import json
import math
import os
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import jinja2
import markupsafe
import numpy as np
import pandas as pd
import xarray as xr
import yaml

from report import figures, style, variants  # variants: issue 10
from report import uq as uq_section
from vtolstudy.claims import verdict as V
from vtolstudy.claims.provenance import config_hash

TEMPLATES = Path(__file__).parent / "templates"
TEMPLATE = "report.html.j2"

VEHICLE_TITLES = {
    "vertigo": "Vertigo tail-sitter (paper 001)",
    "ducted": "Ducted-fan VTOL fixed-wing drone (paper 000)",
}
#: where the identified values live: (artifact, variable or attribute names;
#: None = every scalar data variable of the artifact)
IDENTIFIED = (
    ("vertigo/propulsion", ("k_N", "eta")),
    ("vertigo/aero", ("chord",)),
    ("vertigo/identified", None),
    ("ducted/trim_hover", ("mass", "ratio", "arm_ratio", "k", "l_ratio", "l_fan", "l_duct")),
)

STATUS_CLASS = {"pass": "pass", "fail": "fail", "not reproducible": "nr", "fitted": "fitted"}


class ReportError(ValueError):
    """A report input is missing or malformed (message names it)."""


# ----------------------------------------------------------------- loading
def load_artifacts(paths: Mapping[str, str | os.PathLike], optional: Iterable[str] = ()) -> dict:
    """Open every artifact ``{name: path}`` (name like ``"vertigo/trim"``).

    A missing file is ``None`` when the name is in ``optional``; otherwise
    :class:`ReportError` names it.  Datasets are loaded into memory.
    """
    optional = set(optional)
    out = {}
    for name in sorted(paths):
        p = Path(paths[name])
        if not p.is_file():
            if name in optional:
                out[name] = None
                continue
            raise ReportError(f"required artifact '{name}' ({p}) is missing; build it first "
                              f"(or list it under report.optional_artifacts)")
        with xr.open_dataset(p, engine="netcdf4") as ds:
            out[name] = ds.load()
    return out


def artifact_name(path: str | os.PathLike) -> str:
    """``results/vertigo/trim.nc`` -> ``vertigo/trim``."""
    p = Path(path)
    return f"{p.parent.name}/{p.stem}"


def load_benchmarks(paths: Iterable[str | os.PathLike]) -> list[dict]:
    """Rows of Snakemake ``benchmark:`` files, in the order the jobs started: rule
    (file stem), seconds, h:m:s, max RSS (MB), CPU time (s), when the file was
    written (UTC, = job end) and that minus the wall time (= job start)."""
    rows = []
    for p in sorted(Path(x) for x in paths):
        try:
            df = pd.read_csv(p, sep="\t")
        except (pd.errors.EmptyDataError, pd.errors.ParserError) as e:
            rows.append({"rule": p.stem, "file": str(p), "error": f"unreadable: {e}"})
            continue
        if df.empty:
            continue
        r = df.iloc[-1]
        end = pd.Timestamp(p.stat().st_mtime, unit="s", tz="UTC")
        s = float(r.get("s", math.nan))
        start = end - pd.Timedelta(seconds=s) if math.isfinite(s) else None
        rows.append({
            "rule": p.stem, "file": str(p), "s": s, "hms": str(r.get("h:m:s", "")),
            "max_rss": r.get("max_rss", ""), "cpu_time": r.get("cpu_time", ""),
            "started_utc": start.strftime("%Y-%m-%d %H:%M:%S") if start is not None else "",
            "finished_utc": end.strftime("%Y-%m-%d %H:%M:%S"),
        })
    return sorted(rows, key=lambda r: (r.get("started_utc") or r.get("finished_utc") or "", r["rule"]))


def data_check_rows(data_check: Mapping | list | None) -> list[dict]:
    """Rows {path, expected, actual, ok, schema} of results/data_check.json."""
    if not data_check:
        return []
    items = data_check.get("resources", data_check) if isinstance(data_check, Mapping) else data_check
    if isinstance(items, Mapping):
        items = [dict(v, path=k) if isinstance(v, Mapping) else {"path": k, "actual_sha256": v}
                 for k, v in items.items()]
    rows = []
    for it in items:
        exp = it.get("expected_sha256", it.get("expected", ""))
        act = it.get("actual_sha256", it.get("sha256", it.get("actual", "")))
        rows.append({"path": str(it.get("path", it.get("name", ""))), "expected": exp, "actual": act,
                     "hash_ok": it.get("hash_ok", (exp == act) if exp and act else ""),
                     "schema_ok": it.get("schema_ok", "n/a")})
    return sorted(rows, key=lambda r: r["path"])


# ----------------------------------------------------------------- formatting
def fmt(x, digits: int = 4) -> str:
    """Number as text with ``digits`` significant figures; '' for NaN/None."""
    if x is None:
        return ""
    if isinstance(x, (bool, np.bool_)):
        return str(bool(x))
    try:
        f = float(x)
    except (TypeError, ValueError):
        return str(x)
    if math.isnan(f):
        return ""
    if math.isinf(f):
        return "∞" if f > 0 else "−∞"
    if f != 0 and (abs(f) >= 1e6 or abs(f) < 1e-4):
        return f"{f:.{digits - 1}e}"
    return f"{f:.{digits}g}"


def pct(x) -> str:
    try:
        f = float(x)
    except (TypeError, ValueError):
        return ""
    return "" if math.isnan(f) else f"{100 * f:.3g} %"


def slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", str(text)).strip("-").lower() or "x"


def paper_short(paper: str) -> str:
    """'001_bd6a073d72f04a84.txt' -> '001' (the seed number); else the text."""
    m = re.match(r"^(\d{3})", str(paper))
    return m.group(1) if m else str(paper)


def png_data_uri(fig) -> str:
    return "data:image/png;base64," + base64.b64encode(style.png_bytes(fig)).decode("ascii")


# ----------------------------------------------------------------- figures
@dataclass
class FigureSpec:
    key: str
    needs: tuple[str, ...]          # artifact names (without vehicle) that must be present
    draw: Callable                  # (artifacts of this vehicle by short name) -> Figure
    title: str
    caption: Callable | str         # str or (artifacts) -> str
    table: Callable | None = None   # (artifacts) -> list[dict]
    uses: tuple[str, ...] = field(default_factory=tuple)  # optional extra artifacts


def _n_converged(ds, dim):
    if "converged" in ds:
        c = np.asarray(ds["converged"].values).astype(bool)
        return f"{int(c.sum())} of {c.size} points converged"
    return f"{ds.sizes[dim]} points"


def _aero_caption(a):
    ds = a["aero"]
    sets = ", ".join(str(s) for s in ds["set"].values) if "set" in ds.dims else "model"
    amin, amax = float(ds["alpha"].min()), float(ds["alpha"].max())
    sel = ds.attrs.get("selected_set", "")
    return (f"Lift, drag, lift-to-drag ratio and pitching moment at the CG against the angle of attack "
            f"({amin:g}° to {amax:g}°, disk-area reference): solid lines are the models (Polhamus eq. 1, "
            f"polar eq. 2, Lamar eq. 3) with each coefficient set ({sets}), dashed the linear lift law of "
            f"Fig. 19; markers are the digitized wind-tunnel points of the external inverse-Zimmerman wing "
            f"to which the 'external' set is fitted (compare the paper's Figs 4-9). "
            + (f"Trim and everything after it use the '{sel}' set. " if sel else "")
            + "The table gives the coefficients with their standard errors.")


def _trim_caption(a):
    ds = a["trim"]
    return (f"Equilibrium transition (level flight, Fig. 19 system) against the aircraft angle of attack, "
            f"V = {float(ds['V'].min()):g} to {float(ds['V'].max()):g} m/s ({_n_converged(ds, 'V')}; "
            f"crosses mark unconverged points): equilibrium speed, effective wing AoA, elevon deflection, "
            f"slipstream velocity V_R with V, electrical power and propeller forces (paper Figs 12, 20-24).")


def _poles_caption(kind, dim_label):
    def cap(a):
        ds = a["modes"]
        dim = figures.sweep_dim(ds["eig_real"])
        s = ds[dim].values
        return (f"{kind} poles of the linearized longitudinal model over {dim_label} "
                f"({dim} = {s.min():g} to {s.max():g} {ds[dim].attrs.get('units', '')}, {s.size} points), "
                f"colour = {dim} (as the paper's Fig. 25); the circles mark both ends of the sweep. "
                f"Right: zoom on the slow poles near the imaginary axis. The table lists damping and "
                f"frequency of every mode at both ends.")
    return cap


def _cl_caption(dim_label):
    def cap(a):
        ds = a["lqr"]
        dim = figures.sweep_dim(ds["cl_eig_real"])
        return (f"Closed-loop poles (A - B K with the LQR gains) over {dim_label} "
                f"({ds.sizes[dim]} points, colour = {dim}); grey: open-loop poles when modes.nc is present.")
    return cap


def _sim_caption(text):
    def cap(a):
        key = [k for k in a if k.startswith("sim_")][0]
        t = a[key]["time"].values
        return f"{text} ({t.min():g} to {t.max():g} s, {t.size} samples)."
    return cap


def _pulse_caption(a):
    ds = a["sim_pitch_pulse"]
    t = ds["time"].values
    parts = [f"{d}: " + ", ".join(str(x) for x in ds[d].values) for d in ("case", "loop") if d in ds.coords]
    pulse = ds.attrs.get("pulse_deg")
    return (f"Response of the hover linear model to a {f'{float(pulse):g}° ' if pulse is not None else ''}pitch "
            f"disturbance ({t.min():g} to {t.max():g} s" + (f"; {'; '.join(parts)}" if parts else "")
            + "); compare the tethered hover test of the paper (period about 7 s).")


def _pole_draw(kind):
    def draw(a):
        if kind == "modes":
            return figures.pole_map_figure(a["modes"], "modes.nc", title="open loop")
        return figures.pole_map_figure(a["lqr"], "lqr.nc", re="cl_eig_real", im="cl_eig_imag",
                                       background=a.get("modes"), title="closed loop")
    return draw


MODE_COLUMNS = (("sweep", "sweep end"), ("mode", "mode"), ("label", "label"), ("dominant_state", "dominant state"),
                ("eig_real", "Re λ [rad/s]"), ("eig_imag", "Im λ [rad/s]"), ("wn", "ω_n [rad/s]"), ("zeta", "ζ"),
                ("period", "period [s]"), ("t_double_half", "t_2 (+) / t_½ (−) [s]"))


def _mode_table(a):
    rows = figures.mode_table(a["modes"])
    return {"columns": [c[1] for c in MODE_COLUMNS],
            "numeric": [k in ("eig_real", "eig_imag", "wn", "zeta", "period", "t_double_half") for k, _ in MODE_COLUMNS],
            "rows": [[fmt(r[k], 4) if isinstance(r[k], float) else r[k] for k, _ in MODE_COLUMNS] for r in rows]}


def _coefficient_table(a):
    rows = figures.coefficient_table(a["aero"])
    if not rows:
        return None
    sets = [k for k in rows[0] if k != "coefficient"]
    return {"columns": ["coefficient"] + [f"{s} set (value ± std. error)" for s in sets],
            "numeric": [False] + [True] * len(sets),
            "rows": [[r["coefficient"]] + [r[s] for s in sets] for r in rows]}


FIGURES: dict[str, list[FigureSpec]] = {
    "vertigo": [
        FigureSpec("aero", ("aero",), lambda a: figures.aero_figure(a["aero"]),
                   "Aerodynamic coefficients", _aero_caption, table=_coefficient_table),
        FigureSpec("trim", ("trim",), lambda a: figures.trim_figure(a["trim"]),
                   "Equilibrium transition", _trim_caption),
        FigureSpec("modes", ("modes",), _pole_draw("modes"), "Longitudinal modes during transition",
                   _poles_caption("Open-loop", "the airspeed"), table=_mode_table),
        FigureSpec("lqr", ("lqr",), _pole_draw("lqr"), "Closed-loop poles", _cl_caption("the airspeed"),
                   uses=("modes",)),
        FigureSpec("lift_law", ("trim", "trim_alt"),
                   lambda a: figures.lift_law_figure(a["trim"], a["trim_alt"]),
                   "Equilibrium with either lift law",
                   lambda a: (f"The equilibrium sweep with the lift law of the study "
                              f"('{a['trim'].attrs.get('lift_law', '')}', solid) and with the other one "
                              f"('{a['trim_alt'].attrs.get('lift_law', '')}', dashed: model variant lift_polhamus, its k_N "
                              f"and eta fitted to the same calibration claims): pitch, effective wing AoA, elevon and electrical power against V. The "
                              f"validation table judges the solid one (config vertigo.aero.lift_law).")),
        FigureSpec("schedule_check", ("schedule_check",),
                   lambda a: figures.schedule_check_figure(a["schedule_check"]),
                   "Stability between design points",
                   lambda a: (f"Frozen-point closed loops A(V) - B(V) K(V) with the linearly interpolated gain "
                              f"on a grid {int(a['schedule_check'].attrs.get('fp_refine', 10))} times finer "
                              f"than the design grid, the plant linearised at its own equilibrium at every "
                              f"fine speed (as the paper's Fig. 29): worst real part "
                              f"{float(a['schedule_check']['fp_worst_max_real']):.4g} rad/s, smallest damping "
                              f"{float(a['schedule_check']['fp_worst_min_zeta']):.3g}.")),
        FigureSpec("sim_transition", ("sim_transition",),
                   lambda a: figures.time_history_figure(a["sim_transition"], "sim_transition.nc"),
                   "Transition time histories",
                   _sim_caption("Nonlinear closed-loop transition with the gain-scheduled LQR: airspeed, "
                                "pitch, effective wing AoA, altitude, elevon, thrust and controller mode")),
    ],
    "ducted": [
        FigureSpec("bemt", ("bemt",), lambda a: figures.bemt_figure(a["bemt"], "bemt.nc"),
                   "Thrust against rotor speed",
                   "BEMT thrust at the characteristic radial station against rotor speed for the lift fan and "
                   "the thrust duct, one line per axial freestream speed (colour)."),
        FigureSpec("trim_hover", ("trim_hover",),
                   lambda a: figures.sweep_panels_figure(a["trim_hover"], "theta", "trim_hover.nc",
                                                         titles={"N": "thrusts", "degree": "angles"}),
                   "Hover balance against pitch",
                   lambda a: (f"Hover equilibrium (three balance equations of the paper) against the pitch "
                              f"attitude: fan and duct thrusts and duct deflection "
                              f"({_n_converged(a['trim_hover'], 'theta')}).")),
        FigureSpec("modes", ("modes",), _pole_draw("modes"), "Hover root locus over pitch",
                   _poles_caption("Open-loop", "the hover pitch attitude"), table=_mode_table),
        FigureSpec("lqr", ("lqr",), _pole_draw("lqr"), "Closed-loop poles",
                   _cl_caption("the hover pitch attitude"), uses=("modes",)),
        FigureSpec("sim_pitch_pulse", ("sim_pitch_pulse",),
                   lambda a: figures.time_history_figure(a["sim_pitch_pulse"], "sim_pitch_pulse.nc"),
                   "Pitch pulse response",
                   _pulse_caption),
    ],
}


# ----------------------------------------------------------------- findings
def _stability_finding(ds, re, im, what):
    dim = figures.sweep_dim(ds[re])
    R = np.asarray(ds[re].transpose(dim, ...).values, dtype=float)
    s = ds[dim].values
    keep = np.isfinite(R).any(axis=1)
    R, s = R[keep], s[keep]
    if R.size == 0:
        return f"{what}: no valid point in the sweep."
    scale = 1.0 + np.nanmax(np.abs(R))
    tol = 1e-6 * scale
    unstable = np.nanmax(R, axis=1) > tol
    units = ds[dim].attrs.get("units", "")
    n = unstable.size
    if unstable.all():
        txt = f"{what}: unstable at every {dim} of the sweep ({n} points)"
    elif not unstable.any():
        txt = f"{what}: no pole with positive real part at any of the {n} points"
    else:
        us = s[unstable]
        txt = (f"{what}: unstable at {int(unstable.sum())} of {n} points "
               f"({dim} between {us.min():g} and {us.max():g} {units})")
    return txt + f"; largest real part {fmt(np.nanmax(R), 3)} rad/s."


def findings(vehicle: str, a: Mapping[str, xr.Dataset | None], rows: pd.DataFrame) -> list[str]:
    """Main findings of one vehicle, computed from its artifacts and validation rows."""
    out = []
    val = rows[rows["role"] == "validation"]
    if len(val):
        n_pass = int((val["status"] == "pass").sum())
        fails = val[val["status"] == "fail"]
        nr = val[val["status"] == "not reproducible"]
        t = f"{n_pass} of {len(val)} held-out claims reproduce within tolerance"
        if len(fails):
            worst = fails.assign(r=fails["rel_error"].fillna(np.inf)).sort_values("r", ascending=False, kind="stable")
            shown = ", ".join(f"{r.claim_id} ({pct(r.rel_error) or fmt(r.abs_error, 3) + ' ' + str(r.unit)})"
                              for r in worst.head(5).itertuples())
            t += f"; {len(fails)} miss (largest relative misses: {shown})"
        if len(nr):
            t += f"; {len(nr)} cannot be computed by the pipeline (reasons in the table)"
        out.append(t + ".")
    try:
        if vehicle == "vertigo" and a.get("trim") is not None:
            tr = a["trim"]
            ok = figures._converged_mask(tr, "V")
            if ok.any():
                dm = np.abs(tr["delta_m"].values[ok])
                i = int(np.nanargmax(dm))
                aw = tr["alpha_w"].values[ok]
                j = int(np.nanargmax(aw))
                Vok = tr["V"].values[ok]
                out.append(f"Trim converged at {int(ok.sum())} of {ok.size} speeds; largest elevon deflection "
                           f"|δm| = {fmt(dm[i], 3)}° at V = {Vok[i]:g} m/s; largest effective wing AoA "
                           f"α_w = {fmt(aw[j], 3)}° at V = {Vok[j]:g} m/s.")
        if vehicle == "ducted" and a.get("trim_hover") is not None:
            th = a["trim_hover"]
            if "theta" in th.dims:
                k = int(np.argmin(np.abs(th["theta"].values)))
                pt = th.isel(theta=k)
                parts = [f"{n} = {fmt(float(pt[n]), 4)} {th[n].attrs.get('units', '')}"
                         for n in ("T_fan", "T_duct", "theta_duct") if n in th]
                if parts:
                    out.append(f"Hover balance at θ = {float(th['theta'][k]):g}°: " + ", ".join(parts) + ".")
        if a.get("modes") is not None and "eig_real" in a["modes"]:
            out.append(_stability_finding(a["modes"], "eig_real", "eig_imag", "Open loop"))
        if a.get("lqr") is not None and "cl_eig_real" in a["lqr"]:
            out.append(_stability_finding(a["lqr"], "cl_eig_real", "cl_eig_imag", "Closed loop (LQR)"))
    except (KeyError, ValueError, IndexError) as e:
        raise ReportError(f"{vehicle}: cannot compute the main findings from the artifacts: {e}") from e
    return out


# ----------------------------------------------------------------- assumptions
def config_assumptions(config: Mapping) -> list[dict]:
    """Every tagged parameter of the config whose source is not ``paper``:
    rows {key, value, unit, source, note} (key as a dotted path), sorted."""
    rows = []

    def walk(node, path):
        if isinstance(node, Mapping):
            if "value" in node and "source" in node:
                if node["source"] != "paper":
                    rows.append({"key": ".".join(path), "value": node["value"], "unit": node.get("unit", ""),
                                 "source": node["source"],
                                 "note": node.get("note", node.get("ref", "")),
                                 "bounds": node.get("bounds", "")})
                return
            if "source" in node and node["source"] != "paper" and isinstance(node["source"], str):
                # a tagged block (e.g. LQR weights): its settings, compactly
                body = {k: v for k, v in node.items() if k not in ("source", "note", "ref")}
                rows.append({"key": ".".join(path), "value": json.dumps(body, sort_keys=True),
                             "unit": "", "source": node["source"],
                             "note": node.get("note", node.get("ref", "")), "bounds": ""})
                return
            for k in sorted(node, key=str):
                walk(node[k], path + [str(k)])
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, path + [str(i)])

    walk(config, [])
    return sorted(rows, key=lambda r: r["key"])


def identified_values(artifacts: Mapping[str, xr.Dataset | None]) -> list[dict]:
    """Identified / derived values read from the artifacts:
    rows {artifact, name, value, stderr, units, long_name} (missing artifacts skipped)."""
    rows = []
    for art, names in IDENTIFIED:
        ds = artifacts.get(art)
        if ds is None:
            continue
        cand = names if names is not None else [
            n for n in sorted(ds.data_vars) if ds[n].ndim == 0 and not n.endswith("_stderr")
            and np.issubdtype(ds[n].dtype, np.number)]
        for n in cand:
            if n in ds.data_vars and ds[n].ndim == 0:
                val, attrs = float(ds[n].values), ds[n].attrs
            elif n in ds.attrs and isinstance(ds.attrs[n], (int, float, np.number)) \
                    and not isinstance(ds.attrs[n], (bool, np.bool_)):
                val, attrs = float(ds.attrs[n]), {}
            elif "value" in ds and "coefficient" in ds.dims and n in [str(c) for c in ds["coefficient"].values]:
                sel = {"coefficient": n}
                if "set" in ds.dims:
                    sets = [str(x) for x in ds["set"].values]
                    sel["set"] = ds.attrs.get("selected_set") if ds.attrs.get("selected_set") in sets else sets[0]
                val = float(ds["value"].sel(sel))
                attrs = {"units": "m" if n == "chord" else "", "long_name": f"coefficient '{n}'"
                         + (f" of the '{sel['set']}' set" if "set" in sel else "")}
                se = float(ds["stderr"].sel(sel)) if "stderr" in ds else ""
                rows.append({"artifact": art, "name": n, "value": val, "stderr": se,
                             "units": attrs["units"], "long_name": attrs["long_name"]})
                continue
            else:
                continue
            se = ""
            for k in (f"{n}_stderr", f"stderr_{n}"):
                if k in ds.data_vars and ds[k].ndim == 0:
                    se = float(ds[k].values)
                elif k in ds.attrs and isinstance(ds.attrs[k], (int, float, np.number)):
                    se = float(ds.attrs[k])
            rows.append({"artifact": art, "name": n, "value": val, "stderr": se,
                         "units": attrs.get("units", ""), "long_name": attrs.get("long_name", "")})
    return rows


# ----------------------------------------------------------------- tables
def _claim_row(r) -> dict:
    d = {k: ("" if (isinstance(v, float) and math.isnan(v)) else v) for k, v in r.items()}
    d["status_class"] = STATUS_CLASS.get(r["status"], "nr")
    d["published_s"] = fmt(r["published"])
    d["reproduced_s"] = fmt(r["reproduced"])
    d["abs_error_s"] = fmt(r["abs_error"], 3)
    d["rel_error_s"] = pct(r["rel_error"])
    d["tolerance_s"] = fmt(r["tolerance"], 3)
    d["paper_short"] = paper_short(r["paper"])
    d["anchor"] = "claim-" + slug(r["claim_id"])
    return d


def _stage_key(stage: str):
    labels = list(V.STAGE_LABELS.values())
    return (labels.index(stage) if stage in labels else len(labels), stage)


def vehicle_tables(vehicle: str, rows: pd.DataFrame):
    """(groups, audit, locations): validation + calibration rows grouped by stage in
    pipeline order; audit rows; per paper the locations with their claims."""
    recs = [_claim_row(r) for _, r in rows.iterrows()]
    for d in recs:
        d["loc_anchor"] = f"loc-{vehicle}-{slug(d['paper_short'])}-{slug(d['location'])}"
    main = [d for d in recs if d["role"] != "audit"]
    audit = [d for d in recs if d["role"] == "audit"]
    stages = sorted({d.get("stage") or V.NO_STAGE for d in main}, key=_stage_key)
    groups = [{"stage": s, "rows": [d for d in main if (d.get("stage") or V.NO_STAGE) == s]} for s in stages]
    papers: dict[str, dict[str, dict]] = {}
    for d in recs:
        locs = papers.setdefault(d["paper"], {})
        loc = locs.setdefault(d["location"], {"location": d["location"], "anchor": d["loc_anchor"], "claims": []})
        loc["claims"].append(d)
    locations = [{"paper": p, "paper_short": paper_short(p),
                  "locations": [papers[p][k] for k in sorted(papers[p], key=_natural)]}
                 for p in sorted(papers)]
    return groups, audit, locations


def _natural(s: str):
    return [int(t) if t.isdigit() else t.lower() for t in re.split(r"(\d+)", str(s))]


def _audit_artifact_rows(ds: xr.Dataset | None, max_size: int = 12) -> list[dict]:
    """Scalars and small arrays (<= max_size values) of audit.nc: {name, value, units, long_name}."""
    if ds is None:
        return []
    rows = []
    for n in sorted(ds.data_vars):
        v = ds[n]
        num = np.issubdtype(v.dtype, np.number) or v.dtype == bool
        if v.ndim == 0:
            val = fmt(v.values) if num else str(v.values)
        elif v.size <= max_size and v.ndim == 1:
            d = v.dims[0]
            labels = ds[d].values if d in ds.coords else range(v.size)
            val = "; ".join(f"{fmt(c) if not isinstance(c, str) else c}: {fmt(x) if num else x}"
                            for c, x in zip(labels, np.asarray(v.values)))
        else:
            continue
        rows.append({"name": n + (f" ({', '.join(v.dims)})" if v.ndim else ""), "value": val,
                     "units": v.attrs.get("units", ""), "long_name": v.attrs.get("long_name", "")})
    return rows


# ----------------------------------------------------------------- build
def _errata_rows(errata) -> list[dict]:
    if errata is None or len(errata) == 0:
        return []
    rows = [{k: ("" if (isinstance(v, float) and math.isnan(v)) else v) for k, v in r.items()}
            for _, r in errata.sort_values("erratum_id").iterrows()]
    for r in rows:
        r["paper_short"] = paper_short(r.get("paper", ""))
    return rows


def _artifact_meta(name, ds, optional):
    d = {"name": name, "path": f"results/{name}.nc", "present": ds is not None, "optional": name in optional}
    if ds is not None:
        for k in ("title", "git_commit", "config_sha256", "history"):
            d[k] = str(ds.attrs.get(k, ""))
    return d


def context(artifacts: Mapping[str, xr.Dataset | None], validation: pd.DataFrame, config: Mapping,
            provenance: Mapping, *, optional: Iterable[str] = (), expected: Iterable[str] | None = None,
            errata: Mapping[str, pd.DataFrame] | None = None, title: str | None = None) -> dict:
    """Everything the template needs (figures rendered to data URIs).

    Raises :class:`ReportError` when a required artifact (in ``expected`` and not
    in ``optional``) is absent or ``None``, or when the validation table lacks a column.
    """
    optional = set(optional)
    expected = sorted(set(expected) if expected is not None else set(artifacts))
    for name in expected:
        if artifacts.get(name) is None and name not in optional:
            raise ReportError(f"required artifact '{name}' (results/{name}.nc) is missing; "
                              f"the report needs it (optional ones are {sorted(optional)})")
    need = set(V.VALIDATION_COLUMNS)
    if not need <= set(validation.columns):
        raise ReportError(f"validation table lacks column(s) {sorted(need - set(validation.columns))}")
    vehicles = list(config.get("vehicles") or sorted({n.split('/')[0] for n in expected}))
    sections = []
    for v in vehicles:
        a = {n.split("/", 1)[1]: artifacts.get(n) for n in expected if n.startswith(v + "/")}
        rows = validation[validation["vehicle"] == v]
        counts = V.summary(rows)
        groups, audit, locations = vehicle_tables(v, rows)
        figs = []
        for i, spec in enumerate(FIGURES.get(v, []), start=1):
            fid = f"fig-{v}-{spec.key}"
            missing = [n for n in spec.needs if a.get(n) is None]
            fd = {"id": fid, "number": i, "title": spec.title, "needs": [f"results/{v}/{n}.nc" for n in spec.needs]}
            if missing:
                fd["missing"] = [f"results/{v}/{n}.nc" for n in missing]
            else:
                av = {n: a.get(n) for n in (*spec.needs, *spec.uses)}
                try:
                    fd["src"] = png_data_uri(spec.draw(av))
                    fd["caption"] = spec.caption(av) if callable(spec.caption) else spec.caption
                    table = spec.table(av) if spec.table is not None else None
                    if table:
                        fd["table"] = table
                except (KeyError, ValueError) as e:
                    raise ReportError(f"figure '{spec.title}' of {v}: {e}") from e
            figs.append(fd)
        sections.append({
            "vehicle": v, "title": VEHICLE_TITLES.get(v, v), "counts": counts,
            "findings": findings(v, a, rows),
            "errata": _errata_rows((errata or {}).get(v)),
            "groups": groups, "audit": audit, "locations": locations, "figures": figs,
            "audit_artifact": _audit_artifact_rows(a.get("audit")) if "audit" in a else None,
            "audit_missing": "audit" in a and a.get("audit") is None,
            "n_claims": int(len(rows)),
            "artifacts": [_artifact_meta(f"{v}/{n}", a[n], optional) for n in sorted(a)],
        })
    cfg_yaml = yaml.safe_dump(json.loads(json.dumps(config, default=str)), sort_keys=False,
                              allow_unicode=True, width=100)
    missing_optional = [n for n in expected if artifacts.get(n) is None]
    return {
        "title": title or "vtolstudy: reproduction of two VTOL flight-dynamics studies",
        "sections": sections,
        "n_claims": int(len(validation)),
        "assumptions": config_assumptions(config),
        "identified": [{**r, "value_s": fmt(r["value"], 5), "stderr_s": fmt(r["stderr"], 3)}
                       for r in identified_values(artifacts)],
        "missing_optional": missing_optional,
        "variants": variants.from_config(artifacts, validation, config),  # issue 10 (report/variants.py)
        "uq": uq_section.context(artifacts, validation),  # uncertainty stage (report/uq.py), None when off
        "errata_ids": sorted({str(e["erratum_id"]) for df in (errata or {}).values() if df is not None
                              for _, e in df.iterrows()}),
        "prov": {
            "git_commit": provenance.get("git_commit", "unknown"),
            "built_utc": provenance.get("built_utc", ""),
            "command": provenance.get("command", ""),
            "config_sha256": config_hash(config),
            "config_yaml": cfg_yaml,
            "inputs": data_check_rows(provenance.get("data_check")),
            "other_inputs": sorted((provenance.get("input_sha256") or {}).items()),
            "versions": sorted((provenance.get("versions") or {}).items()),
            "benchmarks": [{**b, "s_s": fmt(b.get("s"), 4)} for b in provenance.get("benchmarks", [])],
        },
    }


def link_errata(text, ids) -> markupsafe.Markup:
    """Escape ``text`` and turn every erratum id of ``ids`` in it into a link to its row."""
    out = str(markupsafe.escape(text))
    if ids:
        pattern = re.compile(r"(?<![\w-])(" + "|".join(re.escape(i) for i in sorted(ids, key=len, reverse=True))
                             + r")(?![\w-])")
        out = pattern.sub(lambda m: f'<a href="#erratum-{slug(m.group(1))}">{m.group(1)}</a>', out)
    return markupsafe.Markup(out)


def render_html(ctx: Mapping) -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.filters["link_errata"] = link_errata
    env.filters["slug"] = slug
    return env.get_template(TEMPLATE).render(**ctx)


def render_pdf(html: str) -> bytes:
    """PDF bytes of the HTML (WeasyPrint; the print CSS of the template paginates it)."""
    from weasyprint import HTML
    return HTML(string=html, base_url=str(TEMPLATES)).write_pdf()


def _atomic_write(path: Path, data: bytes) -> Path:
    """Write ``data`` to a temporary file next to ``path``; return the temp path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(data)
    return tmp


def build_report(artifacts: Mapping[str, xr.Dataset | None], validation: pd.DataFrame, config: Mapping,
                 provenance: Mapping, out_html, out_pdf=None, *, optional: Iterable[str] = (),
                 expected: Iterable[str] | None = None, errata: Mapping[str, pd.DataFrame] | None = None,
                 title: str | None = None) -> dict:
    """Render report HTML (and PDF when ``out_pdf``); nothing is written unless all succeed.

    artifacts : ``{"vertigo/trim": Dataset | None, ...}``; None = not produced.
    validation : results/validation.csv as a DataFrame (``VALIDATION_COLUMNS``).
    config : the full study config (shown in the provenance section, with its sha256).
    provenance : {git_commit, built_utc, command, data_check (results/data_check.json
        content), input_sha256 {path: sha}, versions {package: version}, benchmarks
        (:func:`load_benchmarks`)}; every key optional.
    optional, expected : artifact names that may be missing / that the report reads
        (default: the keys of ``artifacts``).

    Returns the template context (for tests).  Raises :class:`ReportError`.
    """
    ctx = context(artifacts, validation, config, provenance, optional=optional, expected=expected,
                  errata=errata, title=title)
    html = render_html(ctx)
    pdf = render_pdf(html) if out_pdf is not None else None
    tmps = []
    try:
        tmps.append((_atomic_write(Path(out_html), html.encode("utf-8")), Path(out_html)))
        if pdf is not None:
            tmps.append((_atomic_write(Path(out_pdf), pdf), Path(out_pdf)))
    except BaseException:
        for t, _ in tmps:
            t.unlink(missing_ok=True)
        raise
    for t, final in tmps:
        os.replace(t, final)
    return ctx
