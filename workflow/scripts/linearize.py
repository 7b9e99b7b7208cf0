"""linearize: A, B of the Vertigo nonlinear model at every trim point -> results/vertigo/linear.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import _vertigo  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.dynamics import linear_dataset  # noqa: E402


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    try:
        p, coef, dyn = _vertigo.load_model(snakemake.input, P)
        with xr.open_dataset(snakemake.input.trim, engine="netcdf4") as trim:
            trim = trim.load()
    except ValueError as exc:
        _common.fail(str(exc))
    bad = trim["V"].values[~trim["converged"].values.astype(bool)]
    if bad.size:
        log.warning("unconverged trim points skipped (not linearised): %s", ", ".join(f"{v:g}" for v in bad))
    ds = linear_dataset(trim, p, coef, dyn)
    A = ds["A"].values[ds["valid"].values]
    if not np.all(np.isfinite(A)):
        _common.fail("linearize: non-finite entries in A at a converged trim point")
    log.info("linearised %d of %d points", int(ds["valid"].sum()), ds.sizes["V"])
    ds.attrs.update({"Iy": dyn.Iy, "Cm_q": dyn.Cm_q})
    cfg = {"params": P.params, "lift_law": P.lift_law, "model": getattr(P, "model", None), "coefficient_set": P.coefficient_set}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo linear models over the sweep", "vertigo", cfg))


main(snakemake)  # noqa: F821
