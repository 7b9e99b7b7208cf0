"""The ``vtolstudy`` command: the everyday actions on a checkout of the project.

    vtolstudy run [SNAKEMAKE ARGS...]      the study: ``python -m snakemake`` with these arguments
    vtolstudy report [--open] [--pdf]      the report's path (and open it in the browser)
    vtolstudy compare [A] [B] [OPTIONS]    two recorded runs compared (tools/compare_runs.py)
    vtolstudy verify                       every artifact re-hashed against its producer's record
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
    return _snakemake(root, args.snakemake_args)


def cmd_verify(root: Path, args) -> int:
    return _snakemake(root, ["--cores", "1", "verify", *args.snakemake_args])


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


def _producer(root: Path, rel: str) -> str | None:
    """The rule that makes ``rel``, by Snakemake's own table of outputs (``snakemake --summary``)."""
    proc = subprocess.run([sys.executable, "-m", "snakemake", "--summary", "--cores", "1"], cwd=root,
                          capture_output=True, text=True)
    for line in proc.stdout.splitlines():
        cells = line.split("\t")
        if len(cells) > 2 and cells[0] == rel:
            return cells[2]
    return None


def cmd_where(root: Path, args) -> int:
    path = Path(args.artifact)
    path = path if path.is_absolute() else (Path.cwd() / path)
    try:
        rel = str(path.resolve().relative_to(root))
    except ValueError:
        rel = str(path)
    info = {"rule": _producer(root, rel)}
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
    v = sub.add_parser("verify", help="re-hash every artifact against its producer's record", prefix_chars="\0")
    v.add_argument("snakemake_args", nargs=argparse.REMAINDER)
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
