# validate (results/validation.csv) and report (report/report.html, report/report.pdf).

#: artifacts each vehicle contributes to the validation and the report
REPORT_ARTIFACTS = {
    "vertigo": ["aero", "propulsion", "trim", "trim_alt", "identified", "linear", "modes", "lqr",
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


def report_vehicles():
    """Enabled vehicles, in config order (each must be a kind the report knows)."""
    unknown = [v for v in config["vehicles"] if v not in REPORT_ARTIFACTS]
    if unknown:
        raise ValueError(f"vehicles {unknown} have no report artifacts; allowed: {sorted(REPORT_ARTIFACTS)}")
    return list(config["vehicles"])


def report_artifacts():
    """results/<vehicle>/<name>.nc of every enabled vehicle (all built before validate/report)."""
    return [ARTIFACT_PATHS[f"{v}/{a}"]() if f"{v}/{a}" in ARTIFACT_PATHS else f"results/{v}/{a}.nc"
            for v in report_vehicles() for a in REPORT_ARTIFACTS[v]]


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
        claims=claims_files(),
        errata=errata_files(),
        artifacts=report_artifacts(),
        uq=uq_targets(),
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


rule report:
    input:
        validation="results/validation.csv",
        data_check="results/data_check.json",
        claims=claims_files(),
        errata=errata_files(),
        artifacts=report_artifacts(),
        variants=lambda w: sorted(set(variant_report_artifacts().values())),
        uq=uq_targets(),
        template="report/templates/report.html.j2",
        code=["report/build.py", "report/figures.py", "report/style.py", "report/uq.py",
              "report/templates/_uq.html.j2"],
    output:
        html="report/report.html",
        pdf="report/report.pdf",
    params:
        config=lambda w: config,
        vehicles=lambda w: report_vehicles(),
        optional=lambda w: report_optional(),
        aliases=lambda w: artifact_aliases(),
        variant_artifacts=lambda w: variant_report_artifacts(),
        title=lambda w: config.get("report", {}).get("title", "vtolstudy report"),
        benchmarks="benchmarks/out",
        own_benchmark="benchmarks/out/report.tsv",
    log:
        "logs/report.log",
    benchmark:
        "benchmarks/out/report.tsv"
    script:
        "../scripts/report.py"
