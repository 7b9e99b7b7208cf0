"""Rule modes: results/{vehicle}/linear.nc -> results/{vehicle}/modes.nc (thin adapter)."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import _batch  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.linear.mode_names import hover_points  # noqa: E402
from vtolstudy.linear.modes import modal_analysis  # noqa: E402

MODES_KEYS = ("state_scale", "source", "ref", "note")


def main(snakemake):
    """One job, every artifact of the stage (issue 27): the body below once per item of params.batch."""
    log = _common.setup_log(snakemake)
    for job in _batch.jobs(snakemake, log):
        one(job, log)


def one(snakemake, log):
    """One artifact: ``snakemake`` is the item's stand-in (workflow/scripts/_batch.py)."""
    vehicle = snakemake.wildcards.vehicle
    spec = dict(snakemake.params.spec or {})
    where = f"config {vehicle}.modes"
    unknown = sorted(set(spec) - set(MODES_KEYS))
    if unknown:
        _common.fail(f"{where} has unknown key(s) {unknown} (allowed: {', '.join(MODES_KEYS)})")
    path = snakemake.input[0]
    with xr.open_dataset(path) as ds:
        linear = ds.load()
    if "A" not in linear:
        _common.fail(f"{path} has no variable 'A' (expected A over (sweep, state, state_in))")
    try:
        hover = None
        if "x_trim" in linear:       # hover points (trim airspeed < 1 m/s) get no phugoid name
            x = linear["x_trim"].transpose(..., "state")
            hover = hover_points(x.values.reshape(-1, x.sizes["state"]), x["state"].values,
                                 linear["state_unit"].values if "state_unit" in linear.coords else None)
        out = modal_analysis(linear["A"], linear.get("valid"), state_scale=spec.get("state_scale"), hover=hover)
    except ValueError as e:
        _common.fail(f"{path}: {e}")
    sweep = out.attrs["sweep_dim"]
    log.info("%s: %d points, %d modes, skipped %s", vehicle, out.sizes.get(sweep, 1),
             out.sizes["mode"], out.attrs["skipped_points"])
    if int(out["singular"].sum()):
        log.info("singular A (zero eigenvalue) at %d points", int(out["singular"].sum()))
    _common.write_nc(out, snakemake.output[0],
                     _common.provenance(snakemake, f"{vehicle}: open-loop modes over {sweep}", vehicle, spec))


if "snakemake" in globals():
    main(snakemake)  # noqa: F821
