"""trim: Vertigo equilibrium sweep (Fig. 19) -> results/vertigo/trim.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.trim import speed_grid, sweep, sweep_dataset  # noqa: E402
from vtolstudy.vertigo.params import coefficients_from_aero, vertigo_params_from_artifact  # noqa: E402


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    trim = P.trim
    try:
        grid = speed_grid(trim["V_start"], trim["V_stop"], trim["V_step"])
        with xr.open_dataset(snakemake.input.aero, engine="netcdf4") as aero:
            coef = coefficients_from_aero(aero, P.coefficient_set)
        with xr.open_dataset(snakemake.input.propulsion, engine="netcdf4") as prop:
            p = vertigo_params_from_artifact(P.params, P.lift_law, prop, getattr(P, "model", None))
    except ValueError as exc:
        _common.fail(str(exc))

    def progress(i, n, pt):
        if i % 10 == 0 or i == n - 1 or not pt.converged:
            log.info("trim %d/%d V=%.2f m/s residual=%.2e converged=%s %s", i + 1, n, pt.V, pt.residual, pt.converged, pt.message)

    points = sweep(grid, p, coef, trim["tol"], trim["max_iter"], progress)
    ds = sweep_dataset(points, p, coef)
    bad = [pt.V for pt in points if not pt.converged]
    if bad:
        log.warning("unconverged trim points (kept, flagged): %s", bad)
    ds.attrs["coefficient_set"] = P.coefficient_set
    ds.attrs["tolerance"] = trim["tol"]
    cfg = {"params": P.params, "lift_law": P.lift_law, "model": getattr(P, "model", None), "coefficient_set": P.coefficient_set, "trim": trim}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo longitudinal equilibrium sweep", "vertigo", cfg))


main(snakemake)  # noqa: F821
