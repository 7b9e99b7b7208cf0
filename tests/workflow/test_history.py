"""Run history on the small config: snapshot, edit one setting, rerun, read what changed.

The edit (vertigo.simulate.duration 16 -> 22 s, the small config's shortened transition run back
towards the full one) was chosen by trying on the small config: it moves the values read at the
end of the simulation and flips claims' status (e.g. the final alpha_w comes within its tolerance
and the hover time gets a value).  An LQR weight (Q_diag.u x0.1 or x10) flips nothing on the
small config since the default thrust command became the power command, so it is not the test
edit.  What the report section and the compare command list is checked against the two
validation tables compared directly here (plain pandas) and against Snakemake's own plan, not
against numbers written into the test.  Only the variant lift_polhamus is kept (the report's
lift-law figure needs it) to keep the run short.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

sys.path.insert(0, str(Path(__file__).parent))
from test_workflow import ROOT, _copy_study, _edit, planned_jobs, snakemake  # noqa: E402

pytestmark = pytest.mark.workflow

KEY = "vertigo.simulate.duration"
OLD, NEW = 16.0, 22.0


def _set(value):
    return lambda c: c["vertigo"]["simulate"].__setitem__("duration", value)


def _snapshots(folder):
    return sorted(p.name for p in (folder / "results/history").iterdir() if p.is_dir())


def _section(folder) -> str:
    html = (folder / "report/report.html").read_text()
    m = re.search(r'<section id="section-history"[^>]*>(.*?)</section>', html, re.S)
    assert m, "the report has no 'Since the previous run' section"
    return m.group(1)


def _table_ids(section: str, table_id: str, attr: str) -> list[str]:
    m = re.search(rf'<table[^>]*id="{table_id}".*?</table>', section, re.S)
    return re.findall(rf'{attr}="([^"]+)"', m.group(0)) if m else []


def _compare(folder, *args):
    proc = subprocess.run([sys.executable, str(folder / "tools/compare_runs.py"), *args], cwd=folder,
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


@pytest.fixture(scope="module")
def runs(small_study, tmp_path_factory):
    """A small study run once, then again after the edit; validation tables of both runs. The first
    run is the session's build of the small one-variant study (conftest.py: small_study), whose
    duration is OLD, copied with its .snakemake/ (mtimes kept) into this module's own folder."""
    import yaml

    folder = _copy_study(small_study, tmp_path_factory.mktemp("history") / "study")
    assert yaml.safe_load((folder / "config/config.yaml").read_text())["vertigo"]["simulate"]["duration"] == OLD
    (folder / "tools").mkdir()
    (folder / "tools/compare_runs.py").write_text((ROOT / "tools/compare_runs.py").read_text())
    first = {"snapshots": _snapshots(folder), "section": _section(folder),
             "validation": pd.read_csv(folder / "results/validation.csv", dtype={"claim_id": str})}
    _edit(folder, _set(NEW))
    planned = planned_jobs(folder) - {"snapshot", "report", "all"}
    snakemake(folder)
    second = {"snapshots": _snapshots(folder), "section": _section(folder), "planned": planned,
              "validation": pd.read_csv(folder / "results/validation.csv", dtype={"claim_id": str})}
    return folder, first, second


def test_first_run_records_one_snapshot_and_says_first_run(runs):
    folder, first, _ = runs
    assert len(first["snapshots"]) == 1 and first["snapshots"][0].startswith("0001_")
    assert 'id="history-first-run"' in first["section"]
    snap = folder / "results/history" / first["snapshots"][0]
    meta = json.loads((snap / "meta.json").read_text())
    assert meta["commit"] == "unknown"          # the temporary folder is no git checkout
    assert json.loads((snap / "config.json").read_text())["vertigo"]["simulate"]["duration"] == OLD
    assert {"calibrate", "trim", "lqr", "simulate", "validate", "check_data"} <= set(meta["rules_rerun"])


def test_edit_makes_a_second_snapshot_with_the_new_value(runs):
    folder, first, second = runs
    assert second["snapshots"][0] == first["snapshots"][0] and len(second["snapshots"]) == 2
    assert second["snapshots"][1].startswith("0002_")
    snap = folder / "results/history" / second["snapshots"][1]
    meta = json.loads((snap / "meta.json").read_text())
    assert meta["previous"] == first["snapshots"][0]
    assert {"simulate", "validate"} <= set(meta["rules_rerun"]) <= second["planned"]
    assert not set(meta["rules_rerun"]) & {"calibrate", "trim", "lqr", "bemt"}
    pointer = json.loads((folder / "results/history/latest.json").read_text())
    assert (pointer["previous"], pointer["latest"]) == tuple(second["snapshots"])


def _direct_flips(old, new):
    m = old.merge(new, on="claim_id", suffixes=("_old", "_new"))
    return set(m.loc[m["status_old"] != m["status_new"], "claim_id"])


def _direct_moves(old, new):
    m = old.merge(new, on="claim_id", suffixes=("_old", "_new")).dropna(subset=["reproduced_old", "reproduced_new"])
    d = (m["reproduced_new"] - m["reproduced_old"]).abs()
    m = m[d > 1e-9 * m[["reproduced_old", "reproduced_new"]].abs().max(axis=1)].copy()
    m["rel"] = [abs(n - o) / abs(o) if o != 0 else float("inf")
                for o, n in zip(m["reproduced_old"], m["reproduced_new"])]
    return m.sort_values(["rel", "claim_id"], ascending=[False, True])["claim_id"].tolist()


def test_report_section_names_the_edit_the_rules_the_flips_and_the_moves(runs):
    _, first, second = runs
    sec = second["section"]
    assert _table_ids(sec, "history-config-table", "data-key") == [KEY]
    row = re.search(rf'data-key="{re.escape(KEY)}">(.*?)</tr>', sec, re.S).group(1)
    assert re.findall(r'<td class="num">([^<]*)</td>', row) == ["16", "22"]
    rules = re.search(r'id="history-rules">.*?<p>(.*?)</p>', sec, re.S).group(1)
    meta = json.loads((runs[0] / "results/history" / second["snapshots"][1] / "meta.json").read_text())
    assert set(re.findall(r"<code>(\w+)</code>", rules)) == set(meta["rules_rerun"])
    flips = _direct_flips(first["validation"], second["validation"])
    # since issue 28 (SIM-OSC-DAMPED over the whole response, T-HOVER a setting) this edit flips no claim on
    # the small config: the flips table is then absent, and its rendering is checked on hand-made snapshots
    # (tests/workflow/test_history_section.py)
    assert set(_table_ids(sec, "history-flips-table", "data-history-claim")) == flips
    moves = _direct_moves(first["validation"], second["validation"])
    shown = _table_ids(sec, "history-moves-table", "data-history-claim")
    assert len(moves) > 0 and shown == moves[:len(shown)] and len(shown) == min(12, len(moves))
    assert f"{len(moves)} reproduced value(s) moved" in sec


def test_compare_command_prints_and_writes_the_same_tables(runs, tmp_path):
    folder, first, second = runs
    out = _compare(folder, "1", "2", "--out", str(tmp_path))
    assert KEY in out and "Claims whose status changed" in out
    config = pd.read_csv(tmp_path / "config.csv")
    assert config[["key", "old", "new"]].values.tolist() == [[KEY, OLD, NEW]]
    flips = pd.read_csv(tmp_path / "flips.csv", dtype={"claim_id": str})
    assert set(flips["claim_id"]) == _direct_flips(first["validation"], second["validation"])
    for r in flips.itertuples():
        assert r.new_status in out and r.claim_id in out
    moves = pd.read_csv(tmp_path / "moves.csv", dtype={"claim_id": str})
    assert moves["claim_id"].tolist() == _direct_moves(first["validation"], second["validation"])
    meta = json.loads((folder / "results/history" / second["snapshots"][1] / "meta.json").read_text())
    assert set(pd.read_csv(tmp_path / "rules.csv")["rule"]) == set(meta["rules_rerun"])
    # the current results are the latest snapshot
    same = _compare(folder, "latest", "current")
    assert "no difference" in same


def test_rerun_without_edit_makes_no_snapshot(runs):
    folder, _, second = runs
    assert planned_jobs(folder) == set()
    snakemake(folder, "-R", "snapshot", "results/history/latest.json")   # the rule itself, forced
    assert _snapshots(folder) == second["snapshots"]


def test_bad_snapshot_id_is_named(runs):
    folder = runs[0]
    proc = subprocess.run([sys.executable, "tools/compare_runs.py", "7", "latest"], cwd=folder,
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "no snapshot '7'" in proc.stderr and "Traceback" not in proc.stderr
