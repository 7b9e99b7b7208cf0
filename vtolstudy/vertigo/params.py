"""Assembly of Vertigo model objects from plain config values and artifacts."""
from __future__ import annotations

import xarray as xr

from .aero import WingCoefficients
from .calibrate import COEFFICIENTS
from .trim import VertigoParams


def coefficients_from_aero(aero: xr.Dataset, coefficient_set: str) -> WingCoefficients:
    """The WingCoefficients of one set of aero.nc (``paper`` or ``external``)."""
    sets = [str(s) for s in aero["set"].values]
    if coefficient_set not in sets:
        raise ValueError(f"vertigo.aero.coefficient_set '{coefficient_set}' is not known; allowed: {', '.join(sets)}")
    row = aero["value"].sel(set=coefficient_set)
    return WingCoefficients(**{c: float(row.sel(coefficient=c)) for c in COEFFICIENTS})


#: model options (config key -> VertigoParams field) and their defaults (the behaviour before they existed)
MODEL_OPTIONS = {"normal_force_law": ("np_law", "kN_momentum"), "hub_pitch_rate": ("np_hub", False),
                 "elevon_lift": ("elevon_lift", True)}


def vertigo_params(params: dict, lift_law: str, k_N: float, eta: float = 1.0, model: dict | None = None) -> VertigoParams:
    """VertigoParams from the plain ``vertigo.params`` values (see config/README.md).

    ``model``: optional mapping of the model options {normal_force_law, hub_pitch_rate, elevon_lift}
    (config keys vertigo.propulsion.normal_force_law, vertigo.propulsion.hub_pitch_rate,
    vertigo.aero.elevon_lift); a missing key keeps its default, an unknown key is refused."""
    model = dict(model or {})
    unknown = sorted(set(model) - set(MODEL_OPTIONS))
    if unknown:
        raise ValueError(f"model options {unknown} are not known; allowed: {', '.join(MODEL_OPTIONS)}")
    opts = {field: model.get(key, default) for key, (field, default) in MODEL_OPTIONS.items()}
    for key in ("hub_pitch_rate", "elevon_lift"):
        if key in model and not isinstance(model[key], bool):
            raise ValueError(f"model option {key} must be true or false, got {model[key]!r}")
    for key in ("mass", "g", "rho", "prop_diameter", "ref_length"):
        v = params.get(key)
        if v is None:
            raise ValueError(f"vertigo.params.{key} is missing")
        if not v > 0:
            raise ValueError(f"vertigo.params.{key} must be > 0, got {v}")
    return VertigoParams(
        mass=params["mass"], g=params["g"], rho=params["rho"], prop_diameter=params["prop_diameter"],
        ref_length=params["ref_length"], x_cg=params["x_cg"], x_prop=params["x_prop"],
        k_N=k_N, eta=eta, lift_law=lift_law, **opts,
    )


# ---------------------------------------------------------------- the propeller model (issue 19)
#: blade-element propeller keys of vertigo.propulsion.propeller (tagged values) and of propulsion.nc
PROPELLER_KEYS = ("n_blades", "chord_ratio", "pitch_ratio", "root_cutout", "cl0", "cl_alpha", "cd0", "cd2")
#: motor keys of vertigo.propulsion.motor (tagged values; kv in rad s-1 V-1)
MOTOR_KEYS = ("voltage", "kv", "resistance", "no_load_current", "n_motors")


def _tagged(block: dict, key: str, where: str) -> float:
    if key not in block:
        raise ValueError(f"{where}.{key} is missing")
    v = block[key]
    return float(v["value"] if isinstance(v, dict) else v)


def propeller_from_values(values: dict, diameter: float):
    """BladeElementPropeller from the (tagged or plain) values of vertigo.propulsion.propeller and the
    diameter (m, vertigo.params.prop_diameter)."""
    from .bladeelement import BladeElementPropeller

    v = {k: _tagged(values, k, "vertigo.propulsion.propeller") for k in PROPELLER_KEYS}
    v["n_blades"] = int(round(v["n_blades"]))
    return BladeElementPropeller(diameter=float(diameter), **v)


def motor_from_values(values: dict, **override):
    """DCMotor from the (tagged or plain) values of vertigo.propulsion.motor; ``override`` replaces
    keys (the identified kv)."""
    from .bladeelement import DCMotor

    v = {k: _tagged(values, k, "vertigo.propulsion.motor") for k in MOTOR_KEYS}
    v.update({k: float(x) for k, x in override.items()})
    v["n_motors"] = int(round(v["n_motors"]))
    return DCMotor(**v)


def propulsion_model(propulsion: dict, params: dict) -> dict:
    """The propeller-model fields of VertigoParams from the config slice vertigo.propulsion:
    {power_model, propeller, motor} (propeller and motor None for the actuator disk unless the N_p
    law needs the elements)."""
    model = propulsion.get("propeller_model", "actuator_disk")
    needs = model == "blade_element" or propulsion.get("normal_force_law") == "blade_element"
    out = {"power_model": model, "propeller": None, "motor": None}
    if needs:
        if "propeller" not in propulsion:
            raise ValueError("vertigo.propulsion.propeller is missing (needed by the blade-element model)")
        out["propeller"] = propeller_from_values(propulsion["propeller"], params["prop_diameter"])
    if model == "blade_element":
        if "motor" not in propulsion:
            raise ValueError("vertigo.propulsion.motor is missing (needed by propeller_model blade_element)")
        out["motor"] = motor_from_values(propulsion["motor"])
    return out


def propulsion_fields_from_artifact(prop) -> dict:
    """{power_model, propeller, motor} of propulsion.nc (an xarray Dataset): what identify_propulsion
    stored (``prop_<key>``, ``motor_<key>`` variables, attr propeller_model; absent: actuator disk)."""
    model = prop.attrs.get("propeller_model", "actuator_disk")
    out = {"power_model": model, "propeller": None, "motor": None}
    if "prop_pitch_ratio" in prop:
        out["propeller"] = propeller_from_values({k: float(prop[f"prop_{k}"]) for k in PROPELLER_KEYS},
                                                 float(prop["prop_diameter"]))
    if model == "blade_element":
        out["motor"] = motor_from_values({k: float(prop[f"motor_{k}"]) for k in MOTOR_KEYS})
    return out


def vertigo_params_from_artifact(params: dict, lift_law: str, prop, model: dict | None = None):
    """VertigoParams of a rule that received propulsion.nc (``prop``, an xarray Dataset): k_N, eta
    and the propeller model identified there (see :func:`vertigo_params`)."""
    from dataclasses import replace

    p = vertigo_params(params, lift_law, float(prop["k_N"]), float(prop["eta"]),
                       {k: v for k, v in (model or {}).items() if k != "normal_force_law"})
    return replace(p, **propulsion_fields_from_artifact(prop),
                   np_law=(model or {}).get("normal_force_law", p.np_law))


def vertigo_params_from_config(params: dict, lift_law: str, k_N: float, eta: float, model: dict | None,
                               propulsion: dict):
    """VertigoParams with the propeller model of the config slice vertigo.propulsion (the rule
    identify_propulsion, which builds it before anything is identified)."""
    from dataclasses import replace

    model = dict(model or {})
    law = model.pop("normal_force_law", "kN_momentum")
    p = vertigo_params(params, lift_law, k_N, eta, model)
    return replace(p, **propulsion_model({**propulsion, "normal_force_law": law}, params), np_law=law)
