"""Join of computed quantities to the published-claims table (pure; no files).

A *claims table* has one row per quantitative claim of a paper, with the columns
``CLAIM_COLUMNS``.  An *extractor* maps the pipeline's artifacts to the value
that corresponds to one claim::

    extractor(artifacts: Mapping[str, xarray.Dataset]) -> (value: float | None, note: str)

where the artifact keys are ``"<vehicle>/<name>"`` (e.g. ``"vertigo/trim"``).
:func:`run_extractors` calls every extractor, recording which artifacts it read
(that names the pipeline *stage* a claim belongs to) and turning a missing
artifact into "no value" with a reason.  :func:`join` then compares each claim
with its reproduced value and gives it a status:

* ``pass``             |reproduced - published| <= tolerance (role validation or audit);
* ``fail``             outside the tolerance;
* ``not reproducible`` the pipeline yields no value (model limitation, missing
  artifact, no extractor); the note says why;
* ``fitted``           role calibration: a parameter was fitted to this value, so
  agreement is by construction and never counts as a reproduction.

Tolerances are absolute, in the claim's unit.

This module is longer than 500 lines because it holds the whole verdict vocabulary in one place (issue 28:
one label per claim): the checks of the claims and errata tables, the join, the counted/decidable rows,
:func:`label` with its causes, and the uncertainty columns; splitting it would split that vocabulary.
"""
from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

CLAIM_COLUMNS = ("claim_id", "paper", "location", "quantity", "condition", "value", "unit", "kind",
                 "role", "tolerance", "tolerance_reason", "figure", "figure_panel", "figure_x", "note")
#: ``disputes`` (issue 28): the claim ids (space-separated, possibly none) whose printed value the erratum
#: proves wrong; the ONLY source of "disputed by an erratum" (an erratum that names a claim elsewhere
#: only bears on it)
ERRATA_COLUMNS = ("erratum_id", "paper", "location", "printed", "corrected", "evidence", "disputes")
ROLES = ("calibration", "validation", "audit", "setting", "cross-check")
#: the fixed vocabulary of the ``status`` column (report/validation.schema.json); the numbers of a verdict
#: are in ``status_detail`` (issue 23). :func:`status_class` still maps an older cell
#: ``fitted, missed (residual R, tolerance T)`` back to one of these
STATUSES = ("pass", "fail", "not reproducible", "fitted, met", "fitted, missed", "shown")
#: quantitative: a number with a tolerance; qualitative: a stated behaviour tested by the
#: criterion written in the row; structural: true by construction (shown, never counted)
KINDS = ("quantitative", "qualitative", "structural")
#: ids of the report figures a claim may name in its ``figure`` column (empty: none)
FIGURES = ("vertigo-aero", "vertigo-tunnel", "vertigo-trim", "vertigo-poles", "vertigo-closed-loop",
           "vertigo-transition", "ducted-hover-roots", "ducted-transition-roots", "ducted-hover-balance")
#: the kinds and the role that the headline counts
COUNTED_KINDS = ("quantitative", "qualitative")
COUNTED_ROLE = "validation"
#: columns of results/validation.csv, in this order: the 14 of the contract, then
#: the vehicle the claim belongs to and the pipeline stage its value comes from.
VALIDATION_COLUMNS = ("claim_id", "paper", "location", "quantity", "condition", "unit",
                      "published", "reproduced", "abs_error", "rel_error", "tolerance",
                      "status", "role", "note", "vehicle", "stage", "kind", "figure", "figure_panel",
                      "figure_x", "status_detail", "disputed_by")

#: pipeline order of the artifacts; a claim's stage is the most downstream one it reads
STAGE_ORDER = ("aero", "propulsion", "bemt", "trim", "tunnel", "trim_alt", "trim_hover", "identified", "linear",
               "modes", "lqr", "schedule_check", "audit", "sim_transition", "sim_pitch_pulse")
STAGE_LABELS = {
    "aero": "calibrate (aerodynamics)",
    "propulsion": "identify propulsion",
    "bemt": "BEMT propulsion",
    "trim": "trim (equilibrium)",
    "tunnel": "tunnel condition (flaps 0, moment unbalanced)",
    "trim_alt": "trim (other lift law)",
    "trim_hover": "hover trim",
    "identified": "identify (dynamics)",
    "linear": "linearize",
    "modes": "modes",
    "lqr": "LQR (closed loop)",
    "schedule_check": "LQR (schedule check)",
    "audit": "audit",
    "sim_transition": "simulate (transition)",
    "sim_pitch_pulse": "simulate (pitch pulse)",
}
NO_STAGE = "not computed by a stage"

#: relative slack on the tolerance test so that a value exactly at the tolerance
#: is not failed by floating-point rounding
_TOL_SLACK = 1e-9

Extractor = Callable[[Mapping], tuple]


class MissingArtifact(KeyError):
    """An extractor asked for an artifact that was not produced."""


class _RecordingArtifacts(Mapping):
    """Read-only view of the artifacts that records which keys were read."""

    def __init__(self, artifacts: Mapping):
        self._a = artifacts
        self.read: set[str] = set()

    def __getitem__(self, key):
        self.read.add(key)
        if key not in self._a or self._a[key] is None:
            raise MissingArtifact(key)
        return self._a[key]

    def get(self, key, default=None):
        self.read.add(key)
        v = self._a.get(key)
        return default if v is None else v

    def __contains__(self, key):
        return key in self._a and self._a[key] is not None

    def __iter__(self):
        return iter(sorted(k for k, v in self._a.items() if v is not None))

    def __len__(self):
        return sum(1 for v in self._a.values() if v is not None)


@dataclass(frozen=True)
class Extracted:
    """What one extractor yielded: value (claim unit, or None), note, artifacts read."""
    value: float | None
    note: str
    read: tuple[str, ...] = field(default_factory=tuple)


def stage_of(read: Iterable[str]) -> str:
    """Stage label of a claim from the artifact keys its extractor read
    (``"vertigo/trim"`` -> ``"trim (equilibrium)"``); the most downstream wins."""
    names = [k.split("/", 1)[-1] for k in read]
    ranked = [n for n in STAGE_ORDER if n in names]
    if ranked:
        return STAGE_LABELS[ranked[-1]]
    others = sorted(set(names))
    return others[-1] if others else NO_STAGE


def run_extractors(extractors: Mapping[str, Extractor], artifacts: Mapping) -> dict[str, Extracted]:
    """Call every extractor on the artifacts.

    A missing artifact (absent key or ``None``) gives ``value=None`` with a
    "missing data" note; any other exception is re-raised as ``RuntimeError``
    naming the claim.  Returns ``{claim_id: Extracted}`` in sorted claim order.
    """
    out: dict[str, Extracted] = {}
    for cid in sorted(extractors):
        view = _RecordingArtifacts(artifacts)
        try:
            res = extractors[cid](view)
        except MissingArtifact as e:
            key = e.args[0]
            out[cid] = Extracted(None, f"missing data: artifact '{key}' was not produced",
                                 tuple(sorted(view.read)))
            continue
        except Exception as e:  # a bug in an extractor: name the claim
            raise RuntimeError(f"extractor for claim '{cid}' failed: {type(e).__name__}: {e}") from e
        if not (isinstance(res, tuple) and len(res) == 2):
            raise ValueError(f"extractor for claim '{cid}' must return (value | None, note), got {res!r}")
        value, note = res
        if value is not None:
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise ValueError(f"extractor for claim '{cid}' returned a non-numeric value {value!r}") from None
            if math.isnan(value):
                value = None
        out[cid] = Extracted(value, str(note or "").strip(), tuple(sorted(view.read)))
    return out


def check_claims(claims: pd.DataFrame, name: str = "claims") -> pd.DataFrame:
    """Validate a claims table; return a copy with ``value`` and ``tolerance`` as float.

    Raises ValueError naming the table, row (claim_id) and what is allowed.
    """
    missing = [c for c in CLAIM_COLUMNS if c not in claims.columns]
    if missing:
        raise ValueError(f"{name}: missing column(s) {missing}; required columns are {list(CLAIM_COLUMNS)}")
    df = claims.copy()
    ids = df["claim_id"].astype(str)
    dup = sorted(set(ids[ids.duplicated()]))
    if dup:
        raise ValueError(f"{name}: duplicate claim_id(s) {dup}; each claim needs a unique id")
    for i, row in df.iterrows():
        cid = row["claim_id"]
        if row["role"] not in ROLES:
            raise ValueError(f"{name}: claim '{cid}' has role {row['role']!r}; allowed: {list(ROLES)}")
        if row["kind"] not in KINDS:
            raise ValueError(f"{name}: claim '{cid}' has kind {row['kind']!r}; allowed: {list(KINDS)}")
        fig = _text(row["figure"])
        if fig and fig not in FIGURES:
            raise ValueError(f"{name}: claim '{cid}' names figure {fig!r}; allowed: empty or one of {list(FIGURES)}")
        if _text(row["figure_x"]):
            try:
                float(row["figure_x"])
            except (TypeError, ValueError):
                raise ValueError(f"{name}: claim '{cid}' has non-numeric figure_x {row['figure_x']!r}; "
                                 "a number (the panel's x unit) or empty is required") from None
        if fig == "" and (_text(row["figure_panel"]) or _text(row["figure_x"])):
            raise ValueError(f"{name}: claim '{cid}' has figure_panel/figure_x but no figure")
        for col in ("value", "tolerance"):
            try:
                x = float(row[col])
            except (TypeError, ValueError):
                x = math.nan
            if not math.isfinite(x):   # NaN, or inf (an infinite tolerance passes everything)
                raise ValueError(f"{name}: claim '{cid}' has non-numeric {col} {row[col]!r}; a finite number is required")
            if col == "tolerance" and x < 0:
                raise ValueError(f"{name}: claim '{cid}' has negative tolerance {x}; must be >= 0")
            df.at[i, col] = x
    df["value"] = df["value"].astype(float)
    df["tolerance"] = df["tolerance"].astype(float)
    return df


def status_class(status: str) -> str:
    """One of ``STATUSES`` for a status cell (``fitted, missed (residual ..)`` -> ``fitted, missed``)."""
    s = _text(status)
    return "fitted, missed" if s.startswith("fitted, missed") else s


def _text(x) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    return str(x).strip()


def _mentions(text: str, ident: str) -> bool:
    """``ident`` occurs in ``text`` as a whole id (not inside a longer id)."""
    return re.search(rf"(?<![\w-]){re.escape(ident)}(?![\w-])", text) is not None


def disputed_ids(errata: pd.DataFrame | None) -> dict[str, list[str]]:
    """{claim_id: [erratum ids]} from the errata table's ``disputes`` column (space- or comma-separated
    claim ids), sorted; {} for no table."""
    out: dict[str, list[str]] = {}
    if errata is None or errata.empty:
        return out
    for _, e in errata.sort_values("erratum_id").iterrows():
        for cid in re.split(r"[\s,;]+", _text(e.get("disputes", ""))):
            if cid:
                out.setdefault(cid, []).append(_text(e["erratum_id"]))
    return out


def _errata_notes(errata: pd.DataFrame | None, claims: pd.DataFrame) -> dict[str, list[str]]:
    """{claim_id: ["erratum E1 (sec. 2) bears on this claim", ...]} for every erratum that
    names the claim (in printed/corrected/evidence) or that the claim's note names; "disputes this
    claim" when the erratum's ``disputes`` column names the claim (issue 28: the table's data, never
    its wording). A disputed id that is no claim of the table is an error."""
    notes: dict[str, list[str]] = {}
    if errata is None or errata.empty:
        return notes
    missing = [c for c in ERRATA_COLUMNS if c not in errata.columns]
    if missing:
        raise ValueError(f"errata: missing column(s) {missing}; required columns are {list(ERRATA_COLUMNS)}")
    ids = set(claims["claim_id"].astype(str))
    disputed = disputed_ids(errata)
    unknown = sorted(set(disputed) - ids)
    if unknown:
        raise ValueError(f"errata: column 'disputes' names {unknown}, which are not claims of this paper's table")
    for _, e in errata.sort_values("erratum_id").iterrows():
        eid = _text(e["erratum_id"])
        text = " ".join(_text(e[c]) for c in ("printed", "corrected", "evidence"))
        for _, c in claims.iterrows():
            cid = str(c["claim_id"])
            if eid in disputed.get(cid, []):
                notes.setdefault(cid, []).append(f"erratum {eid} ({_text(e['location'])}) disputes this claim")
            elif _mentions(text, cid) or _mentions(_text(c["note"]), eid):
                notes.setdefault(cid, []).append(f"erratum {eid} ({_text(e['location'])}) bears on this claim")
    return notes


def _claim(note: str) -> str:
    """The claims table's own note (what the row encodes, cross-references), marked as such."""
    return f"claim: {note}" if note else ""


def _join_notes(*parts: str) -> str:
    return "; ".join(p for p in (_text(p) for p in parts) if p)


def join(claims: pd.DataFrame, extracted: Mapping[str, Extracted | tuple],
         errata: pd.DataFrame | None = None,
         vehicle_of: Mapping[str, str] | None = None,
         causes: Mapping[str, str] | None = None) -> pd.DataFrame:
    """Compare every claim with its reproduced value.

    Parameters
    ----------
    claims : claims table (``CLAIM_COLUMNS``), one row per claim, any order kept.
    extracted : ``{claim_id: Extracted}`` (from :func:`run_extractors`) or
        ``{claim_id: (value | None, note)}``.  A claim without an entry is
        ``not reproducible`` ("no extractor").
    errata : optional errata table (``ERRATA_COLUMNS``); an erratum that names a
        claim id (or that a claim's note names) is cited in that claim's note.
    vehicle_of : optional ``{claim_id: vehicle}`` for the ``vehicle`` column.
    causes : optional ``{claim_id: text}``, the analysed cause of a miss, appended
        ("cause: ...") to the note of a claim that does not pass.

    Returns
    -------
    DataFrame with ``VALIDATION_COLUMNS``, one row per claim, claims order.
    ``abs_error`` = |reproduced - published| (claim unit), ``rel_error`` =
    abs_error / |published| (NaN when published is 0 or no value).
    """
    df = check_claims(claims)
    ext_notes = _errata_notes(errata, df)
    disputed = disputed_ids(errata)
    rows = []
    for _, c in df.iterrows():
        cid = str(c["claim_id"])
        e = extracted.get(cid)
        if e is not None and not isinstance(e, Extracted):
            value, note = e
            e = Extracted(None if value is None or (isinstance(value, float) and math.isnan(value))
                          else float(value), _text(note))
        published = float(c["value"])
        tol = float(c["tolerance"])
        role = c["role"]
        kind = c["kind"]
        erratum = "; ".join(ext_notes.get(cid, []))
        claim_note = _text(c["note"])
        abs_err = rel_err = math.nan
        reproduced = math.nan
        detail = ""  # issue 23: the numbers behind the status, in their own column
        stage = stage_of(e.read) if e is not None else NO_STAGE
        if e is None:
            status = "shown" if kind == "structural" else "not reproducible"
            note = _join_notes("no extractor maps this claim to a computed quantity", erratum, claim_note)
        elif e.value is None:
            if not e.note:
                raise ValueError(f"extractor for claim '{cid}' returned no value without saying why; "
                                 "return (None, '<reason>')")
            status = "shown" if kind == "structural" else "not reproducible"
            note = _join_notes(e.note, _claim(claim_note), erratum)
        else:
            reproduced = e.value
            abs_err = abs(reproduced - published)
            rel_err = abs_err / abs(published) if published != 0 else math.nan
            unit = "" if _text(c["unit"]) in ("", "1") else " " + _text(c["unit"])
            within = abs_err <= tol * (1 + _TOL_SLACK) + 1e-12 * max(1.0, abs(published))
            diff = f"{reproduced - published:+.4g}{unit}"
            detail = f"{'residual' if role == 'calibration' else 'difference'} {diff}, tolerance {tol:.4g}"
            if kind == "structural":
                status = "shown"
                note = _join_notes(f"structural, not counted: true by construction of the model or method "
                                   f"(reproduced {reproduced:.6g}, difference {diff})", e.note, _claim(claim_note),
                                   erratum)
            elif role == "setting":
                status = "shown"
                note = _join_notes(f"setting imposed on the model, shown not judged (difference {diff})",
                                   e.note, _claim(claim_note), erratum)
            elif role == "cross-check":
                status = "shown"
                note = _join_notes(f"cross-check, not a reproduction: difference {diff}", e.note, _claim(claim_note),
                                   erratum)
            elif role == "calibration":
                if within:
                    status = "fitted, met"
                    note = _join_notes(f"calibration target: the fitted model meets it (residual {diff}, "
                                       f"tolerance {tol:.4g}); not a reproduction", e.note, _claim(claim_note), erratum)
                else:
                    status = "fitted, missed"
                    note = _join_notes(f"calibration target: the fitted model misses it by {abs_err:.4g}{unit} "
                                       f"(tolerance {tol:.4g}); not a reproduction", e.note, _claim(claim_note),
                                       erratum)
            elif within:
                status = "pass"
                note = _join_notes(e.note, _claim(claim_note), erratum)
            else:
                status = "fail"
                note = _join_notes(f"misses by {abs_err:.4g}{unit} (tolerance {tol:.4g})",
                                   e.note, _claim(claim_note), erratum)
        if ((status_class(status) in ("fail", "not reproducible", "fitted, missed") or role == "cross-check")
                and (causes or {}).get(cid)):
            note = _join_notes(note, "cause: " + causes[cid])
        rows.append({
            "claim_id": cid, "paper": _text(c["paper"]), "location": _text(c["location"]),
            "quantity": _text(c["quantity"]), "condition": _text(c["condition"]), "unit": _text(c["unit"]),
            "published": published, "reproduced": reproduced, "abs_error": abs_err, "rel_error": rel_err,
            "tolerance": tol, "status": status, "role": role, "note": note,
            "vehicle": (vehicle_of or {}).get(cid, ""), "stage": stage, "kind": kind,
            "figure": _text(c["figure"]), "figure_panel": _text(c["figure_panel"]),
            "figure_x": float(c["figure_x"]) if _text(c["figure_x"]) else math.nan,
            "status_detail": detail, "disputed_by": " ".join(disputed.get(cid, [])),
        })
    return pd.DataFrame(rows, columns=list(VALIDATION_COLUMNS))


def orphan_extractors(claims: pd.DataFrame, extractors: Iterable[str]) -> list[str]:
    """Extractor ids that match no claim (sorted): a sign of a renamed claim."""
    ids = set(claims["claim_id"].astype(str))
    return sorted(set(extractors) - ids)


def counted(validation: pd.DataFrame) -> pd.DataFrame:
    """The rows the headline counts: role validation, kind quantitative or qualitative, and
    (when the table has a ``variant`` column) the default model variant."""
    v = default_variant(validation)
    return v[(v["role"] == COUNTED_ROLE) & v["kind"].isin(COUNTED_KINDS)]


def default_variant(validation: pd.DataFrame) -> pd.DataFrame:
    """The rows of the default model variant (all rows when the table has no ``variant`` column)."""
    if "variant" not in validation.columns:
        return validation
    return validation[validation["variant"].fillna("default").astype(str) == "default"]


def summary(validation: pd.DataFrame, fits: Iterable[Mapping] | None = None) -> dict:
    """What the report's headline says, for the rows of one paper.

    Returns ``{"headline": {"n", "pass", "fail", "not reproducible"}`` (only
    :func:`counted` rows), ``"structural_set_aside"`` (structural validation rows, never
    counted), ``"structural"`` (structural rows of any role), ``"roles": {role: {"n", <status
    class>: count}}``, ``"missed_calibrations": [{claim_id, quantity, published, reproduced,
    residual, tolerance, unit}]``, ``"fits"`` (the fit-quality records given, see
    :func:`vtolstudy.claims.fits.fit_record`), ``"flagged_fits"`` (their flags) and
    ``"text"`` (the headline sentence).} Only the default model variant counts: rows whose
    ``variant`` column (when present) is not ``default`` are left out of every count.
    """
    validation = default_variant(validation)
    classes = validation["status"].map(status_class)
    cnt = counted(validation)
    cc = classes.loc[cnt.index]
    head = {"n": int(len(cnt))}
    for s in ("pass", "fail", "not reproducible"):
        head[s] = int((cc == s).sum())
    odd = sorted(set(cc) - {"pass", "fail", "not reproducible"})
    if odd:
        raise ValueError(f"counted validation rows with status {odd}; a validation claim is pass, fail "
                         "or not reproducible")
    structural = validation[validation["kind"] == "structural"]
    roles = {}
    for role in ROLES:
        sub = classes[validation["role"] == role]
        roles[role] = {"n": int(len(sub)), **{s: int((sub == s).sum()) for s in STATUSES}}
    missed = []
    for i in validation.index[classes == "fitted, missed"]:
        r = validation.loc[i]
        missed.append({"claim_id": r["claim_id"], "quantity": r["quantity"], "published": float(r["published"]),
                       "reproduced": float(r["reproduced"]),
                       "residual": float(r["reproduced"]) - float(r["published"]),
                       "tolerance": float(r["tolerance"]), "unit": r["unit"]})
    fits = [dict(f) for f in (fits or [])]
    flags = [f"{f['name']}: {flag}" for f in fits for flag in f.get("flags", [])]
    n_struct = int((structural["role"] == COUNTED_ROLE).sum())
    dec = decidable(validation)
    text = (f"{head['pass']} of {head['n']} held-out claims (quantitative and qualitative, role validation) "
            f"reproduce within tolerance ({head['fail']} fail, {head['not reproducible']} not reproducible); "
            f"{n_struct} structural claim{'s' if n_struct != 1 else ''} (true by construction) set aside. "
            f"Of the {dec['n']} decidable held-out claims (computed by the pipeline, the published value not "
            f"proven wrong by an erratum), {dec['pass']} pass; set aside: {len(dec['no_data'])} without data, "
            f"{len(dec['erratum'])} disputed by an erratum.")
    why = [f"{len(dec['causes'][k])} {CAUSE_LABELS[k]}" for k in ("model form", "input", "no band", "controller")
           if dec["causes"][k]]
    if dec["fail"] and why:
        text += f" The {dec['fail']} decidable fail{'s' if dec['fail'] != 1 else ''}: " + ", ".join(why) + "."
    heads = [str(f["headline"]) for f in fits if f.get("headline")]
    if heads:   # issue 28 item 7: a failed identification is named beside the counts
        text += " " + " ".join(heads)
    return {"headline": head, "decidable": dec, "structural_set_aside": n_struct, "structural": int(len(structural)),
            "roles": roles, "missed_calibrations": missed, "fits": fits, "flagged_fits": flags, "text": text}


#: the causes of a counted claim that does not pass, in the order one is assigned (issue 28: the one
#: place a label is computed; the headline, the verdict table, the uncertainty section, the claims
#: table and the ablation all read :func:`label`): (key, label, what it means)
CAUSES = (
    ("no data", "no data to compare",
     "not reproducible: the paper or the pipeline gives no value to compare (the note says which)"),
    ("erratum", "disputed by an erratum",
     "an erratum of the paper proves the printed value wrong (the errata table's 'disputes' column)"),
    ("controller", "unknown controller or setting",
     "depends on a controller, switching method or setting that the paper does not publish"),
    ("input", "within the input uncertainty",
     "a miss whose published value lies inside the 95 % band of the declared input uncertainty"),
    ("model form", "model form",
     "a miss whose 95 % band of the input uncertainty excludes the published value: a limit of the model"),
    ("no band", "a miss that cannot be banded",
     "the propagation gives this claim no band, so input uncertainty and model form cannot be told apart"),
)
CAUSE_LABELS = {k: lab for k, lab, _ in CAUSES}
_CONTROLLER = re.compile(r"controller|switching method|commutation|not published", re.I)
_COUNTED_ONCE = re.compile(r"counted once, by (V\d{3}-[A-Z0-9-]+|D\d{3}-[A-Z0-9-]+)")


@dataclass(frozen=True)
class Label:
    """The one verdict of a claim row (issue 28).

    status: the status class (:data:`STATUSES`); counted: the headline counts the row
    (:func:`counted`); decidable: counted, computed (pass or fail) and disputed by no erratum;
    cause: for a counted row that does not pass, one key of :data:`CAUSES` ('' otherwise);
    errata: the erratum ids that dispute the claim (the errata table's data); text: the label
    the report prints."""
    status: str
    counted: bool
    decidable: bool
    cause: str
    errata: tuple
    text: str


def cause_text(note) -> str:
    """The analysed cause of a note (its ``cause:`` part), '' when none."""
    note = _text(note)
    return note.split("cause: ", 1)[1].strip() if "cause: " in note else ""


def in_band(x):
    """True / False / None (no band) from an ``in_band95`` cell."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return None
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    t = str(x).strip().lower()
    return True if t == "true" else False if t == "false" else None


def _get(row, key, default=""):
    try:
        v = row.get(key, default)
    except AttributeError:
        v = row[key] if key in row else default
    return default if v is None or (isinstance(v, float) and math.isnan(v)) else v


def label(row) -> Label:
    """The label of one validation row (a mapping or a pandas row with the validation columns;
    ``disputed_by``, ``in_band95`` and ``variant`` optional).

    A counted row (role validation, kind quantitative or qualitative, default variant) that does not
    pass gets exactly one cause, the first that applies: ``no data`` (not reproducible), ``erratum``
    (``disputed_by`` names an erratum), ``controller`` (the analysed cause is a controller, switching
    method or setting the paper does not publish), ``input`` (the published value inside the 95 %
    band), ``model form`` (outside it), ``no band`` (no band computed). Every other row is shown
    with its status and the reason it is not counted."""
    status = status_class(_text(_get(row, "status")))
    role, kind = _text(_get(row, "role")), _text(_get(row, "kind"))
    variant = _text(_get(row, "variant", "default")) or "default"
    errs = tuple(sorted({e for e in re.split(r"[\s,;]+", _text(_get(row, "disputed_by"))) if e}))
    is_counted = role == COUNTED_ROLE and kind in COUNTED_KINDS and variant == "default"
    if not is_counted:
        once = _COUNTED_ONCE.search(_text(_get(row, "note")))
        if kind == "structural" and once:
            text = f"location counted once, by its -V row ({once.group(1)})"
        elif kind == "structural":
            text = "structural: shown, not counted"
        elif role == COUNTED_ROLE:
            text = status
        else:
            text = f"{status} ({role}, not counted)"
        return Label(status, False, False, "", errs, text)
    if status == "pass" and not errs:
        return Label(status, True, True, "", errs, "pass")
    if status == "not reproducible":
        cause = "no data"
    elif errs:
        cause = "erratum"
    elif _CONTROLLER.search(cause_text(_get(row, "note"))):
        cause = "controller"
    else:
        b = in_band(_get(row, "in_band95", None))
        cause = "input" if b is True else "model form" if b is False else "no band"
    decid = status in ("pass", "fail") and not errs
    text = f"{status}: {CAUSE_LABELS[cause]}" + (f" ({', '.join(errs)})" if errs else "")
    return Label(status, True, decid, cause, errs, text)


def labels(validation: pd.DataFrame) -> pd.DataFrame:
    """:func:`label` of every row: columns claim_id, status, counted, decidable, cause, errata (ids
    joined by a space), label; same index as ``validation``."""
    rows = [label(r) for _, r in validation.iterrows()]
    return pd.DataFrame({"claim_id": validation["claim_id"].astype(str).values,
                         "status": [r.status for r in rows], "counted": [r.counted for r in rows],
                         "decidable": [r.decidable for r in rows], "cause": [r.cause for r in rows],
                         "errata": [" ".join(r.errata) for r in rows], "label": [r.text for r in rows]},
                        index=validation.index)


def decidable(validation: pd.DataFrame) -> dict:
    """The decidable part of the headline (issue 18, from :func:`label` since issue 28): of the
    :func:`counted` rows, those the pipeline computes (status pass or fail, not ``not reproducible``)
    and whose published value no erratum disputes (the errata table's ``disputes`` column, carried in
    the row's ``disputed_by``; an erratum that only bears on the claim, e.g. the sweep grid's, leaves
    it decidable).

    Returns {"n", "pass", "fail", "no_data": [claim ids not reproducible], "erratum": [(claim id,
    erratum ids)], "causes": {cause key: [claim ids]} (every counted row that does not pass)};
    n + len(no_data) + len(erratum) = the counted rows.
    """
    cnt = counted(validation)
    out = {"n": 0, "pass": 0, "fail": 0, "no_data": [], "erratum": [], "causes": {k: [] for k, _, _ in CAUSES}}
    for _, r in cnt.sort_values("claim_id").iterrows():
        lab = label(r)
        if lab.cause:
            out["causes"][lab.cause].append(str(r["claim_id"]))
        if lab.status == "not reproducible":
            out["no_data"].append(str(r["claim_id"]))
        elif lab.errata:
            out["erratum"].append((str(r["claim_id"]), list(lab.errata)))
        else:
            out["n"] += 1
            out[lab.status] += 1
    return out


#: columns the uncertainty stage adds to validation.csv (empty where the propagation has no band)
UNCERTAINTY_COLUMNS = ("q025", "q50", "q975", "in_band95")


def add_uncertainty_bands(table: pd.DataFrame, claim_ids: Iterable[str], quantiles) -> pd.DataFrame:
    """validation table + q025, q50, q975 (2.5/50/97.5 % quantiles of the reproduced value over the
    uncertainty samples) and in_band95 (the published value inside [q025, q975]: True/False), for the
    claims in ``claim_ids`` (quantiles: (n, 3) in that order, NaN rows = no band); other rows empty.
    A claim without a finite band gets empty cells, never a verdict."""
    out = table.copy()
    q = {str(c): row for c, row in zip(claim_ids, np.asarray(quantiles, dtype=float).reshape(-1, 3))}
    cols = {c: [] for c in UNCERTAINTY_COLUMNS}
    for cid, pub in zip(out["claim_id"].astype(str), out["published"]):
        row = q.get(cid)
        if row is None or not np.all(np.isfinite(row)):
            for c in UNCERTAINTY_COLUMNS:
                cols[c].append(None)
            continue
        cols["q025"].append(float(row[0]))
        cols["q50"].append(float(row[1]))
        cols["q975"].append(float(row[2]))
        try:
            p = float(pub)
        except (TypeError, ValueError):
            p = float("nan")
        cols["in_band95"].append(bool(row[0] <= p <= row[2]) if np.isfinite(p) else None)
    for c in UNCERTAINTY_COLUMNS:
        out[c] = pd.Series(cols[c], index=out.index, dtype=object)
    return out
