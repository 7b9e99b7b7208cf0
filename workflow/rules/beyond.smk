# Issue 24: what the Vertigo paper leaves undone (sec. 8). Optimised transitions by direct collocation
# (optimise_transition), tracked by the gain-scheduled LQR (track_optimum), and the robustness of the
# schedule (robustness). The default model only. A weight or constraint edit (vertigo.optimise) reruns
# optimise_transition, track_optimum and the report; vertigo.robustness reruns robustness and the report.
BEYOND_OPTIMAL = "results/vertigo/optimal.nc"
BEYOND_TRACKED = "results/vertigo/sim_optimal.nc"
BEYOND_ROBUSTNESS = "results/vertigo/robustness.nc"
globals().setdefault("REPORT_SECTION_INPUTS", {})["beyond"] = {
    "optimal": BEYOND_OPTIMAL,
    "tracked": BEYOND_TRACKED,
    **({"robustness": BEYOND_ROBUSTNESS} if uq_enabled() else {}),  # it reads the uncertainty samples
    "ramp": "results/vertigo/sim_transition.nc",
    "code": "report/beyond.py",
    "template": "report/templates/_beyond.html.j2",
}


rule optimise_transition:
    input:
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        trim="results/vertigo/trim.nc",
    output:
        multiext(BEYOND_OPTIMAL[: -len(".nc")], ".nc", ".nc.sha256"),
    log:
        "logs/vertigo/optimise_transition.log",
    benchmark:
        "benchmarks/out/vertigo/optimise_transition.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        params=beyond_param("params"),
        lift_law=beyond_param("lift_law"),
        coefficient_set=beyond_param("coefficient_set"),
        model=beyond_param("model"),
        simulate=lambda w: beyond_simulate_start(),
        optimise=lambda w: slice_of("vertigo", "optimise"),
    script:
        "../scripts/optimise_transition.py"


rule track_optimum:
    input:
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        linear="results/vertigo/linear.nc",
        lqr="results/vertigo/lqr.nc",
        optimal=BEYOND_OPTIMAL,
        ramp="results/vertigo/sim_transition.nc",
    output:
        multiext(BEYOND_TRACKED[: -len(".nc")], ".nc", ".nc.sha256"),
    log:
        "logs/vertigo/track_optimum.log",
    benchmark:
        "benchmarks/out/vertigo/track_optimum.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        params=beyond_param("params"),
        lift_law=beyond_param("lift_law"),
        coefficient_set=beyond_param("coefficient_set"),
        model=beyond_param("model"),
        simulate=beyond_param("simulate"),
    script:
        "../scripts/track_optimum.py"


rule robustness:
    input:
        check="results/data_check.json",
        aero="results/vertigo/aero.nc",
        propulsion="results/vertigo/propulsion.nc",
        identified="results/vertigo/identified.nc",
        linear="results/vertigo/linear.nc",
        lqr="results/vertigo/lqr.nc",
        propagation="results/vertigo/uq/propagation.nc",
        claims=VERTIGO_CLAIMS,
    output:
        multiext(BEYOND_ROBUSTNESS[: -len(".nc")], ".nc", ".nc.sha256"),
    log:
        "logs/vertigo/robustness.log",
    benchmark:
        "benchmarks/out/vertigo/robustness.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        params=beyond_param("params"),
        lift_law=beyond_param("lift_law"),
        coefficient_set=beyond_param("coefficient_set"),
        model=beyond_param("model"),
        uq_params=lambda w: slice_of("vertigo", "params"),
        uncertainty=lambda w: slice_of("vertigo", "uncertainty"),
        trim=lambda w: slice_of("vertigo", "trim"),
        lqr=lambda w: slice_of("vertigo", "lqr"),
        robustness=lambda w: slice_of("vertigo", "robustness"),
    script:
        "../scripts/robustness.py"
