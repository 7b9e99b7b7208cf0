# validate (results/validation.csv, and a Vertigo variant's results/vertigo/variants/<name>/validation.csv) and the report, in three steps so that the HTML is ready first:
#   report_figures (one job per vehicle, in parallel): results/report/figures_<vehicle>.json
#       (figures drawn once, with the paper's values; the only step that imports matplotlib);
#   report_html: report/report.html and its print version results/report/print.html;
#   report_pdf: report/report.pdf from the print version (the only step that imports WeasyPrint).


# (the helpers of these rules are in common.smk)
# validate: one job writes the study's table (results/validation.csv) and every model variant's
# (results/vertigo/variants/<name>/validation.csv), each item with its own inputs, params and sidecar
# (issue 27; common.smk chain_batch("validate"))
rule validate:
    input:
        chain_inputs("validate"),
    output:
        validate_outputs(),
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
        batch=chain_params("validate"),
    script:
        "../scripts/validate.py"


rule report_figures:
    input:
        validation="results/validation.csv",
        artifacts=lambda w: [
            (
                ARTIFACT_PATHS[f"{w.vehicle}/{a}"]()
                if f"{w.vehicle}/{a}" in ARTIFACT_PATHS
                else f"results/{w.vehicle}/{a}.nc"
            )
            for a in vehicle_artifacts(w.vehicle)
        ],
        code=FIGURE_CODE + ["report/timefigures.py"],
    output:
        multiext("results/report/figures_{vehicle}", ".json", ".json.sha256"),
    log:
        "logs/report_figures_{vehicle}.log",
    benchmark:
        "benchmarks/out/report_figures_{vehicle}.tsv"
    wildcard_constraints:
        vehicle="[a-z_]+",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        optional=lambda w: report_optional(),
        aliases=lambda w: artifact_aliases(),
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
        uq=uq_targets(),
        code=REPORT_CODE
        + [
            "report/variants.py",
            "report/style.py",
            "report/uq.py",
            "report/verdicts.py",
            "report/templates/_uq.html.j2",
            "report/templates/_variants.html.j2",
        ],
    output:
        html=report("report/report.html", caption="../report/report.rst", category="Report"),
        html_sha256="report/report.html.sha256",
        print_html="results/report/print.html",
        print_html_sha256="results/report/print.html.sha256",
    log:
        "logs/report_html.log",
    benchmark:
        "benchmarks/out/report_html.tsv"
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
        sections=lambda w: REPORT_SECTION_INPUTS,
        aliases=lambda w: artifact_aliases(),
        variant_artifacts=lambda w: variant_report_artifacts(),
        title=lambda w: config.get("report", {}).get("title", "vtolstudy report"),
        benchmarks="benchmarks/out",
        own_benchmarks=["benchmarks/out/report_html.tsv", "benchmarks/out/report_pdf.tsv"],
    script:
        "../scripts/report.py"


rule report_pdf:
    input:
        print_html="results/report/print.html",
        code="report/pdf.py",
    output:
        pdf=report("report/report.pdf", caption="../report/report.rst", category="Report"),
        pdf_sha256="report/report.pdf.sha256",
    log:
        "logs/report_pdf.log",
    benchmark:
        "benchmarks/out/report_pdf.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/report_pdf.py"
