# Helpers shared by all rule files.  No physics here.
from pathlib import Path
import json as _json
import hashlib as _hashlib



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
    changes no equilibrium, so trim and identify_propulsion do not rerun when it changes)."""
    out = {"normal_force_law": vcfg["propulsion"].get("normal_force_law", "kN_momentum"),
           "elevon_lift": vcfg["aero"].get("elevon_lift", True)}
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
    targets = ["results/data_check.json", *report_artifacts(), *generic_artifacts(), *variant_targets(),
               "results/validation.csv", "report/report.html", "report/report.pdf"]
    return list(dict.fromkeys(targets))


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
        try:   # the strict config layer (schema, units, cross-field rules), as for the default
            merged = check_config({**{k: v for k, v in config.items() if k != "vertigo"}, "vertigo": merged},
                                  config_schema())[0]["vertigo"]
        except ConfigError as e:
            stop(f"vertigo.variants.{name}: the merged config is invalid: {e}")
        _VARIANT_CACHE[name] = merged
    return _VARIANT_CACHE[name]


#: config keys each artifact of the Vertigo chain depends on (its own rule's slice and every upstream one)
def _stage_slices(vcfg, stage):
    a = vcfg["aero"]
    calib = (vcfg["params"], a["paper"], a["chord"], a["external"], a["coefficient_set"])
    if stage == "aero":
        return calib
    static = calib + (propulsion_static(vcfg), a["lift_law"], vertigo_model(vcfg, dynamic=False), vcfg["trim"])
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
    if name == "default" or _stage_slices(variant_config(name), stage) == _stage_slices(variant_config("default"), stage):
        return f"results/vertigo/{stage}.nc"
    return f"results/vertigo/variants/{name}/{stage}.nc"


def check_variants():
    """Refuse a non-empty 'default' override and validate every variant before any job runs."""
    if variant_overrides("default"):
        raise ValueError("vertigo.variants.default must be empty: the default variant is the config itself")
    for v in variant_names():
        variant_config(v)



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
