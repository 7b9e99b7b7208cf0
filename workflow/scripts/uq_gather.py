"""uq_gather: results/vertigo/uq/chunk_*.nc -> results/vertigo/uq/propagation.nc (dims sample, V).

Concatenates the chunks in sample order and adds the 2.5 / 50 / 97.5 % quantiles of every
claim over the samples that reproduce it (claim_q, with the count claim_n)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

QUANTILES = (0.025, 0.5, 0.975)


def main(snakemake):
    log = _common.setup_log(snakemake)
    parts = []
    for p in snakemake.input.chunks:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            parts.append(ds.load())
    ds = xr.concat(parts, dim="sample", data_vars="minimal", coords="minimal", compat="override",
                   combine_attrs="drop_conflicts").sortby("sample")
    n = int(parts[0].attrs["n_samples"])
    if not np.array_equal(ds["sample"].values, np.arange(n)):
        _common.fail(f"uq_gather: the chunks cover samples {ds['sample'].values.min()}..{ds['sample'].values.max()} "
                     f"({ds.sizes['sample']}), not 0..{n - 1}; rerun the uq_chunk rules")
    vals = ds["claim_value"].values
    with np.errstate(all="ignore"):
        q = np.nanquantile(vals, QUANTILES, axis=0).T if vals.size else np.full((0, 3), np.nan)
    ds["claim_q"] = (("claim", "quantile"), q, {"units_variable": "claim_unit",
                                                 "long_name": "quantiles of the claim over the samples"})
    ds["claim_n"] = ("claim", np.isfinite(vals).sum(axis=0), {"units": "1", "long_name": "samples that reproduce the claim"})
    ds = ds.assign_coords(quantile=("quantile", list(QUANTILES), {"units": "1", "long_name": "probability"}))
    for k in ("chunk",):
        ds.attrs.pop(k, None)
    conv = ds["converged"].values
    log.info("gathered %d chunks: %d samples, %d of %d trim points converged", len(parts), n, int(conv.sum()), conv.size)
    _common.write_nc(ds, snakemake.output[0], _common.provenance(
        snakemake, "Vertigo uncertainty propagation", "vertigo", {"chunks": len(parts), "n_samples": n}))


main(snakemake)  # noqa: F821
