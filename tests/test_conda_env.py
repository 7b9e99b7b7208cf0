"""workflow/envs/vtolstudy.yaml agrees with pyproject.toml and requirements.lock, and works from any
--conda-prefix. conda cannot run on the development machine, so the env is not built here: these tests check
the file (every dependency, pinned exactly to the lock's Python-3.11 version, no path to the project) and
that a job finds the library without the project installed (the import fallback of _common.py)."""
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from tests.test_lock import lock_pins

ROOT = Path(__file__).resolve().parents[1]
ENV = ROOT / "workflow/envs/vtolstudy.yaml"
#: pip name -> conda-forge name, where they differ
CONDA_NAMES = {"netcdf4": "netcdf4", "control": "control", "salib": "salib", "cf-xarray": "cf_xarray"}
PY311 = {"python_full_version": "3.11.9", "python_version": "3.11"}


def env_specs() -> dict[str, str]:
    deps = yaml.safe_load(ENV.read_text())["dependencies"]
    assert all(isinstance(d, str) for d in deps), "no pip: section (it installed the project by a relative path)"
    out = {}
    for d in deps:
        name, _, version = d.partition("==") if "==" in d else d.partition("=")
        out[name.strip().lower()] = version.strip()
    return out


def test_env_lists_every_dependency_pinned_to_the_lock():
    specs = env_specs()
    pins = lock_pins()
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert specs.pop("python") == "3.11" and project["requires-python"] == ">=3.11"
    for raw in project["dependencies"]:
        req = Requirement(raw)
        name = canonicalize_name(req.name)
        conda = CONDA_NAMES.get(name, name)
        assert conda in specs, f"{ENV.name} lacks {req.name} (conda-forge: {conda})"
        locked = [v for v, m in pins[name] if m is None or m.evaluate(PY311)]
        assert specs.pop(conda) == locked[0], f"{ENV.name}: {conda} is not pinned to the lock's {locked[0]}"
    assert not specs, f"{ENV.name} lists packages pyproject.toml does not: {sorted(specs)}"


def test_env_names_no_path_to_the_project():
    text = ENV.read_text()
    assert "--editable" not in text and "../" not in text and "-e ." not in text


def test_a_job_without_the_project_installed_imports_it_from_the_checkout(tmp_path):
    """What a conda job sees: the dependencies, no vtolstudy on the path; _common.py finds the checkout."""
    code = ("import sys; sys.path.insert(0, {scripts!r}); import _common, vtolstudy; print(vtolstudy.__file__)")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    # -S: no site-packages .pth files (the editable install of the venv), the dependencies by PYTHONPATH
    import numpy

    site = str(Path(numpy.__file__).parents[1])
    env["PYTHONPATH"] = site
    proc = subprocess.run([sys.executable, "-S", "-c", code.format(scripts=str(ROOT / "workflow/scripts"))],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert Path(proc.stdout.strip()).resolve() == (ROOT / "vtolstudy/__init__.py").resolve()
