"""Shared loading for the uncertainty rules: the declared inputs and the model's nominal values (I/O only)."""
import xarray as xr

from vtolstudy.linear.lqr import weights_from_spec
from vtolstudy.vertigo.dynamics import INPUTS, STATES
from vtolstudy.vertigo.trim import speed_grid
from vtolstudy.vertigo.uncertainty import build_groups, model_inputs


def load(inp, P):
    """(groups, nominal, V_grid, Q, R, options) from aero.nc, propulsion.nc, identified.nc and the params
    slices; options = {model, thrust_input} for vtolstudy.vertigo.propagate.propagate.
    Raises ValueError with a one-line message on bad input."""
    with xr.open_dataset(inp.aero, engine="netcdf4") as aero, \
            xr.open_dataset(inp.propulsion, engine="netcdf4") as prop, \
            xr.open_dataset(inp.identified, engine="netcdf4") as idf:
        thrust_input = idf.attrs.get("thrust_input", "thrust")
        nominal, printed, blocks = model_inputs(P.params, aero.load(), prop.load(), idf.load(), P.coefficient_set)
    groups = build_groups(P.uncertainty["inputs"], nominal, printed, blocks)
    grid = speed_grid(P.trim["V_start"], P.trim["V_stop"], P.trim["V_step"])
    Q, R = weights_from_spec(P.lqr, STATES, INPUTS, where="vertigo.lqr")
    return groups, nominal, grid, Q, R, {"model": getattr(P, "model", None), "thrust_input": thrust_input}
