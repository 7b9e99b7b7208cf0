"""schedule_check: frozen-point stability between design speeds -> results/vertigo/schedule_check.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import _vertigo  # noqa: E402

from vtolstudy.vertigo.schedule_check import nonlinear_frozen_check  # noqa: E402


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
        schedule = _vertigo.load_schedule(snakemake.input)
        ds = nonlinear_frozen_check(p, coef, dyn, schedule, refine=P.refine, tol=P.tol)
    except ValueError as exc:
        _common.fail(str(exc))
    log.info("frozen-point check on %d fine speeds: worst max Re %.4g rad/s, min damping %.4g, all stable %s",
             ds.sizes["V_fine"], float(ds["fp_worst_max_real"]), float(ds["fp_worst_min_zeta"]),
             bool(ds["fp_all_stable"]))
    cfg = {"params": P.params, "lift_law": P.lift_law, "model": getattr(P, "model", None), "coefficient_set": P.coefficient_set,
           "refine": P.refine, "tol": P.tol}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo gain-schedule frozen-point check", "vertigo", cfg))


main(snakemake)  # noqa: F821
