# Helpers shared by all rule files.  No physics here.
from pathlib import Path
import json as _json
import hashlib as _hashlib


def _commit_once():
    """Resolve the study's git commit once, at parse time on the submitting host, and hand it to
    every job through the environment (workflow/scripts/_common.py reads it): jobs need no git.
    """
    import os
    import sys

    if os.environ.get("VTOLSTUDY_GIT_COMMIT"):
        return
    sys.path.append(str(Path(workflow.current_basedir).parent / "scripts"))  # this file's folder, whatever includes it
    from _git import resolve_git_commit

    os.environ["VTOLSTUDY_GIT_COMMIT"] = resolve_git_commit()


_commit_once()


# passed on to every job (cluster executors included): provenance reads it, no job calls git
envvars:
    "VTOLSTUDY_GIT_COMMIT",


def slice_of(*keys):
    """Return the config sub-tree at ``keys`` (a plain, JSON-serialisable value).

    Rules pass it through ``params:`` so that Snakemake's params trigger reruns
    exactly the rules whose slice changed.
    """
    node = config
    for k in keys:
        node = node[k]
    return node


def values_of(tagged):
    """{name: {value: x, ...}} -> {name: x} for tagged parameter blocks."""
    return {k: (v["value"] if isinstance(v, dict) and "value" in v else v) for k, v in tagged.items()}


def enabled(vehicle):
    return vehicle in config.get("vehicles", [])


def all_targets():
    """Everything `snakemake --cores 2` builds: the report and every artifact (each one a target,
    so a deleted intermediate is rebuilt even when the report is newer)."""
    targets = [
        "results/data_check.json",
        *report_artifacts(),
        *generic_artifacts(),
        *variant_targets(),
        *beyond_targets(),
        "results/validation.csv",
        "report/report.html",
        "report/report.pdf",
    ]
    return list(dict.fromkeys([*targets, *uq_targets()]))


def uq_enabled():
    """The uncertainty stage runs when Vertigo is enabled and vertigo.uncertainty is given."""
    return enabled("vertigo") and "uncertainty" in config.get("vertigo", {})


def uq_chunk_files():
    """results/vertigo/uq/chunk_{i}.nc for i < vertigo.uncertainty.chunks (none when the block is absent)."""
    n = int(config.get("vertigo", {}).get("uncertainty", {}).get("chunks", 0))
    return expand("results/vertigo/uq/chunk_{i}.nc", i=range(n))


def uq_sobol_chunk_files():
    """results/vertigo/uq/sobol_runs_{i}.nc: the Saltelli design runs split like the propagation."""
    return [f.replace("chunk_", "sobol_runs_") for f in uq_chunk_files()]


def uq_slice(*keys):
    """The keys of vertigo.uncertainty a uq rule reads (so that, e.g., a Sobol setting does not rerun the chunks)."""
    block = slice_of("vertigo", "uncertainty")
    return {k: block[k] for k in keys}


def uq_targets():
    """The uncertainty artifacts (empty when the stage is off)."""
    if not uq_enabled():
        return []
    return ["results/vertigo/uq/propagation.nc", "results/vertigo/uq/sobol.nc"]


#: every artifact of a variant's chain (variant_artifact() maps an untouched stage to the default's)
VARIANT_STAGES = ("aero", "propulsion", "trim", "identified", "linear", "modes", "lqr", "sim_transition")


def variant_targets():
    """Every artifact of every declared variant, its validation table and the ablation table."""
    if "vertigo" not in config.get("vehicles", []) or len(variant_names()) < 2:
        return []
    out = [variant_artifact(v, s) for v in variant_names()[1:] for s in VARIANT_STAGES]
    out += [f"results/vertigo/variants/{v}/validation.csv" for v in variant_names()[1:]]
    return out + ["results/vertigo/variants/ablation.nc"]


def datapackage_files():
    """Paths of every resource listed in data/datapackage.json (sorted; checked at parse time by
    integrity.smk: hashed, present, inside data/)."""
    return sorted(r["path"] for r in DATA_RESOURCES)


def datapackage_path(name):
    """Path of the data-package resource called ``name`` (fails naming it if absent)."""
    for r in DATA_RESOURCES:
        if r["name"] == name:
            return r["path"]
    stop(f"data/datapackage.json has no resource named '{name}'")


# ---- the Vertigo chain and its model variants (rules: vertigo.smk, modes.smk, report.smk validate,
# variants.smk; the logic is vtolstudy.configcheck.chain, pure and unit-tested)
from vtolstudy.configcheck import chain as _chain

#: the {vdir} wildcard of the chain's rules: '' (default) or 'variants/<name>/'
VDIR_PATTERN = _chain.VDIR_PATTERN
#: the {valdir} wildcard of the validate rule ('' for results/validation.csv, or 'vertigo/variants/<name>/')
VALDIR_PATTERN = r"(vertigo/variants/(?!default/)[a-z][a-z0-9_]*/)?"
#: artifacts a variant's validation table reads (the Vertigo extractors' inputs)
VARIANT_VALIDATION_STAGES = ("aero", "trim", "tunnel", "modes", "lqr", "sim_transition")
vertigo_model = _chain.vertigo_model
propulsion_static = _chain.propulsion_static
merge_overrides = _chain.merge_overrides


def variant_names():
    """'default' first, then the declared variants in config order."""
    return _chain.variant_names(config.get("vertigo", {}))


def variant_overrides(name):
    """The override mapping of variant ``name`` (without its note); {} for the default."""
    return _chain.variant_overrides(config["vertigo"], name)


_VARIANT_CACHE = {}


def variant_config(name):
    """The vertigo config block of variant ``name`` (chain.variant_config), validated against the schema
    like the default (the strict config layer), the message naming the variant. Cached per run."""
    if name not in _VARIANT_CACHE:
        merged = _chain.variant_config(config["vertigo"], name)
        from vtolstudy.configcheck import ConfigError, check_config

        try:
            merged = check_config(
                {**{k: v for k, v in config.items() if k != "vertigo"}, "vertigo": merged}, config_schema()
            )[0]["vertigo"]
        except ConfigError as e:
            stop(f"vertigo.variants.{name}: the merged config is invalid: {e}")
        _VARIANT_CACHE[name] = merged
    return _VARIANT_CACHE[name]


_ARTIFACT_CACHE = {}


def variant_artifact(name, stage):
    """Path of artifact ``stage`` of variant ``name`` (chain.artifact: the default's when the variant
    leaves the stage and everything upstream untouched)."""
    key = (name, stage)
    if key not in _ARTIFACT_CACHE:
        _ARTIFACT_CACHE[key] = _chain.artifact(variant_config("default"), variant_config(name), name, stage)
    return _ARTIFACT_CACHE[key]


def check_variants():
    """Refuse a non-empty 'default' override and validate every variant before any job runs."""
    if "vertigo" not in config:
        return
    try:
        _chain.check_default_empty(config["vertigo"])
    except ValueError as e:
        stop(str(e))
    for v in variant_names():
        variant_config(v)


def _variant(w):
    return _chain.variant_of(w.vdir)


def chain_param(stage, key):
    """params: entry ``key`` of the chain's ``stage`` for the job's variant (chain.stage_params)."""
    return lambda w: _chain.stage_params(variant_config(_variant(w)), stage)[key]


def chain_input(stage):
    """input: the artifact of ``stage`` the job's variant reads (its own, or the default's)."""
    return lambda w: variant_artifact(_variant(w), stage)


def vehicle_linear(w):
    """input of modes and lqr: results/<vehicle>/linear.nc, or a Vertigo variant's linear model."""
    if w.vehicle == "vertigo":
        return variant_artifact(_variant(w), "linear")
    if w.vdir:
        raise ValueError(f"results/{w.vehicle}/{w.vdir}: only the Vertigo study has model variants")
    return f"results/{w.vehicle}/linear.nc"


def vehicle_spec(w, key):
    """params.spec of modes and lqr: the vehicle's block ``key`` (a Vertigo variant's merged one)."""
    if w.vehicle == "vertigo" and "vertigo" in config:
        return _chain.stage_params(variant_config(_variant(w)), key)["spec"]
    if w.vdir:
        raise ValueError(f"results/{w.vehicle}/{w.vdir}: only the Vertigo study has model variants")
    return _vehicle_block(w.vehicle, key, required=(key == "lqr"))


def _val_variant(w):
    return _chain.variant_of(w.valdir[len("vertigo/") :]) if w.valdir else "default"


def validate_vehicles(w):
    """Vehicles of a validation table: every enabled one (results/validation.csv), Vertigo for a variant's."""
    return report_vehicles() if not w.valdir else ["vertigo"]


def validate_claims(w):
    return [f"data/published/claims_{v}.csv" for v in validate_vehicles(w)]


def validate_errata(w):
    return [f"data/published/errata_{v}.csv" for v in validate_vehicles(w)]


def validate_artifacts(w):
    """The artifacts the extractors read: every report artifact, or a variant's chain."""
    if not w.valdir:
        return report_artifacts()
    return [variant_artifact(_val_variant(w), s) for s in VARIANT_VALIDATION_STAGES]


def validate_uq(w):
    return uq_targets() if not w.valdir else []


def validate_aliases(w):
    """{path: artifact name} of the artifacts that are not results/<vehicle>/<name>.nc."""
    if not w.valdir:
        return artifact_aliases()
    return {variant_artifact(_val_variant(w), s): f"vertigo/{s}" for s in VARIANT_VALIDATION_STAGES}


# ---- moved from ducted.smk (helpers of its rules)
def _ducted_file(key):
    return lambda w: slice_of("ducted", "data", key)


# ---- moved from ducted.smk (helpers of its rules)
def _generic_names():
    names = sorted(config.get("generic_vehicles", None) or {})
    bad = [n for n in names if not _re.fullmatch(r"[A-Za-z0-9_]+", n) or n in ("vertigo", "ducted")]
    if bad:
        raise ValueError(
            f"config generic_vehicles: names {bad} are not allowed (letters, digits, _ only; "
            f"'vertigo' and 'ducted' are the paper vehicles)"
        )
    return names


# ---- moved from ducted.smk (helpers of its rules)
def _generic_entry(name):
    return (config.get("generic_vehicles", None) or {})[name]


# ---- moved from ducted.smk (helpers of its rules)
def _generic_file(w):
    entry = _generic_entry(w.gvehicle)
    if "file" not in entry:
        raise ValueError(f"config generic_vehicles.{w.gvehicle}.file is missing (a CSV path under data/)")
    return entry["file"]


# ---- moved from modes.smk (helpers of its rules)
def _vehicle_block(vehicle, key, required=True):
    """config[vehicle][key] (paper vehicles) or config.generic_vehicles[vehicle][key];
    a clear message when the vehicle or the block is missing."""
    generic = config.get("generic_vehicles", None) or {}
    if isinstance(
        config.get(vehicle), dict
    ):  # a paper vehicle (the strict config layer refuses other top-level blocks)
        block, where = config[vehicle], vehicle
    elif vehicle in generic:
        block, where = generic[vehicle], f"generic_vehicles.{vehicle}"
    else:
        raise ValueError(f"config has no block '{vehicle}' (neither a paper vehicle nor an entry of generic_vehicles)")
    if key not in block:
        if required:
            raise ValueError(f"config {where}.{key} is missing (needed by rule {key} for results/{vehicle}/)")
        return {}
    return block[key]


# ---- helpers of the report rules (report.smk)
REPORT_ARTIFACTS = {
    "vertigo": [
        "aero",
        "propulsion",
        "trim",
        "tunnel",
        "trim_alt",
        "identified",
        "linear",
        "modes",
        "lqr",
        "schedule_check",
        "sim_transition",
    ],
    "ducted": ["bemt", "trim_hover", "linear", "modes", "lqr", "audit", "sim_pitch_pulse"],
}

#: artifacts that live elsewhere than results/<vehicle>/<name>.nc: name -> function giving the path.
#: trim_alt (the other lift law) is the trim of variant lift_polhamus (issue 10); the ablation table and
#: every variant's trim and transition are read by the report's variants section.
ARTIFACT_PATHS = {
    "vertigo/trim_alt": lambda: (
        variant_artifact("lift_polhamus", "trim")
        if "lift_polhamus" in variant_names()
        else "results/vertigo/trim_alt.nc"
    ),
}


def variant_report_artifacts():
    """{name: path} of the variants section: the ablation table and each variant's trim and transition."""
    if "vertigo" not in config["vehicles"] or len(variant_names()) < 2:
        return {}
    out = {"vertigo/variants/ablation": "results/vertigo/variants/ablation.nc"}
    for v in variant_names():
        for s in ("trim", "identified", "sim_transition"):
            out[f"vertigo/variants/{v}/{s}"] = variant_artifact(v, s)
    return out


def artifact_aliases():
    """{path: artifact name} of the report artifacts that are not results/<vehicle>/<name>.nc."""
    return {f(): n for n, f in ARTIFACT_PATHS.items()}


#: inputs of the report's optional sections (report/build.py SECTIONS): a rule file of another
#: part of the study adds ``globals().setdefault("REPORT_SECTION_INPUTS", {})["<name>"] = {"key": "path"}``
#: (works whether that file is included before or after this one)
REPORT_SECTION_INPUTS = globals().get("REPORT_SECTION_INPUTS", {})


def vehicle_artifacts(v):
    """Artifact names of vehicle ``v``; trim_alt (variant lift_polhamus's trim) only when that variant
    is declared: the variants block is optional (issue 22; the lift-law figure then says it is missing)."""
    names = list(REPORT_ARTIFACTS[v])
    if v == "vertigo" and "lift_polhamus" not in variant_names():
        names.remove("trim_alt")
    return names


def report_vehicles():
    """Enabled paper vehicles, in config order (generic vehicles: generic_enabled())."""
    return [v for v in config["vehicles"] if v in REPORT_ARTIFACTS]


def report_artifacts():
    """results/<vehicle>/<name>.nc of every enabled vehicle (all built before validate/report)."""
    return [
        ARTIFACT_PATHS[f"{v}/{a}"]() if f"{v}/{a}" in ARTIFACT_PATHS else f"results/{v}/{a}.nc"
        for v in report_vehicles()
        for a in vehicle_artifacts(v)
    ]


def claims_files():
    return [f"data/published/claims_{v}.csv" for v in report_vehicles()]


def errata_files():
    return [f"data/published/errata_{v}.csv" for v in report_vehicles()]


def report_optional():
    """Artifact names ('vehicle/name') the report may do without: it says they are missing."""
    enabled = set(report_vehicles())
    return sorted(n for n in config.get("report", {}).get("optional_artifacts", []) if n.split("/", 1)[0] in enabled)


def section_inputs():
    """Every file of the optional report sections (flat list, for the rule's input)."""
    return sorted({f for d in REPORT_SECTION_INPUTS.values() for f in d.values()})


REPORT_CODE = [
    "report/build.py",
    "report/claims.py",
    "report/data.py",
    "report/inputs.py",
    "report/markers.py",
    "report/text.py",
]
FIGURE_CODE = REPORT_CODE + ["report/figspecs.py", "report/figures.py", "report/overlay.py", "report/style.py"]


def generic_enabled():
    """Generic vehicles listed in `vehicles` (config generic_vehicles), in config order."""
    generic = config.get("generic_vehicles") or {}
    return [v for v in config.get("vehicles", []) if v in generic]


def generic_artifacts():
    """results/<name>/{linear,modes}.nc of every enabled generic vehicle, and lqr.nc when it has an lqr block."""
    out = []
    for v in generic_enabled():
        out += [f"results/{v}/linear.nc", f"results/{v}/modes.nc"]
        if "lqr" in config["generic_vehicles"][v]:
            out.append(f"results/{v}/lqr.nc")
    return out


# ---- helpers of history.smk
#: every artifact of a variant's chain (rules variant_calibrate ... variant_simulate)
HISTORY_VARIANT_STAGES = ("aero", "propulsion", "trim", "identified", "linear", "modes", "lqr", "sim_transition")


def history_variant_inputs():
    """Artifacts of the model variants (issue 10) the snapshot records: every variant's chain and
    validation table, and the ablation table; [] when no variant is declared."""
    if "vertigo" not in config["vehicles"] or len(variant_names()) < 2:
        return []
    out = {"results/vertigo/variants/ablation.nc"}
    for v in variant_names()[1:]:
        out.update(variant_artifact(v, s) for s in HISTORY_VARIANT_STAGES)
        out.add(f"results/vertigo/variants/{v}/validation.csv")
    return sorted(out - set(report_artifacts()))


# ---- issue 30: a quiet terminal (one line per job, the progress count; the complete log in .snakemake/log/,
# each job's in logs/; VTOLSTUDY_LOG=full, --verbose, --printshellcmds or -n keep Snakemake's own output)
def _quiet_terminal():
    import importlib.util

    spec = importlib.util.spec_from_file_location("_quiet", Path(workflow.current_basedir).parent / "scripts/_quiet.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.install()


_quiet_terminal()


# ---- the run's last line (Snakefile onsuccess)
def _say_where_the_report_is():
    done = [f for f in ("report/report.html", "report/report.pdf") if os.path.isfile(f)]
    if done:
        print("Report: " + " and ".join(os.path.abspath(f) for f in done), file=sys.stderr, flush=True)


# ---- issue 24 (beyond): trajectory optimisation and robustness (workflow/rules/beyond.smk)
def beyond_param(key):
    """params: entry ``key`` of the default model's dynamic-stage slice (chain.stage_params of
    sim_transition: params, lift_law, coefficient_set, model, simulate); the stage runs for the default."""
    return lambda w: _chain.stage_params(variant_config("default"), "sim_transition")[key]


def beyond_simulate_start():
    """The part of vertigo.simulate the optimisation reads (start speed, thrust and power bounds), so that
    an edit of the ramp simulation's other settings does not rerun it."""
    s = slice_of("vertigo", "simulate")
    return {k: s[k] for k in ("V_start", "thrust_min", "max_power")}


def beyond_targets():
    """The issue-24 artifacts when the Vertigo study runs (rule all)."""
    if "vertigo" not in config.get("vehicles", []):
        return []
    out = ["results/vertigo/optimal.nc", "results/vertigo/sim_optimal.nc"]
    # the robustness of the schedule reads the uncertainty samples (vertigo.uncertainty): only with that stage
    return out + (["results/vertigo/robustness.nc"] if uq_enabled() else [])
