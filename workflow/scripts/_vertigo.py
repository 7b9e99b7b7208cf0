"""Load the Vertigo model objects from the artifacts a rule received (I/O only)."""
import xarray as xr

from vtolstudy.vertigo.dynamics import DynamicParams
from vtolstudy.vertigo.params import coefficients_from_aero, vertigo_params_from_artifact


def load_model(inp, P):
    """(VertigoParams, WingCoefficients, DynamicParams|None) from aero.nc, propulsion.nc[, identified.nc]."""
    with xr.open_dataset(inp.aero, engine="netcdf4") as aero:
        coef = coefficients_from_aero(aero, P.coefficient_set)
    with xr.open_dataset(inp.propulsion, engine="netcdf4") as prop:
        p = vertigo_params_from_artifact(P.params, P.lift_law, prop, getattr(P, "model", None))
    dyn = None
    if "identified" in inp.keys():
        with xr.open_dataset(inp.identified, engine="netcdf4") as idf:
            dyn = DynamicParams(float(idf["Iy"]), float(idf["Cm_q"]), idf.attrs.get("thrust_input", "thrust"))
    return p, coef, dyn


def load_schedule(inp):
    """The gain schedule of lqr.nc with the trim tables of linear.nc."""
    from vtolstudy.linear.schedule import GainSchedule   # only the jobs that use a schedule load it

    with xr.open_dataset(inp.lqr, engine="netcdf4") as lqr, xr.open_dataset(inp.linear, engine="netcdf4") as lin:
        return GainSchedule.from_dataset(lqr.load(), lin.load())
