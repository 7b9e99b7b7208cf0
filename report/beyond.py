"""Report section "Beyond the paper" (issue 24): optimised transitions, their tracked simulations beside
the linear ramp, and the robustness of the gain schedule.

context(inputs, validation, config) reads results/vertigo/optimal.nc, sim_optimal.nc, robustness.nc
and sim_transition.nc (paths in ``inputs``, registered by workflow/rules/beyond.smk). The figures are
drawn here with matplotlib in the report's style (report/style.py, as report/variants.py does; issue
29, embedded as PNG) and numbered within the section: the Pareto front with each point's altitude
resolution, the optimised trajectories' airspeed, pitch, alpha_w, pitch rate, altitude and elevon over
time (the quantities of the paper's Figs. 30-33), the tracked ones beside the linear ramp, the mesh
and integration errors per interval against the tolerance, and the margins over airspeed. The paper states two things these results can be
held against: the 6 m "natural" altitude change of its simulated transition (sec. 9, Fig. 33) and
hover "in second 15" (Fig. 31); the rest are findings.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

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


def _png(fig):
    import base64

    from report import style
    return "data:image/png;base64," + base64.b64encode(style.png_bytes(fig)).decode("ascii")


def _var(ds, name, default=np.nan):
    return ds[name].values if name in ds else np.full(ds.sizes.get("solution", 1), default)


def _below_resolution(o):
    """(below, resolution m) of one solution: its altitude variation below the mesh's resolution."""
    res = float(o["altitude_resolution"]) if "altitude_resolution" in o else math.nan
    return bool(math.isfinite(res) and float(o["altitude_variation"]) < res), res


TRAJ = (("airspeed", "airspeed [m/s]", None), ("theta", r"pitch $\theta$ [deg]", None),
        ("alpha_w", r"$\alpha_w$ [deg]", "fine_peak_alpha_w"), ("q", "pitch rate $q$ [deg/s]", "fine_peak_q"),
        ("altitude", "altitude change [m]", None), ("delta_m", r"elevon $\delta_m$ [deg]", None))


def _trajectory_figure(series, bounds):
    """2 x 3 panels over time: series = [(label, t, {var: y}, style kw)]; bounds {var: bound} (dashed)."""
    from report import style

    @style.styled
    def draw():
        fig, axes = style.figure(2, 3, height=4.6)
        for ax, (var, ylabel, _) in zip(axes.ravel(), TRAJ):
            for k, (label, t, ys, kw) in enumerate(series):
                if var in ys:
                    ax.plot(t, ys[var], label=label, **{"color": style.COLORS[k % len(style.COLORS)], **kw})
            b = bounds.get(var)
            if b is not None and math.isfinite(b):
                for sgn in ((1, -1) if var == "q" else (1,)):
                    ax.axhline(sgn * b, color="0.4", linestyle="--", linewidth=0.8,
                               label="bound" if sgn == 1 else None)
            ax.set_xlabel("time [s]")
            ax.set_ylabel(ylabel)
        axes.ravel()[0].legend(loc="best")
        return fig
    return draw()


def _pareto_figure(par):
    from report import style

    @style.styled
    def draw():
        fig, ax = style.figure(1, 1, height=2.8, width=4.6)
        tf, dh = par["tf"].values, par["altitude_variation"].values
        res = _var(par, "altitude_resolution")
        ax.plot(tf, dh, color=style.COLORS[0], linewidth=1.0)
        below = np.isfinite(res) & (dh < res)
        ax.errorbar(tf[~below], dh[~below], yerr=np.where(np.isfinite(res[~below]), res[~below], 0), fmt="o",
                    color=style.COLORS[0], capsize=2, markersize=4, label="solution, resolution as error bar")
        if below.any():
            ax.errorbar(tf[below], res[below], yerr=0, fmt="v", color=style.COLORS[1], markerfacecolor="none",
                        markersize=5, label="below the mesh's resolution (plotted at it)")
        ax.set_xlabel("transition time $t_f$ [s]")
        ax.set_ylabel("altitude variation [m]")
        ax.legend(loc="best")
        return fig
    return draw()


def _mesh_figure(opt):
    from report import style

    @style.styled
    def draw():
        fig, axes = style.figure(1, 2, height=2.8)
        sols = [str(s) for s in opt["solution"].values]
        for k, sname in enumerate(sols):
            o = opt.sel(solution=sname)
            t = o["time"].values
            ok = np.isfinite(t)
            tm = 0.5 * (t[ok][:-1] + t[ok][1:])
            n = tm.size
            c = style.COLORS[k % len(style.COLORS)]
            axes[0].semilogy(tm, o["mesh_error"].values[:n], ".", color=c, markersize=3, label=sname)
            if "integration_error" in o:
                axes[1].semilogy(tm, np.degrees(np.abs(o["integration_error"].sel(state="theta").values[:n])), ".",
                                 color=c, markersize=3, label=sname)
        if "mesh_tol" in opt and np.isfinite(opt["mesh_tol"].values).any():
            axes[0].axhline(float(np.nanmax(opt["mesh_tol"].values)), color="0.3", linestyle="--", linewidth=0.9,
                            label="tolerance (mesh_tol)")
        axes[0].set_ylabel("relative mesh error per interval")
        axes[1].set_ylabel("pitch error per interval [deg]")
        for ax in axes:
            ax.set_xlabel("time [s]")
        axes[0].legend(loc="best")
        return fig
    return draw()


def _robust_figure(rob):
    from report import style

    @style.styled
    def draw():
        fig, axes = style.figure(1, 4, height=2.8)
        V = rob["V"].values
        inputs_ = [str(i) for i in rob["input"].values]
        for ax, (var, ylabel) in zip(axes[:3], (("pm", "phase margin [deg]"), ("disk", r"disk margin $\alpha$"),
                                                ("gm_down", "downward gain margin factor"))):
            for k, i in enumerate(inputs_):
                ax.plot(V, rob[var].sel(input=i).values, "o-", markersize=3, color=style.COLORS[k], label=f"input {i}")
            ax.set_ylabel(ylabel)
            ax.set_xlabel("airspeed [m/s]")
        axes[0].legend(loc="best")
        ax = axes[3]
        for k, (var, label) in enumerate((("k_search", "destabilising, whole LFT ($k_m \\leq$)"),
                                          ("k_search_physical", "destabilising, physical box ($k_m \\leq$)"),
                                          ("k_lower", "$1/\\mu_{upper}$ ($k_m \\geq$, LFT)"),
                                          ("disk_mimo", "multi-loop disk margin"))):
            if var in rob:
                y = rob[var].values.astype(float)
                if not np.isfinite(y).any():
                    label += ": none found at any speed"
                ax.plot(V, np.where(np.isfinite(y), y, np.nan), "o-", markersize=3, color=style.COLORS[k], label=label)
        ax.set_xlabel("airspeed [m/s]")
        ax.set_ylabel(r"scaled size $\|\delta\|_\infty$")
        ax.legend(loc="best", fontsize=6.5)
        return fig
    return draw()


def _figures(opt, tracked, ramp, rob):
    """[{src, caption}] of the section, in order (numbered by the template)."""
    out = []
    if opt is not None:
        par = opt.where(opt["pareto"], drop=True)
        if par.sizes.get("solution", 0):
            out.append({"src": _png(_pareto_figure(par)), "caption": "Pareto front of the weighted sums: transition "
                        "time against altitude variation; error bars: the altitude resolution of each solve's mesh "
                        "(sum of the per-interval integration errors in altitude); open triangles: a variation below it."})
        sols = [str(s) for s in opt["solution"].values]
        bounds = {}
        for var, _, peak in TRAJ:
            if peak and peak in opt:
                bounds[var] = float(opt[peak].attrs.get("bound", np.nan))
        series = [(s, opt["time"].sel(solution=s).values, {v: opt[v].sel(solution=s).values for v, _, _ in TRAJ if v in opt}, {})
                  for s in sols]
        out.append({"src": _png(_trajectory_figure(series, bounds)), "caption": "Optimised transitions (open loop, "
                    "collocation nodes): airspeed, pitch, alpha_w, pitch rate, altitude and elevon (the quantities of the "
                    "paper's Figs. 30-33); dashed: the path bounds."})
        if tracked is not None and ramp is not None:
            ser = [(f"tracked {s}", tracked["time"].values, {v: tracked[v].sel(solution=s).values for v, _, _ in TRAJ if v in tracked}, {})
                   for s in sols]
            ser.append(("linear ramp (sim_transition)", ramp["time"].values, {v: ramp[v].values for v, _, _ in TRAJ if v in ramp},
                        {"color": "0.2", "linestyle": ":"}))
            out.append({"src": _png(_trajectory_figure(ser, bounds)), "caption": "The optima tracked by the "
                        "gain-scheduled LQR (closed loop), beside the paper's linear speed ramp."})
        if "mesh_error" in opt:
            out.append({"src": _png(_mesh_figure(opt)), "caption": "Mesh of every solve (final round): the relative mesh "
                    "error per interval against its tolerance, and the error in pitch of the model integrated over each "
                        "interval from the node state with the collocation's control."})
    if rob is not None:
        out.append({"src": _png(_robust_figure(rob)), "caption": "Margins of the gain schedule over airspeed: loop at "
                    "a time (phase, disk, downward gain margin) and the parametric margin's bounds (the smallest "
                    "destabilising perturbation found, on the whole first-order LFT and inside the physical box; "
                    "1/mu_upper, the LFT's guaranteed margin on the frequencies evaluated)."})
    return out


def _alt_text(o) -> str:
    """The altitude variation of one solution, or "< resolution" when the mesh does not resolve it."""
    below, res = _below_resolution(o)
    v = float(o["altitude_variation"])
    if below:
        return f"< {_fmt(res)} (below the mesh's resolution {_fmt(res)} m; computed {_fmt(v)})"
    return _fmt(v) if not math.isfinite(res) else f"{_fmt(v)} (resolution {_fmt(res)} m)"


def _mesh_row(o) -> dict:
    """The convergence columns of a solve: mesh intervals, mesh error against tolerance, the largest
    per-interval integration error in pitch and pitch rate, the fine-grid peaks against their bounds."""
    tol = float(o["mesh_tol"]) if "mesh_tol" in o else math.nan
    err = float(o["max_mesh_error"])
    row = {"mesh_intervals": _fmt(float(o["mesh_intervals"])) if "mesh_intervals" in o else "n/a",
           "mesh_tol": _fmt(tol), "mesh_met": (err <= tol) if math.isfinite(tol) else None,
           "altitude_text": _alt_text(o)}
    for k, unit in (("theta", "deg"), ("q", "deg/s"), ("altitude", "m")):
        v = f"max_integration_error_{k}"
        row[f"ie_{k}"] = _fmt(float(o[v])) if v in o else "n/a"
    peaks = []
    for k in ("alpha_w", "q", "power", "theta_hi"):
        v = f"fine_peak_{k}"
        if v in o:
            pk, b = float(o[v]), float(o[v].attrs.get("bound", math.nan))
            peaks.append({"name": k, "peak": _fmt(pk, 4), "bound": _fmt(b, 4), "over": bool(math.isfinite(b) and pk > b)})
    row["fine_peaks"] = peaks
    return row


def _physical_values(rob, j, d):
    """The parameters' values (SI) at the scaled perturbation d at speed index j."""
    nominal = {}
    for k in ("Iy", "Cm_q", "k_N", "x_prop"):
        key = f"nominal_{k}"
        nominal[k] = float(rob.attrs[key]) if key in rob.attrs else math.nan
    out = []
    for p, r, x in zip(rob["parameter"].values, rob["range"].values, d):
        base = float(rob["V"].values[j]) if str(p) == "airspeed" else nominal.get(str(p), math.nan)
        out.append(base + float(x) * float(r))
    return out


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
                         "rounds": str(o["rounds"].values), **_mesh_row(o)})
        par = opt.where(opt["pareto"], drop=True)
        ends = []
        if par.sizes.get("solution", 0):
            for i in (int(np.nanargmin(par["tf"].values)), int(np.nanargmin(par["altitude_variation"].values))):
                ends.append({"solution": str(par["solution"].values[i]), "tf": _fmt(float(par["tf"].values[i])),
                             "altitude_variation": _alt_text(par.isel(solution=i))})
        ctx.update(solutions=rows, pareto_ends=ends, method=opt.attrs.get("method", ""))
    if tracked is not None:
        cases = [str(c) for c in tracked["case"].values]
        keys = ("altitude_variation", "t_hover", "alpha_w_max", "elevon_max", "energy", "energy_to_hover")
        ctx["tracked_rows"] = [{"case": c, **{k: _fmt(float(tracked[f"fig_{k}"].sel(case=c))) for k in keys}} for c in cases]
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
        smallest = []
        for var, label, unit in (("pm", "phase margin", "deg"), ("disk", "disk margin alpha", "1"),
                                 ("disk_gm", "disk-based gain margin", "factor")):
            for i in inputs_:
                vals = rob[var].sel(input=i).values.astype(float)
                if np.isfinite(vals).any():
                    j = int(np.nanargmin(vals))
                    smallest.append({"what": f"{label}, input {i}", "value": _fmt(vals[j]), "unit": unit, "V": _fmt(V[j])})
        for var, label in (("disk_mimo", "multi-loop disk margin"),
                           ("k_search", "destabilising perturbation found, whole first-order LFT (k_m <=)"),
                           ("k_search_physical", "destabilising perturbation found inside the physical box (k_m <=)"),
                           ("k_lower", "1/mu_upper: the LFT's guaranteed margin on the frequencies evaluated (k_m >=)"),
                           ("stable_fraction", "stable fraction of the samples")):
            if var not in rob:
                continue
            vals = rob[var].values.astype(float)
            if np.isfinite(vals).any():
                j = int(np.nanargmin(vals))
                smallest.append({"what": label, "value": _fmt(vals[j]), "unit": "1", "V": _fmt(V[j])})
            elif var == "k_search_physical":
                smallest.append({"what": label, "value": "none found", "unit": "", "V": "any"})
        ranges = {str(p): _fmt(float(r)) for p, r in zip(rob["parameter"].values, rob["range"].values)}
        checks = []
        for suffix, what in (("", "whole LFT"), ("_physical", "physical box")):
            kv = f"k_search{suffix}"
            if kv not in rob or f"nl_max_real{suffix}" not in rob:
                continue
            for j, v in enumerate(V):
                k = float(rob[kv].values[j])
                if not math.isfinite(k):
                    continue
                d = rob[f"delta_found{suffix}"].values[j]
                nl = float(rob[f"nl_max_real{suffix}"].values[j])
                checks.append({"search": what, "V": _fmt(v), "k": _fmt(k), "k_value": k,
                               "delta": ", ".join(f"{p} {x:+.3g}" for p, x in zip(rob["parameter"].values, d)),
                               "phys": ", ".join(f"{p} {_fmt(float(x))}" for p, x in zip(rob["parameter"].values, _physical_values(rob, j, d))),
                               "mode": str(rob[f"crossing_mode{suffix}"].values[j]),
                               "w": _fmt(float(rob[f"crossing_frequency{suffix}"].values[j])),
                               "nl": _fmt(nl), "nl_stable": "stable" if nl < 0 else ("unstable" if nl >= 0 else "n/a"),
                               "note": str(rob[f"nl_note{suffix}"].values[j])})
        # on paper: the perturbation that sets each search's margin and every one the nonlinear model
        # finds unstable; the HTML lists them all (the rest carry screen_only)
        for what in sorted({c["search"] for c in checks}):
            rows = [c for c in checks if c["search"] == what]
            best = min(rows, key=lambda c: c["k_value"])
            for c in rows:
                c["screen_only"] = not (c is best or c["nl_stable"] == "unstable")
        ctx.update(smallest=smallest, ranges=ranges, lft=rob.attrs.get("lft", ""), robust_checks=checks,
                   robust_checks_print=sum(not c["screen_only"] for c in checks),
                   guarantee=rob.attrs.get("guarantee", ""), physical_box=rob.attrs.get("physical_box", ""),
                   physical_sources=rob.attrs.get("physical_sources", ""),
                   mu_points=_fmt(float(np.nanmin(rob["mu_grid_points"].values))) if "mu_grid_points" in rob else "n/a",
                   mu_lower_method=rob.attrs.get("mu_lower_method", "") + (
                       "; " + rob.attrs["mu_lower_method_detail"] if "mu_lower_method_detail" in rob.attrs else ""),
                   mu_upper_method=rob.attrs.get("mu_upper_method", ""))
    ctx["figures"] = _figures(opt, tracked, ramp, rob)
    return ctx
