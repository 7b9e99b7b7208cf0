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
