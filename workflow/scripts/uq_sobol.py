"""uq_sobol: gather the Saltelli design runs (sobol_runs_*.nc) -> Sobol first-order and total indices
of the headline outputs with bootstrap intervals, results/vertigo/uq/sobol.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _uq  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.sensitivity import indices, sobol_dataset  # noqa: E402
from vtolstudy.vertigo.uq_claims import HEADLINE  # noqa: E402

UNITS = {"trim:alpha@13": "degree", "V001-AW-MAX": "degree", "V001-AW-MAX-ALPHA": "degree",
         "V001-DM-MAX": "degree", "trim:power_min": "W", "trim:power_min_V": "m s-1", "cl_worst_real": "rad s-1"}


def in_process(snakemake, log):
    """The design runs of the single chunk, computed in this job and read back from a scratch netCDF
    file written as the chunk job writes it (the indices are those the scatter gives, to the bit)."""
    import tempfile

    import uq_sobol_chunk

    ds, cfg = uq_sobol_chunk.compute(snakemake.input, snakemake.params, 0, log)
    with tempfile.TemporaryDirectory(prefix="vtolstudy_sobol_") as d:
        path = Path(d) / "sobol_runs_0.nc"
        _common.write_nc(ds, path, _common.provenance(snakemake, "Vertigo Sobol design runs, chunk 0", "vertigo", cfg))
        with xr.open_dataset(path, engine="netcdf4") as part:
            return part.load()


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    S = P.uncertainty["sobol"]
    try:
        groups, *_ = _uq.load(snakemake.input, P)
    except ValueError as exc:
        _common.fail(str(exc))
    parts = []
    for p in snakemake.input.runs:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            parts.append(ds.load())
    if not parts:  # vertigo.uncertainty.chunks = 1: the design runs computed here, no scatter job (issue 27)
        parts.append(in_process(snakemake, log))
    runs = xr.concat(parts, dim="run").sortby("run")
    n = int(parts[0].attrs["runs"])
    if not np.array_equal(runs["run"].values, np.arange(n)) or list(runs["output"].values) != list(HEADLINE):
        _common.fail(f"uq_sobol: the design chunks do not cover runs 0..{n - 1} of the headline outputs; rerun uq_sobol_chunk")
    Y = runs["Y"].values
    log.info("Saltelli design: %d base samples x (%d factors + 2) = %d runs", S["base_samples"], len(groups), n)
    res = indices(groups, Y, S["bootstrap"], S["conf_level"], seed=P.uncertainty["seed"])
    out = sobol_dataset(groups, HEADLINE, Y, res, S["base_samples"], S["bootstrap"], S["conf_level"],
                        units=[UNITS.get(h, "rad s-1") for h in HEADLINE])
    for h, st in zip(HEADLINE, res["ST"]):
        if np.all(np.isfinite(st)):
            top = np.argsort(-st)[:3]
            log.info("%s: largest total indices %s", h, ", ".join(f"{groups[k].label} {st[k]:.2f}" for k in top))
        else:
            log.warning("%s: no indices (a run without a value)", h)
    cfg = {"uncertainty": P.uncertainty, "params": P.params, "lift_law": P.lift_law, "coefficient_set": P.coefficient_set}
    _common.write_nc(out, snakemake.output[0], _common.provenance(snakemake, "Vertigo Sobol indices", "vertigo", cfg))


main(snakemake)  # noqa: F821
