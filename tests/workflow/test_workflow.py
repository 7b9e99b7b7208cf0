"""Workflow tests: Snakemake on a small config in a temporary folder."""
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[2]
ITEMS = ("Snakefile", "config", "data", "workflow", "report", "vtolstudy")

pytestmark = pytest.mark.workflow


def _copy_project(dst: Path):
    dst.mkdir(parents=True, exist_ok=True)
    for item in ITEMS:
        src = ROOT / item
        if src.is_dir():
            shutil.copytree(src, dst / item, ignore=shutil.ignore_patterns("report.html", "report.pdf",
                                                                          "screenshot*.png", "__pycache__"))
        else:
            shutil.copy(src, dst / item)


def _small_config(cfg: dict) -> dict:
    cfg["vertigo"]["trim"]["V_step"] = 0.5          # 27 points instead of 66
    cfg["vertigo"]["simulate"]["duration"] = 16.0
    cfg["vertigo"]["simulate"]["rtol"] = 1e-6
    cfg["vertigo"]["simulate"]["atol"] = 1e-8
    cfg["ducted"]["hover"]["theta_step"] = 1.0
    # two model variants besides the default: the other lift law (the report's lift-law figure) and one
    # that shares the default's trim (reuse of upstream artifacts)
    cfg["vertigo"]["variants"] = {k: v for k, v in cfg["vertigo"]["variants"].items()
                                  if k in ("default", "lift_polhamus", "np_cg")}
    cfg["vertigo"]["uncertainty"].update({"n_samples": 64, "chunks": 2})   # the uq stage, small
    cfg["vertigo"]["uncertainty"]["sobol"].update({"base_samples": 16, "bootstrap": 20})
    return cfg


def _one_variant(cfg: dict) -> dict:
    """The small config's variants cut to the default and lift_polhamus (the report's lift-law figure
    needs it): the study of test_provenance, test_faults31 and test_history, built once per session
    (tests/workflow/conftest.py: small_study)."""
    cfg["vertigo"]["variants"] = {k: v for k, v in cfg["vertigo"]["variants"].items()
                                  if k in ("default", "lift_polhamus")}
    return cfg


def _copy_study(built: Path, dst: Path, metadata: bool = True) -> Path:
    """A built study copied (mtimes kept, symlinks as links), with Snakemake's .snakemake/ or without."""
    shutil.copytree(built, dst, symlinks=True, ignore=None if metadata else shutil.ignore_patterns(".snakemake"))
    return dst


def _edit(folder: Path, fn):
    path = folder / "config" / "config.yaml"
    cfg = yaml.safe_load(path.read_text())
    fn(cfg)
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))


def snakemake(folder: Path, *args, check=True):
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", *args], cwd=folder,
                          capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


def planned_jobs(folder: Path) -> set:
    """Rules a dry run would execute (from Snakemake's job-stats table)."""
    out = snakemake(folder, "-n").stdout
    if "Nothing to be done" in out:
        return set()
    table = out.split("Job stats:", 1)[1].split("total", 1)[0]
    return {m.group(1) for m in re.finditer(r"^(\w+)\s+\d+\s*$", table, re.M)} - {"all"}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    folder = tmp_path_factory.mktemp("study")
    _copy_project(folder)
    _edit(folder, _small_config)
    snakemake(folder)
    return folder


def test_pipeline_builds_every_artifact(built):
    for f in ("results/data_check.json", "results/vertigo/aero.nc", "results/vertigo/trim.nc",
              "results/vertigo/identified.nc", "results/vertigo/linear.nc", "results/vertigo/modes.nc",
              "results/vertigo/lqr.nc", "results/vertigo/sim_transition.nc", "results/ducted/bemt.nc",
              "results/ducted/trim_hover.nc", "results/ducted/modes.nc", "results/validation.csv",
              "report/report.html", "report/report.pdf"):
        assert (built / f).is_file(), f
    with xr.open_dataset(built / "results/vertigo/trim.nc") as trim:
        assert trim.sizes["V"] == 27 and float(trim.V[-1]) == 13.0
        assert trim["V"].attrs["units"] == "m s-1"
        assert bool(trim["converged"].all()) and float(trim["residual"].max()) <= 1e-10
        for key in ("rho", "mass", "g", "disk_area", "reference_area", "git_commit", "config_sha256",
                    "input_sha256", "package_versions", "Conventions"):
            assert key in trim.attrs
    with xr.open_dataset(built / "results/vertigo/modes.nc") as modes, \
            xr.open_dataset(built / "results/vertigo/linear.nc") as lin:
        import numpy as np
        for i in range(lin.sizes["V"]):
            ev = np.sort_complex(np.linalg.eigvals(lin["A"].values[i]))
            stored = np.sort_complex(modes["eig_real"].values[i] + 1j * modes["eig_imag"].values[i])
            assert np.allclose(ev, stored, atol=1e-9)


def test_every_variable_has_units_and_long_name(built):
    """units, or for a variable of per-element units units_variable / units_comment (vtolstudy.claims.cf)."""
    missing = []
    for f in sorted((built / "results").glob("*/*.nc")):
        with xr.open_dataset(f) as ds:
            for v in list(ds.variables):
                attrs = set(ds[v].attrs)
                if "long_name" not in attrs or not attrs & {"units", "units_variable", "units_comment"}:
                    missing.append(f"{f.parent.name}/{f.name}:{v}")
            assert ds.attrs.get("Conventions", "").startswith("CF"), f
    assert not missing, missing


def test_headline_in_the_report_equals_the_validation_counts(built):
    """The HTML headline is summary()'s sentence and its numbers are the counts of validation.csv
    (role validation, kind quantitative or qualitative); structural claims are not in them."""
    import pandas as pd
    val = pd.read_csv(built / "results/validation.csv")
    html = (built / "report/report.html").read_text()
    for veh, rows in val.groupby("vehicle"):
        held = rows[(rows["role"] == "validation") & rows["kind"].isin(["quantitative", "qualitative"])]
        n_struct = int(((rows["role"] == "validation") & (rows["kind"] == "structural")).sum())
        m = re.search(rf'id="{veh}-headline">([^<]+)<', html)
        assert m, veh
        text = m.group(1)
        assert text.startswith(f"{int((held['status'] == 'pass').sum())} of {len(held)} held-out"), text
        assert f"({int((held['status'] == 'fail').sum())} fail, " in text
        assert f"{int((held['status'] == 'not reproducible').sum())} not reproducible)" in text
        assert f"{n_struct} structural claim" in text


def test_tunnel_sweep_feeds_the_section3_claims(built):
    import pandas as pd
    with xr.open_dataset(built / "results/vertigo/tunnel.nc") as tun, \
            xr.open_dataset(built / "results/vertigo/trim.nc") as trim:
        assert tun.sizes["V"] == trim.sizes["V"] and bool(tun["converged"].all())
        assert float(abs(tun["delta_m"]).max()) == 0.0 and "M_cg" in tun
    val = pd.read_csv(built / "results/validation.csv").set_index("claim_id")
    for cid in ("V001-REG-ALPHA13", "V001-P-MIN", "V001-PROP-HALF40", "V001-DM-POSITIVE"):
        assert val.loc[cid, "stage"].startswith("tunnel condition"), cid
    assert val.loc["V001-AW-MAX", "stage"].startswith("trim")


def test_tunnel_edit_reruns_only_the_tunnel_its_propagation_and_validation(built):
    _edit(built, lambda c: c["vertigo"]["tunnel"]["delta_m"].__setitem__("value", 1.0))
    try:
        jobs = planned_jobs(built)
    finally:
        _edit(built, lambda c: c["vertigo"]["tunnel"]["delta_m"].__setitem__("value", 0.0))
    # the variants whose upstream differs from the default rerun their own tunnel sweep; nothing upstream reruns.
    # Since issue 29 the propagation solves the wind-tunnel condition too (the bands of the power claims), so
    # its jobs and robustness (which reads propagation.nc) rerun; the Sobol design (no tunnel) does not
    assert {"tunnel", "validate", "report_html", "uq_chunk", "uq_gather"} <= jobs
    assert jobs <= {"tunnel", "variants_ablation", "validate", "snapshot", "report_figures", "report_figure_files",
                    "report_html", "report_pdf", "uq_chunk", "uq_gather", "robustness"}
    assert not jobs & {"uq_sobol", "uq_sobol_chunk", "trim", "identify", "lqr", "simulate"}


def test_rerun_without_edit_does_nothing(built):
    assert planned_jobs(built) == set()


def test_trim_edit_reruns_trim_and_dependants_not_calibration(built):
    _edit(built, lambda c: c["vertigo"]["trim"].__setitem__("V_step", 0.4))
    try:
        jobs = planned_jobs(built)
    finally:
        _edit(built, lambda c: c["vertigo"]["trim"].__setitem__("V_step", 0.5))
    assert {"trim", "tunnel", "identify", "linearize", "modes", "lqr", "schedule_check", "simulate",
            "validate", "report_figures", "report_html", "report_pdf"} <= jobs
    assert not jobs & {"check_data", "calibrate", "bemt", "trim_hover", "hover_linear", "ducted_audit"}


def test_lqr_weight_edit_reruns_only_downstream_of_lqr(built):
    _edit(built, lambda c: c["vertigo"]["lqr"]["Q_diag"].__setitem__("theta", 50.0))
    try:
        jobs = planned_jobs(built)
        variant_jobs = planned_variant_jobs(built)
        outputs = {r: planned_outputs(built, r) for r in ("lqr", "simulate", "validate")}
    finally:
        _edit(built, lambda c: c["vertigo"]["lqr"]["Q_diag"].__setitem__("theta", 100.0))
    # every variant that does not override the weights inherits them: its lqr and what follows rerun too;
    # the uncertainty stage designs the same LQR for every sample, so it reruns too
    # (issue 24: the tracking of the optimised transitions and the robustness of the schedule read lqr.nc;
    # the optimisation itself does not)
    # (issue 27: the ablation table is written by the validate job; the lqr job designs every vehicle's
    # schedule, so the ducted pitch pulse, which reads results/ducted/lqr.nc, reruns too: its lqr.nc is
    # kept byte-identical by the job, but Snakemake marks every output of a job it ran as new)
    assert jobs == {"lqr", "schedule_check", "simulate", "validate", "snapshot", "report_figures", "report_html",
                    "report_pdf", "uq_chunk", "uq_gather", "uq_sobol_chunk", "uq_sobol",
                    "track_optimum", "robustness", "report_figure_files", "sim_pitch_pulse"}
    # ... one job per stage (issue 27): the variants' own lqr, simulate and validation tables are outputs
    # of those jobs, none of them a job of its own
    assert {r for r, v in variant_jobs if v} == set()
    for rule, out in (("lqr", "results/vertigo/variants/np_cg/lqr.nc"),
                      ("simulate", "results/vertigo/variants/np_cg/sim_transition.nc"),
                      ("validate", "results/vertigo/variants/np_cg/validation.csv")):
        assert out in outputs[rule], (rule, outputs[rule])
    assert planned_jobs(built) == set()


def planned_outputs(folder: Path, rule: str) -> list:
    """The output files of the planned job of ``rule`` (from a dry run's 'output:' line)."""
    out = snakemake(folder, "-n").stdout
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        if re.match(rf"(?:local)?rule {rule}:", block.strip()):
            m = re.search(r"^\s+output: (.*)$", block, re.M)
            return [p.strip().split(" ")[0] for p in m.group(1).split(",")] if m else []   # "path (update)"
    return []


def planned_variant_jobs(folder: Path) -> set:
    """(rule, variant) of every job a dry run would execute ('' for jobs without a variant)."""
    out = snakemake(folder, "-n").stdout
    jobs = set()
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        m = re.match(r"(?:local)?rule (\w+):", block.strip())
        if not m or m.group(1) == "all":
            continue
        w = re.search(r"wildcards:.*?(?:vdir|valdir)=(?:vertigo/)?variants/(\w+)/", block)
        jobs.add((m.group(1), w.group(1) if w else ""))
    return jobs


def _variant_edit(c):
    c["vertigo"]["variants"]["np_cg"]["simulate"] = {"duration": 15.0}


def test_variant_override_reruns_that_variant_only(built):
    _edit(built, _variant_edit)
    try:
        jobs = planned_variant_jobs(built)
        sim_outputs = planned_outputs(built, "simulate")
    finally:
        _edit(built, lambda c: c["vertigo"]["variants"]["np_cg"].pop("simulate"))
    # one job per stage (issue 27): the simulate job (every variant's transition, the edited one's among
    # them: the others are kept byte-identical, next test), the validate job (every table and the
    # ablation); no variant job, nothing upstream of the simulation. Snakemake marks every output of a
    # job it ran as new, so the consumers of the default's kept transition (the figures, the tracking of
    # the optimised transitions) rerun too and write the same bytes
    assert jobs == {("simulate", ""), ("validate", ""), ("snapshot", ""), ("report_html", ""), ("report_pdf", ""),
                    ("track_optimum", ""), ("report_figures", ""), ("report_figure_files", "")}
    assert "results/vertigo/variants/np_cg/sim_transition.nc" in sim_outputs
    assert planned_jobs(built) == set()


def _files(folder: Path) -> dict:
    """The artifacts and tables (not the report, not the history) by path, as bytes; a sidecar without its
    ``mtime_ns`` (issue 31: the file's mtime when recorded, which a rewrite of the same bytes moves)."""
    def content(p):
        if p.suffix != ".sha256":
            return p.read_bytes()
        rec = json.loads(p.read_text())
        rec.pop("mtime_ns", None)
        return json.dumps(rec, sort_keys=True).encode()
    return {str(p.relative_to(folder)): content(p) for p in sorted((folder / "results").rglob("*"))
            if p.is_file() and not {"history", "report"} & set(p.parts) and p.suffix in (".nc", ".csv", ".sha256")}


def test_variant_override_leaves_the_untouched_variants_byte_identical(built):
    """Issue 27: the batched simulate and validate jobs recompute every variant, but only the edited
    variant's artifacts (and the ablation table, which holds it) change: every other artifact, its
    sidecar included, is byte-identical, and the run comparison names only that variant's outputs."""
    import json

    from vtolstudy.claims import history

    folder = built.parent / "variant_edit"
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(built, folder, symlinks=True)
    before = _files(folder)
    _edit(folder, _variant_edit)
    snakemake(folder)
    after = _files(folder)
    edited = "results/vertigo/variants/np_cg/"
    changed = {p for p in after if before.get(p) != after[p]}
    assert f"{edited}sim_transition.nc" in changed and f"{edited}sim_transition.nc.sha256" in changed
    assert changed <= {f"{edited}sim_transition.nc", f"{edited}sim_transition.nc.sha256",
                       f"{edited}validation.csv", f"{edited}validation.csv.sha256",
                       "results/vertigo/variants/ablation.nc", "results/vertigo/variants/ablation.nc.sha256"}, changed
    # every other variant's transition was recomputed in the same job and came out to the byte
    sims = [p for p in after if p.endswith("sim_transition.nc") and not p.startswith(edited)]
    assert len(sims) >= 2 and all(before[p] == after[p] for p in sims)
    # each artifact's sidecar records its own variant's params
    rec = json.loads(after[f"{edited}sim_transition.nc.sha256"])
    assert rec["rule"] == "simulate" and rec["params"]["simulate"]["duration"] == 15.0
    assert json.loads(after["results/vertigo/sim_transition.nc.sha256"])["params"]["simulate"]["duration"] == 16.0
    # the run comparison (the snapshots' artifact records) names the edited variant's outputs only
    pointer = json.loads((folder / "results/history/latest.json").read_text())
    old, new = (json.loads((folder / "results/history" / pointer[k] / "artifacts.json").read_text())
                for k in ("previous", "latest"))
    rules = history.rules_rerun(old, new).set_index("rule")
    assert rules.loc["simulate", "outputs"] == f"{edited}sim_transition.nc"
    assert all(edited in o or "ablation" in o for o in " ".join(rules["outputs"]).split()), rules
    assert planned_jobs(folder) == set()


def test_variant_override_reaches_its_rules_params(built):
    import json
    with xr.open_dataset(built / "results/vertigo/variants/np_cg/identified.nc") as v, \
            xr.open_dataset(built / "results/vertigo/identified.nc") as d:
        assert json.loads(v.attrs["config_slice"])["model"]["hub_pitch_rate"] is False
        assert json.loads(d.attrs["config_slice"])["model"]["hub_pitch_rate"] is True
    # np_cg changes no equilibrium: it reuses the default's trim (no variant trim was built)
    assert not (built / "results/vertigo/variants/np_cg/trim.nc").exists()
    with xr.open_dataset(built / "results/vertigo/variants/lift_polhamus/trim.nc") as t:
        assert t.attrs["lift_law"] == "polhamus"
    with xr.open_dataset(built / "results/vertigo/variants/ablation.nc") as ab:
        assert list(ab["variant"].values) == ["default", "lift_polhamus", "np_cg"]
    import pandas as pd
    val = pd.read_csv(built / "results/validation.csv")
    assert set(val["variant"]) == {"default"}


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["vertigo"]["params"]["mass"].__setitem__("value", -1.6), "mass"),
    (lambda c: c["vertigo"]["trim"].__setitem__("V_step", 0.0), "V_step"),
    (lambda c: c["vertigo"]["aero"].__setitem__("coefficient_set", "wind_tunnel"), "coefficient_set"),
    (lambda c: c["vertigo"]["variants"]["np_cg"]["propulsion"].__setitem__("hub", True), "hub"),
    (lambda c: c["vertigo"]["variants"]["np_cg"].__setitem__("dynamic", {"Iy": 1.0}), "dynamic"),
    (lambda c: c["vertigo"]["variants"]["np_cg"]["propulsion"].__setitem__("normal_force_law", "ribner"), "ribner"),
])
def test_bad_config_stops_before_any_job(built, edit, message):
    folder = built.parent / f"bad_{message}"
    if folder.exists():
        shutil.rmtree(folder)
    _copy_project(folder)
    _edit(folder, _small_config)
    _edit(folder, edit)
    proc = snakemake(folder, "-n", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert message in text and "Traceback" not in text
    assert not (folder / "results").exists()


def test_changed_data_file_names_file_and_hashes(built):
    folder = built.parent / "bad_data"
    if folder.exists():
        shutil.rmtree(folder)
    _copy_project(folder)
    target = folder / "data/external/low_ar_wings/inverse_zimmerman_tidy.csv"
    target.write_text(target.read_text().replace("0.5,CD,", "0.5,CD,", 1) + "2.0,CL,30.0,1.0\n")
    proc = snakemake(folder, "results/data_check.json", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert "inverse_zimmerman_tidy.csv changed: expected sha256" in text


def test_missing_data_file_is_named(built):
    folder = built.parent / "missing_data"
    if folder.exists():
        shutil.rmtree(folder)
    _copy_project(folder)
    (folder / "data/external/low_ar_wings/inverse_zimmerman_tidy.csv").unlink()
    proc = snakemake(folder, "-n", check=False)
    assert proc.returncode != 0
    assert "inverse_zimmerman_tidy.csv" in proc.stdout + proc.stderr


def test_two_fresh_runs_give_identical_artifacts(built):
    folder = built.parent / "second_run"
    if folder.exists():
        shutil.rmtree(folder)
    _copy_project(folder)
    _edit(folder, _small_config)
    targets = ["results/vertigo/sim_transition.nc", "results/vertigo/modes.nc", "results/ducted/modes.nc",
               "results/ducted/sim_pitch_pulse.nc"]
    snakemake(folder, *targets)
    compared = 0
    for f in sorted((folder / "results").glob("*/*.nc")):
        with xr.open_dataset(f) as a, xr.open_dataset(built / "results" / f.parent.name / f.name) as b:
            xr.testing.assert_identical(a.load(), b.load())
            assert a.attrs == b.attrs
        compared += 1
    assert compared >= 8


def test_run_ends_naming_the_report_files(built):
    log = sorted((built / ".snakemake/log").glob("*.snakemake.log"))
    assert log
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "verify"], cwd=built,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)   # a run that changes nothing
    assert proc.returncode == 0, proc.stdout[-2000:]
    last = proc.stdout.strip().splitlines()[-1]                 # one stream, in the order printed
    assert last.startswith("Report: ") and "report/report.html" in last and "report/report.pdf" in last


def test_verify_rehashes_every_artifact_and_names_a_changed_one(built):
    proc = snakemake(built, "verify")
    assert "match the hash their producer recorded" in proc.stdout + proc.stderr   # the answer reaches the terminal
    f = built / "results/ducted/trim_hover.nc"
    data, st = f.read_bytes(), f.stat()
    try:
        # corrupted in place (same size, mtime restored): the parse-time provenance check compares sizes
        # only (issue 22; a truncated file is rerun, tests/workflow/test_provenance.py), so this one is
        # left to the hashes of verify and of the consumer's input guard
        f.write_bytes(data[: len(data) // 2] + bytes(len(data) - len(data) // 2))
        os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))
        proc = snakemake(built, "verify", check=False)
        text = proc.stdout + proc.stderr
        assert proc.returncode != 0 and "Traceback" not in text
        assert "results/ducted/trim_hover.nc changed since rule trim_hover wrote it" in text
        # issue 31 item 2: the parse-time check compares the content of every artifact under a few MB,
        # so the corrupted file is named and rebuilt (before, only verify and the consumer's guard saw it)
        proc = snakemake(built, "-n")
        text = proc.stdout + proc.stderr
        assert "PROVENANCE: results/ducted/trim_hover.nc" in text, text[-2000:]
        assert "trim_hover" in planned_jobs(built)
    finally:
        f.write_bytes(data)
        os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert planned_jobs(built) == set()                              # the recorded bytes back: nothing stale


def test_deleted_intermediate_is_rebuilt(built):
    target = built / "results/ducted/audit.nc"
    target.unlink(missing_ok=True)
    assert "ducted_audit" in planned_jobs(built)
    snakemake(built)
    assert target.is_file()
    assert planned_jobs(built) == set()


# ---------------------------------------------------------------- issue 23: CF units, the validation schema
def test_every_artifact_meets_the_cf_conventions(built):
    """Every unit string UDUNITS (cf_xarray's registry), units on numeric global attributes, no _FillValue on a
    coordinate, structured attributes as JSON (vtolstudy.claims.cf.problems), on every artifact of the study."""
    from vtolstudy.claims import cf

    files = sorted((built / "results").rglob("*.nc"))
    assert len(files) > 20
    n_units, bad = 0, []
    for p in files:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            n_units += len(cf.unit_strings(ds))
            bad += [f"{p.relative_to(built)}: {x}" for x in cf.problems(ds)]
    assert n_units > 500
    assert not bad, f"{len(bad)} breaches, e.g. {bad[:15]}"


def test_sidecars_are_outputs_snakemake_knows(built):
    """Every <artifact>.sha256 is a declared output (multiext): none is untracked; the uq chunks are temp()
    and gone with their sidecars once gathered."""
    proc = snakemake(built, "--list-untracked")
    untracked = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip().endswith(".sha256")]
    assert not untracked, untracked[:10]
    assert len(list((built / "results").rglob("*.sha256"))) > 30
    assert not list((built / "results/vertigo/uq").glob("chunk_*")) and (built / "results/vertigo/uq/propagation.nc").is_file()


def test_snakemake_report_holds_the_report_tables_and_figures(built, tmp_path):
    import zipfile

    snakemake(built, "--report", str(tmp_path / "sm.zip"))
    names = zipfile.ZipFile(tmp_path / "sm.zip").namelist()
    assert any(n.endswith("/report.html") and "/data/raw/" in n for n in names)
    assert any(n.endswith("/report.pdf") for n in names)
    assert sum(n.endswith("/validation.csv") for n in names) == 1 + len(list((built / "results/vertigo/variants")
                                                                                .glob("*/validation.csv")))
    pngs = [n for n in names if n.endswith(".png") and "fig-" in n]
    assert any("fig-vertigo-trim.png" in n for n in pngs) and any("fig-ducted-bemt.png" in n for n in pngs)


def test_validation_table_matches_its_table_schema(built):
    import json

    from tests.claims.test_validation_schema import SCHEMA, validate_table

    csv = built / "results/validation.csv"
    header = csv.read_text().splitlines()[0].split(",")
    assert header == [f["name"] for f in json.loads(SCHEMA.read_text())["fields"]]   # the uq stage is on
    report = validate_table(csv)
    assert report.valid, [(e.type, getattr(e, "field_name", None), e.note) for t in report.tasks for e in t.errors][:10]
    for variant in sorted((built / "results/vertigo/variants").glob("*/validation.csv")):
        assert validate_table(variant).valid, variant


@pytest.mark.browser
def test_pipeline_report_in_browser(built, tmp_path):
    """The report the pipeline built, opened in headless Chromium: every image loads, a row per claim."""
    import pandas as pd
    sys.path.insert(0, str(Path(__file__).parent))
    from test_browser import check_in_browser, require_chromium
    require_chromium()                      # skips without chromium, fails in CI (CI=true)
    n_claims = sum(len(pd.read_csv(f)) for f in sorted((built / "data/published").glob("claims_*.csv")))
    assert n_claims == len(pd.read_csv(built / "results/validation.csv"))
    shot = built / "report" / "screenshot.png"
    attrs = check_in_browser(built / "report/report.html", n_claims, shot, tmp_path)
    assert int(attrs["data-images-total"]) >= 10
    pdf = (built / "report/report.pdf").read_bytes()
    assert pdf[:5] == b"%PDF-" and len(pdf) > 100_000  # pagination is checked in test_report.py
