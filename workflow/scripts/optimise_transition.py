"""optimise_transition: optimised transition trajectories of Vertigo -> results/vertigo/optimal.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _vertigo  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.vertigo.optimise import OptimiseConfig, optimise  # noqa: E402


def config_of(o, s, params) -> OptimiseConfig:
    """OptimiseConfig from the vertigo.optimise and vertigo.simulate slices (ValueError on bad input)."""
    v = lambda x: x["value"] if isinstance(x, dict) else x  # noqa: E731
    return OptimiseConfig(
        N=int(o["mesh_intervals"]), mesh_tol=float(o["mesh_tol"]), max_rounds=int(o["max_rounds"]),
        alpha_w_max=np.radians(v(o["stall_angle"]) - v(o["stall_margin"])), elevon_limit=np.radians(params["elevon_limit"]),
        thrust_min=v(s["thrust_min"]), max_power=v(s["max_power"]),
        theta_min=np.radians(v(o["theta_min"])), theta_max=np.radians(v(o["theta_max"])), q_max=np.radians(v(o["q_max"])),
        tf_min=float(o["tf_min"]), tf_max=float(o["tf_max"]), tf_guess=float(o["tf_guess"]),
        t_ref=float(o["scales"]["time"]), h_ref=float(o["scales"]["altitude"]), a_ref=float(o["scales"]["acceleration"]),
        reg=v(o["regularisation"]), pareto_weights=tuple(float(w) for w in o["pareto_weights"]),
        acceleration_tf=v(o["acceleration_tf"]), V_start=float(s["V_start"]), max_iter=int(o["max_iter"]))


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    try:
        cfg = config_of(P.optimise, P.simulate, P.params)
        p, coef, dyn = _vertigo.load_model(snakemake.input, P)
    except (ValueError, KeyError) as exc:
        _common.fail(f"vertigo.optimise: {exc}")
    with xr.open_dataset(snakemake.input.trim, engine="netcdf4") as trim:
        trim = trim.load()

    def progress(name, s):
        log.info("%s: %s after %d iterations, t_f = %.3f s, objective %.5g, constraint violation %.2e, "
                 "max mesh error %.3g", name, s.status, s.iterations, s.tf, s.objective, s.constraint_violation,
                 s.max_mesh_error)

    try:
        ds = optimise(p, coef, dyn, trim, cfg, progress)
    except ValueError as exc:
        _common.fail(str(exc))
    if not ds.attrs["all_success"]:
        log.warning("not every optimisation succeeded: %s", dict(zip(ds["solution"].values, ds["status"].values)))
    cfgs = {"params": P.params, "lift_law": P.lift_law, "model": P.model, "coefficient_set": P.coefficient_set,
            "simulate": P.simulate, "optimise": P.optimise}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Vertigo optimised transitions", "vertigo", cfgs))


main(snakemake)  # noqa: F821
