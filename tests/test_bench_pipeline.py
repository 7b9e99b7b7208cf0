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
    # one job per stage for every vehicle and variant (issue 27): one benchmark file per rule
    assert re.fullmatch(rules["lqr"]["benchmark"], "benchmarks/out/lqr.tsv")
    assert not re.fullmatch(rules["lqr"]["benchmark"], "benchmarks/out/vertigo/variants/np_cg/lqr.tsv")
    assert not re.fullmatch(rules["lqr"]["benchmark"], "benchmarks/out/modes.tsv")
    assert re.fullmatch(rules["validate"]["benchmark"], "benchmarks/out/validate.tsv")
    assert re.fullmatch(rules["simulate"]["benchmark"], "benchmarks/out/vertigo/simulate.tsv")


def test_import_probe_imports_what_the_script_imports(tmp_path):
    probe = tmp_path / "probe.py"
    probe.write_text(bench.import_probe(REPO / "workflow" / "scripts" / "modes.py"))
    text = probe.read_text()
    assert "from vtolstudy.linear.modes import modal_analysis" in text and "def main" not in text
    out = subprocess.run([sys.executable, str(probe)], cwd=REPO, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "PROBE_CPU" in out.stderr


def test_variant_and_report_edits_change_only_their_value(tmp_path):
    cfg = tmp_path / "config.yaml"
    shutil.copy(REPO / "config" / "config.yaml", cfg)
    before = yaml.safe_load(cfg.read_text())
    assert "delta_x" in bench.edit_variant_override(cfg)
    mid = yaml.safe_load(cfg.read_text())
    old = before["vertigo"]["variants"]["thrust_command"]["lqr"]["R_diag"]["delta_x"]
    assert mid["vertigo"]["variants"]["thrust_command"]["lqr"]["R_diag"]["delta_x"] == round(old * 1.1, 12) != old
    assert mid["vertigo"]["lqr"] == before["vertigo"]["lqr"]
    bench.edit_report_title(cfg)
    after = yaml.safe_load(cfg.read_text())
    assert after["report"]["title"] == before["report"]["title"] + " (edited)"
    after["report"]["title"] = before["report"]["title"]
    after["vertigo"]["variants"]["thrust_command"]["lqr"]["R_diag"]["delta_x"] = old
    assert after == before


def test_goal_figures_pick_the_measured_value_and_say_whether_it_is_met():
    stats = lambda v: {"min": v, "median": v, "max": v}
    result = {"scenarios": {"cold": {"wall_s": stats(70.0), "cpu_s": stats(80.0), "html_s": stats(None)},
                            "variant_edit": {"wall_s": stats(9.0), "cpu_s": stats(8.0), "html_s": stats(7.5)}},
              "rules": {"sim_a": {"rule": "simulate", "process_cpu_s": stats(0.8), "cpu_s": stats(0.5)},
                        "sim_b": {"rule": "variant_simulate", "process_cpu_s": stats(1.4), "cpu_s": stats(1.0)},
                        "pdf": {"rule": "report_pdf", "process_cpu_s": stats(None), "cpu_s": stats(2.0)}}}
    goals = {g["goal"]: g for g in bench.goal_figures(result)}
    assert goals["cold study wall"]["measured_s"] == 70.0 and goals["cold study wall"]["met"] is False
    assert goals["cold study CPU"]["met"] is True
    assert goals["variant override edit -> report.html"]["measured_s"] == 7.5
    sim = goals["simulation of any variant (CPU, largest)"]
    assert sim["measured_s"] == 1.4 and sim["met"] is False                  # the largest job, not the sum
    assert goals["report_pdf (CPU)"]["measured_s"] == 2.0                    # falls back to Snakemake's figure
    assert goals["no-op"]["measured_s"] is None and goals["no-op"]["met"] is None


def test_goal_figures_of_the_batched_chain_jobs_and_variants():
    """Issue 27: the job count, the cost of one more variant and each variant's simulation inside the
    batched simulate job (its BATCH_ITEM log lines)."""
    stats = lambda v: {"min": v, "median": v, "max": v}
    result = {"scenarios": {"cold": {"wall_s": stats(50.0), "cpu_s": stats(80.0), "html_s": stats(None), "jobs": 30},
                            "cold_variant": {"wall_s": stats(52.0), "cpu_s": stats(82.5), "html_s": stats(None),
                                             "jobs": 30}},
              "rules": {"simulate": {"rule": "simulate", "process_cpu_s": stats(9.0), "cpu_s": stats(9.0)}},
              "batch_items": {"simulate": [{"variant": "default", "cpu_s": 0.6}, {"variant": "np_cg", "cpu_s": 0.9}]},
              "tests": {"fast": 42.0}}
    goals = {g["goal"]: g for g in bench.goal_figures(result)}
    assert goals["cold study jobs (count)"]["measured_s"] == 30 and goals["cold study jobs (count)"]["met"] is True
    assert goals["one more variant: cold CPU added"]["measured_s"] == 2.5
    assert goals["one more variant: jobs added (count)"]["measured_s"] == 0
    assert goals["simulation of any variant (CPU, largest)"]["measured_s"] == 0.9   # the item, not the job
    assert goals["fast test subset (wall)"]["met"] is True and goals["README test command (wall)"]["met"] is None


def test_batch_items_are_read_from_the_jobs_logs(tmp_path):
    log = tmp_path / "logs" / "vertigo" / "simulate.log"
    log.parent.mkdir(parents=True)
    log.write_text("INFO simulate: BATCH_ITEM rule=simulate variant=default output=results/vertigo/sim_transition.nc "
                   "cpu_s=0.512 computed\nINFO simulate: BATCH_ITEM rule=simulate variant=np_cg "
                   "output=results/vertigo/variants/np_cg/sim_transition.nc cpu_s=0.004 kept\n")
    items = bench.read_batch_items(tmp_path)
    assert [(x["variant"], x["cpu_s"]) for x in items["simulate"]] == [("default", 0.512), ("np_cg", 0.004)]
