"""Data, path and artifact integrity through Snakemake (issue 13): each test reproduces a fault of
the fault campaign and asserts the one-line message and that no artifact is written from bad input."""
import json
import re
import os
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))   # sibling test modules (pytest runs with --import-mode=importlib)
from test_workflow import _copy_project, _edit, snakemake  # noqa: E402

pytestmark = pytest.mark.workflow


@pytest.fixture
def project(tmp_path):
    _copy_project(tmp_path)
    return tmp_path


def _fails(folder, *args, expect):
    proc = snakemake(folder, *args, check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0, text[-2000:]
    assert "Traceback" not in text, text[-3000:]
    for e in ([expect] if isinstance(expect, str) else expect):
        assert e in text, text[-3000:]
    return text


def _error_lines(text):
    return [ln for ln in text.splitlines() if ln.startswith("ERROR")]


# ---------------------------------------------------------------- data reaches no rule unchecked
def test_tampered_claims_write_no_artifact(project):
    """The campaign's fault: a changed claims_ducted.csv; trim_hover used to run beside check_data."""
    f = project / "data/published/claims_ducted.csv"
    head, _, tail = f.read_text().rpartition("the paper's own numbers")   # a changed cell of the last row
    f.write_text(head + "the papers own numbers" + tail)                  # (a duplicated row is refused by its id first)
    _fails(project, "results/ducted/trim_hover.nc", expect="claims_ducted.csv changed: expected sha256")
    assert not (project / "results/ducted/trim_hover.nc").exists()
    assert not (project / "results/data_check.json").exists()


def test_data_edited_after_check_with_mtime_restored_is_caught(project):
    """Caught at parse time since issue 22 (every data file hashed against the package), before the
    consumer's own guard (which still checks against results/data_check.json)."""
    snakemake(project, "results/data_check.json")
    f = project / "data/published/claims_ducted.csv"
    st = f.stat()
    f.write_text(f.read_text().replace("D000", "D000", 1) + "\n")
    os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))
    os.utime(project / "results/data_check.json")          # the check looks newer than the data
    _fails(project, "results/ducted/trim_hover.nc",
           expect="data file data/published/claims_ducted.csv changed: expected sha256")
    assert not (project / "results/ducted/trim_hover.nc").exists()


def test_every_data_reading_rule_depends_on_check_data(project):
    """Every rule whose inputs include a data/ file also has results/data_check.json as input."""
    out = snakemake(project, "-n", "--forceall", "--printshellcmds").stdout
    parts = re.split(r"\n(?:local)?rule (\w+):", out)
    seen = set()
    for name, body in zip(parts[1::2], parts[2::2]):
        inputs = next((ln for ln in body.splitlines() if ln.strip().startswith("input:")), "")
        if " data/" in inputs and name != "check_data":
            seen.add(name)
            assert "results/data_check.json" in inputs, name
    assert {"trim_hover", "calibrate", "bemt", "validate", "identify"} <= seen


def test_deleted_data_file_is_named_even_with_results_present(project):
    snakemake(project, "results/data_check.json")
    (project / "data/ducted/table3_transition_trim.csv").unlink()
    text = _fails(project, "-n", expect="data file data/ducted/table3_transition_trim.csv listed in "
                                        "data/datapackage.json is missing")
    assert len(_error_lines(text)) == 1


@pytest.mark.parametrize("fault, expect", [
    (lambda p: p.write_text(p.read_text()[:500]), "data/datapackage.json line"),
    (lambda p: p.write_text(json.dumps({**json.loads(p.read_text()), "resources": [
        {k: v for k, v in r.items() if k != "hash"} for r in json.loads(p.read_text())["resources"]]})),
     "has no sha256 hash"),
    (lambda p: p.unlink(), "data/datapackage.json is missing"),
], ids=["truncated", "unhashed", "absent"])
def test_unreadable_datapackage_is_named(project, fault, expect):
    fault(project / "data/datapackage.json")
    text = _fails(project, "-n", expect=expect)
    assert "common.smk" not in text and "JSONDecodeError" not in text and "KeyError" not in text


def test_package_and_sources_listing_different_files_is_named(project):
    src = project / "data/sources.yaml"
    text = src.read_text()
    src.write_text(text.replace("  - path: generic/toy_ab.csv", "  - path: generic/toy_abc.csv"))
    _fails(project, "-n", expect="resource data/generic/toy_abc.csv is not in data/datapackage.json")
    src.write_text(text.split("  - path: generic/toy_ab.csv")[0])
    _fails(project, "-n", expect="resource data/generic/toy_ab.csv is not in data/sources.yaml")


def test_extra_data_file_not_in_the_package_is_named(project):
    (project / "data/ducted/extra.csv").write_text("a,b\n1,2\n")
    _fails(project, "-n", expect="data/ducted/extra.csv is not a resource of data/datapackage.json")


# ---------------------------------------------------------------- paths
def test_data_path_escaping_data_is_refused(project, tmp_path_factory):
    outside = tmp_path_factory.mktemp("outside")
    shutil.copy(project / "data/ducted/table1_parameters.csv", outside / "x.csv")
    _edit(project, lambda c: c["ducted"]["data"].__setitem__("table1", f"data/../../{outside.name}/x.csv"))
    text = _fails(project, "-n", expect=["config ducted.data.table1", "no '..'"])
    assert len(_error_lines(text)) == 1
    assert not (project / "results").exists()


def test_generic_vehicle_file_escaping_data_is_refused(project):
    def fn(c):
        c["generic_vehicles"] = {"toy": {"kind": "matrices", "file": "data/../outside/toy.csv",
                                         "theta_trim": {"value": 0.0, "unit": "degree", "source": "assumed"}}}
    _edit(project, fn)
    _fails(project, "-n", expect="config generic_vehicles.toy.file")


def test_symlink_leaving_data_is_refused(project, tmp_path_factory):
    outside = tmp_path_factory.mktemp("outside") / "table1.csv"
    target = project / "data/ducted/table1_parameters.csv"
    shutil.copy(target, outside)
    target.unlink()
    target.symlink_to(outside)                                  # same bytes, so the hash would pass
    _fails(project, "-n", expect=["data/ducted/table1_parameters.csv", "symlink leading out of data/"])


# ---------------------------------------------------------------- config through snakemake
@pytest.mark.parametrize("text_edit, expect", [
    (lambda t: t.replace("report:\n", "reprot:\n", 1), "unknown key 'reprot'; did you mean 'report'"),
    (lambda t: t.replace("    V_step: 0.2", "    V_step: 0.2\n    V_step: 0.5", 1), "duplicate key 'V_step'"),
    (lambda t: t.replace("vehicles: [vertigo, ducted]", "vehicles: [vertigo, ducted", 1), "YAML syntax error"),
    (lambda t: t.replace("rho:           {value: 1.225", "rho:           {value: .nan", 1), "vertigo.params.rho"),
    (lambda t: t.replace("    V_step: 0.2 ", "    V_step: 1.0e-5 ", 1), "at most 5,000 are allowed"),
    (lambda t: t.replace("mass:          {value: 1.6,   unit: kg,", "mass:          {value: 1.6,   unit: m,", 1),
     "vertigo.params.mass.unit"),
], ids=["typo-top", "duplicate", "syntax", "nan", "grid-cap", "unit"])
def test_bad_config_text_is_refused_before_any_job(project, text_edit, expect):
    cfg = project / "config/config.yaml"
    new = text_edit(cfg.read_text())
    assert new != cfg.read_text()
    cfg.write_text(new)
    text = _fails(project, "-n", expect=expect)
    assert len(_error_lines(text)) == 1
    assert not (project / "results").exists()


def test_compatible_unit_is_converted_at_parse_time(project):
    cfg = project / "config/config.yaml"
    cfg.write_text(cfg.read_text().replace("mass:          {value: 1.6,   unit: kg,",
                                           "mass:          {value: 1600.0, unit: g,", 1))
    proc = snakemake(project, "-n")
    assert "NOTE: config vertigo.params.mass: 1600.0 g converted to 1.6 kg" in proc.stderr
