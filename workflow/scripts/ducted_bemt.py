"""bemt: thrust against rotor speed for the lift fan and the thrust duct, and the hover rotor
speeds the hover balance needs -> results/ducted/bemt.nc."""
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.ducted.bemt import bemt_dataset, eta_schedule, hover_rotor_speeds, units_from_table1  # noqa: E402


def grid(spec, what):
    lo, hi, st = spec["start"], spec["stop"], spec["step"]
    if not (0 < lo < hi and st > 0):
        _common.fail(f"ducted.bemt.{what} needs 0 < start < stop and step > 0, got {spec}")
    return np.round(np.arange(lo, hi + 0.5 * st, st), 9)


def schedule(eta_hover, points, what):
    V = [0.0] + [float(p["V"]) for p in points]
    E = [eta_hover] + [float(p["value"]) for p in points]
    return eta_schedule(V, E, f"ducted.bemt.{what}")


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    b = P.bemt
    rho = P.params["rho"]
    try:
        fan, duct, eta_h = units_from_table1(pd.read_csv(snakemake.input.table1), b["r_c"]["value"], b["a"]["value"])
        ef, ed = schedule(eta_h["fan"], b["eta_fan"], "eta_fan"), schedule(eta_h["duct"], b["eta_duct"], "eta_duct")
        rf, rd = grid(b["rpm_fan"], "rpm_fan"), grid(b["rpm_duct"], "rpm_duct")
        ds = bemt_dataset(fan, duct, ef, ed, rho, rf, rd, b["V_axial"])
        with xr.open_dataset(snakemake.input.trim, engine="netcdf4") as trim:
            trim = trim.load()
        ok = trim["converged"].values.astype(bool)
        Tf = np.where(ok, trim["T_fan"].values, np.nan)
        Td = np.where(ok, trim["T_duct"].values, np.nan)
        rpm2rad = 2 * math.pi / 60
        out = {k: np.full(Tf.shape, np.nan) for k in ("omega_fan", "omega_duct", "dT_fan_domega", "dT_duct_domega")}
        idx = np.nonzero(ok)[0]
        hv = hover_rotor_speeds(fan, duct, ef(0.0), ed(0.0), rho, Tf[idx], Td[idx],
                                (rf[0] * rpm2rad, rf[-1] * rpm2rad), (rd[0] * rpm2rad, rd[-1] * rpm2rad))
        for k in out:
            out[k][idx] = hv[k]
    except ValueError as exc:
        _common.fail(f"bemt: {exc}")
    th = ("theta",)
    meta = {
        "omega_fan": ("rad s-1", "lift-fan rotor speed for the hover-balance thrust"),
        "omega_duct": ("rad s-1", "thrust-duct rotor speed for the hover-balance thrust"),
        "dT_fan_domega": ("N s rad-1", "lift-fan thrust slope dT/dOmega at the hover rotor speed"),
        "dT_duct_domega": ("N s rad-1", "thrust-duct thrust slope dT/dOmega at the hover rotor speed"),
    }
    for k, (u, ln) in meta.items():
        ds[k] = xr.Variable(th, out[k], {"units": u, "long_name": ln})
    ds["rpm_fan_hover"] = xr.Variable(th, out["omega_fan"] / rpm2rad, {"units": "rpm", "long_name": "lift-fan hover rotor speed"})
    ds["rpm_duct_hover"] = xr.Variable(th, out["omega_duct"] / rpm2rad, {"units": "rpm", "long_name": "thrust-duct hover rotor speed"})
    ds["tip_speed_fan_hover"] = xr.Variable(th, out["omega_fan"] * fan.radius, {"units": "m s-1", "long_name": "lift-fan hover tip speed"})
    ds["tip_speed_duct_hover"] = xr.Variable(th, out["omega_duct"] * duct.radius, {"units": "m s-1", "long_name": "thrust-duct hover tip speed"})
    ds = ds.assign_coords(theta=trim["theta"])
    ds.attrs.update({"rho": rho, "r_c": fan.r_c, "a": fan.a, "fan_radius_m": fan.radius, "duct_radius_m": duct.radius,
                     "eta_placement": "C_T,unit = eta * sum of the rotors' C_T (duct-lip thrust factor)",
                     "station_pitch": "root pitch of Table 1 (untwisted blades assumed)"})
    i0 = int(np.argmin(np.abs(trim["theta"].values)))
    log.info("hover at theta=%g deg: fan %.1f rpm (tip %.1f m/s), duct %.0f rpm (tip %.1f m/s)",
             float(trim["theta"][i0]), ds["rpm_fan_hover"].values[i0], ds["tip_speed_fan_hover"].values[i0],
             ds["rpm_duct_hover"].values[i0], ds["tip_speed_duct_hover"].values[i0])
    cfg = {"params": P.params, "bemt": b}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Ducted-fan BEMT thrust and hover rotor speeds", "ducted", cfg))


main(snakemake)  # noqa: F821
