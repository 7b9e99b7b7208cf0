"""report: render report/report.html and report/report.pdf (report.build.build_report).

Inputs (named): validation, data_check, claims, errata (per vehicle), artifacts.
Params: config (full), vehicles, artifacts (names), optional (names), title,
benchmarks (directory of the Snakemake benchmark files).
"""
import importlib.metadata
import json
import logging
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root: the report/ package
import _common  # noqa: E402

import pandas as pd  # noqa: E402

from report import build  # noqa: E402

EXTRA_PACKAGES = ("matplotlib", "jinja2", "weasyprint", "PyYAML")


def main(snakemake):
    log = _common.setup_log(snakemake)
    logging.getLogger("weasyprint").setLevel(logging.WARNING)   # no per-page progress lines
    logging.getLogger("fontTools").setLevel(logging.WARNING)
    p = snakemake.params
    vehicles = list(p.vehicles)
    optional = set(p.optional)
    aliases = dict(getattr(p, "aliases", None) or {})  # {path: name} (e.g. trim_alt = a variant's trim)
    paths = {aliases.get(f, build.artifact_name(f)): f for f in snakemake.input.artifacts}
    variant_paths = dict(getattr(p, "variant_artifacts", None) or {})  # {name: path}, the variants section
    unknown = sorted(optional - set(paths))
    if unknown:
        _common.fail(f"report.optional_artifacts lists {unknown}, which are not artifacts of the enabled "
                     f"vehicles; allowed: {sorted(paths)}")
    try:
        artifacts = build.load_artifacts(paths, optional=optional)
        artifacts.update(build.load_artifacts(variant_paths, optional=set(variant_paths)))
    except build.ReportError as e:
        _common.fail(str(e))
    try:  # uncertainty stage (optional input): results/vertigo/uq/*.nc -> "vertigo/uq/<name>"
        artifacts.update(build.load_artifacts({f"vertigo/uq/{Path(f).stem}": f for f in getattr(snakemake.input, "uq", [])}))
    except build.ReportError as e:
        _common.fail(str(e))
    for n in sorted(k for k, v in artifacts.items() if v is None):
        log.warning("optional artifact %s is missing; the report says so", n)

    validation = pd.read_csv(snakemake.input.validation, dtype={"claim_id": str}, keep_default_na=False,
                             na_values=[""])
    for c in ("quantity", "condition", "unit", "note", "location", "paper", "stage", "vehicle"):
        if c in validation:
            validation[c] = validation[c].fillna("")
    errata = {}
    for v, f in zip(vehicles, snakemake.input.errata):
        errata[v] = pd.read_csv(f, dtype=str, keep_default_na=False)
    data_check = json.loads(Path(snakemake.input.data_check).read_text())
    versions = _common.versions()
    for pkg in EXTRA_PACKAGES:
        try:
            versions[pkg] = importlib.metadata.version(pkg)
        except importlib.metadata.PackageNotFoundError:
            versions[pkg] = "not installed"
    hashed = [snakemake.input.validation, *snakemake.input.claims, *snakemake.input.errata,
              snakemake.input.data_check]
    bench_dir = Path(p.benchmarks)
    provenance = {
        "git_commit": _common.git_commit(),
        "built_utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()),
        "command": "snakemake --cores 2 (rule 'report', workflow/scripts/report.py)",
        "data_check": data_check,
        "input_sha256": {str(f): _common.sha256_file(f) for f in hashed},
        "versions": versions,
        # every stage's benchmark file except this rule's own, which Snakemake writes after the job
        "benchmarks": build.load_benchmarks(sorted(b for b in bench_dir.glob("*.tsv")
                                                   if b.resolve() != Path(p.own_benchmark).resolve())
                                            if bench_dir.is_dir() else []),
    }
    try:
        build.build_report(artifacts, validation, dict(p.config), provenance, snakemake.output.html,
                           snakemake.output.pdf, optional=optional, expected=sorted(paths), errata=errata,
                           title=p.title)
    except build.ReportError as e:
        _common.fail(str(e))
    log.info("wrote %s and %s", snakemake.output.html, snakemake.output.pdf)


main(snakemake)  # noqa: F821
