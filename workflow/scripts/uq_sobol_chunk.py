"""uq_sobol_chunk: the headline outputs of one chunk of the Saltelli design runs
-> results/vertigo/uq/sobol_runs_{i}.nc (scatter of uq_sobol)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _uq  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.extract import EXTRACTORS  # noqa: E402
from vtolstudy.vertigo.propagate import propagate  # noqa: E402
from vtolstudy.vertigo.sensitivity import design  # noqa: E402
from vtolstudy.vertigo.uncertainty import chunk_slices  # noqa: E402
from vtolstudy.vertigo.uq_claims import HEADLINE, sample_claims  # noqa: E402

BATCH = 1024  # model runs per propagation call (memory bound)


def main(snakemake):
    log = _common.setup_log(snakemake)
    i = int(snakemake.wildcards.i)
    out, cfg = compute(snakemake.input, snakemake.params, i, log)
    _common.write_nc(out, snakemake.output[0], _common.provenance(snakemake, f"Vertigo Sobol design runs, chunk {i}", "vertigo", cfg))


def compute(inp, P, i, log):
    """(runs dataset, its config slice) of Sobol chunk ``i``: also called in-process by uq_sobol when
    vertigo.uncertainty.chunks is 1 (issue 27: one job, no scatter)."""
    U = P.uncertainty
    try:
        groups, nominal, grid, Q, R, opts = _uq.load(inp, P)
        _, values = design(groups, U["sobol"]["base_samples"], U["seed"])
        runs = next(iter(values.values())).size
        sl = chunk_slices(runs, min(U["chunks"], runs))
        if i >= len(sl):
            raise ValueError(f"Sobol chunk {i} does not exist: vertigo.uncertainty.chunks = {U['chunks']}")
    except ValueError as exc:
        _common.fail(str(exc))
    idx = np.arange(sl[i].start, sl[i].stop)
    Y = np.full((idx.size, len(HEADLINE)), np.nan)
    refit_ok = np.zeros(idx.size, dtype="int8")
    for a in range(0, idx.size, BATCH):
        part = {k: v[idx[a:a + BATCH]] for k, v in values.items()}
        try:  # the calibration-consistent design: the calibrated parameters re-solved per run
            params, rec, sweep = _uq.recalibrated(inp, P, part, nominal, grid, opts)
        except ValueError as exc:
            _common.fail(str(exc))
        ds = propagate(params, nominal, grid, Q, R, P.lift_law, P.trim["tol"], sweep=sweep, **opts)
        Y[a:a + BATCH] = sample_claims(ds, EXTRACTORS, HEADLINE)
        refit_ok[a:a + BATCH] = rec["converged"].all(axis=1)
    log.info("Sobol chunk %d: runs %d-%d of %d, %d without a value, %d re-fits not converged", i, idx[0], idx[-1], runs,
             int((~np.isfinite(Y)).sum()), int((refit_ok == 0).sum()))
    out = xr.Dataset({"Y": (("run", "output"), Y, {"units": "output unit", "long_name": "headline output of each design run"}),
                      "refit_converged": ("run", refit_ok, {"units": "1", "long_name": "every calibrated parameter re-solved (1)"})},
                     coords={"run": ("run", idx, {"units": "1", "long_name": "run index in the Saltelli design"}),
                             "output": ("output", list(HEADLINE))})
    out.attrs.update({"runs": runs, "chunk": i})
    cfg = {"uncertainty": U, "params": P.params, "lift_law": P.lift_law, "coefficient_set": P.coefficient_set,
           "trim": P.trim, "lqr": P.lqr, "model": getattr(P, "model", None)}
    return out, cfg


if "snakemake" in globals():
    main(snakemake)  # noqa: F821
