# Generic modal analysis and LQR design for every vehicle that has a linear model
# results/{vehicle}/linear.nc (A (sweep, state, state_in), B (sweep, state, input)).
# Config slices: config[vehicle]["modes"] (optional) and config[vehicle]["lqr"].


rule modes:
    input:
        "results/{vehicle}/linear.nc",
    output:
        "results/{vehicle}/modes.nc",
    log:
        "logs/{vehicle}/modes.log",
    benchmark:
        "benchmarks/out/{vehicle}_modes.tsv"
    wildcard_constraints:
        vehicle="[A-Za-z0-9_]+",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        spec=lambda w: _vehicle_block(w.vehicle, "modes", required=False),
    script:
        "../scripts/modes.py"


rule lqr:
    input:
        "results/{vehicle}/linear.nc",
    output:
        "results/{vehicle}/lqr.nc",
    log:
        "logs/{vehicle}/lqr.log",
    benchmark:
        "benchmarks/out/{vehicle}_lqr.tsv"
    wildcard_constraints:
        vehicle="[A-Za-z0-9_]+",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        spec=lambda w: _vehicle_block(w.vehicle, "lqr"),
    script:
        "../scripts/lqr.py"
