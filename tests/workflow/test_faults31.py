"""Issue 31 through Snakemake on a built small study: code is an input (a library edit reruns the
jobs that imported the module, and what follows; a report-module edit reruns only the report; a
comment-only edit reruns nothing when the folder remembers the module's versions), provenance by
content (a same-size artifact swapped in, mtime kept), the faults that hung or lost data (a FIFO
as a sidecar, a stale pid file of an unrelated process, the temp-file cleaner, a failed rerun),
deleted bookkeeping outputs rebuilt, the tolerance policy, plausible physics, every entry point
the same. Every run here puts the copy's own package first on PYTHONPATH, so that the jobs import
the copy's vtolstudy (as a user's checkout does), not the editable install of the test's venv."""
import json
import os
import shutil
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

sys.path.insert(0, str(Path(__file__).parent))   # sibling test modules (pytest runs with --import-mode=importlib)
from test_workflow import ROOT, _copy_project, _copy_study, _edit, _one_variant, _small_config  # noqa: E402

pytestmark = pytest.mark.workflow


def sm(folder, *args, timeout=900, check=False):
    env = {**os.environ, "PYTHONPATH": str(folder)}
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", *args], cwd=folder, env=env,
                          capture_output=True, text=True, timeout=timeout)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


@pytest.fixture(scope="module")
def built(request, tmp_path_factory):
    """The small one-variant study built with the copy's own package: this module's own copy of the
    session's build (conftest.py: small_study; VTOLSTUDY_TEST_BUILT31: reuse one)."""
    pre = os.environ.get("VTOLSTUDY_TEST_BUILT31")
    if pre:
        return Path(pre)
    return _copy_study(request.getfixturevalue("small_study"), tmp_path_factory.mktemp("f31") / "study")


def _copy(built, dst, metadata=True):
    shutil.copytree(built, dst, symlinks=True, ignore=None if metadata else shutil.ignore_patterns(".snakemake"))
    return dst


@pytest.fixture
def copy(built, tmp_path):
    """The built study copied with its .snakemake/ (mtimes kept)."""
    return _copy(built, tmp_path / "copy")


def _text(proc):
    return proc.stdout + proc.stderr


def _dry(folder):
    proc = sm(folder, "-n")
    text = _text(proc)
    assert proc.returncode == 0 and "Traceback" not in text, text[-3000:]
    return text


def _planned(text):
    if "Nothing to be done" in text:
        return set()
    import re

    table = text.split("Job stats:", 1)[1].split("total", 1)[0]
    return {m.group(1) for m in re.finditer(r"^(\w+)\s+\d+\s*$", table, re.M)} - {"all"}


def _prov(text):
    return [ln for ln in text.splitlines() if ln.startswith("PROVENANCE:")]


def _replace(path: Path, old: str, new: str):
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))


# ---------------------------------------------------------------- item 1: code is an input
def test_sidecars_record_the_modules_their_job_imported(built):
    rec = json.loads((built / "results/vertigo/trim.nc.sha256").read_text())
    mods = rec["modules"]
    assert "vtolstudy/vertigo/aero.py" in mods and "workflow/scripts/_common.py" in mods, sorted(mods)
    assert not any(m.startswith("report/") for m in mods)          # trim does not import the report
    assert isinstance(rec["mtime_ns"], int)
    rep = json.loads((built / "report/report.html.sha256").read_text())["modules"]
    assert "report/build.py" in rep


def test_library_edit_reruns_its_stage_and_what_follows(copy):
    """Case C34: the drag polar x 1.5 in vtolstudy/vertigo/aero.py. Before issue 31 only snapshot and
    the report were planned (the commit's '+dirty'); now every job that imported aero.py, named in
    one line, and what depends on them."""
    _replace(copy / "vtolstudy/vertigo/aero.py", "return coef.CD0 + coef.Ki * np.asarray(CL) ** 2",
             "return 1.5 * (coef.CD0 + coef.Ki * np.asarray(CL) ** 2)")
    text = _dry(copy)
    lines = [ln for ln in _prov(text) if "vtolstudy/vertigo/aero.py changed since" in ln]
    assert len(lines) == 1, _prov(text)
    planned = _planned(text)
    assert {"trim", "linearize", "lqr", "validate", "report_html"} <= planned, planned
    # the ducted fan's own stages do not import it (its pitch pulse reads the lqr job's output, which
    # covers every vehicle since issue 27, so it is planned through that job, not through aero.py)
    assert not {"bemt", "trim_hover", "hover_linear", "ducted_audit"} & planned, planned


def test_workflow_helper_edit_reruns_the_dynamic_stages(copy):
    """Case N38: a shared helper of workflow/scripts (not a stage's script) edited."""
    f = copy / "workflow/scripts/_vertigo.py"
    f.write_text(f.read_text() + "\nHELPER_EDIT = 1.1\n")
    text = _dry(copy)
    assert any("workflow/scripts/_vertigo.py changed since" in ln for ln in _prov(text)), _prov(text)
    assert "trim_hover" not in _planned(text)


def test_report_module_edit_reruns_only_the_report(copy):
    _replace(copy / "report/verdicts.py", "    return V.label(row).cause", "    return str(V.label(row).cause)")
    text = _dry(copy)
    planned = _planned(text)
    assert any("report/verdicts.py changed since" in ln for ln in _prov(text)), _prov(text)
    assert "report_html" in planned and planned <= {"report_figures", "report_figure_files", "report_html",
                                                    "report_pdf"}, planned


def test_comment_only_edit_reruns_nothing_in_a_folder_that_saw_the_module(copy):
    """A comment (and blank lines) added to a library module: the bytes differ, the AST does not.
    The folder's .snakemake/vtolstudy_code/ holds the digest of the version the jobs imported, so
    the check knows it is the same program: nothing reruns."""
    f = copy / "vtolstudy/vertigo/aero.py"
    f.write_text("# a comment added by a reader\n\n" + f.read_text().replace("\n\n\n", "\n\n\n# note\n", 1))
    text = _dry(copy)
    assert "Nothing to be done" in text and not _prov(text), text[-3000:]


def test_comment_only_edit_reruns_without_the_folder_memory(built, tmp_path):
    """Without .snakemake/ (a copied study) the old version's digest is unknown: it reruns, on the
    side of recomputing."""
    folder = _copy(built, tmp_path / "bare", metadata=False)
    f = folder / "vtolstudy/vertigo/aero.py"
    f.write_text("# a comment\n" + f.read_text())
    text = _dry(folder)
    assert any("vtolstudy/vertigo/aero.py changed since" in ln for ln in _prov(text)), text[-3000:]


# ---------------------------------------------------------------- item 2: provenance by content
def test_same_size_variant_artifact_swapped_in_is_caught(copy):
    """Case N03 (and N01): another artifact of exactly the same size put in place, mtime kept."""
    src, dst = copy / "results/vertigo/variants/lift_polhamus/trim.nc", copy / "results/vertigo/trim.nc"
    data = bytearray(dst.read_bytes())
    other = src.read_bytes()
    st = dst.stat()
    if len(other) == len(data):
        dst.write_bytes(other)
    else:   # same size by construction: one byte of the data flipped in the middle of the file
        data[len(data) // 2] ^= 0xFF
        dst.write_bytes(bytes(data))
    os.utime(dst, ns=(st.st_atime_ns, st.st_mtime_ns))
    text = _dry(copy)
    assert any(ln.startswith("PROVENANCE: results/vertigo/trim.nc changed since rule trim wrote it")
               for ln in _prov(text)), text[-3000:]
    assert {"trim", "linearize"} <= _planned(text)


# ---------------------------------------------------------------- hangs and losses
def test_fifo_as_sidecar_is_named_not_a_hang(copy):
    side = copy / "results/vertigo/trim.nc.sha256"
    side.unlink()
    os.mkfifo(side)
    proc = sm(copy, "-n", timeout=120)
    text = _text(proc)
    assert proc.returncode != 0 and "Traceback" not in text
    assert "results/vertigo/trim.nc.sha256 is a FIFO (named pipe)" in text, text[-2000:]


def test_stale_pid_file_of_an_unrelated_live_process_is_ignored(copy):
    """Case N34: the pid file names pid 1 (alive, not this study's run)."""
    (copy / ".snakemake/vtolstudy_run.pid").write_text("1\n")
    proc = sm(copy, "results/data_check.json")
    assert proc.returncode == 0 and "another run" not in _text(proc), _text(proc)[-2000:]


def test_live_run_is_named_with_its_pid_file(copy):
    me = os.getpid()
    start = open(f"/proc/{me}/stat").read().rsplit(")", 1)[1].split()[19]
    (copy / ".snakemake/vtolstudy_run.pid").write_text(f"{me} {start}\n")
    proc = sm(copy, "results/data_check.json")
    text = _text(proc)
    assert proc.returncode != 0 and f"another run of this study (pid {me}, recorded in .snakemake/vtolstudy_run.pid)" \
        in text, text[-2000:]


def test_cleaner_removes_only_the_pipelines_temp_files(copy):
    """Case N35: a user's .mynotes.tmp and report/.draft.tmp stay; a killed job's temp files go."""
    mine = [copy / "results/.mynotes.tmp", copy / "report/.draft.tmp", copy / "results/vertigo/.x.abcdefgh.tmp"]
    theirs = [copy / "results/vertigo/.trim.nc.abc12_yz.tmp", copy / "results/vertigo/.lqr.nc.sha256.4242.tmp"]
    for p in mine + theirs:
        p.write_text("notes")
    (copy / "results/history/.0002_0123456789ab.77.tmp").mkdir()
    proc = sm(copy, "results/data_check.json")
    assert proc.returncode == 0, _text(proc)[-2000:]
    assert "CLEANED: removed 3 temporary file(s)" in _text(proc)
    assert all(p.exists() for p in mine) and not any(p.exists() for p in theirs)


@pytest.mark.parametrize("rel", ["results/history/latest.json", "results/report/figures_vertigo.json"])
def test_deleted_bookkeeping_output_is_rebuilt(copy, rel):
    """Case N30: deleting the history pointer or a figure manifest plans its rule."""
    (copy / rel).unlink()
    planned = _planned(_dry(copy))
    assert ("snapshot" if "history" in rel else "report_figures") in planned, planned


def test_failed_rerun_keeps_the_last_good_output(copy):
    """Cases N02/N50: lqr.nc edited (not its sidecar): schedule_check's input guard fails the job,
    and Snakemake had removed the previous schedule_check.nc before it started. It is put back."""
    target = copy / "results/vertigo/schedule_check.nc"
    before = target.read_bytes()
    lqr = copy / "results/vertigo/lqr.nc"
    with open(lqr, "ab") as f:
        f.write(b"\0")
    proc = sm(copy, "--allowed-rules", "schedule_check", "--forcerun", "schedule_check", "--",
              "results/vertigo/schedule_check.nc")
    text = _text(proc)
    assert proc.returncode != 0 and "does not match the sha256 its producer recorded" in text, text[-3000:]
    # put back by the project's backup (RESTORED:) or, for the batched rules' update() outputs (issue 27),
    # by Snakemake itself ("Restored previous version of ... (updating job failed)")
    assert ("RESTORED:" in text or "Restored previous version of" in text) and \
        "results/vertigo/schedule_check.nc" in text, text[-3000:]
    assert target.read_bytes() == before and (copy / "results/vertigo/schedule_check.nc.sha256").is_file()


# ---------------------------------------------------------------- item 4: the tolerance from the claim
def _claims(folder, cid, **cells):
    import csv

    p = folder / "data/published/claims_vertigo.csv"
    with open(p, newline="") as f:
        rows = list(csv.DictReader(f))
        cols = list(rows[0])
    for r in rows:
        if r["claim_id"] == cid:
            r.update(cells)
    with open(p, "w", newline="") as f:
        w = csv.DictWriter(f, cols, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    subprocess.run([sys.executable, "tools/build_datapackage.py"], cwd=folder, check=True, capture_output=True)


def test_tolerance_raised_on_a_grid_claim_is_refused(project):
    """Case C16: V001-VR-MIN-V's tolerance 0.1 -> 0.5 m/s with the package rebuilt."""
    _claims(project, "V001-VR-MIN-V", tolerance="0.5")
    proc = sm(project, "-n")
    text = _text(proc)
    assert proc.returncode != 0 and "Traceback" not in text
    assert "claim 'V001-VR-MIN-V': tolerance 0.5 m s-1 is wider than rule G allows" in text, text[-2000:]


def test_printed_claim_relabelled_approximate_is_refused(project):
    import csv

    rows = {r["claim_id"]: r for r in csv.DictReader(open(project / "data/published/claims_vertigo.csv"))}
    reason = rows["V001-REG-ALPHA13"]["tolerance_reason"]
    _claims(project, "V001-REG-ALPHA13", tolerance="2", tolerance_reason="A:" + reason[2:])
    text = _text(sm(project, "-n"))
    assert "claim 'V001-REG-ALPHA13': rule A needs the paper's hedge quoted" in text, text[-2000:]


# ---------------------------------------------------------------- item 5 and 7: physics, entry points
@pytest.fixture
def project(tmp_path):
    _copy_project(tmp_path)
    shutil.copytree(ROOT / "tools", tmp_path / "tools", ignore=shutil.ignore_patterns("__pycache__"))
    return tmp_path


def _set(folder, key, value):
    def fn(cfg):
        node = cfg
        *head, last = key.split(".")
        for k in head:
            node = node[k]
        node[last] = value
    _edit(folder, fn)


@pytest.mark.parametrize("key,value,expect", [
    ("vertigo.params.rho", 1225, "config vertigo.params.rho: 1225 kg m-3 is implausible"),
    ("vertigo.params.g", 98.1, "config vertigo.params.g: 98.1 m s-2 is implausible"),
    ("vertigo.params.wingspan", 65, "config vertigo.params.wingspan: 65 m is implausible"),
    ("vertigo.params.elevon_limit", 3000, "config vertigo.params.elevon_limit: 3000 degree is implausible"),
    ("vertigo.trim.V_stop", 130.0, "config vertigo.trim.V_stop: 130 m s-1 is implausible"),
    ("ducted.hover.mass", 9000, "config ducted.hover.mass"),   # outside its own bounds, named first
])
def test_absurd_physics_refused_in_one_line(project, key, value, expect):
    """Case N13, one key at a time."""
    node = yaml.safe_load((project / "config/config.yaml").read_text())
    for k in key.split("."):
        node = node[k]
    _set(project, key, {**node, "value": value} if isinstance(node, dict) else value)
    proc = sm(project, "-n")
    text = _text(proc)
    errors = [ln for ln in text.splitlines() if ln.startswith("ERROR")]
    assert proc.returncode != 0 and len(errors) == 1 and expect in errors[0], text[-2000:]


def test_implausible_value_with_an_override_is_accepted(project):
    node = yaml.safe_load((project / "config/config.yaml").read_text())["vertigo"]["params"]["rho"]
    _set(project, "vertigo.params.rho", {**node, "value": 0.2, "plausible_override": "a Mars-like density study"})
    proc = sm(project, "-n")
    assert proc.returncode == 0 and not any(ln.startswith("ERROR") for ln in _text(proc).splitlines()), \
        _text(proc)[-2000:]


def _cli(folder, *args):
    env = {**os.environ, "PYTHONPATH": str(folder)}
    return subprocess.run([sys.executable, "-m", "vtolstudy_cli", *args], cwd=folder, env=env,
                          capture_output=True, text=True, timeout=300)


def test_vtolstudy_run_refuses_yte_configfile_before_its_code_runs(project):
    """Case N36: `vtolstudy run` goes through tools/run.py."""
    (project / "t.yaml").write_text('__use_yte__: true\n?__import__("os").system("touch MARK"): 1\n')
    proc = _cli(project, "run", "--configfile", "t.yaml", "-n")
    assert proc.returncode != 0 and "t.yaml: __use_yte__" in _text(proc), _text(proc)[-2000:]
    assert not (project / "MARK").exists()


def test_dotted_config_key_gets_one_line(project):
    """Case N41."""
    proc = _cli(project, "run", "-n", "--config", "vertigo.trim.V_step=-1")
    text = _text(proc)
    assert proc.returncode != 0 and "Traceback" not in text
    assert "--config vertigo.trim.V_step=-1: Snakemake's --config takes KEY=VALUE with a top-level key" in text


def test_yaml_exponent_spelling_is_explained(project):
    """Case N15: 1.0e6 is text to PyYAML (YAML 1.1)."""
    p = project / "config/config.yaml"
    _replace(p, "mass:          {value: 1.6,", "mass:          {value: 1.6e0,")
    text = _text(sm(project, "-n"))
    assert "'1.6e0' was read as text, not a number: YAML 1.1 (PyYAML) needs a dot and a signed exponent, " \
           "e.g. 1.6e+0" in text, text[-2000:]


def test_missing_claims_column_is_named(project):
    """Case N20: the column, not the first row."""
    import csv

    p = project / "data/published/claims_vertigo.csv"
    rows = list(csv.DictReader(open(p, newline="")))
    cols = [c for c in rows[0] if c != "tolerance_reason"]
    with open(p, "w", newline="") as f:
        w = csv.DictWriter(f, cols, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    subprocess.run([sys.executable, "tools/build_datapackage.py"], cwd=project, check=True, capture_output=True)
    text = _text(sm(project, "-n"))
    assert "column(s) 'tolerance_reason' missing from the header" in text, text[-2000:]


# ---------------------------------------------------------------- item 3: the reproduction audit
def test_verify_rebuild_catches_a_forged_pair(copy):
    """Case N07: trim.nc's power x 0.8 with its sidecar's sha256, size and mtime updated passes the
    sidecar checks; recomputing it in a scratch copy does not."""
    import hashlib

    import xarray as xr

    f = copy / "results/vertigo/trim.nc"
    with xr.open_dataset(f) as ds:
        forged = ds.load()
    forged["power"] = forged["power"] * 0.8
    tmp = copy / "forged.nc"
    forged.to_netcdf(tmp, engine="netcdf4")
    shutil.move(tmp, f)
    side = copy / "results/vertigo/trim.nc.sha256"
    rec = json.loads(side.read_text())
    st = f.stat()
    rec.update(sha256=hashlib.sha256(f.read_bytes()).hexdigest(), bytes=st.st_size, mtime_ns=st.st_mtime_ns)
    side.write_text(json.dumps(rec, sort_keys=True) + "\n")
    # the sidecar is no signature: trim.nc itself passes the parse-time check (its consumers rerun)
    assert not any(ln.startswith("PROVENANCE: results/vertigo/trim.nc ") for ln in _prov(_dry(copy)))
    proc = _cli(copy, "verify", "--rebuild", "results/vertigo/trim.nc")
    text = _text(proc)
    assert proc.returncode == 1 and "ERROR: verify --rebuild: 1 of 1 artifact(s) differ" in text, text[-3000:]
    assert "power" in text


# ---------------------------------------------------------------- item 8: cluster-ready, tested
SUBMIT = '''#!/usr/bin/env python3
"""Local stand-in for a scheduler's submit command: start the job script as its own process (its own
session, as a batch system would), log the submission, print the job id."""
import subprocess, sys
from pathlib import Path
job = sys.argv[-1]
here = Path(__file__).parent
out = open(here / "cluster_logs" / (Path(job).name + ".out"), "w")
p = subprocess.Popen(["bash", job], stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
with open(here / "submitted.log", "a") as f:
    f.write(f"{p.pid} {Path(job).name}\\n")
print(p.pid)
'''


def test_whole_study_through_the_cluster_generic_executor_equals_the_local_run(built, tmp_path):
    """The small study (the module's local build is the reference) run again from scratch through
    Snakemake's cluster-generic executor, every non-local job submitted as its own process by a local
    submit script: every artifact and the validation table equal the local run's, value by value
    (tools/compare_artifacts.py; provenance attributes such as the commit are not compared)."""
    folder = tmp_path / "cluster"
    _copy_project(folder)
    _edit(folder, _small_config)
    _edit(folder, _one_variant)
    (folder / "cluster_logs").mkdir()
    (folder / "submit.py").write_text(SUBMIT)
    proc = sm(folder, "--executor", "cluster-generic", "--cluster-generic-submit-cmd", f"{sys.executable} submit.py",
              "--jobs", "2", "--latency-wait", "30", timeout=3600)
    assert proc.returncode == 0, _text(proc)[-3000:]
    submitted = [ln for ln in (folder / "submitted.log").read_text().splitlines() if ln.strip()]
    assert len({ln.split()[0] for ln in submitted}) == len(submitted) >= 20    # one process per job
    cmp = subprocess.run([sys.executable, str(ROOT / "tools/compare_artifacts.py"), str(built / "results"),
                          str(folder / "results")], capture_output=True, text=True)
    assert cmp.returncode == 0, cmp.stdout[-3000:]
    assert "identical" in cmp.stdout and (folder / "report/report.html").is_file()
