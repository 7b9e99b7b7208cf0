"""The ``vtolstudy`` command: the everyday actions on a checkout of the project.

    vtolstudy run [SNAKEMAKE ARGS...]      the study: ``python -m snakemake`` with these arguments
    vtolstudy report [--open] [--pdf]      the report's path (and open it in the browser)
    vtolstudy compare [A] [B] [OPTIONS]    two recorded runs compared (tools/compare_runs.py)
    vtolstudy verify                       every artifact re-hashed against its producer's record
    vtolstudy verify --rebuild [TARGETS]   the artifacts recomputed in a scratch copy, compared value by value
    vtolstudy where ARTIFACT               the rule, inputs, commit and config hash an artifact records

Every subcommand works on the project folder given by ``--directory`` (default: the current folder
or the nearest parent holding a Snakefile), with the interpreter the command runs under, so
``.venv/bin/vtolstudy`` uses the venv's Snakemake and pandas. ``run`` and ``verify`` are thin calls of
Snakemake's command line (``sys.executable -m snakemake``); ``compare`` runs tools/compare_runs.py.
This module lives outside ``vtolstudy/`` because the library is pure (no paths, no printing).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import webbrowser
from pathlib import Path

REPORT = ("report/report.html", "report/report.pdf")


def project_root(start: Path) -> Path:
    """The folder holding the project's Snakefile: ``start`` or its nearest parent."""
    start = start.resolve()
    for folder in (start, *start.parents):
        if (folder / "Snakefile").is_file() and (folder / "workflow").is_dir():
            return folder
    raise SystemExit(f"vtolstudy: no Snakefile in {start} or above; run from the project folder or pass "
                     "--directory DIR")


def _snakemake(root: Path, args: list[str]) -> int:
    return subprocess.call([sys.executable, "-m", "snakemake", *args], cwd=root)


def cmd_run(root: Path, args) -> int:
    """The study through the project's launcher tools/run.py (issue 31, item 7): the same checks as
    ``python tools/run.py`` (a --configfile's YTE code refused before Snakemake evaluates it, a
    profile's missing executor plugin named, --config KEY=VALUE checked) before Snakemake starts."""
    launcher = root / "tools" / "run.py"
    if not launcher.is_file():   # a copy of the study without tools/: the launcher of this command's checkout
        launcher = Path(__file__).resolve().parents[1] / "tools" / "run.py"
    if not launcher.is_file():
        return _snakemake(root, args.snakemake_args)
    return subprocess.call([sys.executable, str(launcher), *args.snakemake_args], cwd=root)


#: what a scratch copy needs to recompute the study (never results/, report outputs or .snakemake/)
REBUILD_ITEMS = ("Snakefile", "config", "data", "workflow", "report", "vtolstudy", "tools", "profiles")


def _rebuild_targets(root: Path, targets: list[str]) -> list[str]:
    """The artifacts to recompute: the ones named, else every artifact under results/ with a sidecar
    (netCDF files and validation tables; the history is bookkeeping, not a result)."""
    if targets:
        out = []
        for t in targets:
            p = Path(t)
            p = p if p.is_absolute() else Path.cwd() / p
            try:
                out.append(p.resolve().relative_to(root).as_posix())
            except ValueError:
                out.append(t)
        return out
    res = root / "results"
    return sorted(p.relative_to(root).as_posix() for p in res.rglob("*") if p.suffix in (".nc", ".csv")
                  and p.with_name(p.name + ".sha256").is_file() and "history" not in p.relative_to(res).parts)


def _scratch_copy(root: Path, scratch: Path) -> None:
    import shutil

    ignore = shutil.ignore_patterns("report.html", "report.pdf", "report.html.sha256", "report.pdf.sha256",
                                    "__pycache__", "screenshot*.png")
    for item in REBUILD_ITEMS:
        src = root / item
        if src.is_dir():
            shutil.copytree(src, scratch / item, ignore=ignore, symlinks=True)
        elif src.is_file():
            shutil.copy2(src, scratch / item)


def cmd_rebuild(root: Path, args) -> int:
    """``verify --rebuild [TARGETS]``: recompute the artifacts from the checkout's code, config and data
    in a scratch copy, then compare them with results/ value by value (tools/compare_artifacts.py).
    The one check a forged artifact with a matching sidecar cannot pass: the sidecars guard against
    accident (truncation, a stale copy), not against someone who rewrites both."""
    import os
    import tempfile

    targets = _rebuild_targets(root, args.targets)
    missing = [t for t in targets if not (root / t).is_file()]
    if not targets or missing:
        print(f"vtolstudy: verify --rebuild: {'nothing to compare' if not targets else missing[0] + ' does not exist'}"
              f" (build the study first: vtolstudy run --cores 2)", file=sys.stderr)
        return 1
    scratch = Path(args.scratch) if args.scratch else Path(tempfile.mkdtemp(prefix="vtolstudy-rebuild-"))
    scratch.mkdir(parents=True, exist_ok=True)
    _scratch_copy(root, scratch)
    print(f"vtolstudy: verify --rebuild: recomputing {len(targets)} artifact(s) in {scratch}", file=sys.stderr)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(scratch), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)}
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--cores", str(args.cores), *targets], cwd=scratch,
                          env=env, capture_output=True, text=True)
    if proc.returncode != 0:
        tail = (proc.stdout + proc.stderr).strip().splitlines()[-15:]
        print("\n".join(tail), file=sys.stderr)
        print(f"vtolstudy: verify --rebuild: the recomputation failed (scratch copy kept: {scratch})", file=sys.stderr)
        return 1
    old, new = scratch / ".compare" / "results_given", scratch / ".compare" / "recomputed"
    for t in targets:
        for base, view in ((root, old), (scratch, new)):
            link = view / t
            link.parent.mkdir(parents=True, exist_ok=True)
            link.symlink_to((base / t).resolve())
    tool = root / "tools" / "compare_artifacts.py"
    if not tool.is_file():   # a copy of the study without tools/: this command's checkout's
        tool = Path(__file__).resolve().parents[1] / "tools" / "compare_artifacts.py"
    cmp = subprocess.run([sys.executable, str(tool), str(old), str(new)], cwd=root, capture_output=True, text=True)
    sys.stdout.write(cmp.stdout)
    diffs = [ln[5:] for ln in cmp.stdout.splitlines() if ln.startswith("DIFF ")]
    if cmp.returncode != 0 and not diffs:
        print(f"vtolstudy: verify --rebuild: the comparison failed: {cmp.stderr.strip()[-500:]}", file=sys.stderr)
        return 2
    if not args.keep:
        import shutil

        shutil.rmtree(scratch, ignore_errors=True)
    if cmp.returncode != 0:
        print(f"ERROR: verify --rebuild: {len(diffs)} of {len(targets)} artifact(s) differ from their recomputation "
              f"with this checkout's code, config and data ({'; '.join(diffs[:3])}{' ...' if len(diffs) > 3 else ''}):"
              f" rebuild them with snakemake --cores 2 --forcerun {' '.join(t for t in targets[:3])}",
              file=sys.stderr)
        return 1
    print(f"vtolstudy: verify --rebuild: all {len(targets)} artifact(s) equal their recomputation, value by value",
          file=sys.stderr)
    return 0


def cmd_verify(root: Path, args) -> int:
    if args.rebuild:
        return cmd_rebuild(root, args)
    return _snakemake(root, ["--cores", "1", "verify", *args.targets])


def cmd_report(root: Path, args) -> int:
    path = root / (REPORT[1] if args.pdf else REPORT[0])
    if not path.is_file():
        print(f"vtolstudy: no report at {path}: build it with `vtolstudy run`", file=sys.stderr)
        return 1
    print(path)
    if args.open:
        webbrowser.open(path.as_uri())
    return 0


def cmd_compare(root: Path, args) -> int:
    return subprocess.call([sys.executable, str(root / "tools" / "compare_runs.py"), *args.compare_args], cwd=root)


def provenance_of(path: Path) -> dict:
    """What an artifact records about where it comes from (netCDF global attributes, or the JSON sidecar)."""
    out: dict = {"artifact": str(path)}
    sidecar = path.with_name(path.name + ".sha256")
    if sidecar.is_file():  # the producer's record (workflow/scripts/_common.py record_hash): JSON
        try:
            rec = json.loads(sidecar.read_text())
            out.update({"recorded_sha256": rec.get("sha256"), "recorded_by_rule": rec.get("rule")})
        except ValueError:
            out["recorded_sha256"] = sidecar.read_text().split()[0]
    if path.suffix == ".nc":
        import xarray as xr

        with xr.open_dataset(path, engine="netcdf4") as ds:
            attrs = dict(ds.attrs)
        for key in ("title", "source", "history", "git_commit", "config_sha256"):
            if key in attrs:
                out[key] = attrs[key]
        for key in ("input_sha256", "config_slice", "package_versions"):
            if key in attrs:
                try:
                    out[key] = json.loads(attrs[key])
                except ValueError:
                    out[key] = attrs[key]
    return out


class _Locked(Exception):
    pass


def _producer(root: Path, rel: str) -> str | None:
    """The rule that makes ``rel``, by Snakemake's own table of outputs (``snakemake --summary``;
    ``--nolock``: it only reads, so it also answers while a run holds the folder's lock)."""
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--summary", "--cores", "1", "--nolock"], cwd=root,
                          capture_output=True, text=True)
    for line in proc.stdout.splitlines():
        cells = line.split("\t")
        if len(cells) > 2 and cells[0] == rel:
            return cells[2]
    if proc.returncode != 0 and "cannot be locked" in proc.stdout + proc.stderr:
        raise _Locked()
    return None


def _recorded_rule(path: Path) -> str | None:
    """The rule named in the artifact's sidecar (its producer's record), if any."""
    try:
        rec = json.loads(path.with_name(path.name + ".sha256").read_text())
        return rec.get("rule") if isinstance(rec, dict) else None
    except (OSError, ValueError):
        return None


def cmd_where(root: Path, args) -> int:
    path = Path(args.artifact)
    path = path if path.is_absolute() else (Path.cwd() / path)
    try:
        rel = str(path.resolve().relative_to(root))
    except ValueError:
        rel = str(path)
    try:
        info = {"rule": _producer(root, rel)}
    except _Locked:
        info = {"rule": _recorded_rule(path)}
        print("vtolstudy: another run holds this folder's lock; the rule is the one the artifact's sidecar records",
              file=sys.stderr)
    if info["rule"] is None and path.is_file():
        info["rule"] = _recorded_rule(path)
    if path.is_file():
        info.update(provenance_of(path), artifact=rel)
    elif info["rule"] is None:
        print(f"vtolstudy: {rel} is neither a file nor an output of the workflow", file=sys.stderr)
        return 1
    else:
        info["artifact"] = rel
        info["note"] = "not built yet"
    if not args.full:
        info.pop("config_slice", None)
        info.pop("package_versions", None)
    print(json.dumps(info, indent=2, sort_keys=False))
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="vtolstudy", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="Examples: vtolstudy run --cores 2; vtolstudy run -n; vtolstudy report --open; "
                                       "vtolstudy compare previous latest; vtolstudy where results/vertigo/trim.nc")
    p.add_argument("--directory", "-d", type=Path, default=Path.cwd(), help="the project folder (default: here)")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    r = sub.add_parser("run", help="run the study: python -m snakemake with the arguments that follow",
                       prefix_chars="\0")
    r.add_argument("snakemake_args", nargs=argparse.REMAINDER)
    r.set_defaults(fn=cmd_run)
    rep = sub.add_parser("report", help="print the report's path (--open: open it; --pdf: the PDF)")
    rep.add_argument("--open", action="store_true")
    rep.add_argument("--pdf", action="store_true")
    rep.set_defaults(fn=cmd_report)
    c = sub.add_parser("compare", help="compare two recorded runs (arguments of tools/compare_runs.py)",
                       prefix_chars="\0")
    c.add_argument("compare_args", nargs=argparse.REMAINDER)
    c.set_defaults(fn=cmd_compare)
    v = sub.add_parser("verify", help="re-hash every artifact against its producer's record; --rebuild: recompute "
                                      "them in a scratch copy and compare value by value")
    v.add_argument("--rebuild", action="store_true",
                   help="recompute TARGETS (default: every artifact of results/) in a scratch copy and compare them "
                        "with results/ (tools/compare_artifacts.py)")
    v.add_argument("--cores", type=int, default=2, help="cores of the recomputation (default 2)")
    v.add_argument("--scratch", help="the scratch folder (default: a new temporary folder)")
    v.add_argument("--keep", action="store_true", help="keep the scratch copy")
    v.add_argument("targets", nargs="*", help="artifacts to recompute (--rebuild), or snakemake arguments")
    v.set_defaults(fn=cmd_verify)
    w = sub.add_parser("where", help="the rule, inputs, commit and config hash an artifact records")
    w.add_argument("artifact")
    w.add_argument("--full", action="store_true", help="also the config slice and the package versions")
    w.set_defaults(fn=cmd_where)
    return p


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    root = project_root(args.directory)
    return int(args.fn(root, args) or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
