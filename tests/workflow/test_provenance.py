"""Issue 22 through Snakemake on a built small study: provenance checked on every run (item 1), and
the run-level faults of item 5. Each test works on a copy of the built study (mtimes preserved,
as a CI cache or a colleague's tarball keeps them), most without `.snakemake/` (Snakemake's own
metadata), and asserts the one-line reason and the jobs planned (`snakemake -n`), compared with
Snakemake's own plan where it has its metadata."""
import json
import re
import os
import shutil
import sys
from pathlib import Path

import pytest
import yaml

sys.path.insert(0, str(Path(__file__).parent))   # sibling test modules (pytest runs with --import-mode=importlib)
from test_workflow import _copy_study, _edit, planned_jobs, snakemake  # noqa: E402

pytestmark = pytest.mark.workflow


@pytest.fixture(scope="module")
def built(request, tmp_path_factory):
    """The small one-variant study, this module's own copy of the session's build (conftest.py:
    small_study; VTOLSTUDY_TEST_BUILT: reuse a built copy while developing)."""
    pre = os.environ.get("VTOLSTUDY_TEST_BUILT")
    if pre:
        return Path(pre)
    return _copy_study(request.getfixturevalue("small_study"), tmp_path_factory.mktemp("prov") / "study")


def _copy(built, dst, metadata=False):
    shutil.copytree(built, dst, symlinks=True,
                    ignore=None if metadata else shutil.ignore_patterns(".snakemake"))
    return dst


@pytest.fixture
def copy(built, tmp_path):
    """The built study copied without .snakemake/ (mtimes kept)."""
    return _copy(built, tmp_path / "copy")


def _set(key, value):
    def fn(cfg):
        node = cfg
        *head, last = key.split(".")
        for k in head:
            node = node[k]
        node[last] = value
    return fn


def _dry(folder):
    proc = snakemake(folder, "-n", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0 and "Traceback" not in text, text[-3000:]
    return text


def _prov_lines(text):
    return [ln for ln in text.splitlines() if ln.startswith("PROVENANCE:")]


def test_copy_without_metadata_plans_nothing(copy):
    """No false alarm: a faithful copy without .snakemake/ is up to date."""
    text = _dry(copy)
    assert "Nothing to be done" in text and not _prov_lines(text), text[-3000:]


def test_copy_without_metadata_reruns_what_snakemake_would_with_it(built, tmp_path):
    """The campaign's first case: one config value edited in a copy without .snakemake/. The rules
    planned equal Snakemake's own plan for the same edit in a copy that has its metadata, and the
    reason names the key and both values."""
    key, old = "vertigo.simulate.duration", None
    with_meta = _copy(built, tmp_path / "meta", metadata=True)
    without = _copy(built, tmp_path / "bare")
    old = yaml.safe_load((built / "config/config.yaml").read_text())["vertigo"]["simulate"]["duration"]
    for f in (with_meta, without):
        _edit(f, _set(key, old + 6.0))
    expected = planned_jobs(with_meta)
    text = _dry(without)
    assert planned_jobs(without) == expected and "simulate" in expected and "trim" not in expected
    assert (f"PROVENANCE: results/vertigo/sim_transition.nc was made with {key} = {old}; the config says "
            f"{old + 6.0}: rerunning simulate and what depends on it") in text, text[-3000:]


def test_unit_conversion_to_an_equal_value_reruns_nothing(built, tmp_path):
    folder = _copy(built, tmp_path / "meta", metadata=True)
    _edit(folder, _set("vertigo.params.mass", {"value": 1600, "unit": "g", "source": "paper", "ref": "001 sec. 1.0"}))
    text = _dry(folder)
    assert "Nothing to be done" in text and "1600 g converted to 1.6 kg" in text, text[-3000:]


def test_rolled_back_artifact_with_its_old_sidecar_is_rerun(copy):
    """An old artifact restored with its old sidecar after an edit: its record says the old value."""
    _edit(copy, _set("ducted.lqr.Q_diag", {"u": 10.0, "w": 4.0, "q": 8.2, "theta": 131.0}))
    text = _dry(copy)
    assert any("results/ducted/lqr.nc was made with ducted.lqr.Q_diag.u = 1.0; the config says 10.0" in ln
               for ln in _prov_lines(text)), text[-3000:]


def test_truncated_artifact_with_its_mtime_kept_is_rebuilt(copy):
    f = copy / "results/vertigo/trim.nc"
    st = f.stat()
    data = f.read_bytes()
    f.write_bytes(data[: len(data) // 2])
    os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))
    text = _dry(copy)
    assert any("results/vertigo/trim.nc has" in ln and "(truncated or replaced)" in ln for ln in _prov_lines(text))
    assert "trim" in planned_jobs(copy)


@pytest.mark.parametrize("with_sidecar", [False, True])
def test_variant_artifact_swapped_in_is_rebuilt(copy, with_sidecar):
    src = copy / "results/vertigo/variants/lift_polhamus/trim.nc"
    dst = copy / "results/vertigo/trim.nc"
    shutil.copy2(src, dst)
    side = copy / "results/vertigo/trim.nc.sha256"
    if with_sidecar:
        shutil.copy2(Path(str(src) + ".sha256"), side)
        expect = "was made as results/vertigo/variants/lift_polhamus/trim.nc"
    else:
        side.unlink()
        expect = "has no provenance record"
    text = _dry(copy)
    assert any(ln.startswith(f"PROVENANCE: results/vertigo/trim.nc {expect}") for ln in _prov_lines(text)), text[-3000:]
    assert {"trim", "linearize"} <= planned_jobs(copy)


def test_report_pdf_replaced_by_text_is_rebuilt(copy):
    (copy / "report/report.pdf").write_text("not a pdf")
    text = _dry(copy)
    assert any("report/report.pdf has" in ln for ln in _prov_lines(text)), text[-3000:]
    assert "report_pdf" in planned_jobs(copy)


def test_uq_samples_edit_reruns_the_gathered_propagation(copy):
    """n_samples edited and the chunk jobs killed (chunks gone): the gathered propagation.nc, which
    still holds the old samples, is rerun, not kept."""
    for p in (copy / "results/vertigo/uq").glob("chunk_*.nc*"):
        p.unlink()
    n = yaml.safe_load((copy / "config/config.yaml").read_text())["vertigo"]["uncertainty"]["n_samples"]
    _edit(copy, _set("vertigo.uncertainty.n_samples", n - 16))
    text = _dry(copy)
    assert any("results/vertigo/uq/propagation.nc was made with" in ln and "n_samples" in ln
               for ln in _prov_lines(text)), text[-3000:]
    assert {"uq_chunk", "uq_gather"} <= planned_jobs(copy)


def test_garbage_sidecar_verify_names_it_and_the_run_rebuilds(copy):
    (copy / "results/vertigo/modes.nc.sha256").write_text("garbage{")
    proc = snakemake(copy, "verify", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Traceback" not in text, text[-3000:]
    assert "results/vertigo/modes.nc.sha256 cannot be read" in text
    assert any("results/vertigo/modes.nc has no provenance record" in ln for ln in _prov_lines(_dry(copy)))


def test_concurrent_run_is_named_as_such(copy):
    (copy / ".snakemake").mkdir(exist_ok=True)
    me = os.getpid()   # a live process recorded with its start time, as a run records itself: "another run"
    start = open(f"/proc/{me}/stat").read().rsplit(")", 1)[1].split()[19]
    (copy / ".snakemake/vtolstudy_run.pid").write_text(f"{me} {start}\n")
    proc = snakemake(copy, "results/data_check.json", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Traceback" not in text
    assert "another run of this study (pid" in text and "IncompleteFilesException" not in text


def test_stale_pid_file_of_a_killed_run_is_ignored_and_temp_files_cleaned(copy):
    (copy / ".snakemake").mkdir(exist_ok=True)
    (copy / ".snakemake/vtolstudy_run.pid").write_text("999999999\n")    # no such process
    tmp = copy / "results/vertigo/uq/.chunk_0.nc.abc123.tmp"
    tmp.write_bytes(b"x" * 1000)
    proc = snakemake(copy, "results/data_check.json", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0, text[-3000:]
    assert "CLEANED: removed 1 temporary file(s)" in text and not tmp.exists()
    assert not (copy / ".snakemake/vtolstudy_run.pid").exists()      # released at exit


def test_data_file_edited_with_mtime_restored_is_caught_at_parse_time(copy):
    f = copy / "data/ducted/table3_transition_trim.csv"
    st = f.stat()
    f.write_text(f.read_text().replace("65.2", "66.2", 1))
    os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))
    proc = snakemake(copy, "-n", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0 and "Traceback" not in text
    assert "data file data/ducted/table3_transition_trim.csv changed: expected sha256" in text


def test_every_artifact_has_a_sidecar_with_its_provenance_and_a_group_readable_mode(built):
    from vtolstudy.claims.staleness import RECORD_VERSION

    for f in ("results/vertigo/trim.nc", "report/report.pdf", "report/report.html",
              "results/report/figures_vertigo.json", "results/vertigo/uq/propagation.nc", "results/validation.csv"):
        rec = json.loads((built / (f + ".sha256")).read_text())
        assert rec["version"] == RECORD_VERSION and rec["file"] == f and rec["params"] is not None, f
        assert (built / f).stat().st_mode & 0o044 == 0o044, f"{f}: not group/world readable (umask 022)"


def test_snapshot_records_the_uncertainty_stage(built):
    latest = json.loads((built / "results/history/latest.json").read_text())["latest"]
    arts = json.loads((built / "results/history" / latest / "artifacts.json").read_text())
    assert {"results/vertigo/uq/propagation.nc", "results/vertigo/uq/sobol.nc"} <= set(arts)


def test_copy_without_metadata_edit_run_for_real_and_the_report_says_why(copy):
    """The issue's closing scenario, run: the jobs that ran are the planned ones, the report's
    Provenance table says why, and the next run has nothing to do."""
    key = "vertigo.simulate.duration"
    old = yaml.safe_load((copy / "config/config.yaml").read_text())["vertigo"]["simulate"]["duration"]
    _edit(copy, _set(key, old + 6.0))
    planned = planned_jobs(copy)
    proc = snakemake(copy)
    # Snakemake's "rule X:" blocks, or the quiet terminal's "[ k/n] X  outputs" lines (issue 30)
    text = proc.stdout + proc.stderr
    ran = {ln.split()[1].rstrip(":") for ln in text.splitlines() if ln.startswith(("rule ", "localrule "))}
    ran |= set(re.findall(r"^\[\s*\d+/\d+\]\s+(\w+)", text, re.M))
    assert ran - {"all"} == planned - {"all"}, (ran, planned)
    html = (copy / "report/report.html").read_text()
    assert "rebuilt because" in html
    assert (f"results/vertigo/sim_transition.nc was made with {key} = {old}; the config says {old + 6.0}") in html
    assert "Nothing to be done" in _dry(copy)
