"""simulate: nonlinear closed-loop transition of Vertigo -> results/vertigo/sim_transition.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import _vertigo  # noqa: E402
import numpy as np  # noqa: E402

from vtolstudy.vertigo.simulate import SimConfig, command_bounds, simulate_transition  # noqa: E402


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    P = snakemake.params
    s = P.simulate
    try:
        p, coef, dyn = _vertigo.load_model(snakemake.input, P)
        schedule = _vertigo.load_schedule(snakemake.input)
        dx_min, dx_max = command_bounds(p, dyn, s["thrust_min"]["value"], s["max_power"]["value"])
        cfg = SimConfig(
            V_start=s["V_start"], V_switch=s["V_switch"], ramp_duration=s["ramp_duration"], duration=s["duration"],
            shape=s["shape"], elevon_limit=np.radians(P.params["elevon_limit"]),
            handover=s.get("handover", {}).get("mode", "abrupt"),
            handover_window=s.get("handover", {}).get("window", {}).get("value", 0.0),
            dx_min=dx_min, dx_max=dx_max,
            actuator_tau=s["actuator_tau"]["value"], noise_std=dict(s["noise_std"]), noise_seed=s["noise_seed"],
            sample_time=s["sample_time"], method=s["method"], rtol=s["rtol"], atol=s["atol"], max_step=s["max_step"])
    except ValueError as exc:
        _common.fail(str(exc))
    log.info("command delta_x (%s) bounds %.2f..%.2f, elevon +-%.0f deg", dyn.thrust_input, cfg.dx_min, cfg.dx_max,
             np.degrees(cfg.elevon_limit))

    def progress(mode, sol):
        log.info("segment %d (%s): t = %.2f..%.2f s, %d steps, %s", mode, ("scheduled", "hover")[mode],
                 sol.t[0] if sol.t.size else float("nan"), sol.t[-1] if sol.t.size else float("nan"), sol.t.size, sol.message)

    try:
        ds = simulate_transition(p, coef, dyn, schedule, cfg, progress)
    except ValueError as exc:
        _common.fail(str(exc))
    log.info("hand-over %s: peak |q| after the switch %.1f deg/s, longest elevon saturation after it %.2f s, "
             "max alpha_w %.1f deg", cfg.handover, ds.attrs["switch_peak_q_deg_s"], ds.attrs["switch_elevon_saturation_s"],
             ds.attrs["alpha_w_max_deg"])
    if not ds.attrs["success"]:
        log.warning("the integration stopped early: %s", ds.attrs["solver_messages"])
    ds.attrs["command_max_from_power"] = cfg.dx_max
    cfgs = {"params": P.params, "lift_law": P.lift_law, "model": getattr(P, "model", None), "coefficient_set": P.coefficient_set, "simulate": s}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo closed-loop transition", "vertigo", cfgs))


main(snakemake)  # noqa: F821
