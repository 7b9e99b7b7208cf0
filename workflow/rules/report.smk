# validate (results/validation.csv) and report (report/report.html, report/report.pdf).

#: artifacts each vehicle contributes to the validation and the report
REPORT_ARTIFACTS = {
    "vertigo": [
        "aero",
        "propulsion",
        "trim",
        "trim_alt",
        "identified",
        "linear",
        "modes",
        "lqr",
        "schedule_check",
        "sim_transition",
    ],
    "ducted": [
        "bemt",
        "trim_hover",
        "linear",
        "modes",
        "lqr",
        "audit",
        "sim_pitch_pulse",
    ],
}

#: artifacts that live elsewhere than results/<vehicle>/<name>.nc: name -> function giving the path.
#: trim_alt (the other lift law) is the trim of variant lift_polhamus (issue 10); the ablation table and
#: every variant's trim and transition are read by the report's variants section.
ARTIFACT_PATHS = {
    "vertigo/trim_alt": lambda: (
        variant_artifact("lift_polhamus", "trim")
        if "lift_polhamus" in variant_names()
        else "results/vertigo/trim_alt.nc"
    ),
}


rule validate:
    input:
        claims=claims_files(),
        errata=errata_files(),
        artifacts=report_artifacts(),
        uq=uq_targets(),
    output:
        "results/validation.csv",
    log:
        "logs/validate.log",
    benchmark:
        "benchmarks/out/validate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        vehicles=lambda w: report_vehicles(),
        aliases=lambda w: artifact_aliases(),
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
        code=[
            "report/build.py",
            "report/figures.py",
            "report/style.py",
            "report/uq.py",
            "report/templates/_uq.html.j2",
        ],
    output:
        html="report/report.html",
        pdf="report/report.pdf",
    log:
        "logs/report.log",
    benchmark:
        "benchmarks/out/report.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        config=lambda w: config,
        vehicles=lambda w: report_vehicles(),
        optional=lambda w: report_optional(),
        aliases=lambda w: artifact_aliases(),
        variant_artifacts=lambda w: variant_report_artifacts(),
        title=lambda w: config.get("report", {}).get("title", "vtolstudy report"),
        benchmarks="benchmarks/out",
        own_benchmark="benchmarks/out/report.tsv",
    script:
        "../scripts/report.py"
