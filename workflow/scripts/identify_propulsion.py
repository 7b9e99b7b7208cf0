"""identify_propulsion: k_N from the max elevon, eta from hover power -> results/vertigo/propulsion.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402

import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.claims.table import calibration_target  # noqa: E402
import numpy as np  # noqa: E402

from vtolstudy.vertigo.identify import fit_eta, fit_k_N, fit_motor_kv  # noqa: E402
from vtolstudy.vertigo.trim import solve_point, speed_grid, hover_guess  # noqa: E402
from vtolstudy.vertigo.params import MOTOR_KEYS, PROPELLER_KEYS, coefficients_from_aero, vertigo_params_from_config  # noqa: E402

DM_MAX, P_HOVER = "V001-DM-MAX", "V001-P-HOVER"


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    prop, trim = P.propulsion, P.trim
    try:
        claims = pd.read_csv(snakemake.input.claims)
        dm_target, dm_sigma = calibration_target(claims, DM_MAX)
        p_target, p_sigma = calibration_target(claims, P_HOVER)
        grid = speed_grid(trim["V_start"], trim["V_stop"], trim["V_step"])
        with xr.open_dataset(snakemake.input.aero, engine="netcdf4") as aero:
            coef = coefficients_from_aero(aero, P.coefficient_set)
        model = getattr(P, "model", None)
        p = vertigo_params_from_config(P.params, P.lift_law, prop["k_N"]["value"], 1.0, model, prop)
        kfit = fit_k_N(dm_target, dm_sigma, grid, p, coef, prop["k_N"]["bounds"], trim["tol"])
        log.info("k_N = %.4f +- %.4f (max elevon target %s +- %s deg)", kfit["value"], kfit["stderr"], dm_target, dm_sigma)
        p = vertigo_params_from_config(P.params, P.lift_law, kfit["value"], 1.0, model, prop)
        hover = solve_point(grid[0], hover_guess(grid[0], p, coef), p, coef, trim["tol"])
        if not hover.converged:
            _common.fail(f"identify_propulsion: the hover point V = {grid[0]} m/s did not converge ({hover.message})")
        efit = fit_eta(p_target, p_sigma, hover.z, grid[0], prop["eta"].get("bounds", (0.0, 1.0)))
        log.info("eta = %.4f +- %.4f (hover power target %s W)", efit["value"], efit["stderr"], p_target)
        mfit = None
        if p.power_model == "blade_element":
            mfit = fit_motor_kv(p_target, p_sigma, hover.z, grid[0], p, prop["motor"]["kv"]["bounds"])
            log.info("motor kv = %.3f +- %.3f rad/s/V (%.1f rpm/V); hover throttle %.3f, %.0f rpm, motor efficiency %.3f",
                     mfit["value"], mfit["stderr"], mfit["value"] * 60 / (2 * np.pi), mfit["throttle"], mfit["rpm"],
                     mfit["motor_efficiency"])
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
    if p.propeller is not None:  # the blade-element propeller the downstream stages rebuild
        ds["prop_diameter"] = ((), p.propeller.diameter, {"units": "m", "long_name": "propeller diameter"})
        for k in PROPELLER_KEYS:
            ds[f"prop_{k}"] = ((), float(getattr(p.propeller, k)), {
                "units": "rad-1" if k == "cl_alpha" else "1", "long_name": f"blade-element propeller {k} (config)"})
    if mfit is not None:
        units = {"voltage": "V", "kv": "rad s-1 V-1", "resistance": "ohm", "no_load_current": "A", "n_motors": "1"}
        for k in MOTOR_KEYS:
            val = mfit["value"] if k == "kv" else float(getattr(p.motor, k))
            ds[f"motor_{k}"] = ((), val, {"units": units[k], "long_name": f"DC motor {k}" + (
                " (identified)" if k == "kv" else " (config)")})
        ds["motor_kv"].attrs.update({"target_claim": P_HOVER, "stderr": mfit["stderr"], "cost": mfit["cost"]})
        ds["motor_kv_stderr"] = ((), mfit["stderr"], {"units": "rad s-1 V-1", "long_name": "standard error of kv from the target tolerance"})
        for k, u, ln in (("throttle", "1", "hover throttle"), ("rpm", "rpm", "hover rotor speed"),
                         ("shaft_power", "W", "hover shaft power"), ("motor_efficiency", "1", "hover motor efficiency")):
            ds[f"hover_{k}"] = ((), mfit[k], {"units": u, "long_name": ln + " (blade-element propeller, DC motor)"})
    ds.attrs["propeller_model"] = p.power_model
    law = p.np_law
    ds.attrs["normal_force_law"] = law
    ds.attrs["normal_force_formula"] = {
        "kN_momentum": "N_p = k_N * T/(2 w) * V sin(alpha)",
        "glauert": "N_p = k_N * T * (V sin(alpha)/w0) * ((V cos(alpha) + w)/w0) * (1 - v/(2 sqrt(v^2+4))), v = V/w0 "
                   "(Glauert, paper sec. 4.2, reduced; k_N = 0.365 (2/pi) C_T^2/eta_p)",
        "blade_element": "N_p = k_N * H, H the in-plane force of the fixed-pitch blade elements (issue 19)"}[law]
    ds.attrs["elevon_lift"] = int(p.elevon_lift)
    ds.attrs["power_law"] = ("P = T (V cos(alpha) + w) / eta" if p.power_model == "actuator_disk" else
                             "P = n U_m I: blade-element propeller torque at the trim thrust, DC motor at 11.1 V")
    cfg = {"params": P.params, "propulsion": prop, "model": getattr(P, "model", None), "lift_law": P.lift_law, "coefficient_set": P.coefficient_set, "trim": trim}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo propulsion parameters (identified)", "vertigo", cfg))


main(snakemake)  # noqa: F821
