"""Helpers shared by the claim extractors (vtolstudy.vertigo.extract, vtolstudy.ducted.extract).

An extractor takes ``dict[str, xarray.Dataset]`` (artifact name such as
"vertigo/trim" -> dataset) and returns ``(value | None, note)``; None means
the claim is not reproducible from what was built, and the note says why.
"""
from __future__ import annotations

import functools
from typing import Callable, Mapping, Optional, Tuple

import xarray as xr

Artifacts = Mapping[str, Optional[xr.Dataset]]
Result = Tuple[Optional[float], str]


class Unavailable(Exception):
    """The claim cannot be computed from the artifacts given (message = reason)."""


def extractor(fn: Callable) -> Callable:
    """Wrap fn(artifacts) -> (value, note): Unavailable becomes (None, reason); values become float."""

    @functools.wraps(fn)
    def wrapper(artifacts: Artifacts) -> Result:
        try:
            value, note = fn(artifacts)
        except Unavailable as exc:
            return None, str(exc)
        return (None if value is None else float(value)), note

    return wrapper


def not_reproducible(reason: str) -> Callable:
    """An extractor that always answers 'not reproducible: <reason>'."""
    def fn(artifacts: Artifacts) -> Result:
        return None, "not reproducible: " + reason
    return fn


def need(artifacts: Artifacts, name: str) -> xr.Dataset:
    """The artifact ``name`` or Unavailable('artifact <name> not built')."""
    ds = artifacts.get(name) if artifacts is not None else None
    if ds is None:
        raise Unavailable(f"artifact {name} not built")
    return ds


def variables(ds: xr.Dataset, name: str, *names: str):
    """The variables ``names`` of artifact ``name`` or Unavailable naming the missing ones."""
    missing = [n for n in names if n not in ds.variables]
    if missing:
        raise Unavailable(f"artifact {name} has no variable {', '.join(missing)}")
    return [ds[n] for n in names]
