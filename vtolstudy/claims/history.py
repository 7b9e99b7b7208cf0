"""Run history: snapshots of completed runs and the comparison of two of them (pure; no files).

A *snapshot* records what one completed run saw and produced: the resolved config (the exact
values the rules received), its sha256, the git commit, the validation table, the headline
numbers (:func:`vtolstudy.claims.verdict.summary` per vehicle) and one record per artifact
(``{path: {"rule", "sha256", "config_sha256", "values_sha256"}}``, the sha256 of the file, the
``config_sha256`` attribute the rule wrote into it and, optionally, a sha256 of the content
without the provenance attributes (commit, package versions)).  The workflow (rule ``snapshot``) stores
snapshots as folders ``results/history/<sequence>_<config sha256[:12]>/``; this module only
builds and compares their contents:

* :func:`snapshot_id`, :func:`parse_id`, :func:`resolve_id`: names of snapshots (a four-digit
  sequence number, never a timestamp) and the ids a user may type (folder name or sequence
  number, ``latest``, ``previous``);
* :func:`needs_snapshot`: a new snapshot only when the config or the results changed;
* :func:`rules_rerun`: the rules whose output (sha256) or config slice (``config_sha256``
  attribute) changed between two snapshots: deterministic, from the records alone;
* :func:`config_changes`, :func:`status_flips`, :func:`value_changes`,
  :func:`headline_changes`, and :func:`compare` (all of them, as a :class:`Comparison` of
  DataFrames).

Nothing here reads a clock: the order of snapshots is their sequence number.
"""
from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import pandas as pd

from .outputs import (OUTPUT_COLUMNS, OUTPUT_ELEMENTS, VALUE_RTOL, largest_per_rule,  # noqa: F401 (re-exported)
                      output_changes, output_summary)
from .provenance import config_hash
from .verdict import summary

#: a snapshot folder name: 4+ digit sequence, underscore, 12 hex digits of the config sha256
ID_PATTERN = re.compile(r"^(\d{4,})_([0-9a-f]{12})$")
#: columns of the comparison tables, in order
CONFIG_COLUMNS = ("key", "old", "new", "unit")
RULE_COLUMNS = ("rule", "outputs", "why")
FLIP_COLUMNS = ("claim_id", "vehicle", "role", "quantity", "condition", "unit", "published", "tolerance",
                "old_status", "new_status", "old_value", "new_value", "claims_edit")
MOVE_COLUMNS = ("claim_id", "vehicle", "role", "quantity", "condition", "unit", "published", "tolerance",
                "old_value", "new_value", "change", "rel_change", "old_status", "new_status")
HEADLINE_COLUMNS = ("vehicle", "role", "count", "old", "new")
ABSENT = "(absent)"


# ----------------------------------------------------------------- names
def snapshot_id(sequence: int, config_sha256: str) -> str:
    """``(3, "ab12...")`` -> ``"0003_ab12cd34ef56"`` (the folder name of a snapshot)."""
    if sequence < 1:
        raise ValueError(f"snapshot sequence must be >= 1, got {sequence}")
    if not re.fullmatch(r"[0-9a-f]{12,}", str(config_sha256)):
        raise ValueError(f"config sha256 must be hex digits, got {config_sha256!r}")
    return f"{int(sequence):04d}_{config_sha256[:12]}"


def parse_id(name: str) -> tuple[int, str] | None:
    """``"0003_ab12cd34ef56"`` -> ``(3, "ab12cd34ef56")``; None when ``name`` is not a snapshot id."""
    m = ID_PATTERN.match(str(name))
    return (int(m.group(1)), m.group(2)) if m else None


def sorted_ids(names: Iterable[str]) -> list[str]:
    """The snapshot ids among ``names`` (other names ignored), oldest (lowest sequence) first."""
    ids = [n for n in names if parse_id(n) is not None]
    return sorted(ids, key=lambda n: (parse_id(n)[0], n))


def next_sequence(ids: Iterable[str]) -> int:
    """Sequence number of the next snapshot: one more than the highest (1 when none)."""
    seqs = [parse_id(n)[0] for n in ids if parse_id(n) is not None]
    return max(seqs, default=0) + 1


def resolve_id(ids: Iterable[str], token: str) -> str:
    """The snapshot id a user means by ``token``: a folder name, a sequence number (``3`` or
    ``0003``), ``latest`` or ``previous``.  Raises ValueError naming the token and the ids."""
    ids = sorted_ids(ids)
    tok = str(token).strip()
    if tok in ids:
        return tok
    if tok in ("latest", "previous"):
        need = 1 if tok == "latest" else 2
        if len(ids) < need:
            raise ValueError(f"snapshot '{tok}' does not exist: {len(ids)} snapshot(s) recorded")
        return ids[-need]
    if tok.isdigit():
        hits = [i for i in ids if parse_id(i)[0] == int(tok)]
        if len(hits) == 1:
            return hits[0]
    allowed = ", ".join(ids) if ids else "none recorded yet"
    raise ValueError(f"no snapshot '{tok}'; use a folder name or sequence number ({allowed}), "
                     f"'latest', 'previous' or 'current'")


# ----------------------------------------------------------------- snapshots
@dataclass(frozen=True)
class Snapshot:
    """What one run saw and produced (see the module docstring).

    id : folder name (``"0003_ab12cd34ef56"``) or a label such as ``"current"``.
    config : the resolved config (JSON-like).  validation : results/validation.csv.
    summary : ``{vehicle: verdict.summary(rows of that vehicle)}``.
    artifacts : ``{path: {"rule": str, "sha256": str, "config_sha256": str[, "values_sha256": str]}}``.
    outputs : ``{path: {"rule": str, "values": {name: [value, unit]}}}``, see :func:`output_summary`.
    """
    id: str
    config: Mapping
    validation: pd.DataFrame
    summary: Mapping = field(default_factory=dict)
    artifacts: Mapping = field(default_factory=dict)
    commit: str = "unknown"
    config_sha256: str = ""
    #: ``{artifact path: {"rule": str, "values": {output: [value, unit]}}}`` (:func:`output_summary`):
    #: what every stage computed, claims or not (issue 30); empty for a snapshot recorded before
    outputs: Mapping = field(default_factory=dict)

    def __post_init__(self):
        if not self.config_sha256:
            object.__setattr__(self, "config_sha256", config_hash(self.config))


def validation_digest(validation: pd.DataFrame) -> str:
    """sha256 of the validation table's content (rows in table order, numbers to 10 significant digits)."""
    return config_hash(json.loads(validation.to_json(orient="split", double_precision=10, index=False)))


def needs_snapshot(previous: Mapping | None, config_sha256: str, validation_sha256: str,
                   artifacts: Mapping[str, Mapping]) -> bool:
    """True when a run differs from the ``previous`` snapshot's record (None: first run) in its
    config sha256, its validation table or any artifact's sha256; the commit alone does not count."""
    if previous is None:
        return True
    if previous.get("config_sha256") != config_sha256 or previous.get("validation_sha256") != validation_sha256:
        return True
    old = {p: r.get("sha256") for p, r in (previous.get("artifacts") or {}).items()}
    return old != {p: r.get("sha256") for p, r in artifacts.items()}


def rules_rerun(old: Mapping[str, Mapping] | None, new: Mapping[str, Mapping]) -> pd.DataFrame:
    """Rules that ran again between two artifact records, with the outputs that tell and why.

    A rule reran when one of its outputs is new, its sha256 changed ("output changed"; when the
    records hold a ``values_sha256`` of the content without provenance attributes and it is
    unchanged: "reran, same values ...") or the ``config_sha256`` it recorded changed ("config
    slice changed").  ``old`` None (first run): every rule.  A rule that ran again and wrote
    byte-identical outputs under the same config slice leaves no trace in the records and is not
    listed.  Columns ``RULE_COLUMNS``; rows in rule order.
    """
    reasons: dict[str, dict[str, set]] = {}
    old = old or {}
    for path in sorted(new):
        rec = new[path]
        rule = str(rec.get("rule") or "?")
        prev = old.get(path)
        if prev is None:
            why = "new output"
        elif prev.get("config_sha256") != rec.get("config_sha256") and rec.get("config_sha256"):
            why = "config slice changed"
        elif prev.get("sha256") != rec.get("sha256"):
            same = prev.get("values_sha256") and prev.get("values_sha256") == rec.get("values_sha256")
            why = "reran, same values (commit or package versions differ)" if same else "output changed"
        else:
            continue
        d = reasons.setdefault(rule, {"outputs": set(), "why": set()})
        d["outputs"].add(path)
        d["why"].add(why)
    rows = [{"rule": r, "outputs": " ".join(sorted(d["outputs"])), "why": "; ".join(sorted(d["why"]))}
            for r, d in sorted(reasons.items())]
    return pd.DataFrame(rows, columns=list(RULE_COLUMNS))


# ----------------------------------------------------------------- config
def _is_tagged(node) -> bool:
    return isinstance(node, Mapping) and "value" in node


def _scalar(x):
    """A leaf as a comparable, printable value (lists and mappings as canonical JSON)."""
    if isinstance(x, (list, tuple, Mapping)):
        return json.dumps(x, sort_keys=True, separators=(", ", ": "), default=str)
    return x


def flatten_config(config: Mapping, prefix: str = "") -> dict[str, tuple]:
    """``{dotted key: (value, unit)}`` of every leaf of a config.

    A tagged parameter ``{value, unit, source, ...}`` is one key (the value, with its unit); its
    other fields are keys ``<key>.source``, ``<key>.note``...  A list of mappings is indexed
    (``eta_fan[0]``); any other list is one value (JSON text).  Unit ``""`` when not tagged.
    """
    out: dict[str, tuple] = {}

    def walk(node, key):
        if _is_tagged(node):
            unit = str(node.get("unit", ""))
            out[key] = (_scalar(node["value"]), unit)
            for k in sorted(node):
                if k not in ("value", "unit"):
                    walk(node[k], f"{key}.{k}")
        elif isinstance(node, Mapping):
            if not node and key:
                out[key] = ("{}", "")
            for k in sorted(node, key=str):
                walk(node[k], f"{key}.{k}" if key else str(k))
        elif isinstance(node, (list, tuple)) and node and all(isinstance(x, Mapping) for x in node):
            for i, x in enumerate(node):
                walk(x, f"{key}[{i}]")
        else:
            out[key] = (_scalar(node), "")

    walk(config, prefix)
    return out


def _same(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b or a == b and type(a) is type(b)
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b))
    return a == b


def config_changes(old: Mapping | None, new: Mapping) -> pd.DataFrame:
    """Config keys whose value differs (added and removed keys too: ``"(absent)"``), sorted by key.

    Columns ``CONFIG_COLUMNS``: dotted key, old value, new value, unit (of the tagged
    parameter; the new one, else the old one; ``""`` for untagged keys).
    """
    a = flatten_config(old or {})
    b = flatten_config(new)
    rows = []
    for key in sorted(set(a) | set(b)):
        va, ua = a.get(key, (ABSENT, ""))
        vb, ub = b.get(key, (ABSENT, ""))
        if key in a and key in b and _same(va, vb) and ua == ub:
            continue
        unit = ub or ua
        if ua and ub and ua != ub:
            unit = f"{ua} -> {ub}"
        rows.append({"key": key, "old": va, "new": vb, "unit": unit})
    return pd.DataFrame(rows, columns=list(CONFIG_COLUMNS))


# ----------------------------------------------------------------- claims
def _keys(old: pd.DataFrame, new: pd.DataFrame) -> list[str]:
    """Row identity: claim_id, plus variant when both tables have one."""
    return ["claim_id"] + (["variant"] if "variant" in old.columns and "variant" in new.columns else [])


def _paired(old: pd.DataFrame, new: pd.DataFrame) -> pd.DataFrame:
    keys = _keys(old, new)
    info = [c for c in ("vehicle", "role", "quantity", "condition", "unit", "published", "tolerance")
            if c in new.columns]
    prior = [c for c in ("published", "tolerance") if c in old.columns]   # issue 31: a claims-table edit
    a = old[keys + prior + ["reproduced", "status"]].rename(
        columns={"reproduced": "old_value", "status": "old_status", **{c: f"old_{c}" for c in prior}})
    b = new[keys + info + ["reproduced", "status"]].rename(columns={"reproduced": "new_value",
                                                                    "status": "new_status"})
    for df in (a, b):
        df["claim_id"] = df["claim_id"].astype(str)
    m = b.merge(a, on=keys, how="outer", sort=False)
    m["old_status"] = m["old_status"].fillna(ABSENT)
    m["new_status"] = m["new_status"].fillna(ABSENT)
    for c in ("old_value", "new_value", "published", "tolerance", "old_published", "old_tolerance"):
        if c in m:
            m[c] = pd.to_numeric(m[c], errors="coerce")
    for c in ("vehicle", "role", "quantity", "condition", "unit"):
        if c not in m:
            m[c] = ""
        m[c] = m[c].fillna("")
    return m.sort_values(keys, kind="stable").reset_index(drop=True)


def _claims_edit(r: Mapping) -> str:
    """'claims table: tolerance 0.1 -> 0.5' when the claim's published value or tolerance differs
    between the two tables (a flip caused by editing the claims table, not by the model), else ''."""
    parts = []
    for c in ("published", "tolerance"):
        a, b = r.get(f"old_{c}"), r.get(c)
        if a is not None and b is not None and a == a and b == b and not _same(a, b):
            parts.append(f"{c} {a:g} -> {b:g}")
    return f"claims table: {', '.join(parts)}" if parts else ""


def status_flips(old: pd.DataFrame, new: pd.DataFrame) -> pd.DataFrame:
    """Claims whose status differs between two validation tables (a claim present in only one
    has status ``"(absent)"`` in the other), with both values; columns ``FLIP_COLUMNS`` (plus
    ``variant`` when the tables have it), sorted by claim id. ``claims_edit`` names a change of the
    claim's published value or tolerance in the claims table (issue 31), '' for a flip of the model's."""
    m = _paired(old, new)
    m = m[m["old_status"] != m["new_status"]].copy()
    m["claims_edit"] = [_claims_edit(r) for r in m.to_dict("records")]
    cols = list(FLIP_COLUMNS) + [c for c in ("variant",) if c in m.columns]
    return m.reindex(columns=cols).reset_index(drop=True)


def value_changes(old: pd.DataFrame, new: pd.DataFrame, rtol: float = VALUE_RTOL) -> pd.DataFrame:
    """Claims whose reproduced value moved (both finite, |change| > rtol * max(|old|, |new|)),
    largest relative change first (ties by claim id).

    ``change`` = new - old (claim unit); ``rel_change`` = change / |old| (inf when old is 0).
    Columns ``MOVE_COLUMNS`` (plus ``variant`` when present).  Values that appeared or vanished
    show up in :func:`status_flips` (not reproducible <-> a value) instead.
    """
    m = _paired(old, new)
    both = m["old_value"].notna() & m["new_value"].notna()
    m = m[both].copy()
    m["change"] = m["new_value"] - m["old_value"]
    scale = m[["old_value", "new_value"]].abs().max(axis=1)
    m = m[m["change"].abs() > rtol * scale].copy()
    m["rel_change"] = [c / abs(o) if o != 0 else math.copysign(math.inf, c)
                       for c, o in zip(m["change"], m["old_value"])]
    m["_size"] = m["rel_change"].abs()
    m = m.sort_values(["_size", "claim_id"], ascending=[False, True], kind="stable")
    cols = list(MOVE_COLUMNS) + [c for c in ("variant",) if c in m.columns]
    return m.reindex(columns=cols).reset_index(drop=True)


BAND_COLUMNS = ("claim_id", "vehicle", "quantity", "unit", "published", "old_q025", "old_q975",
                "new_q025", "new_q975")


def band_changes(old: pd.DataFrame, new: pd.DataFrame, rtol: float = VALUE_RTOL) -> pd.DataFrame:
    """Claims whose uncertainty band (q025, q975: 95 % of the propagated samples, issue 11) moved or
    appeared/vanished (issue 22: the uncertainty stage's reruns are part of the history); claim order.
    Columns ``BAND_COLUMNS``; empty when neither table has bands."""
    cols = ("q025", "q975")
    if not all(c in old.columns for c in cols) and not all(c in new.columns for c in cols):
        return pd.DataFrame(columns=list(BAND_COLUMNS))
    key = ["claim_id"] + (["variant"] if "variant" in old.columns and "variant" in new.columns else [])

    def part(df, tag):
        d = df.reindex(columns=[*key, "vehicle", "quantity", "unit", "value", *cols]).copy()
        for c in cols:
            d[c] = pd.to_numeric(d[c], errors="coerce")
        return d.rename(columns={c: f"{tag}_{c}" for c in cols})

    m = part(old, "old").merge(part(new, "new")[[*key, "new_q025", "new_q975"]], on=key, how="outer")
    rows = []
    for r in m.sort_values(key, kind="stable").itertuples(index=False):
        a, b = (r.old_q025, r.old_q975), (r.new_q025, r.new_q975)
        fa, fb = all(map(math.isfinite, a)), all(map(math.isfinite, b))
        if not fa and not fb:
            continue
        if fa and fb and all(abs(x - y) <= rtol * max(abs(x), abs(y)) for x, y in zip(a, b)):
            continue
        rows.append({"claim_id": r.claim_id, "vehicle": r.vehicle, "quantity": r.quantity, "unit": r.unit,
                     "published": r.value, "old_q025": a[0], "old_q975": a[1], "new_q025": b[0], "new_q975": b[1]})
    return pd.DataFrame(rows, columns=list(BAND_COLUMNS))


def _flat_counts(summary: Mapping, prefix: tuple = ()) -> dict[tuple, float]:
    out = {}
    for k in sorted(summary, key=str):
        v = summary[k]
        if isinstance(v, Mapping):
            out.update(_flat_counts(v, prefix + (str(k),)))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            out[prefix + (str(k),)] = v
    return out


def headline_changes(old: Mapping | None, new: Mapping) -> pd.DataFrame:
    """Headline counts (``{vehicle: summary}``) that differ, columns ``HEADLINE_COLUMNS``:
    vehicle, role (the path of mappings between vehicle and count, joined by '/', e.g.
    ``headline`` or ``roles/validation``), count (a status or ``n``), old, new.  Only numbers
    are compared (texts and lists of the summary are not counts)."""
    a = _flat_counts(old or {})
    b = _flat_counts(new)
    rows = []
    for key in sorted(set(a) | set(b)):
        va, vb = a.get(key), b.get(key)
        if va == vb:
            continue
        rows.append({"vehicle": key[0], "role": "/".join(key[1:-1]), "count": key[-1],
                     "old": ABSENT if va is None else va, "new": ABSENT if vb is None else vb})
    return pd.DataFrame(rows, columns=list(HEADLINE_COLUMNS))


# ----------------------------------------------------------------- comparison
@dataclass(frozen=True)
class Comparison:
    """Everything that changed from snapshot ``old`` to ``new`` (``old`` None: first run).

    config, rules, flips, moves, headline : DataFrames (``CONFIG_COLUMNS``, ``RULE_COLUMNS``,
    ``FLIP_COLUMNS``, ``MOVE_COLUMNS`` (all moved values, largest first), ``HEADLINE_COLUMNS``).
    """
    old_id: str | None
    new_id: str
    old_commit: str | None
    new_commit: str
    config: pd.DataFrame
    rules: pd.DataFrame
    flips: pd.DataFrame
    moves: pd.DataFrame
    headline: pd.DataFrame
    bands: pd.DataFrame | None = None     # uncertainty bands that moved (band_changes)
    outputs: pd.DataFrame | None = None   # every stage's outputs that moved (output_changes; issue 30)

    @property
    def first_run(self) -> bool:
        return self.old_id is None

    @property
    def unchanged(self) -> bool:
        return not self.first_run and all(t is None or t.empty for t in (self.config, self.rules, self.flips,
                                                                         self.moves, self.headline, self.bands,
                                                                         self.outputs))

    def tables(self) -> dict[str, pd.DataFrame]:
        """``{name: table}`` in display order (the CSV file stems of the compare command)."""
        out = {"config": self.config, "rules": self.rules, "headline": self.headline, "flips": self.flips,
               "moves": self.moves}
        if self.bands is not None:
            out["bands"] = self.bands
        if self.outputs is not None:
            out["outputs"] = self.outputs
        return out


def compare(old: Snapshot | None, new: Snapshot) -> Comparison:
    """Compare two snapshots (``old`` None: everything is new, ``first_run`` is True)."""
    if old is None:
        empty = new.validation.iloc[0:0]
        return Comparison(None, new.id, None, new.commit, pd.DataFrame(columns=list(CONFIG_COLUMNS)),
                          pd.DataFrame(columns=list(RULE_COLUMNS)), status_flips(empty, empty),
                          value_changes(empty, empty), pd.DataFrame(columns=list(HEADLINE_COLUMNS)),
                          pd.DataFrame(columns=list(BAND_COLUMNS)), pd.DataFrame(columns=list(OUTPUT_COLUMNS)))
    return Comparison(old.id, new.id, old.commit, new.commit,
                      config_changes(old.config, new.config),
                      rules_rerun(old.artifacts, new.artifacts) if old.artifacts and new.artifacts
                      else pd.DataFrame(columns=list(RULE_COLUMNS)),
                      status_flips(old.validation, new.validation),
                      value_changes(old.validation, new.validation),
                      headline_changes(old.summary, new.summary),
                      band_changes(old.validation, new.validation),
                      output_changes(old.outputs, new.outputs))


def summaries(validation: pd.DataFrame) -> dict:
    """Headline numbers ``{vehicle: verdict.summary(rows of that vehicle)}``, vehicles in order
    of first appearance (``""`` when the table has no vehicle column)."""
    if "vehicle" not in validation.columns:
        return {"": summary(validation)}
    veh = validation["vehicle"].fillna("").astype(str)
    return {v: summary(validation[veh == v]) for v in dict.fromkeys(veh)}
