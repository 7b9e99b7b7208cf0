"""The batched stage job's adapter (workflow/scripts/_batch.py, issue 27), without Snakemake: each item
gets its own stand-in, its own sidecar record (params and input hashes of ITS variant), and an item whose
artifact it already made is kept byte-identical, not computed again."""
import json
import os
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

SCRIPTS = Path(__file__).resolve().parents[2] / "workflow" / "scripts"
if str(SCRIPTS) not in sys.path:  # appended, never first: "report" must stay the package (as _common does)
    sys.path.append(str(SCRIPTS))
import _batch  # noqa: E402
import _common  # noqa: E402


def _job(tmp, items):
    return SimpleNamespace(rule="trim", params=_batch.Named({"batch": items}), input=_batch.Named({}),
                           log=[], scriptdir=str(SCRIPTS))


@pytest.fixture
def study(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("VTOLSTUDY_GIT_COMMIT", "test")
    (tmp_path / "a.nc").write_text("aero of the default")
    (tmp_path / "b.nc").write_text("aero of a variant")
    _common.RULE.update({"name": "trim", "params": None, "inputs": {}, "code_sha256": "c0"})
    items = [{"variant": "default", "output": "out/trim.nc", "inputs": {"aero": "a.nc"}, "params": {"tol": 1}},
             {"variant": "v", "output": "out/v/trim.nc", "inputs": {"aero": "b.nc"}, "params": {"tol": 2}}]
    return tmp_path, items


def _run(tmp, items, calls):
    for job in _batch.jobs(_job(tmp, items)):
        calls.append(job.variant)
        _common.write_text(job.output[0], f"{job.variant} {job.params.tol} {Path(job.input.aero).read_text()}")


def test_named_lists_flatten_and_keep_names():
    n = _batch.Named({"check": "c.json", "artifacts": ["x.nc", "y.nc"]}, flatten=True)
    assert list(n) == ["c.json", "x.nc", "y.nc"] and n.artifacts == ["x.nc", "y.nc"] and "check" in n.keys()
    assert n["check"] == "c.json" and n[0] == "c.json"


def test_each_item_writes_its_own_sidecar_record(study):
    tmp, items = study
    calls = []
    _run(tmp, items, calls)
    assert calls == ["default", "v"]
    for it, aero in zip(items, ("a.nc", "b.nc")):
        rec = json.loads((tmp / f"{it['output']}.sha256").read_text())
        assert rec["rule"] == "trim" and rec["file"] == it["output"]
        assert rec["params"] == {"tol": it["params"]["tol"]}                 # its own params, not the job's
        assert rec["inputs"] == {aero: _common.sha256_file(tmp / aero)}     # its own inputs only
    assert _common.RULE["params"] is None and _common.RULE["inputs"] == {}  # the job's record restored


def test_an_unchanged_item_is_kept_byte_identical_and_a_changed_one_recomputed(study):
    tmp, items = study
    _run(tmp, items, [])
    before = {p: (tmp / p).read_bytes() for p in ("out/trim.nc", "out/trim.nc.sha256", "out/v/trim.nc.sha256")}
    items[1]["params"] = {"tol": 3}                                          # the variant's override edited
    calls = []
    _run(tmp, items, calls)
    assert calls == ["v"]                                                    # the default was not computed
    assert {p: (tmp / p).read_bytes() for p in before}["out/trim.nc"] == before["out/trim.nc"]
    assert (tmp / "out/trim.nc.sha256").read_bytes() == before["out/trim.nc.sha256"]
    assert (tmp / "out/v/trim.nc").read_text().startswith("v 3 ")
    # an artifact edited behind the job's back, or a changed input, is computed again
    (tmp / "out/trim.nc").write_text("tampered")
    (tmp / "b.nc").write_text("new aero of the variant")
    calls = []
    _run(tmp, items, calls)
    assert calls == ["default", "v"]
    assert (tmp / "out/trim.nc").read_text() == "default 1 aero of the default"


def test_library_source_is_part_of_the_key(study, monkeypatch):
    tmp, items = study
    _run(tmp, items, [])
    monkeypatch.setitem(_batch._CODE, "digest", "another library")
    calls = []
    _run(tmp, items, calls)
    assert calls == ["default", "v"]


def test_kept_outputs_are_marked_written_now(study):
    tmp, items = study
    _run(tmp, items, [])
    old = 1_000_000_000
    for p in ("out/trim.nc", "out/trim.nc.sha256"):
        os.utime(tmp / p, (old, old))
    _run(tmp, items, [])
    assert (tmp / "out/trim.nc").stat().st_mtime > old and (tmp / "out/trim.nc.sha256").stat().st_mtime > old
