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
    """results/vertigo/uq/chunk_{i}.nc for i < vertigo.uncertainty.chunks (none when the block is absent,
    none for a single chunk)."""
    n = int(config.get("vertigo", {}).get("uncertainty", {}).get("chunks", 0))
    if n == 1:  # no scatter: uq_gather / uq_sobol compute the one chunk in their own job (issue 27)
        return []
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


# ---- issue 27: the batched chain. One job per stage writes every variant's artifact at its own path
# (the variants whose stage key differs from the default's: chain.artifact); its one param `batch`
# lists an item per artifact {variant, output, inputs, params, wildcards}, the params and inputs being
# exactly those of the per-variant rule before (workflow/scripts/_batch.py gives each item its own
# sidecar record; provenance_artifact_params gives the parse-time check that item's params).
#: stage job -> (stage, fixed inputs {name = path} before the chain's, the chain inputs (stages), fixed after)
CHAIN_RULES = {
    "calibrate": (
        "aero",
        {
            "check": "results/data_check.json",
            "wings": "data/external/low_ar_wings/inverse_zimmerman_tidy.csv",
            "claims": "data/published/claims_vertigo.csv",
        },
        (),
        {},
    ),
    "identify_propulsion": (
        "propulsion",
        {"check": "results/data_check.json"},
        ("aero",),
        {"claims": "data/published/claims_vertigo.csv"},
    ),
    "trim": ("trim", {}, ("aero", "propulsion"), {}),
    "tunnel": ("tunnel", {}, ("aero", "propulsion"), {}),
    "identify": (
        "identified",
        {"check": "results/data_check.json"},
        ("trim", "aero", "propulsion"),
        {"claims": "data/published/claims_vertigo.csv"},
    ),
    "linearize": ("linear", {}, ("trim", "aero", "propulsion", "identified"), {}),
    "simulate": ("sim_transition", {}, ("aero", "propulsion", "identified", "linear", "lqr"), {}),
    "schedule_check": ("schedule_check", {}, ("aero", "propulsion", "identified", "linear", "lqr"), {}),
}
#: stages built for the variants too (every other stage, schedule_check, for the default only)
BATCH_VARIANT_STAGES = set(VARIANT_STAGES) | set(VARIANT_VALIDATION_STAGES)


def _variants_on():
    return "vertigo" in config.get("vehicles", []) and len(variant_names()) >= 2


def chain_owners(stage):
    """[(variant, path)] of the artifacts of ``stage`` the batched job writes: the default's and each
    variant's own (chain.artifact: only where its stage key differs from the default's), first owner
    of a path wins."""
    if "vertigo" not in config:
        return []
    names = variant_names() if (stage in BATCH_VARIANT_STAGES and _variants_on()) else ["default"]
    seen = {}
    for v in names:
        seen.setdefault(variant_artifact(v, stage), v)
    return [(v, p) for p, v in seen.items()]


def _chain_item(rname, v, path):
    stage, before, ups, after = CHAIN_RULES[rname]
    inputs = {**before, **{s: variant_artifact(v, s) for s in ups}, **after}
    return {
        "variant": v,
        "output": path,
        "inputs": inputs,
        "params": _chain.stage_params(variant_config(v), stage),
        "wildcards": {"vdir": _chain.variant_dir(v)},
    }


def _vehicle_items(key):
    """modes / lqr items: every Vertigo variant's, then every other enabled vehicle's (ducted, generic
    vehicles, any vehicle with a block of its own and results/<vehicle>/linear.nc)."""
    items = []
    if "vertigo" in config.get("vehicles", []):
        for v, path in chain_owners(key):
            items.append(
                {
                    "variant": v,
                    "output": path,
                    "inputs": {"linear": variant_artifact(v, "linear")},
                    "params": _chain.stage_params(variant_config(v), key),
                    "wildcards": {"vehicle": "vertigo", "vdir": _chain.variant_dir(v)},
                }
            )
    generic = config.get("generic_vehicles") or {}
    for veh in dict.fromkeys(v for v in config.get("vehicles", []) if v != "vertigo"):
        if not isinstance(config.get(veh), dict) and veh not in generic:
            continue  # named in vehicles without a block: the strict config layer says so
        if key == "lqr" and veh in generic and not isinstance(config.get(veh), dict) and "lqr" not in generic[veh]:
            continue
        items.append(
            {
                "variant": "default",
                "output": f"results/{veh}/{key}.nc",
                "inputs": {"linear": f"results/{veh}/linear.nc"},
                "params": {"spec": _vehicle_block(veh, key, required=(key == "lqr"))},
                "wildcards": {"vehicle": veh, "vdir": ""},
            }
        )
    return items


def _validate_items():
    items = [
        {
            "variant": "default",
            "output": "results/validation.csv",
            "inputs": {
                "check": "results/data_check.json",
                "claims": claims_files(),
                "errata": errata_files(),
                "artifacts": report_artifacts(),
                "uq": uq_targets(),
            },
            "params": {"vehicles": report_vehicles(), "variant": "default", "aliases": artifact_aliases()},
            "wildcards": {"valdir": ""},
        }
    ]
    if _variants_on():
        for v in variant_names()[1:]:
            arts = [variant_artifact(v, s) for s in VARIANT_VALIDATION_STAGES]
            items.append(
                {
                    "variant": v,
                    "output": f"results/vertigo/variants/{v}/validation.csv",
                    "inputs": {
                        "check": "results/data_check.json",
                        "claims": ["data/published/claims_vertigo.csv"],
                        "errata": ["data/published/errata_vertigo.csv"],
                        "artifacts": arts,
                        "uq": [],
                    },
                    "params": {
                        "vehicles": ["vertigo"],
                        "variant": v,
                        "aliases": {a: f"vertigo/{s}" for a, s in zip(arts, VARIANT_VALIDATION_STAGES)},
                    },
                    "wildcards": {"valdir": f"vertigo/variants/{v}/"},
                }
            )
        # the ablation table (was the rule variants_ablation) comes last, after the tables it reads
        items.append(
            {
                "variant": "ablation",
                "output": "results/vertigo/variants/ablation.nc",
                "inputs": {
                    "default": "results/validation.csv",
                    "variants": [f"results/vertigo/variants/{v}/validation.csv" for v in variant_names()[1:]],
                },
                "params": {
                    "variants": variant_names(),
                    "overrides": {v: variant_overrides(v) for v in variant_names()},
                },
                "wildcards": {},
            }
        )
    return items


_BATCH_CACHE = {}


def chain_batch(rname):
    """The items of the batched job of ``rname`` (cached: the rule's params, inputs and outputs)."""
    if rname not in _BATCH_CACHE:
        if rname in ("modes", "lqr"):
            items = _vehicle_items(rname)
        elif rname == "validate":
            items = _validate_items()
        else:
            items = [_chain_item(rname, v, p) for v, p in chain_owners(CHAIN_RULES[rname][0])]
        _BATCH_CACHE[rname] = items
    return _BATCH_CACHE[rname]


def _flat(value):
    return [x for v in value for x in _flat(v)] if isinstance(value, (list, tuple)) else [value]


def chain_inputs(rname):
    """input: every file any item of the job reads (unique, in order), but the job's own outputs (the
    ablation item reads the validation tables of the same job)."""
    own = {it["output"] for it in chain_batch(rname)}
    paths = (p for it in chain_batch(rname) for v in it["inputs"].values() for p in _flat(v))
    return [p for p in dict.fromkeys(paths) if p not in own]


def chain_outputs(rname):
    """output: every item's artifact and its sidecar, flagged update(): Snakemake leaves them in place and
    the job keeps an item's files when that item made them from the same params, inputs and code
    (workflow/scripts/_batch.py unchanged()), so a job rerun for one variant recomputes that one."""
    return [update(p) for it in chain_batch(rname) for p in (it["output"], f"{it['output']}.sha256")]


def validate_outputs():
    """output of validate: every validation table (flagged for `snakemake --report`) and its sidecar."""
    flag = lambda path: update(report(path, caption="../report/validation.rst", category="Verdicts"))
    return [x for it in chain_batch("validate") for x in (flag(it["output"]), update(f"{it['output']}.sha256"))]


def chain_params(rname):
    """params.batch of the job (a lambda: Snakemake evaluates it per job)."""
    return lambda w: chain_batch(rname)


def provenance_artifact_params(rule, path, params):
    """The params an artifact's sidecar is compared with (provenance.smk): for a batched job the item
    that writes ``path`` (None, not compared, when no item does); else the rule's params as given."""
    items = params.get("batch") if isinstance(params, dict) else None
    if not isinstance(items, list):
        return params
    for it in items:
        if it.get("output") == path:
            return it["params"]
    return None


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
