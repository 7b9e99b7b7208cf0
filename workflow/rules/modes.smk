# Modal analysis and LQR design (issue 27: one job each for every vehicle and every Vertigo model
# variant): results/{vehicle}/linear.nc (A (sweep, state, state_in), B (sweep, state, input)) ->
# results/{vehicle}/modes.nc, lqr.nc, and for a Vertigo variant whose linear model differs from the
# default's (or whose lqr block does) results/vertigo/variants/<name>/modes.nc, lqr.nc.
# Config slices: config[vehicle]["modes"] (optional) and config[vehicle]["lqr"]; a Vertigo variant's
# merged config (vtolstudy.configcheck.chain.stage_params). Items: common.smk chain_batch.


rule modes:
    input:
        chain_inputs("modes"),
    output:
        chain_outputs("modes"),
    log:
        "logs/modes.log",
    benchmark:
        "benchmarks/out/modes.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("modes"),
    script:
        "../scripts/modes.py"


rule lqr:
    input:
        chain_inputs("lqr"),
    output:
        chain_outputs("lqr"),
    log:
        "logs/lqr.log",
    benchmark:
        "benchmarks/out/lqr.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        batch=chain_params("lqr"),
    script:
        "../scripts/lqr.py"
