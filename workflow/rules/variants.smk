# Model variants of the Vertigo study (issue 10): config vertigo.variants names each variant and a small
# override of the default vertigo config. The chain itself is written once (vertigo.smk, modes.smk, the
# validate rule of report.smk), the variant a wildcard: results/vertigo/variants/<name>/ holds only the
# artifacts a variant's overrides change (vtolstudy.configcheck.chain.artifact): a variant of the
# hand-over reruns only the simulation, one of the hub term identify onward, one of the N_p law
# everything from identify_propulsion. This file gathers the variants' validation tables.


rule variants_ablation:
    input:
        default="results/validation.csv",
        variants=lambda w: [f"results/vertigo/variants/{v}/validation.csv" for v in variant_names() if v != "default"],
    output:
        "results/vertigo/variants/ablation.nc",
    log:
        "logs/vertigo/variants/ablation.log",
    benchmark:
        "benchmarks/out/variants_ablation.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        variants=lambda w: variant_names(),
        overrides=lambda w: {v: variant_overrides(v) for v in variant_names()},
    script:
        "../scripts/variants_ablation.py"
