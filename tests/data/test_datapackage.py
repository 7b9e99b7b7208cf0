"""The data package passes the standard validator, and the standard validator catches a changed file."""
import importlib.util
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _frictionless(*args, cwd):
    return subprocess.run([sys.executable, "-m", "frictionless", "validate", *args], cwd=cwd,
                          capture_output=True, text=True)


def test_frictionless_validate_accepts_the_package():
    proc = _frictionless("data/datapackage.json", cwd=ROOT)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "INVALID" not in proc.stdout


def test_two_row_header_files_read_with_their_dialect():
    from frictionless import Package

    pkg = Package(str(ROOT / "data/datapackage.json"))
    res = pkg.get_resource("external-low-ar-wings-inverse-zimmerman-cl-csv")
    assert res.dialect.comment_rows == [1, 2] and res.dialect.header is False
    names = res.schema.field_names
    assert names[:4] == ["AR = 0.5 X", "AR = 0.5 Y", "AR = 0.75 X", "AR = 0.75 Y"] and len(names) == 14
    rows = res.read_rows()
    lines = (ROOT / "data/external/low_ar_wings/inverse_zimmerman_CL.csv").read_text().splitlines()
    assert len(rows) == len(lines) - 2                       # every line but the two header rows
    assert float(rows[0]["AR = 0.5 X"]) == float(lines[2].split(",")[0])


def test_frictionless_validate_names_a_changed_file(tmp_path):
    shutil.copytree(ROOT / "data", tmp_path / "data")
    f = tmp_path / "data/external/low_ar_wings/inverse_zimmerman_CL.csv"
    f.write_text(f.read_text().replace("-9.269145545", "-9.269145546", 1))
    proc = _frictionless("--json", "data/datapackage.json", cwd=tmp_path)
    assert proc.returncode != 0
    report = json.loads(proc.stdout)
    bad = {t["name"]: [e["type"] for e in t["errors"]] for t in report["tasks"] if not t["valid"]}
    assert bad == {"external-low-ar-wings-inverse-zimmerman-cl-csv": ["hash-count"]}


def test_datapackage_is_what_build_datapackage_writes(tmp_path, monkeypatch):
    """data/datapackage.json is regenerated from data/sources.yaml, not edited by hand."""
    shutil.copytree(ROOT / "data", tmp_path / "data")
    spec = importlib.util.spec_from_file_location("build_datapackage", ROOT / "tools/build_datapackage.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    monkeypatch.chdir(tmp_path)
    mod.main()
    assert (tmp_path / "data/datapackage.json").read_text() == (ROOT / "data/datapackage.json").read_text()
