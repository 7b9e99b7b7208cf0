"""robustness: margins of the Vertigo gain schedule, stability over the uncertainty samples and the
parametric (real mu) margin -> results/vertigo/robustness.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _uq  # noqa: E402
import _vertigo  # noqa: E402
from types import SimpleNamespace  # noqa: E402

import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.robustness import evaluation_grid, physical_ranges, robustness, sample_matrices  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    r = P.robustness
    try:
        p, coef, dyn = _vertigo.load_model(snakemake.input, P)
        schedule = _vertigo.load_schedule(snakemake.input)
        uq = SimpleNamespace(params=P.uq_params, uncertainty=P.uncertainty, trim=P.trim, lqr=P.lqr,
                             coefficient_set=P.coefficient_set, model=P.model)  # the uq rules' slices
        _, nominal, _, _, _, opts = _uq.load(snakemake.input, uq)
    except ValueError as exc:
        _common.fail(str(exc))
    with xr.open_dataset(snakemake.input.identified, engine="netcdf4") as idf, \
            xr.open_dataset(snakemake.input.propulsion, engine="netcdf4") as prop:
        k = float(r["sigma_multiple"]["value"])
        ranges = {"Iy": k * float(idf["Iy_stderr"]), "Cm_q": k * float(idf["Cm_q_stderr"]),
                  "k_N": k * float(prop["k_N_stderr"]), "x_prop": float(r["x_prop_range"]["value"]),
                  "airspeed": float(r["airspeed_range"]["value"])}
    bad = [n for n, v in ranges.items() if not (np.isfinite(v) and v > 0)]
    if bad:
        _common.fail(f"vertigo.robustness: the ranges of {bad} are not finite and > 0 (stderr missing or zero in the artifacts?)")
    log.info("parameter half-ranges (delta = 1): %s", ranges)
    omega = np.logspace(np.log10(r["omega"]["min"]), np.log10(r["omega"]["max"]), int(r["omega"]["points"]))
    with xr.open_dataset(snakemake.input.linear, engine="netcdf4") as lin, \
            xr.open_dataset(snakemake.input.propagation, engine="netcdf4") as pg:
        lin, pg = lin.load(), pg.load()
    # issue 29: the physical range of every parameter (propagation; identification's model-form range)
    with xr.open_dataset(snakemake.input.identified, engine="netcdf4") as idf:
        physical, phys_src = physical_ranges(pg, idf.load(), ranges["airspeed"],
                                             {"Iy": dyn.Iy, "Cm_q": dyn.Cm_q, "k_N": p.k_N, "x_prop": p.x_prop})
    log.info("physical ranges: %s (%s)", physical, phys_src)
    V_eval, design = evaluation_grid(schedule.grid, int(r["every"]))
    try:
        samples = sample_matrices(pg, nominal, P.lift_law, opts["model"], opts["thrust_input"], V_eval[design],
                                  int(r["max_samples"]), opts["propulsion"])
    except ValueError as exc:
        _common.fail(str(exc))
    ds = robustness(p, coef, dyn, lin, schedule, ranges, omega, every=int(r["every"]), samples=samples,
                    n_random=int(r["search_directions"]), seed=int(r["seed"]),
                    omega_mu=np.logspace(np.log10(r["omega"]["min"]), np.log10(r["omega"]["max"]), int(r["mu_points"])),
                    physical=physical)
    ds.attrs["physical_sources"] = "; ".join(f"{k}: {v}" for k, v in phys_src.items())
    i = int(np.nanargmin(ds["k_search"].values))
    log.info("smallest destabilising perturbation found ||delta||_inf = %.3g at V = %.3g m/s (mu in [%.3g, %.3g]); "
             "nonlinear re-check max Re %.3g (%s); inside the physical box: %.3g",
             ds["k_search"].values[i], ds["V"].values[i], ds["mu_lower"].values[i], ds["mu_upper"].values[i],
             ds["nl_max_real"].values[i], ds["crossing_mode"].values[i], np.nanmin(ds["k_search_physical"].values))
    cfgs = {"params": P.params, "lift_law": P.lift_law, "model": P.model, "coefficient_set": P.coefficient_set,
            "robustness": r}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo gain-schedule robustness", "vertigo", cfgs))


main(snakemake)  # noqa: F821
