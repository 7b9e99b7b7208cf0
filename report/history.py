"""Run history on disk and the report section "Since the previous run".

Reads the snapshot folders that rule ``snapshot`` writes (``results/history/<id>/``, see
:mod:`vtolstudy.claims.history`), builds a snapshot of the current ``results/`` for the
compare command, and turns a :class:`~vtolstudy.claims.history.Comparison` into the context of
``templates/_history.html.j2``.  The comparison itself is pure and lives in the library.

Snapshot folder layout (all JSON with sorted keys, so two equal runs write equal files)::

    meta.json        id, sequence, previous, commit, config_sha256, validation_sha256, rules_rerun
    config.json      the resolved config the rules received
    summary.json     {vehicle: verdict.summary(rows)} (the headline numbers)
    artifacts.json   {path: {rule, sha256, config_sha256, values_sha256}}
    validation.csv   a copy of results/validation.csv
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path

import pandas as pd

from vtolstudy.claims import history as H

POINTER = "latest.json"
#: every stage's outputs as numbers (issue 30; optional: snapshots recorded before have none)
OUTPUTS = "outputs.json"
#: rows of the "largest moves" table in the report (the CSV of the compare command has all)
TOP_MOVES = 12
#: global attributes that say how and when a file was written, not what it holds
PROVENANCE_ONLY = ("git_commit", "package_versions", "history")
#: rule that writes each non-netCDF artifact
OTHER_RULES = {"validation.csv": "validate", "data_check.json": "check_data"}
_RULE_RE = re.compile(r"rule '([^']+)'")


# ----------------------------------------------------------------- reading
def read_validation(path) -> pd.DataFrame:
    """results/validation.csv as the report reads it (text columns never NaN)."""
    df = pd.read_csv(path, dtype={"claim_id": str}, keep_default_na=False, na_values=[""])
    for c in ("quantity", "condition", "unit", "note", "location", "paper", "stage", "vehicle", "variant"):
        if c in df:
            df[c] = df[c].astype(object).where(df[c].notna(), "")
    return df


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def values_sha256(path: str | Path) -> str:
    """sha256 of a netCDF file's content without :data:`PROVENANCE_ONLY` attributes: every
    variable (name, dtype, shape, values, attributes) and the other global attributes, sorted."""
    import numpy as np
    import xarray as xr

    h = hashlib.sha256()
    with xr.open_dataset(path, engine="netcdf4", decode_cf=False) as ds:
        attrs = {k: v for k, v in ds.attrs.items() if k not in PROVENANCE_ONLY}
        h.update(json.dumps(attrs, sort_keys=True, default=str).encode())
        for name in sorted(map(str, ds.variables)):
            var = ds[name]
            arr = np.asarray(var.values)
            head = [name, str(arr.dtype), list(arr.shape), list(var.dims), dict(sorted(var.attrs.items()))]
            h.update(json.dumps(head, sort_keys=True, default=str).encode())
            h.update("\x1f".join(map(str, arr.ravel())).encode() if arr.dtype.kind in "OSU"
                     else np.ascontiguousarray(arr).tobytes())
    return h.hexdigest()


def artifact_records(paths: Iterable[str | Path], root: str | Path = ".") -> dict:
    """``{path relative to root: {rule, sha256, config_sha256[, values_sha256]}}`` of every existing file.

    For netCDF files the rule comes from the ``source`` attribute (``vtolstudy rule 'trim'``),
    ``config_sha256`` is the attribute the rule wrote and ``values_sha256`` is
    :func:`values_sha256`; other files: rule from :data:`OTHER_RULES`, no config slice.
    """
    import netCDF4

    root = Path(os.path.abspath(root))
    out = {}
    for p in sorted(Path(x) for x in paths):
        full = Path(os.path.abspath(p if p.is_absolute() else root / p))
        if not full.is_file():
            continue
        rel = full.relative_to(root).as_posix() if full.is_relative_to(root) else full.as_posix()
        rule = OTHER_RULES.get(full.name, full.stem)
        rec = {"rule": f"variant_{rule}" if "variants" in Path(rel).parts[:-1] else rule, "sha256": _sha256(full),
               "config_sha256": ""}
        try:   # the producer's own record names its rule (issue 22 sidecars; the single chain has no variant_*)
            recorded = json.loads(Path(f"{full}.sha256").read_text(encoding="utf-8")).get("rule")
            if isinstance(recorded, str) and recorded not in ("", "?"):
                rec["rule"] = recorded
        except (OSError, ValueError, AttributeError):
            pass
        if full.suffix == ".nc":
            with netCDF4.Dataset(full) as nc:
                attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
            m = _RULE_RE.search(str(attrs.get("source", "")))
            rec["rule"] = m.group(1) if m else full.stem
            rec["config_sha256"] = str(attrs.get("config_sha256", ""))
            rec["values_sha256"] = values_sha256(full)
        out[rel] = rec
    return out


def output_records(records: Mapping[str, Mapping], root: str | Path = ".") -> dict:
    """``{path: {rule, values}}`` of every netCDF artifact of ``records`` (:func:`artifact_records`):
    :func:`vtolstudy.claims.history.output_summary` of its content (issue 30: the comparison covers every
    stage's outputs, the beyond-the-paper stages too, not only the claims)."""
    import xarray as xr

    out = {}
    for rel, rec in sorted(records.items()):
        if not rel.endswith(".nc"):
            continue
        full = Path(rel) if Path(rel).is_absolute() else Path(root) / rel
        with xr.open_dataset(full, engine="netcdf4") as ds:
            out[rel] = {"rule": rec.get("rule", "?"), "values": H.output_summary(ds)}
    return out


def history_ids(folder: str | Path) -> list[str]:
    """Snapshot ids present in ``folder`` (oldest first); [] when the folder does not exist."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    return H.sorted_ids(p.name for p in folder.iterdir() if p.is_dir() and (p / "meta.json").is_file())


def read_meta(folder: str | Path) -> dict:
    return json.loads((Path(folder) / "meta.json").read_text())


def read_snapshot(folder: str | Path) -> H.Snapshot:
    """One snapshot folder as a :class:`~vtolstudy.claims.history.Snapshot`."""
    folder = Path(folder)
    try:
        meta = read_meta(folder)
        return H.Snapshot(
            id=meta["id"], config=json.loads((folder / "config.json").read_text()),
            validation=read_validation(folder / "validation.csv"),
            summary=json.loads((folder / "summary.json").read_text()),
            artifacts=json.loads((folder / "artifacts.json").read_text()),
            outputs=json.loads((folder / OUTPUTS).read_text()) if (folder / OUTPUTS).is_file() else {},
            commit=meta.get("commit", "unknown"), config_sha256=meta["config_sha256"])
    except (OSError, KeyError, json.JSONDecodeError) as e:
        raise ValueError(f"snapshot {folder} is unreadable ({type(e).__name__}: {e}); "
                         f"delete the folder or rerun to record a new one") from None


def current_snapshot(results: str | Path, config: Mapping, commit: str = "unknown",
                     paths: Iterable[str] | None = None) -> H.Snapshot:
    """A snapshot of ``results/`` as it is now (label ``current``) under ``config``.

    paths : the artifact paths to record (relative to the folder holding ``results``; usually
        those of the snapshot it is compared with); default every netCDF file and validation
        table under ``results`` except ``history/``.
    """
    results = Path(results)
    val = results / "validation.csv"
    if not val.is_file():
        raise ValueError(f"{val} does not exist: run the pipeline first")
    validation = read_validation(val)
    if paths is not None:
        files = sorted({results.parent / p for p in paths} | {val})
    else:
        files = sorted(p for p in [*results.rglob("*.nc"), *results.rglob("validation.csv"),
                                   *results.glob("data_check.json")]
                       if "history" not in p.relative_to(results).parts)
    records = artifact_records(files, root=results.parent)
    return H.Snapshot(id="current", config=dict(config), validation=validation,
                      summary=H.summaries(validation), artifacts=records,
                      outputs=output_records(records, root=results.parent), commit=commit)


def load_pair(pointer: str | Path) -> tuple[H.Snapshot | None, H.Snapshot]:
    """The snapshots named by ``results/history/latest.json``: (previous or None, latest)."""
    pointer = Path(pointer)
    ptr = json.loads(pointer.read_text())
    new = read_snapshot(pointer.parent / ptr["latest"])
    old = read_snapshot(pointer.parent / ptr["previous"]) if ptr.get("previous") else None
    return old, new


# ----------------------------------------------------------------- report section
def _fmt(x, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    if isinstance(x, bool):
        return str(x).lower()
    if isinstance(x, (int, float)):
        f = float(x)
        if math.isinf(f):
            return "∞" if f > 0 else "−∞"
        if f != 0 and (abs(f) >= 1e6 or abs(f) < 1e-4):
            return f"{f:.{digits - 1}e}"
        return f"{f:.{digits}g}"
    return str(x)


def _pct(x) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    if math.isinf(x):
        return "from 0"
    return f"{100 * x:+.3g} %"


TITLE = "Since the previous run"


def context(inputs: Mapping, validation=None, config=None) -> dict:
    """The report section (report/build.py SECTIONS): ``inputs`` = ``{"pointer":
    "results/history/latest.json", ...}`` from rule snapshot; no pointer: ``recorded`` False.
    Raises ValueError naming an unreadable snapshot."""
    pointer = (inputs or {}).get("pointer")
    if not pointer:
        return section_context(None)
    pair, note = load_pair_tolerant(pointer)        # a damaged pointer or snapshot: named, not raised
    out = section_context(pair) if pair is not None else {"title": TITLE, "recorded": False}
    if note:
        out["note"] = note
    return out


def section_context(pair: tuple[H.Snapshot | None, H.Snapshot] | None, top: int = TOP_MOVES) -> dict:
    """Context of ``_history.html.j2`` from ``(previous, latest)`` snapshots.

    ``None`` (no history supplied, e.g. a report built outside the pipeline): ``recorded`` False.
    """
    if pair is None:
        return {"title": TITLE, "recorded": False}
    old, new = pair
    c = H.compare(old, new)
    out = {"title": TITLE, "recorded": True, "first_run": c.first_run, "new_id": c.new_id, "old_id": c.old_id,
           "new_commit": c.new_commit, "old_commit": c.old_commit}
    if c.first_run:
        return out
    out["config"] = [{"key": r.key, "old": _fmt(r.old, 6), "new": _fmt(r.new, 6), "unit": r.unit}
                     for r in c.config.itertuples()]
    out["rules"] = [{"rule": r.rule, "why": r.why, "outputs": r.outputs.split()} for r in c.rules.itertuples()]
    out["flips"] = [{"claim_id": r.claim_id, "vehicle": r.vehicle, "role": r.role, "quantity": r.quantity,
                     "condition": r.condition, "unit": r.unit, "published": _fmt(r.published),
                     "tolerance": _fmt(r.tolerance), "old_status": r.old_status, "new_status": r.new_status,
                     "old_value": _fmt(r.old_value), "new_value": _fmt(r.new_value),
                     "claims_edit": str(getattr(r, "claims_edit", "") or "")}  # a flip made by editing the table
                    for r in c.flips.itertuples()]
    out["n_moves"] = int(len(c.moves))
    out["moves"] = [{"claim_id": r.claim_id, "quantity": r.quantity, "condition": r.condition, "unit": r.unit,
                     "published": _fmt(r.published), "old_value": _fmt(r.old_value),
                     "new_value": _fmt(r.new_value), "change": _fmt(r.change), "rel_change": _pct(r.rel_change),
                     "status": r.new_status if r.old_status == r.new_status else f"{r.old_status} → {r.new_status}"}
                    for r in c.moves.head(top).itertuples()]
    bands = c.bands if c.bands is not None else pd.DataFrame()
    out["bands"] = [{"claim_id": r.claim_id, "quantity": r.quantity, "unit": r.unit, "published": _fmt(r.published),
                     "old": f"{_fmt(r.old_q025)} .. {_fmt(r.old_q975)}" if math.isfinite(r.old_q025) else "(none)",
                     "new": f"{_fmt(r.new_q025)} .. {_fmt(r.new_q975)}" if math.isfinite(r.new_q025) else "(none)"}
                    for r in bands.head(top).itertuples()]
    head = c.headline[c.headline["role"] == "headline"] if (c.headline["role"] == "headline").any() else c.headline
    out["headline"] = [{"vehicle": r.vehicle, "role": r.role, "count": r.count, "old": _fmt(r.old),
                        "new": _fmt(r.new)} for r in head.itertuples()]
    outs = c.outputs if c.outputs is not None else pd.DataFrame(columns=list(H.OUTPUT_COLUMNS))
    out["n_outputs"] = int(len(outs))
    out["n_output_rules"] = int(outs["rule"].nunique()) if len(outs) else 0
    out["outputs"] = [_output_row(r) for r in H.largest_per_rule(outs).head(top).itertuples()]
    out["unchanged"] = c.unchanged
    out["box"] = change_box(c, out)
    return out


def _output_row(r) -> dict:
    return {"rule": r.rule, "artifact": r.artifact, "output": r.output, "unit": r.unit, "old": _fmt(r.old),
            "new": _fmt(r.new), "change": _fmt(r.change), "rel_change": _pct(r.rel_change)}


#: moves named in the page-1 box
BOX_MOVES = 3


def change_box(c: H.Comparison, section: Mapping) -> dict | None:
    """The box at the top of the report after an edit (issue 30): what was edited, how many claims
    flipped, the largest moves (claims first, then the stage outputs no claim covers), a link to the
    section.  None on a first run or when nothing differs from the previous run."""
    if c.first_run or c.unchanged:
        return None
    counted = c.flips[c.flips["role"].astype(str) == "validation"] if len(c.flips) else c.flips
    def unit(u):
        return f" {u}" if u and u not in ("1", "-") else ""

    claims = [f"{m['claim_id']} {m['old_value']} → {m['new_value']}{unit(m['unit'])} ({m['rel_change']})"
              for m in section.get("moves", [])[:BOX_MOVES]]
    covered = {"validate", "variant_validate", "variants_ablation"}
    stages = [f"{o['rule']}: {o['output']} {o['old']} → {o['new']}{unit(o['unit'])} ({o['rel_change']})"
              for o in section.get("outputs", []) if o["rule"] not in covered][:BOX_MOVES]
    edits = [f"{r['key']} {r['old']} → {r['new']}{(' ' + r['unit']) if r['unit'] else ''}"
             for r in section.get("config", []) if not r["key"].endswith((".note", ".ref", ".source"))]
    return {"edits": edits[:4], "n_edits": len(edits), "n_flips": int(len(c.flips)),
            "n_counted_flips": int(len(counted)), "n_moves": int(len(c.moves)),
            "n_rules": int(len(c.rules)), "claims": claims, "stages": stages,
            "n_output_rules": section.get("n_output_rules", 0),
            "old_id": c.old_id, "new_id": c.new_id, "anchor": "section-history"}


# ----------------------------------------------------------------- issue 22: history that heals
#: where a damaged pointer or snapshot folder is set aside (moved, never deleted)
DAMAGED = "damaged"
SNAPSHOT_FILES = ("meta.json", "config.json", "summary.json", "artifacts.json", "validation.csv")


def snapshot_fault(folder: str | Path) -> str | None:
    """Why a snapshot folder cannot be read (one line), or None when every file parses."""
    folder = Path(folder)
    for name in SNAPSHOT_FILES:
        p = folder / name
        if not p.is_file():
            return f"{p} is missing"
        if name.endswith(".json"):
            try:
                obj = json.loads(p.read_text(encoding="utf-8"))
            except (OSError, UnicodeDecodeError, ValueError) as e:
                return f"{p} is not valid JSON ({type(e).__name__})"
            if not isinstance(obj, dict):
                return f"{p} is not a JSON object"
            if name == "meta.json" and not {"id", "config_sha256"} <= set(obj):
                return f"{p} lacks id or config_sha256"
    return None


def pointer_fault(pointer: str | Path) -> str | None:
    """Why results/history/latest.json cannot be used (one line), or None."""
    pointer = Path(pointer)
    try:
        ptr = json.loads(pointer.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (OSError, UnicodeDecodeError, ValueError) as e:
        return f"{pointer} is not valid JSON ({type(e).__name__})"
    if not (isinstance(ptr, dict) and isinstance(ptr.get("latest"), str) and isinstance(ptr.get("ids"), list)
            and (ptr.get("previous") is None or isinstance(ptr.get("previous"), str))):
        return f"{pointer} is not of the form {{latest, previous, ids}}"
    for key in ("latest", "previous"):
        sid = ptr.get(key)
        if sid and not (pointer.parent / sid / "meta.json").is_file():
            return f"{pointer} names snapshot {sid}, whose folder is missing"
    return None


def set_aside(path: str | Path, folder: str | Path) -> Path:
    """Move ``path`` into ``folder/damaged/`` under a free name; return where it went."""
    path, dest_dir = Path(path), Path(folder) / DAMAGED
    dest_dir.mkdir(parents=True, exist_ok=True)
    dest, n = dest_dir / path.name, 1
    while dest.exists():
        n += 1
        dest = dest_dir / f"{path.name}.{n}"
    os.replace(path, dest)
    return dest


def heal(folder: str | Path, pointer: str | Path | None = None) -> list[str]:
    """Set aside every damaged snapshot folder (and a damaged pointer), remove the temporary
    folders of killed or failed snapshot jobs; one line per action. The pointer itself is always
    rebuilt from the folders by rule snapshot."""
    import shutil

    folder = Path(folder)
    notes: list[str] = []
    if not folder.is_dir():
        return notes
    for p in sorted(folder.iterdir()):
        if p.is_dir() and p.name.startswith(".") and p.name.endswith(".tmp"):
            shutil.rmtree(p, ignore_errors=True)
            notes.append(f"removed {p}, the unfinished folder of an interrupted snapshot")
        elif p.is_dir() and H.parse_id(p.name) is not None:
            why = snapshot_fault(p)
            if why:
                notes.append(f"{why}: snapshot {p.name} set aside as {set_aside(p, folder)}")
    if pointer is not None and Path(pointer).exists():
        why = pointer_fault(pointer)
        if why:
            notes.append(f"{why}: set aside as {set_aside(pointer, folder)}; rebuilt from the snapshot folders")
    return notes


def load_pair_tolerant(pointer: str | Path) -> tuple[tuple[H.Snapshot | None, H.Snapshot] | None, str | None]:
    """:func:`load_pair`, but a damaged pointer or snapshot is named (second item) instead of
    raised: the pair then comes from the readable snapshot folders (None when there is none)."""
    pointer = Path(pointer)
    why = pointer_fault(pointer) if pointer.exists() else f"{pointer} is missing"
    if why is None:
        try:
            return load_pair(pointer), None
        except (ValueError, KeyError, TypeError) as e:
            why = str(e)
    ids = [i for i in history_ids(pointer.parent) if snapshot_fault(pointer.parent / i) is None]
    if not ids:
        return None, why
    new = read_snapshot(pointer.parent / ids[-1])
    old = read_snapshot(pointer.parent / ids[-2]) if len(ids) > 1 else None
    return (old, new), f"{why}; compared the newest readable snapshots instead"
