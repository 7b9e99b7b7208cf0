"""Issue 22 through Snakemake (items 2, 3, 5, 6): faults of the second campaign refused at parse time
with one line and no traceback, before any job; YTE templating refused in config.yaml and in a
--configfile (through tools/run.py, which checks before Snakemake evaluates the file)."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))   # sibling test modules (pytest runs with --import-mode=importlib)
from test_workflow import ROOT, _copy_project, snakemake  # noqa: E402

pytestmark = pytest.mark.workflow

YTE = '__use_yte__: true\nvertigo:\n  trim:\n    V_step: ?open("YTE_RAN", "w").write("ran") and 0.5\n'


@pytest.fixture
def project(tmp_path):
    _copy_project(tmp_path)
    return tmp_path


def _run(folder, *args, env=None):
    return subprocess.run([sys.executable, str(ROOT / "tools/run.py"), "--cores", "1", *args], cwd=folder,
                          capture_output=True, text=True, env={**os.environ, **(env or {})})


def _one_error(proc, expect):
    text = proc.stdout + proc.stderr
    assert proc.returncode != 0, text[-2000:]
    assert "Traceback" not in text, text[-3000:]
    errors = [ln for ln in text.splitlines() if ln.startswith("ERROR")]
    assert len(errors) == 1 and expect in errors[0], text[-3000:]


def test_yte_in_a_configfile_does_not_run(project):
    (project / "yte.yaml").write_text(YTE)
    proc = _run(project, "-n", "--configfile", "yte.yaml")
    _one_error(proc, "yte.yaml: __use_yte__ makes this config file a YTE template")
    assert not (project / "YTE_RAN").exists()


def test_yte_in_config_yaml_does_not_run_with_plain_snakemake(project):
    cfg = project / "config/config.yaml"
    cfg.write_text("__use_yte__: true\nx: ?open('YTE_RAN', 'w').write('ran')\n" + cfg.read_text())
    _one_error(snakemake(project, "-n", check=False), "config/config.yaml: __use_yte__")
    assert not (project / "YTE_RAN").exists()


def test_yte_configfile_refused_by_the_snakefile_too(project):
    """Plain `snakemake --configfile` evaluates the file before the Snakefile runs (Snakemake's own
    loader); the Snakefile still refuses the run, so no job uses the template's values."""
    (project / "yte.yaml").write_text(YTE)
    _one_error(snakemake(project, "-n", "--configfile", "yte.yaml", check=False), "yte.yaml: __use_yte__")


def test_yte_opt_in_is_honoured_by_the_launcher(tmp_path):
    sys.path.insert(0, str(ROOT / "tools"))
    import run

    (tmp_path / "yte.yaml").write_text(YTE)
    argv = ["-n", "--configfile", str(tmp_path / "yte.yaml")]
    assert "__use_yte__" in run.check(argv, environ={})
    assert run.check(argv, environ={"VTOLSTUDY_ALLOW_YTE": "1"}) is None
    assert not (tmp_path / "YTE_RAN").exists()          # check() never evaluates the template


def test_option_values_forms():
    sys.path.insert(0, str(ROOT / "tools"))
    import run

    assert run.option_values(["--configfile", "a", "b", "-n"], "--configfile") == ["a", "b"]
    assert run.option_values(["--configfile=a", "--cores", "2"], "--configfile") == ["a"]


def test_slurm_profile_without_plugin_names_the_package(project):
    import importlib.util

    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is not None:
        pytest.skip("the slurm plugin is installed here")
    _one_error(_run(project, "-n", "--profile", "profiles/slurm"),
               "pip install snakemake-executor-plugin-slurm")


@pytest.mark.parametrize("cid,col,new,expect", [
    ("V001-EIG13-2", "tolerance", "inf", "claim 'V001-EIG13-2' has tolerance 'inf'"),
    ("V001-EIG13-2", "value", "nan", "claim 'V001-EIG13-2' has value 'nan'"),
    ("V001-EIG13-2", "tolerance", "0.05", "wider than rule P allows"),
])
def test_claims_content_refused_at_parse_time(project, cid, col, new, expect):
    import csv

    p = project / "data/published/claims_vertigo.csv"
    with open(p, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        if r["claim_id"] == cid:
            r[col] = new
    with open(p, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    _one_error(snakemake(project, "-n", check=False), expect)


def test_alias_bomb_config_refused_fast(project):
    lines = ["a: &a [x, x, x, x, x, x, x, x, x]"]
    for i in range(1, 9):
        prev, cur = chr(96 + i), chr(97 + i)
        lines.append(f"{cur}: &{cur} [" + ", ".join([f"*{prev}"] * 9) + "]")
    cfg = project / "config/config.yaml"
    cfg.write_text(cfg.read_text() + "bomb:\n" + "\n".join("  " + ln for ln in lines) + "\n")
    _one_error(snakemake(project, "-n", check=False), "expand to more than 200,000 nodes")


@pytest.mark.parametrize("drop", ["lift_polhamus", "the whole block"])
def test_variants_block_is_optional(project, drop):
    """Removing the lift_polhamus variant, or vertigo.variants altogether, plans a study (it used to
    stop with a MissingInputException for trim_alt.nc)."""
    import yaml

    p = project / "config/config.yaml"
    cfg = yaml.safe_load(p.read_text())
    if drop == "lift_polhamus":
        del cfg["vertigo"]["variants"]["lift_polhamus"]
    else:
        del cfg["vertigo"]["variants"]
    p.write_text(yaml.safe_dump(cfg, sort_keys=False))
    proc = snakemake(project, "-n", check=False)
    text = proc.stdout + proc.stderr
    assert proc.returncode == 0 and "MissingInputException" not in text, text[-2000:]
    assert "trim_alt" not in text


def test_compare_runs_current_config_sees_no_change_for_a_unit_conversion(tmp_path):
    """`compare_runs latest current` resolves the config with the strict layer: 1600 g is 1.6 kg."""
    sys.path.insert(0, str(ROOT / "tools"))
    import compare_runs

    text = (ROOT / "config/config.yaml").read_text()
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text(text)
    b.write_text(text.replace("mass:          {value: 1.6,   unit: kg", "mass:          {value: 1600,   unit: g", 1))
    schema = ROOT / "workflow/schemas/config.schema.yaml"
    assert a.read_text() != b.read_text()
    assert compare_runs.resolved_config(a, schema) == compare_runs.resolved_config(b, schema)
