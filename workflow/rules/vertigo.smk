# Vertigo tail-sitter (paper 001): calibrate -> identify_propulsion -> trim -> identify -> linearize
# (modes and lqr are the generic rules of modes.smk), simulate.

VERTIGO_CLAIMS = "data/published/claims_vertigo.csv"


rule calibrate:
    input:
        check="results/data_check.json",
        wings="data/external/low_ar_wings/inverse_zimmerman_tidy.csv",
        claims=VERTIGO_CLAIMS,
    output:
        "results/vertigo/aero.nc",
    log:
        "logs/vertigo/calibrate.log",
    benchmark:
        "benchmarks/out/vertigo_calibrate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        paper=lambda w: values_of(slice_of("vertigo", "aero", "paper")),
        chord=lambda w: slice_of("vertigo", "aero", "chord"),
        external=lambda w: slice_of("vertigo", "aero", "external"),
        selected=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
    script:
        "../scripts/calibrate.py"


rule identify_propulsion:
    input:
        check="results/data_check.json",
        aero="results/vertigo/aero.nc",
        claims=VERTIGO_CLAIMS,
    output:
        "results/vertigo/propulsion.nc",
    log:
        "logs/vertigo/identify_propulsion.log",
    benchmark:
        "benchmarks/out/vertigo_identify_propulsion.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        propulsion=lambda w: propulsion_static(config["vertigo"]),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"], dynamic=False),
        trim=lambda w: slice_of("vertigo", "trim"),
    script:
        "../scripts/identify_propulsion.py"


rule trim:
    input:
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
    output:
        "results/vertigo/trim.nc",
    log:
        "logs/vertigo/trim.log",
    benchmark:
        "benchmarks/out/vertigo_trim.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"], dynamic=False),
        trim=lambda w: slice_of("vertigo", "trim"),
    script:
        "../scripts/trim.py"


rule tunnel:
    input:
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
    output:
        "results/vertigo/tunnel.nc",
    log:
        "logs/vertigo/tunnel.log",
    benchmark:
        "benchmarks/out/vertigo_tunnel.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"], dynamic=False),
        trim=lambda w: slice_of("vertigo", "trim"),
        tunnel=lambda w: slice_of("vertigo", "tunnel"),
    script:
        "../scripts/tunnel.py"


rule identify:
    input:
        check="results/data_check.json",
        trim="results/vertigo/trim.nc",
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        claims=VERTIGO_CLAIMS,
    output:
        "results/vertigo/identified.nc",
    log:
        "logs/vertigo/identify.log",
    benchmark:
        "benchmarks/out/vertigo_identify.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        dynamics=lambda w: slice_of("vertigo", "dynamics"),
    script:
        "../scripts/identify.py"


rule linearize:
    input:
        trim="results/vertigo/trim.nc",
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
    output:
        "results/vertigo/linear.nc",
    log:
        "logs/vertigo/linearize.log",
    benchmark:
        "benchmarks/out/vertigo_linearize.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
    script:
        "../scripts/linearize.py"


rule simulate:
    input:
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        linear="results/vertigo/linear.nc",
        lqr="results/vertigo/lqr.nc",
    output:
        "results/vertigo/sim_transition.nc",
    log:
        "logs/vertigo/simulate.log",
    benchmark:
        "benchmarks/out/vertigo_simulate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        simulate=lambda w: slice_of("vertigo", "simulate"),
    script:
        "../scripts/simulate.py"


rule schedule_check:
    input:
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        linear="results/vertigo/linear.nc",
        lqr="results/vertigo/lqr.nc",
    output:
        "results/vertigo/schedule_check.nc",
    log:
        "logs/vertigo/schedule_check.log",
    benchmark:
        "benchmarks/out/vertigo_schedule_check.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        params=lambda w: values_of(slice_of("vertigo", "params")),
        lift_law=lambda w: slice_of("vertigo", "aero", "lift_law"),
        coefficient_set=lambda w: slice_of("vertigo", "aero", "coefficient_set"),
        model=lambda w: vertigo_model(config["vertigo"]),
        refine=10,
        tol=lambda w: slice_of("vertigo", "trim", "tol"),
    script:
        "../scripts/schedule_check.py"
