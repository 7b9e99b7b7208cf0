"""The `vtolstudy` console script (vtolstudy_cli): every subcommand once, on a toy project in a temporary
folder (run, verify and where call Snakemake; compare runs tools/compare_runs.py of the real checkout)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).parent / "vtolstudy"
TOY = '''
rule all:
    input:
        "results/x.nc",


rule make_x:
    output:
        "results/x.nc",
    shell:
        "touch {output}"


rule verify:
    shell:
        "echo verified-all"
'''


def cli(*args, cwd):
    cmd = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "vtolstudy_cli"]
    return subprocess.run([*cmd, *args], cwd=cwd, capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})


def toy(tmp_path: Path) -> Path:
    (tmp_path / "workflow").mkdir()
    (tmp_path / "Snakefile").write_text(TOY)
    return tmp_path


def test_console_script_is_installed_and_lists_the_subcommands(tmp_path):
    assert SCRIPT.exists(), "pip install -e . makes .venv/bin/vtolstudy (project.scripts)"
    proc = cli("--help", cwd=tmp_path)
    assert proc.returncode == 0
    for sub in ("run", "report", "compare", "verify", "where"):
        assert f"    {sub} " in proc.stdout


def test_outside_a_project_it_says_so(tmp_path):
    proc = cli("report", cwd=tmp_path)
    assert proc.returncode != 0 and "no Snakefile" in proc.stderr


def test_run_passes_its_arguments_to_snakemake(tmp_path):
    folder = toy(tmp_path)
    proc = cli("run", "-n", "--cores", "1", cwd=folder)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "make_x" in proc.stdout + proc.stderr and not (folder / "results/x.nc").exists()   # a dry run
    proc = cli("run", "--cores", "1", cwd=folder)
    assert proc.returncode == 0 and (folder / "results/x.nc").exists()


def test_verify_runs_the_verify_rule(tmp_path):
    proc = cli("verify", cwd=toy(tmp_path))
    assert proc.returncode == 0 and "verified-all" in proc.stdout + proc.stderr


def test_report_prints_the_path_or_says_how_to_build_it(tmp_path):
    folder = toy(tmp_path)
    proc = cli("report", cwd=folder)
    assert proc.returncode == 1 and "vtolstudy run" in proc.stderr
    (folder / "report").mkdir()
    (folder / "report/report.html").write_text("<html></html>")
    proc = cli("-d", str(folder), "report", cwd=ROOT)
    assert proc.returncode == 0 and proc.stdout.strip() == str(folder / "report/report.html")


def test_where_names_the_rule_and_the_recorded_provenance(tmp_path):
    folder = toy(tmp_path)
    (folder / "results").mkdir()
    nc = folder / "results/x.nc"
    ds = xr.Dataset({"a": ("n", np.arange(3.0), {"units": "m"})},
                    attrs={"title": "toy", "git_commit": "abc123", "config_sha256": "f" * 64,
                           "input_sha256": json.dumps({"data/in.csv": "e" * 64})})
    ds.to_netcdf(nc, engine="netcdf4")
    (folder / "results/x.nc.sha256").write_text(json.dumps({"file": "results/x.nc", "sha256": "d" * 64,
                                                             "rule": "make_x", "bytes": 1}))
    proc = cli("where", "results/x.nc", cwd=folder)
    assert proc.returncode == 0, proc.stderr[-2000:]
    info = json.loads(proc.stdout)
    assert info["rule"] == "make_x" and info["git_commit"] == "abc123"
    assert info["input_sha256"] == {"data/in.csv": "e" * 64} and info["recorded_sha256"] == "d" * 64
    assert info["recorded_by_rule"] == "make_x"
    proc = cli("where", "results/nothing.nc", cwd=folder)
    assert proc.returncode == 1 and "neither a file nor an output" in proc.stderr


def test_compare_runs_the_compare_tool_with_this_interpreter(tmp_path):
    proc = cli("compare", "previous", "latest", "--history", str(tmp_path / "none"), cwd=ROOT)
    assert proc.returncode == 2, proc.stdout + proc.stderr     # the tool's own exit status for no snapshot
    assert "Traceback" not in proc.stderr and "pandas" not in proc.stderr
