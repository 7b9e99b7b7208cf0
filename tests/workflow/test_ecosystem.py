"""Issue 23: the Slurm profile's account comes from the environment (or the run stops naming it); the
localrules name real rules."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_localrules_name_rules_of_the_workflow():
    text = (ROOT / "workflow/rules/ecosystem.smk").read_text()
    names = re.search(r"(?ms)^localrules:\n(.*?)(?:\n\n|\Z)", text).group(1)
    local = [n.strip().rstrip(",") for n in names.splitlines() if n.strip()]
    rules = set(re.findall(r"(?m)^rule (\w+):", "".join(f.read_text() for f in [ROOT / "Snakefile",
                                                                         *(ROOT / "workflow/rules").glob("*.smk")])))
    assert local and set(local) <= rules, set(local) - rules


def test_slurm_profile_has_no_placeholder_account():
    text = (ROOT / "profiles/slurm/config.yaml").read_text()
    assert "your_account" not in text and "$VTOLSTUDY_SLURM_ACCOUNT" in text


@pytest.mark.workflow
def test_slurm_run_without_account_stops_naming_the_variable(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_slurm")
    for item in ("Snakefile", "config", "data", "workflow", "report", "vtolstudy", "profiles"):
        src = ROOT / item
        (shutil.copytree if src.is_dir() else shutil.copy)(src, tmp_path / item)
    env = {k: v for k, v in os.environ.items() if k != "VTOLSTUDY_SLURM_ACCOUNT"}
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--profile", "profiles/slurm", "results/data_check.json"],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "VTOLSTUDY_SLURM_ACCOUNT, which is unset" in text, text[-2000:]
    assert "Traceback" not in text and not (tmp_path / "results/data_check.json").exists()   # nothing submitted
