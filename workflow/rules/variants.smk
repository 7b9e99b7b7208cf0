# Model variants of the Vertigo study (issue 10): config vertigo.variants names each variant and a small
# override of the default vertigo config. Every rule here carries a {variant} wildcard and writes
# results/vertigo/variants/{variant}/; its params are the default slice with the variant's overrides
# merged (common.smk: variant_config), so editing one variant's override reruns that variant only.
# The default variant is the main chain itself (results/vertigo/*.nc): nothing is computed twice.
# A variant reuses any artifact of the default chain whose config (its stage's slice and every upstream
# stage's) equals the default's (common.smk: variant_artifact): a variant of the hand-over reruns only
# the simulation, one of the hub term identify onward, one of the N_p law everything from identify_propulsion.

VARIANT_DIR = "results/{vehicle}/variants/{variant}"


def _vcfg(w):
    return variant_config(w.variant)


def _vpar(w):
    return values_of(variant_config(w.variant)["params"])


def variant_aero(w):
    return variant_artifact(w.variant, "aero")


wildcard_constraints:
    variant=r"(?!default/)(?!default$)[a-z][a-z0-9_]*",


rule variant_calibrate:
    input:
        check="results/data_check.json",
        wings="data/external/low_ar_wings/inverse_zimmerman_tidy.csv",
        claims=VERTIGO_CLAIMS,
    output:
        VARIANT_DIR + "/aero.nc",
    params:
        params=_vpar,
        paper=lambda w: values_of(_vcfg(w)["aero"]["paper"]),
        chord=lambda w: _vcfg(w)["aero"]["chord"],
        external=lambda w: _vcfg(w)["aero"]["external"],
        selected=lambda w: _vcfg(w)["aero"]["coefficient_set"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/calibrate.log",
    script:
        "../scripts/calibrate.py"


rule variant_identify_propulsion:
    input:
        check="results/data_check.json",
        aero=variant_aero,
        claims=VERTIGO_CLAIMS,
    output:
        VARIANT_DIR + "/propulsion.nc",
    params:
        params=_vpar,
        propulsion=lambda w: propulsion_static(_vcfg(w)),
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w), dynamic=False),
        trim=lambda w: _vcfg(w)["trim"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/identify_propulsion.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_identify_propulsion.tsv"
    script:
        "../scripts/identify_propulsion.py"


rule variant_trim:
    input:
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
    output:
        VARIANT_DIR + "/trim.nc",
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w), dynamic=False),
        trim=lambda w: _vcfg(w)["trim"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/trim.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_trim.tsv"
    script:
        "../scripts/trim.py"


rule variant_tunnel:
    input:
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
    output:
        VARIANT_DIR + "/tunnel.nc",
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w), dynamic=False),
        trim=lambda w: _vcfg(w)["trim"],
        tunnel=lambda w: _vcfg(w)["tunnel"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/tunnel.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_tunnel.tsv"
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
        VARIANT_DIR + "/identified.nc",
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w)),
        dynamics=lambda w: _vcfg(w)["dynamics"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/identify.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_identify.tsv"
    script:
        "../scripts/identify.py"


rule variant_linearize:
    input:
        trim=lambda w: variant_artifact(w.variant, "trim"),
        aero=variant_aero,
        propulsion=lambda w: variant_artifact(w.variant, "propulsion"),
        identified=lambda w: variant_artifact(w.variant, "identified"),
    output:
        VARIANT_DIR + "/linear.nc",
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w)),
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/linearize.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_linearize.tsv"
    script:
        "../scripts/linearize.py"


rule variant_modes:
    input:
        lambda w: variant_artifact(w.variant, "linear"),
    output:
        VARIANT_DIR + "/modes.nc",
    params:
        spec=lambda w: _vcfg(w).get("modes", {}),
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/modes.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_modes.tsv"
    script:
        "../scripts/modes.py"


rule variant_lqr:
    input:
        lambda w: variant_artifact(w.variant, "linear"),
    output:
        VARIANT_DIR + "/lqr.nc",
    params:
        spec=lambda w: _vcfg(w)["lqr"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/lqr.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_lqr.tsv"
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
        VARIANT_DIR + "/sim_transition.nc",
    params:
        params=_vpar,
        lift_law=lambda w: _vcfg(w)["aero"]["lift_law"],
        coefficient_set=lambda w: _vcfg(w)["aero"]["coefficient_set"],
        model=lambda w: vertigo_model(_vcfg(w)),
        simulate=lambda w: _vcfg(w)["simulate"],
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/simulate.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_simulate.tsv"
    script:
        "../scripts/simulate.py"


def _variant_validation_artifacts(w):
    return [variant_artifact(w.variant, s) for s in VARIANT_VALIDATION_STAGES]


rule variant_validate:
    input:
        check="results/data_check.json",
        claims=[VERTIGO_CLAIMS],
        errata=["data/published/errata_vertigo.csv"],
        artifacts=_variant_validation_artifacts,
    output:
        VARIANT_DIR + "/validation.csv",
    params:
        vehicles=["vertigo"],
        variant=lambda w: w.variant,
        aliases=lambda w: {variant_artifact(w.variant, s): f"vertigo/{s}" for s in VARIANT_VALIDATION_STAGES},
    wildcard_constraints:
        vehicle="vertigo",
    log:
        "logs/{vehicle}/variants/{variant}/validate.log",
    benchmark:
        "benchmarks/out/{vehicle}_variant_{variant}_validate.tsv"
    script:
        "../scripts/validate.py"


rule variants_ablation:
    input:
        default="results/validation.csv",
        variants=lambda w: [f"results/vertigo/variants/{v}/validation.csv" for v in variant_names() if v != "default"],
    output:
        "results/vertigo/variants/ablation.nc",
    params:
        variants=lambda w: variant_names(),
        overrides=lambda w: {v: variant_overrides(v) for v in variant_names()},
    log:
        "logs/vertigo/variants/ablation.log",
    benchmark:
        "benchmarks/out/variants_ablation.tsv"
    script:
        "../scripts/variants_ablation.py"
