"""trim_hover: identify mass and arm ratio from the nominal hover, then the hover balance over
pitch -> results/ducted/trim_hover.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.claims.table import calibration_target  # noqa: E402
from vtolstudy.ducted.hover import identify_mass_ratio, pitch_grid, solve_hover_sweep  # noqa: E402

TARGETS = {"T_fan": "D000-HOV-TFAN", "T_duct": "D000-HOV-TDUCT", "theta_duct": "D000-HOV-THDUCT"}


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    g = P.params["g"]
    hv = P.hover
    try:
        claims = pd.read_csv(snakemake.input.claims)
        tg = {k: calibration_target(claims, cid) for k, cid in TARGETS.items()}
        m0, k0 = hv["mass"]["value"], hv["arm_ratio"]["value"]
        fit = identify_mass_ratio(tg["T_fan"], tg["T_duct"], tg["theta_duct"], g, hv["calibration_theta"],
                                  x0=(m0, k0), bounds=(tuple(hv["mass"]["bounds"]), tuple(hv["arm_ratio"]["bounds"])))
        if not fit["success"]:
            _common.fail(f"trim_hover: the mass / arm-ratio fit did not converge ({fit['message']}); "
                         f"check ducted.hover.mass and arm_ratio bounds")
        grid = pitch_grid(hv["theta_start"], hv["theta_stop"], hv["theta_step"])
        ds = solve_hover_sweep(grid, fit["mass"], fit["ratio"], g,
                               (hv["theta_duct_min"]["value"], hv["theta_duct_max"]["value"]), hv["tol"])
    except ValueError as exc:
        _common.fail(f"trim_hover: {exc}")
    bad = ds["theta"].values[~ds["converged"].values]
    if bad.size:
        log.warning("unconverged hover points (kept, flagged): %s", bad.tolist())
    sc = lambda v, u, ln: xr.Variable((), v, {"units": u, "long_name": ln})
    ds["mass"] = sc(fit["mass"], "kg", "vehicle mass identified from the nominal hover")
    ds["mass_stderr"] = sc(fit["mass_stderr"], "kg", "standard error of the identified mass")
    ds["arm_ratio"] = sc(fit["ratio"], "1", "identified ratio of moment arms l_fan/l_duct")
    ds["arm_ratio_stderr"] = sc(fit["ratio_stderr"], "1", "standard error of the identified arm ratio")
    ds["fit_residual"] = xr.Variable(("equation",), fit["residuals"], {"units": "N", "long_name": "hover-balance residuals at the calibration targets"})
    ds["fit_whitened_residual"] = xr.Variable(("equation",), fit["whitened"], {"units": "1", "long_name": "residuals whitened by their propagated covariance"})
    ds = ds.assign_coords(equation=xr.Variable(("equation",), np.array(["x_force", "z_force", "pitch_moment"]), {"long_name": "hover-balance equation"}))
    ds.attrs.update({
        "fit_cost": fit["cost"], "fit_corr_mass_ratio": fit["corr"], "fit_jac_rank": fit["jac_rank"],
        "fit_method": "scipy.optimize.least_squares (trf) on the three hover equations whitened by the covariance "
                      "propagated from the printed precision (half-unit/sqrt(3)); x-force equation is 0 = 0 at theta = 0",
        "calibration_claims": ", ".join(f"{k}={v}" for k, v in TARGETS.items()),
        "calibration_theta_deg": hv["calibration_theta"], "g": g,
    })
    log.info("identified m = %.5f +- %.5f kg, l_fan/l_duct = %.5f +- %.5f (cost %.3g); %d/%d points converged",
             fit["mass"], fit["mass_stderr"], fit["ratio"], fit["ratio_stderr"], fit["cost"],
             int(ds["converged"].sum()), ds.sizes["theta"])
    cfg = {"params": P.params, "hover": hv}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Ducted-fan hover balance over pitch", "ducted", cfg))


main(snakemake)  # noqa: F821
