"""Rule lqr: results/{vehicle}/linear.nc -> results/{vehicle}/lqr.nc (thin adapter).

Gains at every design point, closed-loop modes and the frozen-point check of the
interpolated schedule on a 10x finer grid (A, B interpolated from linear.nc)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.linear.lqr import lqr_sweep, weights_from_spec  # noqa: E402

from vtolstudy.linear.schedule import GainSchedule, frozen_point_check  # noqa: E402


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    vehicle = snakemake.wildcards.vehicle
    spec = snakemake.params.spec
    path = snakemake.input[0]
    with xr.open_dataset(path) as ds:
        linear = ds.load()
    for name in ("A", "B"):
        if name not in linear:
            _common.fail(f"{path} has no variable '{name}'")
    states = [str(s) for s in linear["A"]["state"].values]
    inputs = [str(s) for s in linear["B"]["input"].values]
    try:
        Q, R = weights_from_spec(spec, states, inputs, where=f"config {vehicle}.lqr")
    except ValueError as e:
        _common.fail(str(e))
    try:
        out = lqr_sweep(linear, Q, R, points=spec.get("design_points"))
        trim = linear if ("x_trim" in linear and "u_trim" in linear) else None
        schedule = GainSchedule.from_dataset(out, trim)
        fp = frozen_point_check(linear["A"], linear["B"], schedule)
    except ValueError as e:
        _common.fail(f"{path} with config {vehicle}.lqr: {e}")
    attrs = {**out.attrs, **fp.attrs}
    out = xr.merge([out, fp], combine_attrs="drop_conflicts")  # keeps every variable's units/long_name
    out.attrs.update(attrs)
    out.attrs["fp_model"] = "A, B interpolated linearly between the points of linear.nc"
    log.info("%s: min closed-loop damping %.4g, all design points stable: %s; frozen-point worst "
             "max Re %.4g rad s-1, all stable: %s", vehicle, float(out["cl_zeta_min"]),
             bool(out["cl_all_stable"]), float(out["fp_worst_max_real"]), bool(out["fp_all_stable"]))
    _common.write_nc(out, snakemake.output[0],
                     _common.provenance(snakemake, f"{vehicle}: LQR gain schedule", vehicle, spec))


if "snakemake" in globals():
    main(snakemake)  # noqa: F821
