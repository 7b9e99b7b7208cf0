# Generic modal analysis and LQR design for every vehicle that has a linear model
# results/{vehicle}/linear.nc (A (sweep, state, state_in), B (sweep, state, input)), and for every
# Vertigo model variant (results/vertigo/variants/<name>/linear.nc: {vdir} as in vertigo.smk).
# Config slices: config[vehicle]["modes"] (optional) and config[vehicle]["lqr"]; a Vertigo variant's
# merged config (vtolstudy.configcheck.chain.stage_params).


rule modes:
    input:
        vehicle_linear,
    output:
        "results/{vehicle}/{vdir}modes.nc",
    log:
        "logs/{vehicle}/{vdir}modes.log",
    benchmark:
        "benchmarks/out/{vehicle}/{vdir}modes.tsv"
    wildcard_constraints:
        vehicle="[A-Za-z0-9_]+",
        vdir=VDIR_PATTERN,
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        spec=lambda w: vehicle_spec(w, "modes"),
    script:
        "../scripts/modes.py"


rule lqr:
    input:
        vehicle_linear,
    output:
        "results/{vehicle}/{vdir}lqr.nc",
    log:
        "logs/{vehicle}/{vdir}lqr.log",
    benchmark:
        "benchmarks/out/{vehicle}/{vdir}lqr.tsv"
    wildcard_constraints:
        vehicle="[A-Za-z0-9_]+",
        vdir=VDIR_PATTERN,
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        spec=lambda w: vehicle_spec(w, "lqr"),
    script:
        "../scripts/lqr.py"
