"""report_figures: draw one vehicle's report figures (with the paper's values) once, into
results/report/figures_<vehicle>.json (report.figspecs.draw_vehicle); the HTML and the PDF
both embed them.  The only report step that imports matplotlib.

Inputs (named): validation, artifacts (this vehicle's). Params: optional (artifact names
that may be missing). Wildcard: vehicle.
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root: the report/ package
import _common  # noqa: E402

from report import build, figspecs  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    vehicle = snakemake.wildcards.vehicle
    aliases = dict(getattr(snakemake.params, "aliases", None) or {})  # {path: name}, e.g. trim_alt = a variant's trim
    paths = {aliases.get(f, build.artifact_name(f)): f for f in snakemake.input.artifacts}
    optional = set(snakemake.params.optional)
    # an artifact made by a rule of another part of the study (e.g. the tunnel sweep) is optional here
    try:
        artifacts = build.load_artifacts(paths, optional=optional)
    except build.ReportError as e:
        _common.fail(str(e))
    validation = build.read_validation(snakemake.input.validation)
    short = {n.split("/", 1)[1]: ds for n, ds in artifacts.items()}
    for spec in figspecs.FIGURES.get(vehicle, []):
        for n in spec.needs:
            short.setdefault(n, None)
    try:
        manifest = figspecs.draw_vehicle(vehicle, short, validation[validation["vehicle"] == vehicle],
                                         sources={n.split("/", 1)[1]: f for n, f in paths.items()})
    except figspecs.FigureError as e:
        _common.fail(str(e))
    n_marks = sum(len(f.get("markers", [])) for f in manifest)
    build.write_all({snakemake.output[0]: json.dumps(manifest, sort_keys=True, allow_nan=True).encode("utf-8")})
    _common.record_hash(snakemake.output[0])   # its provenance, compared on every run (issue 22)
    log.info("%s: %d figures (%d missing), %d paper values drawn", vehicle, len(manifest),
             sum("missing" in f for f in manifest), n_marks)


main(snakemake)  # noqa: F821
