"""identify_propulsion: k_N from the max elevon, eta from hover power -> results/vertigo/propulsion.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402

import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.claims.table import calibration_target  # noqa: E402
from vtolstudy.vertigo.identify import fit_eta, fit_k_N  # noqa: E402
from vtolstudy.vertigo.trim import solve_point, speed_grid, hover_guess  # noqa: E402
from vtolstudy.vertigo.params import coefficients_from_aero, vertigo_params  # noqa: E402

DM_MAX, P_HOVER = "V001-DM-MAX", "V001-P-HOVER"


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    prop, trim = P.propulsion, P.trim
    try:
        claims = pd.read_csv(snakemake.input.claims)
        dm_target, dm_sigma = calibration_target(claims, DM_MAX)
        p_target, p_sigma = calibration_target(claims, P_HOVER)
        grid = speed_grid(trim["V_start"], trim["V_stop"], trim["V_step"])
        with xr.open_dataset(snakemake.input.aero, engine="netcdf4") as aero:
            coef = coefficients_from_aero(aero, P.coefficient_set)
        p = vertigo_params(P.params, P.lift_law, prop["k_N"]["value"], 1.0, getattr(P, "model", None))
        kfit = fit_k_N(dm_target, dm_sigma, grid, p, coef, prop["k_N"]["bounds"], trim["tol"])
        log.info("k_N = %.4f +- %.4f (max elevon target %s +- %s deg)", kfit["value"], kfit["stderr"], dm_target, dm_sigma)
        p = vertigo_params(P.params, P.lift_law, kfit["value"], 1.0, getattr(P, "model", None))
        hover = solve_point(grid[0], hover_guess(grid[0], p, coef), p, coef, trim["tol"])
        if not hover.converged:
            _common.fail(f"identify_propulsion: the hover point V = {grid[0]} m/s did not converge ({hover.message})")
        efit = fit_eta(p_target, p_sigma, hover.z, grid[0])
        log.info("eta = %.4f +- %.4f (hover power target %s W)", efit["value"], efit["stderr"], p_target)
    except ValueError as exc:
        _common.fail(str(exc))
    ds = xr.Dataset({
        "k_N": ((), kfit["value"], {"units": "1", "long_name": "propeller normal-force coefficient (identified)",
                                    "target_claim": DM_MAX, "stderr": kfit["stderr"], "cost": kfit["cost"],
                                    "residual_deg": kfit["residual"]}),
        "k_N_stderr": ((), kfit["stderr"], {"units": "1", "long_name": "standard error of k_N from the target tolerance"}),
        "eta": ((), efit["value"], {"units": "1", "long_name": "electrical-to-ideal-induced power efficiency (identified)",
                                   "target_claim": P_HOVER, "stderr": efit["stderr"], "cost": efit["cost"]}),
        "eta_stderr": ((), efit["stderr"], {"units": "1", "long_name": "standard error of eta from the target tolerance"}),
        "hover_ideal_power": ((), efit["ideal_power"], {"units": "W", "long_name": "ideal actuator-disk power at the first sweep point"}),
    })
    law = p.np_law
    ds.attrs["normal_force_law"] = law
    ds.attrs["normal_force_formula"] = {
        "kN_momentum": "N_p = k_N * T/(2 w) * V sin(alpha)",
        "glauert": "N_p = k_N * T * (V sin(alpha)/w0) * ((V cos(alpha) + w)/w0) * (1 - v/(2 sqrt(v^2+4))), v = V/w0 "
                   "(Glauert, paper sec. 4.2, reduced; k_N = 0.365 (2/pi) C_T^2/eta_p)"}[law]
    ds.attrs["elevon_lift"] = int(p.elevon_lift)
    ds.attrs["power_law"] = "P = T (V cos(alpha) + w) / eta"
    cfg = {"params": P.params, "propulsion": prop, "model": getattr(P, "model", None), "lift_law": P.lift_law, "coefficient_set": P.coefficient_set, "trim": trim}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo propulsion parameters (identified)", "vertigo", cfg))


main(snakemake)  # noqa: F821
