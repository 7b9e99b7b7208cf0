# The Vertigo tail-sitter chain (paper 001), written once for the default and every model variant:
#   calibrate -> identify_propulsion -> trim, tunnel -> identify -> linearize -> (modes, lqr: modes.smk)
#   -> simulate, schedule_check.
# The wildcard {vdir} is '' for the default (results/vertigo/<stage>.nc) and 'variants/<name>/' for a
# variant of vertigo.variants (results/vertigo/variants/<name>/<stage>.nc). Each rule's params are its
# stage's slice of the variant's merged config (vtolstudy.configcheck.chain.stage_params), and its
# inputs are the upstream artifacts of that variant: the default's wherever the variant's overrides
# leave a stage and everything upstream of it untouched (chain.artifact), so nothing is computed twice.

VERTIGO_CLAIMS = "data/published/claims_vertigo.csv"


wildcard_constraints:
    vdir=VDIR_PATTERN,


rule calibrate:
    input:
        check="results/data_check.json",
        wings="data/external/low_ar_wings/inverse_zimmerman_tidy.csv",
        claims=VERTIGO_CLAIMS,
    output:
        "results/vertigo/{vdir}aero.nc",
    log:
        "logs/vertigo/{vdir}calibrate.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}calibrate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=chain_param("aero", "params"),
        paper=chain_param("aero", "paper"),
        chord=chain_param("aero", "chord"),
        external=chain_param("aero", "external"),
        selected=chain_param("aero", "selected"),
    script:
        "../scripts/calibrate.py"


rule identify_propulsion:
    input:
        check="results/data_check.json",
        aero=chain_input("aero"),
        claims=VERTIGO_CLAIMS,
    output:
        "results/vertigo/{vdir}propulsion.nc",
    log:
        "logs/vertigo/{vdir}identify_propulsion.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}identify_propulsion.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        params=chain_param("propulsion", "params"),
        propulsion=chain_param("propulsion", "propulsion"),
        lift_law=chain_param("propulsion", "lift_law"),
        coefficient_set=chain_param("propulsion", "coefficient_set"),
        model=chain_param("propulsion", "model"),
        trim=chain_param("propulsion", "trim"),
    script:
        "../scripts/identify_propulsion.py"


rule trim:
    input:
        aero=chain_input("aero"),
        propulsion=chain_input("propulsion"),
    output:
        "results/vertigo/{vdir}trim.nc",
    log:
        "logs/vertigo/{vdir}trim.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}trim.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=chain_param("trim", "params"),
        lift_law=chain_param("trim", "lift_law"),
        coefficient_set=chain_param("trim", "coefficient_set"),
        model=chain_param("trim", "model"),
        trim=chain_param("trim", "trim"),
    script:
        "../scripts/trim.py"


rule tunnel:
    input:
        aero=chain_input("aero"),
        propulsion=chain_input("propulsion"),
    output:
        "results/vertigo/{vdir}tunnel.nc",
    log:
        "logs/vertigo/{vdir}tunnel.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}tunnel.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=chain_param("tunnel", "params"),
        lift_law=chain_param("tunnel", "lift_law"),
        coefficient_set=chain_param("tunnel", "coefficient_set"),
        model=chain_param("tunnel", "model"),
        trim=chain_param("tunnel", "trim"),
        tunnel=chain_param("tunnel", "tunnel"),
    script:
        "../scripts/tunnel.py"


rule identify:
    input:
        check="results/data_check.json",
        trim=chain_input("trim"),
        aero=chain_input("aero"),
        propulsion=chain_input("propulsion"),
        claims=VERTIGO_CLAIMS,
    output:
        "results/vertigo/{vdir}identified.nc",
    log:
        "logs/vertigo/{vdir}identify.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}identify.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=chain_param("identified", "params"),
        lift_law=chain_param("identified", "lift_law"),
        coefficient_set=chain_param("identified", "coefficient_set"),
        model=chain_param("identified", "model"),
        dynamics=chain_param("identified", "dynamics"),
    script:
        "../scripts/identify.py"


rule linearize:
    input:
        trim=chain_input("trim"),
        aero=chain_input("aero"),
        propulsion=chain_input("propulsion"),
        identified=chain_input("identified"),
    output:
        "results/vertigo/{vdir}linear.nc",
    log:
        "logs/vertigo/{vdir}linearize.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}linearize.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=chain_param("linear", "params"),
        lift_law=chain_param("linear", "lift_law"),
        coefficient_set=chain_param("linear", "coefficient_set"),
        model=chain_param("linear", "model"),
    script:
        "../scripts/linearize.py"


rule simulate:
    input:
        aero=chain_input("aero"),
        propulsion=chain_input("propulsion"),
        identified=chain_input("identified"),
        linear=chain_input("linear"),
        lqr=chain_input("lqr"),
    output:
        "results/vertigo/{vdir}sim_transition.nc",
    log:
        "logs/vertigo/{vdir}simulate.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}simulate.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        params=chain_param("sim_transition", "params"),
        lift_law=chain_param("sim_transition", "lift_law"),
        coefficient_set=chain_param("sim_transition", "coefficient_set"),
        model=chain_param("sim_transition", "model"),
        simulate=chain_param("sim_transition", "simulate"),
    script:
        "../scripts/simulate.py"


rule schedule_check:
    input:
        aero=chain_input("aero"),
        propulsion=chain_input("propulsion"),
        identified=chain_input("identified"),
        linear=chain_input("linear"),
        lqr=chain_input("lqr"),
    output:
        "results/vertigo/{vdir}schedule_check.nc",
    log:
        "logs/vertigo/{vdir}schedule_check.log",
    benchmark:
        "benchmarks/out/vertigo/{vdir}schedule_check.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=15,
    params:
        params=chain_param("schedule_check", "params"),
        lift_law=chain_param("schedule_check", "lift_law"),
        coefficient_set=chain_param("schedule_check", "coefficient_set"),
        model=chain_param("schedule_check", "model"),
        refine=chain_param("schedule_check", "refine"),
        tol=chain_param("schedule_check", "tol"),
    script:
        "../scripts/schedule_check.py"
