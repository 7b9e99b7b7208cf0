"""The pipeline benchmark's helpers (benchmarks/bench_pipeline.py): the LQR-weight edit changes exactly
one value, every scripted rule is found with its benchmark file, the import probe runs."""
import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("bench_pipeline", REPO / "benchmarks" / "bench_pipeline.py")
bench = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bench)


def test_lqr_edit_changes_only_the_vertigo_q_weight(tmp_path):
    cfg = tmp_path / "config.yaml"
    shutil.copy(REPO / "config" / "config.yaml", cfg)
    before = yaml.safe_load(cfg.read_text())
    label = bench.edit_lqr_weight(cfg)
    after = yaml.safe_load(cfg.read_text())
    q0 = before["vertigo"]["lqr"]["Q_diag"]["q"]
    assert after["vertigo"]["lqr"]["Q_diag"]["q"] == round(q0 * 1.1, 12) != q0
    assert after["ducted"] == before["ducted"]
    after["vertigo"]["lqr"]["Q_diag"]["q"] = q0
    assert after == before
    assert "vertigo.lqr.Q_diag.q" in label


def test_every_scripted_rule_has_a_benchmark_file_pattern():
    rules = bench.rule_files(REPO)
    scripted = {r: e for r, e in rules.items() if e["script"]}
    assert {"trim", "lqr", "modes", "validate", "sim_pitch_pulse"} <= set(scripted)
    # verify has no output on purpose (it runs every time it is asked for); a benchmark file would
    # become its output and stop it from running again
    assert [r for r, e in scripted.items() if not e.get("benchmark") and r != "verify"] == []
    for rule, e in scripted.items():
        assert (REPO / e["script"]).is_file(), rule
    import re
    assert re.fullmatch(rules["lqr"]["benchmark"], "benchmarks/out/ducted/lqr.tsv")
    assert re.fullmatch(rules["lqr"]["benchmark"], "benchmarks/out/vertigo/variants/np_cg/lqr.tsv")
    assert not re.fullmatch(rules["lqr"]["benchmark"], "benchmarks/out/ducted/modes.tsv")
    assert re.fullmatch(rules["validate"]["benchmark"], "benchmarks/out/validate.tsv")
    assert re.fullmatch(rules["validate"]["benchmark"], "benchmarks/out/vertigo/variants/np_cg/validate.tsv")


def test_import_probe_imports_what_the_script_imports(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text(bench.import_probe(REPO / "workflow" / "scripts" / "modes.py"))
    text = probe.read_text()
    assert "from vtolstudy.linear.modes import modal_analysis" in text and "def main" not in text
    out = subprocess.run([sys.executable, str(probe)], cwd=REPO, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "PROBE_CPU" in out.stderr
