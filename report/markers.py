"""The paper's values on the report's figures: which claims a figure shows, and how.

Pure functions (pandas in, dataclasses out; no matplotlib).  A claim names its
figure in validation.csv's ``figure`` column, the panel in ``figure_panel`` and its
abscissa in ``figure_x`` (the panel's x unit).  :func:`claim_markers` turns the rows of
one figure into :class:`Marker` records; :func:`shape` decides how a marker is drawn
once the panel's axis units are known:

- ``point``: the published value at ``figure_x`` with the tolerance as a vertical error bar
  (the claim's unit is the panel's y unit and ``figure_x`` is given);
- ``hline``: a level without an abscissa (e.g. a maximum over the sweep): a horizontal line
  with the tolerance band;
- ``vline``: a place on the abscissa (the claim's unit is the x unit, e.g. the speed of a
  minimum): a vertical line with the tolerance band;
- ``span``: a total variation ("variation", "change": max - min of the curve): a bar of the published
  length (its tolerance at the top) from the curve's minimum, beside the model's own span (min to max),
  at the right end of the panel; never a point whose sign follows the model;
- ``bracket``: a difference of two quantities ("difference between a and b"): at ``figure_x``, a bracket
  from the panel's curve over the model's difference (reproduced) and the band where the paper puts the
  other end (curve - published +- tolerance);
- ``pole``: a published root on a pole map (real and imaginary rows paired by claim id:
  ``...RE`` / ``...IM``; a row without such suffix is a real root), error bars both ways;
- ``listed``: anything else (a true/false claim, a quantity in another unit): not drawn,
  listed under the figure with its verdict.
"""
from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field

import pandas as pd

#: verdict colours of the markers (pass, fail, every other status)
VERDICT_COLORS = {"pass": "#009E73", "fail": "#D55E00", "other": "#6B7280"}
#: words of a claim's quantity that make it a change of the curve (a total variation), not a level
RANGE_WORDS = ("variation", "change")
#: words that make it a difference of two quantities
DIFFERENCE_WORDS = ("difference between", "difference of")
#: how each shape draws its kind of claim (the marker table's "drawn as" column)
DRAWN_AS = {"point": "point (a value at a condition)", "hline": "level (a value over the sweep)",
            "vline": "vertical line (a location on the abscissa)", "span": "span (a total variation)",
            "bracket": "bracket (a difference)", "pole": "root (real and imaginary part)",
            "listed": "listed (not drawn)"}
_POLE_SUFFIX = re.compile(r"^(?P<stem>.*?)[-_]?(?P<part>RE|IM)$", re.IGNORECASE)
_UNIT_ALIASES = {"deg": "degree", "degrees": "degree", "°": "degree", "m/s": "m s-1", "rad/s": "rad s-1",
                 "-": "1", "": "1"}


@dataclass
class Marker:
    """One published value (or a published root: two rows) on a figure.

    ``x``, ``y`` are the drawn position in the panel's data units (None until placed);
    ``xerr``, ``yerr`` half-widths (the tolerances); ``verdict`` is pass, fail or other.
    """
    claim_id: str
    panel: str
    published: float
    tolerance: float
    unit: str
    status: str
    verdict: str
    quantity: str = ""
    reproduced: float = math.nan
    figure_x: float = math.nan
    kind: str = ""
    role: str = ""
    claim_ids: tuple[str, ...] = ()
    shape: str = ""
    x: float | None = None
    y: float | None = None
    xerr: float = 0.0
    yerr: float = 0.0
    number: int = 0
    reason: str = ""
    imag: float = math.nan          # poles: published imaginary part
    imag_tolerance: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def tooltip(self) -> str:
        ids = ", ".join(self.claim_ids or (self.claim_id,))
        if self.shape == "pole":
            val = f"{self.published:g} {'+' if self.imag >= 0 else '-'} {abs(self.imag):g}i"
            return (f"{ids}: published root {val} {self.unit} (± {self.tolerance:g}, ± {self.imag_tolerance:g}i); "
                    f"{self.status}")
        rep = "" if not math.isfinite(self.reproduced) else f", reproduced {self.reproduced:.4g}"
        return f"{ids}: {self.quantity} = {self.published:g} ± {self.tolerance:g} {self.unit}{rep}; {self.status}"

    def record(self) -> dict:
        """The drawn marker as plain data (for the figure manifest, the HTML and tests)."""
        return {"claim_id": self.claim_id, "claim_ids": list(self.claim_ids or (self.claim_id,)),
                "panel": self.panel, "shape": self.shape, "drawn_as": DRAWN_AS.get(self.shape, self.shape), "x": self.x, "y": self.y, "xerr": self.xerr,
                "yerr": self.yerr, "status": self.status, "verdict": self.verdict, "number": self.number,
                "published": self.published, "tolerance": self.tolerance, "unit": self.unit,
                "reproduced": self.reproduced if math.isfinite(self.reproduced) else None,
                "imag": self.imag if math.isfinite(self.imag) else None, "reason": self.reason,
                "tooltip": self.tooltip, **self.extra}


def norm_unit(u) -> str:
    u = "" if u is None or (isinstance(u, float) and math.isnan(u)) else str(u).strip()
    return _UNIT_ALIASES.get(u, u)


def verdict_of(status) -> str:
    """pass / fail / other for a status cell (``fitted, missed (...)`` counts as fail)."""
    s = str(status or "").strip()
    if s == "pass":
        return "pass"
    if s == "fail" or s.startswith("fitted, missed"):
        return "fail"
    return "other"


def _num(x) -> float:
    try:
        f = float(x)
    except (TypeError, ValueError):
        return math.nan
    return f


def _text(x) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else str(x)


def is_boolean(row) -> bool:
    """A true/false claim (unit 1, value 0 or 1, tolerance 0): listed, never drawn as a value."""
    return (norm_unit(row.get("unit")) == "1" and _num(row.get("tolerance")) == 0
            and _num(row.get("published")) in (0.0, 1.0))


def is_pole_panel(panel: str) -> bool:
    return str(panel).startswith(("eig", "cl_eig"))


def claim_markers(validation: pd.DataFrame, figure: str) -> list[Marker]:
    """Markers of the rows whose ``figure`` is ``figure`` (claim order; pole rows paired).

    Rows without the ``figure`` column, or with an empty one, give nothing.
    """
    if "figure" not in validation.columns:
        return []
    rows = validation[validation["figure"].fillna("").astype(str) == figure]
    out: list[Marker] = []
    poles: dict[tuple[str, str], dict] = {}
    for _, r in rows.iterrows():
        d = r.to_dict()
        m = Marker(claim_id=str(d["claim_id"]), panel=_text(d.get("figure_panel")),
                   published=_num(d.get("published")), tolerance=abs(_num(d.get("tolerance"))),
                   unit=_text(d.get("unit")), status=_text(d.get("status")), verdict=verdict_of(d.get("status")),
                   quantity=_text(d.get("quantity")).replace("\n", " "), reproduced=_num(d.get("reproduced")),
                   figure_x=_num(d.get("figure_x")), kind=_text(d.get("kind")), role=_text(d.get("role")))
        if not math.isfinite(m.tolerance):
            m.tolerance = 0.0
        if is_boolean(d) or not math.isfinite(m.published):
            m.shape, m.reason = "listed", "a true/false claim" if is_boolean(d) else "no published number"
            out.append(m)
            continue
        if is_pole_panel(m.panel) and norm_unit(m.unit) == "rad s-1":
            mm = _POLE_SUFFIX.match(m.claim_id)
            stem, part = (mm.group("stem"), mm.group("part").upper()) if mm else (m.claim_id, "RE")
            key = (m.panel, stem)
            if key not in poles:
                poles[key] = {"RE": None, "IM": None, "index": len(out)}
                out.append(None)  # placeholder keeps claim order
            poles[key][part] = m
            continue
        out.append(m)
    for (panel, stem), p in poles.items():
        out[p["index"]] = _pair(panel, stem, p["RE"], p["IM"])
    return [m for m in out if m is not None]


def _pair(panel: str, stem: str, re_m: Marker | None, im_m: Marker | None) -> Marker:
    base = re_m or im_m
    members = [m for m in (re_m, im_m) if m is not None]
    verdicts = {m.verdict for m in members}
    verdict = "fail" if "fail" in verdicts else ("pass" if verdicts == {"pass"} else "other")
    status = "; ".join(f"{m.claim_id}: {m.status}" for m in members) if len(members) > 1 else base.status
    m = Marker(claim_id=stem if len(members) > 1 else base.claim_id, panel=panel,
               published=re_m.published if re_m else 0.0, tolerance=re_m.tolerance if re_m else 0.0,
               unit=base.unit, status=status, verdict=verdict, quantity=base.quantity,
               reproduced=re_m.reproduced if re_m else math.nan, kind=base.kind, role=base.role,
               claim_ids=tuple(x.claim_id for x in members), shape="pole",
               imag=im_m.published if im_m else 0.0, imag_tolerance=im_m.tolerance if im_m else 0.0)
    if re_m is None:
        m.reason = "imaginary part only: real part drawn at 0"
    return m


def shape(m: Marker, x_unit: str, y_unit: str) -> str:
    """How ``m`` is drawn on a panel with these axis units (see the module docstring)."""
    if m.shape in ("listed", "pole"):
        return m.shape
    u, xu, yu = norm_unit(m.unit), norm_unit(x_unit), norm_unit(y_unit)
    if u == xu and math.isfinite(m.figure_x) and math.isclose(m.figure_x, m.published, rel_tol=1e-9, abs_tol=1e-12):
        return "vline"   # the claim is a place on the abscissa (e.g. the speed of a minimum)
    if u == yu:
        q = m.quantity.lower()
        if any(w in q for w in DIFFERENCE_WORDS):
            return "bracket" if math.isfinite(m.figure_x) else "listed"
        if any(w in q for w in RANGE_WORDS):
            return "span"
        return "point" if math.isfinite(m.figure_x) else "hline"
    if u == xu:
        return "vline"
    return "listed"


def by_panel(markers: Iterable[Marker]) -> dict[str, list[Marker]]:
    out: dict[str, list[Marker]] = {}
    for m in markers:
        out.setdefault(m.panel, []).append(m)
    return out


def sweep_target(panel: str, values) -> int | None:
    """Index of the sweep value a pole panel refers to: ``eig_13`` -> nearest to 13,
    ``eig_hover`` -> nearest to 0; None when the panel names no point."""
    import numpy as np
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return None
    m = re.search(r"_(-?\d+(?:\.\d+)?)$", panel)
    if m:
        return int(np.nanargmin(np.abs(v - float(m.group(1)))))
    if panel.endswith("hover"):
        return int(np.nanargmin(np.abs(v)))
    return None
