"""The verdict table of one paper: the counted claims that do not pass, grouped by the cause of
the miss, and the caveats of the fits, in one table (issue 21).  pandas only; no files.

Built from the columns of results/validation.csv alone (``status``, ``role``, ``kind``, ``note``
with its ``cause:`` part, and the uncertainty columns ``in_band95``/``q025``/``q975`` when the
uncertainty stage ran), so that it follows whatever role or band a claim has in the table.

A counted claim (role validation, kind quantitative or qualitative, see
:func:`vtolstudy.claims.verdict.counted`) that does not pass gets exactly one cause, the first
that applies of :data:`CAUSES`:

1. ``no data``: not reproducible (the pipeline or the paper gives no value to compare);
2. ``erratum``: the analysed cause names an erratum of the paper;
3. ``controller``: the cause is a controller, switching method or setting the paper does not publish;
4. ``input``: a miss whose published value lies inside the 95 % band of the input uncertainty;
5. ``model form``: every other miss (outside the band, or no band computed), a limit of the model.
"""
from __future__ import annotations

import math
import re
from collections.abc import Mapping

import pandas as pd

from report.text import fmt, pct
from vtolstudy.claims import verdict as V

#: (key, label, what it means), in the order a claim is assigned
CAUSES = (
    ("no data", "no data to compare",
     "not reproducible: the paper or the pipeline gives no value to compare (the note says which)"),
    ("erratum", "paper erratum",
     "the published value does not follow from the paper's own equations or numbers (errata section)"),
    ("controller", "unknown controller or setting",
     "depends on a controller, switching method or setting that the paper does not publish"),
    ("input", "within the input uncertainty",
     "the published value lies inside the 95 % band of the declared input uncertainty"),
    ("model form", "model form",
     "outside the 95 % band of the input uncertainty (or no band): a limit of the model itself"),
)
_CONTROLLER = re.compile(r"controller|switching method|commutation|not published", re.I)
_ERRATUM = re.compile(r"\berratum\b|\berrata\b", re.I)


def cause_text(note: str) -> str:
    """The analysed cause of a note (its ``cause:`` part), '' when none."""
    note = "" if note is None or (isinstance(note, float) and math.isnan(note)) else str(note)
    return note.split("cause: ", 1)[1].strip() if "cause: " in note else ""


def _in_band(x):
    """True / False / None (no band) from an ``in_band95`` cell."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return None
    s = str(x).strip().lower()
    return True if s == "true" else False if s == "false" else None


def classify(row: Mapping) -> str:
    """The cause key (:data:`CAUSES`) of one counted claim that does not pass."""
    status = V.status_class(str(row.get("status", "")))
    if status == "not reproducible":
        return "no data"
    cause = cause_text(row.get("note", ""))
    if _ERRATUM.search(cause):
        return "erratum"
    if _CONTROLLER.search(cause):
        return "controller"
    if _in_band(row.get("in_band95")) is True:
        return "input"
    return "model form"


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
    miss = cnt[cnt["status"].map(V.status_class) != "pass"]
    groups = {k: [] for k, _, _ in CAUSES}
    for _, r in miss.iterrows():
        d = r.to_dict()
        groups[classify(d)].append(d)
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
            if p.get("at_bound"):
                caveats.append({"kind": "parameter at a bound",
                                "text": f"{p['name']} = {fmt(p['value'], 3)} ± {fmt(p['stderr'], 2)} {p['unit']} "
                                        f"sits on a bound of its search range ({f['name']}): the fit wants it "
                                        "beyond the physical range".strip()})
        for flag in f.get("flags", []):
            if "at a bound" in flag:
                continue
            caveats.append({"kind": "fit flag", "text": f"{f['name']}: {flag}"})
    for m in summ.get("missed_calibrations", []):
        caveats.append({"kind": "missed calibration",
                        "text": f"{m['claim_id']}: fitted model gives {fmt(m['reproduced'], 4)} for "
                                f"{fmt(m['published'], 4)} {m['unit']} (tolerance {fmt(m['tolerance'], 3)})"})
    return {"causes": causes, "n_miss": int(len(miss)), "caveats": caveats}
