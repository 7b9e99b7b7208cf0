# Issue 23: outputs flagged for `snakemake --report report.zip` (Snakemake's own report: the HTML/PDF
# report, the validation tables and the main figures as PNG files). The report() flags of the report and
# validation files are on their rules (report.smk); this rule writes the figures as files.


rule report_figure_files:
    input:
        figures="results/report/figures_{vehicle}.json",
    output:
        report(
            directory("results/report/figures/{vehicle}"),
            patterns=["{name}.png"],
            caption="../report/figure.rst",
            category="Figures",
            subcategory="{vehicle}",
        ),
    log:
        "logs/report_figure_files_{vehicle}.log",
    benchmark:
        "benchmarks/out/report_figure_files_{vehicle}.tsv"
    wildcard_constraints:
        vehicle="[a-z_]+",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/report_figure_files.py"
