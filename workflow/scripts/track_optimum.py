"""track_optimum: the optimised transitions tracked by the gain-scheduled LQR on the nonlinear model
-> results/vertigo/sim_optimal.nc (over solution, time), with the linear ramp's figures beside them."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _vertigo  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.extract.base import HOVER_SPEED  # noqa: E402
from vtolstudy.vertigo.optimise import reference  # noqa: E402
from vtolstudy.vertigo.simulate import SimConfig, command_bounds  # noqa: E402
from vtolstudy.vertigo.track import FIGURES, figures, track  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    s = P.simulate
    try:
        p, coef, dyn = _vertigo.load_model(snakemake.input, P)
        schedule = _vertigo.load_schedule(snakemake.input)
        dx_min, dx_max = command_bounds(p, dyn, s["thrust_min"]["value"], s["max_power"]["value"])
        cfg = SimConfig(V_start=s["V_start"], V_switch=s["V_switch"], ramp_duration=s["ramp_duration"],
                        duration=s["duration"], elevon_limit=np.radians(P.params["elevon_limit"]), dx_min=dx_min,
                        dx_max=dx_max, actuator_tau=s["actuator_tau"]["value"], sample_time=s["sample_time"],
                        method=s["method"], rtol=s["rtol"], atol=s["atol"], max_step=s["max_step"])
    except ValueError as exc:
        _common.fail(str(exc))
    with xr.open_dataset(snakemake.input.optimal, engine="netcdf4") as opt, \
            xr.open_dataset(snakemake.input.ramp, engine="netcdf4") as ramp:
        opt, ramp = opt.load(), ramp.load()
    sims, figs = [], {}
    for name in [str(n) for n in opt["solution"].values]:
        try:
            ds = track(p, coef, dyn, schedule, reference(opt, name, dyn.thrust_input), cfg)
        except ValueError as exc:
            _common.fail(f"solution {name}: {exc}")
        figs[name] = figures(ds, p, coef, dyn, HOVER_SPEED)
        log.info("%s tracked (%s): %s", name, "ok" if ds.attrs["success"] else "integration failed", figs[name])
        sims.append(ds.expand_dims(solution=[name]).assign(
            success=("solution", [int(ds.attrs["success"])], {"units": "1", "long_name": "integration succeeded"})))
    figs["linear_ramp"] = figures(ramp, p, coef, dyn, HOVER_SPEED)
    log.info("linear ramp: %s", figs["linear_ramp"])
    out = xr.concat(sims, dim="solution", combine_attrs="drop_conflicts")
    for k in ("switch_time", "success", "solver_messages", "switch_peak_q_deg_s", "switch_elevon_saturation_s",
              "elevon_saturation_longest_s", "elevon_saturation_s", "alpha_w_max_deg"):
        out.attrs.pop(k, None)
    cases = list(figs)
    out = out.assign_coords(case=("case", cases, {"long_name": "tracked solution, or the linear ramp of sim_transition.nc"}))
    for k, u in FIGURES.items():
        out[f"fig_{k}"] = ("case", np.array([figs[c][k] for c in cases], dtype=float), {"units": u, "long_name": k.replace("_", " ")})
    out["solution"].attrs["long_name"] = "optimisation case tracked"
    out.attrs["hover_speed"] = HOVER_SPEED
    cfgs = {"params": P.params, "lift_law": P.lift_law, "model": P.model, "coefficient_set": P.coefficient_set, "simulate": s}
    _common.write_nc(out, snakemake.output[0], _common.provenance(snakemake, "Vertigo optimised transitions tracked", "vertigo", cfgs))


main(snakemake)  # noqa: F821
