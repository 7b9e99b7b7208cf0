"""workflow/scripts/_common.py I/O: atomic writes, temp files removed on failure, disk faults
named, producer hashes recorded and checked."""
import errno
import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

# loaded from its file: putting workflow/scripts on sys.path would shadow the report package
_spec = importlib.util.spec_from_file_location(
    "_common", Path(__file__).resolve().parents[2] / "workflow" / "scripts" / "_common.py")
_common = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_common)


def _ds():
    return xr.Dataset({"x": ("t", np.arange(3.0), {"units": "1", "long_name": "x"})})


def test_write_nc_records_the_hash_and_leaves_no_temp(tmp_path):
    out = tmp_path / "a" / "x.nc"
    _common.write_nc(_ds(), out, {})
    rec = json.loads((tmp_path / "a" / "x.nc.sha256").read_text())
    assert rec["sha256"] == _common.sha256_file(out) and rec["bytes"] == out.stat().st_size
    assert sorted(p.name for p in out.parent.iterdir()) == ["x.nc", "x.nc.sha256"]
    assert _common.artifact_fault(out) is None


@pytest.mark.parametrize("code, words", [(errno.ENOSPC, "the disk is full"),
                                         (errno.EROFS, "the file system is read-only"),
                                         (errno.EACCES, "permission denied")])
def test_disk_fault_is_named_and_temp_removed(tmp_path, monkeypatch, capsys, code, words):
    out = tmp_path / "x.nc"
    out.write_bytes(b"old")

    def broken(self, path, **kw):
        Path(path).write_bytes(b"partial")          # a half-written file, then the disk fails
        raise OSError(code, "injected")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(SystemExit):
        _common.write_nc(_ds(), out, {})
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"cannot write {out}: {words}" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.nc"] and out.read_bytes() == b"old"


def test_writer_error_on_a_full_disk_is_reported_as_full(tmp_path, monkeypatch, capsys):
    """netCDF reports ENOSPC as 'NetCDF: HDF error': the disk state is checked and named."""
    def broken(self, path, **kw):
        raise RuntimeError("NetCDF: HDF error")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    monkeypatch.setattr(_common, "_disk_state", lambda folder: OSError(errno.ENOSPC, "full"))
    with pytest.raises(SystemExit):
        _common.write_nc(_ds(), tmp_path / "x.nc", {})
    assert "the disk is full" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_other_errors_propagate_and_remove_the_temp(tmp_path, monkeypatch):
    def broken(self, path, **kw):
        Path(path).write_bytes(b"partial")
        raise ValueError("bug")
    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(ValueError, match="bug"):
        _common.write_nc(_ds(), tmp_path / "x.nc", {})
    assert list(tmp_path.iterdir()) == []


def test_truncated_artifact_is_named_with_its_rule(tmp_path):
    _common.RULE["name"] = "trim"
    out = tmp_path / "trim.nc"
    _common.write_nc(_ds(), out, {})
    out.write_bytes(out.read_bytes()[:100])
    msg = _common.artifact_fault(out)
    assert "does not match the sha256 its producer recorded" in msg
    assert "made by rule trim" in msg and "snakemake --cores 2 -R trim" in msg


def test_unreadable_artifact_without_record_is_named(tmp_path):
    out = tmp_path / "x.nc"
    out.write_bytes(b"not netcdf")
    msg = _common.artifact_fault(out)
    assert msg.startswith(f"input {out} cannot be read") and f"-R {out}" in msg


def test_write_text_is_atomic(tmp_path):
    out = tmp_path / "c.json"
    _common.write_text(out, "{}\n")
    assert out.read_text() == "{}\n" and (tmp_path / "c.json.sha256").is_file()


@pytest.mark.skipif(not Path("/sys").is_dir(), reason="needs Linux /sys")
def test_a_real_unwritable_place_is_reported_without_traceback(capsys):
    """No injection: /sys refuses new files even to root (EACCES/EPERM/EROFS)."""
    with pytest.raises(SystemExit):
        _common.write_nc(_ds(), "/sys/vtolstudy-integrity-test.nc", {})
    err = capsys.readouterr().err
    assert err.startswith("ERROR: cannot write /sys/vtolstudy-integrity-test.nc: ") and err.count("\n") == 1
    assert any(w in err for w in ("permission denied", "read-only", "operation not permitted"))
