"""Report section "Beyond the paper" (issue 24): optimised transitions, their tracked simulations beside
the linear ramp, and the robustness of the gain schedule.

context(inputs, validation, config) reads results/vertigo/optimal.nc, sim_optimal.nc, robustness.nc
and sim_transition.nc (paths in ``inputs``, registered by workflow/rules/beyond.smk). The figures are
small inline SVG line charts drawn here (report_html imports no matplotlib): the optimised
trajectories' airspeed, pitch and alpha_w, pitch rate and altitude over time (the quantities of the
paper's Figs. 30-33) and the margins over airspeed. The paper states two things these results can be
held against: the 6 m "natural" altitude change of its simulated transition (sec. 9, Fig. 33) and
hover "in second 15" (Fig. 31); the rest are findings.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf")
PAPER = {"altitude_variation": (6.0, "m", "sec. 9.0 / Fig. 33: 'six meters' ('natural' trajectory)"),
         "t_hover": (15.0, "s", "sec. 9.0 / Fig. 31: hover 'in second 15'")}


def _open(path):
    if not path or not Path(path).is_file():
        return None
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def _fmt(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a" if x is None or math.isnan(x) else ("inf" if x > 0 else "-inf")
    return f"{x:.{digits}g}"


def svg_chart(series, xlabel, ylabel, width=420, height=220, title=""):
    """A line chart as SVG text: series = [(label, x (K,), y (K,))]; NaN breaks a line."""
    xs = np.concatenate([np.asarray(s[1], float) for s in series])
    ys = np.concatenate([np.asarray(s[2], float) for s in series])
    ok = np.isfinite(xs) & np.isfinite(ys)
    if not ok.any():
        return ""
    x0, x1, y0, y1 = xs[ok].min(), xs[ok].max(), ys[ok].min(), ys[ok].max()
    if x1 == x0:
        x1 = x0 + 1
    if y1 == y0:
        y0, y1 = y0 - 1, y1 + 1
    pad = 0.05 * (y1 - y0)
    y0, y1 = y0 - pad, y1 + pad
    L, R, T, B = 48, 10, 18, 34
    X = lambda v: L + (v - x0) / (x1 - x0) * (width - L - R)  # noqa: E731
    Y = lambda v: height - B - (v - y0) / (y1 - y0) * (height - T - B)  # noqa: E731
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" class="beyond-chart" role="img">',
           f'<title>{title}</title>',
           f'<rect x="{L}" y="{T}" width="{width - L - R}" height="{height - T - B}" fill="none" stroke="#999"/>']
    for v in np.linspace(x0, x1, 5):
        out.append(f'<text x="{X(v):.1f}" y="{height - B + 14}" font-size="10" text-anchor="middle">{v:.3g}</text>')
    for v in np.linspace(y0, y1, 5):
        out.append(f'<text x="{L - 4}" y="{Y(v) + 3:.1f}" font-size="10" text-anchor="end">{v:.3g}</text>')
    out.append(f'<text x="{(L + width - R) / 2}" y="{height - 4}" font-size="11" text-anchor="middle">{xlabel}</text>')
    out.append(f'<text x="12" y="{(T + height - B) / 2}" font-size="11" text-anchor="middle" '
               f'transform="rotate(-90 12 {(T + height - B) / 2})">{ylabel}</text>')
    for k, (label, x, y) in enumerate(series):
        c = COLOURS[k % len(COLOURS)]
        step = max(1, int(np.size(x)) // 300)  # at most ~300 points a line: the report stays light
        x, y = np.asarray(x, float)[::step], np.asarray(y, float)[::step]
        pts, segs = [], []
        for a, b in zip(np.asarray(x, float), np.asarray(y, float)):
            if math.isfinite(a) and math.isfinite(b):
                pts.append(f"{X(a):.1f},{Y(b):.1f}")
            elif pts:
                segs.append(pts)
                pts = []
        if pts:
            segs.append(pts)
        for sg in segs:
            out.append(f'<polyline fill="none" stroke="{c}" stroke-width="1.4" points="{" ".join(sg)}"/>')
        out.append(f'<text x="{L + 6}" y="{T + 12 + 11 * k}" font-size="10" fill="{c}">{label}</text>')
    out.append("</svg>")
    return "\n".join(out)


def _trajectory_charts(opt, tracked, ramp):
    charts = []
    sols = [str(s) for s in opt["solution"].values]
    for var, ylabel, fig in (("airspeed", "airspeed (m/s)", "Fig. 30"), ("theta", "pitch (deg)", "Fig. 31"),
                             ("alpha_w", "alpha_w (deg)", "Fig. 31"), ("q", "pitch rate (deg/s)", "Fig. 32"),
                             ("altitude", "altitude change (m)", "Fig. 33"), ("delta_m", "elevon (deg)", "")):
        series = [(s, opt["time"].sel(solution=s).values, opt[var].sel(solution=s).values) for s in sols]
        charts.append({"title": f"optimised {var} ({fig} quantity)" if fig else f"optimised {var}",
                       "svg": svg_chart(series, "time (s)", ylabel, title=var)})
        if tracked is not None and ramp is not None:
            ser = [(f"tracked {s}", tracked["time"].values, tracked[var].sel(solution=s).values) for s in sols]
            ser.append(("linear ramp (sim_transition)", ramp["time"].values, ramp[var].values))
            charts.append({"title": f"closed loop {var}: tracked optima and the linear ramp",
                           "svg": svg_chart(ser, "time (s)", ylabel, title=var)})
    return charts


def context(inputs, validation, config):
    """The section's context, or None when the issue-24 artifacts are absent."""
    opt = _open(inputs.get("optimal"))
    rob = _open(inputs.get("robustness"))
    if opt is None and rob is None:
        return None
    tracked = _open(inputs.get("tracked"))
    ramp = _open(inputs.get("ramp"))
    ctx = {"title": "Beyond the paper: optimised transitions and the robustness of the gain schedule"}
    if opt is not None:
        rows = []
        for s in [str(x) for x in opt["solution"].values]:
            o = opt.sel(solution=s)
            rows.append({"solution": s, "status": str(o["status"].values), "success": bool(o["success"].values),
                         "w_time": _fmt(float(o["weight_time"])), "w_alt": _fmt(float(o["weight_altitude"])),
                         "w_acc": _fmt(float(o["weight_acceleration"])),
                         **{k: _fmt(float(o[k])) for k in ("tf", "altitude_variation", "t_hover", "alpha_w_max",
                                                           "elevon_max", "energy", "acceleration_integral",
                                                           "constraint_violation", "max_mesh_error", "iterations")},
                         "rounds": str(o["rounds"].values)})
        par = opt.where(opt["pareto"], drop=True)
        ends = []
        if par.sizes.get("solution", 0):
            for i in (int(np.nanargmin(par["tf"].values)), int(np.nanargmin(par["altitude_variation"].values))):
                ends.append({"solution": str(par["solution"].values[i]), "tf": _fmt(float(par["tf"].values[i])),
                             "altitude_variation": _fmt(float(par["altitude_variation"].values[i]))})
        pareto_svg = svg_chart([("Pareto front", par["tf"].values, par["altitude_variation"].values)],
                               "transition time t_f (s)", "altitude variation (m)", title="Pareto front") \
            if par.sizes.get("solution", 0) else ""
        ctx.update(solutions=rows, pareto_ends=ends, pareto_svg=pareto_svg, method=opt.attrs.get("method", ""),
                   charts=_trajectory_charts(opt, tracked, ramp))
    if tracked is not None:
        cases = [str(c) for c in tracked["case"].values]
        keys = ("altitude_variation", "t_hover", "alpha_w_max", "elevon_max", "energy", "energy_to_hover")
        ctx["figures"] = [{"case": c, **{k: _fmt(float(tracked[f"fig_{k}"].sel(case=c))) for k in keys}} for c in cases]
        comp = []
        for k, (pub, unit, where) in PAPER.items():
            for c in cases:
                if c == "min_acceleration" and k == "t_hover":
                    continue  # its time is fixed at the paper's hover time: not a finding
                comp.append({"quantity": k, "case": c, "published": _fmt(pub), "unit": unit, "where": where,
                             "reproduced": _fmt(float(tracked[f"fig_{k}"].sel(case=c)))})
        ctx["paper_comparison"] = comp
    if rob is not None:
        V = rob["V"].values
        inputs_ = [str(i) for i in rob["input"].values]
        charts = []
        for var, ylabel in (("pm", "phase margin (deg)"), ("disk", "disk margin alpha"), ("gm_down", "downward GM factor")):
            ser = [(f"{var} {i}", V, rob[var].sel(input=i).values) for i in inputs_]
            charts.append({"title": f"{ylabel} over airspeed, loop at a time", "svg": svg_chart(ser, "airspeed (m/s)", ylabel, title=var)})
        charts.append({"title": "parametric margin k_m bounds over airspeed",
                       "svg": svg_chart([("k_search (upper bound on k_m)", V, rob["k_search"].values),
                                         ("1/mu_upper (lower bound on k_m)", V, rob["k_lower"].values),
                                         ("multi-loop disk margin", V, rob["disk_mimo"].values)],
                                        "airspeed (m/s)", "scaled size", title="k_m")})
        smallest = []
        for var, label, unit in (("pm", "phase margin", "deg"), ("disk", "disk margin alpha", "1"),
                                 ("disk_gm", "disk-based gain margin", "factor")):
            for i in inputs_:
                vals = rob[var].sel(input=i).values.astype(float)
                if np.isfinite(vals).any():
                    j = int(np.nanargmin(vals))
                    smallest.append({"what": f"{label}, input {i}", "value": _fmt(vals[j]), "unit": unit, "V": _fmt(V[j])})
        for var, label in (("disk_mimo", "multi-loop disk margin"), ("k_search", "destabilising perturbation found (k_m <=)"),
                           ("k_lower", "guaranteed margin from mu upper bound (k_m >=)"), ("stable_fraction", "stable fraction of the samples")):
            vals = rob[var].values.astype(float)
            if np.isfinite(vals).any():
                j = int(np.nanargmin(vals))
                smallest.append({"what": label, "value": _fmt(vals[j]), "unit": "1", "V": _fmt(V[j])})
        ranges = {str(p): _fmt(float(r)) for p, r in zip(rob["parameter"].values, rob["range"].values)}
        ctx.update(robust_charts=charts, smallest=smallest, ranges=ranges, lft=rob.attrs.get("lft", ""),
                   mu_lower_method=rob.attrs.get("mu_lower_method", ""), mu_upper_method=rob.attrs.get("mu_upper_method", ""))
    return ctx
