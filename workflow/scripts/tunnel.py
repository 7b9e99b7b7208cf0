"""tunnel: Vertigo wind-tunnel condition (sec. 3.0) over the trim speed grid -> results/vertigo/tunnel.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.params import coefficients_from_aero, vertigo_params_from_artifact  # noqa: E402
from vtolstudy.vertigo.trim import speed_grid  # noqa: E402
from vtolstudy.vertigo.tunnel import solve_tunnel_point, tunnel_dataset, tunnel_sweep  # noqa: E402
from vtolstudy.vertigo.powerlimit import find_power_limit, limit_variables  # noqa: E402


#: highest airspeed (m s-1) the continuation towards the power limit tries (a search bound, not a result)
from vtolstudy.vertigo.powerlimit import V_MAX_SEARCH  # noqa: E402


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    trim = P.trim
    dm = P.tunnel["delta_m"]
    if dm.get("unit", "degree") != "degree":
        _common.fail(f"vertigo.tunnel.delta_m: unit '{dm.get('unit')}' is not allowed; give it in degree")
    try:
        grid = speed_grid(trim["V_start"], trim["V_stop"], trim["V_step"])
        with xr.open_dataset(snakemake.input.aero, engine="netcdf4") as aero:
            coef = coefficients_from_aero(aero, P.coefficient_set)
        with xr.open_dataset(snakemake.input.propulsion, engine="netcdf4") as prop:
            p = vertigo_params_from_artifact(P.params, P.lift_law, prop, getattr(P, "model", None))
        if not np.isfinite(dm["value"]) or abs(dm["value"]) > P.params["elevon_limit"]:
            raise ValueError(f"vertigo.tunnel.delta_m = {dm['value']} deg must lie within the elevon limit "
                             f"+-{P.params['elevon_limit']} deg")
    except ValueError as exc:
        _common.fail(str(exc))

    def progress(i, n, pt):
        if i % 10 == 0 or i == n - 1 or not pt.converged:
            log.info("tunnel %d/%d V=%.2f m/s residual=%.2e converged=%s %s", i + 1, n, pt.V, pt.residual,
                     pt.converged, pt.message)

    points = tunnel_sweep(grid, p, coef, np.radians(dm["value"]), trim["tol"], trim["max_iter"], progress)
    ds = tunnel_dataset(points, p, coef)
    bad = [pt.V for pt in points if not pt.converged]
    if bad:
        log.warning("unconverged tunnel points (kept, flagged): %s", bad)
    if p.power_model == "blade_element":   # issue 19: where the powered steady states end
        if not any(pt.converged for pt in points):
            _common.fail("tunnel: no converged tunnel point to search for the power limit from")
        dmr = np.radians(dm["value"])
        # issue 29: the first throttle-1 crossing anywhere on the grid, else beyond it
        res = find_power_limit(points, lambda V, g: solve_tunnel_point(V, np.delete(g, 8), p, coef, dmr, trim["tol"], trim["max_iter"]),
                               p, trim["V_step"], V_MAX_SEARCH)
        log.info("power limit: %s", res["reason"])
        ds = ds.assign_coords(V_continued=("V_continued", res["V"], {"units": "m s-1", "long_name": "airspeed of the continuation beyond the grid"}))
        for name, (dims, values, attrs) in limit_variables(res, trim["V_step"]).items():
            ds[name] = (dims, values, attrs)
        n_lim = int(ds["power_limited"].sum())
        if n_lim:
            log.warning("tunnel points beyond the power limit (kept, flagged power_limited): %d", n_lim)
    ds.attrs["coefficient_set"] = P.coefficient_set
    ds.attrs["tolerance"] = trim["tol"]
    ds.attrs["delta_m_fixed_deg"] = float(dm["value"])
    cfg = {"params": P.params, "lift_law": P.lift_law, "model": getattr(P, "model", None),
           "coefficient_set": P.coefficient_set, "trim": trim, "tunnel": P.tunnel}
    _common.write_nc(ds, snakemake.output[0],
                     _common.provenance(snakemake, "Vertigo wind-tunnel condition sweep (sec. 3.0)", "vertigo", cfg))


main(snakemake)  # noqa: F821
