"""Report section of the model variants (issue 10): the defaults and their argument, the ablation
table (one row per claim, one column per variant, default first), the overlay of the main trim curves
of every variant with the published markers, the transition figures, a paragraph per variant.

Reads the artifacts ``vertigo/variants/ablation`` (results/vertigo/variants/ablation.nc) and
``vertigo/variants/<name>/{trim,sim_transition}``; returns None when the ablation is absent.
"""
from __future__ import annotations

import json
import math

import numpy as np

from report import style

#: the defaults chosen from the paper's text before any variant was scored (config/README.md says the same)
DEFAULTS = [
    {"assumption": "N_p law", "key": "vertigo.propulsion.normal_force_law", "default": "kN_momentum",
     "changed": False, "variant": "np_glauert",
     "quote": "“these formula cannot be used in this study. They would lead to too small normal force value. "
              "An empirical formula matching experimental values of N_p will be used in the model instead.”",
     "where": "sec. 4.2"},
    {"assumption": "N_p at the propeller hub (pitch-rate term)", "key": "vertigo.propulsion.hub_pitch_rate",
     "default": "true", "changed": True, "variant": "np_cg",
     "quote": "“a parasite force acting at the centre of the propellers and normal to the thrust line” (sec. 3.4); "
              "“opposed to the tangential speed component” (sec. 4.2): the tangential speed at the hub is w − x_prop q",
     "where": "sec. 3.4, 4.2"},
    {"assumption": "thrust command", "key": "vertigo.dynamics.thrust_input", "default": "power",
     "changed": True, "variant": "thrust_command",
     "quote": "“Voltage was held constant at 11·1 V for both motors” (sec. 3.2); “the choice has been made to apply "
              "the same throttle to both motors” (sec. 1.0): a throttle at fixed voltage, thrust falling with inflow",
     "where": "sec. 3.2, 1.0"},
    {"assumption": "elevon lift in the equilibrium", "key": "vertigo.aero.elevon_lift", "default": "true",
     "changed": False, "variant": "no_elevon_lift (diagnostic)",
     "quote": "“C_L − C_Lα α_w − C_Lδm δm = 0” (Fig. 19); “A linear slope C_Ldm = 1·1 was found to best describe "
              "elevons effect on lift” (sec. 2.1.4)", "where": "Fig. 19, sec. 2.1.4"},
    {"assumption": "lift law of the equilibrium", "key": "vertigo.aero.lift_law", "default": "linear",
     "changed": False, "variant": "lift_polhamus", "quote": "“C_L − C_Lα α_w − C_Lδm δm = 0”", "where": "Fig. 19"},
    {"assumption": "coefficient set", "key": "vertigo.aero.coefficient_set", "default": "paper", "changed": False,
     "variant": "external_coefficients", "quote": "the printed coefficients of eqs. 1-3 and sec. 2.1.4",
     "where": "sec. 2.1"},
    {"assumption": "propeller and power model", "key": "vertigo.propulsion.propeller_model", "default": "blade_element",
     "changed": True, "variant": "actuator_disk (the default before issue 29)",
     "quote": "“no steady state could be reached at 14 m s-1 and beyond, because of power limitation” (sec. 3.0); "
              "“the propeller small fixed pitch that was set to improve hover flight performance” (sec. 3.1); "
              "“Voltage was held constant at 11·1 V for both motors” (sec. 3.2)",
     "where": "sec. 3.0, 3.1, 3.2"},
    {"assumption": "controller hand-over", "key": "vertigo.simulate.handover", "default": "blend",
     "changed": True, "variant": "abrupt_handover",
     "quote": "“At 3 m s-1 a commutation method is applied”; “after one short oscillation phase corresponding to "
              "commutation”; “A work about method of commutation can be led to minimise amplitude”",
     "where": "sec. 9.0"},
]

#: published markers of the overlay: panel -> [(x claim id or a fixed speed, y claim id)]; a y-only
#: claim (x None) is drawn as a horizontal line, an x-only claim (y None) as a vertical line
#: (only quantitative claims judged on the trimmed sweep: the section-3 tunnel claims V001-REG-ALPHA*
#: are judged at the tunnel condition and drawn on the tunnel figure, and a true/false claim has no
#: value to draw; :func:`_drawable` checks both against the validation table)
MARKERS = {
    "alpha": [("V001-VR-MIN-V", "V001-VR-MIN-ALPHA")],
    "alpha_w": [(None, "V001-AW-MAX")],
    "delta_m": [(None, "V001-DM-MAX")],
    "V_R": [("V001-VR-MIN-V", None)],
    "power": [("V001-P-MIN-V", "V001-P-MIN"), (0.1, "V001-P-HOVER"), (13.0, "V001-P-13")],
}
PANELS = [("alpha", "pitch α [deg]"), ("alpha_w", "α_w [deg]"), ("delta_m", "δm [deg]"), ("V_R", "V_R [m/s]"),
          ("power", "power [W]")]


def _fmt(x, unit=""):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    s = f"{x:.4g}"
    return f"{s} {unit}".strip() if unit and unit != "1" else s


def _published(validation, cid):
    if validation is None or "claim_id" not in validation:
        return None
    r = validation[validation["claim_id"] == cid]
    if r.empty or "published" not in r or r["published"].isna().all():
        return None
    return float(r["published"].iloc[0])


#: trimmed-sweep stage label of validation.csv (vtolstudy.claims.verdict.STAGE_LABELS["trim"])
TRIM_STAGE = "trim (equilibrium)"
#: colour of a published marker by the default model's verdict (as the paper marks of the main figures)
VERDICT_COLORS = {"pass": "#009E73", "fail": "#D55E00"}
LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)), (0, (1, 2)), (0, (8, 2, 2, 2)))


def _row(validation, cid):
    if validation is None or "claim_id" not in validation or cid is None:
        return None
    r = validation[validation["claim_id"].astype(str) == cid]
    return None if r.empty else r.iloc[0]


def _drawable(validation, cid) -> bool:
    """A claim drawn on the trim overlay: quantitative and judged on the trimmed sweep."""
    r = _row(validation, cid)
    return r is not None and str(r.get("kind", "quantitative")) == "quantitative" and \
        str(r.get("stage", TRIM_STAGE)) == TRIM_STAGE


def _verdict_color(validation, cid) -> str:
    r = _row(validation, cid)
    st = str(r["status"]) if r is not None else ""
    return VERDICT_COLORS.get(st, "0.45")


def _same(a, b) -> bool:
    return a.shape == b.shape and bool(np.allclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True))


@style.styled
def overlay_figure(trims: dict, validation):
    """Main trim curves of every variant (default first and thick, each variant its own colour and
    line style; a curve equal to the default's is named so in the legend, since it lies under it)
    with the published markers, coloured by the default's verdict (green pass, orange fail, grey other)."""
    fig, axes = style.figure(1, len(PANELS), height=3.3)
    default = next(iter(trims.values()), None)
    same_all = {n: True for n in trims}
    for k, (var, label) in enumerate(PANELS):
        ax = axes[k]
        for j, (name, ds) in enumerate(trims.items()):
            if ds is None or var not in ds:
                same_all[name] = False
                continue
            ok = ds["converged"].values.astype(bool)
            y = np.asarray(ds[var].values, dtype=float)
            if j and default is not None and var in default:
                same_all[name] &= _same(np.where(ok, y, np.nan), np.where(
                    default["converged"].values.astype(bool), np.asarray(default[var].values, dtype=float), np.nan))
            ax.plot(ds["V"].values[ok], y[ok], color=style.COLORS[j % len(style.COLORS)],
                    linewidth=2.4 if j == 0 else 1.1, linestyle=LINESTYLES[j % len(LINESTYLES)],
                    alpha=0.55 if j == 0 else 1.0, zorder=2 if j == 0 else 3)
        for xs, ys in MARKERS.get(var, []):
            if not all(_drawable(validation, c) for c in (xs, ys) if isinstance(c, str)):
                continue
            x = _published(validation, xs) if isinstance(xs, str) else xs
            y = _published(validation, ys) if isinstance(ys, str) else ys
            col = _verdict_color(validation, ys if isinstance(ys, str) else xs)
            if x is not None and y is not None:
                ax.plot([x], [y], marker="D", color=col, markeredgecolor="k", markeredgewidth=0.6,
                        linestyle="none", markersize=5, zorder=5)
            elif y is not None:
                ax.axhline(y, color=col, linestyle=":", linewidth=1.2, zorder=4)
            elif x is not None:
                ax.axvline(x, color=col, linestyle=":", linewidth=1.2, zorder=4)
        ax.set_xlabel(style.axis_label("airspeed V", "m s-1"))
        ax.set_title(label)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color=style.COLORS[j % len(style.COLORS)], linewidth=2.4 if j == 0 else 1.1,
                      linestyle=LINESTYLES[j % len(LINESTYLES)], alpha=0.55 if j == 0 else 1.0,
                      label=name + (" (= default: under it)" if j and same_all[name] else ""))
               for j, name in enumerate(trims)]
    handles += [Line2D([], [], marker="D", color=c, markeredgecolor="k", linestyle="none", label=f"paper, {v}")
                for v, c in (("pass", VERDICT_COLORS["pass"]), ("fail", VERDICT_COLORS["fail"]), ("other", "0.45"))]
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 6), fontsize=6.5)
    return fig


@style.styled
def transition_figure(sims: dict):
    """Pitch, pitch rate, α_w and elevon of every variant's transition (default thick)."""
    fig, axes = style.figure(1, 4, height=2.9)
    for j, (name, ds) in enumerate(sims.items()):
        if ds is None:
            continue
        t = ds["time"].values
        for ax, var in zip(axes, ("theta", "q", "alpha_w", "delta_m")):
            ax.plot(t, ds[var].values, color=style.COLORS[j % len(style.COLORS)], linewidth=2.0 if j == 0 else 0.9,
                    label=name, zorder=3 if j == 0 else 2)
    for ax, lab in zip(axes, ("θ [deg]", "q [deg/s]", "α_w [deg]", "δm [deg]")):
        ax.set_xlabel(style.axis_label("time", "s"))
        ax.set_title(lab)
    axes[2].axhline(23.0, color="black", linestyle=":", linewidth=0.9)
    h, lab = axes[0].get_legend_handles_labels()
    fig.legend(h, lab, loc="outside lower center", ncols=min(len(lab), 4), fontsize=6.5)
    return fig


def _moves(ds, v):
    """Claims whose verdict differs from the default's, and the largest moves in tolerances (each
    said to bring the value closer to the published one or further from it)."""
    d = ds["status"].sel(variant="default").values
    s = ds["status"].sel(variant=v).values
    changed = [f"{c} ({a} → {b})" for c, a, b in zip(ds["claim"].values, d, s) if a != b]
    rd, rv = ds["reproduced"].sel(variant="default").values, ds["reproduced"].sel(variant=v).values
    pub, tol = ds["published"].values, ds["tolerance"].values
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.abs(rv - rd) / np.where(tol > 0, tol, np.nan)
    order = [i for i in np.argsort(-np.nan_to_num(r, nan=-1)) if np.isfinite(r[i]) and r[i] >= 0.5][:4]
    big = [f"{ds['claim'].values[i]} {'closer' if abs(rv[i] - pub[i]) < abs(rd[i] - pub[i]) else 'further'} "
           f"by {r[i]:.2g} tol. ({rd[i]:.3g} → {rv[i]:.3g}, published {pub[i]:.3g})" for i in order]
    return changed, big


def context(artifacts, validation, notes: dict | None = None):
    """The variants section's template context, or None when the ablation artifact is absent."""
    ds = artifacts.get("vertigo/variants/ablation")
    if ds is None:
        return None
    names = [str(v) for v in ds["variant"].values]
    overrides = json.loads(ds.attrs.get("overrides", "{}"))
    rows = []
    for i, c in enumerate(ds["claim"].values):
        unit = str(ds["unit"].values[i])
        cells = [{"value": _fmt(float(ds["reproduced"].values[i, j])), "status": str(ds["status"].values[i, j]),
                  "short": _short_status(str(ds["status"].values[i, j])),
                  "cls": _badge(str(ds["status"].values[i, j]))} for j in range(len(names))]
        for cell in cells[1:]:   # the cells that differ from the default's (value as shown, or verdict)
            cell["differs"] = (cell["value"], cell["status"]) != (cells[0]["value"], cells[0]["status"])
        rows.append({"claim_id": str(c), "quantity": str(ds["quantity"].values[i]), "role": str(ds["role"].values[i]),
                     "published": _fmt(float(ds["published"].values[i])), "tolerance": _fmt(float(ds["tolerance"].values[i])),
                     "unit": unit, "cells": cells})
    counts = []
    val = ds["role"].values == "validation"
    for j, v in enumerate(names):
        s = ds["status"].values[val, j]
        if "decidable" in ds:   # issue 28: the library's label, as the headline counts
            dec = ds["decidable"].values[val, j].astype(bool)
            counts.append({"variant": v, "pass": int((dec & (s == "pass")).sum()), "n": int(dec.sum())})
        else:
            counts.append({"variant": v, "pass": int((s == "pass").sum()), "n": int(val.sum())})
    trims = {v: artifacts.get(f"vertigo/variants/{v}/trim") for v in names}
    sims = {v: artifacts.get(f"vertigo/variants/{v}/sim_transition") for v in names}
    transition = []
    for v in names:
        s = sims.get(v)
        a = s.attrs if s is not None else {}
        transition.append({"variant": v, "peak_q": _fmt(a.get("switch_peak_q_deg_s", float("nan"))),
                           "sat": _fmt(a.get("switch_elevon_saturation_s", float("nan"))),
                           "sat_total": _fmt(a.get("elevon_saturation_s", float("nan"))),
                           "aw_max": _fmt(a.get("alpha_w_max_deg", float("nan"))),
                           "handover": a.get("handover", "")})
    from vtolstudy.claims.ablation import gains_losses, identification_cost, identification_sentence

    paragraphs = []
    base_cost = identification_cost(artifacts.get("vertigo/variants/default/identified"))
    for v in names[1:]:
        changed, big = _moves(ds, v)
        gl = gains_losses(ds, v)
        paragraphs.append({"variant": v, "note": (notes or {}).get(v, ""),
                           "overrides": json.dumps(overrides.get(v, {}), sort_keys=True),
                           "changed": changed, "big": big, "gained": gl["gained"], "lost": gl["lost"],
                           "identification": identification_sentence(
                               identification_cost(artifacts.get(f"vertigo/variants/{v}/identified")), base_cost)})
    return {
        "defaults": DEFAULTS, "names": names, "name_parts": [n.split("_") for n in names], "rows": rows, "counts": counts, "transition": transition,
        "paragraphs": paragraphs,
        "overlay_src": _png(overlay_figure(trims, validation)),
        "transition_src": _png(transition_figure(sims)) if any(s is not None for s in sims.values()) else None,
    }


def from_config(artifacts, validation, config):
    """:func:`context` with the variants' notes taken from config vertigo.variants."""
    declared = (config.get("vertigo") or {}).get("variants") or {}
    return context(artifacts, validation, {k: (c or {}).get("note", "") for k, c in declared.items()})


def _png(fig):
    import base64
    return "data:image/png;base64," + base64.b64encode(style.png_bytes(fig)).decode("ascii")


def _short_status(status: str) -> str:
    """The status without its residual ('fitted, missed (residual ..)' -> 'fitted, missed'): fits a cell."""
    return status.split(" (", 1)[0]


def _badge(status: str) -> str:
    """CSS badge class of a status (the report's: pass, fail, nr, fitted)."""
    if status in ("pass", "fail"):
        return status
    return "fitted" if status.startswith("fitted") else "nr"
