"""Shared loading for the uncertainty rules: the declared inputs and the model's nominal values (I/O only)."""
import pandas as pd
import xarray as xr

from vtolstudy.claims.table import fit_target
from vtolstudy.linear.lqr import weights_from_spec
from vtolstudy.vertigo.dynamics import INPUTS, STATES
from vtolstudy.vertigo.params import propulsion_fields_from_artifact
from vtolstudy.vertigo.recalibrate import SOLVES, FitSettings
from vtolstudy.vertigo.trim import speed_grid
from vtolstudy.vertigo.uncertainty import build_groups, model_form_ranges, model_inputs


def load(inp, P):
    """(groups, nominal, V_grid, Q, R, options) from aero.nc, propulsion.nc, identified.nc, the claims table
    and the params slices; options = {model, thrust_input} for vtolstudy.vertigo.propagate.propagate.
    Raises ValueError with a one-line message on bad input."""
    with xr.open_dataset(inp.aero, engine="netcdf4") as aero, \
            xr.open_dataset(inp.propulsion, engine="netcdf4") as prop, \
            xr.open_dataset(inp.identified, engine="netcdf4") as idf:
        thrust_input = idf.attrs.get("thrust_input", "thrust")
        nominal, printed, blocks = model_inputs(P.params, aero.load(), prop.load(), idf.load(), P.coefficient_set)
        propulsion = propulsion_fields_from_artifact(prop)   # the propeller model (issue 29: blade elements)
        ranges = model_form_ranges(idf)  # issue 28: Iy, Cm_q over the identification's model-form range
    groups = build_groups(P.uncertainty["inputs"], nominal, printed, blocks, targets(inp), model_form=ranges)
    grid = speed_grid(P.trim["V_start"], P.trim["V_stop"], P.trim["V_step"])
    Q, R = weights_from_spec(P.lqr, STATES, INPUTS, where="vertigo.lqr")
    return groups, nominal, grid, Q, R, {"model": getattr(P, "model", None), "thrust_input": thrust_input,
                                         "propulsion": propulsion}


def tunnel_spec(P, grid):
    """The propagation's wind-tunnel sweep (issue 29 item 3): {"V": the trim grid continued by its own step
    to the power-limit search's end, "delta_m": the tunnel's fixed elevon (rad)}; None without a
    ``tunnel`` slice in the rule's params."""
    import numpy as np
    from vtolstudy.vertigo.powerlimit import V_MAX_SEARCH

    t = getattr(P, "tunnel", None)
    if t is None:
        return None
    step = float(P.trim["V_step"])
    beyond = np.arange(grid[-1] + step, V_MAX_SEARCH + 1e-9, step)
    return {"V": np.round(np.concatenate([grid, beyond]), 9), "delta_m": float(np.radians(t["delta_m"]["value"]))}


def targets(inp):
    """{claim id: (value, tolerance)} of the calibration claims the re-solved parameters are fitted to."""
    claims = pd.read_csv(inp.claims)
    return {cid: fit_target(claims, cid) for ids in SOLVES.values() for cid in ids}


def settings(P):
    """The re-solve settings (vtolstudy.vertigo.recalibrate.FitSettings) from the calibration rules' config."""
    d = P.dynamics
    kv = (P.propulsion.get("motor") or {}).get("kv") or {}
    return FitSettings(chord_bounds=tuple(P.chord["bounds"]), k_N_bounds=tuple(P.propulsion["k_N"]["bounds"]),
                       kv_bounds=tuple(kv.get("bounds", (10.0, 200.0))),
                       Iy_bounds=tuple(d["Iy"]["bounds"]), Cm_q_bounds=tuple(d["Cm_q"]["bounds"]),
                       fit_speed=float(d["fit_speed"]))


def recalibrated(inp, P, values, nominal, grid, opts):
    """(parameters, record, sweep) of vtolstudy.vertigo.recalibrate.recalibrate for drawn ``values``;
    the dynamic fit starts at the nominal identification."""
    from vtolstudy.vertigo.recalibrate import recalibrate
    return recalibrate(values, nominal, grid, targets(inp), settings(P), P.lift_law, P.trim["tol"],
                       model=opts["model"], thrust_input=opts["thrust_input"], dyn_start=(nominal["Iy"], nominal["Cm_q"]),
                       propulsion=opts["propulsion"])


def add_record(ds, rec, values, calibration, claims):
    """Add the re-solve record to a propagation dataset (in place): target_drawn (sample, target),
    solved / refit_converged / refit_residual (sample, solved_parameter), chi2 of the dynamic fit,
    and calibration_value (sample, target): the model value of each calibration claim in the sample."""
    import numpy as np
    n = ds.sizes["sample"]
    drawn = np.stack([np.broadcast_to(np.asarray(values[c], float), (n,)) if c in values else np.full(n, np.nan)
                      for c in calibration], axis=1)
    ds["target_drawn"] = (("sample", "target"), drawn, {
        "units": "claim unit", "long_name": "calibration target drawn in the sample (NaN: held at its published value)"})
    names = list(rec["solved"])
    ds["solved"] = (("sample", "solved_parameter"), rec["value"], {
        "units": "SI", "long_name": "calibrated parameter re-solved in the sample from its targets"})
    ds["refit_converged"] = (("sample", "solved_parameter"), rec["converged"].astype("int8"), {
        "units": "1", "long_name": "the re-solve converged (1) or failed (0: the parameter is held at nominal and flagged)"})
    ds["refit_residual"] = (("sample", "solved_parameter"), rec["residual"], {
        "units": "; ".join(f"{k}: {u}" for k, u in zip(names, rec["residual_units"])),
        "long_name": "re-fit residual of the parameter's calibration in the sample"})
    ds["dynamics_chi2"] = ("sample", rec["chi2_dynamics"], {
        "units": "1", "long_name": "chi-square of the 13 m/s eigenvalue re-fit (4 informative residuals, 2 parameters)"})
    ds["dynamics_at_bound"] = ("sample", rec["at_bound"].astype("int8"), {
        "units": "1", "long_name": "the eigenvalue re-fit ends on a bound (Cm_q = 0: re-solved with the bound active)"})
    cv = ds["claim_value"].values
    cols = []
    for c in calibration:
        if c == "V001-CM-ZERO":
            cols.append(rec["cm_zero"])
        else:
            cols.append(cv[:, list(claims).index(c)])
    ds["calibration_value"] = (("sample", "target"), np.stack(cols, axis=1), {
        "units": "claim unit", "long_name": "model value of the calibration claim in the sample"})
    ds.coords["target"] = ("target", list(calibration))
    ds.coords["solved_parameter"] = ("solved_parameter", names)
