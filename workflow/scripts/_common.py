"""I/O helpers shared by the workflow scripts (files, hashes, git; no physics)."""
from __future__ import annotations

import hashlib
import importlib.metadata
import logging
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:   # not at run time: check_data writes no netCDF and need not load xarray
    import xarray as xr

from vtolstudy.claims.provenance import PACKAGES, cf_attrs

if str(Path(__file__).parent) not in sys.path:  # appended, never first: 'report' must stay the package
    sys.path.append(str(Path(__file__).parent))
from _git import resolve_git_commit  # noqa: E402

PAPERS = {
    "vertigo": "001_bd6a073d72f04a84.txt: Bataille et al., Development of a VTOL mini UAV for multi-tasking missions (ISAE/ONERA)",
    "ducted": "000_27c1057f1b7fbc65.txt: Longitudinal stability of a ducted-fan VTOL fixed-wing drone",
}


def sha256_file(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


#: environment variable carrying the commit resolved once at parse time (workflow/rules/common.smk),
#: so that a job on a cluster node never needs git
COMMIT_ENV = "VTOLSTUDY_GIT_COMMIT"


def git_commit() -> str:
    """The commit of the study: $VTOLSTUDY_GIT_COMMIT when set (every Snakemake job), else asked of git."""
    env = os.environ.get(COMMIT_ENV)
    if env:
        return env
    return resolve_git_commit()


def versions() -> dict:
    out = {}
    for p in PACKAGES:
        try:
            out[p] = importlib.metadata.version(p)
        except importlib.metadata.PackageNotFoundError:
            out[p] = "not installed"
    return out


def setup_log(snakemake):
    """Route logging to the rule's log file (if any) and stderr."""
    handlers = [logging.StreamHandler(sys.stderr)]
    if len(snakemake.log):
        Path(snakemake.log[0]).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(snakemake.log[0], mode="w"))
    logging.basicConfig(level=logging.INFO, handlers=handlers, force=True,
                        format="%(levelname)s %(name)s: %(message)s")
    return logging.getLogger(snakemake.rule)


def provenance(snakemake, title: str, vehicle: str, config_slice) -> dict:
    """CF + provenance attributes for an artifact written by this rule."""
    inputs = {str(p): sha256_file(p) for p in snakemake.input if Path(p).is_file()}
    return cf_attrs(
        title=title,
        source=f"vtolstudy rule '{snakemake.rule}'",
        references=PAPERS.get(vehicle, ""),
        history=f"written by workflow rule {snakemake.rule}",
        commit=git_commit(),
        config_slice=config_slice,
        input_hashes=inputs,
        versions=versions(),
    )


def write_nc(ds: xr.Dataset, path, attrs: dict) -> None:
    """Write a netCDF4 file (never the NETCDF3 fallback) atomically."""
    ds = ds.copy()
    ds.attrs.update(attrs)
    for name in list(ds.variables):
        var = ds[name]
        if var.dtype.kind in "OSU":  # text labels (state names, cases): dimensionless by nature
            var.attrs.setdefault("units", "1")
            var.attrs.setdefault("long_name", f"{name} label")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.nc")
    ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4")
    tmp.replace(path)


def fail(message: str):
    """Stop the job with a one-line message for the user (no traceback)."""
    sys.stderr.write(f"ERROR: {message}\n")
    sys.exit(1)
