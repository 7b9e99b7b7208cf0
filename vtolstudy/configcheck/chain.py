"""The Vertigo chain as data: its stages, what each stage reads of the config, and the model variants.

One definition serves the rule files (workflow/rules/vertigo.smk: one rule per stage, the variant a
wildcard) and the artifact-reuse decision, so the two cannot drift apart:

- :data:`STAGES` names every stage of the chain by its artifact (``results/vertigo/<stage>.nc``) and
  the stages whose artifacts it reads;
- :func:`stage_params` is the config slice a stage's rule receives through ``params:`` (plain,
  JSON-serialisable values, so that Snakemake's params trigger reruns exactly what an edit affects);
- :func:`variant_config` merges a variant's overrides (``vertigo.variants.<name>``) into the default
  block; :func:`artifact` is the path of a stage's artifact for a variant: the default's whenever the
  variant's slices of that stage and of every stage upstream of it equal the default's (nothing is
  computed twice), else ``results/vertigo/variants/<name>/<stage>.nc``.

The default is the variant ``default``: its artifacts are ``results/vertigo/<stage>.nc`` (variant
directory ``""``); another variant's live in ``results/vertigo/variants/<name>/`` (variant directory
``"variants/<name>/"``, the ``vdir`` wildcard of the rules).

Pure functions: plain dicts in, plain values out; no file is read and nothing is validated here (the
workflow validates each merged variant config with :func:`vtolstudy.configcheck.check_config`).
"""
from __future__ import annotations

import copy
import re
from typing import Any, Mapping

#: stage -> the stages whose artifacts its rule reads (the chain's DAG, in build order)
STAGES: dict[str, tuple[str, ...]] = {
    "aero": (),
    "propulsion": ("aero",),
    "trim": ("aero", "propulsion"),
    "tunnel": ("aero", "propulsion"),
    "identified": ("trim", "aero", "propulsion"),
    "linear": ("trim", "aero", "propulsion", "identified"),
    "modes": ("linear",),
    "lqr": ("linear",),
    "sim_transition": ("aero", "propulsion", "identified", "linear", "lqr"),
    "schedule_check": ("aero", "propulsion", "identified", "linear", "lqr"),
}

#: the vertigo blocks a variant may override (the schema of vertigo.variants says the same)
VARIANT_BLOCKS = ("params", "aero", "propulsion", "trim", "dynamics", "lqr", "simulate")

#: a variant's name (and the directory under results/vertigo/variants/)
VARIANT_NAME = re.compile(r"[a-z][a-z0-9_]*")


def _values(tagged: Mapping) -> dict:
    """{name: {value: x, ...}} -> {name: x} for a tagged parameter block."""
    return {k: (v["value"] if isinstance(v, dict) and "value" in v else v) for k, v in tagged.items()}


def vertigo_model(vcfg: Mapping, dynamic: bool = True) -> dict:
    """The model options of a vertigo config block (vtolstudy.vertigo.params.MODEL_OPTIONS):
    normal_force_law and elevon_lift (every stage), hub_pitch_rate (the dynamic stages only: it
    changes no equilibrium, so trim and identify_propulsion do not rerun when it changes)."""
    out = {
        "normal_force_law": vcfg["propulsion"].get("normal_force_law", "kN_momentum"),
        "elevon_lift": vcfg["aero"].get("elevon_lift", True),
    }
    if dynamic:
        out["hub_pitch_rate"] = vcfg["propulsion"].get("hub_pitch_rate", False)
    return out


def propulsion_static(vcfg: Mapping) -> dict:
    """vertigo.propulsion without hub_pitch_rate (the equilibrium stages' slice)."""
    return {k: v for k, v in vcfg["propulsion"].items() if k != "hub_pitch_rate"}


def stage_params(vcfg: Mapping, stage: str) -> dict:
    """The ``params:`` of the rule that builds ``stage`` from the vertigo block ``vcfg``.

    Returns a new dict of plain values (the keys are the names the stage's script reads from
    ``snakemake.params``). Raises ValueError for an unknown stage.
    """
    a = vcfg["aero"]
    base = {"params": _values(vcfg["params"]), "lift_law": a["lift_law"], "coefficient_set": a["coefficient_set"]}
    if stage == "aero":
        return {
            "params": _values(vcfg["params"]),
            "paper": _values(a["paper"]),
            "chord": a["chord"],
            "external": a["external"],
            "selected": a["coefficient_set"],
        }
    if stage in ("propulsion", "trim", "tunnel"):
        out = {**base, "model": vertigo_model(vcfg, dynamic=False), "trim": vcfg["trim"]}
        if stage == "propulsion":
            out["propulsion"] = propulsion_static(vcfg)
        if stage == "tunnel":
            out["tunnel"] = vcfg["tunnel"]
        return out
    if stage == "identified":
        return {**base, "model": vertigo_model(vcfg), "dynamics": vcfg["dynamics"]}
    if stage == "linear":
        return {**base, "model": vertigo_model(vcfg)}
    if stage == "modes":
        return {"spec": vcfg.get("modes", {})}
    if stage == "lqr":
        return {"spec": vcfg["lqr"]}
    if stage == "sim_transition":
        return {**base, "model": vertigo_model(vcfg), "simulate": vcfg["simulate"]}
    if stage == "schedule_check":
        return {**base, "model": vertigo_model(vcfg), "refine": 10, "tol": vcfg["trim"]["tol"]}
    raise ValueError(f"unknown Vertigo stage '{stage}'; stages: {', '.join(STAGES)}")


def upstream(stage: str) -> list[str]:
    """``stage`` and every stage upstream of it, in :data:`STAGES` order."""
    if stage not in STAGES:
        raise ValueError(f"unknown Vertigo stage '{stage}'; stages: {', '.join(STAGES)}")
    seen, todo = set(), [stage]
    while todo:
        s = todo.pop()
        if s not in seen:
            seen.add(s)
            todo.extend(STAGES[s])
    return [s for s in STAGES if s in seen]


def stage_key(vcfg: Mapping, stage: str) -> list:
    """Everything an artifact of ``stage`` depends on in the config: the params of the stage and of
    every stage upstream of it (two variants with equal keys have equal artifacts)."""
    return [(s, stage_params(vcfg, s)) for s in upstream(stage)]


# ---------------------------------------------------------------- variants
def variant_names(vertigo: Mapping) -> list[str]:
    """'default' first, then the variants declared in ``vertigo.variants`` in config order."""
    declared = list(vertigo.get("variants") or {})
    return ["default"] + [v for v in declared if v != "default"]


def variant_overrides(vertigo: Mapping, name: str) -> dict:
    """The override mapping of variant ``name`` (without its note); {} for the default."""
    over = dict((vertigo.get("variants") or {}).get(name) or {})
    over.pop("note", None)
    return over


def merge_overrides(base: Mapping, over: Mapping) -> dict:
    """``base`` with ``over`` merged key by key; a new structure.

    A tagged parameter (a mapping with 'value') or any non-mapping replaces the base entry whole (a
    partial tag would keep a stale source); other mappings merge recursively.
    """
    out = copy.deepcopy(dict(base))
    for k, v in over.items():
        if isinstance(v, dict) and "value" not in v and isinstance(out.get(k), dict):
            out[k] = merge_overrides(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def variant_config(vertigo: Mapping, name: str) -> dict:
    """The vertigo block of variant ``name``: the default block (without ``variants``) with the
    variant's overrides merged (not validated). Raises ValueError naming the declared variants."""
    if name != "default" and name not in (vertigo.get("variants") or {}):
        raise ValueError(f"vertigo.variants has no variant '{name}'; declared: {', '.join(variant_names(vertigo))}")
    base = {k: v for k, v in vertigo.items() if k != "variants"}
    return merge_overrides(base, variant_overrides(vertigo, name))


def variant_dir(name: str) -> str:
    """The ``vdir`` wildcard value of variant ``name``: '' for the default, 'variants/<name>/' else."""
    if name == "default":
        return ""
    if not VARIANT_NAME.fullmatch(name):
        raise ValueError(f"variant name '{name}' is not allowed (lower-case letters, digits and _, a letter first)")
    return f"variants/{name}/"


def variant_of(vdir: str) -> str:
    """Inverse of :func:`variant_dir`: 'default' for '', the name for 'variants/<name>/'."""
    if vdir == "":
        return "default"
    m = re.fullmatch(r"variants/([a-z][a-z0-9_]*)/", vdir)
    if not m or m.group(1) == "default":
        raise ValueError(f"'{vdir}' is not a variant directory ('' or 'variants/<name>/')")
    return m.group(1)


#: the ``vdir`` wildcard's regular expression (empty for the default; never 'variants/default/')
VDIR_PATTERN = r"(variants/(?!default/)[a-z][a-z0-9_]*/)?"


def reuses_default(default_vcfg: Mapping, vcfg: Mapping, stage: str) -> bool:
    """True when a variant's artifact of ``stage`` equals the default's (equal stage keys)."""
    return stage_key(vcfg, stage) == stage_key(default_vcfg, stage)


def artifact(default_vcfg: Mapping, vcfg: Mapping, name: str, stage: str, vehicle: str = "vertigo") -> str:
    """Path of the artifact of ``stage`` for variant ``name`` (``vcfg`` its merged block): the
    default's ``results/<vehicle>/<stage>.nc`` when the variant changes nothing the stage depends on,
    else ``results/<vehicle>/variants/<name>/<stage>.nc``."""
    if name == "default" or reuses_default(default_vcfg, vcfg, stage):
        return f"results/{vehicle}/{stage}.nc"
    return f"results/{vehicle}/{variant_dir(name)}{stage}.nc"


def check_default_empty(vertigo: Mapping) -> None:
    """Refuse a non-empty ``vertigo.variants.default`` (the default variant is the config itself)."""
    extra = variant_overrides(vertigo, "default")
    if extra:
        raise ValueError(
            f"vertigo.variants.default must be empty (the default variant is the config itself); "
            f"it sets {', '.join(sorted(extra))}: move these into the vertigo block or into a named variant"
        )
