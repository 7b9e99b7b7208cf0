# Model variants of the Vertigo study (issue 10): config vertigo.variants names each variant and a small
# override of the default vertigo config. Every rule here carries a {variant} wildcard and writes
# results/vertigo/variants/{variant}/; its params are the default slice with the variant's overrides
# merged (common.smk: variant_config), so editing one variant's override reruns that variant only.
# The default variant is the main chain itself (results/vertigo/*.nc): nothing is computed twice.
# A variant reuses any artifact of the default chain whose config (its stage's slice and every upstream
# stage's) equals the default's (common.smk: variant_artifact): a variant of the hand-over reruns only
# the simulation, one of the hub term identify onward, one of the N_p law everything from identify_propulsion.

VARIANT_DIR = "results/{vehicle}/variants/{variant}"


wildcard_constraints:
    variant=r"(?!default/)(?!default$)[a-z][a-z0-9_]*",


rule variant_calibrate:
    input:
        check="results/data_check.json",
        wings="data/external/low_ar_wings/inverse_zimmerman_tidy.csv",
        claims=VERTIGO_CLAIMS,
    output:
        "results/{vehicle}/variants/{variant}/aero.nc",
    log:
        "logs/{vehicle}/variants/{variant}/calibrate.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_calibrate.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        paper=lambda w: values_of(_vcfg(w)["aero"]["paper"]),
        chord=lambda w: _vcfg(w)["aero"]["chord"],
        external=lambda w: _vcfg(w)["aero"]["external"],
        selected=lambda w: _vcfg(w)["aero"]["coefficient_set"],
    script:
        "../scripts/calibrate.py"


rule variant_identify_propulsion:
    input:
        check="results/data_check.json",
        aero=variant_aero,
        claims=VERTIGO_CLAIMS,
    output:
        "results/{vehicle}/variants/{variant}/propulsion.nc",
    log:
        "logs/{vehicle}/variants/{variant}/identify_propulsion.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_identify_propulsion.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        propulsion=lambda w: propulsion_static(_vcfg(w)),
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w), dynamic=False),
        trim=lambda w: _vcfg(w)["trim"],
    script:
        "../scripts/identify_propulsion.py"


rule variant_trim:
    input:
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
    output:
        "results/{vehicle}/variants/{variant}/trim.nc",
    log:
        "logs/{vehicle}/variants/{variant}/trim.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_trim.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w), dynamic=False),
        trim=lambda w: _vcfg(w)["trim"],
    script:
        "../scripts/trim.py"


rule variant_tunnel:
    input:
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
    output:
        "results/{vehicle}/variants/{variant}/tunnel.nc",
    log:
        "logs/{vehicle}/variants/{variant}/tunnel.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_tunnel.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w), dynamic=False),
        trim=lambda w: _vcfg(w)["trim"],
        tunnel=lambda w: _vcfg(w)["tunnel"],
    script:
        "../scripts/tunnel.py"


rule variant_identify:
    input:
        check="results/data_check.json",
        trim=lambda w: variant_artifact(w.variant, "trim"),
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
        claims=VERTIGO_CLAIMS,
    output:
        "results/{vehicle}/variants/{variant}/identified.nc",
    log:
        "logs/{vehicle}/variants/{variant}/identify.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_identify.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w)),
        dynamics=lambda w: _vcfg(w)["dynamics"],
    script:
        "../scripts/identify.py"


rule variant_linearize:
    input:
        trim=lambda w: variant_artifact(w.variant, "trim"),
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
        identified=lambda w: variant_artifact(w.variant, "identified"),
    output:
        "results/{vehicle}/variants/{variant}/linear.nc",
    log:
        "logs/{vehicle}/variants/{variant}/linearize.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_linearize.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w)),
    script:
        "../scripts/linearize.py"


rule variant_modes:
    input:
        lambda w: variant_artifact(w.variant, "linear"),
    output:
        "results/{vehicle}/variants/{variant}/modes.nc",
    log:
        "logs/{vehicle}/variants/{variant}/modes.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_modes.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        spec=lambda w: _vcfg(w).get("modes", {}),
    script:
        "../scripts/modes.py"


rule variant_lqr:
    input:
        lambda w: variant_artifact(w.variant, "linear"),
    output:
        "results/{vehicle}/variants/{variant}/lqr.nc",
    log:
        "logs/{vehicle}/variants/{variant}/lqr.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_lqr.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        spec=lambda w: _vcfg(w)["lqr"],
    script:
        "../scripts/lqr.py"


rule variant_simulate:
    input:
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
        identified=lambda w: variant_artifact(w.variant, "identified"),
        linear=lambda w: variant_artifact(w.variant, "linear"),
        lqr=lambda w: variant_artifact(w.variant, "lqr"),
    output:
        "results/{vehicle}/variants/{variant}/sim_transition.nc",
    log:
        "logs/{vehicle}/variants/{variant}/simulate.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_simulate.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w)),
        simulate=lambda w: _vcfg(w)["simulate"],
    script:
        "../scripts/simulate.py"


rule variant_validate:
    input:
        check="results/data_check.json",
        claims=[VERTIGO_CLAIMS],
        errata=["data/published/errata_vertigo.csv"],
        artifacts=_variant_validation_artifacts,
    output:
        "results/{vehicle}/variants/{variant}/validation.csv",
    log:
        "logs/{vehicle}/variants/{variant}/validate.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_validate.tsv"
    wildcard_constraints:
        vehicle="vertigo",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        vehicles=["vertigo"],
        variant=lambda w: w.variant,
        aliases=lambda w: {variant_artifact(w.variant, s): f"vertigo/{s}" for s in VARIANT_VALIDATION_STAGES},
    script:
        "../scripts/validate.py"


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
