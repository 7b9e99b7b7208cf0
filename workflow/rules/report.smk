# validate (results/validation.csv) and the report, in three steps so that the HTML is ready first:
#   report_figures (one job per vehicle, in parallel): results/report/figures_<vehicle>.json
#       (figures drawn once, with the paper's values; the only step that imports matplotlib);
#   report_html: report/report.html and its print version results/report/print.html;
#   report_pdf: report/report.pdf from the print version (the only step that imports WeasyPrint).

#: artifacts each vehicle contributes to the validation and the report
REPORT_ARTIFACTS = {
    "vertigo": ["aero", "propulsion", "trim", "tunnel", "trim_alt", "identified", "linear", "modes", "lqr",
                "schedule_check", "sim_transition"],
    "ducted": ["bemt", "trim_hover", "linear", "modes", "lqr", "audit", "sim_pitch_pulse"],
}

#: artifacts that live elsewhere than results/<vehicle>/<name>.nc: name -> function giving the path.
#: trim_alt (the other lift law) is the trim of variant lift_polhamus (issue 10); the ablation table and
#: every variant's trim and transition are read by the report's variants section.
ARTIFACT_PATHS = {
    "vertigo/trim_alt": lambda: variant_artifact("lift_polhamus", "trim") if "lift_polhamus" in variant_names()
    else "results/vertigo/trim_alt.nc",
}


def variant_report_artifacts():
    """{name: path} of the variants section: the ablation table and each variant's trim and transition."""
    if "vertigo" not in config["vehicles"] or len(variant_names()) < 2:
        return {}
    out = {"vertigo/variants/ablation": "results/vertigo/variants/ablation.nc"}
    for v in variant_names():
        for s in ("trim", "sim_transition"):
            out[f"vertigo/variants/{v}/{s}"] = variant_artifact(v, s)
    return out


def artifact_aliases():
    """{path: artifact name} of the report artifacts that are not results/<vehicle>/<name>.nc."""
    return {f(): n for n, f in ARTIFACT_PATHS.items()}


#: inputs of the report's optional sections (report/build.py SECTIONS): a rule file of another
#: part of the study adds ``globals().setdefault("REPORT_SECTION_INPUTS", {})["<name>"] = {"key": "path"}``
#: (works whether that file is included before or after this one)
REPORT_SECTION_INPUTS = globals().get("REPORT_SECTION_INPUTS", {})


def vehicle_artifacts(v):
    """Artifact names of vehicle ``v``."""
    return list(REPORT_ARTIFACTS[v])


def report_vehicles():
    """Enabled paper vehicles, in config order (generic vehicles: generic_enabled(), common.smk)."""
    return [v for v in config["vehicles"] if v in REPORT_ARTIFACTS]


def report_artifacts():
    """results/<vehicle>/<name>.nc of every enabled vehicle (all built before validate/report)."""
    return [ARTIFACT_PATHS[f"{v}/{a}"]() if f"{v}/{a}" in ARTIFACT_PATHS else f"results/{v}/{a}.nc"
            for v in report_vehicles() for a in vehicle_artifacts(v)]


def claims_files():
    return [f"data/published/claims_{v}.csv" for v in report_vehicles()]


def errata_files():
    return [f"data/published/errata_{v}.csv" for v in report_vehicles()]


def report_optional():
    """Artifact names ('vehicle/name') the report may do without: it says they are missing."""
    enabled = set(report_vehicles())
    return sorted(n for n in config.get("report", {}).get("optional_artifacts", [])
                  if n.split("/", 1)[0] in enabled)


rule validate:
    input:
        check="results/data_check.json",
        claims=claims_files(),
        errata=errata_files(),
        artifacts=report_artifacts(),
    output:
        "results/validation.csv",
    params:
        vehicles=lambda w: report_vehicles(),
        aliases=lambda w: artifact_aliases(),
    log:
        "logs/validate.log",
    benchmark:
        "benchmarks/out/validate.tsv"
    script:
        "../scripts/validate.py"


def section_inputs():
    """Every file of the optional report sections (flat list, for the rule's input)."""
    return sorted({f for d in REPORT_SECTION_INPUTS.values() for f in d.values()})


REPORT_CODE = ["report/build.py", "report/claims.py", "report/data.py", "report/inputs.py", "report/markers.py",
               "report/text.py"]
FIGURE_CODE = REPORT_CODE + ["report/figspecs.py", "report/figures.py", "report/overlay.py", "report/style.py"]


rule report_figures:
    input:
        validation="results/validation.csv",
        artifacts=lambda w: [ARTIFACT_PATHS[f"{w.vehicle}/{a}"]() if f"{w.vehicle}/{a}" in ARTIFACT_PATHS
                             else f"results/{w.vehicle}/{a}.nc" for a in vehicle_artifacts(w.vehicle)],
        code=FIGURE_CODE,
    output:
        "results/report/figures_{vehicle}.json",
    wildcard_constraints:
        vehicle="[a-z_]+",
    params:
        optional=lambda w: report_optional(),
        aliases=lambda w: artifact_aliases(),
    log:
        "logs/report_figures_{vehicle}.log",
    benchmark:
        "benchmarks/out/report_figures_{vehicle}.tsv"
    script:
        "../scripts/report_figures.py"


rule report_html:
    input:
        validation="results/validation.csv",
        data_check="results/data_check.json",
        claims=claims_files(),
        errata=errata_files(),
        artifacts=report_artifacts(),
        figures=lambda w: [f"results/report/figures_{v}.json" for v in report_vehicles()],
        sections=lambda w: section_inputs(),
        template=["report/templates/report.html.j2", "report/templates/_claims_table.html.j2"],
        variants=lambda w: sorted(set(variant_report_artifacts().values())),
        code=REPORT_CODE + ["report/variants.py", "report/style.py"],
    output:
        html="report/report.html",
        print_html="results/report/print.html",
    params:
        config=lambda w: config,
        vehicles=lambda w: report_vehicles(),
        optional=lambda w: report_optional(),
        sections=lambda w: REPORT_SECTION_INPUTS,
        aliases=lambda w: artifact_aliases(),
        variant_artifacts=lambda w: variant_report_artifacts(),
        title=lambda w: config.get("report", {}).get("title", "vtolstudy report"),
        benchmarks="benchmarks/out",
        own_benchmarks=["benchmarks/out/report_html.tsv", "benchmarks/out/report_pdf.tsv"],
    log:
        "logs/report_html.log",
    benchmark:
        "benchmarks/out/report_html.tsv"
    script:
        "../scripts/report.py"


rule report_pdf:
    input:
        print_html="results/report/print.html",
        code="report/pdf.py",
    output:
        pdf="report/report.pdf",
    log:
        "logs/report_pdf.log",
    benchmark:
        "benchmarks/out/report_pdf.tsv"
    script:
        "../scripts/report_pdf.py"
