"""Shared fixtures of the workflow-folder tests.

``small_study``: the small study with one variant besides the default (test_workflow._small_config
and _one_variant), built once per session and shared by test_provenance, test_faults31 and
test_history, which built the same study each on its own before. It is built as test_faults31 ran
it, with the folder's own package first on PYTHONPATH (the jobs import the copy's vtolstudy). Each
module takes its own copy of it (test_workflow._copy_study: mtimes kept, .snakemake/ with it), so no
module sees another's edits; a test that edits files works on a copy of that copy, as before.

``figures_drawn_once``: the report modules on the synthetic artifacts draw the same figures many
times (build_report, context() and the figure checks each call report.figspecs.draw_vehicle on the
same datasets and validation table: 2-3 s of matplotlib per vehicle per call). A module that asks
for it (``pytestmark = pytest.mark.usefixtures("figures_drawn_once")``) gets draw_vehicle memoised
while it runs (the drawings are kept for the session): the first call with given inputs draws for
real, a later call with inputs of equal content (vehicle, artifacts, validation table and sources:
their digest, _key) gets a deep copy of that manifest, which is what drawing again returns (the figures are
deterministic: test_report.py::test_figures_are_deterministic). Any other input draws for real,
so a test that changes an artifact still draws (and fails) on its own.
"""
import copy
import hashlib
import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

_DRAWN: dict[str, list[dict]] = {}


def _digest(obj) -> bytes:
    """A digest of ``obj``'s content. A Dataset by its variables (name, coordinate or not, dims, dtype,
    values, attrs, encoding) and attrs: its pickle is no digest, as a first pickle differs from later ones
    by a cache it fills (one byte); anything else (the validation DataFrame, names, paths) pickled."""
    h = hashlib.sha256()
    if isinstance(obj, xr.Dataset):
        coords = set(obj.coords)
        for name in sorted(obj.variables, key=str):
            v = obj.variables[name]
            values = np.asarray(v.values)
            data = values.tobytes() if values.dtype != object else pickle.dumps(values.tolist(), protocol=5)
            h.update(pickle.dumps((str(name), name in coords, v.dims, str(values.dtype), values.shape,
                                   dict(v.attrs), dict(v.encoding)), protocol=5))
            h.update(hashlib.sha256(data).digest())
        h.update(pickle.dumps((dict(obj.attrs), dict(obj.encoding)), protocol=5))
    else:
        h.update(pickle.dumps(obj, protocol=5))
    return h.digest()


def _key(vehicle, artifacts, validation, sources) -> str:
    """The inputs' digest, each input on its own; artifacts and sources by name (draw_vehicle reads them
    by name, so their order is not an input)."""
    h = hashlib.sha256(_digest(vehicle))
    for name, ds in sorted(dict(artifacts).items()):
        h.update(_digest(name) + _digest(ds))
    h.update(_digest(validation) + _digest(sorted(dict(sources or {}).items())))
    return h.hexdigest()


@pytest.fixture(scope="module")
def figures_drawn_once():
    """report.figspecs.draw_vehicle memoised on its inputs while the module runs (see the module doc)."""
    from report import figspecs

    real = figspecs.draw_vehicle

    def draw_vehicle(vehicle, artifacts, validation=None, sources=None):
        try:
            key = _key(vehicle, artifacts, validation, sources)
        except (pickle.PicklingError, TypeError, AttributeError):   # not picklable: draw, do not remember
            return real(vehicle, artifacts, validation, sources)
        if key not in _DRAWN:
            _DRAWN[key] = copy.deepcopy(real(vehicle, artifacts, validation, sources))
        return copy.deepcopy(_DRAWN[key])    # callers number the entries in place

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(figspecs, "draw_vehicle", draw_vehicle)
        yield _DRAWN


@pytest.fixture(scope="session")
def small_study(tmp_path_factory) -> Path:
    """The built small one-variant study (read only: copy it, see the module doc)."""
    sys.path.insert(0, str(Path(__file__).parent))
    from test_workflow import _copy_project, _edit, _one_variant, _small_config

    folder = tmp_path_factory.mktemp("small_study")
    _copy_project(folder)
    _edit(folder, _small_config)
    _edit(folder, _one_variant)
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2"], cwd=folder,
                          env={**os.environ, "PYTHONPATH": str(folder)}, capture_output=True, text=True,
                          timeout=1800)
    if proc.returncode != 0:
        raise AssertionError(f"the small study failed to build:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return folder
