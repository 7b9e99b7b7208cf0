"""hover_linear: the hover linear model A dX/dt = B X of the ducted-fan paper (Table 2 derivatives,
identified mass, Iy) with BEMT control derivatives, over the pitch sweep -> results/ducted/linear.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.ducted.linear import hover_control_derivatives  # noqa: E402
from vtolstudy.linear.vehicle import linear_from_derivatives  # noqa: E402

INPUT_UNITS = {"Omega_fan": "rad s-1", "Omega_duct": "rad s-1", "theta_duct": "rad"}


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    prm, lin = P.params, P.linear
    inputs = list(lin["inputs"])
    unknown = sorted(set(inputs) - set(INPUT_UNITS))
    if unknown or len(set(inputs)) != len(inputs):
        _common.fail(f"ducted.linear.inputs {inputs}: each of {list(INPUT_UNITS)} at most once")
    with xr.open_dataset(snakemake.input.trim, engine="netcdf4") as trim, \
            xr.open_dataset(snakemake.input.bemt, engine="netcdf4") as bemt:
        trim, bemt = trim.load(), bemt.load()
    m, k = float(trim["mass"]), float(trim["arm_ratio"])
    l_duct = prm["l_duct"]
    theta = trim["theta"].values
    ok = trim["converged"].values.astype(bool)
    try:
        table = pd.read_csv(snakemake.input.table2)
        ctrl = hover_control_derivatives(trim["T_duct"].values, trim["theta_duct"].values,
                                         bemt["dT_fan_domega"].values, bemt["dT_duct_domega"].values,
                                         k * l_duct, l_duct)
        ctrl = {c: ctrl[c] for c in inputs}
        ds = linear_from_derivatives(table, m, prm["Iy"], 0.0, 0.0, theta, prm["g"], control=ctrl,
                                     input_units=INPUT_UNITS, what=f"ducted Table 2 ({snakemake.input.table2})")
    except ValueError as exc:
        _common.fail(f"hover_linear: {exc}")
    ds["valid"] = xr.Variable(("theta",), ok, {"units": "1", "long_name": "hover balance converged at this pitch"})
    for name in ("A", "B"):
        if name in ds:
            ds[name] = ds[name].where(xr.DataArray(ok, dims="theta"))
    xt = np.zeros((theta.size, 4))
    xt[:, 3] = np.radians(theta)
    ut_all = {"Omega_fan": bemt["omega_fan"].values, "Omega_duct": bemt["omega_duct"].values,
              "theta_duct": np.radians(trim["theta_duct"].values)}
    ut = np.stack([ut_all[c] for c in inputs], axis=1)
    ds["x_trim"] = xr.Variable(("theta", "state"), xt, {"units": "unit of each state (state_unit)", "long_name": "trim state (u*, w*, q*, theta*)"})
    ds["u_trim"] = xr.Variable(("theta", "input"), ut, {"units": "unit of each input (input_unit)", "long_name": "trim controls (hover rotor speeds, duct deflection)"})
    ds.attrs.update({"mass": m, "Iy": prm["Iy"], "g": prm["g"], "l_duct": l_duct, "l_fan": k * l_duct,
                     "derivatives": "Table 2 hover derivatives held at every pitch; control derivatives from BEMT thrust slopes and the hover balance",
                     "form": "A = inv(M_paper) B_paper, B = inv(M_paper) G (standard small-disturbance equations)"})
    i0 = int(np.argmin(np.abs(theta)))
    log.info("A at theta=%g deg:\n%s", theta[i0], np.array2string(ds["A"].values[i0], precision=5))
    log.info("eigenvalues at theta=%g deg: %s", theta[i0], np.round(np.linalg.eigvals(ds["A"].values[i0]), 5))
    cfg = {"params": prm, "linear": lin}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Ducted-fan hover linear model over pitch", "ducted", cfg))


main(snakemake)  # noqa: F821
