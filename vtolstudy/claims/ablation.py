"""The ablation table of the model variants (issue 10): one row per claim, one column per variant.

Input: one validation table per variant (the columns of :data:`verdict.VALIDATION_COLUMNS`), all for
the same claims table. Output: an xarray Dataset over (``claim``, ``variant``) with the reproduced
value and status of every variant, and the claim's published value, tolerance, unit, role, stage.
"""
from __future__ import annotations

import json

import numpy as np
import pandas as pd
import xarray as xr

from .verdict import STAGE_LABELS, label

#: the stages a model variant changes (an aero claim is the same in every variant but the coefficient set's)
ABLATION_STAGES = ("propulsion", "trim", "tunnel", "identified", "linear", "modes", "lqr", "sim_transition")
#: the roles shown (audit claims check the paper's arithmetic, not the model)
ABLATION_ROLES = ("validation", "calibration")


def ablation_claims(table: pd.DataFrame) -> list[str]:
    """Claim ids of ``table`` (a validation table) that the ablation shows, in table order: roles
    validation and calibration, stages of :data:`ABLATION_STAGES`, and (when the table has a
    ``kind`` column) kinds quantitative and qualitative. The stage may be given by name (``trim``) or
    by its label in the validation table (``trim (equilibrium)``)."""
    stages = set(ABLATION_STAGES) | {STAGE_LABELS[s] for s in ABLATION_STAGES if s in STAGE_LABELS}
    keep = table["role"].isin(ABLATION_ROLES) & table["stage"].isin(stages)
    if "kind" in table.columns:
        keep &= table["kind"].isin(("quantitative", "qualitative"))
    return [str(c) for c in table.loc[keep, "claim_id"]]


def ablation_table(tables: dict[str, pd.DataFrame], order: list[str], overrides: dict | None = None) -> xr.Dataset:
    """The ablation Dataset over (claim, variant) from {variant: validation table}.

    ``order``: variant order (the default first); every name must have a table. The claims are
    :func:`ablation_claims` of the first variant's table; a claim absent from another variant's table
    is 'not reproducible' there. ``overrides``: {variant: override mapping}, stored as JSON attributes.
    """
    missing = [v for v in order if v not in tables]
    if missing:
        raise ValueError(f"ablation: no validation table for variant(s) {missing}")
    if not order:
        raise ValueError("ablation: no variant")
    first = tables[order[0]].set_index("claim_id")
    claims = ablation_claims(tables[order[0]])
    value = np.full((len(claims), len(order)), np.nan)
    status = np.full((len(claims), len(order)), "not reproducible", dtype=object)
    note = np.full((len(claims), len(order)), "", dtype=object)
    lab = np.full((len(claims), len(order)), "not reproducible", dtype=object)
    dec = np.zeros((len(claims), len(order)), dtype="int8")
    for j, v in enumerate(order):
        t = tables[v].set_index("claim_id")
        for i, c in enumerate(claims):
            if c in t.index:
                row = t.loc[c]
                value[i, j] = float(row["reproduced"]) if pd.notna(row["reproduced"]) else np.nan
                status[i, j] = str(row["status"])
                note[i, j] = "" if pd.isna(row["note"]) else str(row["note"])
                # the one label (issue 28), each variant's row judged as its own study's default
                d = {**row.to_dict(), "claim_id": c, "variant": "default"}
                L = label(d)
                lab[i, j], dec[i, j] = L.text, int(L.decidable)

    def col(name, default=""):
        return [default if pd.isna(first.loc[c, name]) else first.loc[c, name] for c in claims]

    ds = xr.Dataset(
        {
            "reproduced": (("claim", "variant"), value, {"units_variable": "unit", "long_name": "value the variant reproduces (in the claim's unit)"}),
            "status": (("claim", "variant"), status.astype(str), {"units": "1", "long_name": "verdict of the variant"}),
            "note": (("claim", "variant"), note.astype(str), {"units": "1", "long_name": "verdict note"}),
            "label": (("claim", "variant"), lab.astype(str), {"units": "1", "long_name": "the claim's one label "
                      "(vtolstudy.claims.verdict.label: status and cause)"}),
            "decidable": (("claim", "variant"), dec, {"units": "1", "long_name": "counted, computed and disputed by no "
                          "erratum (vtolstudy.claims.verdict.label)"}),
            "published": ("claim", np.array(col("published", np.nan), dtype=float), {"units_variable": "unit", "long_name": "published value (in the claim's unit)"}),
            "tolerance": ("claim", np.array(col("tolerance", np.nan), dtype=float), {"units_variable": "unit", "long_name": "tolerance (in the claim's unit)"}),
            "unit": ("claim", np.array([str(u) for u in col("unit")]), {"units": "1", "long_name": "unit of the claim"}),
            "quantity": ("claim", np.array([str(u) for u in col("quantity")]), {"units": "1", "long_name": "claimed quantity"}),
            "role": ("claim", np.array([str(u) for u in col("role")]), {"units": "1", "long_name": "role of the claim"}),
            "stage": ("claim", np.array([str(u) for u in col("stage")]), {"units": "1", "long_name": "stage of the claim"}),
        },
        coords={"claim": ("claim", claims, {"long_name": "claim id"}),
                "variant": ("variant", list(order), {"long_name": "model variant (default first)"})},
    )
    ds.attrs["overrides"] = json.dumps({v: (overrides or {}).get(v, {}) for v in order}, sort_keys=True)
    return ds


def headline_counts(ds: xr.Dataset) -> dict[str, dict[str, int]]:
    """Per variant: validation-role claims that pass / fail / are not reproducible."""
    out = {}
    val = ds["role"].values == "validation"
    for v in ds["variant"].values:
        s = ds["status"].sel(variant=v).values[val]
        out[str(v)] = {k: int((s == k).sum()) for k in ("pass", "fail", "not reproducible")} | {"n": int(val.sum())}
    return out


def gains_losses(ds: xr.Dataset, variant: str, base: str = "default") -> dict[str, list[str]]:
    """The validation claims a variant gains and loses against ``base`` (issue 18 item 7).

    gained: pass in ``variant``, not pass in ``base``; lost: pass in ``base``, not pass in ``variant``
    (a claim that becomes not reproducible is lost too). Claim ids in the ablation's order."""
    val = ds["role"].values == "validation"
    b = ds["status"].sel(variant=base).values
    v = ds["status"].sel(variant=variant).values
    claims = [str(c) for c in ds["claim"].values]
    gained = [c for c, ok, sb, sv in zip(claims, val, b, v) if ok and sv == "pass" and sb != "pass"]
    lost = [c for c, ok, sb, sv in zip(claims, val, b, v) if ok and sb == "pass" and sv != "pass"]
    return {"gained": gained, "lost": lost}


def identification_cost(identified: xr.Dataset | None) -> dict | None:
    """The identification a variant implies, from its identified.nc: cost (0.5 chi2), chi2, dof,
    chi2_reduced, Iy, Cm_q, and whether the fit stopped on a bound (e.g. Cm_q pinned at 0).
    None when the artifact is absent; a variable an older artifact lacks is NaN."""
    if identified is None:
        return None

    def sc(name):
        return float(identified[name]) if name in identified else float("nan")

    return {"cost": sc("cost"), "chi2": sc("chi2"), "dof": sc("dof"), "chi2_reduced": sc("chi2_reduced"),
            "Iy": sc("Iy"), "Cm_q": sc("Cm_q"), "at_bound": bool(int(identified.attrs.get("at_bound", 0)))}


def identification_sentence(cost: dict | None, base: dict | None = None) -> str:
    """One sentence on a variant's identification cost, against the default's when given."""
    if cost is None:
        return ""
    s = f"13 m/s identification cost {cost['cost']:.4g} (chi2_red {cost['chi2_reduced']:.4g} on {cost['dof']:.0f} dof)"
    if base is not None and np.isfinite(base["cost"]):
        s += f", default {base['cost']:.4g}"
    if cost["at_bound"]:
        s += f"; the fit stops on a bound (Cm_q = {cost['Cm_q']:.3g})"
    return s
