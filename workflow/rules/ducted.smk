# Ducted-fan VTOL (paper 000): trim_hover -> bemt -> hover_linear (-> generic modes, lqr of
# modes.smk) -> sim_pitch_pulse; ducted_audit checks the paper's numbers against its own
# equations.  linear_generic: generic linear vehicles (config generic_vehicles) -> results/{name}/linear.nc.
import re as _re

DUCTED_CLAIMS = "data/published/claims_ducted.csv"


rule trim_hover:
    input:
        check="results/data_check.json",
        claims=DUCTED_CLAIMS,
    output:
        multiext("results/ducted/trim_hover", ".nc", ".nc.sha256"),
    log:
        "logs/ducted/trim_hover.log",
    benchmark:
        "benchmarks/out/ducted_trim_hover.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        hover=lambda w: slice_of("ducted", "hover"),
    script:
        "../scripts/ducted_trim_hover.py"


rule bemt:
    input:
        check="results/data_check.json",
        table1=_ducted_file("table1"),
        trim="results/ducted/trim_hover.nc",
    output:
        multiext("results/ducted/bemt", ".nc", ".nc.sha256"),
    log:
        "logs/ducted/bemt.log",
    benchmark:
        "benchmarks/out/ducted_bemt.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        bemt=lambda w: slice_of("ducted", "bemt"),
    script:
        "../scripts/ducted_bemt.py"


rule hover_linear:
    input:
        check="results/data_check.json",
        table2=_ducted_file("table2"),
        trim="results/ducted/trim_hover.nc",
        bemt="results/ducted/bemt.nc",
    output:
        multiext("results/ducted/linear", ".nc", ".nc.sha256"),
    log:
        "logs/ducted/hover_linear.log",
    benchmark:
        "benchmarks/out/ducted_hover_linear.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        linear=lambda w: slice_of("ducted", "linear"),
    script:
        "../scripts/ducted_linear.py"


rule ducted_audit:
    input:
        check="results/data_check.json",
        table1=_ducted_file("table1"),
        table2=_ducted_file("table2"),
        table3=_ducted_file("table3"),
        table4=_ducted_file("table4"),
        trim="results/ducted/trim_hover.nc",
    output:
        multiext("results/ducted/audit", ".nc", ".nc.sha256"),
    log:
        "logs/ducted/ducted_audit.log",
    benchmark:
        "benchmarks/out/ducted_ducted_audit.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        bemt=lambda w: slice_of("ducted", "bemt"),
        audit=lambda w: slice_of("ducted", "audit"),
    script:
        "../scripts/ducted_audit.py"


rule sim_pitch_pulse:
    input:
        linear="results/ducted/linear.nc",
        lqr="results/ducted/lqr.nc",
    output:
        multiext("results/ducted/sim_pitch_pulse", ".nc", ".nc.sha256"),
    log:
        "logs/ducted/sim_pitch_pulse.log",
    benchmark:
        "benchmarks/out/ducted_sim_pitch_pulse.tsv"
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        sim=lambda w: slice_of("ducted", "sim"),
    script:
        "../scripts/ducted_sim_pitch_pulse.py"


# ---- generic linear vehicles: config generic_vehicles: {name: {kind, file, ...}} ----
_GENERIC = _generic_names()


rule linear_generic:
    input:
        check="results/data_check.json",
        table=_generic_file,
    output:
        multiext("results/{gvehicle}/linear", ".nc", ".nc.sha256"),
    log:
        "logs/{gvehicle}/linear_generic.log",
    benchmark:
        "benchmarks/out/{gvehicle}_linear_generic.tsv"
    wildcard_constraints:
        gvehicle="|".join(_re.escape(n) for n in _GENERIC) if _GENERIC else "(?!x)x",
    conda:
        "../envs/vtolstudy.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        entry=lambda w: _generic_entry(w.gvehicle),
    script:
        "../scripts/ducted_linear_generic.py"


# the generic vehicles' report section (report/generic_section.py, report/build.py SECTIONS)
globals().setdefault("REPORT_SECTION_INPUTS", {})["generic_section"] = {
    **{f"{Path(f).parent.name}/{Path(f).stem}": f for f in generic_artifacts()},
    "code": "report/generic.py",
    "template": "report/templates/_generic.html.j2",
}
