"""The strict config layer: every check of config.yaml that can be made before any job runs.

Pure functions: YAML text, plain dicts (the config, its JSON schema, the data-package
resource paths) in; a checked (and unit-normalised) config dict or a one-line
``ConfigError`` out.  No file is opened here: the Snakefile reads the files and calls
:func:`load_yaml` and :func:`check_config` before any rule is defined.

What is checked, in order (the first fault found is reported, in one line naming the key
and what is allowed):

0. Bounded input (:mod:`vtolstudy.configcheck.bounds`): the text's size, the YAML aliases
   expanded size (an alias bomb is refused before anything walks it), string and key lengths,
   keys with leading/trailing white space (shown quoted), integer ranges (seeds 0 .. 2**32 - 1).
1. YAML: syntax errors and duplicate keys, with line and column (:func:`load_yaml`).
2. Non-finite numbers (``.nan``, ``.inf``) anywhere.
3. The JSON schema (workflow/schemas/config.schema.yaml), closed at every level: an
   unknown key is refused with the nearest valid name (``difflib``).
4. Vehicles: every entry of ``vehicles`` is a paper vehicle or a ``generic_vehicles``
   name, and its block is present.
5. Units of the tagged parameters ``{value, unit, ...}``: each key has the unit of
   :data:`UNITS`; a different but compatible unit (pint) is converted to it, the original
   printed as a note (never stored: an equal value reruns nothing); an incompatible or unparsable one is refused.  pint is
   imported only when a unit string differs from the key's own.
6. Cross-field rules: ranges ordered, bounds bracketing their initial guess, sample
   times within durations, grid sizes under :data:`MAX_POINTS`, tolerances above
   :data:`TOL_FLOOR` (machine precision with margin).
6b. Plausibility (:mod:`vtolstudy.configcheck.plausible`): chunks <= samples, Sobol base a power
   of two, LQR weight names are states/inputs, the signs the papers fix, implausible magnitudes
   (a unit typed wrong), ``variants.default`` takes no override.
7. Data paths: every path in config is a data-package resource under ``data/`` with no
   ``..`` (the symlink part of the check needs the file system and is made by the
   Snakefile, workflow/rules/common.smk).
"""
from __future__ import annotations

import copy
import difflib
import math
import re
from typing import Any, Iterable, Mapping

from vtolstudy.configcheck import bounds, plausible
from vtolstudy.configcheck.units import (  # noqa: F401 (UNITS, unit_of_key: part of this module's API)
    SYSTEM_KEYS, UNITS, ConfigError, _norm, convert_unit, unit_of_key)

PAPER_VEHICLES = ("vertigo", "ducted")

#: largest grid a setting may ask for (points), with the default's size for scale
MAX_POINTS = {"vertigo.trim": 5000, "ducted.hover": 2000, "ducted.bemt.rpm_fan": 20000,
              "ducted.bemt.rpm_duct": 20000, "vertigo.simulate": 200000, "ducted.sim": 200000}

#: smallest tolerance accepted: 100 x the double-precision epsilon (2.2e-14), the floor below
#: which scipy's solvers refuse a relative tolerance and a residual norm cannot be resolved
TOL_FLOOR = 100 * 2.220446049250313e-16


# ---------------------------------------------------------------- YAML with line and column
def load_yaml(text: str, source: str = "config/config.yaml") -> dict:
    """Parse YAML text; a syntax error or a duplicate key raises ConfigError with line and column."""
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

    class StrictLoader(base):  # type: ignore[misc, valid-type]
        pass

    def construct_mapping(loader, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=True)
            if key in seen:
                m, first = key_node.start_mark, seen[key]
                raise ConfigError(f"{source} line {m.line + 1} column {m.column + 1}: duplicate key '{key}' "
                                  f"(first given at line {first.line + 1}); each key may appear once")
            seen[key] = key_node.start_mark
        return yaml.constructor.SafeConstructor.construct_mapping(loader, node, deep=deep)

    StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, construct_mapping)
    bounds.check_text_size(text, source)
    try:
        loader = StrictLoader(text)
        try:
            node = loader.get_single_node()              # composed, aliases not yet expanded
            bounds.check_alias_budget(node, source)
            data = loader.construct_document(node) if node is not None else None
        finally:
            loader.dispose()
    except yaml.MarkedYAMLError as e:
        m = e.problem_mark or e.context_mark
        where = f" line {m.line + 1} column {m.column + 1}" if m is not None else ""
        what = " ".join(str(x) for x in (e.context, e.problem) if x)
        raise ConfigError(f"{source}{where}: YAML syntax error: {what}") from None
    except yaml.YAMLError as e:
        raise ConfigError(f"{source}: YAML error: {' '.join(str(e).split())}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the top level must be a mapping of keys (vehicles, vertigo, ...), "
                          f"not a {type(data).__name__}")
    return data


# ---------------------------------------------------------------- helpers
# _key (a dotted key path) and _walk (every node with its path): one definition, in bounds.py
_key, _walk = bounds._key, bounds._walk


def _is_tagged(node) -> bool:
    return isinstance(node, Mapping) and "value" in node and "source" in node


def _value(node):
    return node["value"] if _is_tagged(node) else node


# ---------------------------------------------------------------- 2. non-finite
def check_finite(config: Mapping) -> None:
    for path, node in _walk(config):
        if isinstance(node, float) and not math.isfinite(node):
            raise ConfigError(f"config {_key(path)}: {node} is not allowed; every number must be finite")


# ---------------------------------------------------------------- 3. schema
def _allowed(schema: Mapping) -> list[str]:
    return sorted(schema.get("properties", {}))


def _schema_message(err) -> str:
    key = _key(err.absolute_path)
    v, inst, sch = err.validator, err.instance, err.schema
    if v == "additionalProperties" and isinstance(inst, Mapping):
        allowed = _allowed(sch)
        pats = list(sch.get("patternProperties", {}))
        extra = sorted(k for k in inst if k not in allowed and not any(re.search(p, str(k)) for p in pats))
        bad = extra[0] if extra else "?"
        missing = [k for k in sch.get("required", []) if k not in inst]   # the key it was meant to be, first
        near = difflib.get_close_matches(str(bad), missing, n=1, cutoff=0.5) or \
            difflib.get_close_matches(str(bad), allowed, n=1, cutoff=0.5)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        return f"config {key}: unknown key {str(bad)!r}{hint} (allowed: {', '.join(allowed) or 'none'})"
    if v == "required":
        m = re.match(r"'([^']+)' is a required property", err.message)
        missing = m.group(1) if m else err.message
        where = f"{key}.{missing}" if err.absolute_path else missing
        return f"config {where} is missing (required in {key}: {', '.join(sch.get('required', []))})"
    if v == "enum":
        near = difflib.get_close_matches(str(inst), [str(x) for x in err.validator_value], n=1, cutoff=0.5)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        return f"config {key}: {inst!r} is not allowed{hint} (allowed: {', '.join(map(str, err.validator_value))})"
    if v == "const":
        return f"config {key}: {inst!r} is not allowed (only {err.validator_value!r})"
    if v in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        op = {"minimum": ">=", "maximum": "<=", "exclusiveMinimum": ">", "exclusiveMaximum": "<"}[v]
        return f"config {key}: {inst!r} is out of range (must be {op} {err.validator_value})"
    if v == "type":
        want = err.validator_value if isinstance(err.validator_value, str) else " or ".join(err.validator_value)
        if isinstance(inst, str) and re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+", inst.strip()) \
                and any(t in str(want) for t in ("number", "integer")):
            fixed = re.sub(r"[eE](\d)", r"e+\1", inst.strip())
            fixed = fixed if "." in fixed.split("e")[0] else fixed.replace("e", ".0e", 1)
            return (f"config {key}: {inst!r} was read as text, not a number: YAML 1.1 (PyYAML) needs a dot and a "
                    f"signed exponent, e.g. {fixed}")
        return f"config {key}: {inst!r} is not allowed (must be {want})"
    if v == "pattern":
        return f"config {key}: {inst!r} is not allowed (must match {err.validator_value})"
    if v in ("minItems", "maxItems", "uniqueItems"):
        return f"config {key}: {' '.join(err.message.split())} ({v}: {err.validator_value})"
    if v == "propertyNames":
        return f"config {key}: a key is not allowed ({' '.join(err.message.split())})"
    return f"config {key}: {' '.join(err.message.split())}"


_VALIDATOR: dict = {}


def check_schema(config: Mapping, schema: Mapping) -> None:
    """Validate against the JSON schema; the most relevant error as one line."""
    import jsonschema
    from jsonschema.exceptions import best_match

    if _VALIDATOR.get("schema") is not schema:        # one validator per schema object (a process)
        _VALIDATOR.update(schema=schema, validator=jsonschema.validators.validator_for(schema)(schema))
    errors = list(_VALIDATOR["validator"].iter_errors(config))
    # a misspelled key also makes its correct name "missing": name the key as typed first
    unknown = [e for e in errors if e.validator == "additionalProperties"]
    err = best_match(unknown or errors)
    if err is not None:
        raise ConfigError(_schema_message(err))


def open_objects(schema: Mapping, path: str = "") -> list[str]:
    """Schema nodes of type object without ``additionalProperties`` (the schema must close every level)."""
    out = []
    if isinstance(schema, Mapping):
        if schema.get("type") == "object" and "additionalProperties" not in schema:
            out.append(path or "(top level)")
        for k, v in schema.items():
            if isinstance(v, (Mapping, list)):
                out += open_objects(v, f"{path}/{k}")
    elif isinstance(schema, list):
        for i, v in enumerate(schema):
            out += open_objects(v, f"{path}/{i}")
    return out


# ---------------------------------------------------------------- 4. vehicles
def check_vehicles(config: Mapping) -> None:
    generic = config.get("generic_vehicles") or {}
    allowed = [*PAPER_VEHICLES, *sorted(generic)]
    for v in config.get("vehicles", []):
        if v not in allowed:
            near = difflib.get_close_matches(str(v), allowed, n=1, cutoff=0.5)
            hint = f"; did you mean '{near[0]}'?" if near else ""
            raise ConfigError(f"config vehicles: '{v}' is not a vehicle{hint} (allowed: {', '.join(allowed)}: "
                              f"the paper vehicles and the names under generic_vehicles)")
        if v in PAPER_VEHICLES and not isinstance(config.get(v), Mapping):
            raise ConfigError(f"config {v} is missing: vehicles lists '{v}', so its block `{v}:` is required")


# ---------------------------------------------------------------- 5. units (vtolstudy.configcheck.units)
def _round(x: float) -> float:
    """A converted value to 15 significant digits (1600 g * 1e-3 = 1.6000000000000003 kg -> 1.6):
    the float a user would have typed in the key's unit."""
    return float(f"{float(x):.15g}")


def check_units(config: dict, notes: list[str]) -> None:
    """Check (and convert in place) the unit of every tagged parameter with a declared unit."""
    for path, node in list(_walk(config)):
        if not _is_tagged(node) or "unit" not in node:
            continue
        target = unit_of_key(path)
        if target is None or _norm(node["unit"]) == _norm(target):
            continue
        key = _key(path)
        generic = path[0] == "generic_vehicles"
        new = convert_unit(node["value"], str(node["unit"]), target, key)   # refuses a wrong dimension
        if generic and path[-1] in SYSTEM_KEYS:
            continue            # a generic vehicle keeps its own unit system (the table's)
        note = f"{node['value']!r} {node['unit']}"
        if "bounds" in node:
            node["bounds"] = [_round(convert_unit(b, str(node["unit"]), target, key)) for b in node["bounds"]]
        # the converted node is the one written in the key's own unit: a conversion that gives the
        # same value (1600 g for 1.6 kg) leaves every rule's params, so every result, unchanged;
        # the conversion itself is a NOTE (returned), never part of the config
        node["value"], node["unit"] = _round(new), target
        notes.append(f"config {key}: {note} converted to {new:.6g} {target}")


# ---------------------------------------------------------------- 6. cross-field rules
def _get(config, path):
    node = config
    for k in path:
        if not isinstance(node, Mapping) or k not in node:
            return None
        node = node[k]
    return node


def _num(config, path):
    v = _value(_get(config, path))
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else None


def _ordered(config, block, lo, hi, strict=True):
    a, b = _num(config, (*block, lo)), _num(config, (*block, hi))
    if a is not None and b is not None and (a >= b if strict else a > b):
        k = _key(block)
        raise ConfigError(f"config {k}.{lo} ({a:g}) must be {'<' if strict else '<='} {k}.{hi} ({b:g})")


def _grid(config, block, start, stop, step, cap_key):
    a, b, h = (_num(config, (*block, k)) for k in (start, stop, step))
    if None in (a, b, h) or h <= 0:
        return
    n = int(math.floor((b - a) / h + 1e-9)) + 1
    cap = MAX_POINTS[cap_key]
    if n > cap:
        k = _key(block)
        raise ConfigError(f"config {k}.{step}: {h:g} gives {n:,} points from {start} {a:g} to {stop} {b:g}; "
                          f"at most {cap:,} are allowed (a step >= {(b - a) / (cap - 1):.3g})")


def _samples(config, block, step, duration, cap_key):
    h, T = _num(config, (*block, step)), _num(config, (*block, duration))
    if h is None or T is None:
        return
    k = _key(block)
    if h > T:
        raise ConfigError(f"config {k}.{step} ({h:g} s) must be <= {k}.{duration} ({T:g} s)")
    n = int(T / h) + 1
    if n > MAX_POINTS[cap_key]:
        raise ConfigError(f"config {k}.{step}: {h:g} s over {T:g} s gives {n:,} samples; at most "
                          f"{MAX_POINTS[cap_key]:,} are allowed (a step >= {T / (MAX_POINTS[cap_key] - 1):.3g} s)")


def _tol(config, path, what="tolerance"):
    t = _num(config, path)
    if t is not None and t < TOL_FLOOR:
        raise ConfigError(f"config {_key(path)}: {t:g} is below what double precision resolves; a {what} "
                          f"must be >= {TOL_FLOOR:.3g} (100 x machine epsilon)")


def _within(config, path, block, lo, hi):
    x, a, b = _num(config, path), _num(config, (*block, lo)), _num(config, (*block, hi))
    if None not in (x, a, b) and not (a <= x <= b):
        k = _key(block)
        raise ConfigError(f"config {_key(path)} ({x:g}) must lie within {k}.{lo} .. {k}.{hi} ({a:g} .. {b:g})")


def check_cross_fields(config: Mapping) -> None:
    vt, dc = config.get("vertigo"), config.get("ducted")
    if isinstance(vt, Mapping):
        _ordered(config, ("vertigo", "aero", "external"), "alpha_min_deg", "alpha_max_deg")
        _ordered(config, ("vertigo", "trim"), "V_start", "V_stop", strict=False)   # equal: one point
        _grid(config, ("vertigo", "trim"), "V_start", "V_stop", "V_step", "vertigo.trim")
        _tol(config, ("vertigo", "trim", "tol"), "residual tolerance")
        _within(config, ("vertigo", "dynamics", "fit_speed"), ("vertigo", "trim"), "V_start", "V_stop")
        sim = ("vertigo", "simulate")
        _ordered(config, sim, "V_switch", "V_start")
        _ordered(config, sim, "ramp_duration", "duration", strict=False)
        _samples(config, sim, "sample_time", "duration", "vertigo.simulate")
        _samples(config, sim, "max_step", "duration", "vertigo.simulate")
        _within(config, (*sim, "V_start"), ("vertigo", "trim"), "V_start", "V_stop")
        for k in ("rtol", "atol"):
            _tol(config, (*sim, k))
    if isinstance(dc, Mapping):
        hv = ("ducted", "hover")
        _ordered(config, hv, "theta_start", "theta_stop")
        _grid(config, hv, "theta_start", "theta_stop", "theta_step", "ducted.hover")
        _tol(config, (*hv, "tol"), "residual tolerance")
        _ordered(config, hv, "theta_duct_min", "theta_duct_max")
        _within(config, (*hv, "calibration_theta"), hv, "theta_start", "theta_stop")
        _within(config, ("ducted", "sim", "theta_trim"), hv, "theta_start", "theta_stop")
        for g in ("rpm_fan", "rpm_duct"):
            _ordered(config, ("ducted", "bemt", g), "start", "stop")
            _grid(config, ("ducted", "bemt", g), "start", "stop", "step", f"ducted.bemt.{g}")
        for g in ("eta_fan", "eta_duct"):
            pts = _get(config, ("ducted", "bemt", g)) or []
            Vs = [p.get("V") for p in pts if isinstance(p, Mapping)]
            if any(b <= a for a, b in zip(Vs, Vs[1:])):
                raise ConfigError(f"config ducted.bemt.{g}: the V of the breakpoints {Vs} must be strictly increasing")
        _ordered(config, ("ducted", "audit"), "wing_area_min", "wing_area_max")
        _samples(config, ("ducted", "sim"), "dt", "duration", "ducted.sim")
        for k in ("rtol", "atol"):
            _tol(config, ("ducted", "sim", k))
    # every tagged parameter with bounds: ordered, and bracketing its initial guess
    for path, node in _walk(config):
        if _is_tagged(node) and isinstance(node.get("bounds"), list) and len(node["bounds"]) == 2:
            lo, hi = node["bounds"]
            key = _key(path)
            if not lo < hi:
                raise ConfigError(f"config {key}.bounds: [{lo:g}, {hi:g}] must be [lower, upper] with lower < upper")
            if not lo <= float(node["value"]) <= hi:
                raise ConfigError(f"config {key}.value: {node['value']:g} (the initial guess) must lie within "
                                  f"its bounds [{lo:g}, {hi:g}]")


# ---------------------------------------------------------------- 7. data paths
def data_paths(config: Mapping) -> list[tuple[str, str]]:
    """(dotted key, path) of every data file named in config: the keys of ``ducted.data``, every
    ``generic_vehicles.<name>.file`` and any other string that starts with ``data/``."""
    out = []
    for path, node in _walk(config):
        if not isinstance(node, str):
            continue
        if (len(path) == 3 and path[:2] == ("ducted", "data")) or \
                (len(path) == 3 and path[0] == "generic_vehicles" and path[2] == "file") or node.startswith("data/"):
            out.append((_key(path), node))
    return sorted(out)


def check_data_path(key: str, path: str, resources: Iterable[str]) -> None:
    """A data path must be a data-package resource, written as data/<resource path>, with no '..'."""
    resources = sorted(resources)
    parts = path.replace("\\", "/").split("/")
    if not path.startswith("data/") or ".." in parts or path.startswith("/") or "" in parts[1:]:
        raise ConfigError(f"config {key}: '{path}' is not allowed; a data path is data/<file> inside data/ "
                          f"(no '..', no absolute path)")
    if path not in resources:
        near = difflib.get_close_matches(path, resources, n=1, cutoff=0.6)
        hint = f"; did you mean '{near[0]}'?" if near else ""
        raise ConfigError(f"config {key}: '{path}' is not a resource of data/datapackage.json{hint} (add it to "
                          f"data/sources.yaml and run tools/build_datapackage.py, so check_data hashes it)")


def fill_defaults(config: dict, schema: Mapping) -> None:
    """Set the schema's ``default`` of every absent property of every present object (in place)."""
    props = schema.get("properties", {}) if isinstance(schema, Mapping) else {}
    for key, sub in props.items():
        if not isinstance(sub, Mapping):
            continue
        if key not in config and "default" in sub:
            config[key] = copy.deepcopy(sub["default"])
        if isinstance(config.get(key), dict):
            fill_defaults(config[key], sub)


# ---------------------------------------------------------------- entry point
def check_config(config: Mapping, schema: Mapping, resources: Iterable[str] | None = None) -> tuple[dict, list[str]]:
    """Run every check (module docstring) on a parsed config.

    Parameters
    ----------
    config : the parsed config (not modified).
    schema : the JSON schema (dict).
    resources : 'data/<path>' of every data-package resource, or None to skip the data-path check.

    Returns
    -------
    (checked config with units converted to each key's unit and the schema's defaults filled in,
    notes: one line per conversion).

    Raises
    ------
    ConfigError with a one-line message naming the key and what is allowed.
    """
    bounds.check_bounded(config)         # before any deep walk or copy: sizes, keys, integers
    cfg = copy.deepcopy(dict(config))
    notes: list[str] = []
    check_finite(cfg)
    check_schema(cfg, schema)
    fill_defaults(cfg, schema)
    check_vehicles(cfg)
    check_units(cfg, notes)
    check_cross_fields(cfg)
    plausible.check_plausible(cfg)
    if resources is not None:
        res = list(resources)
        for key, path in data_paths(cfg):
            check_data_path(key, path, res)
    return cfg, notes
