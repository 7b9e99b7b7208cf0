"""Workflow conventions: every rule has a software environment, threads and resources; lint is clean."""
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _rules():
    for f in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        for block in re.split(r"(?m)^(?=rule \w+:)", f.read_text()):
            m = re.match(r"rule (\w+):", block)
            if m and m.group(1) != "all":
                yield f.name, m.group(1), block


def test_every_rule_declares_environment_threads_and_resources():
    rules = list(_rules())
    assert len(rules) > 20
    for fname, name, block in rules:
        for key in ("conda:", "threads:", "resources:", "mem_mb=", "runtime="):
            assert f"{key}" in block, f"{fname}: rule {name} lacks {key}"


def test_rule_files_hold_no_functions():
    """A file with rules holds no function (snakemake --lint: "Mixed rules and functions"); helper
    files without rules (common.smk, integrity.smk: the parse-time checks) hold the functions."""
    for f in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        text = f.read_text()
        if re.search(r"(?m)^rule ", text):
            assert not re.search(r"(?m)^def ", text), f"{f.name} defines a function (belongs in common.smk)"


def test_snakemake_lint_is_clean():
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=ROOT, capture_output=True, text=True)
    assert "Congratulations, your workflow is in a good condition!" in proc.stdout + proc.stderr, proc.stdout[-3000:]


def test_snakefmt_formatting():
    proc = subprocess.run([sys.executable, "-m", "snakefmt", "--check", "Snakefile", "workflow/rules"], cwd=ROOT,
                          capture_output=True, text=True)
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
