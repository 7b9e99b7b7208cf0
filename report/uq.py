"""Report section of the uncertainty stage: bands, pole clouds, Sobol bars, explained misses.

Reads results/vertigo/uq/propagation.nc and sobol.nc (``artifacts`` keys
``vertigo/uq/propagation``, ``vertigo/uq/sobol``), the nominal trim.nc and the validation
table (with the q025, q50, q975, in_band95 columns). Returns the context of
templates/_uq.html.j2, or None when the stage did not run.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd
import xarray as xr

from report import style
from vtolstudy.claims import verdict as V

PROP, SOBOL = "vertigo/uq/propagation", "vertigo/uq/sobol"
TRIM_PANELS = (("alpha", "alpha [deg]"), ("alpha_w", "alpha_w [deg]"), ("delta_m", "delta_m [deg]"),
               ("power", "power [W]"))
TOP_FACTORS = 6
#: published points drawn on the band panels: claim -> (panel, speed in m/s or the claim giving it)
#: (only claims judged at the trimmed condition that the bands show; the section-3 tunnel claims are
#: drawn on the tunnel figure, not on these trimmed bands)
PUBLISHED_POINTS = {"V001-P-HOVER": ("power", 0.1), "V001-VR-MIN-ALPHA": ("alpha", "V001-VR-MIN-V")}
#: published levels without a speed (a maximum over the sweep): claim -> panel; drawn as a dotted
#: line with the claim's own 95 % band (q025..q975 of validation.csv) as a bar at the speed where
#: the median curve reaches its maximum
PUBLISHED_LEVELS = {"V001-AW-MAX": "alpha_w", "V001-DM-MAX": "delta_m"}
#: readable names of the Sobol outputs that are not claim ids
OUTPUT_LABELS = {"trim:power_min": "minimum trimmed power", "trim:power_min_V": "speed of the minimum power",
                 "trim:power_min_alpha": "pitch at the minimum power",
                 "cl_worst_real": "closed loop: largest real part over the sweep"}
VAR_LABELS = {"alpha": "pitch α", "alpha_w": "wing AoA α_w", "delta_m": "elevon δm", "power": "power"}


def output_label(name: str, validation: pd.DataFrame | None = None, width: int = 48) -> str:
    """A readable title of a Sobol output: a claim id with its quantity, ``trim:<var>@<V>`` as
    "trimmed <var> at V = <V> m/s", or :data:`OUTPUT_LABELS`."""
    import re
    name = str(name)
    m = re.fullmatch(r"trim:(\w+)@([\d.]+)", name)
    if m:
        return f"trimmed {VAR_LABELS.get(m.group(1), m.group(1))} at V = {m.group(2)} m/s"
    if name in OUTPUT_LABELS:
        return OUTPUT_LABELS[name]
    if validation is not None and "claim_id" in validation:
        r = validation[validation["claim_id"].astype(str) == name]
        if len(r):
            q = str(r["quantity"].iloc[0])
            q = q if len(q) <= width else q[:width].rsplit(" ", 1)[0].rstrip(" ,;:(") + "…"   # at a word
            return f"{name}: {q}"
    return name.replace("_", " ")


def _png(fig) -> str:
    import base64
    return "data:image/png;base64," + base64.b64encode(style.png_bytes(fig)).decode("ascii")


def _band(ds: xr.Dataset, var: str):
    y = np.where(ds["converged"].values, ds[var].values, np.nan)
    with np.errstate(all="ignore"):
        return np.nanquantile(y, [0.025, 0.5, 0.975], axis=0)


def _published_points(validation: pd.DataFrame | None) -> dict:
    """{panel: [(V, value, claim_id)]} of the published values with a known speed."""
    out = {}
    if validation is None:
        return out
    pub = dict(zip(validation["claim_id"].astype(str), validation["published"]))
    for cid, (panel, where) in PUBLISHED_POINTS.items():
        try:
            y = float(pub[cid])
            V = float(pub[where]) if isinstance(where, str) else float(where)
        except (KeyError, TypeError, ValueError):
            continue
        out.setdefault(panel, []).append((V, y, cid))
    return out


@style.styled
def trim_bands_figure(prop: xr.Dataset, trim: xr.Dataset | None, validation: pd.DataFrame | None = None):
    fig, axes = style.figure(nrows=1, ncols=4, height=2.9)   # one row, one legend under it (issue 30: 2 x 2
    #                                                            panels printed 75 mm tall with four legends)
    points = _published_points(validation)
    V = prop["V"].values
    for ax, (var, label) in zip(np.ravel(axes), TRIM_PANELS):
        lo, med, hi = _band(prop, var)
        ax.fill_between(V, lo, hi, color=style.COLORS[0], alpha=0.25, linewidth=0, label="95 % band")
        ax.plot(V, med, color=style.COLORS[0], label="median")
        if trim is not None and var in trim:
            ax.plot(trim["V"].values, trim[var].values, color=style.COLORS[1], linestyle="--", label="nominal run")
        for cid, panel in PUBLISHED_LEVELS.items():
            if panel != var or validation is None:
                continue
            r = validation[validation["claim_id"].astype(str) == cid]
            if r.empty or not np.isfinite(float(r["published"].iloc[0])):
                continue
            r = r.iloc[0]
            ax.axhline(float(r["published"]), color="k", linestyle=":", linewidth=1.0,
                       label=f"published {cid}")
            if "q025" in r and r["q025"] is not None and np.isfinite(float(r["q025"] if r["q025"] == r["q025"] else np.nan)):
                k = int(np.nanargmax(med)) if np.isfinite(med).any() else 0
                ax.errorbar([V[k]], [float(r["q50"])], yerr=[[float(r["q50"]) - float(r["q025"])],
                                                              [float(r["q975"]) - float(r["q50"])]],
                            fmt="o", color=style.COLORS[2], markersize=3.5, capsize=3, zorder=6,
                            label=f"{cid}: model's 95 % band")
        pts = points.get(var, [])
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], marker="x", color="k", s=25, zorder=5,
                       label="published")
        ax.set_xlabel(style.axis_label("airspeed V", "m s-1"))
        ax.set_ylabel(label)
    handles, labels = {}, []
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    fig.legend([handles[lab] for lab in labels], labels, loc="outside lower center", ncols=min(len(labels), 5),
               frameon=False)
    return fig


@style.styled
def pole_cloud_figure(prop: xr.Dataset, published: Mapping[str, list]):
    fig, axes = style.figure(nrows=1, ncols=3, height=2.8)
    V = prop["V"].values
    for ax, (Vc, key, title) in zip(axes[:2], ((0.1, "hover", "open loop, V = 0.1 m/s"),
                                              (13.0, "13", "open loop, V = 13 m/s"))):
        j = int(np.argmin(np.abs(V - Vc)))
        re, im = prop["eig_real"].values[:, j].ravel(), prop["eig_imag"].values[:, j].ravel()
        ax.scatter(re, im, s=2, alpha=0.25, color=style.COLORS[0], linewidths=0, label="samples")
        pts = published.get(key, [])
        if pts:
            ax.scatter([p.real for p in pts], [p.imag for p in pts], marker="x", color=style.COLORS[1], s=30,
                       label="published")
        ax.set_title(title)
        ax.set_xlabel(style.axis_label("real part", "rad s-1"))
        ax.axvline(0, color="0.5", linewidth=0.6)
    axes[0].set_ylabel(style.axis_label("imaginary part", "rad s-1"))
    axes[0].legend()
    re, im = prop["cl_eig_real"].values.ravel(), prop["cl_eig_imag"].values.ravel()
    ax = axes[2]
    ax.scatter(re, im, s=1, alpha=0.1, color=style.COLORS[2], linewidths=0)
    ax.axvline(0, color="0.5", linewidth=0.6)
    ax.set_title("LQR closed loop, all V")
    ax.set_xlabel(style.axis_label("real part", "rad s-1"))
    return fig


#: factors shown in the Sobol chart: those whose total index reaches this for some output (at most SOBOL_FACTORS)
SOBOL_MIN_ST = 0.02
SOBOL_FACTORS = 12
#: type size of the chart's cell numbers: 10 pt drawn is 6.5 pt on paper at report.build.PRINT_SCALE 0.65
#: (issue 30: 6.5 pt drawn printed at about 4 pt)
SOBOL_CELL_PT = 10.0


def sobol_cell(st: float, s1: float) -> str:
    """A Sobol cell's text: S_T and, in brackets, S_1, in percent of the output's variance, whole numbers
    (the two-decimal fractions "0.60 (0.60)" did not fit a cell at a readable size); "n/a" without an index."""
    if not np.isfinite(st):
        return "n/a"
    def pct(x):
        v = int(round(100 * float(x)))
        return "0" if v == 0 else f"{v:d}".replace("-", "−")
    return f"{pct(st)} ({pct(s1) if np.isfinite(s1) else 'n/a'})"


@style.styled
def sobol_figure(sob: xr.Dataset, validation: pd.DataFrame | None = None):
    """One chart of every output's Sobol indices (issue 30: 15 panels of 3-pt type before): a row per
    output, a column per factor that matters (total index >= :data:`SOBOL_MIN_ST` for some output), the
    cell's colour the total index S_T, its text "S_T (S_1)"; an output without indices says so."""
    outs = [str(o) for o in sob["output"].values]
    fac = np.array([str(f) for f in sob["factor"].values])
    ST = np.asarray(sob["ST"].values, dtype=float)
    S1 = np.asarray(sob["S1"].values, dtype=float)
    peak = np.nanmax(np.where(np.isfinite(ST), ST, np.nan), axis=0) if np.isfinite(ST).any() else np.zeros(fac.size)
    peak = np.nan_to_num(peak, nan=0.0)
    cols = [j for j in np.argsort(-peak) if peak[j] >= SOBOL_MIN_ST][:SOBOL_FACTORS] or list(np.argsort(-peak)[:3])
    fig, ax = style.figure(1, 1, height=0.23 * len(outs) + 1.15)
    data = ST[:, cols]
    im = ax.imshow(np.clip(np.nan_to_num(data, nan=0.0), 0, 1), cmap="Blues", vmin=0, vmax=1, aspect="auto")
    for i in range(len(outs)):
        for k, j in enumerate(cols):
            st, s1 = ST[i, j], S1[i, j]
            ax.text(k, i, sobol_cell(st, s1), ha="center", va="center", fontsize=SOBOL_CELL_PT,
                    color="white" if np.isfinite(st) and st > 0.6 else "#1d2430")
    ax.set_xticks(range(len(cols)), [fac[j] for j in cols], rotation=30, ha="right")
    ax.set_yticks(range(len(outs)), [output_label(o, validation, width=28) for o in outs])
    ax.grid(False)
    ax.set_xlabel("uncertain input (factor)")
    cb = fig.colorbar(im, ax=ax, fraction=0.025, pad=0.01)
    cb.set_ticks([0, 0.2, 0.4, 0.6, 0.8, 1.0], labels=["0", "20", "40", "60", "80", "100"])
    cb.set_label("total-order index S_T [% of the variance]")
    return fig


def _published_roots(validation: pd.DataFrame) -> dict:
    """Published open-loop roots {hover: [...], 13: [...]} from the claims table's EIG01/EIG13 rows."""
    v = validation.set_index(validation["claim_id"].astype(str))
    out = {}
    for key, prefix in (("hover", "V001-EIG01-"), ("13", "V001-EIG13-")):
        pts = []
        for cid in v.index:
            if not cid.startswith(prefix) or cid.endswith("IM"):
                continue
            re = float(v.loc[cid, "published"])
            im_id = cid[:-2] + "IM" if cid.endswith("RE") else None
            im = float(v.loc[im_id, "published"]) if im_id and im_id in v.index else 0.0
            pts += [complex(re, im), complex(re, -im)] if im else [complex(re, 0)]
        out[key] = pts
    return out


def _verdict_class(status: str, in_band) -> str:
    if in_band is None or (isinstance(in_band, float) and np.isnan(in_band)) or in_band == "":
        return ""
    inside = str(in_band).lower() == "true"
    if status == "fail":
        return "miss explained by input uncertainty" if inside else "model-form error (outside the 95 % band)"
    if status == "pass":
        return "pass, consistent with the band" if inside else "pass, but outside the 95 % band"
    return "fitted, inside the band" if inside else "fitted, outside the band"


def _dynamics_law(prop: xr.Dataset) -> str:
    """How the propagation treats Iy and Cm_q (issue 28), read from its factors and inputs."""
    factors = str(prop.attrs.get("factors", ""))
    if "input_Iy" in prop and "Iy" in factors.split(","):
        lo, hi = float(prop["input_Iy"].min()), float(prop["input_Iy"].max())
        clo, chi = float(prop["input_Cm_q"].min()), float(prop["input_Cm_q"].max())
        return (f"I_y and C_mq are drawn uniformly over the identification's model-form range (the refits to "
                f"every subset of the 13 m/s eigenvalues that determines them, identified.nc Iy_range, "
                f"Cm_q_range): I_y {lo:.3g} to {hi:.3g} kg m2, C_mq {clo:.3g} to {chi:.3g} rad-1 in the "
                f"samples, not re-solved from targets drawn within their tolerances (the 13 m/s fit is rejected, "
                f"so its tolerances do not measure what it does not know).")
    return ""


def calibration_rows(prop: xr.Dataset) -> list[dict]:
    """The calibration check of propagation.nc (issue 18): each target's 95 % band against its tolerance,
    with the re-solve's convergence; [] for an artifact without it."""
    if "calibration_status" not in prop:
        return []
    rows = []
    for k, cid in enumerate(prop["target"].values):
        lo, hi = (float(x) for x in prop["calibration_band"].values[k])
        rows.append({"claim_id": str(cid), "published": float(prop["calibration_published"].values[k]),
                     "tolerance": float(prop["calibration_tolerance"].values[k]), "q025": lo, "q975": hi,
                     "status": str(prop["calibration_status"].values[k])})
    conv = prop["refit_converged"].values.astype(bool).all(axis=1) if "refit_converged" in prop else None
    for r in rows:
        r["refit"] = f"{int(conv.sum())}/{conv.size}" if conv is not None else ""
    return rows


def context(artifacts: Mapping[str, xr.Dataset | None], validation: pd.DataFrame) -> dict | None:
    prop, sob = artifacts.get(PROP), artifacts.get(SOBOL)
    if prop is None or "q50" not in validation:
        return None
    rows = []
    for _, r in validation[validation["q50"].notna()].iterrows():
        lab = V.label(r)   # issue 28: the one label, as the headline and the verdict table give it
        cls = lab.text if lab.counted else _verdict_class(str(r["status"]), r["in_band95"])
        rows.append({"claim_id": r["claim_id"], "quantity": r["quantity"], "unit": r["unit"], "role": r["role"],
                     "published": r["published"], "reproduced": r["reproduced"], "status": r["status"],
                     "q025": float(r["q025"]), "q50": float(r["q50"]), "q975": float(r["q975"]),
                     "in_band95": r["in_band95"], "class": cls, "cause": lab.cause})
    val = [r for r in rows if r["role"] == "validation"]
    explained = [r["claim_id"] for r in val if r["cause"] == "input"]
    model_form = [r["claim_id"] for r in val if r["cause"] == "model form"]
    disputed = [r["claim_id"] for r in val if r["cause"] == "erratum"]
    controller = [r["claim_id"] for r in val if r["cause"] == "controller"]
    labelled = {r["claim_id"] for r in val if r["cause"]}
    unbanded = sorted(str(c) for c in V.decidable(validation)["causes"]["no band"] if str(c) not in labelled)
    conv = prop["converged"].values
    figs = [{"id": "fig-vertigo-uq-trim", "title": "Trim sweep: 95 % bands from the input uncertainty "
             "(crosses: published values at a stated speed)",
             "src": _png(trim_bands_figure(prop, artifacts.get("vertigo/trim"), validation))},
            {"id": "fig-vertigo-uq-poles", "title": "Pole clouds over the samples (published roots as crosses)",
             "src": _png(pole_cloud_figure(prop, _published_roots(validation)))}]
    if sob is not None:
        figs.append({"id": "fig-vertigo-uq-sobol", "title": "Sobol indices of the headline outputs: a row per output, a column per "
                     f"uncertain input whose total index reaches {100 * SOBOL_MIN_ST:g} % for some output; the colour and the first "
                     "number are the total index S_T, the number in brackets the first-order index S_1, both in percent of "
                     "the output's variance, rounded to whole percent (the bootstrap 95 % "
                     "intervals are in results/vertigo/uq/sobol.nc). For the true indices S_1 ≤ S_T; where the printed S_1 "
                     "is larger, the difference lies within the bootstrap interval: estimation noise of the Saltelli "
                     "design, not an interaction of negative size", "src": _png(sobol_figure(sob, validation))})
    return {
        "calibration": calibration_rows(prop),
        "n_samples": int(prop.sizes["sample"]), "n_V": int(prop.sizes["V"]),
        "method": str(prop.attrs.get("method", "")), "seed": prop.attrs.get("seed", ""),
        "factors": str(prop.attrs.get("factors", "")).replace(",", ", "),
        "converged": int(conv.sum()), "points": int(conv.size),
        "lqr_ok": int(prop["lqr_ok"].values.sum()),
        "rows": rows, "explained": explained, "model_form": model_form, "figures": figs,
        "disputed": disputed, "controller": controller, "unbanded": unbanded,
        "dynamics_law": _dynamics_law(prop),
        "sobol_runs": int(sob.attrs.get("runs", 0)) if sob is not None else 0,
        "sobol_base": int(sob.attrs.get("base_samples", 0)) if sob is not None else 0,
    }
