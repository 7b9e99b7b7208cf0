"""The claims of the report as table rows: per vehicle by stage (the PDF), all together with
filter menus (the HTML's claims table), and the audit artifact's values.  pandas/numpy only."""
from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd
import xarray as xr

from report.text import fmt, paper_short, pct, slug
from vtolstudy.claims import verdict as V

STATUS_CLASS = {"pass": "pass", "fail": "fail", "not reproducible": "nr", "fitted, met": "fitted",
                "fitted, missed": "fail", "shown": "shown"}


def _claim_row(r) -> dict:
    d = {k: ("" if (isinstance(v, float) and math.isnan(v)) else v) for k, v in r.items()}
    d["status_key"] = V.status_class(r["status"])
    d["status_class"] = STATUS_CLASS.get(d["status_key"], "nr")
    d["label"] = V.label(r).text      # the one label of the claim (issue 28)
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
                     "units": v.attrs.get("units", v.attrs.get("units_comment", "")),  # per-element units (cf.py)
                     "long_name": v.attrs.get("long_name", "")})
    return rows


#: claim-table columns a reader can filter on: (column, label)
FILTERS = (("paper_short", "paper"), ("stage", "stage"), ("role", "role"), ("kind", "kind"),
           ("status_key", "status"))
#: notes longer than this are folded (details/summary) in the HTML and cut in the PDF
NOTE_FOLD = 160


def _fold(text: str, n: int = NOTE_FOLD) -> str:
    text = str(text or "")
    if len(text) <= n:
        return text
    cut = text[:n].rsplit(" ", 1)[0]
    return cut + " …"


def all_claims(validation: pd.DataFrame, sections: list[dict]) -> list[dict]:
    """Every claim row (both papers, table order) with its figure link (id of the report figure)."""
    fig_of = {}
    for k, s in enumerate(sections, start=1):
        for f in s["figures"]:
            if f.get("figure_id") and "missing" not in f:
                fig_of[f["figure_id"]] = (f["id"], f"{k}.{f['number']}")
    out = []
    for _, r in validation.iterrows():
        d = _claim_row(r)
        d["loc_anchor"] = f"loc-{d.get('vehicle', '')}-{slug(d['paper_short'])}-{slug(d['location'])}"
        d["stage"] = d.get("stage") or V.NO_STAGE
        d["kind"] = d.get("kind") or ""
        fid = str(d.get("figure") or "")
        d["figure_anchor"], d["figure_label"] = fig_of.get(fid, ("", ""))
        d["note_short"] = _fold(d.get("note", ""))
        d["search"] = " ".join(str(d.get(k, "")) for k in ("claim_id", "quantity", "condition", "location", "note",
                                                          "status", "role", "kind", "stage")).lower()
        out.append(d)
    return out


def claim_filters(validation: pd.DataFrame) -> list[dict]:
    """The filter menus: ``[{key, label, values}]`` (distinct values, sorted)."""
    rows = [_claim_row(r) for _, r in validation.iterrows()]
    out = []
    for key, lab in FILTERS:
        vals = sorted({str(r.get(key) or (V.NO_STAGE if key == "stage" else "")) for r in rows} - {""},
                      key=_stage_key if key == "stage" else str)
        out.append({"key": key.replace("_short", "").replace("_key", ""), "label": lab, "values": vals})
    return out


