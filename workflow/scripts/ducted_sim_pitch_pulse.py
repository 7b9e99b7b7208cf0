"""sim_pitch_pulse: closed-loop (LQR) and open-loop response of the hover linear model to a
2 deg pitch disturbance (the paper's tethered hover test) -> results/ducted/sim_pitch_pulse.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.linear.schedule import GainSchedule  # noqa: E402
from vtolstudy.ducted.pitch_pulse import pitch_pulse_response  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    sim = snakemake.params.sim
    with xr.open_dataset(snakemake.input.linear, engine="netcdf4") as lin, \
            xr.open_dataset(snakemake.input.lqr, engine="netcdf4") as lqr:
        lin, lqr = lin.load(), lqr.load()
    th = float(sim["theta_trim"])
    grid = lin["theta"].values
    i = np.nonzero(np.isclose(grid, th, atol=1e-9))[0]
    if i.size == 0:
        _common.fail(f"ducted.sim.theta_trim = {th} deg is not a point of the hover sweep "
                     f"({grid[0]:g}..{grid[-1]:g} deg by ducted.hover.theta_step)")
    if not bool(lin["valid"].values[i[0]]):
        _common.fail(f"ducted.sim.theta_trim = {th} deg: the hover balance did not converge there")
    states = [str(s) for s in lin["state"].values]
    inputs = [str(s) for s in lin["input"].values]
    try:
        sched = GainSchedule.from_dataset(lqr)
        if tuple(sched.state_names) != tuple(states) or tuple(sched.input_names) != tuple(inputs):
            _common.fail(f"{snakemake.input.lqr} states/inputs {sched.state_names}/{sched.input_names} differ "
                         f"from {snakemake.input.linear} {states}/{inputs}")
        K = sched.gain(th)
        A = lin["A"].sel(theta=grid[i[0]]).transpose("state", "state_in").values
        B = lin["B"].sel(theta=grid[i[0]]).transpose("state", "input").values
        ds = pitch_pulse_response(A, B, K, states, inputs, sim["pulse_deg"]["value"], sim["duration"], sim["dt"],
                                  sim["method"], sim["rtol"], sim["atol"])
    except ValueError as exc:
        _common.fail(f"sim_pitch_pulse: {exc}")
    ds = ds.assign_coords(input_unit=xr.Variable(("input",), lin["input_unit"].values, {"long_name": "unit of each control input"}))
    ds["K"] = xr.Variable(("input", "state"), K, {"units": "input unit per state unit", "long_name": "LQR gain used (GainSchedule at theta_trim)"})
    ds = ds.assign_coords(state=xr.Variable(("state",), np.array(states), {"long_name": "state (column of K)"}))
    ds.attrs.update({"theta_trim_deg": th})
    for case in ("free", "tethered"):
        for loop in ("open", "closed"):
            x = ds["theta"].sel(case=case, loop=loop).values
            log.info("%s %s loop: theta(end) = %.4g deg, max |theta| = %.4g deg", case, loop, x[-1], np.max(np.abs(x)))
    log.info("max |solve_ivp - expm| = %.3g", ds.attrs["max_error_vs_expm"])
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Ducted-fan hover pitch-pulse response", "ducted", sim))


main(snakemake)  # noqa: F821
