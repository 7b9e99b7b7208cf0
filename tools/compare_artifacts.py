"""Compare the data variables of every netCDF artifact of two results/ folders.

    python tools/compare_artifacts.py OLD_RESULTS NEW_RESULTS

Prints one line per artifact (identical / differs: which variables, and for each numeric one how far
it moved: max |new - old| in its unit beside its largest |old|) and exits 1 when any
artifact differs or is missing on one side. Attributes (provenance: commit, hashes) are ignored;
data variables and coordinates must be equal (NaN equal to NaN). validation.csv is compared too.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr


def _moved(a: xr.Dataset, b: xr.Dataset, name: str) -> str:
    """How far a numeric variable present in both moved: max |new - old| and the largest |old| (its
    unit); '' when it cannot be said (missing on one side, other shape, not numeric)."""
    if name not in a.variables or name not in b.variables:
        return ""
    x, y = a[name].values, b[name].values
    if x.shape != y.shape or x.dtype.kind not in "fiub" or y.dtype.kind not in "fiub":
        return f"shape {x.shape} -> {y.shape}" if x.shape != y.shape else ""
    x, y = x.astype(float), y.astype(float)
    d = np.abs(x - y)
    d = d[np.isfinite(d)]
    nan_moved = int(np.sum(np.isnan(x) != np.isnan(y)))
    big = float(np.nanmax(np.abs(x))) if np.isfinite(x).any() else float("nan")
    unit = a[name].attrs.get("units", "")
    out = f"max |diff| {float(d.max()) if d.size else 0.0:.3g} {unit} (max |old| {big:.3g})"
    return out + (f", {nan_moved} NaN flags moved" if nan_moved else "")


def compare(old: Path, new: Path) -> list[str]:
    problems = []
    a_files = {p.relative_to(old) for p in old.rglob("*.nc")}
    b_files = {p.relative_to(new) for p in new.rglob("*.nc")}
    for rel in sorted(a_files ^ b_files):
        problems.append(f"{rel}: only in {'old' if rel in a_files else 'new'}")
    for rel in sorted(a_files & b_files):
        with xr.open_dataset(old / rel) as a, xr.open_dataset(new / rel) as b:
            diff = sorted(set(a.data_vars) ^ set(b.data_vars))
            diff += [v for v in sorted(set(a.data_vars) & set(b.data_vars)) if not a[v].equals(b[v])]
            diff += [c for c in sorted(set(a.coords) | set(b.coords))
                     if c not in a.coords or c not in b.coords or not a[c].equals(b[c])]
            print(f"{rel}: {'identical' if not diff else 'differs: ' + ', '.join(diff)} ({len(a.data_vars)} variables)")
            for v in diff:
                moved = _moved(a, b, v)
                if moved:
                    print(f"    {v}: {moved}")
            if diff:
                problems.append(f"{rel}: {', '.join(diff)}")
    for rel in sorted(p.relative_to(old) for p in old.rglob("*.csv")):
        if (new / rel).exists():
            same = pd.read_csv(old / rel).equals(pd.read_csv(new / rel))
            print(f"{rel}: {'identical' if same else 'differs'}")
            if not same:
                problems.append(f"{rel}: differs")
    return problems


if __name__ == "__main__":
    probs = compare(Path(sys.argv[1]), Path(sys.argv[2]))
    for p in probs:
        print("DIFF", p)
    sys.exit(1 if probs else 0)
