"""requirements.lock (the locked stack) agrees with pyproject.toml: every dependency and extra of
pyproject is pinned exactly, inside pyproject's range, and the lock was compiled from this pyproject."""
import re
import tomllib
from pathlib import Path

from packaging.markers import Marker
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements.lock"
COMMAND = "uv pip compile pyproject.toml --all-extras --universal --python-version 3.11 -o requirements.lock"


def pyproject_requirements() -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    reqs = list(project["dependencies"])
    for extra in sorted(project.get("optional-dependencies", {})):
        reqs += project["optional-dependencies"][extra]
    return [Requirement(r) for r in reqs]


def lock_pins() -> dict[str, list[tuple[str, Marker | None]]]:
    """name -> [(version, marker)] of every ``name==version [; marker]`` line of the lock."""
    pins: dict[str, list] = {}
    for line in LOCK.read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        req = Requirement(line)
        spec = list(req.specifier)
        assert len(spec) == 1 and spec[0].operator == "==", f"requirements.lock: {line!r} is not an exact pin"
        pins.setdefault(canonicalize_name(req.name), []).append((spec[0].version, req.marker))
    return pins


def test_lock_records_its_one_command():
    assert COMMAND in LOCK.read_text().splitlines()[1], "regenerate the lock with: python -m " + COMMAND
    assert COMMAND in (ROOT / "README.md").read_text()


def test_every_pyproject_dependency_is_pinned_inside_its_range():
    pins = lock_pins()
    for req in pyproject_requirements():
        name = canonicalize_name(req.name)
        assert name in pins, f"{req.name} of pyproject.toml is not in requirements.lock: regenerate it"
        for version, _ in pins[name]:
            assert req.specifier.contains(version, prereleases=True), \
                f"requirements.lock pins {req.name}=={version}, outside pyproject's {req.specifier}"


def test_weasyprint_ranged_in_pyproject_and_exact_in_the_lock():
    req = next(r for r in pyproject_requirements() if canonicalize_name(r.name) == "weasyprint")
    assert not any(s.operator == "==" for s in req.specifier), "pyproject pins weasyprint by a range"
    assert [v for v, _ in lock_pins()["weasyprint"]] == ["70.0"]


def test_one_version_per_package_for_each_python():
    """Two pins of a package only under disjoint Python markers (the universal lock's forks)."""
    for name, entries in lock_pins().items():
        for py in ("3.11.9", "3.12.4", "3.13.1"):
            env = {"python_full_version": py, "python_version": py.rsplit(".", 1)[0]}
            live = [v for v, m in entries if m is None or m.evaluate(env)]
            assert len(live) <= 1, f"{name}: {live} for Python {py}"


def test_casadi_is_locked():
    assert "casadi" in lock_pins()
    assert re.search(r"^casadi==", LOCK.read_text(), re.M)
