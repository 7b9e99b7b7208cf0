"""Inputs of the report: artifacts, the validation table, figure manifests, benchmark files and
the data check (files in, plain data out; a missing or malformed input raises :class:`ReportError`)."""
from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

import pandas as pd
import xarray as xr


class ReportError(ValueError):
    """A report input is missing or malformed (message names it)."""


def load_artifacts(paths: Mapping[str, str | os.PathLike], optional: Iterable[str] = ()) -> dict:
    """Open every artifact ``{name: path}`` (name like ``"vertigo/trim"``).

    A missing file is ``None`` when the name is in ``optional``; otherwise
    :class:`ReportError` names it.  Datasets are loaded into memory.
    """
    optional = set(optional)
    out = {}
    for name in sorted(paths):
        p = Path(paths[name])
        if not p.is_file():
            if name in optional:
                out[name] = None
                continue
            raise ReportError(f"required artifact '{name}' ({p}) is missing; build it first "
                              f"(or list it under report.optional_artifacts)")
        with xr.open_dataset(p, engine="netcdf4") as ds:
            out[name] = ds.load()
    return out


def artifact_name(path: str | os.PathLike) -> str:
    """``results/vertigo/trim.nc`` -> ``vertigo/trim``."""
    p = Path(path)
    return f"{p.parent.name}/{p.stem}"


TEXT_COLUMNS = ("quantity", "condition", "unit", "note", "location", "paper", "stage", "vehicle", "kind",
                "figure", "figure_panel", "role", "status")


def read_validation(path: str | os.PathLike) -> pd.DataFrame:
    """results/validation.csv as a DataFrame: claim ids as text, empty text cells as ''."""
    df = pd.read_csv(path, dtype={"claim_id": str}, keep_default_na=False, na_values=[""])
    for c in TEXT_COLUMNS:
        if c in df:
            df[c] = df[c].fillna("").astype(str)
    return df


def read_figures(paths: Iterable[str | os.PathLike]) -> dict[str, list[dict]]:
    """The figure manifests ``results/report/figures_<vehicle>.json`` by vehicle."""
    out = {}
    for p in paths:
        p = Path(p)
        if not p.stem.startswith("figures_"):
            raise ReportError(f"figure manifest '{p}' is not named figures_<vehicle>.json")
        out[p.stem[len("figures_"):]] = json.loads(p.read_text(encoding="utf-8"))
    return out


def _bench_label(p: Path, root) -> str:
    """A job's label: its benchmark path under ``root`` without ``.tsv`` (``vertigo/variants/x/trim``);
    the file stem when the file is not under ``root`` (the stems of a variant's jobs collide)."""
    if root is not None:
        try:
            return p.resolve().relative_to(Path(root).resolve()).with_suffix("").as_posix()
        except ValueError:
            pass
    return p.stem


def load_benchmarks(paths: Iterable[str | os.PathLike], root: str | os.PathLike | None = None) -> list[dict]:
    """Rows of Snakemake ``benchmark:`` files, in the order the jobs started: rule
    (the file's path under ``root`` without ``.tsv``, else its stem), seconds, h:m:s, max RSS (MB),
    CPU time (s), when the file was written (UTC, = job end) and that minus the wall time (= job start)."""
    rows = []
    for p in sorted(Path(x) for x in paths):
        label = _bench_label(p, root)
        try:
            df = pd.read_csv(p, sep="\t")
        except (pd.errors.EmptyDataError, pd.errors.ParserError) as e:
            rows.append({"rule": label, "file": str(p), "error": f"unreadable: {e}"})
            continue
        if df.empty:
            continue
        r = df.iloc[-1]
        end = pd.Timestamp(p.stat().st_mtime, unit="s", tz="UTC")
        s = float(r.get("s", math.nan))
        start = end - pd.Timedelta(seconds=s) if math.isfinite(s) else None
        rows.append({
            "rule": label, "file": str(p), "s": s, "hms": str(r.get("h:m:s", "")),
            "max_rss": r.get("max_rss", ""), "cpu_time": r.get("cpu_time", ""),
            "started_utc": start.strftime("%Y-%m-%d %H:%M:%S") if start is not None else "",
            "finished_utc": end.strftime("%Y-%m-%d %H:%M:%S"),
        })
    return sorted(rows, key=lambda r: (r.get("started_utc") or r.get("finished_utc") or "", r["rule"]))


def data_check_rows(data_check: Mapping | list | None) -> list[dict]:
    """Rows {path, expected, actual, ok, schema} of results/data_check.json."""
    if not data_check:
        return []
    items = data_check.get("resources", data_check) if isinstance(data_check, Mapping) else data_check
    if isinstance(items, Mapping):
        items = [dict(v, path=k) if isinstance(v, Mapping) else {"path": k, "actual_sha256": v}
                 for k, v in items.items()]
    rows = []
    for it in items:
        exp = it.get("expected_sha256", it.get("expected", ""))
        act = it.get("actual_sha256", it.get("sha256", it.get("actual", "")))
        rows.append({"path": str(it.get("path", it.get("name", ""))), "expected": exp, "actual": act,
                     "hash_ok": it.get("hash_ok", (exp == act) if exp and act else ""),
                     "schema_ok": it.get("schema_ok", "n/a")})
    return sorted(rows, key=lambda r: r["path"])




def benchmark_totals(rows: list[dict]) -> dict:
    """Every job's benchmark rows (:func:`load_benchmarks`) summed per rule (the label's last part, a chunk's
    number dropped: ``vertigo/variants/x/trim`` and ``vertigo/trim`` are both ``trim``), rules by wall time:
    ``{"jobs", "s", "cpu", "rules": [{rule, jobs, s, cpu}]}`` (the print version's short form; the HTML lists
    every job)."""
    import re
    acc: dict[str, dict] = {}
    for r in rows:
        rule = re.sub(r"_\d+$", "", str(r.get("rule", "?")).rsplit("/", 1)[-1])
        d = acc.setdefault(rule, {"rule": rule, "jobs": 0, "s": 0.0, "cpu": 0.0})
        d["jobs"] += 1
        for k, src in (("s", "s"), ("cpu", "cpu_time")):
            try:
                v = float(r.get(src, math.nan))
            except (TypeError, ValueError):
                v = math.nan
            if math.isfinite(v):
                d[k] += v
    rules = sorted(acc.values(), key=lambda d: (-d["s"], d["rule"]))
    return {"jobs": sum(d["jobs"] for d in rules), "s": sum(d["s"] for d in rules),
            "cpu": sum(d["cpu"] for d in rules), "rules": rules}
