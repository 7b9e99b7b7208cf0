"""CF metadata of the artifacts: UDUNITS unit strings, units of numeric global attributes, JSON attributes.

Pure functions (a Dataset or attribute dict in, a dict or a list of problems out). The unit grammar is
UDUNITS-2's as cf_xarray's pint registry reads it (``cf_xarray.units.units``: ``m s-1``, ``kg m2``,
``rad-1``, ``1``, ``degree``, ``%``); cf_xarray (and pint) are imported on first use only.

Conventions the artifacts follow (checked by :func:`problems`):

- every numeric or boolean data variable and coordinate carries ``units``, parsable by that registry;
  a variable whose elements are in different units carries no ``units`` but either ``units_variable``
  (one value per claim, each in its claim's unit: the name of a string variable of the dataset, every
  value of which is parsable) or ``units_comment`` (a matrix: "unit of input per unit of state", the
  state and input units given by the dataset's string variables or JSON attributes);
- a numeric global attribute ``name`` has a companion string attribute ``name_units`` (CF defines no
  units for global attributes; the project's convention), or ``name_units_comment`` when it summarises
  elements of different units; the units of the attributes the project writes are :data:`ATTRIBUTE_UNITS`;
- no coordinate carries ``_FillValue`` (coordinates are never missing);
- a structured attribute (a list or a mapping) is written as JSON text, never a Python repr.
"""
from __future__ import annotations

import json
import re
from functools import lru_cache
from typing import Mapping

#: units of the numeric global attributes the stages write (name -> UDUNITS string); a value
#: ``mixed: <text>`` marks an attribute whose unit depends on an element it summarises (written as
#: ``<name>_units_comment``). Flags (0/1), counts, seeds and ratios are "1".
ATTRIBUTE_UNITS = {
    # robustness: the nominal point of the LFT (issue 29)
    "nominal_Iy": "kg m2", "nominal_Cm_q": "rad-1", "nominal_k_N": "1", "nominal_x_prop": "m",
    # vehicle parameters and geometry
    "mass": "kg", "g": "m s-2", "rho": "kg m-3", "Iy": "kg m2", "arm_ratio": "1", "l_duct": "m", "l_fan": "m",
    "x_cg": "m", "x_prop": "m", "reference_length": "m", "reference_area": "m2", "disk_area": "m2",
    "duct_radius_m": "m", "fan_radius_m": "m", "r_c": "1", "a": "1", "k_N": "1", "eta": "1", "Cm_q": "rad-1",
    "area_ratio_wing_to_disk": "1", "external_aspect_ratio": "1", "elevon_lift": "1",
    # conditions, limits and settings
    "theta_deg": "degree", "bstate_theta_deg": "degree", "bstate_u": "m s-1", "bstate_w": "m s-1",
    "theta_transition_deg": "degree", "theta_trim_deg": "degree", "calibration_theta_deg": "degree",
    "delta_m_fixed_deg": "degree", "elevon_limit_deg": "degree", "pulse_deg": "degree",
    "chord_target_alpha_deg": "degree", "chord_target_sigma_deg": "degree", "alpha_w_max_deg": "degree",
    "switch_peak_q_deg_s": "degree s-1", "CL_max": "1", "CD_max": "1", "LD_min": "1",
    "V_hover": "m s-1", "V_start": "m s-1", "V_switch": "m s-1", "airspeed_at_switch": "m s-1",
    "fit_speed": "m s-1", "actuator_tau": "s", "handover_window": "s", "switch_time": "s",
    "elevon_saturation_s": "s", "elevon_saturation_longest_s": "s", "switch_elevon_saturation_s": "s",
    "command_max_from_power": "W", "residual_tolerance": "1", "tolerance": "1", "cl_zeta_min": "1",
    "max_error_vs_expm": "mixed: the largest difference over the states, each in its state's unit "
                         "(m s-1, rad s-1, rad)",
    # issue 24: the optimised transitions and the robustness of the schedule
    "all_success": "1", "omega_points": "1", "omega_mu_points": "1", "hover_speed": "m s-1",
    # fit statistics, flags, counts, seeds
    "fit_cost": "1", "chord_fit_cost_external": "1", "chord_fit_cost_paper": "1", "fit_jac_rank": "1",
    "fit_corr_mass_ratio": "1", "at_bound": "1", "success": "1", "well_posed": "1", "cl_all_stable": "1",
    "fp_all_stable": "1", "fp_refine": "1", "n_skipped": "1", "n_samples": "1", "chunk": "1", "chunks": "1",
    "seed": "1", "noise_seed": "1", "base_samples": "1", "bootstrap": "1", "runs": "1", "conf_level": "1",
}
#: markers of a ``units`` text that describes per-element units (a matrix, a claim column) rather than
#: a unit: such a text moves to ``units_comment`` (:func:`split_units`); any other unparsable text stays
MIXED_MARKERS = ("unit", "SI", "mixed", " per ", "(", ";")

_JSON_START = re.compile(r"^\s*[\[{(]")


@lru_cache(maxsize=1)
def registry():
    """cf_xarray's pint UnitRegistry (UDUNITS-2 syntax). Its import redefines a few of pint's units
    (``degrees``, ``[speed]``), which pint logs as warnings: silenced, they are cf_xarray's by design."""
    import logging

    pint_log = logging.getLogger("pint.util")
    level = pint_log.level
    pint_log.setLevel(logging.ERROR)
    try:
        from cf_xarray.units import units
    finally:
        pint_log.setLevel(level)
    return units


@lru_cache(maxsize=4096)
def parsable(unit: str) -> bool:
    """Whether ``unit`` is a UDUNITS-2 unit string (by cf_xarray's registry); '' is not."""
    if not isinstance(unit, str) or not unit.strip():
        return False
    try:
        registry().parse_units(unit)
    except Exception:  # pint raises UndefinedUnitError, DimensionalityError, SyntaxError, ...
        return False
    return True


def attribute_units(attrs: Mapping, known: Mapping[str, str] = ATTRIBUTE_UNITS) -> dict:
    """The ``<name>_units`` companions of the numeric global attributes of ``attrs``.

    An attribute that already has its companion keeps it; one of unknown unit gets none (and
    :func:`problems` names it: add it to ATTRIBUTE_UNITS, or give its ``<name>_units`` where it is set).
    """
    out = {}
    for name, value in attrs.items():
        if not _numeric(value) or name.endswith(("_units", "_units_comment")) or _has_unit(name, attrs) \
                or name not in known:
            continue
        unit = known[name]
        if unit.startswith("mixed:"):
            out[f"{name}_units_comment"] = unit.split(":", 1)[1].strip()
        else:
            out[f"{name}_units"] = unit
    return out


def _has_unit(name: str, attrs: Mapping) -> bool:
    return f"{name}_units" in attrs or f"{name}_units_comment" in attrs


def split_units(attrs: Mapping) -> dict:
    """A variable's attributes with a ``units`` text that describes per-element units (``"unit of input
    per unit of state"``, ``"SI (see state_units)"``) moved to ``units_comment``; unchanged otherwise."""
    unit = attrs.get("units")
    if not isinstance(unit, str) or not any(m in unit for m in MIXED_MARKERS) or parsable(unit):
        return dict(attrs)
    out = {k: v for k, v in attrs.items() if k != "units"}
    out["units_comment"] = unit if "units_comment" not in attrs else f"{attrs['units_comment']}; {unit}"
    return out


def structured_as_json(value):
    """A Python-repr text of a dict or list (``"{'u': 'm s-1'}"``) as JSON text; other values unchanged."""
    if not isinstance(value, str) or not _JSON_START.match(value):
        return value
    try:
        json.loads(value)
        return value
    except ValueError:
        pass
    import ast

    try:
        obj = ast.literal_eval(value)
    except (ValueError, SyntaxError):
        return value
    return json_attribute(obj) if isinstance(obj, (dict, list, tuple)) else value


def json_attribute(value) -> str:
    """A structured attribute value as canonical JSON text (sorted keys; tuples as lists)."""
    return json.dumps(value, sort_keys=True, default=str)


def _numeric(value) -> bool:
    if isinstance(value, bool) or isinstance(value, str):
        return False
    try:
        import numpy as np

        arr = np.asarray(value)
    except Exception:
        return False
    return arr.dtype.kind in "iuf" and arr.size > 0


def unit_strings(ds) -> list[tuple[str, str]]:
    """(where, unit string) of every unit the dataset declares: variable ``units``, the values of a
    ``units_variable``, and the ``<name>_units`` global attributes."""
    out = []
    for name in sorted(map(str, ds.variables)):
        var = ds[name]
        if "units" in var.attrs:
            out.append((name, var.attrs["units"]))
        ref = var.attrs.get("units_variable")
        if ref is not None and ref in ds.variables:
            out += [(f"{name} ({ref}[{i}])", str(u)) for i, u in enumerate(ds[ref].values.ravel())]
    out += [(f"global {k}", v) for k, v in sorted(ds.attrs.items())
            if k.endswith("_units") and _numeric(ds.attrs.get(k[:-len("_units")]))]
    return out


def problems(ds, encodings: Mapping[str, Mapping] | None = None) -> list[str]:
    """Every breach of the conventions above in ``ds`` (an xarray Dataset as opened from a file:
    ``encodings`` defaults to each variable's ``.encoding``, where netCDF's ``_FillValue`` is kept)."""
    bad = []
    for where, unit in unit_strings(ds):
        if not parsable(str(unit)):
            bad.append(f"{where}: units {unit!r} is not a UDUNITS unit")
    for name in sorted(map(str, ds.variables)):
        var = ds[name]
        if var.dtype.kind in "iufcb" and "units" not in var.attrs:
            ref = var.attrs.get("units_variable")
            if ref is None:
                if not var.attrs.get("units_comment"):
                    bad.append(f"{name}: numeric variable without units (nor units_variable, units_comment)")
            elif ref not in ds.variables or ds[ref].dtype.kind not in "OSU":
                bad.append(f"{name}: units_variable {ref!r} is not a string variable of the dataset")
        if name in ds.coords:
            enc = (encodings or {}).get(name, var.encoding)
            if "_FillValue" in var.attrs or enc.get("_FillValue") is not None:
                bad.append(f"{name}: coordinate with a _FillValue")
    for k, v in sorted(ds.attrs.items()):
        if _numeric(v) and not _has_unit(k, ds.attrs):
            bad.append(f"global {k}: numeric attribute without {k}_units (vtolstudy.claims.cf.ATTRIBUTE_UNITS)")
        if isinstance(v, str) and _JSON_START.match(v):
            try:
                json.loads(v)
            except ValueError:
                bad.append(f"global {k}: structured attribute that is not JSON ({v[:40]!r}...)")
    return bad
