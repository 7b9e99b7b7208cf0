# Uncertainty propagation (scatter-gather over chunks of samples) and Sobol indices (Vertigo).
# With vertigo.uncertainty.chunks = 1 (the default, issue 27) there is no scatter: uq_gather and
# uq_sobol compute the one chunk in their own job (two jobs, not six; the numbers are the same).
# Config: vertigo.uncertainty (config/README.md). Outputs under results/vertigo/uq/.
# Calibration-consistent (issue 18): each sample draws the calibration targets (claims table) and
# re-solves the calibrated parameters with the calibration rules' own bounds (aero.chord,
# propulsion, dynamics).


rule uq_chunk:
    input:
        check="results/data_check.json",
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        claims=VERTIGO_CLAIMS,
    output:
        temp(multiext("results/vertigo/uq/chunk_{i}", ".nc", ".nc.sha256")),
    log:
        "logs/vertigo/uq_chunk_{i}.log",
    benchmark:
        "benchmarks/out/vertigo_uq_chunk_{i}.tsv"
    wildcard_constraints:
        i="[0-9]+",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=20,
    params:
        uncertainty=lambda w: uq_slice("n_samples", "seed", "method", "chunks", "inputs"),
        params=lambda w: slice_of("vertigo", "params"),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        trim=lambda w: slice_of("vertigo", "trim"),
        lqr=lambda w: slice_of("vertigo", "lqr"),
        chord=lambda w: slice_of("vertigo", "aero", "chord"),
        propulsion=lambda w: slice_of("vertigo", "propulsion"),
        dynamics=lambda w: slice_of("vertigo", "dynamics"),
        tunnel=lambda w: slice_of("vertigo", "tunnel"),
    script:
        "../scripts/uq_chunk.py"


rule uq_gather:
    input:
        check="results/data_check.json",
        chunks=uq_chunk_files(),
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        claims=VERTIGO_CLAIMS,
    output:
        multiext("results/vertigo/uq/propagation", ".nc", ".nc.sha256"),
    log:
        "logs/vertigo/uq_gather.log",
    benchmark:
        "benchmarks/out/vertigo_uq_gather.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        # the samples it gathers, recorded in its provenance: an edit reruns it even when the chunk
        # files are gone (killed or cleaned), issue 22; with chunks = 1 it computes the one chunk
        # itself (issue 27), hence the chunk's slices
        uncertainty=lambda w: uq_slice("n_samples", "seed", "method", "chunks", "inputs"),
        params=lambda w: slice_of("vertigo", "params"),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        trim=lambda w: slice_of("vertigo", "trim"),
        lqr=lambda w: slice_of("vertigo", "lqr"),
        chord=lambda w: slice_of("vertigo", "aero", "chord"),
        propulsion=lambda w: slice_of("vertigo", "propulsion"),
        dynamics=lambda w: slice_of("vertigo", "dynamics"),
        tunnel=lambda w: slice_of("vertigo", "tunnel"),
    script:
        "../scripts/uq_gather.py"


rule uq_sobol_chunk:
    input:
        check="results/data_check.json",
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        claims=VERTIGO_CLAIMS,
    output:
        temp(multiext("results/vertigo/uq/sobol_runs_{i}", ".nc", ".nc.sha256")),
    log:
        "logs/vertigo/uq_sobol_chunk_{i}.log",
    benchmark:
        "benchmarks/out/vertigo_uq_sobol_chunk_{i}.tsv"
    wildcard_constraints:
        i="[0-9]+",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=30,
    params:
        uncertainty=lambda w: uq_slice("seed", "chunks", "sobol", "inputs"),
        params=lambda w: slice_of("vertigo", "params"),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        trim=lambda w: slice_of("vertigo", "trim"),
        lqr=lambda w: slice_of("vertigo", "lqr"),
        chord=lambda w: slice_of("vertigo", "aero", "chord"),
        propulsion=lambda w: slice_of("vertigo", "propulsion"),
        dynamics=lambda w: slice_of("vertigo", "dynamics"),
    script:
        "../scripts/uq_sobol_chunk.py"


rule uq_sobol:
    input:
        check="results/data_check.json",
        runs=uq_sobol_chunk_files(),
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        claims=VERTIGO_CLAIMS,
    output:
        multiext("results/vertigo/uq/sobol", ".nc", ".nc.sha256"),
    log:
        "logs/vertigo/uq_sobol.log",
    benchmark:
        "benchmarks/out/vertigo_uq_sobol.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        # with chunks = 1 it runs the design itself (issue 27), hence the chunk's slices
        uncertainty=lambda w: uq_slice("seed", "chunks", "sobol", "inputs"),
        params=lambda w: slice_of("vertigo", "params"),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        trim=lambda w: slice_of("vertigo", "trim"),
        lqr=lambda w: slice_of("vertigo", "lqr"),
        chord=lambda w: slice_of("vertigo", "aero", "chord"),
        propulsion=lambda w: slice_of("vertigo", "propulsion"),
        dynamics=lambda w: slice_of("vertigo", "dynamics"),
    script:
        "../scripts/uq_sobol.py"
