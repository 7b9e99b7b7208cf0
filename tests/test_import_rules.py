"""The package layout's import rules (docs/architecture.md, "Allowed imports").

Walks every import statement of vtolstudy/ (module level and inside functions) and fails on an
arrow the layout forbids:

- a vehicle package (vertigo, ducted) may import vtolstudy.linear and vtolstudy.claims, never
  another vehicle;
- vtolstudy.linear may import vtolstudy.claims only (no vehicle);
- vtolstudy.claims imports nothing of vtolstudy outside itself;
- nothing in vtolstudy imports workflow/ scripts or report/;
- python-control is imported only by vtolstudy.linear.lqr (the speed issue: no job that
  computes no LQR pays for importing it) and by vtolstudy.linear.robust (issue 24: the margins are
  python-control's stability_margins / disk_margins, the field's implementations; robust imports it
  inside its functions, so only the robustness job loads it; test_control_is_loaded_only_by_lqr
  imports every module and checks that).
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "vtolstudy"
VEHICLES = ("vertigo", "ducted")
#: package -> vtolstudy packages it may import (besides itself)
ALLOWED = {"vertigo": {"linear", "claims"}, "ducted": {"linear", "claims"}, "linear": {"claims"}, "claims": set(),
           "": {"vertigo", "ducted", "linear", "claims"}}
#: top-level names of the workflow's own modules (workflow/scripts and report/)
WORKFLOW_MODULES = {"report", "workflow", "snakemake", "_common", "_vertigo"} | {
    p.stem for p in (PKG.parent / "workflow" / "scripts").glob("*.py")}
CONTROL_ALLOWED = {"vtolstudy.linear.lqr", "vtolstudy.linear.robust"}


def module_name(path: Path, root: Path = PKG) -> str:
    rel = path.relative_to(root.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports_of(path: Path, root: Path = PKG) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in the file, relative imports resolved."""
    mod = module_name(path, root)
    pkg = mod if path.name == "__init__.py" else mod.rsplit(".", 1)[0]
    out = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[:len(base) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            out.append((node.lineno, target))
            if target in ("vtolstudy", root.name):   # `from vtolstudy import linear`
                out += [(node.lineno, f"{target}.{a.name}") for a in node.names]
    return out


def violations(root: Path = PKG) -> list[str]:
    """Every forbidden import arrow under ``root`` (a vtolstudy-like package folder)."""
    bad = []
    for path in sorted(root.rglob("*.py")):
        mod = module_name(path, root)
        parts = mod.split(".")
        own = parts[1] if len(parts) > 1 else ""
        for line, target in imports_of(path, root):
            where = f"{path.relative_to(root.parent)}:{line}"
            tparts = target.split(".")
            if tparts[0] in WORKFLOW_MODULES:
                bad.append(f"{where}: {mod} imports {target} (vtolstudy never imports workflow/ or report/)")
            if tparts[0] == "control" and mod not in CONTROL_ALLOWED:
                bad.append(f"{where}: {mod} imports python-control (only {', '.join(CONTROL_ALLOWED)} may)")
            if tparts[0] != root.name or len(tparts) < 2:
                continue
            dest = tparts[1]
            if dest == own or dest in ("__version__",):
                continue
            if dest not in ALLOWED.get(own, set()):
                bad.append(f"{where}: {mod} imports {target} ({own or 'vtolstudy'} may import "
                           f"{', '.join(sorted(ALLOWED.get(own, set()))) or 'nothing outside itself'})")
    return bad


def test_layout_has_the_packages():
    for p in ("vertigo", "ducted", "linear", "claims"):
        init = PKG / p / "__init__.py"
        assert init.exists(), p
        doc = ast.get_docstring(ast.parse(init.read_text()))
        assert doc and "May import" in doc, f"{p}/__init__.py must say what it may import"


def test_no_forbidden_import():
    assert violations() == []


@pytest.mark.parametrize("src, dest, line", [
    ("linear/modes.py", "vtolstudy.vertigo.trim", "from vtolstudy.vertigo.trim import sweep\n"),
    ("vertigo/aero.py", "vtolstudy.ducted", "from vtolstudy import ducted\n"),
    ("claims/verdict.py", "vtolstudy.linear.modes", "def f():\n    from ..linear import modes\n"),
    ("ducted/bemt.py", "report.build", "import report.build\n"),
    ("vertigo/trim.py", "control", "import control as ct\n"),
])
def test_a_forbidden_import_is_caught(tmp_path, src, dest, line):
    """A copy of the package with one forbidden arrow added fails the rule, naming the file."""
    import shutil
    copy = tmp_path / "vtolstudy"
    shutil.copytree(PKG, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert violations(copy) == []
    f = copy / src
    f.write_text(f.read_text() + "\n" + line)
    found = violations(copy)
    assert len(found) == 1 and src in found[0] and dest.split(".")[0] in found[0], found


def test_module_sizes():
    """No module over about 500 lines unless its docstring gives the reason."""
    for path in sorted(PKG.rglob("*.py")):
        n = len(path.read_text().splitlines())
        if n > 500:
            doc = ast.get_docstring(ast.parse(path.read_text())) or ""
            assert "longer than 500 lines because" in doc, f"{path.relative_to(PKG)} has {n} lines"


def test_control_is_loaded_only_by_lqr():
    """Importing every vtolstudy module except linear.lqr never loads python-control (1.4 s)."""
    import subprocess
    import sys
    mods = sorted(module_name(p) for p in PKG.rglob("*.py") if module_name(p) != "vtolstudy.linear.lqr")
    code = ("import importlib, sys\n"
            f"for m in {mods!r}: importlib.import_module(m)\n"
            "print(sorted(m for m in sys.modules if m == 'control' or m.startswith('control.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]", out
