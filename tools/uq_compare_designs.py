"""Which claims move between "explained by input uncertainty" and "model-form error" (issue 18 item 3)
when the uncertainty design becomes calibration-consistent.

Old design (before issue 18): chord, k_N, eta drawn from their first-order fit laws, (Iy, Cm_q) from
identified.nc's covariance scaled by the old reduced chi-square (chi2 / 6: the count with the structural
zero and the padding residuals), independently of the inputs they were fitted with. New design:
results/vertigo/uq/propagation.nc (targets drawn, parameters re-solved per sample).
Reads the default study's results (aero, propulsion, identified, validation.csv, uq/propagation.nc);
prints both bands of every claim with a band and the claims whose class changed.
Usage: python tools/uq_compare_designs.py [--samples 1000]   (from the repository root, after snakemake)
"""
import argparse
import sys
from pathlib import Path
from types import SimpleNamespace as NS

import numpy as np
import pandas as pd
import xarray as xr
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "workflow" / "scripts"))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
import _uq  # noqa: E402

from report.uq import _verdict_class  # noqa: E402
from vtolstudy.vertigo.extract import EXTRACTORS  # noqa: E402
from vtolstudy.vertigo.propagate import propagate  # noqa: E402
from vtolstudy.vertigo.uncertainty import build_groups, draw, model_inputs  # noqa: E402
from vtolstudy.vertigo.uq_claims import CLAIMS, sample_claims  # noqa: E402

OLD_DOF = 6  # 8 residuals (structural zero and padding imaginary parts included) - 2 parameters


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=1000)
    a = ap.parse_args()
    cfg = yaml.safe_load(open("config/config.yaml"))["vertigo"]
    U = cfg["uncertainty"]
    inp = NS(aero="results/vertigo/aero.nc", propulsion="results/vertigo/propulsion.nc",
             identified="results/vertigo/identified.nc", claims="data/published/claims_vertigo.csv")
    model = {"normal_force_law": cfg["propulsion"].get("normal_force_law", "kN_momentum"),
             "hub_pitch_rate": cfg["propulsion"].get("hub_pitch_rate", False),
             "elevon_lift": cfg["aero"].get("elevon_lift", True)}
    P = NS(params=cfg["params"], uncertainty=U, coefficient_set=cfg["aero"]["coefficient_set"],
           lift_law=cfg["aero"]["lift_law"], trim=cfg["trim"], lqr=cfg["lqr"], model=model)
    _, nominal, grid, Q, R, opts = _uq.load(inp, P)
    aero, prop, idf = (xr.open_dataset(getattr(inp, k)).load() for k in ("aero", "propulsion", "identified"))
    nominal, printed, blocks = model_inputs(P.params, aero, prop, idf, P.coefficient_set)
    scale = float(idf["chi2"]) / OLD_DOF
    blocks = [(b[0], b[1], np.asarray(b[2]) * (scale if tuple(b[0]) == ("Iy", "Cm_q") else 1.0), *b[3:]) for b in blocks]
    spec = {k: v for k, v in U["inputs"].items() if v.get("law") != "target"}
    spec.update({k: {"law": "fit"} for k in ("chord", "k_N", "eta", "Iy", "Cm_q")})
    groups = build_groups(spec, nominal, printed, blocks)
    values = draw(groups, a.samples, U["seed"], U["method"])
    ds = propagate(values, nominal, grid, Q, R, P.lift_law, P.trim["tol"], **opts)
    old = np.nanquantile(sample_claims(ds, EXTRACTORS), [0.025, 0.5, 0.975], axis=0).T
    with xr.open_dataset("results/vertigo/uq/propagation.nc") as pr:
        new = dict(zip([str(c) for c in pr["claim"].values], pr["claim_q"].values))
    val = pd.read_csv("results/validation.csv")
    val = val[val["variant"] == "default"].set_index("claim_id")
    print(f"old design: Iy, Cm_q covariance x {scale:.4g} (chi2 / {OLD_DOF}); {a.samples} samples")
    print(f"{'claim':22s} {'role':12s} {'status':9s} {'published':>10s} {'old band':>22s} {'new band':>22s}  class old -> new")
    moved = []
    for k, cid in enumerate(CLAIMS):
        if cid not in val.index or cid not in new:
            continue
        r = val.loc[cid]
        pub = float(r["published"])
        cls = []
        for q in (old[k], new[cid]):
            inside = bool(q[0] <= pub <= q[2]) if np.all(np.isfinite(q)) else None
            cls.append(_verdict_class(str(r["status"]), "" if inside is None else str(inside)))
        print(f"{cid:22s} {r['role']:12s} {r['status']:9s} {pub:10.4g} {old[k][0]:10.4g}..{old[k][2]:<10.4g} "
              f"{new[cid][0]:10.4g}..{new[cid][2]:<10.4g}  {cls[0] or '-'} -> {cls[1] or '-'}")
        if cls[0] != cls[1]:
            moved.append((cid, cls[0], cls[1]))
    print("moved:")
    for m in moved:
        print(f"  {m[0]}: {m[1]} -> {m[2]}")


if __name__ == "__main__":
    main()
