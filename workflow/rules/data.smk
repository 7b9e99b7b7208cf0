# check_data: verify every input of data/datapackage.json (Table Schema and sha256).


rule check_data:
    input:
        package="data/datapackage.json",
        files=datapackage_files(),
        provenance=lambda w: provenance_hook(w),  # no file: stale artifacts forced (provenance.smk)
    output:
        multiext("results/data_check", ".json", ".json.sha256"),
    log:
        "logs/check_data.log",
    benchmark:
        "benchmarks/out/check_data.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/check_data.py"


# verify: re-hash every artifact of `rule all` against the sha256 its producer recorded
# (<artifact>.sha256); names each missing, unrecorded or changed file and the rule to rerun.
# Run it on demand: `snakemake --cores 1 verify` (it has no output, so it always runs).
rule verify:
    log:
        "logs/verify.log",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        files=lambda w: [f for f in all_targets() + bookkeeping_targets() if not f.endswith(".sha256")],
    script:
        "../scripts/verify.py"
