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


def vertigo_params(params: dict, lift_law: str, k_N: float, eta: float = 1.0) -> VertigoParams:
    """VertigoParams from the plain ``vertigo.params`` values (see config/README.md)."""
    for key in ("mass", "g", "rho", "prop_diameter", "ref_length"):
        v = params.get(key)
        if v is None:
            raise ValueError(f"vertigo.params.{key} is missing")
        if not v > 0:
            raise ValueError(f"vertigo.params.{key} must be > 0, got {v}")
    return VertigoParams(
        mass=params["mass"], g=params["g"], rho=params["rho"], prop_diameter=params["prop_diameter"],
        ref_length=params["ref_length"], x_cg=params["x_cg"], x_prop=params["x_prop"],
        k_N=k_N, eta=eta, lift_law=lift_law,
    )
