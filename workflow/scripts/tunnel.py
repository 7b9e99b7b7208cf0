"""tunnel: Vertigo wind-tunnel condition (sec. 3.0) over the trim speed grid -> results/vertigo/tunnel.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.params import coefficients_from_aero, vertigo_params  # noqa: E402
from vtolstudy.vertigo.trim import speed_grid  # noqa: E402
from vtolstudy.vertigo.tunnel import tunnel_dataset, tunnel_sweep  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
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
            k_N, eta = float(prop["k_N"]), float(prop["eta"])
        p = vertigo_params(P.params, P.lift_law, k_N, eta)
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
    ds.attrs["coefficient_set"] = P.coefficient_set
    ds.attrs["tolerance"] = trim["tol"]
    ds.attrs["delta_m_fixed_deg"] = float(dm["value"])
    cfg = {"params": P.params, "lift_law": P.lift_law, "coefficient_set": P.coefficient_set, "trim": trim,
           "tunnel": P.tunnel}
    _common.write_nc(ds, snakemake.output[0],
                     _common.provenance(snakemake, "Vertigo wind-tunnel condition sweep (sec. 3.0)", "vertigo", cfg))


main(snakemake)  # noqa: F821
