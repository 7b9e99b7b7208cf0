"""Local identifiability of (Iy, Cm_q, x_prop, k_N) from the calibration claims V001-DM-MAX and V001-EIG13-* only
(issue 10 item 7; never a held-out claim). Reads the default study's results/vertigo/{aero,propulsion,identified}.nc;
prints the Jacobian singular values, rank, parameter correlations and a joint least-squares fit.
Usage: python tools/identifiability_vertigo.py   (from the repository root, after snakemake)."""
import numpy as np, xarray as xr, pandas as pd, yaml
from dataclasses import replace

from vtolstudy.vertigo.params import coefficients_from_aero
from vtolstudy.vertigo.trim import speed_grid, sweep
from vtolstudy.vertigo.dynamics import DynamicParams, linearize, trim_state
from vtolstudy.vertigo.identify import EIG13_TARGETS, eigen_residuals
from vtolstudy.claims.table import calibration_target, eigen_targets
claims = pd.read_csv('data/published/claims_vertigo.csv')
coef = coefficients_from_aero(xr.open_dataset('results/vertigo/aero.nc'), yaml.safe_load(open('config/config.yaml'))['vertigo']['aero']['coefficient_set'])
prop = xr.open_dataset('results/vertigo/propulsion.nc'); idf = xr.open_dataset('results/vertigo/identified.nc')
import yaml
from vtolstudy.vertigo.params import vertigo_params
_cfg = yaml.safe_load(open('config/config.yaml'))['vertigo']
_model = {"normal_force_law": _cfg["propulsion"].get("normal_force_law", "kN_momentum"),
          "hub_pitch_rate": _cfg["propulsion"].get("hub_pitch_rate", False), "elevon_lift": _cfg["aero"].get("elevon_lift", True)}
p0 = vertigo_params({k: v["value"] for k, v in _cfg["params"].items()}, _cfg["aero"]["lift_law"], float(prop.k_N),
                    float(prop.eta), _model)
dyn_mode = _cfg["dynamics"]["thrust_input"]
TG = eigen_targets(claims, EIG13_TARGETS)  # 4 informative residuals (issue 18: no structural zero)
dm_t, dm_s = calibration_target(claims, "V001-DM-MAX")
grid = speed_grid(_cfg['trim']['V_start'], _cfg['trim']['V_stop'], _cfg['trim']['V_step'])
def resid(th):
    Iy, Cmq, xp, kN = th
    p = replace(p0, x_prop=xp, k_N=kN)
    pts = sweep(grid, p, coef)
    dm = max(np.degrees(pt.z[8]) for pt in pts if pt.converged)
    z = pts[-1].z
    x0, u0 = trim_state(13.0, z[1], z[0], z[8], p, DynamicParams(1.0, 0.0, dyn_mode))
    A = linearize(x0, u0, p, coef, DynamicParams(Iy, Cmq, dyn_mode))[0]
    r, _ = eigen_residuals(np.linalg.eigvals(A), TG)
    return np.concatenate([[(dm - dm_t) / dm_s], r])
# Cm_q sits at its bound 0 in the default fit: evaluate at a small interior value as well
for Cmq in (min(float(idf.Cm_q), -0.002), -0.2):
    th = np.array([float(idf.Iy), Cmq, 0.2, float(prop.k_N)])
    h = np.array([1e-3 * th[0], 1e-3, 1e-3, 1e-3 * th[3]])
    J = np.column_stack([(resid(th + e) - resid(th - e)) / (2 * e[i]) for i, e in enumerate(np.diag(h))])
    scale = np.abs(th) + np.array([0, 0.1, 0, 0]) ; Js = J * np.where(scale > 0, scale, 1)  # relative sensitivities
    sv = np.linalg.svd(Js, compute_uv=False)
    cov = np.linalg.pinv(Js.T @ Js); d = np.sqrt(np.diag(cov)); corr = cov / np.outer(d, d)
    print(f"at Cm_q={Cmq:.3g}: residuals {np.round(resid(th),2)}")
    print(" singular values (scaled)", np.round(sv, 4), " rank(1e-6)", int((sv > sv[0]*1e-6).sum()), " cond", f"{sv[0]/sv[-1]:.3g}")
    print(" correlations (Iy, Cm_q, x_prop, k_N):\n", np.round(corr, 3))
from scipy.optimize import least_squares
th0 = np.array([float(idf.Iy), -0.2, 0.2, float(prop.k_N)])
def f(z):
    Iy, mC, xp, kN = np.exp(z[0]), -np.exp(z[1]), z[2], z[3]
    try:
        return resid([Iy, mC, xp, kN])
    except ValueError:
        return np.full(5, 1e3)
z0 = np.array([np.log(th0[0]), np.log(0.2), 0.2, th0[3]])
sol = least_squares(f, z0, bounds=([np.log(0.005), np.log(1e-4), 0.146, 0.0], [np.log(0.5), np.log(50), 0.6, 3.0]), diff_step=1e-4, max_nfev=60)
r = sol.fun
print("joint fit (Iy, Cm_q, x_prop, k_N):", np.exp(sol.x[0]), -np.exp(sol.x[1]), sol.x[2], sol.x[3], "cost", 0.5 * r @ r, "chi2_red", r @ r / (5 - 4), "residuals", np.round(r, 2))
r0 = f(z0); print("start cost", 0.5 * r0 @ r0)
