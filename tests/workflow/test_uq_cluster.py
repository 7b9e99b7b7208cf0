"""The uncertainty stage through the cluster-generic executor (each job a separate process, as on a
cluster) gives the local run's results; chunk count does not change the gathered propagation."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[2]
ITEMS = ("Snakefile", "config", "data", "workflow", "report", "vtolstudy")
UQ = ["results/vertigo/uq/propagation.nc", "results/vertigo/uq/sobol.nc"]

pytestmark = pytest.mark.workflow

SUBMIT = '''#!/usr/bin/env python3
"""Local stand-in for sbatch: start the job script as its own process, print its id."""
import subprocess, sys
from pathlib import Path
job = sys.argv[-1]
log = Path(__file__).with_name("submitted.log")
out = open(Path(__file__).with_name("cluster_logs") / (Path(job).name + ".out"), "w")
p = subprocess.Popen(["bash", job], stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
with open(log, "a") as f:
    f.write(f"{p.pid} {Path(job).name}\\n")
print(p.pid)
'''


def _project(folder: Path, chunks: int):
    folder.mkdir(parents=True, exist_ok=True)
    for item in ITEMS:
        src = ROOT / item
        if src.is_dir():
            shutil.copytree(src, folder / item, ignore=shutil.ignore_patterns("report.html", "report.pdf", "__pycache__"))
        else:
            shutil.copy(src, folder / item)
    path = folder / "config" / "config.yaml"
    cfg = yaml.safe_load(path.read_text())
    cfg["vertigo"]["trim"]["V_step"] = 1.0
    u = cfg["vertigo"]["uncertainty"]
    u.update({"n_samples": 48, "chunks": chunks})
    u["sobol"].update({"base_samples": 8, "bootstrap": 20})
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))


def _set_chunks(folder: Path, chunks: int):
    path = folder / "config" / "config.yaml"
    cfg = yaml.safe_load(path.read_text())
    cfg["vertigo"]["uncertainty"]["chunks"] = chunks
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))


def _run(folder, *args, env=None):
    proc = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=folder, capture_output=True, text=True,
                          env=env)
    if proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def _same(a: Path, b: Path):
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        assert sorted(x.data_vars) == sorted(y.data_vars)
        for name in x.data_vars:
            u, v = x[name].values, y[name].values
            assert np.array_equal(u, v, equal_nan=u.dtype.kind == "f"), f"{a.name}: {name} differs"
        return x.attrs.get("git_commit"), y.attrs.get("git_commit")


def test_cluster_generic_equals_local(tmp_path):
    env = {**os.environ, "VTOLSTUDY_GIT_COMMIT": "test-commit-resolved-at-parse-time",
           "PATH": str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")}
    local, cluster, other = tmp_path / "local", tmp_path / "cluster", tmp_path / "chunks1"
    _project(local, chunks=3)
    # the upstream artifacts built once, locally; the three folders start from copies of that build
    # (mtimes and .snakemake/ kept), so each runs only the uncertainty stage (the seven processes below)
    _run(local, "--cores", "2", "results/vertigo/identified.nc", env=env)
    shutil.copytree(local, cluster, symlinks=True)
    shutil.copytree(local, other, symlinks=True)
    _set_chunks(other, 1)
    _run(local, "--cores", "2", *UQ, env=env)
    # only the uncertainty stage through the cluster executor
    (cluster / "cluster_logs").mkdir()
    (cluster / "submit.py").write_text(SUBMIT)
    _run(cluster, "--executor", "cluster-generic", "--cluster-generic-submit-cmd", f"{sys.executable} submit.py",
         "--jobs", "3", "--latency-wait", "30", *UQ, env=env)
    submitted = (cluster / "submitted.log").read_text().split("\n")
    pids = {line.split()[0] for line in submitted if line.strip()}
    # 3 chunks, 3 Sobol chunks, sobol: seven separate processes (uq_gather is a localrule: it runs on the
    # submitting host, issue 23)
    assert len(pids) == 7
    for f in UQ:
        commits = _same(local / f, cluster / f)
        assert commits == ("test-commit-resolved-at-parse-time",) * 2  # the jobs took it from the environment
    _run(other, "--cores", "2", UQ[0], env=env)
    _same(local / UQ[0], other / UQ[0])


def test_stage_off_without_its_block(tmp_path):
    _project(tmp_path, chunks=2)
    path = tmp_path / "config" / "config.yaml"
    cfg = yaml.safe_load(path.read_text())
    del cfg["vertigo"]["uncertainty"]
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    out = _run(tmp_path, "-n", "--cores", "1").stdout
    assert "uq_chunk" not in out and "uq_sobol" not in out and "validate" in out


def test_bad_uncertainty_declaration_is_named(tmp_path):
    _project(tmp_path, chunks=2)
    path = tmp_path / "config" / "config.yaml"
    cfg = yaml.safe_load(path.read_text())
    cfg["vertigo"]["uncertainty"]["inputs"]["Kp"] = {"law": "guess"}
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--cores", "1"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode != 0 and "guess" in proc.stdout + proc.stderr
