# Ducted-fan VTOL (paper 000): trim_hover -> bemt -> hover_linear (-> generic modes, lqr of
# modes.smk) -> sim_pitch_pulse; ducted_audit checks the paper's numbers against its own
# equations.  linear_generic: generic linear vehicles (config generic_vehicles) -> results/{name}/linear.nc.
import re as _re

DUCTED_CLAIMS = "data/published/claims_ducted.csv"


def _ducted_file(key):
    return lambda w: slice_of("ducted", "data", key)


rule trim_hover:
    input:
        check="results/data_check.json",
        claims=DUCTED_CLAIMS,
    output:
        "results/ducted/trim_hover.nc",
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        hover=lambda w: slice_of("ducted", "hover"),
    log:
        "logs/ducted/trim_hover.log",
    benchmark:
        "benchmarks/out/ducted_trim_hover.tsv"
    script:
        "../scripts/ducted_trim_hover.py"


rule bemt:
    input:
        check="results/data_check.json",
        table1=_ducted_file("table1"),
        trim="results/ducted/trim_hover.nc",
    output:
        "results/ducted/bemt.nc",
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        bemt=lambda w: slice_of("ducted", "bemt"),
    log:
        "logs/ducted/bemt.log",
    benchmark:
        "benchmarks/out/ducted_bemt.tsv"
    script:
        "../scripts/ducted_bemt.py"


rule hover_linear:
    input:
        check="results/data_check.json",
        table2=_ducted_file("table2"),
        trim="results/ducted/trim_hover.nc",
        bemt="results/ducted/bemt.nc",
    output:
        "results/ducted/linear.nc",
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        linear=lambda w: slice_of("ducted", "linear"),
    log:
        "logs/ducted/hover_linear.log",
    benchmark:
        "benchmarks/out/ducted_hover_linear.tsv"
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
        "results/ducted/audit.nc",
    params:
        params=lambda w: values_of(slice_of("ducted", "params")),
        bemt=lambda w: slice_of("ducted", "bemt"),
        audit=lambda w: slice_of("ducted", "audit"),
    log:
        "logs/ducted/ducted_audit.log",
    benchmark:
        "benchmarks/out/ducted_ducted_audit.tsv"
    script:
        "../scripts/ducted_audit.py"


rule sim_pitch_pulse:
    input:
        linear="results/ducted/linear.nc",
        lqr="results/ducted/lqr.nc",
    output:
        "results/ducted/sim_pitch_pulse.nc",
    params:
        sim=lambda w: slice_of("ducted", "sim"),
    log:
        "logs/ducted/sim_pitch_pulse.log",
    benchmark:
        "benchmarks/out/ducted_sim_pitch_pulse.tsv"
    script:
        "../scripts/ducted_sim_pitch_pulse.py"


# ---- generic linear vehicles: config generic_vehicles: {name: {kind, file, ...}} ----
def _generic_names():
    names = sorted(config.get("generic_vehicles", None) or {})
    bad = [n for n in names if not _re.fullmatch(r"[A-Za-z0-9_]+", n) or n in ("vertigo", "ducted")]
    if bad:
        raise ValueError(f"config generic_vehicles: names {bad} are not allowed (letters, digits, _ only; "
                         f"'vertigo' and 'ducted' are the paper vehicles)")
    return names


def _generic_entry(name):
    return (config.get("generic_vehicles", None) or {})[name]


def _generic_file(w):
    entry = _generic_entry(w.gvehicle)
    if "file" not in entry:
        raise ValueError(f"config generic_vehicles.{w.gvehicle}.file is missing (a CSV path under data/)")
    return entry["file"]


_GENERIC = _generic_names()


rule linear_generic:
    input:
        check="results/data_check.json",
        table=_generic_file,
    output:
        "results/{gvehicle}/linear.nc",
    params:
        entry=lambda w: _generic_entry(w.gvehicle),
    wildcard_constraints:
        gvehicle="|".join(_re.escape(n) for n in _GENERIC) if _GENERIC else "(?!x)x",
    log:
        "logs/{gvehicle}/linear_generic.log",
    benchmark:
        "benchmarks/out/{gvehicle}_linear_generic.tsv"
    script:
        "../scripts/ducted_linear_generic.py"
