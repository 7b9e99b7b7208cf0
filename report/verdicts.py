"""The verdict table of one paper: the counted claims that do not pass, grouped by the cause of
the miss, and the caveats of the fits, in one table (issue 21).  pandas only; no files.

Built from the columns of results/validation.csv alone (``status``, ``role``, ``kind``, ``note``
with its ``cause:`` part, and the uncertainty columns ``in_band95``/``q025``/``q975`` when the
uncertainty stage ran), so that it follows whatever role or band a claim has in the table.

Each counted claim that does not pass sits under the ONE cause that
:func:`vtolstudy.claims.verdict.label` gives it (issue 28: the single place a label is computed, read
by the headline, this table, the uncertainty section, the claims table and the ablation alike); the
causes and their order are :data:`vtolstudy.claims.verdict.CAUSES`: no data, disputed by an erratum
(the errata table's ``disputes`` column), controller, within the input uncertainty (band covers the
published value), model form (band excludes it), a miss that cannot be banded (no band).
"""
from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from report.text import fmt, pct
from vtolstudy.claims import verdict as V

#: (key, label, what it means), in the order a claim is assigned (the library's, issue 28)
CAUSES = V.CAUSES


def cause_text(note: str) -> str:
    """The analysed cause of a note (its ``cause:`` part), '' when none."""
    return V.cause_text(note)


def _in_band(x):
    return V.in_band(x)


def classify(row: Mapping) -> str:
    """The cause key (:data:`CAUSES`) of one counted claim that does not pass: :func:`V.label`'s."""
    return V.label(row).cause


def _finite(x) -> bool:
    try:
        return x is not None and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def _size(r) -> str:
    rel = r.get("rel_error")
    kind = str(r.get("kind", ""))
    if kind == "qualitative":           # a true/false or count claim: no percentage
        return "does not hold" if str(r.get("unit", "")) in ("1", "") else f"{fmt(r.get('reproduced'))} vs " \
            f"{fmt(r.get('published'))} {r.get('unit', '')}".strip()
    if rel is not None and not (isinstance(rel, float) and math.isnan(rel)):
        return f"off by {pct(rel)}"
    a = r.get("abs_error")
    return f"off by {fmt(a, 3)} {r.get('unit', '')}".strip() if a == a and a is not None else ""


def _claim_item(r) -> dict:
    band = ""
    if r.get("q025") is not None and _in_band(r.get("in_band95")) is not None:
        band = f"95 % band {fmt(float(r['q025']), 3)} to {fmt(float(r['q975']), 3)}"
    return {"claim_id": str(r["claim_id"]), "size": _size(r), "band": band,
            "quantity": str(r.get("quantity", "")), "cause": cause_text(r.get("note", ""))}


def table(rows: pd.DataFrame, summ: Mapping) -> dict:
    """The verdict table of one paper's validation rows.

    ``summ``: :func:`vtolstudy.claims.verdict.summary` of the same rows (with its ``fits``).
    Returns ``{"causes": [{key, label, meaning, n, claims: [{claim_id, size, band, quantity,
    cause}], clusters: [{cause, claims}] (the claims grouped by their cause text, largest miss
    first)}] (only causes with claims, in :data:`CAUSES` order), "n_miss", "caveats": [{kind,
    text}]}``; a caveat is a fit parameter at a bound of its search, another fit flag, or a
    missed calibration.
    """
    cnt = V.counted(rows)
    groups = {k: [] for k, _, _ in CAUSES}
    for _, r in cnt.iterrows():
        d = r.to_dict()
        lab = V.label(d)
        if lab.cause:       # a counted claim that does not pass (or that an erratum disputes)
            groups[lab.cause].append(d)
    causes = []
    for key, label, meaning in CAUSES:
        items = sorted(groups[key], key=lambda d: (not _finite(d.get("rel_error")),
                                                   -(d.get("rel_error") if _finite(d.get("rel_error")) else 0.0),
                                                   str(d["claim_id"])))
        if items:
            claims = [_claim_item(d) for d in items]
            if key == "no data":      # no analysed cause: the reason is the first clause of the note
                for c, d in zip(claims, items):
                    c["cause"] = c["cause"] or str(d.get("note", "")).split(";")[0].strip()
            clusters: dict[str, list] = {}
            for c in claims:          # claims that share their cause are listed together
                clusters.setdefault(c["cause"], []).append(c)
            causes.append({"key": key, "label": label, "meaning": meaning, "n": len(items), "claims": claims,
                           "clusters": [{"cause": k, "claims": v} for k, v in clusters.items()]})
    caveats = []
    for f in summ.get("fits", []):
        for p in f.get("params", []):
            if p.get("at_bound"):    # one-sided, never a symmetric +- (issue 28)
                caveats.append({"kind": "parameter at a bound",
                                "text": f"{p.get('text') or p['name'] + ' at a bound'} ({f['name']}): the fit "
                                        "wants it beyond the physical range"})
        for flag in f.get("flags", []):
            if "at a bound" in flag:
                continue
            caveats.append({"kind": "fit flag", "text": f"{f['name']}: {flag}"})
    for m in summ.get("missed_calibrations", []):
        caveats.append({"kind": "missed calibration",
                        "text": f"{m['claim_id']}: fitted model gives {fmt(m['reproduced'], 4)} for "
                                f"{fmt(m['published'], 4)} {m['unit']} (tolerance {fmt(m['tolerance'], 3)})"})
    for f in summ.get("fits", []):
        if f.get("headline"):
            caveats.insert(0, {"kind": "failed identification", "text": f["headline"]})
    n = sum(g["n"] for g in causes)
    return {"causes": causes, "n_miss": int(n), "caveats": caveats}


def identification(ds) -> dict | None:
    """The 13 m/s identification as it is (issue 28), from identified.nc: the compromise, chi2, chi2_red,
    p-value, each parameter's printed text (Birge-scaled, or one-sided at a bound), the subset refits
    (subset, Iy, Cm_q, chi2, dof, determined) and the model-form range passed downstream; None without
    the artifact or its issue-28 variables."""
    if ds is None or "subset_name" not in ds:
        return None
    from vtolstudy.claims.fits import param_text

    def sc(n):
        return float(ds[n].values) if n in ds.variables and ds[n].size == 1 else float("nan")

    params = []
    for k, unit in (("Iy", "kg m2"), ("Cm_q", "rad-1")):
        at = bool(int(sc(f"{k}_at_bound") or 0)) if f"{k}_at_bound" in ds else False
        rng = tuple(float(x) for x in ds[f"{k}_range"].values) if f"{k}_range" in ds else ()
        params.append({"name": k, "text": param_text({
            "name": k, "value": sc(k), "stderr": sc(f"{k}_stderr"), "scaled": sc(f"{k}_stderr_scaled"),
            "unit": unit, "at_bound": at, "bound": 0.0 if k == "Cm_q" else sc(k), "unbounded": sc(f"{k}_unbounded"),
            "range": rng}), "range": rng, "unit": unit})
    subsets = [{"subset": str(ds["subset_name"].values[i]).replace(",", ", "),
                "Iy": fmt(float(ds["subset_Iy"].values[i]), 4), "Cm_q": fmt(float(ds["subset_Cm_q"].values[i]), 3),
                "chi2": fmt(float(ds["subset_chi2"].values[i]), 4), "dof": int(ds["subset_dof"].values[i]),
                "determined": bool(int(ds["subset_determined"].values[i])),
                "at_bound": bool(int(ds["subset_at_bound"].values[i]))} for i in range(ds.sizes["subset"])]
    p = sc("p_value")
    return {"chi2": fmt(sc("chi2"), 4), "dof": int(sc("dof")), "chi2_reduced": fmt(sc("chi2_reduced"), 4),
            "p_value": (f"{p:.2g}" if p > 0 else "< 1e-300") if p == p else "n/a",
            "params": params, "subsets": subsets}


def identified_stderr(artifact: str, name: str, stderr_s: str, artifacts) -> str:
    """The std.-error cell of the assumptions section's identified-values table: one-sided for a
    parameter at its bound (issue 28: never a symmetric +-)."""
    ds = artifacts.get(artifact) if hasattr(artifacts, "get") else None
    if ds is not None and f"{name}_at_bound" in ds and int(ds[f"{name}_at_bound"].values):
        return "at its bound (one-sided)"
    return stderr_s
