"""ducted_audit: the paper's published numbers checked against its own equations and other
numbers -> results/ducted/audit.nc."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import _common  # noqa: E402
import pandas as pd  # noqa: E402
import xarray as xr  # noqa: E402

from vtolstudy.ducted.audit import audit_dataset  # noqa: E402


def main(snakemake):
    log = _common.setup_log(snakemake)
    P = snakemake.params
    prm, au, b = P.params, P.audit, P.bemt
    val = lambda key: au[key]["value"]
    with xr.open_dataset(snakemake.input.trim, engine="netcdf4") as trim:
        trim = trim.load()
    try:
        tables = [pd.read_csv(getattr(snakemake.input, f"table{i}")) for i in (1, 2, 3, 4)]
        ds = audit_dataset(*tables, float(trim["mass"]), float(trim["arm_ratio"]), prm["g"], prm["rho"], prm["Iy"],
                           trim["theta"].values, val("theta_transition"),
                           [val("wing_area_min"), val("wing_area_max")], val("CL_max"), val("CD_max"), val("LD_min"),
                           (val("u_star"), val("w_star"), val("theta_star")), b["r_c"]["value"], b["a"]["value"])
    except ValueError as exc:
        _common.fail(f"ducted_audit: {exc}")
    log.info("Table 3 implied wing lift %s N, drag %s N", ds["L_wing"].values.round(2).tolist(), ds["D_wing"].values.round(2).tolist())
    log.info("Table 2 implied hover eigenvalues at theta*=0: %s", (ds["hover_eig_real"] + 1j * ds["hover_eig_imag"]).values.round(4).tolist())
    cfg = {"params": prm, "audit": au, "bemt": b}
    _common.write_nc(ds, snakemake.output[0], _common.provenance(snakemake, "Ducted-fan paper audit evidence", "ducted", cfg))


main(snakemake)  # noqa: F821
