"""uq_gather: results/vertigo/uq/chunk_*.nc -> results/vertigo/uq/propagation.nc (dims sample, V).

Concatenates the chunks in sample order and adds the 2.5 / 50 / 97.5 % quantiles of every
claim over the samples that reproduce it (claim_q, with the count claim_n), and the calibration
check (issue 18): the 95 % band of every calibration target must lie inside its tolerance; a target
the nominal calibration does not meet (the 13 m/s eigenvalues: chi2_red >> 1) is a model-form
misfit, reported and not checked. A failed check stops the rule with one line per target."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import _uq  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.identify import EIG13_TARGETS  # noqa: E402
from vtolstudy.vertigo.recalibrate import calibration_check, check_failures  # noqa: E402

QUANTILES = (0.025, 0.5, 0.975)


def in_process(snakemake, log):
    """The single chunk, computed in this job and read back from a scratch netCDF file written as the
    chunk job writes it (so the gathered artifact is the one the scatter gives, to the bit)."""
    import tempfile

    import uq_chunk

    ds, cfg = uq_chunk.compute(snakemake.input, snakemake.params, 0, log)
    with tempfile.TemporaryDirectory(prefix="vtolstudy_uq_") as d:
        path = Path(d) / "chunk_0.nc"
        _common.write_nc(ds, path, _common.provenance(snakemake, "Vertigo uncertainty propagation, chunk 0",
                                                      "vertigo", cfg))
        with xr.open_dataset(path, engine="netcdf4") as part:
            return part.load()


def main(snakemake):
    log = _common.setup_log(snakemake)
    parts = []
    for p in snakemake.input.chunks:
        with xr.open_dataset(p, engine="netcdf4") as ds:
            parts.append(ds.load())
    if not parts:  # vertigo.uncertainty.chunks = 1: the one chunk computed here, no scatter job (issue 27)
        parts.append(in_process(snakemake, log))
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
    # the calibration check: misfit = the nominal identification misses the target by more than its tolerance
    targets = _uq.targets(snakemake.input)
    with xr.open_dataset(snakemake.input.identified, engine="netcdf4") as idf:
        r = idf["residuals"].values
    eig_ids = [c for _, re_id, im_id in EIG13_TARGETS for c in (re_id, im_id) if c]
    misfit = {c: bool(abs(x) > 1.0) for c, x in zip(eig_ids, r)}
    cal = [str(t) for t in ds["target"].values]
    rows = calibration_check(ds["calibration_value"].values, cal, targets, misfit)
    ds["calibration_band"] = (("target", "bound"), np.array([[x["q_lo"], x["q_hi"]] for x in rows]), {
        "units": "claim unit", "long_name": "2.5 and 97.5 % quantiles of the calibration claim over the samples"})
    ds["calibration_tolerance"] = ("target", np.array([x["tolerance"] for x in rows]), {
        "units": "claim unit", "long_name": "the calibration claim's tolerance (claims table)"})
    ds["calibration_published"] = ("target", np.array([x["published"] for x in rows]), {
        "units": "claim unit", "long_name": "the calibration claim's published value"})
    ds["calibration_status"] = ("target", np.array([x["status"] for x in rows], dtype=object), {
        "long_name": "inside: band within the tolerance; misfit: the nominal calibration misses the target "
                     "(model-form error, not checked); OUTSIDE: the check fails"})
    ds = ds.assign_coords(bound=("bound", ["q025", "q975"]))
    for x in rows:
        log.info("calibration target %s: 95 %% band %.6g..%.6g, tolerance %g +- %g: %s", x["claim_id"], x["q_lo"],
                 x["q_hi"], x["published"], x["tolerance"], x["status"])
    bad = check_failures(rows)
    if bad:
        _common.fail("uq_gather: the propagation undoes a calibration: " + "; ".join(bad))
    conv = ds["converged"].values
    log.info("gathered %d chunks: %d samples, %d of %d trim points converged", len(parts), n, int(conv.sum()), conv.size)
    _common.write_nc(ds, snakemake.output[0], _common.provenance(
        snakemake, "Vertigo uncertainty propagation", "vertigo", {"chunks": len(parts), "n_samples": n}))


main(snakemake)  # noqa: F821
