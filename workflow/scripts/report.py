"""report_html: render report/report.html and its print version results/report/print.html
(report.build.build_report) from the artifacts, the validation table and the figure manifests
drawn by report_figures (no matplotlib, no WeasyPrint here: report_pdf lays out the PDF).

Inputs (named): validation, data_check, claims, errata (per vehicle), artifacts, figures
(results/report/figures_<vehicle>.json), sections (files of the optional sections).
Params: config (full), vehicles, optional (names), sections ({name: {key: path}}), title,
benchmarks (directory of the Snakemake benchmark files), own_benchmarks (skipped).
"""
import importlib.metadata
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root: the report/ package
import _common  # noqa: E402

import pandas as pd  # noqa: E402

from report import build  # noqa: E402

EXTRA_PACKAGES = ("matplotlib", "jinja2", "weasyprint", "PyYAML")  # versions only: not imported here


def main(snakemake):
    log = _common.setup_log(snakemake)
    p = snakemake.params
    vehicles = list(p.vehicles)
    optional = set(p.optional)
    aliases = dict(getattr(p, "aliases", None) or {})  # {path: name} (e.g. trim_alt = a variant's trim)
    generic = list(getattr(snakemake.input, "generic", None) or [])   # the generic vehicles (integrity)
    paths = {aliases.get(f, build.artifact_name(f)): f for f in [*snakemake.input.artifacts, *generic]}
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

    validation = build.read_validation(snakemake.input.validation)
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
    own = {Path(b).resolve() for b in p.own_benchmarks}
    provenance = {
        "git_commit": _common.git_commit(),
        "built_utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()),
        "command": "snakemake --cores 2 (rules report_figures, report_html, report_pdf; workflow/scripts/report*.py)",
        # the parse-time provenance check's reasons for this run's reruns (workflow/rules/provenance.smk)
        "reruns": _common.rerun_reasons(),
        "data_check": data_check,
        "input_sha256": {str(f): _common.sha256_file(f) for f in hashed},
        "versions": versions,
        "artifact_paths": {n: str(f) for n, f in paths.items()},   # the file each artifact was read from
        # every stage's benchmark file except the report's own (written after these jobs)
        # (sub-folders included: a variant's jobs and the uncertainty chunks write there)
        "benchmarks": build.load_benchmarks(sorted(b for b in bench_dir.rglob("*.tsv")
                                                   if b.resolve() not in own) if bench_dir.is_dir() else [],
                                            root=bench_dir),
    }
    try:
        figures = build.read_figures(snakemake.input.figures)
        build.build_report(artifacts, validation, dict(p.config), provenance, snakemake.output.html,
                           out_print=snakemake.output.print_html, optional=optional, expected=sorted(paths),
                           errata=errata, title=p.title, figures=figures,
                           sections={k: dict(v) for k, v in dict(p.sections).items()})
    except build.ReportError as e:
        _common.fail(str(e))
    for f in (snakemake.output.html, snakemake.output.print_html):
        _common.record_hash(f)      # re-checked by `snakemake verify`
    log.info("wrote %s and %s", snakemake.output.html, snakemake.output.print_html)


main(snakemake)  # noqa: F821
