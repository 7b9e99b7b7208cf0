"""uq_chunk: propagate one chunk of the uncertainty samples -> results/vertigo/uq/chunk_{i}.nc.

Every chunk draws the same n_samples from the seed and keeps its own contiguous slice, so the
gathered result does not depend on the chunk count. Per sample: the drawn calibration targets and
assumed/printed inputs, the calibrated parameters re-solved from them (vtolstudy.vertigo.recalibrate),
then the propagation on the re-solve's own trim sweep."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _uq  # noqa: E402
import numpy as np  # noqa: E402

from vtolstudy.vertigo.extract import EXTRACTORS  # noqa: E402
from vtolstudy.vertigo.propagate import propagate  # noqa: E402
from vtolstudy.vertigo.uncertainty import chunk_slices, draw  # noqa: E402
from vtolstudy.vertigo.uq_claims import CLAIM_UNITS, CLAIMS, sample_claims  # noqa: E402

CALIBRATION = ("V001-CM-ZERO", "V001-DM-MAX", "V001-P-HOVER", "V001-EIG13-1", "V001-EIG13-2", "V001-EIG13-3RE",
               "V001-EIG13-3IM")


def main(snakemake):
    log = _common.setup_log(snakemake)
    i = int(snakemake.wildcards.i)
    ds, cfg = compute(snakemake.input, snakemake.params, i, log)
    _common.write_nc(ds, snakemake.output[0], _common.provenance(
        snakemake, f"Vertigo uncertainty propagation, chunk {i}", "vertigo", cfg))


def compute(inp, P, i, log):
    """(chunk dataset, its config slice) of chunk ``i``: also called in-process by uq_gather when
    vertigo.uncertainty.chunks is 1 (issue 27: one job, no scatter)."""
    U = P.uncertainty
    try:
        groups, nominal, grid, Q, R, opts = _uq.load(inp, P)
        sl = chunk_slices(U["n_samples"], U["chunks"])
        if i >= len(sl):
            raise ValueError(f"chunk {i} does not exist: vertigo.uncertainty.chunks = {U['chunks']}")
        values = {k: v[sl[i]] for k, v in draw(groups, U["n_samples"], U["seed"], U["method"]).items()}
    except ValueError as exc:
        _common.fail(str(exc))
    try:
        params, rec, sweep = _uq.recalibrated(inp, P, values, nominal, grid, opts)
    except ValueError as exc:
        _common.fail(str(exc))
    ds = propagate(params, nominal, grid, Q, R, P.lift_law, P.trim["tol"], sweep=sweep, **opts,
                   tunnel=_uq.tunnel_spec(P, grid))
    ds = ds.assign_coords(sample=("sample", np.arange(sl[i].start, sl[i].stop),
                                  {"units": "1", "long_name": "sample index (global)"}))
    ds["claim_value"] = (("sample", "claim"), sample_claims(ds, EXTRACTORS), {
        "units_variable": "claim_unit", "long_name": "reproduced value of the claim in the sample (claim's extractor)"})
    ds = ds.assign_coords(claim=("claim", list(CLAIMS)),
                          claim_unit=("claim", [CLAIM_UNITS[c] for c in CLAIMS], {"long_name": "unit of the claim"}))
    _uq.add_record(ds, rec, values, CALIBRATION, CLAIMS)
    nconv = rec["converged"].all(axis=1)
    log.info("chunk %d: re-solved %s; %d of %d samples re-fitted (all converged), dynamic fit on a bound in %d",
             i, ", ".join(rec["solved"]) or "nothing", int(nconv.sum()), nconv.size, int(rec["at_bound"].sum()))
    conv = ds["converged"].values
    log.info("chunk %d: samples %d-%d, %d of %d trim points converged, LQR solved at %d", i, sl[i].start,
             sl[i].stop - 1, int(conv.sum()), conv.size, int(ds["lqr_ok"].values.sum()))
    ds.attrs.update({"chunk": i, "chunks": U["chunks"], "n_samples": U["n_samples"], "seed": U["seed"],
                     "method": U["method"], "factors": ",".join(g.label for g in groups)})
    cfg = {"uncertainty": U, "params": P.params, "lift_law": P.lift_law, "coefficient_set": P.coefficient_set,
           "trim": P.trim, "lqr": P.lqr, "model": getattr(P, "model", None)}
    return ds, cfg


if "snakemake" in globals():
    main(snakemake)  # noqa: F821
