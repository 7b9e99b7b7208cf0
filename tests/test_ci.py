""".ci/run runs the README Quickstart's two command lines in order (the study, then the tests) and
fails when either fails, pytest's exit 5 (nothing collected) included.  Checked on a copy of .ci/
beside a README whose two commands only record that they ran."""
import os
import shutil
import stat
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def run_ci(tmp_path, study: str, test: str) -> tuple[subprocess.CompletedProcess, list[str]]:
    shutil.copytree(ROOT / ".ci", tmp_path / ".ci")
    (tmp_path / "README.md").write_text(f"# x\n\n## Quickstart\n\n```bash\n{study}\n{test}\n```\n")
    bin_ = tmp_path / "bin"
    bin_.mkdir()
    fake = bin_ / "chromium"                       # the script installs chromium only when it is missing
    fake.write_text("#!/bin/sh\nexit 0\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    env = {**os.environ, "PATH": f"{bin_}{os.pathsep}{os.environ['PATH']}"}
    res = subprocess.run(["bash", str(tmp_path / ".ci" / "run")], capture_output=True, text=True, env=env,
                         timeout=60)
    log = tmp_path / "order.txt"
    return res, (log.read_text().split() if log.exists() else [])


STUDY_OK = "echo study >> order.txt && mkdir -p report && touch report/report.html report/report.pdf"


def test_ci_runs_the_study_then_the_tests(tmp_path):
    res, order = run_ci(tmp_path, STUDY_OK, "echo tests >> order.txt")
    assert res.returncode == 0, res.stdout + res.stderr
    assert order == ["study", "tests"]


@pytest.mark.parametrize("study, test, ran", [
    ("echo study >> order.txt && exit 3", "echo tests >> order.txt", ["study"]),   # a failed study stops CI
    (STUDY_OK, "echo tests >> order.txt && exit 1", ["study", "tests"]),            # a failed test fails it
    (STUDY_OK, "echo tests >> order.txt && exit 5", ["study", "tests"]),            # pytest: nothing collected
    ("echo study >> order.txt", "echo tests >> order.txt", ["study"]),              # no report built
])
def test_ci_fails_when_a_step_fails(tmp_path, study, test, ran):
    res, order = run_ci(tmp_path, study, test)
    assert res.returncode != 0
    assert order == ran
