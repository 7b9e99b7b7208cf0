"""The generic vehicles' report section as an optional section of report/build.py (SECTIONS).

``context(inputs, validation, config)``: ``inputs`` maps ``"<vehicle>/<linear|modes|lqr>"`` to the
artifact paths registered by workflow/rules/ducted.smk; the section itself is report/generic.py and
templates/_generic.html.j2. None (no section) when no generic vehicle is listed in ``vehicles``.
"""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

import xarray as xr

from report import generic


def context(inputs: Mapping[str, str], validation=None, config: Mapping | None = None) -> dict | None:
    config = config or {}
    artifacts = {}
    for name, path in sorted(inputs.items()):
        if name in ("code", "template"):
            continue
        p = Path(path)
        if p.is_file():
            with xr.open_dataset(p, engine="netcdf4") as ds:
                artifacts[name] = ds.load()
        else:
            artifacts[name] = None
    sections = generic.context(artifacts, config)
    if not sections:
        return None
    return {"title": "Generic linear vehicles", "generic": sections}
