"""Every stage's outputs as comparable numbers, and what moved between two snapshots (issue 30; pure).

:func:`output_summary` turns one artifact (an xarray Dataset) into ``{output: [value, unit]}``;
:func:`output_changes` compares two snapshots' records of them, largest relative change first;
:func:`largest_per_rule` keeps the largest move of each rule.  Re-exported by
:mod:`vtolstudy.claims.history`, whose :func:`~vtolstudy.claims.history.compare` uses them.
"""
from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

#: relative change below which a value counts as unchanged (validation.csv holds 10 digits)
VALUE_RTOL = 1e-9
#: magnitude below which an output is a numerical zero (in its own SI unit): its changes are not moves
ZERO_FLOOR = 1e-12

# ----------------------------------------------------------------- every stage's outputs (issue 30)
OUTPUT_COLUMNS = ("rule", "artifact", "output", "unit", "old", "new", "change", "rel_change")
#: a variable with at most this many elements is recorded element by element, larger ones by min and max
OUTPUT_ELEMENTS = 12
#: global attributes that are not results (provenance, settings echoed as text)
_NOT_RESULTS = ("git_commit", "package_versions", "history", "config_sha256", "input_sha256", "config_slice")


def _label(ds, var, index) -> str:
    """``name[coord=value, ...]`` of one element of a small variable (coordinate labels where present)."""
    parts = []
    for dim, i in zip(var.dims, index):
        lab = ds[dim].values[i] if dim in ds.coords else i
        if isinstance(lab, bytes):
            lab = lab.decode()
        if hasattr(lab, "item"):
            lab = lab.item()
        parts.append(f"{dim}={lab:g}" if isinstance(lab, float) else f"{dim}={lab}")
    return f"{var.name}[{', '.join(parts)}]" if parts else str(var.name)


def output_summary(ds) -> dict[str, list]:
    """What a stage computed, as comparable numbers: ``{output: [value, unit]}`` of an xarray Dataset.

    Every numeric data variable (booleans as the fraction true): element by element when it has at most
    :data:`OUTPUT_ELEMENTS` elements (``k_search[V=13]``, ``fig_altitude_variation[case=linear_ramp]``),
    else its finite minimum and maximum (``k_search min``, ``k_search max``); every numeric scalar
    global attribute that is a result (``@airspeed_at_switch``).  NaN-only variables are left out.
    """
    import numpy as np

    out: dict[str, list] = {}
    for name in sorted(map(str, ds.data_vars)):
        var = ds[name]
        kind = var.dtype.kind
        if kind not in "fiub" or var.size == 0:
            continue
        unit = str(var.attrs.get("units", ""))
        arr = np.asarray(var.values, dtype=float)
        if kind == "b" and var.size > OUTPUT_ELEMENTS:
            out[f"{name} fraction true"] = [float(arr.mean()), "1"]
            continue
        if var.size <= OUTPUT_ELEMENTS:
            for index in np.ndindex(arr.shape):
                x = float(arr[index])
                if math.isfinite(x):
                    out[_label(ds, var, index)] = [x, unit]
            continue
        fin = arr[np.isfinite(arr)]
        if fin.size:
            out[f"{name} min"] = [float(fin.min()), unit]
            out[f"{name} max"] = [float(fin.max()), unit]
    for k in sorted(ds.attrs):
        v = ds.attrs[k]
        if k in _NOT_RESULTS or k.endswith("_units") or isinstance(v, (bool, np.bool_)):
            continue
        if isinstance(v, (int, float, np.integer, np.floating)) and math.isfinite(float(v)):
            out[f"@{k}"] = [float(v), str(ds.attrs.get(f"{k}_units", ""))]
    return out


def output_changes(old: Mapping | None, new: Mapping, rtol: float = VALUE_RTOL) -> pd.DataFrame:
    """Stage outputs (:func:`output_summary` of every artifact) that moved between two snapshots,
    largest change against the larger magnitude first (ties by rule, artifact, output); two numerical
    zeros (both below :data:`ZERO_FLOOR`) are not a move.  An output present in only one
    snapshot is not listed (:func:`rules_rerun` names new outputs).  Columns ``OUTPUT_COLUMNS``."""
    rows = []
    old = old or {}
    for path in sorted(new):
        rec, prev = new[path], old.get(path)
        if not prev:
            continue
        a, b = prev.get("values") or {}, rec.get("values") or {}
        for key in sorted(set(a) & set(b)):
            va, vb = float(a[key][0]), float(b[key][0])
            ch = vb - va
            if not (math.isfinite(va) and math.isfinite(vb)) or abs(ch) <= rtol * max(abs(va), abs(vb)):
                continue
            if max(abs(va), abs(vb)) < ZERO_FLOOR:    # two numerical zeros (-1.4e-15 -> -6.8e-15): no move
                continue
            rows.append({"rule": str(rec.get("rule") or "?"), "artifact": path, "output": key,
                         "unit": str(b[key][1] if len(b[key]) > 1 else ""), "old": va, "new": vb, "change": ch,
                         "rel_change": ch / abs(va) if va != 0 else math.copysign(math.inf, ch)})
    df = pd.DataFrame(rows, columns=list(OUTPUT_COLUMNS))
    if df.empty:
        return df
    # ranked by the change against the larger magnitude (at most 2): a quantity that leaves zero
    # (-0.0003 -> -0.087) is not ranked 10^4 times above one that doubles
    df["_size"] = df["change"].abs() / df[["old", "new"]].abs().max(axis=1)
    df = df.sort_values(["_size", "rule", "artifact", "output"], ascending=[False, True, True, True],
                        kind="stable")
    return df.drop(columns="_size").reset_index(drop=True)


def largest_per_rule(outputs: pd.DataFrame) -> pd.DataFrame:
    """The largest move of each rule's outputs (one row per rule, largest first): which stages moved."""
    if outputs is None or outputs.empty:
        return pd.DataFrame(columns=list(OUTPUT_COLUMNS))
    return outputs.drop_duplicates("rule", keep="first").reset_index(drop=True)
