"""CF and provenance attributes for artifacts (pure: values in, dict out)."""
from __future__ import annotations

import hashlib
import json
from typing import Mapping

PACKAGES = ("vtolstudy", "numpy", "scipy", "xarray", "netCDF4", "control", "pandas", "snakemake")


def config_hash(slice_: object) -> str:
    """sha256 of the canonical JSON form of a config slice (sorted keys)."""
    text = json.dumps(slice_, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def cf_attrs(
    title: str,
    source: str,
    references: str,
    history: str,
    commit: str,
    config_slice: object,
    input_hashes: Mapping[str, str],
    versions: Mapping[str, str],
) -> dict:
    """Global attributes of one artifact: CF (Conventions, title, source,
    references, history) plus provenance (git commit, hash of the config slice,
    sha256 of each input file, package versions). All values are strings so
    they survive netCDF."""
    return {
        "Conventions": "CF-1.10",
        "title": title,
        "source": source,
        "references": references,
        "history": history,
        "git_commit": commit,
        "config_sha256": config_hash(config_slice),
        "config_slice": json.dumps(config_slice, sort_keys=True, default=str),
        "input_sha256": json.dumps(dict(sorted(input_hashes.items())), sort_keys=True),
        "package_versions": json.dumps(dict(sorted(versions.items())), sort_keys=True),
    }
