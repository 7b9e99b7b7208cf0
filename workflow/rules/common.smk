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


def vertigo_model(vcfg, dynamic=True):
    """The Vertigo model options of a vertigo config block (see vtolstudy.vertigo.params.MODEL_OPTIONS):
    normal_force_law and elevon_lift (every stage), hub_pitch_rate (the dynamic stages only: it
    changes no equilibrium, so trim and identify_propulsion do not rerun when it changes).
    """
    out = {
        "normal_force_law": vcfg["propulsion"].get("normal_force_law", "kN_momentum"),
        "elevon_lift": vcfg["aero"].get("elevon_lift", True),
    }
    if dynamic:
        out["hub_pitch_rate"] = vcfg["propulsion"].get("hub_pitch_rate", False)
    return out


def propulsion_static(vcfg):
    """vertigo.propulsion without hub_pitch_rate (the equilibrium stages' slice: the hub term changes
    no equilibrium, so identify_propulsion and trim do not depend on it)."""
    return {k: v for k, v in vcfg["propulsion"].items() if k != "hub_pitch_rate"}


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


# ---- model variants (issue 10; rules in variants.smk) ----
import copy as _copy

#: artifacts a variant's validation table reads (the Vertigo extractors' inputs)
VARIANT_VALIDATION_STAGES = ("aero", "trim", "tunnel", "modes", "lqr", "sim_transition")
#: the vertigo blocks a variant may override
VARIANT_BLOCKS = ("params", "aero", "propulsion", "trim", "dynamics", "lqr", "simulate")


def variant_names():
    """'default' first, then the declared variants in config order."""
    declared = list((config.get("vertigo", {}).get("variants") or {}))
    return ["default"] + [v for v in declared if v != "default"]


def variant_overrides(name):
    """The override mapping of variant ``name`` (without its note); {} for the default."""
    over = dict((config["vertigo"].get("variants") or {}).get(name) or {})
    over.pop("note", None)
    return over


def merge_overrides(base, over):
    """``base`` with ``over`` merged key by key. A tagged parameter (a mapping with 'value') or any
    non-mapping replaces the base entry whole (a partial tag would keep a stale source); other
    mappings merge recursively. Returns a new structure."""
    out = _copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and "value" not in v and isinstance(out.get(k), dict):
            out[k] = merge_overrides(out[k], v)
        else:
            out[k] = _copy.deepcopy(v)
    return out


_VARIANT_CACHE = {}


def variant_config(name):
    """The vertigo config block of variant ``name``: the default block (without `variants`) with the
    variant's overrides merged; validated against the schema like the default, the message naming
    the variant."""
    if name not in _VARIANT_CACHE:
        base = {k: v for k, v in config["vertigo"].items() if k != "variants"}
        if name != "default" and name not in (config["vertigo"].get("variants") or {}):
            raise ValueError(f"vertigo.variants has no variant '{name}'; declared: {', '.join(variant_names())}")
        merged = merge_overrides(base, variant_overrides(name))
        from vtolstudy.configcheck import ConfigError, check_config

        try:  # the strict config layer (schema, units, cross-field rules), as for the default
            merged = check_config(
                {**{k: v for k, v in config.items() if k != "vertigo"}, "vertigo": merged}, config_schema()
            )[0]["vertigo"]
        except ConfigError as e:
            stop(f"vertigo.variants.{name}: the merged config is invalid: {e}")
        _VARIANT_CACHE[name] = merged
    return _VARIANT_CACHE[name]


#: config keys each artifact of the Vertigo chain depends on (its own rule's slice and every upstream one)
def _stage_slices(vcfg, stage):
    a = vcfg["aero"]
    calib = (
        vcfg["params"],
        a["paper"],
        a["chord"],
        a["external"],
        a["coefficient_set"],
    )
    if stage == "aero":
        return calib
    static = calib + (
        propulsion_static(vcfg),
        a["lift_law"],
        vertigo_model(vcfg, dynamic=False),
        vcfg["trim"],
    )
    if stage in ("propulsion", "trim"):
        return static
    if stage == "tunnel":
        return static + (vcfg["tunnel"],)
    dyn = static + (vcfg.get("dynamics"), vertigo_model(vcfg))
    if stage in ("identified", "linear", "modes"):
        return dyn
    if stage == "lqr":
        return dyn + (vcfg.get("lqr"),)
    if stage == "sim_transition":
        return dyn + (vcfg.get("lqr"), vcfg.get("simulate"))
    raise ValueError(f"unknown Vertigo stage '{stage}'")


def variant_artifact(name, stage):
    """Path of artifact ``stage`` of variant ``name``: the main chain's (results/vertigo/<stage>.nc) for
    the default and whenever the variant's config slices of that stage and every upstream stage equal
    the default's; else results/vertigo/variants/<name>/<stage>.nc."""
    if name == "default" or _stage_slices(variant_config(name), stage) == _stage_slices(
        variant_config("default"), stage
    ):
        return f"results/vertigo/{stage}.nc"
    return f"results/vertigo/variants/{name}/{stage}.nc"


def check_variants():
    """Refuse a non-empty 'default' override and validate every variant before any job runs."""
    if variant_overrides("default"):
        raise ValueError("vertigo.variants.default must be empty: the default variant is the config itself")
    for v in variant_names():
        variant_config(v)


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


def _vcfg(w):
    return variant_config(w.variant)


# ---- moved from variants.smk (helpers of its rules)
def _vpar(w):
    return values_of(variant_config(w.variant)["params"])


# ---- moved from variants.smk (helpers of its rules)
def variant_aero(w):
    return variant_artifact(w.variant, "aero")


# ---- moved from variants.smk (helpers of its rules)
def _variant_validation_artifacts(w):
    return [variant_artifact(w.variant, s) for s in VARIANT_VALIDATION_STAGES]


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
        for s in ("trim", "sim_transition"):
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
    """Artifact names of vehicle ``v``."""
    return list(REPORT_ARTIFACTS[v])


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


# ---- the run's last line (Snakefile onsuccess)
def _say_where_the_report_is():
    done = [f for f in ("report/report.html", "report/report.pdf") if os.path.isfile(f)]
    if done:
        print("Report: " + " and ".join(os.path.abspath(f) for f in done), file=sys.stderr, flush=True)
